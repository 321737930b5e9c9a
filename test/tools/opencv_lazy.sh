#!/bin/bash
# The command loads OpenCV on first use (port/opencv/cv_lazy.c), not at
# start-up: its executable needs no OpenCV library, a command that writes
# images loads the module and works, and without the module such a command
# fails naming it while the others still run.
set -u
. "$(dirname "$0")/../lib/tool.sh"
module=$(dirname "$tool")/libtravlearn-opencv.so
if [ ! -f "$module" ]; then
    echo "SKIP: this build has no OpenCV module (TL_WITH_OPENCV=OFF or not Linux)"
    exit 77
fi
command -v readelf >/dev/null || { echo "SKIP: readelf is not installed"; exit 77; }

needed=$(readelf -d "$tool" | grep NEEDED)
if echo "$needed" | grep -qi opencv; then
    fail "the executable needs OpenCV at start-up: $needed"
fi

# A command that writes PNGs loads the module (from next to the executable).
mkdir -p "$tmp/png"
run sim --scenario fences --seed 1 --frames 2 --size 64x48 --png-dir "$tmp/png" \
    --out "$tmp/a.mcap" >"$tmp/out" 2>&1
expect 0 $? "$tmp/out"
for f in frame_00000.png truth_00001.png; do
    [ -s "$tmp/png/$f" ] || fail "sim --png-dir wrote no $f"
done
head -c 8 "$tmp/png/frame_00000.png" | od -An -c | grep -q 'P   N   G' \
    || fail "frame_00000.png is not a PNG"

# Without the module: the image command fails naming it; replay still runs.
TL_OPENCV_MODULE=$tmp/none/libtravlearn-opencv.so \
    run sim --scenario fences --seed 1 --frames 1 --size 64x48 --png-dir "$tmp/png2" \
    --out "$tmp/b.mcap" >"$tmp/out" 2>&1
code=$?
[ "$code" -ne 0 ] || fail "sim --png-dir without the module exited 0"
grep -q "OpenCV module $tmp/none/libtravlearn-opencv.so" "$tmp/out" \
    || { fail "no message naming the missing module"; cat "$tmp/out"; }
TL_OPENCV_MODULE=$tmp/none/libtravlearn-opencv.so run replay --verify "$tmp/a.mcap" \
    >"$tmp/out" 2>&1
expect 0 $? "$tmp/out"

[ "$fails" -eq 0 ] || exit 1
echo "PASS: no OpenCV at start-up; the module loads on first use; a missing one is named"
