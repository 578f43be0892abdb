#pragma once
// Time-varying composite control barrier function of the obstacles (paper eq. 16-20).
// Per obstacle l, from the robustness of |x - x_o,l(t)| >= r_o,l + margin:
//     b_l(x, t) = |x - x_o,l(t)| - (r_o,l + margin)
//     grad b_l  = (x - x_o,l) / |x - x_o,l|,    db_l/dt = -grad b_l . v_o,l
// composed by log-sum-exp (eq. 19), a smooth under-approximation of min_l b_l:
//     b = -(1/eta) ln sum_l exp(-eta b_l),  grad b = sum_l w_l grad b_l,
//     db/dt = sum_l w_l db_l/dt,             w_l = exp(-eta b_l) / sum_k exp(-eta b_k)
// evaluated stably (shifted by min_l b_l). O(obstacles).
#include <cstdint>

namespace fleet::planner {

struct ObstacleState {
    float x_m = 0.0f;  ///< centre x_o(t) now
    float y_m = 0.0f;
    float radius_m = 0.0f;
    float vel_x_mps = 0.0f;
    float vel_y_mps = 0.0f;
};

struct BarrierValue {
    float b = 0.0f;          ///< composite b(x, t), m
    float grad_x = 0.0f;     ///< d b / d x
    float grad_y = 0.0f;
    float db_dt = 0.0f;      ///< partial d b / d t, m/s
    float min_b = 0.0f;      ///< min_l b_l (what phi3 sees, less the margin)
    std::uint8_t nearest = 0;  ///< obstacle with the smallest b_l
    bool valid = false;      ///< false with no obstacle: no barrier row
};

/// Composite barrier at (x_m, y_m) for `count` obstacles, each inflated by margin_m.
BarrierValue composite_barrier(float x_m, float y_m, const ObstacleState* obstacles, std::uint8_t count, float margin_m,
                               float eta);

}  // namespace fleet::planner
