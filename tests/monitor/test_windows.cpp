// The building blocks against brute force: the monotone deque (sliding max/min, also with
// the anchored early-drop rule), the two-stacks until window, and the 2-d tree's annulus
// query (exactly the brute-force member set, boundary points included).
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "monitor/spatial_index.hpp"
#include "monitor/sliding_window.hpp"

using namespace fleet::monitor;

TEST_GROUP(MonitorWindows){};

// The engine's use of a deque for F[a, b] (max) or G[a, b] (min) over a stream.
TEST(MonitorWindows, MonotoneDequeIsTheSlidingExtremum) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> val(-10.0f, 10.0f);
    for (int round = 0; round < 400; ++round) {
        const std::uint32_t a = static_cast<std::uint32_t>(rng() % 6);
        const std::uint32_t b = a + static_cast<std::uint32_t>(rng() % 12);
        const bool keep_max = round % 2 == 0;
        const bool anchored = round % 3 == 0;
        const std::uint32_t need = anchored ? static_cast<std::uint32_t>(rng() % 4) : 0xFFFFFFFFu;
        const std::uint32_t width = b - a + 1;
        const std::uint32_t cap = anchored ? std::min(width, need + 2) : width;
        std::vector<Cell> cells(MonoDeque::cells(cap));
        MonoDeque dq(cells.data(), cap, keep_max);
        dq.reset();
        std::vector<float> x(60);
        for (float& v : x) v = (rng() % 4 == 0) ? std::round(val(rng)) : val(rng);  // ties too
        const std::uint32_t last_start = anchored ? need + a : 0xFFFFFFFFu;
        for (std::uint32_t s = 0; s < x.size(); ++s) {
            if (s >= a && (!anchored || s <= need + b)) CHECK(dq.push(s, x[s], last_start));
            if (s < b) continue;
            const std::uint32_t t = s - b;
            if (anchored && t > need) break;
            float want = keep_max ? -INFINITY : INFINITY;
            for (std::uint32_t i = t + a; i <= t + b; ++i) want = keep_max ? std::max(want, x[i]) : std::min(want, x[i]);
            DOUBLES_EQUAL(want, dq.front(), 0.0);
            dq.drop_before(t + 1 + a);
            CHECK(dq.size() <= cap);
        }
    }
}

TEST(MonitorWindows, UntilWindowAggregatesLikeBruteForce) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> val(-10.0f, 10.0f);
    for (int round = 0; round < 200; ++round) {
        const std::uint32_t cap = 1 + static_cast<std::uint32_t>(rng() % 9);
        std::vector<Cell> cells(UntilWindow::cells(cap));
        UntilWindow w(cells.data(), cap);
        w.reset();
        std::vector<std::pair<float, float>> window;  // oldest first
        for (int op = 0; op < 200; ++op) {
            if (window.size() < cap && (window.empty() || rng() % 3 != 0)) {
                const float r1 = val(rng);
                const float r2 = val(rng);
                CHECK(w.push(r1, r2));
                window.emplace_back(r1, r2);
            } else {
                w.pop();
                window.erase(window.begin());
            }
            // max over t' of min(r2(t'), min r1 on [start, t']); min r1 overall.
            float r = -INFINITY;
            float m = INFINITY;
            for (const auto& e : window) {
                m = std::min(m, e.first);
                r = std::max(r, std::min(e.second, m));
            }
            const UntilSummary got = w.query();
            DOUBLES_EQUAL(m, got.m, 0.0);
            DOUBLES_EQUAL(r, got.r, 0.0);
            LONGS_EQUAL(window.size(), w.size());
            if (!window.empty()) DOUBLES_EQUAL(window.front().first, w.oldest_rho1(), 0.0);
        }
    }
}

namespace {

// The index's members of the annulus d1 <= |x - c| <= d2 are exactly a brute-force scan's.
void check_annulus_query(const SpatialIndex& index, const Snapshot& snap, TypeMask types, const SlotLayout& layout,
                         float cx, float cy, float d1, float d2) {
    SlotMask got(layout.size());
    index.query(types, layout, cx, cy, d1, d2, got);
    SlotMask want(layout.size());
    for (SlotIndex s = 0; s < layout.size(); ++s) {
        const Location& l = snap.at(layout.at(s));
        if (in_annulus(l.x_m, l.y_m, cx, cy, d1 * d1, d2 * d2)) want.set(s);
    }
    LONGS_EQUAL(want.words, got.words);
    for (std::uint16_t w = 0; w < want.words; ++w) LONGS_EQUAL(want.word[w], got.word[w]);
}

}  // namespace

// The same population moved a little every round, one index kept: its trees are repaired in
// place (splits crossed by a few points fixed at their level, many crossers re-selected), never
// built afresh, and must answer every query as a fresh scan does. Grid moves make ties.
TEST(MonitorWindows, RepairedKdTreeEqualsBruteForce) {
    std::mt19937 rng(4);
    Snapshot snap;
    Population pop;
    for (auto& c : pop.count) c = static_cast<AgentIndex>(kMaxPerType);
    snap.reset(pop);
    SpatialIndex index;
    for (int round = 0; round < 400; ++round) {
        const float step = round % 50 == 0 ? 60.0f : (round % 7 == 0 ? 8.0f : 1.5f);
        const bool grid = round % 3 == 0;
        for (std::uint8_t k = 0; k < kTypeCount; ++k) {
            for (AgentIndex i = 0; i < pop.count[k]; ++i) {
                const LocRef ref{static_cast<LocType>(k), i};
                Location l = snap.at(ref);
                l.x_m += std::uniform_real_distribution<float>(-step, step)(rng);
                l.y_m += std::uniform_real_distribution<float>(-step, step)(rng);
                if (grid) {
                    l.x_m = std::round(l.x_m);
                    l.y_m = std::round(l.y_m);
                }
                snap.set(ref, l);
            }
        }
        index.build(snap);
        for (int q = 0; q < 10; ++q) {
            const TypeMask types = static_cast<TypeMask>(1 + rng() % kAllTypes);
            const SlotLayout layout(types, pop);
            const float cx = std::uniform_real_distribution<float>(-60, 60)(rng);
            const float cy = std::uniform_real_distribution<float>(-60, 60)(rng);
            const float d1 = q % 3 == 0 ? 0.0f : std::uniform_real_distribution<float>(0, 10)(rng);
            const float d2 = d1 + std::uniform_real_distribution<float>(0, 30)(rng);
            check_annulus_query(index, snap, types, layout, cx, cy, d1, d2);
        }
    }
}

TEST(MonitorWindows, KdTreeAnnulusEqualsBruteForce) {
    std::mt19937 rng(3);
    Snapshot snap;
    for (int round = 0; round < 300; ++round) {
        Population pop;
        for (auto& c : pop.count) c = static_cast<std::uint8_t>(rng() % (kMaxPerType + 1));
        snap.reset(pop);
        // Integer grid points part of the time: exact distances like 3-4-5 sit on the boundary.
        const bool grid = round % 2 == 0;
        for (std::uint8_t k = 0; k < kTypeCount; ++k) {
            for (std::uint8_t i = 0; i < pop.count[k]; ++i) {
                Location l;
                l.x_m = grid ? static_cast<float>(rng() % 21) : std::uniform_real_distribution<float>(-50, 150)(rng);
                l.y_m = grid ? static_cast<float>(rng() % 21) : std::uniform_real_distribution<float>(-50, 150)(rng);
                snap.set(LocRef{static_cast<LocType>(k), i}, l);
            }
        }
        SpatialIndex index;
        index.build(snap);
        for (int q = 0; q < 20; ++q) {
            const TypeMask types = static_cast<TypeMask>(1 + rng() % kAllTypes);
            const SlotLayout layout(types, pop);
            const float cx = grid ? static_cast<float>(rng() % 21) : std::uniform_real_distribution<float>(-20, 120)(rng);
            const float cy = grid ? static_cast<float>(rng() % 21) : std::uniform_real_distribution<float>(-20, 120)(rng);
            const float d1 = grid ? static_cast<float>(rng() % 4) : std::uniform_real_distribution<float>(0, 20)(rng);
            const float d2 = q % 5 == 0 ? INFINITY : d1 + (grid ? static_cast<float>(rng() % 8) : std::uniform_real_distribution<float>(0, 60)(rng));
            check_annulus_query(index, snap, types, layout, cx, cy, d1, d2);
        }
    }
}
