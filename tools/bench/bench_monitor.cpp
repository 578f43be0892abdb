// bench_monitor: per-tick time of the online SaSTL monitor (firmware/monitor/engine.hpp,
// anchored mode as the monitor node runs it) for phi1..phi4 of specs/phi.sastl, versus the
// number of agents n = 10, 100, 1000, 10000, next to a naive evaluator of the same four
// formulas that scans every candidate of every domain (O(n) per query) in the same run.
//
// World: tests/monitor/scaled_world.hpp, the paper's density at any n (n/2 UAVs, n/2 UGVs,
// 3n/40 signals and obstacles), 8 pre-built samples cycled. Monitor: the host-only build
// with 8192 locations per type (fleet_monitor_wide). Horizons: t_c, t_f are set far beyond
// the run and the planning windows [t_c, t_f] of phi3/phi4 open at 0, so every formula is
// evaluated on every tick (no window closes, none is still to open, no early exit).
// Before timing, both evaluators run 60 ticks with t_c = 2 s, t_f = 5 s and must agree on
// rho(phi, 0) (|diff| <= 1e-4 max(1, |rho|)), else the program exits 1.
//
// Families (Google Benchmark, arg = n): monitor/<f> and naive/<f> for f in phi1..phi4 and
// all (the four in one spec). Counters: agent_samples_per_s (n x ticks / s) and, for phi1
// (the formula with a spatial domain), ns_per_query (per signal's UAV query). Complexity:
// Google Benchmark's fit (BigO, RMS); at the end a least-squares log-log slope per family,
// t ~ n^k.
//   bench_monitor [--benchmark_format=json] [--benchmark_filter=phi1]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"
#include "io/read_file.hpp"
#include "monitor/engine.hpp"
#include "scaled_world.hpp"
#include "scenario/spec_text.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

constexpr int kFrames = 8;             // pre-built samples, cycled
constexpr double kPeriodS = 0.1;       // 10 Hz, the mission's tick
constexpr double kFarTcS = 5.0e4;      // t_c, t_f of the timed runs: nothing closes (windows <= 2^20 ticks)
constexpr double kFarTfS = 1.0e5;
constexpr std::uint32_t kRestartTicks = 450000;  // re-begin before t_c (5e5 ticks)
const std::vector<int> kAgents = {10, 100, 1000, 10000};
const std::vector<std::string> kFormulas = {"phi1", "phi2", "phi3", "phi3_near", "phi4", "all", "all_near"};

// Constants of specs/phi.sastl the naive evaluator needs (the timed spec uses these too).
constexpr float kEps = 0.15f;
constexpr float kSensingRadiusM = 50.0f;
// phi3 as written pairs every UGV with every obstacle (no spatial domain: O(n^2) per tick at
// fixed density). phi3_near asks the index for the obstacles within kNearM of each UGV: the
// same verdict whenever kNearM >= the largest obstacle radius (3 m here), the same robustness
// whenever rho <= kNearM - r_max, and +inf when no UGV has an obstacle that near.
constexpr float kNearM = 10.0f;
const char* const kPhi3Near =
    "formula phi3_near = G[t_c, t_f] forall b in ugv: forall o in obstacle within [0, 10] of b: dist(b, o) >= o.r\n";

/// The formulas of one benchmark family.
std::vector<std::string> formulas_of(const std::string& family) {
    if (family == "all") return {"phi1", "phi2", "phi3", "phi4"};
    if (family == "all_near") return {"phi1", "phi2", "phi3_near", "phi4"};
    return {family};
}

std::string spec_for(const std::string& family, double t_c_s, double t_f_s, bool timed = false) {
    std::string source;
    if (!fleet::sim::read_file(std::string(FLEET_SPECS_DIR) + "/phi.sastl", source)) std::fprintf(stderr, "cannot read phi.sastl\n");
    const std::vector<std::string> names = formulas_of(family);
    bool near = false;
    for (const std::string& n : names) near = near || n == "phi3_near";
    std::string text = fleet::sim::with_formulas(source, names) + (near ? kPhi3Near : "");
    // Timed runs: the engine skips samples before a window opens, so the planning windows
    // start at 0 instead of t_c (phi3, phi4 and phi3_near are evaluated from the first tick).
    for (std::size_t at; timed && (at = text.find("[t_c, t_f]")) != std::string::npos;) text.replace(at, 10, "[0, t_f]");
    return fleet::sim::with_constants(text, {{"t_c", t_c_s}, {"t_f", t_f_s}, {"eps", kEps}, {"r_s", kSensingRadiusM}});
}

struct World {
    Trace trace;
    std::vector<std::unique_ptr<Snapshot>> snaps;
};

const World& world(int n) {
    static std::map<int, std::unique_ptr<World>> cache;
    auto& w = cache[n];
    if (!w) {
        w = std::make_unique<World>();
        w->trace = scaled_world(n, kFrames, kPeriodS, 17u + static_cast<std::uint32_t>(n));
        for (int j = 0; j < kFrames; ++j) {
            w->snaps.push_back(std::make_unique<Snapshot>());
            to_snapshot(w->trace, static_cast<std::size_t>(j), *w->snaps.back());
        }
    }
    return *w;
}

// ---------------------------------------------------------------- the naive evaluator
// rho(phi, 0) of eq. (12a)-(12d) as read in specs/phi.sastl, by running max/min over ticks;
// every domain is a scan of all its candidates.

struct Naive {
    bool use[5] = {};  // phi1, phi2, phi3, phi4, phi3_near
    double t_c_s = 0.0, t_f_s = 0.0;
    float phi1 = -INFINITY;                // F[0, t_c]: max over ticks
    std::vector<float> phi2_u;             // per UAV: F[0, t_c]
    float phi3 = INFINITY;                 // G[t_c, t_f]: min over ticks
    std::vector<float> phi4_b;             // per UGV: F[t_c, t_f]
    float phi3_near = INFINITY;            // G[t_c, t_f], obstacles within kNearM only
    std::uint32_t tick = 0;
    bool every_tick = false;  // timed runs: every formula's window is open on every tick

    Naive(const std::string& f, const Trace& t, double tc, double tf) : t_c_s(tc), t_f_s(tf) {
        const char* const order[5] = {"phi1", "phi2", "phi3", "phi4", "phi3_near"};
        for (const std::string& n : formulas_of(f))
            for (int i = 0; i < 5; ++i) use[i] = use[i] || n == order[i];
        phi2_u.assign(static_cast<std::size_t>(t.count[0]), -INFINITY);
        phi4_b.assign(static_cast<std::size_t>(t.count[1]), -INFINITY);
    }

    void step(const TraceSample& s) {
        const double time_s = tick * kPeriodS;
        const auto& uav = s.loc[0];
        const auto& ugv = s.loc[1];
        const float r_sq = kSensingRadiusM * kSensingRadiusM;
        if (use[0] && (every_tick || time_s <= t_c_s + 1e-9)) {
            float all = INFINITY;  // forall s
            for (const Loc4& sig : s.loc[2]) {
                float nearest = INFINITY;  // min a in uav within [0, r_s] of s: dist(s, a)
                for (const Loc4& a : uav) {
                    const float dx = a.x - sig.x, dy = a.y - sig.y;
                    const float d_sq = dx * dx + dy * dy;
                    if (d_sq <= r_sq) nearest = std::fmin(nearest, std::sqrt(d_sq));
                }
                all = std::fmin(all, std::isinf(nearest) ? -INFINITY : 3.0f * sig.a0 - nearest);
            }
            phi1 = std::fmax(phi1, all);
        }
        if (use[1] && (every_tick || time_s <= t_c_s + 1e-9)) {
            for (std::size_t i = 0; i < uav.size(); ++i)
                phi2_u[i] = std::fmax(phi2_u[i], kEps - std::hypot(uav[i].x - uav[i].a0, uav[i].y - uav[i].a1));
        }
        const bool planning = every_tick || (time_s >= t_c_s - 1e-9 && time_s <= t_f_s + 1e-9);
        if (use[2] && planning) {
            for (const Loc4& b : ugv)
                for (const Loc4& o : s.loc[3]) phi3 = std::fmin(phi3, std::hypot(b.x - o.x, b.y - o.y) - o.a0);
        }
        if (use[4] && planning) {
            const float near_sq = kNearM * kNearM;
            for (const Loc4& b : ugv) {
                for (const Loc4& o : s.loc[3]) {
                    const float dx = b.x - o.x, dy = b.y - o.y;
                    if (dx * dx + dy * dy <= near_sq) phi3_near = std::fmin(phi3_near, std::hypot(dx, dy) - o.a0);
                }
            }
        }
        if (use[3] && planning) {
            for (std::size_t i = 0; i < ugv.size(); ++i)
                phi4_b[i] = std::fmax(phi4_b[i], kEps - std::hypot(ugv[i].x - ugv[i].a0, ugv[i].y - ugv[i].a1));
        }
        ++tick;
    }

    float rho(int i) const {
        float m = INFINITY;
        switch (i) {
            case 0: return phi1;
            case 1: for (float v : phi2_u) m = std::fmin(m, v); return m;
            case 2: return phi3;
            case 4: return phi3_near;
            default: for (float v : phi4_b) m = std::fmin(m, v); return m;
        }
    }
};

// ---------------------------------------------------------------- the engine

struct Monitor {
    std::unique_ptr<CompiledSpec> spec = std::make_unique<CompiledSpec>();
    std::unique_ptr<Engine> engine = std::make_unique<Engine>();
    std::vector<Cell> cells;
    Population pop;

    bool load(const std::string& text, const Trace& t) {
        std::string err;
        if (!compile(text, static_cast<float>(kPeriodS), *spec, err)) {
            std::fprintf(stderr, "bench_monitor: %s\n", err.c_str());
            return false;
        }
        pop = population_of(t);
        engine->begin(*spec, pop, nullptr, 0, EvalMode::Anchored);
        cells.assign(engine->cells_required(), Cell{});
        return restart();
    }
    bool restart() {
        return engine->begin(*spec, pop, cells.data(), static_cast<std::uint32_t>(cells.size()), EvalMode::Anchored) ==
               EngineStatus::Ok;
    }
};

// Both evaluators over 60 ticks with short horizons: rho(phi, 0) must agree.
bool agree_first() {
    constexpr double kTc = 2.0, kTf = 5.0;
    constexpr int kTicks = 60;
    for (int n : kAgents) {
        const World& w = world(n);
        Monitor m, near;
        if (!m.load(spec_for("all", kTc, kTf), w.trace) || !near.load(spec_for("phi3_near", kTc, kTf), w.trace))
            return false;
        Naive naive("all", w.trace, kTc, kTf);
        naive.use[4] = true;
        for (int k = 0; k < kTicks; ++k) {
            m.engine->step(*w.snaps[static_cast<std::size_t>(k % kFrames)]);
            near.engine->step(*w.snaps[static_cast<std::size_t>(k % kFrames)]);
            naive.step(w.trace.samples[static_cast<std::size_t>(k % kFrames)]);
        }
        m.engine->finish();
        near.engine->finish();
        for (std::uint8_t f = 0; f < 5; ++f) {
            const Monitor& mm = f < 4 ? m : near;
            const FormulaReport& r = mm.engine->report(f < 4 ? f : 0);
            const double want = naive.rho(f);
            if (!r.rho0_final || !agrees(want, r.rho0)) {
                std::fprintf(stderr, "bench_monitor: n = %d %s: engine %g (final %d), naive %g\n", n,
                             mm.spec->formulas[f < 4 ? f : 0].name, static_cast<double>(r.rho0), r.rho0_final ? 1 : 0, want);
                return false;
            }
        }
        std::printf("agreement n = %5d: phi1 %.4f  phi2 %.4f  phi3 %.4f  phi4 %.4f  phi3_near %.4f (engine = naive)\n",
                    n, static_cast<double>(naive.rho(0)), static_cast<double>(naive.rho(1)),
                    static_cast<double>(naive.rho(2)), static_cast<double>(naive.rho(3)),
                    static_cast<double>(naive.rho(4)));
    }
    return true;
}

void set_counters(benchmark::State& st, int n, const std::string& formula) {
    st.SetComplexityN(n);
    st.counters["agent_samples_per_s"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
    if (formula == "phi1" || formula == "phi3_near") {
        const ScaledWorldSize size = scaled_world_size(n);
        const int queries = formula == "phi1" ? size.signals : size.ugvs;
        st.counters["ns_per_query"] = benchmark::Counter(
            static_cast<double>(queries) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    }
}

void bm_monitor(benchmark::State& st, std::string formula) {
    const int n = static_cast<int>(st.range(0));
    const World& w = world(n);
    Monitor m;
    if (!m.load(spec_for(formula, kFarTcS, kFarTfS, true), w.trace)) {
        st.SkipWithError("spec");
        return;
    }
    std::uint32_t k = 0;
    for (auto _ : st) {
        if (m.engine->samples() >= kRestartTicks) {
            st.PauseTiming();
            m.restart();
            st.ResumeTiming();
        }
        m.engine->step(*w.snaps[k++ % kFrames]);
    }
    if (m.engine->rejected_samples() != 0) st.SkipWithError("samples rejected");
    set_counters(st, n, formula);
}

void bm_naive(benchmark::State& st, std::string formula) {
    const int n = static_cast<int>(st.range(0));
    const World& w = world(n);
    Naive naive(formula, w.trace, kFarTcS, kFarTfS);
    naive.every_tick = true;
    std::uint32_t k = 0;
    for (auto _ : st) {
        naive.step(w.trace.samples[k++ % kFrames]);
        benchmark::DoNotOptimize(naive.phi1);
        benchmark::DoNotOptimize(naive.phi3);
        benchmark::DoNotOptimize(naive.phi3_near);
    }
    set_counters(st, n, formula);
}

// Console output plus, at the end, t ~ n^k per family by least squares on log-log.
class SlopeReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
            points_[r.run_name.function_name].push_back({static_cast<double>(r.complexity_n), r.GetAdjustedCPUTime()});
        }
        ConsoleReporter::ReportRuns(runs);
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        std::printf("\nfitted growth t ~ n^k (least squares over n = 10..10000, CPU time per tick):\n");
        for (const auto& [name, pts] : points_) {
            if (pts.size() < 2) continue;  // a filter left one n: nothing to fit
            double sx = 0, sy = 0, sxx = 0, sxy = 0;
            for (const auto& [n, t] : pts) {
                const double x = std::log(n), y = std::log(t);
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
            const double c = static_cast<double>(pts.size());
            const double k = (c * sxy - sx * sy) / (c * sxx - sx * sx);
            std::printf("  %-16s k = %.2f\n", name.c_str(), k);
        }
    }

private:
    std::map<std::string, std::vector<std::pair<double, double>>> points_;
};

}  // namespace

int main(int argc, char** argv) {
    if (!agree_first()) return 1;
    for (const std::string& f : kFormulas) {
        for (const char* kind : {"monitor", "naive"}) {
            const bool engine = std::string(kind) == "monitor";
            auto* b = benchmark::RegisterBenchmark((std::string(kind) + "/" + f).c_str(),
                                                   engine ? bm_monitor : bm_naive, f);
            for (int n : kAgents) b->Arg(n);
            b->Complexity(benchmark::oAuto)->Unit(benchmark::kMicrosecond);
        }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    SlopeReporter console;
    benchmark::RunSpecifiedBenchmarks(&console);
    benchmark::Shutdown();
    return 0;
}
