#include "coverage/coverage_params.hpp"

namespace fleet::coverage {

namespace {
bool positive_finite(float v) { return v > 0.0f && v < 1e30f; }  // false for NaN too
}  // namespace

bool params_valid(const CoverageParams& p) {
    return positive_finite(p.beta) && positive_finite(p.lambda_per_m2) && positive_finite(p.sensing_radius_m) &&
           p.sensing_radius_m <= 500.0f && positive_finite(p.comm_radius_m) && positive_finite(p.kappa_a) &&
           positive_finite(p.max_speed_mps) && positive_finite(p.max_accel_mps2) && positive_finite(p.period_s) &&
           (p.mode == NeighbourMode::Bus || p.mode == NeighbourMode::Range);
}

}  // namespace fleet::coverage
