#include "scenario/mission_spec.hpp"

#include <fstream>
#include <sstream>

#include "io/read_file.hpp"
#include "monitor/spec_parser.hpp"
#include "scenario/spec_text.hpp"

namespace fleet::sim {

std::string with_scenario_constants(const std::string& text, const Scenario& s) {
    return with_constants(text, {{"t_c", s.t_c_s},
                                 {"t_f", s.t_f_s},
                                 {"eps", s.epsilon_m},
                                 {"r_s", s.coverage.sensing_radius_m},
                                 {"d_min", s.planner.min_separation_m}});
}

bool load_mission_spec(const std::string& path, const Scenario& s, monitor::CompiledSpec& out,
                       std::vector<std::string>& names, std::string& error) {
    std::string source;
    if (!read_file(path, source)) {
        error = path + ": cannot open";
        return false;
    }
    const std::string text = with_scenario_constants(source, s);
    monitor::LoadError err;
    if (monitor::load_spec(text.data(), text.size(), static_cast<float>(s.tick_period_ms) / 1000.0f, out, err) !=
        monitor::LoadStatus::Ok) {
        char msg[256];
        error = err.format(path.c_str(), msg, sizeof msg);
        return false;
    }
    names.clear();
    for (std::uint8_t f = 0; f < out.formula_count; ++f) names.emplace_back(out.formulas[f].name);
    return true;
}

}  // namespace fleet::sim
