#!/bin/bash
# `travlearn run --stats` (scripts/run_bench.sh for 3 s): the loop prints its
# per-frame latency, tl_step's time and the share of the frame period spent
# outside tl_step at 640 x 480 and 10 Hz. Checks that the figures are there
# and that frames were stepped, published and logged; never their values.
set -u
. "$(dirname "$0")/../lib/tool.sh"
if ! bash "$src/scripts/run_bench.sh" 3 "$tool" >"$tmp/out" 2>"$tmp/err"; then
    echo "FAIL: run_bench.sh failed"
    cat "$tmp/out" "$tmp/err"
    exit 1
fi
cat "$tmp/out"
grep -Eq '^loop: 640x480 at 10.0 Hz: latency median_ms=[0-9.]+ max_ms=[0-9.]+; published median_ms=[0-9.]+ max_ms=[0-9.]+; tl_step median_ms=[0-9.]+ max_ms=[0-9.]+; gps wait median_ms=[0-9.]+; outside tl_step [0-9.]+% of the frame period$' "$tmp/out" ||
    { echo "FAIL: no loop figures line"; exit 1; }
frames=$(sed -n 's/^run: \([0-9]*\) frames stepped, \([0-9]*\) published.*/\1 \2/p' "$tmp/out")
set -- $frames
[ "${1:-0}" -ge 10 ] && [ "${2:-0}" -eq "$1" ] || { echo "FAIL: too few frames stepped or published"; exit 1; }
grep -q "^range: .* ($1 used," "$tmp/out" || { echo "FAIL: not every frame had points"; exit 1; }
echo "PASS: the loop's figures are printed"
