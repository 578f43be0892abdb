#!/usr/bin/env bash
# Ctrl-C at a random moment of a vcan run, N times (tools/vcan forwards it into the guest):
#   run_sigint.sh BIN_DIR SCENARIO WORK N SEED
# Each time every output must be complete: CSVs end with a whole line, report.csv has a row per
# formula (verdict "unknown" when stopped), every node log holds its exit summary (the bus
# recorder's its frame count), every node's timing file and bus.log end with a whole line, and
# the run stops within 30 s of the signal.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$1 scenario=$2 work=$3 runs=$4 seed=$5
RANDOM=$seed
fail=0
for ((k = 1; k <= runs; k++)); do
    out=$work/run$k
    rm -rf "$out"
    mkdir -p "$out"
    delay=$((RANDOM % 12))  # seconds into the run: ci_small's coverage or planning phase under UML
    # SIGINT reset to its default: a background job of a script would otherwise ignore it.
    /usr/bin/python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.setsid(); os.execvp(sys.argv[1], sys.argv[1:])' \
        "$root/tools/vcan" -- "$root/tools/mission_on_bus" "$bin" "$scenario" "$out/mission" > "$out/log" 2>&1 &
    pid=$!
    # The moment counts from the simulator's start (its first trace), after the nodes came up.
    for _ in $(seq 1 600); do [ -e "$out/mission/uav_trace.csv" ] || ! kill -0 "$pid" 2>/dev/null && break; sleep 0.1; done
    sleep "$delay"
    kill -INT "$pid" 2>/dev/null
    t0=$(date +%s)
    while kill -0 "$pid" 2>/dev/null && (($(date +%s) - t0 < 60)); do sleep 0.2; done
    waited=$(($(date +%s) - t0))
    kill -0 "$pid" 2>/dev/null && { echo "run $k: still running 60 s after SIGINT"; kill -KILL "$pid"; fail=1; continue; }
    wait "$pid"
    rc=$?
    /usr/bin/python3 - "$out/mission" "$k" "$delay" "$waited" "$rc" <<'PY' || fail=1
import pathlib, sys
out, k, delay, waited, rc = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
bad = []
def whole(p):
    b = p.read_bytes()
    return len(b) > 0 and b.endswith(b"\n")
for name in ["bus.log", "uav_trace.csv", "ugv_trace.csv", "robustness.csv", "report.csv", "target_corrections.csv"]:
    if not whole(out / name):
        bad.append(f"{name} empty or cut mid-line")
rows = (out / "report.csv").read_text().splitlines()[1:] if (out / "report.csv").exists() else []
if len(rows) < 4:
    bad.append(f"report.csv has {len(rows)} formula rows")
recorder = out / "logs" / "bus_record.log"  # the bus recorder's own log, when it recorded the bus
if recorder.exists() and "frames recorded" not in recorder.read_text():
    bad.append("bus_record.log has no exit summary")
logs = sorted(p for p in (out / "logs").glob("*.log") if p != recorder)
if len(logs) < 3:
    bad.append(f"only {len(logs)} node logs")
for log in logs:
    text = log.read_text() if log.exists() else ""
    if not text.strip() or ("steps" not in text and "samples" not in text):
        bad.append(f"{log.name} has no exit summary")
timing = sorted((out / "timing").glob("*.csv"))
if len(timing) != len(logs):
    bad.append(f"{len(timing)} timing files for {len(logs)} nodes")
for t in timing:
    if not whole(t):
        bad.append(f"timing/{t.name} empty or cut mid-line")
if waited > 30:
    bad.append(f"stopped {waited} s after the signal")
print(f"run {k}: SIGINT at {delay} s, stopped after {waited} s, exit {rc}"
      f"{' (the mission had ended)' if rc == '0' else ''}, {len(logs)} node logs, "
      f"{len(rows)} report rows: " + ("ok" if not bad else "FAIL: " + "; ".join(bad)))
sys.exit(1 if bad else 0)
PY
done
exit $fail
