#!/bin/bash
# The output policy of every command that writes (port.h, issue 13 defects
# 1, 2 and 6, issue 11): no output over an input or over another output
# (also through links), a device, FIFO or link target never replaced by a
# file, and a failed run leaving the old file whole and nothing behind
# (a full disk: /dev/full, or a file size limit reached half-way).
set -u
. "$(dirname "$0")/../lib/tool.sh"
skip_unless_golden_capacities
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# expect CODE TEXT...: the last command's exit code ($rc) and output ($tmp/o)
expect() {
    local want=$1
    shift
    [ "$rc" -eq "$want" ] || fail "exit $rc, wanted $want: $(head -c 600 "$tmp/o")"
    for t in "$@"; do
        grep -qF -- "$t" "$tmp/o" || fail "output lacks '$t': $(head -c 600 "$tmp/o")"
    done
}
same() { cmp -s "$1" "$2" || fail "$1 changed"; }
no_partial() {
    local left
    left=$(find "$tmp" -name '*partial*' | head -3)
    [ -z "$left" ] || fail "temporary files left behind: $left"
}
sim_small() { run sim --scenario fences --seed 1 --frames 3 --size 64x48 "$@"; }
# limited KB COMMAND...: the tool with a file size limit of KB kB (SIGXFSZ
# ignored, so write() fails with EFBIG as it would with ENOSPC on a full
# disk); its output through a pipe, which the limit does not cut
limited() {
    local kb=$1
    shift
    (trap '' XFSZ; ulimit -f "$kb"; run "$@") 2>&1 | cat >"$tmp/o"
    rc=${PIPESTATUS[0]}
}

cp "$golden_log" "$tmp/L.mcap"
cp "$golden_log" "$tmp/L.keep"
sim_small --out "$tmp/S.mcap" --gt "$tmp/G.csv" >/dev/null 2>&1 || fail "sim failed"
cp "$tmp/G.csv" "$tmp/G.keep"
echo "old" >"$tmp/X"
cp "$tmp/X" "$tmp/X.keep"

# ---- sim ----
sim_small --out "$tmp/X" --gt "$tmp/X" >"$tmp/o" 2>&1; rc=$?
expect 1 "are the same file: two outputs cannot share one"
same "$tmp/X" "$tmp/X.keep"
ln -s "$tmp/X" "$tmp/Xlink"
sim_small --out "$tmp/X" --gt "$tmp/Xlink" >"$tmp/o" 2>&1; rc=$?
expect 1 "are the same file"
same "$tmp/X" "$tmp/X.keep"
# --gt to /dev/null, a FIFO, a link: written in place / through, never replaced
sim_small --out "$tmp/n.mcap" --gt /dev/null >"$tmp/o" 2>&1; rc=$?
expect 0 "ground truth: /dev/null"
[ -c /dev/null ] || fail "/dev/null is no longer a device"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from_fifo.csv" &
reader=$!
sim_small --out "$tmp/f.mcap" --gt "$tmp/fifo" >"$tmp/o" 2>&1; rc=$?
wait "$reader"
expect 0
[ -p "$tmp/fifo" ] || fail "the FIFO was replaced"
cmp -s "$tmp/from_fifo.csv" "$tmp/G.csv" || fail "the FIFO's reader got other bytes than --gt to a file"
echo "old truth" >"$tmp/truth_target.csv"
ln -s "$tmp/truth_target.csv" "$tmp/truth_link.csv"
sim_small --out "$tmp/l.mcap" --gt "$tmp/truth_link.csv" >"$tmp/o" 2>&1; rc=$?
expect 0
[ -L "$tmp/truth_link.csv" ] || fail "the link was replaced by a file"
cmp -s "$tmp/truth_target.csv" "$tmp/G.csv" || fail "the link's file does not hold the truth"
ln -s "$tmp/nowhere.csv" "$tmp/dangling.csv"
sim_small --out "$tmp/d.mcap" --gt "$tmp/dangling.csv" >"$tmp/o" 2>&1; rc=$?
expect 1 "a symbolic link to a missing file"
[ -L "$tmp/dangling.csv" ] || fail "the dangling link was replaced"
# a full disk: /dev/full stays a device, and the log beside it is not replaced
if [ -c /dev/full ]; then
    cp "$tmp/X.keep" "$tmp/X"
    sim_small --out "$tmp/X" --gt /dev/full >"$tmp/o" 2>&1; rc=$?
    expect 1 "/dev/full: write failed: No space left on device"
    [ -c /dev/full ] || fail "/dev/full is no longer a device"
    same "$tmp/X" "$tmp/X.keep"
    sim_small --out /dev/full >"$tmp/o" 2>&1; rc=$?
    expect 1 "No space left on device"
    [ -c /dev/full ] || fail "/dev/full is no longer a device"
fi
# a disk that fills half-way
limited 120 sim --scenario fences --seed 1 --frames 20 --out "$tmp/X" --gt "$tmp/G2.csv"
expect 1 "File too large"
same "$tmp/X" "$tmp/X.keep"
[ -e "$tmp/G2.csv" ] && fail "a failed sim left $tmp/G2.csv"
no_partial

# ---- replay ----
run replay "$tmp/L.mcap" --out "$tmp/L.mcap" >"$tmp/o" 2>&1; rc=$?
expect 1 "--out $tmp/L.mcap is the same file as LOG $tmp/L.mcap: refusing to write over an input"
same "$tmp/L.mcap" "$tmp/L.keep"
ln "$tmp/L.mcap" "$tmp/L.hard"
ln -s "$tmp/L.mcap" "$tmp/L.soft"
for o in "$tmp/L.hard" "$tmp/L.soft" "$tmp/./L.mcap"; do
    run replay "$tmp/L.mcap" --out "$o" >"$tmp/o" 2>&1; rc=$?
    expect 1 "is the same file as LOG"
done
printf 'window = 16\n' >"$tmp/c.cfg"
cp "$tmp/c.cfg" "$tmp/c.keep"
run replay "$tmp/L.mcap" --config "$tmp/c.cfg" --out "$tmp/c.cfg" >"$tmp/o" 2>&1; rc=$?
expect 1 "is the same file as --config"
same "$tmp/c.cfg" "$tmp/c.keep"
same "$tmp/L.mcap" "$tmp/L.keep"
if [ -c /dev/full ]; then
    run replay "$tmp/L.mcap" --out /dev/full >"$tmp/o" 2>&1; rc=$?
    expect 1 "No space left on device"
    [ -c /dev/full ] || fail "/dev/full is no longer a device"
fi
run replay "$tmp/L.mcap" --out "$tmp/R.mcap" >/dev/null 2>&1 || fail "replay --out failed"
cp "$tmp/R.mcap" "$tmp/R.keep"
limited 40 replay "$tmp/L.mcap" --out "$tmp/R.mcap"
expect 1 "R.mcap" "File too large"
grep -q partial "$tmp/o" && fail "the message names the temporary file: $(cat "$tmp/o")"
same "$tmp/R.mcap" "$tmp/R.keep"
no_partial

# ---- eval ----
for opt in --out --json --report; do
    run eval "$tmp/S.mcap" "$tmp/G.csv" $opt "$tmp/G.csv" >"$tmp/o" 2>&1; rc=$?
    expect 1 "$opt $tmp/G.csv is the same file as input $tmp/G.csv"
    same "$tmp/G.csv" "$tmp/G.keep"
    run eval "$tmp/S.mcap" "$tmp/G.csv" $opt "$tmp/S.mcap" >"$tmp/o" 2>&1; rc=$?
    expect 1 "refusing to write over an input"
done
run eval "$tmp/S.mcap" "$tmp/G.csv" --json "$tmp/r.out" --report "$tmp/r.out" >"$tmp/o" 2>&1; rc=$?
expect 1 "are the same file"
[ -e "$tmp/r.out" ] && fail "eval wrote $tmp/r.out"
run eval "$tmp/S.mcap" "$tmp/G.csv" --json "$tmp/r1.json" >/dev/null 2>&1 || fail "eval --json failed"
cp "$tmp/r1.json" "$tmp/r1.keep"
run eval --merge "$tmp/r1.json" --json "$tmp/r1.json" >"$tmp/o" 2>&1; rc=$?
expect 1 "is the same file as input"
same "$tmp/r1.json" "$tmp/r1.keep"
# all or nothing: a full disk under one output leaves none of them
if [ -c /dev/full ]; then
    run eval "$tmp/S.mcap" "$tmp/G.csv" --out "$tmp/p.csv" --json /dev/full \
        --report "$tmp/rep.html" >"$tmp/o" 2>&1; rc=$?
    expect 1 "/dev/full: write failed: No space left on device"
    [ -e "$tmp/p.csv" ] && fail "eval left --out although --json failed"
    [ -e "$tmp/rep.html" ] && fail "eval left --report although --json failed"
fi
limited 2 eval "$tmp/S.mcap" "$tmp/G.csv" --json "$tmp/r1.json" --report "$tmp/rep.html"
expect 1 "File too large"
same "$tmp/r1.json" "$tmp/r1.keep"
[ -e "$tmp/rep.html" ] && fail "a failed eval left its report"
no_partial

# ---- label (refused before any window opens) ----
run label "$tmp/L.mcap" --out "$tmp/L.mcap" >"$tmp/o" 2>&1; rc=$?
expect 1 "--out $tmp/L.mcap is the same file as LOG"
same "$tmp/L.mcap" "$tmp/L.keep"

# ---- import (issue 13 defect 1: import --bag B --out B deleted B) ----
run import --bag "$tmp/L.mcap" --out "$tmp/L.mcap" >"$tmp/o" 2>&1; rc=$?
expect 1 "--out $tmp/L.mcap is the same file as --bag $tmp/L.mcap"
same "$tmp/L.mcap" "$tmp/L.keep"
run import --bag "$tmp/L.mcap" --out "$tmp/L.soft" >"$tmp/o" 2>&1; rc=$?
expect 1 "is the same file as --bag"
same "$tmp/L.mcap" "$tmp/L.keep"
mkdir -p "$tmp/folder/color" "$tmp/folder/depth"
printf 'image_width: 64\n' >"$tmp/cam.yaml"
run import --folder "$tmp/folder" --camera-info "$tmp/cam.yaml" --depth-scale 1000 \
    --out "$tmp/cam.yaml" >"$tmp/o" 2>&1; rc=$?
expect 1 "is the same file as --camera-info"
[ "$(cat "$tmp/cam.yaml")" = "image_width: 64" ] || fail "the camera info changed"
# a failed import leaves no log (the bag has no depth images)
run import --bag "$tmp/L.mcap" --out "$tmp/I.mcap" >"$tmp/o" 2>&1; rc=$?
[ "$rc" -eq 1 ] || fail "import of a bag without depth exited $rc"
[ -e "$tmp/I.mcap" ] && fail "a failed import left $tmp/I.mcap"
no_partial

# ---- demo: its files in DIR may be links to each other ----
mkdir "$tmp/demo"
ln -s run.mcap "$tmp/demo/outputs.mcap"
run demo --frames 3 --dir "$tmp/demo" >"$tmp/o" 2>&1; rc=$?
expect 1 "the outputs $tmp/demo/outputs.mcap is the same file as the log $tmp/demo/run.mcap"
no_partial

if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: no command writes over an input, replaces a device, FIFO or link, or leaves a" \
    "partial file"
