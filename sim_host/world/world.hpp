#pragma once
// The simulated world: first-order integrators for UAVs (ground projection at a fixed
// altitude) and UGVs (eq. 5), signals, circular obstacles moving with constant velocity,
// and the UAVs' sensing of both within r_s. Exact discretisation of x' = u under a
// command held over the tick; the plant enforces the velocity limits itself (a UAV's
// speed, a UGV's per-axis box) and counts every clamp.
#include <cstdint>
#include <random>
#include <vector>

#include "scenario/scenario.hpp"

namespace fleet::sim {

struct Body {
    double x_m = 0, y_m = 0;
    double vel_x_mps = 0, vel_y_mps = 0;  ///< the command applied over the current tick
};

/// A sensing event for one UAV: a signal or obstacle it sees (first sighting, or a
/// refresh of a moving obstacle).
struct Sighting {
    int uav = 0;
    bool obstacle = false;
    int index = 0;
};

class World {
public:
    /// Initial conditions from the scenario and its seed.
    explicit World(const Scenario& s);

    /// Sets the command for the coming tick, clamped to the plant's limits.
    void command_uav(int i, double vx, double vy);
    void command_ugv(int i, double vx, double vy);
    /// Integrates one tick of `dt_s` and moves the obstacles.
    void advance(double dt_s);
    /// Appends what the UAVs see now that they have not been told (moving obstacles are
    /// re-sent every refresh_ticks). Call once per tick.
    void sense(int tick, int refresh_ticks, std::vector<Sighting>& out);

    const std::vector<Body>& uavs() const { return uavs_; }
    const std::vector<Body>& ugvs() const { return ugvs_; }
    /// Obstacle centres now.
    const std::vector<ObstacleSpec>& obstacles() const { return obstacles_; }
    const std::vector<SignalSpec>& signals() const { return scenario_.signals; }
    std::uint32_t plant_clamps() const { return clamps_; }

private:
    Scenario scenario_;
    std::vector<Body> uavs_, ugvs_;
    std::vector<ObstacleSpec> obstacles_;
    std::vector<std::vector<int>> last_told_;  ///< [uav][signal..., obstacle...] tick last reported, -1 never
    std::uint32_t clamps_ = 0;
};

}  // namespace fleet::sim
