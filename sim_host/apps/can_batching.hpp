#pragma once
// How a mission process uses its SocketCAN port (hal/linux): it sleeps until the frame
// that ends its phase - SIM_Sync for a node, the answers (setpoints, MON_Status) for the
// time master - then drains the tick's frames with recvmmsg() and sends its own with one
// sendmmsg(). FLEET_CAN_BATCHING=0 turns both off (one wake-up and one syscall per frame,
// for comparison); the frames and their order on the bus are the same either way.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fleet_can/codecs.hpp"
#include "fleet_can/routes.hpp"
#include "fleet_can/secoc_plan.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace fleet::sim {

inline bool can_batching_enabled() {
    const char* v = std::getenv("FLEET_CAN_BATCHING");
    return v == nullptr || std::strcmp(v, "0") != 0;
}

/// The frame to wake on for `id`: with SecOC on, a protected frame is usable only once its
/// authenticator (which follows it) is in, so that is the one to wake on.
inline std::uint32_t wake_id(std::uint32_t id, bool secoc) {
    for (std::uint8_t k = 0; secoc && k < can::kSecOcPairCount; ++k) {
        const can::SecOcPair& p = can::kSecOcPairs[k];
        if (id >= p.protected_base && id < p.protected_base + p.count) return p.auth_base + (id - p.protected_base);
    }
    return id;
}

/// A node (vehicle or monitor): wakes on SIM_Sync only (its authenticator with SecOC on).
inline void batch_as_node(hal::lnx::SocketCanPort& port, bool secoc = false) {
    if (!can_batching_enabled()) return;
    const hal::CanFilter sync{wake_id(can::SimSync::kBaseId, secoc), can::kExactIdMask, false};
    port.set_wake_filters(&sync, 1);
    port.set_tx_batching(true);
}

/// The time master: wakes on the frames outputs_complete() waits for.
inline void batch_as_time_master(hal::lnx::SocketCanPort& port, bool secoc = false) {
    if (!can_batching_enabled()) return;
    // A family's block of IDs; its authenticators' block has the same mask (their offset is a
    // multiple of the family stride).
    const hal::CanFilter answers[] = {{wake_id(can::UavSetpoint::kBaseId, secoc), can::UavSetpoint::kFamilyMask, false},
                                      {wake_id(can::UgvSetpoint::kBaseId, secoc), can::UgvSetpoint::kFamilyMask, false},
                                      {can::MonStatus::kBaseId, can::MonStatus::kFamilyMask, false}};
    port.set_wake_filters(answers, 3);
    port.set_tx_batching(true);
}

/// One line of what the port saw and cost (a node that gives up says why it heard nothing).
inline void report_port(std::FILE* out, const char* who, const hal::lnx::SocketCanPort& port) {
    const hal::CanErrorCounters c = port.counters();
    const hal::lnx::SocketCanIoStats& io = port.io_stats();
    const hal::lnx::CanErrorStats& e = port.error_stats();
    std::fprintf(out,
                 "%s: port %s: %u frames in, %u out, %u recvmmsg, %u send calls, %u waits, %u wake frames, "
                 "%u overruns, %u invalid, %u error frames (%s, %u bus-off, %u recoveries), %u io errors%s%s\n",
                 who, port.interface_name(), c.rx_frames, c.tx_frames, io.rx_syscalls, io.tx_syscalls, io.waits,
                 io.wake_frames, c.rx_overruns, c.rx_invalid, c.rx_error_frames,
                 hal::lnx::controller_state_name(e.state), e.bus_off_events, e.bus_off_recoveries, c.io_errors,
                 port.last_error()[0] != '\0' ? ": " : "", port.last_error());
}

}  // namespace fleet::sim
