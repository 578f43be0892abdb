// Aggregation of the Monte Carlo runs into the paper's tables (§4): Table 1, Table 2,
// runs.csv and faults.md. A single fleet_monte_carlo run and the merge of shard partials
// both write through these functions, so the files agree byte for byte for the same runs.
#include "montecarlo/mc_tables.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace fleet::sim::montecarlo {

const char* const kPaperFormulas[kFormulas] = {"phi1", "phi2", "phi3", "phi4"};

namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile

const FormulaOutcome* outcome_of(const MissionResult& r, const char* name) {
    for (const FormulaOutcome& f : r.formulas) {
        if (f.name == name) return &f;
    }
    return nullptr;
}
double robustness_of(const MissionResult& r, const char* name) {
    const FormulaOutcome* f = outcome_of(r, name);
    return f ? f->robustness : NAN;
}
bool satisfied(const MissionResult& r, const char* name) {
    const FormulaOutcome* f = outcome_of(r, name);
    return f && f->satisfied;
}
bool unknown(const MissionResult& r, const char* name) {
    const FormulaOutcome* f = outcome_of(r, name);
    return f && f->unknown;
}
bool all_paper_formulas_hold(const MissionResult& r) {
    for (const char* f : kPaperFormulas) {
        if (!satisfied(r, f)) return false;
    }
    return true;
}

double normalised(const MissionResult& r, int k, const Scales& sc) {
    return robustness_of(r, kPaperFormulas[k]) / sc.of[k].value_m;
}
/// Mean of the normalised robustness of formulas [first, last]; NAN if one is not finite.
double avg_normalised(const MissionResult& r, const Scales& sc, int first, int last) {
    double sum = 0;
    for (int k = first; k <= last; ++k) sum += normalised(r, k, sc);
    return sum / (last - first + 1);
}

// ---- Statistics ----------------------------------------------------------------------
/// Two-sided 95 % quantile of Student's t with df degrees of freedom: exact to 3 decimals
/// up to 30, above it the Cornish-Fisher series (Abramowitz & Stegun 26.7.5; 1e-6 at df 30).
double t95(int df) {
    static const double kTable[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
    if (df < 1) return NAN;
    if (df <= 30) return kTable[df - 1];
    const double z = kZ95, n = df;
    const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z, z9 = z7 * z * z;
    return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
           (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n) +
           (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / (92160 * n * n * n * n);
}

/// Mean, sample sd and the 95 % t-interval of the mean, over the finite values.
struct Stats {
    std::size_t n = 0;
    double mean = NAN, sd = NAN, lo = NAN, hi = NAN, max = NAN;
};
Stats stats(const std::vector<double>& all) {
    Stats s;
    std::vector<double> v;
    for (double x : all) {
        if (std::isfinite(x)) v.push_back(x);
    }
    s.n = v.size();
    if (v.empty()) return s;
    s.mean = 0;
    s.max = v[0];
    for (double x : v) {
        s.mean += x;
        s.max = std::max(s.max, x);
    }
    s.mean /= static_cast<double>(v.size());
    if (v.size() < 2) return s;
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
    const double half = t95(static_cast<int>(v.size()) - 1) * s.sd / std::sqrt(static_cast<double>(v.size()));
    s.lo = s.mean - half;
    s.hi = s.mean + half;
    return s;
}

/// A success rate with its 95 % Wilson score interval (sound at 0 % and 100 %, unlike the
/// normal approximation, and Table 1's rates are near 100 %).
struct Rate {
    int k = 0, n = 0;
    double p = NAN, lo = NAN, hi = NAN;
};
Rate wilson(int k, int n) {
    Rate r;
    r.k = k;
    r.n = n;
    if (n <= 0) return r;
    const double z2 = kZ95 * kZ95, nn = n;
    r.p = k / nn;
    const double centre = (r.p + z2 / (2 * nn)) / (1 + z2 / nn);
    const double half = kZ95 / (1 + z2 / nn) * std::sqrt(r.p * (1 - r.p) / nn + z2 / (4 * nn * nn));
    r.lo = std::max(0.0, centre - half);
    r.hi = std::min(1.0, centre + half);
    return r;
}

// ---- Formatting ----------------------------------------------------------------------
std::string fmt(const char* f, double v) {
    if (std::isnan(v)) return "n/a";
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
/// "mean ± sd [lo, hi]"
std::string cell(const Stats& s, const char* f = "%.3f") {
    if (s.n == 0) return "n/a";
    std::string c = fmt(f, s.mean);
    if (s.n >= 2) c += " ± " + fmt(f, s.sd) + " [" + fmt(f, s.lo) + ", " + fmt(f, s.hi) + "]";
    return c;
}
std::string cell(const Rate& r) {
    if (r.n == 0) return "n/a";
    return fmt("%.0f%%", 100 * r.p) + " [" + fmt("%.0f", 100 * r.lo) + ", " + fmt("%.0f%%", 100 * r.hi) + "]";
}
/// A csv field: empty where there is no value (e.g. no interval from one run).
std::string csv_num(double v) { return std::isnan(v) ? "" : fmt("%.6g", v); }

template <class F>
std::vector<double> per_run(const std::vector<Run>& runs, F f) {
    std::vector<double> v;
    for (const Run& r : runs) v.push_back(f(r.result));
    return v;
}

/// fopen for writing, with the reason on stderr if it fails.
std::FILE* open_out(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) std::fprintf(stderr, "fleet_monte_carlo: cannot write %s\n", path.c_str());
    return f;
}
/// fclose both, false if either had a write error.
bool close_out(std::FILE* a, std::FILE* b = nullptr) {
    bool ok = true;
    for (std::FILE* f : {a, b}) {
        if (f == nullptr) continue;
        ok = !std::ferror(f) && ok;
        ok = std::fclose(f) == 0 && ok;
    }
    return ok;
}

}  // namespace

// ---- Normalisation (the scales: mc_tables.hpp) ----------------------------------------
Scales scales_of(const Scenario& s) {
    double sigma_min = NAN, r_o = NAN;
    for (const SignalSpec& g : s.signals)
        sigma_min = std::isnan(sigma_min) ? g.sigma_m : std::min(sigma_min, g.sigma_m);
    for (const ObstacleSpec& o : s.obstacles) r_o = std::isnan(r_o) ? o.radius_m : std::min(r_o, o.radius_m);
    return scales_with({3.0 * sigma_min, s.epsilon_m, r_o, s.epsilon_m});
}
Scales scales_with(const std::array<double, kFormulas>& value_m) {
    return Scales{{{"3 sigma_min", value_m[0]}, {"eps", value_m[1]}, {"r_o", value_m[2]}, {"eps", value_m[3]}}};
}

// ---- faults.md -----------------------------------------------------------------------
/// What the injected faults did over a set of runs: injected vs rejected, lost nodes (faults.md).
bool report_faults(const std::vector<Run>& runs, const hal::loopback::LoopbackFaults& faults, const std::string& dir) {
    std::uint64_t lost = 0, corrupted = 0, duplicated = 0, bad_crc = 0, sequence = 0, missing = 0, nodes_lost = 0;
    std::uint64_t revealed = 0, unrevealable = 0, counted = 0;
    for (const Run& r : runs) {
        revealed += r.result.gaps_revealed;
        unrevealable += r.result.gaps_unrevealable;
        counted += r.result.counted_lost;
        lost += r.result.bus.faults_lost;
        corrupted += r.result.bus.faults_corrupted;
        duplicated += r.result.bus.faults_duplicated;
        bad_crc += r.result.rejected_bad_crc;
        sequence += r.result.rejected_sequence;
        missing += r.result.sim.missing_frames;
        nodes_lost += r.result.sim.nodes_lost_total;
    }
    char text[1536];
    std::snprintf(text, sizeof text,
                  "# Faults injected over %zu runs (loss %.3g, corruption %.3g, duplication %.3g per delivery)\n\n"
                  "| deliveries lost | corrupted | duplicated | rejected: bad CRC | rejected: alive counter | "
                  "setpoints missing at the time master | nodes declared lost |\n|---|---|---|---|---|---|---|\n"
                  "| %llu | %llu | %llu | %llu | %llu | %llu | %llu |\n\n"
                  "Loss at the firmware nodes (vehicles and monitor), one for one: of the deliveries the faults "
                  "took from them (lost or corrupted), %llu left a gap an intact frame on the same ID came "
                  "after, and the nodes' alive counters counted %llu frames lost (%s); %llu came before the "
                  "first or after the last frame on their ID (or 15 and more in a row), where no receiver "
                  "can see them.\n",
                  runs.size(), faults.loss, faults.corrupt, faults.duplicate, static_cast<unsigned long long>(lost),
                  static_cast<unsigned long long>(corrupted), static_cast<unsigned long long>(duplicated),
                  static_cast<unsigned long long>(bad_crc), static_cast<unsigned long long>(sequence),
                  static_cast<unsigned long long>(missing), static_cast<unsigned long long>(nodes_lost),
                  static_cast<unsigned long long>(revealed), static_cast<unsigned long long>(counted),
                  counted == revealed ? "equal" : "NOT equal", static_cast<unsigned long long>(unrevealable));
    std::FILE* f = open_out(dir + "/faults.md");
    if (f == nullptr) return false;
    std::fputs(text, f);
    std::printf("%s", text);
    return close_out(f);
}

// ---- Table 1 -------------------------------------------------------------------------
bool table1(const std::vector<Run>& runs, const std::string& scenario, const Scales& sc, const std::string& dir) {
    struct Paper {
        const char* sat_vio_rho_success;
    };
    // Paper Table 1 (100 runs): sat, vio, rho_ave, success.
    const Paper paper[kFormulas] = {{"100 / 0 / 1.576e+01 / 100%"},
                                    {"94 / 6 / 8.923e-02 / 94%"},
                                    {"97 / 3 / 2.744e-02 / 97%"},
                                    {"100 / 0 / 9.999e-01 / 100%"}};
    int unknown_any = 0;
    for (const Run& r : runs) {
        for (const char* f : kPaperFormulas) unknown_any += unknown(r.result, f) ? 1 : 0;
    }
    std::FILE* md = open_out(dir + "/table1.md");
    std::FILE* csv = md ? open_out(dir + "/table1.csv") : nullptr;
    if (csv == nullptr) return close_out(md) && false;
    std::fprintf(md, "# Table 1 — robustness over %zu runs (%s)\n\n", runs.size(), scenario.c_str());
    std::fprintf(
        md,
        "| Formula | sat | vio |%s success [95%% Wilson] | rho, m: mean ± sd [95%% CI] | scale, m | rho / scale: "
        "mean ± sd [95%% CI] | paper: sat / vio / rho_ave / success |\n",
        unknown_any ? " unknown |" : "");
    std::fprintf(md, "|---|---|---|%s---|---|---|---|---|\n", unknown_any ? "---|" : "");
    std::fprintf(csv,
                 "formula,sat,vio,rho_ave,success_rate,unknown,success_ci_lo,success_ci_hi,rho_sd,rho_ci_lo,rho_ci_hi,"
                 "norm_scale,norm_scale_m,rho_norm,rho_norm_sd,rho_norm_ci_lo,rho_norm_ci_hi\n");
    for (int k = 0; k < kFormulas; ++k) {
        const char* f = kPaperFormulas[k];
        int sat = 0, unk = 0;
        for (const Run& r : runs) {
            sat += satisfied(r.result, f) ? 1 : 0;
            unk += unknown(r.result, f) ? 1 : 0;
        }
        const int n = static_cast<int>(runs.size()), vio = n - sat - unk;
        const Rate rate = wilson(sat, n);
        const Stats rho = stats(per_run(runs, [&](const MissionResult& m) { return robustness_of(m, f); }));
        const Stats norm = stats(per_run(runs, [&](const MissionResult& m) { return normalised(m, k, sc); }));
        const std::string unknown_col = unknown_any ? " " + std::to_string(unk) + " |" : "";
        std::fprintf(md, "| %s | %d | %d |%s %s | %s | %s = %s | %s | %s |\n", f, sat, vio, unknown_col.c_str(),
                     cell(rate).c_str(), cell(rho, "%.4g").c_str(), sc.of[k].name,
                     fmt("%.3g", sc.of[k].value_m).c_str(), cell(norm).c_str(), paper[k].sat_vio_rho_success);
        std::fprintf(csv, "%s,%d,%d,%s,%.4f,%d,%.4f,%.4f,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", f, sat, vio,
                     csv_num(rho.mean).c_str(), rate.p, unk, rate.lo, rate.hi, csv_num(rho.sd).c_str(),
                     csv_num(rho.lo).c_str(), csv_num(rho.hi).c_str(), sc.of[k].name, csv_num(sc.of[k].value_m).c_str(),
                     csv_num(norm.mean).c_str(), csv_num(norm.sd).c_str(), csv_num(norm.lo).c_str(),
                     csv_num(norm.hi).c_str());
        std::printf("table1 %-5s sat %3d vio %3d%s success %5.1f%% [%.1f, %.1f]  rho %s m  rho/%s %s   (paper %s)\n", f,
                    sat, vio, unk ? (" unknown " + std::to_string(unk)).c_str() : "", 100 * rate.p, 100 * rate.lo,
                    100 * rate.hi, cell(rho, "%.4g").c_str(), sc.of[k].name, cell(norm).c_str(),
                    paper[k].sat_vio_rho_success);
    }
    std::fprintf(
        md,
        "\nsat: the monitor's final verdict is Satisfied; vio: Violated%s. rho is the monitor's robustness "
        "rho(phi, 0) in metres (Algorithm 1, specs/phi.sastl); rho / scale divides it by the length it is a "
        "fraction of (1: best possible for phi1, phi2, phi4; 0: the satisfaction boundary). The paper's "
        "rho_ave is not explained; its phi4 value 0.9999 exceeds the paper's own eps = 0.15 m, the largest "
        "robustness eps - distance can have (Algorithm 1), so it is not the same quantity as our raw rho. "
        "Intervals: Wilson score for rates, Student t for means, over runs.\n",
        unknown_any ? "; unknown: the monitor lost its inputs (verdict unknown, counted as not satisfied)" : "");
    return close_out(md, csv);
}

// ---- Table 2 -------------------------------------------------------------------------
namespace {

struct Column {
    int n = 0;
    Rate success;
    Rate success_phi[kFormulas];
    Stats margin, clearance, norm_all, norm_ugv;
    Stats slack, slack_active, slack_fraction, slack_max;
    Stats plan_tick, plan_tick_max, ugv_step, monitor_tick, clock_read;
};

Column column(const std::vector<Run>& runs, const Scales& sc) {
    Column c;
    c.n = static_cast<int>(runs.size());
    int ok = 0, phi_ok[kFormulas] = {};
    for (const Run& r : runs) {
        ok += all_paper_formulas_hold(r.result) ? 1 : 0;
        for (int k = 0; k < kFormulas; ++k) phi_ok[k] += satisfied(r.result, kPaperFormulas[k]) ? 1 : 0;
    }
    c.success = wilson(ok, c.n);
    for (int k = 0; k < kFormulas; ++k) c.success_phi[k] = wilson(phi_ok[k], c.n);
    c.margin = stats(per_run(runs, [](const MissionResult& m) { return robustness_of(m, "phi3"); }));
    c.clearance = stats(per_run(runs, [](const MissionResult& m) { return m.true_min_clearance_m; }));
    c.norm_all = stats(per_run(runs, [&](const MissionResult& m) { return avg_normalised(m, sc, 0, 3); }));
    c.norm_ugv = stats(per_run(runs, [&](const MissionResult& m) { return avg_normalised(m, sc, 2, 3); }));
    c.slack = stats(per_run(runs, [](const MissionResult& m) { return m.slack_mean; }));
    c.slack_active = stats(per_run(runs, [](const MissionResult& m) { return m.slack_active_mean; }));
    c.slack_fraction = stats(per_run(runs, [](const MissionResult& m) { return m.slack_active_fraction; }));
    c.slack_max = stats(per_run(runs, [](const MissionResult& m) { return m.slack_max; }));
    auto timed = [](double v, const MissionResult& m) { return m.cpu_timed ? v : NAN; };
    c.plan_tick = stats(per_run(runs, [&](const MissionResult& m) { return timed(m.plan_tick_cpu_mean_ms, m); }));
    c.plan_tick_max = stats(per_run(runs, [&](const MissionResult& m) { return timed(m.plan_tick_cpu_max_ms, m); }));
    c.ugv_step = stats(per_run(runs, [&](const MissionResult& m) { return timed(m.ugv_plan_step_cpu_mean_ms, m); }));
    c.monitor_tick =
        stats(per_run(runs, [&](const MissionResult& m) { return timed(m.monitor_plan_tick_cpu_mean_ms, m); }));
    c.clock_read = stats(per_run(runs, [&](const MissionResult& m) { return timed(m.cpu_clock_read_ms, m); }));
    return c;
}

/// One Table 2 metric: its csv name, markdown label, the paper's two cells and how to get
/// our cell from a column.
struct Row {
    const char* csv;
    std::string label;
    const char* paper_baseline;
    const char* paper_proposed;
    enum Kind { RateRow, MeanRow, SdRow, MaxRow } kind;
    const Rate* (*rate)(const Column&);
    const Stats* (*mean)(const Column&);
    const char* format;
};

}  // namespace

bool table2(const std::vector<Run>& baseline, const std::vector<Run>& monitored, const std::string& scenario,
            const Scales& sc, const std::string& dir) {
    const Column b = column(baseline, sc), m = column(monitored, sc);
    using C = const Column&;
    std::vector<Row> rows = {
        {"success_rate", "Success rate (phi1–phi4 all satisfied) [95% Wilson]", "75%", "100%", Row::RateRow,
         [](C c) { return &c.success; }, nullptr, nullptr},
        {"success_phi1", "… phi1 satisfied", "—", "—", Row::RateRow, [](C c) { return &c.success_phi[0]; }, nullptr,
         nullptr},
        {"success_phi2", "… phi2 satisfied", "—", "—", Row::RateRow, [](C c) { return &c.success_phi[1]; }, nullptr,
         nullptr},
        {"success_phi3", "… phi3 satisfied", "—", "—", Row::RateRow, [](C c) { return &c.success_phi[2]; }, nullptr,
         nullptr},
        {"success_phi4", "… phi4 satisfied", "—", "—", Row::RateRow, [](C c) { return &c.success_phi[3]; }, nullptr,
         nullptr},
        {"min_margin_mean_m", "Min. safety margin: monitor's rho(phi3), m", "0.02 ± 0.01", "0.28 ± 0.05", Row::MeanRow,
         nullptr, [](C c) { return &c.margin; }, "%.3f"},
        {"min_margin_sd_m", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.margin; }, nullptr},
        {"true_clearance_mean_m", "Ground-truth min. clearance (simulator), m", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.clearance; }, "%.3f"},
        {"true_clearance_sd_m", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.clearance; }, nullptr},
        {"avg_norm_robustness", "Avg. normalised robustness, phi1–phi4", "0.08", "0.42", Row::MeanRow, nullptr,
         [](C c) { return &c.norm_all; }, "%.3f"},
        {"avg_norm_robustness_sd", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.norm_all; }, nullptr},
        {"avg_norm_robustness_ugv", "Avg. normalised robustness, phi3–phi4 (UGV)", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.norm_ugv; }, "%.3f"},
        {"avg_norm_robustness_ugv_sd", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.norm_ugv; }, nullptr},
        {"avg_slack", "Slack delta, mean over all UGV planning steps", "1.25", "0.14", Row::MeanRow, nullptr,
         [](C c) { return &c.slack; }, "%.4f"},
        {"avg_slack_sd", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.slack; }, nullptr},
        {"avg_slack_active", "Slack delta, mean over steps with delta > 1e-6", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.slack_active; }, "%.4f"},
        {"avg_slack_active_sd", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.slack_active; }, nullptr},
        {"slack_active_fraction", "Slack delta, fraction of steps active", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.slack_fraction; }, "%.4f"},
        {"slack_active_fraction_sd", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.slack_fraction; }, nullptr},
        {"max_slack", "Slack delta, max over all runs", "—", "—", Row::MaxRow, nullptr,
         [](C c) { return &c.slack_max; }, "%.4f"},
        {"plan_step_ms", "Planning-layer CPU time per tick (all UGV steps + monitor tick), ms", "2.1", "4.5",
         Row::MeanRow, nullptr, [](C c) { return &c.plan_tick; }, "%.4f"},
        {"plan_step_sd_ms", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.plan_tick; }, nullptr},
        {"plan_step_max_ms", "… worst planning tick, max over all runs, ms", "—", "—", Row::MaxRow, nullptr,
         [](C c) { return &c.plan_tick_max; }, "%.4f"},
        {"ugv_step_ms", "… one UGV planning step, ms", "—", "—", Row::MeanRow, nullptr, [](C c) { return &c.ugv_step; },
         "%.5f"},
        {"ugv_step_sd_ms", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.ugv_step; }, nullptr},
        {"monitor_tick_ms", "… the monitor tick, ms", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.monitor_tick; }, "%.4f"},
        {"monitor_tick_sd_ms", "", "", "", Row::SdRow, nullptr, [](C c) { return &c.monitor_tick; }, nullptr},
        {"cpu_clock_read_ms", "… clock-read overhead inside every timed step, ms", "—", "—", Row::MeanRow, nullptr,
         [](C c) { return &c.clock_read; }, "%.5f"},
    };
    std::FILE* md = open_out(dir + "/table2.md");
    std::FILE* csv = md ? open_out(dir + "/table2.csv") : nullptr;
    if (csv == nullptr) return close_out(md) && false;
    std::fprintf(md, "# Table 2 — baseline (no advice) vs monitored, %d + %d runs (%s)\n\n", b.n, m.n,
                 scenario.c_str());
    std::fprintf(md, "Means over runs: mean ± sd [95%% t-interval of the mean]; rates [95%% Wilson interval].\n\n");
    std::fprintf(md, "| Metric | Baseline | Monitored | paper: baseline | paper: proposed |\n|---|---|---|---|---|\n");
    std::fprintf(csv, "metric,baseline,monitored,baseline_ci_lo,baseline_ci_hi,monitored_ci_lo,monitored_ci_hi\n");
    std::fprintf(csv, "runs,%d,%d,,,,\n", b.n, m.n);
    for (const Row& r : rows) {
        std::string cb, cm, vb, vm;
        if (r.kind == Row::RateRow) {
            const Rate &x = *r.rate(b), &y = *r.rate(m);
            cb = cell(x);
            cm = cell(y);
            std::fprintf(csv, "%s,%s,%s,%s,%s,%s,%s\n", r.csv, fmt("%.4f", x.p).c_str(), fmt("%.4f", y.p).c_str(),
                         fmt("%.4f", x.lo).c_str(), fmt("%.4f", x.hi).c_str(), fmt("%.4f", y.lo).c_str(),
                         fmt("%.4f", y.hi).c_str());
        } else {
            const Stats &x = *r.mean(b), &y = *r.mean(m);
            if (r.kind == Row::SdRow) {
                std::fprintf(csv, "%s,%s,%s,,,,\n", r.csv, csv_num(x.sd).c_str(), csv_num(y.sd).c_str());
                continue;
            }
            if (r.kind == Row::MaxRow) {
                cb = fmt(r.format, x.max);
                cm = fmt(r.format, y.max);
                std::fprintf(csv, "%s,%s,%s,,,,\n", r.csv, csv_num(x.max).c_str(), csv_num(y.max).c_str());
            } else {
                cb = cell(x, r.format);
                cm = cell(y, r.format);
                // Not every run contributes (e.g. no active slack step): say over how many.
                if (x.n != static_cast<std::size_t>(b.n)) cb += " (" + std::to_string(x.n) + " runs)";
                if (y.n != static_cast<std::size_t>(m.n)) cm += " (" + std::to_string(y.n) + " runs)";
                std::fprintf(csv, "%s,%s,%s,%s,%s,%s,%s\n", r.csv, csv_num(x.mean).c_str(), csv_num(y.mean).c_str(),
                             csv_num(x.lo).c_str(), csv_num(x.hi).c_str(), csv_num(y.lo).c_str(),
                             csv_num(y.hi).c_str());
            }
        }
        std::fprintf(md, "| %s | %s | %s | %s | %s |\n", r.label.c_str(), cb.c_str(), cm.c_str(), r.paper_baseline,
                     r.paper_proposed);
    }
    std::fprintf(
        md,
        "\nNormalisation scales (%s): phi1 %s = %s m, phi2 and phi4 eps = %s m, phi3 r_o = %s m (smallest obstacle).\n",
        scenario.c_str(), sc.of[0].name, fmt("%.3g", sc.of[0].value_m).c_str(),
        fmt("%.3g", sc.of[1].value_m).c_str(), fmt("%.3g", sc.of[2].value_m).c_str());
    std::fprintf(
        md,
        "\n## How to read\n\n"
        "- **Success rate**: runs in which the monitor's final verdict is Satisfied for all of phi1–phi4 (an "
        "unknown verdict counts as a failure); below it each formula alone. The paper's row is the same "
        "all-formula rate (the paper does not publish its dense-obstacle scenario).\n"
        "- **Min. safety margin**: the monitor's robustness of phi3 = min over [t_c, t_f], UGVs and obstacles of "
        "|x^b - x^o| - r_o (eq. 12c), computed from the positions on the bus; mean ± sd over runs. The paper's "
        "row is presumably the same quantity (\"the baseline's robustness rho(phi3) often approaches the zero-"
        "threshold\"). **Ground-truth min. clearance** is the same minimum taken by the simulator on the true "
        "positions at every planning tick; it differs from the monitor's when the reported positions are noisy "
        "or the monitor samples at other instants. The paper has no such row.\n"
        "- **Avg. normalised robustness**: per run the mean of rho(phi_k)/scale_k (scales above, so every "
        "formula is dimensionless, 1 is about its best and 0 its boundary), then the mean over runs; the UGV row "
        "averages phi3 and phi4 only. phi4 / eps is unbounded below (a UGV that ends 1 m from its "
        "target gives (0.15 - 1) / 0.15 = -5.7 at eps = 0.15 m), so these means move with the few runs that "
        "miss phi4 (see the sd). The paper does not state "
        "how its \"Avg. Robustness Degree\" is normalised, and its text (\"35%% higher average robustness margin\") "
        "does not match the table's "
        "0.08 → 0.42, so this row is comparable with the paper's only in direction.\n"
        "- **Slack delta**: delta of eq. (22) as the planner's QP returns it (a float, not the 0.001-step CAN "
        "field), one sample per UGV per planning tick t in [t_c, t_f]: the mean over all such steps, the mean "
        "over the steps where the CBF constraint was relaxed (delta > 1e-6), the fraction of such steps, and the "
        "largest delta of any run. The paper gives \"Relaxation Variable delta (Avg.)\" without saying over what "
        "it averages or in which units (delta has the units of the CBF constraint, eq. 22), so compare with "
        "both of our mean rows and only in direction.\n"
        "- **Planning-layer CPU time per tick**: the thread CPU time (CLOCK_THREAD_CPUTIME_ID) of every UGV "
        "node's step of a planning tick plus the monitor node's tick, averaged over the planning ticks of a run, "
        "then mean ± sd over runs; below it the worst tick, one UGV step and the monitor tick alone. Our baseline "
        "also runs the monitor (watch only, to score the formulas), so its planning-layer time includes a "
        "monitor tick that the paper's baseline does not have: compare the paper's baseline with our UGV step "
        "row. A CPU-time read is a system call; the last row is what one pair of reads costs (median of "
        "back-to-back reads), and every timed step includes about that much, so a UGV step of a few "
        "microseconds is mostly clock. The paper's \"Computing Time per Step\" does not say whether it is "
        "per UGV or per fleet step, nor its hardware; ours is on this host, one core per mission.\n");
    const bool written = close_out(md, csv);
    std::printf("table2 success %s vs %s; phi3 margin %s vs %s m; true clearance %s vs %s m\n", cell(b.success).c_str(),
                cell(m.success).c_str(), cell(b.margin).c_str(), cell(m.margin).c_str(), cell(b.clearance).c_str(),
                cell(m.clearance).c_str());
    std::printf("table2 norm. robustness %s vs %s (UGV %s vs %s)\n", cell(b.norm_all).c_str(), cell(m.norm_all).c_str(),
                cell(b.norm_ugv).c_str(), cell(m.norm_ugv).c_str());
    std::printf("table2 slack mean %s vs %s, when active %s vs %s, active %s vs %s, max %.4f vs %.4f\n",
                cell(b.slack, "%.4f").c_str(), cell(m.slack, "%.4f").c_str(), cell(b.slack_active, "%.4f").c_str(),
                cell(m.slack_active, "%.4f").c_str(), cell(b.slack_fraction, "%.4f").c_str(),
                cell(m.slack_fraction, "%.4f").c_str(), b.slack_max.max, m.slack_max.max);
    std::printf(
        "table2 planning-layer CPU per tick %s vs %s ms (UGV step %s vs %s ms, monitor tick %s vs %s ms; "
        "clock read %s ms)\n",
        cell(b.plan_tick, "%.4f").c_str(), cell(m.plan_tick, "%.4f").c_str(), cell(b.ugv_step, "%.5f").c_str(),
        cell(m.ugv_step, "%.5f").c_str(), cell(b.monitor_tick, "%.4f").c_str(), cell(m.monitor_tick, "%.4f").c_str(),
        fmt("%.5f", m.clock_read.mean).c_str());
    return written;
}

// ---- runs.csv ------------------------------------------------------------------------
bool write_runs(const std::vector<std::pair<const std::vector<Run>*, Scales>>& sets, const std::string& dir) {
    std::FILE* csv = open_out(dir + "/runs.csv");
    if (csv == nullptr) return false;
    std::fprintf(csv,
                 "scenario,mode,seed,phi1,phi2,phi3,phi4,phi1_sat,phi2_sat,phi3_sat,phi4_sat,unknown,all_hold,"
                 "avg_norm_robustness,avg_norm_robustness_ugv,slack_mean,slack_active_mean,slack_active_fraction,"
                 "slack_max,slack_steps,true_min_clearance_m,cpu_timed,plan_tick_ms,plan_tick_max_ms,ugv_step_ms,"
                 "monitor_tick_ms,cpu_clock_read_ms,missing_frames,wall_s\n");
    for (const auto& set : sets) {
        for (const Run& r : *set.first) {
            const MissionResult& m = r.result;
            bool any_unknown = false;
            for (const char* f : kPaperFormulas) any_unknown = any_unknown || unknown(m, f);
            std::fprintf(csv,
                         "%s,%s,%u,%s,%s,%s,%s,%d,%d,%d,%d,%d,%d,%s,%s,%.6g,%s,%.6g,%.6g,%llu,%s,%d,%.6g,%.6g,%.6g,%."
                         "6g,%.6g,%llu,%.3f\n",
                         r.scenario.c_str(), r.mode.c_str(), r.seed, csv_num(robustness_of(m, "phi1")).c_str(),
                         csv_num(robustness_of(m, "phi2")).c_str(), csv_num(robustness_of(m, "phi3")).c_str(),
                         csv_num(robustness_of(m, "phi4")).c_str(), satisfied(m, "phi1") ? 1 : 0,
                         satisfied(m, "phi2") ? 1 : 0, satisfied(m, "phi3") ? 1 : 0, satisfied(m, "phi4") ? 1 : 0,
                         any_unknown ? 1 : 0, all_paper_formulas_hold(m) ? 1 : 0,
                         csv_num(avg_normalised(m, set.second, 0, 3)).c_str(),
                         csv_num(avg_normalised(m, set.second, 2, 3)).c_str(), m.slack_mean,
                         csv_num(m.slack_active_mean).c_str(), m.slack_active_fraction, m.slack_max,
                         static_cast<unsigned long long>(m.slack_steps), csv_num(m.true_min_clearance_m).c_str(),
                         m.cpu_timed ? 1 : 0, m.plan_tick_cpu_mean_ms, m.plan_tick_cpu_max_ms,
                         m.ugv_plan_step_cpu_mean_ms, m.monitor_plan_tick_cpu_mean_ms, m.cpu_clock_read_ms,
                         static_cast<unsigned long long>(m.sim.missing_frames), m.wall_s);
        }
    }
    return close_out(csv);
}

bool all_ok(const std::vector<Run>& runs) {
    return std::all_of(runs.begin(), runs.end(), [](const Run& r) { return r.ok; });
}

}  // namespace fleet::sim::montecarlo
