// E2E primitives: the CRC against its published check value and its error detection,
// alive-counter sequencing on both ends (docs/design.md §5).
#include <cstdint>
#include <cstring>

#include "CppUTest/TestHarness.h"
#include "core/crc8.hpp"
#include "core/e2e.hpp"

using fleet::core::AliveCounterRx;
using fleet::core::AliveCounterTx;
using fleet::core::SequenceStatus;

TEST_GROUP(Crc8){};

TEST(Crc8, MatchesPublishedCheckValue) {
    const char* check = "123456789";  // CRC-8/SAE-J1850 catalogue check = 0x4B
    LONGS_EQUAL(0x4B, fleet::core::crc8_sae_j1850(reinterpret_cast<const std::uint8_t*>(check), 9));
}

TEST(Crc8, EmptyInputIsInitXorOut) {
    LONGS_EQUAL(0x00, fleet::core::crc8_sae_j1850(nullptr, 0));
}

TEST(Crc8, FrameCrcDetectsEverySingleAndDoubleBitFlip) {
    std::uint8_t data[8] = {0, 0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE};
    const std::uint8_t good = fleet::core::e2e_crc(0x123, data, 8);
    for (int a = 8; a < 64; ++a) {
        for (int b = a; b < 64; ++b) {
            std::uint8_t bad[8];
            std::memcpy(bad, data, 8);
            bad[a / 8] = static_cast<std::uint8_t>(bad[a / 8] ^ (1u << (a % 8)));
            if (b != a) bad[b / 8] = static_cast<std::uint8_t>(bad[b / 8] ^ (1u << (b % 8)));
            CHECK(fleet::core::e2e_crc(0x123, bad, 8) != good);
        }
    }
}

TEST(Crc8, SamePayloadUnderAnotherIdOfTheBlockFails) {
    // IDs sharing the high byte differ in one byte (a burst <= 8 bits), which CRC-8
    // always detects: a frame replayed under a sibling's ID never passes.
    const std::uint8_t data[4] = {0, 1, 2, 3};
    bool seen[256] = {};
    for (std::uint32_t id = 0x100; id < 0x200; ++id) {
        const std::uint8_t crc = fleet::core::e2e_crc(id, data, 4);
        CHECK_FALSE(seen[crc]);
        seen[crc] = true;
    }
}

TEST_GROUP(AliveCounter){};

TEST(AliveCounter, SenderWrapsModulo16) {
    AliveCounterTx tx;
    for (int i = 0; i < 40; ++i) LONGS_EQUAL(i % 16, tx.next());
}

TEST(AliveCounter, ConsecutiveFramesAcceptedAcrossWrap) {
    AliveCounterTx tx;
    AliveCounterRx rx;
    for (int i = 0; i < 100; ++i) CHECK(SequenceStatus::Ok == rx.check(tx.next()));
    LONGS_EQUAL(0, rx.lost_frames());
}

TEST(AliveCounter, RepeatedCounterRejectedWithoutLosingSync) {
    AliveCounterRx rx;
    CHECK(SequenceStatus::Ok == rx.check(5));
    CHECK(SequenceStatus::Repeated == rx.check(5));
    CHECK(SequenceStatus::Repeated == rx.check(5));
    CHECK(SequenceStatus::Ok == rx.check(6));
}

TEST(AliveCounter, SkippedCounterRejectedThenResynchronised) {
    AliveCounterRx rx;
    CHECK(SequenceStatus::Ok == rx.check(14));
    CHECK(SequenceStatus::Skipped == rx.check(2));  // 15, 0, 1 lost across the wrap
    LONGS_EQUAL(3, rx.lost_frames());
    CHECK(SequenceStatus::Ok == rx.check(3));
}

TEST(AliveCounter, ToleratedGapAcceptedAndCounted) {
    AliveCounterRx rx(3);
    CHECK(SequenceStatus::Ok == rx.check(0));
    CHECK(SequenceStatus::Ok == rx.check(3));
    LONGS_EQUAL(2, rx.lost_frames());
    CHECK(SequenceStatus::Skipped == rx.check(8));
}
