#include "hal/linux/tsc_clock.hpp"

#include <ctime>

#include "hal/linux/posix_clock.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
#include <x86intrin.h>
#endif

namespace hal::lnx {

namespace {

TimeNs monotonic_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);  // cannot fail for this clock with a valid pointer
    return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

std::uint64_t counter() {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return 0;
#endif
}

}  // namespace

bool TscClock::available() {
#if defined(__x86_64__)
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (__get_cpuid(0x80000000u, &a, &b, &c, &d) == 0 || a < 0x80000007u) return false;
    if (__get_cpuid(0x80000007u, &a, &b, &c, &d) == 0) return false;
    return (d & (1u << 8)) != 0;  // invariant TSC
#else
    return false;
#endif
}

TscClock::TscClock() : counter_(available()) {
    if (!counter_) return;
    first_ = read_anchor();
    // The second anchor kCalibrateNs later gives the first scale; a counter that did not
    // advance (it cannot, when invariant) leaves the clock on clock_gettime.
    PosixClock().sleep_until_ns(first_.t_ns + kCalibrateNs);
    last_ = read_anchor();
    if (last_.count <= first_.count || last_.t_ns <= first_.t_ns) {
        counter_ = false;
        return;
    }
    ns_per_count_ = static_cast<double>(last_.t_ns - first_.t_ns) / static_cast<double>(last_.count - first_.count);
}

TscClock::Anchor TscClock::read_anchor() const {
    // The narrowest of kAnchorTries brackets: a read preempted between its counter reads (on a
    // loaded machine, milliseconds) would put the anchor that far off.
    Anchor best{0, 0};
    std::uint64_t best_width = 0;
    for (int k = 0; k < kAnchorTries; ++k) {
        const std::uint64_t before = counter();
        const TimeNs t = monotonic_ns();
        const std::uint64_t after = counter();
        ++clock_reads_;
        if (k == 0 || after - before < best_width) {
            best_width = after - before;
            best = Anchor{t, before + (after - before) / 2};
        }
    }
    return best;
}

void TscClock::reanchor() const {
    const Anchor a = read_anchor();
    if (a.count > first_.count && a.t_ns > first_.t_ns) {
        last_ = a;
        ns_per_count_ = static_cast<double>(a.t_ns - first_.t_ns) / static_cast<double>(a.count - first_.count);
    }
    reads_since_anchor_ = 0;
}

TimeNs TscClock::now_ns() const {
    if (!counter_) return monotonic_ns();
    if (++reads_since_anchor_ >= kReanchorReads) reanchor();
    const std::uint64_t c = counter();
    // Signed: a read just before the anchor's midpoint maps a little before it.
    const auto since = static_cast<std::int64_t>(static_cast<double>(static_cast<std::int64_t>(c - last_.count)) * ns_per_count_);
    const auto back = static_cast<TimeNs>(-since);
    TimeNs t = since >= 0 ? last_.t_ns + static_cast<TimeNs>(since) : (last_.t_ns > back ? last_.t_ns - back : 0);
    if (t < last_ns_) t = last_ns_;
    last_ns_ = t;
    return t;
}

void TscClock::sleep_until_ns(TimeNs deadline_ns) { PosixClock().sleep_until_ns(deadline_ns); }

}  // namespace hal::lnx
