// fleet_monte_carlo --out DIR [--runs 100] [--jobs N] [--default FILE] [--dense FILE]
// Seeded missions in one process each over the loopback bus, in parallel, and the
// paper's tables (§4):
//   Table 1: the default scenario - per formula sat, vio, average robustness, success rate;
//   Table 2: the dense-obstacle scenario in baseline (no advice) and monitored mode -
//            success rate (phi1..phi4 all satisfied), minimum safety margin (phi3) mean +- sd,
//            average robustness of phi1..phi4, average slack delta, computing time per step.
// Writes DIR/table1.md, table1.csv, table2.md, table2.csv, runs.csv; prints the tables.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_args.hpp"
#include "inproc/inproc_mission.hpp"

namespace {

using namespace fleet::sim;

const char* const kPaperFormulas[] = {"phi1", "phi2", "phi3", "phi4"};

struct Run {
    std::string scenario;
    std::uint32_t seed = 0;
    MissionResult result;
    bool ok = false;
};

double robustness_of(const MissionResult& r, const char* name, bool* satisfied = nullptr) {
    for (const FormulaOutcome& f : r.formulas) {
        if (f.name == name) {
            if (satisfied) *satisfied = f.satisfied;
            return f.robustness;
        }
    }
    if (satisfied) *satisfied = false;
    return NAN;
}

bool all_paper_formulas_hold(const MissionResult& r) {
    for (const char* f : kPaperFormulas) {
        bool sat = false;
        robustness_of(r, f, &sat);
        if (!sat) return false;
    }
    return true;
}

std::vector<Run> run_all(const Scenario& base, int runs, int jobs, bool real_clock) {
    std::vector<Run> out(static_cast<std::size_t>(runs));
    std::atomic<int> next{0};
    auto worker = [&]() {
        for (int k = next++; k < runs; k = next++) {
            Scenario s = base;
            s.seed = static_cast<std::uint32_t>(k + 1);
            InProcessOptions opt;  // no files: results come back in memory
            opt.real_cpu_clock = real_clock;
            InProcessMission m(s, opt);
            Run& r = out[static_cast<std::size_t>(k)];
            r.scenario = s.name;
            r.seed = s.seed;
            std::string error;
            r.ok = m.run(r.result, error);
            if (!r.ok) std::fprintf(stderr, "fleet_monte_carlo: %s seed %u: %s\n", s.name.c_str(), s.seed, error.c_str());
        }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    return out;
}

struct Stats {
    double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
    Stats s;
    if (v.empty()) return s;
    for (double x : v) s.mean += x;
    s.mean /= static_cast<double>(v.size());
    for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = v.size() > 1 ? std::sqrt(s.sd / static_cast<double>(v.size() - 1)) : 0.0;
    return s;
}

void table1(const std::vector<Run>& runs, const std::string& dir) {
    // Paper Table 1 (100 runs): sat, vio, rho_ave, success.
    const std::map<std::string, std::string> paper = {{"phi1", "100 / 0 / 1.576e+01 / 100%"},
                                                      {"phi2", "94 / 6 / 8.923e-02 / 94%"},
                                                      {"phi3", "97 / 3 / 2.744e-02 / 97%"},
                                                      {"phi4", "100 / 0 / 9.999e-01 / 100%"}};
    std::FILE* md = std::fopen((dir + "/table1.md").c_str(), "w");
    std::FILE* csv = std::fopen((dir + "/table1.csv").c_str(), "w");
    std::fprintf(md, "# Table 1 — robustness over %zu runs (%s)\n\n", runs.size(), runs.empty() ? "" : runs[0].scenario.c_str());
    std::fprintf(md, "| Formula | sat | vio | rho_ave | success | paper: sat / vio / rho_ave / success |\n|---|---|---|---|---|---|\n");
    std::fprintf(csv, "formula,sat,vio,rho_ave,success_rate\n");
    for (const char* f : kPaperFormulas) {
        int sat = 0, vio = 0;
        std::vector<double> rho;
        for (const Run& r : runs) {
            bool s = false;
            const double v = robustness_of(r.result, f, &s);
            (s ? sat : vio) += 1;
            if (std::isfinite(v)) rho.push_back(v);
        }
        const double rate = runs.empty() ? 0.0 : 100.0 * sat / static_cast<double>(runs.size());
        std::fprintf(md, "| %s | %d | %d | %.3e | %.0f%% | %s |\n", f, sat, vio, stats(rho).mean, rate, paper.at(f).c_str());
        std::fprintf(csv, "%s,%d,%d,%.6g,%.4f\n", f, sat, vio, stats(rho).mean, rate / 100.0);
        std::printf("table1 %-5s sat %3d vio %3d rho_ave %10.4g success %5.1f%%   (paper %s)\n", f, sat, vio,
                    stats(rho).mean, rate, paper.at(f).c_str());
    }
    std::fclose(md);
    std::fclose(csv);
}

struct Table2Column {
    double success = 0;
    Stats margin;
    double avg_robustness = 0, avg_slack = 0, step_ms = 0;
};

Table2Column table2_column(const std::vector<Run>& runs) {
    Table2Column c;
    std::vector<double> margin, robust;
    double slack = 0, slack_n = 0, step = 0;
    int ok = 0;
    for (const Run& r : runs) {
        ok += all_paper_formulas_hold(r.result) ? 1 : 0;
        const double m = robustness_of(r.result, "phi3");
        if (std::isfinite(m)) margin.push_back(m);
        for (const char* f : kPaperFormulas) {
            const double v = robustness_of(r.result, f);
            if (std::isfinite(v)) robust.push_back(v);
        }
        slack += r.result.sim.slack_sum;
        slack_n += static_cast<double>(r.result.sim.slack_samples);
        step += r.result.ugv_step_mean_ns;
    }
    c.success = runs.empty() ? 0 : 100.0 * ok / static_cast<double>(runs.size());
    c.margin = stats(margin);
    c.avg_robustness = stats(robust).mean;
    c.avg_slack = slack_n > 0 ? slack / slack_n : 0;
    c.step_ms = runs.empty() ? 0 : step / static_cast<double>(runs.size()) / 1e6;
    return c;
}

void table2(const std::vector<Run>& baseline, const std::vector<Run>& monitored, const std::string& dir) {
    const Table2Column b = table2_column(baseline), m = table2_column(monitored);
    std::FILE* md = std::fopen((dir + "/table2.md").c_str(), "w");
    std::FILE* csv = std::fopen((dir + "/table2.csv").c_str(), "w");
    std::fprintf(md, "# Table 2 — baseline (no advice) vs monitored, %zu runs each (%s)\n\n", monitored.size(),
                 monitored.empty() ? "" : monitored[0].scenario.c_str());
    std::fprintf(md, "| Metric | Baseline | Monitored | paper: baseline | paper: proposed |\n|---|---|---|---|---|\n");
    std::fprintf(md, "| Success rate (phi1-phi4) | %.0f%% | %.0f%% | 75%% | 100%% |\n", b.success, m.success);
    std::fprintf(md, "| Min. safety margin (phi3), m | %.3f ± %.3f | %.3f ± %.3f | 0.02 ± 0.01 | 0.28 ± 0.05 |\n",
                 b.margin.mean, b.margin.sd, m.margin.mean, m.margin.sd);
    std::fprintf(md, "| Avg. robustness (phi1-phi4) | %.3f | %.3f | 0.08 | 0.42 |\n", b.avg_robustness, m.avg_robustness);
    std::fprintf(md, "| Slack delta (avg.) | %.4f | %.4f | 1.25 | 0.14 |\n", b.avg_slack, m.avg_slack);
    std::fprintf(md, "| Computing time per UGV step, ms | %.4f | %.4f | 2.1 | 4.5 |\n", b.step_ms, m.step_ms);
    std::fprintf(csv, "metric,baseline,monitored\nsuccess_rate,%.4f,%.4f\nmin_margin_mean_m,%.6g,%.6g\n"
                      "min_margin_sd_m,%.6g,%.6g\navg_robustness,%.6g,%.6g\navg_slack,%.6g,%.6g\nstep_ms,%.6g,%.6g\n",
                 b.success / 100, m.success / 100, b.margin.mean, m.margin.mean, b.margin.sd, m.margin.sd,
                 b.avg_robustness, m.avg_robustness, b.avg_slack, m.avg_slack, b.step_ms, m.step_ms);
    std::fclose(md);
    std::fclose(csv);
    std::printf("table2 success %.0f%% vs %.0f%%, phi3 margin %.3f±%.3f vs %.3f±%.3f m, robustness %.3f vs %.3f, "
                "slack %.4f vs %.4f, UGV step %.4f vs %.4f ms\n",
                b.success, m.success, b.margin.mean, b.margin.sd, m.margin.mean, m.margin.sd, b.avg_robustness,
                m.avg_robustness, b.avg_slack, m.avg_slack, b.step_ms, m.step_ms);
}

void write_runs(const std::vector<const std::vector<Run>*>& sets, const std::string& dir) {
    std::FILE* csv = std::fopen((dir + "/runs.csv").c_str(), "w");
    std::fprintf(csv, "scenario,mode,seed,phi1,phi2,phi3,phi4,all_hold,slack_mean,missing_frames,wall_s\n");
    const char* modes[] = {"monitored", "baseline", "monitored"};
    for (std::size_t k = 0; k < sets.size(); ++k) {
        for (const Run& r : *sets[k]) {
            const double sl = r.result.sim.slack_samples ? r.result.sim.slack_sum / r.result.sim.slack_samples : 0.0;
            std::fprintf(csv, "%s,%s,%u,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%llu,%.3f\n", r.scenario.c_str(), modes[k], r.seed,
                         robustness_of(r.result, "phi1"), robustness_of(r.result, "phi2"),
                         robustness_of(r.result, "phi3"), robustness_of(r.result, "phi4"),
                         all_paper_formulas_hold(r.result) ? 1 : 0, sl,
                         static_cast<unsigned long long>(r.result.sim.missing_frames), r.result.wall_s);
        }
    }
    std::fclose(csv);
}

}  // namespace

int main(int argc, char** argv) {
    const CliArgs args(argc, argv);
    const std::string out = args.get("--out");
    const int runs = static_cast<int>(args.number("--runs", 100));
    const int jobs = static_cast<int>(args.number("--jobs", static_cast<long>(std::thread::hardware_concurrency())));
    const std::string src = FLEET_SOURCE_DIR;
    const std::string default_path = args.get("--default", (src + "/sim_host/scenarios/paper_default.json").c_str());
    const std::string dense_path = args.get("--dense", (src + "/sim_host/scenarios/dense_obstacles.json").c_str());
    if (out.empty() || runs <= 0 || jobs <= 0) {
        std::fprintf(stderr, "usage: fleet_monte_carlo --out DIR [--runs 100] [--jobs N] [--default FILE] [--dense FILE]\n");
        return 2;
    }
    Scenario def, dense;
    std::string error;
    if (!load_scenario(default_path, def, error) || !load_scenario(dense_path, dense, error)) {
        std::fprintf(stderr, "fleet_monte_carlo: %s\n", error.c_str());
        return 2;
    }
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Run> table1_runs = run_all(def, runs, jobs, false);
    const double t1_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Scenario base = dense, mon = dense;
    base.monitor_mode = MonitorMode::Baseline;
    mon.monitor_mode = MonitorMode::Monitored;
    const std::vector<Run> baseline = run_all(base, runs, jobs, true);
    const std::vector<Run> monitored = run_all(mon, runs, jobs, true);
    const double all_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto* set : {&table1_runs, &baseline, &monitored}) {
        for (const Run& r : *set) {
            if (!r.ok) return 1;
        }
    }
    std::printf("fleet_monte_carlo: %d runs of %s in %.1f s on %d threads; %d + %d runs of %s; %.1f s in all\n", runs,
                def.name.c_str(), t1_s, jobs, runs, runs, dense.name.c_str(), all_s);
    table1(table1_runs, out);
    table2(baseline, monitored, out);
    write_runs({&table1_runs, &baseline, &monitored}, out);
    return 0;
}
