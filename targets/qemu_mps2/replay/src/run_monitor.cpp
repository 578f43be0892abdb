#include <new>

#include "monitor/spec_parser.hpp"
#include "replay/replay_run.hpp"

namespace fleet::replay {

RunStatus run_monitor(const ReplayConfig& config, ReplayReader& input, ReplayWriter& output, ReplayWriter& steps,
                      const hal::Clock& cpu_clock, RunReport& report) {
    using nodes::MonitorNode;
    if (config.role != Role::Monitor || input.role() != Role::Monitor || input.index() != config.index ||
        config.spec_text == nullptr)
        return report.status = RunStatus::BadConfig;
    // Parsed at start-up on the node itself, with the allocation-free loader (spec_parser.hpp).
    alignas(monitor::CompiledSpec) static unsigned char spec_storage[sizeof(monitor::CompiledSpec)];
    monitor::CompiledSpec* spec = new (spec_storage) monitor::CompiledSpec();
    monitor::LoadError err;
    const float period_s = static_cast<float>(config.tick_period_ms) / 1000.0f;
    if (monitor::load_spec(config.spec_text, config.spec_len, period_s, *spec, err) != monitor::LoadStatus::Ok) {
        report.spec_error_line = err.line;
        return report.status = RunStatus::BadConfig;
    }
    report.formulas = spec->formula_count;
    ReplayCanPort port(input);  // the monitor hears every frame: no filters
    alignas(MonitorNode) static unsigned char storage[sizeof(MonitorNode)];
    static monitor::Cell cells[MonitorNode::kHostCells];  // the replay runs every spec of specs/
    MonitorNode* node = new (storage) MonitorNode(config.monitor, *spec, port, cpu_clock, cells, MonitorNode::kHostCells);
    if (node->begin_status() != monitor::EngineStatus::Ok) return report.status = RunStatus::BadConfig;
    drive(*node, port, output, steps, cpu_clock, report);
    report.input = input.counters();
    return report.status;
}

}  // namespace fleet::replay
