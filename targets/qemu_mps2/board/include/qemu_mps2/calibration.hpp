#pragma once
// Start-up measurement of what one timer tick is worth in instructions (README.md,
// "Counting instructions"). A loop of exactly two instructions per iteration (SUBS + BNE)
// runs n1 and n2 iterations; the difference of the two timer deltas cancels the fixed cost
// of the call and the register reads, so ticks per 2·(n2 - n1) instructions is exact to one
// tick. Done for CMSDK timer 0 (the clock the node uses) and for SysTick on the processor
// clock; DWT_CTRL.NOCYCCNT tells whether QEMU models a cycle counter.
#include <cstdint>

#include "core/text_buffer.hpp"

namespace qemu_mps2 {

struct Calibration {
    std::uint32_t loop_instructions = 0;  ///< 2·(n2 - n1)
    std::uint32_t timer_ticks = 0;        ///< CMSDK timer 0 ticks over those instructions
    std::uint32_t systick_ticks = 0;      ///< SysTick (CLKSOURCE = processor clock) ticks
    std::uint32_t back_to_back_ticks = 0; ///< two consecutive timer reads (0 or 1)
    bool dwt_cyccnt_present = false;      ///< DWT_CTRL.NOCYCCNT == 0
    std::uint32_t dwt_cycles = 0;         ///< CYCCNT delta over the loop (if present)
};

/// Runs the measurement (a few million instructions). Timer 0 must be running.
Calibration calibrate();

void format_calibration(const Calibration& c, fleet::core::TextBuffer& out);

}  // namespace qemu_mps2
