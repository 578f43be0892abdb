#include "generators.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace fleet::monitor::testing {

Trace random_trace(std::mt19937& rng, const TraceShape& shape) {
    Trace t;
    t.period_s = shape.period_s;
    std::uniform_real_distribution<float> pos(0.0f, shape.side_m);
    std::uniform_real_distribution<float> step(-1.5f, 1.5f);
    for (int k = 0; k < kTypes; ++k) {
        const int lo = shape.allow_empty_types ? 0 : 1;
        std::uniform_int_distribution<int> n(lo, shape.max_count[static_cast<std::size_t>(k)]);
        t.count[static_cast<std::size_t>(k)] = n(rng);
    }
    TraceSample s;
    for (int k = 0; k < kTypes; ++k) {
        for (int i = 0; i < t.count[static_cast<std::size_t>(k)]; ++i) {
            Loc4 l{pos(rng), pos(rng), 0.0f, 0.0f};
            if (k == 0 || k == 1) {
                l.a0 = pos(rng);
                l.a1 = pos(rng);
            }
            if (k == 2) l.a0 = std::uniform_real_distribution<float>(2.0f, 8.0f)(rng);   // sigma
            if (k == 3) l.a0 = std::uniform_real_distribution<float>(1.0f, 5.0f)(rng);   // r
            s.loc[static_cast<std::size_t>(k)].push_back(l);
        }
    }
    for (int j = 0; j < shape.samples; ++j) {
        t.samples.push_back(s);
        // Random walk with occasional jumps (rough robustness signals exercise the windows);
        // centroids and targets drift too, signals and obstacles mostly stay.
        for (int k = 0; k < kTypes; ++k) {
            for (Loc4& l : s.loc[static_cast<std::size_t>(k)]) {
                const float gain = (k == 2 || k == 3) ? 0.2f : 1.0f;
                if (k < 2 && std::uniform_int_distribution<int>(0, 5)(rng) == 0) {
                    l.x = pos(rng);
                    l.y = pos(rng);
                }
                l.x += gain * step(rng);
                l.y += gain * step(rng);
                if (k == 0) {
                    l.a0 += 0.5f * step(rng);
                    l.a1 += 0.5f * step(rng);
                }
            }
        }
    }
    return t;
}

namespace {

const char* const kTypeNames[kTypes] = {"uav", "ugv", "signal", "obstacle", "target"};

struct Var {
    std::string name;
    unsigned types;
};

class Gen {
public:
    Gen(std::mt19937& rng, const FormulaShape& s) : rng_(rng), s_(s) {}

    std::string formula(int temporal, std::vector<Var>& vars) {
        ++nodes_;
        const bool room = nodes_ < s_.max_nodes;
        // Leaves more likely as the budget runs out.
        int pick = room ? uniform(0, s_.temporal_heavy ? 24 : 15) : uniform(0, 2);
        if (pick > 15) pick = 6 + pick % 3;  // temporal_heavy: more F, G, U
        switch (pick) {
            case 0:
            case 1: return predicate(vars);
            case 2: return uniform(0, 9) == 0 ? (uniform(0, 1) ? "true" : "false") : aggregate(vars);
            case 3: return "(not " + formula(temporal, vars) + ")";
            case 4: return "(" + formula(temporal, vars) + " and " + formula(temporal, vars) + ")";
            case 5: return "(" + formula(temporal, vars) + " or " + formula(temporal, vars) + ")";
            case 6:
            case 7:
            case 8:
                if (temporal < s_.max_temporal_depth) {
                    const char* op = pick == 6 ? "F" : (pick == 7 ? "G" : "U");
                    const std::string iv = interval();
                    if (pick == 8) {
                        const std::string l = formula(temporal + 1, vars);
                        return "(" + l + " U" + iv + " " + formula(temporal + 1, vars) + ")";
                    }
                    return std::string("(") + op + iv + " " + formula(temporal + 1, vars) + ")";
                }
                return predicate(vars);
            default:
                if (static_cast<int>(vars.size()) < s_.max_binders) return counting(temporal, vars);
                return predicate(vars);
        }
    }

private:
    int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    template <typename T>
    const T& choose(const std::vector<T>& v) {
        return v[static_cast<std::size_t>(uniform(0, static_cast<int>(v.size()) - 1))];
    }

    std::string number(double lo, double hi) {
        // Quarter steps: exactly representable in float and double.
        const int q = uniform(static_cast<int>(lo * 4), static_cast<int>(hi * 4));
        std::ostringstream o;
        o << q / 4.0;
        return o.str();
    }

    std::string interval() {
        const int a = uniform(0, s_.max_interval_ticks / 2);
        const int b = a + uniform(0, s_.max_interval_ticks - a);
        std::ostringstream o;
        o << "[" << a * s_.period_s << ", " << b * s_.period_s << "]";
        return o.str();
    }

    std::vector<std::string> attrs(const Var& v) {
        std::vector<std::string> a{v.name + ".x", v.name + ".y"};
        if (v.types == 1u) a.insert(a.end(), {v.name + ".cx", v.name + ".cy"});
        if (v.types == 2u) a.insert(a.end(), {v.name + ".tx", v.name + ".ty"});
        if (v.types == 4u) a.push_back(v.name + ".sigma");
        if (v.types == 8u) a.push_back(v.name + ".r");
        return a;
    }

    std::string term(const std::vector<Var>& vars, int depth) {
        const int pick = vars.empty() ? 0 : uniform(0, depth > 1 ? 3 : 9);
        if (pick <= 1) return number(0, 40);
        if (pick <= 4) return choose(attrs(choose(vars)));
        if (pick == 5) return "dist(" + choose(vars).name + ", " + choose(vars).name + ")";
        if (pick == 6) return "norm(" + term(vars, depth + 1) + " - " + term(vars, depth + 1) + ", " + term(vars, depth + 1) + ")";
        if (pick == 7) return "|" + term(vars, depth + 1) + " - " + term(vars, depth + 1) + "|";
        if (pick == 8) return std::string(uniform(0, 1) ? "min(" : "max(") + term(vars, depth + 1) + ", " + term(vars, depth + 1) + ")";
        return "(" + term(vars, depth + 1) + " + 0.5 * " + term(vars, depth + 1) + ")";
    }

    std::string expr(const std::vector<Var>& vars) {
        const int pick = uniform(0, 3);
        if (pick == 0) return term(vars, 0) + " - " + term(vars, 0);
        if (pick == 1) return "-" + term(vars, 0);
        return term(vars, 0);
    }

    std::string predicate(const std::vector<Var>& vars) {
        return "(" + expr(vars) + (uniform(0, 1) ? " >= " : " <= ") + expr(vars) + ")";
    }

    unsigned type_set(std::string& text) {
        const int pick = uniform(0, 9);
        if (pick <= 5) {
            const int k = uniform(0, kTypes - 1);
            text = kTypeNames[k];
            return 1u << k;
        }
        if (pick <= 7) {
            const int a = uniform(0, kTypes - 1);
            const int b = uniform(0, kTypes - 1);
            text = std::string(kTypeNames[a]) + " | " + kTypeNames[b];
            return (1u << a) | (1u << b);
        }
        if (pick == 8) {
            const int a = uniform(0, kTypes - 1);
            text = std::string("!") + kTypeNames[a];
            return 31u & ~(1u << a);
        }
        text = "any";
        return 31u;
    }

    std::string domain(const std::vector<Var>& vars, Var& bound) {
        std::string types;
        bound.types = type_set(types);
        std::string d = bound.name + " in " + types;
        const int within = uniform(0, 2);
        if (within > 0) {
            const std::string d1 = uniform(0, 2) == 0 ? number(0, 5) : "0";
            const std::string d2 = uniform(0, 5) == 0 ? "inf" : number(8, 30);
            d += " within [" + d1 + ", " + d2 + "]";  // d1 <= 5 < 8 <= d2
            const int centre = uniform(0, 2);
            if (centre == 0 || vars.empty()) {
                d += " of (" + number(0, 40) + ", " + number(0, 40) + ")";
            } else if (centre == 1) {
                d += " of " + choose(vars).name;
            }  // else: the current location
        }
        if (!vars.empty() && uniform(0, 3) == 0) d += " except " + choose(vars).name;
        return d;
    }

    std::string counting(int temporal, std::vector<Var>& vars) {
        static const char* const ops[] = {"forall", "exists", "count_sum", "count_avg", "atleast"};
        const int op = uniform(0, 4);
        std::string head = ops[op];
        if (op == 2 || op == 4) head += "(" + std::to_string(uniform(0, 4)) + ")";
        if (op == 3) head += "(" + choose(std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}) + ")";
        Var v{"v" + std::to_string(vars.size()), 0};
        const std::string d = domain(vars, v);
        vars.push_back(v);
        const std::string body = formula(temporal, vars);
        vars.pop_back();
        return "(" + head + " " + d + ": " + body + ")";
    }

    std::string aggregate(const std::vector<Var>& vars) {
        if (static_cast<int>(vars.size()) >= s_.max_binders + 1) return predicate(vars);
        static const char* const ops[] = {"min", "max", "sum", "avg"};
        Var v{"v" + std::to_string(vars.size()), 0};
        std::vector<Var> inner = vars;
        const std::string d = domain(vars, v);
        inner.push_back(v);
        const std::string y = expr(inner);
        const std::string c = expr(vars);
        return std::string("(") + ops[uniform(0, 3)] + " " + d + ": " + y + (uniform(0, 1) ? " >= " : " <= ") + c + ")";
    }

    std::mt19937& rng_;
    FormulaShape s_;
    int nodes_ = 0;
};

}  // namespace

std::string random_formula(std::mt19937& rng, const FormulaShape& shape) {
    Gen g(rng, shape);
    std::vector<Var> vars;
    return g.formula(0, vars);
}

}  // namespace fleet::monitor::testing
