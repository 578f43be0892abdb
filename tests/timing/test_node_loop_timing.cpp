// The step records a node process writes (NodeLoop, sim_host/apps/realtime_loop.hpp) and how
// tools/timing/timing_report judges them. A lockstep step is judged on its thread CPU time:
// a clean run passes, and one step made to burn 250 ms of CPU (FLEET_TEST_SLOW_STEP, the
// test-only delay, 2.5 periods) is flagged with exit 1 and named, however fast the machine.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/realtime_loop.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/linux/posix_clock.hpp"
#include "io/read_file.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include "CppUTest/TestHarness.h"

using namespace fleet;

namespace {
constexpr int kSteps = 40;
constexpr long kSlowStep = 23;
constexpr std::uint64_t kSlowCpuNs = 250'000'000;  // 2.5 x the 100 ms period
const std::string kOut = FLEET_TEST_OUT_DIR;

hal::CanFrame sync_frame(std::uint32_t tick) {
    can::SimSync s;
    s.tick = tick;
    s.tick_period_ms = 100;
    s.phase = 1;
    s.alive_counter = static_cast<std::uint8_t>(tick % 16);
    hal::CanFrame f;
    CHECK(can::encode(s, 0, f) == core::CodecStatus::Ok);
    return f;
}

/// Runs kSteps SYNC steps (ticks 7..) of an idle UGV node `index` through a NodeLoop that
/// records to `path`, with FLEET_TEST_SLOW_STEP set to `slow` (empty: unset).
void record_steps(const std::string& path, const char* slow, long index = 2) {
    if (slow[0] != '\0') setenv("FLEET_TEST_SLOW_STEP", slow, 1);
    else unsetenv("FLEET_TEST_SLOW_STEP");
    std::string timing_path = path;
    char* argv[] = {const_cast<char*>("test"), const_cast<char*>("--timing"), &timing_path[0], nullptr};
    const sim::CliArgs args(3, argv);
    sim::Scenario s;  // 100 ms period
    const hal::lnx::PosixClock clock;
    sim::NodeLoop loop(args, s, "ugv", index, clock);
    int frames_seen = 0;
    for (std::uint32_t k = 0; k < kSteps; ++k) {
        hal::CanFrame other = sync_frame(7 + k);
        other.id ^= 0x1;  // not a SIM_Sync: handled, never timed
        loop.step(other, [&] { ++frames_seen; });
        loop.step(sync_frame(7 + k), [&] { ++frames_seen; });
    }
    unsetenv("FLEET_TEST_SLOW_STEP");
    LONGS_EQUAL(2 * kSteps, frames_seen);
    CHECK(loop.finish());
}

struct Row {
    long step;
    std::uint64_t start, end, deadline, cpu_start, cpu_end;
    int overrun;
};

std::vector<Row> read_rows(const std::string& path, std::vector<std::string>& header) {
    std::ifstream in(path);
    std::string line;
    std::vector<Row> rows;
    for (int i = 0; i < 3 && std::getline(in, line); ++i) header.push_back(line);
    while (std::getline(in, line)) {
        Row r{};
        CHECK_EQUAL(7, std::sscanf(line.c_str(), "%ld,%lu,%lu,%lu,%lu,%lu,%d", &r.step, &r.start, &r.end,
                                   &r.deadline, &r.cpu_start, &r.cpu_end, &r.overrun));
        rows.push_back(r);
    }
    return rows;
}

/// Runs timing_report on `records`; its exit status, stdout in `out`.
int run_report(const std::string& records, const std::string& report_dir, std::string& out) {
    const std::string cmd = std::string(FLEET_PYTHON) + " " + FLEET_TIMING_REPORT + " --records " + records +
                            " --out " + report_dir + " 2>&1";
    std::FILE* p = popen(cmd.c_str(), "r");
    CHECK(p != nullptr);
    char buf[512];
    out.clear();
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    const int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
    std::string text;
    fleet::sim::read_file(path, text);
    return text;
}
}  // namespace

TEST_GROUP(NodeLoopTiming){};

TEST(NodeLoopTiming, EveryStepCarriesWallAndThreadCpuTimeAndACleanLockstepRunPasses) {
    const std::string dir = kOut + "/clean";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/records").c_str());
    record_steps(dir + "/records/ugv_2.csv", "");
    std::vector<std::string> header;
    const std::vector<Row> rows = read_rows(dir + "/records/ugv_2.csv", header);
    STRCMP_EQUAL("# fleet-timing v2", header.at(0).c_str());
    CHECK(header.at(1).find("role=ugv node=2 period_ns=100000000 clock=CLOCK_MONOTONIC "
                            "cpu_clock=CLOCK_THREAD_CPUTIME_ID mode=lockstep") != std::string::npos);
    STRCMP_EQUAL("step,start_ns,end_ns,deadline_ns,cpu_start_ns,cpu_end_ns,overrun", header.at(2).c_str());
    // The CPU clock's resolution, measured: under 1 ms here, so the report judges on it.
    const std::size_t res_at = header.at(1).find(" cpu_res_ns=");
    CHECK(res_at != std::string::npos);
    const unsigned long res_ns = std::strtoul(header.at(1).c_str() + res_at + 12, nullptr, 10);
    CHECK(res_ns > 0 && res_ns < 1'000'000);
    LONGS_EQUAL(kSteps, rows.size());  // one row per SYNC, none for the other frames
    for (std::size_t k = 0; k < rows.size(); ++k) {
        LONGS_EQUAL(k, rows[k].step);  // counted from the first SYNC (tick 7)
        CHECK(rows[k].end >= rows[k].start);
        CHECK(rows[k].cpu_end >= rows[k].cpu_start);
        CHECK(k == 0 || rows[k].cpu_start >= rows[k - 1].cpu_end);  // one thread's CPU clock, monotonic
        UNSIGNED_LONGS_EQUAL(rows[k].start + 100'000'000u, rows[k].deadline);
        LONGS_EQUAL(0, rows[k].overrun);  // an empty step uses microseconds of CPU
    }
    std::string out;
    LONGS_EQUAL(0, run_report(dir + "/records", dir + "/report", out));
    CHECK_TEXT(out.find("OVER BUDGET") == std::string::npos, out.c_str());
    CHECK_TEXT(out.find("judged on cpu time") != std::string::npos, out.c_str());
    CHECK(slurp(dir + "/report/report.md").find("All fine") != std::string::npos);
}

TEST(NodeLoopTiming, ADeliberatelySlowStepIsFlaggedAndNamed) {
    const std::string dir = kOut + "/slow";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/records").c_str());
    record_steps(dir + "/records/ugv_2.csv", "ugv:2:23:250");
    record_steps(dir + "/records/ugv_3.csv", "ugv:2:23:250", 3);  // asked of node 2: node 3 runs normally
    std::vector<std::string> header;
    for (const Row& r : read_rows(dir + "/records/ugv_3.csv", header)) LONGS_EQUAL(0, r.overrun);
    header.clear();
    const std::vector<Row> rows = read_rows(dir + "/records/ugv_2.csv", header);
    LONGS_EQUAL(kSteps, rows.size());
    for (const Row& r : rows) {
        const std::uint64_t cpu = r.cpu_end - r.cpu_start;
        if (r.step == kSlowStep) {
            CHECK(cpu >= kSlowCpuNs);             // spun on the CPU clock: at least the delay
            CHECK(r.end - r.start >= kSlowCpuNs);  // CPU time never exceeds the wall time around it
            LONGS_EQUAL(1, r.overrun);
        } else {
            LONGS_EQUAL(0, r.overrun);
        }
    }
    std::string out;
    LONGS_EQUAL(1, run_report(dir + "/records", dir + "/report", out));
    const std::string named = "ugv (step 23 of " + dir + "/records/ugv_2.csv: ";
    CHECK_TEXT(out.find(named) != std::string::npos, out.c_str());
    CHECK_TEXT(out.find("µs of CPU time, period 100000.0 µs)") != std::string::npos, out.c_str());
    CHECK_TEXT(out.find("OVER BUDGET") != std::string::npos, out.c_str());
    const std::string md = slurp(dir + "/report/report.md");
    CHECK(md.find("step 23, `" + dir + "/records/ugv_2.csv:27`") != std::string::npos);
}

TEST(NodeLoopTiming, AMalformedSlowStepRequestIsIgnoredWithADiagnostic) {
    const std::string dir = kOut + "/malformed";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
    for (const char* bad : {"ugv:2:23", "ugv:2:23:0", "ugv:2:23:999999", "ugv:2:x:250", "ugv:2:23:250ms", "UGV:2:23:250"}) {
        record_steps(dir + "/ugv_2.csv", bad);
        std::vector<std::string> header;
        for (const Row& r : read_rows(dir + "/ugv_2.csv", header)) LONGS_EQUAL_TEXT(0, r.overrun, bad);
    }
}

TEST(NodeLoopTiming, ALostSyncLeavesNoGapAndARepeatedOneNoRow) {
    // Ticks 7, 8, then 8 again (a copy or a replay), 10 (9 was lost), 10, 11: four steps, rows 0..3,
    // and the report reads them as a clean run.
    const std::string dir = kOut + "/lossy";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
    std::string timing_path = dir + "/ugv_4.csv";
    char* argv[] = {const_cast<char*>("test"), const_cast<char*>("--timing"), &timing_path[0], nullptr};
    const sim::CliArgs args(3, argv);
    sim::Scenario s;
    const hal::lnx::PosixClock clock;
    sim::NodeLoop loop(args, s, "ugv", 4, clock);
    int frames_seen = 0;
    for (std::uint32_t tick : {7u, 8u, 8u, 10u, 10u, 11u}) loop.step(sync_frame(tick), [&] { ++frames_seen; });
    LONGS_EQUAL(6, frames_seen);  // every frame still reaches the node, which refuses the repeats
    CHECK(loop.finish());
    std::vector<std::string> header;
    const std::vector<Row> rows = read_rows(timing_path, header);
    LONGS_EQUAL(4, rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) LONGS_EQUAL(static_cast<long>(i), rows[i].step);
    std::string out;
    LONGS_EQUAL_TEXT(0, run_report(dir, dir + "/report", out), out.c_str());
}

// The firmware's step clock (NodeLoop::step_clock(), what a node's StepStats read) shares the
// loop's reads of a step: its first read in a step is the record's CPU start, its last read the
// record's CPU end, so a node reports the interval the record judges; a step whose firmware
// reads the clock once (or not at all) ends on a fresh read, never before its start.
TEST(NodeLoopTiming, TheFirmwaresStepClockReadsTheRecordsInterval) {
    const std::string dir = kOut + "/shared_clock";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
    const std::string path = dir + "/ugv_4.csv";
    unsetenv("FLEET_TEST_SLOW_STEP");
    std::string timing_path = path;
    char* argv[] = {const_cast<char*>("test"), const_cast<char*>("--timing"), &timing_path[0], nullptr};
    const sim::CliArgs args(3, argv);
    sim::Scenario s;
    const hal::lnx::PosixClock clock;
    sim::NodeLoop loop(args, s, "ugv", 4, clock);
    const hal::Clock& step_clock = loop.step_clock();
    std::vector<std::uint64_t> first, last;
    for (std::uint32_t k = 0; k < 30; ++k) {
        loop.step(sync_frame(7 + k), [&] {
            const int reads = static_cast<int>(k % 3);  // 0, 1 or 2 reads, as a node's steps do
            std::uint64_t a = 0, b = 0;
            volatile double burn = 0;
            if (reads >= 1) a = static_cast<std::uint64_t>(step_clock.now_ns());
            for (int i = 0; i < 200000; ++i) burn = burn + i;
            if (reads >= 2) b = static_cast<std::uint64_t>(step_clock.now_ns());
            first.push_back(a);
            last.push_back(b);
        });
    }
    CHECK(loop.finish());
    std::vector<std::string> header;
    const std::vector<Row> rows = read_rows(path, header);
    LONGS_EQUAL(30, rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        CHECK(rows[k].cpu_end >= rows[k].cpu_start);
        if (k % 3 >= 1) CHECK(first[k] == rows[k].cpu_start);
        if (k % 3 == 2) CHECK(last[k] == rows[k].cpu_end);
    }
}

// On a CPU clock that counts scheduler ticks (User-Mode Linux's: its records are reported, not
// judged) a lockstep step starts on the CPU clock where the last one ended: one system call a
// step fewer. FLEET_TEST_CPU_RES_NS stands for such a clock's measured resolution. On the
// precise clock each step reads its own start.
TEST(NodeLoopTiming, OnATickCpuClockAStepStartsWhereTheLastEnded) {
    const std::string dir = kOut + "/tick_clock";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/records").c_str());
    setenv("FLEET_TEST_CPU_RES_NS", "10000000", 1);
    record_steps(dir + "/records/ugv_2.csv", "");
    unsetenv("FLEET_TEST_CPU_RES_NS");
    std::vector<std::string> header;
    const std::vector<Row> rows = read_rows(dir + "/records/ugv_2.csv", header);
    CHECK(header.at(1).find(" cpu_res_ns=10000000 ") != std::string::npos);
    LONGS_EQUAL(kSteps, rows.size());
    for (std::size_t k = 1; k < rows.size(); ++k) UNSIGNED_LONGS_EQUAL(rows[k - 1].cpu_end, rows[k].cpu_start);
    std::string out;
    LONGS_EQUAL_TEXT(0, run_report(dir + "/records", dir + "/report", out), out.c_str());
    CHECK_TEXT(out.find("judged on nothing") != std::string::npos, out.c_str());

    // The precise clock: the handling between steps (a frame each) shows between one step's end
    // and the next one's start.
    record_steps(dir + "/precise.csv", "");
    header.clear();
    const std::vector<Row> precise = read_rows(dir + "/precise.csv", header);
    int own_starts = 0;
    for (std::size_t k = 1; k < precise.size(); ++k) own_starts += precise[k].cpu_start > precise[k - 1].cpu_end ? 1 : 0;
    CHECK_TEXT(own_starts > 0, "every step started where the last ended on the precise clock");
}

namespace {
/// Forks a child that steps SYNC ticks 7..19 of node ugv 2 through a NodeLoop with
/// FLEET_TEST_KILL_AT_TICK set to `kill` and writes each tick it stepped to a pipe; returns the
/// child's wait status, the ticks it stepped in `stepped`.
int run_child(const char* kill, std::vector<long>& stepped) {
    int fd[2];
    CHECK_EQUAL(0, pipe(fd));
    const pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        setenv("FLEET_TEST_KILL_AT_TICK", kill, 1);
        char* argv[] = {const_cast<char*>("test"), nullptr};
        const sim::CliArgs args(1, argv);
        sim::Scenario s;
        const hal::lnx::PosixClock clock;
        sim::NodeLoop loop(args, s, "ugv", 2, clock);
        for (std::uint32_t tick = 7; tick < 20; ++tick) {
            loop.step(sync_frame(tick), [&] {
                const long t = tick;
                if (write(fd[1], &t, sizeof t) != static_cast<ssize_t>(sizeof t)) _exit(3);
            });
        }
        _exit(0);
    }
    close(fd[1]);
    long t = 0;
    while (read(fd[0], &t, sizeof t) == static_cast<ssize_t>(sizeof t)) stepped.push_back(t);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
}
}  // namespace

// FLEET_TEST_KILL_AT_TICK (test-only, kill_at_tick.hpp): the node dies by SIGKILL at the SYNC of
// that tick, before stepping it, whatever the speed of the run; a request for another node or a
// malformed one changes nothing.
TEST(NodeLoopTiming, ANodeAskedToDieAtATickDiesThereBeforeItsStep) {
    std::vector<long> stepped;
    const int status = run_child("ugv:2:12", stepped);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    LONGS_EQUAL(5, stepped.size());  // ticks 7..11
    LONGS_EQUAL(11, stepped.back());
    for (const char* other : {"ugv:3:12", "uav:2:12", "ugv:2", "ugv:2:x", "ugv:2:12t", "ugv:-1:12"}) {
        stepped.clear();
        const int st = run_child(other, stepped);
        CHECK_TEXT(WIFEXITED(st) && WEXITSTATUS(st) == 0, other);
        LONGS_EQUAL_TEXT(13, stepped.size(), other);  // every tick stepped
    }
}
