// Lost and corrupted frames (seeded, on every delivery of the loopback bus), a lost
// end-of-mission SYNC, a killed node and its restart: the mission still ends with a verdict for
// every formula, the monitor's engine takes exactly one sample per tick, the report has one row
// per formula, and a killed node is declared lost within 3 periods and back within 3 ticks of
// its restart.
#include <cstdint>
#include <string>

#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "nodes/echo_history.hpp"
#include "scenario/scenario.hpp"

// Last: it includes CppUTest, whose leak-detection macros redefine new.
#include "mission_run.hpp"

using namespace fleet;
using namespace fleet::sim;
using fleet::test::fresh_dir;
using fleet::test::slurp;

namespace {

Scenario ci_small() { return fleet::test::scenario_file("ci_small.json"); }

MissionResult run_with(const InProcessOptions& opt) { return fleet::test::run_inproc(ci_small(), opt); }

int count_of(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST_GROUP(EchoHistory){};

TEST(EchoHistory, FindsTheValueOfATickAmongTheLastFew) {
    nodes::EchoHistory<4> h;
    POINTERS_EQUAL(nullptr, h.find(7));
    for (std::uint8_t t = 250; t != 3; ++t) h.put(t, nodes::PlanePoint{float(t), -float(t)});  // 250..255, 0..2
    POINTERS_EQUAL(nullptr, h.find(254));  // older than the last 4
    CHECK(h.find(255) != nullptr);
    DOUBLES_EQUAL(2.0, h.find(2)->x_m, 0.0);
    h.put(2, nodes::PlanePoint{9.0f, 9.0f});  // the same tick again replaces, keeps the others
    DOUBLES_EQUAL(9.0, h.find(2)->x_m, 0.0);
    CHECK(h.find(255) != nullptr);
}

TEST_GROUP(LossyBus){};

TEST(LossyBus, FivePercentLossAndOnePercentCorruptionStillGiveEveryVerdict) {
    const Scenario s = ci_small();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        InProcessOptions opt;
        opt.out_dir = fresh_dir("lossy_" + std::to_string(seed));
        opt.faults.loss = 0.05;
        opt.faults.corrupt = 0.01;
        opt.faults.seed = seed;
        const MissionResult r = run_with(opt);
        CHECK(r.bus.faults_lost > 1000);  // the faults really happened
        CHECK(r.rejected_bad_crc > 100);
        // One sample per tick 0..t_f, also for the ticks whose SYNC the monitor lost.
        LONGS_EQUAL(s.ticks_to_tf() + 1, r.monitor_samples);
        const std::string report = slurp(opt.out_dir + "/report.csv");
        CHECK(!r.formulas.empty());
        for (const FormulaOutcome& f : r.formulas) {
            CHECK_FALSE_TEXT(f.unknown, f.name.c_str());
            LONGS_EQUAL_TEXT(1, count_of(report, "\n" + f.name + ","), f.name.c_str());  // one row each
        }
        LONGS_EQUAL(0, count_of(report, "unknown"));
    }
}

TEST(LossyBus, AKilledNodeIsDeclaredLostWithinThreePeriodsAndRejoinsWithinThreeTicks) {
    InProcessOptions opt;
    opt.kill_uav = 2;
    opt.kill_uav_at_tick = 100;
    opt.restart_uav_at_tick = 160;
    const MissionResult r = run_with(opt);
    LONGS_EQUAL(1, r.sim.nodes_lost_total);
    CHECK(r.sim.last_loss_tick >= opt.kill_uav_at_tick);
    CHECK(r.sim.last_loss_tick - opt.kill_uav_at_tick < 3);  // missed ticks 100, 101, 102: lost at 102
    CHECK(r.sim.last_rejoin_tick >= opt.restart_uav_at_tick);
    CHECK(r.sim.last_rejoin_tick - opt.restart_uav_at_tick < 3);
    LONGS_EQUAL(0, r.sim.dead_nodes);
    LONGS_EQUAL(opt.restart_uav_at_tick - opt.kill_uav_at_tick, r.sim.missing_frames);  // one per dead tick
}
