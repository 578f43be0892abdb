#!/usr/bin/python3
"""Writes can_dbc/fleet.dbc from the CAN plan in fleet_frames.py.

  generate_dbc.py OUT.dbc      write the DBC
  generate_dbc.py --check DBC  exit 1 if DBC differs from what the plan generates
"""
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fleet_frames as plan  # noqa: E402


def num(x):
    return f"{x:.10g}"


def e2e_signals():
    return [
        plan.Signal("Crc8", 8, maximum=255, comment="CRC-8/SAE-J1850 over Data ID (CAN ID, LE) + bytes 1..DLC-1"),
        plan.Signal("AliveCounter", 4, maximum=15, comment="+1 mod 16 per transmission of this ID"),
    ]


def all_signals(fam):
    if not fam.e2e:
        return fam.signals
    crc, cnt = e2e_signals()
    crc.start, cnt.start = 0, 8
    return [crc, cnt] + fam.signals


def raw_top(sig):
    if sig.signed:
        return (2 ** (sig.length - 1) - 1) * sig.factor + sig.offset
    return (2 ** sig.length - 1) * sig.factor + sig.offset


def messages(fams):
    """(can_id, name, family, instance, sender) for every message in ID order."""
    out = []
    for fam in fams:
        for i in range(fam.instances):
            name = fam.name if fam.instances == 1 else f"{fam.name}_{i:02d}"
            out.append((fam.base_id + i, name, fam, i, fam.sender.format(i=f"{i:02d}")))
    return sorted(out, key=lambda m: m[0])


def check_plan(fams):
    ids = {}
    for can_id, name, fam, _, _ in messages(fams):
        if can_id in ids:
            raise ValueError(f"ID 0x{can_id:03X} used by {ids[can_id]} and {name}")
        if can_id > 0x7FF:
            raise ValueError(f"{name}: 0x{can_id:X} is not an 11-bit ID")
        ids[can_id] = name
    for fam in fams:
        if fam.instances > plan.FAMILY_STRIDE:
            raise ValueError(f"{fam.name}: more instances than the ID stride")
        for s in fam.signals:
            top = raw_top(s)
            if s.maximum is not None and s.maximum > top + 1e-9:
                raise ValueError(f"{fam.name}.{s.name}: max {s.maximum} exceeds raw range {top}")
            check_values(fam, s)
        for i in range(fam.instances):
            plan.receiver_nodes(fam, i)


def check_values(fam, s):
    """A value table names raw values inside the field's range; an enumeration names every code."""
    where = f"{fam.name}.{s.name}"
    lo = round((s.minimum - s.offset) / s.factor)
    hi = round(((s.maximum if s.maximum is not None else raw_top(s)) - s.offset) / s.factor)
    for raw, name in s.values.items():
        if not lo <= raw <= hi:
            raise ValueError(f"{where}: value {raw} ({name}) outside the raw range [{lo}, {hi}]")
        if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
            raise ValueError(f"{where}: value name '{name}' is not snake_case")
    if s.table and (s.factor != 1.0 or s.offset != 0.0 or sorted(s.values) != list(range(lo, hi + 1))):
        raise ValueError(f"{where}: enumeration {s.table} must be an integer field naming every code {lo}..{hi}")
    if s.saturate and s.factor == 1.0 and s.offset == 0.0:
        raise ValueError(f"{where}: saturate is for scaled fields (integers are saturated by their sender)")


def render(fams):
    check_plan(fams)
    msgs = messages(fams)
    lines = ['VERSION "fleet 1"', "", "", "NS_ :", "\tCM_", "\tBA_DEF_", "\tBA_", "\tVAL_", "\tBA_DEF_DEF_", "",
             "BS_:", "", "BU_: " + " ".join(plan.nodes()), "", ""]
    comments = []
    attrs = []
    value_tables = []
    for can_id, name, fam, inst, sender in msgs:
        lines.append(f"BO_ {can_id} {name}: {fam.dlc} {sender}")
        comments.append(f'CM_ BO_ {can_id} "{fam.comment}";')
        receivers = ",".join(plan.receiver_nodes(fam, inst)) or "Vector__XXX"
        for s in all_signals(fam):
            sign = "-" if s.signed else "+"
            top = s.maximum if s.maximum is not None else raw_top(s)
            order = 0 if s.big_endian else 1
            lines.append(f' SG_ {s.name} : {s.start}|{s.length}@{order}{sign} ({num(s.factor)},{num(s.offset)}) '
                         f'[{num(s.minimum)}|{num(top)}] "{s.unit}" {receivers}')
            if s.comment:
                comments.append(f'CM_ SG_ {can_id} {s.name} "{s.comment}";')
            if s.values:
                pairs = " ".join(f'{raw} "{n}"' for raw, n in sorted(s.values.items()))
                value_tables.append(f"VAL_ {can_id} {s.name} {pairs} ;")
            if s.table:
                attrs.append(f'BA_ "FleetValueTable" SG_ {can_id} {s.name} "{s.table}";')
            if s.saturate:
                attrs.append(f'BA_ "FleetSaturate" SG_ {can_id} {s.name} 1;')
        lines.append("")
        attrs.append(f'BA_ "GenMsgCycleTime" BO_ {can_id} {fam.cycle_ms};')
        attrs.append(f'BA_ "GenMsgSendType" BO_ {can_id} {0 if fam.send_type == "Cyclic" else 1};')
        attrs.append(f'BA_ "FleetFamily" BO_ {can_id} "{fam.name}";')
        attrs.append(f'BA_ "FleetInstance" BO_ {can_id} {inst};')
        if fam.secoc_auth_of:
            attrs.append(f'BA_ "SecOcAuthOf" BO_ {can_id} "{fam.secoc_auth_of}";')
    header_comment = ['CM_ "UAV/UGV fleet CAN plan. Generated by tools/dbc/generate_dbc.py from '
                      'tools/dbc/fleet_frames.py; edit those and regenerate.";']
    defs = [
        'BA_DEF_ "BusType" STRING ;',
        'BA_DEF_ "Baudrate" INT 125000 1000000;',
        'BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;',
        'BA_DEF_ BO_ "GenMsgSendType" ENUM "Cyclic","Event";',
        'BA_DEF_ BO_ "FleetFamily" STRING ;',
        'BA_DEF_ BO_ "FleetInstance" INT 0 31;',
        'BA_DEF_ BO_ "SecOcAuthOf" STRING ;',
        'BA_DEF_ SG_ "FleetValueTable" STRING ;',
        'BA_DEF_ SG_ "FleetSaturate" INT 0 1;',
        'BA_DEF_DEF_ "BusType" "CAN";',
        'BA_DEF_DEF_ "Baudrate" 1000000;',
        'BA_DEF_DEF_ "GenMsgCycleTime" 0;',
        'BA_DEF_DEF_ "GenMsgSendType" "Cyclic";',
        'BA_DEF_DEF_ "FleetFamily" "";',
        'BA_DEF_DEF_ "FleetInstance" 0;',
        'BA_DEF_DEF_ "SecOcAuthOf" "";',
        'BA_DEF_DEF_ "FleetValueTable" "";',
        'BA_DEF_DEF_ "FleetSaturate" 0;',
        'BA_ "BusType" "CAN";',
        'BA_ "Baudrate" 1000000;',
    ]
    return "\n".join(lines + header_comment + comments + [""] + defs + attrs + value_tables) + "\n"


def main(argv):
    if len(argv) == 3 and argv[1] == "--check":
        want = render(plan.families())
        have = Path(argv[2]).read_text()
        if want != have:
            print(f"{argv[2]} is stale: run tools/dbc/generate_dbc.py {argv[2]}", file=sys.stderr)
            return 1
        print(f"{argv[2]}: matches the CAN plan")
        return 0
    if len(argv) == 2:
        Path(argv[1]).write_text(render(plan.families()))
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
