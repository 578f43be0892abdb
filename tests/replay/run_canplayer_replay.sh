#!/usr/bin/env bash
# Offline monitoring against the live monitor over a real vcan (run under tools/vcan):
#   run_canplayer_replay.sh BIN_DIR SCENARIO WORK
# 1. records the scenario in one process (WORK/recorded/bus.log, candump -L);
# 2. offline: fleet_monitor --replay of that log -> WORK/offline;
# 3. live: can-utils' canplayer plays the log without its MON_* frames into vcan0 (at the
#    log's pace sped up SPEEDUP times: 10 by default, 10 ms per tick of the 100 ms scenario),
#    a live fleet_monitor evaluates the bus and candump -L records it; the
#    live monitor's frames in that recording become rows (fleet_monitor --replay --transcribe)
#    -> WORK/live;
# and checks that report.csv and robustness.csv are identical in offline, live and the
# recorded run.
set -uo pipefail
bin=$1 scenario=$2 work=$3
iface=vcan0
# The frames keep their order and their spacing relative to each other: only the log's clock
# runs faster. A monitor that falls behind overflows its socket and the rows differ (a fail).
speedup=${SPEEDUP:-10}
rm -rf "$work"
mkdir -p "$work"

"$bin/fleet_mission_inproc" --scenario "$scenario" --out "$work/recorded" > "$work/recorded.out" 2>&1 ||
    { cat "$work/recorded.out"; echo "FAIL: recording the mission"; exit 1; }
"$bin/fleet_monitor" --replay "$work/recorded/bus.log" --scenario "$scenario" --out "$work/offline" ||
    { echo "FAIL: offline replay"; exit 1; }

# The recorded monitor's own frames stay out: the live monitor answers in their place.
/usr/bin/python3 - "$work/recorded/bus.log" "$work/inputs.log" "$speedup" <<'PY' || exit 1
import sys
speedup = float(sys.argv[3])
monitor = set(range(0x240, 0x254)) | set(range(0x260, 0x274)) | set(range(0x310, 0x31C)) | {0x320} \
    | set(range(0x330, 0x33C)) | {0x440}
kept = dropped = 0
with open(sys.argv[1]) as src, open(sys.argv[2], "w") as dst:
    for line in src:
        if int(line.split()[2].split("#")[0], 16) in monitor:
            dropped += 1
        else:
            stamp, rest = line.split(" ", 1)
            dst.write(f"({float(stamp.strip('()')) / speedup:.6f}) {rest}")
            kept += 1
print(f"canplayer input: {kept} frames, {dropped} recorded monitor frames left out, "
      f"timestamps / {speedup:g}")
PY

pids=()
stop_all() { [ ${#pids[@]} -gt 0 ] && kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null; }
trap 'stop_all; exit 130' INT TERM
# candump stops by itself once it has the recorded run's number of frames (the live monitor
# answers with as many as the recorded one did); fully buffered, it keeps up inside the guest.
expected=$(grep -c '^(' "$work/recorded/bus.log")
candump -L -r 33554432 -n "$expected" "$iface" > "$work/live_bus.log" &
recorder=$!
pids+=($recorder)
"$bin/fleet_monitor" --scenario "$scenario" --iface "$iface" --ready-file "$work/monitor.ready" > "$work/monitor.log" 2>&1 &
monitor=$!
for _ in $(seq 1 600); do [ -e "$work/monitor.ready" ] && break; sleep 0.05; done
[ -e "$work/monitor.ready" ] || { cat "$work/monitor.log"; stop_all; echo "FAIL: the monitor did not come up"; exit 1; }
sleep 0.3
start=$(date +%s)
canplayer -I "$work/inputs.log" || { stop_all; echo "FAIL: canplayer"; exit 1; }
echo "canplayer: $(wc -l < "$work/inputs.log") frames played in $(( $(date +%s) - start )) s"
for _ in $(seq 1 200); do kill -0 "$monitor" 2>/dev/null || break; sleep 0.05; done
wait "$monitor"
monitor_rc=$?
cat "$work/monitor.log"
for _ in $(seq 1 600); do kill -0 "$recorder" 2>/dev/null || break; sleep 0.1; done
kill -0 "$recorder" 2>/dev/null && echo "candump: fewer than $expected frames after 60 s; stopped"
stop_all
[ $monitor_rc -eq 0 ] || { echo "FAIL: the live monitor exited $monitor_rc"; exit 1; }

"$bin/fleet_monitor" --replay "$work/live_bus.log" --transcribe --scenario "$scenario" --out "$work/live" ||
    { echo "FAIL: transcribing the live monitor's frames"; exit 1; }
for f in report.csv robustness.csv; do
    for other in live recorded; do
        if ! cmp "$work/offline/$f" "$work/$other/$f"; then
            echo "FAIL: $f of the offline replay differs from the $other one"
            diff "$work/offline/$f" "$work/$other/$f" | head -20
            exit 1
        fi
    done
    echo "canplayer replay: $f identical offline, live over $iface and in the recorded run ($(wc -l < "$work/offline/$f") lines)"
done
