#include "planner/planner_params.hpp"

namespace fleet::planner {

namespace {
bool positive_finite(float v) { return v > 0.0f && v < 1e30f; }
}  // namespace

bool params_valid(const PlannerParams& p) {
    return positive_finite(p.kappa_f) && positive_finite(p.slack_penalty) && positive_finite(p.eta) &&
           positive_finite(p.gamma) && p.margin_m >= 0.0f && p.margin_m < 100.0f && positive_finite(p.max_speed_mps) &&
           positive_finite(p.max_accel_mps2) && positive_finite(p.period_s) && positive_finite(p.epsilon_m) &&
           positive_finite(p.min_separation_m) && positive_finite(p.inter_ugv_gamma);
}

float slack_intrusion_m(const PlannerParams& p, float gamma_scale) {
    const float g = p.gamma * (gamma_scale > 0.0f && gamma_scale <= 1.0f ? gamma_scale : 1.0f);
    return p.max_speed_mps / (g * p.slack_penalty);
}

}  // namespace fleet::planner
