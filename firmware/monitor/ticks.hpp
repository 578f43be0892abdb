#pragma once
// Seconds to sample ticks (README §1.5): a start rounds up, an end rounds down, and a value
// within 1e-4 (relative, at least absolute) of a sample instant snaps to it first, so
// 100 s at 0.1 s is 1000 ticks although 100.0f / 0.1f is 999.99994.
#include <cmath>
#include <cstdint>

namespace fleet::monitor {

enum class TickRound : std::uint8_t { Up, Down };

/// False when seconds / period is negative, not finite or above max_ticks.
inline bool seconds_to_ticks(float seconds, float period_s, TickRound mode, std::uint32_t max_ticks, std::uint32_t& out) {
    const float q = seconds / period_s;
    if (!(q >= 0.0f) || !(q <= static_cast<float>(max_ticks))) return false;
    const float nearest = std::floor(q + 0.5f);
    const float tol = 1e-4f * (q > 1.0f ? q : 1.0f);
    float ticks;
    if (std::fabs(q - nearest) <= tol) {
        ticks = nearest;
    } else {
        ticks = mode == TickRound::Up ? std::ceil(q) : std::floor(q);
    }
    out = static_cast<std::uint32_t>(ticks);
    return true;
}

/// ceil(x) with the tolerance of README §1.4: x within 1e-5 * max(1, |x|) of an integer is that integer.
inline float ceil_tolerant(float x) {
    const float nearest = std::floor(x + 0.5f);
    const float ax = std::fabs(x);
    const float tol = 1e-5f * (ax > 1.0f ? ax : 1.0f);
    return std::fabs(x - nearest) <= tol ? nearest : std::ceil(x);
}

}  // namespace fleet::monitor
