#include "nodes/monitor_node.hpp"

#include <cmath>
#include <cstring>

#include "nodes/step_status.hpp"

namespace fleet::nodes {

using core::CodecStatus;
using monitor::LocType;

namespace {

constexpr std::uint32_t kRobustnessEvery = 2;  // ticks (the DBC's 200 ms)
constexpr std::uint32_t kMembersEvery = 5;     // ticks (500 ms)
constexpr std::uint32_t kTargetEvery = 10;     // ticks (MON_Target at most once per second per UGV)
// Handoff targets checked per tick at most: the 20 x* of a handoff arrive in one tick, and
// checking them all in the next one was the monitor's longest step. The rest wait a tick.
constexpr std::uint8_t kTargetChecksPerTick = 4;
// Stream instances the engine's closing evaluates per repeated end SYNC (Engine::finish_step),
// and on the first end, which also takes the last sample (a whole step's work). On the
// Cortex-M4F one instance of closing is about 53 instructions: 3 000 are about 160 000, within
// the monitor's 200 000 per step. The paper's full spec needs about 8 000, so it closes with the
// third repeat (kEndSyncRepeats leaves two for a lost end or verdict); a spec with short
// windows still closes on the first end.
constexpr std::uint32_t kClosingWorkPerEnd = 3000;
constexpr std::uint32_t kClosingWorkFirstEnd = 600;

// Formula f's MON_Robustness / MON_Members go out on the ticks where (tick + f) is a multiple
// of the period: each formula keeps its period, and the frames of one period are spread over
// its ticks instead of all coming in one.
bool due(std::uint32_t tick, std::uint8_t formula, std::uint32_t every) { return (tick + formula) % every == 0; }
constexpr float kNoTargetM = 1.0e4f;           // "no x* yet": phi4's predicate is far below 0 there

// Values beyond a field's range (the robustness' infinities included) are sent as its ends by
// the saturating encoders (DBC FleetSaturate); a NaN is sent as 0, never put on the bus.
float nan_as_zero(float v) { return v == v ? v : 0.0f; }

std::uint8_t verdict_code(monitor::Verdict v, bool unknown) {
    if (unknown) return can::code(can::Verdict::Unknown);
    if (v == monitor::Verdict::Satisfied) return can::code(can::Verdict::Satisfied);
    if (v == monitor::Verdict::Violated) return can::code(can::Verdict::Violated);
    return can::code(can::Verdict::Open);
}

// MON_Advice.Level carries the policy's level as it is.
static_assert(can::code(can::AdviceLevel::Clear) == static_cast<std::uint8_t>(guidance::AdviceLevel::Clear) &&
                  can::code(can::AdviceLevel::Warning) == static_cast<std::uint8_t>(guidance::AdviceLevel::Warning) &&
                  can::code(can::AdviceLevel::Critical) == static_cast<std::uint8_t>(guidance::AdviceLevel::Critical),
              "guidance::AdviceLevel and the DBC's AdviceLevel table differ");
// MON_Target.Reason carries the target check's verdict as it is.
static_assert(can::code(can::TargetReason::InsideObstacle) ==
                      static_cast<std::uint8_t>(guidance::TargetVerdict::InsideObstacle) &&
                  can::code(can::TargetReason::InsideMargin) ==
                      static_cast<std::uint8_t>(guidance::TargetVerdict::InsideMargin) &&
                  can::code(can::TargetReason::MovingTrack) ==
                      static_cast<std::uint8_t>(guidance::TargetVerdict::MovingTrack),
              "guidance::TargetVerdict and the DBC's TargetReason table differ");

}  // namespace

MonitorNode::MonitorNode(const MonitorNodeConfig& config, const monitor::CompiledSpec& spec, hal::CanPort& port,
                         const hal::Clock& cpu_clock, monitor::Cell* cells, std::uint32_t cell_count)
    : config_(config), spec_(spec), port_(port), cpu_clock_(cpu_clock), sync_gate_(config.end_tick), cells_(cells),
      cell_count_(cell_count) {
    // A fleet is at most what the CAN plan has IDs for; the state arrays are that long.
    config_.uavs = config.uavs < can::UavState::kInstances ? config.uavs : can::UavState::kInstances;
    config_.ugvs = config.ugvs < can::UgvState::kInstances ? config.ugvs : can::UgvState::kInstances;
    population_.count[static_cast<std::uint8_t>(LocType::Uav)] = config_.uavs;
    population_.count[static_cast<std::uint8_t>(LocType::Ugv)] = config_.ugvs;
    uav_in_.limit_instances(config_.uavs);
    centroid_in_.limit_instances(config_.uavs);
    handoff_in_.limit_instances(config_.uavs);
    ugv_in_.limit_instances(config_.ugvs);
    config_.signals = config.signals < MonitorNodeConfig::kMaxSignals ? config.signals : MonitorNodeConfig::kMaxSignals;
    config_.obstacles =
        config.obstacles < MonitorNodeConfig::kMaxObstacles ? config.obstacles : MonitorNodeConfig::kMaxObstacles;
    population_.count[static_cast<std::uint8_t>(LocType::Signal)] = config_.signals;
    population_.count[static_cast<std::uint8_t>(LocType::Obstacle)] = config_.obstacles;
    snapshot_.reset(population_);
    // Anchored: rho(phi, 0) only - the spec's robustness, with its bounds as the run goes.
    begin_status_ = engine_.begin(spec_, population_, cells_, cell_count_, monitor::EvalMode::Anchored);
    // The advice formula by name; usable only if its outermost binder ranges over the UGVs.
    for (std::uint8_t f = 0; begin_status_ == monitor::EngineStatus::Ok && f < spec_.formula_count; ++f) {
        if (std::strncmp(spec_.formulas[f].name, config_.advice_formula, monitor::kNameLen) != 0) continue;
        if (spec_.formulas[f].name[0] == '\0') continue;
        advice_formula_ = f;
    }
    for (std::uint8_t o = 0; o < config_.obstacles; ++o) {
        const MonitoredObstacle& g = config_.obstacle[o];
        tracked_[o] = guidance::TrackedObstacle{g.x_m, g.y_m, g.radius_m, g.vel_x_mps, g.vel_y_mps};
    }
}

std::uint32_t MonitorNode::lost_frames() const {
    return sync_in_.total_lost_frames() + uav_in_.total_lost_frames() + ugv_in_.total_lost_frames() +
           centroid_in_.total_lost_frames() + handoff_in_.total_lost_frames();
}

void MonitorNode::on_frame(const hal::CanFrame& f) {
    if (sync_in_.owns(f)) {
        if (sync_gate_.offer(sync_in_, f, rejects_)) on_sync(sync_in_.latest(0));
    } else if (uav_in_.owns(f)) {
        std::uint8_t i = 0;
        if (uav_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavState& m = uav_in_.latest(i);
        uav_hist_[i].put(m.tick_echo, PlanePoint{m.pos_x_m, m.pos_y_m});
    } else if (ugv_in_.owns(f)) {
        std::uint8_t i = 0;
        if (ugv_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UgvState& m = ugv_in_.latest(i);
        ugv_hist_[i].put(m.tick_echo, PlanePoint{m.pos_x_m, m.pos_y_m});
    } else if (centroid_in_.owns(f)) {
        std::uint8_t i = 0;
        if (centroid_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavCentroid& m = centroid_in_.latest(i);
        cen_hist_[i].put(m.tick_echo, PlanePoint{m.centroid_x_m, m.centroid_y_m});
    } else if (handoff_in_.owns(f)) {
        std::uint8_t i = 0;
        if (handoff_in_.offer(f, rejects_, i) != CodecStatus::Ok) return;
        const can::UavHandoff& h = handoff_in_.latest(i);
        // A repeated handoff (same x*) keeps the correction; a new x* is checked afresh.
        if (h.ugv_index < config_.ugvs && targets_[h.ugv_index].take_handoff(h.target_x_m, h.target_y_m)) {
            target_safe_[h.ugv_index] = false;
        }
    }
    // Everything else (setpoints, statuses, advice) is not part of the formulas.
}

void MonitorNode::on_sync(const can::SimSync& sync) {
    const hal::TimeNs start = cpu_clock_.now_ns();
    tick_ = sync.tick;
    tick_period_s_ = static_cast<float>(sync.tick_period_ms) * 1e-3f;
    // One sample per tick, also for ticks whose SYNC this node lost (their values come from the
    // tick-tagged histories), so the engine's sample index stays the mission's tick.
    // The last sample is the last planning tick's, also when the SYNC that ends the mission is a
    // repetition (the time master repeats it until it has every verdict, docs/design.md §6).
    const bool ended = sync.phase == can::code(can::Phase::Ended);
    const std::uint32_t samples_end =
        ended && config_.end_tick != 0 && config_.end_tick < sync.tick ? config_.end_tick : sync.tick;
    for (std::uint32_t t = states_tick_; has_states_ && !sampling_ended_ && t < samples_end; ++t) take_sample(t);
    if (ended) {
        sampling_ended_ = true;
        if (!finished_) {
            // Finishing the engine (its truncated windows, 200 closing ticks for phi4_stay) is
            // spread over the end and its repeats, kClosingWorkPerEnd stream instances each;
            // the last repeat, or an end whose repeat cannot be told, closes all that is left.
            const bool last_end = config_.end_tick == 0 || sync.tick >= config_.end_tick + kEndSyncRepeats;
            const bool first_end = sync.tick <= config_.end_tick;
            bool done = false;
            engine_.finish_step(last_end    ? monitor::Engine::kUnlimitedWork
                                : first_end ? kClosingWorkFirstEnd
                                            : kClosingWorkPerEnd,
                                done);
            finished_ = done;
        }
        if (finished_) publish_verdicts();  // again on a repeated end: a lost verdict is sent once more
    } else if (!sampling_ended_) {
        has_states_ = true;
        states_tick_ = sync.tick;
        phase_ = sync.phase;
        if (sync.phase == can::code(can::Phase::Planning)) {
            guide(sync.tick);
            if (config_.correct_targets) check_targets(sync.tick);
        }
        if (counters_.samples > 0) {
            publish_robustness(sync.tick);
            publish_members(sync.tick);
        }
    }
    step_stats_.record(start, cpu_clock_.now_ns(), start + static_cast<hal::TimeNs>(sync.tick_period_ms) * hal::kNsPerMs);
    can::MonStatus st;  // last frame of the tick (docs/design.md §6)
    fill_step_status(st, step_stats_, rejects_);
    send(st, status_tx_);
}

void MonitorNode::take_sample(std::uint32_t k) {
    const auto echo = static_cast<std::uint8_t>(k & 0xFFu);
    const bool coverage = phase_ == can::code(can::Phase::Coverage);  // the phase tick k belonged to
    bool trustworthy = true;
    const auto age_ok = [&](std::uint8_t age, std::uint8_t hold = kHoldTicks) {
        if (age != 0) ++counters_.stale_values;
        return age <= hold;
    };
    // A value missing for tick k is held from an earlier tick (kHoldTicks, kCentroidHoldTicks).
    const auto take = [&](const EchoHistory<kHistoryDepth>& h, float& x, float& y, std::uint8_t& age) {
        const PlanePoint* p = h.find(echo);
        if (p != nullptr) {
            x = p->x_m;
            y = p->y_m;
            age = 0;
        } else {
            age = static_cast<std::uint8_t>(age < 255 ? age + 1 : 255);
        }
        return p != nullptr;
    };
    for (std::uint8_t i = 0; i < config_.uavs && i < can::UavState::kInstances; ++i) {
        take(uav_hist_[i], uav_x_[i], uav_y_[i], uav_age_[i]);
        trustworthy = age_ok(uav_age_[i]) && trustworthy;
        if (coverage) {  // centroids matter for phi2 over [0, t_c] only
            take(cen_hist_[i], cen_x_[i], cen_y_[i], cen_age_[i]);
            trustworthy = age_ok(cen_age_[i], kCentroidHoldTicks) && trustworthy;
        }
        snapshot_.set({LocType::Uav, i}, monitor::Location{uav_x_[i], uav_y_[i], cen_x_[i], cen_y_[i]});
    }
    for (std::uint8_t i = 0; i < config_.ugvs && i < can::UgvState::kInstances; ++i) {
        take(ugv_hist_[i], ugv_x_[i], ugv_y_[i], ugv_age_[i]);
        trustworthy = age_ok(ugv_age_[i]) && trustworthy;
        // phi4 needs the handoff's x*. The UAVs repeat it every second; until it is here the
        // sample carries a target far away (phi4's F cannot pick a fake "reached" from it), and
        // only beyond kTargetWaitTicks into planning is the sample untrustworthy.
        const HandoffTarget& target = targets_[i];
        if (!coverage && !target.has) {
            if (planning_samples_ > kTargetWaitTicks) trustworthy = false;
        }
        const float tx = target.has ? target.x_m : kNoTargetM, ty = target.has ? target.y_m : kNoTargetM;
        snapshot_.set({LocType::Ugv, i}, monitor::Location{ugv_x_[i], ugv_y_[i], tx, ty});
    }
    if (!coverage) ++planning_samples_;
    const float t_s = static_cast<float>(k) * tick_period_s_;
    for (std::uint8_t s = 0; s < config_.signals; ++s) {
        const MonitoredSignal& g = config_.signal[s];
        snapshot_.set({LocType::Signal, s}, monitor::Location{g.x_m, g.y_m, g.sigma_m, 0.0f});
    }
    for (std::uint8_t o = 0; o < config_.obstacles; ++o) {
        const MonitoredObstacle& g = config_.obstacle[o];
        snapshot_.set({LocType::Obstacle, o},
                      monitor::Location{g.x_m + g.vel_x_mps * t_s, g.y_m + g.vel_y_mps * t_s, g.radius_m, 0.0f});
    }
    if (!trustworthy && !unknown_) {
        unknown_ = true;
        counters_.unknown_since = k == 0 ? 1u : k;
    }
    if (engine_.step(snapshot_) != monitor::EngineStatus::Ok) ++counters_.engine_rejects;
    ++counters_.samples;
}

void MonitorNode::publish_verdicts() {
    for (std::uint8_t f = 0; f < engine_.formula_count(); ++f) {
        const monitor::FormulaReport& r = engine_.report(f);
        can::MonVerdict v;
        v.formula = f;
        v.agent = can::MonVerdict::kAgentAggregate;  // the engine does not single out an agent
        v.robustness_m = nan_as_zero(r.rho0_final ? r.rho0 : r.bounds.lo);
        v.decided_at_s = static_cast<float>(r.decided_at) * tick_period_s_;
        v.verdict = verdict_code(r.verdict, unknown_ || r.undefined);
        send(v, verdict_tx_);
    }
}

void MonitorNode::publish_robustness(std::uint32_t tick) {
    for (std::uint8_t f = 0; f < engine_.formula_count() && f < can::MonRobustness::kInstances; ++f) {
        if (!due(tick, f, kRobustnessEvery)) continue;
        const monitor::FormulaReport& r = engine_.report(f);
        can::MonRobustness m;
        m.rob_lower_m = nan_as_zero(r.rho0_final ? r.rho0 : r.bounds.lo);
        m.rob_upper_m = nan_as_zero(r.rho0_final ? r.rho0 : r.bounds.hi);
        m.verdict = verdict_code(r.verdict, unknown_ || r.undefined);
        send(m, robustness_tx_[f], f);
    }
}

void MonitorNode::guide(std::uint32_t tick) {
    (void)tick;
    if (!advice_formula_ok()) return;
    const monitor::MemberReport mr = engine_.members(advice_formula_, member_values_, monitor::kMaxSlots);
    if (!mr.available) return;  // before the formula's window: nothing to say yet
    for (monitor::SlotIndex s = 0; s < mr.count && s < monitor::kMaxSlots; ++s) {
        const monitor::LocRef who = engine_.member_location(advice_formula_, s);
        if (who.type != LocType::Ugv || who.index >= config_.ugvs || who.index >= kUgvs) continue;
        const std::uint8_t b = static_cast<std::uint8_t>(who.index);
        // The value the engine has for this UGV (its lower bound when not final).
        const float rho = member_values_[s].lo;
        const guidance::Advice a = policy_[b].step(rho, config_.advice);
        can::MonAdvice m;
        m.rho_m = nan_as_zero(a.rho_m);
        m.rho_rate_mps = nan_as_zero(a.rate_mps);
        const bool advise = config_.monitored && a.level != guidance::AdviceLevel::Clear;
        m.margin_add_m = config_.monitored ? nan_as_zero(a.margin_add_m) : 0.0f;
        m.gamma_scale = config_.monitored ? nan_as_zero(a.gamma_scale) : can::MonAdvice::kGammaScaleNone;
        m.level = config_.monitored ? static_cast<std::uint8_t>(a.level) : can::code(can::AdviceLevel::Clear);
        if (send(m, advice_tx_[b], b) && advise) ++counters_.advice_sent;
    }
}

void MonitorNode::check_targets(std::uint32_t tick) {
    // phi3's predicate with clearance at every target, along the obstacles' tracks to t_f.
    const float t_s = static_cast<float>(tick) * tick_period_s_;
    const float margin = config_.advice.base_margin_m + (config_.monitored ? config_.advice.margin_max_m : 0.0f);
    bool zones_built = false;  // once per tick, and only when a target is checked
    std::uint8_t checked = 0;
    const std::uint8_t ugvs = config_.ugvs < kUgvs ? config_.ugvs : kUgvs;
    // Round robin from where the last tick stopped, so that no target waits behind the others.
    const std::uint8_t first = check_cursor_ < ugvs ? check_cursor_ : 0;
    for (std::uint8_t n = 0; n < ugvs && checked < kTargetChecksPerTick; ++n) {
        const std::uint8_t b = static_cast<std::uint8_t>((first + n) % ugvs);
        HandoffTarget& target = targets_[b];
        if (!target.has || target_safe_[b]) continue;
        if (target.corrected && tick - target_sent_tick_[b] < kTargetEvery) continue;
        ++checked;
        check_cursor_ = static_cast<std::uint8_t>((b + 1u) % ugvs);
        if (target.corrected) {  // repeated once per second, so a lost frame costs a UGV at most 1 s
            can::MonTarget m;
            m.target_x_m = target.x_m;
            m.target_y_m = target.y_m;
            m.reason = last_reason_[b];
            if (send(m, target_tx_[b], b)) target_sent_tick_[b] = tick;
        }
        if (!zones_built) {
            guidance::build_clearance_zones(tracked_, config_.obstacles, t_s, config_.t_f_s,
                                            margin + config_.target_clearance_m, zones_);
            zones_built = true;
        }
        const guidance::TargetCheck c = guidance::check_target(target.x_m, target.y_m, zones_, config_.reach_epsilon_m);
        if (c.verdict == guidance::TargetVerdict::Safe) {
            target_safe_[b] = !target.corrected;  // a correction is repeated once per second: keep checking it
            continue;
        }
        if (!c.corrected) {
            ++counters_.targets_uncorrectable;
            continue;
        }
        can::MonTarget m;
        m.target_x_m = c.x_m;
        m.target_y_m = c.y_m;
        m.reason = static_cast<std::uint8_t>(c.verdict);
        if (!send(m, target_tx_[b], b)) continue;  // out of the CAN range: not sent, counted by tx_
        last_reason_[b] = m.reason;
        target.correct(c.x_m, c.y_m);
        target_sent_tick_[b] = tick;
        ++counters_.targets_corrected;
    }
}

void MonitorNode::publish_members(std::uint32_t tick) {
    // Up to three member values per formula, continuing where the last frame stopped.
    for (std::uint8_t f = 0; f < engine_.formula_count() && f < can::MonMembers::kInstances; ++f) {
        if (!due(tick, f, kMembersEvery)) continue;
        const monitor::MemberReport mr = engine_.members(f, member_values_, monitor::kMaxSlots);
        if (!mr.available || mr.count == 0) continue;
        monitor::SlotIndex first = member_cursor_[f] < mr.count ? member_cursor_[f] : 0;
        if (first > can::MonMembers::kFirstMemberMax) first = 0;  // members beyond the field's range are not published
        can::MonMembers m;
        m.first_member = first;
        m.exact = mr.exact ? 1u : 0u;  // 2-bit field, 0..1
        float v[3] = {0.0f, 0.0f, 0.0f};
        std::uint8_t n = 0;
        for (; n < 3 && first + n < mr.count && first + n < monitor::kMaxSlots; ++n) {
            v[n] = nan_as_zero(member_values_[first + n].lo);
        }
        m.count = n;
        m.value0_m = v[0];
        m.value1_m = v[1];
        m.value2_m = v[2];
        member_cursor_[f] = static_cast<monitor::SlotIndex>(
            first + n < mr.count && first + n <= can::MonMembers::kFirstMemberMax ? first + n : 0);
        send(m, members_tx_[f], f);
    }
}

}  // namespace fleet::nodes
