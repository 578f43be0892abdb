#pragma once
// Parameters of the UGV planner (paper §3.4, §4). kappa_f, the slack penalty kappa and
// epsilon are the paper's; eta, gamma, the margin, the limits and the rate are ours
// (docs/design.md §4: the paper leaves them open) and come from the scenario file.
#include <cstdint>

namespace fleet::planner {

struct PlannerParams {
    float kappa_f = 2.0f;          ///< attractive gain: u_nom = -kappa_f (x - x*) (eq. 13-15, docs/design.md §4)
    float slack_penalty = 100.0f;  ///< kappa on delta^2 (eq. 21)
    float eta = 4.0f;              ///< log-sum-exp sharpness (eq. 18-19), 1/m
    float gamma = 1.0f;            ///< class-K gain: alpha(b) = gamma b (eq. 20), 1/s
    float margin_m = 0.0f;         ///< extra margin beyond the slack's intrusion bound (the baseline of Table 2: 0)
    float max_speed_mps = 2.0f;    ///< velocity box |u_x|, |u_y| <= max_speed (6d)
    float max_accel_mps2 = 2.0f;   ///< rate box |u_k - u_{k-1}| <= max_accel * period per axis (6d)
    float period_s = 0.1f;
    float epsilon_m = 0.15f;       ///< target reached when |x - x*| <= epsilon (phi4)
    bool inter_ugv = false;        ///< pairwise CBF rows against the nearest UGVs (formation scenarios)
    float min_separation_m = 1.0f; ///< d_min of the inter-UGV barrier
    float inter_ugv_gamma = 1.0f;  ///< class-K gain of the inter-UGV rows, 1/s
    /// A target inside an obstacle's margin: false - keep the barrier (stop at the boundary);
    /// true - drop that obstacle's barrier and drive to the raw target (phi3 may fail; the
    /// paper's own Table 1 behaviour, scenario `target_in_obstacle: reach`).
    bool reach_target_in_obstacle = false;
};

/// How far the relaxed CBF row lets a UGV into its barrier: at a standstill against the pull
/// of u_nom (|u_nom| <= max_speed) the QP's optimum has delta = max_speed / kappa and
/// b = -delta / gamma_eff, so b >= -max_speed / (gamma_eff kappa) (2 cm with the defaults).
/// The barrier's margin is at least this, so phi3's |x - x_o| - r_o stays >= 0 (eq. 17, 20, 22).
float slack_intrusion_m(const PlannerParams& p, float gamma_scale);

/// True when every parameter is finite and in its domain.
bool params_valid(const PlannerParams& p);

}  // namespace fleet::planner
