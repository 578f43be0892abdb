#!/usr/bin/python3
"""check_table2_floors.py on hand-written tables (fixtures/): the passing pair sits exactly
on every floor and must pass; the failing pair sits just past every floor and must miss each
one; a passing table changed in one value must miss exactly that check, so no check reads
the wrong row or column; floors given on the command line are used; missing rows or files
are misses, never passes.

    test_check_table2_floors.py CHECKER FIXTURE_DIR WORK_DIR
"""
import csv
import os
import subprocess
import sys

CHECKER, FIXTURES, WORK = sys.argv[1:4]
T1_PASS, T1_FAIL = os.path.join(FIXTURES, "table1_pass.csv"), os.path.join(FIXTURES, "table1_fail.csv")
T2_PASS, T2_FAIL = os.path.join(FIXTURES, "table2_pass.csv"), os.path.join(FIXTURES, "table2_fail.csv")
TABLE2_CHECKS = ["table2 baseline runs", "table2 monitored runs", "table2 monitored success_rate",
                 "table2 success_rate gain (monitored - baseline)", "table2 monitored min_margin_mean_m",
                 "table2 baseline min_margin_mean_m", "table2 monitored avg_slack < baseline avg_slack"]
TABLE1_CHECKS = ([f"table1 {p} runs" for p in ("phi1", "phi2", "phi3", "phi4")] +
                 [f"table1 {p} success_rate" for p in ("phi1", "phi2", "phi3", "phi4")] +
                 ["table1 phi4 success_rate (all runs)"])
failures = []


def run(table1, table2, *extra):
    args = [CHECKER, "--runs", "100"]
    if table1:
        args += ["--table1", table1]
    if table2:
        args += ["--table2", table2]
    p = subprocess.run([sys.executable, *args, *extra], capture_output=True, text=True)
    verdicts = {}
    for line in p.stdout.splitlines():
        if line.startswith(("ok   ", "MISS ")) and ":" in line:
            verdicts[line[5:].rsplit(":", 1)[0]] = line[:4].strip()
    return p.returncode, verdicts, p.stdout + p.stderr


def expect(what, table1, table2, rc_want, misses_want, *extra):
    rc, verdicts, out = run(table1, table2, *extra)
    checks = (TABLE1_CHECKS if table1 else []) + (TABLE2_CHECKS if table2 else [])
    missing = [c for c in checks if c not in verdicts]
    misses = {c for c, v in verdicts.items() if v == "MISS"}
    if rc != rc_want or missing or misses != set(misses_want):
        failures.append(what)
        print(f"FAIL {what}: exit {rc} (want {rc_want}), missed {sorted(misses)} (want {sorted(misses_want)}), "
              f"unreported {missing}\n{out}")
    else:
        print(f"ok   {what}")


def edited(src, name, key_col, key, col, value, drop=False):
    """A copy of src with row `key` (in key_col) changed in `col`, or dropped."""
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    fields = list(rows[0].keys())
    out = os.path.join(WORK, name)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fields)
        w.writeheader()
        for r in rows:
            if r[key_col] == key:
                if drop:
                    continue
                r[col] = value
            w.writerow(r)
    return out


os.makedirs(WORK, exist_ok=True)
expect("passing tables, every value on its floor", T1_PASS, T2_PASS, 0, [])
expect("failing tables, every value just past its floor", T1_FAIL, T2_FAIL, 1, TABLE1_CHECKS + TABLE2_CHECKS)

# One value past one floor: exactly that check misses.
t2 = lambda name, key, col, value: edited(T2_PASS, name, "metric", key, col, value)
t1 = lambda name, key, col, value: edited(T1_PASS, name, "formula", key, col, value)
expect("monitored success 0.9499", None, t2("a.csv", "success_rate", "monitored", "0.9499"), 1,
       ["table2 monitored success_rate", "table2 success_rate gain (monitored - baseline)"])
expect("baseline success 0.8101 (gain 0.1499)", None, t2("b.csv", "success_rate", "baseline", "0.8101"), 1,
       ["table2 success_rate gain (monitored - baseline)"])
expect("monitored margin 0.1999 m", None, t2("c.csv", "min_margin_mean_m", "monitored", "0.1999"), 1,
       ["table2 monitored min_margin_mean_m"])
expect("baseline margin 0.0501 m", None, t2("d.csv", "min_margin_mean_m", "baseline", "0.0501"), 1,
       ["table2 baseline min_margin_mean_m"])
expect("monitored slack equal to baseline", None, t2("e.csv", "avg_slack", "monitored", "0.0021"), 1,
       ["table2 monitored avg_slack < baseline avg_slack"])
expect("baseline 99 runs", None, t2("f.csv", "runs", "baseline", "99"), 1, ["table2 baseline runs"])
for k, phi in enumerate(("phi1", "phi2", "phi3")):
    expect(f"{phi} success 0.9699", t1(f"g{k}.csv", phi, "success_rate", "0.9699"), None, 1,
           [f"table1 {phi} success_rate"])
expect("phi4 success 0.99", t1("h.csv", "phi4", "success_rate", "0.9900"), None, 1,
       ["table1 phi4 success_rate (all runs)"])
expect("phi3 from 99 runs", t1("i.csv", "phi3", "sat", "99"), None, 1, ["table1 phi3 runs"])

# Floors from the command line.
expect("--min-monitored-success 0.97", None, T2_PASS, 1, ["table2 monitored success_rate"],
       "--min-monitored-success", "0.97")
expect("--min-success-gain 0.2", None, T2_PASS, 1, ["table2 success_rate gain (monitored - baseline)"],
       "--min-success-gain", "0.2")
expect("--min-monitored-margin-m 0.25", None, T2_PASS, 1, ["table2 monitored min_margin_mean_m"],
       "--min-monitored-margin-m", "0.25")
expect("--max-baseline-margin-m 0.01", None, T2_PASS, 1, ["table2 baseline min_margin_mean_m"],
       "--max-baseline-margin-m", "0.01")
expect("--min-formula-success 0.98", T1_PASS, None, 1, ["table1 phi1 success_rate"], "--min-formula-success", "0.98")
expect("relaxed floors let the failing Table 1 pass except its run count", T1_FAIL, None, 1,
       [f"table1 {p} runs" for p in ("phi1", "phi2", "phi3", "phi4")],
       "--min-formula-success", "0.5", "--min-phi4-success", "0.96")

# Missing data is a miss.
expect("no success_rate row", None, edited(T2_PASS, "j.csv", "metric", "success_rate", "", "", drop=True), 1,
       ["table2 monitored success_rate", "table2 success_rate gain (monitored - baseline)"])
expect("empty monitored margin", None, t2("k.csv", "min_margin_mean_m", "monitored", ""), 1,
       ["table2 monitored min_margin_mean_m"])
expect("no phi4 row", edited(T1_PASS, "l.csv", "formula", "phi4", "", "", drop=True), None, 1,
       ["table1 phi4 runs", "table1 phi4 success_rate", "table1 phi4 success_rate (all runs)"])
rc, _, out = run(None, os.path.join(WORK, "does_not_exist.csv"))
if rc != 1 or "MISS" not in out:
    failures.append("missing file")
    print(f"FAIL missing file: exit {rc}\n{out}")
else:
    print("ok   missing file")

print(f"{len(failures)} case(s) failed" if failures else "every case passed")
sys.exit(1 if failures else 0)
