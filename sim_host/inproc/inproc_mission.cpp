#include "inproc/inproc_mission.hpp"

#include <algorithm>
#include <chrono>

#include "apps/node_params.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario_summary.hpp"

namespace fleet::sim {

namespace {
constexpr hal::TimeNs kStageNs = 1000;  // lets each stage's frames be delivered before the next

/// Median of back-to-back readings of `clock` (running), ns: the overhead one timed interval carries.
double clock_read_ns(ThreadCpuClock& clock) {
    constexpr int kPairs = 101;
    hal::TimeNs d[kPairs];
    clock.set_running(true);
    for (hal::TimeNs& x : d) {
        const hal::TimeNs a = clock.now_ns();
        x = clock.now_ns() - a;
    }
    clock.set_running(false);
    std::nth_element(d, d + kPairs / 2, d + kPairs);
    return static_cast<double>(d[kPairs / 2]);
}
}

InProcessMission::InProcessMission(const Scenario& scenario, const InProcessOptions& options)
    : scenario_(scenario), options_(options) {
    if (options.real_cpu_clock) {
        // The planning layer (UGVs, monitor) on thread CPU time, as Table 2's timing row wants;
        // the UAVs, which no table times, on the monotonic clock: a CPU-time read is a system
        // call (~2 us on this VM) and 20 UAVs would double the cost of a timed run.
        uav_clock_ = &posix_clock_;
        cpu_clock_ = &thread_cpu_clock_;
    }
    hal::loopback::LoopbackBusConfig cfg;
    cfg.pending_capacity = 4096;
    cfg.tx_queue_limit = 4096;
    cfg.rx_fifo_capacity = 1024;
    cfg.faults = options.faults;
    bus_ = std::make_unique<hal::loopback::LoopbackBus>(clock_, cfg);
    sim_port_ = std::make_unique<hal::loopback::LoopbackPort>(*bus_);
    sim_node_port_ = &node_port(*sim_port_);
    intruder_port_ = std::make_unique<hal::loopback::LoopbackPort>(*bus_);
    const hal::CanFilter deaf{0x1FFFFFFFu, 0x1FFFFFFFu, true};  // hears nothing: it only sends
    intruder_port_->set_filters(&deaf, 1);
    if (options.bus_tap != nullptr) tap_port_ = std::make_unique<hal::loopback::LoopbackPort>(*bus_);
    for (int i = 0; i < scenario.uavs; ++i) {
        uav_ports_.push_back(std::make_unique<hal::loopback::LoopbackPort>(*bus_));
        hal::CanFilter f[nodes::UavNode<100>::kFilterCount];
        nodes::UavNode<100>::acceptance_filters(static_cast<std::uint8_t>(i), f);
        uav_node_ports_.push_back(&node_port(*uav_ports_.back()));
        uav_node_ports_.back()->set_filters(f, nodes::UavNode<100>::kFilterCount);
        uavs_.push_back(std::make_unique<nodes::UavNode<100>>(uav_config(scenario, i), *uav_node_ports_.back(), *uav_clock_));
    }
    for (int i = 0; i < scenario.ugvs; ++i) {
        ugv_ports_.push_back(std::make_unique<hal::loopback::LoopbackPort>(*bus_));
        hal::CanFilter f[nodes::UgvNode::kFilterCount];
        nodes::UgvNode::acceptance_filters(static_cast<std::uint8_t>(i), f);
        ugv_node_ports_.push_back(&node_port(*ugv_ports_.back()));
        ugv_node_ports_.back()->set_filters(f, nodes::UgvNode::kFilterCount);
        ugvs_.push_back(std::make_unique<nodes::UgvNode>(ugv_config(scenario, i), *ugv_node_ports_.back(), *cpu_clock_));
    }
    ugv_steps_seen_.assign(ugvs_.size(), 0);
}

InProcessMission::~InProcessMission() = default;

hal::CanPort& InProcessMission::node_port(hal::loopback::LoopbackPort& raw) {
    if (!options_.secoc) return raw;
    secoc_ports_.push_back(std::make_unique<secoc::SecOcPort>(raw, options_.secoc_key));
    return *secoc_ports_.back();
}

void InProcessMission::deliver_to_nodes(int tick) {
    hal::CanFrame f;
    for (std::size_t i = 0; i < uavs_.size(); ++i) {
        const bool restarted = options_.restart_uav_at_tick > options_.kill_uav_at_tick &&
                               tick >= options_.restart_uav_at_tick;
        const bool killed = options_.kill_uav_at_tick >= 0 && tick >= options_.kill_uav_at_tick && !restarted &&
                            static_cast<int>(i) == options_.kill_uav;
        if (restarted && tick == options_.restart_uav_at_tick && static_cast<int>(i) == options_.kill_uav) {
            uavs_[i] = std::make_unique<nodes::UavNode<100>>(uav_config(scenario_, static_cast<int>(i)), *uav_node_ports_[i],
                                                             *uav_clock_);  // a fresh process: nothing remembered
        }
        while (uav_node_ports_[i]->receive(f) == hal::CanStatus::Ok) {
            if (!killed) uavs_[i]->on_frame(f);
        }
    }
    for (std::size_t i = 0; i < ugvs_.size(); ++i) {
        while (ugv_node_ports_[i]->receive(f) == hal::CanStatus::Ok) ugvs_[i]->on_frame(f);
    }
    if (monitor_) {
        clock_.advance_by(kStageNs);  // the monitor hears this tick's centroids before its next SYNC
        while (monitor_node_port_->receive(f) == hal::CanStatus::Ok) monitor_->on_frame(f);
    }
}

void InProcessMission::collect_tick(int tick) {
    // Read from the node objects, not from their CAN frames: nothing here touches the bus,
    // so the frames are the same whether or not anyone collects.
    const bool planning = core_->phase(tick) == 1;  // t in [t_c, t_f]: the planning layer's ticks
    double tick_ns = 0;
    bool stepped = false;
    for (std::size_t i = 0; i < ugvs_.size(); ++i) {
        const core::StepStats& st = ugvs_[i]->step_stats();
        if (st.count() == ugv_steps_seen_[i]) continue;  // no step this tick
        ugv_steps_seen_[i] = st.count();
        if (!planning) continue;
        stepped = true;
        const double slack = ugvs_[i]->last_output().slack;
        slack_sum_ += slack;
        ++slack_steps_;
        slack_max_ = std::max(slack_max_, slack);
        if (slack > kSlackActive) {
            slack_active_sum_ += slack;
            ++slack_active_steps_;
        }
        tick_ns += static_cast<double>(st.last_ns());
        ugv_plan_ns_sum_ += static_cast<double>(st.last_ns());
        ++ugv_plan_steps_;
    }
    if (monitor_ && monitor_->step_stats().count() != monitor_steps_seen_) {
        monitor_steps_seen_ = monitor_->step_stats().count();
        if (planning) {
            stepped = true;
            tick_ns += static_cast<double>(monitor_->step_stats().last_ns());
            monitor_plan_ns_sum_ += static_cast<double>(monitor_->step_stats().last_ns());
        }
    }
    if (!stepped) return;
    ++plan_ticks_;
    plan_tick_ns_sum_ += tick_ns;
    plan_tick_ns_max_ = std::max(plan_tick_ns_max_, tick_ns);
}

bool InProcessMission::run(MissionResult& result, std::string& error) {
    if (!options_.out_dir.empty()) {
        traces_ = std::make_unique<TraceWriter>();
        if (!traces_->open(options_.out_dir, error)) return false;
        if (options_.bus_log) {
            bus_log_ = std::make_unique<BusLog>();
            if (!bus_log_->open(options_.out_dir, error)) return false;
        }
        if (!write_scenario_summary(scenario_, options_.out_dir, error)) return false;
    }
    core_ = std::make_unique<SimCore>(scenario_, *sim_node_port_, traces_.get(), bus_log_.get());
    if (!options_.spec_path.empty()) {
        spec_ = std::make_unique<monitor::CompiledSpec>();
        if (!load_mission_spec(options_.spec_path, scenario_, *spec_, formula_names_, error)) return false;
        monitor_port_ = std::make_unique<hal::loopback::LoopbackPort>(*bus_);
        monitor_node_port_ = &node_port(*monitor_port_);
        hal::CanFilter mf[nodes::MonitorNode::kFilterCount];
        nodes::MonitorNode::acceptance_filters(mf);
        monitor_node_port_->set_filters(mf, nodes::MonitorNode::kFilterCount);
        monitor_cells_.assign(nodes::MonitorNode::kHostCells, monitor::Cell{});
        monitor_ = std::make_unique<nodes::MonitorNode>(monitor_config(scenario_), *spec_, *monitor_node_port_, *cpu_clock_,
                                                        monitor_cells_.data(), nodes::MonitorNode::kHostCells);
        if (monitor_->begin_status() != monitor::EngineStatus::Ok) {
            error = "monitor: the engine refused the spec (status " +
                    std::to_string(static_cast<int>(monitor_->begin_status())) + ", needs " +
                    std::to_string(monitor_->engine().cells_required()) + " cells)";
            return false;
        }
        core_->expect_monitor(formula_names_);
    }
    const auto wall0 = std::chrono::steady_clock::now();
    const int ticks = core_->ticks_total();
    hal::CanFrame f;
    for (int tick = 0; tick < ticks; ++tick) {
        clock_.advance_to(static_cast<hal::TimeNs>(tick) * static_cast<hal::TimeNs>(scenario_.tick_period_ms) *
                          hal::kNsPerMs);
        core_->send_inputs(tick);
        clock_.advance_by(kStageNs);
        bus_->process();
        core_->send_sync(tick);
        for (const auto& [at, frame] : options_.inject) {
            if (at == tick) intruder_port_->send(frame);
        }
        clock_.advance_by(kStageNs);
        thread_cpu_clock_.set_running(core_->phase(tick) == 1);  // only planning ticks are timed
        deliver_to_nodes(tick);
        collect_tick(tick);
        clock_.advance_by(kStageNs);
        while (sim_node_port_->receive(f) == hal::CanStatus::Ok) core_->on_frame(f, clock_.now_ns());
        core_->finish_tick(tick);
        if (tap_port_) {
            while (tap_port_->receive(f) == hal::CanStatus::Ok) options_.bus_tap->push_back({tick, f});
        }
    }
    clock_.advance_by(kStageNs);
    thread_cpu_clock_.set_running(false);
    deliver_to_nodes(ticks);  // the nodes' answers to the final SYNC
    collect_tick(ticks);
    while (sim_node_port_->receive(f) == hal::CanStatus::Ok) core_->on_frame(f, clock_.now_ns());
    for (int r = 1; r <= SimCore::kEndRepeats && !core_->end_reported(); ++r) {  // a lost end or verdict
        clock_.advance_by(kStageNs);
        core_->send_sync(ticks - 1 + r);
        clock_.advance_by(kStageNs);
        deliver_to_nodes(ticks + r);
        clock_.advance_by(kStageNs);
        while (sim_node_port_->receive(f) == hal::CanStatus::Ok) core_->on_frame(f, clock_.now_ns());
    }
    if (!core_->end_reported()) core_->report_interrupted();  // verdicts lost every time: "unknown" rows
    if (traces_) traces_->flush();
    result.sim = core_->counters();
    result.bus = bus_->stats();
    const auto add_rejects = [&result](const core::RejectCounters& r) {
        result.rejected_bad_crc += r.count(core::CodecStatus::BadCrc);
        result.rejected_sequence += r.count(core::CodecStatus::Repeated) + r.count(core::CodecStatus::Skipped);
    };
    for (const auto& n : uavs_) add_rejects(n->rejects());
    for (const auto& n : ugvs_) add_rejects(n->rejects());
    if (monitor_) add_rejects(monitor_->rejects());
    add_rejects(core_->rejects());
    const auto receiver = [&result](std::string name, const hal::loopback::LoopbackPort& port,
                                    const core::RejectCounters& r, std::int64_t counted_lost) {
        result.receivers.push_back({std::move(name), port.faults_received(), port.sequence_gaps(),
                                    r.count(core::CodecStatus::BadCrc), counted_lost});
    };
    for (std::size_t i = 0; i < uavs_.size(); ++i)
        receiver("uav " + std::to_string(i), *uav_ports_[i], uavs_[i]->rejects(), uavs_[i]->lost_frames());
    for (std::size_t i = 0; i < ugvs_.size(); ++i)
        receiver("ugv " + std::to_string(i), *ugv_ports_[i], ugvs_[i]->rejects(), ugvs_[i]->lost_frames());
    if (monitor_) receiver("monitor", *monitor_port_, monitor_->rejects(), monitor_->lost_frames());
    receiver("sim", *sim_port_, core_->rejects(), -1);
    for (const ReceiverFaults& rf : result.receivers) {
        if (rf.counted_lost < 0) continue;  // the simulator: no alive-counter count of its own
        result.gaps_revealed += rf.gaps.revealed;
        result.gaps_unrevealable += rf.gaps.head + rf.gaps.tail + rf.gaps.wrapped;
        result.counted_lost += static_cast<std::uint64_t>(rf.counted_lost);
    }
    for (const auto& p : secoc_ports_) {
        const secoc::SecOcCounters& c = p->secoc_counters();
        result.secoc.tx_protected += c.tx_protected;
        result.secoc.tx_auth_failed += c.tx_auth_failed;
        result.secoc.rx_authentic += c.rx_authentic;
        result.secoc.rx_passed += c.rx_passed;
        result.secoc.rejected_unauthenticated += c.rejected_unauthenticated;
        result.secoc.rejected_orphan_auth += c.rejected_orphan_auth;
        result.secoc.rejected_bad_mac += c.rejected_bad_mac;
        result.secoc.rejected_stale += c.rejected_stale;
        result.secoc.rejected_duplicate += c.rejected_duplicate;
        result.secoc.rejected_malformed += c.rejected_malformed;
    }
    double sum = 0;
    std::uint64_t n = 0;
    for (const auto& u : ugvs_) {
        sum += static_cast<double>(u->step_stats().mean_ns()) * u->step_stats().count();
        n += u->step_stats().count();
    }
    result.ugv_step_mean_ns = n ? sum / static_cast<double>(n) : 0;
    sum = 0;
    n = 0;
    for (const auto& u : uavs_) {
        sum += static_cast<double>(u->step_stats().mean_ns()) * u->step_stats().count();
        n += u->step_stats().count();
    }
    result.uav_step_mean_ns = n ? sum / static_cast<double>(n) : 0;
    if (monitor_) {
        result.monitor_step_mean_ns = monitor_->step_stats().mean_ns();
        result.monitor_samples = monitor_->counters().samples;
        const bool unknown = monitor_->counters().unknown_since != 0;
        for (std::uint8_t k = 0; k < monitor_->engine().formula_count(); ++k) {
            const monitor::FormulaReport& r = monitor_->engine().report(k);
            FormulaOutcome o;
            o.name = formula_names_[k];
            o.robustness = r.rho0_final ? r.rho0 : r.bounds.lo;
            o.satisfied = !unknown && r.verdict == monitor::Verdict::Satisfied;
            o.unknown = unknown;
            result.formulas.push_back(o);
        }
    }
    result.slack_steps = slack_steps_;
    result.slack_active_steps = slack_active_steps_;
    result.slack_mean = slack_steps_ ? slack_sum_ / static_cast<double>(slack_steps_) : 0.0;
    result.slack_active_mean = slack_active_steps_ ? slack_active_sum_ / static_cast<double>(slack_active_steps_) : NAN;
    result.slack_active_fraction =
        slack_steps_ ? static_cast<double>(slack_active_steps_) / static_cast<double>(slack_steps_) : 0.0;
    result.slack_max = slack_max_;
    constexpr double kMsPerNs = 1e-6;
    result.cpu_timed = options_.real_cpu_clock;
    result.plan_ticks = plan_ticks_;
    result.plan_tick_cpu_mean_ms = plan_ticks_ ? plan_tick_ns_sum_ / plan_ticks_ * kMsPerNs : 0.0;
    result.plan_tick_cpu_max_ms = plan_tick_ns_max_ * kMsPerNs;
    result.ugv_plan_step_cpu_mean_ms =
        ugv_plan_steps_ ? ugv_plan_ns_sum_ / static_cast<double>(ugv_plan_steps_) * kMsPerNs : 0.0;
    result.monitor_plan_tick_cpu_mean_ms = plan_ticks_ ? monitor_plan_ns_sum_ / plan_ticks_ * kMsPerNs : 0.0;
    if (options_.real_cpu_clock) result.cpu_clock_read_ms = clock_read_ns(thread_cpu_clock_) * kMsPerNs;
    result.true_min_clearance_m = core_->true_min_clearance_m();
    result.ticks = ticks;
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return true;
}

}  // namespace fleet::sim
