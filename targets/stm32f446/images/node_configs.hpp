#pragma once
// Node configurations of the flash images, from the scenario constants generated at
// configure time (fleet_image/scenario_values.hpp, see scenario_header.cmake). The one place
// per role: the same mapping as sim_host/scenario/scenario.cpp (parameters, period,
// epsilon, sigma = sqrt(variance)) and sim_host/apps/node_params.hpp (the node configs), so
// a board node runs with what a host node would get from the same file (checked by
// tests/stm32f446/test_image_configs.cpp).
#include <cstdint>
#include <cstring>

#include "fleet_image/scenario_values.hpp"
#include "nodes/monitor_node.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"

namespace fleet::image {

namespace detail {
/// Newton's square root, evaluated at compile time (the target computes no double at run time).
constexpr double sqrt_newton(double v) {
    if (v <= 0.0) return 0.0;
    double x = v > 1.0 ? v : 1.0;
    for (int i = 0; i < 64; ++i) x = 0.5 * (x + v / x);
    return x;
}
constexpr void apply(float& field, const scenario::Value& v) {
    if (v.present) field = v.value;
}
struct Sigmas {
    float sigma_m[scenario::k_signal_count + 1] = {};
};
constexpr Sigmas signal_sigmas() {
    Sigmas s;
    for (int k = 0; k < scenario::k_signal_count; ++k) {
        s.sigma_m[k] = static_cast<float>(sqrt_newton(scenario::k_signals[k].variance_m2));
    }
    return s;
}
/// sigma = sqrt(variance) of every signal (scenario.cpp), computed by the compiler.
constexpr Sigmas kSignalSigmas = signal_sigmas();
}  // namespace detail

constexpr int kUavs = scenario::k_uavs;
constexpr int kUgvs = scenario::k_ugvs;
constexpr float kTickPeriodS = static_cast<float>(scenario::k_tick_period_ms) / 1000.0f;
constexpr std::uint32_t kTickPeriodMs = static_cast<std::uint32_t>(scenario::k_tick_period_ms);
/// Engine cells of the monitor image (CMake FLEET_STM32F446_MONITOR_CELLS); the spec with this
/// scenario's population needs Engine::cells_required() of them (checked by the image test).
constexpr std::uint32_t kMonitorCells = FLEET_IMAGE_MONITOR_CELLS;

static_assert(kUavs >= 1 && kUavs <= 20 && kUgvs >= 0 && kUgvs <= 20, "fleet size outside the CAN plan");
static_assert(scenario::k_signal_count <= nodes::MonitorNodeConfig::kMaxSignals, "too many signals");
static_assert(scenario::k_obstacle_count <= nodes::MonitorNodeConfig::kMaxObstacles, "too many obstacles");

inline coverage::CoverageParams coverage_params() {
    coverage::CoverageParams p;
    detail::apply(p.beta, scenario::k_coverage_beta);
    detail::apply(p.lambda_per_m2, scenario::k_coverage_lambda);
    detail::apply(p.sensing_radius_m, scenario::k_coverage_sensing_radius_m);
    detail::apply(p.comm_radius_m, scenario::k_coverage_comm_radius_m);
    detail::apply(p.kappa_a, scenario::k_coverage_kappa_a);
    detail::apply(p.max_speed_mps, scenario::k_coverage_max_speed_mps);
    detail::apply(p.max_accel_mps2, scenario::k_coverage_max_accel_mps2);
    p.mode = scenario::k_coverage_neighbours_range ? coverage::NeighbourMode::Range : coverage::NeighbourMode::Bus;
    p.period_s = kTickPeriodS;
    return p;
}

inline planner::PlannerParams planner_params() {
    planner::PlannerParams p;
    detail::apply(p.kappa_f, scenario::k_planner_kappa_f);
    detail::apply(p.slack_penalty, scenario::k_planner_slack_penalty);
    detail::apply(p.eta, scenario::k_planner_eta);
    detail::apply(p.gamma, scenario::k_planner_gamma);
    detail::apply(p.margin_m, scenario::k_planner_margin_m);
    detail::apply(p.max_speed_mps, scenario::k_planner_max_speed_mps);
    detail::apply(p.max_accel_mps2, scenario::k_planner_max_accel_mps2);
    detail::apply(p.min_separation_m, scenario::k_planner_min_separation_m);
    detail::apply(p.inter_ugv_gamma, scenario::k_planner_inter_ugv_gamma);
    if (scenario::k_planner_inter_ugv.present) p.inter_ugv = scenario::k_planner_inter_ugv.value;
    p.period_s = kTickPeriodS;
    p.epsilon_m = static_cast<float>(scenario::k_epsilon_m);
    p.reach_target_in_obstacle = scenario::k_target_policy == 2;
    return p;
}

/// As sim_host/apps/node_params.hpp mission_bounds(): fleet sizes, the SYNC tick ending the mission.
inline nodes::MissionBounds mission_bounds() {
    nodes::MissionBounds m;
    m.uavs = static_cast<std::uint8_t>(kUavs);
    m.ugvs = static_cast<std::uint8_t>(kUgvs);
    m.end_tick = static_cast<std::uint32_t>(static_cast<int>(scenario::k_t_f_s * 1000.0 / scenario::k_tick_period_ms + 0.5) + 1);
    return m;
}

inline nodes::UavNodeConfig uav_config(std::uint8_t index) {
    nodes::UavNodeConfig c;
    c.uav_index = index;
    c.mission = mission_bounds();
    c.coverage = coverage_params();
    return c;
}

inline nodes::UgvNodeConfig ugv_config(std::uint8_t index) {
    nodes::UgvNodeConfig c;
    c.ugv_index = index;
    c.planner = planner_params();
    c.mission = mission_bounds();
    return c;
}

inline nodes::MonitorNodeConfig monitor_config() {
    nodes::MonitorNodeConfig c;
    c.uavs = static_cast<std::uint8_t>(kUavs);
    c.ugvs = static_cast<std::uint8_t>(kUgvs);
    c.signals = static_cast<std::uint8_t>(scenario::k_signal_count);
    c.obstacles = static_cast<std::uint8_t>(scenario::k_obstacle_count);
    for (int k = 0; k < scenario::k_signal_count; ++k) {
        const scenario::Signal& s = scenario::k_signals[k];
        c.signal[k] = {s.x_m, s.y_m, detail::kSignalSigmas.sigma_m[k]};
    }
    for (int k = 0; k < scenario::k_obstacle_count; ++k) {
        const scenario::Obstacle& o = scenario::k_obstacles[k];
        c.obstacle[k] = {o.x_m, o.y_m, o.radius_m, o.vel_x_mps, o.vel_y_mps};
    }
    c.monitored = !scenario::k_monitor_baseline;
    std::strncpy(c.advice_formula, scenario::k_advice_formula, sizeof c.advice_formula - 1);
    c.advice_formula[sizeof c.advice_formula - 1] = '\0';
    guidance::AdviceParams& a = c.advice;
    detail::apply(a.warning_level_m, scenario::k_monitor_warning_level_m);
    detail::apply(a.warning_level_m, scenario::k_advice_warning_level_m);
    detail::apply(a.clear_level_m, scenario::k_advice_clear_level_m);
    detail::apply(a.horizon_s, scenario::k_advice_horizon_s);
    if (scenario::k_advice_trend_ticks.present) a.trend_ticks = static_cast<std::uint8_t>(scenario::k_advice_trend_ticks.value);
    detail::apply(a.margin_max_m, scenario::k_advice_margin_max_m);
    detail::apply(a.margin_rate_mps, scenario::k_advice_margin_rate_mps);
    detail::apply(a.barrier_floor_m, scenario::k_advice_barrier_floor_m);
    detail::apply(a.gamma_scale, scenario::k_advice_gamma_scale);
    const planner::PlannerParams p = planner_params();
    a.base_margin_m = planner::slack_intrusion_m(p, 1.0f) + p.margin_m;
    a.period_s = kTickPeriodS;
    c.correct_targets = scenario::k_target_policy == 1;
    detail::apply(c.target_clearance_m, scenario::k_monitor_target_clearance_m);
    c.reach_epsilon_m = static_cast<float>(scenario::k_epsilon_m);
    c.t_f_s = static_cast<float>(scenario::k_t_f_s);
    c.end_tick = mission_bounds().end_tick;
    return c;
}

}  // namespace fleet::image
