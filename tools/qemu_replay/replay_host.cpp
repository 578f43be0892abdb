// fleet_replay_host --dir DIR [--clock counter|monotonic]
// The host twin of the QEMU images: the same replay session (replay/replay_session.hpp) on
// the same files - DIR/config.bin and DIR/input.bin in; DIR/output.bin, DIR/steps.bin and
// DIR/summary.txt out. The node's CPU clock is a counter that advances 1 ns per reading
// (default: step times stay below 1 µs, so the status frames carry the same zeros as in the
// in-process mission) or CLOCK_MONOTONIC (host timing; the status frames' step-time fields
// then differ).
#include <cstdio>
#include <cstring>
#include <string>

#include "file_stream.hpp"
#include "hal/linux/posix_clock.hpp"
#include "replay/replay_session.hpp"

namespace {
class CountingClock final : public hal::Clock {
public:
    hal::TimeNs now_ns() const override { return ++now_; }
    void sleep_until_ns(hal::TimeNs deadline_ns) override {
        if (now_ < deadline_ns) now_ = deadline_ns;
    }

private:
    mutable hal::TimeNs now_ = 0;
};
}  // namespace

int main(int argc, char** argv) {
    using namespace fleet::replay;
    std::string dir, clock_name = "counter";
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
        else if (!std::strcmp(argv[i], "--clock")) clock_name = argv[i + 1];
        else dir.clear(), i = argc;
    }
    if (dir.empty() || (clock_name != "counter" && clock_name != "monotonic")) {
        std::fprintf(stderr, "usage: fleet_replay_host --dir DIR [--clock counter|monotonic]\n");
        return 64;
    }
    const std::string p = dir + "/";
    FileSource config((p + "config.bin").c_str()), validate((p + "input.bin").c_str()), input((p + "input.bin").c_str());
    FileSink output((p + "output.bin").c_str()), steps((p + "steps.bin").c_str());
    if (!config.is_open() || !validate.is_open() || !output.is_open() || !steps.is_open()) {
        std::fprintf(stderr, "fleet_replay_host: cannot open the files in %s\n", dir.c_str());
        return kExitBadConfig;
    }
    CountingClock counter;
    hal::lnx::PosixClock monotonic;
    const hal::Clock& clock = clock_name == "counter" ? static_cast<const hal::Clock&>(counter) : monotonic;
    static char text[4096];
    fleet::core::TextBuffer summary(text, sizeof text);
    summary.add("executable=fleet_replay_host\nclock=").add(clock_name.c_str()).add("\n");
    const Runners runners{run_uav, run_ugv, run_monitor};
    int code = replay_session(SessionIo{config, validate, input, output, steps}, runners, clock, summary);
    if (!output.close() || !steps.close()) code = code == kExitOk ? kExitOutputFailed : code;
    summary.add("exit=").add(static_cast<std::uint32_t>(code)).add("\n");
    FileSink out((p + "summary.txt").c_str());
    out.write(reinterpret_cast<const std::uint8_t*>(text), std::strlen(text));
    std::fputs(text, stdout);
    return code;
}
