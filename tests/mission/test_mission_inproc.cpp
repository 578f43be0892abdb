// The mission in one process over the loopback bus: scenario validation, lockstep
// determinism, the outcome of the paper's default scenario, and a node lost mid-run.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "scenario/scenario.hpp"

// Last: it includes CppUTest, whose leak-detection macros redefine new.
#include "mission_run.hpp"

using namespace fleet::sim;
using fleet::test::fresh_dir;
using fleet::test::slurp;

namespace {

Scenario load(const char* name) { return fleet::test::scenario_file(name); }

/// Last row per UGV of ugv_trace.csv: x, y, target x, target y, flags.
struct UgvEnd {
    double x = 0, y = 0, tx = NAN, ty = NAN;
    int flags = 0;
};
std::vector<UgvEnd> ugv_ends(const std::string& dir, int ugvs) {
    std::vector<UgvEnd> end(static_cast<std::size_t>(ugvs));
    std::ifstream in(dir + "/ugv_trace.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        double t, x, y, tx = NAN, ty = NAN, slack;
        int i, st, flags;
        char txs[32] = "", tys[32] = "";
        if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%31[^,],%31[^,],%lf,%d,%d", &t, &i, &x, &y, txs, tys, &slack, &st,
                        &flags) == 9) {
            tx = std::atof(txs);
            ty = std::atof(tys);
        } else if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,,,%lf,%d,%d", &t, &i, &x, &y, &slack, &st, &flags) != 7) {
            continue;
        }
        end[static_cast<std::size_t>(i)] = UgvEnd{x, y, tx, ty, flags};
    }
    return end;
}

}  // namespace

TEST_GROUP(Scenario){};

TEST(Scenario, ShippedScenariosLoad) {
    for (const char* name : {"paper_default.json", "formation.json", "dense_obstacles.json", "ci_small.json"}) load(name);
}

TEST(Scenario, ErrorsNameTheOffendingValue) {
    struct Case {
        const char* json;
        const char* expect;
    };
    const Case cases[] = {
        {R"({"description": "x"})", "t.json: name: missing"},
        {R"({"name": "a", "uavz": 3})", "t.json: uavz: unknown key"},
        {R"({"name": "a", "obstacles": [{"x": 1, "y": 2, "r": -1}]})", "t.json: obstacles[0].r: must be in"},
        {R"({"name": "a", "t_c_s": 100, "t_f_s": 50})", "t.json: t_f_s: must be after t_c_s"},
        {R"({"name": "a", "coverage": {"neighbours": "all"}})", "t.json: coverage.neighbours: must be bus or range"},
        {R"({"name": "a", "signals": [{"x": 1, "y": 2}]})", "t.json: signals[0].variance: missing"},
        {R"({"name": "a",)", "t.json: [json.exception.parse_error"},
        {R"({"name": "a", "base": [80, 0], "obstacles": [{"x": 80, "y": 3, "r": 5}]})", "t.json: obstacles[0]: covers the base"},
        {R"({"name": "a", "obstacles": [{"x": 50, "y": 50, "r": 5}, {"x": 58, "y": 50, "r": 4}]})",
         "t.json: obstacles[1]: overlaps obstacles[0]"},
    };
    for (const Case& c : cases) {
        Scenario s;
        std::string error;
        CHECK_FALSE(parse_scenario(c.json, "t.json", s, error));
        CHECK_TEXT(error.rfind(c.expect, 0) == 0, (error + "  (wanted: " + c.expect + ")").c_str());
    }
}

TEST_GROUP(MissionInProcess){};

TEST(MissionInProcess, LockstepRunsAreBitIdentical) {
    const Scenario s = load("ci_small.json");
    std::string a = fresh_dir("det_a"), b = fresh_dir("det_b");
    for (const std::string& dir : {a, b}) {
        InProcessOptions opt;
        opt.out_dir = dir;
        const MissionResult r = fleet::test::run_inproc(s, opt);
        LONGS_EQUAL(0, r.sim.missing_frames);
    }
    for (const char* f : {"uav_trace.csv", "ugv_trace.csv", "bus.log"}) {
        const std::string x = slurp(a + "/" + f), y = slurp(b + "/" + f);
        CHECK(x.size() > 1000);
        CHECK_TEXT(x == y, f);
    }
}

TEST(MissionInProcess, PaperDefaultEveryUgvReachesItsTargetClearOfObstacles) {
    const Scenario s = load("paper_default.json");
    const std::string dir = fresh_dir("paper");
    InProcessOptions opt;
    opt.out_dir = dir;
    opt.bus_log = false;
    const MissionResult r = fleet::test::run_inproc(s, opt);
    LONGS_EQUAL(0, r.sim.missing_frames);
    const std::vector<UgvEnd> end = ugv_ends(dir, s.ugvs);
    int reached = 0;
    for (const UgvEnd& e : end) {
        CHECK(std::isfinite(e.tx));  // every UGV got a handoff
        if (std::hypot(e.x - e.tx, e.y - e.ty) <= s.epsilon_m && (e.flags & 1)) ++reached;
    }
    // Targets are the UAVs' final positions; one inside an obstacle is the paper's rare
    // phi3/phi4 conflict (Table 1), so allow one.
    CHECK(reached >= s.ugvs - 1);
}

TEST(MissionInProcess, NodeLostMidRunIsDetectedAndTheRunStillEnds) {
    const Scenario s = load("ci_small.json");
    InProcessOptions opt;
    opt.out_dir = fresh_dir("killed");
    opt.kill_uav = 1;
    opt.kill_uav_at_tick = 50;
    const MissionResult r = fleet::test::run_inproc(s, opt);
    LONGS_EQUAL(s.ticks_to_tf() + 2, r.ticks);
    LONGS_EQUAL(1, r.sim.nodes_lost_total);
    CHECK(r.sim.missing_frames >= SimCore::kDeadAfterMisses);
    // Lost after 5 ticks without an answer, then not waited for: the count stops there.
    CHECK(r.sim.missing_frames <= static_cast<std::uint64_t>(s.ticks_to_tf() + 1));
}
