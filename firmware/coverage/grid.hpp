#pragma once
// The quadrature grid over Q = [0, side]^2: kCells x kCells square cells, one quadrature
// point at each cell centre q = ((c + 1/2) h, (r + 1/2) h). Row r is y, column c is x.
#include <cstdint>

#include "coverage/lattice.hpp"

namespace fleet::coverage {

constexpr float kDomainSideM = 100.0f;  ///< Q = [0, 100] m x [0, 100] m (paper §4)

template <int CellsPerSide>
struct Grid {
    static_assert(CellsPerSide >= 2 && CellsPerSide <= 1024, "grid size");
    static constexpr int kCells = CellsPerSide;
    static constexpr float kCellM = kDomainSideM / static_cast<float>(CellsPerSide);
    static constexpr float kCellAreaM2 = kCellM * kCellM;
    /// Half a cell in lattice units; cell centres are odd multiples of it.
    static constexpr std::int64_t kHalfCellLattice = (static_cast<std::int64_t>(kDomainSideM) * kLatticePerM) /
                                                     (2 * CellsPerSide);
    static_assert(kHalfCellLattice * 2 * CellsPerSide == static_cast<std::int64_t>(kDomainSideM) * kLatticePerM,
                  "cell centres must be lattice points");

    static constexpr float centre_m(int index) { return (static_cast<float>(index) + 0.5f) * kCellM; }
    static constexpr std::int64_t centre_lattice(int index) { return (2 * index + 1) * kHalfCellLattice; }
};

using Grid1m = Grid<100>;
using Grid05m = Grid<200>;

}  // namespace fleet::coverage
