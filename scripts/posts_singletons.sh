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

name=posts_singletons.sh
help_lines=2,16
frames=300
size=320x240
points=40
. "$(dirname "${BASH_SOURCE[0]}")/sim_runs.sh"

run sim --scenario posts --seed 1 --frames "$frames" --size "$size" --gt-points "$points" -q \
    --out "$out/posts.mcap" --gt "$out/gt.csv" >"$out/sim.txt" 2>&1 || { cat "$out/sim.txt" >&2; exit 1; }
printf 'remove_singletons = 1\n' >"$out/singletons.conf"
run eval "$out/posts.mcap" "$out/gt.csv" --out "$out/off.csv" >"$out/off.eval.txt" 2>/dev/null ||
    { cat "$out/off.eval.txt" >&2; exit 1; }
run eval "$out/posts.mcap" "$out/gt.csv" --config "$out/singletons.conf" --out "$out/on.csv" \
    >"$out/on.eval.txt" 2>/dev/null || { cat "$out/on.eval.txt" >&2; exit 1; }

echo "== posts, $frames frames at $size, $points ground-truth points a frame: singleton removal off and on"
printf "%-26s %7s %9s %8s %10s %8s %8s\n" run usable "% correct" majority "% baseline" above "O recall"
chance_row "$out/off.eval.txt" "singleton removal off" 26
chance_row "$out/on.eval.txt" "singleton removal on" 26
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
