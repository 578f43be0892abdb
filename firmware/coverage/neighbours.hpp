#pragma once
// The neighbour set a UAV's cell is bounded by, prepared from what it heard on the bus:
// invalid positions, its own ID, duplicate IDs and (in Range mode) UAVs beyond r_c are
// dropped and counted; above capacity the nearest kMaxNeighbours are kept.
#include <cstddef>
#include <cstdint>

#include "coverage/coverage_params.hpp"
#include "coverage/lattice.hpp"

namespace fleet::coverage {

constexpr std::size_t kMaxNeighbours = 31;  ///< a fleet of 32 UAVs (the CAN plan's ID stride)

struct Neighbour {
    std::uint8_t id = 0;  ///< UAV index; ties of equidistant points go to the lower index
    float x_m = 0.0f;
    float y_m = 0.0f;
};

/// Why heard UAVs were left out, counted per preparation.
struct NeighbourRejects {
    std::uint16_t invalid_position = 0;  ///< NaN/inf or beyond kMaxAbsPositionM
    std::uint16_t duplicate_id = 0;      ///< same ID twice (or the UAV's own ID)
    std::uint16_t out_of_range = 0;      ///< Range mode: farther than r_c (not an error)
    std::uint16_t over_capacity = 0;     ///< more than kMaxNeighbours valid ones: farthest dropped
};

struct NeighbourSet {
    std::uint8_t count = 0;
    std::uint8_t id[kMaxNeighbours] = {};
    LatticePoint pos[kMaxNeighbours] = {};
    NeighbourRejects rejects;
};

/// Builds the neighbour set of UAV `self_id` at `self`. O(n * kMaxNeighbours) worst case.
void prepare_neighbours(std::uint8_t self_id, const LatticePoint& self, const Neighbour* heard, std::size_t heard_count,
                        const CoverageParams& params, NeighbourSet& out);

}  // namespace fleet::coverage
