// Reproductions of what a hostile sender did to a mission (one process, loopback bus, the
// same nodes): a replayed end-of-mission SYNC, a forged "ended" with a valid CRC, a forged
// detection from a UAV the fleet does not have, forged monitor frames for formulas the spec
// does not have, a replayed recorded tick. Each run must complete with no node lost and write
// the same traces and report as the clean run.
#include <cstdint>
#include <string>
#include <vector>

#include "fleet_can/codecs.hpp"
#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "scenario/scenario.hpp"

// Last: it includes CppUTest, whose leak-detection macros redefine new.
#include "mission_run.hpp"

using namespace fleet;
using namespace fleet::sim;
using fleet::test::fresh_dir;
using fleet::test::slurp;

namespace {

Scenario ci_small() { return fleet::test::scenario_file("ci_small.json"); }

struct Outcome {
    std::string dir;
    MissionResult result;
};

Outcome run_mission(const std::string& tag, const std::vector<std::pair<int, hal::CanFrame>>& inject) {
    Outcome o;
    o.dir = fresh_dir(tag);
    InProcessOptions opt;
    opt.out_dir = o.dir;
    opt.inject = inject;
    o.result = fleet::test::run_inproc(ci_small(), opt);
    return o;
}

template <class Msg>
hal::CanFrame frame_of(Msg m, std::uint8_t instance, std::uint8_t counter) {
    m.alive_counter = counter;
    hal::CanFrame f;
    CHECK(can::encode(m, instance, f) == core::CodecStatus::Ok);  // a valid CRC: only freshness can tell
    return f;
}

void same_outputs(const Outcome& clean, const Outcome& attacked) {
    for (const char* file : {"uav_trace.csv", "ugv_trace.csv", "report.csv", "target_corrections.csv"}) {
        CHECK_TEXT(slurp(clean.dir + "/" + file) == slurp(attacked.dir + "/" + file), file);
    }
    // robustness.csv: the same rows (the forged formulas never become rows).
    CHECK(slurp(clean.dir + "/robustness.csv") == slurp(attacked.dir + "/robustness.csv"));
    LONGS_EQUAL(0, attacked.result.sim.nodes_lost_total);
    LONGS_EQUAL(0, attacked.result.sim.missing_frames);
}

}  // namespace

TEST_GROUP(ForgedFrames){};

TEST(ForgedFrames, AReplayedOrForgedEndOfMissionChangesNothing) {
    const Outcome clean = run_mission("clean", {});
    const int end_tick = ci_small().ticks_to_tf() + 1;
    can::SimSync last;  // the last SYNC of an earlier run, and a forged early end at the next tick
    last.tick = static_cast<std::uint32_t>(end_tick);
    last.tick_period_ms = 100;
    last.phase = 2;
    can::SimSync early = last;
    early.tick = 151;
    const Outcome attacked = run_mission("forged_end", {{150, frame_of(last, 0, 3)}, {150, frame_of(early, 0, 4)}});
    same_outputs(clean, attacked);
}

TEST(ForgedFrames, ForgedDetectionsAndMonitorFramesNeverBecomeData) {
    const Outcome clean = run_mission("clean2", {});
    const Scenario s = ci_small();
    can::UavSignalDet det;  // a "UAV 9" of the 6-UAV fleet reports a signal
    det.signal_index = 5;
    det.pos_x_m = 10.0f;
    det.pos_y_m = 90.0f;
    det.sigma_m = 5.0f;
    can::MonVerdict verdict;  // a final report line for a formula the spec does not have
    verdict.formula = 11;
    verdict.agent = 63;
    verdict.robustness_m = -44.0f;
    verdict.verdict = 2;
    can::MonRobustness rob;  // and a robustness frame for it
    rob.rob_lower_m = -1.0f;
    rob.rob_upper_m = -1.0f;
    rob.verdict = 2;
    std::vector<std::pair<int, hal::CanFrame>> inject = {
        {20, frame_of(det, 9, 0)}, {30, frame_of(verdict, 0, 0)}, {31, frame_of(rob, 11, 0)}};
    const Outcome attacked = run_mission("forged_data", inject);
    same_outputs(clean, attacked);
    CHECK(s.uavs < 9);
}

TEST(ForgedFrames, AReplayedRecordedTickIsRejectedFrameByFrame) {
    // The SYNCs of ticks 100..109, replayed at tick 300: none of them steps a node.
    const Outcome clean = run_mission("clean3", {});
    std::vector<std::pair<int, hal::CanFrame>> inject;
    for (std::uint32_t k = 100; k < 110; ++k) {
        can::SimSync s;
        s.tick = k;
        s.tick_period_ms = 100;
        s.phase = 0;
        inject.push_back({300, frame_of(s, 0, static_cast<std::uint8_t>(k % 16))});
    }
    const Outcome attacked = run_mission("replayed", inject);
    same_outputs(clean, attacked);
}
