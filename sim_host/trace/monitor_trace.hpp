#pragma once
// The monitor's frames as rows of robustness.csv and report.csv (tools/plots/README.md):
// MON_Robustness (aggregate bounds), MON_Members and MON_Advice (per-agent values) and
// MON_Verdict (the final report). One reader for the live bus (SimCore) and for a monitor
// re-run over a recorded log (replay/), so both write the same rows.
#include <cstdint>
#include <string>
#include <vector>

#include "core/inbox.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_frame.hpp"
#include "nodes/monitor_node.hpp"
#include "trace/trace_writer.hpp"

namespace fleet::sim {

class MonitorTrace {
public:
    /// traces may be null (frames are still checked and counted in `rejects`).
    MonitorTrace(TraceWriter* traces, std::string advice_formula, int ugvs, core::RejectCounters& rejects);

    /// The spec's formula names in spec order (the CAN Formula field). Frames of formulas
    /// beyond them are forged: rejected, never a row.
    void set_formulas(const std::vector<std::string>& names);
    /// Rows only for these formula names (empty: every formula). Frames are checked as before.
    void keep_only(const std::vector<std::string>& names) { keep_ = names; }

    static bool owns(const hal::CanFrame& f);
    /// One monitor frame reporting the sample at sample_t_s (the monitor runs one tick behind).
    void on_frame(const hal::CanFrame& f, double sample_t_s);
    /// A formula whose MON_Verdict did not come (run stopped early, or the verdict was lost):
    /// one report row with the last published lower bound and verdict "unknown", so report.csv
    /// is complete.
    void report_interrupted();
    bool has_report() const { return verdict_in_.has(0); }
    /// Every formula's MON_Verdict is in. The monitor repeats its verdicts on a repeated end
    /// (SimCore::end_reported()): each formula still gets one report row.
    bool all_reported() const;

private:
    const char* name(std::uint32_t k) const { return k < names_.size() ? names_[k].c_str() : "formula"; }
    bool kept(const std::string& formula) const;

    TraceWriter* traces_;
    std::string advice_formula_;
    core::RejectCounters& rejects_;
    std::vector<std::string> names_, keep_;
    std::vector<bool> reported_;  ///< per formula: its verdict row is written
    core::Inbox<can::MonRobustness> robustness_in_;
    core::Inbox<can::MonMembers> members_in_;
    core::Inbox<can::MonAdvice> advice_in_;
    core::Inbox<can::MonVerdict> verdict_in_;
};

/// One line per formula on stdout, "<app>: <name> robustness <rho> <verdict>": what a monitor
/// process (live or --replay) prints at its end.
void print_formula_outcome(const char* app, const nodes::MonitorNode& node, std::uint8_t k, const std::string& name);

/// A MON_* field's ends mean "unbounded" (±500 m).
double unbounded_m(double v);
const char* verdict_name(std::uint8_t v);

}  // namespace fleet::sim
