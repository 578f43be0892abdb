// Writes test vectors for the canmatrix cross-check: every message of the DBC at its
// range limits, mid-range and random values, encoded by the generated C++ codecs.
//   codec_vectors FRAMES.log VALUES.json
// FRAMES.log is candump -L format; VALUES.json lists, per line of the log, the family,
// the intended physical values and the values the C++ decoder returns.
#include <cstdio>
#include <random>

#include "candump/candump_format.hpp"
#include "fleet_can/catalogue.hpp"

using fleet::can::CodecStatus;
using fleet::can::FamilyInfo;
using fleet::can::kMaxSignalsPerFamily;

namespace {

void pick(const FamilyInfo& f, int pattern, std::mt19937_64& rng, double* v) {
    for (std::size_t k = 0; k < f.signal_count; ++k) {
        const auto& s = f.signals[k];
        const bool integer = s.factor == 1.0 && s.offset == 0.0;
        if (pattern == 0) v[k] = s.minimum;
        else if (pattern == 1) v[k] = s.maximum;
        else if (pattern == 2) v[k] = (k % 2 == 0) ? s.maximum : s.minimum;
        else if (integer) v[k] = static_cast<double>(std::uniform_int_distribution<std::int64_t>(s.raw_min, s.raw_max)(rng));
        else v[k] = std::uniform_real_distribution<double>(s.minimum, s.maximum)(rng);
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s FRAMES.log VALUES.json\n", argv[0]);
        return 2;
    }
    std::FILE* log = std::fopen(argv[1], "w");
    std::FILE* json = std::fopen(argv[2], "w");
    if (log == nullptr || json == nullptr) {
        std::perror("codec_vectors: open");
        return 1;
    }
    std::mt19937_64 rng(7u);
    std::fprintf(json, "[\n");
    bool first = true;
    hal::TimeNs t = 1765000000ull * hal::kNsPerS;
    for (const FamilyInfo& f : fleet::can::kFamilies) {
        for (std::uint8_t inst = 0; inst < f.instances; ++inst) {
            for (int pattern = 0; pattern < 8; ++pattern) {
                double v[kMaxSignalsPerFamily], d[kMaxSignalsPerFamily];
                pick(f, pattern, rng, v);
                const std::uint8_t alive = static_cast<std::uint8_t>((inst + pattern) % 16);
                hal::CanFrame frame;
                std::uint8_t alive_back = 0, inst_back = 0;
                if (f.encode_values(v, alive, inst, frame) != CodecStatus::Ok ||
                    f.decode_values(frame, d, alive_back, inst_back) != CodecStatus::Ok) {
                    std::fprintf(stderr, "codec_vectors: %s[%u] pattern %d failed to round-trip\n", f.name, inst, pattern);
                    return 1;
                }
                char line[fleet::sim::kCandumpLineMax];
                if (fleet::sim::format_candump_line(line, sizeof line, t, "vcan0", frame) == 0) return 1;
                std::fprintf(log, "%s\n", line);
                t += 1000;
                std::fprintf(json, "%s{\"family\": \"%s\", \"instance\": %u, \"alive\": %u, \"signals\": {",
                             first ? "" : ",\n", f.name, inst, alive);
                for (std::size_t k = 0; k < f.signal_count; ++k) {
                    std::fprintf(json, "%s\"%s\": [%.17g, %.17g]", k ? ", " : "", f.signals[k].name, v[k], d[k]);
                }
                std::fprintf(json, "}}");
                first = false;
            }
        }
    }
    std::fprintf(json, "\n]\n");
    std::fclose(log);
    std::fclose(json);
    return 0;
}
