// The UGV node over the loopback bus, driven by a scripted time master and a scripted
// UAV handoff: waiting at the base, taking its target and the obstacle list at t_c,
// planning around the obstacle, status frames, advice, bad frames, zero allocations.
#include <cmath>
#include <cstdint>

#include "alloc_counter.hpp"
#include "core/e2e.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/loopback/loopback_port.hpp"
#include "hal/loopback/sim_clock.hpp"
#include "nodes/ugv_node.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using fleet::can::CodecStatus;
using namespace fleet;

namespace {

constexpr std::uint8_t kSelf = 3;

struct Harness {
    hal::loopback::SimClock clock;
    hal::loopback::LoopbackBus bus{clock};
    hal::loopback::LoopbackPort sim_port{bus};
    hal::loopback::LoopbackPort node_port{bus};
    hal::lnx::PosixClock cpu;
    nodes::UgvNode* node = nullptr;
    core::AliveCounterTx sync_tx, state_tx, handoff_tx, obstacle_tx, motion_tx, advice_tx, target_tx;
    float x = 80.0f, y = 0.0f;  // the base
    std::uint32_t tick = 0;

    Harness() {
        nodes::UgvNodeConfig cfg;
        cfg.ugv_index = kSelf;
        node = new nodes::UgvNode(cfg, node_port, cpu);
        hal::CanFilter filters[nodes::UgvNode::kFilterCount];
        nodes::UgvNode::acceptance_filters(kSelf, filters);
        node_port.set_filters(filters, nodes::UgvNode::kFilterCount);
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

    void handoff(float tx, float ty, std::uint8_t ugv = kSelf) {
        can::UavHandoff h;
        h.target_x_m = tx;
        h.target_y_m = ty;
        h.ugv_index = ugv;
        h.obstacle_count = 1;
        send(h, 7, handoff_tx);
        can::UavObstacleDet o;
        o.obstacle_index = 0;
        o.pos_x_m = 65.0f;
        o.pos_y_m = 15.0f;
        o.radius_m = 5.0f;
        send(o, 7, obstacle_tx);
        can::UavObstacleMotion m;
        m.obstacle_index = 0;
        send(m, 7, motion_tx);
    }

    struct Sent {
        int setpoints = 0, statuses = 0;
        can::UgvSetpoint setpoint;
        can::UgvStatus status;
    };

    /// One tick: own state, then SYNC once it is on the bus; applies the setpoint.
    Sent tick_once(std::uint8_t phase) {
        can::UgvState s;
        s.pos_x_m = x;
        s.pos_y_m = y;
        s.tick_echo = static_cast<std::uint8_t>(tick);
        send(s, kSelf, state_tx);
        clock.advance_by(1000);
        bus.process();
        can::SimSync sync;
        sync.tick = tick++;
        sync.tick_period_ms = 100;
        sync.phase = phase;
        send(sync, 0, sync_tx);
        clock.advance_by(1000);
        hal::CanFrame f;
        while (node_port.receive(f) == hal::CanStatus::Ok) node->on_frame(f);
        clock.advance_by(1000);
        Sent out;
        std::uint8_t inst = 0;
        while (sim_port.receive(f) == hal::CanStatus::Ok) {
            if (can::decode(f, out.setpoint, inst) == CodecStatus::Ok) {
                ++out.setpoints;
                x += 0.1f * out.setpoint.vel_x_mps;
                y += 0.1f * out.setpoint.vel_y_mps;
            } else if (can::decode(f, out.status, inst) == CodecStatus::Ok) {
                ++out.statuses;
            }
            CHECK_EQUAL(kSelf, inst);
        }
        return out;
    }
};

}  // namespace

TEST_GROUP(UgvNode){};

TEST(UgvNode, WaitsAtTheBaseDuringCoverage) {
    Harness h;
    for (int k = 0; k < 10; ++k) {
        const Harness::Sent s = h.tick_once(0);
        LONGS_EQUAL(1, s.setpoints);
        LONGS_EQUAL(1, s.statuses);
        DOUBLES_EQUAL(0.0, s.setpoint.vel_x_mps, 1e-9);
        LONGS_EQUAL(3, s.status.qp_status);  // not run
    }
    CHECK_FALSE(h.node->has_target());
}

TEST(UgvNode, TakesItsHandoffAndReachesTheTargetAroundTheObstacle) {
    Harness h;
    h.tick_once(0);
    h.handoff(40.0f, 30.0f, 9);  // another UGV's target: ignored
    h.tick_once(1);
    CHECK_FALSE(h.node->has_target());
    h.handoff(40.0f, 30.0f);
    double min_clear = 1e9;
    Harness::Sent s;
    for (int k = 0; k < 1000; ++k) {
        s = h.tick_once(1);
        min_clear = std::fmin(min_clear, std::hypot(h.x - 65.0, h.y - 15.0) - 5.0);
    }
    CHECK(h.node->has_target());
    LONGS_EQUAL(1, h.node->obstacles().count());
    CHECK(std::hypot(h.x - 40.0, h.y - 30.0) <= 0.15);
    CHECK(min_clear >= 0.0);
    LONGS_EQUAL(0, s.status.qp_status);  // optimal
    CHECK(s.status.flags & 1u);          // target reached
    LONGS_EQUAL(0, h.node->rejects().total());
}

can::MonAdvice advice_of(float margin_m, float gamma_scale, std::uint8_t level) {
    can::MonAdvice a;
    a.rho_m = 1.0f;
    a.margin_add_m = margin_m;
    a.gamma_scale = gamma_scale;
    a.level = level;
    return a;
}

/// A frame of `m` with its CRC recomputed after the caller changed payload bits.
template <class Msg>
hal::CanFrame reencoded(Msg m, std::uint8_t instance, std::uint8_t byte, std::uint8_t or_mask) {
    hal::CanFrame f;
    CHECK(CodecStatus::Ok == can::encode(m, instance, f));
    f.data[byte] |= or_mask;
    f.data[0] = core::e2e_crc(f.id, f.data, f.dlc);
    return f;
}

TEST(UgvNode, AdviceRaisesTheMarginWhileItIsFresh) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    double min_clear = 1e9;
    Harness::Sent s;
    for (int k = 0; k < 400; ++k) {
        can::MonAdvice a = advice_of(1.0f, 0.5f, 2);
        h.send(a, kSelf, h.advice_tx);  // cyclic, every tick
        s = h.tick_once(1);
        min_clear = std::fmin(min_clear, std::hypot(h.x - 65.0, h.y - 15.0) - 5.0);
    }
    CHECK(s.status.flags & 4u);  // advised
    DOUBLES_EQUAL(1.0, h.node->margin_add_m(), 0.01);
    CHECK(min_clear >= 0.95);    // base margin (2 cm) + 1.0 m held, less one tick of discretisation
    LONGS_EQUAL(0, h.node->counters().advice_expired);
}

TEST(UgvNode, AdviceWithoutFreshFramesExpires) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    can::MonAdvice a = advice_of(0.5f, 0.5f, 1);
    h.send(a, kSelf, h.advice_tx);
    h.tick_once(1);
    DOUBLES_EQUAL(0.5, h.node->margin_add_m(), 0.01);
    for (int k = 0; k < nodes::UgvNode::kAdviceHoldTicks + 1; ++k) h.tick_once(1);
    DOUBLES_EQUAL(0.0, h.node->margin_add_m(), 0.0);
    DOUBLES_EQUAL(1.0, h.node->gamma_scale(), 0.0);
    LONGS_EQUAL(1, h.node->counters().advice_expired);
}

TEST(UgvNode, AdviceAndTargetsForAnotherUgvAreIgnored) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    // Through the acceptance filters: never delivered.
    can::MonAdvice a = advice_of(1.0f, 0.5f, 1);
    h.send(a, kSelf + 1, h.advice_tx);
    h.tick_once(1);
    DOUBLES_EQUAL(0.0, h.node->margin_add_m(), 0.0);
    // Without a filter in front (a bus with no hardware filtering): counted, not used.
    hal::CanFrame f;
    a.alive_counter = 0;
    CHECK(CodecStatus::Ok == can::encode(a, kSelf + 1, f));
    h.node->on_frame(f);
    can::MonTarget t;
    t.target_x_m = 41.0f;
    t.target_y_m = 31.0f;
    t.reason = 2;
    CHECK(CodecStatus::Ok == can::encode(t, 19, f));
    h.node->on_frame(f);
    LONGS_EQUAL(2, h.node->counters().frames_for_others);
    DOUBLES_EQUAL(0.0, h.node->margin_add_m(), 0.0);
    DOUBLES_EQUAL(40.0, h.node->target_x_m(), 0.01);
}

TEST(UgvNode, BadAdviceFramesAreRejectedAndCounted) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    can::MonAdvice a = advice_of(1.0f, 0.5f, 1);
    hal::CanFrame f;
    a.alive_counter = h.advice_tx.next();
    CHECK(CodecStatus::Ok == can::encode(a, kSelf, f));
    hal::CanFrame corrupt = f;
    corrupt.data[3] ^= 0x10u;
    h.node->on_frame(corrupt);  // bad CRC
    h.node->on_frame(f);        // good
    h.node->on_frame(f);        // the same counter again: stale
    // Level 3 does not exist (DBC maximum 2): out of range, with a valid CRC.
    a.alive_counter = h.advice_tx.next();
    h.node->on_frame(reencoded(a, kSelf, 7, 0x03u));  // Level: bits 56-57
    CHECK(h.node->rejects().count(CodecStatus::BadCrc) == 1);
    CHECK(h.node->rejects().count(CodecStatus::Repeated) == 1);
    CHECK(h.node->rejects().count(CodecStatus::OutOfRange) == 1);
    DOUBLES_EQUAL(1.0, h.node->margin_add_m(), 0.01);  // only the good frame was taken
}

TEST(UgvNode, CorrectedTargetIsAdoptedAndReached) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    can::MonTarget t;
    t.target_x_m = 42.0f;
    t.target_y_m = 31.0f;
    t.reason = 2;
    h.send(t, kSelf, h.target_tx);
    for (int k = 0; k < 1000; ++k) h.tick_once(1);
    LONGS_EQUAL(1, h.node->counters().targets_adopted);
    DOUBLES_EQUAL(42.0, h.node->target_x_m(), 0.002);
    CHECK(std::hypot(h.x - 42.0, h.y - 31.0) <= 0.15);
}

TEST(UgvNode, TargetInsideAnObstacleMarginIsRefused) {
    Harness h;
    h.tick_once(1);
    can::MonTarget t;
    t.target_x_m = 30.0f;
    t.target_y_m = 30.0f;
    h.send(t, kSelf, h.target_tx);  // before any handoff: nothing to correct
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    t.target_x_m = 65.0f;  // 4 m from the obstacle's centre (r = 5 m): inside
    t.target_y_m = 19.0f;
    h.send(t, kSelf, h.target_tx);
    t.target_x_m = 70.01f;  // 1 cm outside r_o, inside the base margin (2 cm)
    t.target_y_m = 15.0f;
    h.send(t, kSelf, h.target_tx);
    h.tick_once(1);
    LONGS_EQUAL(3, h.node->counters().targets_refused);
    LONGS_EQUAL(0, h.node->counters().targets_adopted);
    DOUBLES_EQUAL(40.0, h.node->target_x_m(), 0.002);
}

TEST(UgvNode, CorruptedHandoffIsRejectedAndCounted) {
    Harness h;
    h.tick_once(1);
    can::UavHandoff hd;
    hd.target_x_m = 10.0f;
    hd.target_y_m = 10.0f;
    hd.ugv_index = kSelf;
    hd.alive_counter = 0;
    hal::CanFrame f;
    CHECK(CodecStatus::Ok == can::encode(hd, 2, f));
    f.data[4] ^= 0x80u;
    h.sim_port.send(f);
    h.tick_once(1);
    CHECK_FALSE(h.node->has_target());
    CHECK(h.node->rejects().count(CodecStatus::BadCrc) == 1);
}

TEST(UgvNode, SteadyStateStepsAllocateNothing) {
    Harness h;
    h.tick_once(1);
    h.handoff(40.0f, 30.0f);
    for (int k = 0; k < 10; ++k) h.tick_once(1);
    fleet::test::AllocationWindow window;
    for (int k = 0; k < 1000; ++k) h.tick_once(1);
    LONGS_EQUAL(0, window.allocations());
    LONGS_EQUAL(1011, h.node->step_stats().count());
}
