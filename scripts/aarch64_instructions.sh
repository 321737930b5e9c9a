#!/usr/bin/env bash
# Instructions per pixel of tl_step on aarch64 (the vehicle's architecture),
# counted exactly by qemu-user:
#   ./scripts/aarch64_instructions.sh [--build DIR] [--size WxH] [--frames N]
# Cross-builds `travlearn` for aarch64 (cmake/toolchain-aarch64.cmake,
# Release, no OpenCV) into DIR (default build-aarch64), runs `travlearn
# bench` twice under qemu-aarch64 with every executed block logged (-d
# in_asm,exec,nochain), 1 and 1 + N timed frames, and counts the
# instructions executed in the core's functions (those of libtravlearn.a);
# the difference of the two runs over N is one timed frame's, warm-up left
# out. Prints the functions that run most and ends with
#   aarch64 size=WxH frames=N instr_per_px=X
# A benchmark: it prints numbers and never fails on them. Slow (minutes):
# qemu logs every block it executes.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-aarch64
size=640x480
frames=3
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        *) echo "usage: $0 [--build DIR] [--size WxH] [--frames N]" >&2; exit 2 ;;
    esac
done
for p in aarch64-linux-gnu-gcc qemu-aarch64 cc; do
    command -v "$p" >/dev/null || { echo "aarch64_instructions.sh: $p is not installed (scripts/setup.sh)" >&2; exit 1; }
done

cmake -S "$root" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchain-aarch64.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DTL_WITH_OPENCV=OFF -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" --parallel 2 --target travlearn >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc -O2 -o "$tmp/insn_count" "$root/scripts/insn_count.c"
# The core's functions: every text symbol of libtravlearn.a.
aarch64-linux-gnu-nm --defined-only "$build/libtravlearn.a" | awk '$2 ~ /^[tT]$/ { print $3 }' |
    sort -u >"$tmp/core.txt"

count() { # frames -> per-function counts of the core
    qemu-aarch64 -L /usr/aarch64-linux-gnu -d in_asm,exec,nochain -D /dev/stdout \
        "$build/travlearn" bench --size "$size" --frames "$1" --rounds 1 --no-whole 2>/dev/null |
        "$tmp/insn_count" | awk 'NR == FNR { core[$1] = 1; next } ($2 in core)' "$tmp/core.txt" -
}
count 1 >"$tmp/a.txt"
count $((1 + frames)) >"$tmp/b.txt"

w=${size%x*}
h=${size#*x}
awk -v frames="$frames" -v px="$((w * h))" -v size="$size" '
    NR == FNR { a[$2] = $1; next }
    { d[$2] = ($1 - a[$2]) / frames; total += d[$2] }
    END {
        printf "aarch64 (qemu-user, exact counts), %s, one timed frame = the difference of two runs / %d\n", size, frames
        n = 0
        for (f in d) { names[++n] = f }
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (d[names[j]] > d[names[i]]) { t = names[i]; names[i] = names[j]; names[j] = t }
        for (i = 1; i <= n && i <= 15; i++) printf "  %-28s %12.0f instr/frame %7.1f instr/px\n", names[i], d[names[i]], d[names[i]] / px
        printf "  %-28s %12.0f instr/frame %7.1f instr/px\n", "core total", total, total / px
        printf "aarch64 size=%s frames=%d instr_per_px=%.1f\n", size, frames, total / px
    }' "$tmp/a.txt" "$tmp/b.txt"
