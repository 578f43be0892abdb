// AdvicePolicy (firmware/guidance/advice_policy.hpp): warning/critical from the predicted time
// to zero, the ramped margin and its barrier floor, hysteresis, the trend under noise, non-finite
// samples, parameter validation.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "guidance/advice_policy.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::guidance;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kTol = 1e-6;

// Standard normal from a seeded mt19937 (Box-Muller; no library distribution, so the
// sequence is the same on every standard library).
struct Gauss {
    std::mt19937 gen;
    explicit Gauss(std::uint32_t seed) : gen(seed) {}
    double uniform() { return (static_cast<double>(gen()) + 0.5) / 4294967296.0; }
    double next() {
        const double u1 = uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }
};

// Least-squares slope of v over times 0, T, 2T, ... in double.
double ls_slope(const std::vector<double>& v, double period) {
    const double n = static_cast<double>(v.size());
    double st = 0, sv = 0, stt = 0, stv = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double t = static_cast<double>(i) * period;
        st += t;
        sv += v[i];
        stt += t * t;
        stv += t * v[i];
    }
    return (n * stv - st * sv) / (n * stt - st * st);
}

// The ramp's rules between two consecutive advices.
void check_ramp(const Advice& before, const Advice& now, const AdviceParams& p) {
    const double step = static_cast<double>(p.margin_rate_mps) * p.period_s;
    const double m0 = before.margin_add_m, m1 = now.margin_add_m;
    CHECK(std::fabs(m1 - m0) <= step + kTol);
    CHECK(m1 >= -kTol);
    CHECK(m1 <= p.margin_max_m + kTol);
    if (m1 > m0 + kTol) {
        // Grew: the barrier at the current state keeps the floor.
        CHECK(static_cast<double>(now.rho_m) - p.base_margin_m - m1 >= p.barrier_floor_m - kTol);
        CHECK(m1 <= std::fmax(m0, static_cast<double>(now.rho_m) - p.base_margin_m - p.barrier_floor_m) + kTol);
    }
}

// The gain scale between two consecutive advices: within [gamma_scale, 1], at gamma_scale only
// while critical, moving by at most (1 - gamma_scale) over the margin's full ramp time.
void check_gamma(const Advice& before, const Advice& now, const AdviceParams& p) {
    const double ramp_ticks = static_cast<double>(p.margin_max_m) / p.margin_rate_mps / p.period_s;
    const double step = (1.0 - p.gamma_scale) / (ramp_ticks > 1.0 ? ramp_ticks : 1.0);
    CHECK(now.gamma_scale >= p.gamma_scale - kTol);
    CHECK(now.gamma_scale <= 1.0 + kTol);
    CHECK(std::fabs(static_cast<double>(now.gamma_scale) - before.gamma_scale) <= step + kTol);
    if (now.gamma_scale <= p.gamma_scale + kTol) CHECK(now.level == AdviceLevel::Critical);
    if (now.level == AdviceLevel::Critical) CHECK(now.gamma_scale <= before.gamma_scale);
    else CHECK(now.gamma_scale >= before.gamma_scale);
}

}  // namespace

TEST_GROUP(AdvicePolicy){};

TEST(AdvicePolicy, ConstantApproachWarnsThenGoesCriticalAtThePredictedTimes) {
    const AdviceParams p;  // warning 0.5, horizon 3 s, T = 0.1 s
    const double rate = -0.2;
    AdvicePolicy policy;
    Advice prev;
    int first_warning = -1, first_critical = -1;
    for (int k = 0; k <= 260; ++k) {
        const double rho = 5.0 + rate * 0.1 * k;
        const Advice a = policy.step(static_cast<float>(rho), p);
        if (k >= 1) DOUBLES_EQUAL(rate, a.rate_mps, 1e-3);
        // Expected from the formula, in double; ticks on a threshold are left out.
        const double ttz = k >= 1 ? rho / -rate : -1.0;
        const bool near = std::fabs(ttz - p.horizon_s) < 1e-3 || std::fabs(ttz - 0.5 * p.horizon_s) < 1e-3 ||
                          std::fabs(rho - p.warning_level_m) < 1e-4 || std::fabs(rho - 0.5 * p.warning_level_m) < 1e-4;
        if (!near) {
            AdviceLevel want = AdviceLevel::Clear;
            if (rho < 0.5 * p.warning_level_m || (ttz >= 0 && ttz < 0.5 * p.horizon_s)) want = AdviceLevel::Critical;
            else if (rho < p.warning_level_m || (ttz >= 0 && ttz < p.horizon_s)) want = AdviceLevel::Warning;
            LONGS_EQUAL(static_cast<int>(want), static_cast<int>(a.level));
        }
        if (a.level != AdviceLevel::Clear && first_warning < 0) first_warning = k;
        if (a.level == AdviceLevel::Critical && first_critical < 0) first_critical = k;
        if (first_critical < 0) DOUBLES_EQUAL(1.0, a.gamma_scale, 0.0);  // untouched until critical
        check_gamma(prev, a, p);
        if (a.level == AdviceLevel::Clear) DOUBLES_EQUAL(0.0, a.margin_add_m, 0.0);
        check_ramp(prev, a, p);
        prev = a;
    }
    // rho / 0.2 < 3 s from rho < 0.6 m (k > 220); < 1.5 s from rho < 0.3 m (k > 235).
    CHECK(first_warning == 220 || first_warning == 221);
    CHECK(first_critical == 235 || first_critical == 236);
    CHECK(prev.margin_add_m > 0.0f);
    // Critical since tick ~236: the gain has reached its scale (full ramp: 16 ticks).
    DOUBLES_EQUAL(p.gamma_scale, prev.gamma_scale, 1e-6);
}

TEST(AdvicePolicy, GainScaleRampsInWhileCriticalAndBackOutAfter) {
    const AdviceParams p;  // ramp time margin_max / margin_rate = 1.6 s = 16 ticks
    AdvicePolicy policy;
    Advice prev;
    for (int k = 0; k < 30; ++k) {
        const Advice a = policy.step(0.2f, p);  // below warning / 2
        CHECK(a.level == AdviceLevel::Critical);
        check_gamma(prev, a, p);
        if (k == 0) CHECK(a.gamma_scale < 1.0f);
        prev = a;
    }
    DOUBLES_EQUAL(p.gamma_scale, prev.gamma_scale, 1e-6);
    for (int k = 0; k < 30; ++k) {
        const Advice a = policy.step(0.7f, p);  // between the levels: warning, no longer critical
        CHECK(a.level == AdviceLevel::Warning);
        check_gamma(prev, a, p);
        prev = a;
    }
    DOUBLES_EQUAL(1.0, prev.gamma_scale, 1e-6);
}

TEST(AdvicePolicy, MarginRampsToMaxWhenThereIsRoom) {
    const AdviceParams p;  // margin_max 0.4, step 0.025 per tick
    AdvicePolicy policy;
    Advice prev;
    for (int k = 0; k < 30; ++k) {
        const Advice a = policy.step(0.45f, p);  // below warning, room 0.45 - 0.02 - 0.02 = 0.41
        CHECK(a.level == AdviceLevel::Warning);
        check_ramp(prev, a, p);
        // Full steps until margin_max: 0.025 (k + 1), reached at tick 15.
        DOUBLES_EQUAL(std::fmin(0.025 * (k + 1), 0.4), a.margin_add_m, 1e-5);
        prev = a;
    }
    DOUBLES_EQUAL(p.margin_max_m, prev.margin_add_m, 1e-6);
}

TEST(AdvicePolicy, MarginNeverGrowsIntoTheBarrierFloor) {
    const AdviceParams p;
    AdvicePolicy policy;
    Advice prev;
    for (int k = 0; k < 40; ++k) {
        const Advice a = policy.step(0.3f, p);  // room 0.26 < margin_max
        check_ramp(prev, a, p);
        CHECK(a.margin_add_m <= 0.26f + 1e-6f);
        prev = a;
    }
    DOUBLES_EQUAL(0.26, prev.margin_add_m, 1e-5);  // as far as the floor lets it
    // A granted margin is held when the UGV presses on it, not cut.
    for (int k = 0; k < 20; ++k) {
        const Advice a = policy.step(0.15f, p);
        check_ramp(prev, a, p);
        DOUBLES_EQUAL(0.26, a.margin_add_m, 1e-5);
        prev = a;
    }
}

TEST(AdvicePolicy, HysteresisHoldsBetweenLevelsAndClearsAboveThenRampsDown) {
    const AdviceParams p;  // warning 0.5, clear 1.0
    AdvicePolicy policy;
    Advice prev;
    for (int k = 0; k < 20; ++k) {
        prev = policy.step(0.4f, p);
        CHECK(prev.level == AdviceLevel::Warning);
    }
    // Between warning_level and clear_level: the advice stays, and the margin keeps ramping.
    for (int k = 0; k < 30; ++k) {
        const Advice a = policy.step(0.8f, p);
        CHECK(a.level == AdviceLevel::Warning);
        check_ramp(prev, a, p);
        CHECK(a.margin_add_m >= prev.margin_add_m);
        prev = a;
    }
    DOUBLES_EQUAL(p.margin_max_m, prev.margin_add_m, 1e-6);
    // Above clear_level and rising: clear at once, margin down by margin_rate * T per tick.
    const double step = static_cast<double>(p.margin_rate_mps) * p.period_s;
    for (int k = 0; k < 25; ++k) {
        const Advice a = policy.step(1.2f, p);
        CHECK(a.level == AdviceLevel::Clear);
        DOUBLES_EQUAL(1.0, a.gamma_scale, 0.0);  // never critical here
        DOUBLES_EQUAL(std::fmax(0.0, p.margin_max_m - step * (k + 1)), a.margin_add_m, 1e-5);
        prev = a;
    }
    DOUBLES_EQUAL(0.0, prev.margin_add_m, 0.0);
}

TEST(AdvicePolicy, AboveClearLevelButFallingToWarningWithinHorizonKeepsTheAdvice) {
    AdviceParams p;
    p.trend_ticks = 2;  // rate = one-tick difference: the rates below are exact
    AdvicePolicy policy;
    CHECK(policy.step(1.28f, p).level == AdviceLevel::Clear);
    const Advice w = policy.step(1.23f, p);  // -0.5 m/s: zero in 2.46 s < horizon
    CHECK(w.level == AdviceLevel::Warning);
    // -0.3 m/s at 1.2 m: zero in 4 s (beyond the horizon), but 0.3 m < warning in 3 s.
    const Advice h = policy.step(1.2f, p);
    DOUBLES_EQUAL(-0.3, h.rate_mps, 1e-3);
    CHECK(h.time_to_zero_s > p.horizon_s);
    CHECK(h.level == AdviceLevel::Warning);
    CHECK(policy.step(1.2f, p).level == AdviceLevel::Clear);  // stopped falling
}

TEST(AdvicePolicy, TrendUnderNoiseIsLeastSquaresAndBeatsOneTickDifference) {
    const AdviceParams p;  // trend over 10 ticks
    Gauss g(20240611u);
    AdvicePolicy policy;
    std::vector<double> rho;
    double err_ls = 0.0, err_diff = 0.0;
    int compared = 0;
    for (int k = 0; k < 60; ++k) {
        const double t = 0.1 * k;
        const float r = static_cast<float>(2.0 - 0.3 * t + 0.02 * g.next());
        rho.push_back(r);
        const Advice a = policy.step(r, p);
        // The policy's rate is the least-squares slope over the last min(k + 1, 10) samples.
        const std::size_t n = rho.size() < p.trend_ticks ? rho.size() : p.trend_ticks;
        if (n >= 2) {
            const std::vector<double> last(rho.end() - static_cast<std::ptrdiff_t>(n), rho.end());
            DOUBLES_EQUAL(ls_slope(last, p.period_s), a.rate_mps, 2e-3);
        }
        if (k + 1 >= p.trend_ticks) {
            DOUBLES_EQUAL(-0.3, a.rate_mps, 0.1);
            err_ls += std::fabs(a.rate_mps + 0.3);
            err_diff += std::fabs((rho[k] - rho[k - 1]) / 0.1 + 0.3);
            ++compared;
        }
    }
    err_ls /= compared;
    err_diff /= compared;
    // sigma 0.02 m: slope over 10 ticks ~0.02 m/s, one-tick difference ~0.28 m/s.
    CHECK(err_ls < 0.05);
    CHECK(err_diff > 0.1);
    CHECK(err_ls * 3.0 < err_diff);
}

TEST(AdvicePolicy, NonFiniteRhoHoldsTheAdviceAndResetsTheTrend) {
    const AdviceParams p;
    AdvicePolicy policy;
    Advice held;
    for (int k = 0; k < 20; ++k) held = policy.step(static_cast<float>(0.8 - 0.03 * k), p);
    CHECK(held.level != AdviceLevel::Clear);
    CHECK(held.rate_mps < -0.2f);
    for (float bad : {kNaN, kInf, -kInf}) {
        const Advice a = policy.step(bad, p);
        LONGS_EQUAL(static_cast<int>(held.level), static_cast<int>(a.level));
        DOUBLES_EQUAL(held.margin_add_m, a.margin_add_m, 0.0);
        DOUBLES_EQUAL(held.gamma_scale, a.gamma_scale, 0.0);
        DOUBLES_EQUAL(held.rho_m, a.rho_m, 0.0);
        DOUBLES_EQUAL(held.rate_mps, a.rate_mps, 0.0);
        CHECK(std::isfinite(a.margin_add_m) && std::isfinite(a.rate_mps));
        DOUBLES_EQUAL(held.margin_add_m, policy.last().margin_add_m, 0.0);
    }
    // The trend restarts: rate 0 on the next sample, then the two-sample difference.
    const Advice first = policy.step(0.3f, p);
    DOUBLES_EQUAL(0.0, first.rate_mps, 0.0);
    DOUBLES_EQUAL(-1.0, first.time_to_zero_s, 0.0);
    const Advice second = policy.step(0.28f, p);
    DOUBLES_EQUAL(-0.2, second.rate_mps, 1e-4);
}

TEST(AdvicePolicy, ParamsValidation) {
    CHECK(advice_params_valid(AdviceParams{}));
    {
        AdviceParams p;
        p.clear_level_m = p.warning_level_m;
        CHECK_FALSE(advice_params_valid(p));
        p.clear_level_m = p.warning_level_m - 0.1f;
        CHECK_FALSE(advice_params_valid(p));
    }
    {
        AdviceParams p;
        p.trend_ticks = 1;
        CHECK_FALSE(advice_params_valid(p));
        p.trend_ticks = 17;
        CHECK_FALSE(advice_params_valid(p));
        p.trend_ticks = 2;
        CHECK(advice_params_valid(p));
        p.trend_ticks = AdviceParams::kMaxTrendTicks;
        CHECK(advice_params_valid(p));
    }
    {
        AdviceParams p;
        p.margin_rate_mps = -0.1f;
        CHECK_FALSE(advice_params_valid(p));
    }
    {
        AdviceParams p;
        p.gamma_scale = 0.0f;
        CHECK_FALSE(advice_params_valid(p));
        p.gamma_scale = 1.5f;
        CHECK_FALSE(advice_params_valid(p));
        p.gamma_scale = 1.0f;
        CHECK(advice_params_valid(p));
    }
    // NaN in any float field.
    float AdviceParams::*fields[] = {&AdviceParams::warning_level_m, &AdviceParams::clear_level_m,
                                     &AdviceParams::horizon_s,       &AdviceParams::margin_max_m,
                                     &AdviceParams::margin_rate_mps, &AdviceParams::barrier_floor_m,
                                     &AdviceParams::gamma_scale,     &AdviceParams::base_margin_m,
                                     &AdviceParams::period_s};
    for (auto field : fields) {
        AdviceParams p;
        p.*field = kNaN;
        CHECK_FALSE(advice_params_valid(p));
    }
}
