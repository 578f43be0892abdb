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

/// Acceptance filter: a frame passes when it has the filter's format (11- or 29-bit)
/// and (frame.id & mask) == (id & mask). mask 0 accepts every frame of either format.
struct CanFilter {
    std::uint32_t id = 0;
    std::uint32_t mask = 0;
    bool extended = false;  ///< matches 29-bit frames only (11-bit only when false)
};

inline bool filter_accepts(const CanFilter& f, const CanFrame& frame) {
    if (f.mask == 0) return true;
    return f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask);
}

/// True when id and mask fit the filter's format.
inline bool filter_is_valid(const CanFilter& f) {
    const std::uint32_t limit = f.extended ? kCanExtIdMask : kCanStdIdMask;
    return ((f.id | f.mask) & ~limit) == 0u;
}

/// True when the frame is well formed: DLC <= 8, identifier fits its format.
inline bool frame_is_valid(const CanFrame& frame) {
    const std::uint32_t limit = frame.extended ? kCanExtIdMask : kCanStdIdMask;
    return frame.dlc <= kCanMaxDlc && frame.id <= limit;
}

}  // namespace hal
