#!/usr/bin/python3
"""Black-box tests of tools/timing/timing_report on synthetic record files.

  test_timing_report.py --tool PATH --work DIR [unittest arguments, e.g. Outputs or BadInput]

Outputs: statistics against values computed here by plain sorting, deadline misses, budget flag
and exit codes, icount estimate, trace.json, figures, directory input, usage errors.
Clocks: v2 records judged on the clock their mode calls for (lockstep: CPU time, or nothing on
a clock that counts scheduler ticks; real time: wall clock against the absolute deadline).
BadInput: truncated, out-of-order, duplicated, garbage, wrong-header and empty files are listed
with file:line, left out of the statistics, and give exit status 3.
The tool is run as a program; nothing of it is imported, so the reference here is independent.
"""
import argparse
import json
import math
import random
import shutil
import subprocess
import sys
import unittest
from fractions import Fraction
from pathlib import Path

TOOL = None
WORK = None
PERIOD_NS = 100_000_000
BASE_NS = 5_000_000_000_000      # some CLOCK_MONOTONIC origin
COLUMNS = "step,start_ns,end_ns,deadline_ns,overrun"
COLUMNS_V2 = "step,start_ns,end_ns,deadline_ns,cpu_start_ns,cpu_end_ns,overrun"
CPU_BASE_NS = 40_000_000          # some thread CPU time already used before the first step
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# ----------------------------------------------------------------------------- reference

def nearest_rank(values, p):
    """p-th percentile by nearest rank: the ceil(p/100 * N)-th smallest value (exact fractions)."""
    ordered = sorted(values)
    rank = max(1, math.ceil(Fraction(str(p)) * len(ordered) / 100))
    return ordered[rank - 1]


def reference(rows, period_ns=PERIOD_NS):
    """The statistics the tool must report for rows = [(step, start, end, deadline, overrun)]
    (the valid rows of one or more files; jitter per file, so rows carry their own reference)."""
    durations = [e - s for _, s, e, _, _ in rows]
    return {"count": len(rows), "min": min(durations), "median": nearest_rank(durations, 50),
            "p99": nearest_rank(durations, 99), "p99_9": nearest_rank(durations, 99.9),
            "max": max(durations), "mean": sum(durations) / len(durations),
            "misses": sum(1 for _, _, e, d, _ in rows if e > d),
            "mean_util": sum(durations) / len(durations) / period_ns,
            "worst_util": max(durations) / period_ns}


def jitters(rows, period_ns=PERIOD_NS):
    step0, start0 = rows[0][0], rows[0][1]
    return [s - (start0 + (k - step0) * period_ns) for k, s, _, _, _ in rows]


def clean_rows(rnd, n, base_ns=BASE_NS, period_ns=PERIOD_NS, max_duration_ns=3_000_000,
               max_jitter_ns=80_000):
    """n well-formed rows on an absolute-deadline schedule with random durations and jitters."""
    rows = []
    for k in range(n):
        jitter = 0 if k == 0 else rnd.randint(-max_jitter_ns // 4, max_jitter_ns)
        start = base_ns + k * period_ns + jitter
        end = start + rnd.randint(1_000, max_duration_ns)
        deadline = base_ns + (k + 1) * period_ns
        rows.append((k, start, end, deadline, int(end > deadline)))
    return rows


# ----------------------------------------------------------------------------- files

def row_text(row):
    return row if isinstance(row, str) else ",".join(str(v) for v in row)


def write_timing(path, rows, role="uav", node=1, period_ns=PERIOD_NS, header="# fleet-timing v1",
                 meta=None, columns=COLUMNS, newline_at_end=True):
    lines = [header, meta or f"# role={role} node={node} period_ns={period_ns} "
             "clock=CLOCK_MONOTONIC", columns] + [row_text(r) for r in rows]
    lines = [line for line in lines if line is not None]
    path.write_text("\n".join(lines) + ("\n" if newline_at_end else ""))
    return path


def write_timing_v2(path, rows, role="uav", node=1, mode="lockstep", period_ns=PERIOD_NS,
                    meta=None, cpu_res_ns=250):
    """rows: (step, start, end, deadline, cpu_start, cpu_end, overrun) or raw strings."""
    return write_timing(path, rows, role, node, period_ns, header="# fleet-timing v2",
                        meta=meta or f"# role={role} node={node} period_ns={period_ns} "
                        f"clock=CLOCK_MONOTONIC cpu_clock=CLOCK_THREAD_CPUTIME_ID mode={mode} "
                        f"cpu_res_ns={cpu_res_ns} rt=none", columns=COLUMNS_V2)


def lockstep_rows(rnd, n, base_ns=BASE_NS, period_ns=PERIOD_NS, max_cpu_ns=5_000_000):
    """n lockstep steps as a preempted guest records them: a tick every 1-3 s of wall time,
    a CPU time of at most max_cpu_ns, and a wall time that, on a third of the steps, is far
    beyond the period (the process was preempted mid-step). Overrun judged on CPU time."""
    rows, start, cpu = [], base_ns, CPU_BASE_NS
    for k in range(n):
        start += rnd.randint(1_000_000_000, 3_000_000_000)
        cpu_ns = rnd.randint(1_000, max_cpu_ns)
        wall_ns = cpu_ns + (rnd.randint(150_000_000, 900_000_000) if k % 3 == 1 else
                            rnd.randint(0, 200_000))
        rows.append((k, start, start + wall_ns, start + period_ns, cpu, cpu + cpu_ns,
                     int(cpu_ns > period_ns)))
        cpu += cpu_ns + rnd.randint(10_000, 90_000)
    return rows


def write_icount(path, counts, role="ugv", period_ns=PERIOD_NS, rows=None):
    lines = ["# fleet-icount v1", f"# role={role} image=fleet_{role}_qemu.elf period_ns={period_ns}",
             "step,instructions"]
    lines += rows if rows is not None else [f"{k},{n}" for k, n in enumerate(counts)]
    path.write_text("\n".join(lines) + "\n")
    return path


class ToolCase(unittest.TestCase):
    def setUp(self):
        self.dir = WORK / self.id().split(".", 1)[1]
        shutil.rmtree(self.dir, ignore_errors=True)
        self.dir.mkdir(parents=True)
        self.out = self.dir / "out"

    def run_tool(self, *args, out=True):
        cmd = [str(TOOL)] + [str(a) for a in args] + (["--out", str(self.out)] if out else [])
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        self.stdout, self.stderr = done.stdout, done.stderr
        if (self.out / "summary.json").exists():
            self.summary = json.loads((self.out / "summary.json").read_text())
            self.report = (self.out / "report.md").read_text()
        return done.returncode

    def section(self, heading):
        """The text of report.md from '## heading' to the next '## '."""
        start = self.report.index(f"## {heading}\n")
        end = self.report.find("\n## ", start + 1)
        return self.report[start:] if end < 0 else self.report[start:end]

    def assert_stats(self, got, ref, what):
        for key in ("count", "min", "median", "p99", "p99_9", "max"):
            self.assertEqual(got["duration_ns"][key], ref[key], f"{what} duration {key}")
        self.assertAlmostEqual(got["duration_ns"]["mean"], ref["mean"], delta=1e-6 * ref["mean"])
        self.assertEqual(got["deadline_misses"], ref["misses"], f"{what} misses")
        self.assertAlmostEqual(got["mean_utilisation"], ref["mean_util"], places=12)
        self.assertAlmostEqual(got["worst_utilisation"], ref["worst_util"], places=12)

    def assert_problem(self, display, line, words, excluded=None):
        """A problem at display:line whose reason contains every word, listed in report.md."""
        hits = [p for p in self.summary["problems"] if p["file"] == display and p["line"] == line
                and all(w in p["reason"] for w in words)]
        self.assertTrue(hits, f"no problem {words} at {display}:{line}: {self.summary['problems']}")
        if excluded is not None:
            self.assertEqual(sum(p["excluded_rows"] for p in hits), excluded)
        where = f"`{display}:{line}`" if line else f"`{display}`"
        self.assertIn(where, self.section("Problems"))
        return hits[0]


# ----------------------------------------------------------------------------- outputs

class Outputs(ToolCase):
    def make_fleet(self, seed=11):
        """uav nodes 1, 2 (1500 steps) and a ugv node 4 (800 steps, 6 deadline misses from late
        starts: each under the period, none over budget)."""
        rnd = random.Random(seed)
        uav = {n: clean_rows(rnd, 1500, base_ns=BASE_NS + n * 7_000) for n in (1, 2)}
        ugv = clean_rows(rnd, 800, base_ns=BASE_NS + 3_333, max_duration_ns=20_000_000)
        for k in (100, 200, 300, 400, 500, 600):
            step, _, _, deadline, _ = ugv[k]
            start = BASE_NS + 3_333 + k * PERIOD_NS + 6_000_000        # 6 ms late
            end = start + 95_000_000                                    # 95 ms: under the period
            ugv[k] = (step, start, end, deadline, int(end > deadline))
        files = {"uav1": write_timing(self.dir / "uav_1.csv", uav[1], "uav", 1),
                 "uav2": write_timing(self.dir / "uav_2.csv", uav[2], "uav", 2),
                 "ugv4": write_timing(self.dir / "ugv_4.csv", ugv, "ugv", 4)}
        return files, {"uav": uav[1] + uav[2], "ugv": ugv, "uav1": uav[1], "uav2": uav[2]}

    def test_statistics_match_an_independent_reference(self):
        files, rows = self.make_fleet()
        rc = self.run_tool("--records", *files.values())
        self.assertEqual(rc, 0, self.stdout + self.stderr)
        for role in ("uav", "ugv"):
            ref = reference(rows[role])
            host = self.summary["roles"][role]["host"]
            self.assert_stats(host, ref, role)
            ref_jitter = [abs(j) for j in (jitters(rows["uav1"]) + jitters(rows["uav2"])
                                           if role == "uav" else jitters(rows["ugv"]))]
            for key, p in (("median", 50), ("p99", 99), ("p99_9", 99.9)):
                self.assertEqual(host["abs_jitter_ns"][key], nearest_rank(ref_jitter, p))
            self.assertEqual(host["abs_jitter_ns"]["min"], min(ref_jitter))
            self.assertEqual(host["abs_jitter_ns"]["max"], max(ref_jitter))
            self.assertFalse(host["over_budget"])
            section = self.section(f"Role {role}")
            self.assertIn(f"| {ref['count']} | {ref['min'] / 1e3:.1f} | {ref['median'] / 1e3:.1f} "
                          f"| {ref['p99'] / 1e3:.1f} | {ref['p99_9'] / 1e3:.1f} "
                          f"| {ref['max'] / 1e3:.1f} |", section)
            self.assertNotIn("OVER BUDGET", section)
            print(f"  {role}: n={ref['count']} median={ref['median']} p99={ref['p99']} "
                  f"p99.9={ref['p99_9']} max={ref['max']} ns, p99|jitter|="
                  f"{nearest_rank(ref_jitter, 99)} ns, misses={ref['misses']}, "
                  f"worst util={ref['worst_util']:.4f}")
        # Per node: the uav nodes separately.
        nodes = {n["node"]: n for n in self.summary["roles"]["uav"]["nodes"]}
        self.assertEqual(sorted(nodes), [1, 2])
        for n in (1, 2):
            self.assert_stats(nodes[n], reference(rows[f"uav{n}"]), f"uav node {n}")
        self.assertEqual(self.summary["roles"]["ugv"]["host"]["deadline_misses"], 6)
        self.assertIn("nearest-rank", self.section("Method"))
        self.assertIn("None: every row of every file was used.", self.section("Problems"))

    def test_deadline_miss_fails_only_with_fail_on_miss(self):
        files, rows = self.make_fleet()
        self.assertEqual(self.run_tool("--records", *files.values()), 0)
        self.assertEqual(self.run_tool("--records", *files.values(), "--fail-on-miss"), 1)
        self.assertIn("6 deadline miss(es) (--fail-on-miss: a failure)", self.report)
        # A role without misses passes with the flag.
        self.assertEqual(self.run_tool("--records", files["uav1"], "--fail-on-miss"), 0)

    def test_overrun_column_disagreement_is_reported(self):
        rows = clean_rows(random.Random(3), 50)
        rows[10] = rows[10][:4] + (1,)                    # flag set, but end <= deadline
        rows[11] = rows[11][:4] + (1,)
        k, s, _, d, _ = rows[20]
        rows[20] = (k, s, d + 1, d, 0)                    # a miss with the flag clear
        path = write_timing(self.dir / "uav_1.csv", rows)
        self.assertEqual(self.run_tool("--records", path), 0)
        host = self.summary["roles"]["uav"]["host"]
        self.assertEqual(host["deadline_misses"], 1)      # recomputed, not the column
        self.assertEqual(host["overrun_flags"], 2)
        self.assertEqual([(d["line"], d["overrun"], d["recomputed"])
                          for d in host["overrun_disagreements"]],
                         [(14, 1, 0), (15, 1, 0), (24, 0, 1)])
        self.assertIn("**1** of 50 steps; overrun column: 2", self.section("Role uav"))
        self.assertIn(f"`{path}:14` (overrun=1, recomputed=0)", self.section("Role uav"))

    def test_over_budget_role_is_flagged_with_exit_1(self):
        rnd = random.Random(5)
        uav = write_timing(self.dir / "uav_1.csv", clean_rows(rnd, 100), "uav", 1)
        ugv_rows = clean_rows(rnd, 100)
        k, s, _, d, _ = ugv_rows[42]
        ugv_rows[42] = (k, s, s + 150_000_000, d, 1)      # 150 ms step, period 100 ms
        ugv = write_timing(self.dir / "ugv_2.csv", ugv_rows, "ugv", 2)
        self.assertEqual(self.run_tool("--records", uav, ugv), 1, self.stdout)
        self.assertTrue(self.summary["roles"]["ugv"]["over_budget"])
        self.assertFalse(self.summary["roles"]["uav"]["over_budget"])
        self.assertIn("**OVER BUDGET**: the worst step took 150000.0 µs", self.section("Role ugv"))
        self.assertNotIn("OVER BUDGET", self.section("Role uav"))
        self.assertAlmostEqual(self.summary["roles"]["ugv"]["host"]["worst_utilisation"], 1.5)
        # Exactly one period is still within budget.
        ugv_rows[42] = (k, s, s + PERIOD_NS, d, int(s + PERIOD_NS > d))
        write_timing(ugv, ugv_rows, "ugv", 2)
        self.assertEqual(self.run_tool("--records", uav, ugv), 0, self.stdout)

    def test_icount_estimate_is_instructions_over_cpu_hz(self):
        rnd = random.Random(8)
        counts = [rnd.randint(2_000, 90_000) for _ in range(400)]
        icount = write_icount(self.dir / "ugv.icount.csv", counts, "ugv")
        records = write_timing(self.dir / "ugv_1.csv", clean_rows(rnd, 10), "ugv", 1)
        cpu_hz = 1_000_000          # budget: 100 ms * 1 MHz = 100 000 instructions
        self.assertEqual(self.run_tool("--records", records, "--icount", icount,
                                       "--cpu-hz", cpu_hz), 0, self.stdout)
        c = self.summary["roles"]["ugv"]["icount"]
        for key, p in (("median", 50), ("p99", 99)):
            self.assertEqual(c["instructions"][key], nearest_rank(counts, p))
        self.assertEqual(c["instructions"]["max"], max(counts))
        self.assertEqual(c["instructions"]["min"], min(counts))
        for key in ("min", "median", "p99", "max"):
            self.assertAlmostEqual(c["estimate_s"][key], c["instructions"][key] / cpu_hz, places=15)
        self.assertAlmostEqual(c["worst_utilisation"], max(counts) / cpu_hz / 0.1, places=12)
        section = self.section("Role ugv")
        self.assertIn(f"| estimated target time at 1 MHz [µs] (estimate) | 400 | "
                      f"{min(counts):.3f} |", section)     # 1 MHz: 1 instruction = 1 µs
        self.assertIn("assuming 1 instruction per cycle and no wait states", section)
        self.assertIn("Budget (icount estimate): ok", section)
        self.assertTrue((self.out / "icount_ugv.png").stat().st_size > 0)
        print(f"  icount: max {max(counts)} instructions -> {max(counts) / cpu_hz * 1e6:.0f} us "
              "at 1 MHz")
        # One step over 100 000 instructions: over budget by the estimate alone.
        counts[123] = 150_000
        write_icount(icount, counts, "ugv")
        self.assertEqual(self.run_tool("--records", records, "--icount", icount,
                                       "--cpu-hz", cpu_hz), 1, self.stdout)
        self.assertIn("**OVER BUDGET (icount estimate)**: the worst step, 150000 instructions",
                      self.section("Role ugv"))
        self.assertFalse(self.summary["roles"]["ugv"]["host"]["over_budget"])
        # The same counts fit at the default 180 MHz.
        self.assertEqual(self.run_tool("--records", records, "--icount", icount), 0)
        self.assertEqual(self.summary["cpu_hz"], 180e6)

    def test_trace_holds_one_complete_event_per_valid_row(self):
        files, rows = self.make_fleet()
        self.assertEqual(self.run_tool("--records", *files.values()), 0)
        trace = json.loads((self.out / "trace.json").read_text())
        events = trace["traceEvents"]
        complete = [e for e in events if e["ph"] == "X"]
        self.assertEqual(len(complete), 1500 + 1500 + 800)
        processes = {e["pid"]: e["args"]["name"] for e in events
                     if e["ph"] == "M" and e["name"] == "process_name"}
        threads = {(e["pid"], e["tid"]): e["args"]["name"] for e in events
                   if e["ph"] == "M" and e["name"] == "thread_name"}
        self.assertEqual(sorted(processes.values()), ["uav", "ugv"])
        pid_of = {name: pid for pid, name in processes.items()}
        self.assertEqual(threads, {(pid_of["uav"], 1): "node 1", (pid_of["uav"], 2): "node 2",
                                   (pid_of["ugv"], 4): "node 4"})
        t0 = min(r[1] for r in rows["uav"] + rows["ugv"])
        expected = {(pid_of["uav"], 1): rows["uav1"], (pid_of["uav"], 2): rows["uav2"],
                    (pid_of["ugv"], 4): rows["ugv"]}
        for key, want in expected.items():
            got = [e for e in complete if (e["pid"], e["tid"]) == key]
            self.assertEqual(len(got), len(want))
            for e, (step, start, end, _, _) in zip(got, want):
                self.assertEqual(e["args"]["step"], step)
                self.assertIsInstance(e["ts"], (int, float))
                self.assertGreaterEqual(e["ts"], 0)
                self.assertGreaterEqual(e["dur"], 0)
                self.assertAlmostEqual(e["ts"], (start - t0) / 1e3, delta=1e-3)
                self.assertAlmostEqual(e["dur"], (end - start) / 1e3, delta=1e-3)
        # Only the run asked for.
        self.assertEqual(self.run_tool("--records", *files.values(), "--trace-run", files["ugv4"]),
                         0)
        trace = json.loads((self.out / "trace.json").read_text())
        complete = [e for e in trace["traceEvents"] if e["ph"] == "X"]
        self.assertEqual(len(complete), 800)
        self.assertEqual({(e["pid"], e["tid"]) for e in complete}, {(1, 4)})
        self.assertEqual(min(e["ts"] for e in complete), 0)
        print(f"  trace: {1500 + 1500 + 800} X events for 3 files, 800 with --trace-run")

    def test_figures_exist_and_are_png(self):
        files, _ = self.make_fleet()
        icount = write_icount(self.dir / "ugv.icount.csv", [5_000 + k for k in range(50)])
        self.assertEqual(self.run_tool("--records", *files.values(), "--icount", icount), 0)
        names = ["hist_uav.png", "series_uav.png", "hist_ugv.png", "series_ugv.png",
                 "icount_ugv.png"]
        for name in names:
            data = (self.out / name).read_bytes()
            self.assertTrue(data.startswith(PNG_SIGNATURE), name)
            self.assertGreater(len(data), 5_000, name)
            self.assertIn(f"]({name})", self.report)
        self.assertEqual(sorted(p.name for p in self.out.glob("*.png")), sorted(names))
        self.assertFalse((self.out / "icount_uav.png").exists())

    def test_directories_are_searched_for_record_files(self):
        rnd = random.Random(2)
        run = self.dir / "run1"
        (run / "nodes").mkdir(parents=True)
        write_timing(run / "nodes" / "uav_1.csv", clean_rows(rnd, 30), "uav", 1)
        write_timing(run / "ugv_2.csv", clean_rows(rnd, 40), "ugv", 2)
        (run / "uav_trace.csv").write_text("t_s,uav,x_m\n0,1,2\n")
        write_icount(run / "ugv.icount.csv", [1000] * 5)
        self.assertEqual(self.run_tool("--records", run, "--icount", run), 0,
                         self.stdout + self.stderr)
        self.assertEqual(self.summary["roles"]["uav"]["host"]["steps"], 30)
        self.assertEqual(self.summary["roles"]["ugv"]["host"]["steps"], 40)
        self.assertEqual(self.summary["roles"]["ugv"]["icount"]["steps"], 5)
        self.assertEqual([s["file"] for s in self.summary["skipped"]], [str(run / "uav_trace.csv")])

    def test_usage_errors_exit_2_and_write_nothing(self):
        good = write_timing(self.dir / "uav_1.csv", clean_rows(random.Random(1), 5))
        empty_dir = self.dir / "nothing"
        empty_dir.mkdir()
        write_timing(self.dir / "other.csv", clean_rows(random.Random(1), 5))
        for args, out in ((["--records", good], False),
                          (["--records", self.dir / "missing.csv"], True),
                          (["--records", good, "--cpu-hz", "0"], True),
                          (["--records", good, "--cpu-hz", "fast"], True),
                          (["--records", empty_dir], True),
                          (["--records", good, "--trace-run", self.dir / "other.csv"], True),
                          (["--records", good, "--bogus"], True)):
            self.assertEqual(self.run_tool(*args, out=out), 2, args)
            self.assertFalse(self.out.exists(), args)
        done = subprocess.run([str(TOOL), "--help"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0)
        for text in ("exit status", "0  all fine", "1  a role over budget", "2  usage error",
                     "3  input problems"):
            self.assertIn(text, done.stdout)


# ----------------------------------------------------------------------------- clocks

class Clocks(ToolCase):
    """fleet-timing v2: each record judged on the clock its mode calls for."""

    def test_lockstep_is_judged_on_cpu_time(self):
        """A clean lockstep run whose wall times are inflated by preemption: no failure."""
        rnd = random.Random(31)
        rows = {n: lockstep_rows(rnd, 90) for n in (0, 1)}
        paths = [write_timing_v2(self.dir / f"ugv_{n}.csv", rows[n], "ugv", n) for n in (0, 1)]
        wall_misses = sum(1 for n in (0, 1) for r in rows[n] if r[2] > r[3])
        self.assertGreater(wall_misses, 50)        # the wall clock alone would fail the run
        self.assertEqual(self.run_tool("--records", *paths, "--fail-on-miss"), 0,
                         self.stdout + self.stderr)
        host = self.summary["roles"]["ugv"]["host"]
        cpu = [r[5] - r[4] for n in (0, 1) for r in rows[n]]
        wall = [r[2] - r[1] for n in (0, 1) for r in rows[n]]
        self.assertEqual(host["judged"], ["cpu"])
        for key, ref in (("duration_ns", cpu), ("cpu_ns", cpu), ("wall_ns", wall)):
            self.assertEqual(host[key]["max"], max(ref), key)
            self.assertEqual(host[key]["median"], nearest_rank(ref, 50), key)
        self.assertEqual(host["deadline_misses"], 0)
        self.assertAlmostEqual(host["worst_utilisation"], max(cpu) / PERIOD_NS, places=12)
        self.assertFalse(host["over_budget"])
        self.assertEqual(host["overrun_disagreements"], [])
        section = self.section("Role ugv")
        self.assertIn("Judged on **CPU time (CLOCK_THREAD_CPUTIME_ID) against the period**",
                      section)
        self.assertIn(f"| wall time (end − start), reported, not judged [µs] | {len(wall)} ", section)
        self.assertNotIn("OVER BUDGET", self.report + self.stdout)
        self.assertIn("All fine", self.report)
        print(f"  lockstep: {wall_misses} of {len(wall)} steps beyond the period on the wall "
              f"clock (max {max(wall) / 1e6:.0f} ms), CPU max {max(cpu) / 1e6:.2f} ms: exit 0")

    def test_lockstep_cpu_overrun_flags_and_names_the_step(self):
        rnd = random.Random(32)
        uav = write_timing_v2(self.dir / "uav_0.csv", lockstep_rows(rnd, 60), "uav", 0)
        rows = lockstep_rows(rnd, 60)
        k, s, _, d, c0, _, _ = rows[37]
        rows[37] = (k, s, s + 260_000_000, d, c0, c0 + 250_000_000, 1)   # 250 ms of CPU
        for i in range(38, 60):                                          # later CPU readings
            r = rows[i]
            rows[i] = r[:4] + (r[4] + 250_000_000, r[5] + 250_000_000, r[6])
        ugv = write_timing_v2(self.dir / "ugv_3.csv", rows, "ugv", 3)
        self.assertEqual(self.run_tool("--records", uav, ugv), 1, self.stdout)
        host = self.summary["roles"]["ugv"]["host"]
        self.assertTrue(host["over_budget"])
        self.assertEqual(host["deadline_misses"], 1)
        self.assertEqual(host["worst_step"]["step"], 37)
        self.assertEqual(host["worst_step"]["line"], 3 + 38)
        self.assertEqual(host["worst_step"]["duration_ns"], 250_000_000)
        self.assertFalse(self.summary["roles"]["uav"]["over_budget"])
        verdict = " ".join(self.summary["verdict"])
        self.assertIn(f"ugv (step 37 of {ugv}: 250000.0 µs of CPU time, period 100000.0 µs)",
                      verdict)
        self.assertIn("**OVER BUDGET**: the worst step took 250000.0 µs of CPU time, longer than "
                      f"the period of 100000.0 µs: step 37, `{ugv}:41`", self.section("Role ugv"))
        self.assertIn(f"step 37 of {ugv}", self.stdout)
        self.assertIn("OVER BUDGET", self.stdout)

    def test_lockstep_on_a_tick_cpu_clock_is_not_judged(self):
        """CPU time in whole 10 ms ticks, host preemption charged to the running thread (as
        User-Mode Linux's clock): over-period steps are listed as unconfirmed, not failures."""
        rnd = random.Random(34)
        rows = lockstep_rows(rnd, 50)
        tick = 10_000_000
        for i, r in enumerate(rows):
            c0 = r[4] // tick * tick
            c1 = c0 + (r[5] - r[4]) // tick * tick + (300_000_000 if i == 17 else 0)
            rows[i] = r[:4] + (c0 + i * 400_000_000, c1 + i * 400_000_000, int(c1 - c0 > PERIOD_NS))
        coarse = write_timing_v2(self.dir / "monitor_0.csv", rows, "monitor", 0, cpu_res_ns=tick)
        unknown = write_timing_v2(self.dir / "monitor_1.csv", rows, "monitor", 1, cpu_res_ns=0)
        self.assertEqual(self.run_tool("--records", coarse, unknown, "--fail-on-miss"), 0,
                         self.stdout)
        host = self.summary["roles"]["monitor"]["host"]
        self.assertEqual(host["judged"], ["none"])
        self.assertEqual(host["deadline_misses"], 0)
        self.assertFalse(host["over_budget"])
        self.assertIsNone(host["worst_step"])
        self.assertEqual([(u["file"], u["step"], u["cpu_ns"]) for u in host["unconfirmed"]],
                         [(str(coarse), 17, 300_000_000), (str(unknown), 17, 300_000_000)])
        section = self.section("Role monitor")
        self.assertIn("Judged on **nothing: lockstep, and the CPU clock counts scheduler ticks**",
                      section)
        self.assertIn(f"step 17 of `{coarse}:21` (300000.0 µs)", section)
        self.assertNotIn("OVER BUDGET", self.report + self.stdout)
        self.assertIn("2 step(s) over the period on a CPU clock that counts scheduler ticks",
                      " ".join(self.summary["verdict"]))
        self.assertIn("2 unconfirmed over the period", self.stdout)

    def test_realtime_is_judged_on_the_wall_clock_against_the_deadline(self):
        rnd = random.Random(33)
        rows, cpu = [], CPU_BASE_NS
        for k, s, e, d, _ in clean_rows(rnd, 80):
            rows.append((k, s, e, d, cpu, cpu + (e - s) // 2, int(e > d)))
            cpu += e - s
        for k in (10, 20, 30):                         # started 99 ms late: ends after the deadline
            _, _, _, d, c0, _, _ = rows[k]
            s = d - PERIOD_NS + 99_000_000
            rows[k] = (k, s, s + 2_000_000, d, c0, c0 + 500_000, 1)
        path = write_timing_v2(self.dir / "ugv_1.csv", rows, "ugv", 1, mode="realtime")
        self.assertEqual(self.run_tool("--records", path), 0, self.stdout)
        host = self.summary["roles"]["ugv"]["host"]
        self.assertEqual(host["judged"], ["wall"])
        self.assertEqual(host["deadline_misses"], 3)
        self.assertEqual(host["duration_ns"]["max"], max(r[2] - r[1] for r in rows))
        self.assertEqual(host["cpu_ns"]["max"], max(r[5] - r[4] for r in rows))
        self.assertIn("Judged on **wall clock (CLOCK_MONOTONIC) against the absolute deadline**",
                      self.section("Role ugv"))
        self.assertIn("| CPU time (cpu_end − cpu_start), reported [µs] |", self.section("Role ugv"))
        self.assertEqual(self.run_tool("--records", path, "--fail-on-miss"), 1, self.stdout)
        # A wall-clock step longer than the period is over budget, whatever its CPU time.
        k, s, _, d, c0, _, _ = rows[50]
        rows[50] = (k, s, s + 150_000_000, d, c0, c0 + 1_000_000, 1)
        write_timing_v2(path, rows, "ugv", 1, mode="realtime")
        self.assertEqual(self.run_tool("--records", path), 1, self.stdout)
        self.assertIn(f"ugv (step 50 of {path}: 150000.0 µs of wall time",
                      " ".join(self.summary["verdict"]))


# ----------------------------------------------------------------------------- bad input

class BadInput(ToolCase):
    def test_truncated_file_drops_the_partial_row(self):
        rows = clean_rows(random.Random(21), 100)
        k, s, _, d, _ = rows[-1]
        rows[-1] = (k, s, s + 99_000_000, d, 1)         # the longest step, cut mid-line below
        path = self.dir / "uav_1.csv"
        text = write_timing(path, rows).read_text()
        path.write_text(text[:-5])                      # the last row loses its end and newline
        self.assertEqual(self.run_tool("--records", path), 3, self.stdout)
        self.assert_problem(str(path), 103, ["ends mid-line"], excluded=1)
        self.assert_stats(self.summary["roles"]["uav"]["host"], reference(rows[:-1]), "truncated")
        self.assertIn("1 data row(s) excluded", self.section("Problems"))
        self.assertIn("**1 rows excluded**", self.section("Role uav"))
        self.assertTrue((self.out / "trace.json").exists())
        self.assertEqual(sum(1 for e in json.loads((self.out / "trace.json").read_text())
                             ["traceEvents"] if e["ph"] == "X"), 99)

    def test_out_of_order_and_duplicate_rows_are_excluded(self):
        rows = clean_rows(random.Random(22), 60)
        bad = {}
        # Extreme durations, so including any of them would change the max or the min.
        dup = (rows[10][0], rows[10][1] + 5_000, rows[10][1] + 90_000_000, rows[10][3], 0)
        back = (3, rows[20][1] + 1_000, rows[20][1] + 80_000_000, rows[20][3], 0)
        k, s, e, d, o = rows[30]
        time_back = (k + 1, s - 1_000, s + 70_000_000, d + PERIOD_NS, 0)
        k, s, e, d, o = rows[45]
        negative = (k + 1, s + PERIOD_NS, s + PERIOD_NS - 10, d + PERIOD_NS, 0)
        lines = []
        for i, r in enumerate(rows):
            lines.append(r)
            if i == 10:
                lines.append(dup)
                bad["dup"] = len(lines) + 3
            if i == 20:
                lines.append(back)
                bad["back"] = len(lines) + 3
            if i == 30:
                lines.append(time_back)
                bad["time_back"] = len(lines) + 3
            if i == 45:
                lines.append(negative)
                bad["negative"] = len(lines) + 3
        path = write_timing(self.dir / "uav_1.csv", lines)
        self.assertEqual(self.run_tool("--records", path), 3, self.stdout)
        p = str(path)
        self.assert_problem(p, bad["dup"], ["duplicate step 10", f"line {bad['dup'] - 1}"], 1)
        self.assert_problem(p, bad["back"], ["step 3 after step 20", "backwards"], 1)
        self.assert_problem(p, bad["time_back"], ["start_ns", "time goes backwards"], 1)
        self.assert_problem(p, bad["negative"], ["end_ns < start_ns", "-10 ns"], 1)
        # Steps 31 and 46 follow their bad twins; they are valid and kept.
        host = self.summary["roles"]["uav"]["host"]
        self.assert_stats(host, reference(rows), "out of order")
        self.assertEqual(host["abs_jitter_ns"]["max"], max(abs(j) for j in jitters(rows)))
        self.assertEqual(self.summary["excluded_rows"], 4)
        self.assertIn("4 data row(s) excluded", self.section("Problems"))
        print(f"  out of order: 4 rows excluded at lines {sorted(bad.values())}, "
              f"max stays {reference(rows)['max']} ns")

    def test_garbage_rows_are_listed_and_excluded(self):
        rows = clean_rows(random.Random(23), 40)
        garbage = {"missing fields": "12,5000000000000",
                   "extra fields": "12,1,2,3,0,7",
                   "is not a non-negative integer": "12,abc,5000000000000,5000000000000,0",
                   "end_ns is empty": "12,5000000000000,,5000000000000,0",
                   "-7": "12,-7,5000000000000,5000000000000,0",
                   "overrun = 2": "12,5000000000000,5000000000001,5000000000002,2",
                   "out of the int64 range": "12,99999999999999999999,1,1,0",
                   "\ufffd": "\xff\x00\x01garbage,,,,",
                   }
        lines = rows[:12]
        where = {}
        for reason, text in garbage.items():
            lines.append(text)
            where[reason] = len(lines) + 3
        lines += [""] + rows[12:]                       # a blank line is not a row
        path = self.dir / "uav_1.csv"
        write_timing(path, lines)
        # Make the junk row raw bytes: 0xff is not UTF-8.
        path.write_bytes(path.read_bytes().replace("\xff".encode(), b"\xff"))
        self.assertEqual(self.run_tool("--records", path), 3, self.stdout)
        for reason, line in where.items():
            self.assert_problem(str(path), line, [reason], excluded=1)
        self.assert_stats(self.summary["roles"]["uav"]["host"], reference(rows), "garbage")
        self.assertEqual(self.summary["excluded_rows"], len(garbage))
        print(f"  garbage: {len(garbage)} rows excluded, {len(rows)} kept")

    def test_bad_v2_records_are_reported(self):
        rnd = random.Random(41)
        rows = lockstep_rows(rnd, 30)
        k, s, e, d, c0, c1, o = rows[12]
        rows[12] = (k, s, e, d, c1, c0, o)                       # CPU time going backwards
        rows[20] = ",".join(str(v) for v in rows[20][:5]) + ",,0"   # cpu_end_ns empty
        good = write_timing_v2(self.dir / "uav_1.csv", rows, "uav", 1)
        base = "# role=ugv node={} period_ns=100000000 clock=CLOCK_MONOTONIC"
        mode = write_timing_v2(self.dir / "ugv_2.csv", lockstep_rows(rnd, 20), meta=(
            base.format(2) + " cpu_clock=CLOCK_THREAD_CPUTIME_ID mode=turbo cpu_res_ns=100"))
        clock = write_timing_v2(self.dir / "ugv_3.csv", lockstep_rows(rnd, 20), meta=(
            base.format(3) + " cpu_clock=CLOCK_MONOTONIC mode=lockstep cpu_res_ns=100"))
        missing = write_timing_v2(self.dir / "ugv_4.csv", lockstep_rows(rnd, 20), meta=(
            base.format(4) + " mode=lockstep cpu_res_ns=100"))
        old_columns = write_timing(self.dir / "ugv_5.csv", clean_rows(rnd, 20), "ugv", 5,
                                   header="# fleet-timing v2")
        self.assertEqual(self.run_tool("--records", good, mode, clock, missing, old_columns), 3,
                         self.stdout)
        self.assert_problem(str(good), 16, ["cpu_end_ns < cpu_start_ns"], excluded=1)
        self.assert_problem(str(good), 24, ["cpu_end_ns is empty"], excluded=1)
        self.assert_problem(str(mode), 2, ["mode 'turbo'", "file not used"], excluded=20)
        self.assert_problem(str(clock), 2, ["cpu_clock 'CLOCK_MONOTONIC'"], excluded=20)
        self.assert_problem(str(missing), 2, ["lacks cpu_clock"], excluded=20)
        self.assert_problem(str(old_columns), 3, ["column line"], excluded=20)
        self.assertEqual(self.summary["roles"]["uav"]["host"]["steps"], 28)

    def test_wrong_or_missing_header_excludes_the_file(self):
        rnd = random.Random(24)
        good_rows = clean_rows(rnd, 30)
        good = write_timing(self.dir / "uav_1.csv", good_rows, "uav", 1)
        cases = {
            "v3": (write_timing(self.dir / "ugv_2.csv", clean_rows(rnd, 20), "ugv", 2,
                                header="# fleet-timing v3"), 1,
                   ["version 'v3'", "only v1 and v2 are understood"]),
            "none": (write_timing(self.dir / "ugv_3.csv", clean_rows(rnd, 20), "ugv", 3,
                                  header=None), 1, ["header missing"]),
            "icount": (write_timing(self.dir / "ugv_4.csv", clean_rows(rnd, 20), "ugv", 4,
                                    header="# fleet-icount v1"), 1, ["another kind of record"]),
            "clock": (write_timing(self.dir / "ugv_5.csv", clean_rows(rnd, 20), meta=(
                "# role=ugv node=5 period_ns=100000000 clock=CLOCK_REALTIME")), 2,
                ["CLOCK_REALTIME"]),
            "role": (write_timing(self.dir / "ugv_6.csv", clean_rows(rnd, 20), meta=(
                "# role=UGV node=6 period_ns=100000000 clock=CLOCK_MONOTONIC")), 2,
                ["lowercase word"]),
            "period": (write_timing(self.dir / "ugv_7.csv", clean_rows(rnd, 20), meta=(
                "# role=ugv node=7 period_ns=0 clock=CLOCK_MONOTONIC")), 2, ["period_ns"]),
            "columns": (write_timing(self.dir / "ugv_8.csv", clean_rows(rnd, 20), "ugv", 8,
                                     columns="step,start_ns,end_ns,overrun,deadline_ns"), 3,
                        ["column line"]),
        }
        paths = [good] + [c[0] for c in cases.values()]
        self.assertEqual(self.run_tool("--records", *paths), 3, self.stdout)
        for name, (path, line, words) in cases.items():
            self.assert_problem(str(path), line, words + ["file not used"], excluded=20)
        self.assertEqual(self.summary["excluded_rows"], 20 * len(cases))
        self.assertEqual(list(self.summary["roles"]), ["uav"])   # no ugv file was usable
        self.assert_stats(self.summary["roles"]["uav"]["host"], reference(good_rows), "good")
        self.assertIn(f"{20 * len(cases)} data row(s) excluded", self.section("Problems"))

    def test_empty_and_header_only_files_are_reported_without_dividing_by_zero(self):
        empty = self.dir / "uav_1.csv"
        empty.write_bytes(b"")
        header_only = write_timing(self.dir / "monitor_9.csv", [], "monitor", 9)
        self.assertEqual(self.run_tool("--records", empty, header_only), 3,
                         self.stdout + self.stderr)
        self.assertNotIn("Traceback", self.stderr)
        self.assert_problem(str(empty), 1, ["empty file"], excluded=0)
        self.assert_problem(str(header_only), 0, ["no valid rows"], excluded=0)
        monitor = self.summary["roles"]["monitor"]["host"]
        self.assertEqual(monitor["steps"], 0)
        self.assertIsNone(monitor["duration_ns"])
        self.assertIn("No valid rows", self.section("Role monitor"))
        for name in ("hist_monitor.png", "series_monitor.png", "trace.json"):
            self.assertGreater((self.out / name).stat().st_size, 0, name)
        trace = json.loads((self.out / "trace.json").read_text())
        self.assertEqual([e for e in trace["traceEvents"] if e["ph"] == "X"], [])

    def test_step_gap_is_reported_and_later_rows_kept(self):
        rows = clean_rows(random.Random(25), 20)
        kept = rows[:5] + rows[8:]                       # steps 5..7 never written
        path = write_timing(self.dir / "uav_1.csv", kept)
        self.assertEqual(self.run_tool("--records", path), 3)
        self.assert_problem(str(path), 9, ["steps 5..7 are missing before step 8"], excluded=0)
        host = self.summary["roles"]["uav"]["host"]
        self.assert_stats(host, reference(kept), "gap")
        # Jitter of the rows after the gap still uses their own step numbers.
        self.assertEqual(host["abs_jitter_ns"]["max"], max(abs(j) for j in jitters(kept)))
        self.assertEqual(self.summary["excluded_rows"], 0)

    def test_bad_icount_rows_are_excluded(self):
        counts = [1000 + 10 * k for k in range(30)]
        lines = [f"{k},{n}" for k, n in enumerate(counts)]
        lines.insert(10, "9,999999")                     # duplicate step 9 (line 14)
        lines.insert(20, "19,many")                      # non-numeric (line 24)
        lines.insert(25, "3,888888")                     # backwards (line 29)
        path = write_icount(self.dir / "ugv.icount.csv", None, rows=lines)
        path.write_text(path.read_text() + "30,77777")  # truncated last line
        last_line = 3 + len(lines) + 1
        records = write_timing(self.dir / "ugv_1.csv", clean_rows(random.Random(26), 5), "ugv", 1)
        self.assertEqual(self.run_tool("--records", records, "--icount", path), 3, self.stdout)
        p = str(path)
        self.assert_problem(p, 14, ["duplicate step 9"], 1)
        self.assert_problem(p, 24, ["instructions = 'many'"], 1)
        self.assert_problem(p, 29, ["step 3 after step", "backwards"], 1)
        self.assert_problem(p, last_line, ["ends mid-line"], 1)
        c = self.summary["roles"]["ugv"]["icount"]
        self.assertEqual(c["instructions"]["count"], 30)
        self.assertEqual(c["instructions"]["max"], max(counts))
        self.assertEqual(c["instructions"]["median"], nearest_rank(counts, 50))

    def test_input_problems_take_precedence_over_budget(self):
        rows = clean_rows(random.Random(27), 30)
        k, s, _, d, _ = rows[7]
        rows[7] = (k, s, s + 120_000_000, d, 1)
        path = write_timing(self.dir / "uav_1.csv", rows + ["30,1,2"])
        self.assertEqual(self.run_tool("--records", path), 3)
        self.assertIn("**OVER BUDGET**", self.section("Role uav"))
        self.assertTrue(self.summary["roles"]["uav"]["over_budget"])
        self.assert_problem(str(path), 34, ["missing fields"], 1)
        self.assertIn("Over budget", " ".join(self.summary["verdict"]))


def main():
    global TOOL, WORK
    parser = argparse.ArgumentParser()
    parser.add_argument("--tool", required=True, type=Path)
    parser.add_argument("--work", required=True, type=Path)
    args, rest = parser.parse_known_args()
    TOOL, WORK = args.tool.resolve(), args.work.resolve()
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=[sys.argv[0], "-v"] + rest, buffer=False)


if __name__ == "__main__":
    main()
