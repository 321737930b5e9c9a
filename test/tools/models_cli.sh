#!/bin/bash
# Model sets through the tools: `sim --save-models` (run 1) and `sim
# --models` (run 2, which records the set it started from), `replay
# --verify` of run 2 from the recorded set, `replay --save-models` giving
# the same bytes as the live run, `replay/eval --models`, `info`, and the
# refusal of truncated, corrupt, wrong-version, wrong-capacity and foreign
# files with a message that says which.
set -u
. "$(dirname "$0")/../lib/tool.sh"
sim="sim --scenario barrier --frames 12"

run $sim --seed 1 --out "$tmp/run1.mcap" --save-models "$tmp/m1.tlm" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "models: $tmp/m1.tlm ("
[ "$(head -c 8 "$tmp/m1.tlm")" = TLMODELS ] || fail "m1.tlm is not a model set"
n1=$(sed -n 's/^models: .* (\([0-9]*\))$/\1/p' "$tmp/o")
[ "${n1:-0}" -ge 1 ] || fail "run 1 learned no models"

# Replaying run 1 and saving gives the live run's set, byte for byte.
run replay "$tmp/run1.mcap" --verify --save-models "$tmp/r1.tlm" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "verified 12 frames" "saved $n1 models to $tmp/r1.tlm"
cmp -s "$tmp/m1.tlm" "$tmp/r1.tlm" || fail "replay --save-models differs from sim --save-models"
grep -q "^started from" "$tmp/o" && fail "run 1 claims a start set"

# Run 2 starts from run 1's set; the log records it and replay uses it.
run $sim --seed 2 --out "$tmp/run2.mcap" --models "$tmp/m1.tlm" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "started from: $tmp/m1.tlm"
run info "$tmp/run2.mcap" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "models:      started from $n1 models (" ", from m1.tlm)"
run info "$tmp/run1.mcap" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "models:      started from none"
run replay "$tmp/run2.mcap" --verify >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "started from $n1 models (the log's start model set)" "verified 12 frames"
run replay "$tmp/run2.mcap" --verify --models "$tmp/m1.tlm" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "started from $n1 models ($tmp/m1.tlm)" "verified 12 frames"
# Run 2's frames from an empty table are another run: verify says so.
run $sim --seed 2 --out "$tmp/plain2.mcap" >/dev/null 2>&1 || fail "sim plain2"
run replay "$tmp/plain2.mcap" --verify --models "$tmp/m1.tlm" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "replaces the log's start model set" "verify failed: frame 0"
# ...and the digests it prints are those of the run that had the set.
run replay "$tmp/plain2.mcap" --models "$tmp/m1.tlm" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o"
run replay "$tmp/run2.mcap" >"$tmp/o2" 2>&1
diff <(grep '^frame ' "$tmp/o") <(grep '^frame ' "$tmp/o2") >/dev/null ||
    fail "plain run 2 from m1.tlm does not reproduce run 2"

# eval starts from the log's set, or from --models.
run $sim --seed 2 --out "$tmp/g2.mcap" --gt "$tmp/g2.csv" --gt-points 50 >/dev/null 2>&1 ||
    fail "sim g2"
run eval "$tmp/g2.mcap" "$tmp/g2.csv" --models "$tmp/m1.tlm" --json "$tmp/e1.json" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "results: $tmp/e1.json"
run eval "$tmp/g2.mcap" "$tmp/g2.csv" --json "$tmp/e0.json" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o"
cmp -s "$tmp/e0.json" "$tmp/e1.json" && fail "eval --models changed nothing"

# Bad sets, each refused with its reason by replay, eval and sim.
size=$(wc -c <"$tmp/m1.tlm")
head -c $((size - 10)) "$tmp/m1.tlm" >"$tmp/cut.tlm"
cp "$tmp/m1.tlm" "$tmp/flip.tlm"
printf '\x55' | dd of="$tmp/flip.tlm" bs=1 seek=$((size / 2)) conv=notrunc status=none
cp "$tmp/m1.tlm" "$tmp/v2.tlm"
printf '\x02' | dd of="$tmp/v2.tlm" bs=1 seek=8 conv=notrunc status=none
# Another capacity, with a valid CRC (gzip's trailer is the same CRC-32).
cp "$tmp/m1.tlm" "$tmp/cap.tlm"
printf '\x00\x02' | dd of="$tmp/cap.tlm" bs=1 seek=16 conv=notrunc status=none
head -c $((size - 4)) "$tmp/cap.tlm" | gzip -c | tail -c 8 | head -c 4 |
    dd of="$tmp/cap.tlm" bs=1 seek=$((size - 4)) conv=notrunc status=none
cp "$tmp/run1.mcap" "$tmp/foreign.tlm"
check_bad() {
    local file=$1 text=$2
    run replay "$tmp/run1.mcap" --models "$tmp/$file" >"$tmp/o" 2>&1
    expect 1 $? "$tmp/o" "travlearn replay: $tmp/$file: $text"
    run eval "$tmp/g2.mcap" "$tmp/g2.csv" --models "$tmp/$file" >"$tmp/o" 2>&1
    expect 1 $? "$tmp/o" "travlearn eval: $tmp/$file: $text"
    run $sim --seed 3 --out "$tmp/x.mcap" --models "$tmp/$file" >"$tmp/o" 2>&1
    expect 1 $? "$tmp/o" "travlearn sim: $tmp/$file: $text"
}
check_bad cut.tlm "model set truncated: its header says $size bytes"
check_bad flip.tlm "model set corrupt: CRC-32 "
check_bad v2.tlm "model set format version 2; this build reads version 1"
check_bad cap.tlm "saved by a build with TL_MAX_MODELS = 512; this build has "
check_bad foreign.tlm "not a travlearn model set"
run replay "$tmp/run1.mcap" --models "$tmp/none.tlm" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "$tmp/none.tlm: cannot open"
# A failed save leaves no file and says why.
run replay "$tmp/run1.mcap" --save-models "$tmp/no/such/dir.tlm" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "cannot create"

if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: model sets saved, recorded, replayed and refused as they should be"
