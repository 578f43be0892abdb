// SecOC over a whole mission (one process, loopback bus, the same nodes; ci_small):
//  - with SecOC on the traces and the report are byte-identical to SecOC off, and the bus log
//    (what the simulator hears) has the same frames at the same times: a protected frame is
//    handed up when its authenticator arrives, so within a delivery it can come after
//    unprotected frames it used to precede (nodes do not depend on that order, docs/design.md §6);
//  - forged SYNC, setpoint, advice and robustness frames with a valid CRC and every alive
//    counter (so one of them is the one receivers expect) move the mission with SecOC off and
//    change nothing with it on;
//  - authenticated frames recorded from the bus and replayed later are rejected, each once
//    at every port that hears it, as stale.
#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fleet_can/codecs.hpp"
#include "inproc/inproc_mission.hpp"
#include "mission_files.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"
#include "scenario/scenario.hpp"
#include "secoc/secoc_port.hpp"

// Last: it includes CppUTest, whose leak-detection macros redefine new.
#include "mission_run.hpp"

using namespace fleet;
using namespace fleet::sim;
using fleet::test::fresh_dir;
using fleet::test::slurp;

namespace {

using Injection = std::vector<std::pair<int, hal::CanFrame>>;

Scenario ci_small() { return fleet::test::scenario_file("ci_small.json"); }

core::SecOcKey mission_key() {
    core::SecOcKey k{};
    for (std::uint8_t i = 0; i < 16; ++i) k.bytes[i] = static_cast<std::uint8_t>(0xA5u ^ (31u * i));
    return k;
}

struct Outcome {
    std::string dir;
    MissionResult result;
};

Outcome run_mission(const std::string& tag, bool secoc, const Injection& inject = {},
                    std::vector<std::pair<int, hal::CanFrame>>* tap = nullptr) {
    Outcome o;
    o.dir = fresh_dir(tag);
    InProcessOptions opt;
    opt.out_dir = o.dir;
    opt.inject = inject;
    opt.secoc = secoc;
    opt.secoc_key = mission_key();
    opt.bus_tap = tap;
    o.result = fleet::test::run_inproc(ci_small(), opt);
    return o;
}

const char* const kOutputs[] = {"uav_trace.csv", "ugv_trace.csv", "report.csv", "robustness.csv",
                                "target_corrections.csv"};

/// The lines of a file, sorted: the bus log's frames regardless of their order within a time.
std::vector<std::string> sorted_lines(const std::string& path) {
    std::vector<std::string> lines;
    std::istringstream in(slurp(path));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::sort(lines.begin(), lines.end());
    return lines;
}

void same_outputs(const Outcome& a, const Outcome& b) {
    for (const char* file : kOutputs) {
        const std::string x = slurp(a.dir + "/" + file);
        CHECK_TEXT(!x.empty() || std::string(file) == "target_corrections.csv", file);
        CHECK_TEXT(x == slurp(b.dir + "/" + file), file);
    }
    const std::vector<std::string> log_a = sorted_lines(a.dir + "/bus.log");
    CHECK(log_a.size() > 1000u);
    CHECK(log_a == sorted_lines(b.dir + "/bus.log"));
    LONGS_EQUAL(0, b.result.sim.nodes_lost_total);
    LONGS_EQUAL(0, b.result.sim.missing_frames);
}

/// The same forged frame under all 16 alive counters: whatever a receiver expects next is among
/// them, so without SecOC the forgery is taken (and the real frame then looks repeated).
template <class Msg>
void forge(Injection& out, int tick, Msg m, std::uint8_t instance) {
    for (std::uint8_t c = 0; c < 16; ++c) {
        m.alive_counter = c;
        hal::CanFrame f;
        CHECK(can::encode(m, instance, f) == core::CodecStatus::Ok);
        out.push_back({tick, f});
    }
}

Injection forgeries(const Scenario& s) {
    Injection inject;
    const int plan = s.ticks_to_tc() + 50;  // planning phase: UGVs move, the monitor advises
    can::SimSync sync;                      // a SYNC of the next tick, early
    sync.tick = static_cast<std::uint32_t>(plan + 1);
    sync.tick_period_ms = static_cast<std::uint16_t>(s.tick_period_ms);
    sync.phase = 1;
    forge(inject, plan, sync, 0);
    can::UgvSetpoint sp;  // UGV 0 full speed away from its target
    sp.vel_x_mps = -3.0f;
    sp.vel_y_mps = 3.0f;
    for (int t = plan + 5; t < plan + 15; ++t) {
        sp.tick_echo = static_cast<std::uint8_t>(t & 0xFF);
        forge(inject, t, sp, 0);
    }
    can::MonAdvice adv;  // "all clear" for UGV 1, and a critical advice for UGV 2
    adv.rho_m = 50.0f;
    adv.gamma_scale = 1.0f;
    for (int t = plan + 20; t < plan + 30; ++t) forge(inject, t, adv, 1);
    adv.rho_m = -2.0f;
    adv.margin_add_m = 2.5f;
    adv.gamma_scale = 0.1f;
    adv.level = 2;
    for (int t = plan + 20; t < plan + 30; ++t) forge(inject, t, adv, 2);
    can::MonRobustness rob;  // formula 0 violated
    rob.rob_lower_m = -40.0f;
    rob.rob_upper_m = -40.0f;
    rob.verdict = 2;
    for (int t = plan + 30; t < plan + 40; ++t) forge(inject, t, rob, 0);
    return inject;
}

bool any_output_differs(const Outcome& a, const Outcome& b) {
    for (const char* file : kOutputs) {
        if (slurp(a.dir + "/" + file) != slurp(b.dir + "/" + file)) return true;
    }
    return false;
}

/// Ports of the in-process mission that hear frame f (the nodes' and the monitor's acceptance
/// filters; the simulator hears everything).
int receivers(const Scenario& s, const hal::CanFrame& f) {
    int n = 1;  // the simulator's port takes every frame
    hal::CanFilter mon[nodes::MonitorNode::kFilterCount];
    nodes::MonitorNode::acceptance_filters(mon);
    for (const hal::CanFilter& x : mon) {
        if (hal::filter_accepts(x, f)) {
            ++n;
            break;
        }
    }
    for (int i = 0; i < s.uavs; ++i) {
        hal::CanFilter flt[nodes::UavNode<100>::kFilterCount];
        nodes::UavNode<100>::acceptance_filters(static_cast<std::uint8_t>(i), flt);
        for (const hal::CanFilter& x : flt) {
            if (hal::filter_accepts(x, f)) {
                ++n;
                break;
            }
        }
    }
    for (int i = 0; i < s.ugvs; ++i) {
        hal::CanFilter flt[nodes::UgvNode::kFilterCount];
        nodes::UgvNode::acceptance_filters(static_cast<std::uint8_t>(i), flt);
        for (const hal::CanFilter& x : flt) {
            if (hal::filter_accepts(x, f)) {
                ++n;
                break;
            }
        }
    }
    return n;
}

}  // namespace

TEST_GROUP(SecOcMission){};

TEST(SecOcMission, OutputsAreByteIdenticalWithSecOcOnAndOff) {
    const Outcome off = run_mission("off", false);
    const Outcome on = run_mission("on", true);
    same_outputs(off, on);
    const secoc::SecOcCounters& c = on.result.secoc;
    CHECK(c.tx_protected > 0u);
    CHECK(c.rx_authentic > c.tx_protected);  // most protected frames have several receivers
    LONGS_EQUAL(0, c.rejected());
    LONGS_EQUAL(0, c.tx_auth_failed);
    LONGS_EQUAL(0, off.result.secoc.rx_authentic);
}

TEST(SecOcMission, ForgedFramesWithValidCrcMoveTheMissionOnlyWithSecOcOff) {
    const Scenario s = ci_small();
    const Injection inject = forgeries(s);
    const Outcome clean_off = run_mission("clean_off", false);
    const Outcome forged_off = run_mission("forged_off", false, inject);
    // The attack has teeth: without SecOC the forged setpoints steer UGV 0.
    CHECK(slurp(clean_off.dir + "/ugv_trace.csv") != slurp(forged_off.dir + "/ugv_trace.csv"));
    CHECK(any_output_differs(clean_off, forged_off));

    const Outcome clean_on = run_mission("clean_on", true);
    const Outcome forged_on = run_mission("forged_on", true, inject);
    same_outputs(clean_on, forged_on);
    // Not one forged frame was handed to a node: the same frames were authenticated as without them.
    LONGS_EQUAL(clean_on.result.secoc.rx_authentic, forged_on.result.secoc.rx_authentic);
    // Each forgery waited for an authenticator at every port that heard it, and was dropped.
    long expected = 0;
    for (const auto& [tick, f] : inject) expected += receivers(s, f);
    LONGS_EQUAL(expected, forged_on.result.secoc.rejected_unauthenticated);
    LONGS_EQUAL(expected, forged_on.result.secoc.rejected());
}

TEST(SecOcMission, ReplayedAuthenticatedFramesAreRejectedFrameByFrame) {
    const Scenario s = ci_small();
    std::vector<std::pair<int, hal::CanFrame>> recorded;
    const Outcome clean = run_mission("clean_rec", true, {}, &recorded);
    // Every protected frame on the bus during five planning ticks (SYNCs, states, setpoints,
    // advice, the monitor's reports) with its authenticator, each tick replayed 45 ticks later.
    const int from = s.ticks_to_tc() + 10, delay = 45;
    Injection inject;
    long expected = 0;
    int protected_frames = 0;
    for (const auto& [tick, f] : recorded) {
        if (tick < from || tick >= from + 5) continue;
        if (secoc::SecOcPort::protected_index(f.id) < 0 && secoc::SecOcPort::protected_of_auth(f.id) < 0) continue;
        inject.push_back({tick + delay, f});
        if (secoc::SecOcPort::protected_index(f.id) >= 0) {
            ++protected_frames;
            expected += receivers(s, f);
        }
    }
    CHECK(protected_frames > 5 * (1 + 2 * s.ugvs));
    const Outcome replayed = run_mission("replayed", true, inject);
    same_outputs(clean, replayed);
    LONGS_EQUAL(clean.result.secoc.rx_authentic, replayed.result.secoc.rx_authentic);
    // One rejection per replayed protected frame and port that hears it, all for freshness.
    LONGS_EQUAL(expected, replayed.result.secoc.rejected_stale);
    LONGS_EQUAL(expected, replayed.result.secoc.rejected());
}
