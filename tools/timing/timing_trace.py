"""One run's steps as a Chrome / Perfetto trace (Trace Event Format, JSON object form).

Every valid row becomes a complete event ("ph": "X") with ts and dur in microseconds; a process
(pid) per role and a thread (tid) per node, named by metadata events ("ph": "M"). ts counts from
the earliest start in the trace (t0_monotonic_ns in otherData), which keeps the nodes of one
host aligned, since they all stamp CLOCK_MONOTONIC. Opens in ui.perfetto.dev or chrome://tracing.
"""
import json


def _us(ns):
    return round(ns / 1e3, 3)


def build_trace(files, role_order):
    """The trace dict for the valid rows of the timing RecordFiles in files."""
    files = [f for f in files if f.usable and f.rows]
    pids = {role: i + 1 for i, role in enumerate(r for r in role_order
                                                   if any(f.role == r for f in files))}
    t0 = min((f.rows[0].start_ns for f in files), default=0)
    events = []
    for role, pid in pids.items():
        events.append({"name": "process_name", "ph": "M", "pid": pid, "tid": 0,
                       "args": {"name": role}})
        events.append({"name": "process_sort_index", "ph": "M", "pid": pid, "tid": 0,
                       "args": {"sort_index": pid}})
    taken = {}
    for f in files:
        pid = pids[f.role]
        # A node recorded in two files (two runs given together) gets a thread of its own.
        tid = f.node
        while (pid, tid) in taken:
            tid += 1_000_000
        taken[(pid, tid)] = f
        name = f"node {f.node}" if tid == f.node else f"node {f.node} ({f.display})"
        events.append({"name": "thread_name", "ph": "M", "pid": pid, "tid": tid,
                       "args": {"name": name}})
        events.append({"name": "thread_sort_index", "ph": "M", "pid": pid, "tid": tid,
                       "args": {"sort_index": f.node}})
        for r in f.rows:
            event = {"name": f"{f.role} step", "cat": f.role, "ph": "X",
                     "ts": _us(r.start_ns - t0), "dur": _us(r.wall_ns), "pid": pid, "tid": tid,
                     "args": {"step": r.step, "deadline_ts_us": _us(r.deadline_ns - t0),
                              "overrun": r.overrun, "deadline_miss": int(r.missed)}}
            if r.cpu_ns is not None:  # the bar is wall time; the CPU time it held is an argument
                event["args"]["cpu_us"] = _us(r.cpu_ns)
            if r.missed:
                event["cname"] = "terrible"
            events.append(event)
    return {"traceEvents": events, "displayTimeUnit": "ms",
            "otherData": {"t0_monotonic_ns": t0, "files": [f.display for f in files]}}


def write_trace(path, files, role_order):
    trace = build_trace(files, role_order)
    with open(path, "w") as out:
        json.dump(trace, out, separators=(",", ":"))
    return sum(1 for e in trace["traceEvents"] if e["ph"] == "X")
