#!/usr/bin/env bash
# Runs the Monte Carlo and checks its tables exist and are complete:
#   check_monte_carlo.sh FLEET_MONTE_CARLO OUT_DIR RUNS
set -uo pipefail
bin=$1 out=$2 runs=$3
rm -rf "$out"
"$bin" --out "$out" --runs "$runs" || { echo "FAIL: fleet_monte_carlo exited $?"; exit 1; }
for f in table1.md table1.csv table2.md table2.csv runs.csv; do
    [ -s "$out/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
rows=$(($(wc -l < "$out/runs.csv") - 1))
[ "$rows" -eq $((3 * runs)) ] || { echo "FAIL: runs.csv has $rows rows, want $((3 * runs))"; exit 1; }
for phi in phi1 phi2 phi3 phi4; do
    grep -q "^$phi," "$out/table1.csv" || { echo "FAIL: table1 lacks $phi"; exit 1; }
done
grep -q "^success_rate," "$out/table2.csv" || { echo "FAIL: table2 lacks the success rate"; exit 1; }
cat "$out/table1.md" "$out/table2.md"
