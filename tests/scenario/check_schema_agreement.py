#!/usr/bin/python3
"""The scenario JSON Schema against the C++ loader.

check_schema_agreement.py SCHEMA SCENARIO_DIR LOADER_TEST VERDICTS_BIN WORK

1. The schema is a valid JSON Schema (draft 2020-12) and every shipped scenario validates.
2. The same files go to the schema (python3-jsonschema) and to the loader (VERDICTS_BIN):
   the shipped scenarios, the good and bad scenarios of the loader's own tests (the JSON
   texts of parse_ok(...) and of BadValuesNameTheirPath's table in LOADER_TEST, read from the
   source so the two stay one list) and a few more below. Both must accept or both reject,
   except where the loader compares two values, which JSON Schema cannot: those files the
   loader rejects and the schema accepts, and the test says so for each (CROSS_FIELD).
Exit 0 when all hold; every disagreement is printed.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import jsonschema

# What only the loader checks (it relates two values); its messages name them.
CROSS_FIELD = ("t_f_s: must be after t_c_s", "clear_level_m: must be > warning_level_m",
               "differs from monitor.warning_level_m", "covers the base", "overlaps obstacles[",
               "parameters out of their domain")

# Beyond the loader tests' cases: one per schema rule they do not reach.
EXTRA_BAD = [
    '{"description": "no name"}',
    '{"name": "a", "colour": "red"}',
    '{"name": 5}',
    '{"name": "a", "uavs": 21}',
    '{"name": "a", "uavs": 0}',
    '{"name": "a", "tick_period_ms": 5}',
    '{"name": "a", "base": [80]}',
    '{"name": "a", "base": [80, 101]}',
    '{"name": "a", "base": [80, "0"]}',
    '{"name": "a", "uav_start": {"kind": "ring"}}',
    '{"name": "a", "ugv_start": {"kind": "formation", "spacing_m": 0}}',
    '{"name": "a", "ugv_start": {"kind": "base", "rows": 2}}',
    '{"name": "a", "signals": {"x": 1}}',
    '{"name": "a", "signals": [{"x": 1, "y": 2}]}',
    '{"name": "a", "signals": [{"x": 1, "y": 2, "variance": 0}]}',
    '{"name": "a", "signals": [' + ", ".join(['{"x": 1, "y": 2, "variance": 4}'] * 17) + ']}',
    '{"name": "a", "obstacles": [{"x": 50, "y": 50}]}',
    '{"name": "a", "obstacles": [{"x": 50, "y": 50, "r": 41}]}',
    '{"name": "a", "obstacles": [{"x": 50, "y": 50, "r": 1, "vx": 6}]}',
    '{"name": "a", "obstacles": [5]}',
    '{"name": "a", "coverage": {"neighbours": "all"}}',
    '{"name": "a", "coverage": {"sensing_radius_m": 0.1}}',
    '{"name": "a", "planner": {"inter_ugv": 1}}',
    '{"name": "a", "planner": {"gamma": 0}}',
    '{"name": "a", "monitor": {"mode": "watch"}}',
    '{"name": "a", "noise": {"position_sd_m": 2}}',
    '[1, 2]',
    # only the loader: two values compared
    '{"name": "a", "t_c_s": 100, "t_f_s": 100}',
    '{"name": "a", "base": [50, 50], "obstacles": [{"x": 50, "y": 52, "r": 5}]}',
    '{"name": "a", "obstacles": [{"x": 20, "y": 20, "r": 5}, {"x": 26, "y": 20, "r": 5}]}',
]
EXTRA_GOOD = [
    '{"name": "a", "$schema": "./scenario.schema.json"}',
    '{"name": "a", "uavs": 3.0, "seed": 4294967295}',
    '{"name": "a", "ugv_start": {"kind": "formation", "spacing_m": 2}, "coverage": {"neighbours": "range"}}',
]


def loader_cases(source):
    """The JSON texts of the loader test: (good ones, bad ones)."""
    text = Path(source).read_text()
    good = re.findall(r'parse_ok\(R"\((.*?)\)"\)', text, re.S)
    table = text[text.index("TEST(ScenarioFields, BadValuesNameTheirPath)"):]
    table = table[:table.index("for (const Case& c : cases)")]
    bad = re.findall(r'\{R"\((.*?)\)",', table, re.S) + re.findall(r'\{"([^"]*)", "t\.json', table)
    return good, bad


def main(argv):
    schema_path, scenario_dir, loader_test, verdicts_bin, work = argv[1:6]
    schema = json.loads(Path(schema_path).read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    failures = []

    shipped = sorted(p for p in Path(scenario_dir).glob("*.json") if not p.name.endswith(".schema.json"))
    good, bad = loader_cases(loader_test)
    if len(shipped) < 4 or len(good) < 5 or len(bad) < 40:
        failures.append(f"too few cases found: {len(shipped)} shipped, {len(good)} good, {len(bad)} bad "
                        f"(did {loader_test} change its form?)")
    files = [(p, True) for p in shipped]
    for tag, texts, expect in (("good", good + EXTRA_GOOD, True), ("bad", bad + EXTRA_BAD, False)):
        for k, t in enumerate(texts):
            p = work / f"{tag}_{k:02d}.json"
            p.write_text(t)
            files.append((p, expect))

    out = subprocess.run([verdicts_bin] + [str(p) for p, _ in files], capture_output=True, text=True)
    if out.returncode != 0:
        failures.append(f"{verdicts_bin} exited {out.returncode}: {out.stderr}")
    loader = {}
    for line in out.stdout.splitlines():
        verdict, rest = line.split(" ", 1)
        path, _, message = rest.partition(": ")
        loader[path] = (verdict == "accept", message)

    counts = {"agree": 0, "cross_field": 0}
    for p, expect in files:
        try:
            doc = json.loads(p.read_text())  # 1e309 reads as inf: beyond every maximum
            schema_errors = [e.message for e in validator.iter_errors(doc)]
        except ValueError as e:
            schema_errors = [f"not JSON: {e}"]
        schema_ok = not schema_errors
        loader_ok, message = loader.get(str(p), (None, "no verdict"))
        text = p.read_text()[:90]
        if loader_ok is None:
            failures.append(f"{p.name}: the loader gave no verdict")
        elif loader_ok != expect:
            failures.append(f"{p.name}: the loader {'accepts' if loader_ok else 'rejects'} what its test says it "
                            f"{'rejects' if loader_ok else 'accepts'}: {text} ({message})")
        elif schema_ok == loader_ok:
            counts["agree"] += 1
        elif not loader_ok and any(c in message for c in CROSS_FIELD):
            counts["cross_field"] += 1  # the loader alone relates two values
            print(f"schema accepts, loader rejects (two values compared, the loader's alone): {message}")
        else:
            failures.append(f"{p.name}: schema {'accepts' if schema_ok else 'rejects'}, loader "
                            f"{'accepts' if loader_ok else 'rejects'}: {text}\n    loader: {message}\n"
                            f"    schema: {'; '.join(schema_errors[:3])}")
    for f in failures:
        print("FAIL:", f)
    print(f"schema agreement: {len(files)} files ({len(shipped)} shipped scenarios), {counts['agree']} same verdict, "
          f"{counts['cross_field']} beyond a schema (two values compared), {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
