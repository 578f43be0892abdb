#pragma once
// Classic CAN 2.0A/B frame as it crosses the HAL seam. Trivially copyable, 16 bytes.
#include <cstdint>

namespace hal {

constexpr std::uint32_t kCanStdIdMask = 0x7FFu;
constexpr std::uint32_t kCanExtIdMask = 0x1FFFFFFFu;
constexpr std::uint8_t kCanMaxDlc = 8u;

struct CanFrame {
    std::uint32_t id = 0;        ///< 11-bit (or 29-bit when extended) identifier
    std::uint8_t dlc = 0;        ///< data length code, 0..8
    bool extended = false;       ///< 29-bit identifier
    std::uint8_t data[kCanMaxDlc] = {};
};

/// Acceptance filter: a frame passes when (frame.id & mask) == (id & mask).
struct CanFilter {
    std::uint32_t id = 0;
    std::uint32_t mask = 0;  ///< 0 accepts everything
};

inline bool filter_accepts(const CanFilter& f, const CanFrame& frame) {
    return (frame.id & f.mask) == (f.id & f.mask);
}

/// True when the frame is well formed: DLC <= 8, identifier fits its format.
inline bool frame_is_valid(const CanFrame& frame) {
    const std::uint32_t limit = frame.extended ? kCanExtIdMask : kCanStdIdMask;
    return frame.dlc <= kCanMaxDlc && frame.id <= limit;
}

}  // namespace hal
