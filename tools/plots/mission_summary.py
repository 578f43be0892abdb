"""summary.md of a mission output folder: the final report as a table, the formulas' meanings,
UGV safety (clearance, slack), target corrections, the monitor stream's gaps and doubled ticks,
the figures linked. Called by mission_figures.py after the figures."""
import math
from pathlib import Path

import numpy as np

from mission_formulas import FIGURES, FORMULAS, REASON_TEXT
from mission_traces import obstacle_clearance

def significant(value):
    if math.isnan(value):
        return "n/a"
    if math.isinf(value):
        return "+inf" if value > 0 else "-inf"
    return f"{value:#.4g}"


def agent_name(formula, agent):
    if agent < 0:
        return "—"
    return f"{FORMULAS[formula].agent_kind if formula in FORMULAS else 'agent'} {agent}"


def report_table(report):
    lines = ["| formula | robustness | verdict | deciding agent | decided at |",
             "|---|---:|---|---|---:|"]
    for n in range(len(report["formula"])):
        name, decided = report["formula"][n], report["decided_at_s"][n]
        lines.append(f"| {name} | {significant(report['robustness'][n])} | "
                     f"{report['verdict'][n]} | {agent_name(name, int(report['agent'][n]))} | "
                     f"{'—' if math.isnan(decided) else f'{decided:g} s'} |")
    return lines


def safety_lines(mission):
    ugv, s = mission.ugv, mission.scenario
    closest = obstacle_clearance(s, ugv)
    if closest is None:
        clearance = ("- Minimum obstacle clearance: n/a "
                     "(no obstacles or no UGV rows in [t_c, t_f]).")
    else:
        gap, row, k = closest
        clearance = (f"- Minimum obstacle clearance over [t_c, t_f]: **{gap:.4g} m** "
                     f"(UGV {ugv['ugv'][row]}, obstacle o{k}, t = {ugv['t_s'][row]:g} s).")
    finite = np.flatnonzero(np.isfinite(ugv["slack"]))
    if not len(finite):
        return [clearance, "- Maximum QP slack: n/a (no slack values)."]
    row = finite[np.argmax(ugv["slack"][finite])]
    return [clearance, f"- Maximum QP slack δ: **{ugv['slack'][row]:.4g}** "
                       f"(UGV {ugv['ugv'][row]}, t = {ugv['t_s'][row]:g} s)."]


def correction_lines(corrections):
    """The table of target corrections, in time order."""
    count = len(corrections["ugv"])
    if not count:
        return ["None (no `target_corrections.csv`, or no rows in it)."]
    lines = [f"{count} target correction{'s' if count > 1 else ''}:", "",
             "| t | UGV | original x* [m] | corrected x* [m] | moved by | reason |",
             "|---:|---|---|---|---:|---|"]
    c = corrections
    for n in np.argsort(c["t_s"], kind="stable"):
        shift = math.hypot(c["corrected_x_m"][n] - c["original_x_m"][n],
                           c["corrected_y_m"][n] - c["original_y_m"][n])
        lines.append(f"| {c['t_s'][n]:g} s | UGV {c['ugv'][n]} | "
                     f"({c['original_x_m'][n]:.2f}, {c['original_y_m'][n]:.2f}) | "
                     f"({c['corrected_x_m'][n]:.2f}, {c['corrected_y_m'][n]:.2f}) | "
                     f"{shift:.2f} m | {c['reason'][n]}: {REASON_TEXT[c['reason'][n]]} |")
    return lines


def stream_gaps(robustness):
    """Per formula, its aggregate rows (agent -1) in time order: (rows, usual step, gaps, doubled).
    A gap is a step over 1.5 usual steps (rows the monitor published but the bus lost, or a
    monitor that fell behind); a doubled tick is a time that has two rows."""
    t = np.asarray(robustness["t_s"], dtype=float)
    names = np.asarray(robustness["formula"])
    aggregate = np.asarray(robustness["agent"]) == -1
    out = {}
    for name in dict.fromkeys(names[aggregate]):
        ts = np.sort(t[aggregate & (names == name)])
        steps = np.diff(ts)
        positive = steps[steps > 1e-9]
        usual = float(np.median(positive)) if len(positive) else None
        gaps = [] if usual is None else [(ts[i], steps[i]) for i in np.flatnonzero(steps > 1.5 * usual)]
        out[name] = (len(ts), usual, gaps, ts[1:][steps <= 1e-9])
    return out


def stream_lines(robustness):
    lines = []
    for name, (rows, usual, gaps, doubled) in stream_gaps(robustness).items():
        every = f"every {usual:g} s" if usual else "no step"
        text = f"- {name}: {rows} rows, {every}; "
        if not len(gaps) and not len(doubled):
            lines.append(text + "no gaps, no doubled ticks.")
            continue
        shown = ", ".join(f"after t = {a:g} s ({d:g} s)" for a, d in gaps[:5])
        more = f" and {len(gaps) - 5} more" if len(gaps) > 5 else ""
        text += f"**{len(gaps)} gap{'s' if len(gaps) != 1 else ''}**{': ' + shown + more if gaps else ''}; "
        shown = ", ".join(f"{x:g} s" for x in doubled[:5])
        text += f"**{len(doubled)} doubled tick{'s' if len(doubled) != 1 else ''}**{' (t = ' + shown + ')' if len(doubled) else ''}."
        lines.append(text)
    return lines or ["- no aggregate rows."]


def write_summary(mission, out_dir):
    s = mission.scenario
    uavs, ugvs = len(np.unique(mission.uav["uav"])), len(np.unique(mission.ugv["ugv"]))
    lines = [f"# Mission “{s.name}” — seed {s.seed}", "",
             f"{uavs} UAVs, {ugvs} UGVs, {len(s.signals)} signals, "
             f"{len(s.obstacles)} obstacles; t_c = {s.t_c_s:g} s, t_f = {s.t_f_s:g} s, "
             f"ε = {s.epsilon_m:g} m, r_s = {s.sensing_radius_m:g} m.", "",
             "## Final monitor report", "", *report_table(mission.report), ""]
    lines += [f"- **{name}**: {f.meaning}." for name, f in FORMULAS.items()]
    others = [n for n in dict.fromkeys(mission.report["formula"]) if n not in FORMULAS]
    if others:
        lines.append(f"- **{', '.join(others)}**: not one of the paper's φ1–φ4; "
                     "reported as the monitor gives it, not plotted.")
    lines += ["", "## UGV safety", "", *safety_lines(mission), "",
              "## Target corrections", "", *correction_lines(mission.corrections), "",
              "## Monitor stream (robustness.csv)", "", *stream_lines(mission.robustness), "",
              "## Figures", ""]
    for file, caption in FIGURES.values():
        lines += [f"![{caption}]({file})", ""]
    (Path(out_dir) / "summary.md").write_text("\n".join(lines))
