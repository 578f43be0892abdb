// node_config_table --scenario FILE --out FILE.hpp
// Writes the node configurations of a scenario as a C++ header for the flash images, which
// have no JSON parser: the values are what sim_host/apps/node_params.hpp gives for the file
// (sim::load_scenario, then uav_config / ugv_config / monitor_config), so a board node runs
// with exactly what a host node gets. Floats are hexadecimal literals (bit for bit). Exit 0,
// 1 when the scenario does not load or does not fit the images, 2 on bad usage or I/O.
#include <cstdio>
#include <string>

#include "apps/node_params.hpp"
#include "scenario/scenario.hpp"

namespace {
using namespace fleet;

// The writers below name every field of these structs (sizes with padding); a new field
// changes the size and must be written there too.
static_assert(sizeof(coverage::CoverageParams) == 36, "CoverageParams changed: write its new field below");
static_assert(sizeof(planner::PlannerParams) == 52, "PlannerParams changed: write its new field below");
static_assert(sizeof(guidance::AdviceParams) == 40, "AdviceParams changed: write its new field below");
static_assert(sizeof(nodes::MissionBounds) == 8, "MissionBounds changed: write its new field below");
static_assert(sizeof(nodes::UavNodeConfig) == 52, "UavNodeConfig changed: write its new field below");
static_assert(sizeof(nodes::UgvNodeConfig) == 64, "UgvNodeConfig changed: write its new field below");
static_assert(sizeof(nodes::MonitoredSignal) == 12 && sizeof(nodes::MonitoredObstacle) == 20,
              "MonitoredSignal/Obstacle changed: write the new field below");

std::string flt(float v) {
    char b[48];
    std::snprintf(b, sizeof b, "%af", static_cast<double>(v));
    return b;
}
const char* boolean(bool b) { return b ? "true" : "false"; }

/// One assignment per line: "    <prefix><name> = <value>;  // <decimal>".
struct Writer {
    std::string text;
    void f(const std::string& lhs, float v) {
        char dec[32];
        std::snprintf(dec, sizeof dec, "%.9g", static_cast<double>(v));
        text += "    " + lhs + " = " + flt(v) + ";  // " + dec + "\n";
    }
    void u(const std::string& lhs, unsigned long v) { text += "    " + lhs + " = " + std::to_string(v) + "u;\n"; }
    void b(const std::string& lhs, bool v) { text += "    " + lhs + " = " + boolean(v) + ";\n"; }
    void raw(const std::string& line) { text += "    " + line + "\n"; }
};

void write_mission(Writer& w, const std::string& p, const nodes::MissionBounds& m) {
    w.u(p + "uavs", m.uavs);
    w.u(p + "ugvs", m.ugvs);
    w.u(p + "end_tick", m.end_tick);
}

void write_coverage(Writer& w, const std::string& p, const coverage::CoverageParams& c) {
    w.f(p + "beta", c.beta);
    w.f(p + "lambda_per_m2", c.lambda_per_m2);
    w.f(p + "sensing_radius_m", c.sensing_radius_m);
    w.f(p + "comm_radius_m", c.comm_radius_m);
    w.f(p + "kappa_a", c.kappa_a);
    w.f(p + "max_speed_mps", c.max_speed_mps);
    w.f(p + "max_accel_mps2", c.max_accel_mps2);
    w.f(p + "period_s", c.period_s);
    w.raw(p + "mode = coverage::NeighbourMode::" + (c.mode == coverage::NeighbourMode::Range ? "Range;" : "Bus;"));
}

void write_planner(Writer& w, const std::string& p, const planner::PlannerParams& c) {
    w.f(p + "kappa_f", c.kappa_f);
    w.f(p + "slack_penalty", c.slack_penalty);
    w.f(p + "eta", c.eta);
    w.f(p + "gamma", c.gamma);
    w.f(p + "margin_m", c.margin_m);
    w.f(p + "max_speed_mps", c.max_speed_mps);
    w.f(p + "max_accel_mps2", c.max_accel_mps2);
    w.f(p + "period_s", c.period_s);
    w.f(p + "epsilon_m", c.epsilon_m);
    w.b(p + "inter_ugv", c.inter_ugv);
    w.f(p + "min_separation_m", c.min_separation_m);
    w.f(p + "inter_ugv_gamma", c.inter_ugv_gamma);
    w.b(p + "reach_target_in_obstacle", c.reach_target_in_obstacle);
}

void write_advice(Writer& w, const std::string& p, const guidance::AdviceParams& a) {
    w.f(p + "warning_level_m", a.warning_level_m);
    w.f(p + "clear_level_m", a.clear_level_m);
    w.f(p + "horizon_s", a.horizon_s);
    w.u(p + "trend_ticks", a.trend_ticks);
    w.f(p + "margin_max_m", a.margin_max_m);
    w.f(p + "margin_rate_mps", a.margin_rate_mps);
    w.f(p + "barrier_floor_m", a.barrier_floor_m);
    w.f(p + "gamma_scale", a.gamma_scale);
    w.f(p + "base_margin_m", a.base_margin_m);
    w.f(p + "period_s", a.period_s);
}

/// The body of uav_config() without the index: the same for every UAV, or the images would
/// need a table per index.
std::string uav_body(const nodes::UavNodeConfig& c) {
    Writer w;
    write_coverage(w, "c.coverage.", c.coverage);
    w.u("c.status_period_ticks", c.status_period_ticks);
    write_mission(w, "c.mission.", c.mission);
    return w.text;
}

std::string ugv_body(const nodes::UgvNodeConfig& c) {
    Writer w;
    write_planner(w, "c.planner.", c.planner);
    write_mission(w, "c.mission.", c.mission);
    return w.text;
}

std::string monitor_body(const nodes::MonitorNodeConfig& c) {
    Writer w;
    w.u("c.uavs", c.uavs);
    w.u("c.ugvs", c.ugvs);
    w.u("c.signals", c.signals);
    w.u("c.obstacles", c.obstacles);
    for (int k = 0; k < c.signals; ++k) {
        const nodes::MonitoredSignal& s = c.signal[k];
        w.raw("c.signal[" + std::to_string(k) + "] = {" + flt(s.x_m) + ", " + flt(s.y_m) + ", " + flt(s.sigma_m) + "};");
    }
    for (int k = 0; k < c.obstacles; ++k) {
        const nodes::MonitoredObstacle& o = c.obstacle[k];
        w.raw("c.obstacle[" + std::to_string(k) + "] = {" + flt(o.x_m) + ", " + flt(o.y_m) + ", " + flt(o.radius_m) + ", " +
              flt(o.vel_x_mps) + ", " + flt(o.vel_y_mps) + "};");
    }
    w.b("c.monitored", c.monitored);
    w.raw("std::strncpy(c.advice_formula, \"" + std::string(c.advice_formula) + "\", sizeof c.advice_formula - 1);");
    w.raw("c.advice_formula[sizeof c.advice_formula - 1] = '\\0';");
    write_advice(w, "c.advice.", c.advice);
    w.b("c.correct_targets", c.correct_targets);
    w.f("c.target_clearance_m", c.target_clearance_m);
    w.f("c.reach_epsilon_m", c.reach_epsilon_m);
    w.f("c.t_f_s", c.t_f_s);
    w.u("c.end_tick", c.end_tick);
    return w.text;
}

int fail(const std::string& msg) {
    std::fprintf(stderr, "node_config_table: %s\n", msg.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scenario_path, out_path;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i], v = argv[i + 1];
        if (k == "--scenario") scenario_path = v;
        else if (k == "--out") out_path = v;
        else {
            std::fprintf(stderr, "node_config_table: unknown option %s\n", k.c_str());
            return 2;
        }
    }
    if (scenario_path.empty() || out_path.empty()) {
        std::fprintf(stderr, "usage: node_config_table --scenario FILE --out FILE.hpp\n");
        return 2;
    }
    sim::Scenario s;
    std::string error;
    if (!sim::load_scenario(scenario_path, s, error)) return fail(error);
    // The CAN plan's instance counts (docs/design.md §5).
    if (s.uavs < 1 || s.uavs > 20 || s.ugvs < 0 || s.ugvs > 20) return fail(scenario_path + ": fleet size outside the CAN plan");
    if (s.signals.size() > nodes::MonitorNodeConfig::kMaxSignals) return fail(scenario_path + ": too many signals");
    if (s.obstacles.size() > nodes::MonitorNodeConfig::kMaxObstacles) return fail(scenario_path + ": too many obstacles");

    const std::string uav = uav_body(sim::uav_config(s, 0));
    for (int i = 1; i < s.uavs; ++i)
        if (uav_body(sim::uav_config(s, i)) != uav) return fail("uav_config() differs between UAVs beyond the index");
    const std::string ugv = ugv_body(sim::ugv_config(s, 0));
    for (int i = 1; i < s.ugvs; ++i)
        if (ugv_body(sim::ugv_config(s, i)) != ugv) return fail("ugv_config() differs between UGVs beyond the index");

    std::string source = scenario_path;
    const std::size_t slash = source.find_last_of('/');
    if (slash != std::string::npos) source = source.substr(slash + 1);
    std::string h;
    h += "#pragma once\n";
    h += "// Generated by tools/node_config_table from " + source + ". Do not edit: change the scenario\n";
    h += "// file or FLEET_STM32F446_SCENARIO. The values are sim_host/apps/node_params.hpp's for that file.\n";
    h += "#include <cstdint>\n#include <cstring>\n\n";
    h += "#include \"nodes/monitor_node.hpp\"\n#include \"nodes/uav_node.hpp\"\n#include \"nodes/ugv_node.hpp\"\n\n";
    h += "namespace fleet::image {\n\n";
    h += "constexpr const char* kScenarioSource = \"" + source + "\";\n";
    h += "constexpr int kUavs = " + std::to_string(s.uavs) + ";\n";
    h += "constexpr int kUgvs = " + std::to_string(s.ugvs) + ";\n";
    h += "constexpr std::uint32_t kTickPeriodMs = " + std::to_string(s.tick_period_ms) + "u;\n\n";
    h += "inline nodes::UavNodeConfig uav_config(std::uint8_t index) {\n    nodes::UavNodeConfig c;\n";
    h += "    c.uav_index = index;\n" + uav + "    return c;\n}\n\n";
    h += "inline nodes::UgvNodeConfig ugv_config(std::uint8_t index) {\n    nodes::UgvNodeConfig c;\n";
    h += "    c.ugv_index = index;\n" + ugv + "    return c;\n}\n\n";
    h += "inline nodes::MonitorNodeConfig monitor_config() {\n    nodes::MonitorNodeConfig c;\n";
    h += monitor_body(sim::monitor_config(s)) + "    return c;\n}\n\n";
    h += "}  // namespace fleet::image\n";

    std::FILE* f = std::fopen(out_path.c_str(), "w");
    if (f == nullptr) {
        std::fprintf(stderr, "node_config_table: cannot write %s\n", out_path.c_str());
        return 2;
    }
    const bool written = std::fputs(h.c_str(), f) >= 0;
    return std::fclose(f) == 0 && written ? 0 : 2;
}
