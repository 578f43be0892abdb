// The engine's fast paths (README §2.8) against its general paths (Engine::set_fast_paths
// (false)) bit for bit: every final output, every online bound, every early verdict and every
// members() report after every sample, on random formulas and traces and on fixed formulas of
// the shapes the fast paths serve (static domains over one or several types, F/G under binders
// in anchored mode), in both modes. Built over the firmware's and the wide build's capacities.
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "generators.hpp"
#include "harness.hpp"
#include "monitor/spatial_ops.hpp"

using namespace fleet::monitor;
using namespace fleet::monitor::testing;

namespace {

bool same_bits(double a, double b) {
    const float fa = static_cast<float>(a), fb = static_cast<float>(b);
    return std::memcmp(&fa, &fb, sizeof fa) == 0;
}
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_same(const EngineRun& fast, const EngineRun& general, const std::string& what) {
    const char* w = what.c_str();
    CHECK_TEXT(fast.status == general.status, w);
    LONGS_EQUAL_TEXT(general.cells, fast.cells, w);
    LONGS_EQUAL_TEXT(0, fast.window_overflows, w);
    for (std::size_t f = 0; f < general.stream.size(); ++f) {
        LONGS_EQUAL_TEXT(general.stream[f].size(), fast.stream[f].size(), w);
        for (std::size_t j = 0; j < general.stream[f].size(); ++j)
            CHECK_TEXT(same_bits(general.stream[f][j], fast.stream[f][j]), (what + " output " + std::to_string(j)).c_str());
        LONGS_EQUAL_TEXT(general.bounds[f].size(), fast.bounds[f].size(), w);
        for (std::size_t i = 0; i < general.bounds[f].size(); ++i) {
            const BoundRecord& a = general.bounds[f][i];
            const BoundRecord& b = fast.bounds[f][i];
            CHECK_TEXT(a.after_samples == b.after_samples && a.time == b.time && same_bits(a.lo, b.lo) && same_bits(a.hi, b.hi),
                       (what + " bound after " + std::to_string(a.after_samples)).c_str());
        }
        LONGS_EQUAL_TEXT(general.members[f].size(), fast.members[f].size(), w);
        for (std::size_t i = 0; i < general.members[f].size(); ++i)
            CHECK_TEXT(same_bits(general.members[f][i], fast.members[f][i]), (what + " members " + std::to_string(i)).c_str());
        const FormulaReport& a = general.reports[f];
        const FormulaReport& b = fast.reports[f];
        CHECK_TEXT(a.verdict == b.verdict && a.decided_at == b.decided_at && a.rho0_final == b.rho0_final &&
                       same_bits(a.rho0, b.rho0) && a.undefined == b.undefined && a.final_count == b.final_count,
                   (what + " report").c_str());
    }
}

/// `text` compiled and run over `trace` with the fast paths and without, in `mode`: the same
/// outputs bit for bit (check_same); `label` names the run in a failure.
void check_fast_equals_general(const CompiledSpec& spec, const std::string& text, const Trace& trace, EvalMode mode,
                               const std::string& label) {
    const EngineRun fast = run_engine(spec, trace, mode, true);
    const EngineRun general = run_engine(spec, trace, mode, false);
    CHECK_TEXT(fast.status == EngineStatus::Ok, text.c_str());
    check_same(fast, general, label + (mode == EvalMode::Stream ? " stream\n" : " anchored\n") + text);
}

std::unique_ptr<CompiledSpec> compiled(const std::string& text) {
    auto spec = std::make_unique<CompiledSpec>();
    std::string err;
    CHECK_TEXT(compile(text, 1.0f, *spec, err), (err + "\n" + text).c_str());
    return spec;
}

// Counts large enough that a type's run spans several batches (8 on the firmware, 32 wide).
constexpr int kBig = kMaxPerType >= 64 ? 70 : 20;

}  // namespace

TEST_GROUP(FastPaths){};

TEST(FastPaths, EqualGeneralPathsBitForBit) {
    const char* const fixed[] = {
        "forall u in uav: F[0, 3] norm(u.x - u.cx, u.y - u.cy) <= 5",
        "forall b in ugv: F[1, 4] norm(b.x - b.tx, b.y - b.ty) <= 4 and b.x >= 10",
        "exists u in uav | ugv | target: G[0, 2] u.x - 0.5 * u.y >= 10",
        "G[0, 4] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r",
        "F[1, 3] exists b in ugv | signal: min o in obstacle | uav: dist(b, o) - o.x <= 4",
        "G[0, 3] forall s in signal: max a in uav | ugv: abs(a.x - s.x) >= 3 * s.sigma",
        "F[0, 5] sum a in uav: a.x - a.y >= 2",
        "G[0, 2] avg a in ugv | obstacle: min(a.x, a.y) <= 30",
        "count_avg(0.5) a in uav: F[0, 3] a.x >= 20",
        "atleast(3) u in uav | ugv: G[0, 2] exists v in signal: dist(u, v) <= 15",
        "forall u in uav: G[2, 4] F[0, 1] u.x >= 12",
        "forall u in uav: (F[0, 3] u.x >= 12) U[0, 2] (G[0, 1] u.y <= 30)",
        "forall u in uav: exists b in ugv: F[0, 2] dist(u, b) <= 20",
        "forall b in ugv: forall c in ugv except b: G[0, 3] dist(b, c) >= 1",
        "F[0, 3] forall s in signal: min a in uav within [0, 25] of s: dist(s, a) <= 3 * s.sigma",
        "not (forall u in uav: F[0, 2] u.x >= 30)",
        "G[0, 3] forall b in ugv: forall o in obstacle | signal within [0, 12] of b: dist(b, o) >= o.x - 20",
        "G[0, 2] forall b in ugv: exists c in ugv | uav within [2, 15] of b except b: dist(b, c) <= 10",
        "F[0, 2] forall s in signal: avg a in uav | ugv within [0, 20] of (30, 30): a.x - s.x >= 1",
        "G[0, 3] forall i in ugv: forall j in ugv except i: dist(i, j) >= 1",
        "F[0, 2] exists s in signal: sum a in uav | signal within [5, 30] of s except s: a.y >= 3",
        // (centre, member) pairs of scanned types in one pass (README §2.8): except, several
        // types, every aggregate, min/max counts, a fixed or an outer centre, NaN members.
        "G[0, 3] forall b in ugv: forall c in ugv within [0, 15] of b except b: dist(b, c) >= 2",
        "F[0, 2] forall s in signal: sum a in uav | obstacle within [0, 30] of s: dist(s, a) - a.x >= -40",
        "G[0, 2] count_avg(0.5) b in ugv: max o in obstacle within [1, 20] of b: o.r - dist(o, b) <= 2",
        "F[0, 2] exists b in ugv | target: exists o in obstacle | signal within [0, 25] of b: dist(b, o) <= 8 + 0.1 * b.y",
        "G[0, 2] forall b in ugv: avg o in obstacle within [0, 30] of (20, 20): dist(b, o) - b.x >= -50",
        "F[0, 2] forall u in uav: forall s in signal: min o in obstacle within [0, 30] of u: dist(s, o) >= 1",
        "G[0, 2] forall b in ugv: min o in obstacle within [0, 30] of b: dist(b, o) + inf - inf >= 1",
        "G[0, 2] atleast(2) b in ugv: exists o in obstacle within [0, 12] of b except b: dist(b, o) >= o.r",
        // A^min/A^max of dist(centre, member) alone (README §2.8): the squares' extremum, one- and
        // two-sided annuli, except, either operand order, no centre, an outer centre, a fixed
        // centre (not dist from the centre: the queue), empty domains.
        "F[0, 2] forall s in signal: min a in uav | ugv within [0, 20] of s: dist(a, s) <= 2 * s.sigma",
        "G[0, 2] forall b in ugv: max c in ugv | target within [3, 18] of b except b: dist(b, c) <= 12",
        "G[0, 2] forall b in ugv: min c in ugv | target within [4, 25] of b except b: dist(c, b) >= 5",
        "F[0, 2] forall b in ugv: max c in ugv | obstacle within [6, inf] of b except b: dist(c, b) <= 40",
        "F[0, 2] exists s in signal: min a in uav | obstacle: dist(s, a) >= 2",
        "F[0, 2] forall u in uav: forall s in signal: max o in obstacle | target within [0, 30] of u: dist(u, o) >= 1",
        "G[0, 2] forall s in signal: min a in uav within [0, 25] of (30, 30): dist(a, s) <= 9",
        "F[0, 2] forall s in signal: max a in uav | ugv within [0, 4] of s: dist(s, a) >= 1",
        "G[0, 2] forall b in ugv: min c in ugv | target within [0, 20] of b except b: dist(b, c) >= 1",
        "F[0, 2] forall s in signal: forall b in ugv: min c in ugv within [1, 30] of s except b: dist(s, c) <= 9",
        "F[0, 2] forall b in ugv: max s in signal within [45, inf] of b: dist(b, s) <= 60",
        // Every candidate a member of every centre (no distance condition, no except): member by
        // member over runs of centres (README §2.8), every aggregate, min/max counts, NaN.
        "G[0, 2] forall b in ugv | uav: sum o in obstacle | signal: dist(b, o) - o.x >= -30",
        "F[0, 2] exists b in ugv: max o in obstacle: o.x - dist(o, b) >= 3",
        "G[0, 2] forall s in signal | target: avg o in obstacle | target: o.x - 0.5 * dist(o, s) <= 20",
        "G[0, 2] atleast(2) b in uav: min o in obstacle | signal: dist(b, o) - b.y >= -25",
        "F[0, 2] exists b in ugv: exists o in obstacle | signal: dist(b, o) - o.x >= 4",
        "F[0, 2] forall b in ugv: exists o in obstacle: dist(b, o) + inf - inf >= 1",
        // The queue with what does not move between centres: except an enclosing variable.
        "G[0, 2] exists a in signal: forall b in ugv: min c in signal | obstacle within [0, 40] of b except a: dist(b, c) + c.x >= 1",
        // The nearest-distance pass likewise.
        "G[0, 2] exists a in target: forall b in ugv: min c in target | signal within [0, 40] of b except a: dist(b, c) >= 2",
    };
    const std::size_t nf = sizeof fixed / sizeof fixed[0];
    int runs = 0;
    for (std::uint32_t seed = 9101; seed <= 9300; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.samples = 10;
        ts.side_m = 60.0f;
        ts.max_count = {{kBig, kBig, 12, kBig, 9}};
        ts.allow_empty_types = seed % 5 == 0;
        const Trace trace = random_trace(rng, ts);
        FormulaShape fs;
        fs.max_binders = 2;
        fs.max_interval_ticks = 4;
        fs.temporal_heavy = seed % 3 == 0;
        std::string text;
        if (seed % 2 == 0) {
            text = "formula phi = " + std::string(fixed[(seed / 2) % nf]);
        } else {
            text = "formula phi = " + random_formula(rng, fs) + "\nformula psi = " + random_formula(rng, fs);
        }
        const auto spec = compiled(text);
        for (EvalMode mode : {EvalMode::Stream, EvalMode::Anchored}) {
            check_fast_equals_general(*spec, text, trace, mode, "seed " + std::to_string(seed));
            ++runs;
        }
    }
    LONGS_EQUAL(400, runs);  // 200 seeds x 2 modes
}

// The pair passes over more centres of one type than a block of annulus words (64) or a run of
// centres (kSpanBatch in wide builds): the same values as the general paths.
TEST(FastPaths, PairPassesOverManyCentresEqualGeneralPaths) {
    constexpr int kMany = kMaxPerType >= 300 ? 300 : static_cast<int>(kMaxPerType);
    const char* const formulas[] = {
        "G[0, 2] forall b in ugv: forall o in obstacle: dist(b, o) >= o.r",
        "G[0, 2] forall b in ugv | uav: avg o in obstacle | signal: dist(b, o) - o.x >= -30",
        "G[0, 2] forall b in ugv: forall o in obstacle within [0, 10] of b: dist(b, o) >= o.r",
        "F[0, 2] exists b in uav: max o in obstacle | signal within [2, 15] of b: o.x - dist(o, b) >= 3",
        "G[0, 2] exists a in signal: forall b in ugv: min c in signal | obstacle within [0, 40] of b except a: dist(b, c) + c.x >= 1",
        "G[0, 2] exists a in target: forall b in ugv: min c in target | signal within [0, 40] of b except a: dist(b, c) >= 2",
    };
    int runs = 0;
    for (std::uint32_t seed = 501; seed <= 530; ++seed) {
        std::mt19937 rng(seed);
        TraceShape ts;
        ts.samples = 4;
        ts.side_m = 60.0f;
        ts.max_count = {{kMany, kMany, 12, 9, 9}};
        ts.allow_empty_types = false;
        const Trace trace = random_trace(rng, ts);
        const std::string text = "formula phi = " + std::string(formulas[seed % 6]);
        check_fast_equals_general(*compiled(text), text, trace, EvalMode::Anchored, "seed " + std::to_string(seed));
        ++runs;
    }
    LONGS_EQUAL(30, runs);
}

// count_robustness's min and max (vector lanes in wide builds) against the sequential loop
// r = v < r ? v : r, bit for bit: ties of +0 and -0 in any order, infinities, NaN, every length.
TEST(FastPaths, ExtremumEqualsSequentialLoop) {
    std::mt19937 rng(4242);
    const float pool[] = {0.0f, -0.0f, 1.0f, -1.0f, 2.5f, -3.0f, kPosInf, kNegInf, 1e-38f, -7.0f};
    long checked = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const std::uint16_t n = static_cast<std::uint16_t>(rng() % 70);
        std::vector<Cell> v(n + 1u);
        for (std::uint16_t i = 0; i < n; ++i) {
            v[i].f = rng() % 4 == 0 ? std::uniform_real_distribution<float>(-5.0f, 5.0f)(rng) : pool[rng() % 10];
        }
        if (trial % 50 == 0 && n > 0) v[rng() % n].f = std::numeric_limits<float>::quiet_NaN();
        for (CountOp op : {CountOp::Min, CountOp::Max}) {
            float want = op == CountOp::Min ? kPosInf : kNegInf;
            bool nan = false;
            for (std::uint16_t i = 0; i < n; ++i) {
                const float x = v[i].f;
                nan = nan || x != x;
                want = op == CountOp::Min ? (x < want ? x : want) : (x > want ? x : want);
            }
            std::vector<Cell> copy = v;
            const float got = count_robustness(op, 0.0f, copy.data(), n);
            if (nan) {
                CHECK_TEXT(got != got, ("trial " + std::to_string(trial)).c_str());
            } else {
                CHECK_TEXT(same_bits(want, got), ("trial " + std::to_string(trial)).c_str());
            }
            ++checked;
        }
    }
    LONGS_EQUAL(40000, checked);
}
