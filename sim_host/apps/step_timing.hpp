#pragma once
// Per-step timing records of a node process (tools/timing/README.md, "fleet-timing v2"):
// one row per SYNC-triggered step with its start and end on CLOCK_MONOTONIC (wall time), its
// start and end on CLOCK_THREAD_CPUTIME_ID (the thread's CPU time), its absolute deadline and
// whether it overran. What overran means depends on the mode: in lockstep nothing waits for
// the wall clock and a preempted process (UML's one virtual CPU, shared cores) only delays
// the simulator, so the step is judged on its CPU time (> period); in real time the step must
// be done by its absolute deadline on the wall clock (end > deadline). Rows go into memory
// reserved up front and are written when the process ends, so recording costs no I/O and no
// allocation inside the loop.
#include <cinttypes>
#include <cstdio>
#include <cstring>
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
        if (!path_.empty()) rows_.reserve(expected_steps + 16);
    }

    /// The SYNC's tick when `frame` is a SIM_Sync (the frame that runs a step), else -1.
    static long sync_tick(const hal::CanFrame& frame) {
        can::SimSync s;
        std::uint8_t inst = 0;
        return can::decode(frame, s, inst) == can::CodecStatus::Ok ? static_cast<long>(s.tick) : -1;
    }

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
                     " clock=CLOCK_MONOTONIC cpu_clock=CLOCK_THREAD_CPUTIME_ID mode=%s rt=%s\n",
                     role_, node_, static_cast<std::uint64_t>(period_ns_), mode_, rt_mode_.c_str());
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
};

}  // namespace fleet::sim
