#!/usr/bin/python3
"""Generates the C++ CAN codecs from the DBC (read with Debian's canmatrix).

  generate_codecs.py FLEET.dbc OUT_DIR

writes OUT_DIR/fleet_can/codecs.hpp      firmware: structs of physical values, encode/decode,
                                          range/DLC/CRC checks; float only, no allocation
       OUT_DIR/fleet_can/catalogue.hpp   host: per-family signal tables and encode/decode
                                          through arrays of doubles (tests, logging, tools)
       OUT_DIR/fleet_can/secoc_plan.hpp  firmware: which IDs are SecOC-protected and the ID of
                                          each one's authenticator (attribute SecOcAuthOf)

Messages are grouped into families by the DBC attributes FleetFamily/FleetInstance:
one struct per family, the instance index selects the CAN ID (base + index).
"""
import math
import re
import sys
from pathlib import Path

import logging

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # silences its optional-format notices
import canmatrix.formats

E2E = ("Crc8", "AliveCounter")
UNIT_SUFFIX = {"m": "_m", "m/s": "_mps", "us": "_us", "ms": "_ms", "s": "_s", "": ""}


def snake(name):
    return re.sub(r"(?<=[a-z0-9])([A-Z])", r"_\1", name).lower()


def camel_type(family):
    """UAV_SignalDet -> UavSignalDet."""
    return "".join(p.capitalize() if p.isupper() else p[0].upper() + p[1:] for p in family.split("_"))


def flt(x):
    """A float literal that round-trips the DBC value."""
    return repr(float(x)) + "f"


class Sig:
    def __init__(self, s):
        self.name = s.name
        self.start = int(s.start_bit)
        self.length = int(s.size)
        self.signed = bool(s.is_signed)
        self.factor = float(s.factor)
        self.offset = float(s.offset)
        self.minimum = float(s.min)
        self.maximum = float(s.max)
        self.unit = s.unit or ""
        if self.unit not in UNIT_SUFFIX:
            raise ValueError(f"{s.name}: unit '{self.unit}' has no field-name suffix")
        self.field = snake(self.name) + UNIT_SUFFIX[self.unit]
        self.integer = self.factor == 1.0 and self.offset == 0.0
        # Exact raw bounds from the physical ones (computed here, in double).
        self.raw_min = math.ceil((self.minimum - self.offset) / self.factor - 1e-6)
        self.raw_max = math.floor((self.maximum - self.offset) / self.factor + 1e-6)
        lo = -(1 << (self.length - 1)) if self.signed else 0
        hi = (1 << (self.length - 1)) - 1 if self.signed else (1 << self.length) - 1
        if not (lo <= self.raw_min <= self.raw_max <= hi):
            raise ValueError(f"{s.name}: [{self.minimum}, {self.maximum}] does not fit {self.length} bits")

    def ctype(self):
        if not self.integer:
            return "float"
        if self.length == 1:
            return "bool"
        for bits in (8, 16, 32):
            if self.length <= bits:
                return ("std::int%d_t" if self.signed else "std::uint%d_t") % bits
        return "std::uint64_t"

    def ctype_range(self):
        t = self.ctype()
        if t == "bool":
            return 0, 1
        bits = int(re.search(r"\d+", t).group())
        return (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if self.signed else (0, (1 << bits) - 1)

    def field_range(self):
        n = self.length
        return (-(1 << (n - 1)), (1 << (n - 1)) - 1) if self.signed else (0, (1 << n) - 1)

    def range_checks(self, expr, bounds):
        """C++ conditions that reject expr outside [raw_min, raw_max], omitting ones `bounds` make moot."""
        lo, hi = bounds
        out = []
        if self.raw_min > lo:
            out.append(f"{expr} < {self.raw_min}LL")
        if self.raw_max < hi:
            out.append(f"{expr} > {self.raw_max}LL")
        return out

    def key(self):
        return (self.name, self.start, self.length, self.signed, self.factor, self.offset,
                self.minimum, self.maximum, self.unit)


class Family:
    def __init__(self, name):
        self.name = name
        self.type = camel_type(name)
        self.members = []  # (instance, frame)

    def finish(self):
        self.members.sort(key=lambda m: m[0])
        first = self.members[0][1]
        self.base_id = first.arbitration_id.id - self.members[0][0]
        self.dlc = int(first.size)
        self.cycle_ms = int(first.attributes.get("GenMsgCycleTime", 0))
        self.event = first.attributes.get("GenMsgSendType", "Cyclic") == "Event"
        self.comment = (first.comment or "").replace("*/", "* /")
        sigs = sorted((Sig(s) for s in first.signals), key=lambda s: s.start)
        names = [s.name for s in sigs[:2]]
        if tuple(names) != E2E or sigs[0].start != 0 or sigs[1].start != 8:
            raise ValueError(f"{self.name}: frames must start with Crc8 (bit 0) and AliveCounter (bit 8)")
        self.payload = sigs[2:]
        for k, (inst, fr) in enumerate(self.members):
            if inst != k or fr.arbitration_id.id != self.base_id + k:
                raise ValueError(f"{self.name}: instances must be 0..n-1 on consecutive IDs")
            if fr.arbitration_id.extended:
                raise ValueError(f"{fr.name}: only 11-bit identifiers are used")
            other = sorted((Sig(s) for s in fr.signals), key=lambda s: s.start)
            if [s.key() for s in other] != [s.key() for s in sigs] or int(fr.size) != self.dlc:
                raise ValueError(f"{fr.name}: layout differs from {self.members[0][1].name}")
        bits = 12
        for s in self.payload:
            if s.start < bits:
                raise ValueError(f"{self.name}.{s.name} overlaps the previous field")
            bits = s.start + s.length
        if bits > 8 * self.dlc:
            raise ValueError(f"{self.name}: fields need {bits} bits, DLC is {self.dlc}")
        return self


def load_families(dbc_path):
    """(codec families, SecOC pairs): authenticator frames get no codec (firmware/core/secoc.hpp
    packs them); each becomes a (protected base, authenticator base, instances) pair."""
    db = canmatrix.formats.loadp_flat(str(dbc_path))
    fams, auth = {}, {}
    for fr in db.frames:
        name = fr.attributes.get("FleetFamily") or fr.name
        inst = int(fr.attributes.get("FleetInstance", 0))
        of = (fr.attributes.get("SecOcAuthOf") or "").strip('"')
        (auth if of else fams).setdefault(name, (of, []))[1].append((inst, fr))
    codec = {}
    for name, (_, members) in fams.items():
        codec[name] = Family(name)
        codec[name].members = members
    codec = sorted((f.finish() for f in codec.values()), key=lambda f: f.base_id)
    by_name = {f.name: f for f in codec}
    pairs = []
    for name, (of, members) in sorted(auth.items()):
        if of not in by_name:
            raise ValueError(f"{name}: SecOcAuthOf names {of}, which is no family")
        p = by_name[of]
        ids = sorted(fr.arbitration_id.id for _, fr in members)
        if len(ids) != len(p.members) or ids != list(range(ids[0], ids[0] + len(ids))):
            raise ValueError(f"{name}: needs one authenticator per message of {of} on consecutive IDs")
        if any(int(fr.size) != 5 for _, fr in members):
            raise ValueError(f"{name}: authenticator frames have 5 data bytes (core::kSecOcAuthFrameBytes)")
        pairs.append((p.base_id, ids[0], len(ids), p.type))
    return codec, sorted(pairs)


def emit_secoc_plan(pairs):
    out = ["#pragma once",
           "// GENERATED by tools/dbc/generate_codecs.py from can_dbc/fleet.dbc -- do not edit.",
           "// SecOC-protected messages (firmware/secoc/README.md): protected_base + k is authenticated by",
           "// the frame auth_base + k, k < count (DBC attribute SecOcAuthOf).",
           "#include <cstdint>", "", "namespace fleet::can {", "",
           "struct SecOcPair {", "    std::uint32_t protected_base;", "    std::uint32_t auth_base;",
           "    std::uint8_t count;", "};", "",
           "inline constexpr SecOcPair kSecOcPairs[] = {"]
    for base, auth, n, typ in pairs:
        out.append(f"    {{0x{base:03X}u, 0x{auth:03X}u, {n}u}},  // {typ}")
    out += ["};", f"constexpr std::uint8_t kSecOcPairCount = {len(pairs)}u;",
            f"constexpr std::uint16_t kSecOcProtectedIds = {sum(p[2] for p in pairs)}u;", "",
            "}  // namespace fleet::can", ""]
    return "\n".join(out)


def emit_struct(f):
    n = len(f.members)
    out = [f"/// 0x{f.base_id:03X}" + (f"..0x{f.base_id + n - 1:03X}" if n > 1 else "")
           + f" {f.name}: {f.comment}",
           f"struct {f.type} {{",
           f'    static constexpr const char* kName = "{f.name}";',
           f"    static constexpr std::uint32_t kBaseId = 0x{f.base_id:03X}u;",
           f"    static constexpr std::uint8_t kInstances = {n}u;",
           f"    static constexpr std::uint8_t kDlc = {f.dlc}u;",
           f"    static constexpr std::uint16_t kCycleTimeMs = {f.cycle_ms}u;",
           f"    static constexpr bool kEvent = {'true' if f.event else 'false'};",
           "    std::uint8_t alive_counter = 0;  ///< 0..15, set by the sender (core::AliveCounterTx)"]
    for s in f.payload:
        rng = f"[{s.minimum:g}, {s.maximum:g}]" + (f" {s.unit}" if s.unit else "")
        res = "" if s.integer else f", step {s.factor:g}"
        init = "false" if s.ctype() == "bool" else "0"
        out.append(f"    {s.ctype()} {s.field} = {init};  ///< {rng}{res}")
    out.append("};")
    out.append("")
    return out


def emit_encode(f):
    t = f.type
    out = [f"/// Encodes m for vehicle `instance` (0 for single messages). The frame is untouched on error.",
           f"inline CodecStatus encode(const {t}& m, std::uint8_t instance, hal::CanFrame& out) {{",
           f"    if (instance >= {t}::kInstances) return CodecStatus::WrongId;",
           "    std::uint64_t bits = 0;"]
    for s in f.payload:
        if s.integer:
            checks = s.range_checks(f"static_cast<std::int64_t>(m.{s.field})", s.ctype_range())
            if checks:
                out.append(f"    if ({' || '.join(checks)}) return CodecStatus::OutOfRange;")
            out.append(f"    bits |= detail::place(static_cast<std::int64_t>(m.{s.field}), {s.start}u, {s.length}u);")
        else:
            out += [f"    {{",
                    f"        std::int64_t raw = 0;",
                    f"        const CodecStatus st = detail::to_raw(m.{s.field}, {flt(s.factor)}, {flt(s.offset)}, "
                    f"{flt(s.minimum)}, {flt(s.maximum)}, {s.raw_min}LL, {s.raw_max}LL, raw);",
                    f"        if (st != CodecStatus::Ok) return st;",
                    f"        bits |= detail::place(raw, {s.start}u, {s.length}u);",
                    f"    }}"]
    out += [f"    bits |= detail::place(m.alive_counter % core::kAliveCounterModulo, 8u, 4u);",
            f"    detail::finish(bits, {t}::kBaseId + instance, {t}::kDlc, out);",
            "    return CodecStatus::Ok;",
            "}",
            ""]
    return out


def emit_decode(f):
    t = f.type
    out = [f"/// Decodes a {f.name} frame: identifier, DLC, CRC and every field's DBC range are checked;",
           f"/// m is untouched on error. The alive counter's sequence is the receiver's (core::AliveCounterRx).",
           f"inline CodecStatus decode(const hal::CanFrame& in, {t}& m, std::uint8_t& instance) {{",
           f"    std::uint64_t bits = 0;",
           f"    const CodecStatus st = detail::open(in, {t}::kBaseId, {t}::kInstances, {t}::kDlc, bits);",
           "    if (st != CodecStatus::Ok) return st;"]
    for k, s in enumerate(f.payload):
        sx = "true" if s.signed else "false"
        out.append(f"    const std::int64_t r{k} = detail::take(bits, {s.start}u, {s.length}u, {sx});")
    cond = " || ".join(c for k, s in enumerate(f.payload) for c in s.range_checks(f"r{k}", s.field_range()))
    if cond:
        out.append(f"    if ({cond}) return CodecStatus::OutOfRange;")
    out.append(f"    {t} d;")
    out.append(f"    d.alive_counter = static_cast<std::uint8_t>(detail::take(bits, 8u, 4u, false));")
    for k, s in enumerate(f.payload):
        if s.integer:
            conv = f"r{k} != 0" if s.ctype() == "bool" else f"static_cast<{s.ctype()}>(r{k})"
            out.append(f"    d.{s.field} = {conv};")
        else:
            out.append(f"    d.{s.field} = static_cast<float>(r{k}) * {flt(s.factor)} + {flt(s.offset)};")
    out += [f"    instance = static_cast<std::uint8_t>(in.id - {t}::kBaseId);",
            "    m = d;",
            "    return CodecStatus::Ok;",
            "}",
            ""]
    return out


CODECS_HEAD = """#pragma once
// GENERATED by tools/dbc/generate_codecs.py from can_dbc/fleet.dbc -- do not edit.
// Firmware-safe: no allocation, no exceptions, float arithmetic only.
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "core/rounding.hpp"
#include "hal/can_frame.hpp"

namespace fleet::can {

using core::CodecStatus;

namespace detail {

/// Places a raw value (two's complement when negative) into its bit field.
constexpr std::uint64_t place(std::int64_t raw, unsigned start, unsigned length) {
    const std::uint64_t mask = (length >= 64u) ? ~0ull : ((1ull << length) - 1ull);
    return (static_cast<std::uint64_t>(raw) & mask) << start;
}

/// Extracts a bit field, sign-extending signed fields.
constexpr std::int64_t take(std::uint64_t bits, unsigned start, unsigned length, bool is_signed) {
    const std::uint64_t mask = (length >= 64u) ? ~0ull : ((1ull << length) - 1ull);
    const std::uint64_t v = (bits >> start) & mask;
    if (is_signed && length < 64u && (v >> (length - 1u)) != 0u) {
        return static_cast<std::int64_t>(v | ~mask);
    }
    return static_cast<std::int64_t>(v);
}

/// Physical -> raw with round-half-away-from-zero; rejects NaN/inf and values outside [min, max].
inline CodecStatus to_raw(float value, float factor, float offset, float min, float max,
                          std::int64_t raw_min, std::int64_t raw_max, std::int64_t& raw) {
    if (!(value == value) || value - value != 0.0f) return CodecStatus::NotFinite;
    if (value < min || value > max) return CodecStatus::OutOfRange;
    const std::int64_t r = core::round_half_away((value - offset) / factor);
    if (r < raw_min || r > raw_max) return CodecStatus::OutOfRange;
    raw = r;
    return CodecStatus::Ok;
}

/// Writes the packed bits little-endian and the E2E CRC into byte 0.
inline void finish(std::uint64_t bits, std::uint32_t id, std::uint8_t dlc, hal::CanFrame& out) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = dlc;
    f.extended = false;
    for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(bits >> (8u * i));
    f.data[0] = core::e2e_crc(id, f.data, dlc);
    out = f;
}

/// Checks identifier family, DLC and CRC; returns the frame's bits.
inline CodecStatus open(const hal::CanFrame& in, std::uint32_t base_id, std::uint8_t instances,
                        std::uint8_t dlc, std::uint64_t& bits) {
    if (in.extended || in.id < base_id || in.id >= base_id + instances) return CodecStatus::WrongId;
    if (in.dlc != dlc) return CodecStatus::WrongDlc;
    if (core::e2e_crc(in.id, in.data, in.dlc) != in.data[0]) return CodecStatus::BadCrc;
    std::uint64_t b = 0;
    for (std::uint8_t i = 0; i < dlc; ++i) b |= static_cast<std::uint64_t>(in.data[i]) << (8u * i);
    bits = b;
    return CodecStatus::Ok;
}

}  // namespace detail

"""


def emit_codecs(fams, dbc_name):
    out = [CODECS_HEAD.rstrip("\n"), ""]
    for f in fams:
        out += emit_struct(f)
    for f in fams:
        out += emit_encode(f) + emit_decode(f)
    out += ["/// X-macro over every family type, in identifier order: FLEET_CAN_FAMILIES(X) expands X(Type).",
            "#define FLEET_CAN_FAMILIES(X) " + " ".join(f"X({f.type})" for f in fams), "",
            f"constexpr std::uint8_t kFamilyCount = {len(fams)}u;",
            f"constexpr std::uint16_t kMessageCount = {sum(len(f.members) for f in fams)}u;",
            "", "}  // namespace fleet::can", ""]
    return "\n".join(out)


CATALOGUE_HEAD = """#pragma once
// GENERATED by tools/dbc/generate_codecs.py from can_dbc/fleet.dbc -- do not edit.
// Host-side catalogue of every frame family: signal tables and encode/decode through
// arrays of doubles, for tests, logging and tools. Firmware uses codecs.hpp directly.
#include <cstddef>
#include <cstdint>

#include "fleet_can/codecs.hpp"

namespace fleet::can {

struct SignalInfo {
    const char* name;   ///< DBC signal name
    const char* field;  ///< C++ field name in the family struct
    const char* unit;
    double factor, offset, minimum, maximum;
    std::int64_t raw_min, raw_max;
    std::uint8_t start, length;
    bool is_signed;
};

struct FamilyInfo {
    const char* name;
    std::uint32_t base_id;
    std::uint8_t instances;
    std::uint8_t dlc;
    std::uint16_t cycle_time_ms;
    bool event;
    const SignalInfo* signals;  ///< payload signals (Crc8 and AliveCounter excluded)
    std::size_t signal_count;
    /// values[k] is signal k's physical value.
    CodecStatus (*encode_values)(const double* values, std::uint8_t alive_counter, std::uint8_t instance,
                                 hal::CanFrame& out);
    CodecStatus (*decode_values)(const hal::CanFrame& in, double* values, std::uint8_t& alive_counter,
                                 std::uint8_t& instance);
};

constexpr std::size_t kMaxSignalsPerFamily = 8;

namespace catalogue_detail {
"""


def emit_catalogue(fams):
    out = [CATALOGUE_HEAD.rstrip("\n")]
    for f in fams:
        if len(f.payload) > 8:
            raise ValueError(f"{f.name}: more than kMaxSignalsPerFamily signals")
        rows = []
        for s in f.payload:
            rows.append(f'    {{"{s.name}", "{s.field}", "{s.unit}", {s.factor!r}, {s.offset!r}, {s.minimum!r}, '
                        f'{s.maximum!r}, {s.raw_min}LL, {s.raw_max}LL, {s.start}u, {s.length}u, '
                        f'{"true" if s.signed else "false"}}},')
        out += [f"inline constexpr SignalInfo k{f.type}Signals[] = {{"] + rows + ["};"]
        out += [f"inline CodecStatus encode_{f.type}(const double* v, std::uint8_t alive, std::uint8_t instance, "
                f"hal::CanFrame& out) {{",
                f"    {f.type} m;",
                "    m.alive_counter = alive;"]
        for k, s in enumerate(f.payload):
            if s.ctype() == "bool":
                out.append(f"    m.{s.field} = v[{k}] != 0.0;")
            elif s.integer:
                out += [f"    if (!(v[{k}] >= {s.raw_min}.0 && v[{k}] <= {s.raw_max}.0)) return CodecStatus::OutOfRange;",
                        f"    m.{s.field} = static_cast<{s.ctype()}>(v[{k}]);"]
            else:
                out.append(f"    m.{s.field} = static_cast<float>(v[{k}]);")
        out += ["    return encode(m, instance, out);", "}",
                f"inline CodecStatus decode_{f.type}(const hal::CanFrame& in, double* v, std::uint8_t& alive, "
                f"std::uint8_t& instance) {{",
                f"    {f.type} m;",
                "    const CodecStatus st = decode(in, m, instance);",
                "    if (st != CodecStatus::Ok) return st;",
                "    alive = m.alive_counter;"]
        for k, s in enumerate(f.payload):
            out.append(f"    v[{k}] = static_cast<double>(m.{s.field});")
        out += ["    return CodecStatus::Ok;", "}", ""]
    out += ["}  // namespace catalogue_detail", "",
            "inline constexpr FamilyInfo kFamilies[] = {"]
    for f in fams:
        out.append(f'    {{"{f.name}", 0x{f.base_id:03X}u, {len(f.members)}u, {f.dlc}u, {f.cycle_ms}u, '
                   f'{"true" if f.event else "false"}, catalogue_detail::k{f.type}Signals, '
                   f'{len(f.payload)}u, catalogue_detail::encode_{f.type}, catalogue_detail::decode_{f.type}}},')
    out += ["};", "",
            "/// The family an identifier belongs to (and the vehicle index), or nullptr. O(families).",
            "inline const FamilyInfo* find_family(std::uint32_t id, std::uint8_t* instance = nullptr) {",
            "    for (const FamilyInfo& f : kFamilies) {",
            "        if (id >= f.base_id && id < f.base_id + f.instances) {",
            "            if (instance != nullptr) *instance = static_cast<std::uint8_t>(id - f.base_id);",
            "            return &f;",
            "        }",
            "    }",
            "    return nullptr;",
            "}",
            "", "}  // namespace fleet::can", ""]
    return "\n".join(out)


def write_if_changed(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    dbc, out_dir = Path(argv[1]), Path(argv[2])
    try:
        fams, pairs = load_families(dbc)
    except ValueError as e:
        print(f"{dbc}: {e}", file=sys.stderr)
        return 1
    write_if_changed(out_dir / "fleet_can" / "codecs.hpp", emit_codecs(fams, dbc.name))
    write_if_changed(out_dir / "fleet_can" / "catalogue.hpp", emit_catalogue(fams))
    write_if_changed(out_dir / "fleet_can" / "secoc_plan.hpp", emit_secoc_plan(pairs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
