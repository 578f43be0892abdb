// The engine's online bounds (README §2.5): for a stream's next output time, an interval that
// contains the value it will have, from what the windows have seen and the children's own
// bounds; the early verdicts and the members' bounds come from them.
#include "monitor/domain_query.hpp"
#include "monitor/engine.hpp"
#include "monitor/engine_detail.hpp"
#include "monitor/sliding_window.hpp"
#include "monitor/spatial_ops.hpp"

namespace fleet::monitor {

using namespace engine_detail;

Interval Engine::value_or_bound(std::uint16_t child, std::uint32_t inst, std::uint32_t t) const {
    const Stream& c = streams_[child];
    if (t < c.next_out) {
        const float v = ring(c, inst, t);
        return Interval{v, v};
    }
    return bound(c, inst);
}

Interval Engine::bound(const Stream& s, std::uint32_t inst) const {
    const std::uint32_t t = s.next_out;
    switch (s.kind) {
        case Kind::Sample: return Interval{kNegInf, kPosInf};
        case Kind::Not: {
            const Interval c = value_or_bound(s.child[0], inst, t);
            return Interval{-c.hi, -c.lo};
        }
        case Kind::And:
        case Kind::Or: {
            const Interval a = value_or_bound(s.child[0], inst, t);
            const Interval b = value_or_bound(s.child[1], inst, t);
            if (s.kind == Kind::And) return Interval{min_f(a.lo, b.lo), min_f(a.hi, b.hi)};
            return Interval{max_f(a.lo, b.lo), max_f(a.hi, b.hi)};
        }
        case Kind::Eventually:
        case Kind::Always: {
            const WindowBoundShape w = window_bound_shape(s, spec_->nodes[s.ast]);
            const Interval c = w.in_window ? value_or_bound(s.child[0], inst, w.q) : Interval{kNegInf, kPosInf};
            return window_bound(s, inst, w, c);
        }
        case Kind::Until: return bound_until(s, inst);
        case Kind::Count: return bound_count(s, inst);
    }
    return Interval{kNegInf, kPosInf};
}

// F/G at its next output time t: the seen part [t + a, next_in) is the deque front; of the
// unseen part [max(t + a, next_in), t + b] only the child's next value q = next_in is bounded
// (its own bounds), nothing is known beyond it.
Engine::WindowBoundShape Engine::window_bound_shape(const Stream& s, const Node& n) const {
    const std::uint32_t t = s.next_out;
    WindowBoundShape w;
    w.q = s.next_in;
    w.in_window = w.q >= t + n.a_ticks && w.q <= t + n.b_ticks;
    w.only = w.in_window && w.q == t + n.b_ticks;
    return w;
}

Interval Engine::window_bound(const Stream& s, std::uint32_t inst, const WindowBoundShape& w, const Interval& c) const {
    const bool is_max = s.kind == Kind::Eventually;
    const float seen = s.running ? arena_.at(s.state_off + inst)->f
                                 : window_seen(arena_.at(s.state_off + inst * s.state_stride), s.window, is_max);
    return window_interval(is_max, w.only, seen, c);
}

Interval Engine::bound_until(const Stream& s, std::uint32_t inst) const {
    const Node& n = spec_->nodes[s.ast];
    const std::uint32_t t = s.next_out;
    const std::uint32_t q = s.next_in;  // first aligned time whose inputs are not consumed
    Cell* st = arena_.at(s.state_off + inst * s.state_stride);
    const UntilWindow w(st, s.window);
    const MonoDeque g(st + UntilWindow::cells(s.window), s.gwindow, false);
    const UntilSummary p = w.empty() ? UntilSummary{} : w.query();  // seen part of [t + a, t + b]
    float g_seen = g.empty() ? kPosInf : g.front();                 // rho1 on [t, t + a) seen
    if (!w.empty()) g_seen = min_f(g_seen, w.oldest_rho1());        // rho1(t + a)
    // rho1's bound at q is asked for once: with a == b both parts need it, and asking twice made
    // a chain of Untils cost 2^depth calls (tests/fuzz/crashes/spec-until-chain-exponential-bounds).
    const bool q_at_a = t + n.a_ticks == q;
    const bool q_at_b = q >= t + n.a_ticks && q == t + n.b_ticks;
    const Interval r1 = q_at_a || q_at_b ? value_or_bound(s.child[0], inst, q) : Interval{kNegInf, kPosInf};
    Interval gi{g_seen, g_seen};
    if (q_at_a) {
        gi = Interval{min_f(g_seen, r1.lo), min_f(g_seen, r1.hi)};
    } else if (t + n.a_ticks > q) {
        gi = Interval{kNegInf, g_seen};
    }
    Interval ri{p.r, max_f(p.r, p.m)};  // R = max(R_P, min(M_P, R_Q)), R_Q unknown
    if (q_at_b) {
        const Interval r2 = value_or_bound(s.child[1], inst, q);
        ri = Interval{max_f(p.r, min_f(p.m, min_f(r1.lo, r2.lo))), max_f(p.r, min_f(p.m, min_f(r1.hi, r2.hi)))};
    }
    return Interval{min_f(gi.lo, ri.lo), min_f(gi.hi, ri.hi)};
}

// value_or_bound(child, first + slot, t) for every member slot of m, into lo[i], hi[i] (i-th
// member): the case analysis on the child (final value, Sample, F/G) is done once for all members,
// not once per member through bound(); a C^op over n agents asks this for n instances every
// sample (phi2, phi4).
namespace {

// for_each_slot, or (slots > 0: m holds exactly slots 0..slots-1) every slot in order without
// reading the mask's bits.
template <typename F>
void for_each_member(const SlotMask& m, std::uint32_t slots, F&& f) {
    if (slots > 0) {
        for (std::uint32_t s = 0; s < slots; ++s) f(static_cast<SlotIndex>(s));
    } else {
        for_each_slot(m, f);
    }
}

}  // namespace

std::uint16_t Engine::member_bounds(std::uint16_t child, std::uint32_t first, std::uint32_t t, const SlotMask& m,
                                    std::uint32_t full, Cell* lo, Cell* hi) const {
    const Stream& c = streams_[child];
    std::uint16_t count = 0;
    if (t < c.next_out) {
        const RingRow row = ring_row(c, t);
        for_each_member(m, full, [&](SlotIndex slot) {
            lo[count].f = hi[count].f = row[first + slot];
            ++count;
        });
        return count;
    }
    if (c.kind == Kind::Sample) {  // its next value is the next sample
        for_each_member(m, full, [&](SlotIndex) {
            lo[count].f = kNegInf;
            hi[count].f = kPosInf;
            ++count;
        });
        return count;
    }
    if (c.kind == Kind::Eventually || c.kind == Kind::Always) {
        const Node& n = spec_->nodes[c.ast];
        const WindowBoundShape w = window_bound_shape(c, n);
        const Stream& cc = streams_[c.child[0]];
        const bool known = w.in_window && w.q < cc.next_out;  // the child's value at q is final
        const bool open = w.in_window && !known && cc.kind == Kind::Sample;
        const RingRow row = known ? ring_row(cc, w.q) : RingRow{nullptr, 0};
        const bool is_max = c.kind == Kind::Eventually;
        Cell* const state = arena_.at(c.state_off);
        if (full > 0 && c.running && (open || !w.in_window)) {
            // Every member's child interval is (-inf, +inf), its seen part contiguous: one
            // plain loop (phi2, phi4 every sample), window_interval spelt out per case.
            // The state and the aux cells are disjoint ranges of the arena (vector lanes).
            const Cell* __restrict const seen = state + first;
            Cell* __restrict const lo_r = lo;
            Cell* __restrict const hi_r = hi;
            // lo = is_max ? max_f(v, -inf) : (w.only ? min_f(v, -inf) : -inf), hi = is_max ?
            // (w.only ? max_f(v, +inf) : +inf) : min_f(v, +inf); one loop per case.
            if (is_max && w.only) {
                for (std::uint32_t i = 0; i < full; ++i) {
                    lo_r[i].f = max_f(seen[i].f, kNegInf);
                    hi_r[i].f = max_f(seen[i].f, kPosInf);
                }
            } else if (is_max) {
                for (std::uint32_t i = 0; i < full; ++i) {
                    lo_r[i].f = max_f(seen[i].f, kNegInf);
                    hi_r[i].f = kPosInf;
                }
            } else if (w.only) {
                for (std::uint32_t i = 0; i < full; ++i) {
                    lo_r[i].f = min_f(seen[i].f, kNegInf);
                    hi_r[i].f = min_f(seen[i].f, kPosInf);
                }
            } else {
                for (std::uint32_t i = 0; i < full; ++i) {
                    lo_r[i].f = kNegInf;
                    hi_r[i].f = min_f(seen[i].f, kPosInf);
                }
            }
            return static_cast<std::uint16_t>(full);
        }
        for_each_member(m, full, [&](SlotIndex slot) {
            const std::uint32_t inst = first + slot;
            Interval ci{kNegInf, kPosInf};
            if (known) {
                ci.lo = ci.hi = row[inst];
            } else if (w.in_window && !open) {
                ci = value_or_bound(c.child[0], inst, w.q);
            }
            const float seen = c.running ? state[inst].f : window_seen(state + inst * c.state_stride, c.window, is_max);
            const Interval b = window_interval(is_max, w.only, seen, ci);
            lo[count].f = b.lo;
            hi[count].f = b.hi;
            ++count;
        });
        return count;
    }
    for_each_member(m, full, [&](SlotIndex slot) {
        const Interval b = value_or_bound(child, first + slot, t);
        lo[count].f = b.lo;
        hi[count].f = b.hi;
        ++count;
    });
    return count;
}

Interval Engine::bound_count(const Stream& s, std::uint32_t inst) const {
    const Node& n = spec_->nodes[s.ast];
    const std::uint32_t t = s.next_out;
    if (samples_ == 0 || t > last_sample_) return Interval{kNegInf, kPosInf};  // Z_D(t) not sampled yet
    const SlotLayout& layout = layouts_[s.ast];
    SlotMask m;
    std::uint32_t full = 0;
    if (!n.domain.is_static()) {
        load_mask(s, layout, inst, t, m);
    } else {
        m.fill(layout.size());
        full = fast_ ? layout.size() : 0u;
    }
    Cell* lo = arena_.at(s.aux_off);
    Cell* hi = lo + layout.size();
    const std::uint16_t count = member_bounds(s.child[0], inst * layout.size(), t, m, full, lo, hi);
    const CountOp op = static_cast<CountOp>(n.op);
    return Interval{count_robustness(op, n.param, lo, count), count_robustness(op, n.param, hi, count)};
}

}  // namespace fleet::monitor
