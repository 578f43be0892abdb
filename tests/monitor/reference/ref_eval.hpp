#pragma once
// Reference robustness (firmware/monitor/README.md §1) by plain recursion: rho(phi, j, env)
// straight from the definitions, windows intersected with the trace (§1.6), for every j.
#include <vector>

#include "../trace.hpp"
#include "ref_spec.hpp"

namespace fleet::monitor::ref {

/// rho(phi, j, {}) for j = 0 .. N-1.
std::vector<double> robustness(const Formula& phi, const testing::Trace& trace);

/// rho(phi, j, {}) at one j.
double robustness_at(const Formula& phi, const testing::Trace& trace, long j);

}  // namespace fleet::monitor::ref
