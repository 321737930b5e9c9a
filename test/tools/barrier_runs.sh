#!/bin/bash
# The paper's Test 7 through scripts/barrier_runs.sh: run 1 of `barrier`
# learns, run 2 (another seed) starts from the models run 1 saved, and its
# evaluation beats both run 1 and the same frames of run 2 from no models.
# At 160 x 120 with 8 ground-truth points a frame to keep it quick; fails
# if learning stops carrying over between runs, or stops helping run 2.
set -u
. "$(dirname "$0")/../lib/tool.sh"
TL_TOOL=$tool bash "$src/scripts/barrier_runs.sh" --out "$tmp/runs" --size 160x120 \
    --gt-points 8 --check >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "run 2 from run 1" "check: run 2 from run 1"
# Run 2's log records the set it started from; run 1's records none.
run info "$tmp/runs/run2.mcap" >"$tmp/i2" 2>&1
expect 0 $? "$tmp/i2" "from run1.tlm)"
run info "$tmp/runs/run1.mcap" >"$tmp/i1" 2>&1
expect 0 $? "$tmp/i1" "models:      started from none"
cat "$tmp/o"
if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: the barrier learned on run 1 is recognised on run 2"
