#include "monitor/instant_eval.hpp"

#include "monitor/domain_query.hpp"
#include "monitor/expr_eval.hpp"
#include "monitor/spatial_ops.hpp"

namespace fleet::monitor {
namespace {

// Calls f(locations, k) for the members of `m` in slot order, at most kExprBatch at a time.
template <typename F>
void for_each_member_batch(const SlotMask& m, const SlotLayout& layout, const Snapshot& snap, F&& f) {
    const Location* batch[kExprBatch];
    std::uint8_t k = 0;
    for_each_slot(m, [&](SlotIndex s) {
        batch[k++] = &snap.at(layout.at(s));
        if (k == kExprBatch) {
            f(batch, k);
            k = 0;
        }
    });
    if (k > 0) f(batch, k);
}

// Calls f(first, k) for runs of at most kSpanBatch consecutive slots of the whole layout
// (a static domain), each run within one type: consecutive locations in the snapshot.
template <typename F>
void for_each_span(const SlotLayout& layout, const Snapshot& snap, F&& f) {
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        const LocType t = static_cast<LocType>(k);
        const AgentIndex c = layout.count(t);
        const Location* const base = snap.of_type(t);
        for (AgentIndex i = 0; i < c; i = static_cast<AgentIndex>(i + kSpanBatch)) {
            const std::uint8_t n = static_cast<std::uint8_t>(c - i < kSpanBatch ? c - i : kSpanBatch);
            f(base + i, n);
        }
    }
}

// A domain whose members are cheaper to find among all candidates, each run evaluated in
// place, than through a mask: no distance condition (only `except`), or every type of the
// layout small enough that the index scans it anyway (SpatialIndex::kScanMax).
bool scannable(const Domain& d, const SlotLayout& layout) {
    if (d.centre == CentreKind::None) return true;
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        if (layout.count(static_cast<LocType>(k)) > SpatialIndex::kScanMax) return false;
    }
    return true;
}

// Calls emit(v) with the value of expression e for every member of Z_D (README §1.4) in slot
// order: each run of candidates is evaluated in place (eval_expr_span) and its members kept,
// by the same membership rule as domain_members (in_annulus with d1^2, d2^2; `except` removed).
// A non-member's value is computed and dropped: expressions have no side effects.
template <typename F>
void for_each_member_value(const CompiledSpec& spec, ExprRef e, const Domain& d, std::uint8_t var,
                           const SlotLayout& layout, const LocRef* env, const Snapshot& snap, F&& emit) {
    const bool centred = d.centre != CentreKind::None;
    float cx, cy;
    domain_centre(d, env, snap, cx, cy);
    const float d1_sq = d.d1_m * d.d1_m;
    const float d2_sq = d.d2_m * d.d2_m;
    const int except = d.except_var != kNoVar ? layout.slot_of(env[d.except_var]) : -1;
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        const LocType t = static_cast<LocType>(k);
        const AgentIndex c = layout.count(t);
        const Location* const base = snap.of_type(t);
        const int offset = layout.offset(t);
        for (AgentIndex i = 0; i < c; i = static_cast<AgentIndex>(i + kSpanBatch)) {
            const std::uint8_t n = static_cast<std::uint8_t>(c - i < kSpanBatch ? c - i : kSpanBatch);
            bool member[kSpanBatch];
            bool any = false;
            for (std::uint8_t j = 0; j < n; ++j) {
                const Location& l = base[i + j];
                member[j] = (!centred || in_annulus(l.x_m, l.y_m, cx, cy, d1_sq, d2_sq)) && offset + i + j != except;
                any = any || member[j];
            }
            if (!any) continue;  // no member in this run: nothing to evaluate (phi3_near's usual UGV)
            float v[kSpanBatch];
            eval_expr_span(spec, e, snap, env, var, base + i, n, v);
            for (std::uint8_t j = 0; j < n; ++j) {
                if (member[j]) emit(v[j]);
            }
        }
    }
}

// A C^op over a static domain whose body is a spatial operator over small types that the
// index scans anyway (SpatialIndex::kScanMax): an A^op, or a C^min/C^max of a predicate, whose
// domain (typically centred on the outer variable: phi1, phi3_near) is tested candidate by
// candidate for all centres in one pass, the (centre, member) pairs evaluated in batches that
// span centres (eval_expr_pairs). A centre then pays no member set and no interpreter call of
// its own, only its candidates' tests (instant_pairs.cpp). Min/max stream in slot order as the sequential loop of
// extremum() does; the other counting operators need all values at once (they stay general).
bool fused_pairs(const CompiledSpec& spec, const Node& node, const SlotLayout& inner_layout) {
    if (SpatialIndex::kScanMax == 0 || !node.domain.is_static()) return false;
    const Node& inner = spec.nodes[node.child[0]];
    if (inner.kind == NodeKind::Count) {
        const CountOp op = static_cast<CountOp>(inner.op);
        if ((op != CountOp::Min && op != CountOp::Max) || spec.nodes[inner.child[0]].kind != NodeKind::Pred) return false;
    } else if (inner.kind != NodeKind::Aggregate) {
        return false;
    }
    // Every type small enough to scan (the candidates' columns have room for kScanMax per
    // type), whether the domain has a centre or not (phi3 as written: all pairs are members).
    for (std::uint8_t k = 0; k < kTypeCount; ++k) {
        if (inner_layout.count(static_cast<LocType>(k)) > SpatialIndex::kScanMax) return false;
    }
    return true;
}

}  // namespace


float InstantEval::eval(std::uint16_t n, LocRef* env, const Snapshot& snap, const SpatialIndex& index) const {
    const Node& node = spec_->nodes[n];
    switch (node.kind) {
        case NodeKind::True: return kPosInf;
        case NodeKind::False: return kNegInf;
        case NodeKind::Pred: return eval_expr(*spec_, node.expr, snap, env);
        case NodeKind::Not: return -eval(node.child[0], env, snap, index);
        case NodeKind::And: {  // NaN propagates (a comparison would drop it): the caller flags it
            const float a = eval(node.child[0], env, snap, index);
            const float b = eval(node.child[1], env, snap, index);
            return (a != a || b != b) ? a + b : (a < b ? a : b);
        }
        case NodeKind::Or: {
            const float a = eval(node.child[0], env, snap, index);
            const float b = eval(node.child[1], env, snap, index);
            return (a != a || b != b) ? a + b : (a > b ? a : b);
        }
        case NodeKind::Count: {
            const SlotLayout& layout = layouts_[n];
            const Node& child = spec_->nodes[node.child[0]];
            float fused = 0.0f;
            if (fast_ && fused_pairs(*spec_, node, layouts_[node.child[0]])) {
                if (nearest_pairs(*spec_, node)) return eval_nearest(n, env, snap);
                if (eval_pairs(n, env, snap, fused)) return fused;
            }
            if (fast_ && child.kind == NodeKind::Pred && node.domain.is_static()) {
                // Every slot in order: no mask, the members' locations read in place (phi3).
                Cell* values = scratch_[n];
                std::uint16_t count = 0;
                for_each_span(layout, snap, [&](const Location* first, std::uint8_t k) {
                    float v[kSpanBatch];
                    eval_expr_span(*spec_, child.expr, snap, env, node.depth, first, k, v);
                    for (std::uint8_t j = 0; j < k; ++j) values[count + j].f = v[j];
                    count = static_cast<std::uint16_t>(count + k);
                });
                return count_robustness(static_cast<CountOp>(node.op), node.param, values, count);
            }
            if (fast_ && child.kind == NodeKind::Pred && scannable(node.domain, layout)) {
                Cell* values = scratch_[n];
                std::uint16_t count = 0;
                for_each_member_value(*spec_, child.expr, node.domain, node.depth, layout, env, snap,
                                      [&](float v) { values[count++].f = v; });
                return count_robustness(static_cast<CountOp>(node.op), node.param, values, count);
            }
            SlotMask members;
            domain_members(node.domain, layout, env, snap, index, members);
            Cell* values = scratch_[n];
            std::uint16_t count = 0;
            if (child.kind == NodeKind::Pred) {  // the common case: the members' predicate in batches
                for_each_member_batch(members, layout, snap, [&](const Location* const* batch, std::uint8_t k) {
                    float v[kExprBatch];
                    eval_expr_batch(*spec_, child.expr, snap, env, node.depth, batch, k, v, fast_);
                    for (std::uint8_t j = 0; j < k; ++j) values[count + j].f = v[j];
                    count = static_cast<std::uint16_t>(count + k);
                });
            } else {
                for_each_slot(members, [&](SlotIndex s) {
                    env[node.depth] = layout.at(s);
                    values[count++].f = eval(node.child[0], env, snap, index);
                });
            }
            return count_robustness(static_cast<CountOp>(node.op), node.param, values, count);
        }
        case NodeKind::Aggregate: {
            const SlotLayout& layout = layouts_[n];
            if (fast_ && node.domain.is_static()) {
                const float c = eval_expr(*spec_, node.expr2, snap, env);
                AggregateAcc acc;
                for_each_span(layout, snap, [&](const Location* first, std::uint8_t k) {
                    float v[kSpanBatch];
                    eval_expr_span(*spec_, node.expr, snap, env, node.depth, first, k, v);
                    for (std::uint8_t j = 0; j < k; ++j) acc.add(v[j]);
                });
                return aggregate_robustness(static_cast<AggOp>(node.op), node.ge, acc, c);
            }
            if (fast_ && scannable(node.domain, layout)) {
                const float c = eval_expr(*spec_, node.expr2, snap, env);
                AggregateAcc acc;
                for_each_member_value(*spec_, node.expr, node.domain, node.depth, layout, env, snap,
                                      [&](float v) { acc.add(v); });
                return aggregate_robustness(static_cast<AggOp>(node.op), node.ge, acc, c);
            }
            SlotMask members;
            domain_members(node.domain, layout, env, snap, index, members);
            const float c = eval_expr(*spec_, node.expr2, snap, env);  // outer environment
            AggregateAcc acc;
            for_each_member_batch(members, layout, snap, [&](const Location* const* batch, std::uint8_t k) {
                float v[kExprBatch];
                eval_expr_batch(*spec_, node.expr, snap, env, node.depth, batch, k, v, fast_);
                for (std::uint8_t j = 0; j < k; ++j) acc.add(v[j]);  // in slot order: the sum is deterministic
            });
            return aggregate_robustness(static_cast<AggOp>(node.op), node.ge, acc, c);
        }
        default: return kNegInf;  // temporal nodes are streams, never evaluated here
    }
}

}  // namespace fleet::monitor
