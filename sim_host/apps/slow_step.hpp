#pragma once
// Test-only: one deliberately slow step, so that a test can check that the timing report
// flags a real overrun and names the step (tests/timing). FLEET_TEST_SLOW_STEP=ROLE:INDEX:STEP:CPU_MS
// makes node ROLE INDEX (e.g. "ugv:2:30:400") spin inside its timed step STEP (counted from the
// node's first SYNC, as the timing records count) until its thread has used CPU_MS more of CPU
// time (CLOCK_THREAD_CPUTIME_ID). The delay is CPU work, not a sleep, so it shows on the clock
// a lockstep step is judged on, however fast or loaded the machine is.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/time.hpp"
#include "inproc/thread_cpu_clock.hpp"

namespace fleet::sim {

class SlowStepInjection {
public:
    static constexpr long kMaxCpuMs = 60000;

    /// Armed when FLEET_TEST_SLOW_STEP names this node; a malformed value is reported on
    /// stderr and ignored (the node runs normally).
    SlowStepInjection(const char* role, long index) {
        const char* env = std::getenv("FLEET_TEST_SLOW_STEP");
        if (env == nullptr || env[0] == '\0') return;
        char want_role[16] = {};
        long want_index = -1, step = -1, cpu_ms = -1;
        char tail = 0;
        // %15[a-z] stops at the first ':'; a trailing character after CPU_MS is refused.
        if (std::sscanf(env, "%15[a-z]:%ld:%ld:%ld%c", want_role, &want_index, &step, &cpu_ms, &tail) != 4 ||
            want_index < 0 || step < 0 || cpu_ms <= 0 || cpu_ms > kMaxCpuMs) {
            std::fprintf(stderr, "%s %ld: FLEET_TEST_SLOW_STEP='%s' ignored (expected ROLE:INDEX:STEP:CPU_MS, "
                         "CPU_MS in 1..%ld)\n", role, index, env, kMaxCpuMs);
            return;
        }
        if (std::strcmp(want_role, role) != 0 || want_index != index) return;
        step_ = step;
        cpu_ns_ = static_cast<hal::TimeNs>(cpu_ms) * hal::kNsPerMs;
        std::fprintf(stderr, "%s %ld: test-only slow step: step %ld burns %ld ms of CPU time\n", role, index, step,
                     cpu_ms);
    }

    /// Inside the timed step `step`: spins until the thread has used the armed CPU time.
    /// True when it did.
    bool burn_if(long step) {
        if (step != step_) return false;
        ThreadCpuClock cpu;
        const hal::TimeNs until = cpu.now_ns() + cpu_ns_;
        cpu.sleep_until_ns(until);  // spins on the thread's CPU clock
        return true;
    }

private:
    long step_ = -1;
    hal::TimeNs cpu_ns_ = 0;
};

}  // namespace fleet::sim
