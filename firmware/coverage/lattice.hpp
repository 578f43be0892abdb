#pragma once
// Exact geometry for cell membership. Positions are snapped to a lattice of 1/2048 m
// (0.49 mm, finer than the bus's 2 mm) and grid-point centres are lattice points, so
// "is q nearer to x_i than to x_j" is decided in 64-bit integers, exactly, on the host
// and on the target alike. Tie rule: a grid point equidistant from two UAVs belongs to
// the lower UAV index. Cost of every predicate: a few integer multiply-adds.
#include <cstdint>

#include "core/rounding.hpp"

namespace fleet::coverage {

constexpr std::int64_t kLatticePerM = 2048;
/// Positions beyond this (|x| or |y|) are rejected as out of domain: keeps every
/// product below in int64 range with a wide margin.
constexpr float kMaxAbsPositionM = 1000.0f;

struct LatticePoint {
    std::int64_t x = 0;
    std::int64_t y = 0;
};

/// Snaps a position (metres) to the lattice, round half away from zero. Requires a finite
/// position with |x|, |y| <= kMaxAbsPositionM (callers check position_in_domain first).
inline LatticePoint to_lattice(float x_m, float y_m) {
    LatticePoint p;  // x 2048 is exact in float; the rounding is exact too
    p.x = core::round_half_away(x_m * static_cast<float>(kLatticePerM));
    p.y = core::round_half_away(y_m * static_cast<float>(kLatticePerM));
    return p;
}

/// Finite and within kMaxAbsPositionM on both axes.
inline bool position_in_domain(float x_m, float y_m) {
    return x_m == x_m && y_m == y_m && x_m >= -kMaxAbsPositionM && x_m <= kMaxAbsPositionM &&
           y_m >= -kMaxAbsPositionM && y_m <= kMaxAbsPositionM;
}

inline std::int64_t squared_norm(const LatticePoint& p) { return p.x * p.x + p.y * p.y; }

}  // namespace fleet::coverage
