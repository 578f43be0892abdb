"""Figures of the step timing: duration histogram, duration per step, instruction counts.

Times are drawn in microseconds. An axis turns logarithmic when the values it must show
(including the period line) span LOG_SPREAD or more, so a 30 µs step and a 100 ms period are
both readable.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

DPI = 100
LOG_SPREAD = 100.0          # max / min positive value from which an axis is logarithmic
HIST_BINS = 60
MAX_LABELLED_SERIES = 12    # more files than this in a role: one colour, no legend per file
PERIOD_COLOUR, MISS_COLOUR = "#d62728", "#d62728"


def _wide_spread(values):
    positive = [v for v in values if v > 0]
    return bool(positive) and max(positive) / min(positive) >= LOG_SPREAD


def _empty_figure(path, title, why):
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.text(0.5, 0.5, why, ha="center", va="center", transform=ax.transAxes)
    ax.set_axis_off()
    ax.set_title(title)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def _judged(files):
    """What the durations are: the clock(s) the files are judged on."""
    clocks = sorted({f.judged for f in files if f.usable})
    words = {"cpu": "CPU time", "wall": "wall time, end - start", "none": "CPU time, not judged"}
    return " and ".join(words[c] for c in clocks)


def _label(rec):
    return f"node {rec.node} ({rec.path.name})" if rec.node is not None else rec.path.name


def duration_histogram(path, role, files):
    """Histogram of the step durations of every node of the role."""
    title = f"{role}: step duration ({_judged(files)})"
    durations_us = np.array([r.duration_ns / 1e3 for f in files for r in f.rows])
    if durations_us.size == 0:
        return _empty_figure(path, title, "no valid rows")
    periods_us = sorted({f.period_ns / 1e3 for f in files})
    fig, ax = plt.subplots(figsize=(8, 4.5))
    positive = durations_us[durations_us > 0]
    log_x = _wide_spread(list(durations_us))
    if log_x:
        bins = np.geomspace(positive.min(), positive.max(), HIST_BINS + 1)
        ax.set_xscale("log")
    else:
        bins = HIST_BINS
    ax.hist(positive if log_x else durations_us, bins=bins, color="#4c78a8", edgecolor="white",
            linewidth=0.3)
    notes = [f"{durations_us.size} steps, {len(files)} file(s)"]
    if log_x and positive.size < durations_us.size:
        notes.append(f"{durations_us.size - positive.size} zero-duration steps not on the log axis")
    # The period is drawn where it does not squash the data (within LOG_SPREAD of the maximum).
    for p in periods_us:
        if log_x or p <= durations_us.max() * 2:
            ax.axvline(p, color=PERIOD_COLOUR, ls="--", lw=1.2, label=f"period {p / 1e3:g} ms")
        else:
            notes.append(f"period {p / 1e3:g} ms off scale")
    ax.set_xlabel("step duration [µs]" + (" (log scale)" if log_x else ""))
    ax.set_ylabel("steps")
    ax.set_title(title + "\n" + "; ".join(notes), fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def duration_series(path, role, files):
    """Duration of every step against its step number, one series per file, with the period
    (the step's budget) and the deadline misses marked."""
    title = f"{role}: step duration ({_judged(files)}) per step"
    if not any(f.rows for f in files):
        return _empty_figure(path, title, "no valid rows")
    fig, ax = plt.subplots(figsize=(9, 4.5))
    labelled = len(files) <= MAX_LABELLED_SERIES
    shown = []
    for f in files:
        if not f.rows:
            continue
        steps = np.array([r.step for r in f.rows])
        durations_us = np.array([r.duration_ns / 1e3 for r in f.rows])
        shown += list(durations_us)
        ax.plot(steps, durations_us, ".-", ms=2, lw=0.5, label=_label(f) if labelled else None,
                color=None if labelled else "#4c78a8")
        missed = [i for i, r in enumerate(f.rows) if r.missed]
        if missed:
            ax.plot(steps[missed], durations_us[missed], "x", color=MISS_COLOUR, ms=6)
    periods_us = sorted({f.period_ns / 1e3 for f in files})
    for p in periods_us:
        ax.axhline(p, color=PERIOD_COLOUR, ls="--", lw=1.2, label=f"period (budget) {p / 1e3:g} ms")
    misses = sum(r.missed for f in files for r in f.rows)
    if misses:
        ax.plot([], [], "x", color=MISS_COLOUR, label=f"deadline miss (judged): {misses}")
    if _wide_spread(shown + periods_us):
        ax.set_yscale("log")
        ax.set_ylabel("step duration [µs] (log scale)")
    else:
        ax.set_ylim(bottom=0)
        ax.set_ylabel("step duration [µs]")
    ax.set_xlabel("step")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="best", fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def icount_figure(path, role, files, cpu_hz):
    """Instructions per step (series and histogram) with the budget period * cpu_hz; the right
    axis gives the estimated target time at cpu_hz."""
    title = f"{role}: QEMU instructions per step"
    if not any(f.rows for f in files):
        return _empty_figure(path, title, "no valid rows")
    fig, (ax, axh) = plt.subplots(1, 2, figsize=(11, 4.5), gridspec_kw={"width_ratios": [3, 1.3]})
    counts = []
    for f in files:
        steps = np.array([r.step for r in f.rows])
        n = np.array([r.instructions for r in f.rows], dtype=float)
        counts += list(n)
        if f.rows:
            ax.plot(steps, n, ".-", ms=2, lw=0.5, label=f.path.name)
    budgets = sorted({f.period_ns * 1e-9 * cpu_hz for f in files})
    for b in budgets:
        ax.axhline(b, color=PERIOD_COLOUR, ls="--", lw=1.2,
                   label=f"budget: period x cpu_hz = {b:.4g} instructions")
    if _wide_spread(counts + budgets):
        ax.set_yscale("log")
    ax.set_xlabel("step")
    ax.set_ylabel("instructions per step")
    to_us = (lambda n: n / cpu_hz * 1e6, lambda us: us * 1e-6 * cpu_hz)
    ax.secondary_yaxis("right", functions=to_us).set_ylabel(
        f"estimated time [µs] at {cpu_hz / 1e6:g} MHz\n(estimate: 1 instruction/cycle, no wait states)",
        fontsize=8)
    ax.legend(loc="best", fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=10)
    axh.hist(counts, bins=min(HIST_BINS, max(1, len(set(counts)))), color="#4c78a8",
             edgecolor="white", linewidth=0.3)
    axh.set_xlabel("instructions per step")
    axh.set_ylabel("steps")
    axh.set_title("histogram", fontsize=10)
    axh.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
