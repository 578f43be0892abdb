#pragma once
// Seeded fault draws for one frame delivery: lost, one payload bit flipped (the E2E CRC must
// catch it), delivered twice, delayed, or held back behind the next frame (reordered). One
// definition and one random stream for both buses: the in-process LoopbackBus draws per
// receiving port, the vcan processes' FaultInjectingPort (sim_host/faults) per frame received.
// No allocation; the same seed gives the same decisions.
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace hal::loopback {

/// Rates in [0, 1] per delivery; all 0 = a perfect bus (no random draws at all).
struct FaultRates {
    double loss = 0.0;
    double corrupt = 0.0;
    double duplicate = 0.0;
    double delay = 0.0;            ///< share of deliveries held back by 1 ns .. delay_max_ns
    TimeNs delay_max_ns = 0;
    double reorder = 0.0;          ///< share of deliveries held until the next frame has passed
    std::uint64_t seed = 1;
};

/// What happens to one delivery.
struct FaultDecision {
    bool lost = false;
    int corrupt_bit = -1;  ///< payload bit flipped (0 .. 8 x dlc - 1), -1 none
    bool duplicate = false;
    TimeNs delay_ns = 0;
    bool reorder = false;
};

/// Decisions taken so far (each delivery counts once per kind it suffered).
struct FaultCounts {
    std::uint64_t draws = 0;  ///< deliveries a decision was drawn for
    std::uint64_t lost = 0;
    std::uint64_t corrupted = 0;
    std::uint64_t duplicated = 0;
    std::uint64_t delayed = 0;
    std::uint64_t reordered = 0;
};

class FaultModel {
public:
    explicit FaultModel(const FaultRates& rates) : rates_(rates), state_(rates.seed) {}

    /// True when any rate is above 0.
    bool active() const {
        return rates_.loss > 0.0 || rates_.corrupt > 0.0 || rates_.duplicate > 0.0 || rates_.delay > 0.0 ||
               rates_.reorder > 0.0;
    }
    /// Draws the decision for one delivery of f and counts it. Draw order (a lost delivery draws
    /// nothing more; delay and reorder draw only when their rate is above 0) keeps a bus with
    /// only loss, corruption and duplication on the stream it always had.
    FaultDecision draw(const CanFrame& f);
    /// Flips the decision's bit in f (nothing when it has none).
    static void apply(const FaultDecision& d, CanFrame& f);

    const FaultRates& rates() const { return rates_; }
    const FaultCounts& counts() const { return counts_; }

private:
    double uniform();  ///< [0, 1), splitmix64

    FaultRates rates_;
    std::uint64_t state_;
    FaultCounts counts_;
};

}  // namespace hal::loopback
