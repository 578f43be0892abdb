#pragma once
// What an image reports about itself, in one object a debugger reads by name
// (`print fleet_image_status` in gdb): faults as bits, counters monotonic.
#include <cstdint>

namespace fleet::image {

enum Fault : std::uint32_t {
    kFaultClock = 1u << 0,        ///< clock tree not at 180 MHz: CAN is never started
    kFaultCanFilters = 1u << 1,   ///< set_filters() refused the node's filter set
    kFaultCanStart = 1u << 2,     ///< bxCAN did not reach normal mode (retried every period)
    kFaultConfig = 1u << 3,       ///< scenario parameters outside their domain
    kFaultEngine = 1u << 5,       ///< monitor: the engine refused the spec (e.g. too few cells)
    kFaultBusOff = 1u << 6,       ///< bxCAN is bus-off now
};

struct ImageStatus {
    std::uint32_t faults = 0;
    std::uint32_t frames_in = 0;
    std::uint32_t sync_frames = 0;
    std::uint32_t housekeeping_ticks = 0;
    std::uint32_t sync_silences = 0;     ///< times SYNC stopped for kSyncSilencePeriods periods
    std::uint32_t can_start_attempts = 0;
    std::uint32_t monitor_cells_required = 0;  ///< what the engine asked for (monitor image)
    std::uint8_t node_index = 0;
};

}  // namespace fleet::image

extern "C" fleet::image::ImageStatus fleet_image_status;
