#!/bin/bash
# What the commands promise on their command line (issue 11's CLI bullets
# and issue 13 defects 7, 8, 9): a file with no frames refused by replay and
# eval, a truncated log scored by eval (exit 3), the same result refused by
# --merge, replay's per-frame lines only off a terminal, replay --verify's
# exit codes on a damaged log, info's rates and dates, import's number
# checks and help, bench's failed start (no leak: the ASan tree runs this).
set -u
. "$(dirname "$0")/../lib/tool.sh"
skip_unless_golden_capacities
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
expect() { # expect CODE TEXT...: $rc and $tmp/o
    local want=$1
    shift
    [ "$rc" -eq "$want" ] || fail "exit $rc, wanted $want: $(head -c 800 "$tmp/o")"
    for t in "$@"; do
        grep -qF -- "$t" "$tmp/o" || fail "output lacks '$t': $(head -c 800 "$tmp/o")"
    done
}
lacks() { # lacks TEXT...: not in $tmp/o
    for t in "$@"; do
        grep -qF -- "$t" "$tmp/o" && fail "output has '$t': $(head -c 800 "$tmp/o")"
    done
    return 0
}
L=$tmp/L.mcap
cp "$golden_log" "$L"
size=$(wc -c <"$L")

# ---- a file with no frames: the outputs of a replay ----
run replay "$L" --out "$tmp/out.mcap" >/dev/null 2>&1 || fail "replay --out failed"
run replay "$tmp/out.mcap" >"$tmp/o" 2>&1; rc=$?
expect 1 "holds no frames: it is the outputs of a replay (travlearn replay --out), not a log"
run sim --scenario fences --seed 1 --frames 10 --size 64x48 --out "$tmp/S.mcap" \
    --gt "$tmp/G.csv" >/dev/null 2>&1 || fail "sim failed"
run eval "$tmp/out.mcap" "$tmp/G.csv" >"$tmp/o" 2>&1; rc=$?
expect 1 "holds no frames: it is the outputs of a replay"

# ---- eval on a truncated log: its recovered frames, exit 3 ----
s=$(wc -c <"$tmp/S.mcap")
head -c $((s / 2)) "$tmp/S.mcap" >"$tmp/cut.mcap"
run eval "$tmp/cut.mcap" "$tmp/G.csv" --json "$tmp/cut.json" >"$tmp/o" 2>&1; rc=$?
expect 3 "warning: $tmp/cut.mcap is truncated: scoring the" "ground-truth rows of frames the log lost are not scored" \
    "cut.mcap" "results: $tmp/cut.json"
grep -Eq '^cut\.mcap +[0-9]+ +[0-9]+ ' "$tmp/o" || fail "no table row for the truncated log"

# ---- eval --merge: the same result twice ----
run eval "$tmp/S.mcap" "$tmp/G.csv" --json "$tmp/a.json" >/dev/null 2>&1 || fail "eval --json failed"
cp "$tmp/a.json" "$tmp/copy.json"
run eval --merge "$tmp/a.json" "$tmp/cut.json" >"$tmp/o" 2>&1; rc=$?
expect 0
for twice in "$tmp/a.json $tmp/a.json" "$tmp/a.json $tmp/cut.json $tmp/copy.json"; do
    # shellcheck disable=SC2086
    run eval --merge $twice >"$tmp/o" 2>&1; rc=$?
    expect 1 "that an earlier results file already gave: merging them again would count their points twice"
done

# ---- replay: a line per frame off a terminal (scripts) or with --verbose ----
run replay "$L" >"$tmp/o" 2>&1; rc=$?
expect 0 "frame 0 output 0x" "replayed 8 frames"
run replay "$L" -q >"$tmp/o" 2>&1; rc=$?
expect 0 "replayed 8 frames"
lacks "frame 0 output"
if command -v script >/dev/null; then
    # stdout a terminal: the summary only
    script -qec "${TL_EMULATOR:-} $tool replay $L" /dev/null >"$tmp/o" 2>&1; rc=$?
    expect 0 "replayed 8 frames"
    lacks "frame 0 output"
    script -qec "${TL_EMULATOR:-} $tool replay $L --verbose" /dev/null >"$tmp/o" 2>&1; rc=$?
    expect 0 "frame 7 output 0x" "replayed 8 frames"
else
    echo "note: no script(1): replay on a terminal is not checked"
fi

# ---- issue 13 defect 7: replay --verify on a damaged log ----
cp "$L" "$tmp/flip.mcap"
printf '\xff' | dd of="$tmp/flip.mcap" bs=1 seek=$((size / 2)) conv=notrunc status=none
# (the golden log, format 3: the middle byte is in frame 4's chunk)
run replay "$tmp/flip.mcap" --verify >"$tmp/o" 2>&1; rc=$?
expect 3 "verified 4 frames: digests equal the log's" "reading stopped at byte"
run replay "$tmp/flip.mcap" --verify --on-corrupt skip >"$tmp/o" 2>&1; rc=$?
expect 3 "verified 4 frames: digests equal the log's" \
    "not verified: 3 frames after frame 4, which was lost (a damaged chunk, skipped)" \
    "replayed 7 frames"
lacks "digests differ" "verify failed"

# ---- info: a rate per topic, dates in UTC ----
run info "$L" >"$tmp/o" 2>&1; rc=$?
expect 0 "dates:       2023-11-14 22:13:20.000 .. 2023-11-14 22:13:20.700 UTC"
grep -Eq '^  /travlearn/frame_input +travlearn_msgs/msg/FrameInput +8 messages +10\.00 Hz$' "$tmp/o" ||
    fail "no rate for /travlearn/frame_input: $(grep frame_input "$tmp/o")"
run info "$tmp/S.mcap" >"$tmp/o" 2>&1; rc=$?
expect 0 "dates:"

# ---- issue 13 defect 8: import's numbers are checked against their range ----
for v in -5 0 1e308 nan; do
    run import --folder "$tmp" --camera-info "$tmp/x.yaml" --depth-scale "$v" --out "$tmp/i.mcap" \
        >"$tmp/o" 2>&1; rc=$?
    case $v in
    nan) expect 2 "bad --depth-scale 'nan': expected a number" ;;
    *) expect 2 "--depth-scale $v is out of range: expected more than 0 and at most 1000000" ;;
    esac
done
lacks "is required"
# import --help names only files that exist
run import --help >"$tmp/o" 2>&1; rc=$?
expect 0 "--depth-scale S"
for f in $(grep -Eo '(docs|port|tools)/[A-Za-z0-9_/.-]+\.md' "$tmp/o"); do
    [ -f "$src/$f" ] || fail "import --help points at $f, which does not exist"
done

# ---- issue 13 defect 9: bench's failed start frees what it allocated ----
run bench --frames 1 --size 8x8 >"$tmp/o" 2>&1; rc=$?
expect 1 "travlearn bench: 8x8: tl_init: invalid config: field image_width"

if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: no-frame files refused, truncated logs scored (exit 3), duplicate results refused," \
    "replay's lines and --verify codes, info's rates and dates, import's ranges, bench's error path"
