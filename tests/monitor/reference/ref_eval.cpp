#include "ref_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace fleet::monitor::ref {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Loc {
    int type = 0;
    int index = 0;
};

// Variable name -> location, innermost last (the current location).
using Env = std::vector<std::pair<std::string, Loc>>;

class Evaluator {
public:
    explicit Evaluator(const testing::Trace& t) : tr_(t), n_(static_cast<long>(t.samples.size())) {}

    double rho(const Formula& f, long j, Env& env) const {
        switch (f.kind) {
            case Formula::True: return kInf;
            case Formula::False: return -kInf;
            case Formula::Ge: return value(*f.e1, j, env) - value(*f.e2, j, env);
            case Formula::Le: return value(*f.e2, j, env) - value(*f.e1, j, env);
            case Formula::Not: return -rho(*f.f1, j, env);
            case Formula::And: return std::min(rho(*f.f1, j, env), rho(*f.f2, j, env));
            case Formula::Or: return std::max(rho(*f.f1, j, env), rho(*f.f2, j, env));
            case Formula::Ev: {
                double r = -kInf;  // sup of nothing
                for (long jj = j + f.ka; jj <= j + f.kb && jj < n_; ++jj) r = std::max(r, rho(*f.f1, jj, env));
                return r;
            }
            case Formula::Alw: {
                double r = kInf;  // inf of nothing
                for (long jj = j + f.ka; jj <= j + f.kb && jj < n_; ++jj) r = std::min(r, rho(*f.f1, jj, env));
                return r;
            }
            case Formula::Until: {
                double r = -kInf;
                for (long jj = j + f.ka; jj <= j + f.kb && jj < n_; ++jj) {
                    double hold = kInf;
                    for (long u = j; u <= jj; ++u) hold = std::min(hold, rho(*f.f1, u, env));
                    r = std::max(r, std::min(rho(*f.f2, jj, env), hold));
                }
                return r;
            }
            case Formula::Count: return count(f, j, env);
            case Formula::Agg: return aggregate(f, j, env);
        }
        throw std::logic_error("formula kind");
    }

private:
    const testing::Loc4& at(Loc l, long j) const {
        return tr_.samples[static_cast<std::size_t>(j)].loc[static_cast<std::size_t>(l.type)][static_cast<std::size_t>(l.index)];
    }
    static Loc lookup(const Env& env, const std::string& name) {
        for (auto it = env.rbegin(); it != env.rend(); ++it)
            if (it->first == name) return it->second;
        throw std::runtime_error("unbound variable " + name);
    }

    double attribute(Loc l, const std::string& a, long j) const {
        const testing::Loc4& p = at(l, j);
        if (a == "x") return p.x;
        if (a == "y") return p.y;
        if ((a == "cx" && l.type == 0) || (a == "tx" && l.type == 1) || (a == "sigma" && l.type == 2) ||
            (a == "r" && l.type == 3))
            return p.a0;
        if ((a == "cy" && l.type == 0) || (a == "ty" && l.type == 1)) return p.a1;
        throw std::runtime_error("attribute " + a + " undefined for type " + std::to_string(l.type));
    }

    double value(const Expr& e, long j, const Env& env) const {
        switch (e.kind) {
            case Expr::Num: return e.value;
            case Expr::Attr: return attribute(lookup(env, e.var), e.attr, j);
            case Expr::Dist: {
                const testing::Loc4& a = at(lookup(env, e.var), j);
                const testing::Loc4& b = at(lookup(env, e.var2), j);
                return std::hypot(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y);
            }
            case Expr::Neg: return -value(*e.a, j, env);
            case Expr::Abs: return std::fabs(value(*e.a, j, env));
            case Expr::Add: return value(*e.a, j, env) + value(*e.b, j, env);
            case Expr::Sub: return value(*e.a, j, env) - value(*e.b, j, env);
            case Expr::Mul: return value(*e.a, j, env) * value(*e.b, j, env);
            case Expr::Min: return std::min(value(*e.a, j, env), value(*e.b, j, env));
            case Expr::Max: return std::max(value(*e.a, j, env), value(*e.b, j, env));
            case Expr::Norm: return std::hypot(value(*e.a, j, env), value(*e.b, j, env));
        }
        throw std::logic_error("expression kind");
    }

    // Z_D(j, env), README §1.4; membership by the documented single-precision rule.
    std::vector<Loc> domain(const Domain& d, long j, const Env& env) const {
        std::vector<Loc> z;
        float cx = 0.0f, cy = 0.0f;
        if (d.within) {
            if (d.centre_is_point) {
                cx = static_cast<float>(d.px);
                cy = static_cast<float>(d.py);
            } else {
                const Loc c = d.centre.empty() ? env.back().second : lookup(env, d.centre);
                cx = at(c, j).x;
                cy = at(c, j).y;
            }
        }
        const float d1 = static_cast<float>(d.d1);
        const float d2 = static_cast<float>(d.d2);
        for (int k = 0; k < testing::kTypes; ++k) {
            if (((d.types >> k) & 1u) == 0) continue;
            for (int i = 0; i < tr_.count[static_cast<std::size_t>(k)]; ++i) {
                const Loc l{k, i};
                if (!d.except.empty()) {
                    const Loc e = lookup(env, d.except);
                    if (e.type == k && e.index == i) continue;
                }
                if (d.within) {
                    const float dx = at(l, j).x - cx;
                    const float dy = at(l, j).y - cy;
                    const float s = dx * dx + dy * dy;
                    if (!(s >= d1 * d1 && s <= d2 * d2)) continue;
                }
                z.push_back(l);
            }
        }
        return z;
    }

    static double ceil_tolerant(double x) {
        const double nearest = std::floor(x + 0.5);
        return std::fabs(x - nearest) <= 1e-5 * std::max(1.0, std::fabs(x)) ? nearest : std::ceil(x);
    }
    // Gamma(k, R): k-th smallest, -inf below 1, +inf above |R|.
    static double gamma(double k, std::vector<double> r) {
        if (k < 1) return -kInf;
        if (k > static_cast<double>(r.size())) return kInf;
        std::sort(r.begin(), r.end());
        return r[static_cast<std::size_t>(k) - 1];
    }

    double count(const Formula& f, long j, Env& env) const {
        const std::vector<Loc> z = domain(f.dom, j, env);
        std::vector<double> r;
        for (const Loc& l : z) {
            env.emplace_back(f.var, l);
            r.push_back(rho(*f.f1, j, env));
            env.pop_back();
        }
        const double n = static_cast<double>(r.size());
        if (f.op == "forall") return r.empty() ? kInf : *std::min_element(r.begin(), r.end());
        if (f.op == "exists") return r.empty() ? -kInf : *std::max_element(r.begin(), r.end());
        if (f.op == "count_sum") return gamma(ceil_tolerant(f.param), r);
        if (f.op == "count_avg") return gamma(ceil_tolerant(f.param * n), r);
        if (f.op == "atleast") return gamma(n - ceil_tolerant(f.param) + 1, r);
        throw std::logic_error("count op " + f.op);
    }

    double aggregate(const Formula& f, long j, Env& env) const {
        const double c = value(*f.e2, j, env);  // outer environment
        const std::vector<Loc> z = domain(f.dom, j, env);
        std::vector<double> y;
        for (const Loc& l : z) {
            env.emplace_back(f.var, l);
            y.push_back(value(*f.e1, j, env));
            env.pop_back();
        }
        const double n = static_cast<double>(y.size());
        double sum = 0.0;
        for (double v : y) sum += v;
        if (f.op == "sum" || f.op == "avg") {
            if (y.empty()) return -kInf;  // undefined aggregate: violated (README §1.4)
            if (f.op == "sum") return (f.ge ? sum - c : c - sum) / n;
            return f.ge ? sum / n - c : c - sum / n;
        }
        double v = 0.0;
        if (f.op == "min") v = y.empty() ? kInf : *std::min_element(y.begin(), y.end());
        if (f.op == "max") v = y.empty() ? -kInf : *std::max_element(y.begin(), y.end());
        return f.ge ? v - c : c - v;
    }

    const testing::Trace& tr_;
    long n_;
};

}  // namespace

double robustness_at(const Formula& phi, const testing::Trace& trace, long j) {
    Env env;
    return Evaluator(trace).rho(phi, j, env);
}

std::vector<double> robustness(const Formula& phi, const testing::Trace& trace) {
    std::vector<double> out;
    const Evaluator ev(trace);
    for (long j = 0; j < static_cast<long>(trace.samples.size()); ++j) {
        Env env;
        out.push_back(ev.rho(phi, j, env));
    }
    return out;
}

}  // namespace fleet::monitor::ref
