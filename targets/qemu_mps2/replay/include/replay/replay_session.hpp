#pragma once
// A whole replay run once the files are open, shared by the QEMU images and the host twin:
// read the config, check the input end to end (validation pass), replay it through the
// role's node, close the outputs, report. Exit codes (also the image's semihosting exit):
//   0 ok, 2 bad config, 3 bad input, 4 an output file failed, 5 role not in this image.
#include <cstdint>

#include "hal/clock.hpp"
#include "core/text_buffer.hpp"
#include "replay/byte_stream.hpp"
#include "replay/replay_run.hpp"

namespace fleet::replay {

using RunFn = RunStatus (*)(const ReplayConfig&, ReplayReader&, ReplayWriter&, ReplayWriter&, const hal::Clock&,
                            RunReport&);

/// The roles an executable can run (an image links only its own; the host twin all three).
struct Runners {
    RunFn uav = nullptr;
    RunFn ugv = nullptr;
    RunFn monitor = nullptr;
};

struct SessionIo {
    ByteSource& config;    ///< config.bin
    ByteSource& validate;  ///< input.bin, first pass
    ByteSource& input;     ///< input.bin, second pass (replayed)
    ByteSink& output;      ///< output.bin: the frames the node sent
    ByteSink& steps;       ///< steps.bin: one record per step
};

constexpr int kExitOk = 0;
constexpr int kExitBadConfig = 2;
constexpr int kExitBadInput = 3;
constexpr int kExitOutputFailed = 4;
constexpr int kExitWrongRole = 5;

/// Runs the session; appends "key=value" lines to `summary`. Returns the exit code.
int replay_session(const SessionIo& io, const Runners& runners, const hal::Clock& cpu_clock,
                   core::TextBuffer& summary);

}  // namespace fleet::replay
