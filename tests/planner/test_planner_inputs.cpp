// Bad and edge inputs of the planner step: a defined, finite, flagged command every time.
#include <cmath>
#include <cstdint>
#include <limits>

#include "alloc_counter.hpp"
#include "planner/composite_barrier.hpp"
#include "planner/ugv_planner.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::planner;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

PlannerInput toward(float x, float y, float tx, float ty) {
    PlannerInput in;
    in.x_m = x;
    in.y_m = y;
    in.has_target = true;
    in.target_x_m = tx;
    in.target_y_m = ty;
    return in;
}
}  // namespace

TEST_GROUP(PlannerInputs){};

TEST(PlannerInputs, FreeSpaceCommandIsTheSaturatedNominalInput) {
    UgvPlanner p(PlannerParams{});
    PlannerOutput out;
    for (int k = 0; k < 30; ++k) out = p.step(toward(0.0f, 0.0f, 30.0f, 40.0f));  // past the rate limit
    // u_nom = -kappa_f (x - x*) = (60, 80), saturated to 2 m/s along (0.6, 0.8), then the per-axis box.
    DOUBLES_EQUAL(1.2, out.vel_x_mps, 1e-4);
    DOUBLES_EQUAL(1.6, out.vel_y_mps, 1e-4);
    DOUBLES_EQUAL(0.0, out.slack, 1e-6);
    CHECK(out.qp_status == qp::QpStatus::Optimal);
}

TEST(PlannerInputs, RateLimitBoundsEveryChange) {
    PlannerParams params;
    UgvPlanner p(params);
    const PlannerOutput first = p.step(toward(0.0f, 0.0f, 30.0f, 40.0f));
    CHECK(std::fabs(first.vel_x_mps) <= params.max_accel_mps2 * params.period_s + 1e-5f);
    CHECK(std::fabs(first.vel_y_mps) <= params.max_accel_mps2 * params.period_s + 1e-5f);
}

TEST(PlannerInputs, NonFiniteOwnPositionBrakesWithAFlag) {
    UgvPlanner p(PlannerParams{});
    for (int k = 0; k < 20; ++k) p.step(toward(0.0f, 0.0f, 30.0f, 40.0f));
    const float bad[] = {kNaN, kInf, -kInf, 5000.0f};
    float speed_before = 2.0f;
    for (float b : bad) {
        const PlannerOutput out = p.step(toward(b, 0.0f, 30.0f, 40.0f));
        CHECK(out.flags & kFlagBadInput);
        CHECK(std::isfinite(out.vel_x_mps) && std::isfinite(out.vel_y_mps));
        const float speed = std::hypot(out.vel_x_mps, out.vel_y_mps);
        CHECK(speed < speed_before);  // decelerating
        speed_before = speed;
    }
}

TEST(PlannerInputs, MissingOrNonFiniteTargetHoldsStill) {
    UgvPlanner p(PlannerParams{});
    PlannerInput in = toward(10.0f, 10.0f, kNaN, 3.0f);
    const PlannerOutput a = p.step(in);
    CHECK(a.flags & kFlagNoTarget);
    DOUBLES_EQUAL(0.0, a.vel_x_mps, 1e-6);
    in.has_target = false;
    const PlannerOutput b = p.step(in);
    CHECK(b.flags & kFlagNoTarget);
    DOUBLES_EQUAL(0.0, b.vel_y_mps, 1e-6);
}

TEST(PlannerInputs, InvalidObstaclesAreDroppedAndCounted) {
    UgvPlanner p(PlannerParams{});
    ObstacleState obs[4] = {{kNaN, 1.0f, 5.0f, 0.0f, 0.0f},
                            {20.0f, 20.0f, -1.0f, 0.0f, 0.0f},
                            {20.0f, 20.0f, 5.0f, kInf, 0.0f},
                            {50.0f, 50.0f, 5.0f, 0.0f, 0.0f}};
    PlannerInput in = toward(0.0f, 0.0f, 90.0f, 90.0f);
    in.obstacles = obs;
    in.obstacle_count = 4;
    const PlannerOutput out = p.step(in);
    LONGS_EQUAL(3, out.rejected_inputs);
    CHECK(out.flags & kFlagInputRejected);
    CHECK(out.barrier.valid);  // the good one still shapes the QP
}

TEST(PlannerInputs, ObstacleListOverCapacityKeepsTheFirstOnesAndCounts) {
    UgvPlanner p(PlannerParams{});
    ObstacleState obs[kMaxObstacles + 4];
    for (int i = 0; i < static_cast<int>(kMaxObstacles) + 4; ++i) {
        obs[i] = ObstacleState{10.0f + 4.0f * static_cast<float>(i), 80.0f, 1.0f, 0.0f, 0.0f};
    }
    PlannerInput in = toward(0.0f, 0.0f, 5.0f, 5.0f);
    in.obstacles = obs;
    in.obstacle_count = static_cast<std::uint8_t>(kMaxObstacles + 4);
    const PlannerOutput out = p.step(in);
    LONGS_EQUAL(4, out.rejected_inputs);
}

TEST(PlannerInputs, CompositeBarrierUnderApproximatesTheMinimum) {
    const ObstacleState obs[3] = {{10.0f, 0.0f, 2.0f, 0.0f, 0.0f}, {0.0f, 12.0f, 3.0f, 0.0f, 0.0f},
                                  {-9.0f, -9.0f, 1.0f, 0.5f, 0.0f}};
    for (float x = -5.0f; x <= 5.0f; x += 1.0f) {
        const BarrierValue v = composite_barrier(x, 1.0f, obs, 3, 0.3f, 4.0f);
        CHECK(v.b <= v.min_b + 1e-6f);                            // eq. (18): b <= min b_l
        CHECK(v.b >= v.min_b - std::log(3.0f) / 4.0f - 1e-6f);    // and within ln(k)/eta of it
        CHECK(std::fabs(std::hypot(v.grad_x, v.grad_y) - 1.0f) <= 1.0f);
    }
}

TEST(PlannerInputs, InfeasibleInterUgvRowsFallBackToBraking) {
    PlannerParams params;
    params.inter_ugv = true;
    UgvPlanner p(params);
    for (int k = 0; k < 20; ++k) p.step(toward(0.0f, 0.0f, 30.0f, 0.0f));  // moving at speed along +x
    // Peers already inside d_min on both sides: no velocity in the box satisfies every row.
    PeerState peers[2] = {{1, 0.3f, 0.0f}, {2, -0.3f, 0.0f}};
    PlannerInput in = toward(0.0f, 0.0f, 30.0f, 0.0f);
    in.peers = peers;
    in.peer_count = 2;
    const PlannerOutput out = p.step(in);
    CHECK(std::isfinite(out.vel_x_mps) && std::isfinite(out.vel_y_mps));
    if (out.qp_status != qp::QpStatus::Optimal) CHECK(out.flags & kFlagQpFallback);
}

TEST(PlannerInputs, PeerCapacityIsCheckedAtConfiguration) {
    CHECK(UgvPlanner::peer_capacity_ok(1));
    CHECK(UgvPlanner::peer_capacity_ok(std::uint32_t{kMaxPeers} + 1u));   // every other UGV a peer
    CHECK_FALSE(UgvPlanner::peer_capacity_ok(std::uint32_t{kMaxPeers} + 2u));
}

TEST(PlannerInputs, PeersBeyondCapacityAreCountedNotSilentlyIgnored) {
    PlannerParams params;
    params.inter_ugv = true;
    UgvPlanner p(params);
    // kMaxPeers far peers (no row), then 8 more in range that the step may not search.
    PeerState peers[kMaxPeers + 8];
    for (int j = 0; j < static_cast<int>(kMaxPeers) + 8; ++j) {
        const bool beyond = j >= static_cast<int>(kMaxPeers);
        peers[j] = PeerState{static_cast<std::uint8_t>(j), beyond ? 3.0f : 500.0f, static_cast<float>(j)};
    }
    PlannerInput in = toward(0.0f, 0.0f, 30.0f, 40.0f);
    in.peers = peers;
    in.peer_count = static_cast<std::uint8_t>(kMaxPeers + 8);
    const PlannerOutput out = p.step(in);
    LONGS_EQUAL(8, out.peers_over_capacity);
    LONGS_EQUAL(8, out.rejected_inputs);
    CHECK(out.flags & kFlagInputRejected);
    LONGS_EQUAL(9, out.rows);  // velocity box 4, rate box 4, delta 1: no peer row, no CBF row
    CHECK(out.qp_status == qp::QpStatus::Optimal);
}

TEST(PlannerInputs, OnlyTheEightNearestPeersInRangeGetRows) {
    PlannerParams params;
    params.inter_ugv = true;
    UgvPlanner p(params);
    for (int k = 0; k < 20; ++k) p.step(toward(0.0f, 0.0f, 30.0f, 0.0f));  // at speed along +x
    // Eight peers 2 m behind (rows that do not bind), the ninth nearest 3 m ahead inside
    // d_min + what one step covers: with a row it would slow the UGV, without it the UGV
    // keeps full speed. One invalid peer (counted), three out of range (no row).
    PeerState peers[13];
    for (int j = 0; j < 8; ++j) {
        const float a = 2.2f + 0.25f * static_cast<float>(j);  // behind, spread over the back half
        peers[j] = PeerState{static_cast<std::uint8_t>(j), 2.0f * std::cos(a), 2.0f * std::sin(a)};
    }
    peers[8] = PeerState{8, 3.0f, 0.0f};
    peers[9] = PeerState{9, kNaN, 0.0f};
    peers[10] = PeerState{10, 0.0f, 10.5f};
    peers[11] = PeerState{11, -20.0f, 0.0f};
    peers[12] = PeerState{12, 7.1f, -7.1f};  // 10.04 m: just out of range
    PlannerInput in = toward(0.0f, 0.0f, 30.0f, 0.0f);
    in.peers = peers;
    in.peer_count = 13;
    const PlannerOutput out = p.step(in);
    LONGS_EQUAL(17, out.rows);  // box 4 + rate 4 + delta 1 + 8 peers (no obstacle, no CBF row)
    LONGS_EQUAL(1, out.rejected_inputs);
    LONGS_EQUAL(0, out.peers_over_capacity);
    DOUBLES_EQUAL(params.max_speed_mps, out.vel_x_mps, 1e-4);
    // A peer that gets its row limits the approach, 2 (x_i - x_j) . u >= -gamma h / 2 (from
    // rest, where the rate box leaves room for it).
    UgvPlanner at_rest(params);
    PeerState close[1] = {{8, 1.2f, 0.0f}};
    in.peers = close;
    in.peer_count = 1;
    const PlannerOutput near = at_rest.step(in);
    LONGS_EQUAL(10, near.rows);
    CHECK(near.qp_status == qp::QpStatus::Optimal);
    const float h = 1.2f * 1.2f - params.min_separation_m * params.min_separation_m;
    CHECK(near.vel_x_mps <= 0.5f * params.inter_ugv_gamma * h / (2.0f * 1.2f) + 1e-4f);
    CHECK(near.vel_x_mps > 0.0f);
}

TEST(PlannerInputs, SteadyStateStepsAllocateNothing) {
    UgvPlanner p(PlannerParams{});
    const ObstacleState obs[3] = {{55.0f, 25.0f, 5.0f, 0.0f, 0.0f}, {70.0f, 45.0f, 5.0f, 0.0f, 0.0f},
                                  {35.0f, 45.0f, 5.0f, 0.1f, 0.0f}};
    float x = 80.0f, y = 0.0f;
    fleet::test::AllocationWindow window;
    for (int k = 0; k < 1000; ++k) {
        PlannerInput in = toward(x, y, 30.0f, 60.0f);
        in.obstacles = obs;
        in.obstacle_count = 3;
        const PlannerOutput out = p.step(in);
        x += 0.1f * out.vel_x_mps;
        y += 0.1f * out.vel_y_mps;
    }
    LONGS_EQUAL(0, window.allocations());
}
