// Replay file format, config blob and replay port (targets/qemu_mps2/replay): what the QEMU
// images and the host twin read and write. Round trips, and every kind of damaged file
// rejected with its counter - never a crash, never a record beyond the damage.
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "fleet_can/codecs.hpp"
#include "replay/crc32.hpp"
#include "replay/replay_config.hpp"
#include "replay/replay_file.hpp"
#include "replay/replay_port.hpp"

#include "CppUTest/TestHarness.h"

using namespace fleet::replay;

namespace {
hal::CanFrame frame(std::uint32_t id, std::uint8_t dlc, bool extended = false) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = dlc;
    f.extended = extended;
    for (std::uint8_t k = 0; k < dlc; ++k) f.data[k] = static_cast<std::uint8_t>(id * 7u + k);
    return f;
}

bool same(const hal::CanFrame& a, const hal::CanFrame& b) {
    return a.id == b.id && a.dlc == b.dlc && a.extended == b.extended && std::memcmp(a.data, b.data, a.dlc) == 0;
}

/// A valid Input file of n frames (IDs 0x100 + k, DLC k % 9, every 5th extended).
std::vector<std::uint8_t> input_file(std::uint32_t n) {
    std::vector<std::uint8_t> buf(64 + 18 * n);
    MemorySink sink(buf.data(), buf.size());
    ReplayWriter w(sink, FileKind::Input, Role::Ugv, 3);
    CHECK(w.begin());
    for (std::uint32_t k = 0; k < n; ++k) CHECK(w.input_frame(frame(0x100 + k, static_cast<std::uint8_t>(k % 9), k % 5 == 4)));
    CHECK(w.finish());
    buf.resize(sink.size());
    return buf;
}

struct Outcome {
    std::uint32_t records = 0;
    ReadStatus last = ReadStatus::Record;
    bool opened = false;
    ReadCounters counters;
};

Outcome read_all(const std::vector<std::uint8_t>& bytes, FileKind kind = FileKind::Input) {
    MemorySource src(bytes.data(), bytes.size());
    ReplayReader r(src, kind);
    Outcome o;
    o.opened = r.open();
    Record rec;
    std::uint8_t blob[64];
    if (o.opened) {
        for (int guard = 0; guard < 100000; ++guard) {
            o.last = r.next(rec, blob, sizeof blob);
            if (o.last != ReadStatus::Record) break;
            ++o.records;
        }
    } else {
        o.last = ReadStatus::Error;
    }
    o.counters = r.counters();
    return o;
}
}  // namespace

TEST_GROUP(ReplayFile){};

TEST(ReplayFile, Crc32IsTheIeeeChecksum) {
    Crc32 c;
    c.update(reinterpret_cast<const std::uint8_t*>("123456789"), 9);
    LONGS_EQUAL(0xCBF43926u, c.value());  // the standard check value (zlib, binascii.crc32)
}

TEST(ReplayFile, InputFramesRoundTripWithoutAllocating) {
    const std::vector<std::uint8_t> bytes = input_file(40);
    MemorySource src(bytes.data(), bytes.size());
    ReplayReader r(src, FileKind::Input);
    fleet::test::AllocationWindow heap;
    CHECK(r.open());
    CHECK(r.role() == Role::Ugv);
    LONGS_EQUAL(3, r.index());
    Record rec;
    for (std::uint32_t k = 0; k < 40; ++k) {
        CHECK(r.next(rec) == ReadStatus::Record);
        CHECK(rec.tag == Tag::InputFrame);
        CHECK(same(frame(0x100 + k, static_cast<std::uint8_t>(k % 9), k % 5 == 4), rec.frame));
    }
    CHECK(r.next(rec) == ReadStatus::End);
    CHECK(r.next(rec) == ReadStatus::End);
    LONGS_EQUAL(0, r.counters().total());
    LONGS_EQUAL(0, heap.allocations());
}

TEST(ReplayFile, OutputAndStepRecordsRoundTrip) {
    std::uint8_t buf[256];
    MemorySink out_sink(buf, sizeof buf);
    ReplayWriter w(out_sink, FileKind::Output, Role::Monitor, 0);
    CHECK(w.begin());
    CHECK(w.output_frame(7, frame(0x310, 8)));
    CHECK(w.output_frame(0xFFFFFFFFu, frame(0x1ABCDEF, 3, true)));
    CHECK_FALSE(w.step(1, 2, 3));  // a step record does not belong in an Output file
    CHECK(w.finish());
    MemorySource src(buf, out_sink.size());
    ReplayReader r(src, FileKind::Output);
    Record rec;
    CHECK(r.open());
    CHECK(r.next(rec) == ReadStatus::Record);
    LONGS_EQUAL(7, rec.step);
    CHECK(same(frame(0x310, 8), rec.frame));
    CHECK(r.next(rec) == ReadStatus::Record);
    LONGS_EQUAL(0xFFFFFFFFu, rec.step);
    CHECK(same(frame(0x1ABCDEF, 3, true), rec.frame));
    CHECK(r.next(rec) == ReadStatus::End);

    std::uint8_t sbuf[128];
    MemorySink step_sink(sbuf, sizeof sbuf);
    ReplayWriter s(step_sink, FileKind::Steps, Role::Uav, 1);
    CHECK(s.begin() && s.step(0, 41234, 42000) && s.step(1, 0xFFFFFFFFu, 5) && s.finish());
    MemorySource ssrc(sbuf, step_sink.size());
    ReplayReader sr(ssrc, FileKind::Steps);
    CHECK(sr.open());
    CHECK(sr.next(rec) == ReadStatus::Record);
    LONGS_EQUAL(41234, rec.node_ns);
    LONGS_EQUAL(42000, rec.frame_ns);
    CHECK(sr.next(rec) == ReadStatus::Record);
    LONGS_EQUAL(1, rec.step);
    LONGS_EQUAL(0xFFFFFFFFu, rec.node_ns);
    CHECK(sr.next(rec) == ReadStatus::End);
}

TEST(ReplayFile, WriterRefusesMalformedFramesAndCountsThem) {
    std::uint8_t buf[64];
    MemorySink sink(buf, sizeof buf);
    ReplayWriter w(sink, FileKind::Input, Role::Uav, 0);
    CHECK(w.begin());
    CHECK_FALSE(w.input_frame(frame(0x800, 1)));  // 12 bits in an 11-bit frame
    hal::CanFrame f = frame(0x10, 8);
    f.dlc = 9;
    CHECK_FALSE(w.input_frame(f));
    LONGS_EQUAL(2, w.invalid_frames());
    LONGS_EQUAL(0, w.records());
    CHECK(w.finish());
}

TEST(ReplayFile, WriterReportsAFullSink) {
    std::uint8_t buf[20];
    MemorySink sink(buf, sizeof buf);
    ReplayWriter w(sink, FileKind::Input, Role::Uav, 0);
    CHECK(w.begin());
    CHECK(w.input_frame(frame(0x10, 2)));  // 8 + 8 bytes
    CHECK_FALSE(w.input_frame(frame(0x11, 2)));
    CHECK_FALSE(w.ok());
    CHECK_FALSE(w.finish());
}

TEST(ReplayFile, EveryTruncationIsRejectedAsTruncated) {
    const std::vector<std::uint8_t> bytes = input_file(12);
    for (std::size_t len = 0; len < bytes.size(); ++len) {
        const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(len));
        const Outcome o = read_all(cut);
        CHECK_TEXT(o.last == ReadStatus::Error, "a truncated file must not read to its end");
        LONGS_EQUAL(1, o.counters.truncated);
        LONGS_EQUAL(1, o.counters.total());
        CHECK(o.records <= 12);
    }
}

TEST(ReplayFile, EveryFlippedByteIsDetected) {
    const std::vector<std::uint8_t> bytes = input_file(12);
    for (std::size_t pos = 0; pos < bytes.size(); ++pos) {
        for (std::uint8_t mask : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
            std::vector<std::uint8_t> bad = bytes;
            bad[pos] ^= mask;
            const Outcome o = read_all(bad);
            CHECK_TEXT(o.last == ReadStatus::Error, "a corrupted byte went unnoticed");
            CHECK(o.counters.total() >= 1);
        }
    }
}

TEST(ReplayFile, HeaderDefectsAreBadHeader) {
    std::vector<std::uint8_t> bytes = input_file(2);
    Outcome o = read_all(bytes, FileKind::Output);  // an Input file where an Output file is expected
    CHECK_FALSE(o.opened);
    LONGS_EQUAL(1, o.counters.bad_header);
    bytes[5] = 2;  // version
    o = read_all(bytes);
    LONGS_EQUAL(1, o.counters.bad_header);
    bytes = input_file(2);
    bytes[6] = 9;  // role
    o = read_all(bytes);
    LONGS_EQUAL(1, o.counters.bad_header);
}

TEST(ReplayFile, DlcAboveEightIsABadRecordNotAnOverrun) {
    std::vector<std::uint8_t> bytes = input_file(1);  // header, 01 id:4 dlc:1 data..., end
    bytes[8 + 5] = 200;                               // the first frame's DLC
    const Outcome o = read_all(bytes);
    CHECK(o.last == ReadStatus::Error);
    LONGS_EQUAL(1, o.counters.bad_record);
    LONGS_EQUAL(0, o.records);
}

TEST(ReplayFile, UnknownTagTrailingBytesAndCountAreCaught) {
    std::vector<std::uint8_t> bytes = input_file(3);
    std::vector<std::uint8_t> tag = bytes;
    tag[8] = 0x03;  // a step record in an Input file
    LONGS_EQUAL(1, read_all(tag).counters.bad_record);
    std::vector<std::uint8_t> trailing = bytes;
    trailing.push_back(0);
    Outcome o = read_all(trailing);
    LONGS_EQUAL(3, o.records);
    LONGS_EQUAL(1, o.counters.trailing_bytes);
    std::vector<std::uint8_t> count = bytes;
    count[bytes.size() - 8] ^= 0x01;  // the end record's count (not covered by the CRC)
    LONGS_EQUAL(1, read_all(count).counters.count_mismatch);
    std::vector<std::uint8_t> crc = bytes;
    crc[bytes.size() - 1] ^= 0x40;
    LONGS_EQUAL(1, read_all(crc).counters.crc_mismatch);
}

TEST(ReplayFile, BlobLongerThanTheBufferIsRefused) {
    std::uint8_t buf[256], payload[100] = {};
    MemorySink sink(buf, sizeof buf);
    ReplayWriter w(sink, FileKind::Config, Role::Uav, 0);
    CHECK(w.begin() && w.blob(payload, sizeof payload) && w.finish());
    const Outcome o = read_all(std::vector<std::uint8_t>(buf, buf + sink.size()), FileKind::Config);  // 64-byte buffer
    CHECK(o.last == ReadStatus::Error);
    LONGS_EQUAL(1, o.counters.oversize_blob);
}

TEST_GROUP(ReplayConfig){};

TEST(ReplayConfig, UavConfigRoundTripsField_by_field) {
    static ReplayConfig c, back;
    c.role = Role::Uav;
    c.index = 4;
    c.tick_period_ms = 50;
    c.uav.uav_index = 4;
    c.uav.coverage.kappa_a = 0.45f;
    c.uav.coverage.max_speed_mps = 3.5f;
    c.uav.coverage.mode = fleet::coverage::NeighbourMode::Range;
    c.uav.status_period_ticks = 7;
    std::uint8_t buf[512];
    MemorySink sink(buf, sizeof buf);
    CHECK(write_config(sink, c));
    MemorySource src(buf, sink.size());
    ReadCounters counters;
    char spec[16];
    CHECK(read_config(src, back, spec, sizeof spec, counters) == ConfigStatus::Ok);
    CHECK(back.role == Role::Uav);
    LONGS_EQUAL(4, back.index);
    LONGS_EQUAL(50, back.tick_period_ms);
    LONGS_EQUAL(4, back.uav.uav_index);
    CHECK(back.uav.coverage.kappa_a == 0.45f);
    CHECK(back.uav.coverage.max_speed_mps == 3.5f);
    CHECK(back.uav.coverage.mode == fleet::coverage::NeighbourMode::Range);
    LONGS_EQUAL(7, back.uav.status_period_ticks);
}

TEST(ReplayConfig, MonitorSpecTravelsAndAWrongLayoutIsRefused) {
    static ReplayConfig c, back;
    c.role = Role::Monitor;
    c.monitor.uavs = 6;
    const char text[] = "const eps = 0.15\n";
    c.spec_text = text;
    c.spec_len = sizeof text - 1;
    std::uint8_t buf[4096];
    MemorySink sink(buf, sizeof buf);
    CHECK(write_config(sink, c));
    ReadCounters counters;
    char spec[64];
    MemorySource src(buf, sink.size());
    CHECK(read_config(src, back, spec, sizeof spec, counters) == ConfigStatus::Ok);
    LONGS_EQUAL(sizeof text - 1, back.spec_len);
    CHECK(std::memcmp(text, back.spec_text, back.spec_len) == 0);
    LONGS_EQUAL(6, back.monitor.uavs);

    // A struct of another size (another ABI or another version of the node) is refused.
    std::uint8_t params[8] = {100, 0, 0, 0, 12, 0, 0, 0}, small[12] = {};
    MemorySink sink2(buf, sizeof buf);
    ReplayWriter w(sink2, FileKind::Config, Role::Monitor, 0);
    CHECK(w.begin() && w.blob(params, 8) && w.blob(small, 12) && w.blob(small, 4) && w.finish());
    MemorySource src2(buf, sink2.size());
    CHECK(read_config(src2, back, spec, sizeof spec, counters) == ConfigStatus::WrongLayout);

    // The monitor without its spec.
    static ReplayConfig no_spec;
    no_spec.role = Role::Monitor;
    MemorySink sink3(buf, sizeof buf);
    ReplayWriter w3(sink3, FileKind::Config, Role::Monitor, 0);
    const std::uint32_t size = sizeof(fleet::nodes::MonitorNodeConfig);
    std::uint8_t p3[8] = {100, 0, 0, 0, static_cast<std::uint8_t>(size), static_cast<std::uint8_t>(size >> 8), 0, 0};
    CHECK(w3.begin() && w3.blob(p3, 8) && w3.blob(reinterpret_cast<const std::uint8_t*>(&no_spec.monitor), size) &&
          w3.finish());
    MemorySource src3(buf, sink3.size());
    CHECK(read_config(src3, back, spec, sizeof spec, counters) == ConfigStatus::MissingPart);
}

TEST(ReplayConfig, TruncatedConfigIsABadFile) {
    static ReplayConfig c, back;
    c.role = Role::Ugv;
    std::uint8_t buf[512];
    MemorySink sink(buf, sizeof buf);
    CHECK(write_config(sink, c));
    for (std::size_t len = 0; len < sink.size(); ++len) {
        MemorySource src(buf, len);
        ReadCounters counters;
        char spec[8];
        CHECK(read_config(src, back, spec, sizeof spec, counters) == ConfigStatus::BadFile);
        LONGS_EQUAL(1, counters.truncated);
    }
}

TEST_GROUP(ReplayPort){};

TEST(ReplayPort, ServesWhatTheFiltersPassAndCapturesWithTheStep) {
    const std::vector<std::uint8_t> bytes = input_file(10);  // IDs 0x100..0x109
    MemorySource src(bytes.data(), bytes.size());
    ReplayReader in(src, FileKind::Input);
    CHECK(in.open());
    ReplayCanPort port(in);
    const hal::CanFilter odd{0x101, 0x7F1, false};  // 0x101, 0x103, ... (11-bit only)
    CHECK(port.set_filters(&odd, 1) == hal::CanStatus::Ok);
    hal::CanFrame f;
    std::uint32_t got = 0;
    while (port.receive(f) == hal::CanStatus::Ok) {
        CHECK(f.id % 2 == 1 && !f.extended);
        ++got;
    }
    // 0x101, 0x103, 0x105, 0x107 are standard; 0x109 was written as extended (k % 5 == 4).
    LONGS_EQUAL(4, got);
    LONGS_EQUAL(6, port.port_counters().filtered);
    CHECK(port.input_ended());
    CHECK(port.receive_until(f, 0) == hal::CanStatus::Timeout);

    port.set_step(42);
    CHECK(port.send(frame(0x080, 7)) == hal::CanStatus::Ok);
    CHECK(port.send(frame(0x900, 7)) == hal::CanStatus::Invalid);
    LONGS_EQUAL(1, port.counters().tx_invalid);
    std::uint8_t buf[128];
    MemorySink sink(buf, sizeof buf);
    ReplayWriter out(sink, FileKind::Output, Role::Uav, 0);
    CHECK(out.begin() && port.flush_to(out) && out.finish());
    LONGS_EQUAL(0, port.pending());
    MemorySource back(buf, sink.size());
    ReplayReader r(back, FileKind::Output);
    Record rec;
    CHECK(r.open() && r.next(rec) == ReadStatus::Record);
    LONGS_EQUAL(42, rec.step);
    LONGS_EQUAL(0x080, rec.frame.id);
}

TEST(ReplayPort, TransmitBufferOverflowIsCountedAndACorruptInputIsAnIoError) {
    std::vector<std::uint8_t> bytes = input_file(3);
    bytes[bytes.size() - 1] ^= 1;  // CRC
    MemorySource src(bytes.data(), bytes.size());
    ReplayReader in(src, FileKind::Input);
    CHECK(in.open());
    ReplayCanPort port(in);
    for (std::size_t k = 0; k < ReplayCanPort::kTxCapacity; ++k) CHECK(port.send(frame(0x80, 1)) == hal::CanStatus::Ok);
    CHECK(port.send(frame(0x80, 1)) == hal::CanStatus::TxFull);
    LONGS_EQUAL(1, port.counters().tx_dropped_full);
    hal::CanFrame f;
    std::uint32_t got = 0;
    hal::CanStatus st;
    while ((st = port.receive(f)) == hal::CanStatus::Ok) ++got;
    LONGS_EQUAL(3, got);
    CHECK(st == hal::CanStatus::IoError);
    CHECK(port.input_failed());
    LONGS_EQUAL(1, port.counters().io_errors);
}
