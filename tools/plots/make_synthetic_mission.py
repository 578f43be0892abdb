#!/usr/bin/python3
"""Writes a plausible synthetic mission output folder, to exercise mission_figures.py.

  make_synthetic_mission.py OUT_DIR [--seed N]

The paper's setting (20 UAVs, 20 UGVs, 3 signals, 3 obstacles of radius 5 m, base [80, 0]):
UAVs start at random and settle on points near the signals, their centroids leading them; at
t_c every UGV drives from the base to one of these points along a straight line with a detour
waypoint beside each obstacle in the way, corners rounded; the robustness bounds are those of
an online monitor of phi1..phi4 (and their conjunction "phi") evaluated on these traces every
0.1 s tick: the aggregate every tick, per-UGV phi3 margins every tick from t_c, the other
per-member rows every 1 s. Two UAVs settle inside an obstacle or its margin; their UGVs' targets
are pushed out of it and listed in target_corrections.csv.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from mission_data import (CORRECTION_COLUMNS, REPORT_COLUMNS, ROBUSTNESS_COLUMNS, UAV_COLUMNS,
                          UGV_COLUMNS)

DOMAIN, T_C, T_F, EPSILON, SENSING_RADIUS = 100.0, 100.0, 200.0, 0.15, 50.0
BASE = (80.0, 0.0)
SIGNALS = [(25.0, 25.0, 10.0), (80.0, 40.0, math.sqrt(110.0)), (40.0, 80.0, math.sqrt(150.0))]
OBSTACLES = [(53.0, 14.0, 5.0), (79.0, 22.0, 5.0), (57.0, 52.0, 5.0)]
UAVS_PER_SIGNAL = (7, 6, 7)
DT, MONITOR_DT, AGENT_ROW_DT = 0.1, 0.1, 1.0
FLAG_TARGET_REACHED, FLAG_ADVISED, FLAG_NO_TARGET = 1, 4, 64
QP_OPTIMAL, QP_NOT_RUN = 0, 3
# Two UAVs settle where no UGV may stop (UAVs fly over obstacles): (signal, obstacle, distance
# from the obstacle's centre towards the signal, reason). Their UGVs get corrected targets.
MISPLACED = [(1, 1, 2.0, "inside_obstacle"), (1, 2, 5.6, "inside_margin")]
SAFETY_MARGIN_M = 2.0


def scenario(seed):
    return {"name": "synthetic", "domain_m": DOMAIN, "t_c_s": T_C, "t_f_s": T_F,
            "epsilon_m": EPSILON, "sensing_radius_m": SENSING_RADIUS, "base": list(BASE),
            "signals": [{"index": i, "x": x, "y": y, "sigma": s}
                        for i, (x, y, s) in enumerate(SIGNALS)],
            "obstacles": [{"index": i, "x": x, "y": y, "r": r, "vx": 0.0, "vy": 0.0}
                          for i, (x, y, r) in enumerate(OBSTACLES)],
            "seed": seed, "uavs": sum(UAVS_PER_SIGNAL), "ugvs": sum(UAVS_PER_SIGNAL)}


def obstacle_clearance(points):
    """Distance from each point (N x 2) to the nearest obstacle boundary."""
    return np.min([np.hypot(points[:, 0] - x, points[:, 1] - y) - r for x, y, r in OBSTACLES],
                  axis=0)


def toward(origin, point):
    """Unit vector from origin to point."""
    d = np.asarray(point, float) - np.asarray(origin, float)
    return d / np.hypot(*d)


def corrected_target(point, obstacle):
    """point pushed radially out of the obstacle to SAFETY_MARGIN_M beyond its boundary."""
    x, y, r = OBSTACLES[obstacle]
    return np.array([x, y]) + (r + SAFETY_MARGIN_M) * toward((x, y), point)


def final_points(rng):
    """Spread points around each signal, apart from each other and clear of the obstacles,
    except the MISPLACED ones; also {point index: (obstacle, reason)} for those."""
    points, misplaced = [], {}
    for n, ((sx, sy, sigma), count) in enumerate(zip(SIGNALS, UAVS_PER_SIGNAL)):
        for signal, obstacle, distance, reason in MISPLACED:
            if signal == n:
                x, y, _ = OBSTACLES[obstacle]
                misplaced[len(points)] = (obstacle, reason)
                points.append(np.array([x, y]) + distance * toward((x, y), (sx, sy)))
        placed = sum(m[0] == n for m in MISPLACED)
        while placed < count:
            radius, angle = rng.uniform(0.2, 1.5) * sigma, rng.uniform(0, 2 * math.pi)
            p = np.array([sx + radius * math.cos(angle), sy + radius * math.sin(angle)])
            if (np.all((p > 3) & (p < DOMAIN - 3)) and obstacle_clearance(p[None])[0] > 3
                    and all(np.hypot(*(p - q)) > 5 for q in points)):
                points.append(p)
                placed += 1
    return np.array(points), misplaced


def assign_start_positions(rng, finals):
    """Random starts, matched greedily to the final points by distance."""
    starts = rng.uniform(5, DOMAIN - 5, size=finals.shape)
    distance = np.hypot(*(starts[:, None, :] - finals[None, :, :]).transpose(2, 0, 1))
    order = np.full(len(finals), -1)
    for flat in np.argsort(distance, axis=None):
        s, f = divmod(int(flat), len(finals))
        if order[f] < 0 and s not in order:
            order[f] = s
    return starts[order]


def uav_motion(rng, starts, finals, t):
    """Positions and centroids (UAV x tick x 2): a smooth-step approach along a bent path that
    settles between 35 and 85 s, centroids leading the UAVs with a decaying wobble and ending
    a few centimetres away (quadrature error)."""
    n = len(finals)
    u = np.clip(t[None, :, None] / rng.uniform(35, 85, size=(n, 1, 1)), 0, 1)
    remaining = 1 - (3 * u ** 2 - 2 * u ** 3)
    offset = (starts - finals)[:, None, :]
    bend = np.stack([-offset[..., 1], offset[..., 0]], axis=-1) * rng.uniform(-0.6, 0.6, (n, 1, 1))
    positions = finals[:, None, :] + (offset + bend * u) * remaining
    phase = rng.uniform(0, 2 * math.pi, size=(n, 1, 2))
    wobble = 0.8 * np.sin(0.12 * t[None, :, None] + phase) * remaining
    angle = rng.uniform(0, 2 * math.pi, size=(n, 1))
    residual = rng.uniform(0.01, 0.12, size=(n, 1)) * np.hstack([np.cos(angle), np.sin(angle)])
    centroids = finals[:, None, :] + 0.35 * (positions - finals[:, None, :]) + wobble \
        + residual[:, None, :]
    return positions, centroids


def density_log10(points):
    density = sum(np.exp(-((points[..., 0] - x) ** 2 + (points[..., 1] - y) ** 2) / (2 * s * s))
                  for x, y, s in SIGNALS)
    return np.log10(density + 1e-6) + 2.0


def route(a, b, depth=0):
    """Polyline from a to b: straight, with a waypoint beside each obstacle in the way."""
    d = b - a
    for x, y, r in OBSTACLES:
        c = np.array([x, y])
        s = np.clip(np.dot(c - a, d) / np.dot(d, d), 0, 1)
        closest = a + s * d
        if np.hypot(*(closest - c)) < r + 2.5 and 0 < s < 1 and depth < 4:
            away = closest - c if np.hypot(*(closest - c)) > 1e-6 else np.array([-d[1], d[0]])
            normal = away / np.hypot(*away)
            waypoint = c + (r + 3.5) * normal
            return route(a, waypoint, depth + 1)[:-1] + route(waypoint, b, depth + 1)
    return [a, b]


def smooth(polyline, passes=3):
    """Chaikin corner cutting, keeping both ends."""
    p = np.array(polyline)
    for _ in range(passes):
        q = np.empty((2 * len(p) - 2, 2))
        q[0::2] = 0.75 * p[:-1] + 0.25 * p[1:]
        q[1::2] = 0.25 * p[:-1] + 0.75 * p[1:]
        p = np.vstack([p[:1], q, p[-1:]])
    return p


def arc_lengths(path):
    """Arc length of a polyline at each of its vertices."""
    return np.concatenate([[0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])


def along(path, lengths, s):
    """Points at arc lengths s along a polyline whose vertices are at the given arc lengths."""
    return np.stack([np.interp(s, lengths, path[:, k]) for k in (0, 1)], axis=-1)


def ugv_motion(rng, targets, t):
    """Positions (UGV x tick x 2): at the base until t_c (plus a stagger), then a smooth-step ride
    ending a few centimetres from the target."""
    positions = np.empty((len(targets), len(t), 2))
    base = np.array(BASE)
    for i, target in enumerate(targets):
        angle = rng.uniform(0, 2 * math.pi)
        stop = target + rng.uniform(0.01, 0.12) * np.array([math.cos(angle), math.sin(angle)])
        path = smooth(route(base, stop))
        lengths = arc_lengths(path)
        length = lengths[-1]
        start = T_C + 0.3 * i
        duration = min(1.5 * length / rng.uniform(1.5, 1.9), T_F - start - 5)
        u = np.clip((t - start) / duration, 0, 1)
        positions[i] = along(path, lengths, length * (3 * u ** 2 - 2 * u ** 3))
    return positions


def running(values, op, valid):
    """Running max/min of values along the last axis over the valid ticks only."""
    fill = -np.inf if op is np.maximum else np.inf
    return op.accumulate(np.where(valid, values, fill), axis=-1)


def eventually(rho, t, start, end, ceiling):
    """Online bounds and verdicts of F_[start,end] rho (agent x tick), rho <= ceiling a priori."""
    inside = (t >= start) & (t <= end)
    lower = running(rho, np.maximum, inside)
    upper = np.where(t >= end, lower, np.broadcast_to(ceiling, lower.shape))
    verdict = np.where(lower >= 0, "satisfied", np.where(t >= end, "violated", "open"))
    return lower, upper, verdict


def always(rho, t, start, end, floor):
    """Online bounds and verdicts of G_[start,end] rho (agent x tick), rho >= floor a priori."""
    inside = (t >= start) & (t <= end)
    upper = running(rho, np.minimum, inside)
    lower = np.where(t >= end, upper, floor)
    verdict = np.where(upper < 0, "violated", np.where(t >= end, "satisfied", "open"))
    return lower, upper, verdict


def conjunction(bounds):
    """Bounds and verdict of the conjunction of several (lower, upper, verdict) series."""
    lower, upper, verdict = (np.array(b) for b in zip(*bounds))
    combined = np.where((verdict == "violated").any(axis=0), "violated",
                        np.where((verdict == "satisfied").all(axis=0), "satisfied", "open"))
    return lower.min(axis=0), upper.min(axis=0), combined


def monitor(uav_pos, uav_centroid, ugv_pos, targets, t):
    """{formula: (aggregate, members, bodies)}: the aggregate's (lower, upper, verdict) per
    tick; the members' bounds of the outermost binder body (member x tick arrays; None for the
    conjunction "phi"); for phi3 the instantaneous per-UGV margins, for the others None."""
    signal_distance = np.array([np.min(np.hypot(uav_pos[..., 0] - x, uav_pos[..., 1] - y), axis=0)
                                for x, y, _ in SIGNALS])
    three_sigma = np.array([3 * s for _, _, s in SIGNALS])[:, None]
    phi1_rho = three_sigma - signal_distance
    phi2_rho = EPSILON - np.hypot(*(uav_pos - uav_centroid).transpose(2, 0, 1))
    phi3_rho = np.array([obstacle_clearance(p) for p in ugv_pos])
    phi4_rho = EPSILON - np.hypot(*(ugv_pos - targets[:, None, :]).transpose(2, 0, 1))
    members = {"phi1": eventually(phi1_rho, t, 0, T_C, three_sigma),
               "phi2": eventually(phi2_rho, t, 0, T_C, EPSILON),
               "phi3": always(phi3_rho, t, T_C, T_F, -max(r for *_, r in OBSTACLES)),
               "phi4": eventually(phi4_rho, t, T_C, T_F, EPSILON)}
    # phi1 is F[0, t_c] forall signals: its aggregate is F of the minimum over signals, not
    # the minimum of the per-signal F bounds (those are its per-signal rows).
    aggregate = {"phi1": tuple(b[0] for b in eventually(phi1_rho.min(axis=0)[None], t, 0, T_C,
                                                        three_sigma.min()))}
    for name in ("phi2", "phi3", "phi4"):
        aggregate[name] = conjunction(list(zip(*members[name])))
    aggregate["phi"] = conjunction(aggregate.values())
    result = {name: (aggregate[name], members.get(name), phi3_rho if name == "phi3" else None)
              for name in aggregate}
    return result


def report_row(name, series, t):
    """After t_f every window has closed, so lower == upper: the final robustness; the deciding
    agent is the member with the lowest final bound."""
    (lower, _, verdict), members, _ = series
    decided = np.flatnonzero(verdict != "open")
    agent = int(np.argmin(members[0][:, -1])) if members is not None else -1
    return [name, f"{lower[-1]:.6g}", verdict[-1], agent,
            f"{t[decided[0]]:.1f}" if len(decided) else ""]


def number(v, digits=4):
    return "" if np.isnan(v) else f"{v:.{digits}f}"


def write_csv(path, columns, rows):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(columns)
        writer.writerows(rows)


def uav_rows(t, positions, centroids):
    mass = density_log10(positions)
    for k, tk in enumerate(t):
        for i in range(len(positions)):
            yield [f"{tk:.1f}", i, number(positions[i, k, 0]), number(positions[i, k, 1]),
                   number(centroids[i, k, 0]), number(centroids[i, k, 1]), number(mass[i, k])]


def ugv_rows(t, positions, targets):
    for k, tk in enumerate(t):
        clearance = obstacle_clearance(positions[:, k])
        for i in range(len(positions)):
            if tk < T_C:
                yield [f"{tk:.1f}", i, number(positions[i, k, 0]), number(positions[i, k, 1]),
                       "", "", "", QP_NOT_RUN, FLAG_NO_TARGET]
                continue
            reached = np.hypot(*(positions[i, k] - targets[i])) <= EPSILON
            flags = (FLAG_TARGET_REACHED if reached else 0) \
                | (FLAG_ADVISED if clearance[i] < 3 else 0)
            slack = 0.4 * max(0.0, 1 - clearance[i] / 4) ** 2
            yield [f"{tk:.1f}", i, number(positions[i, k, 0]), number(positions[i, k, 1]),
                   number(targets[i, 0]), number(targets[i, 1]), number(slack, 5),
                   QP_OPTIMAL, flags]


def robustness_rows(t, result):
    """Aggregate rows every tick; per-member rows as the monitor node writes them: phi3's
    instantaneous margins every tick from t_c, the Eventually bounds every AGENT_ROW_DT from
    their window's start."""
    order = {name: n for n, name in enumerate(result)}
    rows = []
    every = int(round(AGENT_ROW_DT / MONITOR_DT))
    for name, (aggregate, members, bodies) in result.items():
        rows += [(k, order[name], -1, aggregate[0][k], aggregate[1][k], aggregate[2][k])
                 for k in range(len(t))]
        if members is None:
            continue
        opens = T_C if name in ("phi3", "phi4") else 0.0
        ticks = np.flatnonzero(t >= opens - 1e-9)
        if bodies is not None:
            rows += [(k, order[name], i, v, v, "satisfied" if v >= 0 else "violated")
                     for k in ticks for i, v in enumerate(bodies[:, k])]
            continue
        lower, upper, verdict = members
        rows += [(k, order[name], i, lower[i, k], upper[i, k], verdict[i, k])
                 for k in ticks[(ticks - ticks[0]) % every == 0] for i in range(len(lower))]
    for k, n, agent, lower, upper, verdict in sorted(rows, key=lambda r: r[:3]):
        yield [f"{t[k]:.1f}", list(order)[n], agent, f"{lower:.6g}", f"{upper:.6g}", verdict]


def correction_rows(handed_off, targets, misplaced):
    """One correction per misplaced UAV point, at the handoff."""
    for i, (_, reason) in sorted(misplaced.items()):
        yield [f"{T_C:.1f}", i, number(handed_off[i, 0]), number(handed_off[i, 1]),
               number(targets[i, 0]), number(targets[i, 1]), reason]


def write_mission(out_dir, seed):
    rng = np.random.default_rng(seed)
    finals, misplaced = final_points(rng)
    t_uav = np.round(np.arange(0, T_C + DT / 2, DT), 1)
    t_ugv = np.round(np.arange(0, T_F + DT / 2, DT), 1)
    uav_pos, uav_centroid = uav_motion(rng, assign_start_positions(rng, finals), finals, t_uav)
    targets = uav_pos[:, -1, :].copy()
    for i, (obstacle, _) in misplaced.items():
        targets[i] = corrected_target(targets[i], obstacle)
    ugv_pos = ugv_motion(rng, targets, t_ugv)

    t_mon = np.round(np.arange(0, T_F + MONITOR_DT / 2, MONITOR_DT), 1)
    uav_idx = np.minimum(np.searchsorted(t_uav, t_mon - 1e-9), len(t_uav) - 1)
    result = monitor(uav_pos[:, uav_idx], uav_centroid[:, uav_idx],
                     ugv_pos[:, np.searchsorted(t_ugv, t_mon - 1e-9)], targets, t_mon)

    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "scenario.json").write_text(json.dumps(scenario(seed), indent=2) + "\n")
    write_csv(out_dir / "uav_trace.csv", UAV_COLUMNS, uav_rows(t_uav, uav_pos, uav_centroid))
    write_csv(out_dir / "ugv_trace.csv", UGV_COLUMNS, ugv_rows(t_ugv, ugv_pos, targets))
    write_csv(out_dir / "robustness.csv", ROBUSTNESS_COLUMNS, robustness_rows(t_mon, result))
    write_csv(out_dir / "report.csv", REPORT_COLUMNS,
              [report_row(name, series, t_mon) for name, series in result.items()])
    write_csv(out_dir / "target_corrections.csv", CORRECTION_COLUMNS,
              correction_rows(uav_pos[:, -1, :], targets, misplaced))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", type=Path)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    write_mission(args.out_dir, args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
