#!/usr/bin/env bash
# A mission over a real vcan (run under tools/vcan) with Python on the bus:
#   run_pyfleet_mission.sh BIN_DIR SCENARIO WORK UGV
# tools/pyfleet/watch_fleet.py listens the whole mission, and UGV's firmware node is replaced by
# tools/pyfleet/ugv_node.py (FLEET_REPLACE_UGV). Passes when the simulator lost no node (the
# Python node answered every tick in lockstep), the listener heard robustness frames of every
# formula of the monitor's report and rejected no frame, the Python-driven UGV ends within
# epsilon of its target (ugv_trace.csv), and the bus log decodes with no CRC error.
set -uo pipefail
bin=$1 scenario=$2 work=$3 ugv=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"

/usr/bin/python3 "$root/tools/pyfleet/watch_fleet.py" --iface vcan0 --summary "$work/watch.json" \
    --plot "$work/watch.png" --ready-file "$work/watch.ready" > "$work/watch.log" 2>&1 &
watcher=$!
for _ in $(seq 1 6000); do  # Python starts slowly under UML (about a minute)
    [ -e "$work/watch.ready" ] && break
    kill -0 "$watcher" 2>/dev/null || break
    sleep 0.1
done
[ -e "$work/watch.ready" ] || { echo "FAIL: the listener did not start"; cat "$work/watch.log"; exit 1; }

FLEET_REPLACE_UGV="$ugv:$root/tools/pyfleet/ugv_node.py" "$root/tools/mission_on_bus" "$bin" "$scenario" "$work/vcan"
rc=$?
for _ in $(seq 1 600); do kill -0 "$watcher" 2>/dev/null || break; sleep 0.1; done
kill "$watcher" 2>/dev/null
wait "$watcher"
watch_rc=$?
echo "--- listener (exit $watch_rc)"
cat "$work/watch.log"
echo "--- Python UGV node"
cat "$work/vcan/logs/ugv_$ugv.log"
[ $rc -eq 0 ] || { echo "FAIL: mission exit $rc (a node lost, or the run failed)"; exit 1; }
[ $watch_rc -eq 0 ] || { echo "FAIL: the listener exited $watch_rc"; exit 1; }
grep -q "^ugv_node.py: UGV $ugv listening" "$work/vcan/logs/ugv_$ugv.log" || { echo "FAIL: UGV $ugv was not the Python node"; exit 1; }
[ -s "$work/watch.png" ] || { echo "FAIL: no plot"; exit 1; }

/usr/bin/python3 - "$work" "$ugv" <<'PY' || exit 1
import csv, json, math, sys
work, ugv = sys.argv[1], sys.argv[2]
watch = json.load(open(work + "/watch.json"))
report = list(csv.DictReader(open(work + "/vcan/report.csv")))
formulas = [r["formula"] for r in report]
heard = watch["robustness"]
missing = [f for f in formulas if heard.get(f, {}).get("frames", 0) == 0]
print(f"listener: robustness frames of {len(formulas) - len(missing)} of {len(formulas)} formulas: "
      + ", ".join(f"{f} {heard.get(f, {}).get('frames', 0)}" for f in formulas))
ok = not missing and set(formulas) == set(watch["formulas_in_spec"])
print(f"listener: {len(watch['verdicts'])} verdicts heard, rejected frames {watch['rejected_frames'] or 0}, "
      f"{watch['lost_frames']} lost")
ok = ok and not watch["rejected_frames"] and len(watch["verdicts"]) == len(formulas)
last = {}
for r in csv.DictReader(open(work + "/vcan/ugv_trace.csv")):
    last[r["ugv"]] = r
r = last[ugv]
d = math.hypot(float(r["x_m"]) - float(r["target_x_m"]), float(r["y_m"]) - float(r["target_y_m"]))
print(f"Python UGV {ugv}: at t = {float(r['t_s']):.1f} s ({float(r['x_m']):.3f}, {float(r['y_m']):.3f}), "
      f"{d:.3f} m from its target ({float(r['target_x_m']):.3f}, {float(r['target_y_m']):.3f}), epsilon 0.15 m")
ok = ok and d <= 0.15
for row in report:
    print(f"report: {row['formula']} {row['verdict']} {row['robustness']}")
sys.exit(0 if ok else 1)
PY
crc_bad=$(/usr/bin/python3 "$root/tools/dbc/candump_decode.py" "$work/vcan/bus.log" | grep -c "CRC-BAD\| ?? " || true)
echo "bus log: $(wc -l < "$work/vcan/bus.log") frames decoded with canmatrix, $crc_bad bad"
[ "$crc_bad" -eq 0 ] || exit 1
echo "pyfleet: every formula's robustness heard from Python, UGV $ugv driven to its target by the Python node"
