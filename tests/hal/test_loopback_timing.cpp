// Bit-time model of the LoopbackBus: worst-case stuffed frame lengths, frames
// visible only at the end of transmission, no preemption, bus-load statistics.
#include "frame_helpers.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"

#include "CppUTest/TestHarness.h"

using hal::CanFrame;
using hal::CanStatus;
using hal::kNsPerUs;
using hal::TimeNs;
using hal::loopback::LoopbackBus;
using hal::loopback::LoopbackBusConfig;
using hal::loopback::LoopbackPort;
using hal::loopback::SimClock;
using hal_test::make_frame;

namespace {
LoopbackBusConfig at_bit_rate(std::uint32_t bps) {
    LoopbackBusConfig c;
    c.bit_rate_bps = bps;
    return c;
}
}  // namespace

TEST_GROUP(LoopbackTiming) {
    SimClock clock;
    CanFrame rx;
};

TEST(LoopbackTiming, FrameBitsMatchWorstCaseStuffingFormula) {
    CHECK_EQUAL(135u, LoopbackBus::frame_bits(8, false));
    CHECK_EQUAL(55u, LoopbackBus::frame_bits(0, false));
    CHECK_EQUAL(160u, LoopbackBus::frame_bits(8, true));
    CHECK_EQUAL(80u, LoopbackBus::frame_bits(0, true));
    // For 11-bit IDs it equals the DBC budget rule 55 + 10 s (docs/design.md §5).
    for (std::uint8_t s = 0; s <= 8; ++s) CHECK_EQUAL(55u + 10u * s, LoopbackBus::frame_bits(s, false));
}

TEST(LoopbackTiming, IdealBusTakesNoTime) {
    LoopbackBus bus(clock);
    CHECK_EQUAL(0u, bus.frame_time_ns(make_frame(0x100, 8)));
}

TEST(LoopbackTiming, EightByteFrameAtOneMbitArrivesExactly135usAfterItStarted) {
    LoopbackBus bus(clock, at_bit_rate(1000000));
    LoopbackPort tx(bus), rxp(bus);
    clock.advance_to(1000 * kNsPerUs);
    tx.send(make_frame(0x100, 8));

    clock.advance_to(1135 * kNsPerUs - 1);
    CHECK(CanStatus::Empty == rxp.receive(rx));  // still on the wire
    clock.advance_to(1135 * kNsPerUs);
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(1135 * kNsPerUs, rxp.last_rx_delivery_ns());
}

TEST(LoopbackTiming, TwoFramesQueuedTogetherGoBackToBackLowerIdFirst) {
    LoopbackBus bus(clock, at_bit_rate(1000000));
    LoopbackPort tx(bus), rxp(bus);
    tx.send(make_frame(0x200, 8));
    tx.send(make_frame(0x100, 8));

    clock.advance_to(135 * kNsPerUs);
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(0x100u, rx.id);
    CHECK_EQUAL(135 * kNsPerUs, rxp.last_rx_delivery_ns());
    CHECK(CanStatus::Empty == rxp.receive(rx));

    clock.advance_to(270 * kNsPerUs);
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(0x200u, rx.id);
    CHECK_EQUAL(270 * kNsPerUs, rxp.last_rx_delivery_ns());
}

TEST(LoopbackTiming, HigherPriorityFrameQueuedWhileBusIsBusyDoesNotPreempt) {
    LoopbackBus bus(clock, at_bit_rate(1000000));
    LoopbackPort a(bus), b(bus), rxp(bus);
    a.send(make_frame(0x300, 8));
    clock.advance_to(10 * kNsPerUs);
    b.send(make_frame(0x100, 8));

    clock.advance_to(1000 * kNsPerUs);
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(0x300u, rx.id);
    CHECK_EQUAL(135 * kNsPerUs, rxp.last_rx_delivery_ns());
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(0x100u, rx.id);
    CHECK_EQUAL(270 * kNsPerUs, rxp.last_rx_delivery_ns());
}

TEST(LoopbackTiming, FrameQueuedDuringTransmissionWinsTheNextArbitration) {
    LoopbackBus bus(clock, at_bit_rate(1000000));
    LoopbackPort a(bus), b(bus), rxp(bus);
    a.send(make_frame(0x300, 8));
    a.send(make_frame(0x200, 8));  // wins at t = 0
    clock.advance_to(50 * kNsPerUs);
    b.send(make_frame(0x100, 8));  // waits, then beats 0x300 at t = 135 us

    clock.advance_to(1000 * kNsPerUs);
    const std::uint32_t ids[] = {0x200, 0x100, 0x300};
    const TimeNs at_us[] = {135, 270, 405};
    for (int i = 0; i < 3; ++i) {
        CHECK(CanStatus::Ok == rxp.receive(rx));
        CHECK_EQUAL(ids[i], rx.id);
        CHECK_EQUAL(at_us[i] * kNsPerUs, rxp.last_rx_delivery_ns());
    }
}

TEST(LoopbackTiming, PollingAReceiverDoesNotChangeTheOutcome) {
    // A frame queued at the very instant the bus goes idle contends in that
    // arbitration, whether or not someone received at that instant first.
    for (int poll_first = 0; poll_first < 2; ++poll_first) {
        SimClock c;
        LoopbackBus bus(c, at_bit_rate(1000000));
        LoopbackPort a(bus), b(bus), rxp(bus);
        a.send(make_frame(0x300, 8));
        a.send(make_frame(0x200, 8));
        c.advance_to(135 * kNsPerUs);
        if (poll_first != 0) {
            CHECK(CanStatus::Ok == rxp.receive(rx));
            CHECK_EQUAL(0x200u, rx.id);
        }
        b.send(make_frame(0x100, 8));
        c.advance_to(1000 * kNsPerUs);
        if (poll_first == 0) {
            CHECK(CanStatus::Ok == rxp.receive(rx));
            CHECK_EQUAL(0x200u, rx.id);
        }
        CHECK(CanStatus::Ok == rxp.receive(rx));
        CHECK_EQUAL(0x100u, rx.id);
        CHECK_EQUAL(270 * kNsPerUs, rxp.last_rx_delivery_ns());
    }
}

TEST(LoopbackTiming, BusyTimeIsTheSumOfFrameTimes) {
    LoopbackBus bus(clock, at_bit_rate(1000000));
    LoopbackPort tx(bus), rxp(bus);
    tx.send(make_frame(0x100, 8));  // 135 us
    tx.send(make_frame(0x101, 0));  //  55 us
    tx.send(make_frame(0x102, 3));  //  85 us
    clock.advance_to(10000 * kNsPerUs);
    tx.send(make_frame(0x103, 8, 0, true));  // 160 us, after an idle gap
    clock.advance_to(20000 * kNsPerUs);
    bus.process();

    const LoopbackBus::Stats s = bus.stats();
    CHECK_EQUAL(4u, s.frames_delivered);
    CHECK_EQUAL((135 + 55 + 85 + 160) * kNsPerUs, s.busy_ns);
    CHECK_EQUAL(10160 * kNsPerUs, s.last_delivery_ns);
}

TEST(LoopbackTiming, HalfTheBitRateDoublesFrameTimes) {
    LoopbackBus bus(clock, at_bit_rate(500000));
    LoopbackPort tx(bus), rxp(bus);
    CHECK_EQUAL(270 * kNsPerUs, bus.frame_time_ns(make_frame(0x100, 8)));
    tx.send(make_frame(0x200, 8));
    tx.send(make_frame(0x100, 8));
    clock.advance_to(270 * kNsPerUs - 1);
    CHECK(CanStatus::Empty == rxp.receive(rx));
    clock.advance_to(540 * kNsPerUs);
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(270 * kNsPerUs, rxp.last_rx_delivery_ns());
    CHECK(CanStatus::Ok == rxp.receive(rx));
    CHECK_EQUAL(540 * kNsPerUs, rxp.last_rx_delivery_ns());
    CHECK_EQUAL(540 * kNsPerUs, bus.stats().busy_ns);
}

TEST(LoopbackTiming, FrameTimeRoundsUpAtRatesThatDoNotDivideASecond) {
    LoopbackBus bus(clock, at_bit_rate(83333));
    // 135 bits / 83333 bit/s = 1620006.48 ns: never shorter than the bits.
    CHECK_EQUAL(1620007u, bus.frame_time_ns(make_frame(0x100, 8)));
}
