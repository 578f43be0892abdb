// bench_coverage: time of the coverage step (paper setup: 20 UAVs, r_s = 50 m, three
// signals) at the 1 m and 0.5 m grids, per UAV and for the whole fleet, next to the
// brute-force double-precision reference (every grid point, every neighbour) in the
// same run. Prints figures; passes or fails nothing.
//   bench_coverage [--benchmark_format=json]
// Two fleet states: "spread" (seeded random start) and "converged" (after 100 s of the
// closed loop, the configuration the step spends most of a mission in).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "coverage/coverage_controller.hpp"
#include "coverage_reference.hpp"

using namespace fleet::coverage;

namespace {

constexpr int kUavs = 20;

SignalSet paper_signals() {
    SignalSet s;
    s.add(Signal{0, 25.0f, 25.0f, 10.0f});
    s.add(Signal{1, 80.0f, 40.0f, std::sqrt(110.0f)});
    s.add(Signal{2, 40.0f, 80.0f, std::sqrt(150.0f)});
    return s;
}

template <int N>
struct Fleet {
    CoverageController<N>* ctrl[kUavs];
    Neighbour pos[kUavs];

    explicit Fleet(bool converged) {
        const SignalSet signals = paper_signals();
        for (auto& c : ctrl) {
            c = new CoverageController<N>(CoverageParams{});
            c->update_signals(signals);
        }
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0.0f, 100.0f);
        for (int i = 0; i < kUavs; ++i) pos[i] = Neighbour{static_cast<std::uint8_t>(i), u(rng), u(rng)};
        for (int k = 0; converged && k < 1000; ++k) step_all(true);
    }
    ~Fleet() {
        for (auto* c : ctrl) delete c;
    }
    Fleet(const Fleet&) = delete;
    Fleet& operator=(const Fleet&) = delete;

    void step_all(bool integrate) {
        float vx[kUavs], vy[kUavs];
        for (int i = 0; i < kUavs; ++i) {
            const CoverageOutput out = ctrl[i]->step(static_cast<std::uint8_t>(i), pos[i].x_m, pos[i].y_m, pos, kUavs);
            vx[i] = out.vel_x_mps;
            vy[i] = out.vel_y_mps;
        }
        for (int i = 0; integrate && i < kUavs; ++i) {
            pos[i].x_m += 0.1f * vx[i];
            pos[i].y_m += 0.1f * vy[i];
        }
    }
};

template <int N>
void BM_UavStep(benchmark::State& state) {
    Fleet<N> fleet(state.range(0) != 0);
    int i = 0;
    std::uint64_t points = 0, steps = 0;
    for (auto _ : state) {
        const CoverageOutput out =
            fleet.ctrl[i]->step(static_cast<std::uint8_t>(i), fleet.pos[i].x_m, fleet.pos[i].y_m, fleet.pos, kUavs);
        benchmark::DoNotOptimize(out);
        points += out.cell_points;
        ++steps;
        i = (i + 1) % kUavs;
    }
    state.counters["cell_points"] = static_cast<double>(points) / static_cast<double>(steps);
    state.counters["state_bytes"] = static_cast<double>(sizeof(CoverageController<N>));
}

template <int N>
void BM_FleetStep(benchmark::State& state) {
    Fleet<N> fleet(state.range(0) != 0);
    for (auto _ : state) fleet.step_all(false);
    state.counters["uavs"] = kUavs;
}

template <int N>
void BM_ReferenceUavStep(benchmark::State& state) {
    Fleet<N> fleet(state.range(0) != 0);
    const SignalSet signals = paper_signals();
    Signal sig[3] = {signals[0], signals[1], signals[2]};
    reference::ReferenceCell cell;
    int i = 0;
    for (auto _ : state) {
        reference::ReferenceInput in;
        in.cells_per_side = N;
        in.self_id = static_cast<std::uint8_t>(i);
        in.x_m = fleet.pos[i].x_m;
        in.y_m = fleet.pos[i].y_m;
        Neighbour others[kUavs];
        std::size_t n = 0;
        for (int j = 0; j < kUavs; ++j) {
            if (j != i) others[n++] = fleet.pos[j];
        }
        in.others = others;
        in.other_count = n;
        in.signals = sig;
        in.signal_count = 3;
        reference::reference_cell(in, cell);
        benchmark::DoNotOptimize(cell.mass);
        i = (i + 1) % kUavs;
    }
}

}  // namespace

BENCHMARK(BM_UavStep<100>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK(BM_UavStep<200>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK(BM_FleetStep<100>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK(BM_FleetStep<200>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK(BM_ReferenceUavStep<100>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK(BM_ReferenceUavStep<200>)->ArgName("converged")->Arg(0)->Arg(1);
BENCHMARK_MAIN();
