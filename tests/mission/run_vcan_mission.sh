#!/usr/bin/env bash
# The multi-process mission over a real vcan (run under tools/vcan), checked:
#   run_vcan_mission.sh determinism BIN_DIR SCENARIO WORK
#       the small scenario over vcan (one process per node) and in one process over the
#       loopback bus give byte-identical traces, robustness and report; the monitor finds
#       phi1..phi4 satisfied; every UGV reaches its target; the candump log decodes with
#       canmatrix with no CRC error; every node's step-timing records are well formed and
#       the timing report finds no failure (exit 0: lockstep steps are judged on CPU time,
#       or not at all on a clock that counts scheduler ticks, as User-Mode Linux's does).
#   run_vcan_mission.sh node-killed BIN_DIR SCENARIO WORK
#       UAV node 1 dies at tick 100: the simulator counts its missing frames, declares it
#       lost, stops its vehicle; the monitor reports the verdicts as unknown; the run
#       still ends and writes every output.
set -uo pipefail
mode=$1 bin=$2 scenario=$3 work=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"

case "$mode" in
determinism)
    "$root/tools/mission_on_bus" "$bin" "$scenario" "$work/vcan" || exit 1
    "$bin/fleet_mission_inproc" --scenario "$scenario" --out "$work/inproc" || exit 1
    for f in uav_trace.csv ugv_trace.csv robustness.csv report.csv; do
        if ! cmp "$work/vcan/$f" "$work/inproc/$f"; then
            echo "FAIL: $f differs between vcan and loopback"
            exit 1
        fi
        echo "determinism: $f identical over vcan and loopback ($(wc -l < "$work/vcan/$f") lines)"
    done
    /usr/bin/python3 - "$work/vcan" <<'PY' || exit 1
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/ugv_trace.csv")))
last = {}
for r in rows:
    last[r["ugv"]] = r
bad = [u for u, r in last.items()
       if not r["target_x_m"] or math.hypot(float(r["x_m"]) - float(r["target_x_m"]),
                                            float(r["y_m"]) - float(r["target_y_m"])) > 0.15]
print(f"mission: {len(last) - len(bad)} of {len(last)} UGVs within epsilon of their targets at t_f")
sys.exit(1 if bad else 0)
PY
    for phi in phi1 phi2 phi3 phi4; do
        grep -q "^$phi,.*,satisfied," "$work/vcan/report.csv" || { echo "FAIL: $phi not satisfied"; cat "$work/vcan/report.csv"; exit 1; }
    done
    echo "monitor: phi1..phi4 satisfied"
    crc_bad=$(/usr/bin/python3 "$root/tools/dbc/candump_decode.py" "$work/vcan/bus.log" | grep -c "CRC-BAD\| ?? " || true)
    echo "bus log: $(wc -l < "$work/vcan/bus.log") frames decoded with canmatrix, $crc_bad bad"
    [ "$crc_bad" -eq 0 ] || exit 1
    # Wall-clock step times under UML (42 sockets, 2 cores) say nothing about the code, and are
    # not judged in lockstep: a clean run's records are complete, well formed and pass (exit 0).
    "$root/tools/timing/timing_report" --records "$work/vcan/timing" --out "$work/timing_report" > "$work/timing.out"
    rc=$?
    [ $rc -eq 0 ] || { echo "FAIL: timing report exit $rc"; cat "$work/timing.out"; sed -n '1,60p' "$work/timing_report/report.md"; exit 1; }
    echo "timing: $(ls "$work/vcan/timing" | wc -l) record files, well formed: $(head -3 "$work/timing_report/report.md" | tail -1)"
    ;;
node-killed)
    # Dies at the SYNC of tick 100 (10 s in), in coverage (ci_small's 600 ticks), where phi2 needs
    # the UAV's centroids: a mission time, not a wall time (a kill 1 s after the start landed
    # after phi2 was decided once the lockstep ran at under 1.7 ms a tick).
    "$root/tools/mission_on_bus" "$bin" "$scenario" "$work/vcan" vcan0 --kill-uav 1 --at-tick 100 > "$work/sim.out" 2>&1
    rc=$?
    cat "$work/sim.out"
    [ $rc -eq 4 ] || { echo "FAIL: the run did not end as degraded (exit 4), got $rc"; exit 1; }
    grep -q "1 nodes lost" "$work/sim.out" || { echo "FAIL: the lost node was not reported"; exit 1; }
    grep -q "^phi2,.*,unknown," "$work/vcan/report.csv" || { echo "FAIL: phi2 not reported unknown"; cat "$work/vcan/report.csv"; exit 1; }
    for f in uav_trace.csv ugv_trace.csv robustness.csv report.csv bus.log scenario.json; do
        [ -s "$work/vcan/$f" ] || { echo "FAIL: $f missing"; exit 1; }
    done
    echo "node-killed: detected, run ended, every output written"
    ;;
*) echo "usage: run_vcan_mission.sh determinism|node-killed BIN_DIR SCENARIO WORK"; exit 2 ;;
esac
