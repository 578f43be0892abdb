#pragma once
// What a receiver's alive counters must count, seen from the fault injector: per 11-bit ID,
// the deliveries that never reached the receiver intact (lost, or corrupted so the E2E CRC
// rejects them) and whether an intact one came after them. A gap followed by an intact frame
// is "revealed": the receiver's alive counter sees it and counts it, one for one. A gap before
// the first intact frame on an ID (no counter to compare with) or after the last (nothing came
// to show it) cannot be seen by any receiver. Gaps of 15 or more frames in a row wrap the 4-bit
// counter and are counted apart. Fixed size, no allocation.
#include <cstdint>

#include "hal/can_frame.hpp"

namespace hal::loopback {

struct SequenceGapCounts {
    std::uint64_t revealed = 0;  ///< missing deliveries an intact frame on the same ID came after
    std::uint64_t head = 0;      ///< missing before the first intact frame on their ID
    std::uint64_t tail = 0;      ///< missing after the last intact frame on their ID (so far)
    std::uint64_t wrapped = 0;   ///< missing in runs of 15 or more (the 4-bit counter cannot tell)
};

class SequenceGaps {
public:
    /// One delivery of f to the receiver: intact, or missing (lost or corrupted). Extended
    /// frames carry no alive counter in this plan and are not tracked.
    void record(const CanFrame& f, bool intact) {
        if (f.extended) return;
        Entry& e = ids_[f.id & 0x7FFu];
        if (!intact) {
            if (e.seen) {
                ++e.pending;
            } else {
                ++counts_.head;
            }
            return;
        }
        if (e.pending >= kWrap) {
            counts_.wrapped += e.pending;
        } else {
            counts_.revealed += e.pending;
        }
        e.pending = 0;
        e.seen = true;
    }

    SequenceGapCounts counts() const {
        SequenceGapCounts c = counts_;
        for (const Entry& e : ids_) c.tail += e.pending;
        return c;
    }

private:
    static constexpr std::uint32_t kWrap = 15;  // kAliveCounterModulo - 1 missing in a row
    struct Entry {
        std::uint32_t pending = 0;
        bool seen = false;
    };
    Entry ids_[0x800] = {};
    SequenceGapCounts counts_;
};

}  // namespace hal::loopback
