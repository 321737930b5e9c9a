#!/bin/bash
# scripts/devdata_eval.sh on ../shared/devdata: every folder imports (the
# 1920 x 1200 ones fitted to the capacity, their labels mapped into the
# log's pixels), and one eval run scores all 380 labelled points, 301 of
# them usable, per folder and in total, with the baseline and the confusion
# matrix. Skips when the development data is absent.
set -u
. "$(dirname "$0")/../../lib/tool.sh"
fail() { echo "FAIL: $*"; cat "$tmp/out"; exit 1; }
[ -n "${TL_EMULATOR:-}" ] && { echo "SKIP: not under an emulator"; exit 77; }

bash "$src/scripts/devdata_eval.sh" --build "$(dirname "$tool")" --out "$tmp/dd" >"$tmp/out" 2>&1
rc=$?
[ $rc -eq 77 ] && { cat "$tmp/out"; exit 77; }
[ $rc -eq 0 ] || fail "devdata_eval.sh exited $rc"
grep -Eq "^all \(6 logs\) +380 +301 " "$tmp/out" || fail "not 380 points, 301 usable, in total"
grep -Eq "^kitti_0926_sfnd\.mcap +200 +164 " "$tmp/out" || fail "KITTI: not 200 points, 164 usable"
grep -Eq "^monoforce_husky\.mcap +21 +[0-9.]+ +G " "$tmp/out" || fail "no husky baseline row"
grep -q "^Confusion matrix" "$tmp/out" || fail "no confusion matrix"
for f in rellis_example monoforce_husky monoforce_marv monoforce_tradr; do
    grep -q "1920x1200 -> 1152x720 pixels" "$tmp/dd/$f.import.txt" || fail "$f: labels not mapped to 1152x720"
done
grep -q "960x600 -> 960x600 pixels" "$tmp/dd/rellis_example_960.import.txt" || fail "960: labels moved"
echo "PASS: devdata imported and evaluated: 301 usable points over 6 folders"
