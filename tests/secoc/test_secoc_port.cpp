// The SecOC port decorator (firmware/secoc/secoc_port.hpp) over the loopback bus: a sender
// and a receiver each behind a SecOcPort, and an intruder on the raw bus without the key.
// Authentic frames pass unchanged; altered payload or ID, a wrong key, a replay from an
// earlier tick, a duplicate and a missing authenticator are each rejected and counted under
// their reason; unprotected frames pass; SYNC freshness is its own, strictly advancing tick.
#include <cstdint>
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "core/secoc.hpp"
#include "fleet_can/codecs.hpp"
#include "fleet_can/secoc_plan.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "secoc/secoc_port.hpp"

#include "CppUTest/TestHarness.h"

using namespace fleet;

namespace {

core::SecOcKey key_of(std::uint8_t first) {
    core::SecOcKey k{};
    for (std::uint8_t i = 0; i < 16; ++i) k.bytes[i] = static_cast<std::uint8_t>(first + 17u * i);
    return k;
}

hal::CanFrame sync_frame(std::uint32_t tick, std::uint8_t alive, std::uint8_t phase = 0) {
    can::SimSync s;
    s.tick = tick;
    s.tick_period_ms = 100;
    s.phase = phase;
    s.alive_counter = alive;
    hal::CanFrame f;
    CHECK(can::encode(s, 0, f) == core::CodecStatus::Ok);
    return f;
}

hal::CanFrame setpoint_frame(std::uint8_t ugv, float vx, std::uint8_t alive, std::uint8_t echo) {
    can::UgvSetpoint m;
    m.vel_x_mps = vx;
    m.vel_y_mps = 0.5f;
    m.tick_echo = echo;
    m.alive_counter = alive;
    hal::CanFrame f;
    CHECK(can::encode(m, ugv, f) == core::CodecStatus::Ok);
    return f;
}

bool same(const hal::CanFrame& a, const hal::CanFrame& b) {
    return a.id == b.id && a.dlc == b.dlc && a.extended == b.extended && std::memcmp(a.data, b.data, a.dlc) == 0;
}

struct Bench {
    hal::loopback::SimClock clock;
    hal::loopback::LoopbackBus bus{clock};
    hal::loopback::LoopbackPort tx_raw{bus}, rx_raw{bus}, intruder{bus}, tap{bus};
    secoc::SecOcPort tx{tx_raw, key_of(1)};
    secoc::SecOcPort rx{rx_raw, key_of(1)};

    std::vector<hal::CanFrame> received() {
        std::vector<hal::CanFrame> out;
        hal::CanFrame f;
        while (rx.receive(f) == hal::CanStatus::Ok) out.push_back(f);
        return out;
    }
    /// What the sender put on the bus (frames and authenticators), as the tap heard it.
    std::vector<hal::CanFrame> wire() {
        std::vector<hal::CanFrame> out;
        hal::CanFrame f;
        while (tap.receive(f) == hal::CanStatus::Ok) out.push_back(f);
        return out;
    }
    /// The time master's SYNC of `tick`, sent and taken by the receiver.
    void sync(std::uint32_t tick) {
        CHECK(tx.send(sync_frame(tick, static_cast<std::uint8_t>(tick % 16u))) == hal::CanStatus::Ok);
        const std::vector<hal::CanFrame> got = received();
        LONGS_EQUAL(1, got.size());
        LONGS_EQUAL(can::SimSync::kBaseId, got[0].id);
        LONGS_EQUAL(tick, rx.tick());
        wire();
    }
};

}  // namespace

TEST_GROUP(SecOcPort) {};

TEST(SecOcPort, AuthenticFramePassesUnchangedAfterItsAuthenticator) {
    Bench b;
    b.sync(7);
    const hal::CanFrame sp = setpoint_frame(3, 1.25f, 0, 7);
    CHECK(b.tx.send(sp) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> wire = b.wire();
    LONGS_EQUAL(2, wire.size());  // the frame, then its authenticator at ID + 0x480
    CHECK(same(wire[0], sp));
    LONGS_EQUAL(sp.id + 0x480u, wire[1].id);
    LONGS_EQUAL(core::kSecOcAuthFrameBytes, wire[1].dlc);
    LONGS_EQUAL(7, wire[1].data[0]);  // freshness bits 0..7 = the tick
    // MAC independently: SipHash-2-4 over ID (LE) | payload | tick (LE), top 32 bits, MSB first.
    std::uint8_t msg[2 + 8 + 4] = {static_cast<std::uint8_t>(sp.id & 0xFF), static_cast<std::uint8_t>(sp.id >> 8)};
    std::memcpy(msg + 2, sp.data, sp.dlc);
    const std::uint8_t fresh[4] = {7, 0, 0, 0};
    std::memcpy(msg + 2 + sp.dlc, fresh, 4);
    const core::SecOcKey k = key_of(1);
    const auto mac = static_cast<std::uint32_t>(core::siphash24(k.bytes, msg, 2u + sp.dlc + 4u) >> 32);
    LONGS_EQUAL(mac >> 24, wire[1].data[1]);
    LONGS_EQUAL(mac & 0xFFu, wire[1].data[4]);

    const std::vector<hal::CanFrame> got = b.received();
    LONGS_EQUAL(1, got.size());
    CHECK(same(got[0], sp));
    LONGS_EQUAL(2, b.rx.secoc_counters().rx_authentic);  // the SYNC and the setpoint
    LONGS_EQUAL(0, b.rx.secoc_counters().rejected());
}

TEST(SecOcPort, UnprotectedFramesPassAndOnlyProtectedOnesGetAuthenticators) {
    Bench b;
    hal::CanFrame status;
    can::UgvStatus st;
    CHECK(can::encode(st, 2, status) == core::CodecStatus::Ok);
    CHECK(b.tx.send(status) == hal::CanStatus::Ok);
    LONGS_EQUAL(1, b.wire().size());
    const std::vector<hal::CanFrame> got = b.received();
    LONGS_EQUAL(1, got.size());
    CHECK(same(got[0], status));
    LONGS_EQUAL(1, b.rx.secoc_counters().rx_passed);
    LONGS_EQUAL(0, b.tx.secoc_counters().tx_protected);
}

TEST(SecOcPort, AlteredPayloadOrIdIsRejectedAsBadMacThenUnauthenticated) {
    Bench b;
    b.sync(5);
    const hal::CanFrame sp = setpoint_frame(3, 1.0f, 0, 5);
    CHECK(b.tx.send(sp) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> wire = b.wire();
    b.received();  // the authentic pair
    // The intruder resends the pair with one payload bit flipped, and under another UGV's ID.
    hal::CanFrame altered = wire[0];
    altered.data[3] ^= 0x10u;
    hal::CanFrame moved = wire[0];
    moved.id += 1;
    hal::CanFrame moved_auth = wire[1];
    moved_auth.id += 1;
    CHECK(b.intruder.send(altered) == hal::CanStatus::Ok);
    CHECK(b.intruder.send(wire[1]) == hal::CanStatus::Ok);
    CHECK(b.intruder.send(moved) == hal::CanStatus::Ok);
    CHECK(b.intruder.send(moved_auth) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, b.received().size());
    LONGS_EQUAL(2, b.rx.secoc_counters().rejected_bad_mac);
    // Both frames wait in vain; two SYNCs later they are dropped as unauthenticated.
    b.sync(6);
    b.sync(7);
    LONGS_EQUAL(2, b.rx.secoc_counters().rejected_unauthenticated);
    LONGS_EQUAL(4, b.rx.secoc_counters().rx_authentic);  // SYNC 5, 6, 7 and the one setpoint
}

TEST(SecOcPort, WrongKeyIsRejected) {
    Bench b;
    b.sync(9);
    hal::loopback::LoopbackPort other_raw{b.bus};
    secoc::SecOcPort other{other_raw, key_of(2)};
    // A port under another key (its tick is still 0: it has heard no SYNC).
    CHECK(other.send(setpoint_frame(4, 2.0f, 0, 9)) == hal::CanStatus::Ok);  // freshness 0 under key 2
    LONGS_EQUAL(0, b.received().size());
    // Key 2 at the right freshness: still the wrong MAC.
    hal::CanFrame f = setpoint_frame(4, 2.0f, 1, 9);
    CHECK(b.intruder.send(f) == hal::CanStatus::Ok);
    CHECK(b.intruder.send(secoc::SecOcPort::authenticator(key_of(2), f, 9)) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, b.received().size());
    LONGS_EQUAL(2, b.rx.secoc_counters().rejected_bad_mac);
    LONGS_EQUAL(1, b.rx.secoc_counters().rx_authentic);  // the SYNC only
}

TEST(SecOcPort, ReplayFromAnEarlierTickIsRejectedAsStale) {
    Bench b;
    b.sync(20);
    CHECK(b.tx.send(setpoint_frame(1, 0.5f, 3, 20)) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> recorded = b.wire();
    LONGS_EQUAL(1, b.received().size());
    b.sync(21);
    b.sync(22);
    for (const hal::CanFrame& f : recorded) CHECK(b.intruder.send(f) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, b.received().size());
    LONGS_EQUAL(1, b.rx.secoc_counters().rejected_stale);
    // Recorded 256 ticks ago (same low 8 bits): the restored freshness is today's, the MAC fails.
    Bench c;
    c.sync(3);
    CHECK(c.tx.send(setpoint_frame(1, 0.5f, 3, 3)) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> old = c.wire();
    c.received();
    c.sync(3 + 256);
    for (const hal::CanFrame& f : old) CHECK(c.intruder.send(f) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, c.received().size());
    LONGS_EQUAL(1, c.rx.secoc_counters().rejected_bad_mac);
}

TEST(SecOcPort, DuplicateWithinTheTickIsRejectedButABurstOfOneIdPasses) {
    Bench b;
    b.sync(30);
    // Three frames of one ID in one tick (as the monitor's verdict lines), queued before any
    // authenticator wins arbitration: each authenticator finds its own frame.
    for (std::uint8_t k = 0; k < 3; ++k) CHECK(b.tx.send(setpoint_frame(2, 0.1f * k, k, 30)) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> wire = b.wire();
    LONGS_EQUAL(6, wire.size());
    LONGS_EQUAL(3, b.received().size());
    for (std::size_t k = 0; k < 2; ++k) CHECK(b.intruder.send(wire[k]) == hal::CanStatus::Ok);  // frame 0 + ...
    CHECK(b.intruder.send(wire[3]) == hal::CanStatus::Ok);  // ... its authenticator (arbitration order)
    LONGS_EQUAL(0, b.received().size());
    LONGS_EQUAL(1, b.rx.secoc_counters().rejected_duplicate);
    LONGS_EQUAL(0, b.rx.secoc_counters().rejected_bad_mac);
}

TEST(SecOcPort, MissingAuthenticatorHoldsTheFrameAndDropsItAfterTheWindow) {
    Bench b;
    b.sync(40);
    hal::CanFrame f = setpoint_frame(5, 3.0f, 0, 40);
    CHECK(b.intruder.send(f) == hal::CanStatus::Ok);  // valid CRC and alive counter, no key
    LONGS_EQUAL(0, b.received().size());
    b.sync(41);
    LONGS_EQUAL(0, b.rx.secoc_counters().rejected_unauthenticated);  // still inside the window
    b.sync(42);
    LONGS_EQUAL(1, b.rx.secoc_counters().rejected_unauthenticated);
    // An authenticator alone is an orphan.
    CHECK(b.intruder.send(secoc::SecOcPort::authenticator(key_of(9), f, 42)) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, b.received().size());
    LONGS_EQUAL(1, b.rx.secoc_counters().rejected_orphan_auth);
}

TEST(SecOcPort, ForgeryInFrontOfTheRealFrameDoesNotDisplaceIt) {
    Bench b;
    b.sync(50);
    // The forged copy arbitrates between the real frame and its authenticator.
    const hal::CanFrame real = setpoint_frame(6, 0.2f, 4, 50);
    const hal::CanFrame forged = setpoint_frame(6, -9.0f, 4, 50);
    CHECK(b.intruder.send(forged) == hal::CanStatus::Ok);
    CHECK(b.tx.send(real) == hal::CanStatus::Ok);
    const std::vector<hal::CanFrame> got = b.received();
    LONGS_EQUAL(1, got.size());
    CHECK(same(got[0], real));
}

TEST(SecOcPort, SyncFreshnessIsItsOwnStrictlyAdvancingTick) {
    Bench b;
    b.sync(100);
    // The time master's own SYNC of 100 again, replayed: a duplicate; an older one: stale.
    CHECK(b.tx.send(sync_frame(100, 0)) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, b.received().size());  // the receiver saw SYNC 100 twice
    LONGS_EQUAL(1, b.rx.secoc_counters().rejected_duplicate);
    Bench c;
    c.sync(10);
    const std::vector<hal::CanFrame> old = [&] {
        c.tx.send(sync_frame(11, 11));
        std::vector<hal::CanFrame> w = c.wire();
        c.received();
        return w;
    }();
    c.sync(12);
    for (const hal::CanFrame& f : old) CHECK(c.intruder.send(f) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, c.received().size());
    LONGS_EQUAL(1, c.rx.secoc_counters().rejected_stale);
    LONGS_EQUAL(12, c.rx.tick());
    // A forged SYNC far ahead with valid CRC: no MAC, so it never moves the tick.
    CHECK(c.intruder.send(sync_frame(40, 1)) == hal::CanStatus::Ok);
    CHECK(c.intruder.send(secoc::SecOcPort::authenticator(key_of(5), sync_frame(40, 1), 40)) == hal::CanStatus::Ok);
    LONGS_EQUAL(0, c.received().size());
    LONGS_EQUAL(12, c.rx.tick());
    LONGS_EQUAL(1, c.rx.secoc_counters().rejected_bad_mac);
}

TEST(SecOcPort, FiltersAdmitTheAuthenticatorsOfTheProtectedFamilies) {
    Bench b;
    const hal::CanFilter f[2] = {{can::SimSync::kBaseId, 0x7FFu, false}, {can::UgvSetpoint::kBaseId, 0x7E0u, false}};
    CHECK(b.rx.set_filters(f, 2) == hal::CanStatus::Ok);
    b.sync(1);
    CHECK(b.tx.send(setpoint_frame(19, 0.0f, 0, 1)) == hal::CanStatus::Ok);
    LONGS_EQUAL(1, b.received().size());
    LONGS_EQUAL(0, b.rx.secoc_counters().rejected());
}

TEST(SecOcPort, PlanPairsEveryProtectedIdWithItsAuthenticatorAtPlus0x480) {
    LONGS_EQUAL(11, can::kSecOcPairCount);
    for (const can::SecOcPair& p : can::kSecOcPairs) {
        LONGS_EQUAL(p.protected_base + 0x480u, p.auth_base);
        CHECK(p.auth_base + p.count - 1u <= 0x7FFu);
        CHECK(p.auth_base > 0x441u);  // above every status frame
    }
    LONGS_EQUAL(0, secoc::SecOcPort::protected_index(can::SimSync::kBaseId));
    LONGS_EQUAL(-1, secoc::SecOcPort::protected_index(can::UgvStatus::kBaseId));
    LONGS_EQUAL(can::MonVerdict::kBaseId, secoc::SecOcPort::protected_of_auth(can::MonVerdict::kBaseId + 0x480u));
}

TEST(SecOcPort, SteadyStateAllocatesNothing) {
    Bench b;
    b.sync(1);
    test::AllocationWindow window;
    for (std::uint32_t t = 2; t < 40; ++t) {
        b.tx.send(sync_frame(t, static_cast<std::uint8_t>(t % 16u)));
        b.tx.send(setpoint_frame(0, 0.1f, static_cast<std::uint8_t>(t % 16u), static_cast<std::uint8_t>(t)));
        hal::CanFrame f;
        while (b.rx.receive(f) == hal::CanStatus::Ok) {
        }
        while (b.tap.receive(f) == hal::CanStatus::Ok) {
        }
    }
    UNSIGNED_LONGLONGS_EQUAL(0u, window.allocations());
    LONGS_EQUAL(1 + 2 * 38, b.rx.secoc_counters().rx_authentic);
}
