#pragma once
// The replay file format (README.md "File format"): what the emulated target and its host
// twin read (recorded input frames, the node configuration) and write (the frames the node
// sent, per-step instruction counts). One format for all four kinds, little-endian:
//
//   header  "FLRP" kind:u8 version:u8 role:u8 index:u8                      8 bytes
//   record  tag:u8 body                                                   repeated
//           0x01 input frame   id_word:u32 dlc:u8 data[dlc]
//           0x02 output frame  step:u32 id_word:u32 dlc:u8 data[dlc]
//           0x03 step          step:u32 node_ns:u32 frame_ns:u32
//           0x04 blob          length:u32 bytes[length]
//   end     0xFE count:u32 crc32:u32   count = records, crc32 over every byte before the 0xFE
//
// id_word: bits 0..28 the identifier, bit 31 set for a 29-bit frame. A file without its end
// record is truncated; bytes after it are an error. The reader never trusts a length it has
// not checked against its limits: every defect is a ReadStatus::Error and a counter, never
// a crash or an out-of-bounds write.
#include <cstdint>

#include "hal/can_frame.hpp"
#include "replay/byte_stream.hpp"
#include "replay/crc32.hpp"

namespace fleet::replay {

enum class FileKind : std::uint8_t { Input = 1, Output = 2, Steps = 3, Config = 4 };
enum class Role : std::uint8_t { Uav = 1, Ugv = 2, Monitor = 3 };
enum class Tag : std::uint8_t { InputFrame = 0x01, OutputFrame = 0x02, Step = 0x03, Blob = 0x04, End = 0xFE };

constexpr std::uint8_t kFormatVersion = 1;
constexpr std::uint8_t kMagic[4] = {'F', 'L', 'R', 'P'};
constexpr std::uint32_t kExtendedFlag = 1u << 31;

bool role_valid(std::uint8_t role);
const char* role_name(Role role);

struct Record {
    Tag tag = Tag::End;
    std::uint32_t step = 0;      ///< OutputFrame, Step
    hal::CanFrame frame;         ///< InputFrame, OutputFrame
    std::uint32_t node_ns = 0;   ///< Step: the node's own step time (StepStats::last_ns)
    std::uint32_t frame_ns = 0;  ///< Step: the whole on_frame(SIM_Sync) call
    std::uint32_t blob_len = 0;  ///< Blob: bytes copied into the caller's buffer
};

/// Monotonic, one per kind of defect.
struct ReadCounters {
    std::uint32_t bad_header = 0;      ///< magic, version, kind or role wrong
    std::uint32_t truncated = 0;       ///< data ended inside a record or before the end record
    std::uint32_t bad_record = 0;      ///< unknown tag, tag not allowed in this kind, DLC > 8, ID too wide
    std::uint32_t oversize_blob = 0;   ///< blob longer than the caller's buffer
    std::uint32_t count_mismatch = 0;  ///< end record's count differs from the records read
    std::uint32_t crc_mismatch = 0;
    std::uint32_t trailing_bytes = 0;  ///< data after the end record
    std::uint32_t total() const {
        return bad_header + truncated + bad_record + oversize_blob + count_mismatch + crc_mismatch + trailing_bytes;
    }
};

enum class ReadStatus : std::uint8_t { Record, End, Error };

/// Streaming reader: one pass, O(1) memory. After an Error every call answers Error.
class ReplayReader {
public:
    ReplayReader(ByteSource& source, FileKind kind) : source_(source), kind_(kind) {}

    /// Reads and checks the header. False (and counted) on a bad or short header.
    bool open();
    /// Next record. Blob bodies are copied into blob_buf (at most blob_capacity bytes).
    ReadStatus next(Record& out, std::uint8_t* blob_buf = nullptr, std::uint32_t blob_capacity = 0);

    Role role() const { return role_; }
    std::uint8_t index() const { return index_; }
    std::uint32_t records() const { return records_; }
    bool failed() const { return failed_; }
    bool ended() const { return ended_; }
    const ReadCounters& counters() const { return counters_; }

private:
    bool read_exact(std::uint8_t* dst, std::uint32_t n);
    bool read_u32(std::uint32_t& v);
    bool read_frame(hal::CanFrame& f);
    ReadStatus fail(std::uint32_t& counter);

    ByteSource& source_;
    FileKind kind_;
    Role role_ = Role::Uav;
    std::uint8_t index_ = 0;
    Crc32 crc_;
    std::uint32_t records_ = 0;
    bool opened_ = false;
    bool failed_ = false;
    bool ended_ = false;
    ReadCounters counters_;
};

/// Streaming writer. Every call returns false once the sink failed or a frame was invalid.
class ReplayWriter {
public:
    ReplayWriter(ByteSink& sink, FileKind kind, Role role, std::uint8_t index)
        : sink_(sink), kind_(kind), role_(role), index_(index) {}

    bool begin();
    bool input_frame(const hal::CanFrame& f);
    bool output_frame(std::uint32_t step, const hal::CanFrame& f);
    bool step(std::uint32_t step, std::uint32_t node_ns, std::uint32_t frame_ns);
    bool blob(const std::uint8_t* data, std::uint32_t len);
    /// Writes the end record; the file is complete only after it.
    bool finish();

    bool ok() const { return !failed_; }
    std::uint32_t records() const { return records_; }
    std::uint32_t invalid_frames() const { return invalid_frames_; }

private:
    bool put(const std::uint8_t* data, std::uint32_t n);
    bool put_u8(std::uint8_t v) { return put(&v, 1); }
    bool put_u32(std::uint32_t v);
    bool put_frame(const hal::CanFrame& f);
    bool record_allowed(Tag tag) const;

    ByteSink& sink_;
    FileKind kind_;
    Role role_;
    std::uint8_t index_;
    Crc32 crc_;
    std::uint32_t records_ = 0;
    std::uint32_t invalid_frames_ = 0;
    bool begun_ = false;
    bool finished_ = false;
    bool failed_ = false;
};

}  // namespace fleet::replay
