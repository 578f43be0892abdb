#pragma once
// Small builders shared by the HAL tests.
#include <cstdint>

#include "hal/can_frame.hpp"

namespace hal_test {

inline hal::CanFrame make_frame(std::uint32_t id, std::uint8_t dlc = 8, std::uint8_t tag = 0,
                                bool extended = false) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = dlc;
    f.extended = extended;
    for (std::uint8_t i = 0; i < hal::kCanMaxDlc; ++i) f.data[i] = static_cast<std::uint8_t>(tag + i);
    return f;
}

}  // namespace hal_test
