#include "coverage/signal_set.hpp"

#include "core/sorted_insert.hpp"
#include "coverage/lattice.hpp"

namespace fleet::coverage {

SignalAdd SignalSet::add(const Signal& s) {
    // sigma is bounded above too: beyond 1 km the Gaussian is flat over Q and its
    // normalisation 1/(2 pi sigma^2) would approach float underflow.
    const bool sigma_ok = s.sigma_m > 0.0f && s.sigma_m <= kMaxAbsPositionM;
    if (!position_in_domain(s.x_m, s.y_m) || !sigma_ok) {
        ++rejected_;
        return SignalAdd::Invalid;
    }
    for (std::uint8_t i = 0; i < count_; ++i) {
        if (signals_[i].index != s.index) continue;
        if (signals_[i].x_m == s.x_m && signals_[i].y_m == s.y_m && signals_[i].sigma_m == s.sigma_m) {
            return SignalAdd::Known;
        }
        signals_[i] = s;
        ++version_;
        return SignalAdd::Updated;
    }
    if (count_ == kCapacity) {
        ++rejected_;
        return SignalAdd::Full;
    }
    // Kept sorted by index: the density table then sums in the same order whatever the
    // order the signals were learnt in (bit-identical runs across transports, docs/design.md §6).
    signals_[core::open_sorted_slot(signals_, count_, s.index, [](const Signal& e) { return e.index; })] = s;
    ++count_;
    ++version_;
    return SignalAdd::Added;
}

bool SignalSet::contains(std::uint8_t index) const {
    for (std::uint8_t i = 0; i < count_; ++i) {
        if (signals_[i].index == index) return true;
    }
    return false;
}

void SignalSet::clear() {
    if (count_ != 0) ++version_;
    count_ = 0;
}

}  // namespace fleet::coverage
