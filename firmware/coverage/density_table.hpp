#pragma once
// phi(q) of eq. (4) at every grid point, tabulated once per known-signal set. Each
// Gaussian is separable, phi(q) = sum_k a_k gx_k(qx) gy_k(qy), so a rebuild costs
// 2 N exp() per signal plus N^2 multiply-adds per signal (no N^2 exp()).
// Storage: N^2 floats (40 KB at the 1 m grid).
#include <cmath>

#include "coverage/grid.hpp"
#include "coverage/signal_set.hpp"

namespace fleet::coverage {

template <int N>
class DensityTable {
public:
    using GridT = Grid<N>;

    /// Recomputes the table for `signals`. O(S N^2). Returns false (table all zero) for an empty set.
    bool rebuild(const SignalSet& signals) {
        for (auto& row : phi_) {
            for (float& v : row) v = 0.0f;
        }
        version_ = signals.version();
        empty_ = signals.count() == 0;
        for (std::uint8_t k = 0; k < signals.count(); ++k) {
            const Signal& s = signals[k];
            const float inv_two_var = 1.0f / (2.0f * s.sigma_m * s.sigma_m);
            const float norm = inv_two_var / kPi;  // 1 / (2 pi sigma^2)
            for (int i = 0; i < N; ++i) {
                const float dx = GridT::centre_m(i) - s.x_m;
                const float dy = GridT::centre_m(i) - s.y_m;
                gx_[i] = std::exp(-dx * dx * inv_two_var);
                gy_[i] = norm * std::exp(-dy * dy * inv_two_var);
            }
            for (int r = 0; r < N; ++r) {
                const float gyr = gy_[r];
                float* row = phi_[r];
                for (int c = 0; c < N; ++c) row[c] += gyr * gx_[c];
            }
        }
        return !empty_;
    }

    const float* row(int r) const { return phi_[r]; }
    float at(int r, int c) const { return phi_[r][c]; }
    bool empty() const { return empty_; }
    /// SignalSet::version() the table was built from.
    std::uint32_t version() const { return version_; }
    static constexpr std::size_t kBytes = sizeof(float) * static_cast<std::size_t>(N) * static_cast<std::size_t>(N);

private:
    static constexpr float kPi = 3.14159265358979f;
    static constexpr std::size_t kN = static_cast<std::size_t>(N);
    float phi_[kN][kN] = {};
    float gx_[kN] = {};  // scratch of rebuild()
    float gy_[kN] = {};
    std::uint32_t version_ = 0xFFFFFFFFu;
    bool empty_ = true;
};

}  // namespace fleet::coverage
