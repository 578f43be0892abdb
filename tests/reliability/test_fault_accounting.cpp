// Faults counted at both ends: the loopback bus counts what it injected into each port's
// deliveries, the node behind the port what it rejected. A single flipped bit always fails the
// E2E CRC-8, so for a node that decodes every frame its filters accept (the vehicles and the
// monitor), corrupted deliveries and bad-CRC rejects must be equal, one for one; the per-port
// counts add up to the bus's.
#include <cstdint>
#include <cstdio>
#include <string>

#include "inproc/inproc_mission.hpp"
#include "scenario/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::sim;

TEST_GROUP(FaultAccounting){};

TEST(FaultAccounting, EveryCorruptedDeliveryToANodeIsOneBadCrcReject) {
    Scenario s;
    std::string error;
    CHECK_TEXT(load_scenario(std::string(FLEET_SCENARIO_DIR) + "/ci_small.json", s, error), error.c_str());
    InProcessOptions opt;
    opt.faults.loss = 0.05;
    opt.faults.corrupt = 0.02;
    opt.faults.duplicate = 0.01;
    opt.faults.seed = 11;
    InProcessMission m(s, opt);
    MissionResult r;
    CHECK_TEXT(m.run(r, error), error.c_str());
    LONGS_EQUAL(s.uavs + s.ugvs + 2, r.receivers.size());
    std::uint64_t draws = 0, lost = 0, duplicated = 0, corrupted_copies = 0;
    for (const ReceiverFaults& f : r.receivers) {
        std::printf("%-8s deliveries %7llu lost %5llu corrupted %4llu duplicated %4llu; rejected for a bad CRC %4u\n",
                    f.receiver.c_str(), static_cast<unsigned long long>(f.injected.draws),
                    static_cast<unsigned long long>(f.injected.lost),
                    static_cast<unsigned long long>(f.injected.corrupted),
                    static_cast<unsigned long long>(f.injected.duplicated), f.rejected_bad_crc);
        draws += f.injected.draws;
        lost += f.injected.lost;
        duplicated += f.injected.duplicated;
        corrupted_copies += f.injected.corrupted;
        if (f.receiver != "sim") {
            CHECK_TEXT(f.injected.corrupted > 10, f.receiver.c_str());
            LONGS_EQUAL_TEXT(f.injected.corrupted, f.rejected_bad_crc, f.receiver.c_str());
        } else {
            // The simulator's port takes every frame (it writes the bus log in-process) and
            // decodes only what it uses: at most as many rejects.
            CHECK_TEXT(f.rejected_bad_crc <= f.injected.corrupted, f.receiver.c_str());
        }
    }
    LONGS_EQUAL(r.bus.faults_lost, lost);
    LONGS_EQUAL(r.bus.faults_duplicated, duplicated);
    CHECK(corrupted_copies >= r.bus.faults_corrupted);  // a corrupted, duplicated delivery is two copies
    CHECK(corrupted_copies <= r.bus.faults_corrupted + r.bus.faults_duplicated);
    CHECK(draws > 100000);
}
