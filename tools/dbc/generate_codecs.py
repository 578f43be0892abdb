#!/usr/bin/python3
"""Generates the C++ CAN codecs from the DBC (read with Debian's canmatrix).

  generate_codecs.py FLEET.dbc OUT_DIR

writes OUT_DIR/fleet_can/codecs.hpp      firmware: structs of physical values, encode/decode,
                                          range/DLC/CRC checks; float only, no allocation
       OUT_DIR/fleet_can/catalogue.hpp   host: per-family signal tables and encode/decode
                                          through arrays of doubles (tests, logging, tools)
       OUT_DIR/fleet_can/secoc_plan.hpp  firmware: which IDs are SecOC-protected and the ID of
                                          each one's authenticator (attribute SecOcAuthOf)
       OUT_DIR/fleet_can/routes.hpp      firmware: per node role (SIM, MONITOR, UAV, UGV) the
                                          families it sends and hears (the DBC's transmitters
                                          and receivers), for acceptance filters and replays

A signal's value table (VAL_) becomes an enum class when the signal has the attribute
FleetValueTable (its name; signals sharing it share the enum), else named constants of the
family's struct (k<Signal><Name>, physical values). FleetSaturate = 1: the encoder clamps
finite and infinite values beyond the field's range to its ends (NaN is still refused).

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


def camel(snake_name):
    """inside_obstacle -> InsideObstacle."""
    return "".join(p.capitalize() for p in snake_name.split("_"))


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
        self.values = {int(k): str(v) for k, v in (s.values or {}).items()}
        self.table = str(s.attributes.get("FleetValueTable", "") or "").strip('"')
        self.saturate = int(s.attributes.get("FleetSaturate", 0) or 0) == 1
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
                self.minimum, self.maximum, self.unit, sorted(self.values.items()), self.table, self.saturate)

    def physical(self, raw):
        """The physical value of a raw value; the field's ends exactly as the DBC gives them."""
        if raw == self.raw_min:
            return self.minimum
        if raw == self.raw_max:
            return self.maximum
        return raw * self.factor + self.offset

    def literal(self, value):
        """value as a C++ literal of this field's type."""
        if not self.integer:
            return flt(value)
        if self.ctype() == "bool":
            return "true" if value else "false"
        return f"{int(value)}" + ("" if self.signed else "u")

    def constants(self):
        """(C++ name, physical value, raw, value name) of the special values (no enumeration)."""
        if self.table:
            return []
        return [(f"k{self.name}{camel(n)}", self.physical(raw), raw, n) for raw, n in sorted(self.values.items())]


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
        self.senders = [str(fr.transmitters[0]) if fr.transmitters else "" for _, fr in self.members]
        self.receivers = [set(str(r) for r in fr.receivers) - {"Vector__XXX"} for _, fr in self.members]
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


def family_mask(fam, all_ids):
    """The acceptance mask of fam's smallest aligned block of IDs (power of two) that holds
    every instance and no other frame's ID: 0x7FF for a single message, 0x7E0 for a 32-ID family."""
    size = 1
    while size < len(fam.members):
        size *= 2
    if fam.base_id % size != 0:
        raise ValueError(f"{fam.name}: base 0x{fam.base_id:03X} is not aligned to its {size}-ID block")
    own = set(range(fam.base_id, fam.base_id + len(fam.members)))
    stray = [i for i in all_ids if fam.base_id <= i < fam.base_id + size and i not in own]
    if stray:
        raise ValueError(f"{fam.name}: its {size}-ID block holds 0x{stray[0]:03X} of another family")
    return 0x7FF & ~(size - 1)


def check_value_tables(fams):
    """Signals sharing an enumeration name have the same codes and names; returns name -> (sig, users)."""
    tables = {}
    for f in fams:
        for s in f.payload:
            if s.saturate and s.integer:
                raise ValueError(f"{f.name}.{s.name}: FleetSaturate is for scaled fields")
            for raw in s.values:
                if not s.raw_min <= raw <= s.raw_max:
                    raise ValueError(f"{f.name}.{s.name}: value {raw} outside [{s.raw_min}, {s.raw_max}]")
            if not s.table:
                continue
            if not s.integer or sorted(s.values) != list(range(s.raw_min, s.raw_max + 1)):
                raise ValueError(f"{f.name}.{s.name}: enumeration {s.table} must name every code of an integer field")
            if s.table in tables and tables[s.table][0].values != s.values:
                raise ValueError(f"{f.name}.{s.name}: value table {s.table} differs from {tables[s.table][1][0]}'s")
            tables.setdefault(s.table, (s, []))[1].append(f"{f.name}.{s.name}")
    return tables


ROLES = (("Sim", "SIM"), ("Monitor", "MONITOR"), ("Uav", "UAV"), ("Ugv", "UGV"))


def routes(fams, ecus):
    """role -> ([(family, own)] it sends, [(family, own)] it hears), from transmitters/receivers.
    own: vehicle i sends / hears instance i only."""
    vehicles = {r: sorted(e for e in ecus if re.fullmatch(rf"{r}_\d\d", e)) for _, r in ROLES[2:]}
    out = {r: ([], []) for _, r in ROLES}
    for f in fams:
        n = len(f.members)
        for _, r in ROLES:
            if r in ("SIM", "MONITOR"):
                if all(s == r for s in f.senders):
                    out[r][0].append((f, False))
                elif any(s == r for s in f.senders):
                    raise ValueError(f"{f.name}: {r} sends some instances only")
                heard = [r in rx for rx in f.receivers]
                if all(heard):
                    out[r][1].append((f, False))
                elif any(heard):
                    raise ValueError(f"{f.name}: {r} hears some instances only")
                continue
            names = vehicles[r]
            if all(s == f"{r}_{k:02d}" for k, s in enumerate(f.senders)):
                out[r][0].append((f, True))
            elif any(s.startswith(r + "_") for s in f.senders):
                raise ValueError(f"{f.name}: {r} instance k must be sent by {r}_k")
            heard = [sorted(x for x in rx if x in names) for rx in f.receivers]
            if all(h == names for h in heard):
                out[r][1].append((f, False))
            elif all(h == [f"{r}_{k:02d}"] for k, h in enumerate(heard)):
                out[r][1].append((f, True))
            elif any(heard):
                raise ValueError(f"{f.name}: {r} must hear every instance or its own one ({n} instances)")
    return out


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
    all_ids = [fr.arbitration_id.id for fr in db.frames]
    for f in codec:
        f.mask = family_mask(f, all_ids)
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
    return codec, sorted(pairs), [str(e.name) for e in db.ecus]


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
           f"    /// Acceptance mask of the family's aligned block of IDs (with base: every instance).",
           f"    static constexpr std::uint32_t kFamilyMask = 0x{f.mask:03X}u;"]
    for s in f.payload:
        t = s.ctype()
        step = "" if s.integer else f", k{s.name}Step = {flt(s.factor)}"
        out.append(f"    static constexpr {t} k{s.name}Min = {s.literal(s.minimum)}, k{s.name}Max = {s.literal(s.maximum)}"
                   f"{step};")
        for name, value, raw, vname in s.constants():
            out.append(f"    static constexpr {t} {name} = {s.literal(value)};  ///< raw {raw}: {vname}")
    out.append("    std::uint8_t alive_counter = 0;  ///< 0..15, set by the sender (core::AliveCounterTx)")
    for s in f.payload:
        rng = f"[{s.minimum:g}, {s.maximum:g}]" + (f" {s.unit}" if s.unit else "")
        res = "" if s.integer else f", step {s.factor:g}"
        if s.table:
            res += f", codes: enum class {s.table}"
        if s.saturate:
            res += ", saturated by encode()"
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
                    f"        const CodecStatus st = detail::{'to_raw_saturating' if s.saturate else 'to_raw'}"
                    f"(m.{s.field}, {flt(s.factor)}, {flt(s.offset)}, "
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
            out.append(f"    d.{s.field} = detail::to_physical(r{k}, {flt(s.factor)}, {flt(s.offset)}, {t}::k{s.name}Min, "
                       f"{t}::k{s.name}Max);")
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

/// Raw -> physical. A raw value inside its range can still land one float step outside
/// [min, max] (500000 x 0.001f = 500.00003f), which encode() would then refuse: kept inside.
constexpr float to_physical(std::int64_t raw, float factor, float offset, float min, float max) {
    const float v = static_cast<float>(raw) * factor + offset;
    return v < min ? min : (v > max ? max : v);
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

/// As to_raw for a field whose ends mean "at most / at least" (DBC FleetSaturate): values beyond
/// [min, max], infinities included, are sent as the end; NaN is refused.
inline CodecStatus to_raw_saturating(float value, float factor, float offset, float min, float max,
                                     std::int64_t raw_min, std::int64_t raw_max, std::int64_t& raw) {
    if (!(value == value)) return CodecStatus::NotFinite;
    const float v = value < min ? min : (value > max ? max : value);
    return to_raw(v, factor, offset, min, max, raw_min, raw_max, raw);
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


def emit_enums(tables):
    out = []
    for name, (sig, users) in sorted(tables.items()):
        t = sig.ctype()
        codes = sorted(sig.values.items())
        out += [f"/// DBC value table {name} ({', '.join(users)}).",
                f"enum class {name} : {t} {{ " + ", ".join(f"{camel(n)} = {raw}" for raw, n in codes) + " };",
                f"/// The raw field value of v.",
                f"constexpr {t} code({name} v) {{ return static_cast<{t}>(v); }}",
                f"/// The DBC's name of v.",
                f"constexpr const char* value_name({name} v) {{",
                "    switch (v) {"]
        out += [f'        case {name}::{camel(n)}: return "{n}";' for _, n in codes]
        out += ["    }", '    return "";', "}", ""]
    return out


def emit_codecs(fams, dbc_name):
    out = [CODECS_HEAD.rstrip("\n"), ""]
    out += emit_enums(check_value_tables(fams))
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
    bool saturates;  ///< encode() clamps values beyond [minimum, maximum] (DBC FleetSaturate)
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
                        f'{"true" if s.signed else "false"}, {"true" if s.saturate else "false"}}},')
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
    out += ["};", ""]
    out += ["/// Every named value of the DBC's value tables (VAL_) and the generated constant it became:",
            "/// the enum's code and name, or the struct constant's physical value (tests/codec compares",
            "/// them with the DBC's text).",
            "struct ValueInfo {",
            "    const char* family;",
            "    const char* signal;",
            "    std::int64_t raw;",
            "    const char* name;      ///< from the generated enum (value_name) or the VAL_ entry",
            "    double constant;       ///< the enum's code, or the constant's physical value",
            "    bool enumeration;",
            "};", "",
            "inline constexpr ValueInfo kValues[] = {"]
    for f in fams:
        for s in f.payload:
            if s.table:
                for raw, n in sorted(s.values.items()):
                    e = f"{s.table}::{camel(n)}"
                    out.append(f'    {{"{f.name}", "{s.name}", {raw}LL, value_name({e}), '
                               f'static_cast<double>(code({e})), true}},')
            for cname, _, raw, n in s.constants():
                out.append(f'    {{"{f.name}", "{s.name}", {raw}LL, "{n}", static_cast<double>({f.type}::{cname}), false}},')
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


def emit_routes(fams, ecus):
    r = routes(fams, ecus)
    out = ["#pragma once",
           "// GENERATED by tools/dbc/generate_codecs.py from can_dbc/fleet.dbc -- do not edit.",
           "// Which families each node role sends and hears: the DBC's transmitters and receivers.",
           "// own_instance: vehicle i sends / hears instance i only (base_id + i); otherwise every",
           "// instance (a vehicle hears them through the family's block, base_id / family_mask).",
           "#include <cstdint>", "", '#include "fleet_can/codecs.hpp"', "", "namespace fleet::can {", "",
           "/// An acceptance mask that matches one identifier.",
           "constexpr std::uint32_t kExactIdMask = 0x7FFu;", "",
           "struct Route {",
           "    std::uint32_t base_id;",
           "    std::uint8_t instances;",
           "    std::uint32_t family_mask;",
           "    bool own_instance;",
           "};", ""]
    for camel_role, role in ROLES:
        for what, k in (("Sends", 0), ("Receives", 1)):
            rows = r[role][k]
            out.append(f"/// What {role} {'sends' if k == 0 else 'hears'}.")
            if not rows:
                out += [f"inline constexpr const Route* k{camel_role}{what} = nullptr;",
                        f"constexpr std::uint8_t k{camel_role}{what}Count = 0u;", ""]
                continue
            out.append(f"inline constexpr Route k{camel_role}{what}[] = {{")
            for f, own in rows:
                out.append(f"    {{{f.type}::kBaseId, {f.type}::kInstances, {f.type}::kFamilyMask, "
                           f"{'true' if own else 'false'}}},  // {f.name}")
            out += ["};", f"constexpr std::uint8_t k{camel_role}{what}Count = {len(rows)}u;", ""]
    out += ["}  // namespace fleet::can", ""]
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
        fams, pairs, ecus = load_families(dbc)
        routes_text = emit_routes(fams, ecus)
        codecs_text = emit_codecs(fams, dbc.name)
    except ValueError as e:
        print(f"{dbc}: {e}", file=sys.stderr)
        return 1
    write_if_changed(out_dir / "fleet_can" / "codecs.hpp", codecs_text)
    write_if_changed(out_dir / "fleet_can" / "routes.hpp", routes_text)
    write_if_changed(out_dir / "fleet_can" / "catalogue.hpp", emit_catalogue(fams))
    write_if_changed(out_dir / "fleet_can" / "secoc_plan.hpp", emit_secoc_plan(pairs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
