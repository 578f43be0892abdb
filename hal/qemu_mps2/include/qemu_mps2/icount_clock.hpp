#pragma once
// The node's CPU clock on QEMU: CMSDK timer 0 free-running on the 25 MHz PCLK, extended to
// 64 bits, in nanoseconds of QEMU's virtual clock. Under `-icount shift=0` virtual time
// advances exactly 1 ns per executed instruction, so a difference of two readings is an
// instruction count with a resolution of one timer tick = 40 instructions (README.md,
// "Counting instructions"; the image measures the ratio at start-up).
#include "hal/clock.hpp"
#include "qemu_mps2/cmsdk_timer.hpp"
#include "qemu_mps2/memory_map.hpp"

namespace qemu_mps2 {

class IcountClock final : public hal::Clock {
public:
    explicit IcountClock(CmsdkTimerRegs& timer) : timer_(timer) {}

    /// One register read; the wrap is caught as long as readings are < 2^32 ticks (171.8 s
    /// of virtual time, 1.7e11 instructions) apart.
    hal::TimeNs now_ns() const override {
        const std::uint32_t ticks = elapsed_ticks(timer_);
        if (ticks < last_ticks_) high_ += 1ull << 32;
        last_ticks_ = ticks;
        return (high_ + ticks) * kNsPerSysclk;
    }
    void sleep_until_ns(hal::TimeNs deadline_ns) override {
        while (now_ns() < deadline_ns) {
        }
    }

private:
    CmsdkTimerRegs& timer_;
    mutable std::uint64_t high_ = 0;
    mutable std::uint32_t last_ticks_ = 0;
};

inline CmsdkTimerRegs& timer0() { return *reinterpret_cast<CmsdkTimerRegs*>(kTimer0Base); }

}  // namespace qemu_mps2
