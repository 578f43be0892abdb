#pragma once
// Test glue: traces into engine snapshots, one engine run over a whole trace (stream and
// bounds recorded), and the agreement tolerance.
#include <cstdint>
#include <string>
#include <vector>

#include "monitor/compiled_spec.hpp"
#include "monitor/engine.hpp"
#include "monitor/snapshot.hpp"
#include "trace.hpp"

namespace fleet::monitor::testing {

Population population_of(const Trace& t);
/// Sample j of the trace as the engine's input.
void to_snapshot(const Trace& t, std::size_t j, Snapshot& out);

/// Bounds the engine reported after one step for the pending time.
struct BoundRecord {
    std::uint32_t after_samples = 0;
    std::uint32_t time = 0;
    float lo = 0.0f;
    float hi = 0.0f;
};

struct EngineRun {
    EngineStatus status = EngineStatus::Ok;
    std::vector<std::vector<double>> stream;        ///< per formula: final rho(phi, j), in order
    std::vector<std::vector<BoundRecord>> bounds;   ///< per formula
    std::vector<FormulaReport> reports;             ///< after finish()
    std::uint32_t cells = 0;
    std::uint32_t window_overflows = 0;
    /// Per formula, after every step: members() as (available, exact, time, count, lo, hi...).
    std::vector<std::vector<float>> members;
};

/// Loads nothing: runs a compiled spec over the trace, then finish(). fast = false: the
/// engine's general paths only (Engine::set_fast_paths).
EngineRun run_engine(const CompiledSpec& spec, const Trace& trace, EvalMode mode, bool fast = true);

/// Compiles `text`; on failure returns false and the formatted error.
bool compile(const std::string& text, float period_s, CompiledSpec& out, std::string& error);

/// README/tests: |engine - reference| <= 1e-4 * max(1, |reference|); infinities must match.
bool agrees(double reference, double engine);

}  // namespace fleet::monitor::testing
