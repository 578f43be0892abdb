#include "guidance/target_check.hpp"

#include <cmath>

namespace fleet::guidance {

namespace {

// A point pushed onto a zone's boundary may land a rounding error inside it.
constexpr float kPlacedToleranceM = 1e-3f;

using Capsule = ClearanceZones::Capsule;

/// Closest point of segment [a, b] to p.
void closest_on_track(const Capsule& c, float px, float py, float& qx, float& qy) {
    const float dx = c.bx - c.ax, dy = c.by - c.ay;
    const float len2 = dx * dx + dy * dy;
    float s = len2 > 0.0f ? ((px - c.ax) * dx + (py - c.ay) * dy) / len2 : 0.0f;
    s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    qx = c.ax + s * dx;
    qy = c.ay + s * dy;
}

float distance_to_track(const Capsule& c, float px, float py) {
    float qx = 0.0f, qy = 0.0f;
    closest_on_track(c, px, py, qx, qy);
    return std::sqrt((px - qx) * (px - qx) + (py - qy) * (py - qy));
}

}  // namespace

void build_clearance_zones(const TrackedObstacle* obstacles, std::uint8_t count, float t_from_s, float t_to_s,
                           float clearance_m, ClearanceZones& out) {
    if (!(t_to_s >= t_from_s)) t_to_s = t_from_s;
    out.count = count < ClearanceZones::kMax ? count : ClearanceZones::kMax;
    for (std::uint8_t k = 0; k < out.count; ++k) {
        const TrackedObstacle& o = obstacles[k];
        out.zone[k] = Capsule{o.x_m + o.vel_x_mps * t_from_s, o.y_m + o.vel_y_mps * t_from_s,
                              o.x_m + o.vel_x_mps * t_to_s,   o.y_m + o.vel_y_mps * t_to_s,
                              o.radius_m + clearance_m,       o.radius_m};
    }
}

TargetCheck check_target(float target_x_m, float target_y_m, const TrackedObstacle* obstacles, std::uint8_t count,
                         float t_from_s, float t_to_s, float clearance_m, float place_extra_m) {
    ClearanceZones zones;
    build_clearance_zones(obstacles, count, t_from_s, t_to_s, clearance_m, zones);
    return check_target(target_x_m, target_y_m, zones, place_extra_m);
}

TargetCheck check_target(float target_x_m, float target_y_m, const ClearanceZones& zones, float place_extra_m) {
    TargetCheck out;
    out.x_m = target_x_m;
    out.y_m = target_y_m;
    const Capsule* const zone = zones.zone;
    const std::uint8_t n = zones.count;
    // Verdict: the worst of the obstacles' verdicts at the original target.
    for (std::uint8_t k = 0; k < n; ++k) {
        const Capsule& c = zone[k];
        const float now = std::sqrt((target_x_m - c.ax) * (target_x_m - c.ax) + (target_y_m - c.ay) * (target_y_m - c.ay));
        TargetVerdict v = TargetVerdict::Safe;
        if (now < c.obstacle_radius) v = TargetVerdict::InsideObstacle;
        else if (now < c.radius) v = TargetVerdict::InsideMargin;
        else if (distance_to_track(c, target_x_m, target_y_m) < c.radius) v = TargetVerdict::MovingTrack;
        if (v != TargetVerdict::Safe && (out.verdict == TargetVerdict::Safe || v < out.verdict)) out.verdict = v;
    }
    if (out.verdict == TargetVerdict::Safe) return out;

    // Push out of every zone that contains the point, to its boundary plus place_extra.
    float px = target_x_m, py = target_y_m;
    for (std::uint8_t push = 0; push < kMaxPushes; ++push) {
        bool moved = false;
        for (std::uint8_t k = 0; k < n; ++k) {
            const Capsule& c = zone[k];
            float qx = 0.0f, qy = 0.0f;
            closest_on_track(c, px, py, qx, qy);
            const float dx = px - qx, dy = py - qy;
            const float d = std::sqrt(dx * dx + dy * dy);
            const float want = c.radius + place_extra_m;
            if (d >= want - kPlacedToleranceM) continue;  // placed on the boundary by an earlier push
            // At the track itself the direction is undefined: leave perpendicular to it (or +x).
            float ux = 1.0f, uy = 0.0f;
            if (d > 1e-6f) {
                ux = dx / d;
                uy = dy / d;
            } else {
                const float tx = c.bx - c.ax, ty = c.by - c.ay, tl = std::sqrt(tx * tx + ty * ty);
                if (tl > 1e-6f) {
                    ux = -ty / tl;
                    uy = tx / tl;
                }
            }
            px = qx + ux * want;
            py = qy + uy * want;
            moved = true;
        }
        if (!moved) {
            out.corrected = true;
            out.x_m = px;
            out.y_m = py;
            return out;
        }
    }
    return out;  // zones too close together to leave within kMaxPushes: not corrected
}

}  // namespace fleet::guidance
