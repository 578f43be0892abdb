#pragma once
// Statically allocated statistics of a fixed-rate step (docs/design.md §6): count, min, max,
// mean and variance (Welford), deadline overruns and a log2 histogram of the step time.
// Times come from a CPU clock separate from simulated time (DWT on the target,
// CLOCK_MONOTONIC on the host, icount under QEMU). O(1) per record, no allocation.
#include <cstdint>

#include "hal/time.hpp"

namespace fleet::core {

class StepStats {
public:
    /// Bucket b counts steps with duration in [2^(b-1), 2^b) µs; bucket 0 is < 1 µs, the last is open-ended.
    static constexpr std::uint8_t kBuckets = 20;

    /// One step that ran from start_ns to end_ns and had to finish by deadline_ns.
    void record(hal::TimeNs start_ns, hal::TimeNs end_ns, hal::TimeNs deadline_ns) {
        const hal::TimeNs d = end_ns >= start_ns ? end_ns - start_ns : 0;
        last_ns_ = d;
        ++count_;
        if (count_ == 1 || d < min_ns_) min_ns_ = d;
        if (d > max_ns_) max_ns_ = d;
        const float x = static_cast<float>(d);
        const float delta = x - mean_ns_;
        mean_ns_ += delta / static_cast<float>(count_);
        m2_ += delta * (x - mean_ns_);
        if (end_ns > deadline_ns) ++overruns_;
        ++histogram_[bucket_of(d)];
    }

    std::uint32_t count() const { return count_; }
    hal::TimeNs last_ns() const { return last_ns_; }
    hal::TimeNs min_ns() const { return min_ns_; }
    hal::TimeNs max_ns() const { return max_ns_; }
    float mean_ns() const { return mean_ns_; }
    /// Sample variance (ns^2); 0 below two samples.
    float variance_ns2() const { return count_ > 1 ? m2_ / static_cast<float>(count_ - 1) : 0.0f; }
    std::uint32_t overruns() const { return overruns_; }
    std::uint32_t bucket(std::uint8_t b) const { return b < kBuckets ? histogram_[b] : 0; }

    static std::uint8_t bucket_of(hal::TimeNs duration_ns) {
        std::uint64_t us = duration_ns / hal::kNsPerUs;
        std::uint8_t b = 0;
        while (us != 0 && b + 1 < kBuckets) {
            us >>= 1;
            ++b;
        }
        return b;
    }

private:
    std::uint32_t count_ = 0;
    hal::TimeNs last_ns_ = 0;
    hal::TimeNs min_ns_ = 0;
    hal::TimeNs max_ns_ = 0;
    float mean_ns_ = 0.0f;
    float m2_ = 0.0f;
    std::uint32_t overruns_ = 0;
    std::uint32_t histogram_[kBuckets] = {};
};

/// Saturating narrowing for status-frame fields.
constexpr std::uint32_t saturate(std::uint64_t v, std::uint32_t max) {
    return v > max ? max : static_cast<std::uint32_t>(v);
}

}  // namespace fleet::core
