#pragma once
// Sliding-window primitives of the temporal operators, over caller-provided cells.
//
// MonoDeque: running max (F, eq. sup) or min (G, inf) of a window that slides forward
// (Lemire's monotone wedge): values stay strictly monotone from front to back, each sample is
// pushed and popped at most once, O(1) amortised per sample, the window is never rescanned.
// The front is the extremum of everything pushed since the last drop_before().
//
// UntilWindow: the bounded until needs max over t' of min(rho2(t'), min rho1 on [t, t']),
// not a plain extremum. Its segment summary (M = min rho1, R = until value from the segment
// start) combines associatively, (M1,R1)+(M2,R2) = (min(M1,M2), max(R1, min(M1,R2))), so the
// window aggregate slides with the two-stacks method: O(1) amortised per sample, every
// element combined at most three times, no rescan of the window per output.
#include <cstdint>
#include <limits>

#include "monitor/cell.hpp"

namespace fleet::monitor {

constexpr float kPosInf = std::numeric_limits<float>::infinity();
constexpr float kNegInf = -std::numeric_limits<float>::infinity();

class MonoDeque {
public:
    static constexpr std::uint32_t cells(std::uint32_t capacity) { return 2u + 2u * capacity; }

    MonoDeque(Cell* c, std::uint32_t capacity, bool keep_max) : c_(c), cap_(capacity), max_(keep_max) {}
    void reset() {
        c_[0].u = 0;
        c_[1].u = 0;
    }
    bool empty() const { return c_[1].u == 0; }
    std::uint32_t size() const { return c_[1].u; }
    float front() const { return value(c_[0].u); }
    std::uint32_t front_tick() const { return tick(c_[0].u); }
    /// Pushes sample (tick, v); ticks strictly increase. A sample is not stored when the back
    /// entry (larger for max) sits at or after `last_start`, the start of the last window that
    /// will ever be asked for: that entry then dominates the sample in every remaining window.
    /// False when the capacity is exceeded (a planning error; the sample is dropped).
    bool push(std::uint32_t t, float v, std::uint32_t last_start) {
        std::uint32_t n = c_[1].u;
        while (n > 0 && dominated(value(slot(n - 1)), v)) --n;
        c_[1].u = n;
        if (n > 0 && tick(slot(n - 1)) >= last_start) return true;
        if (n >= cap_) return false;
        const std::uint32_t s = slot(n);
        c_[2 + 2 * s].u = t;
        c_[3 + 2 * s].f = v;
        c_[1].u = n + 1;
        return true;
    }
    /// Drops entries older than tick t (the window now starts at t).
    void drop_before(std::uint32_t t) {
        while (c_[1].u > 0 && tick(c_[0].u) < t) {
            c_[0].u = c_[0].u + 1 == cap_ ? 0 : c_[0].u + 1;
            --c_[1].u;
        }
    }

private:
    std::uint32_t slot(std::uint32_t i) const {
        const std::uint32_t s = c_[0].u + i;
        return s >= cap_ ? s - cap_ : s;
    }
    std::uint32_t tick(std::uint32_t s) const { return c_[2 + 2 * s].u; }
    float value(std::uint32_t s) const { return c_[3 + 2 * s].f; }
    bool dominated(float old_v, float new_v) const { return max_ ? old_v <= new_v : old_v >= new_v; }

    Cell* c_;
    std::uint32_t cap_;
    bool max_;
};

/// Until segment summary (see the file comment). Identity: (+inf, -inf).
struct UntilSummary {
    float m = kPosInf;  ///< min rho1 over the segment
    float r = kNegInf;  ///< max over t' in the segment of min(rho2(t'), min rho1 on [start, t'])
};

inline UntilSummary combine(const UntilSummary& a, const UntilSummary& b) {
    const float mb = a.m < b.r ? a.m : b.r;
    return UntilSummary{a.m < b.m ? a.m : b.m, a.r > mb ? a.r : mb};
}

inline UntilSummary element(float rho1, float rho2) { return UntilSummary{rho1, rho1 < rho2 ? rho1 : rho2}; }

class UntilWindow {
public:
    static constexpr std::uint32_t cells(std::uint32_t capacity) { return 5u + 4u * capacity; }

    UntilWindow(Cell* c, std::uint32_t capacity) : c_(c), cap_(capacity) {}
    void reset() {
        c_[0].u = 0;  // head
        c_[1].u = 0;  // size
        c_[2].u = 0;  // front part: the oldest front_count elements carry suffix summaries
        c_[3].f = kPosInf;  // summary of the back part
        c_[4].f = kNegInf;
    }
    bool empty() const { return c_[1].u == 0; }
    std::uint32_t size() const { return c_[1].u; }
    float oldest_rho1() const { return c_[entry(c_[0].u)].f; }

    bool push(float rho1, float rho2) {
        const std::uint32_t n = c_[1].u;
        if (n >= cap_) return false;
        const std::uint32_t e = entry(slot(n));
        c_[e].f = rho1;
        c_[e + 1].f = rho2;
        const UntilSummary back = combine(UntilSummary{c_[3].f, c_[4].f}, element(rho1, rho2));
        c_[3].f = back.m;
        c_[4].f = back.r;
        c_[1].u = n + 1;
        return true;
    }
    /// Summary of the whole window, oldest first.
    UntilSummary query() const {
        const UntilSummary back{c_[3].f, c_[4].f};
        if (c_[2].u == 0) return back;
        const std::uint32_t e = entry(c_[0].u);
        return combine(UntilSummary{c_[e + 2].f, c_[e + 3].f}, back);
    }
    void pop() {
        const std::uint32_t n = c_[1].u;
        if (n == 0) return;
        if (c_[2].u == 0) {
            // Flip: every element joins the front part, suffix summaries from the newest back.
            UntilSummary acc;
            for (std::uint32_t i = n; i-- > 0;) {
                const std::uint32_t e = entry(slot(i));
                acc = combine(element(c_[e].f, c_[e + 1].f), acc);
                c_[e + 2].f = acc.m;
                c_[e + 3].f = acc.r;
            }
            c_[2].u = n;
            c_[3].f = kPosInf;
            c_[4].f = kNegInf;
        }
        c_[0].u = c_[0].u + 1 == cap_ ? 0 : c_[0].u + 1;
        c_[1].u = n - 1;
        c_[2].u = c_[2].u - 1;
    }

private:
    std::uint32_t slot(std::uint32_t i) const {
        const std::uint32_t s = c_[0].u + i;
        return s >= cap_ ? s - cap_ : s;
    }
    static std::uint32_t entry(std::uint32_t s) { return 5u + 4u * s; }

    Cell* c_;
    std::uint32_t cap_;
};

}  // namespace fleet::monitor
