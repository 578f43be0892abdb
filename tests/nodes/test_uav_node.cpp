// The UAV node over the loopback bus, driven by a scripted time master: what it sends
// on SYNC, how it shares detections and hands off at t_c, what it does with bad frames,
// and that steady-state steps allocate nothing.
#include <cmath>
#include <cstdint>

#include "CppUTest/TestHarness.h"
#include "alloc_counter.hpp"
#include "core/e2e.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "nodes/uav_node.hpp"

using fleet::can::CodecStatus;
using namespace fleet;

namespace {

constexpr std::uint8_t kSelf = 2;
constexpr int kUavs = 4;

/// Plays the simulator: per tick UAV states and sensing, then - once they are on the
/// bus - SYNC, which closes the tick's input window.
struct Harness {
    hal::loopback::SimClock clock;
    hal::loopback::LoopbackBus bus{clock};
    hal::loopback::LoopbackPort sim_port{bus};
    hal::loopback::LoopbackPort node_port{bus};
    hal::lnx::PosixClock cpu;
    nodes::UavNode<100>* node = nullptr;
    core::AliveCounterTx sync_tx, state_tx[kUavs], signal_sense_tx, obstacle_sense_tx, obstacle_motion_tx,
        peer_signal_tx;
    float x[kUavs] = {20.0f, 70.0f, 45.0f, 60.0f};
    float y[kUavs] = {20.0f, 30.0f, 55.0f, 80.0f};
    std::uint32_t tick = 0;

    Harness() {
        nodes::UavNodeConfig cfg;
        cfg.uav_index = kSelf;
        node = new nodes::UavNode<100>(cfg, node_port, cpu);
        hal::CanFilter filters[nodes::UavNode<100>::kFilterCount];
        nodes::UavNode<100>::acceptance_filters(kSelf, filters);
        node_port.set_filters(filters, nodes::UavNode<100>::kFilterCount);
    }
    ~Harness() { delete node; }
    Harness(const Harness&) = delete;
    Harness& operator=(const Harness&) = delete;

    template <class Msg>
    void send(Msg& m, std::uint8_t instance, core::AliveCounterTx& tx) {
        m.alive_counter = tx.next();
        hal::CanFrame f;
        CHECK(CodecStatus::Ok == can::encode(m, instance, f));
        sim_port.send(f);
    }
    void send_raw(const hal::CanFrame& f) { sim_port.send(f); }

    void sense_signal(std::uint8_t index, float sx, float sy, float sigma) {
        can::SimSignalSense m;
        m.signal_index = index;
        m.pos_x_m = sx;
        m.pos_y_m = sy;
        m.sigma_m = sigma;
        send(m, kSelf, signal_sense_tx);
    }

    /// One tick: states, SYNC, deliver to the node; the node's frames are left in sim_port.
    void tick_once(std::uint8_t phase = 0) {
        for (std::uint8_t i = 0; i < kUavs; ++i) {
            can::UavState s;
            s.pos_x_m = x[i];
            s.pos_y_m = y[i];
            s.tick_echo = static_cast<std::uint8_t>(tick);
            send(s, i, state_tx[i]);
        }
        clock.advance_by(1000);  // states delivered before SYNC goes out
        bus.process();
        can::SimSync sync;
        sync.tick = tick;
        sync.tick_period_ms = 100;
        sync.phase = phase;
        send(sync, 0, sync_tx);
        pump();
        ++tick;
    }
    void pump() {
        clock.advance_by(1000);
        hal::CanFrame f;
        while (node_port.receive(f) == hal::CanStatus::Ok) node->on_frame(f);
        clock.advance_by(1000);
    }
    /// Applies the node's setpoint to its own position (in-test integrator) and returns the
    /// frames it sent this tick, by family.
    struct Sent {
        int setpoints = 0, centroids = 0, signal_dets = 0, handoffs = 0, obstacle_dets = 0, statuses = 0;
        can::UavSetpoint setpoint;
        can::UavCentroid centroid;
        can::UavHandoff handoff;
        can::UavObstacleDet obstacle;
    };
    Sent drain() {
        Sent s;
        hal::CanFrame f;
        std::uint8_t inst = 0;
        while (sim_port.receive(f) == hal::CanStatus::Ok) {
            if (can::decode(f, s.setpoint, inst) == CodecStatus::Ok) {
                ++s.setpoints;
                x[kSelf] += s.setpoint.vel_x_mps * 0.1f;
                y[kSelf] += s.setpoint.vel_y_mps * 0.1f;
            } else if (can::decode(f, s.centroid, inst) == CodecStatus::Ok) {
                ++s.centroids;
            } else if (can::UavSignalDet d; can::decode(f, d, inst) == CodecStatus::Ok) {
                ++s.signal_dets;
            } else if (can::decode(f, s.handoff, inst) == CodecStatus::Ok) {
                ++s.handoffs;
            } else if (can::decode(f, s.obstacle, inst) == CodecStatus::Ok) {
                ++s.obstacle_dets;
            } else if (can::UavStatus st; can::decode(f, st, inst) == CodecStatus::Ok) {
                ++s.statuses;
            }
            CHECK_EQUAL(kSelf, inst);  // a node only ever sends its own IDs
        }
        return s;
    }
};

}  // namespace

TEST_GROUP(UavNode){};

TEST(UavNode, SendsSetpointAndCentroidOnSyncAndMovesTowardTheCentroid) {
    Harness h;
    h.sense_signal(0, 40.0f, 80.0f, 12.0f);
    h.tick_once();
    Harness::Sent s = h.drain();
    LONGS_EQUAL(1, s.setpoints);
    LONGS_EQUAL(1, s.centroids);
    LONGS_EQUAL(1, s.signal_dets);  // its own detection, shared once
    LONGS_EQUAL(0, s.setpoint.tick_echo);
    CHECK(s.centroid.mass_log10 > -30.0f);
    const float d0 = std::hypot(h.x[kSelf] - s.centroid.centroid_x_m, h.y[kSelf] - s.centroid.centroid_y_m);
    for (int k = 0; k < 50; ++k) {
        h.tick_once();
        s = h.drain();
        LONGS_EQUAL(1, s.setpoints);
        LONGS_EQUAL(0, s.signal_dets);  // not repeated
    }
    const float d1 = std::hypot(h.x[kSelf] - s.centroid.centroid_x_m, h.y[kSelf] - s.centroid.centroid_y_m);
    CHECK(d1 < d0);
    LONGS_EQUAL(51, h.node->step_stats().count());
    LONGS_EQUAL(0, h.node->rejects().total());
}

TEST(UavNode, LearnsSignalsFromOtherUavsDetections) {
    Harness h;
    can::UavSignalDet d;
    d.signal_index = 4;
    d.pos_x_m = 80.0f;
    d.pos_y_m = 40.0f;
    d.sigma_m = 10.5f;
    h.send(d, 0, h.peer_signal_tx);
    h.tick_once();
    const Harness::Sent s = h.drain();
    LONGS_EQUAL(1, h.node->signals().count());
    LONGS_EQUAL(0, s.signal_dets);  // not its own detection: not re-announced
    CHECK(s.centroid.mass_log10 > -30.0f);
}

TEST(UavNode, NoSignalKnownHoldsPositionWithZeroMass) {
    Harness h;
    h.tick_once();
    const Harness::Sent s = h.drain();
    LONGS_EQUAL(1, s.setpoints);
    DOUBLES_EQUAL(0.0, s.setpoint.vel_x_mps, 1e-9);
    DOUBLES_EQUAL(0.0, s.setpoint.vel_y_mps, 1e-9);
    DOUBLES_EQUAL(-40.0, s.centroid.mass_log10, 1e-9);
    CHECK(h.node->last_output().flags & coverage::kFlagZeroMass);
}

TEST(UavNode, HandsOffTargetAndObstaclesAtTc) {
    Harness h;
    h.sense_signal(0, 40.0f, 80.0f, 12.0f);
    can::SimObstacleSense o;
    o.obstacle_index = 1;
    o.pos_x_m = 50.0f;
    o.pos_y_m = 40.0f;
    o.radius_m = 5.0f;
    h.send(o, kSelf, h.obstacle_sense_tx);
    can::SimObstacleMotion mo;
    mo.obstacle_index = 1;
    mo.vel_x_mps = 0.2f;
    mo.vel_y_mps = 0.0f;
    h.send(mo, kSelf, h.obstacle_motion_tx);
    h.tick_once();
    Harness::Sent s = h.drain();
    LONGS_EQUAL(1, s.obstacle_dets);  // own obstacle detection shared
    for (int k = 0; k < 9; ++k) {
        h.tick_once();
        h.drain();
    }
    h.tick_once(1);  // first planning-phase SYNC, tick 10: 1 s after the sighting
    s = h.drain();
    LONGS_EQUAL(1, s.handoffs);
    LONGS_EQUAL(kSelf, s.handoff.ugv_index);
    LONGS_EQUAL(1, s.handoff.obstacle_count);
    DOUBLES_EQUAL(h.x[kSelf], s.handoff.target_x_m, 0.002);
    LONGS_EQUAL(1, s.obstacle_dets);
    DOUBLES_EQUAL(50.0 + 0.2 * 1.0, s.obstacle.pos_x_m, 0.003);  // extrapolated to t_c
    CHECK(h.node->handed_off());
    h.tick_once(1);
    s = h.drain();
    LONGS_EQUAL(0, s.handoffs);  // once
    DOUBLES_EQUAL(0.0, s.setpoint.vel_x_mps, 1e-9);  // holds x*
}

TEST(UavNode, BadFramesAreRejectedCountedAndHarmless) {
    Harness h;
    h.sense_signal(0, 40.0f, 80.0f, 12.0f);
    h.tick_once();
    h.drain();
    // Corrupted state of a neighbour, a short frame, a sigma of 0 forged with a valid CRC.
    can::UavState s;
    s.pos_x_m = 30.0f;
    s.pos_y_m = 30.0f;
    s.alive_counter = 9;
    hal::CanFrame bad;
    CHECK(CodecStatus::Ok == can::encode(s, 1, bad));
    bad.data[3] ^= 0x10u;
    h.send_raw(bad);
    hal::CanFrame short_frame = bad;
    short_frame.dlc = 3;
    h.send_raw(short_frame);
    can::SimSignalSense sense;
    sense.signal_index = 7;
    sense.pos_x_m = 10.0f;
    sense.pos_y_m = 10.0f;
    sense.sigma_m = 1.0f;
    sense.alive_counter = h.signal_sense_tx.next();
    hal::CanFrame zero_sigma;
    CHECK(CodecStatus::Ok == can::encode(sense, kSelf, zero_sigma));
    zero_sigma.data[6] = 0;  // Sigma (bits 48..59) raw 0: below the DBC minimum 0.01 m
    zero_sigma.data[7] = static_cast<std::uint8_t>(zero_sigma.data[7] & 0xF0u);
    zero_sigma.data[0] = core::e2e_crc(zero_sigma.id, zero_sigma.data, zero_sigma.dlc);
    h.send_raw(zero_sigma);
    h.pump();
    CHECK(h.node->rejects().count(CodecStatus::BadCrc) >= 1);
    CHECK(h.node->rejects().count(CodecStatus::WrongDlc) >= 1);
    CHECK(h.node->rejects().count(CodecStatus::OutOfRange) >= 1);
    LONGS_EQUAL(1, h.node->signals().count());  // the forged signal never got in
    h.tick_once();
    const Harness::Sent out = h.drain();
    LONGS_EQUAL(1, out.setpoints);
    CHECK(std::isfinite(out.setpoint.vel_x_mps));
}

TEST(UavNode, TwoSendersOnOneUavIdAreCaughtByTheAliveCounter) {
    Harness h;
    h.tick_once();
    h.drain();
    // An impostor sends UAV_State_01 with its own counter next to the simulator's.
    core::AliveCounterTx impostor;
    for (int k = 0; k < 5; ++k) {
        can::UavState s;
        s.pos_x_m = 1.0f;
        s.pos_y_m = 1.0f;
        h.send(s, 1, impostor);
        h.tick_once();
        h.drain();
    }
    const auto& r = h.node->rejects();
    CHECK(r.count(CodecStatus::Repeated) + r.count(CodecStatus::Skipped) >= 3);
}

TEST(UavNode, OwnStateOutsideQStillGivesAFiniteSetpointTowardQ) {
    Harness h;
    h.x[kSelf] = -15.0f;  // bus minimum: outside Q, its disk far from any signal weight
    h.y[kSelf] = -15.0f;
    h.tick_once();
    const Harness::Sent s = h.drain();
    LONGS_EQUAL(1, s.setpoints);
    CHECK(s.setpoint.vel_x_mps >= 0.0f);
    CHECK(s.setpoint.vel_y_mps >= 0.0f);
}

TEST(UavNode, SteadyStateStepsAllocateNothing) {
    Harness h;
    h.sense_signal(0, 25.0f, 25.0f, 10.0f);
    h.sense_signal(1, 80.0f, 40.0f, 10.5f);
    for (int k = 0; k < 20; ++k) {  // warm-up: table built, detections shared
        h.tick_once();
        h.drain();
    }
    fleet::test::AllocationWindow window;
    for (int k = 0; k < 1000; ++k) {
        h.tick_once();
        h.drain();
    }
    LONGS_EQUAL(0, window.allocations());
    LONGS_EQUAL(1020, h.node->step_stats().count());
    LONGS_EQUAL(0, h.node->rejects().total());
}
