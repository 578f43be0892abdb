#pragma once
// Float -> integer rounding, half away from zero, exact for every float below 2^62.
// (v + 0.5f truncated is not: 0.49999997f + 0.5f rounds up to 1.0f in float.)
#include <cstdint>

namespace fleet::core {

inline std::int64_t round_half_away(float v) {
    // Below 2^31 in magnitude (every CAN field) through 32 bits: one VCVT on the Cortex-M4F,
    // where float <-> int64 are libgcc calls through soft double (~100 instructions a value).
    // Same result: the truncation is the same integer, and it is a float exactly either way.
    if (v > -2147483648.0f && v < 2147483648.0f) {
        const std::int32_t t32 = static_cast<std::int32_t>(v);
        const float frac32 = v - static_cast<float>(t32);
        if (frac32 >= 0.5f) return std::int64_t{t32} + 1;
        if (frac32 <= -0.5f) return std::int64_t{t32} - 1;
        return t32;
    }
    const std::int64_t t = static_cast<std::int64_t>(v);  // toward zero
    const float frac = v - static_cast<float>(t);         // exact: both are floats of the same binade or less
    if (frac >= 0.5f) return t + 1;
    if (frac <= -0.5f) return t - 1;
    return t;
}

}  // namespace fleet::core
