#!/usr/bin/env bash
# The paper's Test 10 on the simulator: singleton removal erases posts that
# were correctly found. One `posts` run (seed 1, the library's defaults),
# evaluated twice on the same ground truth, with singleton removal off (the
# default) and on (--config remove_singletons = 1), then the scored points
# whose system label the removal changed, by truth and change:
#
#   scripts/posts_singletons.sh [--build DIR] [--out DIR] [--frames N] [--size WxH]
#                               [--gt-points N] [--check]
#
# A knee-high stake is about one 0.1 radian window at 3 to 6 m, so a found
# stake is often a single obstacle window among ground; the README's runs
# (4 ground-truth points a frame) rarely put a point on one, so this takes
# 40 a frame by default. --check exits 1 unless the removal turns at least
# one correctly found obstacle point into ground (what the test
# test/tools/posts_singletons.sh asserts).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
frames=300
size=320x240
points=40
check=0
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --gt-points) points=$2; shift 2 ;;
        --check) check=1; shift ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "posts_singletons.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
tool=${TL_TOOL:-$build/travlearn}
[ -x "$tool" ] || { echo "posts_singletons.sh: no $tool (build first, or --build DIR)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/tl_posts.XXXXXX")
mkdir -p "$out"
# shellcheck disable=SC2086
run() { ${TL_EMULATOR:-} "$tool" "$@"; }

run sim --scenario posts --seed 1 --frames "$frames" --size "$size" --gt-points "$points" -q \
    --out "$out/posts.mcap" --gt "$out/gt.csv" >"$out/sim.txt" 2>&1 || { cat "$out/sim.txt" >&2; exit 1; }
printf 'remove_singletons = 1\n' >"$out/singletons.conf"
run eval "$out/posts.mcap" "$out/gt.csv" --out "$out/off.csv" >"$out/off.eval.txt" 2>/dev/null ||
    { cat "$out/off.eval.txt" >&2; exit 1; }
run eval "$out/posts.mcap" "$out/gt.csv" --config "$out/singletons.conf" --out "$out/on.csv" \
    >"$out/on.eval.txt" 2>/dev/null || { cat "$out/on.eval.txt" >&2; exit 1; }

# The per-log "Against chance" row: usable %correct majority %baseline above O-recall.
score() {
    awk -v n="$2" '/^Against chance/ {on = 1; next}
        on && /^log / {getline; printf "%-26s %7s %9s %8s %10s %8s %8s\n", n, $2, $3, $4, $5, $6, $9; exit}' "$1"
}
echo "== posts, $frames frames at $size, $points ground-truth points a frame: singleton removal off and on"
printf "%-26s %7s %9s %8s %10s %8s %8s\n" run usable "% correct" majority "% baseline" above "O recall"
score "$out/off.eval.txt" "singleton removal off"
score "$out/on.eval.txt" "singleton removal on"
# Both --out files list the same points in the same order (frame, x, y,
# label, labeler, system, ...): count the changed system labels.
changes=$(paste -d, "$out/off.csv" "$out/on.csv" | awk -F, -v half=0 '
    NR == 1 {half = NF / 2; next}
    $6 != $(half + 6) {
        what = "other"
        if ($4 == "O" && $6 == "O") what = "found obstacle erased (O -> G)"
        else if ($4 == "G" && $6 == "O") what = "false obstacle removed (G: O -> G)"
        else if ($4 == "O" && $(half + 6) == "O") what = "obstacle gained (O: G -> O)"
        else if ($4 == "G") what = "false obstacle made (G: G -> O)"
        else if ($4 == "U") what = "unusable point (U)"
        n[what]++
    }
    END {for (w in n) printf "%5d  %s\n", n[w], w}' | sort -k2)
echo "scored points singleton removal changed:"
echo "${changes:-    0  (none)}"
echo "(outputs in $out)"
if [ $check -eq 1 ]; then
    erased=$(echo "$changes" | awk '/found obstacle erased/ {print $1}')
    [ "${erased:-0}" -gt 0 ] || {
        echo "posts_singletons.sh: singleton removal erased no correctly found obstacle point" >&2
        exit 1
    }
    echo "check: singleton removal erased $erased correctly found obstacle points"
fi
