#pragma once
// Robustness of the spatial operators from their member values (README §1.4, paper §2.2).
#include <cstdint>
#include <limits>

#include "monitor/compiled_spec.hpp"
#include "monitor/limits.hpp"
#include "monitor/order_statistic.hpp"
#include "monitor/sliding_window.hpp"
#include "monitor/ticks.hpp"

namespace fleet::monitor {

/// min (kMax false) or max of values[0, n) as the sequential loop r = v < r ? v : r computes it;
/// wide builds run it in vector lanes (no chain of dependent compares). Without NaN the
/// extremum is unique but for the sign of a zero, so only a zero result, whose sign depends on
/// the order, is taken again sequentially. nan: some value is NaN.
template <bool kMax>
inline float extremum(const Cell* values, std::uint16_t n, bool& nan) {
    constexpr float kId = kMax ? kNegInf : kPosInf;
    float r = kId;
    unsigned bad = 0;
    std::uint16_t i = 0;
    if (kMaxSlots > 255 && n >= 8u) {
        // Wide host builds: two vectors of four lanes (GCC vector extensions; the compare-select
        // is minps/maxps). The firmware keeps the one loop (no SIMD on the Cortex-M4F), and so
        // do a few values (a near domain's 0 or 1 members: no vector set-up to pay).
        typedef float V4 __attribute__((vector_size(16)));
        typedef int I4 __attribute__((vector_size(16)));
        V4 a0 = {kId, kId, kId, kId}, a1 = a0;
        I4 b0 = {0, 0, 0, 0};
        for (; i + 8u <= n; i = static_cast<std::uint16_t>(i + 8u)) {
            V4 v0, v1;
            __builtin_memcpy(&v0, values + i, sizeof v0);
            __builtin_memcpy(&v1, values + i + 4, sizeof v1);
            b0 |= (v0 != v0) | (v1 != v1);
            if constexpr (kMax) {
                a0 = v0 > a0 ? v0 : a0;
                a1 = v1 > a1 ? v1 : a1;
            } else {
                a0 = v0 < a0 ? v0 : a0;
                a1 = v1 < a1 ? v1 : a1;
            }
        }
        // Lanes combined in any order: the value is the same but for a zero's sign (below).
        if constexpr (kMax) {
            a0 = a1 > a0 ? a1 : a0;
        } else {
            a0 = a1 < a0 ? a1 : a0;
        }
        for (int l = 0; l < 4; ++l) {
            bad |= static_cast<unsigned>(b0[l] != 0);
            r = kMax ? (a0[l] > r ? a0[l] : r) : (a0[l] < r ? a0[l] : r);
        }
    }
    for (; i < n; ++i) {
        const float v = values[i].f;
        bad |= static_cast<unsigned>(v != v);
        r = kMax ? (v > r ? v : r) : (v < r ? v : r);
    }
    nan = bad != 0;
    if (kMaxSlots > 255 && n >= 8u && r == 0.0f && !nan) {  // lanes reorder: the sign of a zero is the first zero's
        r = kId;
        for (std::uint16_t j = 0; j < n; ++j) {
            const float v = values[j].f;
            r = kMax ? (v > r ? v : r) : (v < r ? v : r);
        }
    }
    return r;
}

/// C^op over the child robustness of the n members (values reordered). Monotone in every
/// value, so applying it to lower and to upper bounds gives bounds.
inline float count_robustness(CountOp op, float param, Cell* values, std::uint16_t n) {
    // A NaN member has no order: the result is NaN (undefined), never a verdict. min and max
    // note it in the same pass (they run over every member each sample); the others check first.
    switch (op) {
        case CountOp::Min: {
            bool nan = false;
            const float r = extremum<false>(values, n, nan);
            return nan ? std::numeric_limits<float>::quiet_NaN() : r;
        }
        case CountOp::Max: {
            bool nan = false;
            const float r = extremum<true>(values, n, nan);
            return nan ? std::numeric_limits<float>::quiet_NaN() : r;
        }
        default: break;
    }
    for (std::uint16_t i = 0; i < n; ++i) {
        if (values[i].f != values[i].f) return values[i].f;
    }
    switch (op) {
        case CountOp::Min:
        case CountOp::Max: break;  // above
        case CountOp::Sum: return order_statistic(values, n, ceil_tolerant(param));
        case CountOp::Avg: return order_statistic(values, n, ceil_tolerant(param * static_cast<float>(n)));
        case CountOp::AtLeast:
            return order_statistic(values, n, static_cast<float>(n) - ceil_tolerant(param) + 1.0f);
    }
    return kNegInf;
}

/// Running aggregate of the values of an A^op_D y ~ c.
struct AggregateAcc {
    float min = kPosInf;
    float max = kNegInf;
    float sum = 0.0f;
    std::uint16_t n = 0;
    bool nan = false;  ///< some value was NaN: the aggregate is undefined

    void add(float v) {
        if (v != v) nan = true;
        min = v < min ? v : min;
        max = v > max ? v : max;
        sum += v;
        ++n;
    }
};

/// rho(A^op y >= c) = op - c, (sum - c)/n for sum; `<=` mirrors; sum/avg of nothing is -inf.
inline float aggregate_robustness(AggOp op, bool ge, const AggregateAcc& a, float c) {
    if (a.nan) return a.sum;  // NaN: the sum carries it
    if (c != c) return c;
    float v = 0.0f;
    switch (op) {
        case AggOp::Min: v = a.min; break;
        case AggOp::Max: v = a.max; break;
        case AggOp::Sum:
        case AggOp::Avg: {
            if (a.n == 0) return kNegInf;
            const float n = static_cast<float>(a.n);
            if (op == AggOp::Sum) return (ge ? a.sum - c : c - a.sum) / n;
            v = a.sum / n;
            break;
        }
    }
    return ge ? v - c : c - v;
}

}  // namespace fleet::monitor
