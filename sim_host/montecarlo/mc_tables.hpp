#pragma once
// The Monte Carlo's aggregation (paper §4): per-run mission results -> Table 1, Table 2,
// runs.csv and faults.md. The single run and the merge of shard partials (mc_partial.hpp)
// both write through these, so they give the same bytes for the same runs.
// sim_host/apps/README.md says what every row measures.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hal/loopback/loopback_bus.hpp"
#include "inproc/inproc_mission.hpp"
#include "scenario/scenario.hpp"

namespace fleet::sim::montecarlo {

constexpr int kFormulas = 4;
extern const char* const kPaperFormulas[kFormulas];  ///< phi1..phi4 of specs/phi.sastl

/// One seeded mission of a set (scenario + mode).
struct Run {
    std::string scenario;
    std::string mode;  ///< "baseline" or "monitored"
    std::uint32_t seed = 0;
    MissionResult result;
    bool ok = false;
};

// The paper does not say how its robustness is normalised (Table 2's "Avg. robustness"
// mixes formulas whose robustness is in metres of very different size), so each formula is
// divided by the length its robustness is a fraction of; the best possible value is then
// about 1 (phi1, phi2, phi4) and 0 the satisfaction boundary:
//   phi1: rho = min_s (3 sigma_s - dist) <= 3 sigma_min (specs/phi.sastl, eq. 12a) -> 3 sigma_min;
//   phi2, phi4: rho = eps - dist <= eps (eq. 12b, 12d) -> eps;
//   phi3: rho = dist - r_o (eq. 12c, unbounded above) -> the smallest obstacle radius r_o.
struct Scale {
    const char* name;
    double value_m;
};
struct Scales {
    Scale of[kFormulas];
};
Scales scales_of(const Scenario& s);
/// The same scales from their values (phi1..phi4), as a partial result stores them.
Scales scales_with(const std::array<double, kFormulas>& value_m);

// Each writes DIR/<file> and prints its summary lines; false (reason on stderr) if a file
// cannot be written.
/// faults.md: what the injected faults did over the runs, injected vs rejected, lost nodes.
bool report_faults(const std::vector<Run>& runs, const hal::loopback::LoopbackFaults& faults, const std::string& dir);
/// table1.md, table1.csv: per formula sat, vio, Wilson success rate, robustness raw and normalised.
bool table1(const std::vector<Run>& runs, const std::string& scenario, const Scales& sc, const std::string& dir);
/// table2.md, table2.csv: baseline vs monitored columns of the dense-obstacle scenario.
bool table2(const std::vector<Run>& baseline, const std::vector<Run>& monitored, const std::string& scenario,
            const Scales& sc, const std::string& dir);
/// runs.csv: one row per run of every set, in the order given.
bool write_runs(const std::vector<std::pair<const std::vector<Run>*, Scales>>& sets, const std::string& dir);

bool all_ok(const std::vector<Run>& runs);

}  // namespace fleet::sim::montecarlo
