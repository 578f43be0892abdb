#pragma once
// Monitor node (paper §3.3, Algorithm 1; §4.2 Table 2): listens to the mission's frames,
// builds one SaSTL sample per tick in fixed buffers, steps the online engine on it, publishes
// the robustness of every formula, and guides the UGVs from the engine's values.
//
// Sample k pairs the vehicle states of tick k (before SYNC(k)) with the UAV centroids the
// UAVs computed from them (sent after SYNC(k)), so it is taken at SYNC(k+1): the monitor
// runs one tick behind the fleet. Signals and obstacles are the mission's (configuration),
// targets come from the handoffs (or their corrections, below).
//
// Stale or missing data: a value is held for at most kHoldTicks ticks (centroids
// kCentroidHoldTicks); beyond that the
// sample is not trustworthy and every formula's verdict becomes "unknown" for the rest of
// the run (robustness still published, marked unknown) - never a wrong number passed as good.
//
// Per tick, in this order:
//   MON_Advice_i   planning phase, every UGV: its member value in the advice formula
//                  (Engine::members(), phi3's body by default), the trend, and in monitored
//                  mode the advice of guidance::AdvicePolicy (zero in baseline mode);
//   MON_Target_i   `project`: a target that fails guidance::check_target gets a corrected
//                  one (at most once per second per UGV); phi4 is judged against it;
//   MON_Robustness_f  every 2nd tick, the engine's bounds [lower, upper] on rho(phi_f, 0);
//   MON_Members_f  every 5th tick, up to three member values of formula f, in rotation;
//   MON_Status     last (the time master waits for it, docs/design.md §6).
// On the SYNC that ends the mission it closes the trace and sends one MON_Verdict per formula.
#include <cstddef>
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "core/step_stats.hpp"
#include "nodes/echo_history.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "monitor/compiled_spec.hpp"
#include "monitor/engine.hpp"
#include "monitor/snapshot.hpp"
#include "guidance/advice_policy.hpp"
#include "guidance/target_check.hpp"
#include "nodes/frame_tx.hpp"
#include "nodes/handoff_target.hpp"
#include "nodes/route_filters.hpp"
#include "nodes/sync_gate.hpp"

namespace fleet::nodes {

/// The mission's signals and obstacles are inputs of the monitor (Algorithm 1's inputs):
/// it checks the fleet against the mission plan, not against what the fleet detected.
struct MonitoredSignal {
    float x_m = 0.0f, y_m = 0.0f, sigma_m = 1.0f;
};
struct MonitoredObstacle {
    float x_m = 0.0f, y_m = 0.0f, radius_m = 1.0f, vel_x_mps = 0.0f, vel_y_mps = 0.0f;  ///< centre at t = 0
};

struct MonitorNodeConfig {
    static constexpr std::uint8_t kMaxSignals = 16;
    static constexpr std::uint8_t kMaxObstacles = 16;
    std::uint8_t uavs = 20;
    std::uint8_t ugvs = 20;
    std::uint8_t signals = 0;
    std::uint8_t obstacles = 0;
    MonitoredSignal signal[kMaxSignals];
    MonitoredObstacle obstacle[kMaxObstacles];
    bool monitored = true;       ///< false: baseline, watch only (MON_Advice carries no advice)
    /// Formula whose outermost binder ranges over the UGVs: its member values drive the advice.
    char advice_formula[monitor::kNameLen] = "phi3";
    guidance::AdviceParams advice;
    /// `project` (scenario target_in_obstacle): check and correct targets; otherwise none.
    bool correct_targets = false;
    float target_clearance_m = 0.05f;  ///< zone r_o + base margin (+ advice margin_max) + this
    float reach_epsilon_m = 0.15f;     ///< corrected targets lie this much further out (phi4's epsilon)
    float t_f_s = 200.0f;              ///< moving obstacles' tracks are checked up to here
    std::uint32_t end_tick = 0;        ///< the SYNC tick that ends the mission; an earlier "ended" is rejected (0: any)
};


struct MonitorNodeCounters {
    std::uint32_t samples = 0;
    std::uint32_t stale_values = 0;    ///< values held because no fresh frame came for the tick
    std::uint32_t unknown_since = 0;   ///< sample index from which verdicts are unknown (0: never)
    std::uint32_t advice_sent = 0;      ///< MON_Advice frames with a non-clear level
    std::uint32_t targets_corrected = 0;
    std::uint32_t targets_uncorrectable = 0;  ///< failing targets with no safe point found (left as they are)
    std::uint32_t engine_rejects = 0;  ///< samples the engine refused
};

class MonitorNode {
public:
    /// Engine state the host programs give the node (64 KB: every spec of specs/ at 32 agents per
    /// type). An image gives what its spec needs (Engine::cells_required(); begin_status()
    /// says CellsTooFew when it is short).
    static constexpr std::uint32_t kHostCells = 16384;
    // How long a missing value may be held, sized for the fleet's loss requirement (5 % of frames
    // lost and 1 % corrupted, independently; docs/design.md §6) so that a run ends "unknown" by
    // chance with probability below 1e-3:
    /// A vehicle state is missing when its one frame is (p = 0.06): 6 in a row, 5e-8 per vehicle-tick.
    static constexpr std::uint8_t kHoldTicks = 5;
    /// A centroid is missing when the UAV lost the SYNC or the monitor lost the centroid
    /// (p = 0.12): 11 in a row, 7e-11 per UAV-tick. Centroids enter phi2 only, next to a fresh state.
    static constexpr std::uint8_t kCentroidHoldTicks = 10;
    /// Planning samples a UGV may lack its handoff before the sample is untrustworthy. The UAVs
    /// repeat it every 10 ticks, each repetition missing with p = 0.12: 5 in a row, 2.5e-5 per UGV.
    /// The sample meanwhile carries a far target, so phi4 cannot count a fake "reached".
    static constexpr std::uint32_t kTargetWaitTicks = 45;

    static constexpr std::size_t kFilterCount = can::kMonitorReceivesCount;
    /// Acceptance filters for the monitor's port (kFilterCount entries): the families it decodes,
    /// from the CAN plan's routes, so every frame it is handed is checked and counted.
    static void acceptance_filters(hal::CanFilter* out) {
        route_filters(can::kMonitorReceives, can::kMonitorReceivesCount, 0, out);
    }

    /// `spec` and `cells` (the engine's state, `cell_count` of them) must outlive the node.
    /// begin_status() tells whether the engine accepted the spec in those cells.
    MonitorNode(const MonitorNodeConfig& config, const monitor::CompiledSpec& spec, hal::CanPort& port,
                const hal::Clock& cpu_clock, monitor::Cell* cells, std::uint32_t cell_count);

    void on_frame(const hal::CanFrame& frame);

    monitor::EngineStatus begin_status() const { return begin_status_; }
    const monitor::Engine& engine() const { return engine_; }
    const core::RejectCounters& rejects() const { return rejects_; }
    /// Frames the alive counters of every inbox found missing (lost or refused before their
    /// sequence check, e.g. for a bad CRC): the receive side of the fault accounting.
    std::uint32_t lost_frames() const;
    const MonitorNodeCounters& counters() const { return counters_; }
    const core::StepStats& step_stats() const { return step_stats_; }
    const TxCounters& tx_counters() const { return tx_; }
    /// The engine is closed and the verdicts went out (at the end SYNC or one of its repeats).
    bool finished() const { return finished_; }
    bool mission_ended() const { return sync_gate_.ended(); }
    /// The advice formula was found in the spec and its outermost binder ranges over the UGVs.
    bool advice_formula_ok() const { return advice_formula_ < engine_.formula_count(); }
    std::uint8_t advice_formula() const { return advice_formula_; }
    const guidance::Advice& advice(std::uint8_t ugv) const { return policy_[ugv < kUgvs ? ugv : 0].last(); }
    bool target_corrected(std::uint8_t ugv) const { return ugv < kUgvs && targets_[ugv].corrected; }

private:
    void on_sync(const can::SimSync& sync);
    void take_sample(std::uint32_t sample_tick);
    void publish_verdicts();
    void publish_robustness(std::uint32_t tick);
    void guide(std::uint32_t tick);
    void check_targets(std::uint32_t tick);
    void publish_members(std::uint32_t tick);
    template <class Msg>
    bool send(Msg& msg, core::AliveCounterTx& counter, std::uint8_t instance = 0) {
        return send_frame(port_, msg, instance, counter, tx_);
    }

    MonitorNodeConfig config_;
    const monitor::CompiledSpec& spec_;
    hal::CanPort& port_;
    const hal::Clock& cpu_clock_;
    monitor::Engine engine_;
    monitor::EngineStatus begin_status_;
    monitor::Population population_;
    monitor::Snapshot snapshot_;

    core::Inbox<can::SimSync> sync_in_;
    SyncGate sync_gate_;
    core::Inbox<can::UavState> uav_in_;
    core::Inbox<can::UgvState> ugv_in_;
    core::Inbox<can::UavCentroid> centroid_in_;
    core::Inbox<can::UavHandoff> handoff_in_;
    core::RejectCounters rejects_;

    // Each sender's last kHistoryDepth values by tick: sample k is taken at SYNC(k+1), and after
    // lost SYNCs later still, when the inboxes already hold newer ticks' values.
    static constexpr std::uint8_t kHistoryDepth = 4;
    EchoHistory<kHistoryDepth> uav_hist_[can::UavState::kInstances];
    EchoHistory<kHistoryDepth> ugv_hist_[can::UgvState::kInstances];
    EchoHistory<kHistoryDepth> cen_hist_[can::UavCentroid::kInstances];
    // The values sample k used (held from an earlier tick when tick k's did not come).
    float uav_x_[can::UavState::kInstances] = {}, uav_y_[can::UavState::kInstances] = {};
    float ugv_x_[can::UgvState::kInstances] = {}, ugv_y_[can::UgvState::kInstances] = {};
    std::uint8_t uav_age_[can::UavState::kInstances] = {};   ///< ticks since a fresh state / centroid
    std::uint8_t cen_age_[can::UavState::kInstances] = {};
    std::uint8_t ugv_age_[can::UgvState::kInstances] = {};
    float cen_x_[can::UavState::kInstances] = {}, cen_y_[can::UavState::kInstances] = {};
    bool has_states_ = false;
    std::uint32_t states_tick_ = 0;

    static constexpr std::uint8_t kUgvs = can::UgvState::kInstances;
    HandoffTarget targets_[kUgvs];  ///< x* per UGV: what phi4 is judged against
    guidance::ClearanceZones zones_;  ///< the obstacles' zones of this tick's target checks
    std::uint32_t target_sent_tick_[kUgvs] = {};
    std::uint8_t last_reason_[kUgvs] = {};
    /// x* found Safe: the obstacles' tracks only shorten as time runs on (the zones start at
    /// now), so it stays Safe until a new x* comes; not checked again until then.
    bool target_safe_[kUgvs] = {};
    std::uint8_t check_cursor_ = 0;  ///< the UGV whose target the next tick checks first
    guidance::AdvicePolicy policy_[kUgvs];
    std::uint8_t advice_formula_ = 0xFF;
    guidance::TrackedObstacle tracked_[MonitorNodeConfig::kMaxObstacles];
    monitor::Interval member_values_[monitor::kMaxSlots];
    monitor::SlotIndex member_cursor_[monitor::kMaxFormulas] = {};

    bool unknown_ = false;
    std::uint32_t planning_samples_ = 0;
    bool sampling_ended_ = false;  ///< an end was heard: no more samples
    bool finished_ = false;        ///< the engine is closed and the verdicts went out
    std::uint32_t tick_ = 0;
    float tick_period_s_ = 0.1f;
    std::uint8_t phase_ = 0;

    core::AliveCounterTx verdict_tx_, status_tx_;
    core::AliveCounterTx robustness_tx_[can::MonRobustness::kInstances], members_tx_[can::MonMembers::kInstances];
    core::AliveCounterTx advice_tx_[can::MonAdvice::kInstances], target_tx_[can::MonTarget::kInstances];
    core::StepStats step_stats_;
    MonitorNodeCounters counters_;
    TxCounters tx_;
    monitor::Cell* cells_;
    std::uint32_t cell_count_;
};

}  // namespace fleet::nodes
