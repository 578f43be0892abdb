#include "coverage/neighbours.hpp"

namespace fleet::coverage {

namespace {
std::int64_t distance2(const LatticePoint& a, const LatticePoint& b) {
    const std::int64_t dx = a.x - b.x, dy = a.y - b.y;
    return dx * dx + dy * dy;
}
}  // namespace

void prepare_neighbours(std::uint8_t self_id, const LatticePoint& self, const Neighbour* heard, std::size_t heard_count,
                        const CoverageParams& params, NeighbourSet& out) {
    out.count = 0;
    out.rejects = NeighbourRejects{};
    const std::int64_t rc = to_lattice(params.comm_radius_m, 0.0f).x;
    std::int64_t dist2[kMaxNeighbours] = {};
    std::uint64_t seen[4] = {};  // IDs taken so far (256 possible): duplicates in O(1)
    const auto take = [&seen](std::uint8_t id) {
        const std::uint64_t bit = 1ull << (id & 63u);
        const bool had = (seen[id >> 6] & bit) != 0u;
        seen[id >> 6] |= bit;
        return had;
    };
    take(self_id);
    for (std::size_t k = 0; k < heard_count; ++k) {
        const Neighbour& h = heard[k];
        if (!position_in_domain(h.x_m, h.y_m)) {
            ++out.rejects.invalid_position;
            continue;
        }
        if (take(h.id)) {
            ++out.rejects.duplicate_id;
            continue;
        }
        const LatticePoint p = to_lattice(h.x_m, h.y_m);
        const std::int64_t d2 = distance2(p, self);
        if (params.mode == NeighbourMode::Range && d2 > rc * rc) {
            ++out.rejects.out_of_range;
            continue;
        }
        std::uint8_t slot = out.count;
        if (out.count == kMaxNeighbours) {
            // Full: replace the farthest if this one is nearer (the nearest bound the cell).
            ++out.rejects.over_capacity;
            std::uint8_t far = 0;
            for (std::uint8_t i = 1; i < out.count; ++i) {
                if (dist2[i] > dist2[far]) far = i;
            }
            if (dist2[far] <= d2) continue;
            slot = far;
        } else {
            ++out.count;
        }
        out.id[slot] = h.id;
        out.pos[slot] = p;
        dist2[slot] = d2;
    }
}

}  // namespace fleet::coverage
