// The monitor's handoff-target check (MON_Target, target_in_obstacle: project): a target found
// Safe is not checked again on later ticks, until a new x* comes; that new x* is checked at the
// next planning SYNC and corrected out of the obstacle if it needs to be (firmware/nodes/
// monitor_node.cpp, check_targets). ci_small's obstacle: (60, 20), r = 5 m, standing still.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "apps/node_params.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "nodes/monitor_node.hpp"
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

    Harness() {
        std::string error;
        CHECK_TEXT(sim::load_scenario(std::string(FLEET_SCENARIO_DIR) + "/ci_small.json", s, error), error.c_str());
        std::vector<std::string> names;
        CHECK_TEXT(sim::load_mission_spec(std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl", s, *spec, names, error),
                   error.c_str());
        node = std::make_unique<nodes::MonitorNode>(sim::monitor_config(s), *spec, port, clock, cells.data(),
                                                    nodes::MonitorNode::kHostCells);
        CHECK(node->begin_status() == monitor::EngineStatus::Ok);
        tick = static_cast<std::uint32_t>(s.t_c_s * 1000.0 / s.tick_period_ms) + 1;  // planning
    }

    void handoff(float x_m, float y_m) {  // UAV 0 hands x* to UGV 0
        can::UavHandoff h;
        h.target_x_m = x_m;
        h.target_y_m = y_m;
        h.ugv_index = 0;
        h.obstacle_count = 1;
        h.alive_counter = handoff_alive++ & 0x0Fu;
        hal::CanFrame f;
        CHECK(CodecStatus::Ok == can::encode(h, 0, f));
        node->on_frame(f);
    }

    /// A planning SYNC; returns the MON_Target frames for UGV 0 it produced.
    std::vector<can::MonTarget> sync() {
        port.sent().clear();
        can::SimSync m;
        m.tick = tick++;
        m.tick_period_ms = static_cast<std::uint16_t>(s.tick_period_ms);
        m.phase = can::code(can::Phase::Planning);
        m.alive_counter = sync_alive++ & 0x0Fu;
        hal::CanFrame f;
        CHECK(CodecStatus::Ok == can::encode(m, 0, f));
        node->on_frame(f);
        std::vector<can::MonTarget> out;
        for (const hal::CanFrame& g : port.sent()) {
            can::MonTarget t;
            std::uint8_t inst = 0;
            if (can::decode(g, t, inst) == CodecStatus::Ok && inst == 0) out.push_back(t);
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
