#include "monitor/spatial_index.hpp"

#include <algorithm>

namespace fleet::monitor {

void SlotMask::reset(std::uint32_t slots) {
    words = words_for(slots);
    for (std::uint16_t w = 0; w < words; ++w) word[w] = 0u;
}

void SlotMask::fill(std::uint32_t n) {
    words = words_for(n);
    for (std::uint16_t w = 0; w < words; ++w) {
        const std::uint32_t lo = static_cast<std::uint32_t>(w) * 32u;
        word[w] = n >= lo + 32u ? 0xFFFFFFFFu : (1u << (n - lo)) - 1u;
    }
}

std::uint32_t SlotMask::count() const {
    std::uint32_t c = 0;
    for (std::uint16_t i = 0; i < words; ++i) {
        for (std::uint32_t w = word[i]; w != 0; w &= w - 1u) ++c;
    }
    return c;
}

void KdTree::build(const Location* points, AgentIndex n) {
    n = n > kMaxPerType ? static_cast<AgentIndex>(kMaxPerType) : n;
    if (n == n_ && n > 0) {
        // Same points, moved: refresh the coordinates in the previous tree order and repair
        // only the ranges whose split no longer holds (agents move little per sample).
        for (AgentIndex i = 0; i < n_; ++i) {
            const Location& l = points[pt_[i].index];
            pt_[i].x = l.x_m;
            pt_[i].y = l.y_m;
        }
        repair_range(0, n_, 0);
        return;
    }
    n_ = n;
    for (AgentIndex i = 0; i < n_; ++i) pt_[i] = Point{points[i].x_m, points[i].y_m, i};
    build_range(0, n_, 0);
}

// The split at mid still holds when no point left of it is above and none right of it is
// below its coordinate on this range's axis; then only the children may need work.
void KdTree::repair_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis) {
    if (hi - lo <= kLeaf) return;
    const AgentIndex mid = static_cast<AgentIndex>((lo + hi) / 2);
    const float split = axis == 0 ? pt_[mid].x : pt_[mid].y;
    bool holds = true;
    for (AgentIndex i = lo; i < hi && holds; ++i) {
        const float c = axis == 0 ? pt_[i].x : pt_[i].y;
        holds = i < mid ? !(c > split) : (i == mid || !(c < split));
    }
    if (!holds) {
        build_range(lo, hi, axis);
        return;
    }
    const std::uint8_t next = static_cast<std::uint8_t>(axis ^ 1u);
    repair_range(lo, mid, next);
    repair_range(static_cast<AgentIndex>(mid + 1), hi, next);
}

// Median split on alternating axes, in place, down to buckets of at most kLeaf points;
// recursion depth <= kLevels.
void KdTree::build_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis) {
    if (hi - lo <= kLeaf) return;
    const AgentIndex mid = static_cast<AgentIndex>((lo + hi) / 2);
    if (axis == 0) {
        std::nth_element(pt_ + lo, pt_ + mid, pt_ + hi, [](const Point& a, const Point& b) { return a.x < b.x; });
    } else {
        std::nth_element(pt_ + lo, pt_ + mid, pt_ + hi, [](const Point& a, const Point& b) { return a.y < b.y; });
    }
    const std::uint8_t next = static_cast<std::uint8_t>(axis ^ 1u);
    build_range(lo, mid, next);
    build_range(static_cast<AgentIndex>(mid + 1), hi, next);
}

void KdTree::query(float cx, float cy, float d1_sq, float d2_sq, SlotIndex slot_offset, SlotMask& out) const {
    struct Range {
        AgentIndex lo, hi;
        std::uint8_t axis;
    };
    // Depth-first, the side of the split that holds c first without a push: only the other side
    // waits on the stack, at most one range per level.
    Range stack[kLevels + 2];
    std::uint8_t top = 0;
    if (n_ == 0) return;
    Range r{0, n_, 0};
    for (;;) {
        if (r.hi - r.lo <= kLeaf) {  // a bucket: test every point
            for (AgentIndex i = r.lo; i < r.hi; ++i) {
                if (in_annulus(pt_[i].x, pt_[i].y, cx, cy, d1_sq, d2_sq))
                    out.set(static_cast<std::uint32_t>(slot_offset + pt_[i].index));
            }
            if (top == 0) return;
            r = stack[--top];
            continue;
        }
        const AgentIndex mid = static_cast<AgentIndex>((r.lo + r.hi) / 2);
        const Point& p = pt_[mid];
        if (in_annulus(p.x, p.y, cx, cy, d1_sq, d2_sq)) out.set(static_cast<std::uint32_t>(slot_offset + p.index));
        // Points left of mid have coordinate <= split, right ones >= split. The side away from c
        // is pruned when even its nearest possible point is beyond d2: for q on that side,
        // fl(c - q) is at least fl(c - split) in magnitude (rounding is monotone), so
        // fl(dist^2) >= fl(off^2).
        const float off = r.axis == 0 ? cx - p.x : cy - p.y;
        const bool far = off * off > d2_sq;
        const std::uint8_t next = static_cast<std::uint8_t>(r.axis ^ 1u);
        const Range left{r.lo, mid, next};
        const Range right{static_cast<AgentIndex>(mid + 1), r.hi, next};
        if (off > 0.0f) {  // c right of the split
            if (!far) stack[top++] = left;
            r = right;
        } else {
            if (!far) stack[top++] = right;
            r = left;
        }
    }
}

void SpatialIndex::build(const Snapshot& snap, TypeMask types) {
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        const LocType t = static_cast<LocType>(k);
        const bool wanted = ((static_cast<unsigned>(types) >> k) & 1u) != 0;
        tree_[k].build(snap.of_type(t), wanted ? snap.count(t) : AgentIndex{0});
    }
}

void SpatialIndex::query(TypeMask types, const SlotLayout& layout, float cx, float cy, float d1_m, float d2_m,
                         SlotMask& out) const {
    const float d1_sq = d1_m * d1_m;
    const float d2_sq = d2_m * d2_m;
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        if (((static_cast<unsigned>(types) >> k) & 1u) == 0) continue;
        const LocType t = static_cast<LocType>(k);
        if (layout.count(t) == 0) continue;
        tree_[k].query(cx, cy, d1_sq, d2_sq, layout.offset(t), out);
    }
}

}  // namespace fleet::monitor
