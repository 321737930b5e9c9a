#!/bin/bash
# The README's demo, shortened: `travlearn demo` simulates, replays with
# every frame's digests verified, prints what was learned and evaluates the
# run, writing the log, ground truth, outputs, per-point results and report.
set -u
. "$(dirname "$0")/../lib/tool.sh"
fail() { echo "FAIL: $*"; cat "$tmp/out"; exit 1; }

"$tool" demo --frames 30 --dir "$tmp/demo" >"$tmp/out" 2>&1 || fail "demo exited $?"
grep -q "digests verified against the log: 30 of 30" "$tmp/out" || fail "replay did not verify 30 frames"
grep -Eq "^learned [0-9]+ models: [0-9]+ ground \(traversable\), [0-9]+ obstacle" "$tmp/out" \
    || fail "no model summary"
grep -Eq "^image classified: [0-9.]+% of the windows" "$tmp/out" || fail "no classified share"
grep -Eq "^run\.mcap +120 +[0-9]+ +[0-9]+ +[0-9]+ +[0-9.]+ +\[" "$tmp/out" \
    || fail "no evaluation table with 120 ground-truth points"
grep -q "^report: $tmp/demo/report.html" "$tmp/out" || fail "no report path"
for f in run.mcap truth.csv outputs.mcap points.csv report.html; do
    [ -s "$tmp/demo/$f" ] || fail "missing $f"
done
"$tool" replay "$tmp/demo/run.mcap" --verify >/dev/null || fail "the demo's log does not replay"
echo "PASS: demo wrote and verified 30 frames, evaluated 120 ground-truth points"
