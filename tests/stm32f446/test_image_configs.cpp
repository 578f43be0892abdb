// The flash images' node configurations (fleet_image/node_configs.hpp, written at build time by
// tools/node_config_table) equal what the host builds from the same scenario file (sim_host:
// load_scenario + node_params.hpp), field by field: the generator writes every field it knows,
// and this checks it knows them all and writes them bit for bit.
#include <cstring>
#include <string>

#include "apps/node_params.hpp"
#include "fleet_image/node_configs.hpp"
#include "scenario/scenario.hpp"

#include "CppUTest/TestHarness.h"

namespace {
fleet::sim::Scenario load() {
    fleet::sim::Scenario s;
    std::string error;
    CHECK_TEXT(fleet::sim::load_scenario(FLEET_IMAGE_SCENARIO, s, error), error.c_str());
    return s;
}

void check_coverage(const fleet::coverage::CoverageParams& a, const fleet::coverage::CoverageParams& b) {
    // Exact: the same numbers through the same conversions, not merely close.
    CHECK_EQUAL(a.beta, b.beta);
    CHECK_EQUAL(a.lambda_per_m2, b.lambda_per_m2);
    CHECK_EQUAL(a.sensing_radius_m, b.sensing_radius_m);
    CHECK_EQUAL(a.comm_radius_m, b.comm_radius_m);
    CHECK_EQUAL(a.kappa_a, b.kappa_a);
    CHECK_EQUAL(a.max_speed_mps, b.max_speed_mps);
    CHECK_EQUAL(a.max_accel_mps2, b.max_accel_mps2);
    CHECK_EQUAL(a.period_s, b.period_s);
    CHECK_TRUE(a.mode == b.mode);
}

void check_planner(const fleet::planner::PlannerParams& a, const fleet::planner::PlannerParams& b) {
    CHECK_EQUAL(a.kappa_f, b.kappa_f);
    CHECK_EQUAL(a.slack_penalty, b.slack_penalty);
    CHECK_EQUAL(a.eta, b.eta);
    CHECK_EQUAL(a.gamma, b.gamma);
    CHECK_EQUAL(a.margin_m, b.margin_m);
    CHECK_EQUAL(a.max_speed_mps, b.max_speed_mps);
    CHECK_EQUAL(a.max_accel_mps2, b.max_accel_mps2);
    CHECK_EQUAL(a.period_s, b.period_s);
    CHECK_EQUAL(a.epsilon_m, b.epsilon_m);
    CHECK_EQUAL(a.inter_ugv, b.inter_ugv);
    CHECK_EQUAL(a.min_separation_m, b.min_separation_m);
    CHECK_EQUAL(a.inter_ugv_gamma, b.inter_ugv_gamma);
    CHECK_EQUAL(a.reach_target_in_obstacle, b.reach_target_in_obstacle);
}
void check_mission(const fleet::nodes::MissionBounds& a, const fleet::nodes::MissionBounds& b) {
    UNSIGNED_LONGS_EQUAL(a.uavs, b.uavs);
    UNSIGNED_LONGS_EQUAL(a.ugvs, b.ugvs);
    UNSIGNED_LONGS_EQUAL(a.end_tick, b.end_tick);
}
}  // namespace

TEST_GROUP(ImageConfigs){};

TEST(ImageConfigs, FleetAndPeriodMatchTheScenario) {
    const fleet::sim::Scenario s = load();
    LONGS_EQUAL(s.uavs, fleet::image::kUavs);
    LONGS_EQUAL(s.ugvs, fleet::image::kUgvs);
    LONGS_EQUAL(s.tick_period_ms, static_cast<long>(fleet::image::kTickPeriodMs));
}

TEST(ImageConfigs, UavConfigsEqualTheHostOnes) {
    const fleet::sim::Scenario s = load();
    for (int i = 0; i < s.uavs; ++i) {
        const fleet::nodes::UavNodeConfig host = fleet::sim::uav_config(s, i);
        const fleet::nodes::UavNodeConfig image = fleet::image::uav_config(static_cast<std::uint8_t>(i));
        UNSIGNED_LONGS_EQUAL(host.uav_index, image.uav_index);
        UNSIGNED_LONGS_EQUAL(host.status_period_ticks, image.status_period_ticks);
        check_coverage(host.coverage, image.coverage);
        check_mission(host.mission, image.mission);
    }
    CHECK_TRUE(fleet::coverage::params_valid(fleet::image::uav_config(0).coverage));
}

TEST(ImageConfigs, UgvConfigsEqualTheHostOnes) {
    const fleet::sim::Scenario s = load();
    for (int i = 0; i < s.ugvs; ++i) {
        const fleet::nodes::UgvNodeConfig host = fleet::sim::ugv_config(s, i);
        const fleet::nodes::UgvNodeConfig image = fleet::image::ugv_config(static_cast<std::uint8_t>(i));
        UNSIGNED_LONGS_EQUAL(host.ugv_index, image.ugv_index);
        check_planner(host.planner, image.planner);
        check_mission(host.mission, image.mission);
    }
    if (s.ugvs > 0) CHECK_TRUE(fleet::planner::params_valid(fleet::image::ugv_config(0).planner));
}

TEST(ImageConfigs, MonitorConfigEqualsTheHostOne) {
    const fleet::sim::Scenario s = load();
    const fleet::nodes::MonitorNodeConfig host = fleet::sim::monitor_config(s);
    const fleet::nodes::MonitorNodeConfig image = fleet::image::monitor_config();
    UNSIGNED_LONGS_EQUAL(host.uavs, image.uavs);
    UNSIGNED_LONGS_EQUAL(host.ugvs, image.ugvs);
    UNSIGNED_LONGS_EQUAL(host.signals, image.signals);
    UNSIGNED_LONGS_EQUAL(host.obstacles, image.obstacles);
    for (int k = 0; k < host.signals; ++k) {
        CHECK_EQUAL(host.signal[k].x_m, image.signal[k].x_m);
        CHECK_EQUAL(host.signal[k].y_m, image.signal[k].y_m);
        CHECK_EQUAL(host.signal[k].sigma_m, image.signal[k].sigma_m);  // sqrt(variance), bit for bit
    }
    for (int k = 0; k < host.obstacles; ++k) {
        CHECK_EQUAL(host.obstacle[k].x_m, image.obstacle[k].x_m);
        CHECK_EQUAL(host.obstacle[k].y_m, image.obstacle[k].y_m);
        CHECK_EQUAL(host.obstacle[k].radius_m, image.obstacle[k].radius_m);
        CHECK_EQUAL(host.obstacle[k].vel_x_mps, image.obstacle[k].vel_x_mps);
        CHECK_EQUAL(host.obstacle[k].vel_y_mps, image.obstacle[k].vel_y_mps);
    }
    CHECK_EQUAL(host.monitored, image.monitored);
    STRCMP_EQUAL(host.advice_formula, image.advice_formula);
    CHECK_EQUAL(host.advice.warning_level_m, image.advice.warning_level_m);
    CHECK_EQUAL(host.advice.clear_level_m, image.advice.clear_level_m);
    CHECK_EQUAL(host.advice.horizon_s, image.advice.horizon_s);
    UNSIGNED_LONGS_EQUAL(host.advice.trend_ticks, image.advice.trend_ticks);
    CHECK_EQUAL(host.advice.margin_max_m, image.advice.margin_max_m);
    CHECK_EQUAL(host.advice.margin_rate_mps, image.advice.margin_rate_mps);
    CHECK_EQUAL(host.advice.barrier_floor_m, image.advice.barrier_floor_m);
    CHECK_EQUAL(host.advice.gamma_scale, image.advice.gamma_scale);
    CHECK_EQUAL(host.advice.base_margin_m, image.advice.base_margin_m);
    CHECK_EQUAL(host.advice.period_s, image.advice.period_s);
    CHECK_EQUAL(host.correct_targets, image.correct_targets);
    CHECK_EQUAL(host.target_clearance_m, image.target_clearance_m);
    CHECK_EQUAL(host.reach_epsilon_m, image.reach_epsilon_m);
    CHECK_EQUAL(host.t_f_s, image.t_f_s);
    UNSIGNED_LONGS_EQUAL(host.end_tick, image.end_tick);
}
