#!/usr/bin/python3
"""Decodes a candump -L log with the fleet DBC (canmatrix), independent of the C++ codecs.

  candump_decode.py [--dbc can_dbc/fleet.dbc] LOG   print one decoded line per frame

Also a module: load_dbc, parse_candump, decode_frame, crc8_e2e.
"""
import argparse
import re
import sys
from pathlib import Path

import logging

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # silences its optional-format notices
import canmatrix
import canmatrix.formats

LINE = re.compile(r"^\((\d+)\.(\d{6})\)\s+(\S+)\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\s*$")
DEFAULT_DBC = Path(__file__).resolve().parents[2] / "can_dbc" / "fleet.dbc"


def load_dbc(path):
    return canmatrix.formats.loadp_flat(str(path))


def parse_candump(text):
    """Yields (timestamp_s, can_id, bytes) for each well-formed line; raises on a malformed one."""
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        m = LINE.match(line)
        if not m or len(m.group(5)) % 2:
            raise ValueError(f"line {n}: not a candump -L frame: {line!r}")
        yield int(m.group(1)) + int(m.group(2)) * 1e-6, int(m.group(4), 16), bytes.fromhex(m.group(5))


def decode_frame(db, can_id, data):
    """(message name, {signal: (physical value, step)}) by canmatrix; KeyError for unknown IDs."""
    frame = db.frame_by_id(canmatrix.ArbitrationId(can_id))
    if frame is None:
        raise KeyError(f"ID 0x{can_id:03X} is not in the DBC")
    if len(data) != frame.size:
        raise ValueError(f"{frame.name}: DLC {len(data)} != {frame.size}")
    out = {}
    for name, sig in frame.decode(bytearray(data)).items():
        out[name] = (float(sig.phys_value), float(sig.signal.factor))
    return frame.name, out


def crc8_e2e(can_id, data):
    """CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over Data ID (LE) + data[1:]."""
    crc = 0xFF
    for b in bytes([can_id & 0xFF, (can_id >> 8) & 0xFF]) + bytes(data[1:]):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", default=str(DEFAULT_DBC))
    ap.add_argument("log")
    a = ap.parse_args()
    db = load_dbc(a.dbc)
    for t, can_id, data in parse_candump(Path(a.log).read_text()):
        try:
            name, sig = decode_frame(db, can_id, data)
        except (KeyError, ValueError) as e:
            print(f"{t:.6f} 0x{can_id:03X} ?? {e}")
            continue
        # SecOC authenticators carry no E2E header (firmware/secoc/README.md): nothing to check here.
        crc_ok = "" if "Crc8" not in sig or data[0] == crc8_e2e(can_id, data) else " CRC-BAD"
        fields = " ".join(f"{k}={v:g}" for k, (v, _) in sig.items() if k != "Crc8")
        print(f"{t:.6f} 0x{can_id:03X} {name} {fields}{crc_ok}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
