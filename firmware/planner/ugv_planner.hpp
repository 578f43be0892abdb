#pragma once
// One UGV planning step (paper §3.4, docs/design.md §4): the QP of eq. (21)-(22) over
// z = (u_x, u_y, delta):
//     minimise |u - u_nom|^2 + kappa delta^2,   u_nom = -kappa_f (x - x*) saturated
//     s.t.  grad b . u + db/dt >= -gamma b - delta     composite obstacle CBF (eq. 19-20)
//           |u_x|, |u_y| <= max_speed                  velocity box (6d)
//           |u - u_prev| <= max_accel T per axis        rate box (6d)
//           delta >= 0
//           2 (x - x_j) . u >= -gamma_ij (|x - x_j|^2 - d_min^2) / 2   per nearby UGV j
// The printed APF "gradient" (13)-(15) does not depend on u, so it cannot shape the QP;
// the intended controller tracks the attractive-potential descent direction u_nom
// (docs/design.md §4). Inter-UGV rows split each pairwise barrier in half, as decentralised
// barrier certificates do, so each UGV needs only its neighbours' positions.
// Safe command on failure (invalid input, infeasible QP, iteration limit): brake at
// the rate limit towards standstill, with a flag. Never a NaN.
#include <cstdint>

#include "planner/composite_barrier.hpp"
#include "planner/planner_params.hpp"
#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"

namespace fleet::planner {

constexpr int kQpVars = 3;  ///< u_x, u_y and the slack delta (DiagonalQp3 is for N = 3)
/// General rows: CBF 1 + peers 8 (+3 spare, a multiple of 4 for the vector row loops); the
/// velocity and rate boxes and delta >= 0 are the QP's bounds (QpBoxProblem3).
constexpr int kQpRows = 12;
constexpr std::uint8_t kMaxObstacles = 16;
constexpr std::uint8_t kMaxPeerRows = 8;
/// Peers one step considers (PlannerInput::peer_count): a fleet of at most kMaxPeers + 1 UGVs.
/// A node checks its fleet against it at configuration (peer_capacity_ok()); peers beyond it
/// in a step are not searched, and counted (PlannerOutput::peers_over_capacity).
constexpr std::uint8_t kMaxPeers = 32;
constexpr float kPeerRangeM = 10.0f;  ///< peers farther than this get no row
constexpr float kStoppedSpeedMps = 0.05f;

struct PeerState {
    std::uint8_t id = 0;
    float x_m = 0.0f;
    float y_m = 0.0f;
};

struct PlannerInput {
    float x_m = 0.0f;
    float y_m = 0.0f;
    bool has_target = false;
    float target_x_m = 0.0f;
    float target_y_m = 0.0f;
    const ObstacleState* obstacles = nullptr;
    std::uint8_t obstacle_count = 0;
    const PeerState* peers = nullptr;
    std::uint8_t peer_count = 0;
    float margin_add_m = 0.0f;  ///< monitor advice: added to the margin
    float gamma_scale = 1.0f;   ///< monitor advice: multiplies gamma, (0, 1]
};

enum PlannerFlag : std::uint16_t {
    kFlagTargetReached = 1u << 0,
    kFlagStoppedAtBoundary = 1u << 1,  ///< standing still short of the target (target inside an obstacle)
    kFlagAdvised = 1u << 2,
    kFlagTargetInObstacle = 1u << 3,   ///< the target lies inside an obstacle (r_o): unreachable
    kFlagQpFallback = 1u << 4,         ///< QP failed: braking
    kFlagBadInput = 1u << 5,           ///< own position invalid: braking
    kFlagNoTarget = 1u << 6,
    kFlagInputRejected = 1u << 7,      ///< some obstacle/peer dropped (invalid or over capacity)
};

struct PlannerOutput {
    float vel_x_mps = 0.0f;
    float vel_y_mps = 0.0f;
    float slack = 0.0f;  ///< delta
    float nominal_x_mps = 0.0f;
    float nominal_y_mps = 0.0f;
    BarrierValue barrier;
    qp::QpStatus qp_status = qp::QpStatus::InvalidInput;
    std::uint8_t qp_iterations = 0;
    std::uint8_t active_rows = 0;
    std::uint8_t rows = 0;
    std::uint8_t rejected_inputs = 0;   ///< obstacles and peers dropped (invalid or over capacity)
    std::uint8_t peers_over_capacity = 0;  ///< of them: peers beyond kMaxPeers
    std::uint16_t flags = 0;
};

class UgvPlanner {
public:
    explicit UgvPlanner(const PlannerParams& params);

    /// One step. O(obstacles + peers + QP).
    PlannerOutput step(const PlannerInput& in);
    /// Forgets the previous command (rate box restarts from rest) and the warm start.
    void reset();
    const PlannerParams& params() const { return params_; }
    bool params_ok() const { return params_ok_; }
    /// True when a fleet of `ugvs` vehicles fits the peer capacity (each UGV's peers are the others).
    static constexpr bool peer_capacity_ok(std::uint32_t ugvs) { return ugvs <= std::uint32_t{kMaxPeers} + 1u; }

private:
    /// What one step reads from the advice and the target (validated).
    struct StepInputs {
        bool target_ok = false;
        bool advised = false;
        float gamma_scale = 1.0f;  ///< s_a of the CBF row, (0, 1]
        float margin_m = 0.0f;     ///< m_0 + margin + m_a (eq. 17)
    };

    StepInputs read_inputs(const PlannerInput& in, PlannerOutput& out) const;
    std::uint8_t inflate_obstacles(const PlannerInput& in, const StepInputs& s, PlannerOutput& out);
    void nominal_input(const PlannerInput& in, const StepInputs& s, PlannerOutput& out) const;
    void steer_nominal(const StepInputs& s, PlannerOutput& out) const;
    int build_rows(const StepInputs& s, const PlannerOutput& out);
    int add_peer_rows(const PlannerInput& in, int r, PlannerOutput& out);
    void set_row(int r, float a0, float a1, float a2, float bound);
    void solve(PlannerOutput& out, const StepInputs& s);
    void brake(PlannerOutput& out);

    static constexpr int kBoxRows = 9;  ///< velocity box 4, rate box 4, delta >= 0: constraints as bounds
    PlannerParams params_;
    bool params_ok_;
    /// H = diag(2, 2, 2 slack_penalty): the diagonal special case, DenseQp as its fallback.
    qp::DiagonalQp3<kQpRows> qp_;
    qp::QpBoxProblem3<kQpRows> problem_;
    qp::QpBoxSolution3<kQpRows> solution_;
    ObstacleState obstacles_[kMaxObstacles];
    float last_vx_ = 0.0f;
    float last_vy_ = 0.0f;
};

}  // namespace fleet::planner
