#pragma once
// CMSDK APB timer (Arm Cortex-M System Design Kit TRM, "APB timer"): 32-bit down-counter on
// PCLK, reloaded from RELOAD when it reaches 0. Register block usable on the host too.
#include <cstdint>

namespace qemu_mps2 {

struct CmsdkTimerRegs {
    volatile std::uint32_t CTRL;       ///< 0x00: bit 0 enable, bit 3 interrupt enable
    volatile std::uint32_t VALUE;      ///< 0x04: current count
    volatile std::uint32_t RELOAD;     ///< 0x08
    volatile std::uint32_t INTSTATUS;  ///< 0x0C: write 1 to clear
};
static_assert(sizeof(CmsdkTimerRegs) == 16, "CMSDK timer register block");

constexpr std::uint32_t kTimerCtrlEnable = 1u << 0;

/// Free-running from 0xFFFFFFFF: elapsed ticks = 0xFFFFFFFF - VALUE, wrapping after 2^32 ticks.
inline void start_free_running(CmsdkTimerRegs& t) {
    t.CTRL = 0u;
    t.RELOAD = 0xFFFFFFFFu;
    t.VALUE = 0xFFFFFFFFu;
    t.CTRL = kTimerCtrlEnable;
}

inline std::uint32_t elapsed_ticks(const CmsdkTimerRegs& t) { return 0xFFFFFFFFu - t.VALUE; }

}  // namespace qemu_mps2
