"""Reads and checks a mission output folder (scenario.json, the four CSV files and, when
present, target_corrections.csv).

  load_mission(out_dir) -> Mission     raises MissionInputError naming the file and line

The column lists below are the file formats; make_synthetic_mission.py writes them too.
"""
import csv
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CAN_PLAN = Path(__file__).resolve().parents[2] / "can_dbc" / "fleet.dbc"


def dbc_value_names(signal):
    """A signal's value table in the CAN plan (can_dbc/fleet.dbc), names in code order: the words
    the simulator writes into the CSV files come from the same tables (fleet_can value_name)."""
    for line in CAN_PLAN.read_text().splitlines():
        m = re.match(rf"VAL_ \d+ {signal} (.*);", line)
        if m:
            pairs = sorted((int(code), name) for code, name in re.findall(r'(\d+) "([^"]*)"', m.group(1)))
            return tuple(name for _code, name in pairs)
    raise RuntimeError(f"{CAN_PLAN}: no value table for {signal}")


VERDICTS = dbc_value_names("Verdict")
CORRECTION_REASONS = tuple(n for n in dbc_value_names("Reason") if n != "none")  # a correction has one
CHOICES = {"verdict": VERDICTS, "reason": CORRECTION_REASONS}

# Column kinds: "finite" a finite number, "optional" a finite number or empty/nan,
# "extended" any number including +-inf and nan, "index" an integer >= 0, "agent" an integer
# >= -1 (-1: the aggregate over agents), "name" a non-empty string, "verdict" and "reason" one
# of CHOICES[kind].
UAV_COLUMNS = {"t_s": "finite", "uav": "index", "x_m": "finite", "y_m": "finite",
               "centroid_x_m": "optional", "centroid_y_m": "optional", "mass_log10": "extended"}
UGV_COLUMNS = {"t_s": "finite", "ugv": "index", "x_m": "finite", "y_m": "finite",
               "target_x_m": "optional", "target_y_m": "optional", "slack": "optional",
               "qp_status": "index", "flags": "index"}
ROBUSTNESS_COLUMNS = {"t_s": "finite", "formula": "name", "agent": "agent",
                      "lower": "extended", "upper": "extended", "verdict": "verdict"}
REPORT_COLUMNS = {"formula": "name", "robustness": "extended", "verdict": "verdict",
                  "agent": "agent", "decided_at_s": "optional"}
CORRECTION_COLUMNS = {"t_s": "finite", "ugv": "index", "original_x_m": "finite",
                      "original_y_m": "finite", "corrected_x_m": "finite",
                      "corrected_y_m": "finite", "reason": "reason"}

CSV_FILES = {"uav_trace.csv": UAV_COLUMNS, "ugv_trace.csv": UGV_COLUMNS,
             "robustness.csv": ROBUSTNESS_COLUMNS, "report.csv": REPORT_COLUMNS}
# Absent file, or a header without rows: nothing of that kind happened in the mission.
OPTIONAL_CSV_FILES = {"target_corrections.csv": CORRECTION_COLUMNS}


class MissionInputError(Exception):
    """A missing or malformed input file; the message names the file (and line)."""


@dataclass
class Signal:
    x: float
    y: float
    sigma: float


@dataclass
class Obstacle:
    x: float
    y: float
    r: float
    vx: float
    vy: float

    def centre_at(self, t):
        """Centre at mission time t (scalar or array); x, y are the centre at t = 0."""
        return self.x + self.vx * np.asarray(t), self.y + self.vy * np.asarray(t)


@dataclass
class Scenario:
    name: str
    seed: int
    domain_m: float
    t_c_s: float
    t_f_s: float
    epsilon_m: float
    sensing_radius_m: float
    base: tuple
    signals: list
    obstacles: list


@dataclass
class Mission:
    scenario: Scenario
    uav: dict         # column name -> numpy array, one entry per row
    ugv: dict
    robustness: dict
    report: dict
    corrections: dict  # target_corrections.csv; empty arrays when the file is absent


def _to_number(text, convert):
    try:
        return convert(text)
    except ValueError:
        raise ValueError("is not " + ("an integer" if convert is int else "a number")) from None


def _parse_cell(text, kind):
    """The value of one CSV field of the given kind; ValueError saying why it does not fit."""
    text = text.strip()
    if kind == "name" or kind in CHOICES:
        if not text:
            raise ValueError("is empty")
        if kind in CHOICES and text not in CHOICES[kind]:
            raise ValueError(f"is not one of {', '.join(CHOICES[kind])}")
        return text
    if kind in ("index", "agent"):
        value = _to_number(text, int)
        if value < (-1 if kind == "agent" else 0):
            raise ValueError("is out of range")
        return value
    value = _to_number(text, float) if text else math.nan
    if kind == "finite" and not math.isfinite(value):
        raise ValueError("must be a finite number")
    if kind == "optional" and math.isinf(value):
        raise ValueError("must be a finite number or empty")
    return value


def _column_array(values, kind):
    if kind == "name" or kind in CHOICES:
        return np.array(values, dtype=object)
    return np.array(values, dtype=np.int64 if kind in ("index", "agent") else np.float64)


def read_csv(path, columns, allow_empty=False):
    """{column: numpy array} for the required columns of a CSV file with a header line;
    allow_empty accepts a file with the header only (empty arrays)."""
    try:
        handle = open(path, newline="")
    except OSError as e:
        raise MissionInputError(f"{path}: cannot read: {e.strerror}") from None
    with handle:
        reader = csv.reader(handle)
        header = [h.strip() for h in next(reader, [])]
        if not header:
            raise MissionInputError(f"{path}: empty file, no header line")
        missing = [c for c in columns if c not in header]
        if missing:
            raise MissionInputError(f"{path} line 1: header lacks column(s) {', '.join(missing)}"
                                    f" (expected {','.join(columns)})")
        positions = {c: header.index(c) for c in columns}
        values = {c: [] for c in columns}
        for row in reader:
            if not any(field.strip() for field in row):
                continue
            if len(row) != len(header):
                raise MissionInputError(f"{path} line {reader.line_num}: {len(row)} fields,"
                                        f" the header has {len(header)}")
            for column, kind in columns.items():
                field = row[positions[column]]
                try:
                    values[column].append(_parse_cell(field, kind))
                except ValueError as e:
                    raise MissionInputError(f"{path} line {reader.line_num}: {column} = "
                                            f"{field.strip()!r} {e}") from None
    if not values[next(iter(columns))] and not allow_empty:
        raise MissionInputError(f"{path}: no data rows after the header")
    return {c: _column_array(v, columns[c]) for c, v in values.items()}


def _number(data, key, path, positive=False):
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or (positive and value <= 0):
        need = "a positive number" if positive else "a finite number"
        raise MissionInputError(f"{path}: '{key}' must be {need}, got {value!r}")
    return float(value)


def _records(data, key, fields, path, defaults=None):
    """The list data[key] of objects, each with the numeric fields (name -> must be positive)."""
    items = data.get(key)
    if not isinstance(items, list):
        raise MissionInputError(f"{path}: '{key}' must be a list")
    records = []
    for n, item in enumerate(items):
        if not isinstance(item, dict):
            raise MissionInputError(f"{path}: '{key}[{n}]' must be an object")
        item = {**(defaults or {}), **item}
        records.append({f: _number(item, f, f"{path} {key}[{n}]", positive)
                        for f, positive in fields.items()})
    return records


def read_scenario(path):
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise MissionInputError(f"{path}: cannot read: {e.strerror}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise MissionInputError(f"{path} line {e.lineno}: invalid JSON: {e.msg}") from None
    if not isinstance(data, dict):
        raise MissionInputError(f"{path}: the top level must be an object")
    if not isinstance(data.get("name"), str) or not isinstance(data.get("seed"), int):
        raise MissionInputError(f"{path}: 'name' must be a string and 'seed' an integer")
    base = data.get("base")
    if not (isinstance(base, list) and len(base) == 2):
        raise MissionInputError(f"{path}: 'base' must be a list [x, y]")
    base_xy = tuple(_number({"base": v}, "base", path) for v in base)
    scenario = Scenario(
        name=data["name"], seed=data["seed"],
        domain_m=_number(data, "domain_m", path, positive=True),
        t_c_s=_number(data, "t_c_s", path, positive=True),
        t_f_s=_number(data, "t_f_s", path, positive=True),
        epsilon_m=_number(data, "epsilon_m", path, positive=True),
        sensing_radius_m=_number(data, "sensing_radius_m", path, positive=True),
        base=base_xy,
        signals=[Signal(**s) for s in
                 _records(data, "signals", {"x": False, "y": False, "sigma": True}, path)],
        obstacles=[Obstacle(**o) for o in _records(
            data, "obstacles", {"x": False, "y": False, "r": True, "vx": False, "vy": False}, path,
            defaults={"vx": 0.0, "vy": 0.0})])
    if scenario.t_f_s <= scenario.t_c_s:
        raise MissionInputError(f"{path}: 't_f_s' must be greater than 't_c_s'")
    return scenario


def load_mission(out_dir, monitor_only=False):
    """monitor_only: scenario.json, robustness.csv and report.csv (fleet_monitor --replay's
    outputs); the vehicle traces are empty."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise MissionInputError(f"{out_dir}: not a directory")
    scenario = read_scenario(out_dir / "scenario.json")
    vehicles = ("uav_trace.csv", "ugv_trace.csv")
    tables = {name: {c: _column_array([], kind) for c, kind in columns.items()}
              if monitor_only and name in vehicles else read_csv(out_dir / name, columns)
              for name, columns in CSV_FILES.items()}
    for name, columns in OPTIONAL_CSV_FILES.items():
        path = out_dir / name
        tables[name] = read_csv(path, columns, allow_empty=True) if path.exists() else \
            {c: _column_array([], kind) for c, kind in columns.items()}
    return Mission(scenario=scenario, uav=tables["uav_trace.csv"], ugv=tables["ugv_trace.csv"],
                   robustness=tables["robustness.csv"], report=tables["report.csv"],
                   corrections=tables["target_corrections.csv"])
