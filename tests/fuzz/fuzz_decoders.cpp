// Every generated decoder. Input: 2 bytes little-endian w, then the payload (DLC = min(8, n)).
// CAN ID = w mod 0x800; bit 11 of w: the harness writes the correct E2E CRC into byte 0, so
// the range checks behind the CRC are reached; bit 12: extended frame.
// Properties: the catalogue's decode_values of every family and the typed decode through
// core::Inbox<Msg>::offer agree on Ok; an accepted frame has finite values inside the DBC
// range, re-encodes, and the re-encoded frame decodes to the same values.
#include <cmath>

#include "core/e2e.hpp"
#include "core/inbox.hpp"
#include "fleet_can/catalogue.hpp"
#include "fleet_can/codecs.hpp"
#include "fuzz_common.hpp"

namespace {

using fleet::can::CodecStatus;
using fleet::can::FamilyInfo;

constexpr std::size_t kMax = fleet::can::kMaxSignalsPerFamily;

void check_values(const FamilyInfo& f, const double* v, std::uint8_t alive, std::uint8_t inst) {
    FUZZ_CHECK(inst < f.instances, "%s: instance %u", f.name, inst);
    FUZZ_CHECK(alive < 16, "%s: alive counter %u", f.name, alive);
    for (std::size_t k = 0; k < f.signal_count; ++k) {
        const auto& s = f.signals[k];
        FUZZ_CHECK(std::isfinite(v[k]), "%s.%s not finite", f.name, s.name);
        FUZZ_CHECK(v[k] >= s.minimum - 1e-4 && v[k] <= s.maximum + 1e-4, "%s.%s = %g outside [%g, %g]", f.name, s.name,
                   v[k], s.minimum, s.maximum);
    }
}

// Result of the catalogue decode of the family that owns the frame's ID.
struct Generic {
    const FamilyInfo* family = nullptr;
    CodecStatus status = CodecStatus::WrongId;
    double v[kMax] = {};
    std::uint8_t alive = 0, inst = 0;
};

template <class Msg>
void typed(const hal::CanFrame& frame, const Generic& g) {
    fleet::core::Inbox<Msg> inbox;
    fleet::core::RejectCounters rejects;
    const CodecStatus st = inbox.offer(frame, rejects);
    const bool mine = g.family != nullptr && g.family->base_id == Msg::kBaseId;
    if (!mine) {
        FUZZ_CHECK(st == CodecStatus::WrongId, "%s accepted a foreign frame 0x%03X (status %d)", Msg::kName,
                   frame.id, static_cast<int>(st));
        FUZZ_CHECK(inbox.received_mask() == 0, "%s stored a foreign frame", Msg::kName);
        return;
    }
    FUZZ_CHECK((st == CodecStatus::Ok) == (g.status == CodecStatus::Ok), "%s: typed %d vs catalogue %d", Msg::kName,
               static_cast<int>(st), static_cast<int>(g.status));
    if (st != CodecStatus::Ok) {
        FUZZ_CHECK(inbox.received_mask() == 0, "%s stored a rejected frame", Msg::kName);
        return;
    }
    FUZZ_CHECK(inbox.has(g.inst), "%s: accepted but not stored", Msg::kName);
    const Msg m = inbox.latest(g.inst);
    hal::CanFrame again;
    const CodecStatus enc = fleet::can::encode(m, g.inst, again);
    FUZZ_CHECK(enc == CodecStatus::Ok, "%s: decoded value does not re-encode (%s)", Msg::kName,
               fleet::core::codec_status_name(enc));
    double v[kMax] = {};
    std::uint8_t alive = 0, inst = 0;
    FUZZ_CHECK(g.family->decode_values(again, v, alive, inst) == CodecStatus::Ok, "%s: re-encoded frame rejected",
               Msg::kName);
    FUZZ_CHECK(alive == g.alive && inst == g.inst, "%s: alive/instance changed", Msg::kName);
    for (std::size_t k = 0; k < g.family->signal_count; ++k) {
        const double tol = 0.5 * g.family->signals[k].factor;
        FUZZ_CHECK(std::fabs(v[k] - g.v[k]) <= tol, "%s.%s: %.9g re-decodes as %.9g", Msg::kName,
                   g.family->signals[k].name, g.v[k], v[k]);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    fuzz::Bytes in(data, size);
    const std::uint16_t w = in.u16();
    hal::CanFrame frame;
    frame.id = w % 0x800u;
    frame.extended = (w & 0x1000u) != 0;
    frame.dlc = static_cast<std::uint8_t>(in.left() < 8 ? in.left() : 8);
    for (std::uint8_t i = 0; i < frame.dlc; ++i) frame.data[i] = in.u8();
    if ((w & 0x0800u) && frame.dlc > 0) frame.data[0] = fleet::core::e2e_crc(frame.id, frame.data, frame.dlc);

    Generic g;
    for (const FamilyInfo& f : fleet::can::kFamilies) {
        double v[kMax] = {};
        std::uint8_t alive = 0, inst = 0;
        const CodecStatus st = f.decode_values(frame, v, alive, inst);
        const bool owns = !frame.extended && frame.id >= f.base_id && frame.id < f.base_id + f.instances;
        if (!owns) {
            FUZZ_CHECK(st == CodecStatus::WrongId, "%s accepted foreign ID 0x%03X (status %d)", f.name, frame.id,
                       static_cast<int>(st));
            continue;
        }
        FUZZ_CHECK(g.family == nullptr, "two families own 0x%03X", frame.id);
        g.family = &f;
        g.status = st;
        if (st != CodecStatus::Ok) continue;
        check_values(f, v, alive, inst);
        FUZZ_CHECK(inst == frame.id - f.base_id, "%s: instance %u for 0x%03X", f.name, inst, frame.id);
        for (std::size_t k = 0; k < kMax; ++k) g.v[k] = v[k];
        g.alive = alive;
        g.inst = inst;
    }
    FUZZ_CHECK(g.family == fleet::can::find_family(frame.id) || frame.extended, "find_family disagrees for 0x%03X",
               frame.id);

#define FUZZ_TYPED(T) typed<fleet::can::T>(frame, g);
    FLEET_CAN_FAMILIES(FUZZ_TYPED)
#undef FUZZ_TYPED
    return 0;
}
