#!/bin/bash
# Makes a synthetic mission in a temporary folder, draws its figures and summary, and checks
# them: every PNG exists, is a PNG and is larger than 10 kB; summary.md has the report table.
# Also checks that a missing and a malformed input are refused with the file (and line) named.
# Exit status 0 when everything holds.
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

png_magic="89504e470d0a1a0a"
for name in fig2_voronoi fig3_trajectories fig4_ugv_paths fig5_robustness; do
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
for name in fig2_voronoi fig3_trajectories fig4_ugv_paths fig5_robustness; do
    grep -qF "]($name.png)" "$summary" && pass "summary.md embeds $name.png" \
        || fail "summary.md does not embed $name.png"
done

missing="$work/missing"
cp -r "$mission" "$missing"
rm "$missing/report.csv"
expect_refusal "$missing" "report.csv"

malformed="$work/malformed"
cp -r "$mission" "$malformed"
sed -i '5s/^\([^,]*\),[^,]*,/\1,seven,/' "$malformed/uav_trace.csv"
expect_refusal "$malformed" "uav_trace.csv line 5"

if ((failures)); then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all checks passed"
