#pragma once
// The monitor node re-run over a recorded bus: every frame of the log the monitor did not
// send itself goes to a MonitorNode in the log's order, exactly as the live node heard it;
// what the node sends becomes rows of robustness.csv and report.csv through MonitorTrace,
// as SimCore writes them in a live run. The log's own MON_* frames are the recorded
// monitor's answers: skipped (a node never hears its own frames), or, in transcribe mode,
// turned into the rows instead (what the recorded monitor said, no engine). Transcribed
// frames belong to the oldest SYNC the recorded monitor has not closed with its MON_Status
// yet, so a monitor that fell behind a bus that did not wait for it is read right.
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "hal/can_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "monitor/compiled_spec.hpp"
#include "nodes/monitor_node.hpp"
#include "replay/bus_log_reader.hpp"
#include "scenario/scenario.hpp"
#include "trace/monitor_trace.hpp"

namespace fleet::sim {

/// Frames the monitor node transmits (the DBC's MON_* families).
bool is_monitor_frame(const hal::CanFrame& f);

/// Collects what the node sends; it hears nothing through this port (frames come from the log).
class CapturePort final : public hal::CanPort {
public:
    hal::CanStatus send(const hal::CanFrame& frame) override;
    hal::CanStatus receive(hal::CanFrame&) override { return hal::CanStatus::Empty; }
    hal::CanStatus receive_until(hal::CanFrame&, hal::TimeNs) override { return hal::CanStatus::Timeout; }
    hal::CanStatus set_filters(const hal::CanFilter*, std::size_t) override { return hal::CanStatus::Ok; }
    hal::CanErrorCounters counters() const override { return counters_; }
    std::vector<hal::CanFrame>& sent() { return sent_; }

private:
    std::vector<hal::CanFrame> sent_;
    hal::CanErrorCounters counters_;
};

struct ReplayCounters {
    std::uint64_t frames_to_monitor = 0;   ///< log frames the node heard
    std::uint64_t recorded_monitor_frames = 0;  ///< the log's own MON_* frames (skipped or transcribed)
    std::uint64_t monitor_frames_sent = 0;  ///< frames the re-run node sent
    std::uint64_t after_report = 0;         ///< frames after the node's final report (ignored)
    std::uint32_t last_sync_tick = 0;
    std::uint32_t syncs = 0;
};

class MonitorReplay {
public:
    /// transcribe: rows from the log's MON_* frames, no engine. spec and names must outlive this.
    MonitorReplay(const Scenario& scenario, const monitor::CompiledSpec& spec, const std::vector<std::string>& names,
                  TraceWriter* traces, bool transcribe);

    /// The engine refused the spec (status in `error`): the replay cannot run.
    bool ready(std::string& error) const;
    void keep_only(const std::vector<std::string>& formulas) { trace_.keep_only(formulas); }
    void feed(const LogFrame& f);
    /// End of the log: a run that ended before the final report gets "unknown" report rows.
    void finish();

    bool report_complete() const { return trace_.has_report(); }
    const ReplayCounters& counters() const { return counters_; }
    const nodes::MonitorNode* node() const { return node_.get(); }
    /// Rejections of the node's (or the recorded monitor's) frames by the trace reader.
    const core::RejectCounters& trace_rejects() const { return trace_rejects_; }

private:
    void drain();

    Scenario scenario_;
    bool transcribe_;
    CapturePort port_;
    hal::loopback::SimClock clock_;  ///< step times do not reach the rows; a fixed clock keeps runs identical
    std::vector<monitor::Cell> cells_;
    std::unique_ptr<nodes::MonitorNode> node_;
    core::RejectCounters trace_rejects_;
    MonitorTrace trace_;
    ReplayCounters counters_;
    std::deque<std::uint32_t> unanswered_syncs_;  ///< transcribe: SYNC ticks whose MON_Status has not come yet
};

}  // namespace fleet::sim
