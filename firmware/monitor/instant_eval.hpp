#pragma once
// Evaluation of a formula subtree without temporal operators at the current sample (the
// predicates, Boolean connectives and spatial operators of README §1.3-1.4). Recursive over
// the compiled nodes, depth <= kMaxFormulaDepth (checked by the loader). Spatial operators
// take their domain from the spatial index and write their variable into env[depth].
// Cost: O(nodes x members) of the subtree.
#include <cstdint>

#include "monitor/cell.hpp"
#include "monitor/compiled_spec.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"
#include "monitor/spatial_index.hpp"

namespace fleet::monitor {

/// Node n's pair pass may take eval_nearest (README §2.8): its inner operator is an A^min/A^max
/// of dist(c, member) alone, c the domain's centre (the outer variable when it has none).
bool nearest_pairs(const CompiledSpec& spec, const Node& node);

class InstantEval {
public:
    /// layouts[i] and scratch[i] (cells of kind Count nodes, >= their slot count) per node.
    void bind(const CompiledSpec* spec, const SlotLayout* layouts, Cell* const* scratch) {
        spec_ = spec;
        layouts_ = layouts;
        scratch_ = scratch;
    }
    /// Test hook: false takes the general paths only (masks and pointer batches), which the
    /// tests compare the fast ones against bit for bit.
    void set_fast_paths(bool on) { fast_ = on; }
    /// rho of node `n` (no temporal operator below it) with variables env[0..depth).
    float eval(std::uint16_t n, LocRef* env, const Snapshot& snap, const SpatialIndex& index) const;

private:
    /// A static C^op over a scanned moving domain, all (centre, member) pairs in one pass
    /// (README §2.8); false: a member's value was NaN, the general paths decide.
    bool eval_pairs(std::uint16_t n, LocRef* env, const Snapshot& snap, float& out) const;
    /// eval_pairs when the inner domain has no distance condition and no `except`: every
    /// candidate a member of every centre, evaluated member by member over runs of centres.
    bool eval_product(std::uint16_t n, LocRef* env, const Snapshot& snap, float& out) const;
    /// eval_pairs when the inner operator is an A^min/A^max of dist(centre, member) alone
    /// (nearest_pairs()): the squares' extremum per centre, no pair queued.
    float eval_nearest(std::uint16_t n, LocRef* env, const Snapshot& snap) const;

    const CompiledSpec* spec_ = nullptr;
    const SlotLayout* layouts_ = nullptr;
    Cell* const* scratch_ = nullptr;
    bool fast_ = true;
};

}  // namespace fleet::monitor
