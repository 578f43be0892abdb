#pragma once
// Online SaSTL engine (README §2): evaluates every formula of a compiled spec sample by
// sample, with the semantics of README §1, no allocation after begin() and none inside it
// (state lives in caller cells).
//
// Timing. Formula phi has horizon H (README §1.6): rho(phi, j) is final — emitted through the
// sink and in report() — when sample j + H has been stepped. Until then report() carries
// bounds lower <= rho(phi, j*) <= upper for the earliest pending j*, and the verdict on
// rho(phi, 0) is decided early when lower >= 0 or upper < 0. finish() ends the trace: the
// still-open times are evaluated over the truncated windows (README §1.6).
//
// Modes. Stream computes rho(phi, j) for every j (the stream a temporal-logic monitor
// publishes). Anchored computes only rho(phi, 0), the spec's robustness (what Algorithm 1
// returns); windows then shrink to what that one value needs (a root F[0, t_c] keeps O(1)
// state instead of t_c / T samples).
//
// Cost per sample: O(sum over stream nodes of instances) amortised, plus the instantaneous
// subtrees (predicates x domain members, domains through the 2-d tree). Memory: see
// README §3 and cells_of_formula().
#include <cstdint>

#include "monitor/cell.hpp"
#include "monitor/compiled_spec.hpp"
#include "monitor/instant_eval.hpp"
#include "monitor/limits.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"
#include "monitor/spatial_index.hpp"

namespace fleet::monitor {

enum class EngineStatus : std::uint8_t {
    Ok,
    NotReady,            ///< step()/finish() before a successful begin()
    BadSpec,             ///< empty spec or period not positive
    BadPopulation,       ///< a count above kMaxPerType
    PopulationMismatch,  ///< step(): the snapshot's population differs from begin()'s (sample rejected)
    TooManyStreamNodes,  ///< more stream nodes than kMaxNodes
    TooManyInstances,    ///< a node under binders needs more than kMaxInstances instances
    CellsTooFew,         ///< the caller's cells cannot hold the state (cells_required() says how many)
    Finished,            ///< step() after finish()
};

enum class EvalMode : std::uint8_t { Stream, Anchored };

enum class Verdict : std::uint8_t { Pending, Satisfied, Violated };

struct Interval {
    float lo;
    float hi;
};

/// What the engine knows about one formula after the last step()/finish().
struct FormulaReport {
    std::uint32_t final_count = 0;  ///< rho(phi, j) is final for j < final_count
    float last_final = 0.0f;        ///< rho(phi, final_count - 1)
    bool pending = false;           ///< some j >= final_count is still open
    std::uint32_t pending_time = 0; ///< j*: earliest open time (ticks)
    Interval bounds{0.0f, 0.0f};    ///< lower <= rho(phi, j*) <= upper
    Verdict verdict = Verdict::Pending;  ///< rho(phi, 0) >= 0 ?
    bool rho0_final = false;        ///< rho(phi, 0) is known exactly
    float rho0 = 0.0f;              ///< rho(phi, 0) when rho0_final
    std::uint32_t decided_at = 0;   ///< samples stepped when the verdict left Pending
    /// Some evaluation gave NaN (e.g. inf - inf in a predicate): the robustness is not
    /// defined; the NaN was replaced by -inf and no verdict may be drawn from it.
    bool undefined = false;
};

/// The members of a formula's outermost binder (members()): what the values are for.
struct MemberReport {
    bool available = false;  ///< the formula has such a binder and the engine has a value or bounds for it
    bool exact = false;      ///< values at `time` are final; otherwise bounds at the pending time
    std::uint32_t time = 0;  ///< sample index the values belong to
    SlotIndex count = 0;     ///< members (slots of the binder's layout)
};

/// Receives every final rho(phi, j), in order of j per formula. Plain function pointer: no
/// std::function, no allocation.
using OutputSink = void (*)(void* context, std::uint8_t formula, std::uint32_t time, float robustness);

class Engine {
public:
    /// Plans the evaluation of `spec` (kept by pointer: it must outlive the engine) for the
    /// population and carves the state out of `cells`. Cost O(nodes + instances).
    /// begin(spec, pop, nullptr, 0) is a sizing query: CellsTooFew, and cells_required() says
    /// how many cells this spec and population need.
    EngineStatus begin(const CompiledSpec& spec, const Population& pop, Cell* cells, std::uint32_t cell_count,
                       EvalMode mode = EvalMode::Stream);
    /// One sample (the next j). A rejected sample (population mismatch) is counted and does
    /// not advance time.
    EngineStatus step(const Snapshot& snap);
    /// Ends the trace and evaluates all open times over truncated windows (README §1.6).
    /// O(H x stream nodes) once.
    EngineStatus finish();
    /// finish() in parts: ends the trace at the first call, then evaluates closing ticks until
    /// about work_budget stream instances were evaluated (at least one closing tick per call);
    /// done says whether every formula's outputs are written. The outputs and reports are
    /// those of finish(), whatever the budgets. finish() after a partial finish_step() closes
    /// the rest.
    EngineStatus finish_step(std::uint32_t work_budget, bool& done);
    static constexpr std::uint32_t kUnlimitedWork = 0xFFFFFFFFu;

    void set_sink(OutputSink sink, void* context) {
        sink_ = sink;
        sink_context_ = context;
    }
    std::uint8_t formula_count() const { return spec_ != nullptr ? spec_->formula_count : 0; }
    const FormulaReport& report(std::uint8_t f) const { return reports_[f < kMaxFormulas ? f : 0]; }
    std::uint32_t samples() const { return samples_; }
    bool finished() const { return finished_; }

    /// Per-member robustness of formula f's outermost binder (paper §2.2: the values C^op
    /// aggregates): the first spatial operator reached from the root through F/G only, ranging
    /// over a static domain (a type set). out[s] is member s's value of the binder's body (see
    /// member_location()), lo == hi when exact. Two cases, both generic:
    ///   - the binder lies in an instantaneous subtree (phi3 = G (forall b: ...)): the values of
    ///     the latest sample in the windows that read it, exact (op min or max only: the others
    ///     reorder their values);
    ///   - the binder is a stream over temporal children (phi4 = forall b: F ...): exact when its
    ///     time is final, else every member's bounds at the pending time (for F the best so far).
    /// available = false otherwise (no such binder, dynamic domain, nothing evaluated yet).
    /// O(members); no allocation. `capacity` entries of out are written at most.
    MemberReport members(std::uint8_t f, Interval* out, SlotIndex capacity) const;
    /// The location behind member slot s of formula f's outermost binder.
    LocRef member_location(std::uint8_t f, SlotIndex s) const;

    /// Test hook, before begin(): false plans and evaluates with the general mechanisms only
    /// (README §2.8), which the tests compare the fast paths against bit for bit.
    void set_fast_paths(bool on) {
        fast_ = on;
        instant_.set_fast_paths(on);
        index_.set_scans(on);
    }

    /// Cells the last begin() needed (also when it failed with CellsTooFew).
    std::uint32_t cells_required() const { return cells_required_; }
    /// Cells of formula f's state.
    std::uint32_t cells_of_formula(std::uint8_t f) const { return formula_cells_[f < kMaxFormulas ? f : 0]; }
    std::uint16_t stream_node_count() const { return stream_count_; }

    std::uint32_t rejected_samples() const { return rejected_samples_; }
    /// Internal consistency counter: a window push beyond its planned capacity (never expected).
    std::uint32_t window_overflows() const { return window_overflows_; }
    /// Instantaneous evaluations that gave NaN (each marks its formula undefined).
    std::uint32_t nan_values() const { return nan_values_; }

private:
    enum class Kind : std::uint8_t { Sample, Not, And, Or, Eventually, Always, Until, Count };

    struct Stream {
        Kind kind = Kind::Sample;
        std::uint8_t formula = 0;              ///< the formula it belongs to
        std::uint16_t ast = 0;                 ///< compiled node
        std::uint16_t child[2] = {0, 0};       ///< stream nodes
        std::uint8_t depth = 0;                ///< binders in its context
        /// F/G asked for one output only (need 0, anchored): the state is one running sup/inf
        /// per instance, contiguous (cell state_off + inst), not a deque (README §2.8).
        bool running = false;
        std::uint16_t binder[kMaxBinderDepth] = {};  ///< compiled Count nodes of the context, outermost first
        std::uint32_t delay = 0;               ///< d = H(ast)
        std::uint32_t first = 0;               ///< first output time any reader needs (earlier ones are not evaluated)
        std::uint32_t need = 0;                ///< last output time ever needed
        std::uint32_t instances = 0;
        std::uint32_t ring_len = 1;            ///< outputs kept per instance (alignment for the parent)
        std::uint32_t ring_off = 0;
        std::uint32_t state_off = 0;           ///< per-instance window state
        std::uint32_t state_stride = 0;
        std::uint32_t window = 0;              ///< F/G deque, U two-stack capacity
        std::uint32_t gwindow = 0;             ///< U: capacity of the deque of min rho1 on [t, t + a]
        std::uint32_t mask_off = 0;            ///< Count with a dynamic domain: member masks per time
        std::uint32_t mask_len = 0;
        std::uint32_t aux_off = 0;             ///< Count: lower/upper bound scratch (2 x slots)
        std::uint32_t next_out = 0;            ///< outputs produced (times 0..next_out-1)
        std::uint32_t next_in = 0;             ///< F/G/U: aligned inputs consumed
    };

    // planning
    bool plan(std::uint16_t ast, const std::uint16_t* binders, std::uint8_t depth, std::uint32_t first, std::uint32_t need,
              std::uint16_t& out);
    void allocate(Stream& s);
    // evaluation
    void tick(std::uint32_t k, const Snapshot* snap);
    void run(Stream& s, std::uint32_t k, const Snapshot* snap);
    void run_temporal(Stream& s, std::uint32_t k);
    void run_until(Stream& s, std::uint32_t k);
    void run_count(Stream& s, std::uint32_t k, const Snapshot* snap);
    /// True while s has outputs to give: its next output time is sampled and asked for.
    bool outputs_left(const Stream& s) const;
    void begin_closing();
    bool closing_open();
    std::uint32_t closing_tick();  ///< one closing tick; returns the stream instances it evaluated
    bool output_time(const Stream& s, std::uint32_t k, std::uint32_t& t) const;
    bool input_time(const Stream& s, std::uint32_t k, std::uint32_t& t) const;
    float& ring(const Stream& s, std::uint32_t inst, std::uint32_t t) const;
    /// One time's outputs of every instance of s (instance i at [i]): the ring slot of t is
    /// found once, not per instance (a division on the M4F for every value read or written).
    struct RingRow {
        Cell* base;
        std::uint32_t stride;
        float& operator[](std::uint32_t inst) const { return base[inst * stride].f; }
    };
    RingRow ring_row(const Stream& s, std::uint32_t t) const;
    void decode(const Stream& s, std::uint32_t inst, LocRef* env) const;
    /// A Sample stream whose node is a predicate under binders: one row of instances at a time.
    void run_sample_rows(const Stream& s, const Snapshot& snap, const RingRow& out);
    /// v, or -inf for a NaN (counted; marks s's formula undefined).
    float checked(const Stream& s, float v);
    /// Z_D recorded for instance `inst` at time t (dynamic domains).
    void load_mask(const Stream& s, const SlotLayout& layout, std::uint32_t inst, std::uint32_t t, SlotMask& m) const;
    Interval bound(const Stream& s, std::uint32_t inst) const;
    Interval value_or_bound(std::uint16_t child, std::uint32_t inst, std::uint32_t t) const;
    Interval bound_until(const Stream& s, std::uint32_t inst) const;
    /// F/G bounds: what depends on the stream only, then one instance given its child's bounds at q.
    struct WindowBoundShape {
        std::uint32_t q = 0;     ///< the child's next time (next_in)
        bool in_window = false;  ///< q lies in the window of the next output
        bool only = false;       ///< q is the window's last unseen time
    };
    WindowBoundShape window_bound_shape(const Stream& s, const Node& n) const;
    Interval window_bound(const Stream& s, std::uint32_t inst, const WindowBoundShape& w, const Interval& c) const;
    /// Bounds of the child's instances first + slot, for the member slots of m, at time t: count written.
    /// full > 0: m holds exactly slots 0..full-1 (a static domain), walked without its bits.
    std::uint16_t member_bounds(std::uint16_t child, std::uint32_t first, std::uint32_t t, const SlotMask& m,
                                std::uint32_t full, Cell* lo, Cell* hi) const;
    Interval bound_count(const Stream& s, std::uint32_t inst) const;
    void publish(bool online);
    void find_member_binder(std::uint8_t f);

    /// Outermost binder per formula (members()): its compiled node and the stream that evaluates it.
    struct MemberBinder {
        std::uint16_t node = 0;
        std::uint16_t stream = 0;
        bool in_sample = false;  ///< evaluated inside a Sample stream's instantaneous subtree
        bool valid = false;
    };
    MemberBinder member_binder_[kMaxFormulas];

    const CompiledSpec* spec_ = nullptr;
    Population pop_{};
    EvalMode mode_ = EvalMode::Stream;
    CellArena arena_;
    Stream streams_[kMaxNodes];
    std::uint16_t stream_count_ = 0;
    std::uint16_t roots_[kMaxFormulas] = {};
    SlotLayout layouts_[kMaxNodes];  ///< per compiled spatial node, for this population
    Cell* scratch_[kMaxNodes] = {};  ///< per compiled Count node: member values
    InstantEval instant_;
    SpatialIndex index_;
    TypeMask index_types_ = 0;  ///< types searched by a domain with a centre: the trees step() builds
    FormulaReport reports_[kMaxFormulas];
    std::uint32_t formula_cells_[kMaxFormulas] = {};
    std::uint32_t cells_required_ = 0;
    std::uint32_t samples_ = 0;
    std::uint32_t last_sample_ = 0;  ///< index of the last stepped sample (valid when samples_ > 0)
    EngineStatus status_ = EngineStatus::Ok;  ///< planning failure reason
    bool ready_ = false;
    bool finished_ = false;
    // The closing ticks of finish_step(), kept across calls.
    std::uint32_t closing_k_ = 0, closing_end_ = 0;
    std::uint16_t closing_live_[kMaxNodes] = {};
    std::uint16_t closing_live_count_ = 0;
    bool closing_open_ = false;
    OutputSink sink_ = nullptr;
    void* sink_context_ = nullptr;
    std::uint32_t rejected_samples_ = 0;
    std::uint32_t window_overflows_ = 0;
    std::uint32_t nan_values_ = 0;
    std::uint8_t planning_formula_ = 0;
    bool fast_ = true;
};

}  // namespace fleet::monitor
