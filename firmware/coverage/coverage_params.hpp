#pragma once
// Parameters of the coverage layer (paper §3.2, §4). Defaults are the paper's where it
// gives them (beta, lambda, r_s, r_c, kappa_a); speed and rate limits and the control
// period are ours (the paper leaves them open; docs/design.md §4) and come from the scenario.
#include <cstdint>

namespace fleet::coverage {

/// Which UAVs bound a UAV's Voronoi cell (docs/design.md §4).
enum class NeighbourMode : std::uint8_t {
    Bus,    ///< every UAV heard on the bus: the cells partition Q exactly
    Range,  ///< paper: only UAVs within r_c; cells of far-apart UAVs may overlap
};

struct CoverageParams {
    float beta = 1.0f;                 ///< sensing peak (eq. 8)
    float lambda_per_m2 = 0.02f;       ///< sensing attenuation lambda (eq. 8)
    float sensing_radius_m = 50.0f;    ///< r_s: the sensing weight is 0 beyond it
    float comm_radius_m = 20.0f;       ///< r_c: neighbours in Range mode
    float kappa_a = 0.6f;              ///< coverage gain (eq. 9)
    float max_speed_mps = 2.0f;        ///< |u| bound (6d); the command is scaled, not clipped per axis
    float max_accel_mps2 = 2.0f;       ///< |du/dt| bound (6d): |u_k - u_{k-1}| <= max_accel * period
    float period_s = 0.1f;             ///< control period
    NeighbourMode mode = NeighbourMode::Bus;
};

/// True when every parameter is finite and in its domain (positive gains and radii).
bool params_valid(const CoverageParams& p);

}  // namespace fleet::coverage
