#include "replay/monitor_replay.hpp"

#include <cstring>

#include "apps/node_params.hpp"
#include "fleet_can/catalogue.hpp"

namespace fleet::sim {

bool is_monitor_frame(const hal::CanFrame& f) {
    const can::FamilyInfo* family = f.extended ? nullptr : can::find_family(f.id);
    return family != nullptr && std::strncmp(family->name, "MON_", 4) == 0;
}

hal::CanStatus CapturePort::send(const hal::CanFrame& frame) {
    if (!hal::frame_is_valid(frame)) {
        ++counters_.tx_invalid;
        return hal::CanStatus::Invalid;
    }
    sent_.push_back(frame);
    ++counters_.tx_frames;
    return hal::CanStatus::Ok;
}

MonitorReplay::MonitorReplay(const Scenario& scenario, const monitor::CompiledSpec& spec,
                             const std::vector<std::string>& names, TraceWriter* traces, bool transcribe)
    : scenario_(scenario), transcribe_(transcribe), trace_(traces, scenario.advice.formula, scenario.ugvs, trace_rejects_) {
    trace_.set_formulas(names);
    if (transcribe_) return;
    cells_.assign(nodes::MonitorNode::kHostCells, monitor::Cell{});
    node_ = std::make_unique<nodes::MonitorNode>(monitor_config(scenario_), spec, port_, clock_, cells_.data(),
                                                 nodes::MonitorNode::kHostCells);
}

bool MonitorReplay::ready(std::string& error) const {
    if (!node_ || node_->begin_status() == monitor::EngineStatus::Ok) return true;
    error = "the engine refused the spec (status " + std::to_string(static_cast<int>(node_->begin_status())) +
            ", needs " + std::to_string(node_->engine().cells_required()) + " cells)";
    return false;
}

void MonitorReplay::drain() {
    // As SimCore: after SYNC(k) the monitor reports sample k - 1.
    const double sample_t = (static_cast<double>(counters_.last_sync_tick) - 1.0) * scenario_.tick_period_ms / 1000.0;
    for (const hal::CanFrame& f : port_.sent()) {
        ++counters_.monitor_frames_sent;
        if (MonitorTrace::owns(f)) trace_.on_frame(f, sample_t);
    }
    port_.sent().clear();
}

void MonitorReplay::feed(const LogFrame& lf) {
    const hal::CanFrame& f = lf.frame;
    if (core::Inbox<can::SimSync>::owns(f)) {
        can::SimSync s;
        std::uint8_t instance = 0;
        if (can::decode(f, s, instance) == core::CodecStatus::Ok) {
            counters_.last_sync_tick = s.tick;
            ++counters_.syncs;
            if (transcribe_) unanswered_syncs_.push_back(s.tick);
        }
    }
    if (is_monitor_frame(f)) {
        ++counters_.recorded_monitor_frames;
        if (!transcribe_) return;
        // The recorded monitor answered the SYNCs in order, each answer ending with MON_Status;
        // on a bus that did not wait for it (canplayer) an answer may come after later SYNCs.
        const std::uint32_t tick = unanswered_syncs_.empty() ? counters_.last_sync_tick : unanswered_syncs_.front();
        if (MonitorTrace::owns(f)) trace_.on_frame(f, (static_cast<double>(tick) - 1.0) * scenario_.tick_period_ms / 1000.0);
        if (core::Inbox<can::MonStatus>::owns(f) && !unanswered_syncs_.empty()) unanswered_syncs_.pop_front();
        return;
    }
    if (transcribe_) return;
    if (node_->finished()) {  // the live monitor exits after its final report
        ++counters_.after_report;
        return;
    }
    ++counters_.frames_to_monitor;
    node_->on_frame(f);
    drain();
}

void MonitorReplay::finish() { trace_.report_interrupted(); }

}  // namespace fleet::sim
