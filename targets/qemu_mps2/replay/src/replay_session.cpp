#include "replay/replay_session.hpp"

namespace fleet::replay {

namespace {
constexpr std::uint32_t kSpecCapacity = 16384;  // specs/phi.sastl is ~3.5 KB
char spec_text[kSpecCapacity];

void add_counters(core::TextBuffer& out, const char* prefix, const ReadCounters& c) {
    const auto line = [&](const char* key, std::uint32_t v) { out.add(prefix).add(key).add("=").add(v).add("\n"); };
    line("bad_header", c.bad_header);
    line("truncated", c.truncated);
    line("bad_record", c.bad_record);
    line("oversize_blob", c.oversize_blob);
    line("count_mismatch", c.count_mismatch);
    line("crc_mismatch", c.crc_mismatch);
    line("trailing_bytes", c.trailing_bytes);
}
}  // namespace

int replay_session(const SessionIo& io, const Runners& runners, const hal::Clock& cpu_clock,
                   core::TextBuffer& summary) {
    static ReplayConfig config;  // three node configs: keep them off the stack
    ReadCounters config_counters;
    const ConfigStatus cs = read_config(io.config, config, spec_text, kSpecCapacity, config_counters);
    summary.add("config=").add(config_status_name(cs)).add("\n");
    if (cs != ConfigStatus::Ok) {
        add_counters(summary, "config_", config_counters);
        return kExitBadConfig;
    }
    const RunFn run = config.role == Role::Uav   ? runners.uav
                      : config.role == Role::Ugv ? runners.ugv
                                                 : runners.monitor;
    if (run == nullptr) {
        summary.add("error=role ").add(role_name(config.role)).add(" is not in this executable\n");
        return kExitWrongRole;
    }

    std::uint32_t frames = 0;
    ReadCounters input_counters;
    const bool input_ok = validate_input(io.validate, config.role, config.index, frames, input_counters);
    summary.add("input_frames=").add(frames).add("\n");
    if (!input_ok) {
        summary.add("error=input file rejected (or not this node's)\n");
        add_counters(summary, "input_", input_counters);
        return kExitBadInput;
    }

    ReplayReader input(io.input, FileKind::Input);
    ReplayWriter output(io.output, FileKind::Output, config.role, config.index);
    ReplayWriter steps(io.steps, FileKind::Steps, config.role, config.index);
    if (!input.open()) return kExitBadInput;
    if (!output.begin() || !steps.begin()) return kExitOutputFailed;
    RunReport report;
    const RunStatus rs = run(config, input, output, steps, cpu_clock, report);
    const bool closed = output.finish() && steps.finish();
    format_report(report, config, summary);
    if (rs == RunStatus::BadConfig) return kExitBadConfig;
    if (rs == RunStatus::BadInput) {
        add_counters(summary, "input_", report.input);
        return kExitBadInput;
    }
    if (rs == RunStatus::OutputFailed || !closed) return kExitOutputFailed;
    return kExitOk;
}

}  // namespace fleet::replay
