// bench_secoc: cost of SecOC (firmware/secoc) per frame on this machine:
//   MacSetpoint      core::secoc_mac of a 7-byte setpoint (2 + 7 + 4 = 13 bytes, 2 SipHash blocks)
//   MacFull          the same for an 8-byte payload (14 bytes, the longest classic frame)
//   PortRoundTrip    SecOcPort::send of a protected frame + its authenticator over the loopback
//                    bus, and the receiver's hold + verify + hand-up (two ports, one MAC each)
//   PortPassThrough  the same for an unprotected frame (the decorator's lookup only)
//   bench_secoc [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include <cstdint>

#include "core/secoc.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "secoc/secoc_port.hpp"

using namespace fleet;

namespace {

core::SecOcKey bench_key() {
    core::SecOcKey k{};
    for (std::uint8_t i = 0; i < 16; ++i) k.bytes[i] = static_cast<std::uint8_t>(i * 7u + 3u);
    return k;
}

void MacOf(benchmark::State& state, std::uint8_t len) {
    const core::SecOcKey key = bench_key();
    std::uint8_t payload[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    std::uint32_t tick = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(core::secoc_mac(key, 0x0A3u, payload, len, tick++, core::kSecOcAuthMacBits));
    }
}
void MacSetpoint(benchmark::State& state) { MacOf(state, 7); }
void MacFull(benchmark::State& state) { MacOf(state, 8); }

hal::CanFrame frame_of(bool protected_frame, std::uint8_t alive) {
    hal::CanFrame f;
    if (protected_frame) {
        can::UgvSetpoint m;
        m.vel_x_mps = 0.5f;
        m.alive_counter = alive;
        can::encode(m, 3, f);
    } else {
        can::UgvStatus m;
        m.alive_counter = alive;
        can::encode(m, 3, f);
    }
    return f;
}

void RoundTrip(benchmark::State& state, bool protected_frame) {
    hal::loopback::SimClock clock;
    hal::loopback::LoopbackBus bus(clock);
    hal::loopback::LoopbackPort tx_raw(bus), rx_raw(bus);
    secoc::SecOcPort tx(tx_raw, bench_key()), rx(rx_raw, bench_key());
    std::uint8_t alive = 0;
    std::uint64_t handed_up = 0;
    for (auto _ : state) {
        // A new tick every 16 frames keeps (ID, freshness, alive counter) unique, as on the bus.
        if (alive == 0) {
            can::SimSync s;
            s.tick = tx.tick() + 1u;
            s.tick_period_ms = 100;
            hal::CanFrame sf;
            can::encode(s, 0, sf);
            tx.send(sf);
        }
        tx.send(frame_of(protected_frame, alive));
        alive = static_cast<std::uint8_t>((alive + 1u) % 16u);
        hal::CanFrame f;
        while (rx.receive(f) == hal::CanStatus::Ok) ++handed_up;
    }
    state.counters["handed_up"] = static_cast<double>(handed_up);
    state.counters["rejected"] = static_cast<double>(rx.secoc_counters().rejected());
}
void PortRoundTrip(benchmark::State& state) { RoundTrip(state, true); }
void PortPassThrough(benchmark::State& state) { RoundTrip(state, false); }

}  // namespace

BENCHMARK(MacSetpoint);
BENCHMARK(MacFull);
BENCHMARK(PortRoundTrip);
BENCHMARK(PortPassThrough);
BENCHMARK_MAIN();
