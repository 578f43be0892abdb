// fleet_node --scenario FILE --role uav|ugv --index I [--iface vcan0] [--ready-file PATH]
//            [--timing FILE] [--realtime] [--key-file FILE] [--faults SPEC]
// One vehicle's firmware node as its own process on a SocketCAN bus: frames in, step on
// SYNC, frames out; exits after the SYNC that ends the mission. PATH is created once
// the node listens, so a launcher can start the time master only then. --timing writes
// one record per step (tools/timing). --realtime (or FLEET_SIM_REALTIME=1): SCHED_FIFO and
// mlockall where permitted, and the node keeps its own absolute-deadline timer: a SYNC not
// there by the end of the period is counted as a late release.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/can_batching.hpp"
#include "apps/cli_args.hpp"
#include "apps/fault_option.hpp"
#include "apps/mission_wall_clock.hpp"
#include "apps/process_control.hpp"
#include "apps/realtime_loop.hpp"
#include "apps/node_params.hpp"
#include "apps/secoc_option.hpp"
#include "hal/linux/socketcan_port.hpp"


int main(int argc, char** argv) {
    using namespace fleet;
    const sim::CliArgs args(argc, argv);
    const std::string role = args.get("--role"), scenario_path = args.get("--scenario");
    const long index = args.number("--index", -1);
    sim::Scenario s;
    std::string error;
    if (scenario_path.empty() || (role != "uav" && role != "ugv") || index < 0) {
        std::fprintf(stderr, "usage: fleet_node --scenario FILE --role uav|ugv --index I [--iface vcan0]\n");
        return 2;
    }
    if (!sim::load_scenario(scenario_path, s, error)) {
        std::fprintf(stderr, "fleet_node: %s\n", error.c_str());
        return 2;
    }
    if (index >= (role == "uav" ? s.uavs : s.ugvs)) {
        std::fprintf(stderr, "fleet_node: %s %ld is not in the scenario's fleet\n", role.c_str(), index);
        return 2;
    }
    sim::SecOcOption secoc;
    if (!sim::read_secoc_option(args, "fleet_node", secoc)) return 2;
    sim::FaultOption faults;
    if (!sim::read_fault_option(args, "fleet_node", role, index, faults)) return 2;
    fleet::sim::install_stop_handlers();
    // The wall clock: the time-stamp counter in lockstep where clock_gettime is a system call
    // (mission_wall_clock.hpp).
    const sim::MissionWallClock wall_clock(sim::realtime_requested(args));
    const hal::Clock& clock = wall_clock.clock();
    wall_clock.describe("fleet_node");
    // The node's own step counters (exit line, status frames) on the clock its steps are
    // judged on: thread CPU time in lockstep, the wall clock in real time (apps/step_timing.hpp),
    // sharing the loop's reads of each step.
    sim::NodeLoop loop(args, s, role.c_str(), index, clock);
    const hal::Clock& step_clock = loop.step_clock();
    hal::lnx::SocketCanPort port(args.get("--iface", "vcan0").c_str(), clock);
    port.set_receive_buffer_bytes(4u << 20);
    fleet::sim::batch_as_node(port, secoc.on);
    std::unique_ptr<sim::FaultInjectingPort> fault_port;
    hal::CanPort& wire = sim::fault_port_for(port, clock, faults, fault_port);  // what this node receives
    std::unique_ptr<secoc::SecOcPort> secoc_port;
    hal::CanPort& bus = sim::secoc_port_for(wire, secoc, secoc_port);  // filters and frames go through it
    const auto i = static_cast<std::uint8_t>(index);
    std::unique_ptr<nodes::UavNode<100>> uav;
    std::unique_ptr<nodes::UgvNode> ugv;
    if (role == "uav") {
        hal::CanFilter f[nodes::UavNode<100>::kFilterCount];
        nodes::UavNode<100>::acceptance_filters(i, f);
        bus.set_filters(f, nodes::UavNode<100>::kFilterCount);
        uav = std::make_unique<nodes::UavNode<100>>(sim::uav_config(s, index), bus, step_clock);
    } else {
        hal::CanFilter f[nodes::UgvNode::kFilterCount];
        nodes::UgvNode::acceptance_filters(i, f);
        bus.set_filters(f, nodes::UgvNode::kFilterCount);
        ugv = std::make_unique<nodes::UgvNode>(sim::ugv_config(s, index), bus, step_clock);
    }
    if (!port.open()) {
        std::fprintf(stderr, "fleet_node %s %ld: %s\n", role.c_str(), index, port.last_error());
        return 2;
    }
    fleet::sim::touch_ready_file(args.get("--ready-file"));
    hal::CanFrame f;
    bool ended = false;
    while (!fleet::sim::stop_requested() && !ended) {
        const hal::CanStatus st = loop.receive(bus, f);
        if (st == hal::CanStatus::Timeout) {
            fleet::sim::report_port(stderr, "fleet_node", port);
            return 3;
        }
        if (st != hal::CanStatus::Ok) continue;
        loop.step(f, [&] {
            if (uav) uav->on_frame(f);
            if (ugv) ugv->on_frame(f);
        });
        ended = uav ? uav->mission_ended() : ugv->mission_ended();  // only a fresh, accepted SYNC ends it
    }
    port.flush();  // the last step's frames
    if (!loop.finish()) return 2;
    const core::StepStats& stats = uav ? uav->step_stats() : ugv->step_stats();
    const std::uint32_t rejects = uav ? uav->rejects().total() : ugv->rejects().total();
    std::printf("fleet_node %s %ld: %u steps, mean %.1f us, max %.1f us, %u overruns, %u rejected frames\n",
                role.c_str(), index, stats.count(), static_cast<double>(stats.mean_ns()) / 1e3,
                static_cast<double>(stats.max_ns()) / 1e3, stats.overruns(), rejects);
    sim::print_secoc_counters(role == "uav" ? "fleet_node uav" : "fleet_node ugv", secoc_port.get());
    sim::print_fault_counters(role == "uav" ? "fleet_node uav" : "fleet_node ugv", fault_port.get(),
                              uav ? uav->rejects() : ugv->rejects());
    return fleet::sim::stop_requested() ? 130 : 0;
}
