#pragma once
// UAV node: CAN frames in -> coverage step -> CAN frames out (paper §3.2, docs/design.md §6).
//
// Inputs (stored by vehicle index, so arrival order within a tick does not matter):
//   SIM_Sync (the tick trigger), UAV_State of every UAV, its own SIM_SignalSense /
//   SIM_ObstacleSense / SIM_ObstacleMotion, and other UAVs' UAV_SignalDet /
//   UAV_ObstacleDet / UAV_ObstacleMotion.
// The time master sends SYNC(k) after the tick's states and sensing frames are on the
// bus, so SYNC closes the tick's input window (it has the highest priority, so it is
// never delayed by other traffic once sent). On each SYNC (phase coverage) the node runs
// one coverage step on what it holds and sends up to kMaxDetectionsPerTick detections it
// made itself, UAV_Centroid, and - always last - UAV_Setpoint. On the first SYNC of the
// planning phase (t >= t_c) it sends the handoff: UAV_Handoff (target x* = its ground position, for UGV i) followed by every
// obstacle it knows (UAV_ObstacleDet + UAV_ObstacleMotion, positions extrapolated to
// t_c), and from then on holds position. UAV_Status goes out every status_period_ticks.
// Every rejected frame is counted by reason; the node never sends a NaN or an
// out-of-range value (encode() refuses; the refusal is counted).
#include <cstddef>
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "core/step_stats.hpp"
#include "coverage/coverage_controller.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "nodes/frame_tx.hpp"
#include "nodes/route_filters.hpp"
#include "nodes/sync_gate.hpp"
#include "nodes/obstacle_book.hpp"

namespace fleet::nodes {

struct UavNodeConfig {
    std::uint8_t uav_index = 0;
    coverage::CoverageParams coverage;
    std::uint16_t status_period_ticks = 10;
    MissionBounds mission;  ///< fleet sizes and end tick: frames and SYNCs outside them are rejected
};

/// Monotonic counters beyond the per-reason frame rejects.
struct UavNodeCounters {
    std::uint32_t steps = 0;
    std::uint32_t stale_own_state = 0;     ///< step ran on an own state older than this tick
    std::uint32_t missing_own_state = 0;   ///< no own state ever: step skipped
    std::uint32_t signals_rejected = 0;    ///< sigma <= 0, bad centre, or set full
    std::uint32_t obstacles_rejected = 0;  ///< book full
    std::uint32_t foreign_frames = 0;      ///< accepted frames addressed to another UAV (ignored)
};

template <int N>
class UavNode {
public:
    static constexpr std::uint8_t kMaxDetectionsPerTick = 2;
    static constexpr std::uint32_t kHandoffRepeatTicks = 10;  ///< UAV_Handoff's 1 s (DBC)
    static constexpr std::size_t kFilterCount = can::kUavReceivesCount;

    /// The port must outlive the node; cpu_clock times the steps (not simulated time).
    UavNode(const UavNodeConfig& config, hal::CanPort& port, const hal::Clock& cpu_clock);

    /// Acceptance filters for this node's port (kFilterCount entries).
    static void acceptance_filters(std::uint8_t uav_index, hal::CanFilter* out);

    /// Feeds one received frame; a SIM_Sync runs the step and transmits. O(1) except on SYNC.
    void on_frame(const hal::CanFrame& frame);

    const core::RejectCounters& rejects() const { return rejects_; }
    /// Frames the alive counters of every inbox found missing (lost or refused before their
    /// sequence check, e.g. for a bad CRC): the receive side of the fault accounting.
    std::uint32_t lost_frames() const;
    /// An accepted SYNC ended the mission (SyncGate: fresh, at or after the end tick).
    bool mission_ended() const { return sync_gate_.ended(); }
    const UavNodeCounters& counters() const { return counters_; }
    const core::StepStats& step_stats() const { return step_stats_; }
    const TxCounters& tx_counters() const { return tx_; }
    const coverage::CoverageOutput& last_output() const { return last_output_; }
    const coverage::SignalSet& signals() const { return signals_; }
    const ObstacleBook& obstacles() const { return obstacles_; }
    const coverage::CoverageController<N>& controller() const { return controller_; }
    bool handed_off() const { return handed_off_; }

private:
    void on_sync(const can::SimSync& sync);
    void coverage_step(const can::SimSync& sync);
    void hold_step(const can::SimSync& sync);
    void send_handoff(const can::SimSync& sync);
    void repeat_handoff(const can::SimSync& sync);
    void send_obstacle(const Obstacle& o, std::uint32_t tick);  ///< UAV_ObstacleDet + UAV_ObstacleMotion
    void send_detections();
    void send_status();
    template <class Msg>
    void send(Msg& msg, core::AliveCounterTx& counter) {
        send_frame(port_, msg, config_.uav_index, counter, tx_);
    }
    void learn_signal(std::uint8_t index, float x_m, float y_m, float sigma_m, bool own_sensing);
    void learn_obstacle(std::uint8_t index, float x_m, float y_m, float radius_m, bool own_sensing);

    UavNodeConfig config_;
    hal::CanPort& port_;
    const hal::Clock& cpu_clock_;
    coverage::CoverageController<N> controller_;
    coverage::SignalSet signals_;
    ObstacleBook obstacles_;

    core::Inbox<can::SimSync> sync_in_;
    SyncGate sync_gate_;
    core::Inbox<can::UavState> states_in_;
    core::Inbox<can::SimSignalSense> signal_sense_in_;
    core::Inbox<can::SimObstacleSense> obstacle_sense_in_;
    core::Inbox<can::SimObstacleMotion> obstacle_motion_in_;
    core::Inbox<can::UavSignalDet> signal_det_in_;
    core::Inbox<can::UavObstacleDet> obstacle_det_in_;
    core::Inbox<can::UavObstacleMotion> obstacle_motion_det_in_;
    core::RejectCounters rejects_;

    core::AliveCounterTx setpoint_tx_, centroid_tx_, signal_det_tx_, obstacle_det_tx_, obstacle_motion_tx_,
        handoff_tx_, status_tx_;
    core::StepStats step_stats_;
    TxCounters tx_;
    UavNodeCounters counters_;
    coverage::CoverageOutput last_output_;

    // Detections this UAV made itself, still to be announced (scenario indices).
    std::uint8_t pending_signals_[coverage::SignalSet::kCapacity] = {};
    std::uint8_t pending_signal_count_ = 0;
    std::uint8_t pending_obstacles_[ObstacleBook::kCapacity] = {};
    std::uint8_t pending_obstacle_count_ = 0;

    std::uint32_t tick_ = 0;
    float tick_period_s_ = 0.1f;
    bool handed_off_ = false;
    // The handoff as first sent: repeated unchanged (a lost frame must not leave a UGV without
    // its target or an obstacle), the handoff every kHandoffRepeatTicks, one obstacle per tick.
    bool have_handoff_ = false;
    can::UavHandoff handoff_;
    std::uint32_t handoff_tick_ = 0;
    std::uint8_t repeat_cursor_ = 0;
    can::UavSetpoint command_;  ///< this tick's setpoint, sent last
    bool have_command_ = false;
    coverage::Neighbour heard_[can::UavState::kInstances] = {};
};

}  // namespace fleet::nodes
