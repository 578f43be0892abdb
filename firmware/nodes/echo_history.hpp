#pragma once
// The last kDepth values one sender delivered, each tagged with the tick it belongs to (the
// frame's 8-bit TickEcho). An Inbox keeps only the latest value, so a node that lost a SYNC
// and takes the missed tick's sample late would read the next tick's value instead; looking
// the tick up here gives it the value that belongs to that tick (docs/design.md §6). Fixed size.
#include <cstdint>

namespace fleet::nodes {

struct PlanePoint {
    float x_m = 0.0f;
    float y_m = 0.0f;
};

template <std::uint8_t kDepth>
class EchoHistory {
public:
    static_assert(kDepth >= 1u && kDepth <= 16u, "a short history: lookups are linear");

    /// Stores v for tick echo `echo`; a second value for the same echo replaces the first.
    void put(std::uint8_t echo, PlanePoint v) {
        for (std::uint8_t k = 0; k < count_; ++k) {
            if (echo_[k] == echo) {
                value_[k] = v;
                return;
            }
        }
        echo_[next_] = echo;
        value_[next_] = v;
        next_ = static_cast<std::uint8_t>((next_ + 1u) % kDepth);
        if (count_ < kDepth) ++count_;
    }
    /// The value of tick echo `echo`, or nullptr when it never came (or is older than kDepth).
    const PlanePoint* find(std::uint8_t echo) const {
        for (std::uint8_t k = 0; k < count_; ++k) {
            if (echo_[k] == echo) return &value_[k];
        }
        return nullptr;
    }

private:
    PlanePoint value_[kDepth] = {};
    std::uint8_t echo_[kDepth] = {};
    std::uint8_t next_ = 0;
    std::uint8_t count_ = 0;
};

}  // namespace fleet::nodes
