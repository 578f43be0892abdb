#pragma once
// Synthetic missions in the paper's default scenario (§4): 20 UAVs converge from random
// starts to points around the three signals (the points are their Voronoi centroids c_V),
// handoff at t_c, then 20 UGVs drive from a formation at the base [80, 0] straight to their
// targets x* (the UAVs' final points) at a bounded speed, around three obstacles placed off
// the routes. Faults break one formula each, with a known sign.
#include <cstdint>

#include "trace.hpp"

namespace fleet::monitor::testing {

struct MissionFaults {
    bool uav_stuck = false;          ///< UAV 0 stays 0.5 m from its centroid: phi2, phi2_alg1 violated
    bool signal_uncovered = false;   ///< signal 2 has sigma 0.1, no UAV within 0.3 m: phi1 violated
    bool ugv_collides = false;       ///< an obstacle sits on UGV 0's route: phi3 violated
    bool ugv_stops_short = false;    ///< UGV 1 stops 1 m before its target: phi4, phi4_stay violated
};

constexpr double kMissionEndS = 200.0;  // t_f
constexpr double kHandoffS = 100.0;     // t_c

Trace synthetic_mission(double period_s, std::uint32_t seed, const MissionFaults& faults);

}  // namespace fleet::monitor::testing
