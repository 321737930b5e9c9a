#!/bin/bash
# `travlearn replay` and `travlearn info` on damaged input: truncated and
# corrupted copies of the golden log, bad config files, bad usage.
set -u
. "$(dirname "$0")/../lib/tool.sh"
skip_unless_golden_capacities
log=$golden_log

# Where the frames' chunks end, from info on the intact log is not exposed:
# cut in the middle of the file, which lands inside some frame.
size=$(wc -c <"$log")
head -c $((size / 2)) "$log" >"$tmp/cut.mcap"
run replay "$tmp/cut.mcap" --verify >"$tmp/o" 2>&1
expect 3 $? "$tmp/o" "log truncated: recovered " "reading stopped at byte "
n=$(grep -c '^frame ' "$tmp/o")
[ "$n" -ge 1 ] && [ "$n" -lt 8 ] || fail "truncated replay printed $n frames"
# The recovered frames' digests are the golden ones.
grep '^frame ' "$tmp/o" | diff -q - <(head -n "$n" "$src/test/golden/scenario8.digests") >/dev/null ||
    fail "recovered frames' digests differ from the golden ones"
run info "$tmp/cut.mcap" >"$tmp/o" 2>&1
expect 3 $? "$tmp/o" "recovered: truncated, reading stopped at byte"

# A byte flipped in the middle of the file (inside a frame's chunk).
cp "$log" "$tmp/flip.mcap"
printf '\xff' | dd of="$tmp/flip.mcap" bs=1 seek=$((size / 2)) conv=notrunc status=none
# (stopped at the damage, the frames before it replayed: done but damaged,
# exit 3: issue 13 defect 7)
run replay "$tmp/flip.mcap" >"$tmp/o" 2>&1
expect 3 $? "$tmp/o" "damaged log: frame " "(chunk at byte " "reading stopped at byte"
run replay "$tmp/flip.mcap" --on-corrupt skip >"$tmp/o" 2>&1
expect 3 $? "$tmp/o" "(skipped)" "frames lost"
n=$(grep -c '^frame ' "$tmp/o")
[ "$n" -eq 7 ] || fail "skip mode replayed $n frames, wanted 7"
run info "$tmp/flip.mcap" >"$tmp/o" 2>&1
expect 3 $? "$tmp/o" "damage:" "recovered: damaged"

# Config files: a bad key or value is named with its line; a good one
# replays with a note that the digests will differ.
printf 'window = 16\nwindw = 8\n' >"$tmp/bad.cfg"
run replay "$log" --config "$tmp/bad.cfg" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "bad.cfg:2: unknown key 'windw'"
printf '# study\nmin_points = many\n' >"$tmp/bad2.cfg"
run replay "$log" --config "$tmp/bad2.cfg" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "bad2.cfg:2: key 'min_points': bad value 'many'"
printf 'window = 3\n' >"$tmp/bad3.cfg"
run replay "$log" --config "$tmp/bad3.cfg" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "bad3.cfg:1: key 'window'" "field 'window'"
printf 'window = 8\n' >"$tmp/study.cfg"
run replay "$log" --config "$tmp/study.cfg" --verify >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "digests are expected to differ" "verify failed: frame 0:"
run replay "$log" --config "$tmp/study.cfg" >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "replayed 8 frames"

# Usage and unreadable input.
run replay >"$tmp/o" 2>&1
expect 2 $? "$tmp/o" "usage: travlearn replay"
run replay "$log" --on-corrupt maybe >"$tmp/o" 2>&1
expect 2 $? "$tmp/o" "--on-corrupt takes skip or stop"
run replay "$tmp/none.mcap" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "none.mcap"
echo "not a log" >"$tmp/text.mcap"
run info "$tmp/text.mcap" >"$tmp/o" 2>&1
expect 1 $? "$tmp/o" "text.mcap"
run help >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "replay" "info"
run help replay >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "--on-corrupt"

if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: replay and info handle truncated, corrupt and misconfigured input"
