#pragma once
// Gamma(k, R) of paper §2.2 — the k-th smallest of n values — extended as README §1.4:
// -inf for k < 1, +inf for k > n. Average O(n) (selection), reorders `values` (engine cells
// holding floats).
#include <algorithm>
#include <cstdint>

#include "monitor/cell.hpp"
#include "monitor/sliding_window.hpp"

namespace fleet::monitor {

/// `k` is an integer-valued float (from ceil_tolerant).
inline float order_statistic(Cell* values, std::uint16_t n, float k) {
    if (k < 1.0f) return kNegInf;
    if (k > static_cast<float>(n)) return kPosInf;
    const std::uint16_t i = static_cast<std::uint16_t>(static_cast<std::uint16_t>(k) - 1u);
    std::nth_element(values, values + i, values + n, [](const Cell& a, const Cell& b) { return a.f < b.f; });
    return values[i].f;
}

}  // namespace fleet::monitor
