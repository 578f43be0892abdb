"""Reads the frames the analysis needs from a DBC with canmatrix, and refuses what it cannot analyse.

Per message: 11-bit ID, DLC, GenMsgCycleTime (ms; minimum inter-arrival for Event frames),
GenMsgSendType (Cyclic/Event), FleetFamily, FleetInstance. Every problem found is collected and
raised together as BadInput, each naming the message (or DBC line) it is about.
"""
import contextlib
import io
import logging
import re
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import List

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # silences its optional-format notices
import canmatrix.formats  # noqa: E402

MAX_STANDARD_ID = 0x7FF
MAX_CLASSIC_DLC = 8
SEND_TYPES = ("Cyclic", "Event")


class BadInput(Exception):
    """The DBC (or the fleet options) cannot be analysed; str() lists every reason, one a line."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


@dataclass(frozen=True)
class DbcMessage:
    name: str
    can_id: int
    dlc: int
    cycle_ms: int       # period (Cyclic) or minimum inter-arrival (Event)
    send_type: str      # "Cyclic" or "Event"
    family: str         # FleetFamily, or the message name when absent
    instance: int       # FleetInstance (0 when absent)
    secoc_auth_of: str = ""  # SecOcAuthOf: the family this SecOC authenticator follows ("" = none)

    @property
    def is_event(self):
        return self.send_type == "Event"


# "BO_ <id> <name>: <dlc> <sender>" as written in the DBC; used only to notice messages that
# canmatrix skipped (it prints and drops lines it cannot parse, e.g. an 11-bit ID above 0x7FF).
_BO_LINE = re.compile(rb"^\s*BO_\s+(\d+)\s+(\w+)\s*:")


def _load_canmatrix(path: Path):
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        db = canmatrix.formats.loadp_flat(str(path))
    return db, printed.getvalue()


def _attribute(frame, db, name):
    value = frame.attribute(name, db)
    return value.strip('"') if isinstance(value, str) else value


def load_messages(dbc_path) -> List[DbcMessage]:
    """Every message of the DBC, sorted by ID; raises BadInput listing every problem."""
    path = Path(dbc_path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise BadInput([f"{path}: cannot read the DBC: {e.strerror or e}"])
    try:
        db, parser_output = _load_canmatrix(path)
    except Exception as e:  # canmatrix raises assorted types on malformed files
        raise BadInput([f"{path}: canmatrix cannot read it as a DBC: {e}"])

    problems, bad_lines, rejected_ids = [], set(), set()
    lines = raw.splitlines()
    # canmatrix prints "error with line no: N" and the line's bytes for every line it drops.
    for n in (int(x) for x in re.findall(r"error with line no: (\d+)", parser_output)):
        bad_lines.add(n)
        text = lines[n - 1].decode("latin-1").strip() if n <= len(lines) else "?"
        bo = _BO_LINE.match(text.encode("latin-1"))
        if bo and MAX_STANDARD_ID < int(bo.group(1)) < 0x80000000:
            rejected_ids.add(bo.group(1).decode())
            problems.append(f"{path}:{n}: message {bo.group(2).decode()}: ID 0x{int(bo.group(1)):X} is neither "
                            "an 11-bit ID nor flagged extended (bit 31)")
        elif not any(f"BO_ {i} " in text for i in rejected_ids):   # attributes of a message refused above
            problems.append(f"{path}:{n}: canmatrix could not parse this line: {text}")
    loaded = {f.name for f in db.frames}
    for n, line in enumerate(lines, start=1):
        m = _BO_LINE.match(line)
        if m and n not in bad_lines and m.group(2).decode() not in loaded:
            problems.append(f"{path}:{n}: message {m.group(2).decode()} (BO_ {int(m.group(1))}) was not loaded")
    if not db.frames and not problems:
        problems.append(f"{path}: no messages (BO_ lines) found; is it a DBC?")

    # DBC attributes are keyed by ID, so those of a duplicated ID belong to no message in particular.
    sharing = defaultdict(list)
    for f in db.frames:
        sharing[(f.arbitration_id.id, f.arbitration_id.extended)].append(f.name)
    for (can_id, _), names in sharing.items():
        if len(names) > 1:
            problems.append(f"messages {' and '.join(names)}: duplicate ID 0x{can_id:03X}")

    messages = []
    for f in db.frames:
        name = f.name
        can_id = f.arbitration_id.id
        if f.arbitration_id.extended:
            problems.append(f"message {name}: extended (29-bit) ID 0x{can_id:X}; only 11-bit IDs are analysed")
        elif can_id > MAX_STANDARD_ID:
            problems.append(f"message {name}: ID 0x{can_id:X} is not an 11-bit ID")
        if getattr(f, "is_fd", False):
            problems.append(f"message {name}: CAN FD frame; only classic CAN is analysed")
        if not 0 <= f.size <= MAX_CLASSIC_DLC:
            problems.append(f"message {name}: DLC {f.size} is not 0..{MAX_CLASSIC_DLC} (classic CAN)")
        if len(sharing[(can_id, f.arbitration_id.extended)]) > 1:
            continue
        cycle = _attribute(f, db, "GenMsgCycleTime")
        try:
            cycle_ms = float(cycle) if cycle not in (None, "") else 0.0
        except ValueError:
            cycle_ms = float("nan")
        if not cycle_ms > 0:
            problems.append(f"message {name}: no GenMsgCycleTime (period or minimum inter-arrival, ms)")
        elif not cycle_ms.is_integer():
            problems.append(f"message {name}: GenMsgCycleTime {cycle} is not a whole number of ms")
        send_type = _attribute(f, db, "GenMsgSendType")
        if send_type not in SEND_TYPES:
            problems.append(f"message {name}: GenMsgSendType {send_type!r} is not one of {', '.join(SEND_TYPES)}")
        family = _attribute(f, db, "FleetFamily") or name
        try:
            instance = int(_attribute(f, db, "FleetInstance") or 0)
        except ValueError:
            problems.append(f"message {name}: FleetInstance {_attribute(f, db, 'FleetInstance')!r} is not a number")
            instance = 0
        auth_of = _attribute(f, db, "SecOcAuthOf") or ""
        if not problems:
            messages.append(DbcMessage(name, can_id, f.size, int(cycle_ms), send_type, family, instance, auth_of))
    if problems:
        raise BadInput(problems)
    return sorted(messages, key=lambda m: m.can_id)
