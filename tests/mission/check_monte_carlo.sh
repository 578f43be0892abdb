#!/usr/bin/env bash
# Runs the Monte Carlo, checks its tables exist and are complete, then holds them to the
# floors of check_table2_floors.py (Tables 1 and 2 of the paper, §4):
#   check_monte_carlo.sh FLEET_MONTE_CARLO OUT_DIR RUNS [PYTHON]
set -uo pipefail
bin=$1 out=$2 runs=$3 python=${4:-/usr/bin/python3}
here=$(cd "$(dirname "$0")" && pwd)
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
for metric in success_rate min_margin_mean_m avg_slack; do
    grep -q "^$metric," "$out/table2.csv" || { echo "FAIL: table2 lacks $metric"; exit 1; }
done
cat "$out/table1.md" "$out/table2.md"
echo
"$python" "$here/check_table2_floors.py" --table1 "$out/table1.csv" --table2 "$out/table2.csv" --runs "$runs" ||
    { echo "FAIL: the tables miss their floors"; exit 1; }
