// The monitor node (firmware/nodes/monitor_node.cpp) on ci_small with specs/phi.sastl:
// - its handoff-target check (MON_Target, target_in_obstacle: project): a target found Safe is
//   not checked again on later ticks, until a new x* comes; that new x* is checked at a later
//   planning SYNC and corrected out of the obstacle if it needs to be; at most
//   kTargetChecksPerTick targets are checked per tick, the others the tick after.
//   ci_small's obstacle: (60, 20), r = 5 m, standing still.
// - its end: finishing the engine is spread over the end SYNC and its repeats; the verdicts
//   come once it is closed, by the last repeat, and equal those of a monitor that closes at once.
// - its publishing: each formula's MON_Robustness every 2nd tick, MON_Members every 5th, the
//   formulas' frames spread over the ticks of the period.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "apps/node_params.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "nodes/monitor_node.hpp"
#include "nodes/sync_gate.hpp"
#include "replay/monitor_replay.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet;
using can::CodecStatus;

namespace {

struct Harness {
    sim::Scenario s;
    std::unique_ptr<monitor::CompiledSpec> spec = std::make_unique<monitor::CompiledSpec>();
    std::vector<monitor::Cell> cells = std::vector<monitor::Cell>(nodes::MonitorNode::kHostCells);
    sim::CapturePort port;  // keeps what the monitor sends
    hal::loopback::SimClock clock;
    std::unique_ptr<nodes::MonitorNode> node;
    std::uint8_t handoff_alive = 0, sync_alive = 0;
    std::uint32_t tick = 0;
    std::uint32_t end_tick = 0;
    std::size_t formulas = 0;

    explicit Harness(bool end_tick_known = true) {
        std::string error;
        CHECK_TEXT(sim::load_scenario(std::string(FLEET_SCENARIO_DIR) + "/ci_small.json", s, error), error.c_str());
        std::vector<std::string> names;
        CHECK_TEXT(sim::load_mission_spec(std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl", s, *spec, names, error),
                   error.c_str());
        nodes::MonitorNodeConfig config = sim::monitor_config(s);
        end_tick = config.end_tick;
        if (!end_tick_known) config.end_tick = 0;  // an end whose repeat cannot be told: closes at once
        formulas = names.size();
        node = std::make_unique<nodes::MonitorNode>(config, *spec, port, clock, cells.data(),
                                                    nodes::MonitorNode::kHostCells);
        CHECK(node->begin_status() == monitor::EngineStatus::Ok);
        tick = static_cast<std::uint32_t>(s.t_c_s * 1000.0 / s.tick_period_ms) + 1;  // planning
    }

    void handoff(float x_m, float y_m, std::uint8_t ugv = 0) {  // UAV 0 hands x* to a UGV
        can::UavHandoff h;
        h.target_x_m = x_m;
        h.target_y_m = y_m;
        h.ugv_index = ugv;
        h.obstacle_count = 1;
        h.alive_counter = handoff_alive++ & 0x0Fu;
        hal::CanFrame f;
        CHECK(CodecStatus::Ok == can::encode(h, 0, f));
        node->on_frame(f);
    }

    /// A SYNC of the given phase at the next tick; port.sent() holds what the monitor answered.
    void sync_frame(can::Phase phase) {
        port.sent().clear();
        can::SimSync m;
        m.tick = tick++;
        m.tick_period_ms = static_cast<std::uint16_t>(s.tick_period_ms);
        m.phase = can::code(phase);
        m.alive_counter = sync_alive++ & 0x0Fu;
        hal::CanFrame f;
        CHECK(CodecStatus::Ok == can::encode(m, 0, f));
        node->on_frame(f);
    }

    /// The frames of one family the last SYNC produced, decoded, with their instances.
    template <class Msg>
    std::vector<std::pair<std::uint8_t, Msg>> answered() {
        std::vector<std::pair<std::uint8_t, Msg>> out;
        for (const hal::CanFrame& g : port.sent()) {
            Msg m;
            std::uint8_t inst = 0;
            if (can::decode(g, m, inst) == CodecStatus::Ok) out.emplace_back(inst, m);
        }
        return out;
    }

    /// A planning SYNC; returns the MON_Target frames for UGV 0 it produced.
    std::vector<can::MonTarget> sync() {
        sync_frame(can::Phase::Planning);
        std::vector<can::MonTarget> out;
        for (const auto& t : answered<can::MonTarget>()) {
            if (t.first == 0) out.push_back(t.second);
        }
        return out;
    }
};

}  // namespace

TEST_GROUP(MonitorTargets){};

TEST(MonitorTargets, ANewTargetAfterASafeOneIsCheckedAndCorrected) {
    Harness h;
    h.handoff(20.0f, 80.0f);  // far from the obstacle: Safe
    for (int k = 0; k < 3; ++k) CHECK(h.sync().empty());
    CHECK_FALSE(h.node->target_corrected(0));
    LONGS_EQUAL(0, h.node->counters().targets_corrected);

    h.handoff(61.0f, 21.0f);  // a new x*, inside the obstacle
    const std::vector<can::MonTarget> sent = h.sync();
    LONGS_EQUAL(1, sent.size());
    CHECK(h.node->target_corrected(0));
    LONGS_EQUAL(1, h.node->counters().targets_corrected);
    const double d = std::hypot(sent[0].target_x_m - 60.0, sent[0].target_y_m - 20.0);
    CHECK(d >= 5.0 + 0.02);  // out of the obstacle and its margin

    h.handoff(20.0f, 80.0f);  // a safe x* again: the correction is dropped, nothing sent
    CHECK(h.sync().empty());
    CHECK_FALSE(h.node->target_corrected(0));
}

TEST(MonitorTargets, ARepeatedHandoffKeepsTheCorrection) {
    Harness h;
    h.handoff(61.0f, 21.0f);
    LONGS_EQUAL(1, h.sync().size());
    h.handoff(61.0f, 21.0f);  // the UAV repeats x* once per second
    CHECK(h.sync().empty());  // the correction is repeated once per second, not every tick
    CHECK(h.node->target_corrected(0));
    LONGS_EQUAL(1, h.node->counters().targets_corrected);
}

TEST(MonitorTargets, AtMostFourTargetsAreCheckedPerTickTheRestTheTickAfter) {
    Harness h;
    const std::uint8_t ugvs = static_cast<std::uint8_t>(h.s.ugvs);
    CHECK(ugvs > 4);
    for (std::uint8_t b = 0; b < ugvs; ++b) h.handoff(61.0f, 21.0f, b);  // every x* inside the obstacle
    h.sync();
    LONGS_EQUAL(4, h.answered<can::MonTarget>().size());
    LONGS_EQUAL(4, h.node->counters().targets_corrected);
    h.sync();
    const auto second = h.answered<can::MonTarget>();
    LONGS_EQUAL(ugvs - 4, second.size());
    for (const auto& t : second) CHECK(t.first >= 4);  // the ones the first tick left, none twice
    LONGS_EQUAL(ugvs, h.node->counters().targets_corrected);
    for (std::uint8_t b = 0; b < ugvs; ++b) CHECK(h.node->target_corrected(b));
}

TEST_GROUP(MonitorPublishing){};

TEST(MonitorPublishing, EachFormulaKeepsItsPeriodAndTheFramesAreSpread) {
    Harness h;
    const std::size_t n = h.formulas;
    CHECK(n >= 4);
    std::vector<std::vector<std::uint32_t>> robustness(n), members(n);
    std::size_t most_robustness_in_a_tick = 0;
    for (int k = 0; k < 40; ++k) {
        const std::uint32_t tick = h.tick;
        h.sync_frame(can::Phase::Planning);
        const auto r = h.answered<can::MonRobustness>();
        most_robustness_in_a_tick = std::max(most_robustness_in_a_tick, r.size());
        for (const auto& m : r) robustness[m.first].push_back(tick);
        for (const auto& m : h.answered<can::MonMembers>()) members[m.first].push_back(tick);
    }
    for (std::size_t f = 0; f < n; ++f) {
        CHECK(robustness[f].size() >= 19);
        for (std::size_t i = 1; i < robustness[f].size(); ++i) LONGS_EQUAL(2, robustness[f][i] - robustness[f][i - 1]);
        for (std::size_t i = 1; i < members[f].size(); ++i) LONGS_EQUAL(5, members[f][i] - members[f][i - 1]);
    }
    LONGS_EQUAL((n + 1) / 2, most_robustness_in_a_tick);  // half the formulas per tick, not all every 2nd
}

TEST_GROUP(MonitorEnd){};

namespace {

struct EndRun {
    std::vector<can::MonVerdict> verdicts;  ///< of the end that first carried them
    int ends_until_verdicts = 0;             ///< 1: the first end
    bool finished = false;
};

// A mission of ci_small's ticks without vehicle states (every value held: verdicts unknown,
// robustness still computed), then the end and its repeats until the verdicts come.
EndRun fly_to_the_end(Harness& h) {
    h.tick = 1;
    while (h.tick < h.end_tick) {
        h.sync_frame(h.tick < h.end_tick / 2 ? can::Phase::Coverage : can::Phase::Planning);
    }
    EndRun run;
    for (std::uint32_t e = 0; e <= nodes::kEndSyncRepeats && run.verdicts.empty(); ++e) {
        h.sync_frame(can::Phase::Ended);
        ++run.ends_until_verdicts;
        for (const auto& v : h.answered<can::MonVerdict>()) run.verdicts.push_back(v.second);
    }
    run.finished = h.node->finished();
    return run;
}

}  // namespace

TEST(MonitorEnd, ClosingIsSpreadOverTheRepeatsAndGivesTheVerdictsOfClosingAtOnce) {
    Harness spread;
    Harness at_once(false);
    const EndRun a = fly_to_the_end(spread);
    const EndRun b = fly_to_the_end(at_once);
    CHECK(a.finished && b.finished);
    LONGS_EQUAL(1, b.ends_until_verdicts);
    CHECK(a.ends_until_verdicts > 1);  // phi4_stay's G[0, t_hold]: more closing than one end's share
    CHECK(a.ends_until_verdicts <= static_cast<int>(nodes::kEndSyncRepeats) + 1);
    LONGS_EQUAL(spread.formulas, a.verdicts.size());
    LONGS_EQUAL(b.verdicts.size(), a.verdicts.size());
    for (std::size_t f = 0; f < a.verdicts.size(); ++f) {
        LONGS_EQUAL(b.verdicts[f].formula, a.verdicts[f].formula);
        LONGS_EQUAL(b.verdicts[f].verdict, a.verdicts[f].verdict);
        DOUBLES_EQUAL(b.verdicts[f].robustness_m, a.verdicts[f].robustness_m, 0.0);
        DOUBLES_EQUAL(b.verdicts[f].decided_at_s, a.verdicts[f].decided_at_s, 0.0);
    }
    // A repeat after the verdicts answers with them again (a lost MON_Verdict comes again).
    spread.sync_frame(can::Phase::Ended);
    LONGS_EQUAL(spread.formulas, spread.answered<can::MonVerdict>().size());
}
