// main() of the replay images fleet_uav_qemu, fleet_ugv_qemu, fleet_monitor_qemu (the role
// is fixed at compile time: FLEET_QEMU_ROLE_UAV / _UGV / _MONITOR, so each image links only
// its own node). Files in QEMU's working directory: config.bin, input.bin in; output.bin,
// steps.bin, summary.txt out (formats: replay/replay_file.hpp). The summary is also printed
// on QEMU's stdout; the exit status is the session's (replay/replay_session.hpp).
#include "qemu_mps2/calibration.hpp"
#include "qemu_mps2/icount_clock.hpp"
#include "qemu_mps2/semihosting.hpp"
#include "replay/replay_session.hpp"

namespace {
using qemu_mps2::semihost::File;
std::uint8_t buffers[6][File::kBufferBytes];
File config_file(buffers[0]), validate_file(buffers[1]), input_file(buffers[2]), output_file(buffers[3]),
    steps_file(buffers[4]), summary_file(buffers[5]);
char summary_text[4096];

constexpr const char* kImage =
#if defined(FLEET_QEMU_ROLE_UAV)
    "fleet_uav_qemu";
#elif defined(FLEET_QEMU_ROLE_UGV)
    "fleet_ugv_qemu";
#elif defined(FLEET_QEMU_ROLE_MONITOR)
    "fleet_monitor_qemu";
#else
#error "define the image's role"
#endif
}  // namespace

int main() {
    using namespace fleet::replay;
    namespace sh = qemu_mps2::semihost;
    fleet::core::TextBuffer summary(summary_text, sizeof summary_text);
    summary.add("executable=").add(kImage).add("\nclock=cmsdk_timer0\n");
    qemu_mps2::format_calibration(qemu_mps2::calibrate(), summary);

    Runners runners;
#if defined(FLEET_QEMU_ROLE_UAV)
    runners.uav = run_uav;
#elif defined(FLEET_QEMU_ROLE_UGV)
    runners.ugv = run_ugv;
#else
    runners.monitor = run_monitor;
#endif
    int code = kExitBadConfig;
    if (!config_file.open("config.bin", sh::kModeReadBinary) || !validate_file.open("input.bin", sh::kModeReadBinary) ||
        !input_file.open("input.bin", sh::kModeReadBinary) || !output_file.open("output.bin", sh::kModeWriteBinary) ||
        !steps_file.open("steps.bin", sh::kModeWriteBinary)) {
        summary.add("error=cannot open config.bin, input.bin, output.bin or steps.bin\n");
    } else {
        static qemu_mps2::IcountClock clock(qemu_mps2::timer0());
        code = replay_session(SessionIo{config_file, validate_file, input_file, output_file, steps_file}, runners,
                              clock, summary);
        if (!output_file.close() || !steps_file.close()) code = code == kExitOk ? kExitOutputFailed : code;
    }
    summary.add("exit=").add(static_cast<std::uint32_t>(code)).add("\n");
    if (summary_file.open("summary.txt", sh::kModeWriteBinary)) {
        std::size_t n = 0;
        while (summary_text[n] != '\0') ++n;
        summary_file.write(reinterpret_cast<const std::uint8_t*>(summary_text), n);
        summary_file.close();
    }
    sh::write0(summary_text);
    sh::exit(static_cast<std::uint32_t>(code));
}
