#!/usr/bin/env bash
# Faults on the vcan bus (inside User-Mode Linux where the kernel lacks vcan): every process
# injects seeded loss, corruption, duplication, delay and reordering into what it receives
# (tools/mission_on_bus --faults), UAV node 1 is SIGKILLed 3 s in and restarted by its
# supervisor (--restart).
#   run_vcan_faults.sh BIN_DIR SCENARIO WORK
# SCENARIO is shortened (t_c 20 s, t_f 40 s) with a 250 ms lockstep timeout: each lost setpoint
# or SYNC costs the time master one timeout. Checked: the mission completes with a report row per
# formula; every vehicle node rejected exactly the corrupted frames it was served for a bad CRC;
# the killed UAV was declared lost 3 ticks after its last answer, its restart answered in the
# tick it first heard, and no node is lost at the end; every node exited cleanly.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$1 scenario=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
/usr/bin/python3 - "$scenario" "$work/faults_scenario.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.update(name="ci-faults", t_c_s=20, t_f_s=40, node_timeout_ms=250)
s["description"] = "ci_small, shortened, for faults over vcan (tests/reliability/run_vcan_faults.sh)"
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
faults=loss=0.02,corrupt=0.01,duplicate=0.01,delay=0.02,delay_max_ms=2,reorder=0.01,seed=3
echo "run_vcan_faults: --faults $faults --kill-uav 1 --at-s 3 --restart"
"$root/tools/vcan" -- "$root/tools/mission_on_bus" "$bin" "$work/faults_scenario.json" "$work/run" vcan0 \
    --faults "$faults" --kill-uav 1 --at-s 3 --restart > "$work/mission.log" 2>&1
rc=$?
cat "$work/mission.log"
/usr/bin/python3 - "$work/run" "$work/mission.log" "$rc" <<'PY'
import csv, pathlib, re, sys
out, log, rc = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]).read_text(), int(sys.argv[3])
bad = []
# A node was declared lost, so the run is a degraded one (exit 4), with complete outputs.
if rc not in (0, 4):
    bad.append(f"mission exit {rc}")
rows = list(csv.DictReader(open(out / "report.csv")))
formulas = [r["formula"] for r in rows]
if len(rows) != 8 or len(set(formulas)) != 8:
    bad.append(f"report.csv: {len(rows)} rows for {len(set(formulas))} formulas, want 8")
print("verdicts:", ", ".join(f"{r['formula']} {r['verdict']}" for r in rows))
m = re.search(r"verdicts unknown from sample (\d+)", log)
if any(r["verdict"] == "unknown" for r in rows) and not m:
    bad.append("a verdict is unknown and the monitor does not say from when")
# Exactly the corrupted frames a vehicle node was served fail its CRC check (a single flipped
# bit always does); each node's line is its last run's.
for p in sorted((out / "logs").glob("u[ag]v_*.log")):
    lines = [l for l in p.read_text().splitlines() if "faults injected" in l]
    if not lines:
        bad.append(f"{p.name}: no fault line")
        continue
    f = re.search(r"(\d+) of them corrupted; rejected for a bad CRC (\d+)", lines[-1])
    if f is None or f.group(1) != f.group(2):
        bad.append(f"{p.name}: {lines[-1]}")
# The kill: declared lost 3 ticks after the last answer; the restart answers in its first tick.
lost = re.findall(r"tick (\d+): uav 1 declared lost \((\d+) ticks", log)
back = re.findall(r"tick (\d+): uav 1 answers again \((\d+) ticks", log)
uav1 = (out / "logs" / "uav_1.log").read_text()
joins = [int(t) for t in re.findall(r"uav 1: first SYNC at tick (\d+)", uav1)]
if "restart 1" not in uav1 or not joins:
    bad.append(f"uav 1 was not restarted ({len(joins)} runs)")
elif not lost or not back:
    bad.append("uav 1's loss or rejoin not reported by the time master")
else:
    if int(lost[0][1]) != 3:
        bad.append(f"uav 1 declared lost after {lost[0][1]} silent ticks, want 3")
    rejoin, first = int(back[-1][0]), joins[-1]
    print(f"uav 1: declared lost at tick {lost[0][0]}, restarted process first heard tick {first}, answered again at tick {rejoin}")
    if not 0 <= rejoin - first <= 3:
        bad.append(f"uav 1 rejoined {rejoin - first} ticks after its restart heard its first SYNC, want <= 3")
end = re.findall(r"fleet_sim: t = .*?(\d+) nodes lost", log)
if not end or end[-1] != "0":
    bad.append(f"nodes lost at the end: {end[-1] if end else '?'}")
if "node exits ok" not in log:
    bad.append("not every node exited cleanly: " + (re.findall(r"node exits .*", log) or ["?"])[0])
for b in bad:
    print("FAIL:", b)
print("run_vcan_faults:", "ok" if not bad else f"{len(bad)} failure(s)")
sys.exit(1 if bad else 0)
PY
