#pragma once
// The loop every STM32F446 image runs (target only). The nodes are SYNC-driven: the loop
// drains received frames into node.on_frame() (a SIM_Sync runs the step and transmits); the
// TIM6 tick at the node period does the housekeeping (watchdog refresh, CAN restart and
// error sampling, SYNC watchdog, LED); in between the core sleeps in WFI (inside
// receive_until), woken by the CAN RX interrupt or SysTick.
#include <cstdint>

#include "core/sync_silence.hpp"
#include "fleet_can/codecs.hpp"
#include "images/image_status.hpp"
#include "images/static_instance.hpp"
#include "fleet_image/node_configs.hpp"
#include "stm32f446/board.hpp"

namespace fleet::image {

constexpr std::uint32_t kSyncSilencePeriods = 10;  ///< no SYNC for this many periods: counted once

/// Board, clock check and the node's acceptance filters; CAN starts in run().
inline void bring_up(std::uint8_t node_index, const hal::CanFilter* filters, std::size_t filter_count) {
    stm32f446::board::BoardConfig board;
    board.housekeeping_period_ms = kTickPeriodMs;
#if defined(FLEET_IMAGE_WATCHDOG) && FLEET_IMAGE_WATCHDOG
    board.watchdog = true;
#else
    board.watchdog = false;
#endif
    stm32f446::board::init(board);
    fleet_image_status.node_index = node_index;
    if (stm32f446::board::status().clock != stm32f446::ClockStatus::Ok) fleet_image_status.faults |= kFaultClock;
    if (stm32f446::board::can().set_filters(filters, filter_count) != hal::CanStatus::Ok) {
        fleet_image_status.faults |= kFaultCanFilters;
    }
}

inline void try_start_can() {
    if ((fleet_image_status.faults & kFaultClock) != 0u) return;  // wrong bit timing on the HSI
    ++fleet_image_status.can_start_attempts;
    if (stm32f446::board::can().start() == hal::CanStatus::Ok) fleet_image_status.faults &= ~kFaultCanStart;
    else fleet_image_status.faults |= kFaultCanStart;
}

inline void housekeeping(core::SyncSilenceWatchdog& sync_watchdog) {
    stm32f446::BxCanPort& can = stm32f446::board::can();
    ++fleet_image_status.housekeeping_ticks;
    stm32f446::board::refresh_watchdog();
    if (!can.running()) try_start_can();
    can.poll();
    if (can.stats().bus_off) fleet_image_status.faults |= kFaultBusOff;
    else fleet_image_status.faults &= ~kFaultBusOff;
    if (sync_watchdog.on_period()) ++fleet_image_status.sync_silences;
    // Healthy: LD2 blinks at the node period; any fault: LD2 on.
    if (fleet_image_status.faults != 0u) stm32f446::board::set_led(true);
    else stm32f446::board::toggle_led();
}

/// Never returns. `node` may be null (nothing to run: frames are drained and counted).
template <class Node>
[[noreturn]] void run(Node* node) {
    stm32f446::BxCanPort& can = stm32f446::board::can();
    hal::Clock& clock = stm32f446::board::clock();
    try_start_can();
    core::SyncSilenceWatchdog sync_watchdog(kSyncSilencePeriods);
    hal::CanFrame frame;
    for (;;) {
        // Short deadline: the loop comes back at least every millisecond for the housekeeping tick.
        const hal::TimeNs deadline = clock.now_ns() + hal::kNsPerMs;
        if (can.running() && can.receive_until(frame, deadline) == hal::CanStatus::Ok) {
            ++fleet_image_status.frames_in;
            if (!frame.extended && frame.id == can::SimSync::kBaseId) {
                ++fleet_image_status.sync_frames;
                sync_watchdog.on_sync();
            }
            if (node != nullptr) node->on_frame(frame);
        } else if (!can.running()) {
            clock.sleep_until_ns(deadline);
        }
        if (stm32f446::board::take_housekeeping_tick()) housekeeping(sync_watchdog);
    }
}

/// A vehicle image's main: the node's acceptance filters on the bus, its configuration checked
/// (`valid`), then the loop; an invalid configuration is a fault and the image only drains
/// frames. Never returns.
template <class Node, class Config>
[[noreturn]] void run_vehicle(StaticInstance<Node>& storage, std::uint8_t index, const Config& config, bool valid) {
    hal::CanFilter filters[Node::kFilterCount];
    Node::acceptance_filters(index, filters);
    bring_up(index, filters, Node::kFilterCount);
    if (!valid) {
        fleet_image_status.faults |= kFaultConfig;
        run<Node>(nullptr);
    }
    run(&storage.emplace(config, stm32f446::board::can(), stm32f446::board::clock()));
}

}  // namespace fleet::image
