#include "nodes/uav_node.hpp"

#include <cmath>

#include "core/sorted_insert.hpp"
#include "nodes/step_status.hpp"

namespace fleet::nodes {

using core::CodecStatus;

namespace {
// Announcement queues in index order, so what goes out in which tick does not depend on
// the order detections arrived in within a tick (docs/design.md §6).
void push_sorted(std::uint8_t* q, std::uint8_t& n, std::uint8_t capacity, std::uint8_t v) {
    if (n == capacity) return;
    q[core::open_sorted_slot(q, n, v, [](std::uint8_t e) { return e; })] = v;
    ++n;
}

std::uint8_t pop_front(std::uint8_t* q, std::uint8_t& n) {
    const std::uint8_t v = q[0];
    for (std::uint8_t i = 1; i < n; ++i) q[i - 1] = q[i];
    --n;
    return v;
}
}  // namespace

template <int N>
UavNode<N>::UavNode(const UavNodeConfig& config, hal::CanPort& port, const hal::Clock& cpu_clock)
    : config_(config), port_(port), cpu_clock_(cpu_clock), controller_(config.coverage),
      sync_gate_(config.mission.end_tick) {
    const std::uint8_t uavs = config.mission.uavs;
    states_in_.limit_instances(uavs);
    signal_sense_in_.limit_instances(uavs);
    obstacle_sense_in_.limit_instances(uavs);
    obstacle_motion_in_.limit_instances(uavs);
    signal_det_in_.limit_instances(uavs);
    obstacle_det_in_.limit_instances(uavs);
    obstacle_motion_det_in_.limit_instances(uavs);
}

template <int N>
void UavNode<N>::acceptance_filters(std::uint8_t uav_index, hal::CanFilter* out) {
    // The SIM's sensing frames for this UAV only; every UAV's detections (the DBC's receivers).
    route_filters(can::kUavReceives, can::kUavReceivesCount, uav_index, out);
}

template <int N>
std::uint32_t UavNode<N>::lost_frames() const {
    return sync_in_.total_lost_frames() + states_in_.total_lost_frames() + signal_sense_in_.total_lost_frames() +
           obstacle_sense_in_.total_lost_frames() + obstacle_motion_in_.total_lost_frames() +
           signal_det_in_.total_lost_frames() + obstacle_det_in_.total_lost_frames() +
           obstacle_motion_det_in_.total_lost_frames();
}

template <int N>
void UavNode<N>::on_frame(const hal::CanFrame& f) {
    const std::uint8_t self = config_.uav_index;
    if (sync_in_.owns(f)) {
        if (sync_gate_.offer(sync_in_, f, rejects_)) on_sync(sync_in_.latest(0));
    } else if (states_in_.owns(f)) {
        states_in_.offer(f, rejects_);
    } else if (signal_sense_in_.owns(f)) {
        std::uint8_t i = 0;
        if (signal_sense_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        if (i != self) { ++counters_.foreign_frames; return; }
        const can::SimSignalSense& m = signal_sense_in_.latest(i);
        learn_signal(m.signal_index, m.pos_x_m, m.pos_y_m, m.sigma_m, true);
    } else if (obstacle_sense_in_.owns(f)) {
        std::uint8_t i = 0;
        if (obstacle_sense_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        if (i != self) { ++counters_.foreign_frames; return; }
        const can::SimObstacleSense& m = obstacle_sense_in_.latest(i);
        learn_obstacle(m.obstacle_index, m.pos_x_m, m.pos_y_m, m.radius_m, true);
    } else if (obstacle_motion_in_.owns(f)) {
        std::uint8_t i = 0;
        if (obstacle_motion_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        if (i != self) { ++counters_.foreign_frames; return; }
        const can::SimObstacleMotion& m = obstacle_motion_in_.latest(i);
        obstacles_.set_velocity(m.obstacle_index, m.vel_x_mps, m.vel_y_mps);
    } else if (signal_det_in_.owns(f)) {
        std::uint8_t i = 0;
        if (signal_det_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavSignalDet& m = signal_det_in_.latest(i);
        learn_signal(m.signal_index, m.pos_x_m, m.pos_y_m, m.sigma_m, false);
    } else if (obstacle_det_in_.owns(f)) {
        std::uint8_t i = 0;
        if (obstacle_det_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavObstacleDet& m = obstacle_det_in_.latest(i);
        learn_obstacle(m.obstacle_index, m.pos_x_m, m.pos_y_m, m.radius_m, false);
    } else if (obstacle_motion_det_in_.owns(f)) {
        std::uint8_t i = 0;
        if (obstacle_motion_det_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavObstacleMotion& m = obstacle_motion_det_in_.latest(i);
        obstacles_.set_velocity(m.obstacle_index, m.vel_x_mps, m.vel_y_mps);
    } else {
        rejects_.accept(CodecStatus::WrongId, f.id);  // nothing this node listens to
    }
}

template <int N>
void UavNode<N>::on_sync(const can::SimSync& sync) {
    const hal::TimeNs start = cpu_clock_.now_ns();
    tick_ = sync.tick;
    tick_period_s_ = static_cast<float>(sync.tick_period_ms) * 1e-3f;
    have_command_ = false;
    if (sync.phase == can::code(can::Phase::Coverage)) {
        have_command_ = states_in_.has(config_.uav_index);
        coverage_step(sync);
    } else if (sync.phase == can::code(can::Phase::Planning)) {
        if (!handed_off_) {
            send_handoff(sync);
        } else {
            repeat_handoff(sync);
        }
        hold_step(sync);
        have_command_ = true;
    }
    ++counters_.steps;
    step_stats_.record(start, cpu_clock_.now_ns(), start + static_cast<hal::TimeNs>(sync.tick_period_ms) * hal::kNsPerMs);
    if (config_.status_period_ticks != 0 && sync.tick % config_.status_period_ticks == 0) send_status();
    // The setpoint is the tick's last frame: once the time master has it, every other
    // frame this node sent for the tick is on the bus (lockstep, docs/design.md §6).
    if (have_command_) send(command_, setpoint_tx_);
}

template <int N>
void UavNode<N>::coverage_step(const can::SimSync& sync) {
    const std::uint8_t self = config_.uav_index;
    if (!states_in_.has(self)) {
        ++counters_.missing_own_state;
        return;
    }
    const can::UavState& own = states_in_.latest(self);
    if (own.tick_echo != static_cast<std::uint8_t>(sync.tick & 0xFFu)) ++counters_.stale_own_state;
    std::size_t n = 0;
    for (std::uint8_t i = 0; i < can::UavState::kInstances; ++i) {
        if (i == self || !states_in_.has(i)) continue;
        heard_[n++] = coverage::Neighbour{i, states_in_.latest(i).pos_x_m, states_in_.latest(i).pos_y_m};
    }
    controller_.update_signals(signals_);
    last_output_ = controller_.step(self, own.pos_x_m, own.pos_y_m, heard_, n);

    const auto echo = static_cast<std::uint8_t>(sync.tick & 0xFFu);
    send_detections();
    can::UavCentroid c;
    c.centroid_x_m = last_output_.moments.centroid_x_m;
    c.centroid_y_m = last_output_.moments.centroid_y_m;
    // Masses span many decades (1e-20 .. 1e-1): the frame carries log10 M_V, clamped to its field.
    const float mass = last_output_.moments.mass;
    const float log_mass = mass > 1e-38f ? std::log10(mass) : -40.0f;
    c.mass_log10 = log_mass < -40.0f ? -40.0f : (log_mass > 0.95f ? 0.95f : log_mass);
    c.tick_echo = echo;
    send(c, centroid_tx_);
    command_.vel_x_mps = last_output_.vel_x_mps;
    command_.vel_y_mps = last_output_.vel_y_mps;
    command_.tick_echo = echo;
}

template <int N>
void UavNode<N>::hold_step(const can::SimSync& sync) {
    command_ = can::UavSetpoint{};  // x* reached and handed off: hover there
    command_.tick_echo = static_cast<std::uint8_t>(sync.tick & 0xFFu);
}

template <int N>
void UavNode<N>::send_handoff(const can::SimSync& sync) {
    const std::uint8_t self = config_.uav_index;
    handed_off_ = true;
    if (!states_in_.has(self)) {
        ++counters_.missing_own_state;
        return;
    }
    can::UavHandoff h;
    h.target_x_m = states_in_.latest(self).pos_x_m;
    h.target_y_m = states_in_.latest(self).pos_y_m;
    h.ugv_index = self;
    h.obstacle_count = obstacles_.count();
    send(h, handoff_tx_);
    handoff_ = h;
    have_handoff_ = true;
    handoff_tick_ = sync.tick;
    for (std::uint8_t k = 0; k < obstacles_.count(); ++k) send_obstacle(obstacles_[k], sync.tick);
}

template <int N>
void UavNode<N>::send_obstacle(const Obstacle& o, std::uint32_t tick) {
    can::UavObstacleDet d;
    d.obstacle_index = o.index;
    ObstacleBook::position_at(o, tick, tick_period_s_, d.pos_x_m, d.pos_y_m);
    d.radius_m = o.radius_m;
    send(d, obstacle_det_tx_);
    can::UavObstacleMotion mo;
    mo.obstacle_index = o.index;
    mo.vel_x_mps = o.vel_x_mps;
    mo.vel_y_mps = o.vel_y_mps;
    send(mo, obstacle_motion_tx_);
}

template <int N>
void UavNode<N>::repeat_handoff(const can::SimSync& sync) {
    if (!have_handoff_) return;
    if ((sync.tick - handoff_tick_) % kHandoffRepeatTicks == 0) send(handoff_, handoff_tx_);
    if (obstacles_.count() == 0) return;
    // One obstacle of the list per tick: each ID stays within its DBC minimum inter-arrival.
    if (repeat_cursor_ >= obstacles_.count()) repeat_cursor_ = 0;
    send_obstacle(obstacles_[repeat_cursor_++], sync.tick);
}

template <int N>
void UavNode<N>::send_detections() {
    std::uint8_t budget = kMaxDetectionsPerTick;
    while (budget > 0 && pending_signal_count_ > 0) {
        const std::uint8_t index = pop_front(pending_signals_, pending_signal_count_);
        for (std::uint8_t k = 0; k < signals_.count(); ++k) {
            if (signals_[k].index != index) continue;
            can::UavSignalDet d;
            d.signal_index = index;
            d.pos_x_m = signals_[k].x_m;
            d.pos_y_m = signals_[k].y_m;
            d.sigma_m = signals_[k].sigma_m;
            send(d, signal_det_tx_);
        }
        --budget;
    }
    while (budget > 0 && pending_obstacle_count_ > 0) {
        const Obstacle* o = obstacles_.get(pop_front(pending_obstacles_, pending_obstacle_count_));
        --budget;
        if (o == nullptr) continue;
        can::UavObstacleDet d;
        d.obstacle_index = o->index;
        d.pos_x_m = o->x_m;
        d.pos_y_m = o->y_m;
        d.radius_m = o->radius_m;
        send(d, obstacle_det_tx_);
        can::UavObstacleMotion mo;
        mo.obstacle_index = o->index;
        mo.vel_x_mps = o->vel_x_mps;
        mo.vel_y_mps = o->vel_y_mps;
        send(mo, obstacle_motion_tx_);
    }
}

template <int N>
void UavNode<N>::send_status() {
    can::UavStatus s;
    fill_step_status(s, step_stats_, rejects_);
    send(s, status_tx_);
}


template <int N>
void UavNode<N>::learn_signal(std::uint8_t index, float x_m, float y_m, float sigma_m, bool own_sensing) {
    const coverage::SignalAdd r = signals_.add(coverage::Signal{index, x_m, y_m, sigma_m});
    if (r == coverage::SignalAdd::Invalid || r == coverage::SignalAdd::Full) {
        ++counters_.signals_rejected;
        return;
    }
    if (!own_sensing || r != coverage::SignalAdd::Added) return;
    push_sorted(pending_signals_, pending_signal_count_, coverage::SignalSet::kCapacity, index);
}

template <int N>
void UavNode<N>::learn_obstacle(std::uint8_t index, float x_m, float y_m, float radius_m, bool own_sensing) {
    const ObstacleBook::Update r = obstacles_.observe(index, x_m, y_m, radius_m, tick_);
    if (r == ObstacleBook::Update::Full) {
        ++counters_.obstacles_rejected;
        return;
    }
    if (!own_sensing || r != ObstacleBook::Update::Added) return;
    push_sorted(pending_obstacles_, pending_obstacle_count_, ObstacleBook::kCapacity, index);
}

template class UavNode<100>;
template class UavNode<200>;

}  // namespace fleet::nodes
