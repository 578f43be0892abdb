#!/usr/bin/env bash
# fleet_monte_carlo --shard K/N and merge:
#   check_monte_carlo_shards.sh FLEET_MONTE_CARLO SCENARIO OUT_DIR
# 1. a whole run's partial, merged alone, gives its tables byte for byte (CPU times included:
#    the partial keeps every double exactly);
# 2. 4 shards merged give the files of one run of all the seeds byte for byte (--reproducible:
#    no measured time, so two executions agree);
# 3. a gap, an overlap, a shard of another configuration, an edited or a truncated partial are
#    refused with their reason and exit 3, and nothing is written; a bad --shard is a usage error.
# SCENARIO is small (ci_small.json) and used for both tables: the mechanics, not the numbers.
set -uo pipefail
bin=$1 scenario=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
files=(table1.md table1.csv table2.md table2.csv runs.csv partial.csv)
common=(--runs 4 --table2-runs 2 --default "$scenario" --dense "$scenario" --jobs 2 --progress 0)
same() {  # same DIR_A DIR_B WHAT
    for f in "${files[@]}"; do
        [ -s "$1/$f" ] || fail "$3: $1/$f missing"
        cmp "$1/$f" "$2/$f" || fail "$3: $f differs"
    done
    echo "ok   $3: ${files[*]} byte-identical"
}

# 1. A timed run, re-aggregated from its own partial.
"$bin" --out "$out/timed" "${common[@]}" > "$out/timed.log" || fail "timed run exited $?"
"$bin" merge "$out/timed" --out "$out/timed_merged" > /dev/null || fail "merge of the timed partial exited $?"
same "$out/timed" "$out/timed_merged" "one run's partial merged alone"

# 2. One run of all the seeds vs 4 shards (Table 2's 2 seeds leave shards 1 and 3 without any).
"$bin" --out "$out/single" "${common[@]}" --reproducible > /dev/null || fail "single run exited $?"
for k in 1 2 3 4; do
    "$bin" --out "$out/shard$k" "${common[@]}" --reproducible --shard "$k/4" > /dev/null || fail "shard $k/4 exited $?"
    [ -s "$out/shard$k/partial.csv" ] && [ ! -e "$out/shard$k/table1.md" ] || fail "shard $k/4: partial.csv only expected"
done
"$bin" merge "$out/shard3/partial.csv" "$out/shard1" "$out/shard4" "$out/shard2" --out "$out/merged" > /dev/null ||
    fail "merge of 4 shards exited $?"
same "$out/single" "$out/merged" "4 shards merged vs one run"
rows=$(grep -c '^table1,' "$out/merged/partial.csv")
[ "$rows" -eq 4 ] || fail "merged partial has $rows table1 rows, want 4"

# 3. Refused inputs. Each merge goes to a directory holding an older table1.md that must survive.
refusals=0
refused() {  # refused WHAT EXPECTED_MESSAGE INPUT...
    refusals=$((refusals + 1))
    local what=$1 want=$2 dir="$out/refused_$refusals"
    shift 2
    mkdir -p "$dir" && echo "older" > "$dir/table1.md"
    "$bin" merge "$@" --out "$dir" > "$dir.log" 2>&1
    local rc=$?
    [ "$rc" -eq 3 ] || { cat "$dir.log"; fail "$what: exit $rc, want 3"; }
    grep -q -- "$want" "$dir.log" || { cat "$dir.log"; fail "$what: no \"$want\" in the message"; }
    grep -q "nothing written" "$dir.log" || fail "$what: does not say nothing was written"
    [ "$(cat "$dir/table1.md")" = older ] && [ "$(ls -A "$dir")" = table1.md ] || fail "$what: wrote into $dir"
    echo "ok   $what refused: $(grep -m1 -- "$want" "$dir.log")"
}
refused "gap (shard 3 missing)" "gap: shards 3 of 4 missing" "$out/shard1" "$out/shard2" "$out/shard4"
refused "gap (seeds)" "gap: table1 seeds 3 in no partial" "$out/shard1" "$out/shard2" "$out/shard4"
refused "overlap (shard given twice)" "overlap: shard 2/4 given 2 times" \
    "$out/shard1" "$out/shard2" "$out/shard2" "$out/shard3" "$out/shard4"
refused "overlap (whole run + shard)" "different shard counts" "$out/single" "$out/shard2"
"$bin" --out "$out/other" "${common[@]}" --reproducible --shard 4/4 --loss 0.001 > /dev/null ||
    fail "shard with --loss exited $?"
refused "different configuration" "different configuration: .* has loss = 0.001" \
    "$out/shard1" "$out/shard2" "$out/shard3" "$out/other"
refused "timed with reproducible" "cpu_timing" "$out/single" "$out/timed"
mkdir -p "$out/truncated" && head -n -2 "$out/shard2/partial.csv" > "$out/truncated/partial.csv"
refused "truncated partial" "no end line: truncated" "$out/shard1" "$out/truncated" "$out/shard3" "$out/shard4"
mkdir -p "$out/edited" && sed 's/^# runs: 4$/# runs: 5/' "$out/shard2/partial.csv" > "$out/edited/partial.csv"
refused "edited header" "fingerprint does not match" "$out/shard1" "$out/edited" "$out/shard3" "$out/shard4"
mkdir -p "$out/badrow" && sed '0,/^table1,/s/^\(table1,[^,]*,[^,]*,[0-9]*\),[^,]*/\1,1.5.2/' \
    "$out/shard2/partial.csv" > "$out/badrow/partial.csv"
refused "bad number" "bad value" "$out/shard1" "$out/badrow" "$out/shard3" "$out/shard4"
refused "no partial" "cannot read" "$out/shard1" "$out/nonexistent"

for bad in 0/4 5/4 4 a/b 1/0; do
    "$bin" --out "$out/bad" "${common[@]}" --shard "$bad" > /dev/null 2>&1
    rc=$?
    [ "$rc" -eq 2 ] || fail "--shard $bad: exit $rc, want 2 (usage)"
done
echo "ok   bad --shard values are usage errors"
echo "PASS"
