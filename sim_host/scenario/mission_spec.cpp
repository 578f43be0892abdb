#include "scenario/mission_spec.hpp"

#include <fstream>
#include <sstream>

#include "monitor/spec_parser.hpp"

namespace fleet::sim {

namespace {
/// Rewrites "const <name> = <value>" lines for the constants the scenario fixes; every
/// other line (and the line count, so error positions stay right) is kept.
std::string with_scenario_constants(const std::string& text, const Scenario& s) {
    const std::pair<const char*, double> values[] = {{"t_c", s.t_c_s},
                                                     {"t_f", s.t_f_s},
                                                     {"eps", s.epsilon_m},
                                                     {"r_s", s.coverage.sensing_radius_m},
                                                     {"d_min", s.planner.min_separation_m}};
    std::istringstream in(text);
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) {
        for (const auto& [name, value] : values) {
            const std::string head = std::string("const ") + name + " ";
            if (line.rfind(head, 0) == 0) {
                std::ostringstream v;
                v << head << "= " << value;
                line = v.str();
            }
        }
        out << line << "\n";
    }
    return out.str();
}
}  // namespace

bool load_mission_spec(const std::string& path, const Scenario& s, monitor::CompiledSpec& out,
                       std::vector<std::string>& names, std::string& error) {
    std::ifstream in(path);
    if (!in) {
        error = path + ": cannot open";
        return false;
    }
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = with_scenario_constants(buf.str(), s);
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
