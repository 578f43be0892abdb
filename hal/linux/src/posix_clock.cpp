#include "hal/linux/posix_clock.hpp"

#include <cerrno>
#include <ctime>

namespace hal::lnx {

TimeNs PosixClock::now_ns() const {
    timespec ts{};
    // Cannot fail for CLOCK_MONOTONIC with a valid pointer (only EINVAL/EFAULT).
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

void PosixClock::sleep_until_ns(TimeNs deadline_ns) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
    ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
    // With TIMER_ABSTIME a signal-interrupted sleep can simply be restarted
    // with the same deadline; no remaining-time bookkeeping.
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace hal::lnx
