#pragma once
// Per-step timing records of a node process (tools/timing/README.md, "fleet-timing v2"):
// one row per SYNC-triggered step with its start and end on CLOCK_MONOTONIC (wall time), its
// start and end on CLOCK_THREAD_CPUTIME_ID (the thread's CPU time), its absolute deadline and
// whether it overran. What overran means depends on the mode: in lockstep nothing waits for
// the wall clock and a preempted process (UML's one virtual CPU, shared cores) only delays
// the simulator, so the step is judged on its CPU time (> period); in real time the step must
// be done by its absolute deadline on the wall clock (end > deadline). Rows go into memory
// reserved up front and are written when the process ends, so recording costs no I/O and no
// allocation inside the loop. The header carries the CPU clock's measured resolution: a clock
// that counts scheduler ticks (User-Mode Linux's, 10 ms) also charges the host's preemption
// of the guest to the running thread, and the report does not judge on it.
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "fleet_can/codecs.hpp"
#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

class StepTimingLog {
public:
    /// Nothing is recorded when `path` is empty. `mode` ("lockstep" or "realtime") and
    /// `rt_mode` go into the header.
    StepTimingLog(std::string path, const char* role, long node, hal::TimeNs period_ns, const char* mode,
                  std::string rt_mode, std::size_t expected_steps)
        : path_(std::move(path)), role_(role), node_(node), period_ns_(period_ns), mode_(mode),
          rt_mode_(std::move(rt_mode)) {
        if (path_.empty()) return;
        rows_.reserve(expected_steps + 16);
        // Test-only: FLEET_TEST_CPU_RES_NS=N stands for the measured resolution (a tick CPU
        // clock where the kernel's is precise).
        if (const char* res = std::getenv("FLEET_TEST_CPU_RES_NS"); res != nullptr && res[0] != '\0')
            cpu_res_ns_ = std::strtoull(res, nullptr, 10);
        else
            cpu_res_ns_ = cpu_clock_resolution_ns();
    }

    /// The smallest increment of CLOCK_THREAD_CPUTIME_ID seen while spinning on it (the
    /// second one: the first may end a tick begun before): well under 1 us where the kernel's
    /// scheduler clock is precise, a whole tick where it counts jiffies. 0 if the clock did
    /// not advance twice within kProbeNs of wall time (unknown). Costs at most two ticks of CPU, once.
    static hal::TimeNs cpu_clock_resolution_ns() {
        constexpr hal::TimeNs kProbeNs = 200 * hal::kNsPerMs;
        const auto read = [](clockid_t id) {
            timespec ts{};
            clock_gettime(id, &ts);
            return static_cast<hal::TimeNs>(ts.tv_sec) * hal::kNsPerS + static_cast<hal::TimeNs>(ts.tv_nsec);
        };
        const hal::TimeNs wall_end = read(CLOCK_MONOTONIC) + kProbeNs;
        hal::TimeNs last = read(CLOCK_THREAD_CPUTIME_ID), best = 0;
        for (int changes = 0; changes < 3 && read(CLOCK_MONOTONIC) < wall_end;) {
            const hal::TimeNs now = read(CLOCK_THREAD_CPUTIME_ID);
            if (now == last) continue;
            if (changes++ > 0 && (best == 0 || now - last < best)) best = now - last;
            last = now;
        }
        return best;
    }

    /// The SYNC's tick when `frame` is a SIM_Sync (the frame that runs a step), else -1.
    static long sync_tick(const hal::CanFrame& frame) {
        can::SimSync s;
        std::uint8_t inst = 0;
        return can::decode(frame, s, inst) == can::CodecStatus::Ok ? static_cast<long>(s.tick) : -1;
    }

    /// The CPU clock's resolution measured at construction (0: unknown, or nothing recorded).
    hal::TimeNs cpu_res_ns() const { return cpu_res_ns_; }
    /// Records are written and their CPU clock counts scheduler ticks (User-Mode Linux's) or
    /// was not seen to advance (resolution 0): the report does not judge them
    /// (tools/timing/README.md).
    bool cpu_clock_not_judged() const { return !path_.empty() && (cpu_res_ns_ == 0 || cpu_res_ns_ >= hal::kNsPerMs); }

    /// Judged on CPU time (lockstep) or on the wall clock against the deadline (real time).
    bool judged_on_cpu() const { return std::strcmp(mode_, "realtime") != 0; }

    void record(long step, hal::TimeNs start_ns, hal::TimeNs end_ns, hal::TimeNs deadline_ns, hal::TimeNs cpu_start_ns,
                hal::TimeNs cpu_end_ns) {
        if (!path_.empty()) rows_.push_back(Row{step, start_ns, end_ns, deadline_ns, cpu_start_ns, cpu_end_ns});
    }

    /// Writes the file; false (and a message on stderr) if it cannot.
    bool write() const {
        if (path_.empty()) return true;
        std::FILE* f = std::fopen(path_.c_str(), "w");
        if (f == nullptr) {
            std::fprintf(stderr, "%s %ld: cannot write %s\n", role_, node_, path_.c_str());
            return false;
        }
        std::fprintf(f,
                     "# fleet-timing v2\n# role=%s node=%ld period_ns=%" PRIu64
                     " clock=CLOCK_MONOTONIC cpu_clock=CLOCK_THREAD_CPUTIME_ID mode=%s cpu_res_ns=%" PRIu64 " rt=%s\n",
                     role_, node_, static_cast<std::uint64_t>(period_ns_), mode_,
                     static_cast<std::uint64_t>(cpu_res_ns_), rt_mode_.c_str());
        std::fprintf(f, "step,start_ns,end_ns,deadline_ns,cpu_start_ns,cpu_end_ns,overrun\n");
        const bool on_cpu = judged_on_cpu();
        for (const Row& r : rows_) {
            const bool overrun = on_cpu ? r.cpu_end - r.cpu_start > period_ns_ : r.end > r.deadline;
            std::fprintf(f, "%ld,%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%d\n", r.step,
                         static_cast<std::uint64_t>(r.start), static_cast<std::uint64_t>(r.end),
                         static_cast<std::uint64_t>(r.deadline), static_cast<std::uint64_t>(r.cpu_start),
                         static_cast<std::uint64_t>(r.cpu_end), overrun ? 1 : 0);
        }
        return std::fclose(f) == 0;
    }

private:
    struct Row {
        long step;
        hal::TimeNs start, end, deadline;  // CLOCK_MONOTONIC
        hal::TimeNs cpu_start, cpu_end;    // CLOCK_THREAD_CPUTIME_ID
    };
    std::string path_;
    const char* role_;
    long node_;
    hal::TimeNs period_ns_;
    const char* mode_;
    std::string rt_mode_;
    std::vector<Row> rows_;
    hal::TimeNs cpu_res_ns_ = 0;
};

}  // namespace fleet::sim
