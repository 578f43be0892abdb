#pragma once
// Robustness-driven advice for one UGV (paper §4.2, Table 2: "the proactive strategy
// adjustment"; the monitor "detects early warnings of low robustness"). Input per planning
// tick: the UGV's robustness rho in the advice formula (phi3's body for this UGV: its clearance
// min_o |x^b - x^o| - r_o, from the SaSTL engine). Output: the extra barrier margin and the
// class-K gain scale the UGV's CBF is to use.
//
//   trend     least-squares slope of rho over the last trend_ticks samples (noise-robust rate)
//   warning   rho < warning_level, or rho predicted to reach 0 within horizon_s (rate < 0)
//   critical  rho < warning_level / 2, or predicted to reach 0 within horizon_s / 2; the gain
//             scale moves towards gamma_scale over the margin's full ramp time (a step in
//             gamma tightens the CBF row at once, and only slack could meet it)
//   clear     only when rho > clear_level and not predicted to fall to warning within the
//             horizon (hysteresis: warning_level < clear_level)
// The margin moves towards margin_max (advised) or 0 (clear) at margin_rate; an increase never
// goes above rho - base_margin - barrier_floor, so the UGV's barrier b = rho - (base + advice)
// stays >= barrier_floor at the current state when the margin grows and the added margin does
// not force slack (the paper's monitored slack falls). O(trend_ticks) multiply-adds per step, no
// allocation.
#include <cstdint>

namespace fleet::guidance {

struct AdviceParams {
    static constexpr std::uint8_t kMaxTrendTicks = 16;
    float warning_level_m = 0.5f;
    float clear_level_m = 1.0f;
    float horizon_s = 3.0f;
    std::uint8_t trend_ticks = 10;
    float margin_max_m = 0.4f;
    float margin_rate_mps = 0.25f;
    float barrier_floor_m = 0.02f;
    float gamma_scale = 0.5f;     ///< applied while critical
    float base_margin_m = 0.02f;  ///< the margin the UGV's barrier already has (its slack intrusion bound)
    float period_s = 0.1f;
};

/// True when every parameter is finite and in its domain (trend_ticks in [2, kMaxTrendTicks]).
bool advice_params_valid(const AdviceParams& p);

enum class AdviceLevel : std::uint8_t { Clear = 0, Warning = 1, Critical = 2 };

struct Advice {
    AdviceLevel level = AdviceLevel::Clear;
    float margin_add_m = 0.0f;
    float gamma_scale = 1.0f;
    float rho_m = 0.0f;
    float rate_mps = 0.0f;         ///< trend of rho (0 until two samples)
    float time_to_zero_s = -1.0f;  ///< predicted time until rho = 0; < 0: not falling
};

class AdvicePolicy {
public:
    /// One sample of rho (finite). A non-finite rho resets the trend and holds the advice.
    Advice step(float rho_m, const AdviceParams& p);
    void reset();
    const Advice& last() const { return last_; }

private:
    void set_weights(std::uint8_t n, float period_s);

    float history_[2 * AdviceParams::kMaxTrendTicks] = {};  ///< each sample twice, window apart
    std::uint8_t filled_ = 0;
    std::uint8_t head_ = 0;
    std::uint8_t window_ = 0;  ///< trend_ticks the history was filled with
    // The slope's weights over t_i = i x period depend only on n and the period.
    std::uint8_t weights_n_ = 0;  ///< 0: not yet
    float weights_period_s_ = 0.0f;
    float weight_[AdviceParams::kMaxTrendTicks] = {};
    Advice last_;
};

}  // namespace fleet::guidance
