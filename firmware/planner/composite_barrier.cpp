#include "planner/composite_barrier.hpp"

#include <cmath>

namespace fleet::planner {

BarrierValue composite_barrier(float x_m, float y_m, const ObstacleState* obstacles, std::uint8_t count, float margin_m,
                               float eta) {
    BarrierValue out;
    if (count == 0) return out;
    constexpr std::uint8_t kMax = 32;
    float bl[kMax], gx[kMax], gy[kMax], dt[kMax];
    const std::uint8_t n = count < kMax ? count : kMax;
    for (std::uint8_t l = 0; l < n; ++l) {
        const ObstacleState& o = obstacles[l];
        const float dx = x_m - o.x_m, dy = y_m - o.y_m;
        const float dist = std::sqrt(dx * dx + dy * dy);
        // At the centre the direction is undefined: pick +x (any unit vector keeps the row finite).
        const float ux = dist > 1e-6f ? dx / dist : 1.0f, uy = dist > 1e-6f ? dy / dist : 0.0f;
        bl[l] = dist - (o.radius_m + margin_m);
        gx[l] = ux;
        gy[l] = uy;
        dt[l] = -(ux * o.vel_x_mps + uy * o.vel_y_mps);
        if (l == 0 || bl[l] < out.min_b) {
            out.min_b = bl[l];
            out.nearest = l;
        }
    }
    // Shifted log-sum-exp: every exponent <= 0, the nearest obstacle's is exactly 0.
    float sum = 0.0f, sgx = 0.0f, sgy = 0.0f, sdt = 0.0f;
    for (std::uint8_t l = 0; l < n; ++l) {
        const float w = std::exp(-eta * (bl[l] - out.min_b));
        sum += w;
        sgx += w * gx[l];
        sgy += w * gy[l];
        sdt += w * dt[l];
    }
    out.b = out.min_b - std::log(sum) / eta;
    out.grad_x = sgx / sum;
    out.grad_y = sgy / sum;
    out.db_dt = sdt / sum;
    out.valid = true;
    return out;
}

}  // namespace fleet::planner
