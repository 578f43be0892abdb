#!/usr/bin/python3
"""Independent check of the generated C++ codecs with Debian's canmatrix.

Runs the C++ vector writer, then decodes every frame of its candump log with canmatrix
(which reads the DBC on its own) and checks, per signal:
  canmatrix value == C++ decoder value          (same bits, same scaling)
  |canmatrix value - intended value| <= step/2  (the encoder rounds, never wraps)
and that byte 0 equals a CRC-8/SAE-J1850 computed here over Data ID + bytes 1..DLC-1,
and the AliveCounter is the one sent.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools" / "dbc"))
from candump_decode import load_dbc, parse_candump, decode_frame, crc8_e2e  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--vectors", required=True, help="codec_vectors executable")
    ap.add_argument("--workdir", required=True)
    a = ap.parse_args()
    log = Path(a.workdir) / "codec_vectors.log"
    values = Path(a.workdir) / "codec_vectors.json"
    subprocess.run([a.vectors, str(log), str(values)], check=True)
    db = load_dbc(a.dbc)
    expected = json.loads(values.read_text())
    frames = list(parse_candump(log.read_text()))
    if len(frames) != len(expected):
        print(f"FAIL: {len(frames)} frames in the log, {len(expected)} vector records")
        return 1
    failures = 0
    checked = 0
    for (_, can_id, data), exp in zip(frames, expected):
        name, decoded = decode_frame(db, can_id, data)
        family = name.rsplit("_", 1)[0] if name[-2:].isdigit() else name
        problems = []
        if family != exp["family"]:
            problems.append(f"ID 0x{can_id:03X} is {name} in the DBC, C++ encoded {exp['family']}")
        if data[0] != crc8_e2e(can_id, data):
            problems.append("CRC-8 mismatch")
        if int(decoded["AliveCounter"][0]) != exp["alive"]:
            problems.append(f"AliveCounter {decoded['AliveCounter'][0]} != {exp['alive']}")
        for sig, (intended, cpp) in exp["signals"].items():
            value, step = decoded[sig]
            if abs(value - cpp) > max(1e-3 * step, abs(value) * 3e-7):
                problems.append(f"{sig}: canmatrix {value!r} vs C++ decoder {cpp!r}")
            if abs(value - intended) > 0.5 * step * 1.001 + abs(intended) * 3e-7:
                problems.append(f"{sig}: canmatrix {value!r} vs intended {intended!r} (step {step})")
            checked += 1
        if problems:
            failures += 1
            if failures <= 20:
                print(f"FAIL {name} {data.hex()}: " + "; ".join(problems))
    print(f"canmatrix agreement: {len(frames)} frames, {checked} signal values, {failures} frames failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
