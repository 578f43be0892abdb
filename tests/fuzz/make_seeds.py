#!/usr/bin/python3
"""Writes the seed corpora tests/fuzz/corpus/<target>/ (see README.md).

  make_seeds.py BUS_LOG [OUT_DIR]

BUS_LOG: a candump -L log of a ci_small mission (fleet_mission_inproc --out DIR writes
DIR/bus.log). OUT_DIR defaults to tests/fuzz/corpus. Specs and scenarios come from the tree.
"""
import json
import shutil
import struct
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TICK_S = 0.1  # ci_small's tick period

# Families whose instance 0 is the UAV or UGV under test in fuzz_nodes (it sends them itself),
# the monitor's frames and SIM_Sync (the harness sends those).
UAV_OWN = (0x080, 0x1A0, 0x1C0, 0x1E0, 0x200, 0x220, 0x400)
UGV_OWN = (0x0A0, 0x420)
MONITOR = [(0x240, 20), (0x260, 20), (0x310, 12), (0x320, 1), (0x330, 12), (0x440, 1)]


def read_log(path):
    frames = []
    for line in Path(path).read_text().splitlines():
        stamp, _iface, body = line.split()
        ident, payload = body.split("#")
        frames.append((float(stamp.strip("()")), int(ident, 16), bytes.fromhex(payload), line))
    return frames


def write(out, target, name, data):
    d = out / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def spec_seeds(out):
    text = (ROOT / "specs/phi.sastl").read_bytes()
    write(out, "fuzz_spec", "phi_text_only", text)
    # [mask] [steps] [encoding] + fields, one seed per encoding.
    fields = bytes((i * 37 + 11) % 256 for i in range(10 * 4 * 2 * 12))
    for enc in range(4):
        write(out, "fuzz_spec", f"phi_enc{enc}", text + b"\0" + bytes([0, 11, enc]) + fields)
    consts = b"".join(l + b"\n" for l in text.splitlines() if l.startswith(b"const "))
    # Each formula of phi.sastl alone, with short windows so a few samples make values final.
    formulas = [l for l in text.splitlines() if l.startswith(b"formula ")]
    short = consts.replace(b"t_c = 100", b"t_c = 0.3").replace(b"t_f = 200", b"t_f = 0.6").replace(
        b"t_hold = 20", b"t_hold = 0.2")
    for k, f in enumerate(formulas):
        body = f
        idx = text.find(f) + len(f)
        for cont in text[idx:].splitlines()[1:]:
            if not cont.startswith(b"    "):
                break
            body += b"\n" + cont
        write(out, "fuzz_spec", f"formula{k}", short + body + b"\n\0" + bytes([k, 8, k % 4]) + fields[:400])
    # Regression seeds: inputs of fixed findings (crashes/README.md).
    write(out, "fuzz_spec", "member_nan_inf_minus_inf", b"formula m = forall u in uav: u.x + inf >= inf\n\0\0\1\0")
    phi1 = (b"const r_s = 50\nformula phi1 = F[0, 100] forall s in signal:\n"
            b"    min a in uav within [0, r_s] of s: dist(s, a) <= 3 * s.sigma\n")
    write(out, "fuzz_spec", "member_nan_huge_sigma",  # sigma 3e38 (pick 8), no UAV within r_s
          phi1 + b"\0" + bytes([0, 0, 3]) + bytes(20) + bytes([12, 12, 8, 0, 0, 0, 2, 0]) + bytes(12))
    write(out, "fuzz_spec", "until_chain_bounds",  # 26 chained Untils: bounds were 2^26 calls a step
          b"formula u = " + b" U[0, 0] ".join([b"true"] * 26) + b"\n\0\0\3\0")
    write(out, "fuzz_spec", "until_nested_not_bounds",  # the campaign's shape: a = 0/2, Untils with not
          b"const a = 0/2\nformula u = (exists x in any: x.x >= 9)"
          + b" U[0, a] not (forall x in any: x.x >= 9)" * 33 + b"\n\0\0\3\0")
    write(out, "fuzz_spec", "operators",
          b"const a = 0.2\nformula u = (exists x in any: x.x >= 1) U[0, a] not (forall y in ugv within [0, inf] "
          b"of (1, 2) except x: |y.tx - y.x| <= 3)\nformula c = atleast(2) s in signal | obstacle: "
          b"max(s.x, -s.y) >= 0 and count_avg(0.5) o in !uav: o.y >= 0\nformula g = G[0, 0.5] sum v in uav: "
          b"abs(v.cx) >= 1 or min w in target: w.x <= 2\n\0" + bytes([0, 9, 1]) + fields[:600])


def decoder_seeds(out, frames):
    picked = {}
    for _t, ident, payload, _ in frames:  # the first frame of every family
        picked.setdefault(ident_family(ident), (ident, payload))
    for fam, (ident, payload) in sorted(picked.items()):
        write(out, "fuzz_decoders", f"id_{ident:03x}", struct.pack("<H", ident) + payload)
    # CRC written by the harness (bit 11), arbitrary bytes behind it.
    write(out, "fuzz_decoders", "forged_crc_uav_state", struct.pack("<H", 0x100 | 0x800) + bytes(range(7)))
    # Regression seed (crashes/README.md): MON_Robustness with the "unbounded" upper end, raw 500000,
    # which decoded one float step past 500 and did not re-encode.
    write(out, "fuzz_decoders", "mon_robustness_upper_500", bytes.fromhex("10036560 6ffe20a107"))


# Base IDs of the DBC's families (can_dbc/fleet.dbc).
FAMILY_BASES = [0x010, 0x080, 0x0A0, 0x100, 0x120, 0x140, 0x160, 0x180, 0x1A0, 0x1C0, 0x1E0, 0x200, 0x220,
                0x240, 0x260, 0x310, 0x320, 0x330, 0x400, 0x420, 0x440, 0x441]


def ident_family(ident):
    return max(b for b in FAMILY_BASES if b <= ident)


def sent_by_harness_or_self(ident):
    if ident == 0x010:
        return True
    if ident in UAV_OWN or ident in UGV_OWN:
        return True
    return any(base <= ident < base + n for base, n in MONITOR)


def node_seeds(out, frames, tc, tf):
    by_tick = {}
    for t, ident, payload, _ in frames:
        if sent_by_harness_or_self(ident):
            continue
        by_tick.setdefault(int(t / TICK_S + 1e-6), []).append((ident, payload))
    windows = {"coverage": (0, 0), "handoff": (1, tc - 2), "planning": (2, tc + 10), "end": (3, tf - 3)}
    for name, (sel, first) in windows.items():
        per_tick = 24
        data = bytearray([sel << 4, per_tick - 1])  # vehicle 0, one SYNC per tick
        for tick in range(first, first + 8):
            recs = by_tick.get(tick, [])[:per_tick]
            for ident, payload in recs:
                w = ident | 0x0800 | 0x1000  # harness writes CRC and alive counter
                d = payload + bytes(8 - len(payload))
                data += struct.pack("<H", w) + bytes([len(payload)]) + d[1:8]
            for _ in range(per_tick - len(recs)):  # fillers on an ID no node listens to
                data += struct.pack("<H", 0x7FF) + bytes(8)
        write(out, "fuzz_nodes", name, bytes(data))


def scenario_seeds(out):
    for p in sorted((ROOT / "sim_host/scenarios").glob("*.json")):
        if p.name.endswith(".schema.json"):  # the JSON Schema, not a scenario
            continue
        write(out, "fuzz_scenario", p.name, p.read_bytes())


def candump_seeds(out, frames):
    picked = {}
    for _t, ident, _p, line in frames:
        picked.setdefault(ident_family(ident), line)
    for fam, line in sorted(picked.items()):
        write(out, "fuzz_candump", f"line_{fam:03x}", line.encode() + b"\n")
    write(out, "fuzz_candump", "extended", b"(1700000000.123456) can0 1ABCDEF0#0011223344556677\n")
    write(out, "fuzz_candump", "empty_payload", b"(0.000001) vcan0 7FF#\n")


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    frames = read_log(sys.argv[1])
    out = Path(sys.argv[2]) if len(sys.argv) == 3 else ROOT / "tests/fuzz/corpus"
    sc = json.loads((ROOT / "sim_host/scenarios/ci_small.json").read_text())
    ticks = lambda s: int(s * 1000.0 / sc["tick_period_ms"] + 0.5)
    for target in ("fuzz_spec", "fuzz_decoders", "fuzz_nodes", "fuzz_scenario", "fuzz_candump"):
        shutil.rmtree(out / target, ignore_errors=True)
    spec_seeds(out)
    decoder_seeds(out, frames)
    node_seeds(out, frames, ticks(sc["t_c_s"]), ticks(sc["t_f_s"]))
    scenario_seeds(out)
    candump_seeds(out, frames)


if __name__ == "__main__":
    main()
