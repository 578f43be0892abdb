#pragma once
// The wall clock (CLOCK_MONOTONIC) a mission process reads: in lockstep, where clock_gettime
// is a system call (User-Mode Linux, about 65 us a read, the 41 processes' calls served one at
// a time), the time-stamp counter mapped onto it (hal::lnx::TscClock): a node reads the wall
// clock twice a tick (its step record), the time master after every wait, and those reads were
// about a fifth of a tick there. Anywhere else, and in real time (whose absolute deadlines are
// the kernel's timers'), clock_gettime itself. Nothing of a lockstep mission's result depends on
// the wall clock (only timeouts and the records' wall times do), so either gives the same
// mission.
#include <cstdio>
#include <memory>

#include "hal/clock.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/tsc_clock.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

class MissionWallClock {
public:
    /// A read costing more than this is a system call (a vDSO read costs ~20 ns).
    static constexpr hal::TimeNs kSyscallNs = 1000;

    explicit MissionWallClock(bool realtime) : realtime_(realtime) {
        read_ns_ = clock_read_ns();
        if (!realtime && read_ns_ > kSyscallNs && hal::lnx::TscClock::available()) tsc_ = std::make_unique<hal::lnx::TscClock>();
    }

    const hal::Clock& clock() const {
        if (tsc_ != nullptr && tsc_->uses_counter()) return *tsc_;
        return posix_;
    }
    bool uses_counter() const { return tsc_ != nullptr && tsc_->uses_counter(); }

    /// One line for the process's log: which clock, and why.
    void describe(const char* who) const {
        const char* what = uses_counter() ? "the time-stamp counter, lockstep"
                           : realtime_    ? "clock_gettime, real time"
                                          : "clock_gettime";
        std::fprintf(stderr, "%s: wall clock from %s (one clock_gettime costs %llu ns here)\n", who, what,
                     static_cast<unsigned long long>(read_ns_));
    }

    /// The cost of one clock_gettime(CLOCK_MONOTONIC), the least of three timings of 8 reads.
    static hal::TimeNs clock_read_ns() {
        hal::lnx::PosixClock c;
        hal::TimeNs best = 0;
        for (int round = 0; round < 3; ++round) {
            const hal::TimeNs t0 = c.now_ns();
            for (int i = 0; i < 7; ++i) c.now_ns();
            const hal::TimeNs per = (c.now_ns() - t0) / 8;
            if (round == 0 || per < best) best = per;
        }
        return best;
    }

private:
    hal::lnx::PosixClock posix_;
    std::unique_ptr<hal::lnx::TscClock> tsc_;
    hal::TimeNs read_ns_ = 0;
    bool realtime_ = false;
};

}  // namespace fleet::sim
