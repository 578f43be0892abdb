#pragma once
// Test-only: a node that dies at a given mission tick, so that a test of the simulator's
// lost-node handling does not depend on how fast the lockstep runs (a kill after a number of
// wall seconds lands at a different mission time on every machine). FLEET_TEST_KILL_AT_TICK=
// ROLE:INDEX:TICK makes node ROLE INDEX (e.g. "uav:1:100") kill itself with SIGKILL when the
// SYNC of tick TICK arrives, before it steps: it never answers that tick, and nothing of it is
// flushed or closed, as when the process is killed from outside.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fleet::sim {

class KillAtTickInjection {
public:
    /// Armed when FLEET_TEST_KILL_AT_TICK names this node; a malformed value is reported on
    /// stderr and ignored (the node runs normally).
    KillAtTickInjection(const char* role, long index) {
        const char* env = std::getenv("FLEET_TEST_KILL_AT_TICK");
        if (env == nullptr || env[0] == '\0') return;
        char want_role[16] = {};
        long want_index = -1, tick = -1;
        char tail = 0;
        if (std::sscanf(env, "%15[a-z]:%ld:%ld%c", want_role, &want_index, &tick, &tail) != 3 || want_index < 0 ||
            tick < 0) {
            std::fprintf(stderr, "%s %ld: FLEET_TEST_KILL_AT_TICK='%s' ignored (expected ROLE:INDEX:TICK)\n", role,
                         index, env);
            return;
        }
        if (std::strcmp(want_role, role) != 0 || want_index != index) return;
        tick_ = tick;
        std::fprintf(stderr, "%s %ld: test-only: killed by SIGKILL at the SYNC of tick %ld\n", role, index, tick);
        std::fflush(stderr);
    }

    /// At the SYNC of tick `tick`: the process ends here (SIGKILL cannot be caught).
    void kill_if(long tick) const {
        if (tick == tick_) std::raise(SIGKILL);
    }

private:
    long tick_ = -1;
};

}  // namespace fleet::sim
