#include "hal/loopback/fault_model.hpp"

namespace hal::loopback {

double FaultModel::uniform() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);  // splitmix64
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

FaultDecision FaultModel::draw(const CanFrame& f) {
    FaultDecision d;
    ++counts_.draws;
    if (uniform() < rates_.loss) {
        d.lost = true;
        ++counts_.lost;
        return d;
    }
    const std::uint8_t dlc = f.dlc > kCanMaxDlc ? kCanMaxDlc : f.dlc;
    if (dlc > 0 && uniform() < rates_.corrupt) {
        d.corrupt_bit = static_cast<int>(uniform() * 8.0 * dlc);
        ++counts_.corrupted;
    }
    if (uniform() < rates_.duplicate) {
        d.duplicate = true;
        ++counts_.duplicated;
    }
    if (rates_.delay > 0.0 && uniform() < rates_.delay) {
        d.delay_ns = 1 + static_cast<TimeNs>(uniform() * static_cast<double>(rates_.delay_max_ns));
        ++counts_.delayed;
    }
    if (rates_.reorder > 0.0 && uniform() < rates_.reorder) {
        d.reorder = true;
        ++counts_.reordered;
    }
    return d;
}

void FaultModel::apply(const FaultDecision& d, CanFrame& f) {
    if (d.corrupt_bit < 0) return;
    const auto bit = static_cast<unsigned>(d.corrupt_bit);
    f.data[bit / 8u] = static_cast<std::uint8_t>(f.data[bit / 8u] ^ (1u << (bit % 8u)));
}

}  // namespace hal::loopback
