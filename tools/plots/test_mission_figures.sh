#!/bin/bash
# Makes a synthetic mission in a temporary folder, draws its figures and summary, and checks
# them: every PNG exists, is a PNG and is larger than 10 kB; summary.md has the report table,
# the monitor stream's gaps and doubled ticks (none; then one of each, made on purpose),
# the target-corrections table and links every figure; robustness.csv has per-agent rows.
# Also checks that a mission in the old form (aggregate rows only, no target_corrections.csv)
# is still drawn, and that a missing and malformed inputs are refused with the file (and line)
# named. Exit status 0 when everything holds.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
python=/usr/bin/python3
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok:   $*"; }

# expect_refusal DIR PATTERN: the figure script must fail on DIR and print PATTERN.
expect_refusal() {
    local message
    if message="$("$python" "$here/mission_figures.py" "$1" 2>&1)"; then
        fail "accepted $1 (expected: $2)"
    elif grep -q -- "$2" <<<"$message"; then
        pass "refused: $message"
    else
        fail "refused $1 without naming '$2': $message"
    fi
}

mission="$work/mission"
"$python" "$here/make_synthetic_mission.py" "$mission" --seed 7
"$python" "$here/mission_figures.py" "$mission"

figures="fig2_voronoi fig2_density_3d fig3_trajectories fig4_ugv_paths fig5_robustness"
png_magic="89504e470d0a1a0a"
for name in $figures; do
    file="$mission/$name.png"
    if [[ ! -f "$file" ]]; then
        fail "$name.png missing"
        continue
    fi
    magic="$(head -c 8 "$file" | od -An -tx1 | tr -d ' \n')"
    size="$(stat -c %s "$file")"
    [[ "$magic" == "$png_magic" ]] && pass "$name.png is a PNG" || fail "$name.png is not a PNG"
    ((size > 10240)) && pass "$name.png is $size bytes" || fail "$name.png is only $size bytes"
done

summary="$mission/summary.md"
if grep -qF "| formula | robustness | verdict | deciding agent | decided at |" "$summary"; then
    pass "summary.md has the report table header"
else
    fail "summary.md lacks the report table header"
fi
for formula in phi1 phi2 phi3 phi4; do
    grep -qE "^\| $formula \| " "$summary" && pass "summary.md has a row for $formula" \
        || fail "summary.md has no row for $formula"
done
for name in $figures; do
    grep -qF "]($name.png)" "$summary" && pass "summary.md embeds $name.png" \
        || fail "summary.md does not embed $name.png"
done

corrections="$(($(wc -l <"$mission/target_corrections.csv") - 1))"
listed="$(grep -cE '^\| [0-9.]+ s \| UGV [0-9]+ \|' "$summary" || true)"
if ((corrections > 0 && listed == corrections)); then
    pass "summary.md lists all $corrections target corrections"
else
    fail "summary.md lists $listed target corrections, target_corrections.csv has $corrections"
fi

# Per-agent rows for every formula; phi3's are instantaneous (lower == upper).
for formula in phi1 phi2 phi3 phi4; do
    rows="$(awk -F, -v f="$formula" '$2 == f && $3 >= 0' "$mission/robustness.csv" | wc -l)"
    ((rows > 0)) && pass "robustness.csv has $rows per-agent rows for $formula" \
        || fail "robustness.csv has no per-agent rows for $formula"
done
unequal="$(awk -F, '$2 == "phi3" && $3 >= 0 && $4 != $5' "$mission/robustness.csv" | wc -l)"
((unequal == 0)) && pass "phi3 per-agent rows have lower == upper" \
    || fail "$unequal phi3 per-agent rows have lower != upper"

# The monitor stream: the synthetic one is complete; with rows taken out and one doubled, the
# summary names the gap and the doubled tick.
grep -qE "^- phi1: [0-9]+ rows, every [0-9.]+ s; no gaps, no doubled ticks\.$" "$summary" \
    && pass "summary.md: phi1's stream has no gaps" || fail "summary.md: no clean stream line for phi1"
gappy="$work/gappy"
cp -r "$mission" "$gappy"
awk -F, 'BEGIN { n = 0 } NR == 1 { print; next }
    $2 == "phi1" && $3 == -1 { n++; if (n >= 10 && n < 13) next; if (n == 20) print }
    { print }' "$mission/robustness.csv" >"$gappy/robustness.csv"
"$python" "$here/mission_figures.py" "$gappy" >/dev/null
grep -qE "^- phi1: .*\*\*1 gap\*\*: after t = .*\*\*1 doubled tick\*\* \(t = " "$gappy/summary.md" \
    && pass "summary.md flags phi1's gap and doubled tick" \
    || fail "summary.md does not flag the gap: $(grep '^- phi1:' "$gappy/summary.md")"

old="$work/old"
cp -r "$mission" "$old"
rm "$old/target_corrections.csv" "$old"/*.png "$old/summary.md"
awk -F, 'NR == 1 || $3 == -1' "$mission/robustness.csv" >"$old/robustness.csv"
if message="$("$python" "$here/mission_figures.py" "$old" 2>&1)"; then
    pass "old form (aggregate rows only, no target_corrections.csv) accepted"
    for name in $figures; do
        [[ -s "$old/$name.png" ]] || fail "old form: $name.png missing"
    done
    grep -qF "None (no \`target_corrections.csv\`" "$old/summary.md" \
        && pass "old form: summary.md says there are no corrections" \
        || fail "old form: summary.md does not say there are no corrections"
else
    fail "old form refused: $message"
fi

monitor_only="$work/monitor_only"  # what fleet_monitor --replay writes
mkdir "$monitor_only"
cp "$mission/scenario.json" "$mission/robustness.csv" "$mission/report.csv" "$monitor_only/"
if message="$("$python" "$here/mission_figures.py" --fig5 "$monitor_only" 2>&1)"; then
    [[ -s "$monitor_only/fig5_robustness.png" && $(ls "$monitor_only" | wc -l) -eq 4 ]] \
        && pass "--fig5: Fig. 5 alone from scenario.json, robustness.csv and report.csv" \
        || fail "--fig5: expected fig5_robustness.png and nothing else, got $(ls "$monitor_only")"
else
    fail "--fig5 refused the monitor's outputs: $message"
fi
rm "$monitor_only/report.csv"
if message="$("$python" "$here/mission_figures.py" --fig5 "$monitor_only" 2>&1)"; then
    fail "--fig5 accepted a folder without report.csv"
else
    grep -q "report.csv" <<<"$message" && pass "--fig5 refused: $message" || fail "--fig5 refused without naming report.csv: $message"
fi

missing="$work/missing"
cp -r "$mission" "$missing"
rm "$missing/report.csv"
expect_refusal "$missing" "report.csv"

malformed="$work/malformed"
cp -r "$mission" "$malformed"
sed -i '5s/^\([^,]*\),[^,]*,/\1,seven,/' "$malformed/uav_trace.csv"
expect_refusal "$malformed" "uav_trace.csv line 5"

bad_correction="$work/bad_correction"
cp -r "$mission" "$bad_correction"
sed -i '3s/,[a-z_]*$/,teleported/' "$bad_correction/target_corrections.csv"
expect_refusal "$bad_correction" "target_corrections.csv line 3: reason"

if ((failures)); then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all checks passed"
