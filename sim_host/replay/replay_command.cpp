#include "trace/monitor_trace.hpp"
#include "replay/replay_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "replay/bus_log_reader.hpp"
#include "replay/monitor_replay.hpp"
#include "scenario/mission_spec.hpp"
#include "scenario/scenario_summary.hpp"
#include "trace/trace_writer.hpp"

namespace fleet::sim {

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0, kExitFailed = 2, kExitDegraded = 4;
// What a replay publishes; the other files TraceWriter creates belong to the fleet's run.
const char* const kPublished[] = {"robustness.csv", "report.csv", "scenario.json"};

std::vector<std::string> split_names(const std::string& list) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) out.push_back(list.substr(start, comma - start));
        start = comma + 1;
    }
    return out;
}

int fail(const std::string& message) {
    std::fprintf(stderr, "fleet_monitor: %s\n", message.c_str());
    return kExitFailed;
}

// Outputs are written into DIR/.replay-partial and moved into DIR only when the replay ran
// to the end: a failed replay leaves DIR as it was (a DIR it created is removed again).
class Staging {
public:
    explicit Staging(const fs::path& out) : out_(out), dir_(out / ".replay-partial") {}
    ~Staging() {
        std::error_code ec;
        fs::remove_all(dir_, ec);
        if (created_ && !published_) fs::remove(out_, ec);  // only if still empty
    }
    bool create(std::string& error) {
        std::error_code ec;
        created_ = !fs::exists(out_, ec);
        fs::create_directories(out_, ec);
        if (!ec) fs::remove_all(dir_, ec);
        if (!ec) fs::create_directory(dir_, ec);
        if (ec) error = dir_.string() + ": " + ec.message();
        return !ec;
    }
    std::string dir() const { return dir_.string(); }
    bool publish(std::string& error) {
        for (const char* name : kPublished) {
            std::error_code ec;
            fs::rename(dir_ / name, out_ / name, ec);
            if (ec) {
                error = (out_ / name).string() + ": " + ec.message();
                return false;
            }
        }
        published_ = true;
        return true;
    }

private:
    fs::path out_, dir_;
    bool created_ = false, published_ = false;
};

}  // namespace

int replay_monitor_command(const CliArgs& args) {
    const std::string log_path = args.get("--replay"), scenario_path = args.get("--scenario");
    const std::string out_dir = args.get("--out");
    const std::string spec_path = args.get("--spec", (std::string(FLEET_SOURCE_DIR) + "/" + kMissionSpecPath).c_str());
    const bool strict = args.has("--strict"), transcribe = args.has("--transcribe");
    if (log_path.empty() || scenario_path.empty() || out_dir.empty()) {
        std::fprintf(stderr,
                     "usage: fleet_monitor --replay BUS_LOG --scenario FILE --out DIR [--spec FILE] [--formulas a,b]\n"
                     "                     [--strict] [--transcribe]\n");
        return kExitFailed;
    }
    std::error_code ec;
    if (fs::exists(out_dir, ec) && fs::equivalent(fs::path(out_dir), fs::absolute(log_path).parent_path(), ec)) {
        return fail(out_dir + ": is the recorded run's folder; its robustness.csv and report.csv would be replaced "
                              "(choose another --out)");
    }
    Scenario s;
    std::string error;
    if (!load_scenario(scenario_path, s, error)) return fail(error);
    auto spec = std::make_unique<monitor::CompiledSpec>();
    std::vector<std::string> names;
    if (!load_mission_spec(spec_path, s, *spec, names, error)) return fail(error);
    const std::vector<std::string> keep = split_names(args.get("--formulas"));
    if (args.has("--formulas") && keep.empty()) return fail("--formulas: give formula names separated by commas");
    for (const std::string& k : keep) {
        if (std::find(names.begin(), names.end(), k) == names.end()) {
            std::string all;
            for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
            return fail("--formulas: '" + k + "' is not a formula of " + spec_path + " (" + all + ")");
        }
    }
    BusLogReader reader(stderr);
    if (!reader.open(log_path, error)) return fail(error);

    Staging staging{fs::path(out_dir)};
    if (!staging.create(error)) return fail(error);
    auto traces = std::make_unique<TraceWriter>();
    if (!traces->open(staging.dir(), error)) return fail(error);
    MonitorReplay replay(s, *spec, names, traces.get(), transcribe);
    if (!replay.ready(error)) return fail(error);
    replay.keep_only(keep);

    LogFrame f;
    while (reader.next(f, strict)) replay.feed(f);
    if (strict && reader.error_count() > 0) {
        return fail(log_path + ": stopped at line " + std::to_string(reader.lines()) + " (--strict); nothing written");
    }
    if (replay.counters().syncs == 0) {
        return fail(log_path + ": no SIM_Sync frame in " + std::to_string(reader.lines()) +
                    " lines: not a recorded mission; nothing written");
    }
    replay.finish();
    traces.reset();  // closes the files
    if (!write_scenario_summary(s, staging.dir(), error) || !staging.publish(error)) return fail(error);

    const ReplayCounters& c = replay.counters();
    if (const nodes::MonitorNode* node = replay.node()) {
        for (std::uint8_t k = 0; k < node->engine().formula_count(); ++k) {
            if (!keep.empty() && std::find(keep.begin(), keep.end(), names[k]) == keep.end()) continue;
            print_formula_outcome("fleet_monitor", *node, k, names[k]);
        }
        std::printf("fleet_monitor: replayed %llu frames (%llu lines, last SYNC tick %u) into the monitor, "
                    "%llu recorded monitor frames skipped, %u samples, %u rejected frames\n",
                    static_cast<unsigned long long>(c.frames_to_monitor),
                    static_cast<unsigned long long>(reader.lines()), c.last_sync_tick,
                    static_cast<unsigned long long>(c.recorded_monitor_frames), node->counters().samples,
                    node->rejects().total());
    } else {
        std::printf("fleet_monitor: transcribed %llu recorded monitor frames (%llu lines, last SYNC tick %u)\n",
                    static_cast<unsigned long long>(c.recorded_monitor_frames),
                    static_cast<unsigned long long>(reader.lines()), c.last_sync_tick);
    }
    int code = kExitOk;
    if (reader.error_count() > 0) {
        std::fprintf(stderr, "fleet_monitor: %s: %s (outputs written; exit 4)\n", log_path.c_str(),
                     reader.error_summary().c_str());
        code = kExitDegraded;
    }
    if (!replay.report_complete()) {
        std::fprintf(stderr, "fleet_monitor: %s ends before the monitor's final report: report.csv says unknown "
                             "(exit 4)\n", log_path.c_str());
        code = kExitDegraded;
    }
    std::printf("fleet_monitor: wrote robustness.csv, report.csv and scenario.json in %s\n", out_dir.c_str());
    return code;
}

}  // namespace fleet::sim
