#pragma once
// End-to-end protection of one CAN frame (docs/design.md §5, AUTOSAR E2E profile-1 style):
// byte 0 = CRC-8 over the Data ID (the 11-bit CAN ID, low byte first) and data
// bytes 1..DLC-1; byte 1 bits 0..3 = alive counter. The Data ID in the CRC makes
// a frame sent under the wrong ID fail its check (masquerade detection).
#include <cstdint>

#include "core/crc8.hpp"

namespace fleet::core {

constexpr std::uint8_t kAliveCounterModulo = 16u;

/// CRC of a frame's protected content. Requires dlc >= 1.
constexpr std::uint8_t e2e_crc(std::uint32_t data_id, const std::uint8_t* data, std::uint8_t dlc) {
    const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                      static_cast<std::uint8_t>((data_id >> 8) & 0xFFu)};
    std::uint8_t reg = crc8_sae_j1850_update(kCrc8Init, id_bytes, 2);
    reg = crc8_sae_j1850_update(reg, data + 1, static_cast<std::uint8_t>(dlc - 1u));
    return static_cast<std::uint8_t>(reg ^ kCrc8XorOut);
}

/// Sender side: one per transmitted ID. next() yields 0, 1, ..., 15, 0, ...
class AliveCounterTx {
public:
    std::uint8_t next() {
        const std::uint8_t value = value_;
        advance();
        return value;
    }
    /// The counter the next frame carries; advance() once that frame is really sent,
    /// so a frame that could not be built leaves no gap at the receivers.
    std::uint8_t peek() const { return value_; }
    void advance() { value_ = static_cast<std::uint8_t>((value_ + 1u) % kAliveCounterModulo); }

private:
    std::uint8_t value_ = 0;
};

enum class SequenceStatus : std::uint8_t {
    Ok,        ///< counter advanced by 1..max_delta (the first frame seen is Ok too)
    Repeated,  ///< same counter as the last accepted frame: stale or duplicated; rejected
    Skipped,   ///< counter jumped by more than max_delta: frames lost; rejected, then re-synchronised
};

/// Receiver side: one per received ID. A rejected jump re-synchronises on the
/// offending counter, so one loss costs one frame, not the link.
class AliveCounterRx {
public:
    /// max_delta = 1 accepts only consecutive frames (lockstep); real-time links may allow more.
    explicit AliveCounterRx(std::uint8_t max_delta = 1u) : max_delta_(max_delta) {}

    SequenceStatus check(std::uint8_t counter) {
        counter = static_cast<std::uint8_t>(counter % kAliveCounterModulo);
        if (!seen_) {
            seen_ = true;
            last_ = counter;
            return SequenceStatus::Ok;
        }
        const std::uint8_t delta = static_cast<std::uint8_t>((counter + kAliveCounterModulo - last_) % kAliveCounterModulo);
        if (delta == 0u) return SequenceStatus::Repeated;
        last_ = counter;
        if (delta > max_delta_) {
            lost_frames_ += static_cast<std::uint32_t>(delta - 1u);
            return SequenceStatus::Skipped;
        }
        lost_frames_ += static_cast<std::uint32_t>(delta - 1u);
        return SequenceStatus::Ok;
    }

    /// Frames inferred lost from counter gaps since construction.
    std::uint32_t lost_frames() const { return lost_frames_; }
    void reset() { seen_ = false; }

private:
    std::uint8_t max_delta_;
    std::uint8_t last_ = 0;
    bool seen_ = false;
    std::uint32_t lost_frames_ = 0;
};

}  // namespace fleet::core
