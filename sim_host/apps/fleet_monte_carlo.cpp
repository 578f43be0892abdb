// fleet_monte_carlo --out DIR [--runs 100] [--table2-runs N] [--only table1|table2] [--jobs N]
//                   [--default FILE] [--dense FILE] [--shard K/N] [--reproducible] [--progress S]
// fleet_monte_carlo merge PARTIAL_OR_DIR... --out DIR
// Seeded missions in one process each over the loopback bus, in parallel, and the
// paper's tables (§4):
//   Table 1: the default scenario - per formula sat, vio, success rate (Wilson 95 %),
//            robustness mean +- sd (t 95 %) raw and normalised by a stated scale;
//   Table 2: the dense-obstacle scenario in baseline (no advice) and monitored mode -
//            success rate, phi3 margin (monitor) and true clearance (simulator), average
//            normalised robustness, slack delta from the planner's float, planning-layer
//            CPU time per tick (UGV steps + monitor tick); every mean with sd and 95 % CI.
// Writes DIR/table1.md, table1.csv, table2.md, table2.csv, runs.csv (those of the tables
// run) and partial.csv (the runs at full precision); prints a summary.
// --shard K/N runs only shard K's block of every set's seeds and writes only partial.csv;
// `merge` checks a set of partials (one configuration, every seed exactly once) and writes
// the same files one run of all the seeds writes (sim_host/montecarlo/). Tables and rows:
// sim_host/apps/README.md.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_args.hpp"
#include "inproc/inproc_mission.hpp"
#include "montecarlo/mc_partial.hpp"
#include "montecarlo/mc_progress.hpp"
#include "montecarlo/mc_tables.hpp"

namespace {

using namespace fleet::sim;
using namespace fleet::sim::montecarlo;

// ---- Running -------------------------------------------------------------------------
/// Seeds first..last of `base` (none if first > last), in seed order.
std::vector<Run> run_all(const Scenario& base, int first, int last, int jobs, bool real_clock,
                         const hal::loopback::LoopbackFaults& faults, Progress& progress) {
    const int runs = std::max(0, last - first + 1);
    std::vector<Run> out(static_cast<std::size_t>(runs));
    std::atomic<int> next{0};
    auto worker = [&]() {
        for (int k = next++; k < runs; k = next++) {
            Scenario s = base;
            s.seed = static_cast<std::uint32_t>(first + k);
            InProcessOptions opt;  // no files: results come back in memory
            opt.real_cpu_clock = real_clock;
            opt.faults = faults;
            opt.faults.seed = static_cast<std::uint64_t>(s.seed) * 7919u + 1u;  // one fault stream per seed
            InProcessMission m(s, opt);  // constructed and run on this thread: its CPU clock is this thread's
            Run& r = out[static_cast<std::size_t>(k)];
            r.scenario = s.name;
            r.mode = s.monitor_mode == MonitorMode::Baseline ? "baseline" : "monitored";
            r.seed = s.seed;
            std::string error;
            r.ok = m.run(r.result, error);
            if (!r.ok)
                std::fprintf(stderr, "fleet_monte_carlo: %s seed %u: %s\n", s.name.c_str(), s.seed, error.c_str());
            progress.run_done();
        }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < std::min(jobs, std::max(runs, 1)); ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    return out;
}

/// `merge PARTIAL_OR_DIR... --out DIR`: every input read and checked before anything is
/// written; the outputs go to a staging directory inside DIR and are renamed into place.
int merge_main(int argc, char** argv) {
    std::string out;
    std::vector<std::string> inputs;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else inputs.push_back(a);
    }
    if (out.empty() || inputs.empty()) {
        std::fprintf(stderr, "usage: fleet_monte_carlo merge PARTIAL_OR_DIR... --out DIR\n");
        return 2;
    }
    std::vector<Partial> partials(inputs.size());
    std::string error;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        if (!read_partial(inputs[i], partials[i], error)) {
            std::fprintf(stderr, "fleet_monte_carlo merge: %s\nnothing written\n", error.c_str());
            return 3;
        }
    }
    McSets sets;
    if (!merge_partials(partials, sets, error)) {
        std::fprintf(stderr, "fleet_monte_carlo merge: refused, %zu partials:\n%snothing written\n", partials.size(),
                     error.c_str());
        return 3;
    }
    std::error_code ec;
    const std::string staging = out + "/.merge-staging";
    std::filesystem::remove_all(staging, ec);
    std::filesystem::create_directories(staging, ec);
    bool ok = !ec && write_outputs(sets, staging) && write_partial(sets, Shard{}, staging, error);
    if (ok) {
        for (const auto& e : std::filesystem::directory_iterator(staging, ec)) {
            std::filesystem::rename(e.path(), std::filesystem::path(out) / e.path().filename(), ec);
            if (ec) ok = false;
        }
    }
    std::filesystem::remove_all(staging, ec);
    if (!ok) {
        std::fprintf(stderr, "fleet_monte_carlo merge: cannot write into %s %s\n", out.c_str(), error.c_str());
        return 1;
    }
    std::printf("fleet_monte_carlo merge: %zu partials, %zu + %zu + %zu runs -> %s\n", partials.size(),
                sets.table1.size(), sets.baseline.size(), sets.monitored.size(), out.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 2 && std::string(argv[1]) == "merge") return merge_main(argc, argv);
    const CliArgs args(argc, argv);
    const std::string out = args.get("--out");
    const int runs = static_cast<int>(args.number("--runs", 100));
    const int table2_runs = static_cast<int>(args.number("--table2-runs", runs));
    const std::string only = args.get("--only", "both");
    const int jobs = static_cast<int>(args.number("--jobs", static_cast<long>(std::thread::hardware_concurrency())));
    const std::string src = FLEET_SOURCE_DIR;
    const std::string default_path = args.get("--default", (src + "/sim_host/scenarios/paper_default.json").c_str());
    const std::string dense_path = args.get("--dense", (src + "/sim_host/scenarios/dense_obstacles.json").c_str());
    const bool do1 = only == "both" || only == "table1", do2 = only == "both" || only == "table2";
    // Fault injection on the loopback bus, per delivery (rates in [0, 1]).
    hal::loopback::LoopbackFaults faults;
    faults.loss = std::atof(args.get("--loss", "0").c_str());
    faults.corrupt = std::atof(args.get("--corrupt", "0").c_str());
    faults.duplicate = std::atof(args.get("--duplicate", "0").c_str());
    for (double r : {faults.loss, faults.corrupt, faults.duplicate}) {
        if (!(r >= 0.0 && r <= 1.0)) {
            std::fprintf(stderr, "fleet_monte_carlo: --loss/--corrupt/--duplicate must be rates in [0, 1]\n");
            return 2;
        }
    }
    Shard shard;
    const bool sharded = args.has("--shard");
    const bool shard_ok = !sharded || parse_shard(args.get("--shard"), shard);
    // Measured times (CPU per tick, wall time) differ between any two executions; without
    // them the outputs depend on the seeds alone (what the shard/merge test compares).
    const bool reproducible = args.has("--reproducible");
    const double progress_s = std::atof(args.get("--progress", "10").c_str());
    if (out.empty() || runs <= 0 || table2_runs <= 0 || jobs <= 0 || (!do1 && !do2) || !shard_ok) {
        std::fprintf(stderr,
                     "usage: fleet_monte_carlo --out DIR [--runs 100] [--table2-runs N (default --runs)] "
                     "[--only table1|table2] [--jobs N] [--default FILE] [--dense FILE] "
                     "[--loss R] [--corrupt R] [--duplicate R] [--shard K/N] [--reproducible] [--progress S]\n"
                     "       fleet_monte_carlo merge PARTIAL_OR_DIR... --out DIR\n");
        if (!shard_ok) std::fprintf(stderr, "fleet_monte_carlo: --shard wants K/N with 1 <= K <= N\n");
        return 2;
    }
    Scenario def, dense;
    std::string error;
    if ((do1 && !load_scenario(default_path, def, error)) || (do2 && !load_scenario(dense_path, dense, error))) {
        std::fprintf(stderr, "fleet_monte_carlo: %s\n", error.c_str());
        return 2;
    }
    McSets sets;
    sets.do1 = do1;
    sets.do2 = do2;
    sets.runs = runs;
    sets.table2_runs = table2_runs;
    sets.faults = faults;
    sets.cpu_timed = !reproducible;
    if ((do1 && !file_fingerprint(default_path, sets.default_hash)) ||
        (do2 && !file_fingerprint(dense_path, sets.dense_hash))) {
        std::fprintf(stderr, "fleet_monte_carlo: cannot read the scenario files\n");
        return 2;
    }
    if (do1) {
        sets.default_name = def.name;
        sets.default_scales = scales_of(def);
    }
    if (do2) {
        sets.dense_name = dense.name;
        sets.dense_scales = scales_of(dense);
    }
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    const auto t0 = std::chrono::steady_clock::now();
    auto since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    int first1 = 0, last1 = -1, first2 = 0, last2 = -1;
    if (do1) shard_seeds(runs, shard, first1, last1);
    if (do2) shard_seeds(table2_runs, shard, first2, last2);
    const int total = std::max(0, last1 - first1 + 1) + 2 * std::max(0, last2 - first2 + 1);
    Progress progress(total, progress_s,
                      sharded ? " shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) : "");
    if (do1) {
        // Fixed node clock: Table 1 has no timing row, and its frames stay those of a lockstep run.
        sets.table1 = run_all(def, first1, last1, jobs, false, faults, progress);
        std::printf("fleet_monte_carlo: %zu runs of %s in %.1f s on %d threads\n", sets.table1.size(),
                    def.name.c_str(), since(t0), jobs);
    }
    if (do2) {
        const auto t2 = std::chrono::steady_clock::now();
        Scenario base = dense, mon = dense;
        base.monitor_mode = MonitorMode::Baseline;
        mon.monitor_mode = MonitorMode::Monitored;
        sets.baseline = run_all(base, first2, last2, jobs, !reproducible, faults, progress);
        sets.monitored = run_all(mon, first2, last2, jobs, !reproducible, faults, progress);
        std::printf("fleet_monte_carlo: %zu + %zu runs of %s in %.1f s on %d threads\n", sets.baseline.size(),
                    sets.monitored.size(), dense.name.c_str(), since(t2), jobs);
    }
    if (!all_ok(sets.table1) || !all_ok(sets.baseline) || !all_ok(sets.monitored)) return 1;
    std::printf("fleet_monte_carlo: %.1f s in all\n", since(t0));
    if (reproducible) {
        for (std::vector<Run>* set : {&sets.table1, &sets.baseline, &sets.monitored}) {
            for (Run& r : *set) r.result.wall_s = 0;
        }
    }
    // A shard writes its partial only; a whole run its tables, and its partial as shard 1/1.
    if (!sharded && !write_outputs(sets, out)) return 1;
    if (!write_partial(sets, shard, out, error)) {
        std::fprintf(stderr, "fleet_monte_carlo: %s\n", error.c_str());
        return 1;
    }
    return 0;
}
