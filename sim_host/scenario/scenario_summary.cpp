#include "scenario/scenario_summary.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace fleet::sim {

bool write_scenario_summary(const Scenario& s, const std::string& dir, std::string& error) {
    nlohmann::json j;
    j["name"] = s.name;
    j["description"] = s.description;
    j["seed"] = s.seed;
    j["uavs"] = s.uavs;
    j["ugvs"] = s.ugvs;
    j["domain_m"] = 100;
    j["tick_period_ms"] = s.tick_period_ms;
    j["t_c_s"] = s.t_c_s;
    j["t_f_s"] = s.t_f_s;
    j["epsilon_m"] = s.epsilon_m;
    j["sensing_radius_m"] = s.coverage.sensing_radius_m;
    j["base"] = {s.base_x_m, s.base_y_m};
    j["monitor_mode"] = s.monitor_mode == MonitorMode::Monitored ? "monitored" : "baseline";
    j["signals"] = nlohmann::json::array();
    for (std::size_t k = 0; k < s.signals.size(); ++k) {
        j["signals"].push_back({{"index", k}, {"x", s.signals[k].x_m}, {"y", s.signals[k].y_m},
                                {"sigma", s.signals[k].sigma_m}});
    }
    j["obstacles"] = nlohmann::json::array();
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
        const ObstacleSpec& o = s.obstacles[k];
        j["obstacles"].push_back({{"index", k}, {"x", o.x_m}, {"y", o.y_m}, {"r", o.radius_m}, {"vx", o.vel_x_mps},
                                  {"vy", o.vel_y_mps}});
    }
    std::ofstream out(dir + "/scenario.json");
    if (!out) {
        error = dir + "/scenario.json: cannot write";
        return false;
    }
    out << j.dump(2) << "\n";
    return true;
}

}  // namespace fleet::sim
