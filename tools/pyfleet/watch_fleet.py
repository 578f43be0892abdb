#!/usr/bin/python3
"""Follows a mission on the bus: the monitor's robustness of every formula and the vehicles' states.

  watch_fleet.py [--iface vcan0] [--spec specs/phi.sastl] [--every-s 10] [--plot PNG] [--summary JSON]

A passive listener (it sends nothing): SIM_Sync (mission time and phase), UAV_State and
UGV_State (positions), MON_Robustness (interval [lower, upper] and verdict of formula f, in
spec order: --spec gives the names) and MON_Verdict (the final report). Every --every-s of
mission time it prints one line of robustness and one of UGV positions; at the end the
monitor's verdicts. --plot draws the robustness lower bounds over time and the UGVs' paths;
--summary writes what was heard as JSON (frames per formula, last values, verdicts, final
positions, rejected frames). Robustness fields at their DBC ends (+-500 m) mean unbounded.

Exits after the SYNC that ends the mission, once the verdicts are in (or --linger-s without
a frame): 0; 1 if no mission came within --start-timeout-s or it did not end; 3 if the bus
cannot be opened (the reason is printed).
"""
import argparse
import json
import math
import re
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fleet_bus import (EXIT_BUS_UNREACHABLE, ROOT, BusUnreachable, FleetBus, named_value,  # noqa: E402
                       signal_layout, value_table)

FAMILIES = ["SIM_Sync", "UAV_State", "UGV_State", "MON_Robustness", "MON_Verdict"]


def formula_names(spec_path):
    """Formula names in spec order (the CAN Formula index), from 'formula NAME =' lines."""
    try:
        text = Path(spec_path).read_text()
    except OSError:
        return []
    return re.findall(r"^\s*formula\s+(\w+)\s*=", text, re.M)


class MissionView:
    """What the listener knows of the mission, updated frame by frame. The codes' meanings come
    from the DBC's value tables (messages: fleet_bus.load_dbc())."""

    def __init__(self, names, messages):
        self.names = names
        self.phases = value_table(messages, "SIM_Sync", "Phase")
        self.verdict_names = value_table(messages, "MON_Robustness", "Verdict")
        self.aggregate = named_value(messages, "MON_Verdict", "Agent", "aggregate")
        # The robustness field's ends stand for -inf / +inf (within a step: float rounding).
        step = signal_layout(messages, "MON_Robustness", "RobLower").factor
        self.below = named_value(messages, "MON_Robustness", "RobLower", "unbounded_below") + step
        self.above = named_value(messages, "MON_Robustness", "RobUpper", "unbounded_above") - step
        self.tick, self.period_s, self.phase = -1, 0.1, 0
        self.syncs = 0
        self.ended = False
        self.robustness = {}                 # formula -> (t, lower, upper, verdict)
        self.robustness_frames = defaultdict(int)
        self.series = defaultdict(list)      # formula -> [(t, lower, upper)]
        self.uav, self.ugv = {}, {}          # index -> (x, y)
        self.ugv_paths = defaultdict(list)
        self.verdicts = {}                   # formula -> dict

    def name(self, k):
        return self.names[k] if k < len(self.names) else f"formula{k}"

    def unbounded(self, v):
        if v <= self.below:
            return -math.inf
        if v >= self.above:
            return math.inf
        return v

    def verdict(self, code):
        return self.verdict_names.get(int(code), "open")

    def time_s(self):
        return max(self.tick, 0) * self.period_s

    def on_frame(self, f):
        s = f.signals
        if f.family == "SIM_Sync":
            self.tick, self.phase = int(s["Tick"]), int(s["Phase"])
            self.period_s = s["TickPeriod"] / 1000.0
            self.syncs += 1
            self.ended = self.ended or self.phases.get(self.phase) == "ended"
        elif f.family == "UAV_State":
            self.uav[f.instance] = (s["PosX"], s["PosY"])
        elif f.family == "UGV_State":
            self.ugv[f.instance] = (s["PosX"], s["PosY"])
            if self.phases.get(self.phase) in ("planning", "ended"):
                self.ugv_paths[f.instance].append((s["PosX"], s["PosY"]))
        elif f.family == "MON_Robustness":
            t = max(self.tick - 1, 0) * self.period_s  # the monitor reports sample k - 1 after SYNC k
            lo, up = self.unbounded(s["RobLower"]), self.unbounded(s["RobUpper"])
            self.robustness[f.instance] = (t, lo, up, self.verdict(s["Verdict"]))
            self.robustness_frames[f.instance] += 1
            self.series[f.instance].append((t, lo, up))
        elif f.family == "MON_Verdict":
            k = int(s["Formula"])
            self.verdicts[k] = {"formula": self.name(k), "robustness_m": self.unbounded(s["Robustness"]),
                                "verdict": self.verdict(s["Verdict"]),
                                "agent": None if s["Agent"] == self.aggregate else int(s["Agent"]),
                                "decided_at_s": s["DecidedAt"]}

    def robustness_line(self):
        parts = [f"{self.name(k)} [{lo:.3g}, {up:.3g}] {v}" for k, (_, lo, up, v) in sorted(self.robustness.items())]
        return f"t = {self.time_s():6.1f} s {self.phases.get(self.phase, '?'):8s} | " + (" | ".join(parts) or "no robustness yet")

    def ugv_line(self):
        return "    UGV " + "  ".join(f"{i}:({x:.2f}, {y:.2f})" for i, (x, y) in sorted(self.ugv.items()))

    def summary(self, bus):
        def finite(v):
            return v if math.isfinite(v) else ("inf" if v > 0 else "-inf")
        return {
            "syncs": self.syncs, "last_tick": self.tick, "ended": self.ended,
            "formulas_in_spec": self.names,
            "robustness": {self.name(k): {"index": k, "frames": self.robustness_frames[k],
                                          "last_lower_m": finite(v[1]), "last_upper_m": finite(v[2]),
                                          "last_verdict": v[3]}
                           for k, v in sorted(self.robustness.items())},
            "verdicts": [dict(v, robustness_m=finite(v["robustness_m"])) for _, v in sorted(self.verdicts.items())],
            "ugv_final": {str(i): list(p) for i, p in sorted(self.ugv.items())},
            "rejected_frames": dict(bus.rejects), "lost_frames": bus.lost_frames,
        }


def plot(view, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 5))
    for k, pts in sorted(view.series.items()):
        pts = [(t, lo) for t, lo, _ in pts if math.isfinite(lo)]
        if pts:
            a.plot([p[0] for p in pts], [p[1] for p in pts], label=view.name(k))
    a.axhline(0, color="k", lw=0.6)
    a.set(xlabel="mission time [s]", ylabel="robustness lower bound [m]", title="MON_Robustness (heard on the bus)")
    a.legend(fontsize=7)
    for i, pts in sorted(view.ugv_paths.items()):
        b.plot([p[0] for p in pts], [p[1] for p in pts], label=f"UGV {i}")
    b.set(xlabel="x [m]", ylabel="y [m]", title="UGV_State paths (planning phase)", aspect="equal")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--spec", default=str(ROOT / "specs" / "phi.sastl"), help="names the formulas (spec order)")
    ap.add_argument("--every-s", type=float, default=10.0, help="print interval in mission time")
    ap.add_argument("--plot", help="PNG: robustness over time and UGV paths, written at the end")
    ap.add_argument("--summary", help="JSON of what was heard, written at the end")
    ap.add_argument("--ready-file", help="created once the listener's socket is open")
    ap.add_argument("--start-timeout-s", type=float, default=600.0, help="wall time to wait for the first frame")
    ap.add_argument("--linger-s", type=float, default=3.0, help="after the end: wait this long for the verdicts")
    a = ap.parse_args()
    try:
        # A passive listener may fall behind: a gap in the alive counter counts lost frames.
        bus = FleetBus.open(a.iface, families=FAMILIES, max_counter_delta=15, receive_buffer_bytes=32 << 20)
    except BusUnreachable as e:
        print(f"watch_fleet.py: {e}", file=sys.stderr)
        return EXIT_BUS_UNREACHABLE
    view = MissionView(formula_names(a.spec), bus.messages)
    if a.ready_file:
        Path(a.ready_file).touch()
    print(f"watch_fleet.py: listening on {a.iface} ({len(view.names)} formulas in {a.spec})", flush=True)
    next_print = 0.0
    try:
        while True:
            timeout = a.start_timeout_s if view.syncs == 0 else (a.linger_s if view.ended else 60.0)
            f = bus.receive(timeout_s=timeout)
            if f is None:
                break
            view.on_frame(f)
            if f.family == "SIM_Sync" and view.time_s() >= next_print:
                print(view.robustness_line(), flush=True)
                if view.ugv:
                    print(view.ugv_line(), flush=True)
                next_print = view.time_s() + a.every_s
            if view.ended and view.names and len(view.verdicts) >= len(view.names):
                break
    except BusUnreachable as e:
        print(f"watch_fleet.py: {e}", file=sys.stderr)
        return EXIT_BUS_UNREACHABLE
    except KeyboardInterrupt:
        pass
    finally:
        bus.close()
    for v in sorted(view.verdicts.values(), key=lambda v: v["formula"]):
        print(f"verdict {v['formula']}: {v['verdict']}, robustness {v['robustness_m']:.3f} m, "
              f"agent {v['agent']}, decided at {v['decided_at_s']:.1f} s")
    heard = ", ".join(f"{view.name(k)} {n}" for k, n in sorted(view.robustness_frames.items()))
    print(f"watch_fleet.py: {view.syncs} SYNCs, robustness frames per formula: {heard or 'none'}; "
          f"rejected {dict(bus.rejects) or 0}, {bus.lost_frames} lost", flush=True)
    if a.summary:
        Path(a.summary).write_text(json.dumps(view.summary(bus), indent=1) + "\n")
    if a.plot and view.syncs:
        plot(view, a.plot)
    if view.syncs == 0:
        print(f"watch_fleet.py: no mission heard on {a.iface} within {a.start_timeout_s} s", file=sys.stderr)
        return 1
    if not view.ended:
        print("watch_fleet.py: the bus went quiet before the mission ended", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
