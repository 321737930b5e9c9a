#!/usr/bin/env bash
# Instructions per pixel of tl_step, per stage, counted by callgrind (exact
# counts, so they do not depend on the machine's load):
#   ./scripts/callgrind.sh [--build DIR] [--size WxH] [--frames N] [--replay]
# Builds `travlearn` without OpenCV into build-callgrind (Release: the same
# flags as build/; OpenCV pulls in libraries whose start-up code uses
# instructions valgrind does not know, e.g. rdtscp in libhwy), or takes the
# one of --build DIR as it is, then
# runs `travlearn bench` (a full table of 256 models; 640 x 480 by default)
# under callgrind, counting only inside tl_bench_timed_step (the timed
# frames, not the warm-up), and attributes each stage's inclusive count to
# it by the core function that runs it. Prints a table and ends with
#   callgrind size=WxH frames=N instr_per_px=X
# With --replay it counts `travlearn replay --verify` instead, on a
# simulator log it records (scenario fences, seed 1, N frames, default 20;
# 320 x 240 unless --size), start-up included, and prints the instructions
# per frame of each part (image decoding, the points' decoding, the step,
# both digests, CRC-32); it ends with
#   callgrind replay size=WxH frames=N instr_per_frame=X
# A benchmark: it prints numbers and never fails on them.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=
size=
frames=
replay=0
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --replay) replay=1; shift ;;
        *) echo "usage: $0 [--build DIR] [--size WxH] [--frames N] [--replay]" >&2; exit 2 ;;
    esac
done
if [ "$replay" = 1 ]; then
    size=${size:-320x240}
    frames=${frames:-20}
else
    size=${size:-640x480}
    frames=${frames:-5}
fi
command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
if [ -z "$build" ]; then
    build=$root/build-callgrind
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTL_WITH_OPENCV=OFF -DBUILD_TESTING=OFF >/dev/null
    cmake --build "$build" --parallel 2 --target travlearn >/dev/null
fi
tool=$build/travlearn
[ -x "$tool" ] || { echo "callgrind.sh: no $tool (build first)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# inclusive Ir of a function (0 if absent)
ir() { awk -v f="$1" '{ n = $0; sub(/^ */, "", n); split(n, a, " "); c = a[1]; gsub(",", "", c);
    if ($0 ~ (":" f " ") || $0 ~ (":" f "$")) { print c; found = 1; exit } } END { if (!found) print 0 }' "$tmp/annotate.txt"; }

if [ "$replay" = 1 ]; then
    "$tool" sim --scenario fences --seed 1 --frames "$frames" --size "$size" --out "$tmp/log.mcap" -q >/dev/null
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$tool" replay --verify "$tmp/log.mcap" \
        >"$tmp/replay.txt" 2>"$tmp/valgrind.txt" || { cat "$tmp/valgrind.txt" "$tmp/replay.txt" >&2; exit 1; }
    callgrind_annotate --inclusive=yes --threshold=100 "$tmp/cg.out" >"$tmp/annotate.txt" 2>/dev/null
    total=$(awk '/PROGRAM TOTALS/ { c = $1; gsub(",", "", c); print c; exit }' "$tmp/annotate.txt")
    awk -v total="$total" -v frames="$frames" -v size="$size" -v image="$(ir tl_image_decode)" \
        -v points="$(ir tl_points_decode)" -v step="$(ir tl_step)" -v sd="$(ir tl_state_digest)" \
        -v od="$(ir tl_output_digest)" -v crc="$(ir tl_crc32)" 'BEGIN {
        printf "callgrind, replay --verify of a %d-frame %s log (fences, seed 1), start-up included: instructions per frame\n", frames, size
        printf "  %-34s %12s %6s\n", "part", "instr/frame", "share"
        row("image decoding", image); row("points decoding", points); row("tl_step", step)
        row("state digest", sd); row("output digest", od); row("CRC-32", crc)
        row("the rest (log reading, start-up)", total - image - points - step - sd - od - crc)
        row("all", total)
        printf "callgrind replay size=%s frames=%d instr_per_frame=%.0f\n", size, frames, total / frames
    }
    function row(name, v) { printf "  %-34s %12.0f %5.1f%%\n", name, v / frames, 100 * v / total }'
    exit 0
fi

valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect=tl_bench_timed_step \
    "$tool" bench --size "$size" --frames "$frames" --rounds 1 --no-whole >"$tmp/bench.txt" 2>"$tmp/valgrind.txt" ||
    { cat "$tmp/valgrind.txt" >&2; exit 1; }
callgrind_annotate --inclusive=yes --threshold=100 "$tmp/cg.out" >"$tmp/annotate.txt" 2>/dev/null

w=${size%x*}
h=${size#*x}
grep -E "^[0-9]+x[0-9]+: " "$tmp/bench.txt" | head -n 1; echo
total=$(ir tl_bench_timed_step)
features=$(( $(ir tl_luma_row) + $(ir tl_row_texture) + $(ir tl_row_accumulate) + $(ir tl_window_row_begin) + $(ir tl_window_row_end) ))
# the nearest-model search of windows: all searches minus those of learning
search_all=$(ir tl_model_nearest)
learn=$(( $(ir tl_learn_points) + $(ir tl_learn_models) ))
experience=$(ir tl_experience)
classify=$(ir tl_classify)
match=$(( classify - features ))
project=$(ir tl_ground_project)
smooth=$(ir tl_smooth_singletons)
scroll=$(ir tl_map_scroll)
output=$(ir tl_costmap_write)
other=$(( total - learn - experience - classify - project - smooth - scroll - output ))
awk -v total="$total" -v frames="$frames" -v px="$((w * h))" \
    -v learn="$learn" -v experience="$experience" -v features="$features" -v mtch="$match" \
    -v search_all="$search_all" -v project="$project" -v smooth="$smooth" -v scroll="$scroll" \
    -v output="$output" -v other="$other" -v size="$size" 'BEGIN {
    printf "callgrind, %s, %d timed frames: instructions per frame and per pixel (%d pixels)\n", size, frames, px
    printf "  %-34s %12s %9s\n", "stage", "instr/frame", "instr/px"
    row("scroll", scroll); row("learn (points, then models)", learn); row("experience", experience)
    row("features (window histograms)", features); row("match (nearest model, class)", mtch)
    row("smooth", smooth); row("project", project); row("output (cost grid)", output)
    row("step bookkeeping", other); row("tl_step", total)
    printf "  (nearest-model searches of every stage: %.0f instr/frame)\n", search_all / frames
    printf "callgrind size=%s frames=%d instr_per_px=%.1f\n", size, frames, total / frames / px
}
function row(name, v) { printf "  %-34s %12.0f %9.1f\n", name, v / frames, v / frames / px }'
