#include "nodes/ugv_node.hpp"

namespace fleet::nodes {

using core::CodecStatus;

// Every other UGV the CAN plan has IDs for is a peer of the planner's inter-UGV rows.
static_assert(planner::UgvPlanner::peer_capacity_ok(can::UgvState::kInstances),
              "the CAN plan's UGV family exceeds the planner's peer capacity (planner::kMaxPeers)");

namespace {
// UGV_Status.QpStatus: the solver's outcome; a QP that refused its input did not run.
can::QpStatus qp_status_code(planner::qp::QpStatus s) {
    switch (s) {
        case planner::qp::QpStatus::Optimal: return can::QpStatus::Optimal;
        case planner::qp::QpStatus::Infeasible: return can::QpStatus::Infeasible;
        case planner::qp::QpStatus::IterationLimit: return can::QpStatus::IterationLimit;
        case planner::qp::QpStatus::InvalidInput: return can::QpStatus::NotRun;
    }
    return can::QpStatus::NotRun;
}
}  // namespace

UgvNode::UgvNode(const UgvNodeConfig& config, hal::CanPort& port, const hal::Clock& cpu_clock)
    : config_(config), port_(port), cpu_clock_(cpu_clock), planner_(config.planner),
      sync_gate_(config.mission.end_tick) {
    states_in_.limit_instances(config.mission.ugvs);
    handoff_in_.limit_instances(config.mission.uavs);
    obstacle_in_.limit_instances(config.mission.uavs);
    motion_in_.limit_instances(config.mission.uavs);
    advice_in_.limit_instances(config.mission.ugvs);
    target_in_.limit_instances(config.mission.ugvs);
}

void UgvNode::acceptance_filters(std::uint8_t ugv_index, hal::CanFilter* out) {
    // Handoffs name their UGV in the payload: every UAV's is heard. Advice and targets have
    // one ID per UGV: only this one's (the DBC's receivers, fleet_can/routes.hpp).
    route_filters(can::kUgvReceives, can::kUgvReceivesCount, ugv_index, out);
}

std::uint32_t UgvNode::lost_frames() const {
    return sync_in_.total_lost_frames() + states_in_.total_lost_frames() + handoff_in_.total_lost_frames() +
           obstacle_in_.total_lost_frames() + motion_in_.total_lost_frames() + advice_in_.total_lost_frames() +
           target_in_.total_lost_frames();
}

void UgvNode::on_frame(const hal::CanFrame& f) {
    const std::uint8_t self = config_.ugv_index;
    if (sync_in_.owns(f)) {
        if (sync_gate_.offer(sync_in_, f, rejects_)) on_sync(sync_in_.latest(0));
    } else if (states_in_.owns(f)) {
        states_in_.offer(f, rejects_);
    } else if (handoff_in_.owns(f)) {
        std::uint8_t i = 0;
        if (handoff_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavHandoff& h = handoff_in_.latest(i);
        if (h.ugv_index == self) target_.take_handoff(h.target_x_m, h.target_y_m);
    } else if (obstacle_in_.owns(f)) {
        std::uint8_t i = 0;
        if (obstacle_in_.offer(f, rejects_, i) != CodecStatus::Ok || !planning_) return;
        const can::UavObstacleDet& o = obstacle_in_.latest(i);
        if (obstacles_.observe(o.obstacle_index, o.pos_x_m, o.pos_y_m, o.radius_m, tick_) == ObstacleBook::Update::Full) {
            ++counters_.obstacles_rejected;
        }
    } else if (motion_in_.owns(f)) {
        std::uint8_t i = 0;
        if (motion_in_.offer(f, rejects_, i) != CodecStatus::Ok || !planning_) return;
        const can::UavObstacleMotion& m = motion_in_.latest(i);
        obstacles_.set_velocity(m.obstacle_index, m.vel_x_mps, m.vel_y_mps);
    } else if (advice_in_.owns(f)) {
        if (f.id != can::MonAdvice::kBaseId + self) {  // not offered: another UGV's sequence
            ++counters_.frames_for_others;
            return;
        }
        if (advice_in_.offer(f, rejects_) != CodecStatus::Ok) return;
        const can::MonAdvice& a = advice_in_.latest(self);
        const bool clear = a.level == can::code(can::AdviceLevel::Clear);
        margin_add_m_ = clear ? 0.0f : a.margin_add_m;
        gamma_scale_ = clear || a.gamma_scale <= 0.0f ? can::MonAdvice::kGammaScaleNone : a.gamma_scale;
        advice_age_ = 0;
    } else if (target_in_.owns(f)) {
        if (f.id != can::MonTarget::kBaseId + self) {
            ++counters_.frames_for_others;
            return;
        }
        if (target_in_.offer(f, rejects_) == CodecStatus::Ok) on_target(target_in_.latest(self));
    } else {
        rejects_.accept(CodecStatus::WrongId, f.id);
    }
}

bool UgvNode::clear_of_obstacles(float x_m, float y_m) const {
    // The planner's base margin: a target inside it could only be reached through the barrier.
    const float margin = planner::slack_intrusion_m(config_.planner, 1.0f) + config_.planner.margin_m;
    for (std::uint8_t k = 0; k < obstacles_.count(); ++k) {
        const Obstacle& o = obstacles_[k];
        float ox = 0.0f, oy = 0.0f;
        ObstacleBook::position_at(o, tick_, tick_period_s_, ox, oy);
        const float dx = x_m - ox, dy = y_m - oy;
        if (!(dx * dx + dy * dy >= (o.radius_m + margin) * (o.radius_m + margin))) return false;
    }
    return true;
}

void UgvNode::on_target(const can::MonTarget& t) {
    // Only a correction of a target this UGV has, and never one inside a known obstacle's margin.
    if (!target_.has || !clear_of_obstacles(t.target_x_m, t.target_y_m)) {
        ++counters_.targets_refused;
        return;
    }
    target_.correct(t.target_x_m, t.target_y_m);
    ++counters_.targets_adopted;
}

void UgvNode::on_sync(const can::SimSync& sync) {
    const hal::TimeNs start = cpu_clock_.now_ns();
    tick_ = sync.tick;
    // Advice is a cyclic frame: without a fresh one the UGV falls back to its own barrier.
    if (advice_age_ < 255) ++advice_age_;
    if (advice_age_ > kAdviceHoldTicks && (margin_add_m_ != 0.0f || gamma_scale_ != can::MonAdvice::kGammaScaleNone)) {
        margin_add_m_ = 0.0f;
        gamma_scale_ = can::MonAdvice::kGammaScaleNone;
        ++counters_.advice_expired;
    }
    tick_period_s_ = static_cast<float>(sync.tick_period_ms) * 1e-3f;
    const bool planning_tick = sync.phase == can::code(can::Phase::Planning);
    if (sync.phase >= can::code(can::Phase::Planning)) planning_ = true;
    if (planning_tick) {
        plan(sync);
    } else {
        // Before t_c: wait at the base; after t_f: stopped.
        last_output_ = planner::PlannerOutput{};
        last_output_.qp_status = planner::qp::QpStatus::InvalidInput;
        planner_.reset();
    }
    ++counters_.steps;
    const hal::TimeNs end = cpu_clock_.now_ns();
    step_stats_.record(start, end, start + static_cast<hal::TimeNs>(sync.tick_period_ms) * hal::kNsPerMs);

    can::UgvStatus st;
    st.slack = last_output_.slack;  // saturated at the field's top by the encoder
    st.active_rows = static_cast<std::uint8_t>(core::saturate(last_output_.active_rows, can::UgvStatus::kActiveRowsMax));
    st.qp_iterations =
        static_cast<std::uint8_t>(core::saturate(last_output_.qp_iterations, can::UgvStatus::kQpIterationsMax));
    st.qp_status = can::code(planning_tick ? qp_status_code(last_output_.qp_status) : can::QpStatus::NotRun);
    std::uint8_t flags = 0;
    if (last_output_.flags & planner::kFlagTargetReached) flags |= can::UgvStatus::kFlagsTargetReached;
    if (last_output_.flags & planner::kFlagStoppedAtBoundary) flags |= can::UgvStatus::kFlagsStoppedAtBoundary;
    if (last_output_.flags & planner::kFlagAdvised) flags |= can::UgvStatus::kFlagsAdvised;
    st.flags = flags;
    st.step_time_us = static_cast<std::uint16_t>(
        core::saturate(step_stats_.last_ns() / hal::kNsPerUs, can::UgvStatus::kStepTimeMax));
    send(st, status_tx_);
    if (sync.phase <= can::code(can::Phase::Planning)) {
        // The setpoint is the tick's last frame: once the time master has it, the status is
        // on the bus too (lockstep, docs/design.md §6).
        can::UgvSetpoint sp;
        sp.vel_x_mps = last_output_.vel_x_mps;
        sp.vel_y_mps = last_output_.vel_y_mps;
        sp.tick_echo = static_cast<std::uint8_t>(sync.tick & 0xFFu);
        send(sp, setpoint_tx_);
    }
}

void UgvNode::plan(const can::SimSync& sync) {
    const std::uint8_t self = config_.ugv_index;
    if (!states_in_.has(self)) {
        ++counters_.missing_own_state;
        last_output_ = planner::PlannerOutput{};
        return;
    }
    const can::UgvState& own = states_in_.latest(self);
    if (own.tick_echo != static_cast<std::uint8_t>(sync.tick & 0xFFu)) ++counters_.stale_own_state;
    for (std::uint8_t k = 0; k < obstacles_.count(); ++k) {
        const Obstacle& o = obstacles_[k];
        planner::ObstacleState& s = obstacle_now_[k];
        ObstacleBook::position_at(o, sync.tick, tick_period_s_, s.x_m, s.y_m);
        s.radius_m = o.radius_m;
        s.vel_x_mps = o.vel_x_mps;
        s.vel_y_mps = o.vel_y_mps;
    }
    std::uint8_t n_peers = 0;
    for (std::uint8_t j = 0; config_.planner.inter_ugv && j < can::UgvState::kInstances; ++j) {  // only rows read them
        if (j == self || !states_in_.has(j)) continue;
        peers_[n_peers++] = planner::PeerState{j, states_in_.latest(j).pos_x_m, states_in_.latest(j).pos_y_m};
    }
    planner::PlannerInput in;
    in.x_m = own.pos_x_m;
    in.y_m = own.pos_y_m;
    in.has_target = target_.has;
    in.target_x_m = target_.x_m;
    in.target_y_m = target_.y_m;
    in.obstacles = obstacle_now_;
    in.obstacle_count = obstacles_.count();
    in.peers = peers_;
    in.peer_count = n_peers;
    in.margin_add_m = margin_add_m_;
    in.gamma_scale = gamma_scale_;
    last_output_ = planner_.step(in);
    if (last_output_.flags & planner::kFlagQpFallback) ++counters_.qp_fallbacks;
    counters_.peers_over_capacity += last_output_.peers_over_capacity;
}


}  // namespace fleet::nodes
