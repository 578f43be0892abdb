#pragma once
// The whole mission in one process over the loopback bus: the same simulator core and
// the same firmware nodes as the multi-process run over vcan, driven in lockstep by one
// loop (deterministic; used by the Monte Carlo runs and the determinism test).
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "inproc/thread_cpu_clock.hpp"
#include "lockstep/sim_core.hpp"
#include "monitor/compiled_spec.hpp"
#include "nodes/monitor_node.hpp"
#include "nodes/uav_node.hpp"
#include "nodes/ugv_node.hpp"
#include "scenario/scenario.hpp"
#include "secoc/secoc_port.hpp"

namespace fleet::sim {

struct InProcessOptions {
    std::string out_dir;        ///< traces, bus log and scenario.json; empty: write nothing
    bool bus_log = true;
    int kill_uav_at_tick = -1;  ///< fault injection: that UAV node stops answering (index kill_uav)
    int kill_uav = 0;
    /// ... and from this tick on (> kill_uav_at_tick) a freshly started node takes its place and
    /// rejoins (-1: it stays dead).
    int restart_uav_at_tick = -1;
    /// Fault injection: frames another sender puts on the bus at a tick (after its SYNC), e.g.
    /// a replayed or forged frame. Their effect is what the reliability tests check.
    std::vector<std::pair<int, hal::CanFrame>> inject;
    /// Fault injection on every delivery of the loopback bus (seeded: runs stay deterministic).
    hal::loopback::LoopbackFaults faults;
    std::string spec_path = std::string(FLEET_SOURCE_DIR) + "/specs/phi.sastl";  ///< empty: no monitor
    /// Time the nodes' steps (Monte Carlo timing): UGV and monitor nodes with the thread's CPU
    /// clock (ThreadCpuClock), UAV nodes with CLOCK_MONOTONIC. Off by default: step times go
    /// into status frames, and lockstep runs must stay bit-identical.
    bool real_cpu_clock = false;
    /// SecOC (firmware/secoc): every node's and the simulator's port behind a SecOcPort under
    /// this key. The intruder port stays outside: it has no key.
    bool secoc = false;
    core::SecOcKey secoc_key{};
    /// When set: every frame on the bus (authenticators too) with the tick it was sent in, as a
    /// listen-only port hears it (a recording an attacker could make; nothing else changes).
    std::vector<std::pair<int, hal::CanFrame>>* bus_tap = nullptr;
};

struct FormulaOutcome {
    std::string name;
    double robustness = 0;
    bool satisfied = false;
    bool unknown = false;
};

/// A planner slack above this counts as "active": the QP relaxed its CBF row (eq. 22).
constexpr double kSlackActive = 1e-6;

/// One receiver's faults against what it noticed, when the receiver decodes all it accepts: each
/// corrupted delivery is one bad-CRC reject (a single flipped bit always fails CRC-8), and each
/// missing delivery an intact frame came after is one frame its alive counters count lost.
struct ReceiverFaults {
    std::string receiver;                   ///< "uav 0", "ugv 3", "monitor", "sim"
    hal::loopback::FaultCounts injected;    ///< into its port's deliveries (corrupted: copies count)
    hal::loopback::SequenceGapCounts gaps;  ///< the same faults as the gaps they left per ID
    std::uint32_t rejected_bad_crc = 0;
    std::int64_t counted_lost = -1;         ///< the node's alive-counter count; -1 for the simulator
};

struct MissionResult {
    SimCounters sim;
    hal::loopback::LoopbackBus::Stats bus;  ///< incl. the faults injected
    std::uint64_t rejected_bad_crc = 0;     ///< frames every node and the simulator refused as corrupted
    std::uint64_t rejected_sequence = 0;    ///< ... as repeated or skipped alive counters (loss, duplicates)
    std::vector<ReceiverFaults> receivers;  ///< per port: the UAVs, the UGVs, the monitor, the simulator
    /// Over the firmware nodes (receivers without the simulator): gaps the injected faults left
    /// that an intact frame revealed, those none could (head, tail, 15+ in a row), and what the
    /// nodes' alive counters counted lost. Exact accounting: counted_lost == gaps_revealed.
    std::uint64_t gaps_revealed = 0, gaps_unrevealable = 0, counted_lost = 0;
    /// SecOC, summed over every port (zero when off): what was authenticated and what dropped.
    secoc::SecOcCounters secoc;
    double wall_s = 0;
    int ticks = 0;
    std::vector<FormulaOutcome> formulas;  ///< the monitor's final report
    std::uint32_t monitor_samples = 0;     ///< samples the monitor's engine took (one per tick up to t_f)
    /// Node steps, mean over nodes and every step (all phases; with real_cpu_clock the UGVs and
    /// the monitor are timed on planning ticks only, their other steps count as 0).
    double ugv_step_mean_ns = 0;
    double uav_step_mean_ns = 0;
    double monitor_step_mean_ns = 0;

    // Slack delta of eq. (22), read from each planner's float output (UGV_Status.Slack is
    // 0.001-quantised and capped at 4.095): one sample per UGV per planning tick, t in [t_c, t_f].
    std::uint64_t slack_steps = 0;         ///< UGV planning steps sampled
    std::uint64_t slack_active_steps = 0;  ///< of them with delta > kSlackActive
    double slack_mean = 0;                 ///< over every UGV planning step
    double slack_active_mean = NAN;        ///< over the active steps; NAN if none
    double slack_active_fraction = 0;      ///< slack_active_steps / slack_steps
    double slack_max = 0;

    // Planning-layer CPU time per planning tick = every UGV node's step of the tick + the
    // monitor node's tick (thread CPU time; 0 unless InProcessOptions::real_cpu_clock).
    bool cpu_timed = false;
    int plan_ticks = 0;                   ///< planning ticks timed
    double plan_tick_cpu_mean_ms = 0;     ///< mean over planning ticks
    double plan_tick_cpu_max_ms = 0;      ///< worst planning tick
    double ugv_plan_step_cpu_mean_ms = 0;  ///< one UGV node's planning step, mean over UGVs and ticks
    double monitor_plan_tick_cpu_mean_ms = 0;  ///< the monitor node's tick, mean over planning ticks
    /// What one timed interval costs the clock itself: median of back-to-back reads, ms (a
    /// CPU-time read is a system call; every step time above includes about this much).
    double cpu_clock_read_ms = 0;

    /// Ground-truth phi3 from the simulator's world (SimCore::true_min_clearance_m): min over
    /// the planning ticks, UGVs and obstacles of |x^b - x^o| - r_o, metres; +inf without obstacles.
    double true_min_clearance_m = NAN;
};

class InProcessMission {
public:
    InProcessMission(const Scenario& scenario, const InProcessOptions& options);
    ~InProcessMission();
    InProcessMission(const InProcessMission&) = delete;
    InProcessMission& operator=(const InProcessMission&) = delete;

    /// Runs every tick to the end; false with `error` if the spec does not load or an output
    /// could not be written.
    bool run(MissionResult& result, std::string& error);

private:
    /// The port a node (or the simulator) uses: raw, or behind SecOC when options.secoc.
    hal::CanPort& node_port(hal::loopback::LoopbackPort& raw);
    void deliver_to_nodes(int tick);
    /// After the nodes have answered SYNC(tick): the tick's planner slacks and step times.
    void collect_tick(int tick);

    Scenario scenario_;
    InProcessOptions options_;
    hal::loopback::SimClock clock_;
    hal::loopback::SimClock fixed_clock_;  // default node "CPU clock": constant, so frames stay identical
    const hal::Clock* cpu_clock_ = &fixed_clock_;  // UGV and monitor nodes
    const hal::Clock* uav_clock_ = &fixed_clock_;
    std::unique_ptr<hal::loopback::LoopbackBus> bus_;
    std::unique_ptr<hal::loopback::LoopbackPort> sim_port_;
    std::unique_ptr<hal::loopback::LoopbackPort> intruder_port_;  ///< sends options.inject
    std::unique_ptr<hal::loopback::LoopbackPort> tap_port_;       ///< options.bus_tap
    std::vector<std::unique_ptr<hal::loopback::LoopbackPort>> uav_ports_, ugv_ports_;
    std::vector<std::unique_ptr<secoc::SecOcPort>> secoc_ports_;  ///< one per node_port() call
    hal::CanPort* sim_node_port_ = nullptr;
    std::vector<hal::CanPort*> uav_node_ports_, ugv_node_ports_;
    hal::CanPort* monitor_node_port_ = nullptr;
    std::vector<std::unique_ptr<nodes::UavNode<100>>> uavs_;
    std::vector<std::unique_ptr<nodes::UgvNode>> ugvs_;
    std::unique_ptr<monitor::CompiledSpec> spec_;
    std::vector<std::string> formula_names_;
    std::unique_ptr<hal::loopback::LoopbackPort> monitor_port_;
    std::unique_ptr<nodes::MonitorNode> monitor_;
    std::vector<monitor::Cell> monitor_cells_;
    hal::lnx::PosixClock posix_clock_;
    ThreadCpuClock thread_cpu_clock_;
    // Per-tick collection (collect_tick): steps already seen, and the running sums.
    std::vector<std::uint32_t> ugv_steps_seen_;
    std::uint32_t monitor_steps_seen_ = 0;
    double slack_sum_ = 0, slack_active_sum_ = 0, slack_max_ = 0;
    std::uint64_t slack_steps_ = 0, slack_active_steps_ = 0;
    double plan_tick_ns_sum_ = 0, plan_tick_ns_max_ = 0, ugv_plan_ns_sum_ = 0, monitor_plan_ns_sum_ = 0;
    std::uint64_t ugv_plan_steps_ = 0;
    int plan_ticks_ = 0;
    std::unique_ptr<TraceWriter> traces_;
    std::unique_ptr<BusLog> bus_log_;
    std::unique_ptr<SimCore> core_;
};

}  // namespace fleet::sim
