// BusLogReader: each kind of bad line is reported with its line number and counted; good
// frames come through in the file's order.
#include <cstdio>
#include <string>

#include "candump/candump_format.hpp"
#include "fleet_can/codecs.hpp"
#include "mission_files.hpp"
#include "replay/bus_log_reader.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet;
using namespace fleet::sim;

namespace {
std::string line_of(hal::TimeNs t, const hal::CanFrame& f) {
    char buf[kCandumpLineMax];
    format_candump_line(buf, sizeof buf, t, "vcan0", f);
    return buf;
}
hal::CanFrame sync_frame(std::uint32_t tick) {
    can::SimSync s;
    s.tick = tick;
    s.tick_period_ms = 100;
    s.alive_counter = static_cast<std::uint8_t>(tick & 0xF);
    hal::CanFrame f;
    can::encode(s, 0, f);
    return f;
}
}  // namespace

TEST_GROUP(BusLogReader){};

TEST(BusLogReader, EachBadLineNamedByNumberAndCounted) {
    hal::CanFrame corrupted = sync_frame(2);
    corrupted.data[3] ^= 0x10;
    const std::string path = test::fresh_dir("reader") + "/bus.log";
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "%s\n", line_of(100000000, sync_frame(1)).c_str());  // 1 good
    std::fprintf(f, "(0.200000) vcan0 010#12\n");                         // 2 truncated: wrong DLC
    std::fprintf(f, "(0.200000) vcan0 7FF#00\n");                         // 3 not in the DBC
    std::fprintf(f, "%s\n", line_of(200000000, corrupted).c_str());       // 4 bad CRC
    std::fprintf(f, "\n");                                               // 5 blank: nothing
    std::fprintf(f, "%s\n", line_of(50000000, sync_frame(3)).c_str());    // 6 earlier: kept
    std::fprintf(f, "%s\n", line_of(300000000, sync_frame(4)).c_str());   // 7 good
    std::fprintf(f, "(0.40000");                                         // 8 cut short, no newline
    std::fclose(f);

    std::FILE* diag = std::tmpfile();
    BusLogReader r(diag);
    std::string error;
    CHECK(r.open(path, error));
    LogFrame lf;
    std::uint64_t got[3] = {};
    int n = 0;
    while (r.next(lf) && n < 3) got[n++] = lf.line;
    LONGS_EQUAL(3, n);
    LONGS_EQUAL(1, got[0]);
    LONGS_EQUAL(6, got[1]);
    LONGS_EQUAL(7, got[2]);
    LONGS_EQUAL(8, r.lines());
    LONGS_EQUAL(3, r.frames());
    LONGS_EQUAL(1, r.errors(LogError::Malformed));
    LONGS_EQUAL(1, r.errors(LogError::UnknownId));
    LONGS_EQUAL(2, r.errors(LogError::BadFrame));  // line 2's DLC, line 4's CRC
    LONGS_EQUAL(1, r.errors(LogError::TimeBackwards));
    std::rewind(diag);
    char buf[4096] = {};
    std::fread(buf, 1, sizeof buf - 1, diag);
    std::fclose(diag);
    const std::string text = buf;
    CHECK_TEXT(text.find(path + ":2: frame refused by its codec: SIM_Sync_0 (0x010): wrong DLC") != std::string::npos,
               text.c_str());
    CHECK_TEXT(text.find(path + ":3: identifier not in the DBC: 0x7FF") != std::string::npos, text.c_str());
    CHECK_TEXT(text.find(path + ":4: frame refused by its codec: SIM_Sync_0 (0x010): bad CRC") != std::string::npos,
               text.c_str());
    CHECK_TEXT(text.find(path + ":6: time going backwards: 0.050000 s after 0.200000 s") == std::string::npos,
               text.c_str());  // line 4 was refused: the last accepted time is line 1's
    CHECK_TEXT(text.find(path + ":6: time going backwards: 0.050000 s after 0.100000 s") != std::string::npos,
               text.c_str());
    CHECK_TEXT(text.find(path + ":8: malformed or truncated line") != std::string::npos, text.c_str());
}

TEST(BusLogReader, StrictStopsAtTheFirstBadLine) {
    const std::string path = test::fresh_dir("reader_strict") + "/bus.log";
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "%s\n(0.2) vcan0 7FF#00\n%s\n", line_of(100000000, sync_frame(1)).c_str(),
                 line_of(300000000, sync_frame(2)).c_str());
    std::fclose(f);
    BusLogReader r(nullptr);
    std::string error;
    CHECK(r.open(path, error));
    LogFrame lf;
    CHECK(r.next(lf, true));
    CHECK_FALSE(r.next(lf, true));
    LONGS_EQUAL(2, r.lines());
    LONGS_EQUAL(1, r.error_count());
}
