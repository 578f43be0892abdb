// Closed loop of the coverage layer with an in-test first-order integrator (eq. 5),
// the paper's default scenario (§4): 20 UAVs from seeded random starts, three signals,
// kappa_a = 0.6, 10 Hz, t_c = 100 s.
//
// Lyapunov function V = 1/2 sum |x_i - c_Vi|^2 (Theorem 1). With grid quadrature c_V is
// piecewise constant in the positions: when a boundary grid point changes owner the
// centroid jumps by up to ~h, so V may rise by a bounded amount in one step. Stated
// tolerance: a rise of at most kStepRiseM2 in any step, 10-second window means of V
// never rising by more than kWindowRiseM2, and V(t_c) below 1 % of V(0).
#include <cmath>
#include <cstdint>
#include <random>

#include "CppUTest/TestHarness.h"
#include "coverage/coverage_controller.hpp"

using namespace fleet::coverage;

namespace {

constexpr int kUavs = 20;
constexpr float kPeriodS = 0.1f;
constexpr int kStepsToTc = 1000;  // t_c = 100 s
constexpr double kEpsilonM = 0.15;
constexpr double kStepRiseM2 = 1.5;
constexpr double kWindowRiseM2 = 0.05;

// 20 controllers of 42 KB each: on the heap, freed before the test ends.
struct Fleet {
    explicit Fleet(const CoverageParams& params) {
        for (auto& c : ctrl) c = new CoverageController<100>(params);
    }
    ~Fleet() {
        for (auto* c : ctrl) delete c;
    }
    Fleet(const Fleet&) = delete;
    Fleet& operator=(const Fleet&) = delete;
    CoverageController<100>* ctrl[kUavs];
};

struct SignalSpec {
    float x, y, var;
};
constexpr SignalSpec kPaperSignals[] = {{25, 25, 100}, {80, 40, 110}, {40, 80, 150}};

struct LoopResult {
    double v0 = 0, v_end = 0, worst_step_rise = 0, worst_window_rise = -1e9;
    int steps_to_epsilon = -1;            // first step with every UAV within epsilon of c_V
    double worst_final_error = 0;         // max_i |x_i - c_Vi| at t_c
    bool signal_covered[3] = {};          // some UAV within 3 sigma at some t in [0, t_c]
    bool finite = true;
};

LoopResult run(std::uint32_t seed, NeighbourMode mode) {
    CoverageParams params;
    params.mode = mode;
    params.period_s = kPeriodS;
    SignalSet signals;
    for (std::uint8_t k = 0; k < 3; ++k) {
        signals.add(Signal{k, kPaperSignals[k].x, kPaperSignals[k].y, std::sqrt(kPaperSignals[k].var)});
    }
    Fleet fleet(params);
    CoverageController<100>** ctrl = fleet.ctrl;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 100.0f);
    float x[kUavs], y[kUavs];
    for (int i = 0; i < kUavs; ++i) {
        x[i] = u(rng);
        y[i] = u(rng);
        ctrl[i]->update_signals(signals);
    }
    LoopResult r;
    double prev_v = -1, window_sum = 0, prev_window_mean = -1;
    for (int k = 0; k <= kStepsToTc; ++k) {
        Neighbour heard[kUavs];
        for (int i = 0; i < kUavs; ++i) heard[i] = Neighbour{static_cast<std::uint8_t>(i), x[i], y[i]};
        float vx[kUavs], vy[kUavs];
        double v = 0, worst = 0;
        for (int i = 0; i < kUavs; ++i) {
            // heard[] includes the UAV itself; the controller drops its own ID.
            const CoverageOutput out = ctrl[i]->step(static_cast<std::uint8_t>(i), x[i], y[i], heard, kUavs);
            vx[i] = out.vel_x_mps;
            vy[i] = out.vel_y_mps;
            r.finite = r.finite && std::isfinite(vx[i]) && std::isfinite(vy[i]);
            const double ex = x[i] - out.moments.centroid_x_m, ey = y[i] - out.moments.centroid_y_m;
            v += 0.5 * (ex * ex + ey * ey);
            worst = std::fmax(worst, std::sqrt(ex * ex + ey * ey));
        }
        for (int s = 0; s < 3; ++s) {
            const double three_sigma = 3.0 * std::sqrt(kPaperSignals[s].var);
            for (int i = 0; i < kUavs; ++i) {
                if (std::hypot(x[i] - kPaperSignals[s].x, y[i] - kPaperSignals[s].y) <= three_sigma) {
                    r.signal_covered[s] = true;
                }
            }
        }
        if (k == 0) r.v0 = v;
        if (prev_v >= 0) r.worst_step_rise = std::fmax(r.worst_step_rise, v - prev_v);
        prev_v = v;
        if (r.steps_to_epsilon < 0 && worst <= kEpsilonM) r.steps_to_epsilon = k;
        window_sum += v;
        if (k % 100 == 99) {
            const double mean = window_sum / 100.0;
            if (prev_window_mean >= 0) r.worst_window_rise = std::fmax(r.worst_window_rise, mean - prev_window_mean);
            prev_window_mean = mean;
            window_sum = 0;
        }
        r.v_end = v;
        r.worst_final_error = worst;
        for (int i = 0; i < kUavs; ++i) {  // exact discretisation of x' = u over one period
            x[i] += vx[i] * kPeriodS;
            y[i] += vy[i] * kPeriodS;
        }
    }
    return r;
}

void check_paper_scenario(NeighbourMode mode, std::uint32_t first_seed, int runs) {
    for (int n = 0; n < runs; ++n) {
        const std::uint32_t seed = first_seed + static_cast<std::uint32_t>(n);
        const LoopResult r = run(seed, mode);
        char msg[200];
        std::snprintf(msg, sizeof msg, "seed %u: V0 %.2f V(tc) %.4f step rise %.3f window rise %.4f eps at step %d",
                      seed, r.v0, r.v_end, r.worst_step_rise, r.worst_window_rise, r.steps_to_epsilon);
        CHECK_TEXT(r.finite, msg);
        CHECK_TEXT(r.worst_step_rise <= kStepRiseM2, msg);
        CHECK_TEXT(r.worst_window_rise <= kWindowRiseM2, msg);
        CHECK_TEXT(r.v_end <= 0.01 * r.v0, msg);
        // phi2: every UAV within epsilon of its centroid before t_c.
        CHECK_TEXT(r.steps_to_epsilon >= 0 && r.steps_to_epsilon < kStepsToTc, msg);
        // phi1: every signal had a UAV within 3 sigma during [0, t_c].
        CHECK_TEXT(r.signal_covered[0] && r.signal_covered[1] && r.signal_covered[2], msg);
    }
}

}  // namespace

TEST_GROUP(CoverageClosedLoop){};

TEST(CoverageClosedLoop, PaperScenarioBusNeighboursConverges) { check_paper_scenario(NeighbourMode::Bus, 1, 8); }

TEST(CoverageClosedLoop, PaperScenarioRangeNeighboursConverges) { check_paper_scenario(NeighbourMode::Range, 101, 4); }

TEST(CoverageClosedLoop, SpeedAndRateLimitsHoldEveryStep) {
    CoverageParams params;
    SignalSet signals;
    signals.add(Signal{0, 40.0f, 40.0f, 8.0f});  // 49.5 m away: just inside r_s
    CoverageController<100> ctrl(params);
    ctrl.update_signals(signals);
    float x = 5.0f, y = 5.0f, last_vx = 0.0f, last_vy = 0.0f;
    for (int k = 0; k < 600; ++k) {
        const CoverageOutput out = ctrl.step(0, x, y, nullptr, 0);
        const double speed = std::hypot(out.vel_x_mps, out.vel_y_mps);
        const double accel = std::hypot(out.vel_x_mps - last_vx, out.vel_y_mps - last_vy) / params.period_s;
        CHECK(speed <= params.max_speed_mps * (1.0 + 1e-5));
        CHECK(accel <= params.max_accel_mps2 * (1.0 + 1e-4));
        last_vx = out.vel_x_mps;
        last_vy = out.vel_y_mps;
        x += out.vel_x_mps * params.period_s;
        y += out.vel_y_mps * params.period_s;
    }
    // Far from its centroid the UAV cruises at the limit and ends up near the signal.
    CHECK(std::hypot(x - 40.0, y - 40.0) < 5.0);
}
