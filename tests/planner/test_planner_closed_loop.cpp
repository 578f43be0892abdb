// The UGV planner in closed loop with an in-test first-order integrator (eq. 5), from
// the base [80, 0] (paper §4) to targets behind obstacles, 10 Hz over [t_c, t_f].
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "planner/ugv_planner.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::planner;

namespace {

constexpr float kPeriodS = 0.1f;
constexpr int kSteps = 1000;  // t_f - t_c = 100 s
constexpr float kBaseX = 80.0f, kBaseY = 0.0f;

// Three r_o = 5 m obstacles across the routes from the base into the area (the paper
// gives their radius only; these centres are the default scenario's).
const ObstacleState kObstacles[] = {
    {55.0f, 25.0f, 5.0f, 0.0f, 0.0f},
    {70.0f, 45.0f, 5.0f, 0.0f, 0.0f},
    {35.0f, 45.0f, 5.0f, 0.0f, 0.0f},
};

struct Run {
    bool reached = false;
    int steps_to_target = -1;
    double min_clearance = 1e9;  // min over time and obstacles of |x - x_o| - r_o (phi3)
    double final_speed = 0;
    bool finite = true;
    std::uint16_t last_flags = 0;
};

Run drive(float tx, float ty, const ObstacleState* obs, std::uint8_t n_obs, const PlannerParams& params,
          float sx = kBaseX, float sy = kBaseY) {
    UgvPlanner planner(params);
    float x = sx, y = sy;
    Run r;
    for (int k = 0; k < kSteps; ++k) {
        PlannerInput in;
        in.x_m = x;
        in.y_m = y;
        in.has_target = true;
        in.target_x_m = tx;
        in.target_y_m = ty;
        in.obstacles = obs;
        in.obstacle_count = n_obs;
        const PlannerOutput out = planner.step(in);
        r.finite = r.finite && std::isfinite(out.vel_x_mps) && std::isfinite(out.vel_y_mps);
        x += out.vel_x_mps * kPeriodS;
        y += out.vel_y_mps * kPeriodS;
        for (std::uint8_t l = 0; l < n_obs; ++l) {
            r.min_clearance = std::fmin(r.min_clearance, std::hypot(x - obs[l].x_m, y - obs[l].y_m) - obs[l].radius_m);
        }
        if (!r.reached && std::hypot(x - tx, y - ty) <= params.epsilon_m) {
            r.reached = true;
            r.steps_to_target = k;
        }
        r.final_speed = std::hypot(out.vel_x_mps, out.vel_y_mps);
        r.last_flags = out.flags;
    }
    return r;
}

}  // namespace

TEST_GROUP(PlannerClosedLoop){};

TEST(PlannerClosedLoop, TwentyTargetsBehindObstaclesAreReachedWithoutCollision) {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<float> u(5.0f, 95.0f);
    PlannerParams params;
    int checked = 0;
    while (checked < 20) {
        const float tx = u(rng), ty = u(rng);
        bool clear = true;  // targets are UAV positions: never inside an obstacle (docs/design.md §4)
        for (const auto& o : kObstacles) clear = clear && std::hypot(tx - o.x_m, ty - o.y_m) > o.radius_m + 2.0f;
        if (!clear) continue;
        const Run r = drive(tx, ty, kObstacles, 3, params);
        char msg[160];
        std::snprintf(msg, sizeof msg, "target (%.2f, %.2f): reached %d at step %d, min clearance %.4f m", tx, ty,
                      r.reached, r.steps_to_target, r.min_clearance);
        CHECK_TEXT(r.finite, msg);
        CHECK_TEXT(r.reached, msg);             // phi4: within epsilon before t_f
        CHECK_TEXT(r.min_clearance >= 0.0, msg);  // phi3 robustness >= 0 all along
        ++checked;
    }
}

TEST(PlannerClosedLoop, MovingObstacleIsAvoided) {
    // An obstacle crossing the straight route at 0.5 m/s: the db/dt term keeps clearance.
    PlannerParams params;
    ObstacleState moving[1] = {{40.0f, 30.0f, 5.0f, 0.5f, 0.0f}};
    UgvPlanner planner(params);
    float x = kBaseX, y = kBaseY;
    double min_clear = 1e9;
    for (int k = 0; k < kSteps; ++k) {
        PlannerInput in;
        in.x_m = x;
        in.y_m = y;
        in.has_target = true;
        in.target_x_m = 40.0f;
        in.target_y_m = 70.0f;
        in.obstacles = moving;
        in.obstacle_count = 1;
        const PlannerOutput out = planner.step(in);
        x += out.vel_x_mps * kPeriodS;
        y += out.vel_y_mps * kPeriodS;
        moving[0].x_m += moving[0].vel_x_mps * kPeriodS;
        min_clear = std::fmin(min_clear, std::hypot(x - moving[0].x_m, y - moving[0].y_m) - moving[0].radius_m);
    }
    CHECK(min_clear >= 0.0);
    CHECK(std::hypot(x - 40.0f, y - 70.0f) <= params.epsilon_m);
}

TEST(PlannerClosedLoop, TargetInsideAnObstacleStopsAtTheBoundaryWithAFlag) {
    PlannerParams params;
    const ObstacleState obs[1] = {{60.0f, 30.0f, 5.0f, 0.0f, 0.0f}};
    UgvPlanner planner(params);
    float x = kBaseX, y = kBaseY;
    double min_clear = 1e9, late_speed_max = 0, late_speed_first = -1;
    std::uint16_t flags = 0;
    for (int k = 0; k < kSteps; ++k) {
        PlannerInput in;
        in.x_m = x;
        in.y_m = y;
        in.has_target = true;
        in.target_x_m = 61.0f;  // inside the obstacle
        in.target_y_m = 31.0f;
        in.obstacles = obs;
        in.obstacle_count = 1;
        const PlannerOutput out = planner.step(in);
        x += out.vel_x_mps * kPeriodS;
        y += out.vel_y_mps * kPeriodS;
        min_clear = std::fmin(min_clear, std::hypot(x - 60.0, y - 30.0) - 5.0);
        const double speed = std::hypot(out.vel_x_mps, out.vel_y_mps);
        if (k >= kSteps - 200) {
            if (late_speed_first < 0) late_speed_first = speed;
            late_speed_max = std::fmax(late_speed_max, speed);
        }
        flags = out.flags;
    }
    // Slack lets the UGV into the margin by at most v_max / (gamma kappa) (steady state of
    // the relaxed CBF row); it never reaches r_o itself.
    const double tolerance = params.max_speed_mps / (params.gamma * params.slack_penalty);
    CHECK(min_clear >= params.margin_m - tolerance - 1e-3);
    CHECK(flags & kFlagTargetInObstacle);
    CHECK(flags & kFlagStoppedAtBoundary);
    CHECK(late_speed_max < kStoppedSpeedMps);  // settled, no oscillation that grows
}

TEST(PlannerClosedLoop, FormationOfTwentyKeepsMinimumSeparation) {
    PlannerParams params;
    params.inter_ugv = true;
    constexpr int kN = 20;
    UgvPlanner* p[kN];
    float x[kN], y[kN], tx[kN], ty[kN];
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(10.0f, 90.0f);
    for (int i = 0; i < kN; ++i) {
        p[i] = new UgvPlanner(params);
        x[i] = 70.0f + 2.0f * static_cast<float>(i % 5);  // 5 x 4 formation at 2 m spacing near the base
        y[i] = 2.0f + 2.0f * static_cast<float>(i / 5);
        tx[i] = u(rng);
        ty[i] = u(rng);
    }
    double min_sep = 1e9;
    int reached = 0;
    for (int k = 0; k < 2 * kSteps; ++k) {
        float vx[kN], vy[kN];
        for (int i = 0; i < kN; ++i) {
            PeerState peers[kN];
            std::uint8_t n = 0;
            for (int j = 0; j < kN; ++j) {
                if (j != i) peers[n++] = PeerState{static_cast<std::uint8_t>(j), x[j], y[j]};
            }
            PlannerInput in;
            in.x_m = x[i];
            in.y_m = y[i];
            in.has_target = true;
            in.target_x_m = tx[i];
            in.target_y_m = ty[i];
            in.peers = peers;
            in.peer_count = n;
            const PlannerOutput out = p[i]->step(in);
            vx[i] = out.vel_x_mps;
            vy[i] = out.vel_y_mps;
        }
        for (int i = 0; i < kN; ++i) {
            x[i] += vx[i] * kPeriodS;
            y[i] += vy[i] * kPeriodS;
        }
        for (int i = 0; i < kN; ++i) {
            for (int j = i + 1; j < kN; ++j) min_sep = std::fmin(min_sep, std::hypot(x[i] - x[j], y[i] - y[j]));
        }
    }
    for (int i = 0; i < kN; ++i) {
        if (std::hypot(x[i] - tx[i], y[i] - ty[i]) <= 0.5f) ++reached;
        delete p[i];
    }
    char msg[96];
    std::snprintf(msg, sizeof msg, "min separation %.4f m, %d of %d near their targets", min_sep, reached, kN);
    // Discrete-time CBF: the continuous guarantee holds up to O(T^2) per step.
    CHECK_TEXT(min_sep >= params.min_separation_m - 0.02, msg);
    CHECK_TEXT(reached >= kN - 2, msg);
}
