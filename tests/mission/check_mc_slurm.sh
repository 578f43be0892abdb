#!/usr/bin/env bash
# tools/cluster/mc_slurm against a real single-node Slurm that this test starts and stops:
#   check_mc_slurm.sh FLEET_MONTE_CARLO SCENARIO OUT_DIR
# munged, slurmctld and slurmd run from OUT_DIR/cluster (own munge key, free TCP ports, state
# and logs there; nothing under /etc is used or changed). Checks: sbatch --test-only accepts the
# job array; the array of 4 shards and the merge job after it give the files of one run of all
# the seeds byte for byte (--reproducible); a failing shard cancels the merge (exit 1, no
# tables). Exit 77 (skipped, reason printed) without root or the Debian packages slurm-wlm and
# munge, or if the daemons do not come up.
set -uo pipefail
bin=$1 scenario=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
recipe=$here/../../tools/cluster/mc_slurm
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root: slurmd runs jobs as their submitter"
for c in munged slurmctld slurmd sbatch sinfo; do
    command -v "$c" > /dev/null || skip "$c missing (Debian: slurm-wlm munge; tools/bootstrap installs them)"
done
rm -rf "$out" && mkdir -p "$out/cluster"/{munge,state,spool}
c=$(cd "$out/cluster" && pwd)
chmod 700 "$c/munge"
pids=()
cleanup() {  # the three daemons this test started, by their pid files; waits until they are gone
    for p in "$c/slurmd.pid" "$c/slurmctld.pid" "$c/munge/pid"; do
        [ -s "$p" ] && pids+=("$(cat "$p")")
    done
    [ ${#pids[@]} -gt 0 ] || return 0
    kill "${pids[@]}" 2> /dev/null
    for _ in $(seq 1 30); do
        kill -0 "${pids[@]}" 2> /dev/null || return 0
        sleep 0.5
    done
}
trap cleanup EXIT
head -c 1024 /dev/urandom > "$c/munge/key" && chmod 600 "$c/munge/key"  # this test's own key
munged -f --socket="$c/munge/sock" --key-file="$c/munge/key" --log-file="$c/munge/log" \
    --pid-file="$c/munge/pid" --seed-file="$c/munge/seed" || skip "munged does not start: $(tail -1 "$c/munge/log")"
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
cat > "$c/slurm.conf" << CONF
ClusterName=fleetmctest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$c/munge/sock
CredType=cred/munge
StateSaveLocation=$c/state
SlurmdSpoolDir=$c/spool
SlurmctldPidFile=$c/slurmctld.pid
SlurmdPidFile=$c/slurmd.pid
SlurmctldLogFile=$c/slurmctld.log
SlurmdLogFile=$c/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=mc Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$c/slurm.conf
slurmctld -i || skip "slurmctld does not start: $(tail -3 "$c/slurmctld.log")"
slurmd -N "$node" || skip "slurmd does not start: $(tail -3 "$c/slurmd.log")"
for _ in $(seq 1 60); do
    sinfo -h -o %T 2> /dev/null | grep -q idle && break
    sleep 1
done
sinfo -h -o %T | grep -q idle || skip "the node never became idle: $(sinfo 2>&1; tail -3 "$c/slurmd.log")"
echo "ok   single-node Slurm up: $(sinfo -h -o '%P %D %T %C')"

opts=(--runs 6 --table2-runs 3 --default "$scenario" --dense "$scenario" --reproducible --progress 0)
files=(table1.md table1.csv table2.md table2.csv runs.csv partial.csv)
"$bin" --out "$out/single" "${opts[@]}" --jobs 2 > /dev/null || fail "single run exited $?"

"$recipe" --bin "$bin" --out "$out/test_only" --shards 4 --test-only -- "${opts[@]}" > "$out/test_only.log" 2>&1 ||
    { cat "$out/test_only.log"; fail "sbatch --test-only refused the array"; }
grep -q "to start at" "$out/test_only.log" || { cat "$out/test_only.log"; fail "sbatch --test-only: no start time"; }
echo "ok   sbatch --test-only: $(grep -m1 'to start at' "$out/test_only.log")"

"$recipe" --bin "$bin" --out "$out/slurm" --shards 4 --wait -- "${opts[@]}" > "$out/slurm.log" 2>&1 ||
    { cat "$out/slurm.log" "$out"/slurm/logs/*; fail "mc_slurm --wait exited $?"; }
for f in "${files[@]}"; do cmp "$out/single/$f" "$out/slurm/$f" || fail "mc_slurm: $f differs"; done
echo "ok   Slurm array of 4 shards + merge job: ${files[*]} equal one run's"

"$recipe" --bin "$bin" --out "$out/failing" --shards 2 --wait -- --runs 2 --default "$out/nonexistent.json" \
    > "$out/failing.log" 2>&1
rc=$?
[ "$rc" -eq 1 ] || { cat "$out/failing.log"; fail "failing shards: exit $rc, want 1"; }
grep -q "not COMPLETED" "$out/failing.log" || { cat "$out/failing.log"; fail "failing shards: no message"; }
[ ! -e "$out/failing/table1.md" ] || fail "failing shards: tables written"
echo "ok   a failing shard: merge job cancelled, exit 1, nothing merged"
echo "PASS"
