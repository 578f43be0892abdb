// check_target (firmware/guidance/target_check.hpp) against a reference written here: the
// obstacle's centre track sampled at 1000 instants over [t_from, t_to] in double.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "guidance/target_check.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::guidance;

namespace {

constexpr int kSamples = 1000;

double centre_x(const TrackedObstacle& o, double t) { return static_cast<double>(o.x_m) + o.vel_x_mps * t; }
double centre_y(const TrackedObstacle& o, double t) { return static_cast<double>(o.y_m) + o.vel_y_mps * t; }

double dist_at(double px, double py, const TrackedObstacle& o, double t) {
    return std::hypot(px - centre_x(o, t), py - centre_y(o, t));
}

// Reference: min over the sampled track of |p - x_o(t)| - r_o.
double ref_clearance(double px, double py, const TrackedObstacle& o, double t0, double t1) {
    double best = INFINITY;
    for (int i = 0; i < kSamples; ++i) {
        const double t = t0 + (t1 - t0) * i / (kSamples - 1);
        best = std::fmin(best, dist_at(px, py, o, t) - o.radius_m);
    }
    return best;
}

struct RefVerdict {
    TargetVerdict verdict = TargetVerdict::Safe;
    bool ambiguous = false;  // a quantity within 1e-3 of a threshold
};

RefVerdict ref_verdict(double px, double py, const std::vector<TrackedObstacle>& obs, double t0, double t1, double clearance) {
    RefVerdict v;
    bool inside = false, margin = false, track = false;
    for (const TrackedObstacle& o : obs) {
        const double d0 = dist_at(px, py, o, t0);
        const double m = ref_clearance(px, py, o, t0, t1);
        inside |= d0 < o.radius_m;
        margin |= d0 < o.radius_m + clearance;
        track |= m <= clearance;
        v.ambiguous |= std::fabs(d0 - o.radius_m) < 1e-3 || std::fabs(d0 - o.radius_m - clearance) < 1e-3 ||
                       std::fabs(m - clearance) < 1e-3;
    }
    v.verdict = inside ? TargetVerdict::InsideObstacle
                       : margin ? TargetVerdict::InsideMargin : track ? TargetVerdict::MovingTrack : TargetVerdict::Safe;
    return v;
}

TargetCheck check_at(double px, double py, const std::vector<TrackedObstacle>& obs, double t0, double t1, double clearance,
                double extra) {
    return check_target(static_cast<float>(px), static_cast<float>(py), obs.data(), static_cast<std::uint8_t>(obs.size()),
                        static_cast<float>(t0), static_cast<float>(t1), static_cast<float>(clearance),
                        static_cast<float>(extra));
}

// A corrected target keeps clearance + place_extra from every obstacle's whole track.
void check_corrected_clear(const TargetCheck& c, const std::vector<TrackedObstacle>& obs, double t0, double t1,
                           double clearance, double extra) {
    CHECK(c.corrected);
    CHECK(std::isfinite(c.x_m) && std::isfinite(c.y_m));
    for (const TrackedObstacle& o : obs) CHECK(ref_clearance(c.x_m, c.y_m, o, t0, t1) >= clearance + extra - 2e-3);
}

TrackedObstacle obstacle(float x, float y, float r, float vx = 0.0f, float vy = 0.0f) {
    TrackedObstacle o;
    o.x_m = x;
    o.y_m = y;
    o.radius_m = r;
    o.vel_x_mps = vx;
    o.vel_y_mps = vy;
    return o;
}

struct Uniform {
    std::mt19937 gen;
    explicit Uniform(std::uint32_t seed) : gen(seed) {}
    double operator()(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(gen()) + 0.5) / 4294967296.0; }
};

double seg_point(double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    double s = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
    s = std::fmin(1.0, std::fmax(0.0, s));
    return std::hypot(px - ax - s * dx, py - ay - s * dy);
}

double cross(double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

// Distance between two obstacles' tracks (segments) over [t0, t1].
double track_distance(const TrackedObstacle& a, const TrackedObstacle& b, double t0, double t1) {
    const double a0x = centre_x(a, t0), a0y = centre_y(a, t0), a1x = centre_x(a, t1), a1y = centre_y(a, t1);
    const double b0x = centre_x(b, t0), b0y = centre_y(b, t0), b1x = centre_x(b, t1), b1y = centre_y(b, t1);
    const double c1 = cross(a0x, a0y, a1x, a1y, b0x, b0y), c2 = cross(a0x, a0y, a1x, a1y, b1x, b1y);
    const double c3 = cross(b0x, b0y, b1x, b1y, a0x, a0y), c4 = cross(b0x, b0y, b1x, b1y, a1x, a1y);
    if (c1 * c2 < 0 && c3 * c4 < 0) return 0.0;
    return std::fmin(std::fmin(seg_point(a0x, a0y, b0x, b0y, b1x, b1y), seg_point(a1x, a1y, b0x, b0y, b1x, b1y)),
                     std::fmin(seg_point(b0x, b0y, a0x, a0y, a1x, a1y), seg_point(b1x, b1y, a0x, a0y, a1x, a1y)));
}

}  // namespace

TEST_GROUP(TargetCheck){};

TEST(TargetCheck, StaticObstacleInsideInMarginAndOutside) {
    const std::vector<TrackedObstacle> obs{obstacle(2.0f, 3.0f, 1.0f)};
    const double c = 0.3, e = 0.1;  // zone 1.3, placed at 1.4
    struct Case {
        double x, y;
        TargetVerdict want;
    } cases[] = {
        {2.5, 3.0, TargetVerdict::InsideObstacle}, {2.0, 3.9, TargetVerdict::InsideObstacle},
        {3.2, 3.0, TargetVerdict::InsideMargin},   {2.0 - 0.85, 3.0 - 0.85, TargetVerdict::InsideMargin},
        {3.35, 3.0, TargetVerdict::Safe},  // inside the placed distance but clear of the zone
        {10.0, -4.0, TargetVerdict::Safe},
    };
    for (const Case& k : cases) {
        const TargetCheck r = check_at(k.x, k.y, obs, 0.0, 10.0, c, e);
        LONGS_EQUAL(static_cast<int>(k.want), static_cast<int>(r.verdict));
        LONGS_EQUAL(static_cast<int>(ref_verdict(k.x, k.y, obs, 0.0, 10.0, c).verdict), static_cast<int>(r.verdict));
        if (k.want == TargetVerdict::Safe) {
            CHECK_FALSE(r.corrected);
            DOUBLES_EQUAL(k.x, r.x_m, 1e-6);
            DOUBLES_EQUAL(k.y, r.y_m, 1e-6);
            continue;
        }
        check_corrected_clear(r, obs, 0.0, 10.0, c, e);
        // Minimal: straight out from the centre onto the placed circle.
        const double d = std::hypot(k.x - 2.0, k.y - 3.0);
        DOUBLES_EQUAL(1.4 - d, std::hypot(r.x_m - k.x, r.y_m - k.y), 1e-3);
        DOUBLES_EQUAL(1.4, std::hypot(r.x_m - 2.0, r.y_m - 3.0), 1e-3);
    }
}

TEST(TargetCheck, TargetAtTheCentreIsCorrectedToAFinitePoint) {
    const std::vector<TrackedObstacle> still{obstacle(-1.0f, 4.0f, 0.8f)};
    const TargetCheck a = check_at(-1.0, 4.0, still, 0.0, 5.0, 0.2, 0.15);
    CHECK(a.verdict == TargetVerdict::InsideObstacle);
    check_corrected_clear(a, still, 0.0, 5.0, 0.2, 0.15);
    DOUBLES_EQUAL(1.15, std::hypot(a.x_m + 1.0, a.y_m - 4.0), 1e-3);
    // On a moving obstacle's centre at t_from: off the track sideways, clear of all of it.
    const std::vector<TrackedObstacle> moving{obstacle(0.0f, 0.0f, 0.5f, 0.6f, 0.2f)};
    const TargetCheck b = check_at(1.2, 0.4, moving, 2.0, 12.0, 0.3, 0.1);
    CHECK(b.verdict == TargetVerdict::InsideObstacle);
    check_corrected_clear(b, moving, 2.0, 12.0, 0.3, 0.1);
}

TEST(TargetCheck, MovingObstacleWhoseTrackCrossesTheTargetLater) {
    const std::vector<TrackedObstacle> obs{obstacle(0.0f, 0.0f, 0.5f, 1.0f, 0.0f)};  // along +x at 1 m/s
    const TargetCheck r = check_at(5.0, 0.2, obs, 0.0, 10.0, 0.3, 0.1);
    CHECK(r.verdict == TargetVerdict::MovingTrack);
    check_corrected_clear(r, obs, 0.0, 10.0, 0.3, 0.1);
    // Nearest point outside the swept zone: sideways, 0.9 from the track.
    DOUBLES_EQUAL(5.0, r.x_m, 1e-3);
    DOUBLES_EQUAL(0.9, r.y_m, 1e-3);
    // The track ends at x = 4 when the check stops at 4 s: 1.02 m from the target, clear.
    const TargetCheck early = check_at(5.0, 0.2, obs, 0.0, 4.0, 0.3, 0.1);
    CHECK(early.verdict == TargetVerdict::Safe);
    CHECK_FALSE(early.corrected);
}

TEST(TargetCheck, ObstacleMovingAwayIsSafe) {
    const std::vector<TrackedObstacle> away{obstacle(0.0f, 0.0f, 0.5f, -1.0f, 0.0f)};
    const TargetCheck a = check_at(1.5, 0.0, away, 0.0, 20.0, 0.3, 0.1);
    CHECK(a.verdict == TargetVerdict::Safe);
    CHECK_FALSE(a.corrected);
    DOUBLES_EQUAL(1.5, a.x_m, 0.0);
    // Over the target at t = 0, gone by t_from = 5 s and moving away: the track starts at t_from.
    const std::vector<TrackedObstacle> gone{obstacle(0.0f, 0.0f, 0.5f, 1.0f, 0.0f)};
    const TargetCheck b = check_at(0.0, 0.0, gone, 5.0, 20.0, 0.3, 0.1);
    CHECK(b.verdict == TargetVerdict::Safe);
    CHECK_FALSE(b.corrected);
}

TEST(TargetCheck, OverlappingZonesTakeTheWorstVerdictAndClearAll) {
    // Inside A now and on B's track later: InsideObstacle wins, whatever the order.
    const TrackedObstacle a = obstacle(0.0f, 0.0f, 1.0f), b = obstacle(6.0f, 0.0f, 0.5f, -1.0f, 0.0f);
    for (const auto& obs : {std::vector<TrackedObstacle>{a, b}, std::vector<TrackedObstacle>{b, a}}) {
        const TargetCheck r = check_at(0.5, 0.0, obs, 0.0, 10.0, 0.3, 0.1);
        CHECK(r.verdict == TargetVerdict::InsideObstacle);
        check_corrected_clear(r, obs, 0.0, 10.0, 0.3, 0.1);
    }
    // Two static zones that overlap: a push out of one lands in the other.
    const std::vector<TrackedObstacle> pair{obstacle(0.0f, 0.0f, 1.0f), obstacle(2.6f, 0.0f, 1.0f)};
    const TargetCheck r = check_at(1.0, 0.1, pair, 0.0, 10.0, 0.3, 0.1);
    CHECK(r.verdict == TargetVerdict::InsideMargin);
    if (r.corrected) check_corrected_clear(r, pair, 0.0, 10.0, 0.3, 0.1);
    CHECK(std::isfinite(r.x_m) && std::isfinite(r.y_m));
}

TEST(TargetCheck, RandomCasesAgreeWithSampledReference) {
    // 2000 cases with disjoint zones (always correctable), then 1000 whose zones may overlap.
    Uniform u(7411u);
    int cases = 0, counted[4] = {0, 0, 0, 0}, minimal_checked = 0, overlap_failing = 0, overlap_corrected = 0;
    while (cases < 3000) {
        const bool disjoint = cases < 2000;
        const double area = disjoint ? 15.0 : 5.0;
        const int n = 1 + static_cast<int>(u(0.0, 3.0));
        const double t0 = u(0.0, 5.0), t1 = t0 + u(0.0, 15.0);
        const double c = u(0.05, 0.5), e = u(0.0, 0.2);
        std::vector<TrackedObstacle> obs;
        for (int k = 0; k < n; ++k) {
            const bool moves = u(0.0, 1.0) < 0.6;
            const double speed = moves ? u(0.05, 0.6) : 0.0, heading = u(0.0, 2.0 * M_PI);
            obs.push_back(obstacle(static_cast<float>(u(-area, area)), static_cast<float>(u(-area, area)),
                                   static_cast<float>(u(0.3, 1.5)), static_cast<float>(speed * std::cos(heading)),
                                   static_cast<float>(speed * std::sin(heading))));
        }
        // Obstacles never overlap at t_from; in the first part their placed zones
        // (r + clearance + extra around each track) are disjoint too.
        bool apart = true;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const double now = std::hypot(centre_x(obs[i], t0) - centre_x(obs[j], t0), centre_y(obs[i], t0) - centre_y(obs[j], t0));
                apart &= now > obs[i].radius_m + obs[j].radius_m;
                if (disjoint)
                    apart &= track_distance(obs[i], obs[j], t0, t1) > obs[i].radius_m + obs[j].radius_m + 2.0 * (c + e) + 0.05;
            }
        if (!apart) continue;
        ++cases;
        // Targets near an obstacle now, near a point of its track, or anywhere.
        const TrackedObstacle& o = obs[static_cast<std::size_t>(u(0.0, n))];
        const double kind = u(0.0, 1.0), ang = u(0.0, 2.0 * M_PI), rad = u(0.0, 1.5) * (o.radius_m + c);
        double px = u(-20.0, 20.0), py = u(-20.0, 20.0);
        if (kind < 0.5) {
            px = centre_x(o, t0) + rad * std::cos(ang);
            py = centre_y(o, t0) + rad * std::sin(ang);
        } else if (kind < 0.8) {
            const double t = u(t0, t1);
            px = centre_x(o, t) + rad * std::cos(ang);
            py = centre_y(o, t) + rad * std::sin(ang);
        }
        px = static_cast<float>(px);
        py = static_cast<float>(py);

        const TargetCheck r = check_at(px, py, obs, t0, t1, c, e);
        CHECK(std::isfinite(r.x_m) && std::isfinite(r.y_m));
        const RefVerdict ref = ref_verdict(px, py, obs, t0, t1, c);
        if (!ref.ambiguous) {
            LONGS_EQUAL(static_cast<int>(ref.verdict), static_cast<int>(r.verdict));
            ++counted[static_cast<int>(r.verdict)];
        }
        if (r.verdict == TargetVerdict::Safe) {
            CHECK_FALSE(r.corrected);
            DOUBLES_EQUAL(px, r.x_m, 0.0);
            DOUBLES_EQUAL(py, r.y_m, 0.0);
            continue;
        }
        if (!disjoint) {
            ++overlap_failing;
            if (!r.corrected) continue;  // allowed: no point found within kMaxPushes
            ++overlap_corrected;
        }
        check_corrected_clear(r, obs, t0, t1, c, e);
        const bool single_static = n == 1 && obs[0].vel_x_mps == 0.0f && obs[0].vel_y_mps == 0.0f;
        if (single_static) {
            const double want = obs[0].radius_m + c + e - std::hypot(px - obs[0].x_m, py - obs[0].y_m);
            DOUBLES_EQUAL(want, std::hypot(r.x_m - px, r.y_m - py), 1e-3);
            ++minimal_checked;
        }
    }
    // Every verdict and the minimality check were exercised.
    for (int count : counted) CHECK(count >= 50);
    CHECK(minimal_checked >= 50);
    // Overlapping zones: most failing targets still get a correction.
    CHECK(overlap_failing >= 300);
    CHECK(overlap_corrected * 10 >= overlap_failing * 9);
}
