// The pair pass of InstantEval (README §2.8): a static C^op over a scanned moving domain,
// every (centre, member) pair of the small candidate types tested and evaluated in one pass.
#include <cmath>
#include <limits>

#include "monitor/domain_query.hpp"
#include "monitor/expr_eval.hpp"
#include "monitor/instant_eval.hpp"
#include "monitor/spatial_ops.hpp"

namespace fleet::monitor {
namespace {

// Candidates of a scanned domain: at most kScanMax per type (at least one vector: the firmware
// has no such path but compiles it).
constexpr std::uint16_t kScanCandidates =
    SpatialIndex::kScanMax > 0 ? static_cast<std::uint16_t>(kTypeCount * SpatialIndex::kScanMax) : 4u;

// Bit j of the result: candidate j (j < m, m a multiple of 4, <= 32) is in the annulus, by
// in_annulus's operations; q_out[j] its squared distance from the centre. Four lanes per step
// (GCC vector extensions).
inline std::uint32_t annulus_bits(const float* x, const float* y, std::uint16_t m, float cx, float cy, float d1_sq,
                                  float d2_sq, float* q_out) {
    typedef float V4 __attribute__((vector_size(16)));
    typedef int I4 __attribute__((vector_size(16)));
    const V4 vcx = {cx, cx, cx, cx};
    const V4 vcy = {cy, cy, cy, cy};
    const V4 v1 = {d1_sq, d1_sq, d1_sq, d1_sq};
    const V4 v2 = {d2_sq, d2_sq, d2_sq, d2_sq};
    std::uint32_t hit = 0;
    for (std::uint16_t j = 0; j < m; j = static_cast<std::uint16_t>(j + 4u)) {
        V4 vx, vy;
        __builtin_memcpy(&vx, x + j, sizeof vx);
        __builtin_memcpy(&vy, y + j, sizeof vy);
        const V4 dx = vx - vcx;
        const V4 dy = vy - vcy;
        const V4 q = dx * dx + dy * dy;
        __builtin_memcpy(q_out + j, &q, sizeof q);
        const I4 in = (q >= v1) & (q <= v2);
#if defined(__SSE__)
        const std::uint32_t b = static_cast<std::uint32_t>(__builtin_ia32_movmskps(reinterpret_cast<V4>(in)));
#else
        const std::uint32_t b = static_cast<std::uint32_t>((in[0] & 1) | (in[1] & 2) | (in[2] & 4) | (in[3] & 8));
#endif
        hit |= b << j;
    }
    return hit;
}

// Where a pair pass measures each centre's annulus from and which candidate slot it excludes,
// found once per call when they do not move with the outer variable cv (a fixed point, an
// enclosing variable). Without a distance condition dist() is measured from the outer variable.
struct PairAnchor {
    bool centre_moves;
    float fx = 0.0f, fy = 0.0f;  ///< the fixed centre
    bool except_moves;
    int except_fixed;  ///< the excluded slot when it does not move (-1: none)

    PairAnchor(const Domain& d, std::uint8_t cv, const LocRef* env, const Snapshot& snap, const SlotLayout& layout)
        : centre_moves(d.centre == CentreKind::None || (d.centre == CentreKind::Var && d.centre_var == cv)),
          except_moves(d.except_var == cv),
          except_fixed(d.except_var != kNoVar && !except_moves ? layout.slot_of(env[d.except_var]) : -1) {
        if (!centre_moves) domain_centre(d, env, snap, fx, fy);
    }
    /// The annulus's centre for outer location c.
    void centre(const Location& c, float& cx, float& cy) const {
        cx = centre_moves ? c.x_m : fx;
        cy = centre_moves ? c.y_m : fy;
    }
    /// The excluded candidate slot for outer location (t, i), -1 for none.
    int except(const SlotLayout& layout, LocType t, AgentIndex i) const {
        return except_moves ? layout.slot_of(LocRef{t, i}) : except_fixed;
    }
};

// annulus_bits' word (m <= 32) for each of w centres c[i], without the squares: the same
// tests, so the same bits.
inline void annulus_words(const float* x, const float* y, std::uint16_t m, const Location* c, std::uint32_t w,
                          const PairAnchor& anchor, float d1_sq, float d2_sq, std::uint32_t* words) {
    float q[32];
    for (std::uint32_t i = 0; i < w; ++i) {
        float cx, cy;
        anchor.centre(c[i], cx, cy);
        words[i] = annulus_bits(x, y, m, cx, cy, d1_sq, d2_sq, q);
    }
}

// The least (kMax: the greatest) squared distance from (cx, cy) among candidates j < m (a
// multiple of 4) in the annulus, by in_annulus's operations, four lanes per step; +inf (-inf)
// when there is none. A member's square is +0 or more (never NaN, never -0), so the lanes'
// order does not change the value; a NaN candidate (the padding) is never taken.
// kOneSided: the annulus bounds the squares on one side only (min with d1 = 0, max with
// d2 = +inf, as `within [0, r]`): the extremum of all candidates is then the members' one
// when it meets the other bound, and none is a member otherwise; no select per lane.
template <bool kMax, bool kOneSided>
inline float annulus_extremum(const float* x, const float* y, std::uint32_t m, float cx, float cy, float d1_sq,
                              float d2_sq) {
    typedef float V4 __attribute__((vector_size(16)));
    constexpr float kId = kMax ? kNegInf : kPosInf;
    const V4 vcx = {cx, cx, cx, cx};
    const V4 vcy = {cy, cy, cy, cy};
    const V4 v1 = {d1_sq, d1_sq, d1_sq, d1_sq};
    const V4 v2 = {d2_sq, d2_sq, d2_sq, d2_sq};
    const V4 id = {kId, kId, kId, kId};
    V4 acc = id;
    for (std::uint32_t j = 0; j < m; j += 4u) {
        V4 vx, vy;
        __builtin_memcpy(&vx, x + j, sizeof vx);
        __builtin_memcpy(&vy, y + j, sizeof vy);
        const V4 dx = vx - vcx;
        const V4 dy = vy - vcy;
        const V4 q = dx * dx + dy * dy;
        V4 member = q;
        if constexpr (!kOneSided) member = ((q >= v1) & (q <= v2)) ? q : id;
        acc = kMax ? (member > acc ? member : acc) : (member < acc ? member : acc);
    }
    float r = kId;
    for (int l = 0; l < 4; ++l) r = kMax ? (acc[l] > r ? acc[l] : r) : (acc[l] < r ? acc[l] : r);
    if constexpr (kOneSided) return (kMax ? r >= d1_sq : r <= d2_sq) ? r : kId;
    return r;
}

// annulus_extremum for the operator and the annulus at hand.
inline float nearest_square(bool is_max, const float* x, const float* y, std::uint32_t m, float cx, float cy,
                            float d1_sq, float d2_sq) {
    if (is_max) {
        return d2_sq == kPosInf ? annulus_extremum<true, true>(x, y, m, cx, cy, d1_sq, d2_sq)
                                : annulus_extremum<true, false>(x, y, m, cx, cy, d1_sq, d2_sq);
    }
    return d1_sq <= 0.0f ? annulus_extremum<false, true>(x, y, m, cx, cy, d1_sq, d2_sq)
                         : annulus_extremum<false, false>(x, y, m, cx, cy, d1_sq, d2_sq);
}

// c of every centre of an A^op (its threshold, in the outer environment, eq. (6)) into
// values[slot], runs of the outer layout evaluated in place (eval_expr_span).
inline void centre_thresholds(const CompiledSpec& spec, ExprRef c, const SlotLayout& outer, const Snapshot& snap,
                              const LocRef* env, std::uint8_t cv, Cell* values) {
    SlotIndex at = 0;
    for (std::uint8_t ot = 0; ot < kTypeCount; ++ot) {
        const LocType t = static_cast<LocType>(ot);
        const AgentIndex count = outer.count(t);
        for (AgentIndex i = 0; i < count; i = static_cast<AgentIndex>(i + kSpanBatch)) {
            const std::uint8_t w = static_cast<std::uint8_t>(count - i < kSpanBatch ? count - i : kSpanBatch);
            float v[kSpanBatch];
            eval_expr_span(spec, c, snap, env, cv, snap.of_type(t) + i, w, v);
            for (std::uint8_t j = 0; j < w; ++j) values[at + j].f = v[j];
            at = static_cast<SlotIndex>(at + w);
        }
    }
}

// What each centre of a pair pass folds its members into: the extremum (C^min/C^max,
// A^min/A^max) or the sum and count (A^sum/A^avg), each in the order the general paths add
// their members in, and the expression folded (an A^op's body, a C^op's predicate).
struct InnerFold {
    bool agg;     ///< an A^op (else a C^op)
    AggOp aop;
    bool summed;  ///< A^sum / A^avg
    bool is_max;
    float id;     ///< the extremum's identity
    ExprRef body;

    /// A centre's inner value from its members' extremum `ext` (summed: their sum and count):
    /// the C^op's extremum itself, or the A^op's robustness against its threshold c.
    float finish(const Node& inner, float ext, float sum, std::uint16_t count, float c) const {
        if (!agg) return ext;
        AggregateAcc a;
        a.min = is_max ? kPosInf : ext;
        a.max = is_max ? ext : kNegInf;
        a.sum = sum;
        a.n = count;
        return aggregate_robustness(aop, inner.ge, a, c);
    }
};

inline InnerFold inner_fold(const CompiledSpec& spec, const Node& inner) {
    InnerFold f{};
    f.agg = inner.kind == NodeKind::Aggregate;
    f.aop = static_cast<AggOp>(inner.op);
    f.summed = f.agg && (f.aop == AggOp::Sum || f.aop == AggOp::Avg);
    f.is_max = f.agg ? f.aop == AggOp::Max : static_cast<CountOp>(inner.op) == CountOp::Max;
    f.id = f.is_max ? kNegInf : kPosInf;
    f.body = f.agg ? inner.expr : spec.nodes[inner.child[0]].expr;
    return f;
}

}  // namespace

bool InstantEval::eval_pairs(std::uint16_t n, LocRef* env, const Snapshot& snap, float& out) const {
    const Node& node = spec_->nodes[n];
    const std::uint16_t in = node.child[0];
    const Node& inner = spec_->nodes[in];
    const SlotLayout& outer = layouts_[n];
    const SlotLayout& layout = layouts_[in];
    const Domain& d = inner.domain;
    if (d.centre == CentreKind::None && d.except_var == kNoVar) return eval_product(n, env, snap, out);
    const InnerFold f = inner_fold(*spec_, inner);
    // No distance condition: [0, inf] around the outer location takes every candidate (the
    // snapshot's positions are finite) and gives dist(outer, member) its squares all the same.
    const bool centred = d.centre != CentreKind::None;
    const float d1_sq = centred ? d.d1_m * d.d1_m : 0.0f;
    const float d2_sq = centred ? d.d2_m * d.d2_m : kPosInf;
    const std::uint8_t cv = node.depth;   // the outer variable: one centre per outer slot
    const std::uint8_t mv = inner.depth;  // the member
    // dist(centre, member) is the root of the squared distance the scan tested: the same
    // operations on the same operands (x_c - x_m is -(x_m - x_c) exactly, its square the same).
    const std::uint8_t dist_var = d.centre == CentreKind::Var ? d.centre_var : centred ? kNoVar : cv;
    Cell* const values = scratch_[n];     // per outer slot: c of the A^op, then the inner value

    // Pairs awaiting evaluation; centre[j] = outer slot of pair j (non-decreasing).
    const Location* lc[kExprBatch];
    const Location* lm[kExprBatch];
    float lq[kExprBatch];  // the pair's squared distance, as the scan computed it
    SlotIndex centre[kExprBatch];
    std::uint8_t k = 0;
    SlotIndex cur = 0;  // the outer slot whose members are being accumulated; those before are done
    float r = f.id;
    float sum = 0.0f;
    std::uint16_t count = 0;
    const auto finish_to = [&](SlotIndex upto) {  // completes slots [cur, upto)
        for (; cur < upto; ++cur) {
            values[cur].f = f.finish(inner, r, sum, count, values[cur].f);
            r = f.id;
            sum = 0.0f;
            count = 0;
        }
    };
    // false: a value is NaN. The NaN the general paths return is theirs to compute (A^op's is
    // the sum's): the caller takes them instead, as if this path had not run.
    const auto flush = [&]() -> bool {
        float v[kExprBatch];
        eval_expr_pairs(*spec_, f.body, snap, env, cv, lc, mv, lm, k, v, dist_var, lq);
        unsigned nan = 0;
        for (std::uint8_t j = 0; j < k; ++j) nan |= static_cast<unsigned>(v[j] != v[j]);
        if (nan != 0) return false;
        for (std::uint8_t j = 0; j < k;) {
            const SlotIndex c = centre[j];
            finish_to(c);
            // One centre's run, in registers: only what its operator needs; the run's end is
            // found in the same pass.
            if (f.summed) {
                const std::uint8_t j0 = j;
                float a = sum;
                for (; j < k && centre[j] == c; ++j) a += v[j];
                sum = a;
                count = static_cast<std::uint16_t>(count + (j - j0));
            } else if (f.is_max) {
                float a = r;
                for (; j < k && centre[j] == c; ++j) a = v[j] > a ? v[j] : a;
                r = a;
            } else {
                float a = r;
                for (; j < k && centre[j] == c; ++j) a = v[j] < a ? v[j] : a;
                r = a;
            }
        }
        k = 0;
        return true;
    };

    // The candidates in slot order as columns, padded to whole vectors with NaN (never a member:
    // both comparisons are false), gathered once per call instead of once per centre.
    constexpr std::uint16_t kCand = kScanCandidates;
    float px[kCand];
    float py[kCand];
    const Location* pl[kCand];
    std::uint16_t nc = 0;
    for (std::uint8_t mt = 0; mt < kTypeCount; ++mt) {
        const LocType u = static_cast<LocType>(mt);
        const Location* const base = snap.of_type(u);
        for (AgentIndex j = 0; j < layout.count(u); ++j, ++nc) {
            px[nc] = base[j].x_m;
            py[nc] = base[j].y_m;
            pl[nc] = base + j;
        }
    }
    const std::uint16_t padded = static_cast<std::uint16_t>((nc + 3u) & ~3u);
    for (std::uint16_t j = nc; j < padded; ++j) {
        px[j] = std::numeric_limits<float>::quiet_NaN();
        py[j] = px[j];
    }

    if (f.agg) centre_thresholds(*spec_, inner.expr2, outer, snap, env, cv, values);

    const PairAnchor anchor(d, cv, env, snap, layout);

    // One centre's members queued (false: a value was NaN).
    const auto visit = [&](const Location* c, AgentIndex i, LocType t, SlotIndex slot) -> bool {
        float cx, cy;
        anchor.centre(*c, cx, cy);
        const int except = anchor.except(layout, t, i);
        for (std::uint16_t j0 = 0; j0 < padded; j0 = static_cast<std::uint16_t>(j0 + 32u)) {
            // Up to 32 candidates tested without a branch, four lanes at a time (in_annulus's
            // operations, README §1.4), then only the members visited.
            const std::uint32_t left = static_cast<std::uint32_t>(padded - j0);
            const std::uint16_t m = static_cast<std::uint16_t>(left < 32u ? left : 32u);
            float q[32];
            std::uint32_t h = annulus_bits(px + j0, py + j0, m, cx, cy, d1_sq, d2_sq, q);
            const int e = except - static_cast<int>(j0);
            if (e >= 0 && e < 32) h &= ~(1u << e);
            for (; h != 0; h &= h - 1u) {
                const unsigned b = static_cast<unsigned>(__builtin_ctz(h));
                lc[k] = c;
                lm[k] = pl[j0 + b];
                lq[k] = q[b];
                centre[k] = slot;
                if (++k == kExprBatch && !flush()) return false;
            }
        }
        return true;
    };

    SlotIndex s = 0;
    for (std::uint8_t ot = 0; ot < kTypeCount; ++ot) {
        const LocType t = static_cast<LocType>(ot);
        const Location* const cbase = snap.of_type(t);
        const std::uint32_t ocount = outer.count(t);
        if (padded <= 32u) {
            // One word per centre: the words of a block of centres first, in a loop with no
            // call in it (its vectors stay in registers), then only the centres with a
            // candidate in the annulus visited (a near domain's usual centre has none).
            constexpr std::uint32_t kBlock = 64;
            std::uint32_t words[kBlock];
            for (std::uint32_t i0 = 0; i0 < ocount; i0 += kBlock) {
                const std::uint32_t w = ocount - i0 < kBlock ? ocount - i0 : kBlock;
                annulus_words(px, py, padded, cbase + i0, w, anchor, d1_sq, d2_sq, words);
                for (std::uint32_t b = 0; b < w; ++b) {
                    if (words[b] == 0) continue;
                    const AgentIndex i = static_cast<AgentIndex>(i0 + b);
                    if (!visit(cbase + i, i, t, static_cast<SlotIndex>(s + i))) return false;
                }
            }
        } else {
            for (std::uint32_t i = 0; i < ocount; ++i) {
                if (!visit(cbase + i, static_cast<AgentIndex>(i), t, static_cast<SlotIndex>(s + i))) return false;
            }
        }
        s = static_cast<SlotIndex>(s + ocount);
    }
    if (k > 0 && !flush()) return false;
    finish_to(s);
    out = count_robustness(static_cast<CountOp>(node.op), node.param, values, s);
    return true;
}

// eval_pairs when the inner domain has neither a distance condition nor `except` (phi3 as
// written): every candidate is a member of every centre. Member by member in slot order, the
// body is evaluated over a run of centres where they lie (eval_expr_span, the outer variable
// varying), and each centre combines the value as the queue's runs do: per centre the same
// operations on the same values in the same order, with no pair queued, no test and no
// pointer per lane; one interpreter call per member and run of up to kSpanBatch centres.
bool InstantEval::eval_product(std::uint16_t n, LocRef* env, const Snapshot& snap, float& out) const {
    const Node& node = spec_->nodes[n];
    const Node& inner = spec_->nodes[node.child[0]];
    const SlotLayout& outer = layouts_[n];
    const SlotLayout& layout = layouts_[node.child[0]];
    const InnerFold f = inner_fold(*spec_, inner);
    const std::uint8_t cv = node.depth;
    const std::uint8_t mv = inner.depth;
    Cell* const values = scratch_[n];  // per outer slot: c of the A^op, then the inner value
    if (f.agg) centre_thresholds(*spec_, inner.expr2, outer, snap, env, cv, values);
    const std::uint16_t members = layout.size();  // every candidate, for every centre

    SlotIndex s = 0;
    for (std::uint8_t ot = 0; ot < kTypeCount; ++ot) {
        const LocType t = static_cast<LocType>(ot);
        const Location* const cbase = snap.of_type(t);
        const std::uint32_t ocount = outer.count(t);
        for (std::uint32_t i0 = 0; i0 < ocount; i0 += kSpanBatch) {
            const std::uint8_t w = static_cast<std::uint8_t>(ocount - i0 < kSpanBatch ? ocount - i0 : kSpanBatch);
            float acc[kSpanBatch];  // per centre: the extremum so far, or the sum
            for (std::uint8_t j = 0; j < w; ++j) acc[j] = f.summed ? 0.0f : f.id;
            for (std::uint8_t mt = 0; mt < kTypeCount; ++mt) {
                const LocType u = static_cast<LocType>(mt);
                for (AgentIndex m = 0; m < layout.count(u); ++m) {
                    env[mv] = LocRef{u, m};
                    float v[kSpanBatch];
                    eval_expr_span(*spec_, f.body, snap, env, cv, cbase + i0, w, v);
                    unsigned nan = 0;  // NaN: the general paths answer, as in eval_pairs
                    for (std::uint8_t j = 0; j < w; ++j) nan |= static_cast<unsigned>(v[j] != v[j]);
                    if (nan != 0) return false;
                    if (f.summed) {
                        for (std::uint8_t j = 0; j < w; ++j) acc[j] += v[j];
                    } else if (f.is_max) {
                        for (std::uint8_t j = 0; j < w; ++j) acc[j] = v[j] > acc[j] ? v[j] : acc[j];
                    } else {
                        for (std::uint8_t j = 0; j < w; ++j) acc[j] = v[j] < acc[j] ? v[j] : acc[j];
                    }
                }
            }
            for (std::uint8_t j = 0; j < w; ++j, ++s) {  // as eval_pairs' finish_to
                values[s].f = f.summed ? f.finish(inner, f.id, acc[j], members, values[s].f)
                                       : f.finish(inner, acc[j], 0.0f, 0, values[s].f);
            }
        }
    }
    out = count_robustness(static_cast<CountOp>(node.op), node.param, values, s);
    return true;
}

bool nearest_pairs(const CompiledSpec& spec, const Node& node) {
    const Node& inner = spec.nodes[node.child[0]];
    if (inner.kind != NodeKind::Aggregate) return false;
    const AggOp op = static_cast<AggOp>(inner.op);
    const Domain& d = inner.domain;
    const std::uint8_t dist_var = d.centre == CentreKind::Var ? d.centre_var : d.centre == CentreKind::None ? node.depth : kNoVar;
    const ExprOp& only = spec.ops[inner.expr.begin];
    const std::uint8_t mv = inner.depth;
    return (op == AggOp::Min || op == AggOp::Max) && inner.expr.len == 1 && only.code == ExprCode::Dist &&
           dist_var != kNoVar && ((only.var == dist_var && only.var2 == mv) || (only.var == mv && only.var2 == dist_var));
}

// eval_pairs for an A^min/A^max of dist(centre, member) alone (eq. (12a)'s nearest UAV): each
// member's value is the root of its squared distance, and sqrt is monotone and correctly
// rounded, so the extremum is the root of the squares' extremum: per centre one pass over the
// candidates' columns, no pair queued, no expression evaluated. No member value is NaN (the
// snapshot's positions are finite): nothing for the general paths to take over.
float InstantEval::eval_nearest(std::uint16_t n, LocRef* env, const Snapshot& snap) const {
    const Node& node = spec_->nodes[n];
    const Node& inner = spec_->nodes[node.child[0]];
    const SlotLayout& outer = layouts_[n];
    const SlotLayout& layout = layouts_[node.child[0]];
    const Domain& d = inner.domain;
    const InnerFold f = inner_fold(*spec_, inner);  // an A^min or A^max (nearest_pairs())
    const bool centred = d.centre != CentreKind::None;  // none: [0, inf] around the outer location
    const float d1_sq = centred ? d.d1_m * d.d1_m : 0.0f;
    const float d2_sq = centred ? d.d2_m * d.d2_m : kPosInf;
    const std::uint8_t cv = node.depth;
    Cell* const values = scratch_[n];  // per outer slot: c, then the A^op's robustness

    float px[kScanCandidates];  // the candidates in slot order, padded with NaN as in eval_pairs
    float py[kScanCandidates];
    std::uint16_t nc = 0;
    for (std::uint8_t mt = 0; mt < kTypeCount; ++mt) {
        const LocType u = static_cast<LocType>(mt);
        const Location* const base = snap.of_type(u);
        for (AgentIndex j = 0; j < layout.count(u); ++j, ++nc) {
            px[nc] = base[j].x_m;
            py[nc] = base[j].y_m;
        }
    }
    const std::uint16_t padded = static_cast<std::uint16_t>((nc + 3u) & ~3u);
    for (std::uint16_t j = nc; j < padded; ++j) px[j] = py[j] = std::numeric_limits<float>::quiet_NaN();
    centre_thresholds(*spec_, inner.expr2, outer, snap, env, cv, values);

    const PairAnchor anchor(d, cv, env, snap, layout);

    SlotIndex s = 0;
    for (std::uint8_t ot = 0; ot < kTypeCount; ++ot) {
        const LocType t = static_cast<LocType>(ot);
        const Location* const cbase = snap.of_type(t);
        const AgentIndex ocount = outer.count(t);
        for (AgentIndex i = 0; i < ocount; ++i, ++s) {
            float cx, cy;
            anchor.centre(cbase[i], cx, cy);
            // The excluded candidate is NaN for this centre: never a member, as the padding.
            const int except = anchor.except(layout, t, i);
            const float kept_x = except >= 0 ? px[except] : 0.0f;
            if (except >= 0) px[except] = std::numeric_limits<float>::quiet_NaN();
            const float q = nearest_square(f.is_max, px, py, padded, cx, cy, d1_sq, d2_sq);
            if (except >= 0) px[except] = kept_x;
            const float r = q == f.id ? f.id : std::sqrt(q);  // none: the identity (sqrt(-inf) would be NaN)
            values[s].f = f.finish(inner, r, 0.0f, 0, values[s].f);  // as eval_pairs completes a centre
        }
    }
    return count_robustness(static_cast<CountOp>(node.op), node.param, values, s);
}

}  // namespace fleet::monitor
