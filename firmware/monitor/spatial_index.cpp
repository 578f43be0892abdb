#include "monitor/spatial_index.hpp"

#include <algorithm>

namespace fleet::monitor {

void SlotMask::fill(std::uint16_t n) {
    for (std::uint8_t w = 0; w < kMaskWords; ++w) {
        const std::uint32_t lo = static_cast<std::uint32_t>(w) * 32u;
        word[w] = n >= lo + 32u ? 0xFFFFFFFFu : (n > lo ? (1u << (n - lo)) - 1u : 0u);
    }
}

std::uint16_t SlotMask::count() const {
    std::uint16_t c = 0;
    for (std::uint32_t w : word) {
        for (; w != 0; w &= w - 1u) ++c;
    }
    return c;
}

void KdTree::build(const Location* points, std::uint8_t n) {
    n_ = n > kMaxPerType ? kMaxPerType : n;
    for (std::uint8_t i = 0; i < n_; ++i) pt_[i] = Point{points[i].x_m, points[i].y_m, i};
    build_range(0, n_, 0);
}

// Median split on alternating axes, in place; recursion depth <= log2(kMaxPerType) + 1 = 6.
void KdTree::build_range(std::uint8_t lo, std::uint8_t hi, std::uint8_t axis) {
    if (hi - lo < 2) return;
    const std::uint8_t mid = static_cast<std::uint8_t>((lo + hi) / 2);
    std::nth_element(pt_ + lo, pt_ + mid, pt_ + hi,
                     [axis](const Point& a, const Point& b) { return axis == 0 ? a.x < b.x : a.y < b.y; });
    const std::uint8_t next = static_cast<std::uint8_t>(axis ^ 1u);
    build_range(lo, mid, next);
    build_range(static_cast<std::uint8_t>(mid + 1), hi, next);
}

void KdTree::query(float cx, float cy, float d1_sq, float d2_sq, std::uint8_t slot_offset, SlotMask& out) const {
    struct Range {
        std::uint8_t lo, hi, axis;
    };
    Range stack[2 * 8];  // depth <= 6 levels, one pending sibling per level
    std::uint8_t top = 0;
    if (n_ > 0) stack[top++] = Range{0, n_, 0};
    while (top > 0) {
        const Range r = stack[--top];
        if (r.lo >= r.hi) continue;
        const std::uint8_t mid = static_cast<std::uint8_t>((r.lo + r.hi) / 2);
        const Point& p = pt_[mid];
        if (in_annulus(p.x, p.y, cx, cy, d1_sq, d2_sq)) out.set(static_cast<std::uint16_t>(slot_offset + p.index));
        // Points left of mid have coordinate <= split, right ones >= split. A side is pruned
        // when even its nearest possible point is beyond d2: for q on that side, fl(c - q) is at
        // least fl(c - split) in magnitude (rounding is monotone), so fl(dist^2) >= fl(off^2).
        const float off = r.axis == 0 ? cx - p.x : cy - p.y;
        const bool far = off * off > d2_sq;
        const std::uint8_t next = static_cast<std::uint8_t>(r.axis ^ 1u);
        if (!(far && off > 0.0f)) stack[top++] = Range{r.lo, mid, next};                                 // left side
        if (!(far && off < 0.0f)) stack[top++] = Range{static_cast<std::uint8_t>(mid + 1), r.hi, next};  // right side
    }
}

void SpatialIndex::build(const Snapshot& snap) {
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        const LocType t = static_cast<LocType>(k);
        tree_[k].build(snap.of_type(t), snap.count(t));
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
