#!/usr/bin/python3
"""A UGV node in Python, in place of one UGV's firmware node: the bus is the only interface.

  ugv_node.py --scenario FILE --index I [--iface vcan0] [--ready-file PATH] [--role ugv] [--timing F]

Takes fleet_node's arguments, so tools/mission_on_bus can start it instead of the firmware
(FLEET_REPLACE_UGV=I:tools/pyfleet/ugv_node.py). Per lockstep tick (docs/design.md §6) it hears
UGV_State_I and SIM_Sync, and answers with UGV_Status_I then UGV_Setpoint_I (TickEcho = tick
mod 256), E2E-protected; the time master waits for that setpoint.

What it does of the firmware UGV (firmware/nodes/ugv_node.*), minimally:
  - target x* from the UAV_Handoff that names this UGV, corrections from MON_Target_I (refused
    inside a known obstacle's margin, as the firmware);
  - coverage phase: stays at the base (zero command); after the mission: exits;
  - planning phase: u_nom = -kappa_f (x - x*) (the attractive-potential descent, eq. 13-15),
    then one barrier row per known obstacle, b = |x - x_o| - r_o - margin, applied one after
    the other as the closed-form projection onto n.u >= n.v_o - gamma b (eq. 16-20 with one
    row at a time; no composite log-sum-exp, no slack, no inter-UGV rows, no QP, no monitor
    advice), then scaled into the velocity box |u_x|, |u_y| <= v_max and the rate box
    |u - u_prev| <= a_max T per axis (6d).
Not the CBF-QP of the firmware: it is safe for isolated obstacles only.

Bad input: frames failing the E2E check are dropped and counted (fleet_bus); a SYNC that
does not advance the tick (by 1..50), or ends the mission before its last tick, is ignored
and counted; an unreachable bus exits 3 with the reason.
--timing is accepted and ignored (no step records).
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fleet_bus import EXIT_BUS_UNREACHABLE, BusUnreachable, FleetBus, named_value  # noqa: E402

PLANNER_DEFAULTS = {"kappa_f": 2.0, "gamma": 1.0, "margin_m": 0.0, "max_speed_mps": 2.0, "max_accel_mps2": 2.0}
MAX_TICK_JUMP = 50  # SyncGate::kMaxTickJump


class UgvController:
    """The control law alone (no bus): testable, and the node's whole decision."""

    def __init__(self, params, epsilon_m, period_s):
        self.p = params
        self.epsilon_m = epsilon_m
        self.period_s = period_s
        self.u_prev = (0.0, 0.0)
        self.active_rows = 0

    def step(self, x, y, tx, ty, obstacles):
        """obstacles: [(x_o, y_o, r_o, vx_o, vy_o)] now. Returns (u_x, u_y) in m/s."""
        p = self.p
        ux, uy = -p["kappa_f"] * (x - tx), -p["kappa_f"] * (y - ty)
        self.active_rows = 0
        for ox, oy, r, vx, vy in obstacles:
            dx, dy = x - ox, y - oy
            d = math.hypot(dx, dy)
            if d < 1e-6:
                continue  # at the centre: no direction to push; the next row or step decides
            nx, ny = dx / d, dy / d
            b = d - r - p["margin_m"]
            need = nx * vx + ny * vy - p["gamma"] * b  # n.u >= n.v_o - gamma b
            have = nx * ux + ny * uy
            if have < need:
                ux += (need - have) * nx
                uy += (need - have) * ny
                self.active_rows += 1
        ux, uy = _scale_into_box(ux, uy, p["max_speed_mps"])
        step = p["max_accel_mps2"] * self.period_s
        du = _scale_into_box(ux - self.u_prev[0], uy - self.u_prev[1], step)
        ux, uy = self.u_prev[0] + du[0], self.u_prev[1] + du[1]
        self.u_prev = (ux, uy)
        return ux, uy

    def stop(self):
        self.u_prev = (0.0, 0.0)


def _scale_into_box(vx, vy, limit):
    """(vx, vy) scaled down, direction kept, until |vx|, |vy| <= limit."""
    m = max(abs(vx), abs(vy))
    return (vx, vy) if m <= limit else (vx * limit / m, vy * limit / m)


class UgvNode:
    def __init__(self, bus, scenario, index):
        self.bus, self.index = bus, index
        # UGV_Status codes from the DBC's value tables: no QP here, so its status is "not run".
        self.flag_target_reached = int(named_value(bus.messages, "UGV_Status", "Flags", "target_reached"))
        self.qp_not_run = int(named_value(bus.messages, "UGV_Status", "QpStatus", "not_run"))
        period_ms = scenario.get("tick_period_ms", 100)
        self.period_s = period_ms / 1000.0
        self.end_tick = int(scenario.get("t_f_s", 200) * 1000.0 / period_ms + 0.5) + 1
        self.params = dict(PLANNER_DEFAULTS)
        self.params.update({k: float(v) for k, v in scenario.get("planner", {}).items() if k in PLANNER_DEFAULTS})
        self.ctrl = UgvController(self.params, float(scenario.get("epsilon_m", 0.15)), self.period_s)
        self.state = None          # (x, y, tick_echo) of the last UGV_State_I
        self.target = None         # what it drives to
        self.handoff = None        # the handoff's x*
        self.obstacles = {}        # index -> [x, y, r, vx, vy, tick reported]
        self.planning = False
        self.last_tick = -1
        self.steps = self.stale_states = self.missing_states = self.ignored_syncs = 0
        self.targets_adopted = self.targets_refused = 0
        self.ended = False

    def on_frame(self, f):
        s = f.signals
        if f.family == "SIM_Sync":
            self.on_sync(int(s["Tick"]), int(s["Phase"]))
        elif f.family == "UGV_State" and f.instance == self.index:
            self.state = (s["PosX"], s["PosY"], int(s["TickEcho"]))
        elif f.family == "UAV_Handoff" and int(s["UgvIndex"]) == self.index:
            x = (s["TargetX"], s["TargetY"])
            if self.handoff != x:  # a repeated handoff keeps a correction already adopted
                self.handoff = self.target = x
        elif f.family == "UAV_ObstacleDet" and self.planning:
            k = int(s["ObstacleIndex"])
            old = self.obstacles.get(k, [0, 0, 0, 0.0, 0.0, 0])
            self.obstacles[k] = [s["PosX"], s["PosY"], s["Radius"], old[3], old[4], self.last_tick]
        elif f.family == "UAV_ObstacleMotion" and self.planning:
            k = int(s["ObstacleIndex"])
            if k in self.obstacles:
                self.obstacles[k][3:5] = [s["VelX"], s["VelY"]]
        elif f.family == "MON_Target" and f.instance == self.index:
            self.on_target(s["TargetX"], s["TargetY"])

    def obstacles_at(self, tick):
        out = []
        for x, y, r, vx, vy, t0 in self.obstacles.values():
            dt = (tick - t0) * self.period_s
            out.append((x + vx * dt, y + vy * dt, r, vx, vy))
        return out

    def on_target(self, x, y):
        clear = all(math.hypot(x - ox, y - oy) >= r + self.params["margin_m"]
                    for ox, oy, r, _, _ in self.obstacles_at(self.last_tick))
        if self.target is None or not clear:
            self.targets_refused += 1
            return
        self.target = (x, y)
        self.targets_adopted += 1

    def on_sync(self, tick, phase):
        # As firmware/nodes/sync_gate.hpp: a SYNC must advance the tick by at most 50 (the first
        # one sets it), and may end the mission only at its last tick; others are ignored, counted.
        fresh = self.last_tick < 0 or 0 < tick - self.last_tick <= MAX_TICK_JUMP
        if not fresh or (phase == 2 and tick < self.end_tick):
            self.ignored_syncs += 1
            return
        start = time.process_time_ns()
        self.last_tick = tick
        if phase >= 1:
            self.planning = True
        ux = uy = 0.0
        flags = 0
        if phase == 1 and self.state is None:
            self.missing_states += 1
        elif phase == 1 and self.target is not None:
            x, y, echo = self.state
            if echo != tick & 0xFF:
                self.stale_states += 1
            ux, uy = self.ctrl.step(x, y, self.target[0], self.target[1], self.obstacles_at(tick))
            if math.hypot(x - self.target[0], y - self.target[1]) <= self.ctrl.epsilon_m:
                flags |= self.flag_target_reached
        else:
            self.ctrl.stop()  # before t_c (and without a target): wait at the base
        self.steps += 1
        step_us = min((time.process_time_ns() - start) // 1000, 65535)
        active = self.ctrl.active_rows if phase == 1 else 0
        self.bus.send("UGV_Status", self.index, Slack=0.0, ActiveRows=min(active, 31), QpIterations=0,
                      QpStatus=self.qp_not_run, Flags=flags, StepTime=step_us)
        if phase <= 1:  # the setpoint is the tick's last frame (lockstep)
            self.bus.send("UGV_Setpoint", self.index, VelX=ux, VelY=uy, TickEcho=tick & 0xFF)
        else:
            self.ended = True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--index", type=int, required=True)
    ap.add_argument("--role", default="ugv", choices=["ugv"])
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--ready-file")
    ap.add_argument("--timing", help="accepted for fleet_node compatibility; ignored")
    ap.add_argument("--idle-timeout-s", type=float, default=600.0,
                    help="give up after this long without a frame (wall clock; a lost time master)")
    a = ap.parse_args()
    try:
        scenario = json.loads(Path(a.scenario).read_text())
    except (OSError, ValueError) as e:
        print(f"ugv_node.py: cannot read scenario {a.scenario}: {e}", file=sys.stderr)
        return 2
    if not 0 <= a.index < int(scenario.get("ugvs", 20)):
        print(f"ugv_node.py: ugv {a.index} is not in the scenario's fleet", file=sys.stderr)
        return 2
    families = ["SIM_Sync", ("UGV_State", a.index), "UAV_Handoff", "UAV_ObstacleDet", "UAV_ObstacleMotion",
                ("MON_Target", a.index)]
    try:
        bus = FleetBus.open(a.iface, families=families)
    except BusUnreachable as e:
        print(f"ugv_node.py: {e}", file=sys.stderr)
        return EXIT_BUS_UNREACHABLE
    node = UgvNode(bus, scenario, a.index)
    if a.ready_file:
        Path(a.ready_file).touch()
    print(f"ugv_node.py: UGV {a.index} listening on {a.iface} (Python node: proportional law + "
          f"one-row barriers, v_max {node.params['max_speed_mps']} m/s)", flush=True)
    rc = 0
    try:
        while not node.ended:
            f = bus.receive(timeout_s=a.idle_timeout_s)
            if f is None:
                print(f"ugv_node.py: no frame for {a.idle_timeout_s} s, giving up", file=sys.stderr)
                rc = 3
                break
            node.on_frame(f)
    except BusUnreachable as e:
        print(f"ugv_node.py: {e}", file=sys.stderr)
        rc = EXIT_BUS_UNREACHABLE
    except KeyboardInterrupt:
        rc = 130
    finally:
        bus.close()
    x = node.state
    dist = math.hypot(x[0] - node.target[0], x[1] - node.target[1]) if x and node.target else float("nan")
    print(f"ugv_node.py: UGV {a.index}: {node.steps} steps, target {node.target}, last position "
          f"{x[:2] if x else None}, {dist:.3f} m from the target, {node.targets_adopted} corrections adopted, "
          f"{node.targets_refused} refused, {node.stale_states} stale states, {node.missing_states} missing, "
          f"{node.ignored_syncs} SYNCs ignored, rejected frames {dict(bus.rejects) or 0}", flush=True)
    return rc


if __name__ == "__main__":
    sys.exit(main())
