#!/usr/bin/env bash
# Two processes exchange DBC-encoded frames over a real vcan interface through the
# SocketCAN CanPort, while candump records the bus; then canmatrix decodes the candump
# log and it must hold exactly the values that were sent. Run it under tools/vcan:
#   tools/vcan -- tests/vcan/run_exchange.sh PEER_BIN WORKDIR [FRAMES] [IFACE]
set -uo pipefail
peer=$1 work=$2 frames=${3:-4000} iface=${4:-vcan0}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$work"
rm -f "$work/ready" "$work/sent.json" "$work/bus.log"

echo "run_exchange: bus $(ip -details -oneline link show "$iface" | grep -o 'vcan' | head -1 || echo '?') interface $iface on kernel $(uname -r)"
stdbuf -oL candump -L -r 33554432 "$iface" > "$work/bus.log" &
dump=$!
sleep 0.3  # candump must be bound before the first frame
"$peer" receive "$iface" "$frames" "$work/ready" &
rx=$!
for _ in $(seq 1 200); do [ -f "$work/ready" ] && break; sleep 0.05; done
[ -f "$work/ready" ] || { echo "run_exchange: receiver never became ready"; kill $rx $dump; exit 1; }
"$peer" send "$iface" "$frames" "$work/sent.json"
tx_rc=$?
wait $rx
rx_rc=$?
# candump may lag behind on a loaded host: wait (bounded) until it has written every frame.
for _ in $(seq 1 300); do
    [ "$(wc -l < "$work/bus.log")" -ge "$frames" ] && break
    sleep 0.1
done
kill $dump 2>/dev/null
wait $dump 2>/dev/null
echo "run_exchange: sender exit $tx_rc, receiver exit $rx_rc, candump recorded $(wc -l < "$work/bus.log") frames"
/usr/bin/python3 "$here/check_candump.py" --log "$work/bus.log" --sent "$work/sent.json" --frames "$frames"
check_rc=$?
[ $tx_rc -eq 0 ] && [ $rx_rc -eq 0 ] && [ $check_rc -eq 0 ]
