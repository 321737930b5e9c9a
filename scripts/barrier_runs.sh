#!/usr/bin/env bash
# The paper's Test 7 on the simulator: learn the barrier on run 1, recognise
# it on run 2 from the models run 1 saved. Three evaluations, same scene
# truth protocol, the library's defaults:
#
#   run 1               `barrier` seed 1 from no models (saves run1.tlm)
#   run 2 from run 1    `barrier` seed 2 (other bushes, light, GPS error,
#                       textures) started from run1.tlm (the log records it)
#   run 2 from nothing  the same frames of seed 2 from no models
#
#   scripts/barrier_runs.sh [--build DIR] [--out DIR] [--frames N] [--size WxH]
#                           [--gt-points N] [--check]
#
# Prints the "Against chance" row of each evaluation. --check exits 1 unless
# run 2 from run 1 scores above both run 1 and run 2 from nothing (what the
# test test/tools/barrier_runs.sh asserts).
set -euo pipefail

name=barrier_runs.sh
help_lines=2,17
frames=300
size=320x240
points=4
. "$(dirname "${BASH_SOURCE[0]}")/sim_runs.sh"

sim="sim --scenario barrier --frames $frames --size $size --gt-points $points -q"
run $sim --seed 1 --out "$out/run1.mcap" --gt "$out/gt1.csv" --save-models "$out/run1.tlm" \
    >"$out/sim1.txt" 2>&1 || { cat "$out/sim1.txt" >&2; exit 1; }
run $sim --seed 2 --out "$out/run2.mcap" --gt "$out/gt2.csv" --models "$out/run1.tlm" \
    >"$out/sim2.txt" 2>&1 || { cat "$out/sim2.txt" >&2; exit 1; }
run $sim --seed 2 --out "$out/run2_empty.mcap" --gt "$out/gt2e.csv" \
    >"$out/sim2e.txt" 2>&1 || { cat "$out/sim2e.txt" >&2; exit 1; }
cmp -s "$out/gt2.csv" "$out/gt2e.csv" || { echo "barrier_runs.sh: run 2's truth differs" >&2; exit 1; }

score() {
    run eval "$1" "$2" >"$out/$3.eval.txt" 2>/dev/null || { cat "$out/$3.eval.txt" >&2; exit 1; }
    chance_row "$out/$3.eval.txt" "$4"
}
echo "== barrier, $frames frames at $size: run 1 learns, run 2 starts from what run 1 saved"
printf "%-22s %7s %9s %8s %10s %8s %8s\n" run usable "% correct" majority "% baseline" above "O recall"
r1=$(score "$out/run1.mcap" "$out/gt1.csv" run1 "run 1 (seed 1)")
r2=$(score "$out/run2.mcap" "$out/gt2.csv" run2 "run 2 from run 1")
r0=$(score "$out/run2_empty.mcap" "$out/gt2.csv" run2_empty "run 2 from nothing")
printf "%s\n%s\n%s\n" "$r1" "$r2" "$r0"
grep -h "^models:" "$out/sim1.txt" | sed 's/^/run 1 saved /'
echo "(outputs in $out)"
if [ $check -eq 1 ]; then
    p1=$(echo "$r1" | awk '{print $(NF-4)}')
    p2=$(echo "$r2" | awk '{print $(NF-4)}')
    p0=$(echo "$r0" | awk '{print $(NF-4)}')
    awk -v a="$p2" -v b="$p1" -v c="$p0" 'BEGIN {exit !(a > b && a > c)}' || {
        echo "barrier_runs.sh: run 2 from run 1 ($p2%) is not above run 1 ($p1%) and run 2 from nothing ($p0%)" >&2
        exit 1
    }
    echo "check: run 2 from run 1 ($p2%) > run 1 ($p1%), > run 2 from nothing ($p0%)"
fi
