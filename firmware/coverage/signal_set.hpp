#pragma once
// The environmental signals a UAV knows so far (from its own sensing and from other
// UAVs' detections on the bus). Fixed capacity; a signal is identified by its scenario
// index. version() changes whenever the set does, so the density table is rebuilt
// only then (not every step). Stored in index order, independent of arrival order.
#include <cstdint>

namespace fleet::coverage {

struct Signal {
    std::uint8_t index = 0;  ///< scenario index (CAN field SignalIndex)
    float x_m = 0.0f;        ///< centre x^s
    float y_m = 0.0f;
    float sigma_m = 1.0f;    ///< standard deviation sigma (eq. 4)
};

enum class SignalAdd : std::uint8_t {
    Added,    ///< new index: stored, version() advanced
    Known,    ///< index already stored with the same values: nothing changed
    Updated,  ///< index already stored, values differ: replaced, version() advanced
    Invalid,  ///< non-finite centre, centre out of domain, or sigma <= 0: rejected, counted
    Full,     ///< capacity reached: rejected, counted
};

class SignalSet {
public:
    static constexpr std::uint8_t kCapacity = 16;

    /// O(count). Rejections are counted in rejected().
    SignalAdd add(const Signal& s);
    std::uint8_t count() const { return count_; }
    const Signal& operator[](std::uint8_t i) const { return signals_[i < kCapacity ? i : 0]; }
    /// True when a signal with this scenario index is stored.
    bool contains(std::uint8_t index) const;
    std::uint32_t version() const { return version_; }
    std::uint32_t rejected() const { return rejected_; }
    void clear();

private:
    Signal signals_[kCapacity] = {};
    std::uint8_t count_ = 0;
    std::uint32_t version_ = 0;
    std::uint32_t rejected_ = 0;
};

}  // namespace fleet::coverage
