#pragma once
// Seeded random test inputs: traces of agents moving in a square, and well-scoped random
// formulas in the spec language covering every operator and their nesting.
#include <array>
#include <random>
#include <string>

#include "trace.hpp"

namespace fleet::monitor::testing {

struct TraceShape {
    int samples = 30;
    double period_s = 1.0;
    float side_m = 40.0f;                 ///< positions in [0, side]^2
    std::array<int, kTypes> max_count{{4, 4, 3, 3, 3}};
    bool allow_empty_types = true;        ///< counts drawn from [0, max] instead of [1, max]
};

Trace random_trace(std::mt19937& rng, const TraceShape& shape);

struct FormulaShape {
    int max_nodes = 7;          ///< formula nodes (excluding expressions)
    int max_temporal_depth = 2; ///< nested F/G/U
    int max_binders = 2;        ///< nested spatial operators
    int max_interval_ticks = 4; ///< b of [a, b] in samples
    double period_s = 1.0;
    bool temporal_heavy = false;  ///< F, G, U far more often (nested temporal operators, bounds)
};

/// One formula, fully parenthesised, e.g. "(G[1, 3] (forall v0 in ugv: (v0.x >= 12.5)))".
std::string random_formula(std::mt19937& rng, const FormulaShape& shape);

}  // namespace fleet::monitor::testing
