#include "trace/monitor_trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fleet::sim {

using core::CodecStatus;

const char* verdict_name(std::uint8_t v) {
    // The decoders admit the DBC's codes only (0..3).
    return v <= can::code(can::Verdict::Unknown) ? can::value_name(static_cast<can::Verdict>(v))
                                                 : can::value_name(can::Verdict::Open);
}

double unbounded_m(double v) {
    // The field's ends stand for -inf / +inf (MON_Robustness and MON_Verdict share the range);
    // decoded ends carry float rounding, so within one step of the end counts as the end.
    using R = can::MonRobustness;
    static_assert(R::kRobLowerUnboundedBelow == can::MonVerdict::kRobustnessUnboundedBelow &&
                      R::kRobUpperUnboundedAbove == can::MonVerdict::kRobustnessUnboundedAbove,
                  "MON_Robustness and MON_Verdict have one robustness range");
    if (v <= static_cast<double>(R::kRobLowerUnboundedBelow) + static_cast<double>(R::kRobLowerStep)) return -INFINITY;
    if (v >= static_cast<double>(R::kRobUpperUnboundedAbove) - static_cast<double>(R::kRobUpperStep)) return INFINITY;
    return v;
}

MonitorTrace::MonitorTrace(TraceWriter* traces, std::string advice_formula, int ugvs, core::RejectCounters& rejects)
    : traces_(traces), advice_formula_(std::move(advice_formula)), rejects_(rejects) {
    advice_in_.limit_instances(static_cast<std::uint8_t>(ugvs));
    robustness_in_.limit_instances(0);  // until set_formulas() names the formulas
    members_in_.limit_instances(0);
}

void MonitorTrace::set_formulas(const std::vector<std::string>& names) {
    names_ = names;
    reported_.assign(names.size(), false);
    const auto n = static_cast<std::uint8_t>(names.size() < 255 ? names.size() : 255);
    robustness_in_.limit_instances(n);
    members_in_.limit_instances(n);
}

bool MonitorTrace::owns(const hal::CanFrame& f) {
    return core::Inbox<can::MonRobustness>::owns(f) || core::Inbox<can::MonMembers>::owns(f) ||
           core::Inbox<can::MonAdvice>::owns(f) || core::Inbox<can::MonVerdict>::owns(f);
}

bool MonitorTrace::kept(const std::string& formula) const {
    return traces_ != nullptr && (keep_.empty() || std::find(keep_.begin(), keep_.end(), formula) != keep_.end());
}

void MonitorTrace::on_frame(const hal::CanFrame& f, double sample_t) {
    if (robustness_in_.owns(f)) {
        std::uint8_t k = 0;
        if (robustness_in_.offer(f, rejects_, k) != CodecStatus::Ok || !kept(name(k))) return;
        const can::MonRobustness& m = robustness_in_.latest(k);
        traces_->robustness(sample_t, name(k), -1, unbounded_m(m.rob_lower_m), unbounded_m(m.rob_upper_m),
                            verdict_name(m.verdict));
    } else if (members_in_.owns(f)) {
        std::uint8_t k = 0;
        if (members_in_.offer(f, rejects_, k) != CodecStatus::Ok || !kept(name(k))) return;
        // The advice formula's members come every tick in MON_Advice: not twice.
        if (name(k) == advice_formula_) return;
        const can::MonMembers& m = members_in_.latest(k);
        const float values[3] = {m.value0_m, m.value1_m, m.value2_m};
        // The field's lowest value stands for -inf (within half a step: decoded with float rounding).
        constexpr float kUnboundedBelow = can::MonMembers::kValue0UnboundedBelow + 0.5f * can::MonMembers::kValue0Step;
        for (std::uint8_t j = 0; j < m.count && j < 3; ++j) {
            const double lo = values[j] <= kUnboundedBelow ? -INFINITY : values[j];
            traces_->robustness(sample_t, name(k), m.first_member + j, lo, m.exact ? lo : INFINITY, "open");
        }
    } else if (advice_in_.owns(f)) {
        std::uint8_t b = 0;
        if (advice_in_.offer(f, rejects_, b) != CodecStatus::Ok || !kept(advice_formula_)) return;
        const can::MonAdvice& m = advice_in_.latest(b);
        traces_->robustness(sample_t, advice_formula_.c_str(), static_cast<int>(b), m.rho_m, m.rho_m, "open");
    } else if (verdict_in_.owns(f)) {
        // A formula the spec does not have is forged: refused before it touches the sequence.
        const auto known = [this](const can::MonVerdict& v) {
            return v.formula < names_.size() ? CodecStatus::Ok : CodecStatus::UnknownSender;
        };
        std::uint8_t instance = 0;
        if (verdict_in_.offer(f, rejects_, instance, known) != CodecStatus::Ok) return;
        const can::MonVerdict& m = verdict_in_.latest(0);
        if (m.formula >= reported_.size() || reported_[m.formula]) return;  // a repeated verdict
        reported_[m.formula] = true;
        if (!kept(name(m.formula))) return;
        traces_->report(name(m.formula), unbounded_m(m.robustness_m), verdict_name(m.verdict),
                        m.agent == can::MonVerdict::kAgentAggregate ? -1 : m.agent, m.decided_at_s);
    }
}

bool MonitorTrace::all_reported() const {
    return std::find(reported_.begin(), reported_.end(), false) == reported_.end();
}

void MonitorTrace::report_interrupted() {
    if (traces_ == nullptr) return;
    for (std::size_t k = 0; k < names_.size() && k < can::MonRobustness::kInstances; ++k) {
        const auto f = static_cast<std::uint8_t>(k);
        if (reported_[k] || !kept(names_[k])) continue;  // the monitor's own row came
        const double rho = robustness_in_.has(f) ? unbounded_m(robustness_in_.latest(f).rob_lower_m) : -INFINITY;
        traces_->report(names_[k].c_str(), rho, "unknown", -1, NAN);
    }
}

void print_formula_outcome(const char* app, const nodes::MonitorNode& node, std::uint8_t k, const std::string& name) {
    const monitor::FormulaReport& r = node.engine().report(k);
    std::printf("%s: %-16s robustness %10.4f %s\n", app, name.c_str(),
                static_cast<double>(r.rho0_final ? r.rho0 : r.bounds.lo),
                node.counters().unknown_since || r.undefined ? "unknown"
                : r.verdict == monitor::Verdict::Satisfied ? "satisfied"
                : r.verdict == monitor::Verdict::Violated  ? "violated"
                                                           : "open");
}

}  // namespace fleet::sim
