#pragma once
// candump "-L" log lines: "(1700000000.123456) vcan0 123#DEADBEEF". The format
// can-utils' candump writes and canplayer/cantools/canmatrix users read.
#include <cstddef>

#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

/// Longest line format_candump_line writes, terminator included.
constexpr std::size_t kCandumpLineMax = 64;

/// Writes one line (no newline) into out; returns its length, 0 if it does not fit.
std::size_t format_candump_line(char* out, std::size_t capacity, hal::TimeNs timestamp_ns,
                                const char* interface_name, const hal::CanFrame& frame);

/// Parses one line; false (frame untouched) unless it is a well-formed classic CAN frame.
bool parse_candump_line(const char* line, hal::TimeNs& timestamp_ns, hal::CanFrame& frame);

}  // namespace fleet::sim
