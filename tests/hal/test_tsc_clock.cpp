// TscClock: CLOCK_MONOTONIC from the time-stamp counter. It never goes backwards, it stays on
// CLOCK_MONOTONIC (a reading lies between the clock_gettime reads around it, up to a bound far
// above its mapping's error and far below anything a wrong scale would give), it re-anchors
// every kReanchorReads reads, and where the processor has no invariant counter it reads
// clock_gettime. Only ordering and agreement are asserted, never how long anything takes.
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/tsc_clock.hpp"

#include "clock_checks.hpp"

#include "CppUTest/TestHarness.h"

using hal::kNsPerMs;
using hal::TimeNs;
using hal::lnx::PosixClock;
using hal::lnx::TscClock;

TEST_GROUP(TscClock) {
    TscClock clock;
    PosixClock posix;
};

TEST(TscClock, UsesTheCounterExactlyWhereThereIsAnInvariantOne) {
    CHECK_EQUAL(TscClock::available(), clock.uses_counter());
    if (clock.uses_counter()) {
        // Some GHz: between 0.05 and 20 ns per count.
        CHECK(clock.ns_per_count() > 0.05 && clock.ns_per_count() < 20.0);
    }
}

TEST(TscClock, NeverGoesBackwards) { fleet::test::check_never_goes_backwards(clock); }

TEST(TscClock, StaysOnClockMonotonicAndReanchors) {
    // 2 ms: a few reads' brackets under User-Mode Linux (tens of us each) and then some. Reads
    // 0.5 ms apart, so kReanchorReads of them span 128 ms: a scale off by 2 % would be that
    // many ms off before the next anchor.
    constexpr TimeNs kBoundNs = 2 * kNsPerMs;
    constexpr int kReads = 600;
    const std::uint32_t reads_before = clock.clock_reads();
    const TimeNs begin = posix.now_ns();
    for (int i = 0; i < kReads; ++i) {
        const TimeNs before = posix.now_ns();
        const TimeNs t = clock.now_ns();
        const TimeNs after = posix.now_ns();
        CHECK_TEXT(t + kBoundNs >= before && t <= after + kBoundNs, "off CLOCK_MONOTONIC by more than 2 ms");
        posix.sleep_until_ns(after + kNsPerMs / 2);
    }
    CHECK(posix.now_ns() - begin >= kReads * kNsPerMs / 2);  // the readings spanned the sleeps
    if (clock.uses_counter()) {
        // Two re-anchorings at least, each kAnchorTries CLOCK_MONOTONIC reads.
        CHECK(clock.clock_reads() >= reads_before + TscClock::kAnchorTries * (kReads / TscClock::kReanchorReads));
    } else {
        LONGS_EQUAL(reads_before, clock.clock_reads());  // no counter: no anchors either
    }
}

TEST(TscClock, SleepUntilReturnsNotBeforeTheDeadline) {
    const TimeNs deadline = clock.now_ns() + 2 * kNsPerMs;
    clock.sleep_until_ns(deadline);
    CHECK(posix.now_ns() + 2 * kNsPerMs >= deadline);
    CHECK(clock.now_ns() + kNsPerMs >= deadline);
}
