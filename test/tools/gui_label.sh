#!/bin/bash
# travlearn label in a real window: an Xvfb display, key presses sent with
# xdotool, and the ground-truth file checked after each one. Covers labels,
# undo (the file rewritten), next frame, save and quit, resume, and a crash
# (kill -9) losing nothing. Skips (77) without Xvfb, xdotool or the tool.
set -u

TOOL=${TL_TOOL:-${TL_BUILD_DIR:-.}/travlearn}
if [ ! -x "$TOOL" ]; then echo "SKIP: no travlearn tool at $TOOL"; exit 77; fi
for prog in Xvfb xdotool; do
    if ! command -v $prog >/dev/null 2>&1; then echo "SKIP: $prog is not installed"; exit 77; fi
done

T=$(mktemp -d "${TMPDIR:-/tmp}/tl_gui_label.XXXXXX")
XVFB_PID=
LABEL_PID=
cleanup() {
    # only the processes this script started, by their ids
    [ -n "$LABEL_PID" ] && kill "$LABEL_PID" 2>/dev/null
    [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null
    wait 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT

fail() { echo "FAIL: $*"; echo "--- $T/lab.csv:"; cat "$T/lab.csv" 2>/dev/null; echo "--- label output:"; cat "$T"/label*.out 2>/dev/null; exit 1; }

# A small log: 4 frames of 64 x 48.
"$TOOL" sim --scenario fences --seed 2 --frames 4 --size 64x48 --out "$T/small.mcap" >"$T/sim.out" 2>&1 \
    || { cat "$T/sim.out"; echo "SKIP: travlearn sim could not make a log"; exit 77; }

# Xvfb picks a free display itself and tells us its number.
exec 3>"$T/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp >"$T/xvfb.out" 2>&1 &
XVFB_PID=$!
exec 3>&-
for _ in $(seq 100); do [ -s "$T/display" ] && break; sleep 0.1; done
[ -s "$T/display" ] || { cat "$T/xvfb.out"; echo "SKIP: Xvfb did not start"; exit 77; }
export DISPLAY=":$(head -1 "$T/display")"
export XDG_RUNTIME_DIR="$T/xdg"
mkdir -m 700 "$XDG_RUNTIME_DIR"
unset QT_QPA_PLATFORM WAYLAND_DISPLAY

rows() { if [ -f "$T/lab.csv" ]; then echo $(( $(wc -l <"$T/lab.csv") - 1 )); else echo -1; fi; }
wait_rows() { # N: wait until the file holds N records
    for _ in $(seq 150); do [ "$(rows)" = "$1" ] && return 0; sleep 0.1; done
    fail "expected $1 records, found $(rows)"
}
start_label() { # NAME: start a labelling session and wait for its window
    "$TOOL" label "$T/small.mcap" --out "$T/lab.csv" --points-per-frame 2 --seed 5 --labeler gui \
        >"$T/label_$1.out" 2>&1 &
    LABEL_PID=$!
    WIN=$(timeout 30 xdotool search --sync --name '^travlearn label$' | head -1)
    [ -n "$WIN" ] || fail "no window appeared"
    xdotool windowfocus --sync "$WIN" 2>/dev/null || true
}
key() { xdotool key --clearmodifiers "$1"; }
wait_exit() { # expected status
    for _ in $(seq 200); do kill -0 "$LABEL_PID" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$LABEL_PID" 2>/dev/null && fail "travlearn label did not quit"
    wait "$LABEL_PID"; local st=$?
    LABEL_PID=
    [ "$st" = "$1" ] || fail "travlearn label exited with $st, expected $1"
}

# ---- session 1: label, undo, next frame, quit ----
start_label one
wait_rows 0
head -1 "$T/lab.csv" | grep -qx 'frame,x,y,label,labeler' || fail "no header"
# the frame is scaled up to fit the window (64 x 48 -> about 960 x 720)
GEOM=$(xdotool getwindowgeometry "$WIN" | sed -n 's/.*Geometry: //p')
[ "${GEOM%x*}" -ge 640 ] && [ "${GEOM#*x}" -ge 480 ] || fail "window $GEOM: frame not scaled to fit"
key g; wait_rows 1
key o; wait_rows 2
key u; wait_rows 3
tail -1 "$T/lab.csv" | grep -q '^1,[0-9]*,[0-9]*,U,gui$' || fail "third record is not frame 1, U"
key BackSpace; wait_rows 2
grep -q ',U,' "$T/lab.csv" && fail "undo left the U record"
key o; wait_rows 3
key n                    # skip frame 1's second point
key g; wait_rows 4
key q; wait_exit 0
grep -q 'labels by gui saved' "$T/label_one.out" || fail "no save message"

# frames 0 0 1 2, labels G O O G, all by gui, pixels inside 64 x 48
[ "$(cut -d, -f1 "$T/lab.csv" | tail -n +2 | tr '\n' ' ')" = "0 0 1 2 " ] || fail "frames"
[ "$(cut -d, -f4 "$T/lab.csv" | tail -n +2 | tr '\n' ' ')" = "G O O G " ] || fail "labels"
awk -F, 'NR > 1 && ($5 != "gui" || $2 >= 64 || $3 >= 48) { bad = 1 } END { exit bad }' \
    "$T/lab.csv" || fail "labeler or pixel out of range"
[ "$(sed -n 2p "$T/lab.csv" | cut -d, -f2,3)" != "$(sed -n 3p "$T/lab.csv" | cut -d, -f2,3)" ] \
    || fail "the two points of frame 0 are the same pixel"

# ---- session 2: resume at frame 2's second point; a crash loses nothing ----
start_label two
grep -q 'resuming gui after 4 labels, at frame 2 point 2' "$T/label_two.out" \
    || fail "did not resume after the 4 labels"
key u; wait_rows 5
tail -1 "$T/lab.csv" | grep -q '^2,[0-9]*,[0-9]*,U,gui$' || fail "resumed record is not frame 2, U"
kill -9 "$LABEL_PID"; wait "$LABEL_PID" 2>/dev/null; LABEL_PID=
[ "$(rows)" = 5 ] || fail "the crash lost records"
cp "$T/lab.csv" "$T/after_crash.csv"

# ---- session 3: resume after the crash at frame 3, quit at once ----
start_label three
grep -q 'resuming gui after 5 labels, at frame 3 point 1' "$T/label_three.out" \
    || fail "did not resume after the crash"
key q; wait_exit 0
cmp -s "$T/lab.csv" "$T/after_crash.csv" || fail "quitting changed the file"

# ---- session 4 (issue 13, defect 3): a file whose last line has no newline ----
# (an editor or another tool saved it so): the next record starts a line of its own
printf '%s' "$(cat "$T/lab.csv")" >"$T/lab_nonl.csv"
mv "$T/lab_nonl.csv" "$T/lab.csv"
[ "$(tail -c 1 "$T/lab.csv" | od -An -c | tr -d ' ')" != '\n' ] || fail "the test file still ends in a newline"
start_label four
grep -q 'resuming gui after 5 labels, at frame 3 point 1' "$T/label_four.out" \
    || fail "did not resume the file without a final newline"
key g; wait_rows 6
key q; wait_exit 0
tail -1 "$T/lab.csv" | grep -q '^3,[0-9]*,[0-9]*,G,gui$' || fail "the record after a line without newline is not a row of its own"
head -6 "$T/lab.csv" | cmp -s - "$T/after_crash.csv" || fail "the rows before the resumed record changed"

# the labelled file is ground truth the evaluation reads
"$TOOL" eval "$T/small.mcap" "$T/lab.csv" >"$T/eval.out" 2>&1 || { cat "$T/eval.out"; fail "eval of the labels"; }
grep -Eq '^small\.mcap +6 +5 ' "$T/eval.out" || { cat "$T/eval.out"; fail "eval does not count 6 points, 5 usable"; }

echo "PASS: labelled 6 points with undo, next frame, resume, a crash and a file without a final newline; eval read them"
exit 0
