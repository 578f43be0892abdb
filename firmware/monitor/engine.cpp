// Online engine: a plan of stream nodes (README §2.2), evaluated tick by tick in post-order.
//
// A stream node at tick k emits rho for time t = k - d (d its horizon) for each of its
// instances (one per tuple of locations bound by the spatial operators above it). A child
// keeps its last ring_len outputs so a parent with a longer delay reads them aligned.
// Subtrees without temporal operators are not streams: a Sample node evaluates them at the
// current sample (instant_eval.hpp).
#include "monitor/engine.hpp"

#include "monitor/domain_query.hpp"
#include "monitor/engine_detail.hpp"
#include "monitor/expr_eval.hpp"
#include "monitor/sliding_window.hpp"
#include "monitor/spatial_ops.hpp"

namespace fleet::monitor {

using namespace engine_detail;

// ---------------------------------------------------------------- planning

EngineStatus Engine::begin(const CompiledSpec& spec, const Population& pop, Cell* cells, std::uint32_t cell_count,
                           EvalMode mode) {
    ready_ = false;
    finished_ = false;
    samples_ = 0;
    last_sample_ = 0;
    stream_count_ = 0;
    cells_required_ = 0;
    spec_ = &spec;
    pop_ = pop;
    mode_ = mode;
    for (auto& r : reports_) r = FormulaReport{};
    nan_values_ = 0;
    for (auto& m : member_binder_) m = MemberBinder{};
    for (auto& c : formula_cells_) c = 0;
    if (spec.formula_count == 0 || !(spec.period_s > 0.0f)) return EngineStatus::BadSpec;
    if (!pop.valid()) return EngineStatus::BadPopulation;
    arena_.reset(cells, cell_count);

    std::uint32_t scratch_off[kMaxNodes] = {};
    index_types_ = 0;
    for (std::uint16_t n = 0; n < spec.node_count; ++n) {
        const Node& node = spec.nodes[n];
        if (node.kind == NodeKind::Count || node.kind == NodeKind::Aggregate) {
            layouts_[n] = SlotLayout(node.domain.types, pop);
            // Only types some domain with a centre searches need a tree each sample.
            if (node.domain.centre != CentreKind::None) index_types_ = static_cast<TypeMask>(index_types_ | node.domain.types);
        }
    }
    for (std::uint8_t f = 0; f < spec.formula_count; ++f) {
        const FormulaInfo& info = spec.formulas[f];
        const std::uint32_t before = arena_.used();
        for (std::uint16_t n = info.first_node; n <= info.root; ++n) {
            if (spec.nodes[n].kind == NodeKind::Count) scratch_off[n] = arena_.take(layouts_[n].size());
        }
        const std::uint16_t no_binders[kMaxBinderDepth] = {};
        planning_formula_ = f;
        const std::uint32_t need = mode == EvalMode::Anchored ? 0u : kForever;
        status_ = EngineStatus::Ok;
        if (!plan(info.root, no_binders, 0, 0, need, roots_[f])) return status_;
        streams_[roots_[f]].ring_len = 1;
        allocate(streams_[roots_[f]]);
        formula_cells_[f] = arena_.used() - before;
        find_member_binder(f);
    }
    cells_required_ = arena_.used();
    if (arena_.overflowed()) return EngineStatus::CellsTooFew;

    for (std::uint16_t n = 0; n < spec.node_count; ++n) scratch_[n] = arena_.at(scratch_off[n]);
    instant_.bind(spec_, layouts_, scratch_);
    for (std::uint16_t i = 0; i < stream_count_; ++i) {
        const Stream& s = streams_[i];
        for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
            Cell* st = arena_.at(s.state_off + inst * s.state_stride);
            if (s.running) {
                arena_.at(s.state_off + inst)->f = s.kind == Kind::Eventually ? kNegInf : kPosInf;  // sup/inf of nothing
            } else if (s.kind == Kind::Eventually || s.kind == Kind::Always) {
                MonoDeque(st, s.window, s.kind == Kind::Eventually).reset();
            } else if (s.kind == Kind::Until) {
                UntilWindow(st, s.window).reset();
                MonoDeque(st + UntilWindow::cells(s.window), s.gwindow, false).reset();
            }
        }
    }
    ready_ = true;
    return EngineStatus::Ok;
}

bool Engine::plan(std::uint16_t ast, const std::uint16_t* binders, std::uint8_t depth, std::uint32_t first,
                  std::uint32_t need, std::uint16_t& out) {
    const Node& n = spec_->nodes[ast];
    Stream s;
    s.ast = ast;
    s.depth = depth;
    for (std::uint8_t d = 0; d < depth; ++d) s.binder[d] = binders[d];
    s.delay = n.horizon;
    s.formula = planning_formula_;
    s.first = first;
    s.need = need;
    std::uint64_t instances = 1;
    for (std::uint8_t d = 0; d < depth; ++d) instances *= layouts_[binders[d]].size();
    if (instances > kMaxInstances) {
        status_ = EngineStatus::TooManyInstances;
        return false;
    }
    s.instances = static_cast<std::uint32_t>(instances);
    std::uint8_t children = 0;
    if (!n.temporal_below) {
        s.kind = Kind::Sample;
    } else {
        switch (n.kind) {
            case NodeKind::Not: s.kind = Kind::Not; children = 1; break;
            case NodeKind::And: s.kind = Kind::And; children = 2; break;
            case NodeKind::Or: s.kind = Kind::Or; children = 2; break;
            case NodeKind::Eventually: s.kind = Kind::Eventually; children = 1; break;
            case NodeKind::Always: s.kind = Kind::Always; children = 1; break;
            case NodeKind::Until: s.kind = Kind::Until; children = 2; break;
            case NodeKind::Count: s.kind = Kind::Count; children = 1; break;
            default: s.kind = Kind::Sample; break;  // unreachable: leaves have no temporal operator below
        }
    }
    const bool temporal = s.kind == Kind::Eventually || s.kind == Kind::Always || s.kind == Kind::Until;
    const std::uint32_t child_need = temporal ? sat_add(need, n.b_ticks) : need;
    // F and G read their input only from t + a on; U also before (its G part), so not there.
    const bool windowed = s.kind == Kind::Eventually || s.kind == Kind::Always;
    const std::uint32_t child_first = windowed ? sat_add(first, n.a_ticks) : first;
    if (s.kind == Kind::Count) {
        std::uint16_t inner[kMaxBinderDepth] = {};
        for (std::uint8_t d = 0; d < depth; ++d) inner[d] = binders[d];
        inner[depth] = ast;
        if (!plan(n.child[0], inner, static_cast<std::uint8_t>(depth + 1), first, need, s.child[0])) return false;
    } else {
        for (std::uint8_t c = 0; c < children; ++c) {
            if (!plan(n.child[c], binders, depth, child_first, child_need, s.child[c])) return false;
        }
    }
    if (temporal) {
        const std::uint32_t width = n.b_ticks - n.a_ticks + 1u;
        // F/G: the monotone deque never holds more than one entry per remaining output + 1.
        s.window = s.kind == Kind::Until ? width : min_u(width, sat_add(need, 2));
        s.gwindow = min_u(n.a_ticks + 1u, sat_add(need, 2));
        // Only rho(., 0) is asked for: every sample pushed (in >= a = the last window start)
        // leaves the deque one entry, the extremum so far, and its one output is that entry;
        // a running value per instance does the same (streams carry no NaN: Sample outputs
        // are checked), with a loop over contiguous cells instead of a deque per instance.
        s.running = fast_ && windowed && need == 0;
    }
    if (stream_count_ >= kMaxNodes) {
        status_ = EngineStatus::TooManyStreamNodes;
        return false;
    }
    // Children's output rings: how far the parent reads behind their newest output.
    std::uint32_t dmax = 0;
    for (std::uint8_t c = 0; c < children; ++c) dmax = max_u(dmax, streams_[s.child[c]].delay);
    for (std::uint8_t c = 0; c < children; ++c) {
        Stream& cs = streams_[s.child[c]];
        std::uint32_t lag = 0;
        if (s.kind == Kind::Not || s.kind == Kind::And || s.kind == Kind::Or) lag = s.delay - cs.delay;
        if (s.kind == Kind::Until) lag = dmax - cs.delay;
        cs.ring_len = min_u(lag + 1u, sat_add(cs.need, 1));
        allocate(cs);
    }
    out = stream_count_;
    streams_[stream_count_++] = s;
    return true;
}

void Engine::allocate(Stream& s) {
    s.ring_off = arena_.take(cells_for(static_cast<std::uint64_t>(s.instances) * s.ring_len));
    s.state_stride = 0;
    if (s.kind == Kind::Eventually || s.kind == Kind::Always) s.state_stride = MonoDeque::cells(s.window);
    if (s.kind == Kind::Until) s.state_stride = UntilWindow::cells(s.window) + MonoDeque::cells(s.gwindow);
    s.state_off = arena_.take(cells_for(static_cast<std::uint64_t>(s.instances) * s.state_stride));
    if (s.kind == Kind::Count) {
        const Node& n = spec_->nodes[s.ast];
        if (!n.domain.is_static()) {
            s.mask_len = min_u(s.delay + 1u, sat_add(s.need, 1));
            s.mask_off = arena_.take(cells_for(static_cast<std::uint64_t>(s.instances) * s.mask_len * mask_words(layouts_[s.ast])));
        }
        s.aux_off = arena_.take(2u * layouts_[s.ast].size());
    }
}

// ---------------------------------------------------------------- evaluation

EngineStatus Engine::step(const Snapshot& snap) {
    if (!ready_) return EngineStatus::NotReady;
    if (finished_) return EngineStatus::Finished;
    if (!(snap.population() == pop_)) {
        ++rejected_samples_;
        return EngineStatus::PopulationMismatch;
    }
    const std::uint32_t k = samples_;
    last_sample_ = k;
    ++samples_;
    index_.build(snap, index_types_);
    tick(k, &snap);
    publish(true);
    return EngineStatus::Ok;
}

EngineStatus Engine::finish() {
    bool done = false;
    return finish_step(kUnlimitedWork, done);
}

EngineStatus Engine::finish_step(std::uint32_t work_budget, bool& done) {
    done = false;
    if (!ready_) return EngineStatus::NotReady;
    if (!finished_) {
        finished_ = true;
        begin_closing();
    }
    // At least one closing tick per call, so every call makes progress; then as many as the
    // budget (stream instances evaluated) allows.
    std::uint32_t work = 0;
    while (closing_open()) {
        if (work > 0 && work >= work_budget) return EngineStatus::Ok;
        work += closing_tick();
    }
    publish(false);
    done = true;
    return EngineStatus::Ok;
}

void Engine::begin_closing() {
    closing_live_count_ = 0;
    closing_open_ = samples_ > 0;  // no sample: nothing to close
    if (!closing_open_) return;
    std::uint32_t longest = 0;
    for (std::uint8_t f = 0; f < spec_->formula_count; ++f) longest = max_u(longest, streams_[roots_[f]].delay);
    closing_k_ = samples_;
    closing_end_ = sat_add(last_sample_, longest);
    // Only streams with outputs left take part in the closing ticks, in their order: one
    // whose last output is written does nothing in them, yet calling it for every closing
    // tick was a sixth of finishing the paper's spec (200 ticks for phi4_stay's G[0, t_hold]).
    for (std::uint16_t i = 0; i < stream_count_; ++i) {
        if (outputs_left(streams_[i])) closing_live_[closing_live_count_++] = i;
    }
}

bool Engine::closing_open() {
    // Closed for good once past the last closing tick or once every root's outputs are written.
    bool roots_open = false;
    for (std::uint8_t f = 0; f < spec_->formula_count; ++f) roots_open = roots_open || outputs_left(streams_[roots_[f]]);
    closing_open_ = closing_open_ && closing_k_ <= closing_end_ && closing_k_ != kForever && roots_open;
    return closing_open_;
}

std::uint32_t Engine::closing_tick() {
    const std::uint32_t k = closing_k_++;
    std::uint32_t work = 0;
    std::uint16_t kept = 0;
    for (std::uint16_t j = 0; j < closing_live_count_; ++j) {
        Stream& st = streams_[closing_live_[j]];
        run(st, k, nullptr);
        work += st.instances;
        if (outputs_left(st)) closing_live_[kept++] = closing_live_[j];
    }
    closing_live_count_ = kept;
    publish(false);  // the roots' new outputs, before their rings wrap
    return work > 0 ? work : 1;
}

bool Engine::outputs_left(const Stream& s) const { return s.next_out <= last_sample_ && s.next_out <= s.need; }

void Engine::tick(std::uint32_t k, const Snapshot* snap) {
    for (std::uint16_t i = 0; i < stream_count_; ++i) run(streams_[i], k, snap);
}

bool Engine::output_time(const Stream& s, std::uint32_t k, std::uint32_t& t) const {
    if (k < s.delay) return false;
    t = k - s.delay;
    return t <= last_sample_ && t <= s.need;
}

bool Engine::input_time(const Stream& s, std::uint32_t k, std::uint32_t& t) const {
    std::uint32_t d = 0;
    const std::uint8_t children = s.kind == Kind::Until ? 2 : 1;
    for (std::uint8_t c = 0; c < children; ++c) d = max_u(d, streams_[s.child[c]].delay);
    if (k < d) return false;
    t = k - d;
    return t <= last_sample_ && t <= streams_[s.child[0]].need;
}

float& Engine::ring(const Stream& s, std::uint32_t inst, std::uint32_t t) const {
    return arena_.at(s.ring_off + inst * s.ring_len + t % s.ring_len)->f;
}

Engine::RingRow Engine::ring_row(const Stream& s, std::uint32_t t) const {
    return RingRow{arena_.at(s.ring_off + t % s.ring_len), s.ring_len};
}

void Engine::decode(const Stream& s, std::uint32_t inst, LocRef* env) const {
    for (std::uint8_t d = s.depth; d-- > 0;) {
        const SlotLayout& l = layouts_[s.binder[d]];
        env[d] = l.at(static_cast<SlotIndex>(inst % l.size()));
        inst /= l.size();
    }
}

void Engine::run(Stream& s, std::uint32_t k, const Snapshot* snap) {
    std::uint32_t t = 0;
    switch (s.kind) {
        case Kind::Sample: {
            if (snap == nullptr || k > s.need) return;
            if (k < s.first) {  // before every window that reads it (e.g. phi3's body before t_c)
                s.next_out = k + 1;
                return;
            }
            const RingRow out = ring_row(s, k);
            if (s.depth > 0 && spec_->nodes[s.ast].kind == NodeKind::Pred) {
                run_sample_rows(s, *snap, out);
            } else {
                LocRef env[kMaxBinderDepth] = {};
                for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
                    decode(s, inst, env);
                    out[inst] = checked(s, instant_.eval(s.ast, env, *snap, index_));
                }
            }
            s.next_out = k + 1;
            return;
        }
        case Kind::Not:
        case Kind::And:
        case Kind::Or: {
            if (!output_time(s, k, t)) return;
            const RingRow a_row = ring_row(streams_[s.child[0]], t);
            const RingRow b_row = s.kind != Kind::Not ? ring_row(streams_[s.child[1]], t) : a_row;
            const RingRow out = ring_row(s, t);
            for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
                const float a = a_row[inst];
                float v = -a;
                if (s.kind != Kind::Not) {
                    const float b = b_row[inst];
                    v = s.kind == Kind::And ? min_f(a, b) : max_f(a, b);
                }
                out[inst] = v;
            }
            s.next_out = t + 1;
            return;
        }
        case Kind::Eventually:
        case Kind::Always: run_temporal(s, k); return;
        case Kind::Until: run_until(s, k); return;
        case Kind::Count: run_count(s, k, snap); return;
    }
}

float Engine::checked(const Stream& s, float v) {
    if (v != v) {  // NaN: no order, so no window may see it; the formula is undefined
        ++nan_values_;
        reports_[s.formula].undefined = true;
        return kNegInf;
    }
    return v;
}

// A predicate under binders: instances i*m .. i*m + m - 1 (m the innermost binder's slots)
// share the outer variables, so the outer environment is decoded once per row and the
// predicate evaluated for the row's locations in batches (eval_expr_batch), not once per
// instance through the recursive evaluator.
void Engine::run_sample_rows(const Stream& s, const Snapshot& snap, const RingRow& out) {
    const std::uint8_t inner = static_cast<std::uint8_t>(s.depth - 1u);
    const SlotLayout& layout = layouts_[s.binder[inner]];
    const std::uint32_t m = layout.size();
    const ExprRef e = spec_->nodes[s.ast].expr;
    LocRef env[kMaxBinderDepth] = {};
    if (fast_) {
        // Each type's locations of the row are consecutive in the snapshot: evaluated in place.
        for (std::uint32_t row = 0; m > 0 && row < s.instances; row += m) {
            decode(s, row, env);
            for (std::uint8_t k = 0; k < kTypeCount; ++k) {
                const LocType type = static_cast<LocType>(k);
                const AgentIndex c = layout.count(type);
                const Location* const base = snap.of_type(type);
                const std::uint32_t at = row + layout.offset(type);
                for (AgentIndex i = 0; i < c; i = static_cast<AgentIndex>(i + kSpanBatch)) {
                    const std::uint8_t n = static_cast<std::uint8_t>(c - i < kSpanBatch ? c - i : kSpanBatch);
                    float v[kSpanBatch];
                    eval_expr_span(*spec_, e, snap, env, inner, base + i, n, v);
                    bool nan = false;
                    if (out.stride == 1) {  // copied and checked in one pass, in vector lanes
                        Cell* __restrict const dst = out.base + at + i;
                        const float* __restrict const src = v;
                        std::uint32_t bad = 0;
                        for (std::uint32_t j = 0; j < n; ++j) {
                            const float x = src[j];
                            dst[j].f = x;
                            bad |= static_cast<std::uint32_t>(x != x);
                        }
                        nan = bad != 0;
                    } else {
                        for (std::uint8_t j = 0; j < n; ++j) {
                            out[at + i + j] = v[j];
                            nan |= v[j] != v[j];
                        }
                    }
                    if (nan) {
                        for (std::uint8_t j = 0; j < n; ++j) out[at + i + j] = checked(s, v[j]);
                    }
                }
            }
        }
        return;
    }
    for (std::uint32_t row = 0; m > 0 && row < s.instances; row += m) {
        decode(s, row, env);
        // The row's locations in slot order: the layout's types one after another.
        std::uint8_t type = 0;
        AgentIndex index = 0;
        for (std::uint32_t j0 = 0; j0 < m; j0 += kExprBatch) {
            const std::uint8_t n = static_cast<std::uint8_t>(m - j0 < kExprBatch ? m - j0 : kExprBatch);
            const Location* batch[kExprBatch];
            for (std::uint8_t j = 0; j < n; ++j) {
                while (index >= layout.count(static_cast<LocType>(type))) {
                    ++type;
                    index = 0;
                }
                batch[j] = &snap.of_type(static_cast<LocType>(type))[index++];
            }
            float v[kExprBatch];
            eval_expr_batch(*spec_, e, snap, env, inner, batch, n, v);
            for (std::uint8_t j = 0; j < n; ++j) out[row + j0 + j] = checked(s, v[j]);
        }
    }
}

// rho(F[a,b] phi, t) = sup, rho(G[a,b] phi, t) = inf of rho(phi) over [t + a, t + b] (paper §2.2).
void Engine::run_temporal(Stream& s, std::uint32_t k) {
    const Node& n = spec_->nodes[s.ast];
    const bool is_max = s.kind == Kind::Eventually;
    const Stream& c = streams_[s.child[0]];
    std::uint32_t in = 0;
    if (s.running) {
        // MonoDeque::push/front of one-entry deques (see plan()): the same comparisons.
        Cell* const acc = arena_.at(s.state_off);
        if (input_time(s, k, in)) {
            if (in >= n.a_ticks && in <= n.b_ticks) {
                const RingRow in_row = ring_row(c, in);
                if (in_row.stride == 1) {  // the state and the child's ring: disjoint ranges of the arena
                    if (is_max) {
                        running_update<true>(acc, in_row.base, s.instances);
                    } else {
                        running_update<false>(acc, in_row.base, s.instances);
                    }
                } else {
                    for (std::uint32_t i = 0; i < s.instances; ++i) {
                        const float v = in_row[i];
                        const bool dominated = is_max ? acc[i].f <= v : acc[i].f >= v;
                        acc[i].f = dominated ? v : acc[i].f;
                    }
                }
            }
            s.next_in = in + 1;
        }
        std::uint32_t t = 0;
        if (!output_time(s, k, t)) return;
        const RingRow out = ring_row(s, t);
        for (std::uint32_t i = 0; i < s.instances; ++i) out[i] = acc[i].f;
        s.next_out = t + 1;
        return;
    }
    if (input_time(s, k, in)) {
        // Samples before a_ticks belong to no window; after need + b to none that is asked for.
        if (in >= n.a_ticks && in <= sat_add(s.need, n.b_ticks)) {
            const std::uint32_t last_start = sat_add(s.need, n.a_ticks);
            const RingRow in_row = ring_row(c, in);
            for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
                MonoDeque dq(arena_.at(s.state_off + inst * s.state_stride), s.window, is_max);
                if (!dq.push(in, in_row[inst], last_start)) ++window_overflows_;
            }
        }
        s.next_in = in + 1;
    }
    std::uint32_t t = 0;
    if (!output_time(s, k, t)) return;
    const RingRow out = ring_row(s, t);
    for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
        MonoDeque dq(arena_.at(s.state_off + inst * s.state_stride), s.window, is_max);
        out[inst] = dq.empty() ? (is_max ? kNegInf : kPosInf) : dq.front();  // sup/inf of nothing
        dq.drop_before(t + 1 + n.a_ticks);  // eagerly: the front is then the seen part of the next window
    }
    s.next_out = t + 1;
}

// rho(t) = min(G_[0,a] rho1 (t), U'(t + a)) with U' the until over [t + a, t + b] started at
// t + a (min distributes over the max of the until), README §2.3.
void Engine::run_until(Stream& s, std::uint32_t k) {
    const Node& n = spec_->nodes[s.ast];
    const Stream& c0 = streams_[s.child[0]];
    const Stream& c1 = streams_[s.child[1]];
    std::uint32_t in = 0;
    if (input_time(s, k, in)) {
        const RingRow r1_row = ring_row(c0, in), r2_row = ring_row(c1, in);
        for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
            Cell* st = arena_.at(s.state_off + inst * s.state_stride);
            UntilWindow w(st, s.window);
            MonoDeque g(st + UntilWindow::cells(s.window), s.gwindow, false);
            const float r1 = r1_row[inst];
            if (in < n.a_ticks) {
                if (!g.push(in, r1, s.need)) ++window_overflows_;
            } else if (in <= sat_add(s.need, n.b_ticks)) {
                if (!w.push(r1, r2_row[inst])) ++window_overflows_;
            }
        }
        s.next_in = in + 1;
    }
    std::uint32_t t = 0;
    if (!output_time(s, k, t)) return;
    const RingRow out = ring_row(s, t);
    for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
        Cell* st = arena_.at(s.state_off + inst * s.state_stride);
        UntilWindow w(st, s.window);
        MonoDeque g(st + UntilWindow::cells(s.window), s.gwindow, false);
        if (!w.empty() && !g.push(t + n.a_ticks, w.oldest_rho1(), s.need)) ++window_overflows_;  // rho1(t + a)
        g.drop_before(t);
        const float gv = g.empty() ? kPosInf : g.front();
        const float uv = w.empty() ? kNegInf : w.query().r;
        out[inst] = min_f(gv, uv);
        w.pop();
        g.drop_before(t + 1);
    }
    s.next_out = t + 1;
}

// C^op_D phi (paper §2.2): min, max or Gamma over the members' rho(phi, t).
void Engine::run_count(Stream& s, std::uint32_t k, const Snapshot* snap) {
    const Node& n = spec_->nodes[s.ast];
    const SlotLayout& layout = layouts_[s.ast];
    const bool dynamic = !n.domain.is_static();
    // Z_D is taken at the sample the operator is evaluated at (README §1.4): record it now,
    // use it when the children's values for this time are final.
    if (dynamic && snap != nullptr && k <= s.need) {
        LocRef env[kMaxBinderDepth] = {};
        for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
            decode(s, inst, env);
            SlotMask m;
            domain_members(n.domain, layout, env, *snap, index_, m);
            Cell* dst = arena_.at(s.mask_off + (inst * s.mask_len + k % s.mask_len) * mask_words(layout));
            for (std::uint16_t w = 0; w < m.words; ++w) dst[w].u = m.word[w];
        }
    }
    std::uint32_t t = 0;
    if (!output_time(s, k, t)) return;
    const RingRow members = ring_row(streams_[s.child[0]], t);
    const RingRow out = ring_row(s, t);
    Cell* values = scratch_[s.ast];
    for (std::uint32_t inst = 0; inst < s.instances; ++inst) {
        SlotMask m;
        if (dynamic) {
            load_mask(s, layout, inst, t, m);
        } else {
            m.fill(layout.size());
        }
        std::uint16_t count = 0;
        const std::uint32_t first = inst * layout.size();
        for_each_slot(m, [&](SlotIndex slot) { values[count++].f = members[first + slot]; });
        out[inst] = count_robustness(static_cast<CountOp>(n.op), n.param, values, count);
    }
    s.next_out = t + 1;
}

void Engine::load_mask(const Stream& s, const SlotLayout& layout, std::uint32_t inst, std::uint32_t t, SlotMask& m) const {
    const std::uint32_t words = mask_words(layout);
    const Cell* src = arena_.at(s.mask_off + (inst * s.mask_len + t % s.mask_len) * words);
    m.words = static_cast<std::uint16_t>(words);
    m.unlist();
    for (std::uint32_t w = 0; w < words; ++w) m.word[w] = src[w].u;
}

// ---------------------------------------------------------------- members

void Engine::find_member_binder(std::uint8_t f) {
    MemberBinder& m = member_binder_[f];
    m = MemberBinder{};
    std::uint16_t si = roots_[f];
    while (streams_[si].kind == Kind::Eventually || streams_[si].kind == Kind::Always) si = streams_[si].child[0];
    const Stream& s = streams_[si];
    const Node& n = spec_->nodes[s.ast];
    if (n.kind != NodeKind::Count || !n.domain.is_static() || s.depth != 0) return;
    const CountOp op = static_cast<CountOp>(n.op);
    const bool in_sample = s.kind == Kind::Sample;
    if (in_sample && op != CountOp::Min && op != CountOp::Max) return;  // their scratch is reordered
    m.node = s.ast;
    m.stream = si;
    m.in_sample = in_sample;
    m.valid = true;
}

MemberReport Engine::members(std::uint8_t f, Interval* out, SlotIndex capacity) const {
    MemberReport r;
    if (!ready_ || f >= formula_count() || !member_binder_[f].valid || samples_ == 0) return r;
    const MemberBinder& m = member_binder_[f];
    const Stream& s = streams_[m.stream];
    const SlotLayout& layout = layouts_[m.node];
    r.count = layout.size();
    const SlotIndex n = r.count < capacity ? r.count : capacity;
    if (m.in_sample) {
        // The instantaneous subtree wrote its members into the node's scratch at the last sample,
        // if that sample lay in a window that reads it.
        if (last_sample_ < s.first || last_sample_ > s.need) return r;
        const Cell* values = scratch_[m.node];
        for (SlotIndex i = 0; i < n; ++i) {
            // A NaN member (the formula is then undefined) is reported as -inf, as the engine stores it.
            const float v = values[i].f == values[i].f ? values[i].f : kNegInf;
            out[i] = Interval{v, v};
        }
        r.available = r.exact = true;
        r.time = last_sample_;
        return r;
    }
    const Stream& c = streams_[s.child[0]];
    const bool final_time = s.next_out > 0 && s.next_out - 1 <= s.need;
    const std::uint32_t t = final_time ? s.next_out - 1 : s.next_out;
    // Exact while the child's ring still holds time t; bounds otherwise (value_or_bound).
    r.exact = final_time && t < c.next_out && c.next_out - t <= c.ring_len;
    for (SlotIndex i = 0; i < n; ++i) out[i] = value_or_bound(s.child[0], i, t);
    r.available = true;
    r.time = t;
    return r;
}

LocRef Engine::member_location(std::uint8_t f, SlotIndex s) const {
    if (f >= kMaxFormulas || !member_binder_[f].valid) return LocRef{};
    return layouts_[member_binder_[f].node].at(s);
}

void Engine::publish(bool online) {
    for (std::uint8_t f = 0; f < spec_->formula_count; ++f) {
        const Stream& r = streams_[roots_[f]];
        FormulaReport& rep = reports_[f];
        while (rep.final_count < r.next_out) {  // at most one new output per tick
            const std::uint32_t t = rep.final_count;
            const float v = ring(r, 0, t);
            rep.last_final = v;
            ++rep.final_count;
            if (t == 0) {
                rep.rho0_final = true;
                rep.rho0 = v;
                const Verdict final_verdict = v >= 0.0f ? Verdict::Satisfied : Verdict::Violated;
                if (rep.verdict == Verdict::Pending) rep.decided_at = samples_;
                rep.verdict = final_verdict;
            }
            if (sink_ != nullptr) sink_(sink_context_, f, t, v);
        }
        rep.pending = online && r.next_out <= r.need;
        if (!rep.pending) continue;
        rep.pending_time = r.next_out;
        rep.bounds = bound(r, 0);
        if (rep.pending_time == 0 && rep.verdict == Verdict::Pending) {
            if (rep.bounds.lo >= 0.0f) rep.verdict = Verdict::Satisfied;
            if (rep.bounds.hi < 0.0f) rep.verdict = Verdict::Violated;
            if (rep.verdict != Verdict::Pending) rep.decided_at = samples_;
        }
    }
}

}  // namespace fleet::monitor
