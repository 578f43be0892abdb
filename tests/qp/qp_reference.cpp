// Double-precision QP reference: active-set enumeration and scaled KKT residuals
// (definitions in qp_reference.hpp).
#include "qp_reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fleet::test::qp_reference {

namespace {

std::size_t idx(int i, int j, int cols) { return static_cast<std::size_t>(i * cols + j); }

/// Solves L y = r in place (L lower triangular, n x n row-major).
void forward(const std::vector<double>& L, int n, double* r) {
    for (int i = 0; i < n; ++i) {
        double s = r[i];
        for (int k = 0; k < i; ++k) s -= L[idx(i, k, n)] * r[k];
        r[i] = s / L[idx(i, i, n)];
    }
}

/// Solves L' y = r in place.
void backward(const std::vector<double>& L, int n, double* r) {
    for (int i = n - 1; i >= 0; --i) {
        double s = r[i];
        for (int k = i + 1; k < n; ++k) s -= L[idx(k, i, n)] * r[k];
        r[i] = s / L[idx(i, i, n)];
    }
}

double row_dot(const Problem& p, int i, const double* u) {
    double s = 0.0;
    for (int j = 0; j < p.n; ++j) s += p.a(i, j) * u[j];
    return s;
}

double row_scale(const Problem& p, int i, const double* u) {
    double s = std::fabs(p.b[static_cast<std::size_t>(i)]);
    for (int j = 0; j < p.n; ++j) s += std::fabs(p.a(i, j) * u[j]);
    return 1.0 + s;
}

}  // namespace

Problem::Problem(int n_, int m_)
    : n(n_),
      m(m_),
      H(static_cast<std::size_t>(n_ * n_), 0.0),
      f(static_cast<std::size_t>(n_), 0.0),
      A(static_cast<std::size_t>(m_ * n_), 0.0),
      b(static_cast<std::size_t>(m_), 0.0) {}

bool cholesky(const std::vector<double>& H, int n, std::vector<double>& L) {
    L.assign(static_cast<std::size_t>(n * n), 0.0);
    double diag_max = 0.0;
    for (int i = 0; i < n; ++i) diag_max = std::max(diag_max, std::fabs(H[idx(i, i, n)]));
    for (int j = 0; j < n; ++j) {
        double d = H[idx(j, j, n)];
        for (int k = 0; k < j; ++k) d -= L[idx(j, k, n)] * L[idx(j, k, n)];
        if (!(d > 1e-14 * diag_max) || !std::isfinite(d)) return false;
        const double ljj = std::sqrt(d);
        L[idx(j, j, n)] = ljj;
        for (int i = j + 1; i < n; ++i) {
            double s = H[idx(i, j, n)];
            for (int k = 0; k < j; ++k) s -= L[idx(i, k, n)] * L[idx(j, k, n)];
            L[idx(i, j, n)] = s / ljj;
        }
    }
    return true;
}

std::uint64_t subsets_up_to(int m, int k) {
    std::uint64_t total = 0;
    std::uint64_t c = 1;  // C(m, s)
    for (int s = 0; s <= k && s <= m; ++s) {
        total += c;
        c = c * static_cast<std::uint64_t>(m - s) / static_cast<std::uint64_t>(s + 1);
    }
    return total;
}

Solution solve_by_enumeration(const Problem& p) {
    Solution best;
    const int n = p.n;
    const int m = p.m;
    std::vector<double> L;
    if (!cholesky(p.H, n, L)) {
        best.status = Status::NotConvex;
        return best;
    }
    best.status = Status::Infeasible;

    // W = L^-1 A' (column i = L^-1 a_i, stored as row i of Wt), c = L^-1 f.
    std::vector<double> Wt(static_cast<std::size_t>(m * n));
    for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) Wt[idx(i, j, n)] = p.a(i, j);
        forward(L, n, &Wt[idx(i, 0, n)]);
    }
    std::vector<double> c(p.f);
    forward(L, n, c.data());

    const int kmax = std::min(n, m);
    std::vector<int> S(static_cast<std::size_t>(kmax));
    std::vector<double> G, lam, u(static_cast<std::size_t>(n)), lambda_full(static_cast<std::size_t>(m));

    for (int k = 0; k <= kmax; ++k) {
        for (int i = 0; i < k; ++i) S[static_cast<std::size_t>(i)] = i;
        for (;;) {
            // Gram matrix G = W_S' W_S and its Cholesky factor (in place, lower); a pivot
            // below kRankTol^2 of the diagonal marks a dependent row.
            G.assign(static_cast<std::size_t>(k * k), 0.0);
            for (int r = 0; r < k; ++r) {
                for (int s = 0; s <= r; ++s) {
                    double g = 0.0;
                    const double* wr = &Wt[idx(S[static_cast<std::size_t>(r)], 0, n)];
                    const double* ws = &Wt[idx(S[static_cast<std::size_t>(s)], 0, n)];
                    for (int j = 0; j < n; ++j) g += wr[j] * ws[j];
                    G[idx(r, s, k)] = g;
                    G[idx(s, r, k)] = g;
                }
            }
            bool independent = true;
            for (int j = 0; j < k && independent; ++j) {
                const double gjj = G[idx(j, j, k)];
                double d = gjj;
                for (int q = 0; q < j; ++q) d -= G[idx(j, q, k)] * G[idx(j, q, k)];
                if (!(d > kRankTol * kRankTol * gjj)) {
                    independent = false;
                    break;
                }
                const double ljj = std::sqrt(d);
                G[idx(j, j, k)] = ljj;
                for (int i = j + 1; i < k; ++i) {
                    double s = G[idx(i, j, k)];
                    for (int q = 0; q < j; ++q) s -= G[idx(i, q, k)] * G[idx(j, q, k)];
                    G[idx(i, j, k)] = s / ljj;
                }
            }
            if (independent) {
                ++best.subsets_tried;
                // lambda_S = G^-1 (b_S + W_S' c)
                lam.assign(static_cast<std::size_t>(k), 0.0);
                for (int r = 0; r < k; ++r) {
                    const int row = S[static_cast<std::size_t>(r)];
                    double s = p.b[static_cast<std::size_t>(row)];
                    for (int j = 0; j < n; ++j) s += Wt[idx(row, j, n)] * c[static_cast<std::size_t>(j)];
                    lam[static_cast<std::size_t>(r)] = s;
                }
                // G now holds its Cholesky factor in the lower triangle.
                for (int i = 0; i < k; ++i) {
                    double s = lam[static_cast<std::size_t>(i)];
                    for (int q = 0; q < i; ++q) s -= G[idx(i, q, k)] * lam[static_cast<std::size_t>(q)];
                    lam[static_cast<std::size_t>(i)] = s / G[idx(i, i, k)];
                }
                for (int i = k - 1; i >= 0; --i) {
                    double s = lam[static_cast<std::size_t>(i)];
                    for (int q = i + 1; q < k; ++q) s -= G[idx(q, i, k)] * lam[static_cast<std::size_t>(q)];
                    lam[static_cast<std::size_t>(i)] = s / G[idx(i, i, k)];
                }
                double lam_max = 0.0;
                for (double v : lam) lam_max = std::max(lam_max, std::fabs(v));
                bool dual_ok = true;
                for (double v : lam) dual_ok = dual_ok && v >= -kDualTol * (1.0 + lam_max);
                if (dual_ok) {
                    // u = L^-T (W_S lambda_S - c)
                    for (int j = 0; j < n; ++j) {
                        double s = -c[static_cast<std::size_t>(j)];
                        for (int r = 0; r < k; ++r) {
                            s += Wt[idx(S[static_cast<std::size_t>(r)], j, n)] * lam[static_cast<std::size_t>(r)];
                        }
                        u[static_cast<std::size_t>(j)] = s;
                    }
                    backward(L, n, u.data());
                    bool primal_ok = true;
                    for (int i = 0; i < m && primal_ok; ++i) {
                        const double viol = p.b[static_cast<std::size_t>(i)] - row_dot(p, i, u.data());
                        primal_ok = viol <= kPrimalTol * row_scale(p, i, u.data());
                    }
                    if (primal_ok) {
                        const double J = objective(p, u.data());
                        std::uint32_t set = 0;
                        for (int r = 0; r < k; ++r) set |= 1u << S[static_cast<std::size_t>(r)];
                        const double kc = row_condition(p, set);
                        best.basis_cond = best.candidates == 0 ? kc : std::min(best.basis_cond, kc);
                        ++best.candidates;
                        if (best.status != Status::Optimal || J < best.objective) {
                            best.status = Status::Optimal;
                            best.objective = J;
                            best.u = u;
                            std::fill(lambda_full.begin(), lambda_full.end(), 0.0);
                            best.active_set = 0;
                            for (int r = 0; r < k; ++r) {
                                const int row = S[static_cast<std::size_t>(r)];
                                lambda_full[static_cast<std::size_t>(row)] =
                                    std::max(0.0, lam[static_cast<std::size_t>(r)]);
                                best.active_set |= 1u << row;
                            }
                            best.lambda = lambda_full;
                        }
                    }
                }
            }
            // next k-combination of 0..m-1 in lexicographic order
            int pos = k - 1;
            while (pos >= 0 && S[static_cast<std::size_t>(pos)] == m - k + pos) --pos;
            if (pos < 0) break;
            ++S[static_cast<std::size_t>(pos)];
            for (int i = pos + 1; i < k; ++i) S[static_cast<std::size_t>(i)] = S[static_cast<std::size_t>(i - 1)] + 1;
        }
    }
    return best;
}

double Residuals::max() const { return std::max(std::max(stationarity, primal), std::max(dual, complementarity)); }

Residuals kkt_residuals(const Problem& p, const double* u, const double* lambda) {
    Residuals r;
    double lam_max = 0.0;
    for (int i = 0; i < p.m; ++i) lam_max = std::max(lam_max, std::fabs(lambda[i]));
    double t_max = 0.0, res_max = 0.0;
    for (int j = 0; j < p.n; ++j) {
        double res = p.f[static_cast<std::size_t>(j)];
        double t = std::fabs(p.f[static_cast<std::size_t>(j)]);
        for (int k = 0; k < p.n; ++k) {
            res += p.h(j, k) * u[k];
            t += std::fabs(p.h(j, k) * u[k]);
        }
        for (int i = 0; i < p.m; ++i) {
            res -= p.a(i, j) * lambda[i];
            t += std::fabs(p.a(i, j) * lambda[i]);
        }
        t_max = std::max(t_max, t);
        res_max = std::max(res_max, std::fabs(res));
    }
    r.stationarity = res_max / (1.0 + t_max);
    for (int i = 0; i < p.m; ++i) {
        const double slack = row_dot(p, i, u) - p.b[static_cast<std::size_t>(i)];
        const double s = row_scale(p, i, u);
        r.primal = std::max(r.primal, std::max(0.0, -slack) / s);
        r.dual = std::max(r.dual, std::max(0.0, -lambda[i]) / (1.0 + lam_max));
        r.complementarity = std::max(r.complementarity, std::fabs(lambda[i]) * std::fabs(slack) / ((1.0 + lam_max) * s));
    }
    // NaN anywhere must not pass as a small residual.
    if (!std::isfinite(r.stationarity)) r.stationarity = std::numeric_limits<double>::infinity();
    if (!std::isfinite(r.primal)) r.primal = std::numeric_limits<double>::infinity();
    if (!std::isfinite(r.dual)) r.dual = std::numeric_limits<double>::infinity();
    if (!std::isfinite(r.complementarity)) r.complementarity = std::numeric_limits<double>::infinity();
    return r;
}

double objective(const Problem& p, const double* u) {
    double J = 0.0;
    for (int j = 0; j < p.n; ++j) {
        double hu = 0.0;
        for (int k = 0; k < p.n; ++k) hu += p.h(j, k) * u[k];
        J += 0.5 * u[j] * hu + p.f[static_cast<std::size_t>(j)] * u[j];
    }
    return J;
}

double objective_scale(const Problem& p, const double* u) {
    double s = 0.0;
    for (int j = 0; j < p.n; ++j) {
        for (int k = 0; k < p.n; ++k) s += 0.5 * std::fabs(u[j] * p.h(j, k) * u[k]);
        s += std::fabs(p.f[static_cast<std::size_t>(j)] * u[j]);
    }
    return 1.0 + s;
}

double max_violation(const Problem& p, const double* u) {
    double v = 0.0;
    for (int i = 0; i < p.m; ++i) v = std::max(v, p.b[static_cast<std::size_t>(i)] - row_dot(p, i, u));
    return v;
}

std::vector<double> unconstrained_minimiser(const Problem& p) {
    std::vector<double> L;
    std::vector<double> u(p.f.size());
    if (!cholesky(p.H, p.n, L)) return u;
    for (std::size_t j = 0; j < u.size(); ++j) u[j] = -p.f[j];
    forward(L, p.n, u.data());
    backward(L, p.n, u.data());
    return u;
}

double row_condition(const Problem& p, std::uint32_t set) {
    std::vector<int> rows;
    for (int i = 0; i < p.m; ++i)
        if ((set >> i) & 1u) rows.push_back(i);
    const int k = static_cast<int>(rows.size());
    if (k == 0) return 1.0;
    std::vector<double> G(static_cast<std::size_t>(k * k));
    std::vector<double> norm(static_cast<std::size_t>(k));
    for (int r = 0; r < k; ++r) {
        double s = 0.0;
        for (int j = 0; j < p.n; ++j) s += p.a(rows[static_cast<std::size_t>(r)], j) * p.a(rows[static_cast<std::size_t>(r)], j);
        norm[static_cast<std::size_t>(r)] = std::sqrt(s);
    }
    for (int r = 0; r < k; ++r)
        for (int q = 0; q < k; ++q) {
            double s = 0.0;
            for (int j = 0; j < p.n; ++j) s += p.a(rows[static_cast<std::size_t>(r)], j) * p.a(rows[static_cast<std::size_t>(q)], j);
            G[idx(r, q, k)] = s / (norm[static_cast<std::size_t>(r)] * norm[static_cast<std::size_t>(q)]);
        }
    double lo = 0.0, hi = 0.0;
    symmetric_eigen_range(G, k, lo, hi);
    return lo > 0.0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
}

void symmetric_eigen_range(const std::vector<double>& H, int n, double& lo, double& hi) {
    std::vector<double> a(H);
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) off += a[idx(i, j, n)] * a[idx(i, j, n)];
        if (off < 1e-30) break;
        for (int pi = 0; pi < n; ++pi) {
            for (int q = pi + 1; q < n; ++q) {
                const double apq = a[idx(pi, q, n)];
                if (std::fabs(apq) < 1e-300) continue;
                const double theta = (a[idx(q, q, n)] - a[idx(pi, pi, n)]) / (2.0 * apq);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double cs = 1.0 / std::sqrt(t * t + 1.0);
                const double sn = t * cs;
                for (int k = 0; k < n; ++k) {  // columns p, q
                    const double akp = a[idx(k, pi, n)], akq = a[idx(k, q, n)];
                    a[idx(k, pi, n)] = cs * akp - sn * akq;
                    a[idx(k, q, n)] = sn * akp + cs * akq;
                }
                for (int k = 0; k < n; ++k) {  // rows p, q
                    const double apk = a[idx(pi, k, n)], aqk = a[idx(q, k, n)];
                    a[idx(pi, k, n)] = cs * apk - sn * aqk;
                    a[idx(q, k, n)] = sn * apk + cs * aqk;
                }
            }
        }
    }
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (int i = 0; i < n; ++i) {
        lo = std::min(lo, a[idx(i, i, n)]);
        hi = std::max(hi, a[idx(i, i, n)]);
    }
}

std::string describe_vector(const double* v, int count) {
    std::string s = "[";
    char buf[40];
    for (int i = 0; i < count; ++i) {
        std::snprintf(buf, sizeof buf, i == 0 ? "%.9g" : ", %.9g", v[i]);
        s += buf;
    }
    return s + "]";
}

std::string describe(const Problem& p) {
    std::string s;
    char buf[64];
    std::snprintf(buf, sizeof buf, "n=%d m=%d", p.n, p.m);
    s += buf;
    s += "\n    H = [";
    for (int i = 0; i < p.n; ++i) s += (i ? "; " : "") + describe_vector(&p.H[idx(i, 0, p.n)], p.n);
    s += "]\n    f = " + describe_vector(p.f.data(), p.n);
    s += "\n    A = [";
    for (int i = 0; i < p.m; ++i) s += (i ? "; " : "") + describe_vector(&p.A[idx(i, 0, p.n)], p.n);
    s += "]\n    b = " + describe_vector(p.b.data(), p.m);
    return s;
}

}  // namespace fleet::test::qp_reference
