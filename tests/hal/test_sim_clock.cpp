// SimClock: time moves only when told, never backwards.
#include "hal/loopback/sim_clock.hpp"

#include "CppUTest/TestHarness.h"

using hal::loopback::SimClock;

TEST_GROUP(SimClock){};

TEST(SimClock, StartsWhereToldAndStaysThereUntilAdvanced) {
    SimClock clock(500);
    CHECK_EQUAL(500u, clock.now_ns());
    CHECK_EQUAL(500u, clock.now_ns());
}

TEST(SimClock, AdvanceToAndByMoveForward) {
    SimClock clock;
    CHECK(clock.advance_to(1000));
    CHECK_EQUAL(1000u, clock.now_ns());
    CHECK(clock.advance_by(250));
    CHECK_EQUAL(1250u, clock.now_ns());
}

TEST(SimClock, RefusesToGoBackwards) {
    SimClock clock(1000);
    CHECK_FALSE(clock.advance_to(999));
    CHECK_EQUAL(1000u, clock.now_ns());
    CHECK_FALSE(clock.advance_by(~hal::TimeNs{0}));  // would wrap
    CHECK_EQUAL(1000u, clock.now_ns());
}

TEST(SimClock, SleepUntilJumpsToLaterDeadlinesOnly) {
    SimClock clock(1000);
    clock.sleep_until_ns(5000);
    CHECK_EQUAL(5000u, clock.now_ns());
    clock.sleep_until_ns(10);  // already past: returns at once, time unchanged
    CHECK_EQUAL(5000u, clock.now_ns());
}
