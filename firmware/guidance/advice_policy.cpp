#include "guidance/advice_policy.hpp"

#include <cmath>

namespace fleet::guidance {

namespace {
bool positive(float v) { return std::isfinite(v) && v > 0.0f; }
}  // namespace

bool advice_params_valid(const AdviceParams& p) {
    return positive(p.warning_level_m) && positive(p.clear_level_m) && p.clear_level_m > p.warning_level_m &&
           positive(p.horizon_s) && p.trend_ticks >= 2 && p.trend_ticks <= AdviceParams::kMaxTrendTicks &&
           std::isfinite(p.margin_max_m) && p.margin_max_m >= 0.0f && positive(p.margin_rate_mps) &&
           std::isfinite(p.barrier_floor_m) && p.barrier_floor_m >= 0.0f && positive(p.gamma_scale) &&
           p.gamma_scale <= 1.0f && std::isfinite(p.base_margin_m) && p.base_margin_m >= 0.0f && positive(p.period_s);
}

void AdvicePolicy::set_weights(std::uint8_t n, float period_s) {
    weights_n_ = n;
    weights_period_s_ = period_s;
    float sum_t = 0.0f, sum_tt = 0.0f;
    for (std::uint8_t i = 0; i < n; ++i) {
        const float t = static_cast<float>(i) * period_s;
        sum_t += t;
        sum_tt += t * t;
    }
    const float nf = static_cast<float>(n);
    const float den = nf * sum_tt - sum_t * sum_t;
    for (std::uint8_t i = 0; i < n; ++i) {
        weight_[i] = den > 0.0f ? (nf * static_cast<float>(i) * period_s - sum_t) / den : 0.0f;
    }
}

void AdvicePolicy::reset() {
    filled_ = head_ = 0;
    last_ = Advice{};
}

Advice AdvicePolicy::step(float rho_m, const AdviceParams& p) {
    if (!std::isfinite(rho_m)) {  // no value this tick: forget the trend, keep what was asked
        filled_ = head_ = 0;
        return last_;
    }
    const std::uint8_t window = p.trend_ticks;
    if (window != window_) {  // another window length: the ring's order no longer holds
        filled_ = head_ = 0;
        window_ = window;
    }
    // Each sample is written twice, window apart: the last n samples, oldest first, are then
    // contiguous at [head + window - n, head + window) whatever head is.
    history_[head_] = rho_m;
    history_[head_ + window] = rho_m;
    head_ = static_cast<std::uint8_t>(head_ + 1u == window ? 0u : head_ + 1u);
    if (filled_ < window) ++filled_;

    // Least-squares slope over the filled samples, oldest first (time 0 .. n-1 ticks), as a
    // weighted sum: slope = sum_i w_i v_i with w_i = (n t_i - sum t) / (n sum t^2 - (sum t)^2).
    // The weights depend only on n and the period; they are computed when those change.
    float rate = 0.0f;
    if (filled_ >= 2) {
        const std::uint8_t n = filled_;
        if (n != weights_n_ || p.period_s != weights_period_s_) set_weights(n, p.period_s);
        const float* v = &history_[head_ + window - n];
        for (std::uint8_t i = 0; i < n; ++i) rate += weight_[i] * v[i];
    }

    Advice a;
    a.rho_m = rho_m;
    a.rate_mps = rate;
    a.time_to_zero_s = rate < 0.0f ? (rho_m > 0.0f ? rho_m / -rate : 0.0f) : -1.0f;
    const bool falling_soon = a.time_to_zero_s >= 0.0f && a.time_to_zero_s < p.horizon_s;
    const bool falling_very_soon = a.time_to_zero_s >= 0.0f && a.time_to_zero_s < 0.5f * p.horizon_s;
    // Where rho will be at the end of the horizon if the trend holds (for clearing).
    const float rho_ahead = rate < 0.0f ? rho_m + rate * p.horizon_s : rho_m;

    AdviceLevel level = last_.level;
    if (rho_m < 0.5f * p.warning_level_m || falling_very_soon) {
        level = AdviceLevel::Critical;
    } else if (rho_m < p.warning_level_m || falling_soon) {
        level = AdviceLevel::Warning;
    } else if (rho_m > p.clear_level_m && rho_ahead > p.warning_level_m) {
        level = AdviceLevel::Clear;
    } else if (level == AdviceLevel::Critical) {
        level = AdviceLevel::Warning;  // out of the critical band, not yet clear
    }
    a.level = level;
    // The gain is ramped too, over the time the margin takes to ramp fully: a step in gamma
    // tightens the CBF row at once, and the rate box then leaves only the slack to meet it.
    const float gamma_wanted = level == AdviceLevel::Critical ? p.gamma_scale : 1.0f;
    const float ramp_s = p.margin_max_m > 0.0f ? p.margin_max_m / p.margin_rate_mps : p.period_s;
    const float gamma_step = (1.0f - p.gamma_scale) * (ramp_s > p.period_s ? p.period_s / ramp_s : 1.0f);
    float g = last_.gamma_scale;
    if (g > gamma_wanted) g = g - gamma_step > gamma_wanted ? g - gamma_step : gamma_wanted;
    if (g < gamma_wanted) g = g + gamma_step < gamma_wanted ? g + gamma_step : gamma_wanted;
    a.gamma_scale = g;

    // Ramp towards the wanted margin. An increase never takes the barrier at the current state
    // (b = rho - base - margin_add) below the floor; a margin already granted is kept (cutting
    // it whenever b is small would let a UGV pressing on its barrier erode it to nothing).
    const float wanted = level == AdviceLevel::Clear ? 0.0f : p.margin_max_m;
    const float step = p.margin_rate_mps * p.period_s;
    const float before = last_.margin_add_m;
    float m = before;
    if (m < wanted) {
        m = m + step < wanted ? m + step : wanted;
        const float room = rho_m - p.base_margin_m - p.barrier_floor_m;
        if (m > room) m = room > before ? room : before;
    } else if (m > wanted) {
        m = m - step > wanted ? m - step : wanted;
    }
    a.margin_add_m = m;
    last_ = a;
    return a;
}

}  // namespace fleet::guidance
