// Faults counted at both ends: the loopback bus counts what it injected into each port's
// deliveries and the gaps they left per ID, the node behind the port what it rejected and what
// its alive counters found missing. A single flipped bit always fails the E2E CRC-8, so for a
// receiver that checks every frame its filters accept, corrupted deliveries and bad-CRC rejects
// are equal, one for one; every gap an intact frame came after is one frame a node counts lost;
// the per-port counts add up to the bus's.
#include <cstdint>
#include <cstdio>
#include <string>

#include "inproc/inproc_mission.hpp"
#include "scenario/scenario.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::sim;

TEST_GROUP(FaultAccounting){};

TEST(FaultAccounting, EveryCorruptedDeliveryIsOneBadCrcRejectAndEveryRevealedGapOneCountedLoss) {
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
        std::printf("%-8s deliveries %7llu lost %5llu corrupted %4llu duplicated %4llu; rejected for a bad CRC %4u;"
                    " gaps revealed %5llu head %2llu tail %2llu wrapped %llu, counted lost %lld\n",
                    f.receiver.c_str(), static_cast<unsigned long long>(f.injected.draws),
                    static_cast<unsigned long long>(f.injected.lost),
                    static_cast<unsigned long long>(f.injected.corrupted),
                    static_cast<unsigned long long>(f.injected.duplicated), f.rejected_bad_crc,
                    static_cast<unsigned long long>(f.gaps.revealed), static_cast<unsigned long long>(f.gaps.head),
                    static_cast<unsigned long long>(f.gaps.tail), static_cast<unsigned long long>(f.gaps.wrapped),
                    static_cast<long long>(f.counted_lost));
        draws += f.injected.draws;
        lost += f.injected.lost;
        duplicated += f.injected.duplicated;
        corrupted_copies += f.injected.corrupted;
        // Every receiver decodes or CRC-checks every frame its filters accept (the simulator hears
        // all, for the bus log): each corrupted copy is one bad-CRC reject.
        CHECK_TEXT(f.injected.corrupted > 10, f.receiver.c_str());
        LONGS_EQUAL_TEXT(f.injected.corrupted, f.rejected_bad_crc, f.receiver.c_str());
        // Every missing delivery is a gap somewhere: revealed, at the head or at the tail (a
        // corrupted delivery made twice is two corrupted copies but one gap).
        const std::uint64_t gaps = f.gaps.revealed + f.gaps.head + f.gaps.tail + f.gaps.wrapped;
        CHECK_TEXT(gaps <= f.injected.lost + f.injected.corrupted, f.receiver.c_str());
        CHECK_TEXT(gaps + f.injected.duplicated >= f.injected.lost + f.injected.corrupted, f.receiver.c_str());
        if (f.receiver != "sim") {
            // Loss, one for one: every gap an intact frame revealed is counted by the node's alive
            // counters, and nothing else is (duplicates are refused as repeated, not counted). The
            // simulator sequences only the families it uses.
            CHECK_TEXT(f.gaps.revealed > 10, f.receiver.c_str());
            LONGS_EQUAL_TEXT(0, f.gaps.wrapped, f.receiver.c_str());
            LONGS_EQUAL_TEXT(f.gaps.revealed, f.counted_lost, f.receiver.c_str());
        }
    }
    LONGS_EQUAL(r.bus.faults_lost, lost);
    LONGS_EQUAL(r.bus.faults_duplicated, duplicated);
    CHECK(corrupted_copies >= r.bus.faults_corrupted);  // a corrupted, duplicated delivery is two copies
    CHECK(corrupted_copies <= r.bus.faults_corrupted + r.bus.faults_duplicated);
    CHECK(draws > 100000);
}
