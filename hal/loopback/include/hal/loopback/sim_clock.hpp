#pragma once
// Simulated time for lockstep runs and tests: time moves only when the driver
// (simulator, test) moves it, so every run of a scenario sees the same instants.
#include "hal/clock.hpp"
#include "hal/time.hpp"

namespace hal::loopback {

class SimClock final : public hal::Clock {
public:
    /// Starts at start_ns. No allocation; trivially cheap to construct.
    explicit SimClock(TimeNs start_ns = 0) : now_ns_(start_ns) {}

    /// Current simulated time. O(1).
    TimeNs now_ns() const override;
    /// Jumps to deadline_ns if it is later (a sleeping node "wakes" at once);
    /// never goes backwards. O(1). In a multi-node lockstep run only the
    /// simulator should call this; nodes should wait on frames instead.
    void sleep_until_ns(TimeNs deadline_ns) override;
    /// Moves time to t_ns. Returns false and leaves time unchanged if t_ns is
    /// in the past (time is monotonic). O(1).
    bool advance_to(TimeNs t_ns);
    /// Moves time forward by dt_ns. Returns false and leaves time unchanged if
    /// the sum would overflow. O(1).
    bool advance_by(TimeNs dt_ns);

private:
    TimeNs now_ns_;
};

}  // namespace hal::loopback
