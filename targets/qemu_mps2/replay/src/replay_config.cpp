#include "replay/replay_config.hpp"

#include <cstring>

namespace fleet::replay {

namespace {
std::uint32_t config_size(Role role) {
    switch (role) {
        case Role::Uav: return sizeof(nodes::UavNodeConfig);
        case Role::Ugv: return sizeof(nodes::UgvNodeConfig);
        case Role::Monitor: return sizeof(nodes::MonitorNodeConfig);
    }
    return 0;
}

void* config_struct(ReplayConfig& c) {
    switch (c.role) {
        case Role::Uav: return &c.uav;
        case Role::Ugv: return &c.ugv;
        case Role::Monitor: return &c.monitor;
    }
    return nullptr;
}

std::uint32_t get_u32(const std::uint8_t* b) {
    return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
           (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

void put_u32(std::uint8_t* b, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
}

// Larger than every config struct; the monitor's is the biggest (two fixed tables).
constexpr std::uint32_t kStructBufBytes = 2048;
static_assert(sizeof(nodes::MonitorNodeConfig) <= kStructBufBytes && sizeof(nodes::UavNodeConfig) <= kStructBufBytes &&
                  sizeof(nodes::UgvNodeConfig) <= kStructBufBytes,
              "raise kStructBufBytes");
}  // namespace

const char* config_status_name(ConfigStatus s) {
    switch (s) {
        case ConfigStatus::Ok: return "ok";
        case ConfigStatus::BadFile: return "bad file";
        case ConfigStatus::WrongLayout: return "config layout differs from this build";
        case ConfigStatus::MissingPart: return "missing or extra part";
        case ConfigStatus::BadValue: return "invalid value";
    }
    return "?";
}

ConfigStatus read_config(ByteSource& source, ReplayConfig& out, char* spec_buf, std::uint32_t spec_capacity,
                         ReadCounters& counters) {
    ReplayReader reader(source, FileKind::Config);
    ConfigStatus status = ConfigStatus::Ok;
    if (!reader.open()) {
        counters = reader.counters();
        return ConfigStatus::BadFile;
    }
    out = ReplayConfig{};
    out.role = reader.role();
    out.index = reader.index();
    alignas(8) static std::uint8_t struct_buf[kStructBufBytes];
    std::uint8_t params[8] = {};
    std::uint32_t blobs = 0;
    Record r;
    for (;;) {
        std::uint8_t* buf = nullptr;
        std::uint32_t cap = 0;
        if (blobs == 0) buf = params, cap = sizeof params;
        else if (blobs == 1) buf = struct_buf, cap = kStructBufBytes;
        else if (blobs == 2 && out.role == Role::Monitor) buf = reinterpret_cast<std::uint8_t*>(spec_buf), cap = spec_capacity;
        const ReadStatus st = reader.next(r, buf, cap);
        if (st == ReadStatus::End) break;
        if (st == ReadStatus::Error) {
            counters = reader.counters();
            // A third blob for a role that takes none is a structural error, not a bad file.
            return (blobs >= 2 && out.role != Role::Monitor && reader.counters().oversize_blob != 0)
                       ? ConfigStatus::MissingPart
                       : ConfigStatus::BadFile;
        }
        if (blobs == 0) {
            if (r.blob_len != sizeof params) status = ConfigStatus::MissingPart;
            out.tick_period_ms = get_u32(params);
            if (get_u32(params + 4) != config_size(out.role)) status = ConfigStatus::WrongLayout;
        } else if (blobs == 1) {
            if (r.blob_len != config_size(out.role)) status = ConfigStatus::WrongLayout;
            else std::memcpy(config_struct(out), struct_buf, r.blob_len);
        } else {
            out.spec_text = spec_buf;
            out.spec_len = r.blob_len;
        }
        ++blobs;
    }
    counters = reader.counters();
    if (status != ConfigStatus::Ok) return status;
    const std::uint32_t needed = out.role == Role::Monitor ? 3u : 2u;
    if (blobs != needed) return ConfigStatus::MissingPart;
    if (out.tick_period_ms == 0) return ConfigStatus::BadValue;
    switch (out.role) {
        case Role::Uav:
            if (out.uav.uav_index != out.index || !coverage::params_valid(out.uav.coverage)) return ConfigStatus::BadValue;
            break;
        case Role::Ugv:
            if (out.ugv.ugv_index != out.index || !planner::params_valid(out.ugv.planner)) return ConfigStatus::BadValue;
            break;
        case Role::Monitor:
            if (out.monitor.signals > nodes::MonitorNodeConfig::kMaxSignals ||
                out.monitor.obstacles > nodes::MonitorNodeConfig::kMaxObstacles)
                return ConfigStatus::BadValue;
            break;
    }
    return ConfigStatus::Ok;
}

bool write_config(ByteSink& sink, const ReplayConfig& config) {
    ReplayWriter w(sink, FileKind::Config, config.role, config.index);
    std::uint8_t params[8];
    put_u32(params, config.tick_period_ms);
    put_u32(params + 4, config_size(config.role));
    const void* s = config.role == Role::Uav ? static_cast<const void*>(&config.uav)
                    : config.role == Role::Ugv ? static_cast<const void*>(&config.ugv)
                                               : static_cast<const void*>(&config.monitor);
    bool ok = w.begin() && w.blob(params, sizeof params) &&
              w.blob(static_cast<const std::uint8_t*>(s), config_size(config.role));
    if (ok && config.role == Role::Monitor)
        ok = w.blob(reinterpret_cast<const std::uint8_t*>(config.spec_text), config.spec_len);
    return ok && w.finish();
}

}  // namespace fleet::replay
