// LoopbackBus delivery: broadcast, CAN priority, acceptance filters, rejection
// of malformed frames, and bounded queues that count what they drop.
#include <initializer_list>

#include "frame_helpers.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"

#include "CppUTest/TestHarness.h"

using hal::CanFilter;
using hal::CanFrame;
using hal::CanStatus;
using hal::loopback::LoopbackBus;
using hal::loopback::LoopbackBusConfig;
using hal::loopback::LoopbackPort;
using hal::loopback::SimClock;
using hal_test::make_frame;

namespace {
bool status_is(CanStatus expected, CanStatus actual) { return expected == actual; }
}  // namespace

TEST_GROUP(LoopbackDelivery) {
    SimClock clock;
    CanFrame rx;
};

TEST(LoopbackDelivery, BroadcastReachesEveryOtherPortButNotTheSender) {
    LoopbackBus bus(clock);
    LoopbackPort a(bus), b(bus), c(bus);
    CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x123, 3, 7))));

    CHECK(status_is(CanStatus::Ok, b.receive(rx)));
    CHECK_EQUAL(0x123u, rx.id);
    CHECK_EQUAL(3, rx.dlc);
    CHECK_EQUAL(7, rx.data[0]);
    CHECK(status_is(CanStatus::Ok, c.receive(rx)));
    CHECK_EQUAL(0x123u, rx.id);
    CHECK(status_is(CanStatus::Empty, a.receive(rx)));
    CHECK(status_is(CanStatus::Empty, b.receive(rx)));

    CHECK_EQUAL(1u, a.counters().tx_frames);
    CHECK_EQUAL(1u, b.counters().rx_frames);
    CHECK_EQUAL(0u, a.counters().rx_frames);
}

TEST(LoopbackDelivery, ReceiveOwnDeliversToTheSenderToo) {
    LoopbackBus bus(clock);
    LoopbackPort a(bus), b(bus);
    a.set_receive_own(true);
    a.send(make_frame(0x10));
    CHECK(status_is(CanStatus::Ok, a.receive(rx)));
    CHECK_EQUAL(0x10u, rx.id);
    CHECK(status_is(CanStatus::Ok, b.receive(rx)));
}

TEST(LoopbackDelivery, BurstFromSeveralPortsArrivesInIdentifierOrderTiesInSendOrder) {
    LoopbackBus bus(clock);
    LoopbackPort a(bus), b(bus), c(bus), listener(bus);
    a.send(make_frame(0x300, 1, 1));
    b.send(make_frame(0x100, 1, 2));
    c.send(make_frame(0x200, 1, 3));
    a.send(make_frame(0x100, 1, 4));  // same ID as b's: sent later, so after it
    b.send(make_frame(0x050, 1, 5));

    const std::uint32_t ids[] = {0x050, 0x100, 0x100, 0x200, 0x300};
    const std::uint8_t tags[] = {5, 2, 4, 3, 1};
    for (int i = 0; i < 5; ++i) {
        CHECK(status_is(CanStatus::Ok, listener.receive(rx)));
        CHECK_EQUAL(ids[i], rx.id);
        CHECK_EQUAL(tags[i], rx.data[0]);
    }
    CHECK(status_is(CanStatus::Empty, listener.receive(rx)));
}

TEST(LoopbackDelivery, EarlierInstantGoesFirstEvenWithHigherIdentifier) {
    // On an ideal bus a frame is on the wire the instant it is queued; a
    // later, higher-priority frame cannot overtake it.
    LoopbackBus bus(clock);
    LoopbackPort a(bus), listener(bus);
    a.send(make_frame(0x700));
    clock.advance_by(1);
    a.send(make_frame(0x001));
    listener.receive(rx);
    CHECK_EQUAL(0x700u, rx.id);
    listener.receive(rx);
    CHECK_EQUAL(0x001u, rx.id);
}

TEST(LoopbackDelivery, StandardBeatsExtendedWithSameBaseIdAndLowerBaseIdBeatsBoth) {
    LoopbackBus bus(clock);
    LoopbackPort a(bus), listener(bus);
    a.send(make_frame(0x100u << 18, 1, 0, true));   // extended, base ID 0x100
    a.send(make_frame(0x100, 1, 0, false));         // standard 0x100
    a.send(make_frame(0x0FFu << 18, 1, 0, true));   // extended, base ID 0x0FF
    listener.receive(rx);
    CHECK(rx.extended);
    CHECK_EQUAL(0x0FFu << 18, rx.id);
    listener.receive(rx);
    CHECK_FALSE(rx.extended);
    CHECK_EQUAL(0x100u, rx.id);
    listener.receive(rx);
    CHECK(rx.extended);
    CHECK_EQUAL(0x100u << 18, rx.id);
}

TEST(LoopbackDelivery, StandardFiltersSelectFramesAndCountZeroAcceptsAll) {
    LoopbackBus bus(clock);
    LoopbackPort tx(bus), rxp(bus);
    const CanFilter filters[] = {{0x120, 0x7F0}, {0x300, 0x7FF}};
    CHECK(status_is(CanStatus::Ok, rxp.set_filters(filters, 2)));
    for (std::uint32_t id : {0x11Fu, 0x120u, 0x12Fu, 0x130u, 0x300u, 0x301u}) tx.send(make_frame(id));

    const std::uint32_t expected[] = {0x120, 0x12F, 0x300};
    for (std::uint32_t id : expected) {
        CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));
        CHECK_EQUAL(id, rx.id);
    }
    CHECK(status_is(CanStatus::Empty, rxp.receive(rx)));

    CHECK(status_is(CanStatus::Ok, rxp.set_filters(nullptr, 0)));
    tx.send(make_frame(0x11F));
    tx.send(make_frame(0x5AA));
    CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));
    CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));
}

TEST(LoopbackDelivery, StandardAndExtendedFiltersDoNotAlias) {
    LoopbackBus bus(clock);
    LoopbackPort tx(bus), std_only(bus), ext_only(bus);
    const CanFilter std_filter[] = {{0x123, 0x7FF}};
    const CanFilter ext_filter[] = {{0x123, hal::kCanExtIdMask, true}};
    std_only.set_filters(std_filter, 1);
    ext_only.set_filters(ext_filter, 1);
    tx.send(make_frame(0x123, 1, 0, false));
    tx.send(make_frame(0x123, 1, 0, true));

    CHECK(status_is(CanStatus::Ok, std_only.receive(rx)));
    CHECK_FALSE(rx.extended);
    CHECK(status_is(CanStatus::Empty, std_only.receive(rx)));
    CHECK(status_is(CanStatus::Ok, ext_only.receive(rx)));
    CHECK(rx.extended);
    CHECK(status_is(CanStatus::Empty, ext_only.receive(rx)));
}

TEST(LoopbackDelivery, TooManyOrMalformedFiltersAreRefusedAndOldOnesKept) {
    LoopbackBus bus(clock);
    LoopbackPort tx(bus), rxp(bus);
    CanFilter many[LoopbackPort::kMaxFilters + 1];
    for (auto& f : many) f = CanFilter{0x7FF, 0x7FF};
    CHECK(status_is(CanStatus::Ok, rxp.set_filters(many, LoopbackPort::kMaxFilters)));
    CHECK(status_is(CanStatus::TooMany, rxp.set_filters(many, LoopbackPort::kMaxFilters + 1)));
    CHECK(status_is(CanStatus::Invalid, rxp.set_filters(nullptr, 1)));
    const CanFilter too_wide[] = {{0x40000000u, 0xFFFFFFFFu}};
    CHECK(status_is(CanStatus::Invalid, rxp.set_filters(too_wide, 1)));

    tx.send(make_frame(0x001));
    tx.send(make_frame(0x7FF));
    CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));  // the 16 accepted filters still apply
    CHECK_EQUAL(0x7FFu, rx.id);
    CHECK(status_is(CanStatus::Empty, rxp.receive(rx)));
}

TEST(LoopbackDelivery, MalformedFramesAreRejectedAndCounted) {
    LoopbackBus bus(clock);
    LoopbackPort tx(bus), rxp(bus);
    CHECK(status_is(CanStatus::Invalid, tx.send(make_frame(0x100, 9))));
    CHECK(status_is(CanStatus::Invalid, tx.send(make_frame(0x800, 8))));              // too wide for 11 bits
    CHECK(status_is(CanStatus::Invalid, tx.send(make_frame(0x20000000u, 8, 0, true))));  // > 29 bits
    CHECK(status_is(CanStatus::Ok, tx.send(make_frame(0x800, 8, 0, true))));          // fine as extended
    CHECK_EQUAL(3u, tx.counters().tx_invalid);
    CHECK_EQUAL(1u, tx.counters().tx_frames);
    CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));
    CHECK(rx.extended);
    CHECK(status_is(CanStatus::Empty, rxp.receive(rx)));
}

TEST(LoopbackDelivery, RxFifoOverflowDropsNewestAndCounts) {
    LoopbackBusConfig config;
    config.rx_fifo_capacity = 4;
    LoopbackBus bus(clock, config);
    LoopbackPort tx(bus), rxp(bus);
    for (std::uint8_t i = 0; i < 10; ++i) CHECK(status_is(CanStatus::Ok, tx.send(make_frame(0x100, 1, i))));

    for (std::uint8_t i = 0; i < 4; ++i) {
        CHECK(status_is(CanStatus::Ok, rxp.receive(rx)));
        CHECK_EQUAL(i, rx.data[0]);  // the oldest four survive
    }
    CHECK(status_is(CanStatus::Empty, rxp.receive(rx)));
    CHECK_EQUAL(6u, rxp.counters().rx_overruns);
    CHECK_EQUAL(4u, rxp.counters().rx_frames);
}

TEST(LoopbackDelivery, FullPendingPoolReturnsTxFullAndCounts) {
    LoopbackBusConfig config;
    config.pending_capacity = 4;
    LoopbackBus bus(clock, config);
    LoopbackPort a(bus), b(bus);
    for (int i = 0; i < 3; ++i) CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::Ok, b.send(make_frame(0x101))));
    CHECK(status_is(CanStatus::TxFull, a.send(make_frame(0x102))));
    CHECK(status_is(CanStatus::TxFull, b.send(make_frame(0x103))));
    CHECK_EQUAL(1u, a.counters().tx_dropped_full);
    CHECK_EQUAL(1u, b.counters().tx_dropped_full);
    CHECK_EQUAL(4u, bus.pending());

    bus.process();  // delivery frees the pool
    CHECK_EQUAL(0u, bus.pending());
    CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x104))));
}

TEST(LoopbackDelivery, PerPortQueueLimitOnlyStopsThatPort) {
    LoopbackBusConfig config;
    config.tx_queue_limit = 2;
    LoopbackBus bus(clock, config);
    LoopbackPort a(bus), b(bus);
    CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::TxFull, a.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::Ok, b.send(make_frame(0x101))));
    CHECK_EQUAL(1u, a.counters().tx_dropped_full);
    CHECK_EQUAL(0u, b.counters().tx_dropped_full);
}

TEST(LoopbackDelivery, FramesOfEarlierInstantsAreSettledBySendSoThePoolDoesNotClog) {
    // A node that only transmits, with nobody receiving, must not fill the pool.
    LoopbackBusConfig config;
    config.pending_capacity = 2;
    LoopbackBus bus(clock, config);
    LoopbackPort a(bus), b(bus);
    for (int i = 0; i < 100; ++i) {
        CHECK(status_is(CanStatus::Ok, a.send(make_frame(0x100))));
        clock.advance_by(1000);
    }
    CHECK_EQUAL(0u, a.counters().tx_dropped_full);
    int received = 0;
    while (b.receive(rx) == CanStatus::Ok) ++received;
    CHECK_EQUAL(100, received);
}

TEST(LoopbackDelivery, BusFullOfPortsLeavesExtraPortDetachedAndFailingCleanly) {
    LoopbackBusConfig config;
    config.max_ports = 2;
    LoopbackBus bus(clock, config);
    LoopbackPort a(bus), b(bus), extra(bus);
    CHECK(a.attached());
    CHECK_FALSE(extra.attached());
    CHECK(status_is(CanStatus::IoError, extra.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::IoError, extra.receive(rx)));
    CHECK_EQUAL(2u, extra.counters().io_errors);
    CHECK_EQUAL(2u, bus.attached_ports());
}

TEST(LoopbackDelivery, DestroyedPortFreesItsSlotAndDropsItsUnsentFrames) {
    LoopbackBusConfig config;
    config.max_ports = 2;
    LoopbackBus bus(clock, config);
    LoopbackPort listener(bus);
    {
        LoopbackPort gone(bus);
        gone.send(make_frame(0x100));
        CHECK_EQUAL(2u, bus.attached_ports());
    }
    // The frame was sent at t = 0 and the port left at t = 0 on an ideal bus:
    // it completed before the detach, so it was heard.
    CHECK(status_is(CanStatus::Ok, listener.receive(rx)));
    CHECK_EQUAL(1u, bus.attached_ports());
    LoopbackPort again(bus);
    CHECK(again.attached());
}

TEST(LoopbackDelivery, PortOutlivingItsBusFailsWithIoErrorInsteadOfCrashing) {
    auto* bus = new LoopbackBus(clock);
    LoopbackPort port(*bus);
    delete bus;
    CHECK_FALSE(port.attached());
    CHECK(status_is(CanStatus::IoError, port.send(make_frame(0x100))));
    CHECK(status_is(CanStatus::IoError, port.receive(rx)));
}

TEST(LoopbackDelivery, ReceiveUntilNeverAdvancesTimeAndTimesOutWhenNothingIsDelivered) {
    LoopbackBus bus(clock);
    LoopbackPort a(bus), b(bus);
    CHECK(status_is(CanStatus::Timeout, b.receive_until(rx, 1000000)));
    CHECK_EQUAL(0u, clock.now_ns());
    a.send(make_frame(0x42));
    CHECK(status_is(CanStatus::Ok, b.receive_until(rx, 1000000)));
    CHECK_EQUAL(0x42u, rx.id);
}
