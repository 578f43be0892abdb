#pragma once
// The receive/step loop every node process shares. Lockstep (default): wait for frames, a
// SYNC runs the step. Real time (--realtime or FLEET_SIM_REALTIME=1): SCHED_FIFO + mlockall
// where permitted, and the node's own absolute-deadline timer (first SYNC + k x period, as
// clock_nanosleep(TIMER_ABSTIME) would give it): a SYNC that has not arrived when the
// timer expires is a late release, counted. Either way each step can be recorded
// (--timing FILE) for tools/timing, on the wall clock and on the thread's CPU clock.
#include <cstdio>
#include <string>

#include "apps/cli_args.hpp"
#include "apps/kill_at_tick.hpp"
#include "apps/process_control.hpp"
#include "apps/realtime.hpp"
#include "apps/shared_step_clock.hpp"
#include "apps/slow_step.hpp"
#include "apps/step_timing.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "inproc/thread_cpu_clock.hpp"
#include "scenario/scenario.hpp"

namespace fleet::sim {

class NodeLoop {
public:
    static constexpr hal::TimeNs kStopSliceNs = 200 * hal::kNsPerMs;

    NodeLoop(const CliArgs& args, const Scenario& s, const char* role, long index, const hal::Clock& clock)
        : role_(role), index_(index), clock_(clock),
          period_ns_(static_cast<hal::TimeNs>(s.tick_period_ms) * hal::kNsPerMs),
          realtime_(realtime_requested(args)), rt_mode_(realtime_ ? enter_realtime() : "none"),
          timing_(args.get("--timing"), role, index, period_ns_, realtime_ ? "realtime" : "lockstep", rt_mode_,
                  static_cast<std::size_t>(s.t_f_s * 1000.0 / s.tick_period_ms) + 2),
          step_clock_(realtime_ ? clock_ : static_cast<const hal::Clock&>(cpu_clock_)), slow_step_(role, index),
          kill_at_tick_(role, index) {
        if (realtime_) std::fprintf(stderr, "%s %ld: real-time mode %s\n", role_, index_, rt_mode_.c_str());
    }

    /// Next frame; Timeout after a minute without any (the time master is gone), Empty when
    /// the own timer expired first (real time: a late release, counted).
    hal::CanStatus receive(hal::CanPort& port, hal::CanFrame& f) {
        // A frame already taken from the bus (a batched port drains the tick at once) is
        // served without a clock read or any other system call (under User-Mode Linux each
        // costs tens of microseconds); when the batch is used up, the wait below reads the bus.
        const hal::CanStatus ready = port.receive_buffered(f);
        if (ready != hal::CanStatus::Empty) return ready;
        // Right after a step, its end time is now (only the step's frames went out since).
        const hal::TimeNs now = step_end_is_now_ ? step_end_ns_ : clock_.now_ns();
        step_end_is_now_ = false;
        const hal::TimeNs idle_deadline = now + 60 * hal::kNsPerS;
        const bool timer = realtime_ && released_ && next_release_ns_ < idle_deadline;
        const hal::TimeNs until = timer ? next_release_ns_ : idle_deadline;
        // Waited for in slices: a stop signal that lands just before the wait starts (the
        // flag is set, no EINTR) ends the wait within one slice, not at the deadline.
        hal::CanStatus st = hal::CanStatus::Timeout;
        for (hal::TimeNs t = now; !stop_requested(); t = clock_.now_ns()) {
            const hal::TimeNs slice_end = t + kStopSliceNs < until ? t + kStopSliceNs : until;
            // In lockstep the port waits from this reading (one clock read fewer per tick: a
            // system call under User-Mode Linux); the own timer's deadline needs a fresh one.
            st = timer ? port.receive_until(f, slice_end) : port.receive_until_from(f, t, slice_end);
            if (st != hal::CanStatus::Timeout || slice_end >= until) break;
        }
        if (stop_requested() && st == hal::CanStatus::Timeout) return hal::CanStatus::Empty;
        if (st != hal::CanStatus::Timeout) return st;
        if (timer) {
            ++late_releases_;
            next_release_ns_ += period_ns_;
            return hal::CanStatus::Empty;
        }
        std::fprintf(stderr, "%s %ld: no frame for 60 s, giving up\n", role_, index_);
        return hal::CanStatus::Timeout;
    }

    /// Runs `on_frame` for f; a SIM_Sync's step is timed (wall and thread CPU time) and
    /// recorded. Its deadline: the own timer's next expiry (real time), or one period after
    /// its start (lockstep, where the record judges the CPU time instead; step_timing.hpp).
    template <class OnFrame>
    void step(const hal::CanFrame& f, OnFrame&& on_frame) {
        const long tick = StepTimingLog::sync_tick(f);
        if (tick >= 0) kill_at_tick_.kill_if(tick);  // test-only (FLEET_TEST_KILL_AT_TICK); idle otherwise
        // Not a SYNC, or one whose tick does not advance (a copy, a replay: the node's SyncGate
        // refuses it and no step runs): no record.
        if (tick < 0 || (released_ && tick <= last_tick_)) {
            on_frame();
            return;
        }
        last_tick_ = tick;
        // Wall clock read outside the CPU clock: the wall interval encloses the CPU interval.
        // The firmware's own step clock (step_clock()) shares the reads of the clock it is:
        // the start in either mode, the end in lockstep (in real time the wall end must come
        // after the CPU end). On a CPU clock whose records are reported, not judged (one that
        // counts scheduler ticks, as User-Mode Linux's, or of unknown resolution) a lockstep
        // step starts on the CPU clock where the last one ended: one system call fewer per
        // step, and the interval then holds the frames' handling before the step too.
        const hal::TimeNs start = realtime_ ? step_clock_.begin_step() : clock_.now_ns();
        const bool cpu_from_last = !realtime_ && released_ && timing_.cpu_clock_not_judged();
        const hal::TimeNs cpu_start = realtime_        ? cpu_clock_.now_ns()
                                      : cpu_from_last ? step_clock_.begin_step_at(last_cpu_end_ns_)
                                                      : step_clock_.begin_step();
        if (!released_) {
            released_ = true;
            first_release_ns_ = start;
            first_tick_ = tick;
        }
        const long k = tick - first_tick_;
        on_frame();
        const bool burned = slow_step_.burn_if(k);
        const hal::TimeNs cpu_end = realtime_ ? cpu_clock_.now_ns() : step_clock_.end_step(burned);
        const hal::TimeNs end = realtime_ ? step_clock_.end_step(true) : clock_.now_ns();
        step_end_ns_ = end;
        last_cpu_end_ns_ = cpu_end;
        step_end_is_now_ = true;
        next_release_ns_ = first_release_ns_ + static_cast<hal::TimeNs>(k + 1) * period_ns_;
        // Rows count the steps taken; a SYNC the node never heard (lost) has none.
        timing_.record(steps_++, start, end, realtime_ && k >= 0 ? next_release_ns_ : start + period_ns_, cpu_start, cpu_end);
    }

    /// The clock the node's firmware times its steps on: thread CPU time in lockstep, the wall
    /// clock in real time (the clock its steps are judged on, step_timing.hpp), sharing the
    /// loop's reads of the same step (shared_step_clock.hpp).
    const hal::Clock& step_clock() const { return step_clock_; }

    /// Writes the timing records; reports late releases.
    bool finish() const {
        // Where this process joined the mission (a restarted node joins late; its steps count from here).
        if (released_) std::fprintf(stderr, "%s %ld: first SYNC at tick %ld\n", role_, index_, first_tick_);
        if (realtime_) std::fprintf(stderr, "%s %ld: %u late releases (SYNC after the own timer)\n", role_, index_, late_releases_);
        return timing_.write();
    }

private:
    const char* role_;
    long index_;
    const hal::Clock& clock_;
    hal::TimeNs period_ns_;
    bool realtime_;
    std::string rt_mode_;
    StepTimingLog timing_;
    ThreadCpuClock cpu_clock_;
    SharedStepClock step_clock_;
    SlowStepInjection slow_step_;  // test-only (FLEET_TEST_SLOW_STEP); idle otherwise
    KillAtTickInjection kill_at_tick_;  // test-only (FLEET_TEST_KILL_AT_TICK); idle otherwise
    bool released_ = false;
    hal::TimeNs first_release_ns_ = 0;
    long first_tick_ = 0;
    long last_tick_ = 0;
    long steps_ = 0;
    hal::TimeNs next_release_ns_ = 0;
    unsigned late_releases_ = 0;
    hal::TimeNs step_end_ns_ = 0;   // the last step's end, read for its record
    hal::TimeNs last_cpu_end_ns_ = 0;  // its end on the CPU clock
    bool step_end_is_now_ = false;  // no wait since: receive() takes it as the time now
};

}  // namespace fleet::sim
