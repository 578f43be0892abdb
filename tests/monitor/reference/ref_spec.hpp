#pragma once
// Offline reference for the SaSTL semantics of firmware/monitor/README.md §1: its own parser
// of the spec language (GRAMMAR.md) into its own tree, and plain recursion over the whole
// trace in double precision. Deliberately shares nothing with the engine but the trace data
// and the documented float rule for domain membership (README §1.4). Host only: allocates,
// throws std::runtime_error on a bad spec.
#include <memory>
#include <string>
#include <vector>

namespace fleet::monitor::ref {

struct Expr {
    enum Kind { Num, Attr, Dist, Neg, Abs, Add, Sub, Mul, Min, Max, Norm } kind = Num;
    double value = 0.0;
    std::string var, var2, attr;
    std::unique_ptr<Expr> a, b;
};

struct Domain {
    unsigned types = 0;       // bit k: location type k (uav, ugv, signal, obstacle, target)
    bool within = false;
    double d1 = 0.0, d2 = 0.0;
    bool centre_is_point = false;
    double px = 0.0, py = 0.0;
    std::string centre;       // variable; empty with `within`: the current location
    std::string except;       // empty: none
};

struct Formula {
    enum Kind { True, False, Ge, Le, Not, And, Or, Ev, Alw, Until, Count, Agg } kind = True;
    std::unique_ptr<Expr> e1, e2;        // Ge/Le: e1 cmp e2; Agg: y, c
    std::unique_ptr<Formula> f1, f2;
    double a_s = 0.0, b_s = 0.0;         // interval in seconds
    long ka = 0, kb = 0;                 // in ticks
    std::string op;                      // Count: forall exists count_sum count_avg atleast; Agg: min max sum avg
    double param = 0.0;
    bool ge = true;                      // Agg comparison
    std::string var;
    Domain dom;
};

struct NamedFormula {
    std::string name;
    std::unique_ptr<Formula> f;
};

struct Spec {
    double period_s = 1.0;
    std::vector<NamedFormula> formulas;
};

/// Parses `text`; throws std::runtime_error("line:col: message") on any error.
Spec parse(const std::string& text, double period_s);

}  // namespace fleet::monitor::ref
