"""Reading and checking the step-timing input files.

Two kinds, both written by the nodes' timing recorders (see README.md):

  fleet-timing v2   host timing records, one file per node process: wall and thread CPU time
      # fleet-timing v2
      # role=uav node=3 period_ns=100000000 clock=CLOCK_MONOTONIC cpu_clock=CLOCK_THREAD_CPUTIME_ID mode=lockstep cpu_res_ns=250
      step,start_ns,end_ns,deadline_ns,cpu_start_ns,cpu_end_ns,overrun
    A lockstep step is judged on its CPU time (cpu_end_ns - cpu_start_ns > period_ns) when the
    CPU clock is fine (resolution under 1 ms), and not judged when it counts scheduler ticks; a
    real-time step on the wall clock against its absolute deadline (end_ns > deadline_ns).

  fleet-timing v1   the same without CPU time and mode (older records): judged on the wall clock
      # fleet-timing v1
      # role=uav node=3 period_ns=100000000 clock=CLOCK_MONOTONIC
      step,start_ns,end_ns,deadline_ns,overrun

  fleet-icount v1   QEMU instruction counts (-icount shift=0), one file per role
      # fleet-icount v1
      # role=ugv image=fleet_ugv_qemu.elf period_ns=100000000
      step,instructions

Nothing here stops on bad input: every defect becomes a Problem naming the file and line,
the rows it concerns are left out of RecordFile.rows, and the caller decides what to do.
"""
import re
from dataclasses import dataclass, field
from pathlib import Path

ROLE_RE = re.compile(r"[a-z][a-z0-9_]*\Z")
UINT_RE = re.compile(r"[0-9]+\Z")
INT64_MAX = 2**63 - 1      # the recorders write int64 nanoseconds
SHOWN_VALUE_CHARS = 40     # garbage is quoted in a problem up to this length


@dataclass(frozen=True)
class Format:
    kind: str                   # "timing" or "icount"
    magic: str                  # header line without the version
    version: str
    required_keys: tuple        # keys the metadata line must carry
    columns: tuple              # the column line, in order

    @property
    def header(self):
        return f"{self.magic} {self.version}"


TIMING = Format("timing", "# fleet-timing", "v1", ("role", "node", "period_ns", "clock"),
                ("step", "start_ns", "end_ns", "deadline_ns", "overrun"))
TIMING_V2 = Format("timing", "# fleet-timing", "v2",
                   ("role", "node", "period_ns", "clock", "cpu_clock", "mode", "cpu_res_ns"),
                   ("step", "start_ns", "end_ns", "deadline_ns", "cpu_start_ns", "cpu_end_ns",
                    "overrun"))
TIMING_FORMATS = (TIMING, TIMING_V2)
ICOUNT = Format("icount", "# fleet-icount", "v1", ("role", "image", "period_ns"),
                ("step", "instructions"))
TIMING_CLOCK = "CLOCK_MONOTONIC"
TIMING_CPU_CLOCK = "CLOCK_THREAD_CPUTIME_ID"
# What a step is judged on, by the run's mode: lockstep waits for no wall clock (a preempted
# process only delays the simulator), so its CPU time; real time, its absolute deadline.
JUDGED_BY_MODE = {"lockstep": "cpu", "realtime": "wall"}
# A CPU clock whose increments are this coarse or coarser counts scheduler ticks (HZ <= 1000):
# it charges whole ticks, and where the kernel is a guest whose scheduler clock counts jiffies
# (User-Mode Linux) the host's preemption of the guest too, to the thread that was running.
# A lockstep record on such a clock (or of unknown resolution, 0) is reported, not judged.
TICK_CLOCK_RES_NS = 1_000_000
JUDGED_TEXT = {"cpu": "CPU time (CLOCK_THREAD_CPUTIME_ID) against the period",
               "wall": "wall clock (CLOCK_MONOTONIC) against the absolute deadline",
               "none": "nothing: lockstep, and the CPU clock counts scheduler ticks"}


@dataclass
class Problem:
    display: str        # the file as the user named it
    line: int           # 1-based line number; 0 when the problem concerns the whole file
    reason: str
    excluded_rows: int  # data rows this problem removed from the statistics (0: row kept)

    @property
    def where(self):
        return f"{self.display}:{self.line}" if self.line else self.display


@dataclass
class TimingRow:
    line: int
    step: int
    start_ns: int
    end_ns: int
    deadline_ns: int
    overrun: int        # the recorder's flag, 0/1
    period_ns: int = 0
    cpu_start_ns: int = None    # v2 only
    cpu_end_ns: int = None
    judged: str = "wall"        # "cpu", "wall" (JUDGED_BY_MODE) or "none" (tick CPU clock)

    @property
    def wall_ns(self):
        return self.end_ns - self.start_ns

    @property
    def cpu_ns(self):
        """Thread CPU time of the step; None in a v1 record."""
        return None if self.cpu_start_ns is None else self.cpu_end_ns - self.cpu_start_ns

    @property
    def duration_ns(self):
        """The duration the step is judged on: CPU time (lockstep; also when not judged) or
        wall time."""
        return self.wall_ns if self.judged == "wall" else self.cpu_ns

    @property
    def over_period(self):
        """The overrun recomputed from the times on the mode's clock, as the recorder flags
        it: CPU time over the period (lockstep), or end after the absolute deadline."""
        if self.judged == "wall":
            return self.end_ns > self.deadline_ns
        return self.cpu_ns > self.period_ns

    @property
    def missed(self):
        """A miss that counts: the overrun, unless the clock is not judged (tick CPU clock)."""
        return self.over_period and self.judged != "none"


@dataclass
class IcountRow:
    line: int
    step: int
    instructions: int


@dataclass
class RecordFile:
    path: Path
    display: str
    fmt: Format
    meta: dict = field(default_factory=dict)
    rows: list = field(default_factory=list)        # valid rows only, in file order
    data_rows: int = 0                              # data rows seen (valid + excluded)
    problems: list = field(default_factory=list)

    @property
    def role(self):
        return self.meta.get("role")

    @property
    def node(self):
        return self.meta.get("node")

    @property
    def period_ns(self):
        return self.meta.get("period_ns")

    @property
    def judged(self):
        """"cpu", "wall" or "none": what this file's steps are judged on (None: header unusable)."""
        return self.meta.get("judged")

    @property
    def usable(self):
        """Header understood: role and period known."""
        return self.role is not None and self.period_ns is not None

    @property
    def excluded_rows(self):
        return self.data_rows - len(self.rows)


def first_line(path):
    """The first line of a file (for picking record files out of a directory); '' if unreadable."""
    try:
        with open(path, "rb") as f:
            return f.readline(200).decode("utf-8", "replace").rstrip("\r\n")
    except OSError:
        return ""


def _read_lines(path):
    """[(line number, text)], and whether the file ends mid-line (last line without newline)."""
    text = Path(path).read_bytes().decode("utf-8", "replace")
    parts = text.split("\n")
    truncated = parts[-1] != ""
    if not truncated:
        parts.pop()
    return [(i + 1, p.rstrip("\r")) for i, p in enumerate(parts)], truncated


def _shown(value):
    return repr(value if len(value) <= SHOWN_VALUE_CHARS else value[:SHOWN_VALUE_CHARS] + "...")


def _is_data(text, fmt):
    s = text.strip()
    return s != "" and not s.startswith("#") and s != ",".join(fmt.columns)


def _parse_meta(text, fmt):
    """(meta dict, None) or (None, reason) for the '# key=value ...' line."""
    if not text.startswith("#"):
        return None, (f"metadata line missing: found {_shown(text)}, expected '# "
                      + " ".join(f"{k}=..." for k in fmt.required_keys) + "'")
    pairs = {}
    for token in text[1:].split():
        key, sep, value = token.partition("=")
        if not sep:
            return None, f"metadata token {_shown(token)} is not key=value"
        pairs.setdefault(key, value)
    missing = [k for k in fmt.required_keys if k not in pairs]
    if missing:
        return None, "metadata line lacks " + ", ".join(missing)
    meta = {"role": pairs["role"]}
    if not ROLE_RE.match(meta["role"]):
        return None, f"role {_shown(meta['role'])} is not a lowercase word"
    period = pairs["period_ns"]
    if not UINT_RE.match(period) or int(period) == 0 or int(period) > INT64_MAX:
        return None, f"period_ns {_shown(period)} is not a positive integer"
    meta["period_ns"] = int(period)
    if fmt in TIMING_FORMATS:
        node = pairs["node"]
        if not UINT_RE.match(node) or int(node) > INT64_MAX:
            return None, f"node {_shown(node)} is not a non-negative integer"
        meta["node"] = int(node)
        if pairs["clock"] != TIMING_CLOCK:
            return None, f"clock {_shown(pairs['clock'])} is not {TIMING_CLOCK}"
        meta["judged"] = "wall"
        if fmt is TIMING_V2:
            if pairs["cpu_clock"] != TIMING_CPU_CLOCK:
                return None, f"cpu_clock {_shown(pairs['cpu_clock'])} is not {TIMING_CPU_CLOCK}"
            if pairs["mode"] not in JUDGED_BY_MODE:
                return None, (f"mode {_shown(pairs['mode'])} is not "
                              + " or ".join(JUDGED_BY_MODE))
            res = pairs["cpu_res_ns"]
            if not UINT_RE.match(res) or int(res) > INT64_MAX:
                return None, f"cpu_res_ns {_shown(res)} is not a non-negative integer"
            meta["mode"] = pairs["mode"]
            meta["cpu_res_ns"] = int(res)
            meta["judged"] = JUDGED_BY_MODE[pairs["mode"]]
            if meta["judged"] == "cpu" and not 0 < int(res) < TICK_CLOCK_RES_NS:
                meta["judged"] = "none"
    else:
        if pairs["image"] == "":
            return None, "image is empty"
        meta["image"] = pairs["image"]
    return meta, None


def _check_header(lines, fmt):
    """None when lines 1-3 are the header, metadata and column lines of fmt; else (line, reason)."""
    first = lines[0][1].strip()
    if first != fmt.header:
        if first.startswith(fmt.magic + " "):
            known = [f.version for f in (TIMING_FORMATS if fmt in TIMING_FORMATS else (fmt,))]
            return 1, (f"header says version {_shown(first[len(fmt.magic) + 1:])}; "
                       f"only {' and '.join(known)} {'is' if len(known) == 1 else 'are'} "
                       "understood")
        if first.startswith("# fleet-"):
            return 1, f"header {_shown(first)} is another kind of record, expected '{fmt.header}'"
        return 1, f"header missing: line 1 is {_shown(first)}, expected '{fmt.header}'"
    if len(lines) < 2:
        return 2, "metadata line missing: file ends after the header"
    if len(lines) < 3:
        return 3, "column line missing: file ends after the metadata line"
    columns = lines[2][1].strip()
    if columns != ",".join(fmt.columns):
        return 3, f"column line is {_shown(columns)}, expected '{','.join(fmt.columns)}'"
    return None


def _parse_fields(text, fmt):
    """(dict of ints, []) or (dict of the fields that could be read, [reasons])."""
    fields = text.split(",")
    if len(fields) != len(fmt.columns):
        what = "missing fields" if len(fields) < len(fmt.columns) else "extra fields"
        return {}, [f"{what}: {len(fields)} of {len(fmt.columns)} fields ({_shown(text)})"]
    values, reasons = {}, []
    for name, raw in zip(fmt.columns, fields):
        raw = raw.strip()
        if raw == "":
            reasons.append(f"{name} is empty")
        elif not UINT_RE.match(raw):
            reasons.append(f"{name} = {_shown(raw)} is not a non-negative integer")
        elif int(raw) > INT64_MAX:
            reasons.append(f"{name} = {raw} is out of the int64 range")
        else:
            values[name] = int(raw)
    if "overrun" in values and values["overrun"] not in (0, 1):
        reasons.append(f"overrun = {values['overrun']}, expected 0 or 1")
    return values, reasons


def timing_format(path):
    """The timing format a file's first line announces (v1 when it is neither: its header
    check then names what was found)."""
    return TIMING_V2 if first_line(path).strip() == TIMING_V2.header else TIMING


def parse_file(path, fmt, display=None):
    """Reads one record file of format fmt into a RecordFile (never raises on bad content)."""
    rec = RecordFile(Path(path), display or str(path), fmt)

    def problem(line, reason, excluded):
        rec.problems.append(Problem(rec.display, line, reason, excluded))

    try:
        lines, truncated = _read_lines(path)
    except OSError as e:
        problem(0, f"cannot be read: {e.strerror}", 0)
        return rec
    if not lines:
        problem(1, "empty file: no header, no rows", 0)
        return rec

    bad_header = _check_header(lines, fmt)
    meta, meta_reason = (None, None) if bad_header else _parse_meta(lines[1][1].strip(), fmt)
    if bad_header or meta_reason:
        line, reason = bad_header or (2, meta_reason)
        # Rows are what follows the three header lines, or line 1 when there is no header.
        first_row = 4 if lines[0][1].strip() == fmt.header else 2
        rec.data_rows = sum(1 for n, t in lines if n >= first_row and _is_data(t, fmt))
        problem(line, f"{reason}; file not used ({rec.data_rows} data rows excluded)",
                rec.data_rows)
        return rec
    rec.meta = meta

    previous = None          # last valid row
    highest_step = -1        # highest step number on any row whose step field could be read
    last_line = lines[-1][0]
    for number, text in lines[3:]:
        if text.strip() == "" or text.lstrip().startswith("#"):
            continue
        rec.data_rows += 1
        if truncated and number == last_line:
            problem(number, f"file ends mid-line: last row {_shown(text)} is incomplete", 1)
            continue
        values, reasons = _parse_fields(text, fmt)
        step = values.get("step")
        if step is not None and step > highest_step + 1:
            # Steps count up by one: no row at all (valid or not) claimed these step numbers.
            first_missing = highest_step + 1
            span = f"step {first_missing} is" if step - 1 == first_missing else \
                f"steps {first_missing}..{step - 1} are"
            problem(number, f"{span} missing before step {step}", 0)
        if step is not None:
            highest_step = max(highest_step, step)
        if reasons:
            problem(number, "; ".join(reasons), 1)
            continue
        if fmt in TIMING_FORMATS:
            row = TimingRow(number, step, values["start_ns"], values["end_ns"],
                            values["deadline_ns"], values["overrun"], rec.period_ns,
                            values.get("cpu_start_ns"), values.get("cpu_end_ns"), rec.judged)
            if row.end_ns < row.start_ns:
                reasons.append(f"end_ns < start_ns (duration {row.end_ns - row.start_ns} ns)")
            if row.cpu_ns is not None and row.cpu_ns < 0:
                reasons.append(f"cpu_end_ns < cpu_start_ns (CPU time {row.cpu_ns} ns)")
        else:
            row = IcountRow(number, step, values["instructions"])
        if previous is not None:
            if step == previous.step:
                reasons.append(f"duplicate step {step} (already at line {previous.line})")
            elif step < previous.step:
                reasons.append(f"step {step} after step {previous.step} (line {previous.line}): "
                               "steps go backwards")
            if fmt in TIMING_FORMATS and row.start_ns <= previous.start_ns:
                reasons.append(f"start_ns {row.start_ns} not after start_ns {previous.start_ns} "
                               f"of step {previous.step} (line {previous.line}): "
                               "time goes backwards")
        if reasons:
            problem(number, "; ".join(reasons), 1)
            continue
        rec.rows.append(row)
        previous = row

    if not rec.rows:
        problem(0, f"no valid rows ({rec.data_rows} data rows seen)", 0)
    return rec
