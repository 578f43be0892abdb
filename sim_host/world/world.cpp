#include "world/world.hpp"

#include <cmath>
#include <limits>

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

std::uint32_t noise_seed(std::uint32_t scenario_seed, std::uint32_t kind) {
    return scenario_seed * 1000003u + kind;  // wraps mod 2^32, the same everywhere
}

void GaussianStream::pair(double& a, double& b) {
    constexpr double kTwoPi = 6.283185307179586476925;
    // (k + 0.5) / 2^32 lies in (0, 1): the logarithm never sees 0.
    const double u1 = (static_cast<double>(rng_()) + 0.5) / 4294967296.0;
    const double u2 = (static_cast<double>(rng_()) + 0.5) / 4294967296.0;
    const double r = sd_ * std::sqrt(-2.0 * std::log(u1));
    a = r * std::cos(kTwoPi * u2);
    b = r * std::sin(kTwoPi * u2);
}

World::World(const Scenario& s)
    : scenario_(s),
      obstacles_(s.obstacles),
      position_noise_(noise_seed(s.seed, 1), s.noise.position_sd_m),
      disturbance_(noise_seed(s.seed, 2), s.noise.disturbance_sd_mps),
      obstacle_noise_(noise_seed(s.seed, 3), s.noise.obstacle_position_sd_m) {
    std::mt19937 rng(s.seed);
    uavs_ = place(s.uav_start, s.uavs, s.base_x_m, s.base_y_m, rng);
    ugvs_ = place(s.ugv_start, s.ugvs, s.base_x_m, s.base_y_m, rng);
    const std::size_t things = s.signals.size() + s.obstacles.size();
    last_told_.assign(static_cast<std::size_t>(s.uavs), std::vector<int>(things, -1));
    report();
}

void World::report() {
    const auto measure = [this](const std::vector<Body>& bodies, std::vector<Position>& out) {
        out.resize(bodies.size());
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            out[i] = Position{bodies[i].x_m, bodies[i].y_m};
            if (!position_noise_.active()) continue;
            double nx = 0, ny = 0;
            position_noise_.pair(nx, ny);
            out[i].x_m += nx;
            out[i].y_m += ny;
        }
    };
    measure(uavs_, reported_uavs_);
    measure(ugvs_, reported_ugvs_);
}

double World::true_clearance_m() const {
    double m = std::numeric_limits<double>::infinity();
    for (const Body& b : ugvs_) {
        for (const ObstacleSpec& o : obstacles_) m = std::fmin(m, std::hypot(b.x_m - o.x_m, b.y_m - o.y_m) - o.radius_m);
    }
    return m;
}

void World::sample_true_clearance() { min_true_clearance_m_ = std::fmin(min_true_clearance_m_, true_clearance_m()); }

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
    // The disturbance acts on the plant after the clamp: the vehicle can be pushed past its limit.
    const auto integrate = [&](std::vector<Body>& bodies) {
        for (Body& b : bodies) {
            double vx = b.vel_x_mps, vy = b.vel_y_mps;
            if (disturbance_.active()) {
                double dx = 0, dy = 0;
                disturbance_.pair(dx, dy);
                vx += dx;
                vy += dy;
            }
            b.x_m += vx * dt_s;
            b.y_m += vy * dt_s;
        }
    };
    integrate(uavs_);
    integrate(ugvs_);
    for (ObstacleSpec& o : obstacles_) {
        o.x_m += o.vel_x_mps * dt_s;
        o.y_m += o.vel_y_mps * dt_s;
    }
    report();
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
                out.push_back(Sighting{static_cast<int>(i), false, static_cast<int>(k), s.x_m, s.y_m});
            }
        }
        for (std::size_t k = 0; k < obstacles_.size(); ++k) {
            const ObstacleSpec& o = obstacles_[k];
            int& t = told[n_sig + k];
            const bool moving = o.vel_x_mps != 0.0 || o.vel_y_mps != 0.0;
            const bool due = t < 0 || (moving && tick - t >= refresh_ticks);
            if (due && std::hypot(o.x_m - a.x_m, o.y_m - a.y_m) - o.radius_m <= rs) {
                t = tick;
                Sighting seen{static_cast<int>(i), true, static_cast<int>(k), o.x_m, o.y_m};
                if (obstacle_noise_.active()) {  // drawn per sighting
                    double nx = 0, ny = 0;
                    obstacle_noise_.pair(nx, ny);
                    seen.x_m += nx;
                    seen.y_m += ny;
                }
                out.push_back(seen);
            }
        }
    }
}

}  // namespace fleet::sim
