#include "lockstep/sim_core.hpp"

#include <cmath>

#include "fleet_can/catalogue.hpp"

namespace fleet::sim {

using core::CodecStatus;

SimCore::SimCore(const Scenario& scenario, hal::CanPort& port, TraceWriter* traces, BusLog* bus_log)
    : scenario_(scenario),
      port_(port),
      traces_(traces),
      bus_log_(bus_log),
      world_(scenario),
      uav_state_tx_(static_cast<std::size_t>(scenario.uavs)),
      ugv_state_tx_(static_cast<std::size_t>(scenario.ugvs)),
      signal_tx_(static_cast<std::size_t>(scenario.uavs)),
      obstacle_tx_(static_cast<std::size_t>(scenario.uavs)),
      motion_tx_(static_cast<std::size_t>(scenario.uavs)),
      monitor_trace_(traces, scenario.advice.formula, scenario.ugvs, rejects_),
      uav_answered_(static_cast<std::size_t>(scenario.uavs), -1),
      ugv_answered_(static_cast<std::size_t>(scenario.ugvs), -1),
      uav_missed_(static_cast<std::size_t>(scenario.uavs), 0),
      ugv_missed_(static_cast<std::size_t>(scenario.ugvs), 0),
      ugv_targets_(static_cast<std::size_t>(scenario.ugvs)) {
    // Frames from vehicles the mission does not have are forged (UnknownSender, counted).
    const auto uavs = static_cast<std::uint8_t>(scenario.uavs), ugvs = static_cast<std::uint8_t>(scenario.ugvs);
    uav_setpoint_in_.limit_instances(uavs);
    centroid_in_.limit_instances(uavs);
    handoff_in_.limit_instances(uavs);
    ugv_setpoint_in_.limit_instances(ugvs);
    ugv_status_in_.limit_instances(ugvs);
    target_in_.limit_instances(ugvs);
}

std::uint8_t SimCore::phase(int tick) const {
    if (tick < scenario_.ticks_to_tc()) return can::code(can::Phase::Coverage);
    if (tick <= scenario_.ticks_to_tf()) return can::code(can::Phase::Planning);
    return can::code(can::Phase::Ended);
}

template <class Msg>
void SimCore::send(Msg& msg, std::uint8_t instance, core::AliveCounterTx& counter) {
    hal::CanFrame f;
    if (!nodes::send_frame(port_, msg, instance, counter, tx_, f)) {
        ++counters_.send_failures;
        return;
    }
    ++counters_.frames_sent;
    if (bus_log_ != nullptr) bus_log_->record(now_ns_, f);
}

void SimCore::send_inputs(int tick) {
    current_tick_ = tick;
    now_ns_ = static_cast<hal::TimeNs>(tick) * static_cast<hal::TimeNs>(scenario_.tick_period_ms) * hal::kNsPerMs;
    const auto echo = static_cast<std::uint8_t>(tick & 0xFF);
    if (phase(tick) == can::code(can::Phase::Planning)) world_.sample_true_clearance();  // the state this tick's frames report
    // The nodes see the sensors' reports; the traces keep the true positions.
    for (int i = 0; i < scenario_.uavs; ++i) {
        can::UavState s;
        s.pos_x_m = static_cast<float>(world_.reported_uavs()[static_cast<std::size_t>(i)].x_m);
        s.pos_y_m = static_cast<float>(world_.reported_uavs()[static_cast<std::size_t>(i)].y_m);
        s.tick_echo = echo;
        send(s, static_cast<std::uint8_t>(i), uav_state_tx_[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < scenario_.ugvs; ++i) {
        can::UgvState s;
        s.pos_x_m = static_cast<float>(world_.reported_ugvs()[static_cast<std::size_t>(i)].x_m);
        s.pos_y_m = static_cast<float>(world_.reported_ugvs()[static_cast<std::size_t>(i)].y_m);
        s.tick_echo = echo;
        send(s, static_cast<std::uint8_t>(i), ugv_state_tx_[static_cast<std::size_t>(i)]);
    }
    if (phase(tick) != can::code(can::Phase::Coverage)) return;  // sensing is the coverage phase's
    sightings_.clear();
    world_.sense(tick, kObstacleRefreshTicks, sightings_);
    for (const Sighting& s : sightings_) {
        const auto u = static_cast<std::uint8_t>(s.uav);
        const std::size_t us = static_cast<std::size_t>(s.uav);
        if (!s.obstacle) {
            const SignalSpec& sig = world_.signals()[static_cast<std::size_t>(s.index)];
            can::SimSignalSense m;
            m.signal_index = static_cast<std::uint8_t>(s.index);
            m.pos_x_m = static_cast<float>(sig.x_m);
            m.pos_y_m = static_cast<float>(sig.y_m);
            m.sigma_m = static_cast<float>(sig.sigma_m);
            send(m, u, signal_tx_[us]);
        } else {
            const ObstacleSpec& o = world_.obstacles()[static_cast<std::size_t>(s.index)];
            can::SimObstacleSense m;
            m.obstacle_index = static_cast<std::uint8_t>(s.index);
            m.pos_x_m = static_cast<float>(s.x_m);  // with the detection noise
            m.pos_y_m = static_cast<float>(s.y_m);
            m.radius_m = static_cast<float>(o.radius_m);
            send(m, u, obstacle_tx_[us]);
            can::SimObstacleMotion mo;
            mo.obstacle_index = m.obstacle_index;
            mo.vel_x_mps = static_cast<float>(o.vel_x_mps);
            mo.vel_y_mps = static_cast<float>(o.vel_y_mps);
            send(mo, u, motion_tx_[us]);
        }
    }
}

void SimCore::send_sync(int tick) {
    // A repeated end has no inputs before it: its SYNC opens the tick whose answers come now.
    if (tick > current_tick_) current_tick_ = tick;
    can::SimSync s;
    s.tick = static_cast<std::uint32_t>(tick);
    s.tick_period_ms = static_cast<std::uint16_t>(scenario_.tick_period_ms);
    s.phase = phase(tick);
    send(s, 0, sync_tx_);
}

void SimCore::on_frame(const hal::CanFrame& f, hal::TimeNs t) {
    if (bus_log_ != nullptr) bus_log_->record(t, f);
    if (t > now_ns_) now_ns_ = t;  // what it sends later in the tick is logged no earlier (monotonic bus.log)
    const auto echo_ok = [this](std::uint8_t echo, std::vector<int>& answered, std::size_t i) {
        if (echo == static_cast<std::uint8_t>(current_tick_ & 0xFF)) {
            answered[i] = current_tick_;
        } else {
            ++counters_.late_frames;
        }
    };
    std::uint8_t i = 0;
    if (uav_setpoint_in_.owns(f)) {
        if (uav_setpoint_in_.offer(f, rejects_, i) == CodecStatus::Ok && i < scenario_.uavs) {
            echo_ok(uav_setpoint_in_.latest(i).tick_echo, uav_answered_, i);
        }
    } else if (ugv_setpoint_in_.owns(f)) {
        if (ugv_setpoint_in_.offer(f, rejects_, i) == CodecStatus::Ok && i < scenario_.ugvs) {
            echo_ok(ugv_setpoint_in_.latest(i).tick_echo, ugv_answered_, i);
        }
    } else if (centroid_in_.owns(f)) {
        centroid_in_.offer(f, rejects_);
    } else if (handoff_in_.owns(f)) {
        if (handoff_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavHandoff& h = handoff_in_.latest(i);
        // A repeated handoff keeps a correction.
        if (h.ugv_index < scenario_.ugvs) ugv_targets_[h.ugv_index].take_handoff(h.target_x_m, h.target_y_m);
    } else if (ugv_status_in_.owns(f)) {
        ugv_status_in_.offer(f, rejects_);
    } else if (MonitorTrace::owns(f) || target_in_.owns(f)) {
        record_monitor_frame(f);
    } else if (monitor_status_in_.owns(f)) {
        if (monitor_status_in_.offer(f, rejects_) == CodecStatus::Ok) monitor_answered_ = current_tick_;
    } else if (can::find_family(f.id) != nullptr && !f.extended && f.dlc > 0 &&
               core::e2e_crc(f.id, f.data, f.dlc) != f.data[0]) {
        // Everything else (detections, statuses, advice) is for the nodes; the simulator hears it
        // for the bus log and only checks its CRC, so its bad-CRC count covers all it received.
        rejects_.accept(CodecStatus::BadCrc, f.id);
    }
}

void SimCore::record_monitor_frame(const hal::CanFrame& f) {
    if (target_in_.owns(f)) {
        std::uint8_t b = 0;
        if (target_in_.offer(f, rejects_, b) != CodecStatus::Ok || b >= ugv_targets_.size()) return;
        const can::MonTarget& m = target_in_.latest(b);
        nodes::HandoffTarget& target = ugv_targets_[b];
        // The monitor repeats a correction once per second: only a new target is a correction.
        if (m.target_x_m == target.x_m && m.target_y_m == target.y_m) return;
        ++counters_.target_corrections;
        if (traces_ != nullptr) {  // the decoder admits the DBC's reasons only
            traces_->correction(time_s(current_tick_), static_cast<int>(b), target.handoff_x_m, target.handoff_y_m,
                                m.target_x_m, m.target_y_m, can::value_name(static_cast<can::TargetReason>(m.reason)));
        }
        target.correct(m.target_x_m, m.target_y_m);
        return;
    }
    // The monitor runs one tick behind: after SYNC(k) it reports sample k - 1.
    monitor_trace_.on_frame(f, time_s(current_tick_ - 1));
}

bool SimCore::end_reported() const { return !monitor_present_ || monitor_lost() || monitor_trace_.all_reported(); }

void SimCore::report_interrupted() { monitor_trace_.report_interrupted(); }

bool SimCore::outputs_complete(int tick) const {
    if (monitor_present_ && !monitor_lost() && monitor_answered_ != tick) return false;
    if (phase(tick) == can::code(can::Phase::Ended)) return true;
    for (int i = 0; i < scenario_.uavs; ++i) {
        if (!uav_lost(i) && uav_answered_[static_cast<std::size_t>(i)] != tick) return false;
    }
    for (int i = 0; i < scenario_.ugvs; ++i) {
        if (!ugv_lost(i) && ugv_answered_[static_cast<std::size_t>(i)] != tick) return false;
    }
    return true;
}

void SimCore::finish_tick(int tick) {
    const double t = time_s(tick);
    const bool expect = phase(tick) != can::code(can::Phase::Ended);
    const auto settle = [&](std::vector<int>& answered, std::vector<int>& missed, std::size_t i, const char* role) {
        const bool ok = answered[i] == tick;
        if (ok) {
            if (missed[i] >= kDeadAfterMisses) {
                counters_.last_rejoin_tick = tick;
                node_events_.push_back({tick, role, static_cast<int>(i), false, missed[i]});
            }
            missed[i] = 0;
        } else if (expect) {
            ++counters_.missing_frames;
            if (++missed[i] == kDeadAfterMisses) {
                ++counters_.nodes_lost_total;
                counters_.last_loss_tick = tick;
                node_events_.push_back({tick, role, static_cast<int>(i), true, missed[i]});
            }
        }
        return ok;
    };
    counters_.dead_nodes = 0;
    if (monitor_present_) {
        if (monitor_answered_ == tick) {
            if (monitor_missed_ >= kDeadAfterMisses) node_events_.push_back({tick, "monitor", 0, false, monitor_missed_});
            monitor_missed_ = 0;
        } else {
            ++counters_.missing_frames;
            if (++monitor_missed_ == kDeadAfterMisses) {
                ++counters_.nodes_lost_total;
                node_events_.push_back({tick, "monitor", 0, true, monitor_missed_});
            }
        }
        counters_.dead_nodes += monitor_lost() ? 1u : 0u;
    }
    for (int i = 0; i < scenario_.uavs; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const auto id = static_cast<std::uint8_t>(i);
        if (settle(uav_answered_, uav_missed_, k, "uav")) {
            world_.command_uav(i, uav_setpoint_in_.latest(id).vel_x_mps, uav_setpoint_in_.latest(id).vel_y_mps);
        } else {
            world_.command_uav(i, 0.0, 0.0);  // no command this tick: stop
        }
        counters_.dead_nodes += uav_lost(i) ? 1u : 0u;
        if (traces_ != nullptr && phase(tick) == can::code(can::Phase::Coverage)) {
            const Body& b = world_.uavs()[k];
            const can::UavCentroid& c = centroid_in_.latest(id);
            const bool fresh = centroid_in_.has(id) && c.tick_echo == static_cast<std::uint8_t>(tick & 0xFF);
            traces_->uav(t, i, b.x_m, b.y_m, fresh ? c.centroid_x_m : NAN, fresh ? c.centroid_y_m : NAN,
                         fresh ? c.mass_log10 : NAN);
        }
    }
    for (int i = 0; i < scenario_.ugvs; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const auto id = static_cast<std::uint8_t>(i);
        if (settle(ugv_answered_, ugv_missed_, k, "ugv")) {
            world_.command_ugv(i, ugv_setpoint_in_.latest(id).vel_x_mps, ugv_setpoint_in_.latest(id).vel_y_mps);
        } else {
            world_.command_ugv(i, 0.0, 0.0);
        }
        counters_.dead_nodes += ugv_lost(i) ? 1u : 0u;
        if (phase(tick) == can::code(can::Phase::Planning) && ugv_status_in_.has(id)) {
            counters_.slack_sum += ugv_status_in_.latest(id).slack;
            ++counters_.slack_samples;
        }
        if (traces_ != nullptr && expect) {  // the traces end at t_f
            const Body& b = world_.ugvs()[k];
            const can::UgvStatus& s = ugv_status_in_.latest(id);
            const nodes::HandoffTarget& target = ugv_targets_[k];
            traces_->ugv(t, i, b.x_m, b.y_m, target.has, target.x_m, target.y_m, s.slack,
                         s.qp_status, s.flags);
        }
    }
    if (tick % 10 == 0) {
        can::SimStatus st;
        constexpr auto kMissingMax = can::SimStatus::kMissingFramesMax;
        constexpr auto kDeadMax = can::SimStatus::kDeadNodesMax;
        st.missing_frames = static_cast<std::uint16_t>(counters_.missing_frames > kMissingMax ? kMissingMax
                                                                                             : counters_.missing_frames);
        st.dead_nodes = static_cast<std::uint8_t>(counters_.dead_nodes > kDeadMax ? kDeadMax : counters_.dead_nodes);
        send(st, 0, status_tx_);
    }
    world_.advance(scenario_.tick_period_ms / 1000.0);
}

}  // namespace fleet::sim
