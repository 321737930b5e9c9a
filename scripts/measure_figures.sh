#!/usr/bin/env bash
# The figures issue 9 is judged by, from the defaults (nothing tuned), as one
# table each, so that every engineer reruns the same measurement:
#
#  1. the real development frames (scripts/devdata_eval.sh): per folder and
#     in total, agreement with the person's labels, the majority baseline,
#     the points above it and obstacle recall;
#  2. the simulator's four scenarios (seed 1, FRAMES frames, 300 by default:
#     every route's bumps, both fences in `fences`, happen within them) at each SIZE,
#     from the library's defaults (tools/sim overrides none of the
#     learner's settings), with the same columns.
#
#   scripts/measure_figures.sh [--build DIR] [--out DIR] [--frames N]
#                              [--sizes "320x240 1280x720"] [--scenarios "fences ..."]
#                              [--no-devdata] [--no-sim] [--keep]
#
# Logs go to OUT (a temporary folder by default) and are removed after
# their evaluation unless --keep (a 1280 x 720 log is about 7.5 MB a frame).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
frames=300
sizes="320x240 1280x720"
scenarios="fences barrier desert posts"
devdata=1
sim=1
keep=0
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --sizes) sizes=$2; shift 2 ;;
        --scenarios) scenarios=$2; shift 2 ;;
        --no-devdata) devdata=0; shift ;;
        --no-sim) sim=0; shift ;;
        --keep) keep=1; shift ;;
        -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
        *) echo "measure_figures.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
tool=$build/travlearn
[ -x "$tool" ] || { echo "measure_figures.sh: no $tool (build first, or --build DIR)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/tl_figures.XXXXXX")
mkdir -p "$out"

# The "Against chance" rows of an eval output: NAME usable %correct majority
# %baseline above O-recall (obstacles found).
chance_rows() {
    awk '/^Against chance/ {on = 1; next}
         on && /^log / {next}
         on && NF == 0 {on = 0}
         on && $1 != "classified\"" && $1 != "the" {
             n = NF; name = $1; i = 2
             sub(/\.mcap$/, "", name)
             if ($1 == "all") { name = "all"; i = 4 }
             printf "%-24s %7s %9s %8s %10s %9s %8s   %s %s %s\n", name, $(i), $(i+1), $(i+2),
                    $(i+3), $(i+4), $(i+7), $(n-2), $(n-1), $n
         }' "$1"
}
header() {
    printf "%-24s %7s %9s %8s %10s %9s %8s   %s\n" "$1" usable "% correct" majority \
        "% baseline" above "O recall" "obstacles found"
}

if [ $devdata -eq 1 ]; then
    echo "== Real development frames (../shared/devdata, test/data/devdata labels), defaults"
    rc=0
    bash "$root/scripts/devdata_eval.sh" --build "$build" --out "$out/devdata" \
        >"$out/devdata.txt" 2>&1 || rc=$?
    if [ $rc -eq 77 ]; then
        echo "(skipped: no ../shared/devdata)"
    elif [ $rc -ne 0 ]; then
        cat "$out/devdata.txt"; exit 1
    else
        header folder
        chance_rows "$out/devdata.txt"
    fi
    echo
fi

if [ $sim -eq 1 ]; then
    echo "== Simulator, seed 1, $frames frames, the library's defaults"
    header "scenario size"
    for size in $sizes; do
        for sc in $scenarios; do
            log=$out/$sc-$size.mcap
            "$tool" sim --scenario "$sc" --seed 1 --frames "$frames" --size "$size" --out "$log" \
                --gt "$out/$sc-$size.csv" >"$out/$sc-$size.sim.txt" 2>&1
            "$tool" eval "$log" "$out/$sc-$size.csv" >"$out/$sc-$size.eval.txt" 2>/dev/null
            chance_rows "$out/$sc-$size.eval.txt" | awk -v n="$sc $size" '$1 == "all" {$1 = n; print}' |
                awk '{printf "%-24s %7s %9s %8s %10s %9s %8s   %s %s %s\n", $1" "$2, $3, $4, $5, $6, $7, $8, $9, $10, $11}'
            [ $keep -eq 1 ] || rm -f "$log"
        done
    done
fi
echo "(outputs in $out)"
