#include "candump/candump_format.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fleet::sim {

std::size_t format_candump_line(char* out, std::size_t capacity, hal::TimeNs timestamp_ns,
                                const char* interface_name, const hal::CanFrame& frame) {
    if (!hal::frame_is_valid(frame)) return 0;
    int n = std::snprintf(out, capacity, frame.extended ? "(%" PRIu64 ".%06" PRIu64 ") %s %08" PRIX32 "#"
                                                        : "(%" PRIu64 ".%06" PRIu64 ") %s %03" PRIX32 "#",
                          timestamp_ns / hal::kNsPerS, (timestamp_ns % hal::kNsPerS) / hal::kNsPerUs,
                          interface_name, frame.id);
    if (n < 0 || static_cast<std::size_t>(n) >= capacity) return 0;
    std::size_t len = static_cast<std::size_t>(n);
    for (std::uint8_t i = 0; i < frame.dlc; ++i) {
        if (len + 3 > capacity) return 0;
        std::snprintf(out + len, 3, "%02X", frame.data[i]);
        len += 2;
    }
    return len;
}

namespace {
int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}
}  // namespace

bool parse_candump_line(const char* line, hal::TimeNs& timestamp_ns, hal::CanFrame& frame) {
    unsigned long long seconds = 0, micros = 0;
    char iface[32];
    char payload[64];
    if (std::sscanf(line, " (%llu.%6llu) %31s %63s", &seconds, &micros, iface, payload) != 4) return false;
    const char* hash = std::strchr(payload, '#');
    if (hash == nullptr) return false;
    const std::size_t id_len = static_cast<std::size_t>(hash - payload);
    if (id_len != 3 && id_len != 8) return false;
    hal::CanFrame f;
    f.extended = id_len == 8;
    for (std::size_t i = 0; i < id_len; ++i) {
        const int d = hex_digit(payload[i]);
        if (d < 0) return false;
        f.id = (f.id << 4) | static_cast<std::uint32_t>(d);
    }
    const char* data = hash + 1;
    const std::size_t data_len = std::strlen(data);
    if (data_len % 2 != 0 || data_len > 2u * hal::kCanMaxDlc) return false;
    for (std::size_t i = 0; i < data_len / 2; ++i) {
        const int hi = hex_digit(data[2 * i]), lo = hex_digit(data[2 * i + 1]);
        if (hi < 0 || lo < 0) return false;
        f.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
    }
    f.dlc = static_cast<std::uint8_t>(data_len / 2);
    if (!hal::frame_is_valid(f)) return false;
    frame = f;
    timestamp_ns = seconds * hal::kNsPerS + micros * hal::kNsPerUs;
    return true;
}

}  // namespace fleet::sim
