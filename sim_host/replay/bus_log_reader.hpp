#pragma once
// Reads a recorded bus (candump -L, as tools/run_mission and fleet_mission_inproc write it)
// frame by frame and checks every line against the DBC before it is used. A bad line is
// reported with its line number and counted, and skipped: a truncated or malformed line,
// an identifier the DBC does not have, a frame its family's codec refuses (DLC, E2E CRC,
// field range). Time going backwards is reported and counted, and the frame kept: the
// order of the lines is the order the bus carried them.
#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

enum class LogError : std::uint8_t {
    Malformed = 0,   ///< not a candump -L classic CAN line (truncated, bad hex, DLC > 8)
    UnknownId,       ///< identifier not in can_dbc/fleet.dbc (or extended)
    BadFrame,        ///< its family's codec refuses it: DLC, CRC or a field out of range
    TimeBackwards,   ///< timestamp earlier than the line before (frame kept)
};
constexpr std::uint8_t kLogErrorKinds = 4;
const char* log_error_name(LogError e);

struct LogFrame {
    hal::CanFrame frame;
    hal::TimeNs t_ns = 0;
    std::uint64_t line = 0;  ///< 1-based line number in the log
};

class BusLogReader {
public:
    /// Diagnostics beyond this many are counted, not printed.
    static constexpr std::uint32_t kMaxPrinted = 50;

    /// `diagnostics` receives one line per error ("bus.log:17: bad CRC ..."); may be null.
    explicit BusLogReader(std::FILE* diagnostics) : diagnostics_(diagnostics) {}
    ~BusLogReader();
    BusLogReader(const BusLogReader&) = delete;
    BusLogReader& operator=(const BusLogReader&) = delete;

    /// false (reason in `error`) when the file cannot be opened.
    bool open(const std::string& path, std::string& error);
    /// The next frame the checks accept; false at the end of the file. With stop_on_error,
    /// the first error ends the reading too (error_count() > 0 then tells why).
    bool next(LogFrame& out, bool stop_on_error = false);

    std::uint64_t lines() const { return line_; }
    std::uint64_t frames() const { return frames_; }
    std::uint64_t errors(LogError e) const { return errors_[static_cast<std::uint8_t>(e)]; }
    std::uint64_t error_count() const;
    const std::string& path() const { return path_; }
    /// "3 malformed lines, 1 unknown identifier, ..." (empty when there was none).
    std::string error_summary() const;

private:
    void report(LogError e, const char* what);

    std::FILE* diagnostics_;
    std::FILE* file_ = nullptr;
    std::string path_;
    std::uint64_t line_ = 0, frames_ = 0;
    std::uint64_t errors_[kLogErrorKinds] = {};
    std::uint64_t printed_ = 0;
    bool have_time_ = false;
    hal::TimeNs last_t_ns_ = 0;
};

}  // namespace fleet::sim
