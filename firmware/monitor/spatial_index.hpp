#pragma once
// Spatial index of one sample (paper §3.3: "a spatial indexing structure ... allows
// logarithmic time retrieval of agents within a spatial domain"): a 2-d tree per location
// type, rebuilt every sample in fixed arrays. An annulus query d1 <= |p - c| <= d2 visits
// O(log n + |Z|) nodes for compact domains (O(sqrt n + |Z|) worst case for a 2-d tree) and
// sets the members in a slot bitmask. Membership uses the one bit-exact rule of README §1.4
// (in_annulus), and pruning is conservative under float rounding, so the result equals a
// brute-force scan exactly.
#include <cstdint>

#include "monitor/limits.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"

namespace fleet::monitor {

/// README §1.4: member iff d1^2 <= dx^2 + dy^2 <= d2^2 in single precision (d2 may be +inf).
inline bool in_annulus(float px, float py, float cx, float cy, float d1_sq, float d2_sq) {
    const float dx = px - cx;
    const float dy = py - cy;
    const float s = dx * dx + dy * dy;
    return s >= d1_sq && s <= d2_sq;
}

/// Slot membership bitmask of one binder (bit s = slot s).
struct SlotMask {
    std::uint32_t word[kMaskWords] = {};

    void set(std::uint16_t s) { word[s >> 5] |= 1u << (s & 31u); }
    void clear(std::uint16_t s) { word[s >> 5] &= ~(1u << (s & 31u)); }
    bool test(std::uint16_t s) const { return ((word[s >> 5] >> (s & 31u)) & 1u) != 0; }
    /// Slots [0, n) all set.
    void fill(std::uint16_t n);
    std::uint16_t count() const;
};

/// 2-d tree over the locations of one type (at most kMaxPerType points).
class KdTree {
public:
    /// O(n log n), no allocation. Points are copied.
    void build(const Location* points, std::uint8_t n);
    /// Sets bit (slot_offset + i) of `out` for every point i in the annulus.
    void query(float cx, float cy, float d1_sq, float d2_sq, std::uint8_t slot_offset, SlotMask& out) const;
    std::uint8_t size() const { return n_; }

private:
    void build_range(std::uint8_t lo, std::uint8_t hi, std::uint8_t axis);

    struct Point {
        float x;
        float y;
        std::uint8_t index;  // location index
    };
    Point pt_[kMaxPerType] = {};  // tree order: the median of [lo, hi) sits at (lo + hi) / 2
    std::uint8_t n_ = 0;
};

/// One tree per type, rebuilt by build() every sample.
class SpatialIndex {
public:
    void build(const Snapshot& snap);
    /// Members of the annulus among the types in `layout`, as slots of `layout`, OR-ed into out.
    void query(TypeMask types, const SlotLayout& layout, float cx, float cy, float d1_m, float d2_m, SlotMask& out) const;

private:
    KdTree tree_[kTypeCount];
};

}  // namespace fleet::monitor
