#include "replay/replay_file.hpp"

namespace fleet::replay {

namespace {
bool tag_allowed(FileKind kind, Tag tag) {
    switch (kind) {
        case FileKind::Input: return tag == Tag::InputFrame;
        case FileKind::Output: return tag == Tag::OutputFrame;
        case FileKind::Steps: return tag == Tag::Step;
        case FileKind::Config: return tag == Tag::Blob;
    }
    return false;
}

std::uint32_t id_word(const hal::CanFrame& f) { return f.id | (f.extended ? kExtendedFlag : 0u); }
}  // namespace

bool role_valid(std::uint8_t role) { return role >= 1u && role <= 3u; }

const char* role_name(Role role) {
    switch (role) {
        case Role::Uav: return "uav";
        case Role::Ugv: return "ugv";
        case Role::Monitor: return "monitor";
    }
    return "?";
}

// ---- reader ----

bool ReplayReader::read_exact(std::uint8_t* dst, std::uint32_t n) {
    std::uint32_t got = 0;
    while (got < n) {
        const std::size_t k = source_.read(dst + got, n - got);
        if (k == 0) return false;
        got += static_cast<std::uint32_t>(k);
    }
    if (!ended_) crc_.update(dst, n);
    return true;
}

bool ReplayReader::read_u32(std::uint32_t& v) {
    std::uint8_t b[4];
    if (!read_exact(b, 4)) return false;
    v = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
        (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
    return true;
}

ReadStatus ReplayReader::fail(std::uint32_t& counter) {
    ++counter;
    failed_ = true;
    return ReadStatus::Error;
}

bool ReplayReader::open() {
    std::uint8_t h[8];
    if (opened_ || failed_) {
        ++counters_.bad_header;
        failed_ = true;
        return false;
    }
    if (!read_exact(h, sizeof h)) {
        ++counters_.truncated;
        failed_ = true;
        return false;
    }
    const bool magic = h[0] == kMagic[0] && h[1] == kMagic[1] && h[2] == kMagic[2] && h[3] == kMagic[3];
    if (!magic || h[4] != static_cast<std::uint8_t>(kind_) || h[5] != kFormatVersion || !role_valid(h[6])) {
        ++counters_.bad_header;
        failed_ = true;
        return false;
    }
    role_ = static_cast<Role>(h[6]);
    index_ = h[7];
    opened_ = true;
    return true;
}

bool ReplayReader::read_frame(hal::CanFrame& f) {
    std::uint32_t word = 0;
    std::uint8_t dlc = 0;
    if (!read_u32(word) || !read_exact(&dlc, 1)) return false;
    f = hal::CanFrame{};
    f.extended = (word & kExtendedFlag) != 0u;
    f.id = word & ~kExtendedFlag;
    f.dlc = dlc;
    return true;
}

ReadStatus ReplayReader::next(Record& out, std::uint8_t* blob_buf, std::uint32_t blob_capacity) {
    if (failed_ || !opened_) {
        failed_ = true;
        return ReadStatus::Error;
    }
    if (ended_) return ReadStatus::End;
    const std::uint32_t crc_before_tag = crc_.value();
    std::uint8_t tag = 0;
    if (!read_exact(&tag, 1)) return fail(counters_.truncated);
    if (tag == static_cast<std::uint8_t>(Tag::End)) {
        ended_ = true;  // the count and CRC fields are not part of the checksum
        std::uint32_t count = 0, crc = 0;
        if (!read_u32(count) || !read_u32(crc)) return fail(counters_.truncated);
        if (count != records_) return fail(counters_.count_mismatch);
        if (crc != crc_before_tag) return fail(counters_.crc_mismatch);
        std::uint8_t extra = 0;
        if (source_.read(&extra, 1) != 0) return fail(counters_.trailing_bytes);
        out = Record{};
        return ReadStatus::End;
    }
    const Tag t = static_cast<Tag>(tag);
    if (tag < 0x01u || tag > 0x04u || !tag_allowed(kind_, t)) return fail(counters_.bad_record);
    out = Record{};
    out.tag = t;
    switch (t) {
        case Tag::OutputFrame:
            if (!read_u32(out.step)) return fail(counters_.truncated);
            [[fallthrough]];
        case Tag::InputFrame: {
            if (!read_frame(out.frame)) return fail(counters_.truncated);
            if (out.frame.dlc > hal::kCanMaxDlc) return fail(counters_.bad_record);
            if (!read_exact(out.frame.data, out.frame.dlc)) return fail(counters_.truncated);
            if (!hal::frame_is_valid(out.frame)) return fail(counters_.bad_record);
            break;
        }
        case Tag::Step:
            if (!read_u32(out.step) || !read_u32(out.node_ns) || !read_u32(out.frame_ns))
                return fail(counters_.truncated);
            break;
        case Tag::Blob: {
            std::uint32_t len = 0;
            if (!read_u32(len)) return fail(counters_.truncated);
            if (blob_buf == nullptr || len > blob_capacity) return fail(counters_.oversize_blob);
            if (!read_exact(blob_buf, len)) return fail(counters_.truncated);
            out.blob_len = len;
            break;
        }
        case Tag::End: break;
    }
    ++records_;
    return ReadStatus::Record;
}

// ---- writer ----

bool ReplayWriter::put(const std::uint8_t* data, std::uint32_t n) {
    if (failed_) return false;
    if (!sink_.write(data, n)) {
        failed_ = true;
        return false;
    }
    crc_.update(data, n);
    return true;
}

bool ReplayWriter::put_u32(std::uint32_t v) {
    const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                               static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
    return put(b, 4);
}

bool ReplayWriter::put_frame(const hal::CanFrame& f) {
    return put_u32(id_word(f)) && put_u8(f.dlc) && put(f.data, f.dlc);
}

bool ReplayWriter::record_allowed(Tag tag) const {
    return begun_ && !finished_ && !failed_ && tag_allowed(kind_, tag);
}

bool ReplayWriter::begin() {
    if (begun_ || failed_) return false;
    const std::uint8_t h[8] = {kMagic[0], kMagic[1], kMagic[2], kMagic[3], static_cast<std::uint8_t>(kind_),
                               kFormatVersion, static_cast<std::uint8_t>(role_), index_};
    begun_ = true;
    return put(h, sizeof h);
}

bool ReplayWriter::input_frame(const hal::CanFrame& f) {
    if (!record_allowed(Tag::InputFrame)) return false;
    if (!hal::frame_is_valid(f)) {
        ++invalid_frames_;
        return false;
    }
    if (!(put_u8(static_cast<std::uint8_t>(Tag::InputFrame)) && put_frame(f))) return false;
    ++records_;
    return true;
}

bool ReplayWriter::output_frame(std::uint32_t step_index, const hal::CanFrame& f) {
    if (!record_allowed(Tag::OutputFrame)) return false;
    if (!hal::frame_is_valid(f)) {
        ++invalid_frames_;
        return false;
    }
    if (!(put_u8(static_cast<std::uint8_t>(Tag::OutputFrame)) && put_u32(step_index) && put_frame(f))) return false;
    ++records_;
    return true;
}

bool ReplayWriter::step(std::uint32_t step_index, std::uint32_t node_ns, std::uint32_t frame_ns) {
    if (!record_allowed(Tag::Step)) return false;
    if (!(put_u8(static_cast<std::uint8_t>(Tag::Step)) && put_u32(step_index) && put_u32(node_ns) &&
          put_u32(frame_ns)))
        return false;
    ++records_;
    return true;
}

bool ReplayWriter::blob(const std::uint8_t* data, std::uint32_t len) {
    if (!record_allowed(Tag::Blob)) return false;
    if (!(put_u8(static_cast<std::uint8_t>(Tag::Blob)) && put_u32(len) && put(data, len))) return false;
    ++records_;
    return true;
}

bool ReplayWriter::finish() {
    if (!begun_ || finished_ || failed_) return false;
    const std::uint32_t crc = crc_.value();
    if (!put_u8(static_cast<std::uint8_t>(Tag::End))) return false;
    finished_ = true;
    return put_u32(records_) && put_u32(crc);
}

}  // namespace fleet::replay
