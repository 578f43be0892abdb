#pragma once
// The clock a node's firmware times its steps on (its StepStats: the StepTime of its status
// frames), shared with NodeLoop's record of the same step. Both measure one interval, and under
// User-Mode Linux every clock read is a system call (about 65 us in the guest, where the 41
// processes' syscalls are served one at a time): the loop's read at the step's start is the
// firmware's first read of the step, and the firmware's last read (right before its status
// frame, the step's end) is the loop's end reading.
#include "hal/clock.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

class SharedStepClock final : public hal::Clock {
public:
    explicit SharedStepClock(const hal::Clock& source) : source_(source) {}

    hal::TimeNs now_ns() const override {
        if (primed_) {  // the step's start, read by the loop just before
            primed_ = false;
            return last_ns_;
        }
        last_ns_ = source_.now_ns();
        ++reads_;
        return last_ns_;
    }
    /// Spins (the nodes never sleep on their step clock; this keeps the seam's contract).
    void sleep_until_ns(hal::TimeNs deadline_ns) override {
        while (source_.now_ns() < deadline_ns) {
        }
    }

    /// The step's start: one read, which the firmware's first read of the step returns.
    hal::TimeNs begin_step() { return begin_step_at(source_.now_ns()); }
    /// The step's start without a read: t, a reading of this clock already taken (the last
    /// step's end), which the firmware's first read of the step returns.
    hal::TimeNs begin_step_at(hal::TimeNs t) {
        last_ns_ = t;
        primed_ = true;
        reads_ = 0;
        return last_ns_;
    }
    /// The step's end: the firmware's last read of the step when it read again after its start
    /// and nothing ran since (fresh_read false), a new read otherwise.
    hal::TimeNs end_step(bool fresh_read) {
        const bool shared = !fresh_read && !primed_ && reads_ > 0;
        primed_ = false;
        return shared ? last_ns_ : now_ns();
    }

private:
    const hal::Clock& source_;
    mutable hal::TimeNs last_ns_ = 0;
    mutable bool primed_ = false;
    mutable unsigned reads_ = 0;
};

}  // namespace fleet::sim
