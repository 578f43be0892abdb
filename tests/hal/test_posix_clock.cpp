// PosixClock: monotonic reads, and absolute sleeps that never wake early, even
// when signals interrupt them. Only ordering is asserted, never how long.
#include <signal.h>
#include <sys/time.h>

#include <atomic>

#include "hal/linux/posix_clock.hpp"
#include "clock_checks.hpp"

#include "CppUTest/TestHarness.h"

using hal::kNsPerMs;
using hal::TimeNs;
using hal::lnx::PosixClock;

namespace {
std::atomic<int> g_alarms{0};
void on_alarm(int) { g_alarms.fetch_add(1); }
}  // namespace

TEST_GROUP(PosixClock) {
    PosixClock clock;
};

TEST(PosixClock, NeverGoesBackwards) { fleet::test::check_never_goes_backwards(clock); }

TEST(PosixClock, SleepUntilReturnsNotBeforeTheDeadline) {
    const TimeNs deadline = clock.now_ns() + 2 * kNsPerMs;
    clock.sleep_until_ns(deadline);
    CHECK(clock.now_ns() >= deadline);
}

TEST(PosixClock, SleepUntilAPastDeadlineReturns) {
    const TimeNs before = clock.now_ns();
    clock.sleep_until_ns(before - 1);
    clock.sleep_until_ns(0);
    CHECK(clock.now_ns() >= before);
}

TEST(PosixClock, SignalsDoNotCutTheSleepShort) {
    struct sigaction action = {};
    struct sigaction previous = {};
    action.sa_handler = on_alarm;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: the sleep really sees EINTR
    CHECK_EQUAL(0, sigaction(SIGALRM, &action, &previous));
    itimerval every_ms = {};
    every_ms.it_interval.tv_usec = 1000;
    every_ms.it_value.tv_usec = 1000;
    g_alarms = 0;
    CHECK_EQUAL(0, setitimer(ITIMER_REAL, &every_ms, nullptr));

    const TimeNs deadline = clock.now_ns() + 20 * kNsPerMs;
    clock.sleep_until_ns(deadline);
    const TimeNs woke = clock.now_ns();

    itimerval off = {};
    setitimer(ITIMER_REAL, &off, nullptr);
    sigaction(SIGALRM, &previous, nullptr);
    CHECK(g_alarms.load() > 0);  // the sleep was interrupted at least once
    CHECK(woke >= deadline);
}
