// Random bytes on every identifier of the DBC: a decoder must never crash, never read
// past the frame, and whatever it accepts must be finite and inside the DBC range.
// Frames with a correct CRC are forged too, so the range checks behind the CRC run.
#include <cmath>
#include <cstdint>
#include <random>

#include "CppUTest/TestHarness.h"
#include "fleet_can/catalogue.hpp"

using fleet::can::CodecStatus;
using fleet::can::FamilyInfo;

TEST_GROUP(CodecGarbage){};

TEST(CodecGarbage, RandomFramesAreRejectedOrDecodeInsideTheirRange) {
    std::mt19937 rng(4242u);
    long accepted = 0, rejected = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        const FamilyInfo& f = fleet::can::kFamilies[static_cast<std::size_t>(rng()) % fleet::can::kFamilyCount];
        hal::CanFrame frame;
        frame.id = f.base_id + static_cast<std::uint32_t>(rng() % (f.instances + 1u));  // one ID past the family too
        frame.dlc = static_cast<std::uint8_t>((trial % 3 == 0) ? rng() % 9u : f.dlc);
        for (auto& b : frame.data) b = static_cast<std::uint8_t>(rng());
        if (trial % 2 == 0 && frame.dlc > 0) frame.data[0] = fleet::core::e2e_crc(frame.id, frame.data, frame.dlc);
        double v[fleet::can::kMaxSignalsPerFamily];
        std::uint8_t alive = 0, inst = 0;
        const CodecStatus st = f.decode_values(frame, v, alive, inst);
        if (st != CodecStatus::Ok) {
            ++rejected;
            continue;
        }
        ++accepted;
        CHECK(inst < f.instances);
        CHECK(alive < 16);
        for (std::size_t k = 0; k < f.signal_count; ++k) {
            CHECK(std::isfinite(v[k]));
            CHECK(v[k] >= f.signals[k].minimum - 1e-4 && v[k] <= f.signals[k].maximum + 1e-4);
        }
    }
    CHECK(accepted > 1000);  // the forged-CRC half must reach the range checks
    CHECK(rejected > 100000);
}
