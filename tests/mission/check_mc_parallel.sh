#!/usr/bin/env bash
# tools/cluster/mc_parallel (GNU parallel) on this machine, 4 shards 2 at a time:
#   check_mc_parallel.sh FLEET_MONTE_CARLO SCENARIO OUT_DIR
# its merged files equal one run of all the seeds byte for byte (--reproducible), also
# through --sshlogin (":" is this machine) with --return; a failing shard means exit 1 and
# no tables. Exit 77 (skipped) without GNU parallel.
set -uo pipefail
bin=$1 scenario=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
recipe=$here/../../tools/cluster/mc_parallel
command -v parallel > /dev/null || { echo "SKIP: GNU parallel not installed (tools/bootstrap installs it)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
opts=(--runs 6 --table2-runs 3 --default "$scenario" --dense "$scenario" --reproducible --progress 0)
files=(table1.md table1.csv table2.md table2.csv runs.csv partial.csv)

"$bin" --out "$out/single" "${opts[@]}" --jobs 2 > /dev/null || fail "single run exited $?"
"$recipe" --bin "$bin" --out "$out/parallel" --shards 4 --jobs 2 -- "${opts[@]}" > "$out/parallel.log" 2>&1 ||
    { cat "$out/parallel.log"; fail "mc_parallel exited $?"; }
for f in "${files[@]}"; do cmp "$out/single/$f" "$out/parallel/$f" || fail "mc_parallel: $f differs"; done
echo "ok   mc_parallel, 4 shards, 2 jobs: ${files[*]} equal one run's"

"$recipe" --bin "$bin" --out "$out/sshlogin" --shards 4 --jobs 2 --sshlogin 2/: --return -- "${opts[@]}" \
    > "$out/sshlogin.log" 2>&1 || { cat "$out/sshlogin.log"; fail "mc_parallel --sshlogin exited $?"; }
for f in "${files[@]}"; do cmp "$out/single/$f" "$out/sshlogin/$f" || fail "mc_parallel --sshlogin: $f differs"; done
echo "ok   mc_parallel --sshlogin 2/: --return: equal one run's"

"$recipe" --bin "$bin" --out "$out/failing" --shards 4 --jobs 2 -- --runs 6 --default "$out/nonexistent.json" \
    > "$out/failing.log" 2>&1
rc=$?
[ "$rc" -eq 1 ] || { cat "$out/failing.log"; fail "failing shards: exit $rc, want 1"; }
grep -q "a shard failed; nothing merged" "$out/failing.log" || fail "failing shards: no message"
[ ! -e "$out/failing/table1.md" ] || fail "failing shards: tables written"
echo "ok   a failing shard: exit 1, nothing merged"
echo "PASS"
