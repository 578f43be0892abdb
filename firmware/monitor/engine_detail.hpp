#pragma once
// Small helpers shared by the engine's translation units (engine.cpp: planning, evaluation,
// closing, members; engine_bounds.cpp: the online bounds). Internal to firmware/monitor.
#include <cstdint>

#include "monitor/engine.hpp"
#include "monitor/sliding_window.hpp"

namespace fleet::monitor::engine_detail {

inline constexpr std::uint32_t kForever = 0xFFFFFFFFu;

inline std::uint32_t sat_add(std::uint32_t a, std::uint32_t b) { return a > kForever - b ? kForever : a + b; }
inline std::uint32_t min_u(std::uint32_t a, std::uint32_t b) { return a < b ? a : b; }
inline std::uint32_t max_u(std::uint32_t a, std::uint32_t b) { return a > b ? a : b; }
inline float min_f(float a, float b) { return a < b ? a : b; }
inline float max_f(float a, float b) { return a > b ? a : b; }

// F (max) / G (min) at its next output time from the seen part's extremum and the child's
// interval at the next unseen time q (README §2.5); `only`: q is the last unseen time.
inline Interval window_interval(bool is_max, bool only, float seen, const Interval& c) {
    if (is_max) return Interval{max_f(seen, c.lo), only ? max_f(seen, c.hi) : kPosInf};
    return Interval{only ? min_f(seen, c.lo) : kNegInf, min_f(seen, c.hi)};
}

// The deque front, or the identity of sup/inf when nothing was seen.
inline float window_seen(Cell* state, std::uint32_t window, bool is_max) {
    const MonoDeque dq(state, window, is_max);
    return dq.empty() ? (is_max ? kNegInf : kPosInf) : dq.front();
}

// The running extremum of F (kMax) / G over n instances: acc[i] = v[i] when it dominates, by
// MonoDeque::push's comparison (acc <= v for F, acc >= v for G). GCC 12 does not vectorise a
// read-modify-write of a union member ("no vectype"), so wide host builds load four cells at
// a time as a vector (the same compare and select per lane); the firmware keeps the loop.
template <bool kMax>
inline void running_update(Cell* __restrict acc, const Cell* __restrict v, std::uint32_t n) {
    std::uint32_t i = 0;
    if constexpr (kMaxSlots > 255) {
        typedef float V4 __attribute__((vector_size(16)));
        for (; i + 4u <= n; i += 4u) {
            V4 a, x;
            __builtin_memcpy(&a, acc + i, sizeof a);
            __builtin_memcpy(&x, v + i, sizeof x);
            a = kMax ? (a <= x ? x : a) : (a >= x ? x : a);
            __builtin_memcpy(acc + i, &a, sizeof a);
        }
    }
    for (; i < n; ++i) {
        const float a = acc[i].f, x = v[i].f;
        acc[i].f = kMax ? (a <= x ? x : a) : (a >= x ? x : a);
    }
}

inline std::uint32_t cells_for(std::uint64_t n) { return n > 0x7FFFFFFFull ? 0x7FFFFFFFu : static_cast<std::uint32_t>(n); }

// Cells of one recorded member mask: only the words that cover the layout's slots.
inline std::uint32_t mask_words(const SlotLayout& layout) { return SlotMask::words_for(layout.size()); }

}  // namespace fleet::monitor::engine_detail
