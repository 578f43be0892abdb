#pragma once
// Checks every real-time hal::Clock must pass (PosixClock, TscClock).
#include "hal/clock.hpp"
#include "hal/time.hpp"

#include "CppUTest/TestHarness.h"

namespace fleet::test {

/// 100 000 reads in a row, each at least the one before, the first after boot.
inline void check_never_goes_backwards(const hal::Clock& clock) {
    hal::TimeNs previous = clock.now_ns();
    CHECK(previous > 0);
    for (int i = 0; i < 100000; ++i) {
        const hal::TimeNs now = clock.now_ns();
        CHECK(now >= previous);
        previous = now;
    }
}

}  // namespace fleet::test
