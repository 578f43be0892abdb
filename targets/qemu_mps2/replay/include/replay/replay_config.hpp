#pragma once
// The node configuration a replay runs with, as a Config-kind replay file. The host tool
// (host/replay_prepare.cpp) builds it from the scenario with the same functions the host
// apps use (sim_host/apps/node_params.hpp), so the target never sees a hand-copied number.
//
// Blobs, in order: [0] tick_period_ms:u32 config_size:u32, [1] the role's config struct
// (UavNodeConfig, UgvNodeConfig or MonitorNodeConfig) as raw bytes, [2] monitor only: the
// spec text with the scenario's constants, parsed on the node with monitor::load_spec.
// The structs hold only float, bool and uint8-based enums, whose size and alignment are the
// same on x86-64 and AAPCS; the size is checked on load (a layout change is refused).
#include <cstdint>
#include <type_traits>

#include "nodes/monitor_node.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"
#include "replay/replay_file.hpp"

namespace fleet::replay {

static_assert(std::is_trivially_copyable<nodes::UavNodeConfig>::value, "sent as raw bytes");
static_assert(std::is_trivially_copyable<nodes::UgvNodeConfig>::value, "sent as raw bytes");
static_assert(std::is_trivially_copyable<nodes::MonitorNodeConfig>::value, "sent as raw bytes");

struct ReplayConfig {
    Role role = Role::Uav;
    std::uint8_t index = 0;
    std::uint32_t tick_period_ms = 100;
    nodes::UavNodeConfig uav;
    nodes::UgvNodeConfig ugv;
    nodes::MonitorNodeConfig monitor;
    const char* spec_text = nullptr;  ///< monitor: points into the caller's buffer
    std::uint32_t spec_len = 0;
};

enum class ConfigStatus : std::uint8_t {
    Ok,
    BadFile,      ///< not a valid Config file (see the reader's counters)
    WrongLayout,  ///< config struct size differs from this build's (ABI or version mismatch)
    MissingPart,  ///< fewer blobs than the role needs, or more
    BadValue,     ///< tick period 0, index out of the fleet, or parameters invalid
};

const char* config_status_name(ConfigStatus s);

/// Reads a whole Config file. spec_buf receives the monitor's spec text (spec_capacity bytes).
ConfigStatus read_config(ByteSource& source, ReplayConfig& out, char* spec_buf, std::uint32_t spec_capacity,
                         ReadCounters& counters);

/// Writes the Config file for `config` (its role's struct, plus the spec for the monitor).
bool write_config(ByteSink& sink, const ReplayConfig& config);

}  // namespace fleet::replay
