// fleet_monitor --scenario FILE [--spec specs/phi.sastl] [--iface vcan0] [--ready-file PATH]
//               [--timing FILE] [--realtime] [--key-file FILE] [--faults SPEC]
// fleet_monitor --replay BUS_LOG --scenario FILE --out DIR [--spec FILE] [--formulas a,b] [--strict]
// The SaSTL monitor node as its own process on a SocketCAN bus (hears every frame);
// exits after its final report. --timing and --realtime as for fleet_node. With --replay, the
// same node over a recorded candump -L log instead (replay/replay_command.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/can_batching.hpp"
#include "apps/cli_args.hpp"
#include "apps/fault_option.hpp"
#include "apps/mission_wall_clock.hpp"
#include "apps/process_control.hpp"
#include "apps/realtime_loop.hpp"
#include "apps/secoc_option.hpp"
#include "apps/node_params.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "replay/replay_command.hpp"
#include "scenario/mission_spec.hpp"
#include "trace/monitor_trace.hpp"

int main(int argc, char** argv) {
    using namespace fleet;
    const sim::CliArgs args(argc, argv);
    if (args.has("--replay")) return sim::replay_monitor_command(args);
    const std::string scenario_path = args.get("--scenario");
    const std::string spec_path = args.get("--spec", (std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl").c_str());
    sim::Scenario s;
    std::string error;
    if (scenario_path.empty()) {
        std::fprintf(stderr, "usage: fleet_monitor --scenario FILE [--spec FILE] [--iface vcan0] [--ready-file PATH]\n");
        return 2;
    }
    auto spec = std::make_unique<monitor::CompiledSpec>();
    std::vector<std::string> names;
    if (!sim::load_scenario(scenario_path, s, error) || !sim::load_mission_spec(spec_path, s, *spec, names, error)) {
        std::fprintf(stderr, "fleet_monitor: %s\n", error.c_str());
        return 2;
    }
    sim::SecOcOption secoc;
    if (!sim::read_secoc_option(args, "fleet_monitor", secoc)) return 2;
    sim::FaultOption faults;
    if (!sim::read_fault_option(args, "fleet_monitor", "monitor", 0, faults)) return 2;
    fleet::sim::install_stop_handlers();
    // The wall clock: the time-stamp counter in lockstep where clock_gettime is a system call
    // (mission_wall_clock.hpp).
    const sim::MissionWallClock wall_clock(sim::realtime_requested(args));
    const hal::Clock& clock = wall_clock.clock();
    wall_clock.describe("fleet_monitor");
    // The node's own step counters (exit line, status frames) on the clock its steps are
    // judged on: thread CPU time in lockstep, the wall clock in real time (apps/step_timing.hpp),
    // sharing the loop's reads of each step.
    sim::NodeLoop loop(args, s, "monitor", 0, clock);
    const hal::Clock& step_clock = loop.step_clock();
    hal::lnx::SocketCanPort port(args.get("--iface", "vcan0").c_str(), clock);
    port.set_receive_buffer_bytes(32u << 20);
    fleet::sim::batch_as_node(port, secoc.on);
    std::unique_ptr<sim::FaultInjectingPort> fault_port;
    hal::CanPort& wire = sim::fault_port_for(port, clock, faults, fault_port);  // what the monitor receives
    std::unique_ptr<secoc::SecOcPort> secoc_port;
    hal::CanPort& bus = sim::secoc_port_for(wire, secoc, secoc_port);
    hal::CanFilter filters[nodes::MonitorNode::kFilterCount];
    nodes::MonitorNode::acceptance_filters(filters);
    bus.set_filters(filters, nodes::MonitorNode::kFilterCount);  // through SecOC: it adds the authenticators
    std::vector<monitor::Cell> cells(nodes::MonitorNode::kHostCells);
    auto node = std::make_unique<nodes::MonitorNode>(sim::monitor_config(s), *spec, bus, step_clock, cells.data(),
                                                     nodes::MonitorNode::kHostCells);
    if (node->begin_status() != monitor::EngineStatus::Ok) {
        std::fprintf(stderr, "fleet_monitor: the engine refused the spec (status %d)\n",
                     static_cast<int>(node->begin_status()));
        return 2;
    }
    if (!port.open()) {
        std::fprintf(stderr, "fleet_monitor: %s\n", port.last_error());
        return 2;
    }
    fleet::sim::touch_ready_file(args.get("--ready-file"));
    hal::CanFrame f;
    while (!fleet::sim::stop_requested() && !node->finished()) {
        const hal::CanStatus st = loop.receive(bus, f);
        if (st == hal::CanStatus::Timeout) return 3;
        if (st == hal::CanStatus::Ok) loop.step(f, [&] { node->on_frame(f); });
    }
    port.flush();  // the final report
    // The time master repeats the end while a verdict has not reached it (a lost MON_Verdict):
    // each repeat is answered with the verdicts again, until 2 s pass without one.
    unsigned repeats_answered = 0;
    for (hal::TimeNs quiet_until = clock.now_ns() + 2 * hal::kNsPerS; !fleet::sim::stop_requested();) {
        const hal::CanStatus st = bus.receive_until(f, quiet_until);
        if (st == hal::CanStatus::Timeout) break;
        if (st != hal::CanStatus::Ok || f.extended || f.id != can::SimSync::kBaseId) continue;
        node->on_frame(f);
        port.flush();
        ++repeats_answered;
        quiet_until = clock.now_ns() + 2 * hal::kNsPerS;
    }
    if (repeats_answered > 0) std::printf("fleet_monitor: %u SYNC frame(s) heard after the report, each answered with the verdicts\n", repeats_answered);
    if (!loop.finish()) return 2;
    for (std::uint8_t k = 0; k < node->engine().formula_count(); ++k) {
        sim::print_formula_outcome("fleet_monitor", *node, k, names[k]);
    }
    std::printf("fleet_monitor: %u samples, %u stale values, %u advice frames, %u rejected frames, max tick %.1f us\n",
                node->counters().samples, node->counters().stale_values, node->counters().advice_sent,
                node->rejects().total(), static_cast<double>(node->step_stats().max_ns()) / 1e3);
    if (node->counters().unknown_since != 0) {  // why every verdict reads unknown
        std::printf("fleet_monitor: verdicts unknown from sample %u (t = %.1f s): an input was older than its hold "
                    "(firmware/nodes/monitor_node.hpp)\n",
                    node->counters().unknown_since,
                    node->counters().unknown_since * static_cast<double>(s.tick_period_ms) / 1000.0);
    }
    sim::print_secoc_counters("fleet_monitor", secoc_port.get());
    sim::print_fault_counters("fleet_monitor", fault_port.get(), node->rejects());
    return fleet::sim::stop_requested() ? 130 : 0;
}
