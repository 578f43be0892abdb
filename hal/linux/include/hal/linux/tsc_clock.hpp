#pragma once
// TscClock: CLOCK_MONOTONIC read from the processor's time-stamp counter, for hosts where
// clock_gettime is a system call. Under User-Mode Linux (how the missions get a vcan0 on a
// kernel without CAN) each clock_gettime costs about 65 us and the 41 processes' calls are
// served one at a time, so a lockstep tick's clock reads alone took several ms; on a normal
// kernel clock_gettime is a vDSO read of ~20 ns and this clock brings nothing.
//
// The counter c maps onto CLOCK_MONOTONIC as t = t_a + (c - c_a) * ns_per_count, anchored on
// a CLOCK_MONOTONIC read bracketed by two counter reads (its time is their midpoint; the
// narrowest of three such brackets). The scale
// comes from a second anchor kCalibrateNs after the first, and from then on from the first
// anchor and the latest: every kReanchorReads reads the clock is read once more and the mapping
// re-anchored there, so it follows CLOCK_MONOTONIC to within one read's bracket (tens of us
// under User-Mode Linux) plus the drift since the last anchor. Never goes backwards.
//
// Needs an invariant counter (x86-64, CPUID 0x80000007 EDX bit 8: constant rate, running in
// every C-state, the same on every core); available() says whether this host has one. Elsewhere
// (or without one) the clock reads CLOCK_MONOTONIC itself, so it is always correct to use.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/time.hpp"

namespace hal::lnx {

class TscClock final : public hal::Clock {
public:
    static constexpr TimeNs kCalibrateNs = 20 * kNsPerMs;
    static constexpr std::uint32_t kReanchorReads = 256;
    static constexpr int kAnchorTries = 3;  ///< clock reads per anchor (the narrowest bracket counts)

    /// True when the processor has an invariant time-stamp counter.
    static bool available();

    /// Calibrates when the counter is available: two anchors kCalibrateNs apart (one sleep).
    TscClock();

    /// CLOCK_MONOTONIC in ns, from the counter (or from clock_gettime where there is none).
    TimeNs now_ns() const override;
    /// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), resumed after signals (the deadline is
    /// on the same timeline).
    void sleep_until_ns(TimeNs deadline_ns) override;

    /// Whether reads come from the counter.
    bool uses_counter() const { return counter_; }
    /// The current scale, ns per count (0 when the counter is not used).
    double ns_per_count() const { return ns_per_count_; }
    /// CLOCK_MONOTONIC reads made since construction (the anchors).
    std::uint32_t clock_reads() const { return clock_reads_; }

private:
    struct Anchor {
        TimeNs t_ns;
        std::uint64_t count;
    };
    Anchor read_anchor() const;
    void reanchor() const;

    bool counter_ = false;
    Anchor first_{0, 0};
    mutable Anchor last_{0, 0};
    mutable double ns_per_count_ = 0.0;
    mutable std::uint32_t reads_since_anchor_ = 0;
    mutable std::uint32_t clock_reads_ = 0;
    mutable TimeNs last_ns_ = 0;  ///< the last value returned (the clock never goes back)
};

}  // namespace hal::lnx
