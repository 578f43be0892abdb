#pragma once
// Brute-force reference of one UAV's coverage cell and its moments, written from the
// definitions and nothing else: double precision, every grid point, every neighbour,
// one exp() per term. Slow on purpose; the firmware's quadrature (firmware/coverage/)
// is checked against it (test_coverage_reference) and benchmarked next to it.
//
// Definitions (Q = [0, 100]^2 m, N cells per side, h = 100 / N):
//  - quadrature points at cell centres q = ((c + 1/2) h, (r + 1/2) h), row r is y,
//    column c is x, weight h^2 each;
//  - lattice: a float position v snaps to L = round_half_away_from_zero(double(v) * 2048);
//    grid centres in lattice units are (2c + 1) * H with H = 100 * 2048 / (2N); r_s and
//    r_c snap the same way (Rs, Rc);
//  - neighbour set: Bus mode every other UAV; Range mode the others with
//    |Xj - Xi|^2 <= Rc^2 (lattice);
//  - q is in the cell of UAV i at Xi when |q - Xi|^2 <= Rs^2 and, for every neighbour j,
//    |q - Xi|^2 < |q - Xj|^2, or equal and id_i < id_j (all in lattice integers);
//  - phi(q) = sum_k 1 / (2 pi sigma_k^2) exp(-|q - s_k|^2 / (2 sigma_k^2))   (eq. 4);
//  - M = sum_{q in cell} 2 beta lambda exp(-lambda |q - x|^2) phi(q) h^2 with x the
//    UAV's float position (not snapped), c = sum(w q) / M, or c = x when M == 0.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coverage/coverage_params.hpp"  // CoverageParams, NeighbourMode (plain data)
#include "coverage/neighbours.hpp"       // Neighbour (plain data)
#include "coverage/signal_set.hpp"       // Signal (plain data)

namespace fleet::coverage::reference {

constexpr double kSideM = 100.0;
constexpr std::int64_t kLatticePerMetre = 2048;

/// round_half_away_from_zero(double(v) * 2048); the product is exact.
std::int64_t snap(float v);
/// Half a grid cell in lattice units, 100 * 2048 / (2 n). Requires 2n to divide 204800.
std::int64_t half_cell_lattice(int cells_per_side);
/// Grid-centre coordinate of row/column `index` in metres, (index + 1/2) * 100 / n.
double centre_m(int cells_per_side, int index);
/// Grid-centre coordinate of row/column `index` in lattice units, (2 index + 1) * H.
std::int64_t centre_lattice(int cells_per_side, int index);
/// phi(x, y) of eq. (4), in double.
double density(const Signal* signals, std::size_t signal_count, double x_m, double y_m);

/// A UAV on the lattice.
struct Site {
    std::uint8_t id = 0;
    std::int64_t x = 0;
    std::int64_t y = 0;
};

/// The question: the cell of UAV `self_id` at (x_m, y_m) on an n x n grid, given the other
/// UAVs (distinct IDs, none equal to self_id, finite positions) and the known signals.
struct ReferenceInput {
    int cells_per_side = 100;
    CoverageParams params;
    std::uint8_t self_id = 0;
    float x_m = 0.0f;
    float y_m = 0.0f;
    const Neighbour* others = nullptr;
    std::size_t other_count = 0;
    const Signal* signals = nullptr;
    std::size_t signal_count = 0;
};

/// The answer, in double. `member` is a row-major n x n bitmap (index r * n + c).
struct ReferenceCell {
    int cells_per_side = 0;
    std::vector<std::uint8_t> member;
    std::vector<Site> neighbours;  ///< the neighbour set the cell was bounded by
    std::uint32_t points = 0;
    double mass = 0.0;
    double centroid_x_m = 0.0;
    double centroid_y_m = 0.0;

    bool contains(int r, int c) const {
        return member[static_cast<std::size_t>(r) * static_cast<std::size_t>(cells_per_side) +
                      static_cast<std::size_t>(c)] != 0;
    }
};

/// The neighbour set of the question (Bus: all others; Range: those within Rc).
std::vector<Site> reference_neighbours(const ReferenceInput& in);
void reference_neighbours(const ReferenceInput& in, std::vector<Site>& out);

/// Per-point membership: lattice point (qx, qy) is in the cell of `self` bounded by
/// `neighbours` with snapped sensing radius rs (lattice units).
bool reference_in_cell(const Site& self, const Site* neighbours, std::size_t neighbour_count, std::int64_t rs,
                       std::int64_t qx, std::int64_t qy);

/// The whole cell: membership of every grid point, point count, mass and centroid.
/// Reuses `out`'s storage (no allocation after the first call at a given grid size).
void reference_cell(const ReferenceInput& in, ReferenceCell& out);
ReferenceCell reference_cell(const ReferenceInput& in);

}  // namespace fleet::coverage::reference
