#!/usr/bin/python3
"""Checks a candump -L log of the vcan exchange against the sender's record, with canmatrix.

Every protected frame the sender sent must be in the log, in order, with the same
AliveCounter and signals equal to what was sent (canmatrix decoding, independent of
the C++ codecs), a valid CRC-8, and the filtered-out noise frames present on the bus.
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools" / "dbc"))
from candump_decode import load_dbc, parse_candump, decode_frame, crc8_e2e  # noqa: E402

NOISE_ID = 0x7F0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--log", required=True)
    ap.add_argument("--sent", required=True)
    ap.add_argument("--frames", type=int, required=True)
    ap.add_argument("--dbc", default=str(Path(__file__).resolve().parents[2] / "can_dbc" / "fleet.dbc"))
    a = ap.parse_args()
    db = load_dbc(a.dbc)
    sent = json.loads(Path(a.sent).read_text())
    logged = list(parse_candump(Path(a.log).read_text()))
    noise = [f for f in logged if f[1] == NOISE_ID]
    frames = [f for f in logged if f[1] != NOISE_ID]
    problems = []
    if len(frames) != len(sent):
        problems.append(f"{len(frames)} protected frames on the bus, {len(sent)} sent")
    if len(noise) != a.frames - len(sent):
        problems.append(f"{len(noise)} noise frames on the bus, {a.frames - len(sent)} sent")
    values = 0
    for n, ((_, can_id, data), rec) in enumerate(zip(frames, sent)):
        if can_id != rec["id"]:
            problems.append(f"frame {n}: ID 0x{can_id:03X}, sent 0x{rec['id']:03X}")
            continue
        name, sig = decode_frame(db, can_id, data)
        if data[0] != crc8_e2e(can_id, data):
            problems.append(f"frame {n} {name}: bad CRC")
        if int(sig["AliveCounter"][0]) != rec["alive"]:
            problems.append(f"frame {n} {name}: AliveCounter {sig['AliveCounter'][0]} sent {rec['alive']}")
        for s, v in rec["signals"].items():
            got, step = sig[s]
            values += 1
            if abs(got - v) > max(1e-3 * step, abs(v) * 3e-7):
                problems.append(f"frame {n} {name}.{s}: canmatrix {got!r}, sent {v!r}")
    for p in problems[:20]:
        print("FAIL", p)
    print(f"check_candump: {len(frames)} protected + {len(noise)} noise frames in the candump log; "
          f"{values} signal values decoded by canmatrix; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
