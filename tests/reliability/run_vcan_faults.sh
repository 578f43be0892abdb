#!/usr/bin/env bash
# Faults on the vcan bus (inside User-Mode Linux where the kernel lacks vcan), two missions:
#   run_vcan_faults.sh BIN_DIR SCENARIO WORK
# SCENARIO is shortened (t_c 20 s, t_f 40 s); A runs with a 100 ms lockstep timeout, since each
# lost setpoint or SYNC costs the time master one timeout (about 300 of them: 250 ms made A
# 80 s of waiting); a fault-free tick of this fleet takes about 5 ms in the guest, an injected
# delay at most 2 ms, so 100 ms still tells lost from slow.
# A. Every process injects seeded loss, corruption, duplication, delay and reordering into what
#    it receives (tools/mission_on_bus --faults); UGV 1 is SIGKILLed 3 s in and restarted by its
#    supervisor (--restart); UGV 2 hangs (SIGSTOP) 6 s in and continues 2 s later. Checked: every
#    verdict known and the report has a row per formula; every vehicle node rejected for a bad CRC
#    exactly the corrupted frames it was served; UGV 1 and UGV 2 declared lost 3 ticks after their
#    last answer, UGV 1's restart back with its first answer in time, both back, no node lost at
#    the end; every node exited cleanly; the step records read without input problems.
# B. No faults, but 5 s of random frames flooding the bus: the traces and the report equal the
#    in-process run's byte for byte.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$1 scenario=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
/usr/bin/python3 - "$scenario" "$work/faults_scenario.json" "$work/flood_scenario.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.update(name="ci-faults", t_c_s=20, t_f_s=40)
s["description"] = "ci_small, shortened, for faults over vcan (tests/reliability/run_vcan_faults.sh)"
# B compares with the in-process run, so a slow answer must not count as missing: the default
# timeout. A loses frames on purpose and waits for each lost one: a short timeout.
json.dump(s, open(sys.argv[3], "w"), indent=1)
s["node_timeout_ms"] = 100
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
faults=loss=0.02,corrupt=0.01,duplicate=0.01,delay=0.02,delay_max_ms=2,reorder=0.01,seed=3
echo "== A: --faults $faults --kill ugv_1 --at-s 3 --restart --stop ugv_2:6:2"
"$root/tools/vcan" -- "$root/tools/mission_on_bus" "$bin" "$work/faults_scenario.json" "$work/run" vcan0 \
    --faults "$faults" --kill ugv_1 --at-s 3 --restart --stop ugv_2:6:2 > "$work/mission.log" 2>&1
rc=$?
cat "$work/mission.log"
# The step records read whole: lost SYNCs leave no gap, repeated ones no row (exit 3 = input problems).
"$root/tools/timing/timing_report" --records "$work/run/timing" --out "$work/timing_report" > "$work/timing.log" 2>&1
timing_rc=$?
tail -n 3 "$work/timing.log"
fail=0
/usr/bin/python3 - "$work/run" "$work/mission.log" "$rc" "$timing_rc" "$root" <<'PY' || fail=1
import csv, pathlib, re, subprocess, sys
out, log, rc = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]).read_text(), int(sys.argv[3])
ROOT = pathlib.Path(sys.argv[5])
bad = []
if int(sys.argv[4]) not in (0, 1):
    bad.append(f"timing report exit {sys.argv[4]} (its inputs have problems)")
# Nodes were declared lost, so the run is a degraded one (exit 4), with complete outputs.
if rc not in (0, 4):
    bad.append(f"mission exit {rc}")
rows = list(csv.DictReader(open(out / "report.csv")))
formulas = [r["formula"] for r in rows]
if len(rows) != 8 or len(set(formulas)) != 8:
    bad.append(f"report.csv: {len(rows)} rows for {len(set(formulas))} formulas, want 8")
print("verdicts:", ", ".join(f"{r['formula']} {r['verdict']}" for r in rows))
if any(r["verdict"] == "unknown" for r in rows):
    bad.append("a verdict is unknown: " + "; ".join(re.findall(r"verdicts unknown from .*", log)))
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
def events(node):
    lost = re.findall(rf"tick (\d+): {node} declared lost \((\d+) ticks", log)
    back = re.findall(rf"tick (\d+): {node} answers again \((\d+) ticks", log)
    return lost, back
# The kill: declared lost 3 ticks after the last answer; the restart answers in its first tick.
lost, back = events("ugv 1")
ugv1 = (out / "logs" / "ugv_1.log").read_text()
joins = [int(t) for t in re.findall(r"ugv 1: first SYNC at tick (\d+)", ugv1)]
if "restart 1" not in ugv1 or not joins:
    bad.append("ugv 1 was not restarted")
elif not lost or not back:
    bad.append("ugv 1's loss or rejoin not reported by the time master")
else:
    # Random loss can declare UGV 1 lost at other times too: the kill's events are the last
    # declaration before its restart first heard a SYNC and the first rejoin after it.
    first = joins[-1]
    before = [e for e in lost if int(e[0]) <= first]
    after = [int(t) for t, _ in back if int(t) >= first]
    if not before or not after:
        bad.append(f"ugv 1: no loss before its restart (tick {first}) or no rejoin after it: {lost} {back}")
        after = [first]
        before = [("?", "3")]
    if int(before[-1][1]) != 3:
        bad.append(f"ugv 1 declared lost after {before[-1][1]} silent ticks, want 3")
    rejoin = after[0]
    # The time master does not wait for a lost node, so a restarted process that starts slowly
    # answers its first SYNCs after their ticks ended (late); it rejoins with its first answer
    # in time: the first UGV_Setpoint_01 on the bus whose TickEcho is the tick of the SYNC before
    # it (from the recorder's bus log; an answer lost to the injected faults costs a tick more).
    decoded = subprocess.run(["/usr/bin/python3", str(ROOT / "tools" / "dbc" / "candump_decode.py"), str(out / "bus.log")],
                             stdout=subprocess.PIPE, text=True).stdout
    tick, in_time = -1, None
    for line in decoded.splitlines():
        m = re.search(r" SIM_Sync .*\bTick=(\d+)", line)
        if m:
            tick = int(m.group(1))
            continue
        m = re.search(r" UGV_Setpoint_01 .*\bTickEcho=(\d+)", line)
        if m and tick >= first and int(m.group(1)) == tick % 256:
            in_time = tick
            break
    print(f"ugv 1: declared lost at tick {before[-1][0]}, restarted process first heard tick {first}, "
          f"first answer in time at tick {in_time}, answered again at tick {rejoin}")
    if in_time is None:
        bad.append("ugv 1's restarted process never answered a SYNC in time")
    elif not 0 <= rejoin - in_time <= 3:
        bad.append(f"ugv 1 rejoined {rejoin - in_time} ticks after its first answer in time, want 0 (<= 3 with loss)")
# The hang: declared lost after 3 silent ticks, back once continued.
lost, back = events("ugv 2")
if "stopped ugv_2" not in log or "continued ugv_2" not in log:
    bad.append("ugv 2 was not stopped and continued")
elif not lost or not back or int(lost[0][1]) != 3:
    bad.append(f"ugv 2: declared lost {lost}, back {back}")
else:
    print(f"ugv 2: declared lost at tick {lost[0][0]}, answered again at tick {back[-1][0]}")
end = re.findall(r"fleet_sim: t = .*?(\d+) nodes lost", log)
if not end or end[-1] != "0":
    bad.append(f"nodes lost at the end: {end[-1] if end else '?'}")
if "node exits ok" not in log:
    bad.append("not every node exited cleanly: " + (re.findall(r"node exits .*", log) or ["?"])[0])
for b in bad:
    print("FAIL:", b)
print("run_vcan_faults A:", "ok" if not bad else f"{len(bad)} failure(s)")
sys.exit(1 if bad else 0)
PY

# The flood starts with the mission: without faults its 402 lockstep ticks take about 2 s, so a
# flood that waited 3 s found the mission over.
echo "== B: no faults, --flood 0:5"
"$root/tools/vcan" -- "$root/tools/mission_on_bus" "$bin" "$work/flood_scenario.json" "$work/flood" vcan0 \
    --flood 0:5 > "$work/flood.log" 2>&1
rc=$?
tail -n 4 "$work/flood.log"
"$bin/fleet_mission_inproc" --scenario "$work/flood_scenario.json" --out "$work/inproc" > /dev/null || fail=1
grep -q "flooding vcan0" "$work/flood.log" || { echo "FAIL: B: the flood did not run"; fail=1; }
[ $rc -eq 0 ] || { echo "FAIL: B: mission exit $rc"; fail=1; }
for f in uav_trace.csv ugv_trace.csv robustness.csv report.csv; do
    if cmp -s "$work/flood/$f" "$work/inproc/$f"; then
        echo "B: $f identical to the in-process run under the flood"
    else
        echo "FAIL: B: $f differs from the in-process run"
        fail=1
    fi
done
rejected=$(grep -ho "[0-9]* rejected frames" "$work/flood/logs"/u[ag]v_*.log | awk '{s += $1} END {print s + 0}')
echo "B: the vehicle nodes rejected $rejected flood frames"
[ "$rejected" -gt 0 ] || { echo "FAIL: B: no flood frame reached a node"; fail=1; }
echo "run_vcan_faults: $([ $fail -eq 0 ] && echo ok || echo FAILED)"
exit $fail
