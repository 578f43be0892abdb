#include "world/world.hpp"

#include <cmath>

namespace fleet::sim {

namespace {
std::vector<Body> place(const StartSpec& start, int n, double base_x, double base_y, std::mt19937& rng) {
    std::vector<Body> out(static_cast<std::size_t>(n));
    std::uniform_real_distribution<double> u(0.0, 100.0);
    for (int i = 0; i < n; ++i) {
        Body& b = out[static_cast<std::size_t>(i)];
        switch (start.kind) {
            case StartKind::Uniform:
                b.x_m = u(rng);
                b.y_m = u(rng);
                break;
            case StartKind::Base:
                b.x_m = base_x;
                b.y_m = base_y;
                break;
            case StartKind::Formation: {  // 5 columns centred on the base, rows going into Q
                const int col = i % 5, row = i / 5;
                b.x_m = base_x + (col - 2) * start.spacing_m;
                b.y_m = base_y + row * start.spacing_m;
                break;
            }
        }
    }
    return out;
}
}  // namespace

World::World(const Scenario& s) : scenario_(s), obstacles_(s.obstacles) {
    std::mt19937 rng(s.seed);
    uavs_ = place(s.uav_start, s.uavs, s.base_x_m, s.base_y_m, rng);
    ugvs_ = place(s.ugv_start, s.ugvs, s.base_x_m, s.base_y_m, rng);
    const std::size_t things = s.signals.size() + s.obstacles.size();
    last_told_.assign(static_cast<std::size_t>(s.uavs), std::vector<int>(things, -1));
}

void World::command_uav(int i, double vx, double vy) {
    Body& b = uavs_[static_cast<std::size_t>(i)];
    const double limit = scenario_.coverage.max_speed_mps, n = std::hypot(vx, vy);
    if (!std::isfinite(n)) {
        vx = vy = 0;
        ++clamps_;
    } else if (n > limit * (1.0 + 1e-6)) {
        vx *= limit / n;
        vy *= limit / n;
        ++clamps_;
    }
    b.vel_x_mps = vx;
    b.vel_y_mps = vy;
}

void World::command_ugv(int i, double vx, double vy) {
    Body& b = ugvs_[static_cast<std::size_t>(i)];
    const double limit = scenario_.planner.max_speed_mps;
    const auto clamp = [&](double v) {
        if (!std::isfinite(v)) {
            ++clamps_;
            return 0.0;
        }
        if (std::fabs(v) > limit * (1.0 + 1e-6)) {
            ++clamps_;
            return v > 0 ? limit : -limit;
        }
        return v;
    };
    b.vel_x_mps = clamp(vx);
    b.vel_y_mps = clamp(vy);
}

void World::advance(double dt_s) {
    for (Body& b : uavs_) {
        b.x_m += b.vel_x_mps * dt_s;
        b.y_m += b.vel_y_mps * dt_s;
    }
    for (Body& b : ugvs_) {
        b.x_m += b.vel_x_mps * dt_s;
        b.y_m += b.vel_y_mps * dt_s;
    }
    for (ObstacleSpec& o : obstacles_) {
        o.x_m += o.vel_x_mps * dt_s;
        o.y_m += o.vel_y_mps * dt_s;
    }
}

void World::sense(int tick, int refresh_ticks, std::vector<Sighting>& out) {
    const double rs = scenario_.coverage.sensing_radius_m;
    const std::size_t n_sig = scenario_.signals.size();
    for (std::size_t i = 0; i < uavs_.size(); ++i) {
        const Body& a = uavs_[i];
        std::vector<int>& told = last_told_[i];
        for (std::size_t k = 0; k < n_sig; ++k) {
            const SignalSpec& s = scenario_.signals[k];
            if (told[k] < 0 && std::hypot(s.x_m - a.x_m, s.y_m - a.y_m) <= rs) {
                told[k] = tick;
                out.push_back(Sighting{static_cast<int>(i), false, static_cast<int>(k)});
            }
        }
        for (std::size_t k = 0; k < obstacles_.size(); ++k) {
            const ObstacleSpec& o = obstacles_[k];
            int& t = told[n_sig + k];
            const bool moving = o.vel_x_mps != 0.0 || o.vel_y_mps != 0.0;
            const bool due = t < 0 || (moving && tick - t >= refresh_ticks);
            if (due && std::hypot(o.x_m - a.x_m, o.y_m - a.y_m) - o.radius_m <= rs) {
                t = tick;
                out.push_back(Sighting{static_cast<int>(i), true, static_cast<int>(k)});
            }
        }
    }
}

}  // namespace fleet::sim
