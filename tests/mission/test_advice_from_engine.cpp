// The advice comes from the SaSTL engine, not from geometry of its own: the same mission with
// a tighter phi3 predicate in the spec (code unchanged) puts different MON_Advice frames on
// the bus, the Rho they carry is the engine's member value (the clearance less the tightening),
// and every corrected target (MON_Target) lies outside every obstacle's margin.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "scenario/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::sim;
using fleet::test::fresh_dir;
using fleet::test::slurp;

namespace {

/// Runs dense_obstacles (seed 18: a target inside an obstacle) with `spec_text`; returns its folder.
std::string run_with_spec(const std::string& tag, const std::string& spec_text) {
    Scenario s;
    std::string error;
    CHECK_TEXT(load_scenario(std::string(FLEET_SCENARIO_DIR) + "/dense_obstacles.json", s, error), error.c_str());
    s.seed = 18;
    const std::string dir = fresh_dir(tag);
    const std::string spec = dir + "/spec.sastl";
    std::ofstream(spec) << spec_text;
    InProcessOptions opt;
    opt.out_dir = dir;
    opt.spec_path = spec;
    InProcessMission m(s, opt);
    MissionResult r;
    CHECK_TEXT(m.run(r, error), error.c_str());
    return dir;
}

/// MON_Advice payloads (0x240..0x25F) of a candump -L log, in order.
std::vector<std::string> advice_frames(const std::string& dir) {
    std::vector<std::string> out;
    std::istringstream in(slurp(dir + "/bus.log"));
    std::string line;
    while (std::getline(in, line)) {
        const std::size_t p = line.find(" vcan0 2");
        if (p == std::string::npos) continue;
        const unsigned id = static_cast<unsigned>(std::strtoul(line.c_str() + p + 7, nullptr, 16));
        if (id >= 0x240 && id < 0x260) out.push_back(line.substr(p + 7));
    }
    return out;
}

/// MON_Advice frames whose Level (bits 56-57, DBC) is not clear.
int advised(const std::vector<std::string>& frames) {
    int n = 0;
    for (const std::string& f : frames) {
        const std::size_t hash = f.find('#');
        const unsigned byte7 = static_cast<unsigned>(std::strtoul(f.substr(hash + 1 + 14, 2).c_str(), nullptr, 16));
        n += (byte7 & 3u) != 0u;
    }
    return n;
}

/// Per-UGV phi3 rows of robustness.csv: (t, ugv) -> value.
std::map<std::pair<long, int>, double> phi3_rows(const std::string& dir) {
    std::map<std::pair<long, int>, double> out;
    std::istringstream in(slurp(dir + "/robustness.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        double t = 0, lo = 0, hi = 0;
        int agent = 0;
        char formula[32] = "";
        if (std::sscanf(line.c_str(), "%lf,%31[^,],%d,%lf,%lf", &t, formula, &agent, &lo, &hi) != 5) continue;
        if (std::string(formula) == "phi3" && agent >= 0) out[{std::lround(t * 10), agent}] = lo;
    }
    return out;
}

const char* const kPhi3 = "const t_c = 100\nconst t_f = 200\n"
                          "formula phi3 = G[t_c, t_f] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r\n";
const char* const kPhi3Tight = "const t_c = 100\nconst t_f = 200\n"
                               "formula phi3 = G[t_c, t_f] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r + 1\n";

}  // namespace

TEST_GROUP(AdviceFromEngine){};

TEST(AdviceFromEngine, ATighterPhi3InTheSpecChangesTheAdvice) {
    const std::string plain = run_with_spec("advice_plain", kPhi3);
    const std::string tight = run_with_spec("advice_tight", kPhi3Tight);
    const std::vector<std::string> a = advice_frames(plain), b = advice_frames(tight);
    CHECK(a.size() > 1000);
    CHECK(a != b);
    // The published per-UGV values are the engine's: the tighter predicate's are 1 m lower
    // wherever the two runs still had the UGV at the same place (the first planning tick).
    const auto ra = phi3_rows(plain), rb = phi3_rows(tight);
    CHECK(!ra.empty());
    const auto first = ra.begin()->first;
    DOUBLES_EQUAL(ra.at(first) - 1.0, rb.at(first), 0.011);  // Rho has 0.01 m resolution
    // And the tighter spec made the monitor advise more: more frames with a non-clear Level.
    CHECK(advised(b) > advised(a));
}

TEST(AdviceFromEngine, CorrectedTargetsLieOutsideEveryObstacleMargin) {
    const std::string dir = run_with_spec("advice_targets", kPhi3);
    Scenario s;
    std::string error;
    CHECK(load_scenario(std::string(FLEET_SCENARIO_DIR) + "/dense_obstacles.json", s, error));
    std::istringstream in(slurp(dir + "/target_corrections.csv"));
    std::string line;
    std::getline(in, line);
    int rows = 0;
    while (std::getline(in, line)) {
        double t = 0, ox = 0, oy = 0, cx = 0, cy = 0;
        int ugv = 0;
        CHECK(std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf,%lf", &t, &ugv, &ox, &oy, &cx, &cy) == 6);
        for (const ObstacleSpec& o : s.obstacles) {
            // Along the obstacle's whole track over [t, t_f]: clear of r_o + base margin.
            for (double u = t; u <= s.t_f_s; u += 1.0) {
                const double d = std::hypot(cx - (o.x_m + o.vel_x_mps * u), cy - (o.y_m + o.vel_y_mps * u));
                CHECK(d >= o.radius_m + 0.02);
            }
        }
        ++rows;
    }
    CHECK(rows >= 1);  // seed 18 hands UGV 7 a target inside obstacle (80, 22)
}
