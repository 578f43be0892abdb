"""Statistics of the valid rows of the record files: per node (one file) and per role.

Percentiles are nearest-rank: of N values sorted ascending, the p-th percentile is the value at
1-based rank ceil(p * N / 100) (at least 1), so it is always one of the measured values; the
median is the 50th percentile, the lower middle value when N is even. Ranks are computed in
integers (p in tenths of a per cent) so p99.9 of 1000 values is exactly rank 999.
"""
from dataclasses import dataclass, field
from fractions import Fraction

PERCENTILE_METHOD = ("nearest-rank: the p-th percentile of N sorted values is the value at rank "
                     "⌈p·N/100⌉ (1-based, at least 1), always a measured value; the median is "
                     "the 50th percentile (the lower middle value for even N)")

# (name, per mille) of the percentiles reported for every quantity.
PERCENTILES = (("median", 500), ("p99", 990), ("p99_9", 999))


def nearest_rank(sorted_values, per_mille):
    """The per_mille/10-th percentile of an ascending list by the nearest-rank method."""
    n = len(sorted_values)
    rank = max(1, -(-per_mille * n // 1000))
    return sorted_values[rank - 1]


@dataclass
class Summary:
    count: int
    min: int
    median: int
    p99: int
    p99_9: int
    max: int
    mean: float

    def as_dict(self):
        return dict(self.__dict__)


def summarize(values):
    """Summary of a list of numbers; None for an empty list (nothing to divide by)."""
    if not values:
        return None
    ordered = sorted(values)
    ranks = {name: nearest_rank(ordered, pm) for name, pm in PERCENTILES}
    return Summary(len(ordered), ordered[0], ranks["median"], ranks["p99"], ranks["p99_9"],
                   ordered[-1], sum(ordered) / len(ordered))


@dataclass
class HostStats:
    """Host step timing of a set of record files (one node, or every node of a role)."""
    files: list
    steps: int
    excluded_rows: int
    duration_ns: Summary = None          # the judged duration: CPU time (lockstep) or end - start
    wall_ns: Summary = None              # end - start, every row
    cpu_ns: Summary = None               # cpu_end - cpu_start, rows that carry it (v2)
    abs_jitter_ns: Summary = None        # |start - ideal start|
    jitter_min_ns: int = None            # signed: negative = early
    jitter_max_ns: int = None
    misses: int = 0                      # recomputed: CPU time > period, or end_ns > deadline_ns
    unconfirmed: list = field(default_factory=list)   # (display, line, step, cpu_ns): over the
    #                                      period on a tick CPU clock, not judged
    overrun_flags: int = 0               # the recorder's overrun column
    disagreements: list = field(default_factory=list)   # (display, line, overrun, recomputed)
    mean_utilisation: float = None       # mean over steps of duration / period
    worst_utilisation: float = None      # max over steps of duration / period
    worst_step: tuple = None             # (display, line, step, duration_ns, period_ns, judged)
    periods_ns: tuple = ()
    judged: tuple = ()                   # the clocks the files are judged on: "cpu", "wall"

    @property
    def over_budget(self):
        """Some step took longer than its period."""
        return self.worst_utilisation is not None and self.worst_utilisation > 1


def jitters_ns(rec):
    """Start-time jitter of each valid row: start - (start_ref + (step - step_ref) * period),
    the reference being the first valid row (step 0 when it is valid)."""
    if not rec.rows:
        return []
    ref = rec.rows[0]
    return [r.start_ns - (ref.start_ns + (r.step - ref.step) * rec.period_ns) for r in rec.rows]


def host_stats(files):
    """HostStats over every valid row of the given timing RecordFiles."""
    stats = HostStats(files=list(files), steps=sum(len(f.rows) for f in files),
                      excluded_rows=sum(f.excluded_rows for f in files),
                      periods_ns=tuple(sorted({f.period_ns for f in files if f.usable})),
                      judged=tuple(sorted({f.judged for f in files if f.usable})))
    durations, jitters, worst = [], [], None
    utilisation_sum = Fraction(0)
    for f in files:
        durations += [r.duration_ns for r in f.rows]
        jitters += jitters_ns(f)
        for r in f.rows:
            stats.misses += r.missed
            stats.overrun_flags += r.overrun
            if bool(r.overrun) != r.over_period:
                stats.disagreements.append((f.display, r.line, r.overrun, int(r.over_period)))
            if r.over_period and not r.missed:
                stats.unconfirmed.append((f.display, r.line, r.step, r.duration_ns))
            u = Fraction(r.duration_ns, f.period_ns)
            utilisation_sum += u
            if f.judged != "none" and (worst is None or u > worst[0]):
                worst = (u, (f.display, r.line, r.step, r.duration_ns, f.period_ns, f.judged))
    if not durations:
        return stats
    stats.duration_ns = summarize(durations)
    stats.wall_ns = summarize([r.wall_ns for f in files for r in f.rows])
    stats.cpu_ns = summarize([r.cpu_ns for f in files for r in f.rows if r.cpu_ns is not None])
    stats.abs_jitter_ns = summarize([abs(j) for j in jitters])
    stats.jitter_min_ns, stats.jitter_max_ns = min(jitters), max(jitters)
    stats.mean_utilisation = float(utilisation_sum / stats.steps)
    if worst is not None:   # none when no file is judged
        stats.worst_utilisation = float(worst[0])
        stats.worst_step = worst[1]
    return stats


@dataclass
class IcountStats:
    """Target instruction counts of a role and the time they would take at cpu_hz."""
    files: list
    cpu_hz: float
    steps: int
    excluded_rows: int
    instructions: Summary = None
    periods_ns: tuple = ()
    worst_utilisation: float = None      # max over steps of (instructions / cpu_hz) / period
    mean_utilisation: float = None

    def estimate_s(self, instructions):
        """Estimated target time of a step: one instruction per cycle, no wait states."""
        return instructions / self.cpu_hz

    @property
    def over_budget(self):
        return self.worst_utilisation is not None and self.worst_utilisation > 1


def icount_stats(files, cpu_hz):
    stats = IcountStats(files=list(files), cpu_hz=cpu_hz, steps=sum(len(f.rows) for f in files),
                        excluded_rows=sum(f.excluded_rows for f in files),
                        periods_ns=tuple(sorted({f.period_ns for f in files if f.usable})))
    counts = [r.instructions for f in files for r in f.rows]
    if not counts:
        return stats
    stats.instructions = summarize(counts)
    # utilisation = instructions / (cpu_hz * period_s), exact in fractions before the rounding.
    hz = Fraction(cpu_hz)
    ratios = [Fraction(r.instructions * 10**9) / (hz * f.period_ns) for f in files for r in f.rows]
    stats.worst_utilisation = float(max(ratios))
    stats.mean_utilisation = float(sum(ratios) / len(ratios))
    return stats
