#include "coverage/coverage_controller.hpp"

#include <cmath>

namespace fleet::coverage {

namespace {

/// Scales (x, y) down to length <= limit; true when it had to.
bool limit_norm(float& x, float& y, float limit) {
    const float n2 = x * x + y * y;
    if (n2 <= limit * limit) return false;
    const float scale = limit / std::sqrt(n2);
    x *= scale;
    y *= scale;
    return true;
}

float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

template <int N>
CoverageController<N>::CoverageController(const CoverageParams& params)
    : params_(params), params_ok_(params_valid(params)), integrator_(params_ok_ ? params.lambda_per_m2 : 0.0f) {}

template <int N>
void CoverageController<N>::update_signals(const SignalSet& signals) {
    if (density_.version() != signals.version()) density_.rebuild(signals);
}

template <int N>
CoverageOutput CoverageController<N>::step(std::uint8_t self_id, float x_m, float y_m, const Neighbour* heard,
                                           std::size_t heard_count) {
    CoverageOutput out;
    if (!params_ok_) {
        out.flags = kFlagBadParams;
        last_vx_ = last_vy_ = 0.0f;
        return out;
    }
    if (!position_in_domain(x_m, y_m)) {
        out.flags = kFlagBadSelf;
        last_vx_ = last_vy_ = 0.0f;
        return out;
    }
    const LatticePoint self = to_lattice(x_m, y_m);
    prepare_neighbours(self_id, self, heard, heard_count, params_, neighbours_);
    compute_cell<N>(self_id, self, neighbours_, params_.sensing_radius_m, cell_);
    out.moments = integrator_.integrate(cell_, density_, x_m, y_m, params_.beta);

    out.cell_points = cell_.points;
    out.neighbours_used = neighbours_.count;
    out.cutting_neighbours = cell_.cutting_count;
    out.rejects = neighbours_.rejects;
    if (out.rejects.invalid_position != 0 || out.rejects.duplicate_id != 0) out.flags |= kFlagNeighbourRejected;
    if (out.rejects.over_capacity != 0) out.flags |= kFlagNeighbourOverflow;
    if (density_.empty()) out.flags |= kFlagNoSignals;

    float target_x = out.moments.centroid_x_m, target_y = out.moments.centroid_y_m;
    if (!(out.moments.mass > 0.0f)) {
        out.flags |= kFlagZeroMass;
        const bool outside = x_m < 0.0f || x_m > kDomainSideM || y_m < 0.0f || y_m > kDomainSideM;
        if (outside) {  // nothing to weigh out there: come back to Q
            out.flags |= kFlagOutsideDomain;
            target_x = clamp(x_m, 0.0f, kDomainSideM);
            target_y = clamp(y_m, 0.0f, kDomainSideM);
        }
    }

    // (9) u = -kappa_a (x - c_V), then |u| <= u_max and |u - u_prev| <= a_max * T (6d).
    float ux = -params_.kappa_a * (x_m - target_x);
    float uy = -params_.kappa_a * (y_m - target_y);
    if (limit_norm(ux, uy, params_.max_speed_mps)) out.flags |= kFlagSpeedSaturated;
    float dux = ux - last_vx_, duy = uy - last_vy_;
    if (limit_norm(dux, duy, params_.max_accel_mps2 * params_.period_s)) out.flags |= kFlagRateLimited;
    ux = last_vx_ + dux;
    uy = last_vy_ + duy;
    if (!std::isfinite(ux) || !std::isfinite(uy)) {  // cannot happen with valid params; never emit NaN
        ux = uy = 0.0f;
        out.flags |= kFlagBadSelf;
    }
    last_vx_ = out.vel_x_mps = ux;
    last_vy_ = out.vel_y_mps = uy;
    return out;
}

template class CoverageController<100>;
template class CoverageController<200>;

}  // namespace fleet::coverage
