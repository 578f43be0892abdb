// The coverage quadrature (firmware/coverage/) against the brute-force reference
// (coverage_reference.hpp), on seeded random configurations and on focused cases.
//
// Property test: kConfigs1m configurations per neighbour mode on the 1 m grid (N = 100)
// and kConfigs05m per mode on the 0.5 m grid (N = 200), 4000 in all.
// Each configuration: 1..32 UAVs, one of them (at random) the UAV under test. Positions
// mostly uniform in Q, some in [-10, 110]^2, and in half of the configurations special
// placements: coincident UAVs, positions on grid lines and centres, mirror images about
// grid lines and the diagonal, half-lattice positions, UAVs exactly r_c from another (or
// one lattice step nearer or farther). 1..5 signals with sigma in [3, 20] m and centres in
// Q; r_s in {50, 10, 25}, r_c in {20, 35}, beta = 1, lambda = 0.02 (one in ten in
// [0.005, 0.05]).
// Checked: membership at every grid point, point count, mass (1e-4 relative, 1e-30
// absolute), centroid (1e-3 m when the mass is above 1e-20), zero-mass flag, finite command,
// no allocation in step().
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "coverage/coverage_controller.hpp"
#include "coverage/lattice.hpp"
#include "coverage_reference.hpp"

// CppUTest last: its new/malloc macros must not reach the standard headers.
#include "CppUTest/TestHarness.h"

namespace {

using namespace fleet::coverage;
namespace ref = fleet::coverage::reference;

constexpr int kConfigs1m = 1000;   // per mode, N = 100
constexpr int kConfigs05m = 1000;  // per mode, N = 200

constexpr double kMassRelTol = 1e-4;
constexpr double kMassAbsTol = 1e-30;
constexpr double kCentroidTolM = 1e-3;
constexpr double kCentroidMinMass = 1e-20;
constexpr int kReportedFailures = 5;  // detailed reports kept per test

// ---------------------------------------------------------------------------------------
// Controllers live in static storage (about 170 KB at N = 200); emplace() rebuilds one in
// place for each configuration's parameters.

std::optional<CoverageController<100>> g_controller_1m;
std::optional<CoverageController<200>> g_controller_05m;

template <int N>
std::optional<CoverageController<N>>& controller_slot();
template <>
std::optional<CoverageController<100>>& controller_slot<100>() {
    return g_controller_1m;
}
template <>
std::optional<CoverageController<200>>& controller_slot<200>() {
    return g_controller_05m;
}

template <int N>
CoverageController<N>& fresh_controller(const CoverageParams& params) {
    return controller_slot<N>().emplace(params);
}

// ---------------------------------------------------------------------------------------
// Formatting.

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
    char buf[1024];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, args);
    va_end(args);
    return buf;
}

const char* mode_name(NeighbourMode mode) { return mode == NeighbourMode::Bus ? "Bus" : "Range"; }

// ---------------------------------------------------------------------------------------
// Random configurations.

struct Config {
    std::uint32_t seed = 0;
    int cells = 100;
    CoverageParams params;
    std::vector<Neighbour> fleet;  // every UAV, the one under test included
    std::size_t self = 0;          // index into fleet
    std::vector<Signal> signals;

    const Neighbour& me() const { return fleet[self]; }
    std::vector<Neighbour> others() const {
        std::vector<Neighbour> out;
        for (std::size_t i = 0; i < fleet.size(); ++i) {
            if (i != self) out.push_back(fleet[i]);
        }
        return out;
    }
};

std::string describe(const Config& cfg) {
    std::string s = format("seed=%u N=%d mode=%s r_s=%.9g r_c=%.9g beta=%.9g lambda=%.9g self=%zu (id %u at %.9g, %.9g)",
                           cfg.seed, cfg.cells, mode_name(cfg.params.mode),
                           static_cast<double>(cfg.params.sensing_radius_m),
                           static_cast<double>(cfg.params.comm_radius_m), static_cast<double>(cfg.params.beta),
                           static_cast<double>(cfg.params.lambda_per_m2), cfg.self, cfg.me().id,
                           static_cast<double>(cfg.me().x_m), static_cast<double>(cfg.me().y_m));
    s += format("\n  signals (x, y, sigma):");
    for (const Signal& sig : cfg.signals) {
        s += format(" (%.9g, %.9g, %.9g)", static_cast<double>(sig.x_m), static_cast<double>(sig.y_m),
                    static_cast<double>(sig.sigma_m));
    }
    s += format("\n  fleet (%zu, id:x,y):", cfg.fleet.size());
    for (const Neighbour& u : cfg.fleet) {
        s += format(" %u:%.9g,%.9g", u.id, static_cast<double>(u.x_m), static_cast<double>(u.y_m));
    }
    return s;
}

float uniform(std::mt19937& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
int uniform_int(std::mt19937& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool chance(std::mt19937& rng, double p) { return std::bernoulli_distribution(p)(rng); }

/// A position exactly on the lattice (k / 2048 m), so mirror images stay exact in float.
float lattice_exact(float v) {
    return static_cast<float>(ref::snap(v)) / static_cast<float>(ref::kLatticePerMetre);
}

enum Placement : int {
    kInQ,           // uniform in [0, 100]^2
    kAroundQ,       // uniform in [-10, 110]^2
    kHalfMetre,     // multiples of 0.5 m: grid lines and centres of the 1 m grid
    kQuarterMetre,  // multiples of 0.25 m: grid lines and centres of the 0.5 m grid
    kHalfLattice,   // odd multiples of 1/4096 m: exactly half-way between lattice points
    kCopy,          // the same point as an earlier UAV
    kMirrorX,       // an earlier UAV mirrored about a vertical line x = k/4 m
    kMirrorY,       // ... about a horizontal line
    kSwapXY,        // an earlier UAV mirrored about the diagonal y = x
    kCommEdge,      // r_c from an earlier UAV exactly, or one lattice step nearer or farther
    kPlacementCount
};

void place(std::mt19937& rng, int placement, float comm_radius_m, const std::vector<Neighbour>& earlier, float& x,
           float& y) {
    if (earlier.empty() && placement >= kCopy) placement = kInQ;
    const Neighbour* src = earlier.empty() ? nullptr : &earlier[static_cast<std::size_t>(
                                                           uniform_int(rng, 0, static_cast<int>(earlier.size()) - 1))];
    switch (placement) {
        case kInQ:
            x = uniform(rng, 0.0f, 100.0f);
            y = uniform(rng, 0.0f, 100.0f);
            return;
        case kAroundQ:
            x = uniform(rng, -10.0f, 110.0f);
            y = uniform(rng, -10.0f, 110.0f);
            return;
        case kHalfMetre:
            x = 0.5f * static_cast<float>(uniform_int(rng, 0, 200));
            y = 0.5f * static_cast<float>(uniform_int(rng, 0, 200));
            return;
        case kQuarterMetre:
            x = 0.25f * static_cast<float>(uniform_int(rng, -8, 408));
            y = 0.25f * static_cast<float>(uniform_int(rng, -8, 408));
            return;
        case kHalfLattice: {
            const int lo = -10 * 2048;
            const int hi = 110 * 2048 - 1;
            x = static_cast<float>(2 * uniform_int(rng, lo, hi) + 1) / 4096.0f;
            y = static_cast<float>(2 * uniform_int(rng, lo, hi) + 1) / 4096.0f;
            return;
        }
        case kCopy:
            x = src->x_m;
            y = src->y_m;
            return;
        case kMirrorX: {
            const float sx = lattice_exact(src->x_m);
            const float axis = 0.25f * std::round(4.0f * (sx + uniform(rng, -15.0f, 15.0f)));
            x = 2.0f * axis - sx;
            y = lattice_exact(src->y_m);
            return;
        }
        case kMirrorY: {
            const float sy = lattice_exact(src->y_m);
            const float axis = 0.25f * std::round(4.0f * (sy + uniform(rng, -15.0f, 15.0f)));
            x = lattice_exact(src->x_m);
            y = 2.0f * axis - sy;
            return;
        }
        case kSwapXY:
            x = src->y_m;
            y = src->x_m;
            return;
        case kCommEdge:
        default: {
            // Offsets of length r_c with lattice-exact components: (r_c, 0) and the 3-4-5
            // triangle (3/5 r_c, 4/5 r_c) (r_c is 20 or 35 m), in any of the eight directions.
            const float k = comm_radius_m / 5.0f;
            float dx = uniform_int(rng, 0, 1) == 0 ? comm_radius_m : 3.0f * k;
            float dy = dx == comm_radius_m ? 0.0f : 4.0f * k;
            if (chance(rng, 0.5)) std::swap(dx, dy);
            if (chance(rng, 0.5)) dx = -dx;
            if (chance(rng, 0.5)) dy = -dy;
            const float step = static_cast<float>(uniform_int(rng, -1, 1)) / 2048.0f;  // along x
            x = lattice_exact(src->x_m) + dx + (dx < 0.0f ? -step : step);
            y = lattice_exact(src->y_m) + dy;
            return;
        }
    }
}

Config make_config(std::uint32_t seed, int cells, NeighbourMode mode) {
    std::mt19937 rng(seed);
    Config cfg;
    cfg.seed = seed;
    cfg.cells = cells;
    cfg.params.mode = mode;
    static constexpr float kSensingRadii[] = {50.0f, 50.0f, 10.0f, 25.0f};  // the paper's 50 twice as often
    cfg.params.sensing_radius_m = kSensingRadii[uniform_int(rng, 0, 3)];
    cfg.params.comm_radius_m = chance(rng, 0.5) ? 20.0f : 35.0f;
    cfg.params.beta = 1.0f;
    cfg.params.lambda_per_m2 = chance(rng, 0.1) ? uniform(rng, 0.005f, 0.05f) : 0.02f;

    const int fleet_size = chance(rng, 0.06) ? 1 : uniform_int(rng, 2, 32);
    std::vector<int> ids(64);
    std::iota(ids.begin(), ids.end(), 0);
    std::shuffle(ids.begin(), ids.end(), rng);
    const bool special = chance(rng, 0.5);
    // Weights of kInQ .. kSwapXY in the special configurations.
    std::discrete_distribution<int> special_placement({3, 1, 2, 2, 1, 2, 1, 1, 1, 2});
    for (int i = 0; i < fleet_size; ++i) {
        const int placement = special ? special_placement(rng) : (chance(rng, 0.1) ? kAroundQ : kInQ);
        Neighbour u;
        u.id = static_cast<std::uint8_t>(ids[static_cast<std::size_t>(i)]);
        place(rng, placement, cfg.params.comm_radius_m, cfg.fleet, u.x_m, u.y_m);
        cfg.fleet.push_back(u);
    }
    cfg.self = static_cast<std::size_t>(uniform_int(rng, 0, fleet_size - 1));

    const int signal_count = uniform_int(rng, 1, 5);
    for (int k = 0; k < signal_count; ++k) {
        Signal s;
        s.index = static_cast<std::uint8_t>(k);
        s.x_m = uniform(rng, 0.0f, 100.0f);
        s.y_m = uniform(rng, 0.0f, 100.0f);
        s.sigma_m = uniform(rng, 3.0f, 20.0f);
        cfg.signals.push_back(s);
    }
    return cfg;
}

ref::ReferenceInput reference_input(const Config& cfg, const std::vector<Neighbour>& others) {
    ref::ReferenceInput in;
    in.cells_per_side = cfg.cells;
    in.params = cfg.params;
    in.self_id = cfg.me().id;
    in.x_m = cfg.me().x_m;
    in.y_m = cfg.me().y_m;
    in.others = others.data();
    in.other_count = others.size();
    in.signals = cfg.signals.data();
    in.signal_count = cfg.signals.size();
    return in;
}

// ---------------------------------------------------------------------------------------
// One configuration: firmware against reference. Returns "" when they agree, else what differs.

template <int N>
std::string compare_with_reference(const Config& cfg, ref::ReferenceCell& expected) {
    const std::vector<Neighbour> others = cfg.others();
    SignalSet signals;
    std::string why;
    for (const Signal& s : cfg.signals) {
        if (signals.add(s) != SignalAdd::Added) why += format("\n  SignalSet::add rejected signal %u", s.index);
    }
    CoverageController<N>& ctrl = fresh_controller<N>(cfg.params);
    ctrl.update_signals(signals);
    const fleet::test::AllocationWindow window;
    const CoverageOutput out = ctrl.step(cfg.me().id, cfg.me().x_m, cfg.me().y_m, others.data(), others.size());
    const std::uint64_t allocations = window.allocations();

    ref::reference_cell(reference_input(cfg, others), expected);
    const CellSpans<N>& cell = ctrl.cell();

    // 1. membership at every grid point
    std::uint32_t mismatches = 0;
    std::uint32_t firmware_points = 0;
    int first_r = -1;
    int first_c = -1;
    for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) {
            const bool got = cell.contains(r, c);
            firmware_points += got ? 1u : 0u;
            if (got != expected.contains(r, c)) {
                if (mismatches == 0) {
                    first_r = r;
                    first_c = c;
                }
                ++mismatches;
            }
        }
    }
    if (mismatches != 0) {
        why += format("\n  membership differs at %u grid points; first at r=%d c=%d (q = %.9g, %.9g m): firmware %s, "
                      "reference %s",
                      mismatches, first_r, first_c, ref::centre_m(N, first_c), ref::centre_m(N, first_r),
                      cell.contains(first_r, first_c) ? "in" : "out",
                      expected.contains(first_r, first_c) ? "in" : "out");
    }
    // 2. point count
    if (cell.points != expected.points || out.cell_points != expected.points || firmware_points != expected.points) {
        why += format("\n  points: firmware cell().points=%u out.cell_points=%u spans hold %u, reference %u",
                      cell.points, out.cell_points, firmware_points, expected.points);
    }
    // 3. mass
    const double mass = static_cast<double>(out.moments.mass);
    const double mass_err = std::fabs(mass - expected.mass);
    if (!(mass_err <= kMassRelTol * std::fabs(expected.mass) + kMassAbsTol)) {
        why += format("\n  mass: firmware %.9g, reference %.17g (relative error %.3g)", mass, expected.mass,
                      expected.mass != 0.0 ? mass_err / expected.mass : mass_err);
    }
    // 4. centroid
    if (expected.mass > kCentroidMinMass) {
        const double cx = static_cast<double>(out.moments.centroid_x_m);
        const double cy = static_cast<double>(out.moments.centroid_y_m);
        if (!(std::fabs(cx - expected.centroid_x_m) <= kCentroidTolM &&
              std::fabs(cy - expected.centroid_y_m) <= kCentroidTolM)) {
            why += format("\n  centroid: firmware (%.9g, %.9g), reference (%.12g, %.12g), error (%.3g, %.3g) m", cx, cy,
                          expected.centroid_x_m, expected.centroid_y_m, cx - expected.centroid_x_m,
                          cy - expected.centroid_y_m);
        }
    }
    // 5. command finite; an empty cell is flagged
    if (!std::isfinite(out.vel_x_mps) || !std::isfinite(out.vel_y_mps)) {
        why += format("\n  command not finite: (%g, %g)", static_cast<double>(out.vel_x_mps),
                      static_cast<double>(out.vel_y_mps));
    }
    if (expected.points == 0 && (out.flags & kFlagZeroMass) == 0) {
        why += format("\n  empty cell without kFlagZeroMass (flags 0x%04x)", out.flags);
    }
    // 6. step() does not allocate
    if (allocations != 0) why += format("\n  step() allocated %llu times", static_cast<unsigned long long>(allocations));
    return why;
}

/// Collects the outcome of many configurations into one failure report.
class FailureLog {
public:
    void record(const Config& cfg, const std::string& why) {
        ++checked_;
        if (why.empty()) return;
        if (failed_ < kReportedFailures) report_ += format("\n[%d] ", failed_ + 1) + describe(cfg) + why;
        ++failed_;
    }
    int failed() const { return failed_; }
    std::string summary(const char* what) const {
        return format("%s: %d of %d configurations differ from the reference (first %d below)", what, failed_,
                      checked_, kReportedFailures) +
               report_;
    }

private:
    int checked_ = 0;
    int failed_ = 0;
    std::string report_;
};

template <int N>
void run_property(NeighbourMode mode, std::uint32_t first_seed, int count) {
    FailureLog log;
    ref::ReferenceCell expected;
    for (int i = 0; i < count; ++i) {
        const Config cfg = make_config(first_seed + static_cast<std::uint32_t>(i), N, mode);
        log.record(cfg, compare_with_reference<N>(cfg, expected));
    }
    const std::string label = format("%s mode, N=%d, seeds %u..%u", mode_name(mode), N, first_seed,
                                     first_seed + static_cast<std::uint32_t>(count) - 1);
    CHECK_TEXT(log.failed() == 0, log.summary(label.c_str()).c_str());
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Property tests.

TEST_GROUP(CoverageReferenceProperty){};

TEST(CoverageReferenceProperty, BusModeGrid1m) { run_property<100>(NeighbourMode::Bus, 1000000u, kConfigs1m); }
TEST(CoverageReferenceProperty, RangeModeGrid1m) { run_property<100>(NeighbourMode::Range, 2000000u, kConfigs1m); }
TEST(CoverageReferenceProperty, BusModeGrid05m) { run_property<200>(NeighbourMode::Bus, 3000000u, kConfigs05m); }
TEST(CoverageReferenceProperty, RangeModeGrid05m) { run_property<200>(NeighbourMode::Range, 4000000u, kConfigs05m); }

// The generator really produces the cases the property is meant to cover.
TEST(CoverageReferenceProperty, GeneratorCoversTheSpecialCases) {
    int single = 0;
    int outside = 0;
    int coincident_with_self = 0;
    int configs_with_ties = 0;  // some grid point in the UAV's disk is equidistant from it and a neighbour
    int lambda_varied = 0;
    for (std::uint32_t seed = 1000000u; seed < 1000200u; ++seed) {
        const Config cfg = make_config(seed, 100, NeighbourMode::Bus);
        if (cfg.fleet.size() == 1) ++single;
        if (cfg.params.lambda_per_m2 != 0.02f) ++lambda_varied;
        bool any_outside = false;
        bool any_coincident = false;
        for (std::size_t i = 0; i < cfg.fleet.size(); ++i) {
            const Neighbour& u = cfg.fleet[i];
            any_outside |= u.x_m < 0.0f || u.x_m > 100.0f || u.y_m < 0.0f || u.y_m > 100.0f;
            any_coincident |= i != cfg.self && u.x_m == cfg.me().x_m && u.y_m == cfg.me().y_m;
        }
        outside += any_outside ? 1 : 0;
        coincident_with_self += any_coincident ? 1 : 0;
        const std::vector<Neighbour> others = cfg.others();
        const ref::ReferenceInput in = reference_input(cfg, others);
        const std::vector<ref::Site> nb = ref::reference_neighbours(in);
        const std::int64_t sx = ref::snap(in.x_m);
        const std::int64_t sy = ref::snap(in.y_m);
        const std::int64_t rs = ref::snap(cfg.params.sensing_radius_m);
        bool tie = false;
        for (int r = 0; r < 100 && !tie; ++r) {
            for (int c = 0; c < 100 && !tie; ++c) {
                const std::int64_t qx = ref::centre_lattice(100, c);
                const std::int64_t qy = ref::centre_lattice(100, r);
                const std::int64_t d = (qx - sx) * (qx - sx) + (qy - sy) * (qy - sy);
                if (d > rs * rs) continue;
                for (const ref::Site& j : nb) {
                    if ((qx - j.x) * (qx - j.x) + (qy - j.y) * (qy - j.y) == d) tie = true;
                }
            }
        }
        configs_with_ties += tie ? 1 : 0;
    }
    CHECK(single >= 3);
    CHECK(outside >= 20);
    CHECK(coincident_with_self >= 3);
    CHECK(configs_with_ties >= 20);
    CHECK(lambda_varied >= 5);

    int at_comm_radius = 0;  // Range mode: another UAV exactly r_c from the UAV under test
    for (std::uint32_t seed = 2000000u; seed < 2000200u; ++seed) {
        const Config cfg = make_config(seed, 100, NeighbourMode::Range);
        const std::int64_t rc = ref::snap(cfg.params.comm_radius_m);
        bool exact = false;
        for (std::size_t i = 0; i < cfg.fleet.size(); ++i) {
            const std::int64_t dx = ref::snap(cfg.fleet[i].x_m) - ref::snap(cfg.me().x_m);
            const std::int64_t dy = ref::snap(cfg.fleet[i].y_m) - ref::snap(cfg.me().y_m);
            exact |= i != cfg.self && dx * dx + dy * dy == rc * rc;
        }
        at_comm_radius += exact ? 1 : 0;
    }
    CHECK(at_comm_radius >= 3);
}

// ---------------------------------------------------------------------------------------
// Focused cases.

namespace {

/// The grid points whose centres lie within r of (x, y), computed in metres. Exact for the
/// dyadic positions used below.
template <int N>
std::uint32_t points_in_disk(double x, double y, double r) {
    std::uint32_t count = 0;
    for (int row = 0; row < N; ++row) {
        for (int col = 0; col < N; ++col) {
            const double dx = ref::centre_m(N, col) - x;
            const double dy = ref::centre_m(N, row) - y;
            if (dx * dx + dy * dy <= r * r) ++count;
        }
    }
    return count;
}

SignalSet one_signal(float x, float y, float sigma) {
    SignalSet set;
    Signal s;
    s.index = 0;
    s.x_m = x;
    s.y_m = y;
    s.sigma_m = sigma;
    set.add(s);
    return set;
}

template <int N>
void check_isolated(float x, float y, float rs) {
    CoverageParams params;
    params.sensing_radius_m = rs;
    CoverageController<N>& ctrl = fresh_controller<N>(params);
    ctrl.update_signals(one_signal(50.0f, 50.0f, 10.0f));
    const CoverageOutput out = ctrl.step(7, x, y, nullptr, 0);
    const double r2 = static_cast<double>(rs) * static_cast<double>(rs);
    std::uint32_t wrong = 0;
    for (int row = 0; row < N; ++row) {
        for (int col = 0; col < N; ++col) {
            const double dx = ref::centre_m(N, col) - static_cast<double>(x);
            const double dy = ref::centre_m(N, row) - static_cast<double>(y);
            if (ctrl.cell().contains(row, col) != (dx * dx + dy * dy <= r2)) ++wrong;
        }
    }
    const std::string where = format("N=%d UAV at (%g, %g), r_s=%g", N, static_cast<double>(x),
                                     static_cast<double>(y), static_cast<double>(rs));
    CHECK_TEXT(wrong == 0, format("%s: %u grid points differ from disk ∩ Q", where.c_str(), wrong).c_str());
    const std::uint32_t expected = points_in_disk<N>(x, y, rs);
    CHECK_TEXT(ctrl.cell().points == expected && out.cell_points == expected,
               format("%s: %u / %u points, expected %u", where.c_str(), ctrl.cell().points, out.cell_points, expected)
                   .c_str());
    CHECK_TEXT(out.moments.mass > 0.0f, where.c_str());
}

template <int N>
void check_coincident(NeighbourMode mode) {
    CoverageParams params;
    params.mode = mode;
    const Neighbour low{4, 37.5f, 62.25f};
    const Neighbour high{9, 37.5f, 62.25f};
    const Neighbour third{2, 45.0f, 50.0f};  // 14.4 m away: a neighbour in both modes
    const SignalSet signals = one_signal(40.0f, 60.0f, 8.0f);
    const std::string where = format("N=%d mode=%s", N, mode_name(mode));

    // The lower ID's cell is its cell with the twin absent: it gets every shared point.
    CoverageController<N>& ctrl = fresh_controller<N>(params);
    ctrl.update_signals(signals);
    const Neighbour third_only[] = {third};
    ctrl.step(low.id, low.x_m, low.y_m, third_only, 1);
    std::vector<std::uint8_t> without_twin(static_cast<std::size_t>(N) * N);
    for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) {
            without_twin[static_cast<std::size_t>(r) * N + static_cast<std::size_t>(c)] = ctrl.cell().contains(r, c);
        }
    }
    const std::uint32_t points_without_twin = ctrl.cell().points;
    const Neighbour heard_by_low[] = {high, third};
    const CoverageOutput low_out = ctrl.step(low.id, low.x_m, low.y_m, heard_by_low, 2);
    std::uint32_t differ = 0;
    for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) {
            differ += ctrl.cell().contains(r, c) !=
                              (without_twin[static_cast<std::size_t>(r) * N + static_cast<std::size_t>(c)] != 0)
                          ? 1u
                          : 0u;
        }
    }
    CHECK_TEXT(points_without_twin > 0, where.c_str());
    CHECK_TEXT(differ == 0 && low_out.cell_points == points_without_twin,
               format("%s: lower ID's cell changed by its twin at %u points (%u vs %u points)", where.c_str(), differ,
                      low_out.cell_points, points_without_twin)
                   .c_str());
    CHECK_TEXT(low_out.moments.mass > 0.0f, where.c_str());

    // The higher ID gets nothing: empty cell, zero mass, flagged, centroid at itself.
    const Neighbour heard_by_high[] = {low, third};
    const CoverageOutput high_out = ctrl.step(high.id, high.x_m, high.y_m, heard_by_high, 2);
    CHECK_TEXT(ctrl.cell().points == 0 && high_out.cell_points == 0,
               format("%s: higher ID holds %u points", where.c_str(), high_out.cell_points).c_str());
    CHECK_TEXT(high_out.moments.mass == 0.0f,
               format("%s: higher ID mass %g", where.c_str(), static_cast<double>(high_out.moments.mass)).c_str());
    CHECK_TEXT((high_out.flags & kFlagZeroMass) != 0,
               format("%s: flags 0x%04x lack kFlagZeroMass", where.c_str(), high_out.flags).c_str());
    CHECK_TEXT(high_out.moments.centroid_x_m == high.x_m && high_out.moments.centroid_y_m == high.y_m, where.c_str());
    CHECK_TEXT(std::isfinite(high_out.vel_x_mps) && std::isfinite(high_out.vel_y_mps), where.c_str());
}

/// Bus mode: a grid point is in exactly one cell when its nearest UAV (lowest ID among
/// equidistant ones) has it within r_s, and then in that UAV's cell; else in none.
template <int N>
std::string check_partition(std::uint32_t seed) {
    Config cfg = make_config(seed, N, NeighbourMode::Bus);
    CoverageController<N>& ctrl = fresh_controller<N>(cfg.params);
    SignalSet signals;
    for (const Signal& s : cfg.signals) signals.add(s);
    ctrl.update_signals(signals);

    const std::size_t grid_points = static_cast<std::size_t>(N) * N;
    std::vector<int> cells_holding(grid_points, 0);
    std::vector<int> holder(grid_points, -1);
    std::uint64_t sum_points = 0;
    for (std::size_t i = 0; i < cfg.fleet.size(); ++i) {
        cfg.self = i;
        const std::vector<Neighbour> others = cfg.others();
        ctrl.step(cfg.me().id, cfg.me().x_m, cfg.me().y_m, others.data(), others.size());
        sum_points += ctrl.cell().points;
        for (int r = 0; r < N; ++r) {
            for (int c = 0; c < N; ++c) {
                if (!ctrl.cell().contains(r, c)) continue;
                const std::size_t k = static_cast<std::size_t>(r) * N + static_cast<std::size_t>(c);
                ++cells_holding[k];
                holder[k] = cfg.fleet[i].id;
            }
        }
    }

    const std::int64_t rs = ref::snap(cfg.params.sensing_radius_m);
    std::uint64_t covered = 0;
    std::uint32_t wrong = 0;
    std::string first;
    for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) {
            const std::int64_t qx = ref::centre_lattice(N, c);
            const std::int64_t qy = ref::centre_lattice(N, r);
            std::int64_t best_d = -1;
            int best_id = -1;
            for (const Neighbour& u : cfg.fleet) {
                const std::int64_t dx = qx - ref::snap(u.x_m);
                const std::int64_t dy = qy - ref::snap(u.y_m);
                const std::int64_t d = dx * dx + dy * dy;
                if (best_d < 0 || d < best_d || (d == best_d && u.id < best_id)) {
                    best_d = d;
                    best_id = u.id;
                }
            }
            const bool is_covered = best_d <= rs * rs;
            covered += is_covered ? 1u : 0u;
            const std::size_t k = static_cast<std::size_t>(r) * N + static_cast<std::size_t>(c);
            const bool ok = is_covered ? (cells_holding[k] == 1 && holder[k] == best_id) : cells_holding[k] == 0;
            if (!ok) {
                if (wrong == 0) {
                    first = format("first at r=%d c=%d: in %d cells (last UAV %d), nearest UAV %d, %s", r, c,
                                   cells_holding[k], holder[k], best_id, is_covered ? "within r_s" : "beyond r_s");
                }
                ++wrong;
            }
        }
    }
    if (wrong == 0 && sum_points == covered) return "";
    return format("\n  %u grid points wrongly held; cells hold %llu points, %llu covered; ", wrong,
                  static_cast<unsigned long long>(sum_points), static_cast<unsigned long long>(covered)) +
           first;
}

}  // namespace

TEST_GROUP(CoverageFocused){};

TEST(CoverageFocused, IsolatedUavCellIsDiskIntersectQ) {
    check_isolated<100>(50.25f, 47.5f, 25.0f);  // disk inside Q
    check_isolated<100>(50.0f, 50.0f, 50.0f);   // the paper's r_s, touching Q's sides
    check_isolated<100>(5.125f, 93.75f, 50.0f);  // cut by two sides of Q
    check_isolated<100>(50.5f, 50.5f, 10.0f);   // centred on a grid centre
    check_isolated<200>(50.25f, 47.5f, 25.0f);
    check_isolated<200>(50.0f, 50.0f, 50.0f);
    check_isolated<200>(5.125f, 93.75f, 50.0f);
    check_isolated<200>(50.25f, 50.75f, 10.0f);
}

TEST(CoverageFocused, CoincidentUavsLowerIdTakesTheSharedPoints) {
    check_coincident<100>(NeighbourMode::Bus);
    check_coincident<100>(NeighbourMode::Range);
    check_coincident<200>(NeighbourMode::Bus);
    check_coincident<200>(NeighbourMode::Range);
}

TEST(CoverageFocused, BusCellsPartitionTheCoveredPoints) {
    FailureLog log;
    for (std::uint32_t seed = 5000000u; seed < 5000040u; ++seed) {
        log.record(make_config(seed, 100, NeighbourMode::Bus), check_partition<100>(seed));
    }
    for (std::uint32_t seed = 6000000u; seed < 6000020u; ++seed) {
        log.record(make_config(seed, 200, NeighbourMode::Bus), check_partition<200>(seed));
    }
    CHECK_TEXT(log.failed() == 0, log.summary("Bus-mode partition").c_str());
}

TEST(CoverageFocused, NoSignalsZeroMassCentroidAtUavCommandToZero) {
    CoverageParams params;
    CoverageController<100>& ctrl = fresh_controller<100>(params);
    const Neighbour heard[] = {{3, 70.0f, 20.0f}, {8, 10.0f, 80.0f}};
    const float x = 42.5f;
    const float y = 57.25f;

    SignalSet signals;
    ctrl.update_signals(signals);
    CoverageOutput out = ctrl.step(5, x, y, heard, 2);
    CHECK(out.moments.mass == 0.0f);
    CHECK(out.moments.centroid_x_m == x && out.moments.centroid_y_m == y);
    CHECK_TEXT((out.flags & (kFlagNoSignals | kFlagZeroMass)) != 0, format("flags 0x%04x", out.flags).c_str());
    DOUBLES_EQUAL(0.0, out.vel_x_mps, 1e-9);
    DOUBLES_EQUAL(0.0, out.vel_y_mps, 1e-9);

    // Moving towards a signal, then the signals are forgotten: the command decays to 0.
    signals.add(Signal{0, 55.0f, 45.0f, 10.0f});
    ctrl.update_signals(signals);
    for (int k = 0; k < 30; ++k) out = ctrl.step(5, x, y, heard, 2);
    CHECK(std::hypot(out.vel_x_mps, out.vel_y_mps) > 0.1f);
    signals.clear();
    ctrl.update_signals(signals);
    float speed = std::hypot(out.vel_x_mps, out.vel_y_mps);
    for (int k = 0; k < 30; ++k) {
        out = ctrl.step(5, x, y, heard, 2);
        const float now = std::hypot(out.vel_x_mps, out.vel_y_mps);
        CHECK_TEXT(now <= speed + 1e-6f, format("step %d: speed rose from %g to %g", k, static_cast<double>(speed),
                                                static_cast<double>(now))
                                             .c_str());
        CHECK(out.moments.mass == 0.0f);
        CHECK(out.moments.centroid_x_m == x && out.moments.centroid_y_m == y);
        speed = now;
    }
    DOUBLES_EQUAL(0.0, out.vel_x_mps, 1e-6);
    DOUBLES_EQUAL(0.0, out.vel_y_mps, 1e-6);
}

// Snapping is round-half-away-from-zero of the exact product x * 2048, including at the
// float just below half a lattice step (where x * 2048 + 0.5 rounds up in float).
TEST(CoverageFocused, LatticeSnapRoundsHalfAwayFromZero) {
    std::vector<float> values = {0.0f, 1.0f / 4096.0f, -1.0f / 4096.0f, 3.0f / 4096.0f, -3.0f / 4096.0f,
                                 std::nextafter(1.0f / 4096.0f, 0.0f), -std::nextafter(1.0f / 4096.0f, 0.0f),
                                 std::nextafter(1.0f / 4096.0f, 1.0f), 1000.0f, -1000.0f, 4095999.0f / 4096.0f};
    std::mt19937 rng(7u);
    for (int i = 0; i < 20000; ++i) values.push_back(uniform(rng, -1000.0f, 1000.0f));
    for (int i = 0; i < 2000; ++i) {
        const float half = static_cast<float>(2 * uniform_int(rng, -2048000, 2047999) + 1) / 4096.0f;
        values.push_back(half);
        values.push_back(std::nextafter(half, 0.0f));
        values.push_back(std::nextafter(half, half * 2.0f));
    }
    int wrong = 0;
    std::string first;
    for (const float v : values) {
        const LatticePoint p = to_lattice(v, -v);
        if (p.x != ref::snap(v) || p.y != ref::snap(-v)) {
            if (wrong == 0) {
                first = format("first: x=%.9g (x*2048=%.17g): to_lattice %lld, expected %lld", static_cast<double>(v),
                               static_cast<double>(v) * 2048.0, static_cast<long long>(p.x),
                               static_cast<long long>(ref::snap(v)));
            }
            ++wrong;
        }
    }
    CHECK_TEXT(wrong == 0, format("%d values snapped wrongly; %s", wrong, first.c_str()).c_str());
}

// The same edge seen through the cell: UAV 5 at x = the float below 1/4096 m snaps to
// lattice 0, UAV 3 one cell to the right, so column 0 is an exact tie and goes to UAV 3:
// UAV 5's cell is empty. (Snapped to lattice 1 instead, UAV 5 would hold column 0.)
TEST(CoverageFocused, CellAtTheHalfLatticeEdge) {
    const float x_edge = std::nextafter(1.0f / 4096.0f, 0.0f);
    std::uint32_t points_1m = 0;
    std::uint32_t points_05m = 0;
    {
        CoverageController<100>& ctrl = fresh_controller<100>(CoverageParams{});
        ctrl.update_signals(one_signal(50.0f, 50.0f, 10.0f));
        const Neighbour heard[] = {{3, 1.0f, 50.0f}};
        points_1m = ctrl.step(5, x_edge, 50.0f, heard, 1).cell_points;
    }
    {
        CoverageController<200>& ctrl = fresh_controller<200>(CoverageParams{});
        ctrl.update_signals(one_signal(50.0f, 50.0f, 10.0f));
        const Neighbour heard[] = {{3, 0.5f, 50.0f}};
        points_05m = ctrl.step(5, x_edge, 50.0f, heard, 1).cell_points;
    }
    CHECK_TEXT(points_1m == 0 && points_05m == 0,
               format("UAV 5 at x=%.9g holds %u points (N=100) and %u points (N=200), expected 0 and 0",
                      static_cast<double>(x_edge), points_1m, points_05m)
                   .c_str());
}
