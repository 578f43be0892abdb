#!/usr/bin/python3
"""Draws the paper's Figs. 2-5 and a one-page Markdown summary from a mission output folder.

  mission_figures.py OUT_DIR
  mission_figures.py --fig5 OUT_DIR


Reads OUT_DIR/scenario.json, uav_trace.csv, ugv_trace.csv, robustness.csv, report.csv and,
when present, target_corrections.csv; writes OUT_DIR/fig2_voronoi.png, fig2_density_3d.png,
fig3_trajectories.png, fig4_ugv_paths.png, fig5_robustness.png and summary.md. Exits with
status 1 and a message naming the file (and line) when an input is missing or malformed.
With --fig5 only Fig. 5, from scenario.json, robustness.csv and report.csv (what
fleet_monitor --replay writes).
"""
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from mission_data import MissionInputError, load_mission
from mission_formulas import FIGURES, FORMULAS
from mission_summary import write_summary
from mission_traces import final_targets, nearest_tick, obstacle_gaps, planning_rows, rows_by_agent, snapshot

DPI = 100
GRID_STEP_M = 0.25
UAV_GREEN, CENTROID_ORANGE, SIGNAL_RED, OBSTACLE_GREY = "#1a9641", "#f28e2b", "#b2182b", "#7f7f7f"
TARGET_PURPLE = "#6a3d9a"
FIRMWARE_GRID_CELLS = 100   # the UAV node's DensityTable<100>: 1 m cells over the 100 m side
DIP_LABELS = 3              # phi3: the UGVs with the deepest margin dips get labelled
DIP_RECOVERY_M = 0.5        # how far the margin must rise again after a low point to be a dip


# ----------------------------------------------------------------------------- drawing helpers

def domain_axes(ax, scenario, title):
    ax.set_xlim(0, scenario.domain_m)
    ax.set_ylim(0, scenario.domain_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)


def draw_signals(ax, scenario, alpha=1.0):
    for s in scenario.signals:
        ax.add_patch(Circle((s.x, s.y), 3 * s.sigma, fill=False, ls="--", lw=1.2,
                            ec=SIGNAL_RED, alpha=alpha))
        ax.plot(s.x, s.y, "*", color=SIGNAL_RED, ms=11, mec="k", mew=0.5, alpha=alpha)


def density(scenario, x, y):
    """phi(q) of the paper's eq. (4) as the firmware computes it (coverage/density_table.hpp):
    the sum over signals of exp(-|q - x_i|^2 / (2 sigma_i^2)) / (2 pi sigma_i^2)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    return sum(np.exp(-((x - s.x) ** 2 + (y - s.y) ** 2) / (2 * s.sigma ** 2))
               / (2 * math.pi * s.sigma ** 2) for s in scenario.signals) + np.zeros_like(x)


def draw_density(ax, scenario):
    """Grey contour lines of the signal density phi(q)."""
    q = np.linspace(0, scenario.domain_m, 201)
    gx, gy = np.meshgrid(q, q)
    density_q = density(scenario, gx, gy)
    if np.ptp(density_q) > 0:
        ax.contour(gx, gy, density_q, levels=6, colors="0.45", linewidths=0.6, alpha=0.7)


def draw_obstacles(ax, scenario, t_from, t_to):
    """Obstacles filled at t_from; a moving one also gets its track and outline at t_to."""
    for n, o in enumerate(scenario.obstacles):
        x0, y0 = o.centre_at(t_from)
        ax.add_patch(Circle((x0, y0), o.r, fc=OBSTACLE_GREY, ec="k", lw=0.8, alpha=0.85, zorder=3))
        ax.text(x0, y0, f"o{n}", ha="center", va="center", color="w", fontsize=8, zorder=4)
        if o.vx or o.vy:
            x1, y1 = o.centre_at(t_to)
            ax.plot([x0, x1], [y0, y1], ":", color=OBSTACLE_GREY, lw=1.2, zorder=3)
            ax.add_patch(Circle((x1, y1), o.r, fill=False, ec=OBSTACLE_GREY, ls=":", zorder=3))


def draw_base(ax, scenario):
    ax.plot(*scenario.base, "s", color="k", ms=10, zorder=8, clip_on=False)


def legend_handles(*names):
    catalogue = {
        "uav": Line2D([], [], marker="o", ls="", color=UAV_GREEN, mec="k", label="UAV"),
        "centroid": Line2D([], [], marker="x", ls="", color=CENTROID_ORANGE, mew=2,
                           label="Voronoi centroid $c_V$"),
        "signal": Line2D([], [], marker="*", ls="--", color=SIGNAL_RED, ms=10,
                         label="signal and its 3σ circle"),
        "density": Line2D([], [], color="0.45", lw=0.6, label="signal density φ(q)"),
        "cell": Patch(fc="#c6dbef", ec="k", lw=0.8, label="Voronoi cell ∩ sensing disk"),
        "uncovered": Patch(fc="white", ec="0.6", label="outside every sensing disk"),
        "uav_path": Line2D([], [], color=UAV_GREEN, lw=1.2, marker="o", mec="k",
                           label="UAV trajectory, current position"),
        "centroid_path": Line2D([], [], color=CENTROID_ORANGE, ls="--", lw=1.2, marker="x",
                                mew=2, label="centroid trajectory, current centroid"),
        "start": Line2D([], [], marker="o", ls="", mfc="none", mec=UAV_GREEN,
                        label="UAV start"),
        "offset": Line2D([], [], color="0.35", lw=0.8, label="UAV to its centroid"),
        "obstacle": Patch(fc=OBSTACLE_GREY, ec="k", label="obstacle (radius r)"),
        "base": Line2D([], [], marker="s", ls="", color="k", label="base"),
        "target": Line2D([], [], marker="*", ls="", color=TARGET_PURPLE, mec="k", mew=0.5,
                         ms=10, label="target x*"),
        "corrected": Line2D([], [], marker="*", ls="-", color=TARGET_PURPLE, mfc="none",
                            mew=1.5, ms=12, label="original target → corrected"),
        "ugv_path": Line2D([], [], color="#2c7fb8", lw=1.2, label="UGV path over [t_c, t_f]"),
        "ugv_end": Line2D([], [], marker="o", ls="", color="#2c7fb8", mec="k",
                          label="UGV at t_f"),
    }
    return [catalogue[n] for n in names]


def panels(rows, cols, figsize):
    """A figure with rows x cols panels and, below them, a strip for the shared legend."""
    fig = plt.figure(figsize=figsize, layout="constrained")
    grid = fig.add_gridspec(rows + 1, cols, height_ratios=[1] * rows + [0.05 * rows])
    axes = np.array([[fig.add_subplot(grid[r, c]) for c in range(cols)] for r in range(rows)])
    strip = fig.add_subplot(grid[rows, :])
    strip.axis("off")
    return fig, axes.squeeze(), strip


def save(fig, strip, out_dir, key, title, handles, ncol=None):
    """Adds the title and the legend, writes the PNG."""
    fig.suptitle(title, fontsize=13)
    strip.legend(handles=handles, loc="center", ncol=ncol or len(handles), frameon=False)
    fig.savefig(Path(out_dir) / FIGURES[key][0], dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------- Fig. 2

def voronoi_labels(points, domain, radius, step=GRID_STEP_M):
    """Grid cell centres and, per grid cell, the nearest UAV's index (-1: beyond its r_s)."""
    centres = np.arange(step / 2, domain, step)
    gx, gy = np.meshgrid(centres, centres)
    d2 = (gx[None] - points[:, 0, None, None]) ** 2 + (gy[None] - points[:, 1, None, None]) ** 2
    labels = np.argmin(d2, axis=0)
    labels[np.min(d2, axis=0) > radius ** 2] = -1
    return centres, labels


def draw_voronoi(ax, scenario, uav, rows):
    points = np.column_stack([uav["x_m"][rows], uav["y_m"][rows]])
    centres, labels = voronoi_labels(points, scenario.domain_m, scenario.sensing_radius_m)
    palette = ListedColormap(plt.get_cmap("Pastel1").colors + plt.get_cmap("Pastel2").colors)
    shade = np.ma.masked_where(labels < 0, labels % palette.N)
    extent = (0, scenario.domain_m, 0, scenario.domain_m)
    ax.imshow(shade, origin="lower", extent=extent, cmap=palette, vmin=0, vmax=palette.N - 1,
              interpolation="nearest", alpha=0.8)
    for i in np.unique(labels[labels >= 0]):
        ax.contour(centres, centres, (labels == i).astype(float), levels=[0.5], colors="k",
                   linewidths=0.8)
    ax.plot(points[:, 0], points[:, 1], "o", color=UAV_GREEN, mec="k", ms=7, zorder=5)
    ax.plot(uav["centroid_x_m"][rows], uav["centroid_y_m"][rows], "x", color=CENTROID_ORANGE,
            mew=2, ms=8, zorder=6)


def figure2(mission, out_dir):
    s = mission.scenario
    fig, axes, strip = panels(1, 3, (16, 6.2))
    for ax, label, t in zip(axes, "abc", (0.0, s.t_c_s / 2, s.t_c_s)):
        rows, tick = snapshot(mission.uav, "uav", t)
        draw_voronoi(ax, s, mission.uav, rows)
        draw_density(ax, s)
        draw_signals(ax, s)
        domain_axes(ax, s, f"({label}) t = {tick:g} s")
    save(fig, strip, out_dir, "fig2", "Fig. 2 — UAV Voronoi cells restricted to the sensing "
         f"disks (r_s = {s.sensing_radius_m:g} m), with cell centroids and signals",
         legend_handles("uav", "centroid", "cell", "uncovered", "signal", "density"))


def figure2_density_3d(mission, out_dir):
    """The paper's 3-D view of Fig. 2: phi(q) at the firmware's quadrature points (the cell
    centres of its 1 m grid) as a surface, the UAVs at t_c on it with stems down to the floor,
    where their Voronoi cells (cut to r_s) and centroids are drawn over the density's contours."""
    s = mission.scenario
    step = s.domain_m / FIRMWARE_GRID_CELLS
    centres = (np.arange(FIRMWARE_GRID_CELLS) + 0.5) * step
    gx, gy = np.meshgrid(centres, centres)
    scale = 1e3  # phi in 10^-3 m^-2: plain tick labels instead of an offset the 3-D axes misplace
    z = density(s, gx, gy) * scale
    top = max(float(z.max()), 1e-9)
    floor = -1.1 * top  # well below the surface, so that the floor shows beside it
    fig = plt.figure(figsize=(11, 9), layout="constrained")
    # Explicit zorder: the markers must stay visible over the surface, whatever mplot3d's sort.
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    # The lowest 5 % left blank: a light floor on which the cells and markers stand out.
    ax.contourf(gx, gy, z, levels=np.linspace(0.05, 1, 11) * top, zdir="z", offset=floor,
                cmap="viridis", alpha=0.35, zorder=1)
    rows, tick = snapshot(mission.uav, "uav", s.t_c_s)
    x, y = mission.uav["x_m"][rows], mission.uav["y_m"][rows]
    cell_centres, labels = voronoi_labels(np.column_stack([x, y]), s.domain_m,
                                          s.sensing_radius_m, step=0.5)
    for i in np.unique(labels[labels >= 0]):
        ax.contour(cell_centres, cell_centres, (labels == i).astype(float), levels=[0.5],
                   zdir="z", offset=floor, colors="k", linewidths=0.7, zorder=2)
    ax.scatter(mission.uav["centroid_x_m"][rows], mission.uav["centroid_y_m"][rows],
               np.full(len(rows), floor), marker="x", color=CENTROID_ORANGE, s=40,
               linewidths=2, zorder=3, depthshade=False)
    ax.scatter(x, y, np.full(len(rows), floor), marker="o", color=UAV_GREEN, edgecolor="k",
               s=22, zorder=3, depthshade=False)
    surface = ax.plot_surface(gx, gy, z, cmap="viridis", rcount=FIRMWARE_GRID_CELLS,
                              ccount=FIRMWARE_GRID_CELLS, linewidth=0, antialiased=False,
                              alpha=0.85, zorder=4)
    on_surface = density(s, x, y) * scale
    for xi, yi, zi in zip(x, y, on_surface):
        ax.plot([xi, xi], [yi, yi], [floor, zi], ":", color=UAV_GREEN, lw=1.0, zorder=5)
    ax.scatter(x, y, on_surface, marker="o", color=UAV_GREEN, edgecolor="k", s=45, zorder=6,
               depthshade=False)
    for n, sig in enumerate(s.signals):
        peak = float(density(s, sig.x, sig.y)) * scale
        ax.text(sig.x, sig.y, peak * 1.08, f"signal {n}", color=SIGNAL_RED, fontsize=10,
                ha="center", zorder=7)
    ax.set_xlim(0, s.domain_m)
    ax.set_ylim(0, s.domain_m)
    ax.set_zlim(floor, top * 1.15)
    # No tick below 0: the floor is a projection, not a value.
    ticks = matplotlib.ticker.MaxNLocator(5).tick_values(0, top)
    ax.set_zticks(ticks[(ticks >= 0) & (ticks <= top * 1.15)])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("φ(q) [10⁻³ m⁻²]")
    ax.view_init(elev=24, azim=-58)
    ax.set_box_aspect((1, 1, 0.9))
    fig.colorbar(surface, ax=ax, shrink=0.55, pad=0.02, label="φ(q) [10⁻³ m⁻²]")
    fig.legend(handles=[
        Line2D([], [], marker="o", ls=":", color=UAV_GREEN, mec="k", label="UAV on φ(q)"),
        Line2D([], [], marker="o", ls="", color=UAV_GREEN, mec="k", ms=5,
               label="UAV ground position"),
        Line2D([], [], marker="x", ls="", color=CENTROID_ORANGE, mew=2,
               label="Voronoi centroid $c_V$"),
        Line2D([], [], color="k", lw=0.7, label="Voronoi cell ∩ sensing disk (floor)")],
        loc="lower center", ncol=4, frameon=False)
    fig.suptitle(f"Fig. 2 (3-D) — density φ(q) of eq. (4) over Q with the UAVs at "
                 f"t = {tick:g} s (t_c)", fontsize=13)
    fig.savefig(Path(out_dir) / FIGURES["fig2_3d"][0], dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------- Fig. 3

def draw_trajectories(ax, uav, t_end):
    for rows in rows_by_agent(uav, "uav").values():
        rows = rows[uav["t_s"][rows] <= t_end + 1e-9]
        if not len(rows):
            continue
        x, y = uav["x_m"][rows], uav["y_m"][rows]
        cx, cy = uav["centroid_x_m"][rows], uav["centroid_y_m"][rows]
        ax.plot(cx, cy, "--", color=CENTROID_ORANGE, lw=1.0)
        ax.plot(x, y, "-", color=UAV_GREEN, lw=1.3)
        ax.plot(x[0], y[0], "o", mfc="none", mec=UAV_GREEN, ms=5)
        ax.plot(x[-1], y[-1], "o", color=UAV_GREEN, mec="k", ms=6, zorder=5)
        ax.plot(cx[-1], cy[-1], "x", color=CENTROID_ORANGE, mew=2, ms=7, zorder=6)


def draw_start(ax, uav, rows):
    """UAVs and their centroids at one instant, each pair joined: how far apart they start."""
    x, y = uav["x_m"][rows], uav["y_m"][rows]
    cx, cy = uav["centroid_x_m"][rows], uav["centroid_y_m"][rows]
    ax.plot(np.vstack([x, cx]), np.vstack([y, cy]), "-", color="0.35", lw=0.8)
    ax.plot(x, y, "o", color=UAV_GREEN, mec="k", ms=7, zorder=5)
    ax.plot(cx, cy, "x", color=CENTROID_ORANGE, mew=2, ms=8, zorder=6)


def figure3(mission, out_dir):
    s = mission.scenario
    fig, axes, strip = panels(2, 2, (13, 13.6))
    start, *growing = axes.flat
    rows, tick = snapshot(mission.uav, "uav", 0.0)
    draw_signals(start, s, alpha=0.5)
    draw_start(start, mission.uav, rows)
    domain_axes(start, s, f"(a) t = {tick:g} s: UAVs and their Voronoi centroids")
    for ax, label, fraction in zip(growing, "bcd", (1 / 3, 2 / 3, 1)):
        t_end = nearest_tick(mission.uav, fraction * s.t_c_s)
        draw_signals(ax, s, alpha=0.5)
        draw_trajectories(ax, mission.uav, t_end)
        domain_axes(ax, s, f"({label}) t ∈ [0, {t_end:g}] s")
    save(fig, strip, out_dir, "fig3", "Fig. 3 — UAVs and Voronoi centroids at t = 0, then their "
         "trajectories over growing time intervals",
         legend_handles("uav", "centroid", "offset", "uav_path", "centroid_path", "start",
                        "signal"), ncol=4)


# ----------------------------------------------------------------------------- Fig. 4

def draw_targets(ax, targets):
    if targets:
        xy = np.array(list(targets.values()))
        ax.plot(xy[:, 0], xy[:, 1], "*", color=TARGET_PURPLE, mec="k", mew=0.5, ms=10, zorder=6)


def draw_corrections(ax, corrections):
    """Each corrected target: the original as a hollow star, an arrow to the corrected one,
    the UGV and the shift named (a shift of a metre or two is hardly visible at this scale)."""
    for n in range(len(corrections["ugv"])):
        original = (corrections["original_x_m"][n], corrections["original_y_m"][n])
        corrected = (corrections["corrected_x_m"][n], corrections["corrected_y_m"][n])
        # Above the centroids: the original target usually is a UAV centroid.
        ax.plot(*original, "*", mfc="none", mec=TARGET_PURPLE, mew=1.5, ms=15, zorder=8)
        ax.annotate("", xy=corrected, xytext=original, zorder=8,
                    arrowprops=dict(arrowstyle="-|>", color=TARGET_PURPLE, lw=1.5, shrinkA=0,
                                    shrinkB=4))
        shift = math.hypot(corrected[0] - original[0], corrected[1] - original[1])
        ax.annotate(f"UGV {corrections['ugv'][n]}: {shift:.1f} m", original, xytext=(-9, -9),
                    textcoords="offset points", ha="right", va="top", fontsize=8, zorder=9,
                    bbox=dict(boxstyle="round,pad=0.15", fc="w", ec=TARGET_PURPLE, alpha=0.85))


def labelled_ugvs(scenario, paths, ugv, count=4):
    """The (at most count) UGVs that came closest to an obstacle: the interesting ones."""
    if not scenario.obstacles:
        return []
    closest = {agent: obstacle_gaps(scenario, ugv, rows).min()
               for agent, rows in paths.items() if len(rows)}
    return sorted(closest, key=closest.get)[:count]


def draw_ugv_paths(ax, mission):
    s, ugv = mission.scenario, mission.ugv
    paths = {agent: planning_rows(s, ugv, rows)
             for agent, rows in rows_by_agent(ugv, "ugv").items()}
    colours = plt.get_cmap("tab20")
    labelled = labelled_ugvs(s, paths, ugv)
    for n, (agent, rows) in enumerate(paths.items()):
        if not len(rows):
            continue
        x, y = ugv["x_m"][rows], ugv["y_m"][rows]
        colour = colours(n % colours.N)
        ax.plot(x, y, "-", color=colour, lw=1.3)
        ax.plot(x[-1], y[-1], "o", color=colour, mec="k", ms=5, zorder=7)
        if agent in labelled:
            ax.annotate(f"UGV {agent}", (x[-1], y[-1]), xytext=(6, 6), textcoords="offset points",
                        fontsize=9, color="k", zorder=8,
                        bbox=dict(boxstyle="round,pad=0.2", fc="w", ec=colour, alpha=0.9))


def figure4(mission, out_dir):
    s = mission.scenario
    targets = final_targets(mission.ugv)
    fig, axes, strip = panels(1, 2, (13, 6.8))
    env, paths = axes
    draw_signals(env, s, alpha=0.6)
    rows, tick = snapshot(mission.uav, "uav", s.t_c_s)
    env.plot(mission.uav["centroid_x_m"][rows], mission.uav["centroid_y_m"][rows], "x",
             color=CENTROID_ORANGE, mew=2, ms=7, zorder=7)
    for ax in axes:
        draw_obstacles(ax, s, s.t_c_s, s.t_f_s)
        draw_base(ax, s)
        draw_targets(ax, targets)
    draw_corrections(env, mission.corrections)
    draw_ugv_paths(paths, mission)
    domain_axes(env, s, f"(a) environment handed to the UGVs at t = {tick:g} s")
    domain_axes(paths, s, f"(b) UGV paths over [{s.t_c_s:g}, {s.t_f_s:g}] s")
    corrected = ("corrected",) if len(mission.corrections["ugv"]) else ()
    save(fig, strip, out_dir, "fig4", "Fig. 4 — Environment information and UGV path "
         "planning (labelled: the UGVs closest to an obstacle)",
         legend_handles("target", *corrected, "centroid", "obstacle", "base", "signal",
                        "ugv_path", "ugv_end"), ncol=4 if corrected else None)


# ----------------------------------------------------------------------------- Fig. 5

def robustness_curve(table, rows, bound):
    """Rows sorted by time, their times, and the formula's bound (nan where infinite)."""
    rows = rows[np.argsort(table["t_s"][rows], kind="stable")]
    value = table[bound][rows]
    return rows, table["t_s"][rows], np.where(np.isfinite(value), value, np.nan)


def label_curve_end(ax, t, value, text, colour):
    finite = np.flatnonzero(np.isfinite(value))
    if len(finite):
        ax.annotate(text, (t[finite[-1]], value[finite[-1]]), xytext=(-6, -16),
                    textcoords="offset points", ha="right", fontsize=9, zorder=7,
                    bbox=dict(boxstyle="round,pad=0.2", fc="w", ec=colour, alpha=0.9))


def deepest_dips(curves, count):
    """[(agent, t, value)] of the (at most count) agents whose curve dips lowest and then
    recovers by at least DIP_RECOVERY_M: a low point it stays at (a target next to an obstacle)
    is not a dip."""
    dips = []
    for agent, (t, value) in curves.items():
        finite = np.flatnonzero(np.isfinite(value))
        if len(finite) < 2:
            continue
        v = value[finite]
        later_best = np.maximum.accumulate(v[::-1])[::-1]
        recovered = np.flatnonzero(later_best - v >= DIP_RECOVERY_M)
        if len(recovered):
            k = recovered[np.argmin(v[recovered])]
            dips.append((v[k], agent, t[finite[k]]))
    return [(agent, t, v) for v, agent, t in sorted(dips)[:count]]


def label_dips(ax, dips, colours, t_from, t_to):
    """A marker at each dip; the labels in time order, spread evenly over [t_from, t_to] near
    the panel's bottom, so that their leader lines do not cross."""
    dips = sorted(dips, key=lambda d: d[1])
    for n, (agent, t, value) in enumerate(dips):
        colour = colours(agent % colours.N)
        ax.plot(t, value, "v", color=colour, mec="k", ms=8, zorder=7)
        ax.annotate(f"UGV {agent}", (t, value),
                    xytext=(t_from + (n + 0.5) * (t_to - t_from) / len(dips), 0.07),
                    textcoords=("data", "axes fraction"), ha="center", fontsize=9, zorder=8,
                    arrowprops=dict(arrowstyle="-", color="0.3", lw=0.8),
                    bbox=dict(boxstyle="round,pad=0.2", fc="w", ec=colour, alpha=0.9))


def draw_robustness(ax, mission, name, formula):
    """Thin per-agent curves (labelled: the deciding agent; for an instantaneous formula also
    its deepest dips), the bold aggregate and its band."""
    table = mission.robustness
    decider = deciding_agent(mission, name)
    mine = np.flatnonzero(table["formula"] == name)
    if not len(mine):
        ax.text(0.5, 0.5, f"no rows for {name} in robustness.csv", ha="center",
                transform=ax.transAxes)
        return
    colours = plt.get_cmap("tab20")
    curves = {}
    for agent, rows in rows_by_agent({k: v[mine] for k, v in table.items()}, "agent").items():
        if agent >= 0:
            # An agent's lower bound: its value now (instantaneous rows have lower == upper)
            # or, for an Eventually, the best it reached so far.
            curves[agent] = robustness_curve(table, mine[rows], "lower")[1:]
            continue
        sorted_rows, t, value = robustness_curve(table, mine[rows], formula.bound)
        lower, upper = table["lower"][sorted_rows], table["upper"][sorted_rows]
        band = np.isfinite(lower) & np.isfinite(upper)
        ax.fill_between(t, lower, upper, where=band, color="0.3", alpha=0.15, lw=0, zorder=1)
        ax.plot(t, value, "-", color="k", lw=2.2, zorder=5)
    if not curves:
        ax.text(0.99, 0.98, "no per-agent rows in robustness.csv", transform=ax.transAxes,
                ha="right", va="top", fontsize=8, color="0.4")
    dips = deepest_dips(curves, DIP_LABELS) if formula.instantaneous else []
    dipped = {agent for agent, *_ in dips}
    for agent, (t, value) in curves.items():
        colour = colours(agent % colours.N)
        bold = agent == decider or agent in dipped
        ax.plot(t, value, "-", lw=1.6 if bold else 0.8, color=colour, alpha=0.85, zorder=2)
        if agent == decider and agent not in dipped:
            label_curve_end(ax, t, value, f"{formula.agent_kind} {agent}", colour)
    label_dips(ax, dips, colours, mission.scenario.t_c_s, mission.scenario.t_f_s)
    if formula.scale == "symlog":
        ax.set_yscale("symlog", linthresh=mission.scenario.epsilon_m)


def report_entry(mission, name, column, missing):
    rows = np.flatnonzero(mission.report["formula"] == name)
    return mission.report[column][rows[0]] if len(rows) else missing


def deciding_agent(mission, name):
    return int(report_entry(mission, name, "agent", -1))


def figure5(mission, out_dir):
    s = mission.scenario
    fig, axes, strip = panels(2, 2, (14, 9.5))
    for ax, label, (name, formula) in zip(axes.flat, "abcd", FORMULAS.items()):
        draw_robustness(ax, mission, name, formula)
        ax.axhline(0, color=SIGNAL_RED, lw=1.0, ls="-", zorder=3)
        ax.axvline(s.t_c_s, color="0.4", lw=0.8, ls=":")
        ax.set_xlim(0, s.t_f_s)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("robustness ρ [m]\n(thin: margin now, bold: upper bound)"
                      if formula.instantaneous else "robustness ρ [m]\n(lower bound)")
        verdict = report_entry(mission, name, "verdict", "not in report.csv")
        ax.set_title(f"({label}) {formula.title} — {verdict}")
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], color="0.5", lw=0.8,
                      label="per agent (labelled: deciding agent; φ3: deepest dips ▼)"),
               Line2D([], [], color="k", lw=2.2, label="aggregate over agents"),
               Patch(fc="0.3", alpha=0.15, label="aggregate [lower, upper] where finite"),
               Line2D([], [], color=SIGNAL_RED, lw=1.0, label="ρ = 0"),
               Line2D([], [], color="0.4", lw=0.8, ls=":", label="t_c")]
    save(fig, strip, out_dir, "fig5", "Fig. 5 — Online SaSTL robustness of φ1–φ4 over time",
         handles)


def main(argv):
    fig5_only = len(argv) == 3 and argv[1] == "--fig5"
    if fig5_only:
        argv = [argv[0], argv[2]]
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        mission = load_mission(argv[1], monitor_only=fig5_only)
    except MissionInputError as e:
        print(f"mission_figures: {e}", file=sys.stderr)
        return 1
    if fig5_only:
        figure5(mission, argv[1])
        return 0
    for draw in (figure2, figure2_density_3d, figure3, figure4, figure5):
        draw(mission, argv[1])
    write_summary(mission, argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
