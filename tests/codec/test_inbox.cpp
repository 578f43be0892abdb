// Receive path a node uses: decode + per-sender alive-counter check + latest value by
// vehicle index, with every rejection counted by reason. Allocation-free.
#include <cstdint>

#include "CppUTest/TestHarness.h"
#include "alloc_counter.hpp"
#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "fleet_can/codecs.hpp"

using fleet::can::CodecStatus;
using fleet::can::UavState;
using fleet::core::AliveCounterTx;
using fleet::core::Inbox;
using fleet::core::RejectCounters;

namespace {
hal::CanFrame state_frame(std::uint8_t uav, float x, float y, std::uint8_t alive) {
    UavState s;
    s.pos_x_m = x;
    s.pos_y_m = y;
    s.alive_counter = alive;
    hal::CanFrame f;
    CHECK(CodecStatus::Ok == fleet::can::encode(s, uav, f));
    return f;
}
}  // namespace

TEST_GROUP(Inbox) {
    Inbox<UavState> inbox;
    RejectCounters rejects;
};

TEST(Inbox, StoresLatestByVehicleIndex) {
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(3, 10.0f, 20.0f, 0), rejects));
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(7, 30.0f, 40.0f, 0), rejects));
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(3, 11.0f, 21.0f, 1), rejects));
    CHECK(inbox.has(3));
    CHECK(inbox.has(7));
    CHECK_FALSE(inbox.has(4));
    DOUBLES_EQUAL(11.0, inbox.latest(3).pos_x_m, 0.001);
    DOUBLES_EQUAL(40.0, inbox.latest(7).pos_y_m, 0.001);
    LONGS_EQUAL(0, rejects.total());
    LONGS_EQUAL((1u << 3) | (1u << 7), inbox.received_mask());
}

TEST(Inbox, RepeatedCounterRejectedAndEveryGapTakenAndCounted) {
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(0, 1.0f, 1.0f, 4), rejects));
    CHECK(CodecStatus::Repeated == inbox.offer(state_frame(0, 2.0f, 2.0f, 4), rejects));
    DOUBLES_EQUAL(1.0, inbox.latest(0).pos_x_m, 0.001);  // rejected frames never change state
    // Lost frames: the next one is fresh and taken, the loss counted - 2 lost, then 3, then the
    // largest gap the 4-bit counter can show (14 lost; 4 + 3 + 4 + 15 = 26 = 10 mod 16).
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(0, 3.0f, 3.0f, 7), rejects));
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(0, 5.0f, 5.0f, 11), rejects));
    DOUBLES_EQUAL(5.0, inbox.latest(0).pos_x_m, 0.001);
    CHECK(CodecStatus::Ok == inbox.offer(state_frame(0, 6.0f, 6.0f, 10), rejects));
    LONGS_EQUAL(1, rejects.count(CodecStatus::Repeated));
    LONGS_EQUAL(0, rejects.count(CodecStatus::Skipped));
    LONGS_EQUAL(1, rejects.total());
    LONGS_EQUAL(2 + 3 + 14, inbox.lost_frames(0));
}

TEST(Inbox, NarrowSequenceWindowRejectsALargerJumpThenResynchronises) {
    fleet::core::Inbox<UavState> strict(3);  // at most 2 lost in a row
    CHECK(CodecStatus::Ok == strict.offer(state_frame(0, 1.0f, 1.0f, 4), rejects));
    CHECK(CodecStatus::Skipped == strict.offer(state_frame(0, 5.0f, 5.0f, 8), rejects));
    DOUBLES_EQUAL(1.0, strict.latest(0).pos_x_m, 0.001);
    CHECK(CodecStatus::Ok == strict.offer(state_frame(0, 4.0f, 4.0f, 9), rejects));
    LONGS_EQUAL(1, rejects.count(CodecStatus::Skipped));
    LONGS_EQUAL(3, strict.lost_frames(0));
}

TEST(Inbox, CorruptedFrameRejectedWithDiagnostic) {
    hal::CanFrame f = state_frame(5, 50.0f, 50.0f, 0);
    f.data[2] ^= 0x01u;
    CHECK(CodecStatus::BadCrc == inbox.offer(f, rejects));
    CHECK_FALSE(inbox.has(5));
    CHECK(CodecStatus::BadCrc == rejects.last_reason());
    LONGS_EQUAL(UavState::kBaseId + 5, rejects.last_id());
    STRCMP_EQUAL("bad CRC", fleet::core::codec_status_name(rejects.last_reason()));
}

TEST(Inbox, ForeignIdsAreNotOwned) {
    hal::CanFrame f = state_frame(0, 1.0f, 1.0f, 0);
    CHECK(Inbox<UavState>::owns(f));
    f.id = UavState::kBaseId + UavState::kInstances;
    CHECK_FALSE(Inbox<UavState>::owns(f));
    CHECK(CodecStatus::WrongId == inbox.offer(f, rejects));
}

TEST(Inbox, SteadyStateEncodeDecodeAllocatesNothing) {
    AliveCounterTx tx[UavState::kInstances];
    fleet::test::AllocationWindow window;
    for (int step = 0; step < 1000; ++step) {
        for (std::uint8_t i = 0; i < UavState::kInstances; ++i) {
            const float x = static_cast<float>(step % 100);
            CHECK(CodecStatus::Ok == inbox.offer(state_frame(i, x, 100.0f - x, tx[i].next()), rejects));
        }
    }
    LONGS_EQUAL(0, window.allocations());
    LONGS_EQUAL(0, rejects.total());
}
