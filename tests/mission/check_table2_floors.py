#!/usr/bin/python3
"""Floors on the Monte Carlo tables of fleet_monte_carlo (paper §4, Tables 1 and 2).

    check_table2_floors.py [--table1 table1.csv] [--table2 table2.csv] [--<floor> VALUE ...]

Table 2 (dense_obstacles, baseline vs monitored): the monitor's advice must make the
mission succeed (Table 2: 100 % proposed vs 75 % baseline), keep a phi3 margin where the
baseline's approaches zero (0.28 vs 0.02 m) and need less slack (0.14 vs 1.25).
Table 1 (paper_default): every formula holds in nearly every run, phi4 in all (Table 1).

Prints every checked value against its floor, one line each:
    ok   <check>: <value> <op> <floor>
    MISS <check>: <value> <op> <floor>
(--runs N also checks the tables come from N runs per column) and exits 0 if all hold, 1 on any miss (a missing row or value is a miss), 2 on bad usage.
"""
import argparse
import csv
import math
import sys

# Rates are k/n written with four decimals: compare with a tolerance well below 1/n, so
# that e.g. 0.96 - 0.81 (0.1499999...) meets a 0.15 floor.
TOLERANCE = 1e-9


def read_table2(path):
    """{metric: (baseline, monitored)} as floats (NaN where empty or unparsable)."""
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[row["metric"]] = (number(row.get("baseline")), number(row.get("monitored")))
    return rows


def read_table1(path):
    """{formula: (success_rate, runs)}; runs = sat + vio + unknown."""
    with open(path, newline="") as f:
        return {row["formula"]: (number(row.get("success_rate")),
                                 sum(number(row.get(k) or 0) for k in ("sat", "vio", "unknown")))
                for row in csv.DictReader(f)}


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


class Checker:
    def __init__(self):
        self.misses = 0

    def check(self, name, value, op, floor):
        if op == ">=":
            ok = value >= floor - TOLERANCE
        elif op == "<=":
            ok = value <= floor + TOLERANCE
        elif op == "==":
            ok = value == floor
        elif op == "<":
            ok = value < floor
        else:
            raise ValueError(op)
        ok = ok and not math.isnan(value) and not math.isnan(floor)  # NaN: a missing value never passes
        self.misses += 0 if ok else 1
        print(f"{'ok  ' if ok else 'MISS'} {name}: {value:.6g} {op} {floor:.6g}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--table1", help="table1.csv of a 100-run paper_default Monte Carlo")
    p.add_argument("--table2", help="table2.csv of a 100 + 100-run dense_obstacles Monte Carlo")
    p.add_argument("--min-monitored-success", type=float, default=0.95)
    p.add_argument("--min-success-gain", type=float, default=0.15, help="monitored - baseline success rate")
    p.add_argument("--min-monitored-margin-m", type=float, default=0.2, help="monitored min_margin_mean_m")
    p.add_argument("--max-baseline-margin-m", type=float, default=0.05, help="baseline min_margin_mean_m")
    p.add_argument("--min-formula-success", type=float, default=0.97, help="Table 1, every formula")
    p.add_argument("--min-phi4-success", type=float, default=1.0, help="Table 1, phi4")
    p.add_argument("--runs", type=int, help="also check that every column has exactly this many runs")
    a = p.parse_args()
    if not a.table1 and not a.table2:
        p.error("give --table1 and/or --table2")

    c = Checker()
    try:
        t2 = read_table2(a.table2) if a.table2 else None
        t1 = read_table1(a.table1) if a.table1 else None
    except (OSError, KeyError, csv.Error) as e:  # KeyError: no metric/formula column
        print(f"MISS cannot read the tables: {e!r}")
        return 1
    if t2 is not None:
        nan2 = (math.nan, math.nan)
        base_ok, mon_ok = t2.get("success_rate", nan2)
        base_margin, mon_margin = t2.get("min_margin_mean_m", nan2)
        base_slack, mon_slack = t2.get("avg_slack", nan2)
        if a.runs is not None:
            base_n, mon_n = t2.get("runs", nan2)
            c.check("table2 baseline runs", base_n, "==", a.runs)
            c.check("table2 monitored runs", mon_n, "==", a.runs)
        c.check("table2 monitored success_rate", mon_ok, ">=", a.min_monitored_success)
        c.check("table2 success_rate gain (monitored - baseline)", mon_ok - base_ok, ">=", a.min_success_gain)
        c.check("table2 monitored min_margin_mean_m", mon_margin, ">=", a.min_monitored_margin_m)
        c.check("table2 baseline min_margin_mean_m", base_margin, "<=", a.max_baseline_margin_m)
        c.check("table2 monitored avg_slack < baseline avg_slack", mon_slack, "<", base_slack)
    if t1 is not None:
        nan2 = (math.nan, math.nan)
        if a.runs is not None:
            for phi in ("phi1", "phi2", "phi3", "phi4"):
                c.check(f"table1 {phi} runs", t1.get(phi, nan2)[1], "==", a.runs)
        for phi in ("phi1", "phi2", "phi3", "phi4"):
            c.check(f"table1 {phi} success_rate", t1.get(phi, nan2)[0], ">=", a.min_formula_success)
        c.check("table1 phi4 success_rate (all runs)", t1.get("phi4", nan2)[0], ">=", a.min_phi4_success)
    print(f"{c.misses} floor(s) missed" if c.misses else "every floor met")
    return 1 if c.misses else 0


if __name__ == "__main__":
    sys.exit(main())
