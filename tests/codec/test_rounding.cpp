// core::round_half_away against an independent reference: std::round in double (half away from
// zero, exact for floats), over the rounding boundaries, the 2^31 switch to the 64-bit path and
// seeded random floats below 2^62.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "core/rounding.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

namespace {
std::int64_t reference(float v) { return static_cast<std::int64_t>(std::round(static_cast<double>(v))); }

void check(float v) {
    const std::int64_t got = fleet::core::round_half_away(v);
    const std::int64_t want = reference(v);
    if (got != want) {
        char msg[96];
        std::snprintf(msg, sizeof msg, "v = %.9g: %lld, want %lld", static_cast<double>(v), static_cast<long long>(got),
                      static_cast<long long>(want));
        FAIL(msg);
    }
}
}  // namespace

TEST_GROUP(Rounding){};

TEST(Rounding, HalvesAndTheirNeighboursRoundAwayFromZero) {
    for (int k = -3000; k <= 3000; ++k) {
        const float half = static_cast<float>(k) + 0.5f;
        check(half);
        check(std::nextafter(half, -1.0e9f));
        check(std::nextafter(half, 1.0e9f));
        check(static_cast<float>(k));
    }
    check(0.49999997f);  // the case v + 0.5f gets wrong
    check(-0.49999997f);
    check(0.0f);
    check(-0.0f);
    check(1.0e-30f);
    check(-1.0e-30f);
}

TEST(Rounding, AroundTheSwitchTo64Bits) {
    const float edges[] = {2147483648.0f, -2147483648.0f, 8388608.5f, 16777216.0f};
    for (float e : edges) {
        float v = e;
        for (int i = 0; i < 64; ++i) v = std::nextafter(v, 0.0f);
        for (int i = 0; i < 128; ++i, v = std::nextafter(v, e > 0.0f ? 1.0e30f : -1.0e30f)) check(v);
    }
}

TEST(Rounding, RandomFloatsBelow2To62) {
    std::mt19937 rng(20261217u);
    for (int i = 0; i < 200000; ++i) {
        const std::uint32_t bits = static_cast<std::uint32_t>(rng());
        float v = 0.0f;
        std::memcpy(&v, &bits, sizeof v);
        if (!std::isfinite(v) || !(std::fabs(v) < 4.6e18f)) continue;
        check(v);
    }
}
