#include "replay/replay_run.hpp"

namespace fleet::replay {

const char* run_status_name(RunStatus s) {
    switch (s) {
        case RunStatus::Ok: return "ok";
        case RunStatus::BadInput: return "bad input";
        case RunStatus::BadConfig: return "bad config";
        case RunStatus::OutputFailed: return "output failed";
    }
    return "?";
}

bool validate_input(ByteSource& source, Role role, std::uint8_t index, std::uint32_t& frames, ReadCounters& counters) {
    ReplayReader reader(source, FileKind::Input);
    frames = 0;
    bool ok = reader.open() && reader.role() == role && reader.index() == index;
    Record r;
    while (ok) {
        const ReadStatus st = reader.next(r);
        if (st == ReadStatus::End) break;
        if (st == ReadStatus::Error) ok = false;
        else ++frames;
    }
    counters = reader.counters();
    return ok;
}

void format_report(const RunReport& r, const ReplayConfig& c, core::TextBuffer& out) {
    const auto line = [&out](const char* key, std::uint32_t v) { out.add(key).add("=").add(v).add("\n"); };
    out.add("role=").add(role_name(c.role)).add("\n");
    line("index", c.index);
    out.add("status=").add(run_status_name(r.status)).add("\n");
    line("frames_in", r.frames_in);
    line("filtered", r.filtered);
    line("frames_out", r.frames_out);
    line("steps", r.steps);
    line("rejects", r.rejects);
    line("encode_refused", r.encode_refused);
    line("tx_failed", r.tx_failed);
    line("max_node_ns", r.max_node_ns);
    line("formulas", r.formulas);
    line("spec_error_line", r.spec_error_line);
    line("input_errors", r.input.total());
}

}  // namespace fleet::replay
