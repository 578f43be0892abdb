// fleet_monitor --replay over a recorded ci_small mission: the same rows as the live run,
// a new formula's rows without re-running the fleet, formula selection, and bad logs
// (reported and counted, or with --strict refused with nothing written).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "replay_helpers.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet::test;

namespace {

std::string live_run() {  // recorded once for the whole binary (a flag, not a string: no heap kept across tests)
    static bool recorded = false;
    if (!recorded) {
        std::string error;
        CHECK_TEXT(!record_mission("ci_small.json", "live", error).empty(), error.c_str());
        recorded = true;
    }
    return FLEET_TEST_OUT_DIR "/live";
}

int replay(const std::string& log, const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--replay", log, "--scenario", scenario_path("ci_small.json"), "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    return fleet_monitor(args);
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

/// The CSV rows whose first (report) or second (robustness) field is one of `formulas`.
std::string rows_of(const std::string& path, int field, const std::vector<std::string>& formulas) {
    std::string out;
    for (const std::string& l : lines_of(slurp(path))) {
        std::string f = l;
        for (int k = 0; k < field; ++k) f = f.substr(f.find(',') + 1);
        f = f.substr(0, f.find(','));
        for (const std::string& w : formulas) {
            if (f == w) out += l + "\n";
        }
    }
    return out;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// The report row of a formula: robustness and verdict.
bool report_row(const std::string& dir, const std::string& formula, double& rho, std::string& verdict) {
    for (const std::string& l : lines_of(slurp(dir + "/report.csv"))) {
        if (l.compare(0, formula.size() + 1, formula + ",") != 0) continue;
        std::string rest = l.substr(formula.size() + 1);
        rho = std::strtod(rest.c_str(), nullptr);
        rest = rest.substr(rest.find(',') + 1);
        verdict = rest.substr(0, rest.find(','));
        return true;
    }
    return false;
}

/// The live log with one line replaced (1-based), or with `insert` put before that line.
std::string edited_log(const std::string& name, std::size_t line, const std::string& replacement) {
    std::vector<std::string> l = lines_of(slurp(live_run() + "/bus.log"));
    l.at(line - 1) = replacement;
    const std::string path = fresh_dir(name) + "/bus.log";
    std::string text;
    for (const std::string& s : l) text += s + "\n";
    write(path, text);
    return path;
}

}  // namespace

TEST_GROUP(MonitorReplay){};

TEST(MonitorReplay, ShippedSpecGivesTheLiveRunsRowsExactly) {
    const std::string out = fresh_dir("same");
    LONGS_EQUAL(0, replay(live_run() + "/bus.log", out));
    const std::string report = slurp(live_run() + "/report.csv");
    LONGS_EQUAL(9, lines_of(report).size());  // header + the eight formulas of specs/phi.sastl
    CHECK(report == slurp(out + "/report.csv"));
    CHECK(slurp(live_run() + "/robustness.csv").size() > 10000);
    CHECK(slurp(live_run() + "/robustness.csv") == slurp(out + "/robustness.csv"));
    CHECK(exists(out + "/scenario.json"));  // what tools/plots needs for Fig. 5
    CHECK(!exists(out + "/uav_trace.csv"));  // the fleet's traces are not the monitor's
    CHECK(!exists(out + "/.replay-partial"));
}

TEST(MonitorReplay, TranscribingTheRecordedMonitorGivesTheLiveRows) {
    const std::string out = fresh_dir("transcribe");
    LONGS_EQUAL(0, replay(live_run() + "/bus.log", out, {"--transcribe"}));
    CHECK(slurp(live_run() + "/report.csv") == slurp(out + "/report.csv"));
    CHECK(slurp(live_run() + "/robustness.csv") == slurp(out + "/robustness.csv"));
}

TEST(MonitorReplay, NewFormulaOverTheOldMissionWithoutRerun) {
    // clear_1m asks phi3's margin plus 1 m: its robustness is phi3's minus 1 (the same
    // minimum over UGVs, obstacles and planning ticks of |x_b - x_o| - r_o).
    const std::string dir = fresh_dir("new_formula");
    write(dir + "/new.sastl",
          "const t_c = 60\nconst t_f = 110\n"
          "formula phi3 = G[t_c, t_f] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r\n"
          "formula clear_1m = G[t_c, t_f] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r + 1\n");
    LONGS_EQUAL(0, replay(live_run() + "/bus.log", dir + "/out", {"--spec", dir + "/new.sastl", "--formulas", "clear_1m"}));
    const std::vector<std::string> report = lines_of(slurp(dir + "/out/report.csv"));
    LONGS_EQUAL(2, report.size());
    double rho_live = 0, rho_new = 0;
    std::string verdict_live, verdict_new;
    CHECK(report_row(live_run(), "phi3", rho_live, verdict_live));
    CHECK(report_row(dir + "/out", "clear_1m", rho_new, verdict_new));
    DOUBLES_EQUAL(rho_live - 1.0, rho_new, 2e-3);  // report rows carry the CAN field's 1 mm steps
    STRCMP_EQUAL(rho_new >= 0 ? "satisfied" : "violated", verdict_new.c_str());
    CHECK(rows_of(dir + "/out/robustness.csv", 1, {"clear_1m"}).size() > 1000);
    STRCMP_EQUAL("", rows_of(dir + "/out/robustness.csv", 1, {"phi3"}).c_str());
}

TEST(MonitorReplay, FormulasSelectTheirRowsOnly) {
    const std::string out = fresh_dir("select");
    LONGS_EQUAL(0, replay(live_run() + "/bus.log", out, {"--formulas", "phi3,phi4"}));
    const std::string live_report = rows_of(live_run() + "/report.csv", 0, {"phi3", "phi4"});
    LONGS_EQUAL(2, lines_of(live_report).size());
    STRCMP_EQUAL(("formula,robustness,verdict,agent,decided_at_s\n" + live_report).c_str(),
                 slurp(out + "/report.csv").c_str());
    const std::string live_rows = rows_of(live_run() + "/robustness.csv", 1, {"phi3", "phi4"});
    CHECK(live_rows == rows_of(out + "/robustness.csv", 1, {"phi3", "phi4"}));
    CHECK(lines_of(slurp(out + "/robustness.csv")).size() == lines_of(live_rows).size() + 1);
}

TEST(MonitorReplay, UnknownFormulaOrMissingInputsWriteNothing) {
    const std::string out = fresh_dir("refused");
    LONGS_EQUAL(2, replay(live_run() + "/bus.log", out + "/a", {"--formulas", "phi3,phi9"}));
    LONGS_EQUAL(2, replay(out + "/no_such.log", out + "/b"));
    write(out + "/text.log", "this is not\na candump log\n");
    LONGS_EQUAL(2, replay(out + "/text.log", out + "/c"));  // not one SIM_Sync: not a mission
    LONGS_EQUAL(2, replay(live_run() + "/bus.log", live_run()));  // would replace the live rows
    for (const char* d : {"/a", "/b", "/c"}) CHECK_TEXT(!std::filesystem::exists(out + d), d);  // not even the folder
}

TEST(MonitorReplay, BadLinesAreCountedAndTheRunCompletes) {
    // Each defect in its own copy of the log, well inside the mission (line 5000).
    const std::string line = lines_of(slurp(live_run() + "/bus.log")).at(4999);
    std::string bad_crc = line;
    bad_crc[bad_crc.find('#') + 1] = bad_crc[bad_crc.find('#') + 1] == '0' ? '1' : '0';
    const std::string cases[][2] = {
        {"truncated", line.substr(0, line.find('#') + 3)},  // cut mid-payload: odd hex digits
        {"unknown_id", "(1.000000) vcan0 7FF#0011"},
        {"bad_crc", bad_crc},
        {"backwards", "(0.000000)" + line.substr(line.find(')') + 1)},
    };
    for (const auto& c : cases) {
        const std::string log = edited_log(c[0], 5000, c[1]);
        const std::string out = fresh_dir(c[0] + std::string("_out"));
        LONGS_EQUAL_TEXT(4, replay(log, out), c[0].c_str());  // outputs complete, the log was not clean
        CHECK_TEXT(lines_of(slurp(out + "/report.csv")).size() == 9, c[0].c_str());
        const std::string strict = fresh_dir(c[0] + std::string("_strict"));
        LONGS_EQUAL_TEXT(2, replay(log, strict, {"--strict"}), c[0].c_str());
        CHECK_TEXT(!exists(strict + "/report.csv") && !exists(strict + "/robustness.csv"), c[0].c_str());
    }
}

TEST(MonitorReplay, LogEndingBeforeTheReportSaysUnknown) {
    const std::vector<std::string> l = lines_of(slurp(live_run() + "/bus.log"));
    const std::string dir = fresh_dir("cut");
    std::string text;
    for (std::size_t k = 0; k < l.size() / 2; ++k) text += l[k] + "\n";
    write(dir + "/bus.log", text);
    LONGS_EQUAL(4, replay(dir + "/bus.log", dir + "/out"));
    const std::vector<std::string> report = lines_of(slurp(dir + "/out/report.csv"));
    LONGS_EQUAL(9, report.size());
    for (std::size_t k = 1; k < report.size(); ++k) CHECK_TEXT(report[k].find(",unknown,") != std::string::npos, report[k].c_str());
}
