#pragma once
// Float -> integer rounding, half away from zero, exact for every float below 2^62.
// (v + 0.5f truncated is not: 0.49999997f + 0.5f rounds up to 1.0f in float.)
#include <cstdint>

namespace fleet::core {

inline std::int64_t round_half_away(float v) {
    const std::int64_t t = static_cast<std::int64_t>(v);  // toward zero
    const float frac = v - static_cast<float>(t);         // exact: both are floats of the same binade or less
    if (frac >= 0.5f) return t + 1;
    if (frac <= -0.5f) return t - 1;
    return t;
}

}  // namespace fleet::core
