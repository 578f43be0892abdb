"""Queries on a loaded mission's traces (mission_data.load_mission): rows per agent, snapshots,
final targets, the planning phase, obstacle clearances. Shared by the figures and the summary."""
import numpy as np

SNAPSHOT_TOLERANCE_S = 1.0

def rows_by_agent(table, key):
    """{agent id: row indices sorted by time}."""
    order = np.argsort(table["t_s"], kind="stable")
    ids = table[key][order]
    return {int(a): order[ids == a] for a in np.unique(ids)}


def nearest_tick(table, t):
    """The time in the table closest to t."""
    times = np.unique(table["t_s"])
    return float(times[np.argmin(np.abs(times - t))])


def snapshot(table, key, t):
    """Per agent, its row closest to t (agents without one within SNAPSHOT_TOLERANCE_S are left
    out), and the tick closest to t."""
    rows = [r[np.argmin(np.abs(table["t_s"][r] - t))] for r in rows_by_agent(table, key).values()]
    rows = np.array([r for r in rows if abs(table["t_s"][r] - t) <= SNAPSHOT_TOLERANCE_S], int)
    return rows, nearest_tick(table, t)


def final_targets(ugv):
    """{UGV id: (x*, y*)}: the last finite target each UGV received."""
    targets = {}
    for agent, rows in rows_by_agent(ugv, "ugv").items():
        finite = rows[np.isfinite(ugv["target_x_m"][rows]) & np.isfinite(ugv["target_y_m"][rows])]
        if len(finite):
            targets[agent] = (ugv["target_x_m"][finite[-1]], ugv["target_y_m"][finite[-1]])
    return targets


def planning_rows(scenario, ugv, rows):
    """Those of the rows with t in [t_c, t_f], the path-planning phase."""
    t = ugv["t_s"][rows]
    return rows[(t >= scenario.t_c_s) & (t <= scenario.t_f_s)]


def obstacle_gaps(scenario, ugv, rows):
    """Distance from the UGV of each row to each obstacle's boundary (obstacle x row)."""
    t = ugv["t_s"][rows]
    return np.array([np.hypot(ugv["x_m"][rows] - ox, ugv["y_m"][rows] - oy) - o.r
                     for o in scenario.obstacles for ox, oy in [o.centre_at(t)]])


def obstacle_clearance(scenario, ugv):
    """(clearance, row, obstacle index) of the closest approach of a UGV to an obstacle boundary
    over [t_c, t_f]; None without obstacles or rows in that window."""
    rows = planning_rows(scenario, ugv, np.arange(len(ugv["t_s"])))
    if not scenario.obstacles or not len(rows):
        return None
    gaps = obstacle_gaps(scenario, ugv, rows)
    k, j = np.unravel_index(np.argmin(gaps), gaps.shape)
    return float(gaps[k, j]), int(rows[j]), int(k)
