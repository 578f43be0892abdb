#pragma once
// Monotonic time for every HAL seam. Nanoseconds since an arbitrary epoch
// (boot on the target, CLOCK_MONOTONIC on Linux, 0 at start for simulated time).
#include <cstdint>

namespace hal {

using TimeNs = std::uint64_t;

constexpr TimeNs kNsPerUs = 1000u;
constexpr TimeNs kNsPerMs = 1000u * kNsPerUs;
constexpr TimeNs kNsPerS = 1000u * kNsPerMs;

}  // namespace hal
