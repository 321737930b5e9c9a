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

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
frames=300
size=320x240
points=4
check=0
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --gt-points) points=$2; shift 2 ;;
        --check) check=1; shift ;;
        -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
        *) echo "barrier_runs.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
tool=${TL_TOOL:-$build/travlearn}
[ -x "$tool" ] || { echo "barrier_runs.sh: no $tool (build first, or --build DIR)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/tl_barrier.XXXXXX")
mkdir -p "$out"
# shellcheck disable=SC2086
run() { ${TL_EMULATOR:-} "$tool" "$@"; }

sim="sim --scenario barrier --frames $frames --size $size --gt-points $points -q"
run $sim --seed 1 --out "$out/run1.mcap" --gt "$out/gt1.csv" --save-models "$out/run1.tlm" \
    >"$out/sim1.txt" 2>&1 || { cat "$out/sim1.txt" >&2; exit 1; }
run $sim --seed 2 --out "$out/run2.mcap" --gt "$out/gt2.csv" --models "$out/run1.tlm" \
    >"$out/sim2.txt" 2>&1 || { cat "$out/sim2.txt" >&2; exit 1; }
run $sim --seed 2 --out "$out/run2_empty.mcap" --gt "$out/gt2e.csv" \
    >"$out/sim2e.txt" 2>&1 || { cat "$out/sim2e.txt" >&2; exit 1; }
cmp -s "$out/gt2.csv" "$out/gt2e.csv" || { echo "barrier_runs.sh: run 2's truth differs" >&2; exit 1; }

# NAME usable %correct majority %baseline above O-recall, from eval's
# "Against chance" table (its per-log row).
score() {
    run eval "$1" "$2" >"$out/$3.eval.txt" 2>/dev/null || { cat "$out/$3.eval.txt" >&2; exit 1; }
    awk -v n="$4" '/^Against chance/ {on = 1; next}
        on && /^log / {getline; printf "%-22s %7s %9s %8s %10s %8s %8s\n", n, $2, $3, $4, $5, $6, $9; exit}' \
        "$out/$3.eval.txt"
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
