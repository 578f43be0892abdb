#pragma once
// The cell of UAV i as grid rows: V_i ∩ disk(x_i, r_s) ∩ Q (docs/design.md §4), where V_i uses
// the prepared neighbour set. A grid point q belongs to the cell when
//   |q - x_i| <= r_s, and for every neighbour j: |q - x_i|^2 < |q - x_j|^2,
//   or |q - x_i|^2 == |q - x_j|^2 and i < j                    (tie rule)
// evaluated exactly on the lattice (lattice.hpp). Per row the members are one column
// span [lo, hi] (the cell is convex). Only neighbours whose bisector can cut the cell are
// tested per row: a float polygon clip selects them with a safety margin, the per-row
// test is exact. Cost: O(neighbours * polygon) + O(rows * cutting neighbours).
#include <cstddef>
#include <cstdint>

#include "coverage/grid.hpp"
#include "coverage/neighbours.hpp"

namespace fleet::coverage {

template <int N>
struct CellSpans {
    std::int16_t row_first = 0;  ///< rows [row_first, row_last] may hold points; empty when row_last < row_first
    std::int16_t row_last = -1;
    std::int16_t lo[static_cast<std::size_t>(N)] = {};  ///< row r holds columns [lo[r], hi[r]]; none when lo[r] > hi[r]
    std::int16_t hi[static_cast<std::size_t>(N)] = {};
    std::uint32_t points = 0;    ///< grid points in the cell
    std::uint8_t cutting_count = 0;                ///< neighbours tested per row
    std::uint8_t cutting_id[kMaxNeighbours] = {};  ///< their IDs

    bool contains(int r, int c) const {
        return r >= row_first && r <= row_last && c >= lo[r] && c <= hi[r];
    }
};

/// Computes the cell of UAV `self_id` at `self`. r_s is in metres, snapped to the lattice.
template <int N>
void compute_cell(std::uint8_t self_id, const LatticePoint& self, const NeighbourSet& neighbours, float sensing_radius_m,
                  CellSpans<N>& out);

}  // namespace fleet::coverage
