// UAV, UGV and monitor nodes over a loopback bus, configured from ci_small.json with the
// mission spec. Input: 2 header bytes, then 10-byte frame records.
//   header[0]: bits 0-3 vehicle index (mod fleet size; the UAV and the UGV share it),
//              bits 4-5 first SYNC tick: 0, t_c - 2, t_c + 10, t_f - 3 (in ticks).
//   header[1]: a valid SIM_Sync is injected after every (header[1] % 32) + 1 records.
//   record: w (2 bytes LE), b, d1..d7. ID = w & 0x7FF; w bit 11: harness writes the E2E CRC
//           into data[0]; bit 12: harness stamps the next alive counter for that ID;
//           bit 13: extended. DLC = min(8, b & 15); data = b, d1..d7 (data[0] = b unless bit 11).
// After the records a last SYNC ends the mission when the tick is near t_f.
// Property: every frame a node sends decodes (ID of the DBC, DLC, CRC, ranges) to finite values.
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "apps/node_params.hpp"
#include "core/e2e.hpp"
#include "fleet_can/catalogue.hpp"
#include "fuzz_common.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario.hpp"

namespace {

using fleet::can::CodecStatus;
using Uav = fleet::nodes::UavNode<100>;
using Ugv = fleet::nodes::UgvNode;
using Monitor = fleet::nodes::MonitorNode;

constexpr hal::TimeNs kStageNs = 1000;
constexpr std::uint32_t kEndReach = 40;  // the closing SYNC jumps at most this far to t_f + 1

fleet::sim::Scenario g_scenario;
fleet::monitor::CompiledSpec g_spec;
fleet::monitor::Cell g_cells[Monitor::kHostCells];
bool g_verbose = false;  // FUZZ_VERBOSE=1: one line of node counters per input
std::uint32_t g_checked = 0;

struct Rig {
    hal::loopback::SimClock clock;
    hal::loopback::SimClock cpu;
    hal::loopback::LoopbackBus bus;
    hal::loopback::LoopbackPort inject, uav_port, ugv_port, mon_port;
    std::optional<Uav> uav;  // in place: no large allocation per input
    std::optional<Ugv> ugv;
    std::optional<Monitor> mon;
    std::uint8_t alive[0x800] = {};

    explicit Rig(int index)
        : bus(clock, config()), inject(bus), uav_port(bus), ugv_port(bus), mon_port(bus) {
        static_assert(Uav::kFilterCount <= 16 && Ugv::kFilterCount <= 16, "filter buffer");
        hal::CanFilter f[16];
        Uav::acceptance_filters(static_cast<std::uint8_t>(index), f);
        uav_port.set_filters(f, Uav::kFilterCount);
        Ugv::acceptance_filters(static_cast<std::uint8_t>(index), f);
        ugv_port.set_filters(f, Ugv::kFilterCount);
        uav.emplace(fleet::sim::uav_config(g_scenario, index), uav_port, cpu);
        ugv.emplace(fleet::sim::ugv_config(g_scenario, index), ugv_port, cpu);
        std::memset(g_cells, 0, sizeof g_cells);
        mon.emplace(fleet::sim::monitor_config(g_scenario), g_spec, mon_port, cpu, g_cells, Monitor::kHostCells);
        FUZZ_CHECK(mon->begin_status() == fleet::monitor::EngineStatus::Ok, "monitor refused the spec");
    }

    static hal::loopback::LoopbackBusConfig config() {
        hal::loopback::LoopbackBusConfig c;  // small: the bus is rebuilt for every input
        c.max_ports = 8;
        c.pending_capacity = 256;
        c.tx_queue_limit = 256;
        c.rx_fifo_capacity = 256;
        return c;
    }

    std::uint8_t next_alive(std::uint32_t id) {
        const std::uint8_t a = alive[id & 0x7FFu];
        alive[id & 0x7FFu] = static_cast<std::uint8_t>((a + 1u) % fleet::core::kAliveCounterModulo);
        return a;
    }

    // Sends a frame, then lets every node read what the bus delivered.
    void send(const hal::CanFrame& f) {
        inject.send(f);
        pump();
    }

    void pump() {
        for (int round = 0; round < 4; ++round) {
            clock.advance_by(kStageNs);
            hal::CanFrame f;
            int moved = 0;
            for (; uav_port.receive(f) == hal::CanStatus::Ok; ++moved) uav->on_frame(f);
            for (; ugv_port.receive(f) == hal::CanStatus::Ok; ++moved) ugv->on_frame(f);
            for (; mon_port.receive(f) == hal::CanStatus::Ok; ++moved) mon->on_frame(f);
            while (inject.receive(f) == hal::CanStatus::Ok) check_sent(f);  // only nodes' frames reach it
            if (moved == 0) break;
        }
    }

    void sync(std::uint32_t tick) {
        fleet::can::SimSync s;
        s.tick = tick;
        s.tick_period_ms = static_cast<std::uint16_t>(g_scenario.tick_period_ms);
        const auto t = static_cast<std::uint32_t>(g_scenario.ticks_to_tc());
        const auto tf = static_cast<std::uint32_t>(g_scenario.ticks_to_tf());
        s.phase = static_cast<std::uint8_t>(tick < t ? 0 : tick <= tf ? 1 : 2);
        s.alive_counter = next_alive(fleet::can::SimSync::kBaseId);
        hal::CanFrame f;
        FUZZ_CHECK(fleet::can::encode(s, 0, f) == CodecStatus::Ok, "harness SYNC does not encode");
        send(f);
    }

    static void check_sent(const hal::CanFrame& f) {
        ++g_checked;
        std::uint8_t inst = 0;
        const fleet::can::FamilyInfo* fam = fleet::can::find_family(f.id, &inst);
        FUZZ_CHECK(fam != nullptr && !f.extended, "a node sent unknown ID 0x%X", f.id);
        double v[fleet::can::kMaxSignalsPerFamily] = {};
        std::uint8_t alive = 0, inst2 = 0;
        const CodecStatus st = fam->decode_values(f, v, alive, inst2);
        FUZZ_CHECK(st == CodecStatus::Ok, "%s (0x%03X) sent by a node does not decode: %s", fam->name, f.id,
                   fleet::core::codec_status_name(st));
        FUZZ_CHECK(inst2 == inst, "%s: instance %u for 0x%03X", fam->name, inst2, f.id);
        for (std::size_t k = 0; k < fam->signal_count; ++k) {
            FUZZ_CHECK(std::isfinite(v[k]), "%s.%s not finite", fam->name, fam->signals[k].name);
        }
    }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string error;
    FUZZ_CHECK(fleet::sim::load_scenario(FUZZ_SCENARIO_PATH, g_scenario, error), "%s", error.c_str());
    std::vector<std::string> names;
    FUZZ_CHECK(fleet::sim::load_mission_spec(FUZZ_SPEC_PATH, g_scenario, g_spec, names, error), "%s", error.c_str());
    g_verbose = std::getenv("FUZZ_VERBOSE") != nullptr;
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    const std::uint8_t h0 = in.u8(), h1 = in.u8();
    const int fleet_size = g_scenario.uavs < g_scenario.ugvs ? g_scenario.uavs : g_scenario.ugvs;
    const int index = fleet_size > 0 ? (h0 & 15) % fleet_size : 0;
    const std::uint32_t tc = static_cast<std::uint32_t>(g_scenario.ticks_to_tc());
    const std::uint32_t tf = static_cast<std::uint32_t>(g_scenario.ticks_to_tf());
    const std::uint32_t starts[4] = {0, tc > 2 ? tc - 2 : 0, tc + 10, tf > 3 ? tf - 3 : 0};
    std::uint32_t tick = starts[(h0 >> 4) & 3u];
    const int every = 1 + h1 % 32;

    static std::optional<Rig> storage;
    Rig* rig = &storage.emplace(index);
    int since_sync = 0;
    while (in.left() >= 10) {
        const std::uint16_t w = in.u16();
        hal::CanFrame f;
        f.id = w & 0x7FFu;
        f.extended = (w & 0x2000u) != 0;
        const std::uint8_t b = in.u8();
        f.dlc = static_cast<std::uint8_t>((b & 15u) > 8u ? 8u : (b & 15u));
        f.data[0] = b;
        for (int i = 1; i < 8; ++i) f.data[i] = in.u8();
        if (w & 0x1000u) f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0u) | rig->next_alive(f.id));
        if ((w & 0x0800u) && f.dlc > 0) f.data[0] = fleet::core::e2e_crc(f.id, f.data, f.dlc);
        rig->send(f);
        if (++since_sync == every) {
            since_sync = 0;
            rig->sync(tick++);
        }
    }
    if (tick + kEndReach > tf + 1) rig->sync(tick > tf + 1 ? tick : tf + 1);
    rig->pump();
    if (g_verbose) {
        std::fprintf(stderr, "steps uav %u ugv %u monitor samples %u; rejects %u %u %u; frames checked %u\n",
                     rig->uav->counters().steps, rig->ugv->counters().steps, rig->mon->counters().samples,
                     rig->uav->rejects().total(), rig->ugv->rejects().total(), rig->mon->rejects().total(), g_checked);
    }
    g_checked = 0;
    return 0;
}
