// candump -L line parser. Input: one line (NUL-terminated copy; an embedded NUL ends it).
// Properties: an accepted frame is valid; format_candump_line writes it back and the
// parser reads that line as the same frame and time (to the microsecond).
#include <cstring>
#include <vector>

#include "candump/candump_format.hpp"
#include "fuzz_common.hpp"

namespace {

bool same(const hal::CanFrame& a, const hal::CanFrame& b) {
    return a.id == b.id && a.dlc == b.dlc && a.extended == b.extended && std::memcmp(a.data, b.data, a.dlc) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<char> line(data, data + size);
    line.push_back('\0');
    hal::TimeNs t = 0;
    hal::CanFrame f;
    f.data[0] = 0xA5;
    const hal::CanFrame before = f;
    if (!fleet::sim::parse_candump_line(line.data(), t, f)) {
        FUZZ_CHECK(same(f, before) && f.data[0] == 0xA5, "rejected line changed the frame");
        return 0;
    }
    FUZZ_CHECK(hal::frame_is_valid(f), "accepted an invalid frame (id 0x%X dlc %u)", f.id, f.dlc);

    char out[fleet::sim::kCandumpLineMax];
    const std::size_t n = fleet::sim::format_candump_line(out, sizeof out, t, "vcan0", f);
    FUZZ_CHECK(n > 0 && n < sizeof out, "an accepted frame does not format (t %llu)",
               static_cast<unsigned long long>(t));
    hal::TimeNs t2 = 0;
    hal::CanFrame g;
    FUZZ_CHECK(fleet::sim::parse_candump_line(out, t2, g), "own line rejected: %s", out);
    FUZZ_CHECK(same(f, g), "frame changed through format/parse: %s", out);
    FUZZ_CHECK(t2 == t - t % hal::kNsPerUs, "time %llu read back as %llu: %s", static_cast<unsigned long long>(t),
               static_cast<unsigned long long>(t2), out);
    return 0;
}
