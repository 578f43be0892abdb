#pragma once
// Target check at handoff (paper §3.1-§3.3): phi3's predicate |x - x_o(t)| >= r_o evaluated
// at a UGV's target x* with clearance, for every obstacle along its predicted track over
// [t_from, t_to] (constant velocity, as the UAVs report it). A target that fails is moved to
// the nearest point outside the failing obstacle's clearance zone (a disc, or for a moving
// obstacle the capsule its disc sweeps), repeated while another zone contains the point.
// Pure geometry: O(obstacles x kMaxPushes), no allocation.
#include <cstdint>

namespace fleet::guidance {

struct TrackedObstacle {
    float x_m = 0.0f, y_m = 0.0f;  ///< centre at t = 0
    float radius_m = 0.0f;
    float vel_x_mps = 0.0f, vel_y_mps = 0.0f;
};

enum class TargetVerdict : std::uint8_t {
    Safe = 0,
    InsideObstacle = 1,  ///< within r_o of an obstacle's centre at t_from
    InsideMargin = 2,    ///< within r_o + clearance at t_from
    MovingTrack = 3,     ///< clear now, but a moving obstacle's clearance zone reaches it before t_to
};

struct TargetCheck {
    TargetVerdict verdict = TargetVerdict::Safe;
    bool corrected = false;  ///< a safe point was found (x_m, y_m); false with a failing verdict: none within kMaxPushes
    float x_m = 0.0f, y_m = 0.0f;
};

constexpr std::uint8_t kMaxPushes = 8;

/// The zones of one check time: per obstacle the capsule its clearance disc sweeps over
/// [t_from, t_to]. They are the same for every target checked at that time (the monitor checks
/// all UGVs' targets each tick), so they are built once.
struct ClearanceZones {
    static constexpr std::uint8_t kMax = 32;
    struct Capsule {
        float ax, ay, bx, by;  ///< the centre's track: from a (t_from) to b (t_to)
        float radius;          ///< r_o + clearance
        float obstacle_radius;  ///< r_o
    };
    Capsule zone[kMax];
    std::uint8_t count = 0;  ///< min(obstacles, kMax)
};

/// clearance_m: r_o + clearance_m is the zone a target must stay out of.
void build_clearance_zones(const TrackedObstacle* obstacles, std::uint8_t count, float t_from_s, float t_to_s,
                           float clearance_m, ClearanceZones& out);

/// The corrected target is placed place_extra_m beyond a zone (e.g. the reach tolerance
/// epsilon, so that every point within epsilon of it is clear too).
TargetCheck check_target(float target_x_m, float target_y_m, const ClearanceZones& zones, float place_extra_m);

/// Both in one: the zones built for this one target.
TargetCheck check_target(float target_x_m, float target_y_m, const TrackedObstacle* obstacles, std::uint8_t count,
                         float t_from_s, float t_to_s, float clearance_m, float place_extra_m);

}  // namespace fleet::guidance
