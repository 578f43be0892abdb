// SequenceGaps (the fault injector's view of the gaps it leaves) against the receiver's own
// alive-counter check (core::AliveCounterRx): for any pattern of missing frames in runs shorter
// than 15, what it calls revealed is exactly what the receiver counts lost; head, tail and
// wrapped runs are the ones no receiver can count.
#include <cstdint>
#include <random>

#include "core/e2e.hpp"
#include "hal/loopback/sequence_gaps.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using hal::loopback::SequenceGapCounts;
using hal::loopback::SequenceGaps;

namespace {

hal::CanFrame frame(std::uint32_t id) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = 8;
    return f;
}

// One sender on `id`: frame k carries alive counter k mod 16; `missing(k)` says whether the
// receiver lost it. Feeds both SequenceGaps and an AliveCounterRx as the Inbox configures it.
template <class Missing>
std::uint32_t run_sender(SequenceGaps& gaps, std::uint32_t id, int frames, Missing missing) {
    fleet::core::AliveCounterRx rx(fleet::core::kAliveCounterModulo - 1u);
    for (int k = 0; k < frames; ++k) {
        const bool lost = missing(k);
        gaps.record(frame(id), !lost);
        if (!lost) rx.check(static_cast<std::uint8_t>(k % fleet::core::kAliveCounterModulo));
    }
    return rx.lost_frames();
}

}  // namespace

TEST_GROUP(SequenceGaps){};

TEST(SequenceGaps, RevealedEqualsWhatTheAliveCounterCountsForRandomLoss) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        SequenceGaps gaps;
        std::bernoulli_distribution lose(0.02 + 0.01 * (trial % 30));
        int run = 0;
        int missing_total = 0;
        const std::uint32_t counted = run_sender(gaps, 0x123, 400, [&](int) {
            // Runs capped at 14: beyond that the 4-bit counter cannot tell.
            const bool l = run < 14 && lose(rng);
            run = l ? run + 1 : 0;
            missing_total += l ? 1 : 0;
            return l;
        });
        const SequenceGapCounts c = gaps.counts();
        LONGS_EQUAL(counted, c.revealed);
        LONGS_EQUAL(0, c.wrapped);
        LONGS_EQUAL(missing_total, c.revealed + c.head + c.tail);
    }
}

TEST(SequenceGaps, HeadAndTailAreNotRevealed) {
    SequenceGaps gaps;
    // Frames 0-2 missing (before the first intact one), 3-9 intact, 10 missing, 11 intact, 12-13 missing.
    const std::uint32_t counted =
        run_sender(gaps, 0x200, 14, [](int k) { return k < 3 || k == 10 || k >= 12; });
    const SequenceGapCounts c = gaps.counts();
    LONGS_EQUAL(3, c.head);
    LONGS_EQUAL(1, c.revealed);
    LONGS_EQUAL(2, c.tail);
    LONGS_EQUAL(1, counted);
}

TEST(SequenceGaps, FifteenInARowWrapTheCounterAndAreCountedApart) {
    SequenceGaps gaps;
    // Frame 0 intact, 1-15 missing (15 in a row), 16 intact: the counter went 0 -> 0, so the
    // receiver sees a repeated frame, not 15 lost ones.
    const std::uint32_t counted = run_sender(gaps, 0x300, 17, [](int k) { return k >= 1 && k <= 15; });
    const SequenceGapCounts c = gaps.counts();
    LONGS_EQUAL(15, c.wrapped);
    LONGS_EQUAL(0, c.revealed);
    LONGS_EQUAL(0, counted);
    // 14 in a row are still seen, all of them.
    SequenceGaps fourteen;
    LONGS_EQUAL(14, run_sender(fourteen, 0x300, 16, [](int k) { return k >= 1 && k <= 14; }));
    LONGS_EQUAL(14, fourteen.counts().revealed);
}

TEST(SequenceGaps, IdsAreTrackedApartAndExtendedFramesNotAtAll) {
    SequenceGaps gaps;
    gaps.record(frame(0x10), true);
    gaps.record(frame(0x11), true);
    gaps.record(frame(0x10), false);
    gaps.record(frame(0x11), true);  // not the gap of 0x10
    LONGS_EQUAL(0, gaps.counts().revealed);
    LONGS_EQUAL(1, gaps.counts().tail);
    gaps.record(frame(0x10), true);
    LONGS_EQUAL(1, gaps.counts().revealed);
    hal::CanFrame ext = frame(0x10);
    ext.extended = true;
    gaps.record(ext, false);
    LONGS_EQUAL(0, gaps.counts().tail + gaps.counts().head);
}
