#pragma once
// Seeded random QP instances for the dense QP tests, and conversions between the solver's
// float problem (firmware/planner/qp/dense_qp.hpp, its data types only) and the double
// reference (qp_reference.hpp).
//
// make_instance<N, M>(seed): one instance from its own std::mt19937(seed):
//  - rows: 0 (one in ten) or uniform in 1..M; rows beyond `rows` hold finite garbage the
//    solver must ignore;
//  - H: kappa = 10^U(0, 4), largest eigenvalue s = 10^U(-1, 1.5); a random rotation of a
//    spectrum from s/kappa to s (60 %), that spectrum on the diagonal (20 %), or R'R + eps I
//    with eps chosen for a condition number near kappa (20 %); rounded to float exactly
//    symmetric;
//  - a random point x0 ~ U(-2, 2)^n and an interior direction d0; each row a Gaussian
//    direction (65 %), a scaled axis (15 %) or a copy of an earlier row scaled by 1, 2, 1/2
//    or 4 (20 %, exactly dependent); each row tight at x0 with probability p_tight ~
//    U(0.1, 0.7) (b = a'x0, normal turned towards d0 so the feasible set has an interior),
//    otherwise b = a'x0 - |a| U(0.05, 2);
//  - f: "constructed" (45 %) makes x0 the optimum with multipliers mu ~ s U(0.1, 2) on most
//    tight rows (f = -H x0 + sum mu_i a_i), "shifted" (45 %) puts the unconstrained optimum
//    at x0 + 2 * 10^U(-1, 1) * random unit direction;
//  - "infeasible" (10 %): a shifted instance with k = 2 or 3 of its rows replaced by an
//    exact Farkas system in small dyadic numbers (y >= 0, sum y_i a_i = 0,
//    sum y_i b_i = gap > 0), exactly representable in float, so no u satisfies them.
// The float problem is the instance; the reference works on its exact double image.
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "planner/qp/dense_qp.hpp"
#include "qp_reference.hpp"

namespace fleet::test::qp_instances {

namespace ref = fleet::test::qp_reference;
using fleet::planner::qp::QpProblem;
using fleet::planner::qp::QpSolution;

inline std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
inline std::string format(const char* fmt, ...) {
    char buf[2048];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, args);
    va_end(args);
    return buf;
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniform_int(std::mt19937& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
inline bool chance(std::mt19937& rng, double p) { return std::bernoulli_distribution(p)(rng); }
inline double gaussian(std::mt19937& rng) { return std::normal_distribution<double>(0.0, 1.0)(rng); }

enum class Kind { Constructed, Shifted, Infeasible };
inline const char* kind_name(Kind k) {
    switch (k) {
        case Kind::Constructed: return "constructed";
        case Kind::Shifted: return "shifted";
        case Kind::Infeasible: return "infeasible";
    }
    return "?";
}

/// The rows in use of a float problem as a double reference problem (exact conversion).
template <int N, int M>
ref::Problem to_reference(const QpProblem<N, M>& p) {
    const int rows = p.rows < 0 ? 0 : (p.rows > M ? M : p.rows);
    ref::Problem r(N, rows);
    for (int i = 0; i < N; ++i) {
        for (int j = 0; j < N; ++j) r.h(i, j) = static_cast<double>(p.H(i, j));
        r.f[static_cast<std::size_t>(i)] = static_cast<double>(p.f(i));
    }
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < N; ++j) r.a(i, j) = static_cast<double>(p.A(i, j));
        r.b[static_cast<std::size_t>(i)] = static_cast<double>(p.b(i));
    }
    return r;
}

template <int N, int M>
std::vector<double> u_of(const QpSolution<N, M>& s) {
    std::vector<double> u(N);
    for (int j = 0; j < N; ++j) u[static_cast<std::size_t>(j)] = static_cast<double>(s.u(j));
    return u;
}

/// The multipliers of the rows in use.
template <int N, int M>
std::vector<double> lambda_of(const QpSolution<N, M>& s, int rows) {
    std::vector<double> l(static_cast<std::size_t>(rows));
    for (int i = 0; i < rows; ++i) l[static_cast<std::size_t>(i)] = static_cast<double>(s.lambda(i));
    return l;
}

template <int N, int M>
std::string describe_solution(const QpSolution<N, M>& s) {
    std::vector<double> u = u_of(s);
    std::vector<double> l(static_cast<std::size_t>(M));
    for (int i = 0; i < M; ++i) l[static_cast<std::size_t>(i)] = static_cast<double>(s.lambda(i));
    return format("status=%s iterations=%u active_count=%u active_mask=0x%x u=",
                  fleet::planner::qp::qp_status_name(s.status), static_cast<unsigned>(s.iterations),
                  static_cast<unsigned>(s.active_count), static_cast<unsigned>(s.active_mask)) +
           ref::describe_vector(u.data(), N) + " lambda=" + ref::describe_vector(l.data(), M);
}

/// Random symmetric positive definite n x n matrix (double) with condition number near kappa
/// and largest eigenvalue near s; `shape` 0 rotated spectrum, 1 diagonal, 2 R'R + eps I.
inline std::vector<double> random_spd(std::mt19937& rng, int n, double kappa, double s, int shape) {
    std::vector<double> H(static_cast<std::size_t>(n * n), 0.0);
    auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
    if (shape == 2) {
        // R'R + eps I: eps = (largest eigenvalue of R'R) / kappa keeps cond <= about kappa + 1
        std::vector<double> R(static_cast<std::size_t>(n * n));
        for (double& v : R) v = gaussian(rng);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double v = 0.0;
                for (int k = 0; k < n; ++k) v += R[at(k, i)] * R[at(k, j)];
                H[at(i, j)] = v;
            }
        double lo = 0.0, hi = 0.0;
        ref::symmetric_eigen_range(H, n, lo, hi);
        const double eps = hi / kappa;
        const double scale = s / (hi + eps);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) H[at(i, j)] = scale * (H[at(i, j)] + (i == j ? eps : 0.0));
        return H;
    }
    std::vector<double> eig(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const double t = n == 1 ? (chance(rng, 0.5) ? 0.0 : 1.0) : (i == 0 ? 0.0 : i == n - 1 ? 1.0 : uniform(rng, 0, 1));
        eig[static_cast<std::size_t>(i)] = s * std::pow(kappa, -t);
    }
    if (shape == 1) {
        for (int i = 0; i < n; ++i) H[at(i, i)] = eig[static_cast<std::size_t>(i)];
        return H;
    }
    // random orthogonal Q by Gram-Schmidt on Gaussian columns, H = Q diag(eig) Q'
    std::vector<double> Q(static_cast<std::size_t>(n * n));
    for (int c = 0; c < n; ++c) {
        for (;;) {
            for (int r = 0; r < n; ++r) Q[at(r, c)] = gaussian(rng);
            for (int pass = 0; pass < 2; ++pass)
                for (int q = 0; q < c; ++q) {
                    double d = 0.0;
                    for (int r = 0; r < n; ++r) d += Q[at(r, c)] * Q[at(r, q)];
                    for (int r = 0; r < n; ++r) Q[at(r, c)] -= d * Q[at(r, q)];
                }
            double nn = 0.0;
            for (int r = 0; r < n; ++r) nn += Q[at(r, c)] * Q[at(r, c)];
            if (nn > 1e-6) {
                for (int r = 0; r < n; ++r) Q[at(r, c)] /= std::sqrt(nn);
                break;
            }
        }
    }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double v = 0.0;
            for (int k = 0; k < n; ++k) v += Q[at(i, k)] * eig[static_cast<std::size_t>(k)] * Q[at(j, k)];
            H[at(i, j)] = v;
        }
    return H;
}

template <int N, int M>
struct Instance {
    std::uint32_t seed = 0;
    Kind kind = Kind::Shifted;
    QpProblem<N, M> p;
    double cond = 1.0;  ///< condition number of the float H (double eigenvalues)
    int tight = 0;      ///< rows tight at x0 by construction
    std::vector<double> x0;

    std::string describe() const {
        return format("seed=%u N=%d M=%d rows=%d kind=%s cond(H)=%.3g tight=%d\n    ", seed, N, M, p.rows,
                      kind_name(kind), cond, tight) +
               ref::describe(to_reference(p));
    }
};

template <int N, int M>
Instance<N, M> make_instance(std::uint32_t seed) {
    Instance<N, M> inst;
    inst.seed = seed;
    std::mt19937 rng(seed);
    QpProblem<N, M>& p = inst.p;

    const double r = uniform(rng, 0, 1);
    inst.kind = r < 0.45 ? Kind::Constructed : r < 0.90 ? Kind::Shifted : Kind::Infeasible;
    p.rows = M == 0 ? 0 : (chance(rng, 0.1) ? 0 : uniform_int(rng, 1, M));
    const int k_farkas = (N == 1 || chance(rng, 0.5)) ? 2 : 3;
    if (inst.kind == Kind::Infeasible && p.rows < k_farkas) p.rows = k_farkas > M ? M : k_farkas;

    // H
    const double kappa = std::pow(10.0, uniform(rng, 0.0, 4.0));
    const double s = std::pow(10.0, uniform(rng, -1.0, 1.5));
    const double shape_r = uniform(rng, 0, 1);
    const int shape = shape_r < 0.6 ? 0 : shape_r < 0.8 ? 1 : 2;
    const std::vector<double> Hd = random_spd(rng, N, kappa, s, shape);
    for (int i = 0; i < N; ++i)
        for (int j = i; j < N; ++j) {
            const float v = static_cast<float>(Hd[static_cast<std::size_t>(i * N + j)]);
            p.H(i, j) = v;
            p.H(j, i) = v;
        }
    {
        ref::Problem rp = to_reference(p);
        double lo = 0.0, hi = 0.0;
        ref::symmetric_eigen_range(rp.H, N, lo, hi);
        inst.cond = hi / lo;
    }

    // x0, d0
    inst.x0.resize(N);
    std::vector<double> d0(N);
    double d0n = 0.0;
    for (int j = 0; j < N; ++j) {
        inst.x0[static_cast<std::size_t>(j)] = uniform(rng, -2.0, 2.0);
        d0[static_cast<std::size_t>(j)] = gaussian(rng);
        d0n += d0[static_cast<std::size_t>(j)] * d0[static_cast<std::size_t>(j)];
    }
    d0n = std::sqrt(d0n);
    for (double& v : d0) v /= d0n > 0 ? d0n : 1.0;

    // rows
    const double p_tight = uniform(rng, 0.1, 0.7);
    std::vector<bool> tight(static_cast<std::size_t>(M), false);
    for (int i = 0; i < p.rows; ++i) {
        const double t = uniform(rng, 0, 1);
        std::vector<double> a(N, 0.0);
        if (t < 0.2 && i > 0) {  // scaled copy of an earlier row: exactly dependent
            const int src = uniform_int(rng, 0, i - 1);
            const float scales[4] = {1.0f, 2.0f, 0.5f, 4.0f};
            const float sc = scales[uniform_int(rng, 0, 3)];
            for (int j = 0; j < N; ++j) p.A(i, j) = sc * p.A(src, j);
            p.b(i) = sc * p.b(src);
            tight[static_cast<std::size_t>(i)] = tight[static_cast<std::size_t>(src)];
            continue;
        }
        const double norm = std::pow(10.0, uniform(rng, -0.5, 0.5));
        if (t < 0.35) {
            a[static_cast<std::size_t>(uniform_int(rng, 0, N - 1))] = chance(rng, 0.5) ? norm : -norm;
        } else {
            double nn = 0.0;
            for (double& v : a) {
                v = gaussian(rng);
                nn += v * v;
            }
            for (double& v : a) v *= norm / std::sqrt(nn);
        }
        const bool is_tight = chance(rng, p_tight);
        if (is_tight) {  // normal towards d0: x0 + t d0 stays strictly feasible
            double ad = 0.0;
            for (int j = 0; j < N; ++j) ad += a[static_cast<std::size_t>(j)] * d0[static_cast<std::size_t>(j)];
            if (ad < 0) {
                for (double& v : a) v = -v;
                ad = -ad;
            }
            if (ad < 0.1 * norm) {
                for (int j = 0; j < N; ++j) a[static_cast<std::size_t>(j)] += 0.3 * norm * d0[static_cast<std::size_t>(j)];
            }
        }
        double ax = 0.0, an = 0.0;
        for (int j = 0; j < N; ++j) {
            p.A(i, j) = static_cast<float>(a[static_cast<std::size_t>(j)]);
            ax += static_cast<double>(p.A(i, j)) * inst.x0[static_cast<std::size_t>(j)];
            an += static_cast<double>(p.A(i, j)) * static_cast<double>(p.A(i, j));
        }
        tight[static_cast<std::size_t>(i)] = is_tight;
        p.b(i) = static_cast<float>(is_tight ? ax : ax - std::sqrt(an) * uniform(rng, 0.05, 2.0));
    }
    for (int i = 0; i < p.rows; ++i) inst.tight += tight[static_cast<std::size_t>(i)] ? 1 : 0;

    // f
    std::vector<double> f(N, 0.0);
    if (inst.kind == Kind::Constructed) {
        for (int j = 0; j < N; ++j) {
            double hx = 0.0;
            for (int k = 0; k < N; ++k) hx += static_cast<double>(p.H(j, k)) * inst.x0[static_cast<std::size_t>(k)];
            f[static_cast<std::size_t>(j)] = -hx;
        }
        for (int i = 0; i < p.rows; ++i) {
            if (!tight[static_cast<std::size_t>(i)] || !chance(rng, 0.8)) continue;
            const double mu = s * uniform(rng, 0.1, 2.0);
            for (int j = 0; j < N; ++j) f[static_cast<std::size_t>(j)] += mu * static_cast<double>(p.A(i, j));
        }
    } else {
        std::vector<double> dir(N);
        double nn = 0.0;
        for (double& v : dir) {
            v = gaussian(rng);
            nn += v * v;
        }
        const double len = 2.0 * std::pow(10.0, uniform(rng, -1.0, 1.0)) / std::sqrt(nn);
        for (int j = 0; j < N; ++j) {
            double hx = 0.0;
            for (int k = 0; k < N; ++k) {
                hx += static_cast<double>(p.H(j, k)) *
                      (inst.x0[static_cast<std::size_t>(k)] + len * dir[static_cast<std::size_t>(k)]);
            }
            f[static_cast<std::size_t>(j)] = -hx;
        }
    }
    for (int j = 0; j < N; ++j) p.f(j) = static_cast<float>(f[static_cast<std::size_t>(j)]);

    // Farkas rows: y_i in {1, 2} (y_k = 1), a_i = small dyadics, a_k = -sum y_i a_i,
    // b_k = gap - sum y_i b_i; everything exact in float.
    if (inst.kind == Kind::Infeasible) {
        std::vector<int> pos;
        while (static_cast<int>(pos.size()) < k_farkas) {
            const int c = uniform_int(rng, 0, p.rows - 1);
            bool dup = false;
            for (int q : pos) dup = dup || q == c;
            if (!dup) pos.push_back(c);
        }
        std::vector<float> sum_a(N, 0.0f);
        float sum_b = 0.0f;
        for (int q = 0; q + 1 < k_farkas; ++q) {
            const float y = static_cast<float>(uniform_int(rng, 1, 2));
            const int row = pos[static_cast<std::size_t>(q)];
            bool nonzero = false;
            while (!nonzero) {
                for (int j = 0; j < N; ++j) {
                    p.A(row, j) = static_cast<float>(uniform_int(rng, -8, 8)) * 0.25f;
                    nonzero = nonzero || p.A(row, j) != 0.0f;
                }
            }
            p.b(row) = static_cast<float>(uniform_int(rng, -16, 16)) * 0.25f;
            for (int j = 0; j < N; ++j) sum_a[static_cast<std::size_t>(j)] += y * p.A(row, j);
            sum_b += y * p.b(row);
            tight[static_cast<std::size_t>(row)] = false;
        }
        const int last = pos.back();
        const float gaps[4] = {0.25f, 0.5f, 1.0f, 2.0f};
        for (int j = 0; j < N; ++j) p.A(last, j) = -sum_a[static_cast<std::size_t>(j)];
        p.b(last) = gaps[uniform_int(rng, 0, 3)] - sum_b;
    }

    // garbage in the rows not in use
    for (int i = p.rows; i < M; ++i) {
        for (int j = 0; j < N; ++j) p.A(i, j) = static_cast<float>(uniform(rng, -10.0, 10.0));
        p.b(i) = static_cast<float>(uniform(rng, 0.0, 100.0));
    }
    return inst;
}

/// A UGV-shaped instance: H = diag(2, 2, 2 kappa), 3 obstacle CBF rows g_j'u_xy + delta >=
/// -gamma h_j, the velocity box, delta >= 0, and `vehicles` hard rows g_k'u_xy >= -gamma h_k.
/// `near` makes rows nearly dependent: the CBF rows' and the vehicle rows' g are copies of
/// the first CBF row's g turned by at most 1e-3 rad (scaled by 0.5 .. 2), which a large kappa
/// makes nearly parallel in the scaled space too. Rows: CBF 0..2, box 3..6 (+u_x, -u_x, +u_y,
/// -u_y), delta 7, vehicles from 8; M >= 8 + vehicles.
template <int M>
QpProblem<3, M> ugv_instance(std::mt19937& rng, int vehicles, bool near) {
    QpProblem<3, M> p;
    const float kappa = near ? 100.0f : static_cast<float>(std::pow(10.0, uniform(rng, 0.0, 3.0)));
    p.H.setZero();
    p.H(0, 0) = 2.0f;
    p.H(1, 1) = 2.0f;
    p.H(2, 2) = 2.0f * kappa;
    p.f << static_cast<float>(uniform(rng, -6.0, 6.0)), static_cast<float>(uniform(rng, -6.0, 6.0)), 0.0f;
    p.A.setZero();
    p.b.setZero();
    const double base = uniform(rng, 0.0, 6.283185307179586);
    auto dir = [&](int r, double ang) {
        const double len = uniform(rng, 0.5, 2.0);
        p.A(r, 0) = static_cast<float>(len * std::cos(ang));
        p.A(r, 1) = static_cast<float>(len * std::sin(ang));
    };
    int r = 0;
    for (int j = 0; j < 3; ++j, ++r) {
        dir(r, near ? base + uniform(rng, -1e-3, 1e-3) : uniform(rng, 0.0, 6.283185307179586));
        p.A(r, 2) = 1.0f;
        p.b(r) = static_cast<float>(-uniform(rng, -0.5, 2.0));
    }
    const float umax = static_cast<float>(uniform(rng, 0.5, 2.0));
    const float box[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int k = 0; k < 4; ++k, ++r) {
        p.A(r, 0) = box[k][0];
        p.A(r, 1) = box[k][1];
        p.b(r) = -umax;
    }
    p.A(r, 2) = 1.0f;
    p.b(r++) = 0.0f;
    for (int k = 0; k < vehicles; ++k, ++r) {
        dir(r, near ? base + uniform(rng, -1e-3, 1e-3) : uniform(rng, 0.0, 6.283185307179586));
        p.b(r) = static_cast<float>(-uniform(rng, 0.0, 2.0));
    }
    p.rows = r;
    return p;
}

}  // namespace fleet::test::qp_instances
