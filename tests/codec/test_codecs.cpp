// Generated codecs, checked generically over every family and vehicle index of the DBC
// through the catalogue: round trips at the range limits and at random values, and every
// kind of bad input (out of range, NaN, wrong DLC, wrong ID, corrupted bits, bad raw).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "CppUTest/TestHarness.h"
#include "fleet_can/catalogue.hpp"

using fleet::can::CodecStatus;
using fleet::can::FamilyInfo;
using fleet::can::kFamilies;
using fleet::can::kMaxSignalsPerFamily;
using fleet::can::SignalInfo;

namespace {

// Decoded value may differ from the encoded one by half a quantisation step, plus float
// rounding of the physical value (24-bit mantissa).
double tolerance(const SignalInfo& s, double value) { return 0.5 * s.factor * 1.001 + std::fabs(value) * 2e-7; }

void mid_values(const FamilyInfo& f, double* v) {
    for (std::size_t k = 0; k < f.signal_count; ++k) {
        const SignalInfo& s = f.signals[k];
        v[k] = s.offset + s.factor * static_cast<double>((s.raw_min + s.raw_max) / 2);
    }
}

void check_round_trip(const FamilyInfo& f, std::uint8_t instance, const double* in, std::uint8_t alive) {
    hal::CanFrame frame;
    LONGS_EQUAL(static_cast<long>(CodecStatus::Ok), static_cast<long>(f.encode_values(in, alive, instance, frame)));
    LONGS_EQUAL(f.base_id + instance, frame.id);
    LONGS_EQUAL(f.dlc, frame.dlc);
    double out[kMaxSignalsPerFamily];
    std::uint8_t alive_out = 0xFF, instance_out = 0xFF;
    LONGS_EQUAL(static_cast<long>(CodecStatus::Ok),
                static_cast<long>(f.decode_values(frame, out, alive_out, instance_out)));
    LONGS_EQUAL(instance, instance_out);
    LONGS_EQUAL(alive % 16, alive_out);
    for (std::size_t k = 0; k < f.signal_count; ++k) {
        DOUBLES_EQUAL(in[k], out[k], tolerance(f.signals[k], in[k]));
    }
}

}  // namespace

TEST_GROUP(Codecs){};

TEST(Codecs, CatalogueCoversTheWholeDbc) {
    std::size_t messages = 0;
    for (const FamilyInfo& f : kFamilies) messages += f.instances;
    LONGS_EQUAL(fleet::can::kMessageCount, messages);
    CHECK(fleet::can::kFamilyCount >= 20u);
}

TEST(Codecs, RoundTripAtRangeLimitsForEveryMessage) {
    for (const FamilyInfo& f : kFamilies) {
        for (std::uint8_t inst = 0; inst < f.instances; ++inst) {
            for (int corner = 0; corner < 3; ++corner) {
                double v[kMaxSignalsPerFamily];
                for (std::size_t k = 0; k < f.signal_count; ++k) {
                    const SignalInfo& s = f.signals[k];
                    // Alternate min/max across signals so neighbouring bit fields see both extremes.
                    const bool high = (corner == 2) ? (k % 2 == 0) : (corner == 1);
                    v[k] = high ? s.maximum : s.minimum;
                }
                check_round_trip(f, inst, v, static_cast<std::uint8_t>(inst + corner));
            }
        }
    }
}

TEST(Codecs, RoundTripAtRandomValues) {
    std::mt19937_64 rng(20261214u);
    for (const FamilyInfo& f : kFamilies) {
        for (int trial = 0; trial < 500; ++trial) {
            double v[kMaxSignalsPerFamily];
            for (std::size_t k = 0; k < f.signal_count; ++k) {
                const SignalInfo& s = f.signals[k];
                const bool integer = s.factor == 1.0 && s.offset == 0.0;
                if (integer) {
                    std::uniform_int_distribution<std::int64_t> d(s.raw_min, s.raw_max);
                    v[k] = static_cast<double>(d(rng));
                } else {
                    std::uniform_real_distribution<double> d(s.minimum, s.maximum);
                    v[k] = d(rng);
                }
            }
            check_round_trip(f, static_cast<std::uint8_t>(trial % f.instances), v,
                             static_cast<std::uint8_t>(trial));
        }
    }
}

TEST(Codecs, ResolutionMeetsDesign) {
    // docs/design.md §5: positions <= 2 mm, velocities <= 1 mm/s.
    for (const FamilyInfo& f : kFamilies) {
        for (std::size_t k = 0; k < f.signal_count; ++k) {
            const SignalInfo& s = f.signals[k];
            if (std::strcmp(s.unit, "m") == 0 && std::strstr(s.name, "Pos") != nullptr) CHECK(s.factor <= 0.002);
            if (std::strcmp(s.unit, "m/s") == 0) CHECK(s.factor <= 0.001);
        }
    }
}

TEST(Codecs, OutOfRangeAndNonFiniteValuesAreRejectedNotWrapped) {
    for (const FamilyInfo& f : kFamilies) {
        for (std::size_t k = 0; k < f.signal_count; ++k) {
            const SignalInfo& s = f.signals[k];
            const double bad[] = {s.maximum + s.factor, s.minimum - s.factor,
                                  std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::infinity()};
            for (double b : bad) {
                // A saturating field sends its ends instead (test_can_plan); NaN is refused by all.
                if (s.saturates && !std::isnan(b)) continue;
                double v[kMaxSignalsPerFamily];
                mid_values(f, v);
                v[k] = b;
                hal::CanFrame frame;
                frame.id = 0x7FF;  // sentinel: encode must leave the frame untouched on error
                const CodecStatus st = f.encode_values(v, 0, 0, frame);
                CHECK(st == CodecStatus::OutOfRange || st == CodecStatus::NotFinite);
                LONGS_EQUAL(0x7FF, frame.id);
            }
        }
    }
}

TEST(Codecs, NanIsReportedAsNotFinite) {
    fleet::can::UavSetpoint m;
    m.vel_x_mps = std::numeric_limits<float>::quiet_NaN();
    hal::CanFrame frame;
    CHECK(CodecStatus::NotFinite == fleet::can::encode(m, 0, frame));
    m.vel_x_mps = -std::numeric_limits<float>::infinity();
    CHECK(CodecStatus::NotFinite == fleet::can::encode(m, 0, frame));
}

TEST(Codecs, InstanceBeyondTheFleetIsRejected) {
    fleet::can::UgvState m;
    hal::CanFrame frame;
    CHECK(CodecStatus::WrongId == fleet::can::encode(m, fleet::can::UgvState::kInstances, frame));
}

TEST(Codecs, WrongDlcWrongIdAndExtendedFramesAreRejected) {
    for (const FamilyInfo& f : kFamilies) {
        double v[kMaxSignalsPerFamily], out[kMaxSignalsPerFamily];
        mid_values(f, v);
        hal::CanFrame good;
        CHECK(CodecStatus::Ok == f.encode_values(v, 3, 0, good));
        std::uint8_t alive = 0, inst = 0;
        for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
            if (dlc == f.dlc) continue;
            hal::CanFrame bad = good;
            bad.dlc = dlc;
            CHECK(CodecStatus::WrongDlc == f.decode_values(bad, out, alive, inst));
        }
        hal::CanFrame below = good;
        below.id = f.base_id - 1;
        CHECK(CodecStatus::WrongId == f.decode_values(below, out, alive, inst));
        hal::CanFrame above = good;
        above.id = f.base_id + f.instances;
        CHECK(CodecStatus::WrongId == f.decode_values(above, out, alive, inst));
        hal::CanFrame ext = good;
        ext.extended = true;
        CHECK(CodecStatus::WrongId == f.decode_values(ext, out, alive, inst));
    }
}

TEST(Codecs, EveryCorruptedBitIsCaughtByTheCrc) {
    for (const FamilyInfo& f : kFamilies) {
        double v[kMaxSignalsPerFamily], out[kMaxSignalsPerFamily];
        mid_values(f, v);
        hal::CanFrame good;
        CHECK(CodecStatus::Ok == f.encode_values(v, 9, 0, good));
        for (int bit = 0; bit < 8 * f.dlc; ++bit) {
            hal::CanFrame bad = good;
            bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
            std::uint8_t alive = 0, inst = 0;
            CHECK(CodecStatus::BadCrc == f.decode_values(bad, out, alive, inst));
        }
    }
}

TEST(Codecs, FrameReplayedUnderAnotherVehiclesIdFailsTheCrc) {
    fleet::can::UavState s;
    s.pos_x_m = 12.5f;
    s.pos_y_m = 80.25f;
    hal::CanFrame frame;
    CHECK(CodecStatus::Ok == fleet::can::encode(s, 1, frame));
    frame.id = fleet::can::UavState::kBaseId + 2;
    fleet::can::UavState out;
    std::uint8_t inst = 0;
    CHECK(CodecStatus::BadCrc == fleet::can::decode(frame, out, inst));
}

TEST(Codecs, RawValueBeyondDbcMaximumWithValidCrcIsOutOfRange) {
    // A sender with a different (wrong) DBC could emit raw values the field can hold
    // but the DBC forbids; the decoder must not pass them on.
    int exercised = 0;
    for (const FamilyInfo& f : kFamilies) {
        for (std::size_t k = 0; k < f.signal_count; ++k) {
            const SignalInfo& s = f.signals[k];
            const std::int64_t field_max = s.is_signed ? (1ll << (s.length - 1)) - 1 : (1ll << s.length) - 1;
            if (s.raw_max >= field_max) continue;
            double v[kMaxSignalsPerFamily], out[kMaxSignalsPerFamily];
            mid_values(f, v);
            hal::CanFrame frame;
            CHECK(CodecStatus::Ok == f.encode_values(v, 0, 0, frame));
            std::uint64_t bits = 0;
            for (int i = 0; i < frame.dlc; ++i) bits |= static_cast<std::uint64_t>(frame.data[i]) << (8 * i);
            const std::uint64_t mask = ((1ull << s.length) - 1ull) << s.start;
            bits = (bits & ~mask) | ((static_cast<std::uint64_t>(s.raw_max + 1) << s.start) & mask);
            for (int i = 0; i < frame.dlc && i < 8; ++i) frame.data[i] = static_cast<std::uint8_t>(bits >> (8 * i));
            frame.data[0] = fleet::core::e2e_crc(frame.id, frame.data, frame.dlc);
            std::uint8_t alive = 0, inst = 0;
            CHECK(CodecStatus::OutOfRange == f.decode_values(frame, out, alive, inst));
            ++exercised;
        }
    }
    CHECK(exercised > 10);
}

TEST(Codecs, FailedDecodeLeavesTheOutputUntouched) {
    fleet::can::UgvSetpoint m;
    m.vel_x_mps = 1.5f;
    hal::CanFrame frame;
    CHECK(CodecStatus::Ok == fleet::can::encode(m, 4, frame));
    frame.data[3] ^= 0x40u;
    fleet::can::UgvSetpoint out;
    out.vel_x_mps = -7.0f;
    std::uint8_t inst = 99;
    CHECK(CodecStatus::BadCrc == fleet::can::decode(frame, out, inst));
    DOUBLES_EQUAL(-7.0, out.vel_x_mps, 0.0);
    LONGS_EQUAL(99, inst);
}
