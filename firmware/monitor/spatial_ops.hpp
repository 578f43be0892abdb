#pragma once
// Robustness of the spatial operators from their member values (README §1.4, paper §2.2).
#include <cstdint>
#include <limits>

#include "monitor/compiled_spec.hpp"
#include "monitor/order_statistic.hpp"
#include "monitor/sliding_window.hpp"
#include "monitor/ticks.hpp"

namespace fleet::monitor {

/// C^op over the child robustness of the n members (values reordered). Monotone in every
/// value, so applying it to lower and to upper bounds gives bounds.
inline float count_robustness(CountOp op, float param, Cell* values, std::uint16_t n) {
    // A NaN member has no order: the result is NaN (undefined), never a verdict. min and max
    // note it in the same pass (they run over every member each sample); the others check first.
    switch (op) {
        case CountOp::Min: {
            float r = kPosInf;
            bool nan = false;
            for (std::uint16_t i = 0; i < n; ++i) {
                const float v = values[i].f;
                nan = nan || v != v;
                r = v < r ? v : r;
            }
            return nan ? std::numeric_limits<float>::quiet_NaN() : r;
        }
        case CountOp::Max: {
            float r = kNegInf;
            bool nan = false;
            for (std::uint16_t i = 0; i < n; ++i) {
                const float v = values[i].f;
                nan = nan || v != v;
                r = v > r ? v : r;
            }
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
