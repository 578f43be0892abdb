#pragma once
// hal::Clock over CLOCK_THREAD_CPUTIME_ID: the CPU time the calling thread has used.
// The Monte Carlo runs several missions at once on few cores, so a monotonic clock would
// charge a node's step with the time its thread was preempted; thread CPU time counts only
// the step's own work (Table 2's "computing time per step"). Each in-process mission runs
// on one thread, so every node of it reads the same, monotonic, per-thread clock.
#include <ctime>

#include "hal/clock.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

class ThreadCpuClock final : public hal::Clock {
public:
    /// CPU time of the calling thread, ns; while paused, the last reading (time stands still,
    /// never goes back). A read is a system call, not vDSO (~2 us on a 2-core VM): pausing
    /// outside the ticks that are timed keeps a timed mission from costing twice an untimed one.
    hal::TimeNs now_ns() const override {
        if (running_) {
            timespec ts{};
            // Cannot fail for this clock id with a valid pointer.
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
            last_ns_ = static_cast<hal::TimeNs>(ts.tv_sec) * hal::kNsPerS + static_cast<hal::TimeNs>(ts.tv_nsec);
        }
        return last_ns_;
    }
    /// clock_nanosleep refuses the calling thread's own CPU clock, and a sleeping thread's CPU
    /// time would not advance anyway: spin until the thread has used the time (paused: return
    /// at once, time stands still). The nodes never sleep on their CPU clock; this only keeps
    /// the seam's contract.
    void sleep_until_ns(hal::TimeNs deadline_ns) override {
        while (running_ && now_ns() < deadline_ns) {
        }
    }
    /// Paused (false), now_ns() reads nothing and returns the last reading.
    void set_running(bool running) { running_ = running; }

private:
    bool running_ = true;
    mutable hal::TimeNs last_ns_ = 0;
};

}  // namespace fleet::sim
