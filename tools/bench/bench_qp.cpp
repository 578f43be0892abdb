// bench_qp: solve time of the UGV-shaped dense QP, the general solver (DenseQp, dense_qp.hpp)
// and the diagonal special case the planner uses (DiagonalQp3, diagonal_qp3.hpp; BM_UgvQpBox
// with the box rows as its bounds, QpBoxProblem3, as the planner solves it), in
// firmware/planner/qp/,
// N = 3 (u_x, u_y, delta), H = diag(2, 2, 200), f = (-2 u_nom, 0):
//   M = 8:  3 obstacle CBF rows g_j'u_xy + delta >= -gamma h_j, velocity box (4 rows), delta >= 0
//   M = 16: the same plus 8 hard inter-vehicle rows g_k'u_xy >= -gamma h_k
// on 4096 pre-generated instances, cycled: "independent" (seeded random, unrelated to each
// other) or "smooth" (a periodic trajectory of 4096 control steps: u_nom turning, obstacles
// and neighbours drifting past), each solved cold (warm_start = false) or warm.
// Every solve is timed on its own with std::chrono::steady_clock (manual time, so the
// reported mean is the mean of those samples, clock overhead included); counters: p50_ns,
// p99_ns, max_ns of the per-solve times, timer_ns (the median of back-to-back clock reads,
// the overhead in each sample), solve_p50_ns = p50_ns - timer_ns, mean_iterations
// (active-set changes per solve), optimal (fraction of solves with status Optimal) and, for
// DiagonalQp3, general_path (fraction handed to DenseQp). The solvers are compared on
// solve_p50_ns.
//   bench_qp [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"
#include "planner/ugv_planner.hpp"

using namespace fleet::planner::qp;

namespace {

constexpr int kInstances = 4096;  // a power of two: the cycle index is masked
constexpr float kUmax = 1.5f;
constexpr float kGamma = 1.0f;
constexpr double kTwoPi = 6.283185307179586;

struct UgvParams {
    float unom[2];
    float obs_g[3][2];
    float obs_h[3];
    float veh_g[8][2];
    float veh_h[8];
};

template <int M>
QpProblem<3, M> build(const UgvParams& q) {
    static_assert(M == 8 || M == 16, "3 CBF rows + box + delta, optionally 8 inter-vehicle rows");
    QpProblem<3, M> p;
    p.H.setZero();
    p.H(0, 0) = 2.0f;
    p.H(1, 1) = 2.0f;
    p.H(2, 2) = 200.0f;
    p.f << -2.0f * q.unom[0], -2.0f * q.unom[1], 0.0f;
    p.A.setZero();
    p.b.setZero();
    for (int j = 0; j < 3; ++j) {
        p.A.row(j) << q.obs_g[j][0], q.obs_g[j][1], 1.0f;
        p.b(j) = -kGamma * q.obs_h[j];
    }
    p.A(3, 0) = 1.0f;
    p.A(4, 0) = -1.0f;
    p.A(5, 1) = 1.0f;
    p.A(6, 1) = -1.0f;
    for (int i = 3; i < 7; ++i) p.b(i) = -kUmax;
    p.A(7, 2) = 1.0f;
    if constexpr (M == 16) {
        for (int k = 0; k < 8; ++k) {
            p.A(8 + k, 0) = q.veh_g[k][0];
            p.A(8 + k, 1) = q.veh_g[k][1];
            p.b(8 + k) = -kGamma * q.veh_h[k];
        }
    }
    p.rows = M;
    return p;
}

/// Seeded random, unrelated instances: u_nom in [-3, 3]^2, barrier gradients of random
/// direction and length [0.5, 2], obstacle barriers h in [-0.5, 2] (some already violated:
/// the slack takes it), neighbour barriers h in [0, 2] (u_xy = 0 always feasible).
UgvParams random_params(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    auto dir = [&](float* g) {
        const float a = static_cast<float>(kTwoPi) * unit(rng);
        const float len = 0.5f + 1.5f * unit(rng);
        g[0] = len * std::cos(a);
        g[1] = len * std::sin(a);
    };
    UgvParams q{};
    q.unom[0] = -3.0f + 6.0f * unit(rng);
    q.unom[1] = -3.0f + 6.0f * unit(rng);
    for (int j = 0; j < 3; ++j) {
        dir(q.obs_g[j]);
        q.obs_h[j] = -0.5f + 2.5f * unit(rng);
    }
    for (int k = 0; k < 8; ++k) {
        dir(q.veh_g[k]);
        q.veh_h[k] = 2.0f * unit(rng);
    }
    return q;
}

/// Step s of a trajectory periodic in kInstances steps (integer frequencies), so cycling
/// through the instances never jumps.
UgvParams smooth_params(int s) {
    const double t = kTwoPi * static_cast<double>(s) / kInstances;
    auto wave = [t](int k, double phase) { return std::sin(static_cast<double>(k) * t + phase); };
    UgvParams q{};
    q.unom[0] = static_cast<float>(2.5 * std::cos(3.0 * t));
    q.unom[1] = static_cast<float>(2.5 * std::sin(2.0 * t));
    for (int j = 0; j < 3; ++j) {
        const double a = static_cast<double>(j + 1) * t + 2.1 * j;
        q.obs_g[j][0] = static_cast<float>((1.0 + 0.5 * wave(5, j)) * std::cos(a));
        q.obs_g[j][1] = static_cast<float>((1.0 + 0.5 * wave(5, j)) * std::sin(a));
        q.obs_h[j] = static_cast<float>(0.6 + 0.9 * wave(7 + j, 0.3 * j));
    }
    for (int k = 0; k < 8; ++k) {
        const double a = 2.0 * t + 0.785 * k;
        q.veh_g[k][0] = static_cast<float>(std::cos(a));
        q.veh_g[k][1] = static_cast<float>(std::sin(a));
        q.veh_h[k] = static_cast<float>(1.0 + 0.9 * wave(4 + k % 3, k));
    }
    return q;
}

template <int M>
std::vector<QpProblem<3, M>> instances(bool smooth) {
    std::vector<QpProblem<3, M>> out;
    out.reserve(kInstances);
    std::mt19937 rng(20240601u);
    for (int s = 0; s < kInstances; ++s) out.push_back(build<M>(smooth ? smooth_params(s) : random_params(rng)));
    return out;
}

double percentile(std::vector<double>& v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

/// The median of 20 000 back-to-back steady_clock reads, in ns: what each timed sample
/// carries besides the solve.
double timer_overhead_ns() {
    std::vector<double> v(20000);
    for (double& x : v) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto t1 = std::chrono::steady_clock::now();
        x = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
    return percentile(v, 0.5);
}

/// Whether the last solve went to the general solver (DiagonalQp3 only).
template <int M>
bool took_general_path(const DenseQp<3, M>&) { return true; }
template <int M>
bool took_general_path(const DiagonalQp3<M>& s) { return s.last_path() == QpPath::General; }

/// The same instances with the velocity box and delta >= 0 (rows 3..7 of build()) as bounds;
/// the CBF rows (and the vehicle rows) general, in MG rows.
template <int M, int MG>
std::vector<QpBoxProblem3<MG>> box_instances(bool smooth) {
    std::vector<QpBoxProblem3<MG>> out;
    out.reserve(kInstances);
    for (const QpProblem<3, M>& p : instances<M>(smooth)) {
        QpBoxProblem3<MG> q;
        q.H = p.H;
        q.f = p.f;
        q.A.setZero();
        q.b.setZero();
        int r = 0;
        for (int i = 0; i < M; ++i) {
            if (i >= 3 && i < 8) continue;
            q.A.row(r) = p.A.row(i);
            q.b(r++) = p.b(i);
        }
        q.rows = r;
        q.lo << p.b(3), p.b(5), p.b(7);  // u_x >= b_3, u_y >= b_5, delta >= b_7
        q.hi << -p.b(4), -p.b(6), std::numeric_limits<float>::infinity();
        out.push_back(q);
    }
    return out;
}

/// state.range(1): 0 cold, 1 warm; `problems` independent or smooth (state.range(0)).
template <class Solver, class Problem, class Solution>
void run_qp(benchmark::State& state, const std::vector<Problem>& problems) {
    const bool warm = state.range(1) != 0;
    Solver solver;
    solver.prepare(problems[0].H);
    Solution out;
    std::vector<double> samples;
    samples.reserve(static_cast<std::size_t>(state.max_iterations));
    std::uint64_t iterations = 0, optimal = 0, general = 0, solves = 0;
    std::size_t i = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        solver.solve(problems[i], out, warm);
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(out);
        const double seconds = std::chrono::duration<double>(t1 - t0).count();
        state.SetIterationTime(seconds);
        samples.push_back(seconds * 1e9);
        iterations += out.iterations;
        optimal += out.status == QpStatus::Optimal ? 1u : 0u;
        general += took_general_path(solver) ? 1u : 0u;
        ++solves;
        i = (i + 1) & (kInstances - 1);
    }
    const double n = static_cast<double>(solves == 0 ? 1 : solves);
    double max_ns = 0.0;
    for (double v : samples) max_ns = std::max(max_ns, v);
    static const double timer_ns = timer_overhead_ns();
    const double p50 = percentile(samples, 0.50);
    state.counters["p50_ns"] = p50;
    state.counters["timer_ns"] = timer_ns;
    state.counters["solve_p50_ns"] = p50 - timer_ns;
    state.counters["p99_ns"] = percentile(samples, 0.99);
    state.counters["max_ns"] = max_ns;
    state.counters["mean_iterations"] = static_cast<double>(iterations) / n;
    state.counters["optimal"] = static_cast<double>(optimal) / n;
    state.counters["general_path"] = static_cast<double>(general) / n;
}

/// state.range(0): 0 independent, 1 smooth; state.range(1): 0 cold, 1 warm.
template <class Solver, int M>
void run_ugv_qp(benchmark::State& state) {
    run_qp<Solver, QpProblem<3, M>, QpSolution<3, M>>(state, instances<M>(state.range(0) != 0));
}

/// The general solver, DenseQp<3, M>.
template <int M>
void BM_UgvQp(benchmark::State& state) { run_ugv_qp<DenseQp<3, M>, M>(state); }
/// The diagonal-H special case, DiagonalQp3<M>, on the same instances (general_path: the
/// fraction of solves it handed to DenseQp).
template <int M>
void BM_UgvQpDiagonal(benchmark::State& state) { run_ugv_qp<DiagonalQp3<M>, M>(state); }
/// DiagonalQp3 with the box rows as its bounds (QpBoxProblem3), as the planner solves it.
template <int M>
void BM_UgvQpBox(benchmark::State& state) {
    constexpr int kGeneral = M == 8 ? 4 : 12;  // 3 CBF rows (+ 8 vehicle rows), a multiple of 4
    run_qp<DiagonalQp3<kGeneral>, QpBoxProblem3<kGeneral>, QpBoxSolution3<kGeneral>>(
        state, box_instances<M, kGeneral>(state.range(0) != 0));
}

}  // namespace

// (a) independent instances, 3 CBF rows + boxes (M = 8), cold and warm from the previous (unrelated) one
// (b) a smooth sequence, warm (and cold for comparison)
// (c) the same with 8 inter-vehicle rows (M = 16)
BENCHMARK(BM_UgvQp<8>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
BENCHMARK(BM_UgvQp<16>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
BENCHMARK(BM_UgvQpDiagonal<8>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
BENCHMARK(BM_UgvQpDiagonal<16>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
BENCHMARK(BM_UgvQpBox<8>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
BENCHMARK(BM_UgvQpBox<16>)->ArgNames({"smooth", "warm"})->Args({0, 0})->Args({0, 1})->Args({1, 1})->Args({1, 0})->UseManualTime();
// One whole UGV planner step (barrier, rows, QP, fallback checks) along a drive from the
// base past the default scenario's three obstacles, the trajectory integrated in the loop.
void BM_UgvPlannerStep(benchmark::State& state) {
    using namespace fleet::planner;
    const ObstacleState obs[3] = {{55.0f, 15.0f, 5.0f, 0.0f, 0.0f}, {80.0f, 22.0f, 5.0f, 0.0f, 0.0f},
                                  {60.0f, 45.0f, 5.0f, 0.0f, 0.0f}};
    UgvPlanner planner{PlannerParams{}};
    float x = 80.0f, y = 0.0f;
    int k = 0;
    std::uint64_t iterations = 0, steps = 0;
    for (auto _ : state) {
        if (++k == 1000) {  // restart the drive: keep the obstacle phase in the sample
            k = 0;
            x = 80.0f;
            y = 0.0f;
            planner.reset();
        }
        PlannerInput in;
        in.x_m = x;
        in.y_m = y;
        in.has_target = true;
        in.target_x_m = 45.0f;
        in.target_y_m = 80.0f;
        in.obstacles = obs;
        in.obstacle_count = 3;
        const PlannerOutput out = planner.step(in);
        benchmark::DoNotOptimize(out);
        x += 0.1f * out.vel_x_mps;
        y += 0.1f * out.vel_y_mps;
        iterations += out.qp_iterations;
        ++steps;
    }
    state.counters["qp_iterations"] = static_cast<double>(iterations) / static_cast<double>(steps);
}
BENCHMARK(BM_UgvPlannerStep);

BENCHMARK_MAIN();
