// A scripted multi-node scenario on the loopback bus gives the same frames at
// the same instants every time, and the steady state never allocates.
#include <cstring>

#include "alloc_counter.hpp"
#include "frame_helpers.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"

#include "CppUTest/TestHarness.h"

using hal::CanFilter;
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

constexpr int kNodes = 5;
constexpr int kMaxRecords = 4096;

struct Record {
    int receiver;
    std::uint32_t id;
    std::uint8_t dlc;
    std::uint8_t data0;
    TimeNs delivered_ns;
};

struct Log {
    Record records[kMaxRecords];
    int count = 0;
};

// 40 ticks of 1 ms; every node sends 1..3 frames of pseudo-random ID and
// length at pseudo-random instants, then everyone drains its port every 100 us.
void run_scenario(Log& log) {
    SimClock clock;
    LoopbackBusConfig config;
    config.bit_rate_bps = 1000000;
    LoopbackBus bus(clock, config);
    LoopbackPort p0(bus), p1(bus), p2(bus), p3(bus), p4(bus);
    LoopbackPort* ports[kNodes] = {&p0, &p1, &p2, &p3, &p4};
    const CanFilter odd_only[] = {{0x001, 0x001}};
    p4.set_filters(odd_only, 1);

    std::uint32_t lcg = 12345u;
    auto next = [&lcg]() {
        lcg = lcg * 1664525u + 1013904223u;
        return lcg >> 8;
    };
    for (int tick = 0; tick < 40; ++tick) {
        const TimeNs tick_start = static_cast<TimeNs>(tick) * 1000 * kNsPerUs;
        for (int slice = 0; slice < 10; ++slice) {
            clock.advance_to(tick_start + static_cast<TimeNs>(slice) * 100 * kNsPerUs);
            for (int n = 0; n < kNodes; ++n) {
                if (next() % 4 != 0) continue;
                const std::uint32_t frames = 1 + next() % 3;
                for (std::uint32_t k = 0; k < frames; ++k) {
                    ports[n]->send(make_frame(next() % 0x800, static_cast<std::uint8_t>(next() % 9),
                                              static_cast<std::uint8_t>(n)));
                }
            }
            for (int n = 0; n < kNodes; ++n) {
                CanFrame rx;
                while (ports[n]->receive(rx) == CanStatus::Ok && log.count < kMaxRecords) {
                    log.records[log.count++] = {n, rx.id, rx.dlc, rx.data[0], ports[n]->last_rx_delivery_ns()};
                }
            }
        }
    }
}

}  // namespace

TEST_GROUP(LoopbackDeterminism){};

TEST(LoopbackDeterminism, SameScriptGivesIdenticalFramesAndDeliveryTimes) {
    static Log first;
    static Log second;
    first.count = 0;
    second.count = 0;
    run_scenario(first);
    run_scenario(second);

    CHECK(first.count > 500);  // the scenario really exercised the bus
    CHECK(first.count < kMaxRecords);
    LONGS_EQUAL(first.count, second.count);
    for (int i = 0; i < first.count; ++i) {
        const Record& a = first.records[i];
        const Record& b = second.records[i];
        CHECK_EQUAL(a.receiver, b.receiver);
        CHECK_EQUAL(a.id, b.id);
        CHECK_EQUAL(a.dlc, b.dlc);
        CHECK_EQUAL(a.data0, b.data0);
        CHECK_EQUAL(a.delivered_ns, b.delivered_ns);
    }
}

TEST(LoopbackDeterminism, DeliveriesToOneReceiverAreSpacedByAtLeastAFrameTime) {
    static Log log;
    log.count = 0;
    run_scenario(log);
    TimeNs last = 0;
    for (int i = 0; i < log.count; ++i) {
        const Record& r = log.records[i];
        if (r.receiver != 0) continue;
        const TimeNs frame_ns = LoopbackBus::frame_bits(r.dlc, false) * kNsPerUs;  // 1 bit = 1 us
        CHECK(r.delivered_ns >= last + frame_ns);
        last = r.delivered_ns;
    }
}

TEST(LoopbackDeterminism, SteadyStateSendReceiveNeverAllocates) {
    SimClock clock;
    LoopbackBusConfig config;
    config.bit_rate_bps = 1000000;
    LoopbackBus bus(clock, config);
    LoopbackPort a(bus), b(bus), c(bus);
    const CanFilter filters[] = {{0x100, 0x700}};
    c.set_filters(filters, 1);

    fleet::test::AllocationWindow window;
    CanFrame rx;
    int received = 0;
    for (int i = 0; i < 1000; ++i) {
        a.send(make_frame(static_cast<std::uint32_t>(0x100 + i % 64), 8, static_cast<std::uint8_t>(i)));
        b.send(make_frame(static_cast<std::uint32_t>(0x300 + i % 64), 2));
        clock.advance_by(300 * kNsPerUs);
        while (b.receive(rx) == CanStatus::Ok) ++received;
        while (c.receive_until(rx, clock.now_ns()) == CanStatus::Ok) ++received;
        while (a.receive(rx) == CanStatus::Ok) ++received;
        (void)bus.stats();
    }
    LONGS_EQUAL(0, static_cast<long>(window.allocations()));
    CHECK_EQUAL(3000, received);  // b and c hear a's 1000, a hears b's 1000
}
