#pragma once
// hal::Clock on Linux: CLOCK_MONOTONIC (not affected by wall-clock steps) and
// absolute-deadline sleeps, so a fixed-rate loop does not drift.
#include "hal/clock.hpp"
#include "hal/time.hpp"

namespace hal::lnx {

class PosixClock final : public hal::Clock {
public:
    /// Stateless; any number of instances read the same clock.
    PosixClock() = default;
    /// clock_gettime(CLOCK_MONOTONIC) in ns since boot. One vDSO call, no syscall.
    TimeNs now_ns() const override;
    /// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), resumed after signals,
    /// so it never returns before deadline_ns. Returns at once if it has passed.
    void sleep_until_ns(TimeNs deadline_ns) override;
};

}  // namespace hal::lnx
