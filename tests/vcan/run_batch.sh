#!/usr/bin/env bash
# The batched port in lockstep over a real vcan (run it under tools/vcan):
#   tools/vcan -- tests/vcan/run_batch.sh BATCH_PEER_BIN WORKDIR [TICKS] [IFACE]
set -uo pipefail
peer=$1 work=$2 ticks=${3:-300} iface=${4:-vcan0}
mkdir -p "$work"
rm -f "$work/ready"
"$peer" follower "$iface" "$ticks" "$work/ready" &
follower=$!
"$peer" master "$iface" "$ticks" "$work/ready"
master_rc=$?
wait $follower
follower_rc=$?
echo "run_batch: master exit $master_rc, follower exit $follower_rc"
[ $master_rc -eq 0 ] && [ $follower_rc -eq 0 ]
