#include "harness.hpp"

#include <cmath>
#include <memory>

#include "monitor/spec_parser.hpp"

namespace fleet::monitor::testing {

Population population_of(const Trace& t) {
    Population p;
    for (int k = 0; k < kTypes; ++k) p.count[k] = static_cast<AgentIndex>(t.count[static_cast<std::size_t>(k)]);
    return p;
}

void to_snapshot(const Trace& t, std::size_t j, Snapshot& out) {
    out.reset(population_of(t));
    for (int k = 0; k < kTypes; ++k) {
        const auto& locs = t.samples[j].loc[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < locs.size(); ++i) {
            const Location l{locs[i].x, locs[i].y, locs[i].a0, locs[i].a1};
            out.set(LocRef{static_cast<LocType>(k), static_cast<AgentIndex>(i)}, l);
        }
    }
}

namespace {

struct SinkState {
    EngineRun* run;
};

void collect(void* ctx, std::uint8_t formula, std::uint32_t time, float rho) {
    EngineRun* run = static_cast<SinkState*>(ctx)->run;
    auto& s = run->stream[formula];
    if (s.size() == time) s.push_back(rho);  // anything else shows up as a missing value
}

}  // namespace

EngineRun run_engine(const CompiledSpec& spec, const Trace& trace, EvalMode mode, bool fast) {
    EngineRun run;
    run.stream.resize(spec.formula_count);
    run.bounds.resize(spec.formula_count);
    run.members.resize(spec.formula_count);
    auto engine = std::make_unique<Engine>();
    engine->set_fast_paths(fast);
    std::vector<Interval> member_out(kMaxSlots);
    // Size the cells by asking: begin() with none reports what it needs.
    run.status = engine->begin(spec, population_of(trace), nullptr, 0, mode);
    std::vector<Cell> cells(engine->cells_required() + 1);
    run.status = engine->begin(spec, population_of(trace), cells.data(), static_cast<std::uint32_t>(cells.size()), mode);
    if (run.status != EngineStatus::Ok) return run;
    run.cells = engine->cells_required();
    SinkState state{&run};
    engine->set_sink(&collect, &state);
    auto snap = std::make_unique<Snapshot>();
    for (std::size_t j = 0; j < trace.samples.size(); ++j) {
        to_snapshot(trace, j, *snap);
        run.status = engine->step(*snap);
        if (run.status != EngineStatus::Ok) return run;
        for (std::uint8_t f = 0; f < spec.formula_count; ++f) {
            const FormulaReport& r = engine->report(f);
            if (r.pending) run.bounds[f].push_back(BoundRecord{engine->samples(), r.pending_time, r.bounds.lo, r.bounds.hi});
            const MemberReport m = engine->members(f, member_out.data(), static_cast<SlotIndex>(kMaxSlots));
            auto& rec = run.members[f];
            rec.insert(rec.end(), {m.available ? 1.0f : 0.0f, m.exact ? 1.0f : 0.0f, static_cast<float>(m.time),
                                   static_cast<float>(m.count)});
            for (SlotIndex i = 0; m.available && i < m.count; ++i) rec.insert(rec.end(), {member_out[i].lo, member_out[i].hi});
        }
    }
    run.status = engine->finish();
    for (std::uint8_t f = 0; f < spec.formula_count; ++f) run.reports.push_back(engine->report(f));
    run.window_overflows = engine->window_overflows();
    return run;
}

bool compile(const std::string& text, float period_s, CompiledSpec& out, std::string& error) {
    LoadError err;
    if (load_spec(text.data(), text.size(), period_s, out, err) == LoadStatus::Ok) return true;
    char buf[192];
    error = err.format("spec", buf, sizeof buf);
    return false;
}

bool agrees(double reference, double engine) {
    if (std::isinf(reference) || std::isinf(engine)) return reference == engine;
    if (std::isnan(reference) || std::isnan(engine)) return false;
    return std::fabs(reference - engine) <= 1e-4 * std::max(1.0, std::fabs(reference));
}

}  // namespace fleet::monitor::testing
