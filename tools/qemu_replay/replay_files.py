"""Reader of the replay file format (targets/qemu_mps2/replay/include/replay/replay_file.hpp).

  header  b"FLRP" kind:u8 version:u8 role:u8 index:u8
  records tag:u8 body ...   0x01 input frame, 0x02 output frame, 0x03 step, 0x04 blob
  end     0xFE count:u32 crc32:u32   (CRC-32/IEEE over every byte before the 0xFE)
"""
import binascii
import struct
from dataclasses import dataclass

KINDS = {1: "input", 2: "output", 3: "steps", 4: "config"}
ROLES = {1: "uav", 2: "ugv", 3: "monitor"}
EXTENDED = 1 << 31


class ReplayFileError(ValueError):
    pass


@dataclass
class ReplayFile:
    kind: str
    role: str
    index: int
    records: list  # input: (id, ext, data); output: (step, id, ext, data); steps: (step, node_ns, frame_ns)


def read_replay_file(path, expected_kind):
    raw = open(path, "rb").read()
    if len(raw) < 8 or raw[:4] != b"FLRP":
        raise ReplayFileError(f"{path}: not a replay file")
    kind, version, role, index = raw[4], raw[5], raw[6], raw[7]
    if KINDS.get(kind) != expected_kind or version != 1 or role not in ROLES:
        raise ReplayFileError(f"{path}: kind {KINDS.get(kind)} version {version} role {role}, "
                              f"expected a version-1 {expected_kind} file")
    pos, records = 8, []

    def take(n):
        nonlocal pos
        if pos + n > len(raw):
            raise ReplayFileError(f"{path}: truncated at byte {pos}")
        b = raw[pos:pos + n]
        pos += n
        return b

    def frame():
        word, dlc = struct.unpack("<IB", take(5))
        if dlc > 8:
            raise ReplayFileError(f"{path}: DLC {dlc} at byte {pos}")
        return word & ~EXTENDED, bool(word & EXTENDED), take(dlc)

    while True:
        start = pos
        tag = take(1)[0]
        if tag == 0xFE:
            count, crc = struct.unpack("<II", take(8))
            if count != len(records):
                raise ReplayFileError(f"{path}: end record counts {count} records, file has {len(records)}")
            if crc != binascii.crc32(raw[:start]):
                raise ReplayFileError(f"{path}: CRC-32 mismatch")
            if pos != len(raw):
                raise ReplayFileError(f"{path}: {len(raw) - pos} bytes after the end record")
            return ReplayFile(KINDS[kind], ROLES[role], index, records)
        if tag == 0x01 and expected_kind == "input":
            records.append(frame())
        elif tag == 0x02 and expected_kind == "output":
            (step,) = struct.unpack("<I", take(4))
            records.append((step,) + frame())
        elif tag == 0x03 and expected_kind == "steps":
            records.append(struct.unpack("<III", take(12)))
        elif tag == 0x04 and expected_kind == "config":
            (n,) = struct.unpack("<I", take(4))
            records.append(take(n))
        else:
            raise ReplayFileError(f"{path}: record tag 0x{tag:02X} at byte {start} not allowed in a {expected_kind} file")


def read_summary(path):
    """key=value lines of summary.txt (the image's or the twin's)."""
    out = {}
    for line in open(path, encoding="utf-8", errors="replace").read().splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out
