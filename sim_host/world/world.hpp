#pragma once
// The simulated world: first-order integrators for UAVs (ground projection at a fixed
// altitude) and UGVs (eq. 5), signals, circular obstacles moving with constant velocity,
// and the UAVs' sensing of both within r_s. Exact discretisation of x' = u under a
// command held over the tick; the plant enforces the velocity limits itself (a UAV's
// speed, a UGV's per-axis box) and counts every clamp. Optional seeded noise (scenario
// "noise"): reported positions, velocity disturbances and obstacle sightings, each from its
// own stream so that a kind at sd 0 draws nothing and the rest of a run is unchanged.
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "scenario/scenario.hpp"

namespace fleet::sim {

struct Position {
    double x_m = 0, y_m = 0;
};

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
    double x_m = 0, y_m = 0;  ///< centre as reported: an obstacle's carries the detection noise
};

/// Seed of noise stream k of a scenario (1 position, 2 disturbance, 3 obstacle): each kind
/// has its own generator beside the one that places the starts.
std::uint32_t noise_seed(std::uint32_t scenario_seed, std::uint32_t kind);

/// N(0, sd^2) draws by Box-Muller on 32-bit uniforms: the same numbers from a seed with any
/// standard library, which std::normal_distribution does not promise.
class GaussianStream {
public:
    GaussianStream(std::uint32_t seed, double sd) : rng_(seed), sd_(sd) {}
    /// sd 0: nothing is drawn, the stream stays where it is.
    bool active() const { return sd_ > 0; }
    /// Two independent draws, one per axis.
    void pair(double& a, double& b);

private:
    std::mt19937 rng_;
    double sd_;
};

class World {
public:
    /// Initial conditions from the scenario and its seed.
    explicit World(const Scenario& s);

    /// Sets the command for the coming tick, clamped to the plant's limits.
    void command_uav(int i, double vx, double vy);
    void command_ugv(int i, double vx, double vy);
    /// Integrates one tick of `dt_s` (command plus disturbance), moves the obstacles and
    /// draws the reported positions of the new state.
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

    /// Positions as the vehicles' sensors report them now: true + position noise, drawn once
    /// per state (UAVs then UGVs, x then y).
    const std::vector<Position>& reported_uavs() const { return reported_uavs_; }
    const std::vector<Position>& reported_ugvs() const { return reported_ugvs_; }

    /// Ground-truth phi3 now: min over UGVs and obstacles of |x - x_o| - r_o (+inf if none).
    double true_clearance_m() const;
    /// Folds true_clearance_m() into the minimum; the caller calls it once per planning tick.
    void sample_true_clearance();
    /// Minimum of the sampled clearances, +inf before the first sample.
    double min_true_clearance_m() const { return min_true_clearance_m_; }

private:
    Scenario scenario_;
    std::vector<Body> uavs_, ugvs_;
    std::vector<ObstacleSpec> obstacles_;
    std::vector<std::vector<int>> last_told_;  ///< [uav][signal..., obstacle...] tick last reported, -1 never
    std::uint32_t clamps_ = 0;
    GaussianStream position_noise_, disturbance_, obstacle_noise_;
    std::vector<Position> reported_uavs_, reported_ugvs_;
    double min_true_clearance_m_ = std::numeric_limits<double>::infinity();

    void report();
};

}  // namespace fleet::sim
