#include "mission.hpp"

#include <cmath>
#include <random>

namespace fleet::monitor::testing {

Trace synthetic_mission(double period_s, std::uint32_t seed, const MissionFaults& faults) {
    constexpr int kUavs = 20;
    constexpr int kUgvs = 20;
    constexpr double kPi = 3.14159265358979323846;
    const double sig_x[3] = {25, 80, 40};
    const double sig_y[3] = {25, 40, 80};
    const double sigma[3] = {10.0, std::sqrt(110.0), std::sqrt(150.0)};  // paper: sigma^2 = 100, 110, 150
    double obs_x[3] = {10, 95, 60};
    double obs_y[3] = {70, 90, 97};

    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(0.0, 100.0);
    double ax[kUavs], ay[kUavs], px[kUavs], py[kUavs];
    for (int i = 0; i < kUavs; ++i) {
        ax[i] = pos(rng);
        ay[i] = pos(rng);
        // Final points on rings around the signals (3 to 12 m), 7/7/6 UAVs per signal.
        const int s = i % 3;
        const double ang = 2.0 * kPi * (i / 3) / 7.0 + 0.3 * s;
        const double rad = 3.0 + 1.5 * (i / 3);
        px[i] = sig_x[s] + rad * std::cos(ang);
        py[i] = sig_y[s] + rad * std::sin(ang);
    }
    double bx[kUgvs], by[kUgvs];
    for (int i = 0; i < kUgvs; ++i) {  // base formation, 1.5 m spacing
        bx[i] = 77.0 + 1.5 * (i % 5);
        by[i] = 1.5 * (i / 5);
    }
    const double stop_short_m = faults.ugv_stops_short ? 1.0 : 0.0;
    if (faults.ugv_collides) {  // an obstacle centred on UGV 0's route, halfway
        obs_x[0] = 0.5 * (bx[0] + px[0]);
        obs_y[0] = 0.5 * (by[0] + py[0]);
    }

    Trace t;
    t.period_s = period_s;
    t.count = {kUavs, kUgvs, 3, 3, kUgvs};
    const long n = std::lround(kMissionEndS / period_s) + 1;
    const double kappa = 0.1;    // UAV convergence rate, 1/s
    const double v_max = 1.5;    // UGV speed, m/s
    for (long j = 0; j < n; ++j) {
        const double time = static_cast<double>(j) * period_s;
        TraceSample s;
        for (int i = 0; i < kUavs; ++i) {
            double cx = px[i], cy = py[i];
            if (faults.uav_stuck && i == 0) {
                cx = ax[i] + 0.5;
                cy = ay[i];
            }
            s.loc[0].push_back(Loc4{static_cast<float>(ax[i]), static_cast<float>(ay[i]), static_cast<float>(cx), static_cast<float>(cy)});
        }
        for (int i = 0; i < kUgvs; ++i) {
            // Before the handoff a UGV's target is unknown: the glue reports its own position.
            const bool known = time >= kHandoffS;
            const float tx = static_cast<float>(known ? px[i] : bx[i]);
            const float ty = static_cast<float>(known ? py[i] : by[i]);
            s.loc[1].push_back(Loc4{static_cast<float>(bx[i]), static_cast<float>(by[i]), tx, ty});
        }
        for (int k = 0; k < 3; ++k) {
            const double sg = (faults.signal_uncovered && k == 2) ? 0.1 : sigma[k];
            s.loc[2].push_back(Loc4{static_cast<float>(sig_x[k]), static_cast<float>(sig_y[k]), static_cast<float>(sg), 0.0f});
            s.loc[3].push_back(Loc4{static_cast<float>(obs_x[k]), static_cast<float>(obs_y[k]), 5.0f, 0.0f});
        }
        for (int i = 0; i < kUgvs; ++i) s.loc[4].push_back(Loc4{static_cast<float>(px[i]), static_cast<float>(py[i]), 0.0f, 0.0f});
        t.samples.push_back(s);

        // Integrate one period (first-order integrators, eq. 5).
        for (int i = 0; i < kUavs; ++i) {
            if (faults.uav_stuck && i == 0) continue;
            ax[i] += period_s * kappa * (px[i] - ax[i]);
            ay[i] += period_s * kappa * (py[i] - ay[i]);
        }
        if (time >= kHandoffS) {
            for (int i = 0; i < kUgvs; ++i) {
                const double dx = px[i] - bx[i], dy = py[i] - by[i];
                const double d = std::hypot(dx, dy);
                const double left = d - (i == 1 ? stop_short_m : 0.0);
                if (left <= 0.0) continue;
                const double step = std::min(v_max * period_s, left);
                bx[i] += step * dx / d;
                by[i] += step * dy / d;
            }
        }
    }
    return t;
}

}  // namespace fleet::monitor::testing
