// Scenario fields for the monitor's advice, the target policy and the simulator's noise:
// parsing, every bad value refused with its JSON path, the shipped scenarios, and the
// seeded noise in World and SimCore (exact at sd 0, the stated sd, reproducible per seed,
// ground truth untouched by measurement noise).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "fleet_can/codecs.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "lockstep/sim_core.hpp"
#include "scenario/scenario.hpp"
#include "world/world.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet;
using namespace fleet::sim;

namespace {

Scenario parse_ok(const std::string& json) {
    Scenario s;
    std::string error;
    CHECK_TEXT(parse_scenario(json, "t.json", s, error), error.c_str());
    return s;
}

/// Mean and sample standard deviation.
struct Stats {
    double sum = 0, sum_sq = 0;
    std::size_t n = 0;
    void add(double v) {
        sum += v;
        sum_sq += v * v;
        ++n;
    }
    double mean() const { return sum / static_cast<double>(n); }
    double sd() const {
        const double m = mean();
        return std::sqrt((sum_sq - static_cast<double>(n) * m * m) / static_cast<double>(n - 1));
    }
};

/// 20 + 20 vehicles, UGVs at the base, one obstacle 10 m north of it, no noise.
Scenario world_scenario(std::uint32_t seed) {
    Scenario s;
    s.seed = seed;
    s.uavs = 20;
    s.ugvs = 20;
    s.obstacles = {ObstacleSpec{80, 10, 5, 0, 0}};
    s.signals = {SignalSpec{25, 25, 10}};
    return s;
}

/// The noise on every reported coordinate, UAVs then UGVs, over `ticks` states.
std::vector<double> measurement_noise(const Scenario& s, int ticks) {
    World w(s);
    std::vector<double> out;
    for (int k = 0; k < ticks; ++k) {
        for (std::size_t i = 0; i < w.uavs().size(); ++i) {
            out.push_back(w.reported_uavs()[i].x_m - w.uavs()[i].x_m);
            out.push_back(w.reported_uavs()[i].y_m - w.uavs()[i].y_m);
        }
        for (std::size_t i = 0; i < w.ugvs().size(); ++i) {
            out.push_back(w.reported_ugvs()[i].x_m - w.ugvs()[i].x_m);
            out.push_back(w.reported_ugvs()[i].y_m - w.ugvs()[i].y_m);
        }
        w.advance(0.1);
    }
    return out;
}

/// The same commands every run: UAVs circle, UGVs drive north-west, some clamped.
void drive(World& w, int k) {
    for (int i = 0; i < static_cast<int>(w.uavs().size()); ++i) {
        w.command_uav(i, 1.5 * std::cos(0.05 * k + i), 1.5 * std::sin(0.05 * k + i));
    }
    for (int i = 0; i < static_cast<int>(w.ugvs().size()); ++i) w.command_ugv(i, -0.3 * i, 1.0 + 0.01 * k);
}

}  // namespace

TEST_GROUP(ScenarioFields){};

TEST(ScenarioFields, DefaultsWhenAbsent) {
    const Scenario s = parse_ok(R"({"name": "a"})");
    CHECK(s.target_in_obstacle == TargetPolicy::Stop);
    DOUBLES_EQUAL(0.05, s.target_clearance_m, 0);
    STRCMP_EQUAL("phi3", s.advice.formula.c_str());
    DOUBLES_EQUAL(0.5, s.advice.warning_level_m, 0);
    DOUBLES_EQUAL(0.5, s.warning_level_m, 0);
    DOUBLES_EQUAL(3.0, s.advice.horizon_s, 0);
    DOUBLES_EQUAL(1.0, s.advice.clear_level_m, 0);
    LONGS_EQUAL(10, s.advice.trend_ticks);
    DOUBLES_EQUAL(0.4, s.advice.margin_max_m, 0);
    DOUBLES_EQUAL(0.25, s.advice.margin_rate_mps, 0);
    DOUBLES_EQUAL(0.02, s.advice.barrier_floor_m, 0);
    DOUBLES_EQUAL(0.5, s.advice.gamma_scale, 0);
    DOUBLES_EQUAL(0, s.noise.position_sd_m, 0);
    DOUBLES_EQUAL(0, s.noise.disturbance_sd_mps, 0);
    DOUBLES_EQUAL(0, s.noise.obstacle_position_sd_m, 0);
}

TEST(ScenarioFields, EveryNewFieldParses) {
    const Scenario s = parse_ok(R"({"name": "a",
        "monitor": {"mode": "baseline", "warning_level_m": 0.7, "target_in_obstacle": "reach",
                    "target_clearance_m": 0.2,
                    "advice": {"formula": "phi3_near", "warning_level_m": 0.7, "horizon_s": 5, "clear_level_m": 1.5,
                               "trend_ticks": 16, "margin_max_m": 2.5, "margin_rate_mps": 10,
                               "barrier_floor_m": 1, "gamma_scale": 1}},
        "noise": {"position_sd_m": 0.02, "disturbance_sd_mps": 2, "obstacle_position_sd_m": 1}})");
    CHECK(s.monitor_mode == MonitorMode::Baseline);
    CHECK(s.target_in_obstacle == TargetPolicy::Reach);
    DOUBLES_EQUAL(0.2, s.target_clearance_m, 0);
    STRCMP_EQUAL("phi3_near", s.advice.formula.c_str());
    DOUBLES_EQUAL(0.7, s.advice.warning_level_m, 0);
    DOUBLES_EQUAL(0.7, s.warning_level_m, 0);
    DOUBLES_EQUAL(5, s.advice.horizon_s, 0);
    DOUBLES_EQUAL(1.5, s.advice.clear_level_m, 0);
    LONGS_EQUAL(16, s.advice.trend_ticks);
    DOUBLES_EQUAL(2.5, s.advice.margin_max_m, 0);
    DOUBLES_EQUAL(10, s.advice.margin_rate_mps, 0);
    DOUBLES_EQUAL(1, s.advice.barrier_floor_m, 0);
    DOUBLES_EQUAL(1, s.advice.gamma_scale, 0);
    DOUBLES_EQUAL(0.02, s.noise.position_sd_m, 0);
    DOUBLES_EQUAL(2, s.noise.disturbance_sd_mps, 0);
    DOUBLES_EQUAL(1, s.noise.obstacle_position_sd_m, 0);

    CHECK(parse_ok(R"({"name": "a", "monitor": {"target_in_obstacle": "stop"}})").target_in_obstacle ==
          TargetPolicy::Stop);
    CHECK(parse_ok(R"({"name": "a", "monitor": {"target_in_obstacle": "project"}})").target_in_obstacle ==
          TargetPolicy::Project);
    // Integer fields take integral values written as floats.
    LONGS_EQUAL(3, parse_ok(R"({"name": "a", "uavs": 3.0})").uavs);
}

TEST(ScenarioFields, WarningLevelUnderEitherNameSetsBoth) {
    Scenario s = parse_ok(R"({"name": "a", "monitor": {"warning_level_m": 0.8}})");
    DOUBLES_EQUAL(0.8, s.warning_level_m, 0);
    DOUBLES_EQUAL(0.8, s.advice.warning_level_m, 0);
    s = parse_ok(R"({"name": "a", "monitor": {"advice": {"warning_level_m": 0.3}}})");
    DOUBLES_EQUAL(0.3, s.warning_level_m, 0);
    DOUBLES_EQUAL(0.3, s.advice.warning_level_m, 0);
    s = parse_ok(R"({"name": "a", "monitor": {"warning_level_m": 0.6, "advice": {"warning_level_m": 0.6}}})");
    DOUBLES_EQUAL(0.6, s.warning_level_m, 0);
}

TEST(ScenarioFields, BadValuesNameTheirPath) {
    struct Case {
        const char* json;
        const char* expect;
    };
    const Case cases[] = {
        // target policy
        {R"({"name": "a", "monitor": {"target_in_obstacle": "avoid"}})",
         "t.json: monitor.target_in_obstacle: must be stop, project or reach (got avoid)"},
        {R"({"name": "a", "monitor": {"target_in_obstacle": 1}})", "t.json: monitor.target_in_obstacle: must be a string"},
        {R"({"name": "a", "monitor": {"target_clearance_m": 5.5}})", "t.json: monitor.target_clearance_m: must be in [0, 5]"},
        {R"({"name": "a", "monitor": {"target_clearance_m": -0.1}})", "t.json: monitor.target_clearance_m: must be in"},
        {R"({"name": "a", "monitor": {"target_clearance_m": "0.1"}})", "t.json: monitor.target_clearance_m: must be a number"},
        // advice
        {R"({"name": "a", "monitor": {"advise": {}}})", "t.json: monitor.advise: unknown key"},
        {R"({"name": "a", "monitor": {"advice": 5}})", "t.json: monitor.advice: must be an object"},
        {R"({"name": "a", "monitor": {"advice": {"gain": 1}}})", "t.json: monitor.advice.gain: unknown key"},
        {R"({"name": "a", "monitor": {"advice": {"formula": 3}}})", "t.json: monitor.advice.formula: must be a string"},
        {R"({"name": "a", "monitor": {"advice": {"formula": ""}}})", "t.json: monitor.advice.formula: must name a formula"},
        {R"({"name": "a", "monitor": {"advice": {"warning_level_m": -1}}})", "t.json: monitor.advice.warning_level_m: must be in"},
        {R"({"name": "a", "monitor": {"advice": {"horizon_s": -1}}})", "t.json: monitor.advice.horizon_s: must be in"},
        {R"({"name": "a", "monitor": {"advice": {"horizon_s": null}}})", "t.json: monitor.advice.horizon_s: must be a number"},
        {R"({"name": "a", "monitor": {"advice": {"clear_level_m": 0.5}}})",
         "t.json: monitor.advice.clear_level_m: must be > warning_level_m (0.5 <= 0.5)"},
        {R"({"name": "a", "monitor": {"advice": {"warning_level_m": 0.9, "clear_level_m": 0.4}}})",
         "t.json: monitor.advice.clear_level_m: must be > warning_level_m"},
        {R"({"name": "a", "monitor": {"warning_level_m": 1.2}})", "t.json: monitor.advice.clear_level_m: must be > warning_level_m"},
        {R"({"name": "a", "monitor": {"warning_level_m": 0.3, "advice": {"warning_level_m": 0.4}}})",
         "t.json: monitor.advice.warning_level_m: differs from monitor.warning_level_m (0.4 vs 0.3)"},
        {R"({"name": "a", "monitor": {"advice": {"trend_ticks": 1}}})", "t.json: monitor.advice.trend_ticks: must be in [2, 16]"},
        {R"({"name": "a", "monitor": {"advice": {"trend_ticks": 17}}})", "t.json: monitor.advice.trend_ticks: must be in [2, 16]"},
        {R"({"name": "a", "monitor": {"advice": {"trend_ticks": 3.5}}})",
         "t.json: monitor.advice.trend_ticks: must be an integer (got 3.5)"},
        {R"({"name": "a", "monitor": {"advice": {"margin_max_m": 2.6}}})", "t.json: monitor.advice.margin_max_m: must be in [0, 2.5]"},
        {R"({"name": "a", "monitor": {"advice": {"margin_rate_mps": 0}}})", "t.json: monitor.advice.margin_rate_mps: must be in (0, 10]"},
        {R"({"name": "a", "monitor": {"advice": {"margin_rate_mps": 10.5}}})", "t.json: monitor.advice.margin_rate_mps: must be in"},
        {R"({"name": "a", "monitor": {"advice": {"barrier_floor_m": 1.5}}})", "t.json: monitor.advice.barrier_floor_m: must be in [0, 1]"},
        {R"({"name": "a", "monitor": {"advice": {"gamma_scale": 0}}})", "t.json: monitor.advice.gamma_scale: must be in (0, 1]"},
        {R"({"name": "a", "monitor": {"advice": {"gamma_scale": 1.5}}})", "t.json: monitor.advice.gamma_scale: must be in"},
        // noise
        {R"({"name": "a", "noise": []})", "t.json: noise: must be an object"},
        {R"({"name": "a", "noise": {"sd_m": 0.1}})", "t.json: noise.sd_m: unknown key"},
        {R"({"name": "a", "noise": {"position_sd_m": true}})", "t.json: noise.position_sd_m: must be a number"},
        {R"({"name": "a", "noise": {"position_sd_m": -0.01}})", "t.json: noise.position_sd_m: must be in [0, 1]"},
        {R"({"name": "a", "noise": {"position_sd_m": 1.5}})", "t.json: noise.position_sd_m: must be in [0, 1]"},
        {R"({"name": "a", "noise": {"disturbance_sd_mps": 2.5}})", "t.json: noise.disturbance_sd_mps: must be in [0, 2]"},
        {R"({"name": "a", "noise": {"obstacle_position_sd_m": 1.1}})",
         "t.json: noise.obstacle_position_sd_m: must be in [0, 1]"},
        // numbers beyond a double, wherever they are
        {R"({"name": "a", "t_c_s": 1e309})", "t.json: t_c_s: number does not fit a double (1e309)"},
        {R"({"name": "a", "noise": {"position_sd_m": -1e400}})",
         "t.json: noise.position_sd_m: number does not fit a double (-1e400)"},
        {R"({"name": "a", "base": [80, 1e309]})", "t.json: base[1]: number does not fit a double"},
        {R"({"name": "a", "obstacles": [{"x": 1, "y": 2, "r": 1}, {"x": 1e999, "y": 2, "r": 1}]})",
         "t.json: obstacles[1].x: number does not fit a double"},
        {"1e309", "t.json: (root): number does not fit a double"},
        // integers
        {R"({"name": "a", "uavs": 3.7})", "t.json: uavs: must be an integer (got 3.7)"},
        {R"({"name": "a", "ugvs": 2.5})", "t.json: ugvs: must be an integer (got 2.5)"},
        {R"({"name": "a", "tick_period_ms": 100.5})", "t.json: tick_period_ms: must be an integer"},
        {R"({"name": "a", "seed": 1.25})", "t.json: seed: must be an integer"},
        {R"({"name": "a", "node_timeout_ms": 99.9})", "t.json: node_timeout_ms: must be an integer"},
        // sections that are not objects
        {R"({"name": "a", "coverage": 5})", "t.json: coverage: must be an object"},
        {R"({"name": "a", "monitor": "on"})", "t.json: monitor: must be an object"},
    };
    for (const Case& c : cases) {
        Scenario s;
        std::string error;
        CHECK_FALSE_TEXT(parse_scenario(c.json, "t.json", s, error), c.json);
        CHECK_TEXT(error.rfind(c.expect, 0) == 0, (error + "  (wanted: " + c.expect + ")").c_str());
    }
}

TEST(ScenarioFields, ShippedScenariosLoad) {
    int loaded = 0;
    for (const auto& entry : std::filesystem::directory_iterator(FLEET_SCENARIO_DIR)) {
        if (entry.path().extension() != ".json") continue;
        if (entry.path().filename() == "scenario.schema.json") continue;  // the JSON Schema of the others
        Scenario s;
        std::string error;
        CHECK_TEXT(load_scenario(entry.path().string(), s, error), error.c_str());
        CHECK_TEXT(s.target_in_obstacle == TargetPolicy::Project, entry.path().string().c_str());
        ++loaded;
    }
    CHECK(loaded >= 4);
    Scenario s;
    std::string error;
    CHECK_TEXT(load_scenario(std::string(FLEET_SCENARIO_DIR) + "/paper_default.json", s, error), error.c_str());
    DOUBLES_EQUAL(0, s.planner.margin_m, 0);
    DOUBLES_EQUAL(0, s.noise.position_sd_m + s.noise.disturbance_sd_mps + s.noise.obstacle_position_sd_m, 0);
    CHECK_TEXT(load_scenario(std::string(FLEET_SCENARIO_DIR) + "/dense_obstacles.json", s, error), error.c_str());
    DOUBLES_EQUAL(0.02, s.noise.position_sd_m, 0);
    DOUBLES_EQUAL(0.05, s.noise.disturbance_sd_mps, 0);
    DOUBLES_EQUAL(0.05, s.noise.obstacle_position_sd_m, 0);
}

TEST_GROUP(SimNoise){};

TEST(SimNoise, ZeroNoiseReportsTheTruthExactly) {
    const Scenario s = world_scenario(7);
    World w(s);
    std::vector<Sighting> seen;
    for (int k = 0; k < 50; ++k) {
        drive(w, k);
        for (std::size_t i = 0; i < w.uavs().size(); ++i) {
            CHECK(w.reported_uavs()[i].x_m == w.uavs()[i].x_m && w.reported_uavs()[i].y_m == w.uavs()[i].y_m);
        }
        for (std::size_t i = 0; i < w.ugvs().size(); ++i) {
            CHECK(w.reported_ugvs()[i].x_m == w.ugvs()[i].x_m && w.reported_ugvs()[i].y_m == w.ugvs()[i].y_m);
        }
        seen.clear();
        w.sense(k, 1, seen);
        for (const Sighting& g : seen) {
            const double x = g.obstacle ? w.obstacles()[g.index].x_m : w.signals()[g.index].x_m;
            const double y = g.obstacle ? w.obstacles()[g.index].y_m : w.signals()[g.index].y_m;
            CHECK(g.x_m == x && g.y_m == y);
        }
        w.advance(0.1);
    }
}

TEST(SimNoise, PositionNoiseHasTheStatedSd) {
    Scenario s = world_scenario(11);
    s.noise.position_sd_m = 0.02;
    const std::vector<double> noise = measurement_noise(s, 500);
    Stats st;
    for (double v : noise) st.add(v);
    LONGS_EQUAL(40 * 2 * 500, st.n);
    DOUBLES_EQUAL(0.0, st.mean(), 5 * 0.02 / std::sqrt(static_cast<double>(st.n)));
    DOUBLES_EQUAL(0.02, st.sd(), 0.1 * 0.02);
}

TEST(SimNoise, SameSeedSameNoiseOtherSeedOther) {
    Scenario a = world_scenario(3);
    a.noise.position_sd_m = 0.02;
    Scenario b = a;
    b.seed = 4;
    const std::vector<double> a1 = measurement_noise(a, 20), a2 = measurement_noise(a, 20);
    const std::vector<double> b1 = measurement_noise(b, 20);
    CHECK(a1 == a2);
    LONGS_EQUAL(a1.size(), b1.size());
    std::size_t same = 0;
    for (std::size_t k = 0; k < a1.size(); ++k) same += a1[k] == b1[k] ? 1u : 0u;
    LONGS_EQUAL(0, same);
    // The streams of one seed are apart from each other and from the start placement.
    CHECK(noise_seed(3, 1) != noise_seed(3, 2) && noise_seed(3, 2) != noise_seed(3, 3) && noise_seed(3, 1) != 3u);
}

TEST(SimNoise, MeasurementNoiseLeavesTheTrueTrajectory) {
    Scenario exact = world_scenario(5), noisy = exact;
    noisy.noise.position_sd_m = 0.02;
    noisy.noise.obstacle_position_sd_m = 0.05;
    World a(exact), b(noisy);
    std::vector<Sighting> sa, sb;
    for (int k = 0; k < 200; ++k) {
        drive(a, k);
        drive(b, k);
        a.sense(k, 10, sa);
        b.sense(k, 10, sb);
        a.advance(0.1);
        b.advance(0.1);
        if (k % 10 == 0) a.sample_true_clearance(), b.sample_true_clearance();
    }
    for (std::size_t i = 0; i < a.uavs().size(); ++i) {
        CHECK(a.uavs()[i].x_m == b.uavs()[i].x_m && a.uavs()[i].y_m == b.uavs()[i].y_m);
    }
    for (std::size_t i = 0; i < a.ugvs().size(); ++i) {
        CHECK(a.ugvs()[i].x_m == b.ugvs()[i].x_m && a.ugvs()[i].y_m == b.ugvs()[i].y_m);
        CHECK(a.reported_ugvs()[i].x_m != b.reported_ugvs()[i].x_m);
    }
    CHECK(a.min_true_clearance_m() == b.min_true_clearance_m());
    LONGS_EQUAL(a.plant_clamps(), b.plant_clamps());
    LONGS_EQUAL(sa.size(), sb.size());  // the same sightings, only their positions differ
}

TEST(SimNoise, ObstacleSightingsCarryDetectionNoise) {
    Scenario s = world_scenario(9);
    s.obstacles = {ObstacleSpec{50, 50, 3, 0.01, 0}};  // moving: re-sent every refresh
    s.noise.obstacle_position_sd_m = 0.05;
    World w(s);
    Stats st;
    std::vector<Sighting> seen;
    for (int k = 0; k < 200; ++k) {
        seen.clear();
        w.sense(k, 1, seen);
        for (const Sighting& g : seen) {
            if (!g.obstacle) {
                CHECK(g.x_m == w.signals()[g.index].x_m && g.y_m == w.signals()[g.index].y_m);
                continue;
            }
            st.add(g.x_m - w.obstacles()[g.index].x_m);
            st.add(g.y_m - w.obstacles()[g.index].y_m);
        }
        w.advance(0.1);
    }
    CHECK(st.n > 2000);
    DOUBLES_EQUAL(0.0, st.mean(), 5 * 0.05 / std::sqrt(static_cast<double>(st.n)));
    DOUBLES_EQUAL(0.05, st.sd(), 0.1 * 0.05);
    for (std::size_t i = 0; i < w.ugvs().size(); ++i) CHECK(w.reported_ugvs()[i].x_m == w.ugvs()[i].x_m);
}

TEST(SimNoise, DisturbanceActsAfterTheClamp) {
    Scenario s = world_scenario(13);
    s.noise.disturbance_sd_mps = 0.05;
    World w(s);
    Stats still, driven;
    int beyond_limit = 0;
    const double dt = 0.1, limit = s.planner.max_speed_mps;
    for (int k = 0; k < 300; ++k) {
        std::vector<double> x0;
        for (const Body& b : w.uavs()) x0.push_back(b.y_m);
        for (const Body& b : w.ugvs()) x0.push_back(b.x_m);
        for (int i = 0; i < s.uavs; ++i) w.command_uav(i, 0, 0);
        for (int i = 0; i < s.ugvs; ++i) w.command_ugv(i, 10.0, 0);  // clamped to the limit
        w.advance(dt);
        for (std::size_t i = 0; i < w.uavs().size(); ++i) still.add((w.uavs()[i].y_m - x0[i]) / dt);
        for (std::size_t i = 0; i < w.ugvs().size(); ++i) {
            const double v = (w.ugvs()[i].x_m - x0[w.uavs().size() + i]) / dt;
            driven.add(v - limit);
            beyond_limit += v > limit ? 1 : 0;
        }
        // Process noise is not measurement noise: the reports are the (disturbed) truth.
        for (std::size_t i = 0; i < w.ugvs().size(); ++i) CHECK(w.reported_ugvs()[i].x_m == w.ugvs()[i].x_m);
    }
    LONGS_EQUAL(300 * s.ugvs, static_cast<long>(w.plant_clamps()));
    DOUBLES_EQUAL(0.05, still.sd(), 0.1 * 0.05);
    DOUBLES_EQUAL(0.05, driven.sd(), 0.1 * 0.05);
    DOUBLES_EQUAL(0.0, driven.mean(), 0.01);
    CHECK(beyond_limit > 1000);  // about half of the 6000 steps
}

TEST(SimNoise, TrueClearanceIsTheGroundTruthMinimum) {
    Scenario s = world_scenario(1);
    s.ugvs = 1;
    s.noise.position_sd_m = 0.5;  // measurement noise must not enter ground truth
    World w(s);
    CHECK(std::isinf(w.min_true_clearance_m()));
    DOUBLES_EQUAL(5.0, w.true_clearance_m(), 1e-12);  // base [80, 0], obstacle [80, 10] r 5
    w.sample_true_clearance();
    DOUBLES_EQUAL(5.0, w.min_true_clearance_m(), 1e-12);
    for (int k = 0; k < 10; ++k) {
        w.command_ugv(0, 0, 1.0);
        w.advance(0.1);
    }
    w.sample_true_clearance();
    DOUBLES_EQUAL(4.0, w.min_true_clearance_m(), 1e-9);
    for (int k = 0; k < 10; ++k) {
        w.command_ugv(0, 0, -1.0);
        w.advance(0.1);
    }
    w.sample_true_clearance();
    DOUBLES_EQUAL(4.0, w.min_true_clearance_m(), 1e-9);  // a minimum: moving away does not raise it
}

namespace {

/// SimCore on a loopback bus with one listener that hears everything it sends.
struct CoreHarness {
    hal::loopback::SimClock clock;
    hal::loopback::LoopbackBus bus{clock};
    hal::loopback::LoopbackPort sim_port{bus};
    hal::loopback::LoopbackPort listener{bus};
    SimCore core;
    std::vector<can::UavState> uav;
    std::vector<can::UgvState> ugv;
    std::vector<can::SimObstacleSense> obstacle;

    explicit CoreHarness(const Scenario& s) : core(s, sim_port, nullptr, nullptr) {
        uav.resize(static_cast<std::size_t>(s.uavs));
        ugv.resize(static_cast<std::size_t>(s.ugvs));
    }

    void inputs(int tick) {
        obstacle.clear();
        core.send_inputs(tick);
        bus.process();
        hal::CanFrame f;
        while (listener.receive(f) == hal::CanStatus::Ok) {
            std::uint8_t i = 0;
            can::UavState a;
            can::UgvState b;
            can::SimObstacleSense o;
            if (can::decode(f, a, i) == can::CodecStatus::Ok) uav[i] = a;
            else if (can::decode(f, b, i) == can::CodecStatus::Ok) ugv[i] = b;
            else if (can::decode(f, o, i) == can::CodecStatus::Ok) obstacle.push_back(o);
        }
    }
};

Scenario core_scenario(double position_sd_m, double obstacle_sd_m) {
    Scenario s = world_scenario(21);
    s.uavs = 4;
    s.ugvs = 4;
    s.t_c_s = 0.2;  // planning from tick 2
    s.t_f_s = 1.0;
    s.noise.position_sd_m = position_sd_m;
    s.noise.obstacle_position_sd_m = obstacle_sd_m;
    return s;
}

}  // namespace

TEST(SimNoise, SimCoreSendsTheReportsAndKeepsTheTruth) {
    constexpr double kHalfStep = 0.0011;  // the CAN position field's resolution is 2 mm
    for (const double sd : {0.0, 0.02}) {
        const Scenario s = core_scenario(sd, sd);
        CoreHarness h(s);
        World twin(s);  // same seed: the same draws as the core's world
        std::vector<Sighting> twin_seen;
        twin.sense(0, SimCore::kObstacleRefreshTicks, twin_seen);
        h.inputs(0);
        const World& w = h.core.world();
        int differ = 0;
        for (std::size_t i = 0; i < w.ugvs().size(); ++i) {
            DOUBLES_EQUAL(w.reported_ugvs()[i].x_m, h.ugv[i].pos_x_m, kHalfStep);
            DOUBLES_EQUAL(w.reported_ugvs()[i].y_m, h.ugv[i].pos_y_m, kHalfStep);
            DOUBLES_EQUAL(w.reported_uavs()[i].x_m, h.uav[i].pos_x_m, kHalfStep);
            DOUBLES_EQUAL(w.reported_uavs()[i].y_m, h.uav[i].pos_y_m, kHalfStep);
            differ += std::fabs(h.ugv[i].pos_x_m - w.ugvs()[i].x_m) > kHalfStep ? 1 : 0;
            differ += std::fabs(h.uav[i].pos_y_m - w.uavs()[i].y_m) > kHalfStep ? 1 : 0;
        }
        std::size_t k = 0;
        for (const Sighting& g : twin_seen) {
            if (!g.obstacle) continue;
            CHECK(k < h.obstacle.size());
            DOUBLES_EQUAL(g.x_m, h.obstacle[k].pos_x_m, kHalfStep);
            DOUBLES_EQUAL(g.y_m, h.obstacle[k].pos_y_m, kHalfStep);
            differ += std::fabs(h.obstacle[k].pos_x_m - w.obstacles()[0].x_m) > kHalfStep ? 1 : 0;
            ++k;
        }
        LONGS_EQUAL(h.obstacle.size(), k);
        CHECK(k > 0);
        if (sd == 0.0) LONGS_EQUAL(0, differ);
        else CHECK(differ > 8);
    }
}

TEST(SimNoise, SimCoreTrueClearanceOverThePlanningTicks) {
    CoreHarness h(core_scenario(0.3, 0));
    for (int tick = 0; tick < 2; ++tick) {  // coverage: not sampled
        h.inputs(tick);
        h.core.finish_tick(tick);
        CHECK(std::isinf(h.core.true_min_clearance_m()));
    }
    h.inputs(2);
    DOUBLES_EQUAL(5.0, h.core.true_min_clearance_m(), 1e-12);  // the UGVs wait at the base
}
