#pragma once
// One replay run of one node, identical on the emulated target and on the host twin:
// construct the node from its ReplayConfig, feed every recorded frame through a
// ReplayCanPort, and after each on_frame() that ran a step (the node's StepStats count
// moved: a SIM_Sync) write the step record - the node's own step time and the time of the
// whole on_frame() call, both read from `cpu_clock`. Frames the node sent are written
// with the index of the step they were sent in.
//
// Each role lives in its own translation unit so an image links only its own node.
// The node and (monitor) the compiled spec are placed in static storage: no heap.
#include <cstdint>
#include <new>

#include "hal/clock.hpp"
#include "core/text_buffer.hpp"
#include "replay/replay_config.hpp"
#include "replay/replay_file.hpp"
#include "replay/replay_port.hpp"

namespace fleet::replay {

enum class RunStatus : std::uint8_t {
    Ok = 0,
    BadInput = 1,      ///< the input file failed while replaying (counters say why)
    BadConfig = 2,     ///< role mismatch between config and input, or the spec did not load
    OutputFailed = 3,  ///< an output file refused a record
};

struct RunReport {
    RunStatus status = RunStatus::Ok;
    std::uint32_t frames_in = 0;      ///< frames fed to on_frame()
    std::uint32_t filtered = 0;       ///< recorded frames the node's filters refused
    std::uint32_t frames_out = 0;     ///< frames the node sent
    std::uint32_t steps = 0;
    std::uint32_t rejects = 0;        ///< the node's RejectCounters total
    std::uint32_t encode_refused = 0;
    std::uint32_t tx_failed = 0;
    std::uint32_t max_node_ns = 0;
    std::uint32_t formulas = 0;       ///< monitor: formulas in the spec
    std::uint32_t spec_error_line = 0;
    ReadCounters input;
};

const char* run_status_name(RunStatus s);

/// Validation pass: reads the whole input without a node. True when it is a complete,
/// uncorrupted Input file of `role`/`index`; frames counts its frame records.
bool validate_input(ByteSource& source, Role role, std::uint8_t index, std::uint32_t& frames, ReadCounters& counters);

RunStatus run_uav(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                  const hal::Clock& cpu_clock, RunReport& report);
RunStatus run_ugv(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                  const hal::Clock& cpu_clock, RunReport& report);
RunStatus run_monitor(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                      const hal::Clock& cpu_clock, RunReport& report);

/// "key=value" lines of the report (the runner reads them).
void format_report(const RunReport& report, const ReplayConfig& config, core::TextBuffer& out);

/// The loop every role shares (header-only so each role instantiates its own node type).
template <class Node>
void drive(Node& node, ReplayCanPort& port, ReplayWriter& output, ReplayWriter& steps, const hal::Clock& cpu_clock,
           RunReport& report) {
    hal::CanFrame f;
    while (port.receive(f) == hal::CanStatus::Ok) {
        const std::uint32_t before = node.step_stats().count();
        port.set_step(before);
        const hal::TimeNs t0 = cpu_clock.now_ns();
        node.on_frame(f);
        const hal::TimeNs t1 = cpu_clock.now_ns();
        ++report.frames_in;
        if (node.step_stats().count() != before) {
            const hal::TimeNs node_ns = node.step_stats().last_ns();
            const auto sat = [](hal::TimeNs v) { return v > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(v); };
            if (!steps.step(before, sat(node_ns), sat(t1 - t0))) report.status = RunStatus::OutputFailed;
            if (sat(node_ns) > report.max_node_ns) report.max_node_ns = sat(node_ns);
            ++report.steps;
        }
        report.frames_out += static_cast<std::uint32_t>(port.pending());
        if (!port.flush_to(output)) report.status = RunStatus::OutputFailed;
    }
    report.filtered = port.port_counters().filtered;
    report.rejects = node.rejects().total();
    report.encode_refused = node.tx_counters().encode_refused;
    report.tx_failed = node.tx_counters().tx_failed;
    if (port.input_failed() || !port.input_ended()) report.status = RunStatus::BadInput;
}

/// A vehicle role's whole run: the node's acceptance filters on the replay port, the node
/// constructed in static storage (no heap), then drive().
template <class Node, class Config>
RunStatus run_vehicle(Role role, const Config& node_config, const ReplayConfig& config, ReplayReader& input,
                      ReplayWriter& output, ReplayWriter& steps, const hal::Clock& cpu_clock, RunReport& report) {
    if (config.role != role || input.role() != role || input.index() != config.index)
        return report.status = RunStatus::BadConfig;
    ReplayCanPort port(input);
    hal::CanFilter filters[Node::kFilterCount];
    Node::acceptance_filters(config.index, filters);
    if (port.set_filters(filters, Node::kFilterCount) != hal::CanStatus::Ok) return report.status = RunStatus::BadConfig;
    alignas(Node) static unsigned char storage[sizeof(Node)];
    Node* node = new (storage) Node(node_config, port, cpu_clock);
    drive(*node, port, output, steps, cpu_clock, report);
    report.input = input.counters();
    return report.status;
}

}  // namespace fleet::replay
