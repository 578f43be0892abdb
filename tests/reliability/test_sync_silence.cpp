// The image's SYNC-silence watchdog (core::SyncSilenceWatchdog, used by
// targets/stm32f446/images/image_loop.hpp) on the host: a silence of N periods is counted once,
// a SYNC re-arms it, SYNCs that keep coming never count.
#include "core/sync_silence.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using fleet::core::SyncSilenceWatchdog;

TEST_GROUP(SyncSilence){};

TEST(SyncSilence, ASilenceOfTenPeriodsIsCountedOnceHoweverLongItLasts) {
    SyncSilenceWatchdog w(10);
    for (int p = 1; p <= 9; ++p) CHECK_FALSE(w.on_period());
    CHECK_FALSE(w.silent());
    CHECK_TRUE(w.on_period());  // the 10th silent period
    CHECK_TRUE(w.silent());
    for (int p = 0; p < 1000; ++p) CHECK_FALSE(w.on_period());
    LONGS_EQUAL(1, w.silences());
}

TEST(SyncSilence, ASyncReArmsItAndSyncsEveryPeriodNeverCount) {
    SyncSilenceWatchdog w(10);
    for (int p = 0; p < 500; ++p) {
        w.on_sync();
        CHECK_FALSE(w.on_period());
        if (p % 3 == 0) CHECK_FALSE(w.on_period());  // a late SYNC: two periods, still fine
    }
    LONGS_EQUAL(0, w.silences());
    for (int p = 0; p < 10; ++p) w.on_period();
    LONGS_EQUAL(1, w.silences());
    w.on_sync();  // the time master is back ...
    CHECK_FALSE(w.silent());
    for (int p = 0; p < 9; ++p) CHECK_FALSE(w.on_period());
    CHECK_TRUE(w.on_period());  // ... and gone again: a second silence
    LONGS_EQUAL(2, w.silences());
}

TEST(SyncSilence, ZeroPeriodsMeansOne) {
    SyncSilenceWatchdog w(0);
    CHECK_TRUE(w.on_period());
    LONGS_EQUAL(1, w.silences());
}
