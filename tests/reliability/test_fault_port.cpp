// FaultInjectingPort (sim_host/faults): the receive-side faults of the vcan processes. Checked
// against the frames an inner port was given: nothing appears that was not sent (but for the
// injected bit flips), every loss, flip, copy, delay and reordering is counted, the same seed
// draws the same, and each corrupted frame fails the E2E CRC.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/e2e.hpp"
#include "faults/fault_injecting_port.hpp"
#include "faults/fault_spec.hpp"
#include "hal/loopback/sim_clock.hpp"

#include "CppUTest/TestHarness.h"

using fleet::sim::FaultInjectingPort;
using hal::CanFrame;
using hal::CanStatus;
using hal::loopback::FaultRates;

namespace {

// An inner port that serves a script of frames; waiting moves the simulated clock to the deadline.
class ScriptPort final : public hal::CanPort {
public:
    explicit ScriptPort(hal::loopback::SimClock& clock) : clock_(clock) {}
    std::vector<CanFrame> frames;
    std::size_t next = 0;
    CanStatus send(const CanFrame&) override { return CanStatus::Ok; }
    CanStatus receive(CanFrame& out) override {
        if (next >= frames.size()) return CanStatus::Empty;
        out = frames[next++];
        return CanStatus::Ok;
    }
    CanStatus receive_until(CanFrame& out, hal::TimeNs deadline_ns) override {
        if (receive(out) == CanStatus::Ok) return CanStatus::Ok;
        clock_.advance_to(deadline_ns);
        return CanStatus::Timeout;
    }
    CanStatus set_filters(const hal::CanFilter*, std::size_t) override { return CanStatus::Ok; }
    hal::CanErrorCounters counters() const override { return {}; }

private:
    hal::loopback::SimClock& clock_;
};

// Frame k: ID 0x100 + k % 32, data = k (little-endian) and a valid E2E CRC in byte 0.
CanFrame numbered(std::uint32_t k) {
    CanFrame f;
    f.id = 0x100u + k % 32u;
    f.dlc = 8;
    for (int b = 0; b < 4; ++b) f.data[2 + b] = static_cast<std::uint8_t>(k >> (8 * b));
    f.data[0] = fleet::core::e2e_crc(f.id, f.data, f.dlc);
    return f;
}

std::uint32_t number_of(const CanFrame& f) {
    std::uint32_t k = 0;
    for (int b = 0; b < 4; ++b) k |= static_cast<std::uint32_t>(f.data[2 + b]) << (8 * b);
    return k;
}

bool crc_ok(const CanFrame& f) { return f.data[0] == fleet::core::e2e_crc(f.id, f.data, f.dlc); }

int bits_differ(const CanFrame& a, const CanFrame& b) {
    int n = a.id != b.id || a.dlc != b.dlc ? 100 : 0;
    for (int i = 0; i < 8; ++i) n += __builtin_popcount(static_cast<unsigned>(a.data[i] ^ b.data[i]));
    return n;
}

struct Rig {
    hal::loopback::SimClock clock{1000};
    ScriptPort inner{clock};
    std::vector<CanFrame> served;

    explicit Rig(std::uint32_t n) {
        for (std::uint32_t k = 0; k < n; ++k) inner.frames.push_back(numbered(k));
    }
    // Serves everything, 100 us of simulated time per frame, waiting for held frames.
    void drain(FaultInjectingPort& p) {
        CanFrame f;
        for (int idle = 0; idle < 1000; ++idle) {
            if (p.receive_until(f, clock.now_ns() + 10 * hal::kNsPerMs) == CanStatus::Ok) {
                served.push_back(f);
                clock.advance_by(100 * hal::kNsPerUs);
                idle = 0;
            } else if (p.held() == 0 && inner.next >= inner.frames.size()) {
                return;
            }
        }
    }
};

FaultRates rates(double loss, double corrupt, double duplicate, double delay, double reorder, std::uint64_t seed = 5) {
    FaultRates r;
    r.loss = loss;
    r.corrupt = corrupt;
    r.duplicate = duplicate;
    r.delay = delay;
    r.delay_max_ns = 3 * hal::kNsPerMs;
    r.reorder = reorder;
    r.seed = seed;
    return r;
}

}  // namespace

TEST_GROUP(FaultPort){};

TEST(FaultPort, WithoutFaultsEveryFrameComesThroughInOrder) {
    Rig rig(500);
    FaultInjectingPort port(rig.inner, rig.clock, FaultRates{});
    rig.drain(port);
    LONGS_EQUAL(500, rig.served.size());
    for (std::uint32_t k = 0; k < 500; ++k) LONGS_EQUAL(0, bits_differ(rig.served[k], numbered(k)));
    LONGS_EQUAL(0, port.fault_counts().draws);
}

TEST(FaultPort, EveryDeliveryIsAccountedFor) {
    Rig rig(20000);
    FaultInjectingPort port(rig.inner, rig.clock, rates(0.05, 0.01, 0.01, 0.02, 0.01));
    rig.drain(port);
    const hal::loopback::FaultCounts& c = port.fault_counts();
    LONGS_EQUAL(20000, c.draws);
    // Served = drawn - lost + copies; none served early at these rates.
    LONGS_EQUAL(c.draws - c.lost + c.duplicated, rig.served.size());
    LONGS_EQUAL(rig.served.size(), port.served());
    LONGS_EQUAL(0, port.served_early());
    // The rates come out near what was asked (20 000 draws; 5 sigma).
    CHECK(c.lost > 800 && c.lost < 1200);
    CHECK(c.corrupted > 120 && c.corrupted < 290);
    CHECK(c.duplicated > 120 && c.duplicated < 290);
    CHECK(c.delayed > 290 && c.delayed < 520);
    CHECK(c.reordered > 120 && c.reordered < 290);
    // Each served frame is a sent one, unchanged or with exactly one bit flipped, and every
    // flipped one fails the CRC; the flipped frames counted are exactly those.
    std::vector<int> times(20000, 0);
    std::uint64_t flipped = 0;
    for (const CanFrame& f : rig.served) {
        // A flip may hit the number bytes, so the original is found by the closest sent frame.
        std::uint32_t k = number_of(f);
        if (k >= 20000 || bits_differ(f, numbered(k)) > 1) {
            for (std::uint32_t j = 0; j < 20000; ++j) {
                if (bits_differ(f, numbered(j)) == 1) {
                    k = j;
                    break;
                }
            }
        }
        const int d = bits_differ(f, numbered(k));
        CHECK(d <= 1);
        if (d == 1) {
            ++flipped;
            CHECK_FALSE(crc_ok(f));
        }
        ++times[k];
    }
    LONGS_EQUAL(port.corrupted_served(), flipped);
    int lost = 0, twice = 0;
    for (int n : times) {
        CHECK(n <= 2);
        lost += n == 0;
        twice += n == 2;
    }
    LONGS_EQUAL(c.lost, lost);
    LONGS_EQUAL(c.duplicated, twice);
}

TEST(FaultPort, ADelayedFrameIsPassedAndComesAfterItsDelay) {
    Rig rig(2);
    FaultRates r = rates(0, 0, 0, 1.0, 0);  // every frame delayed by 1 ns .. 3 ms
    FaultInjectingPort port(rig.inner, rig.clock, r);
    CanFrame f;
    LONGS_EQUAL(static_cast<int>(CanStatus::Empty), static_cast<int>(port.receive(f)));  // both held
    LONGS_EQUAL(2, port.held());
    LONGS_EQUAL(0, port.served());
    const hal::TimeNs start = rig.clock.now_ns();
    rig.drain(port);
    LONGS_EQUAL(2, rig.served.size());
    CHECK(rig.clock.now_ns() > start);
    CHECK(rig.clock.now_ns() <= start + 3 * hal::kNsPerMs + 10 * hal::kNsPerMs);
    LONGS_EQUAL(2, port.fault_counts().delayed);
}

TEST(FaultPort, AReorderedFrameComesAfterTheNextOne) {
    Rig rig(3000);
    FaultInjectingPort port(rig.inner, rig.clock, rates(0, 0, 0, 0, 0.05));
    rig.drain(port);
    LONGS_EQUAL(3000, rig.served.size());
    int swaps = 0;
    for (std::size_t i = 0; i + 1 < rig.served.size(); ++i) {
        if (number_of(rig.served[i]) > number_of(rig.served[i + 1])) {
            ++swaps;
            LONGS_EQUAL(number_of(rig.served[i]), number_of(rig.served[i + 1]) + 1);  // only neighbours swap
        }
    }
    // Every reordered frame passed by its successor, but for a run of two reordered in a row,
    // where the second holds the first back once more (it is then passed by two).
    CHECK(swaps > 0);
    CHECK(swaps <= static_cast<int>(port.fault_counts().reordered));
}

TEST(FaultPort, AReorderedLastFrameIsServedAfterTheHold) {
    Rig rig(1);
    FaultInjectingPort port(rig.inner, rig.clock, rates(0, 0, 0, 0, 1.0), 2 * hal::kNsPerMs);
    CanFrame f;
    LONGS_EQUAL(static_cast<int>(CanStatus::Empty), static_cast<int>(port.receive(f)));
    const hal::TimeNs start = rig.clock.now_ns();
    LONGS_EQUAL(static_cast<int>(CanStatus::Ok), static_cast<int>(port.receive_until(f, start + hal::kNsPerS)));
    LONGS_EQUAL(start + 2 * hal::kNsPerMs, rig.clock.now_ns());
    LONGS_EQUAL(0, number_of(f));
}

TEST(FaultPort, TheSameSeedDrawsTheSame) {
    Rig a(3000), b(3000), c(3000);
    FaultInjectingPort pa(a.inner, a.clock, rates(0.05, 0.01, 0.01, 0.02, 0.01, 9));
    FaultInjectingPort pb(b.inner, b.clock, rates(0.05, 0.01, 0.01, 0.02, 0.01, 9));
    FaultInjectingPort pc(c.inner, c.clock, rates(0.05, 0.01, 0.01, 0.02, 0.01, 10));
    a.drain(pa);
    b.drain(pb);
    c.drain(pc);
    LONGS_EQUAL(a.served.size(), b.served.size());
    for (std::size_t i = 0; i < a.served.size(); ++i) LONGS_EQUAL(0, bits_differ(a.served[i], b.served[i]));
    bool differs = a.served.size() != c.served.size();
    for (std::size_t i = 0; !differs && i < a.served.size(); ++i) differs = bits_differ(a.served[i], c.served[i]) != 0;
    CHECK(differs);
}

TEST_GROUP(FaultSpec){};

TEST(FaultSpec, ReadsEveryKeyAndFormatsItBack) {
    FaultRates r;
    std::string error;
    CHECK(fleet::sim::parse_fault_spec("loss=0.05,corrupt=0.01,duplicate=0.02,delay=0.1,delay_max_ms=3,reorder=0.03,seed=7",
                                       r, error));
    DOUBLES_EQUAL(0.05, r.loss, 0);
    DOUBLES_EQUAL(0.01, r.corrupt, 0);
    DOUBLES_EQUAL(0.02, r.duplicate, 0);
    DOUBLES_EQUAL(0.1, r.delay, 0);
    LONGS_EQUAL(3 * hal::kNsPerMs, r.delay_max_ns);
    DOUBLES_EQUAL(0.03, r.reorder, 0);
    LONGS_EQUAL(7, r.seed);
    FaultRates back;
    CHECK(fleet::sim::parse_fault_spec(fleet::sim::format_fault_spec(r), back, error));
    DOUBLES_EQUAL(r.loss, back.loss, 0);
    LONGS_EQUAL(r.delay_max_ns, back.delay_max_ns);
    LONGS_EQUAL(r.seed, back.seed);
}

TEST(FaultSpec, RejectsWhatItCannotUseWithAReason) {
    const char* bad[] = {"loss=1.5", "loss=-0.1", "loss=nan", "loss=", "loss", "drop=0.1", "delay=0.1",
                         "seed=1.5", "delay_max_ms=5000", "loss=0.1,,corrupt=0.1"};
    for (const char* text : bad) {
        FaultRates r;
        r.loss = 0.25;
        std::string error;
        CHECK_FALSE_TEXT(fleet::sim::parse_fault_spec(text, r, error), text);
        CHECK_TEXT(error.find("--faults") == 0, text);
        DOUBLES_EQUAL(0.25, r.loss, 0);  // unchanged
    }
}

TEST(FaultSpec, EachProcessDrawsItsOwnStream) {
    const std::uint64_t a = fleet::sim::fault_seed_for(3, "uav", 0), b = fleet::sim::fault_seed_for(3, "uav", 1),
                        c = fleet::sim::fault_seed_for(3, "ugv", 0), d = fleet::sim::fault_seed_for(4, "uav", 0);
    CHECK(a != b && a != c && a != d && b != c);
    LONGS_EQUAL(a, fleet::sim::fault_seed_for(3, "uav", 0));
}
