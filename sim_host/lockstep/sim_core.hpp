#pragma once
// The simulator as a CAN node and time master (docs/design.md §6), independent of transport.
// One lockstep tick k:
//   send_inputs(k)   UAV/UGV states (TickEcho k) and the UAVs' new sightings;
//   (the driver makes sure they are on the bus)
//   send_sync(k)     SIM_Sync(k): closes the tick's input window, nodes compute;
//   on_frame(...)    the nodes' answers: setpoints, centroids, handoffs, statuses,
//                    monitor frames - until outputs_complete(k) or the driver's timeout;
//   finish_tick(k)   applies the setpoints (none: the vehicle stops), integrates one
//                    tick, writes the traces.
// The end: SIM_Sync with phase 2 at tick t_f + 1, repeated (a newer tick each time) until the
// monitor's verdicts are in, see end_reported().
// A node that misses kDeadAfterMisses ticks in a row is declared lost: the time master
// stops waiting for it and its vehicle stays stopped until it answers again.
#include <cstdint>
#include <string>
#include <vector>

#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_port.hpp"
#include "nodes/frame_tx.hpp"
#include "nodes/handoff_target.hpp"
#include "nodes/sync_gate.hpp"
#include "scenario/scenario.hpp"
#include "trace/monitor_trace.hpp"
#include "trace/trace_writer.hpp"
#include "world/world.hpp"

namespace fleet::sim {

struct SimCounters {
    std::uint64_t frames_sent = 0;
    std::uint64_t send_failures = 0;     ///< port refused or value not encodable
    std::uint64_t missing_frames = 0;    ///< expected setpoints not received by the deadline
    std::uint64_t late_frames = 0;       ///< setpoints for an earlier tick
    std::uint32_t dead_nodes = 0;        ///< nodes currently declared lost
    std::uint32_t nodes_lost_total = 0;  ///< declarations of loss so far
    int last_loss_tick = -1;             ///< tick of the latest declaration of loss
    int last_rejoin_tick = -1;           ///< tick a node declared lost last answered again
    double slack_sum = 0;                ///< UGV QP slack delta over planning steps (Table 2)
    std::uint64_t slack_samples = 0;
    std::uint32_t target_corrections = 0;  ///< MON_Target frames heard
};

/// A node declared lost (kDeadAfterMisses ticks without an answer) or answering again.
struct NodeEvent {
    int tick = 0;
    const char* role = "";  ///< "uav", "ugv" or "monitor"
    int index = 0;
    bool lost = false;      ///< true: declared lost; false: answered again
    int silent_ticks = 0;   ///< ticks without an answer before this one
};

class SimCore {
public:
    static constexpr int kDeadAfterMisses = 3;  // a killed node is detected within 3 periods
    static constexpr int kObstacleRefreshTicks = 10;

    /// traces and bus_log may be null. The port must accept every frame (no filters).
    SimCore(const Scenario& scenario, hal::CanPort& port, TraceWriter* traces, BusLog* bus_log);

    /// A monitor node is on the bus, with these formulas (spec order = the CAN Formula
    /// field): its MON_Status, the last frame of its tick, is waited for like a setpoint.
    void expect_monitor(const std::vector<std::string>& formula_names) {
        formula_names_ = formula_names;
        monitor_present_ = true;
        // Frames of formulas the spec does not have are forged: rejected, never a report row.
        monitor_trace_.set_formulas(formula_names);
    }
    bool monitor_lost() const { return monitor_missed_ >= kDeadAfterMisses; }
    /// Every formula's MON_Verdict is in (or there is no live monitor to wait for). Until then
    /// the driver repeats the SYNC that ends the mission, at most kEndRepeats times, each one
    /// tick later: a lost end or a lost verdict costs a repetition, not the report.
    bool end_reported() const;
    static constexpr int kEndRepeats = static_cast<int>(nodes::kEndSyncRepeats);
    /// A run stopped before the monitor's final report (Ctrl-C): report.csv gets one row per
    /// formula with the last published lower bound and verdict "unknown", so it is complete.
    void report_interrupted();

    /// Coverage [0, t_c), planning [t_c, t_f], then one SYNC that says "ended".
    int ticks_total() const { return scenario_.ticks_to_tf() + 2; }
    std::uint8_t phase(int tick) const;
    double time_s(int tick) const { return tick * scenario_.tick_period_ms / 1000.0; }

    void send_inputs(int tick);
    void send_sync(int tick);
    void on_frame(const hal::CanFrame& frame, hal::TimeNs t);
    bool outputs_complete(int tick) const;
    void finish_tick(int tick);

    const World& world() const { return world_; }
    /// Ground-truth phi3 over the planning ticks sent so far (+inf before t_c).
    double true_min_clearance_m() const { return world_.min_true_clearance_m(); }
    const SimCounters& counters() const { return counters_; }
    /// Every loss and rejoin so far, in tick order.
    const std::vector<NodeEvent>& node_events() const { return node_events_; }
    const core::RejectCounters& rejects() const { return rejects_; }
    bool uav_lost(int i) const { return uav_missed_[static_cast<std::size_t>(i)] >= kDeadAfterMisses; }
    bool ugv_lost(int i) const { return ugv_missed_[static_cast<std::size_t>(i)] >= kDeadAfterMisses; }

private:
    template <class Msg>
    void send(Msg& msg, std::uint8_t instance, core::AliveCounterTx& counter);
    void record_monitor_frame(const hal::CanFrame& frame);

    Scenario scenario_;
    hal::CanPort& port_;
    TraceWriter* traces_;
    BusLog* bus_log_;
    World world_;
    hal::TimeNs now_ns_ = 0;

    core::AliveCounterTx sync_tx_;
    std::vector<core::AliveCounterTx> uav_state_tx_, ugv_state_tx_, signal_tx_, obstacle_tx_, motion_tx_;
    core::AliveCounterTx status_tx_;

    core::Inbox<can::UavSetpoint> uav_setpoint_in_;
    core::Inbox<can::UgvSetpoint> ugv_setpoint_in_;
    core::Inbox<can::UavCentroid> centroid_in_;
    core::Inbox<can::UavHandoff> handoff_in_;
    core::Inbox<can::UgvStatus> ugv_status_in_;
    core::Inbox<can::MonTarget> target_in_;
    core::Inbox<can::MonStatus> monitor_status_in_;
    core::RejectCounters rejects_;
    MonitorTrace monitor_trace_;  ///< robustness.csv and report.csv from the monitor's frames

    std::vector<int> uav_answered_, ugv_answered_;  ///< tick of the last setpoint heard, -1 none
    std::vector<int> uav_missed_, ugv_missed_;      ///< consecutive ticks without a setpoint
    std::vector<nodes::HandoffTarget> ugv_targets_;  ///< what each UGV drives to (handoff or correction)
    nodes::TxCounters tx_;                           ///< the shared send path's (both also in send_failures)
    std::vector<Sighting> sightings_;
    std::vector<std::string> formula_names_;
    bool monitor_present_ = false;
    int monitor_answered_ = -1;
    int monitor_missed_ = 0;
    int current_tick_ = 0;
    SimCounters counters_;
    std::vector<NodeEvent> node_events_;
};

}  // namespace fleet::sim
