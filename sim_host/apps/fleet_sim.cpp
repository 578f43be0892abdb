// fleet_sim --scenario FILE --out DIR [--iface vcan0] [--spec FILE | --no-monitor] [--realtime]
//           [--key-file FILE]   (SecOC on: apps/secoc_option.hpp)
//           [--faults SPEC]     (faults injected into what it receives: apps/fault_option.hpp)
// fleet_sim --check --scenario FILE [--spec FILE]: exit 0 if the mission can run, 2 with the reason
// The simulator as its own process on a SocketCAN bus: time master with the node
// processes (fleet_node), traces into DIR (the bus log is candump's). Lockstep (default):
// each tick waits for every live node's frames. --realtime: ticks are paced to the wall
// clock on absolute deadlines; whatever has not arrived by a tick's end is counted missing
// (late answers are counted too) and the vehicle stops for that tick (docs/design.md §6).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/can_batching.hpp"
#include "apps/cli_args.hpp"
#include "apps/fault_option.hpp"
#include "apps/mission_wall_clock.hpp"
#include "apps/process_control.hpp"
#include "apps/realtime.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "lockstep/sim_core.hpp"
#include "apps/secoc_option.hpp"
#include "scenario/mission_check.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario_summary.hpp"

int main(int argc, char** argv) {
    using namespace fleet::sim;
    const CliArgs args(argc, argv);
    const std::string scenario_path = args.get("--scenario"), out_dir = args.get("--out");
    const bool check_only = args.has("--check");
    if (scenario_path.empty() || (out_dir.empty() && !check_only)) {
        std::fprintf(stderr, "usage: fleet_sim --scenario FILE --out DIR [--iface vcan0] | --check --scenario FILE\n");
        return 2;
    }
    Scenario s;
    std::string error;
    const std::string spec_check =
        args.has("--no-monitor") ? "" : args.get("--spec", (std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl").c_str());
    if (!load_scenario(scenario_path, s, error) || !check_mission(s, scenario_path, spec_check, error)) {
        std::fprintf(stderr, "fleet_sim: %s\n", error.c_str());
        return 2;
    }
    SecOcOption secoc;
    if (!read_secoc_option(args, "fleet_sim", secoc)) return 2;
    FaultOption faults;
    if (!read_fault_option(args, "fleet_sim", "sim", 0, faults)) return 2;
    if (check_only) return 0;
    fleet::sim::install_stop_handlers();
    // The wall clock: the time-stamp counter in lockstep where clock_gettime is a system call
    // (mission_wall_clock.hpp).
    const MissionWallClock wall_clock(realtime_requested(args));
    wall_clock.describe("fleet_sim");
    const hal::Clock& clock = wall_clock.clock();
    hal::lnx::SocketCanPort port(args.get("--iface", "vcan0").c_str(), clock);
    port.set_receive_buffer_bytes(32u << 20);
    fleet::sim::batch_as_time_master(port, secoc.on);
    if (!port.open()) {
        std::fprintf(stderr, "fleet_sim: %s\n", port.last_error());
        return 2;
    }
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    TraceWriter traces;
    if (!traces.open(out_dir, error) || !write_scenario_summary(s, out_dir, error)) {
        std::fprintf(stderr, "fleet_sim: %s\n", error.c_str());
        return 2;
    }
    std::unique_ptr<FaultInjectingPort> fault_port;
    hal::CanPort& wire = fault_port_for(port, clock, faults, fault_port);  // what the time master receives
    std::unique_ptr<fleet::secoc::SecOcPort> secoc_port;
    hal::CanPort& bus = secoc_port_for(wire, secoc, secoc_port);
    SimCore core(s, bus, &traces, nullptr);
    if (!args.has("--no-monitor")) {  // the monitor's formulas name the robustness rows
        auto spec = std::make_unique<fleet::monitor::CompiledSpec>();
        std::vector<std::string> names;
        const std::string spec_path = args.get("--spec", (std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl").c_str());
        if (!load_mission_spec(spec_path, s, *spec, names, error)) {
            std::fprintf(stderr, "fleet_sim: %s\n", error.c_str());
            return 2;
        }
        core.expect_monitor(names);
    }
    const hal::TimeNs timeout = static_cast<hal::TimeNs>(s.node_timeout_ms) * hal::kNsPerMs;
    const int ticks = core.ticks_total();
    const bool realtime = fleet::sim::realtime_requested(args);
    const hal::TimeNs period = static_cast<hal::TimeNs>(s.tick_period_ms) * hal::kNsPerMs;
    const hal::TimeNs start = clock.now_ns();
    hal::CanFrame f;
    int ticks_run = 0;
    std::size_t events_told = 0;
    for (int tick = 0; tick < ticks && !fleet::sim::stop_requested(); ++tick, ++ticks_run) {
        core.send_inputs(tick);  // one socket: vcan delivers them before the SYNC below
        core.send_sync(tick);
        // Lockstep: until every answer is in (or the node timeout); real time: until the
        // tick's absolute end, however many answers came.
        const hal::TimeNs deadline = realtime ? start + static_cast<hal::TimeNs>(tick + 1) * period
                                              : clock.now_ns() + timeout;
        while ((realtime || !core.outputs_complete(tick)) && !fleet::sim::stop_requested()) {
            const hal::CanStatus st = bus.receive_until(f, deadline);
            if (st == hal::CanStatus::Timeout) break;
            if (st == hal::CanStatus::Ok) core.on_frame(f, 0);  // no bus log here (candump's): no clock read
        }
        core.finish_tick(tick);
        for (; events_told < core.node_events().size(); ++events_told) {  // losses and rejoins, as they happen
            const NodeEvent& e = core.node_events()[events_told];
            std::fprintf(stderr, "fleet_sim: tick %d: %s %d %s (%d ticks without an answer)\n", e.tick, e.role, e.index,
                         e.lost ? "declared lost" : "answers again", e.silent_ticks);
        }
        if (tick % 100 == 0 || tick + 1 == ticks) {
            std::fprintf(stderr, "fleet_sim: t = %5.1f s (%s), %llu frames missing, %u nodes lost\n", core.time_s(tick),
                         core.phase(tick) == 0 ? "coverage" : (core.phase(tick) == 1 ? "planning" : "ended"),
                         static_cast<unsigned long long>(core.counters().missing_frames), core.counters().dead_nodes);
        }
    }
    // The monitor's final report answers the last SYNC. Over a bus the end is repeated
    // kEndRepeats times whether or not the report is in: a node process exits on the first end
    // it hears, and one that lost it would otherwise wait for a SYNC that never comes. Each end
    // waits for the monitor's answer to it (MON_Status, its last frame: it may close its engine
    // over several ends, docs/design.md §6), at most 1 s; once the report is in, none waits.
    for (int r = 0; r <= SimCore::kEndRepeats && !fleet::sim::stop_requested(); ++r) {
        if (r > 0) core.send_sync(ticks - 1 + r);
        if (r > 0 && core.end_reported()) continue;
        const hal::TimeNs end = clock.now_ns() + 1000 * hal::kNsPerMs;
        const auto answered = [&] { return core.outputs_complete(ticks - 1 + r); };
        while (!fleet::sim::stop_requested() && !answered() && bus.receive_until(f, end) == hal::CanStatus::Ok) {
            core.on_frame(f, clock.now_ns());
        }
    }
    if (fleet::sim::stop_requested() || !core.end_reported()) core.report_interrupted();
    traces.flush();
    const SimCounters& c = core.counters();
    std::printf("fleet_sim: %d of %d ticks (%s), %llu frames sent, %llu missing, %llu late, %u nodes lost, %u rejected frames\n",
                ticks_run, ticks, realtime ? "real time" : "lockstep", static_cast<unsigned long long>(c.frames_sent),
                static_cast<unsigned long long>(c.missing_frames), static_cast<unsigned long long>(c.late_frames),
                c.nodes_lost_total, core.rejects().total());
    print_secoc_counters("fleet_sim", secoc_port.get());
    print_fault_counters("fleet_sim", fault_port.get(), core.rejects());
    if (fleet::sim::stop_requested()) return 130;
    // A degraded run (a node declared lost) is not a clean one: exit 4, the outputs are complete.
    return c.nodes_lost_total > 0 ? 4 : 0;
}
