#pragma once
// UGV node: CAN frames in -> planning step -> CAN frames out (paper §3.4, docs/design.md §6).
//
// Inputs (stored by vehicle index): SIM_Sync (the tick trigger), UGV_State of every UGV
// (its own, and its peers' for the inter-UGV rows), the handoff of the UAV whose
// UAV_Handoff names this UGV (its target x*), the obstacle list (UAV_ObstacleDet +
// UAV_ObstacleMotion, taken from the planning phase on: the handoff at t_c, paper §3.1),
// MON_Advice_i (the monitor's advice: extra margin, gain scale; held for kAdviceHoldTicks, then
// dropped) and MON_Target_i (a corrected target, adopted only if it keeps clear of every known
// obstacle's margin) for this UGV.
// On each SYNC: coverage phase - stay at the base (zero command); planning phase - one
// planner step; then UGV_Setpoint and UGV_Status (slack, QP outcome, flags, step time).
// Obstacles move with their last known velocity from the tick they were reported at.
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "core/step_stats.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "nodes/frame_tx.hpp"
#include "nodes/handoff_target.hpp"
#include "nodes/obstacle_book.hpp"
#include "nodes/route_filters.hpp"
#include "nodes/sync_gate.hpp"
#include "planner/ugv_planner.hpp"

namespace fleet::nodes {

struct UgvNodeConfig {
    std::uint8_t ugv_index = 0;
    planner::PlannerParams planner;
    MissionBounds mission;  ///< fleet sizes and end tick: frames and SYNCs outside them are rejected
};

struct UgvNodeCounters {
    std::uint32_t steps = 0;
    std::uint32_t stale_own_state = 0;
    std::uint32_t missing_own_state = 0;
    std::uint32_t obstacles_rejected = 0;  ///< book full
    std::uint32_t qp_fallbacks = 0;        ///< steps that braked because the QP failed
    std::uint32_t advice_expired = 0;      ///< advice dropped: no fresh MON_Advice for kAdviceHoldTicks
    std::uint32_t targets_adopted = 0;     ///< corrected targets taken from MON_Target
    std::uint32_t targets_refused = 0;     ///< MON_Target inside an obstacle's margin or before the handoff
    std::uint32_t frames_for_others = 0;   ///< advice/target frames for another UGV (no filter in front)
    std::uint32_t peers_over_capacity = 0; ///< peers the planner could not search (beyond planner::kMaxPeers)
};

class UgvNode {
public:
    static constexpr std::size_t kFilterCount = can::kUgvReceivesCount;
    static constexpr std::uint8_t kAdviceHoldTicks = 5;

    UgvNode(const UgvNodeConfig& config, hal::CanPort& port, const hal::Clock& cpu_clock);

    /// Acceptance filters for this node's port (kFilterCount entries).
    static void acceptance_filters(std::uint8_t ugv_index, hal::CanFilter* out);

    /// Feeds one received frame; a SIM_Sync runs the step and transmits.
    void on_frame(const hal::CanFrame& frame);

    const core::RejectCounters& rejects() const { return rejects_; }
    /// Frames the alive counters of every inbox found missing (lost or refused before their
    /// sequence check, e.g. for a bad CRC): the receive side of the fault accounting.
    std::uint32_t lost_frames() const;
    /// An accepted SYNC ended the mission (SyncGate: fresh, at or after the end tick).
    bool mission_ended() const { return sync_gate_.ended(); }
    const UgvNodeCounters& counters() const { return counters_; }
    const core::StepStats& step_stats() const { return step_stats_; }
    const TxCounters& tx_counters() const { return tx_; }
    const planner::PlannerOutput& last_output() const { return last_output_; }
    const ObstacleBook& obstacles() const { return obstacles_; }
    bool has_target() const { return target_.has; }
    float target_x_m() const { return target_.x_m; }
    float target_y_m() const { return target_.y_m; }
    float margin_add_m() const { return margin_add_m_; }
    float gamma_scale() const { return gamma_scale_; }

private:
    void on_sync(const can::SimSync& sync);
    void plan(const can::SimSync& sync);
    void on_target(const can::MonTarget& t);
    bool clear_of_obstacles(float x_m, float y_m) const;
    template <class Msg>
    void send(Msg& msg, core::AliveCounterTx& counter) {
        send_frame(port_, msg, config_.ugv_index, counter, tx_);
    }

    UgvNodeConfig config_;
    hal::CanPort& port_;
    const hal::Clock& cpu_clock_;
    planner::UgvPlanner planner_;
    ObstacleBook obstacles_;

    core::Inbox<can::SimSync> sync_in_;
    SyncGate sync_gate_;
    core::Inbox<can::UgvState> states_in_;
    core::Inbox<can::UavHandoff> handoff_in_;
    core::Inbox<can::UavObstacleDet> obstacle_in_;
    core::Inbox<can::UavObstacleMotion> motion_in_;
    core::Inbox<can::MonAdvice> advice_in_;
    core::Inbox<can::MonTarget> target_in_;
    core::RejectCounters rejects_;

    core::AliveCounterTx setpoint_tx_, status_tx_;
    core::StepStats step_stats_;
    TxCounters tx_;
    UgvNodeCounters counters_;
    planner::PlannerOutput last_output_;

    bool planning_ = false;  ///< a planning-phase SYNC has been seen: obstacle frames are the handoff list
    HandoffTarget target_;  ///< x* from the handoff, or the monitor's correction of it
    float margin_add_m_ = 0.0f;
    float gamma_scale_ = 1.0f;
    std::uint8_t advice_age_ = 0;  ///< ticks since the last accepted advice
    std::uint32_t tick_ = 0;
    float tick_period_s_ = 0.1f;
    planner::ObstacleState obstacle_now_[ObstacleBook::kCapacity];
    planner::PeerState peers_[can::UgvState::kInstances];
};

}  // namespace fleet::nodes
