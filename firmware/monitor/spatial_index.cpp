#include "monitor/spatial_index.hpp"

#include <algorithm>

namespace fleet::monitor {

void SlotMask::reset(std::uint32_t slots) {
    words = words_for(slots);
    for (std::uint16_t w = 0; w < words; ++w) word[w] = 0u;
    listed = kListed > 0 && words > kListFromWords;
    hits = 0;
}

void SlotMask::fill(std::uint32_t n) {
    listed = false;
    words = words_for(n);
    for (std::uint16_t w = 0; w < words; ++w) {
        const std::uint32_t lo = static_cast<std::uint32_t>(w) * 32u;
        word[w] = n >= lo + 32u ? 0xFFFFFFFFu : (1u << (n - lo)) - 1u;
    }
}

std::uint32_t SlotMask::count() const {
    if (listed) return hits;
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
// below its coordinate on this range's axis. When it does not, the median is selected again
// at this level only and the children are repaired, not rebuilt: the range was nearly
// partitioned, so the selection (median-of-three pivot: the old split) swaps little more than
// the points that crossed it and leaves most of each side, and so most of the children's
// splits, in place. A rebuild of every range below a broken split made a sample of 5000
// moving UAVs cost a full O(n log n) build (the root split breaks almost every sample).
void KdTree::repair_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis) {
    if (hi - lo <= kLeaf) return;
    const AgentIndex mid = static_cast<AgentIndex>((lo + hi) / 2);
    const float split = axis == 0 ? pt_[mid].x : pt_[mid].y;
    bool holds = true;
    for (AgentIndex i = lo; i < hi && holds; ++i) {
        const float c = axis == 0 ? pt_[i].x : pt_[i].y;
        holds = i < mid ? !(c > split) : (i == mid || !(c < split));
    }
    if (!holds && !fix_split(lo, mid, hi, axis)) select_median(lo, mid, hi, axis);
    const std::uint8_t next = static_cast<std::uint8_t>(axis ^ 1u);
    repair_range(lo, mid, next);
    repair_range(static_cast<AgentIndex>(mid + 1), hi, next);
}

// Re-establishes the split at mid after a few points crossed it, moving O(crossers) points
// and leaving the rest of each side where it was (so the children's splits mostly still hold).
// 1. Crossers (left of mid and above the split s, right of it and below) are swapped pairwise.
// 2. If a crossers remain on the left (all > s), the new median is the a-th smallest of
//    U = {s} u left crossers u right side, and U's a + 1 smallest lie among the 2a + 1
//    candidates {s} u left crossers u the a smallest of the right side. Sorting the candidates
//    and writing the a smallest into the crossers' places, the next at mid and the rest into
//    the places of the right side's a smallest gives a valid split: the other left points are
//    <= s <= the new median, the other right points >= every right candidate >= the median
//    (at least a + 1 candidates lie at or below them). Crossers on the right: the mirror image.
// False (nothing moved beyond step 1) when more than kFixMax crossers remain.
bool KdTree::fix_split(AgentIndex lo, AgentIndex mid, AgentIndex hi, std::uint8_t axis) {
    float Point::*const coord = axis == 0 ? &Point::x : &Point::y;  // data, not a branch per access: one code path
    const float split = pt_[mid].*coord;
    AgentIndex i = lo;
    AgentIndex j = static_cast<AgentIndex>(mid + 1);
    for (;;) {
        while (i < mid && !(pt_[i].*coord > split)) ++i;
        while (j < hi && !(pt_[j].*coord < split)) ++j;
        if (i >= mid || j >= hi) break;
        const Point p = pt_[i];
        pt_[i] = pt_[j];
        pt_[j] = p;
        ++i;
        ++j;
    }
    // Crossers remain on one side at most. Mirrored (sign -1) the right side's case is the left
    // side's: a crosser is a point with sign * coordinate > sign * split (negation is exact).
    const bool left = i < mid;
    const float sign = left ? 1.0f : -1.0f;
    const float s_split = sign * split;
    const AgentIndex cross_lo = left ? i : j, cross_hi = left ? mid : hi;
    const AgentIndex other_lo = left ? static_cast<AgentIndex>(mid + 1) : lo, other_hi = left ? hi : mid;
    AgentIndex crosser[kFixMax];
    std::uint8_t a = 0;
    for (AgentIndex k = cross_lo; k < cross_hi; ++k) {
        if (!(sign * (pt_[k].*coord) > s_split)) continue;
        if (a == kFixMax) return false;
        crosser[a++] = k;
    }
    if (a == 0) return true;
    // The a points of the other side nearest to the split (smallest sign * coordinate), nearest first.
    AgentIndex other[kFixMax];
    std::uint8_t m = 0;
    for (AgentIndex k = other_lo; k < other_hi; ++k) {
        const float v = sign * (pt_[k].*coord);
        std::uint8_t at = m;
        while (at > 0 && v < sign * (pt_[other[at - 1]].*coord)) --at;
        if (at >= a) continue;
        if (m < a) ++m;
        for (std::uint8_t q = static_cast<std::uint8_t>(m - 1); q > at; --q) other[q] = other[q - 1];
        other[at] = k;
    }
    // Candidates in increasing coordinate (insertion: at most 2 kFixMax + 1).
    Point cand[2 * kFixMax + 1];
    std::uint8_t c = 0;
    cand[c++] = pt_[mid];
    for (std::uint8_t k = 0; k < a; ++k) cand[c++] = pt_[crosser[k]];
    for (std::uint8_t k = 0; k < m; ++k) cand[c++] = pt_[other[k]];
    for (std::uint8_t k = 1; k < c; ++k) {
        const Point p = cand[k];
        std::uint8_t at = k;
        for (; at > 0 && p.*coord < cand[at - 1].*coord; --at) cand[at] = cand[at - 1];
        cand[at] = p;
    }
    // The lowest candidates go to the places left of mid (the crossers' on the left, the other
    // side's on the right), the next to mid, the rest to the places right of it.
    const AgentIndex* const low_places = left ? crosser : other;
    const AgentIndex* const high_places = left ? other : crosser;
    const std::uint8_t lows = left ? a : m;
    std::uint8_t k = 0;
    for (std::uint8_t q = 0; q < lows; ++q) pt_[low_places[q]] = cand[k++];
    pt_[mid] = cand[k++];
    for (std::uint8_t q = 0; k < c; ++q) pt_[high_places[q]] = cand[k++];
    return true;
}

void KdTree::select_median(AgentIndex lo, AgentIndex mid, AgentIndex hi, std::uint8_t axis) {
    if (axis == 0) {
        std::nth_element(pt_ + lo, pt_ + mid, pt_ + hi, [](const Point& a, const Point& b) { return a.x < b.x; });
    } else {
        std::nth_element(pt_ + lo, pt_ + mid, pt_ + hi, [](const Point& a, const Point& b) { return a.y < b.y; });
    }
}

// Median split on alternating axes, in place, down to buckets of at most kLeaf points;
// recursion depth <= kLevels.
void KdTree::build_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis) {
    if (hi - lo <= kLeaf) return;
    const AgentIndex mid = static_cast<AgentIndex>((lo + hi) / 2);
    select_median(lo, mid, hi, axis);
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
            if constexpr (kBranchFreeBuckets) {
                // Collected without a branch on each test (whether a point of a bucket the
                // domain cuts is a member is a coin toss a branch predictor misses), then set.
                AgentIndex hit[kLeaf];
                std::uint8_t hits = 0;
                for (AgentIndex i = r.lo; i < r.hi; ++i) {
                    hit[hits] = pt_[i].index;
                    hits = static_cast<std::uint8_t>(hits + (in_annulus(pt_[i].x, pt_[i].y, cx, cy, d1_sq, d2_sq) ? 1u : 0u));
                }
                for (std::uint8_t h = 0; h < hits; ++h) out.set(static_cast<std::uint32_t>(slot_offset + hit[h]));
            } else {
                for (AgentIndex i = r.lo; i < r.hi; ++i) {
                    if (in_annulus(pt_[i].x, pt_[i].y, cx, cy, d1_sq, d2_sq))
                        out.set(static_cast<std::uint32_t>(slot_offset + pt_[i].index));
                }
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
        const bool scan = wanted && scans_ && snap.count(t) <= kScanMax;
        scan_[k] = snap.of_type(t);
        scan_n_[k] = scan ? snap.count(t) : AgentIndex{0};
        // A type no domain searches keeps its empty tree: building it again empty is the same tree.
        if (!scan && (wanted || tree_[k].size() != 0)) tree_[k].build(snap.of_type(t), wanted ? snap.count(t) : AgentIndex{0});
    }
}

void SpatialIndex::query(TypeMask types, const SlotLayout& layout, float cx, float cy, float d1_m, float d2_m,
                         SlotMask& out) const {
    const float d1_sq = d1_m * d1_m;
    const float d2_sq = d2_m * d2_m;
    // Only the types in the set (usually one): their bits, not every type.
    for (unsigned bits = static_cast<unsigned>(types) & kAllTypes; bits != 0; bits &= bits - 1u) {
        const std::uint8_t k = static_cast<std::uint8_t>(__builtin_ctz(bits));
        const LocType t = static_cast<LocType>(k);
        if (layout.count(t) == 0) continue;
        if (scan_n_[k] > 0) {
            // Every point in index order, the same membership test (README §1.4): the same set.
            const Location* const p = scan_[k];
            const AgentIndex n = scan_n_[k];
            const std::uint32_t off = layout.offset(t);
            for (AgentIndex i0 = 0; i0 < n; i0 = static_cast<AgentIndex>(i0 + 32u)) {
                const std::uint32_t left = static_cast<std::uint32_t>(n - i0);
                const std::uint32_t m = left < 32u ? left : 32u;
                std::uint32_t hit = 0;
                for (std::uint32_t i = 0; i < m; ++i) {  // in_annulus without its branch
                    const Location& l = p[i0 + i];
                    const float dx = l.x_m - cx;
                    const float dy = l.y_m - cy;
                    const float d = dx * dx + dy * dy;
                    hit |= static_cast<std::uint32_t>((d >= d1_sq) & (d <= d2_sq)) << i;
                }
                const std::uint32_t at = off + i0;
                if (!out.listed) {  // the word(s) at once
                    out.word[at >> 5] |= hit << (at & 31u);
                    if ((at & 31u) != 0 && (hit >> (32u - (at & 31u))) != 0) out.word[(at >> 5) + 1] |= hit >> (32u - (at & 31u));
                    continue;
                }
                for (; hit != 0; hit &= hit - 1u) out.set(at + static_cast<std::uint32_t>(__builtin_ctz(hit)));
            }
            continue;
        }
        tree_[k].query(cx, cy, d1_sq, d2_sq, layout.offset(t), out);
    }
}

}  // namespace fleet::monitor
