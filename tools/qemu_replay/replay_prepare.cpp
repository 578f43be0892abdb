// fleet_replay_prepare --scenario FILE --role uav|ugv|monitor [--index I] --bus-log LOG --out-dir DIR
//                      [--spec FILE] [--formulas NAME,NAME,...]
// Host side of a replay: writes DIR/config.bin, the node's configuration built with the host
// apps' own functions (sim_host/apps/node_params.hpp; never hand-copied numbers), and
// DIR/input.bin, the frames of a candump -L bus log that node's port received in the
// mission: every frame its acceptance filters pass (the monitor: all), minus the frames the
// node sent itself (a CAN controller does not receive its own frames; the loopback bus and
// SocketCAN behave the same by default). For the monitor, DIR/spec.sastl is the text the
// node parses (the scenario's constants set as in sim_host/scenario/mission_spec.cpp);
// --formulas keeps only the named formulas of the spec (e.g. phi1,phi2,phi3,phi4).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/node_params.hpp"
#include "candump/candump_format.hpp"
#include "file_stream.hpp"
#include "fleet_can/routes.hpp"
#include "io/read_file.hpp"
#include "monitor/spec_parser.hpp"
#include "replay/replay_config.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/spec_text.hpp"

namespace {
using namespace fleet;

int fail(const std::string& msg) {
    std::fprintf(stderr, "fleet_replay_prepare: %s\n", msg.c_str());
    return 1;
}

bool write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    return static_cast<bool>(out);
}

/// Identifiers the node transmits: its role's sender list, generated from the DBC's transmitters.
std::set<std::uint32_t> own_ids(replay::Role role, std::uint8_t i) {
    const can::Route* routes = role == replay::Role::Uav   ? can::kUavSends
                               : role == replay::Role::Ugv ? can::kUgvSends
                                                           : can::kMonitorSends;
    const std::uint8_t count = role == replay::Role::Uav   ? can::kUavSendsCount
                               : role == replay::Role::Ugv ? can::kUgvSendsCount
                                                           : can::kMonitorSendsCount;
    std::set<std::uint32_t> ids;
    for (std::uint8_t r = 0; r < count; ++r) {
        if (routes[r].own_instance) {
            ids.insert(routes[r].base_id + i);
        } else {
            for (std::uint32_t k = 0; k < routes[r].instances; ++k) ids.insert(routes[r].base_id + k);
        }
    }
    return ids;
}
}  // namespace

int main(int argc, char** argv) {
    std::string scenario_path, role_name, bus_log, out_dir, formulas;
    std::string spec_path = std::string(FLEET_SOURCE_DIR) + "/" + sim::kMissionSpecPath;
    long index = 0;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i], v = argv[i + 1];
        if (k == "--scenario") scenario_path = v;
        else if (k == "--role") role_name = v;
        else if (k == "--index") index = std::strtol(v.c_str(), nullptr, 10);
        else if (k == "--bus-log") bus_log = v;
        else if (k == "--out-dir") out_dir = v;
        else if (k == "--spec") spec_path = v;
        else if (k == "--formulas") formulas = v;
        else return fail("unknown option " + k);
    }
    if (scenario_path.empty() || bus_log.empty() || out_dir.empty() ||
        (role_name != "uav" && role_name != "ugv" && role_name != "monitor")) {
        std::fprintf(stderr, "usage: fleet_replay_prepare --scenario FILE --role uav|ugv|monitor [--index I] "
                             "--bus-log LOG --out-dir DIR [--spec FILE] [--formulas a,b]\n");
        return 64;
    }
    sim::Scenario s;
    std::string error;
    if (!sim::load_scenario(scenario_path, s, error)) return fail(error);
    const replay::Role role = role_name == "uav" ? replay::Role::Uav
                              : role_name == "ugv" ? replay::Role::Ugv
                                                   : replay::Role::Monitor;
    const long fleet_size = role == replay::Role::Uav ? s.uavs : role == replay::Role::Ugv ? s.ugvs : 1;
    if (index < 0 || index >= fleet_size) return fail(role_name + " " + std::to_string(index) + " is not in the fleet");
    const auto idx = static_cast<std::uint8_t>(index);

    // ---- configuration ----
    auto config = std::make_unique<replay::ReplayConfig>();
    config->role = role;
    config->index = idx;
    config->tick_period_ms = static_cast<std::uint32_t>(s.tick_period_ms);
    std::string spec_text;
    if (role == replay::Role::Uav) config->uav = sim::uav_config(s, index);
    if (role == replay::Role::Ugv) config->ugv = sim::ugv_config(s, index);
    if (role == replay::Role::Monitor) {
        config->monitor = sim::monitor_config(s);
        std::string source;
        if (!sim::read_file(spec_path, source)) return fail(spec_path + ": cannot open");
        std::set<std::string> keep;
        if (!formulas.empty()) {
            std::stringstream list(formulas);
            std::string name;
            while (std::getline(list, name, ',')) keep.insert(name);
            source = sim::with_formulas(source, std::vector<std::string>(keep.begin(), keep.end()));
        }
        const std::string source_path = out_dir + "/spec_source.sastl";
        if (!write_text(source_path, source)) return fail(source_path + ": cannot write");
        spec_text = sim::with_scenario_constants(source, s);
        // Same compiled form as the host apps' loader, or the target would monitor another spec.
        auto reference = std::make_unique<monitor::CompiledSpec>();
        auto mine = std::make_unique<monitor::CompiledSpec>();
        std::vector<std::string> names;
        if (!sim::load_mission_spec(source_path, s, *reference, names, error)) return fail(error);
        monitor::LoadError err;
        if (monitor::load_spec(spec_text.data(), spec_text.size(), static_cast<float>(s.tick_period_ms) / 1000.0f, *mine,
                               err) != monitor::LoadStatus::Ok)
            return fail("spec with scenario constants does not load");
        if (std::memcmp(reference.get(), mine.get(), sizeof(monitor::CompiledSpec)) != 0)
            return fail("the spec text differs from what sim::load_mission_spec compiles");
        if (!keep.empty() && names.size() != keep.size()) return fail("--formulas names a formula the spec lacks");
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
        std::printf("fleet_replay_prepare: spec %s: %zu formulas (%s)\n", spec_path.c_str(), names.size(), list.c_str());
        if (!write_text(out_dir + "/spec.sastl", spec_text)) return fail("cannot write spec.sastl");
        config->spec_text = spec_text.data();
        config->spec_len = static_cast<std::uint32_t>(spec_text.size());
    }
    {
        replay::FileSink sink((out_dir + "/config.bin").c_str());
        if (!sink.is_open() || !replay::write_config(sink, *config) || !sink.close()) return fail("cannot write config.bin");
    }

    // ---- input frames ----
    hal::CanFilter filters[16];
    std::size_t filter_count = 0;
    if (role == replay::Role::Uav) {
        nodes::UavNode<100>::acceptance_filters(idx, filters);
        filter_count = nodes::UavNode<100>::kFilterCount;
    } else if (role == replay::Role::Ugv) {
        nodes::UgvNode::acceptance_filters(idx, filters);
        filter_count = nodes::UgvNode::kFilterCount;
    }
    const std::set<std::uint32_t> own = own_ids(role, idx);
    std::ifstream log(bus_log);
    if (!log) return fail(bus_log + ": cannot open");
    replay::FileSink sink((out_dir + "/input.bin").c_str());
    replay::ReplayWriter writer(sink, replay::FileKind::Input, role, idx);
    if (!sink.is_open() || !writer.begin()) return fail("cannot write input.bin");
    std::string line;
    unsigned long lines = 0, malformed = 0, own_frames = 0, filtered = 0, syncs = 0;
    while (std::getline(log, line)) {
        if (line.empty()) continue;
        ++lines;
        hal::TimeNs t = 0;
        hal::CanFrame f;
        if (!sim::parse_candump_line(line.c_str(), t, f)) {
            ++malformed;
            continue;
        }
        if (!f.extended && own.count(f.id) != 0) {
            ++own_frames;
            continue;
        }
        bool pass = filter_count == 0;
        for (std::size_t k = 0; k < filter_count && !pass; ++k) pass = hal::filter_accepts(filters[k], f);
        if (!pass) {
            ++filtered;
            continue;
        }
        if (!f.extended && f.id == can::SimSync::kBaseId) ++syncs;
        if (!writer.input_frame(f)) return fail("cannot write input.bin");
    }
    if (!writer.finish() || !sink.close()) return fail("cannot write input.bin");
    std::printf("fleet_replay_prepare: %s %ld: %lu log frames, %u to the node (%lu SIM_Sync), %lu sent by the node, "
                "%lu filtered, %lu malformed\n",
                role_name.c_str(), index, lines, writer.records(), syncs, own_frames, filtered, malformed);
    if (malformed != 0) return fail("the bus log has malformed lines");
    return 0;
}
