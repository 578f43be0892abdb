#pragma once
// Outcome of encoding or decoding one frame, and per-reason reject counters
// (libcanard style: a code plus a monotonic counter, never an exception).
#include <cstdint>

namespace fleet::core {

enum class CodecStatus : std::uint8_t {
    Ok = 0,
    WrongId,      ///< identifier is not this message (or the instance index is out of range)
    WrongDlc,     ///< data length differs from the DBC's
    BadCrc,       ///< E2E CRC mismatch: corrupted, or sent under another ID
    OutOfRange,   ///< a field outside its DBC [min, max]
    NotFinite,    ///< encode: NaN or infinity in a physical value
    Repeated,     ///< alive counter did not advance
    Skipped,      ///< alive counter jumped: frames were lost
    UnknownSender,  ///< an instance (vehicle, formula) beyond the configured mission
    Stale,          ///< not fresh: a SYNC tick that does not advance (replay) or an end before the mission's end
};

constexpr std::uint8_t kCodecStatusCount = 10u;

constexpr const char* codec_status_name(CodecStatus s) {
    switch (s) {
        case CodecStatus::Ok: return "ok";
        case CodecStatus::WrongId: return "wrong identifier";
        case CodecStatus::WrongDlc: return "wrong DLC";
        case CodecStatus::BadCrc: return "bad CRC";
        case CodecStatus::OutOfRange: return "field out of range";
        case CodecStatus::NotFinite: return "value not finite";
        case CodecStatus::Repeated: return "repeated alive counter";
        case CodecStatus::Skipped: return "skipped alive counter";
        case CodecStatus::UnknownSender: return "sender not in the mission";
        case CodecStatus::Stale: return "stale or out-of-sequence tick";
    }
    return "unknown";
}

/// Monotonic counters of rejected frames, one per reason, plus the last rejection
/// (identifier and reason) as the diagnostic a status frame or log line reports.
class RejectCounters {
public:
    /// Counts s unless it is Ok; returns true when s is Ok: if (!rejects.accept(s, id)) return;
    bool accept(CodecStatus s, std::uint32_t can_id) {
        if (s == CodecStatus::Ok) return true;
        ++by_reason_[static_cast<std::uint8_t>(s)];
        ++total_;
        last_reason_ = s;
        last_id_ = can_id;
        return false;
    }
    std::uint32_t count(CodecStatus s) const { return by_reason_[static_cast<std::uint8_t>(s)]; }
    std::uint32_t total() const { return total_; }
    CodecStatus last_reason() const { return last_reason_; }
    std::uint32_t last_id() const { return last_id_; }

private:
    std::uint32_t by_reason_[kCodecStatusCount] = {};
    std::uint32_t total_ = 0;
    CodecStatus last_reason_ = CodecStatus::Ok;
    std::uint32_t last_id_ = 0;
};

}  // namespace fleet::core
