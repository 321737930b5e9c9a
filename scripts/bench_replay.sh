#!/usr/bin/env bash
# Throughput of `travlearn replay --verify`, the command that certifies a
# log by stepping every frame through the core and comparing both digests:
#   ./scripts/bench_replay.sh [--build DIR] [--frames N] [--rounds R] [--sizes "WxH ..."]
# For each size it records a simulator log (scenario fences, seed 1, N frames;
# kept in a cache keyed by the tool's checksum, since a log only verifies in
# the build that recorded it), then replays it R times and prints frames/s
# of the fastest and the median round, and the same for a one-frame log (the
# tool's start-up, part of every run, which loop_fps leaves out). A
# benchmark: it prints numbers and never fails on them. Ends with one line
# per size:
#   replay size=WxH frames=N best_fps=F median_fps=F startup_ms=T loop_fps=F
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
frames=300
rounds=5
sizes="320x240 640x480"
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --rounds) rounds=$2; shift 2 ;;
        --sizes) sizes=$2; shift 2 ;;
        *) echo "usage: $0 [--build DIR] [--frames N] [--rounds R] [--sizes \"WxH ...\"]" >&2; exit 2 ;;
    esac
done
tool=$build/travlearn
[ -x "$tool" ] || { echo "bench_replay: no $tool (build first)" >&2; exit 1; }

sum=$(sha1sum "$tool" | cut -c1-12)
cache=${TMPDIR:-/tmp}/travlearn-bench-replay/$sum
mkdir -p "$cache"

now() { date +%s.%N; }

# seconds of the fastest and the median of R replays of $1
time_replays() {
    local log=$1 r t0 t1
    for r in $(seq "$rounds"); do
        t0=$(now)
        "$tool" replay --verify "$log" >/dev/null
        t1=$(now)
        awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f\n", b - a }'
    done | sort -g | awk '{ t[NR] = $1 } END { printf "%.6f %.6f\n", t[1], t[int((NR + 1) / 2)] }'
}

echo "travlearn replay --verify throughput: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "tool $tool ($sum), $rounds rounds per log"
results=()
for size in $sizes; do
    log=$cache/fences-$size-$frames.mcap
    one=$cache/fences-$size-1.mcap
    if [ ! -s "$log" ]; then
        echo "recording $log ..."
        "$tool" sim --scenario fences --seed 1 --frames "$frames" --size "$size" --out "$log.part" >/dev/null
        mv "$log.part" "$log"
    fi
    if [ ! -s "$one" ]; then
        "$tool" sim --scenario fences --seed 1 --frames 1 --size "$size" --out "$one.part" >/dev/null
        mv "$one.part" "$one"
    fi
    read -r best med < <(time_replays "$log")
    read -r sbest _ < <(time_replays "$one")
    bytes=$(stat -c %s "$log")
    # loop_fps leaves out what a one-frame run also pays (start-up, opening):
    # (N - 1) frames in the difference of the two fastest times.
    line=$(awk -v n="$frames" -v b="$best" -v m="$med" -v s="$sbest" -v by="$bytes" -v z="$size" 'BEGIN {
        lf = (b > s) ? (n - 1) / (b - s) : 0
        printf "%s: %d frames, %.0f kB per frame: fastest %.3f s (%.0f frames/s), median %.3f s (%.0f frames/s); a 1-frame log %.0f ms; without it %.0f frames/s\n",
            z, n, by / n / 1000, b, n / b, m, n / m, s * 1000, lf
        printf "replay size=%s frames=%d best_fps=%.0f median_fps=%.0f startup_ms=%.0f loop_fps=%.0f\n", z, n, n / b, n / m, s * 1000, lf }')
    echo "$line" | head -n 1
    results+=("$(echo "$line" | tail -n 1)")
done
printf '%s\n' "${results[@]}"
