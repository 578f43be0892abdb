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

/// Slot membership bitmask of one binder (bit s = slot s). Only the words that cover the
/// binder's slots are in use (and touched), so a query costs O(slots / 32) words at most,
/// not O(kMaxSlots / 32).
///
/// Wide builds (more than kListFromWords words) also list the first kListed slots set since
/// reset(): a domain of a few members among thousands of slots (phi1: ~16 UAVs of 5000) is then
/// iterated from its sorted list instead of by scanning every word (for_each_slot).
struct SlotMask {
    static constexpr std::uint16_t kListFromWords = 16;
    static constexpr std::uint16_t kListed = kMaskWords > kListFromWords ? 32 : 0;

    SlotMask() = default;
    /// Empty mask over `slots` slots.
    explicit SlotMask(std::uint32_t slots) { reset(slots); }

    static std::uint16_t words_for(std::uint32_t slots) { return static_cast<std::uint16_t>((slots + 31u) / 32u); }
    /// Empty mask over `slots` slots.
    void reset(std::uint32_t slots);
    /// Slots [0, n) all set; the mask covers n slots.
    void fill(std::uint32_t n);
    void set(std::uint32_t s) {
        const std::uint32_t bit = 1u << (s & 31u);
        if constexpr (kListed > 0) {
            if ((word[s >> 5] & bit) == 0 && listed) {
                if (hits < kListed) {
                    hit[hits++] = static_cast<SlotIndex>(s);
                } else {
                    listed = false;
                }
            }
        }
        word[s >> 5] |= bit;
    }
    void clear(std::uint32_t s) {
        word[s >> 5] &= ~(1u << (s & 31u));
        listed = false;
    }
    bool test(std::uint32_t s) const { return ((word[s >> 5] >> (s & 31u)) & 1u) != 0; }
    std::uint32_t count() const;
    /// The words were written directly (a recorded mask): no list.
    void unlist() { listed = false; }

    std::uint16_t words = 0;        ///< words in use: [0, words)
    std::uint32_t word[kMaskWords];  ///< only [0, words) is meaningful
    bool listed = false;            ///< hit[0, hits) are exactly the set slots (in the order set)
    std::uint16_t hits = 0;
    SlotIndex hit[kListed > 0 ? kListed : 1];
};

/// 2-d tree over the locations of one type (at most kMaxPerType points).
class KdTree {
public:
    /// O(n log n), no allocation. Points are copied. With the same n as the last build the
    /// previous order is reused: every split is checked (O(n) per level) and a broken one is
    /// selected again at its level, its children repaired in turn.
    void build(const Location* points, AgentIndex n);
    /// Sets bit (slot_offset + i) of `out` for every point i in the annulus.
    void query(float cx, float cy, float d1_sq, float d2_sq, SlotIndex slot_offset, SlotMask& out) const;
    AgentIndex size() const { return n_; }

    /// Ranges of at most kLeaf points are not split further but scanned (fewer levels to
    /// build and to walk; a scan of 8 points costs about what one more level would).
    static constexpr AgentIndex kLeaf = 8;
    /// Wide host builds test a bucket's points without a branch per point (bench_monitor,
    /// phi1 at 10 000 agents: 7 % faster on x86-64); the Cortex-M4 has no branch predictor to
    /// miss, and there the branch-free form costs more instructions (phi1-phi4 +460 per step).
    static constexpr bool kBranchFreeBuckets = kMaxSlots > 255;
    /// Levels of a tree of kMaxPerType points: ceil(log2(kMaxPerType + 1)).
    static constexpr std::uint8_t kLevels = [] {
        std::uint8_t l = 0;
        while ((std::uint64_t{1} << l) < std::uint64_t{kMaxPerType} + 1u) ++l;
        return l;
    }();

private:
    void build_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis);
    void repair_range(AgentIndex lo, AgentIndex hi, std::uint8_t axis);
    /// Repairs a broken split by moving the few points that crossed it (false: more than kFixMax).
    bool fix_split(AgentIndex lo, AgentIndex mid, AgentIndex hi, std::uint8_t axis);
    static constexpr std::uint8_t kFixMax = 6;
    /// Puts the median of [lo, hi) on `axis` at mid, smaller-or-equal ones before it.
    void select_median(AgentIndex lo, AgentIndex mid, AgentIndex hi, std::uint8_t axis);

    struct Point {
        float x;
        float y;
        AgentIndex index;  // location index
    };
    Point pt_[kMaxPerType] = {};  // tree order: the median of [lo, hi) sits at (lo + hi) / 2
    AgentIndex n_ = 0;
};

/// One tree per type, rebuilt by build() every sample.
class SpatialIndex {
public:
    /// Types of at most this many locations are not indexed but scanned in place by query():
    /// in wide host builds a scan of 64 points (one branch-free compare each) costs less than
    /// repairing a tree and walking it (bench_monitor phi1 at 100 agents: 50 UAVs, 8 queries).
    /// The firmware keeps its trees (its budgets were measured with them).
    static constexpr AgentIndex kScanMax = kMaxSlots > 255 ? 64 : 0;

    /// Rebuilds the trees of the types in `types` (the others are left empty). The snapshot
    /// must outlive the queries that follow (a scanned type reads its locations in place).
    void build(const Snapshot& snap, TypeMask types = kAllTypes);
    /// Members of the annulus among the types in `layout`, as slots of `layout`, OR-ed into out.
    void query(TypeMask types, const SlotLayout& layout, float cx, float cy, float d1_m, float d2_m, SlotMask& out) const;
    /// Test hook: false indexes every type (no scans), as the general path.
    void set_scans(bool on) { scans_ = on; }

private:
    KdTree tree_[kTypeCount];
    const Location* scan_[kTypeCount] = {};  ///< a scanned type's locations (scan_n_ > 0)
    AgentIndex scan_n_[kTypeCount] = {};
    bool scans_ = true;
};

}  // namespace fleet::monitor
