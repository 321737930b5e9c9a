#!/bin/bash
# travlearn label in a real window: an Xvfb display, key presses sent with
# xdotool, the ground-truth file checked after each one, and the screen
# (Xvfb's -fbdir file) checked for the judged pixel. Covers labels, undo (the
# file rewritten), next/previous frame, go to frame, next/previous point, a
# pixel labelled again, save and quit, resume, a crash (kill -9) losing
# nothing, a last line without newline (issue 13, defect 3), closing the
# window (through the window manager's message, and destroyed under Qt),
# a failed start leaving no file, --points with eval's kappa, and the judged
# pixel visible on the screen at 64 x 48 (enlarged) and 1280 x 720 (shrunk).
# Skips (77) without Xvfb, xdotool, node or the tool.
set -u

TOOL=${TL_TOOL:-${TL_BUILD_DIR:-.}/travlearn}
SRC=${TL_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
XCLOSE=${TL_BUILD_DIR:-.}/test/tools/tl_xclose
if [ ! -x "$TOOL" ]; then echo "SKIP: no travlearn tool at $TOOL"; exit 77; fi
for prog in Xvfb xdotool node; do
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

fail() { echo "FAIL: $*"; echo "--- $CSV:"; cat "$CSV" 2>/dev/null; echo "--- label output:"; cat "$T"/label*.out 2>/dev/null; exit 1; }

# A small log: 4 frames of 64 x 48, and its frames as PNG files.
mkdir "$T/png"
"$TOOL" sim --scenario fences --seed 2 --frames 4 --size 64x48 --out "$T/small.mcap" \
    --png-dir "$T/png" >"$T/sim.out" 2>&1 \
    || { cat "$T/sim.out"; echo "SKIP: travlearn sim could not make a log"; exit 77; }

# Xvfb picks a free display itself and tells us its number; its screen is
# a file we can read (-fbdir).
mkdir "$T/fb"
exec 3>"$T/display"
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp -fbdir "$T/fb" >"$T/xvfb.out" 2>&1 &
XVFB_PID=$!
exec 3>&-
for _ in $(seq 100); do [ -s "$T/display" ] && break; sleep 0.1; done
[ -s "$T/display" ] || { cat "$T/xvfb.out"; echo "SKIP: Xvfb did not start"; exit 77; }
export DISPLAY=":$(head -1 "$T/display")"
export XDG_RUNTIME_DIR="$T/xdg"
mkdir -m 700 "$XDG_RUNTIME_DIR"
unset QT_QPA_PLATFORM WAYLAND_DISPLAY

CSV=$T/lab.csv
LOG=$T/small.mcap
rows() { if [ -f "$CSV" ]; then echo $(( $(wc -l <"$CSV") - 1 )); else echo -1; fi; }
wait_rows() { # N: wait until the file holds N records
    for _ in $(seq 150); do [ "$(rows)" = "$1" ] && return 0; sleep 0.1; done
    fail "expected $1 records, found $(rows)"
}
start_label() { # NAME [OPTIONS...]: start a labelling session and wait for its window
    local name=$1; shift
    OUT=$T/label_$name.out
    "$TOOL" label "$LOG" --out "$CSV" --labeler gui --verbose "$@" >"$OUT" 2>&1 &
    LABEL_PID=$!
    WIN=$(timeout 30 xdotool search --sync --name '^travlearn label$' | head -1)
    [ -n "$WIN" ] || fail "no window appeared"
    # keys only once the frame is shown (--verbose says so)
    for _ in $(seq 300); do grep -q '^window: showing' "$OUT" && break; sleep 0.1; done
    grep -q '^window: showing' "$OUT" || fail "the window never showed a frame"
    xdotool windowfocus --sync "$WIN" 2>/dev/null || true
}
# One key at a time, each waited for: --verbose prints a line per key read,
# and highgui keeps only one pending key (two sent at once lose one).
key() {
    local k n
    for k in "$@"; do
        n=$(grep -c '^key ' "$OUT")
        xdotool key --clearmodifiers "$k"
        for _ in $(seq 150); do [ "$(grep -c '^key ' "$OUT")" -gt "$n" ] && break; sleep 0.1; done
        [ "$(grep -c '^key ' "$OUT")" -gt "$n" ] || fail "key $k was not read"
    done
}
# q ends the session: no line to wait for, so q again while it runs
quit_key() {
    local i
    for i in 1 2 3; do
        xdotool key --clearmodifiers q
        for _ in $(seq 50); do kill -0 "$LABEL_PID" 2>/dev/null || return 0; sleep 0.1; done
    done
}
wait_exit() { # expected status
    # 60 s: under AddressSanitizer on a loaded 2-core machine noticing a
    # destroyed window has taken over 20 s (the check is that it quits)
    for _ in $(seq 600); do kill -0 "$LABEL_PID" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$LABEL_PID" 2>/dev/null && fail "travlearn label did not quit"
    wait "$LABEL_PID"; local st=$?
    LABEL_PID=
    [ "$st" = "$1" ] || fail "travlearn label exited with $st, expected $1"
}
# the judged pixel on the screen: wait until the window is drawn, then keep
# that screen for the check once the key press tells us which pixel it was
snap() { # FILE
    for _ in $(seq 100); do
        cp "$T/fb/Xvfb_screen0" "$1"
        node "$SRC/test/tools/gui_screen.js" ready "$1" && return 0
        sleep 0.2
    done
    fail "the crosshairs never appeared on the screen"
}
check_screen() { # SNAP FRAME.png exact|shrunk: the pixel is the last record's
    local x y
    x=$(tail -1 "$CSV" | cut -d, -f2); y=$(tail -1 "$CSV" | cut -d, -f3)
    node "$SRC/test/tools/gui_screen.js" check "$1" "$2" "$x" "$y" "$3" || fail "the judged pixel is not visible"
}
row() { sed -n "$(( $1 + 1 ))p" "$CSV"; }          # record N (1-based)
pixel() { row "$1" | cut -d, -f1-3; }              # its frame,x,y

# ---- a failed start leaves no file ----
"$TOOL" label "$LOG" --out "$T/none.csv" --points "$T/missing.csv" >"$T/label_bad.out" 2>&1
[ $? = 1 ] || fail "a missing --points file did not fail"
env -u DISPLAY "$TOOL" label "$LOG" --out "$T/none.csv" >"$T/label_nodisp.out" 2>&1
[ $? = 1 ] || fail "no display did not fail"
grep -q DISPLAY "$T/label_nodisp.out" || fail "no display: the message does not say why"
[ ! -e "$T/none.csv" ] || fail "a failed start left $T/none.csv"

# ---- session 1: label, undo, next frame, quit; the pixel on the screen ----
start_label one --points-per-frame 2 --seed 5
snap "$T/shot1.xwd"
# the frame is scaled up to fit the window (64 x 48 -> about 960 x 720)
GEOM=$(xdotool getwindowgeometry "$WIN" | sed -n 's/.*Geometry: //p')
[ "${GEOM%x*}" -ge 640 ] && [ "${GEOM#*x}" -ge 480 ] || fail "window $GEOM: frame not scaled to fit"
[ "$(rows)" = -1 ] || fail "the file exists before the first label"
key g; wait_rows 1
head -1 "$CSV" | grep -qx 'frame,x,y,label,labeler' || fail "no header"
check_screen "$T/shot1.xwd" "$T/png/frame_00000.png" exact
key o; wait_rows 2
key u; wait_rows 3
tail -1 "$CSV" | grep -q '^1,[0-9]*,[0-9]*,U,gui$' || fail "third record is not frame 1, U"
key BackSpace; wait_rows 2
grep -q ',U,' "$CSV" && fail "undo left the U record"
key o; wait_rows 3
key n                    # skip frame 1's second point
key g; wait_rows 4
quit_key; wait_exit 0
grep -q 'labels by gui saved' "$T/label_one.out" || fail "no save message"

# frames 0 0 1 2, labels G O O G, all by gui, pixels inside 64 x 48
[ "$(cut -d, -f1 "$CSV" | tail -n +2 | tr '\n' ' ')" = "0 0 1 2 " ] || fail "frames"
[ "$(cut -d, -f4 "$CSV" | tail -n +2 | tr '\n' ' ')" = "G O O G " ] || fail "labels"
awk -F, 'NR > 1 && ($5 != "gui" || $2 >= 64 || $3 >= 48) { bad = 1 } END { exit bad }' \
    "$CSV" || fail "labeler or pixel out of range"
[ "$(sed -n 2p "$CSV" | cut -d, -f2,3)" != "$(sed -n 3p "$CSV" | cut -d, -f2,3)" ] \
    || fail "the two points of frame 0 are the same pixel"

# ---- session 2: resume at frame 2's second point; a crash loses nothing ----
start_label two --points-per-frame 2 --seed 5
grep -q 'resuming gui after 4 labels, at frame 2 point 2' "$T/label_two.out" \
    || fail "did not resume after the 4 labels"
key u; wait_rows 5
tail -1 "$CSV" | grep -q '^2,[0-9]*,[0-9]*,U,gui$' || fail "resumed record is not frame 2, U"
kill -9 "$LABEL_PID"; wait "$LABEL_PID" 2>/dev/null; LABEL_PID=
[ "$(rows)" = 5 ] || fail "the crash lost records"
cp "$CSV" "$T/after_crash.csv"

# ---- session 3: resume after the crash at frame 3, quit at once ----
start_label three --points-per-frame 2 --seed 5
grep -q 'resuming gui after 5 labels, at frame 3 point 1' "$T/label_three.out" \
    || fail "did not resume after the crash"
quit_key; wait_exit 0
cmp -s "$CSV" "$T/after_crash.csv" || fail "quitting changed the file"

# ---- session 4 (issue 13, defect 3): a file whose last line has no newline ----
# (an editor or another tool saved it so): the next record starts a line of its own
printf '%s' "$(cat "$CSV")" >"$T/lab_nonl.csv"
mv "$T/lab_nonl.csv" "$CSV"
[ "$(tail -c 1 "$CSV" | od -An -c | tr -d ' ')" != '\n' ] || fail "the test file still ends in a newline"
start_label four --points-per-frame 2 --seed 5
grep -q 'resuming gui after 5 labels, at frame 3 point 1' "$T/label_four.out" \
    || fail "did not resume the file without a final newline"
key g; wait_rows 6
quit_key; wait_exit 0
tail -1 "$CSV" | grep -q '^3,[0-9]*,[0-9]*,G,gui$' || fail "the record after a line without newline is not a row of its own"
head -6 "$CSV" | cmp -s - "$T/after_crash.csv" || fail "the rows before the resumed record changed"

# ---- session 5: previous frame, a pixel labelled again, go to frame, points ----
# records: 1-2 frame 0, 3 frame 1 (its second point skipped), 4-5 frame 2, 6 frame 3
F2B=$(pixel 5)                                  # frame 2's second point, labelled U
start_label five --points-per-frame 2 --seed 5
grep -q 'resuming gui after 6 labels, at frame 3 point 2' "$T/label_five.out" || fail "session 5 resume"
key p                    # frame 2: both labelled, so its first point
key Right                # its second point
key o; wait_rows 6       # labelled again: the U row goes, the O row is last
[ "$(tail -1 "$CSV")" = "$F2B,O,gui" ] || fail "the pixel labelled again is not the last row with O"
[ "$(grep -c "^$F2B," "$CSV")" = 1 ] || fail "the pixel labelled again has two rows"
key j 9 Return           # no frame 9: nothing moves
key j 1 Return           # frame 1, at the point skipped in session 1
key g; wait_rows 7
F1B=$(pixel 7)
[ "${F1B%%,*}" = 1 ] && [ "$F1B" != "$(pixel 3)" ] || fail "go to frame 1 did not land on its unlabelled point"
key Left                 # back to that point (the carry went to frame 2)
key u; wait_rows 7
[ "$(tail -1 "$CSV")" = "$F1B,U,gui" ] || fail "left arrow did not go back to the previous point"
key End                  # a key with no meaning does nothing (once read as a letter)
key Prior                # page up: previous frame (frame 1)
key Next Next            # page down twice: frame 3
key g; wait_rows 8
tail -1 "$CSV" | grep -q '^3,[0-9]*,[0-9]*,G,gui$' || fail "page up/down did not go to frame 3"
cp "$CSV" "$T/before_close.csv"

# ---- session 6: closing the window ends the session, nothing lost ----
if [ -x "$XCLOSE" ]; then
    # Qt now and then drops a WM_DELETE_WINDOW (a bare OpenCV window does
    # too, about 1 in 8 here): send it again, as a person clicks again
    for _ in 1 2 3 4 5; do
        "$XCLOSE" "$WIN" || fail "tl_xclose"
        for _ in $(seq 20); do kill -0 "$LABEL_PID" 2>/dev/null || break; sleep 0.1; done
        kill -0 "$LABEL_PID" 2>/dev/null || break
    done
    wait_exit 0
    grep -q 'saved (the window was closed)' "$T/label_five.out" || fail "no close message"
    cmp -s "$CSV" "$T/before_close.csv" || fail "closing changed the file"
else
    echo "note: no tl_xclose helper (libxcb headers missing): the window manager's close is not tried"
    quit_key; wait_exit 0
fi
# destroyed under Qt (xdotool windowclose destroys the X window): the
# process used to outlive it
start_label six --points-per-frame 2 --seed 5
xdotool windowclose "$WIN"
wait_exit 0
grep -q 'saved (the window was closed)' "$T/label_six.out" || fail "no close message after the window was destroyed"
cmp -s "$CSV" "$T/before_close.csv" || fail "destroying the window changed the file"

# the labelled file is ground truth the evaluation reads
"$TOOL" eval "$LOG" "$CSV" >"$T/eval.out" 2>&1 || { cat "$T/eval.out"; fail "eval of the labels"; }
grep -Eq '^small\.mcap +8 +7 ' "$T/eval.out" || { cat "$T/eval.out"; fail "eval does not count 8 points, 7 usable"; }

# ---- session 7: --points, the simulator's own pixels; eval's kappa ----
"$TOOL" sim --scenario fences --seed 2 --frames 4 --size 64x48 --out "$T/pts.mcap" \
    --gt "$T/sim.csv" --gt-points 2 >"$T/sim2.out" 2>&1 || { cat "$T/sim2.out"; fail "sim --gt"; }
LOG=$T/pts.mcap
CSV=$T/both.csv
cp "$T/sim.csv" "$CSV"
start_label seven --points "$CSV"
grep -q '8 rows of other labellers kept; gui starts at frame 0' "$T/label_seven.out" \
    || fail "--points: the simulator's rows are not kept"
n=8
for k in g o u g g o g o; do key "$k"; n=$((n + 1)); wait_rows $n; done
key g                    # every point is labelled: nothing more is recorded
quit_key; wait_exit 0
[ "$(rows)" = 16 ] || fail "a label was recorded past the last point"
# the person's pixels are the simulator's, frame by frame, in its order
[ "$(awk -F, '$5 == "sim" { print $1 "," $2 "," $3 }' "$CSV")" = \
  "$(awk -F, '$5 == "gui" { print $1 "," $2 "," $3 }' "$CSV")" ] || fail "--points: other pixels than the simulator's"
"$TOOL" eval "$LOG" "$CSV" >"$T/eval2.out" 2>&1 || { cat "$T/eval2.out"; fail "eval of --points labels"; }
grep -Eq '^pts\.mcap +sim / gui +8 +[0-9.]+ +(-?[0-9]\.[0-9]{3}|n/a)$' "$T/eval2.out" \
    || { cat "$T/eval2.out"; fail "eval does not compare gui with sim on their 8 points"; }
start_label eight --points "$CSV"
grep -q 'resuming gui after 8 labels: every point is labelled' "$T/label_eight.out" || fail "resume when all are labelled"
quit_key; wait_exit 0

# ---- session 8: 1280 x 720, shown shrunk: the pixel in the zoom inset ----
"$TOOL" sim --scenario fences --seed 3 --frames 1 --size 1280x720 --out "$T/big.mcap" \
    --png-dir "$T/png" >"$T/sim3.out" 2>&1 || { cat "$T/sim3.out"; fail "sim 1280x720"; }
LOG=$T/big.mcap
CSV=$T/big.csv
start_label nine
snap "$T/shot2.xwd"
key o; wait_rows 1
check_screen "$T/shot2.xwd" "$T/png/frame_00000.png" shrunk
quit_key; wait_exit 0

echo "PASS: labelled with undo, next/previous frame and point, go to frame, relabel, resume," \
     "a crash, a file without a final newline, window close, --points with kappa; the judged" \
     "pixel visible at 64x48 and 1280x720"
exit 0
