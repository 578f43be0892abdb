"""Writing the analysis down: report.md for people, summary.json (the same numbers, in ns and
unrounded) for scripts."""
import json
from dataclasses import dataclass, field

from timing_records import JUDGED_TEXT
from timing_stats import PERCENTILE_METHOD

PROBLEMS_LISTED_PER_FILE = 100   # report.md lists this many per file; summary.json has them all
DISAGREEMENTS_LISTED = 20
ICOUNT_ESTIMATE_NOTE = ("instructions / cpu_hz, assuming 1 instruction per cycle and no "
                        "wait states (flash wait states, bus stalls and interrupts make the real "
                        "target slower)")


@dataclass
class RoleResult:
    role: str
    host: object = None          # HostStats over every timing file of the role, or None
    nodes: list = field(default_factory=list)   # HostStats per timing file
    icount: object = None        # IcountStats, or None

    @property
    def over_budget(self):
        return bool((self.host and self.host.over_budget) or
                    (self.icount and self.icount.over_budget))


@dataclass
class Analysis:
    roles: list                  # RoleResult, in report order
    timing_files: list
    icount_files: list
    skipped: list                # (path, why) files in directories that were not records
    cpu_hz: float
    fail_on_miss: bool
    trace_files: list = field(default_factory=list)
    trace_events: int = 0
    exit_status: int = 0
    verdict: list = field(default_factory=list)   # sentences explaining the exit status

    @property
    def problems(self):
        return [p for f in self.timing_files + self.icount_files for p in f.problems]

    @property
    def excluded_rows(self):
        return sum(f.excluded_rows for f in self.timing_files + self.icount_files)


def us(ns):
    return f"{ns / 1e3:.1f}"


def pct(fraction):
    if fraction is None:
        return "not judged"
    value = 100 * fraction
    return f"{value:.2g} %" if 0 < value < 0.01 else f"{value:.2f} %"


CLOCK_WORDS = {"cpu": "CPU time", "wall": "wall time", "none": "CPU time, not judged"}
MISS_RULE = {"cpu": "cpu_end_ns − cpu_start_ns > period_ns", "wall": "end_ns > deadline_ns",
             "none": "none counted on a tick CPU clock"}
UNCONFIRMED_LISTED = 20
TICK_CLOCK_NOTE = ("its resolution cpu_res_ns is ≥ 1 ms, or unknown: such a clock charges "
                   "whole ticks, and in a guest whose scheduler clock "
                   "counts jiffies (User-Mode Linux, 10 ms) the host's preemption of the guest "
                   "too, to the thread that was running; in lockstep the wall clock counts "
                   "preemption as well, so no clock of this run times a step's own work. CPU "
                   "time is reported; steps over the period on it are listed as unconfirmed")


def judged_text(judged):
    """What a role's steps are judged on, for people: 'CPU time', 'wall time' or both."""
    return " and ".join(CLOCK_WORDS[j] for j in judged) or "unknown"


def period_text(periods_ns):
    return ", ".join(f"{p / 1e6:g} ms" for p in periods_ns) or "unknown"


def _summary_cells(summary, convert, with_p999=True):
    keys = ("min", "median", "p99") + (("p99_9",) if with_p999 else ()) + ("max",)
    return [str(summary.count)] + [convert(getattr(summary, k)) for k in keys]


def _host_section(out, result):
    h = result.host
    out.append("### Host step timing\n")
    out.append(f"Files: {len(h.files)} ({', '.join(f'`{f.display}`' for f in h.files)}); "
               f"period {period_text(h.periods_ns)}; {h.steps} valid steps"
               + (f", **{h.excluded_rows} rows excluded** (see Problems)" if h.excluded_rows
                  else ", no row excluded") + ".\n")
    if h.duration_ns is None:
        out.append("**No valid rows: no statistics for this role.**\n")
        return
    out.append("Judged on " + "; ".join(
        f"**{JUDGED_TEXT[j]}**" + {
            "cpu": " (lockstep: a preempted process only delays the simulator, its wall time "
                   "says nothing about the step)",
            "wall": " (real time, or a v1 record without CPU time)",
            "none": f" ({TICK_CLOCK_NOTE})"}[j]
        for j in h.judged) + ".\n")
    out.append("| quantity | count | min | median | p99 | p99.9 | max |")
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    out.append(f"| step duration{'' if h.judged == ('none',) else ', judged'} "
               f"({judged_text(h.judged)}) [µs] | "
               + " | ".join(_summary_cells(h.duration_ns, us)) + " |")
    if h.judged != ("wall",):
        out.append("| wall time (end − start), reported, not judged [µs] | "
                   + " | ".join(_summary_cells(h.wall_ns, us)) + " |")
    if h.cpu_ns is not None and "wall" in h.judged:   # the judged row is not CPU time
        out.append("| CPU time (cpu_end − cpu_start), reported [µs] | "
                   + " | ".join(_summary_cells(h.cpu_ns, us)) + " |")
    out.append("| start jitter, abs(start − ideal) [µs] | "
               + " | ".join(_summary_cells(h.abs_jitter_ns, us)) + " |")
    out.append("")
    out.append(f"- Signed start jitter: {us(h.jitter_min_ns)} µs to {us(h.jitter_max_ns)} µs "
               "(negative: early).")
    rule = " or ".join(MISS_RULE[j] for j in h.judged)
    out.append(f"- Deadline misses (recomputed, {rule}): **{h.misses}** of {h.steps} "
               f"steps; overrun column: {h.overrun_flags}.")
    if h.disagreements:
        listed = ", ".join(f"`{d}:{line}` (overrun={o}, recomputed={m})"
                           for d, line, o, m in h.disagreements[:DISAGREEMENTS_LISTED])
        more = len(h.disagreements) - DISAGREEMENTS_LISTED
        out.append(f"- **The overrun column disagrees with the recomputed miss on "
                   f"{len(h.disagreements)} rows**: {listed}"
                   + (f" and {more} more (summary.json)" if more > 0 else "") + ".")
    else:
        out.append("- The overrun column agrees with the recomputed miss on every row.")
    if h.unconfirmed:
        listed = ", ".join(f"step {step} of `{d}:{line}` ({us(cpu)} µs)"
                           for d, line, step, cpu in h.unconfirmed[:UNCONFIRMED_LISTED])
        more = len(h.unconfirmed) - UNCONFIRMED_LISTED
        out.append(f"- Unconfirmed (tick CPU clock, not judged): {len(h.unconfirmed)} step(s) "
                   f"over the period on it: {listed}"
                   + (f" and {more} more (summary.json)" if more > 0 else "") + ".")
    if h.worst_step is None:
        out.append(f"- Utilisation at the loop rate (CPU time / period): mean "
                   f"{pct(h.mean_utilisation)}; not judged.")
        out.append("- Budget: not judged (no file of this role is on a clock that can judge it).")
        d = None
    else:
        d, line, step, duration, period, judged = h.worst_step
        out.append(f"- Utilisation at the loop rate (judged duration / period): mean "
                   f"{pct(h.mean_utilisation)}, worst {pct(h.worst_utilisation)} "
                   f"(step {step}, `{d}:{line}`, {us(duration)} µs of {us(period)} µs).")
    if d is None:
        pass
    elif h.over_budget:
        out.append(f"- **OVER BUDGET**: the worst step took {us(duration)} µs of "
                   f"{CLOCK_WORDS[judged]}, longer than the period of {us(period)} µs: "
                   f"step {step}, `{d}:{line}`.")
    else:
        out.append("- Budget: ok, every step finished within its period.")
    out.append("")
    out.append("Per node (one row per file):\n")
    out.append("| node | file | steps | excluded | min [µs] | median [µs] | p99 [µs] | max [µs] "
               "| p99 abs jitter [µs] | misses | mean util. | worst util. |")
    out.append("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in result.nodes:
        f = n.files[0]
        if n.duration_ns is None:
            out.append(f"| {f.node} | `{f.display}` | 0 | {n.excluded_rows} | — | — | — | — | — "
                       "| — | — | — |")
            continue
        s = n.duration_ns
        out.append(f"| {f.node} | `{f.display}` | {n.steps} | {n.excluded_rows} | {us(s.min)} | "
                   f"{us(s.median)} | {us(s.p99)} | {us(s.max)} | {us(n.abs_jitter_ns.p99)} | "
                   f"{n.misses} | {pct(n.mean_utilisation)} | {pct(n.worst_utilisation)} |")
    out.append("")
    out.append(f"![{result.role} step duration histogram](hist_{result.role}.png)\n")
    out.append(f"![{result.role} step duration per step](series_{result.role}.png)\n")


def _icount_section(out, result, cpu_hz):
    c = result.icount
    mhz = f"{cpu_hz / 1e6:g} MHz"
    out.append("### Target instruction counts (QEMU icount)\n")
    images = sorted({f.meta.get("image", "?") for f in c.files if f.usable})
    out.append(f"Files: {', '.join(f'`{f.display}`' for f in c.files)}; image "
               f"{', '.join(f'`{i}`' for i in images) or 'unknown'}; period "
               f"{period_text(c.periods_ns)}; {c.steps} valid steps"
               + (f", **{c.excluded_rows} rows excluded** (see Problems)" if c.excluded_rows
                  else ", no row excluded") + ".\n")
    if c.instructions is None:
        out.append("**No valid rows: no statistics for this role.**\n")
        return
    s = c.instructions

    def est_us(n):
        return f"{c.estimate_s(n) * 1e6:.3f}"

    def est_pct(n):
        return pct(c.estimate_s(n) / (c.periods_ns[-1] * 1e-9))

    out.append("| quantity | count | min | median | p99 | max |")
    out.append("|---|---:|---:|---:|---:|---:|")
    out.append("| instructions per step | " + " | ".join(_summary_cells(s, str, False)) + " |")
    out.append(f"| estimated target time at {mhz} [µs] (estimate) | "
               + " | ".join(_summary_cells(s, est_us, False)) + " |")
    if len(c.periods_ns) == 1:
        out.append(f"| estimated utilisation of the {period_text(c.periods_ns)} period (estimate) | "
                   + " | ".join(_summary_cells(s, est_pct, False)) + " |")
    out.append("")
    out.append(f"- Estimated times are estimates: {ICOUNT_ESTIMATE_NOTE}; cpu_hz = {cpu_hz:g} Hz.")
    out.append(f"- Estimated utilisation: mean {pct(c.mean_utilisation)}, worst "
               f"{pct(c.worst_utilisation)}.")
    if c.over_budget:
        out.append(f"- **OVER BUDGET (icount estimate)**: the worst step, {s.max} instructions, "
                   f"is estimated at {est_us(s.max)} µs at {mhz}, longer than the period.")
    else:
        out.append(f"- Budget (icount estimate): ok at {mhz}.")
    out.append("")
    out.append(f"![{result.role} instructions per step](icount_{result.role}.png)\n")


def render_markdown(a):
    out = ["# Step timing report\n"]
    out.append(f"**Exit status {a.exit_status}**: " + " ".join(a.verdict) + "\n")
    out.append(f"Inputs: {len(a.timing_files)} timing record file(s), {len(a.icount_files)} icount "
               f"file(s); CPU clock for the icount estimate: {a.cpu_hz / 1e6:g} MHz; "
               f"deadline misses {'fail' if a.fail_on_miss else 'do not fail'} the run "
               f"(--fail-on-miss {'given' if a.fail_on_miss else 'not given'}).\n")
    out.append("| role | timing files | valid steps | excluded rows | period | judged on "
               "| max duration [µs] | worst util. | deadline misses | icount max (est. µs) | budget |")
    out.append("|---|---:|---:|---:|---|---|---:|---:|---:|---:|---|")
    for r in a.roles:
        h, c = r.host, r.icount
        periods = sorted(set((h.periods_ns if h else ()) + (c.periods_ns if c else ())))
        has_host = h is not None and h.duration_ns is not None
        budget_ok = "not judged" if has_host and h.worst_step is None and c is None else "ok"
        icount_max = (f"{c.estimate_s(c.instructions.max) * 1e6:.3f}"
                      if c is not None and c.instructions is not None else "—")
        out.append(f"| [{r.role}](#role-{r.role}) | {len(h.files) if h else 0} | "
                   f"{h.steps if h else 0} | "
                   f"{(h.excluded_rows if h else 0) + (c.excluded_rows if c else 0)} | "
                   f"{period_text(periods)} | {judged_text(h.judged) if h else '—'} | "
                   f"{us(h.duration_ns.max) if has_host else '—'} | "
                   f"{pct(h.worst_utilisation) if has_host else '—'} | "
                   f"{h.misses if has_host else '—'} | {icount_max} | "
                   f"{'**OVER BUDGET**' if r.over_budget else budget_ok} |")
    out.append("")
    out.append("## Method\n")
    out.append("- Each step is judged on the clock its run's mode calls for: a lockstep step "
               "(fleet-timing v2, mode=lockstep) on its thread CPU time, cpu_end_ns − "
               "cpu_start_ns (CLOCK_THREAD_CPUTIME_ID), against the period; a real-time step "
               "(mode=realtime, or a v1 record) on the wall clock, end_ns − start_ns "
               "(CLOCK_MONOTONIC), its miss being end_ns > deadline_ns (the absolute deadline). "
               "In lockstep nothing waits for the wall clock: a process preempted mid-step (one "
               "virtual CPU under User-Mode Linux, cores shared) delays the simulator, not the "
               "mission, so its wall time is reported, never judged.")
    out.append("- Ideal start of step k = start_ns of the "
               "file's first valid row + (k − its step) · period_ns, i.e. start_0 + k · period_ns "
               "when step 0 is valid; jitter = start_ns − ideal start (wall clock; in lockstep "
               "the simulator sets the pace, so it is not a real-time figure).")
    out.append(f"- Percentiles are {PERCENTILE_METHOD}.")
    out.append("- A deadline miss is recomputed from the times (CPU time > period_ns, or end_ns "
               "> deadline_ns); the overrun column is compared with it, not trusted.")
    out.append("- Utilisation = judged duration / period per step; the role's figures pool the "
               "steps of all its nodes.")
    out.append("- A role is over budget when its worst step (judged host duration, or the "
               "icount estimate at cpu_hz) is longer than its period.")
    out.append(f"- icount times are estimates: {ICOUNT_ESTIMATE_NOTE}.")
    out.append("- Rows listed under Problems are excluded from every statistic, plot and the "
               "trace.\n")
    for r in a.roles:
        out.append(f"## Role {r.role}\n")
        if r.host is not None:
            _host_section(out, r)
        if r.icount is not None:
            _icount_section(out, r, a.cpu_hz)
    out.append("## Trace\n")
    out.append(f"`trace.json` (Trace Event Format, open in ui.perfetto.dev or chrome://tracing): "
               f"{a.trace_events} complete events from {len(a.trace_files)} file(s); a process "
               "per role, a thread per node, ts from the earliest start in the trace.\n")
    if a.skipped:
        out.append("## Skipped files\n")
        out.append("Found in the directories given but not record files of the expected kind:\n")
        out += [f"- `{path}`: {why}" for path, why in a.skipped]
        out.append("")
    problems = a.problems
    out.append("## Problems\n")
    if not problems:
        out.append("None: every row of every file was used.\n")
    else:
        files = [f for f in a.timing_files + a.icount_files if f.problems]
        out.append(f"{len(problems)} problem(s) in {len(files)} file(s); **{a.excluded_rows} data "
                   "row(s) excluded from the statistics**.\n")
        for f in files:
            out.append(f"`{f.display}` ({f.excluded_rows} of {f.data_rows} data rows excluded):\n")
            for p in f.problems[:PROBLEMS_LISTED_PER_FILE]:
                out.append(f"- `{p.where}`: {p.reason}")
            more = len(f.problems) - PROBLEMS_LISTED_PER_FILE
            if more > 0:
                out.append(f"- ... and {more} more problems in this file (all in summary.json)")
            out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def _host_dict(h):
    if h is None:
        return None
    return {"files": [f.display for f in h.files], "steps": h.steps,
            "excluded_rows": h.excluded_rows, "periods_ns": list(h.periods_ns),
            "judged": list(h.judged),
            "duration_ns": h.duration_ns.as_dict() if h.duration_ns else None,
            "wall_ns": h.wall_ns.as_dict() if h.wall_ns else None,
            "cpu_ns": h.cpu_ns.as_dict() if h.cpu_ns else None,
            "unconfirmed": [{"file": d, "line": line, "step": step, "cpu_ns": cpu}
                            for d, line, step, cpu in h.unconfirmed],
            "worst_step": dict(zip(("file", "line", "step", "duration_ns", "period_ns", "judged"),
                                   h.worst_step)) if h.worst_step else None,
            "abs_jitter_ns": h.abs_jitter_ns.as_dict() if h.abs_jitter_ns else None,
            "jitter_min_ns": h.jitter_min_ns, "jitter_max_ns": h.jitter_max_ns,
            "deadline_misses": h.misses, "overrun_flags": h.overrun_flags,
            "overrun_disagreements": [{"file": d, "line": line, "overrun": o, "recomputed": m}
                                      for d, line, o, m in h.disagreements],
            "mean_utilisation": h.mean_utilisation, "worst_utilisation": h.worst_utilisation,
            "over_budget": h.over_budget}


def _icount_dict(c):
    if c is None:
        return None
    s = c.instructions
    return {"files": [f.display for f in c.files], "steps": c.steps,
            "excluded_rows": c.excluded_rows, "periods_ns": list(c.periods_ns),
            "cpu_hz": c.cpu_hz, "instructions": s.as_dict() if s else None,
            "estimate_s": {k: c.estimate_s(getattr(s, k))
                           for k in ("min", "median", "p99", "p99_9", "max")} if s else None,
            "estimate_note": ICOUNT_ESTIMATE_NOTE,
            "mean_utilisation": c.mean_utilisation, "worst_utilisation": c.worst_utilisation,
            "over_budget": c.over_budget}


def render_json(a):
    return json.dumps({
        "exit_status": a.exit_status, "verdict": a.verdict, "cpu_hz": a.cpu_hz,
        "percentile_method": PERCENTILE_METHOD,
        "roles": {r.role: {"over_budget": r.over_budget, "host": _host_dict(r.host),
                           "nodes": [dict(_host_dict(n), node=n.files[0].node) for n in r.nodes],
                           "icount": _icount_dict(r.icount)} for r in a.roles},
        "problems": [{"file": p.display, "line": p.line, "reason": p.reason,
                      "excluded_rows": p.excluded_rows} for p in a.problems],
        "excluded_rows": a.excluded_rows,
        "skipped": [{"file": path, "why": why} for path, why in a.skipped],
        "trace": {"files": a.trace_files, "complete_events": a.trace_events},
    }, indent=1)


def write_reports(out_dir, analysis):
    (out_dir / "report.md").write_text(render_markdown(analysis), encoding="utf-8")
    (out_dir / "summary.json").write_text(render_json(analysis) + "\n", encoding="utf-8")
