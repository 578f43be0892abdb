#include "planner/ugv_planner.hpp"

#include <cmath>

namespace fleet::planner {

namespace {

bool finite2(float a, float b) { return std::isfinite(a) && std::isfinite(b); }

constexpr float kMaxAbsPositionM = 1000.0f;
constexpr float kDeadlockRangeM = 2.0f;  // barrier value below which head-on approaches are deflected
constexpr float kHeadOnCos = 0.98f;      // within ~11 degrees of head-on

/// |(dx, dy)| for checked inputs (positions within kMaxAbsPositionM, finite velocities): no
/// overflow to guard against, so no hypotf(), a long libm routine on the Cortex-M4F.
float length(float dx, float dy) { return std::sqrt(dx * dx + dy * dy); }

bool position_ok(float x, float y) {
    return finite2(x, y) && std::fabs(x) <= kMaxAbsPositionM && std::fabs(y) <= kMaxAbsPositionM;
}

float move_toward(float v, float target, float step) {
    if (v > target + step) return v - step;
    if (v < target - step) return v + step;
    return target;
}

}  // namespace

UgvPlanner::UgvPlanner(const PlannerParams& params) : params_(params), params_ok_(params_valid(params)) {
    // Objective |u - u_nom|^2 + kappa delta^2 = 1/2 z^T H z + f^T z + const.
    problem_.H.setZero();
    problem_.H(0, 0) = 2.0f;
    problem_.H(1, 1) = 2.0f;
    problem_.H(2, 2) = 2.0f * params_.slack_penalty;
    qp_.prepare(problem_.H);  // H checked (and factored for the fallback) at configuration, not on the first step
}

void UgvPlanner::reset() {
    last_vx_ = last_vy_ = 0.0f;
    qp_.reset();
}

void UgvPlanner::brake(PlannerOutput& out) {
    const float step = params_ok_ ? params_.max_accel_mps2 * params_.period_s : 0.0f;
    last_vx_ = out.vel_x_mps = params_ok_ ? move_toward(last_vx_, 0.0f, step) : 0.0f;
    last_vy_ = out.vel_y_mps = params_ok_ ? move_toward(last_vy_, 0.0f, step) : 0.0f;
}

PlannerOutput UgvPlanner::step(const PlannerInput& in) {
    PlannerOutput out;
    if (!params_ok_ || !position_ok(in.x_m, in.y_m)) {
        out.flags = kFlagBadInput;
        brake(out);
        return out;
    }
    const StepInputs s = read_inputs(in, out);
    const std::uint8_t n_obs = inflate_obstacles(in, s, out);
    nominal_input(in, s, out);
    out.barrier = composite_barrier(in.x_m, in.y_m, obstacles_, n_obs, 0.0f, params_.eta);  // margins folded in
    steer_nominal(s, out);
    int r = build_rows(s, out);
    if (params_.inter_ugv) r = add_peer_rows(in, r, out);
    if (out.rejected_inputs != 0) out.flags |= kFlagInputRejected;
    problem_.rows = r;
    out.rows = static_cast<std::uint8_t>(r + kBoxRows);  // the constraints as written, bounds included
    solve(out, s);
    return out;
}

UgvPlanner::StepInputs UgvPlanner::read_inputs(const PlannerInput& in, PlannerOutput& out) const {
    StepInputs s;
    s.target_ok = in.has_target && position_ok(in.target_x_m, in.target_y_m);
    if (!s.target_ok) out.flags |= kFlagNoTarget;
    s.advised = in.margin_add_m > 0.0f || in.gamma_scale < 1.0f;
    if (s.advised) out.flags |= kFlagAdvised;
    s.gamma_scale = (std::isfinite(in.gamma_scale) && in.gamma_scale > 0.0f && in.gamma_scale < 1.0f)
                        ? in.gamma_scale : 1.0f;
    // b_l of (17) keeps the slack's intrusion bound (baseline); the monitor's advice adds to it.
    // The bound is the unadvised gain's: a gain change must not step the margin (the advice's
    // own margin, ramped, covers the larger intrusion of a smaller gain).
    s.margin_m = slack_intrusion_m(params_, 1.0f) + params_.margin_m +
                 (std::isfinite(in.margin_add_m) && in.margin_add_m > 0.0f ? in.margin_add_m : 0.0f);
    return s;
}

std::uint8_t UgvPlanner::inflate_obstacles(const PlannerInput& in, const StepInputs& s, PlannerOutput& out) {
    // Obstacles: drop invalid ones (counted), keep at most kMaxObstacles.
    std::uint8_t n_obs = 0;
    for (std::uint8_t l = 0; l < in.obstacle_count; ++l) {
        const ObstacleState& o = in.obstacles[l];
        const bool ok = position_ok(o.x_m, o.y_m) && std::isfinite(o.radius_m) && o.radius_m > 0.0f &&
                        finite2(o.vel_x_mps, o.vel_y_mps);
        if (!ok || n_obs == kMaxObstacles) {
            ++out.rejected_inputs;
            continue;
        }
        // The margin is folded into the radius of b_l (17), shrunk where it would swallow the
        // target: a target the UAVs placed near an obstacle stays reachable (x* keeps eps/2 of
        // barrier), while the obstacle itself (r_o) is never given up.
        float m = s.margin_m;
        if (s.target_ok) {
            const float clearance = length(in.target_x_m - o.x_m, in.target_y_m - o.y_m) - o.radius_m;
            if (params_.reach_target_in_obstacle && clearance <= s.margin_m) {
                out.flags |= kFlagTargetInObstacle;  // `reach`: this obstacle gets no barrier
                continue;
            }
            if (clearance <= 0.0f) {
                out.flags |= kFlagTargetInObstacle;
            } else if (clearance - 0.5f * params_.epsilon_m < m) {
                const float room = clearance - 0.5f * params_.epsilon_m;
                m = room > 0.0f ? room : 0.0f;
            }
        }
        ObstacleState inflated = o;
        inflated.radius_m = o.radius_m + m;
        obstacles_[n_obs++] = inflated;
    }
    return n_obs;
}

void UgvPlanner::nominal_input(const PlannerInput& in, const StepInputs& s, PlannerOutput& out) const {
    // Descent of the attractive potential towards x* (13)-(15), saturated (docs/design.md §4).
    float ux_nom = 0.0f, uy_nom = 0.0f;
    if (s.target_ok) {
        ux_nom = -params_.kappa_f * (in.x_m - in.target_x_m);
        uy_nom = -params_.kappa_f * (in.y_m - in.target_y_m);
        const float n = std::sqrt(ux_nom * ux_nom + uy_nom * uy_nom);
        if (n > params_.max_speed_mps) {
            ux_nom *= params_.max_speed_mps / n;
            uy_nom *= params_.max_speed_mps / n;
        }
        if (length(in.x_m - in.target_x_m, in.y_m - in.target_y_m) <= params_.epsilon_m) {
            out.flags |= kFlagTargetReached;
        }
    }
    out.nominal_x_mps = ux_nom;
    out.nominal_y_mps = uy_nom;
}

void UgvPlanner::steer_nominal(const StepInputs& s, PlannerOutput& out) const {
    // Deadlock breaking: a CBF stops a UGV that drives straight at an obstacle's centre
    // (u_nom anti-parallel to grad b of (19), the only symmetric equilibrium). Near the barrier
    // and head-on, the nominal input gets a tangential part, always passing the same way round.
    // Not when the target lies inside an obstacle: there the UGV is to stop at the boundary.
    float ux_nom = out.nominal_x_mps, uy_nom = out.nominal_y_mps;
    const BarrierValue& bv = out.barrier;
    const float u_norm = std::sqrt(ux_nom * ux_nom + uy_nom * uy_nom);
    if (bv.valid && bv.b < kDeadlockRangeM && u_norm > 0.0f && !(out.flags & kFlagTargetInObstacle)) {
        const float g = std::sqrt(bv.grad_x * bv.grad_x + bv.grad_y * bv.grad_y);
        const float cos_a = g > 0.0f ? (ux_nom * bv.grad_x + uy_nom * bv.grad_y) / (u_norm * g) : 0.0f;
        if (cos_a < -kHeadOnCos) {
            const float tx = -bv.grad_y / g, ty = bv.grad_x / g;  // grad rotated +90 degrees
            ux_nom += 0.5f * u_norm * tx;
            uy_nom += 0.5f * u_norm * ty;
        } else if (s.advised && cos_a < 0.0f && g > 0.0f) {
            // Advised (the monitor saw this UGV's phi3 robustness run low): steer along the
            // barrier's level set instead of into it, at the same speed - the proactive
            // trajectory adjustment of Table 2, which leaves the CBF row nothing to relax.
            const float inward = (ux_nom * bv.grad_x + uy_nom * bv.grad_y) / (g * g);
            float vx = ux_nom - inward * bv.grad_x, vy = uy_nom - inward * bv.grad_y;
            const float v = std::sqrt(vx * vx + vy * vy);
            if (v > 0.0f) {
                ux_nom = vx * (u_norm / v);
                uy_nom = vy * (u_norm / v);
            }
        }
    }
    out.nominal_x_mps = ux_nom;
    out.nominal_y_mps = uy_nom;
}

void UgvPlanner::set_row(int r, float a0, float a1, float a2, float bound) {
    problem_.A(r, 0) = a0;
    problem_.A(r, 1) = a1;
    problem_.A(r, 2) = a2;
    problem_.b(r) = bound;
}

int UgvPlanner::build_rows(const StepInputs& s, const PlannerOutput& out) {
    // Objective |u - u_nom|^2 + kappa delta^2 (21): f = (-2 u_nom, 0), H fixed at construction.
    problem_.f(0) = -2.0f * out.nominal_x_mps;
    problem_.f(1) = -2.0f * out.nominal_y_mps;
    problem_.f(2) = 0.0f;
    // Rows A z >= b.
    int r = 0;
    const BarrierValue& bv = out.barrier;
    if (bv.valid) {  // (20) with slack (22): grad b . u + db/dt >= -gamma b - delta
        set_row(r++, bv.grad_x, bv.grad_y, 1.0f, -params_.gamma * s.gamma_scale * bv.b - bv.db_dt);
    }
    // Velocity and rate boxes (6d) and delta >= 0 (22), as the QP's bounds: per axis the tighter
    // of |u| <= vmax and |u - u_last| <= dv (u_last is inside the velocity box, so they meet).
    const float vmax = params_.max_speed_mps, dv = params_.max_accel_mps2 * params_.period_s;
    const float last[2] = {last_vx_, last_vy_};
    for (int k = 0; k < 2; ++k) {
        const float lo = last[k] - dv, hi = last[k] + dv;
        problem_.lo(k) = lo > -vmax ? lo : -vmax;
        problem_.hi(k) = hi < vmax ? hi : vmax;
    }
    problem_.lo(2) = 0.0f;
    return r;
}

int UgvPlanner::add_peer_rows(const PlannerInput& in, int r, PlannerOutput& out) {
    // The kMaxPeerRows nearest valid peers within kPeerRangeM, nearest first (of equal
    // distances the later index first), in one pass: an insertion into a short sorted list.
    std::uint8_t near[kMaxPeerRows];
    float near_d2[kMaxPeerRows];
    std::uint8_t n = 0;
    const std::uint8_t count = in.peer_count < kMaxPeers ? in.peer_count : kMaxPeers;
    if (in.peer_count > kMaxPeers) {
        out.peers_over_capacity = static_cast<std::uint8_t>(in.peer_count - kMaxPeers);
        out.rejected_inputs = static_cast<std::uint8_t>(out.rejected_inputs + out.peers_over_capacity);
    }
    constexpr float kRange2 = kPeerRangeM * kPeerRangeM;
    for (std::uint8_t j = 0; j < count; ++j) {
        if (!position_ok(in.peers[j].x_m, in.peers[j].y_m)) {
            ++out.rejected_inputs;
            continue;
        }
        const float px = in.x_m - in.peers[j].x_m, py = in.y_m - in.peers[j].y_m;
        const float d2 = px * px + py * py;
        if (!(d2 <= kRange2)) continue;
        std::uint8_t pos = n;
        while (pos > 0 && near_d2[pos - 1] >= d2) --pos;  // before the equal ones: later index first
        if (pos == kMaxPeerRows) continue;
        const std::uint8_t last = n < kMaxPeerRows ? n : static_cast<std::uint8_t>(kMaxPeerRows - 1);
        for (std::uint8_t k = last; k > pos; --k) {
            near[k] = near[k - 1];
            near_d2[k] = near_d2[k - 1];
        }
        near[pos] = j;
        near_d2[pos] = d2;
        if (n < kMaxPeerRows) ++n;
    }
    // Each UGV takes half of h_ij = |x_i - x_j|^2 - d_min^2: 2 (x_i - x_j) . u >= -gamma_ij h_ij / 2.
    const float dmin = params_.min_separation_m;
    for (std::uint8_t k = 0; k < n; ++k) {
        const PeerState& p = in.peers[near[k]];
        const float px = in.x_m - p.x_m, py = in.y_m - p.y_m;
        set_row(r++, 2.0f * px, 2.0f * py, 0.0f, -0.5f * params_.inter_ugv_gamma * (near_d2[k] - dmin * dmin));
    }
    return r;
}

void UgvPlanner::solve(PlannerOutput& out, const StepInputs& s) {
    out.qp_status = qp_.solve(problem_, solution_);
    out.qp_iterations = solution_.iterations;
    out.active_rows = solution_.active_count;
    if (out.qp_status != qp::QpStatus::Optimal || !finite2(solution_.u(0), solution_.u(1))) {
        out.flags |= kFlagQpFallback;
        brake(out);
        return;
    }
    last_vx_ = out.vel_x_mps = solution_.u(0);
    last_vy_ = out.vel_y_mps = solution_.u(1);
    out.slack = solution_.u(2) > 0.0f ? solution_.u(2) : 0.0f;
    const bool still = length(out.vel_x_mps, out.vel_y_mps) < kStoppedSpeedMps;
    if (still && s.target_ok && !(out.flags & kFlagTargetReached) && (out.flags & kFlagTargetInObstacle)) {
        out.flags |= kFlagStoppedAtBoundary;
    }
}

}  // namespace fleet::planner
