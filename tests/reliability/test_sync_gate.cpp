// Freshness and sender checks (SyncGate, Inbox::limit_instances): a replayed or forged SYNC
// neither steps a node nor ends the mission; frames of vehicles the mission does not have are
// rejected and counted, never data.
#include <cstdint>

#include "core/inbox.hpp"
#include "fleet_can/codecs.hpp"
#include "nodes/sync_gate.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using fleet::core::CodecStatus;
using namespace fleet;

namespace {
can::SimSync sync_at(std::uint32_t tick, std::uint8_t phase = 1) {
    can::SimSync s;
    s.tick = tick;
    s.tick_period_ms = 100;
    s.phase = phase;
    return s;
}
}  // namespace

TEST_GROUP(SyncGate){};

TEST(SyncGate, TheTickMustAdvanceWithinTheJumpLimit) {
    nodes::SyncGate g(2001);
    core::RejectCounters r;
    CHECK_TRUE(g.accept(sync_at(150), r, 0x10));   // first SYNC: a restarted node joins anywhere
    CHECK_TRUE(g.accept(sync_at(151), r, 0x10));
    CHECK_FALSE(g.accept(sync_at(151), r, 0x10));  // repeated
    CHECK_FALSE(g.accept(sync_at(100), r, 0x10));  // an earlier run's, replayed
    CHECK_FALSE(g.accept(sync_at(151 + nodes::SyncGate::kMaxTickJump + 1), r, 0x10));  // far ahead
    CHECK_TRUE(g.accept(sync_at(151 + nodes::SyncGate::kMaxTickJump), r, 0x10));      // missed some: fine
    LONGS_EQUAL(3, r.count(CodecStatus::Stale));
    UNSIGNED_LONGS_EQUAL(201, g.last_tick());
}

TEST(SyncGate, TheMissionEndsOnlyAtItsEndTick) {
    nodes::SyncGate g(2001);
    core::RejectCounters r;
    CHECK_TRUE(g.accept(sync_at(150), r, 0x10));
    CHECK_FALSE(g.accept(sync_at(151, 2), r, 0x10));  // a forged "ended" 15 s in
    CHECK_FALSE(g.ended());
    CHECK_TRUE(g.accept(sync_at(151), r, 0x10));      // the real tick goes on
    nodes::SyncGate late(160);
    CHECK_TRUE(late.accept(sync_at(159), r, 0x10));
    CHECK_TRUE(late.accept(sync_at(160, 2), r, 0x10));
    CHECK_TRUE(late.ended());
    CHECK_FALSE(late.accept(sync_at(161), r, 0x10));  // nothing restarts the mission
    CHECK_TRUE(late.accept(sync_at(162, 2), r, 0x10));  // the end repeated, for a node that lost it
    CHECK_TRUE(late.ended());
    CHECK_FALSE(late.accept(sync_at(162, 2), r, 0x10));  // ... but not the same one twice
    LONGS_EQUAL(3, r.count(CodecStatus::Stale));
}

TEST(SyncGate, FramesOfVehiclesTheMissionLacksAreRejected) {
    core::Inbox<can::UavSignalDet> in;
    in.limit_instances(6);
    core::RejectCounters r;
    can::UavSignalDet d;
    d.signal_index = 1;
    d.pos_x_m = 30.0f;
    d.pos_y_m = 40.0f;
    d.sigma_m = 10.0f;
    hal::CanFrame f;
    CHECK(CodecStatus::Ok == can::encode(d, 9, f));  // UAV 9 of a 6-UAV fleet: a valid CRC
    CHECK(CodecStatus::UnknownSender == in.offer(f, r));
    CHECK_FALSE(in.has(9));
    CHECK(CodecStatus::Ok == can::encode(d, 5, f));
    CHECK(CodecStatus::Ok == in.offer(f, r));
    LONGS_EQUAL(1, r.count(CodecStatus::UnknownSender));
    UNSIGNED_LONGS_EQUAL(0x1C9, r.last_id());
}
