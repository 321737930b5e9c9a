#!/bin/bash
# The report draws every window of a frame inside the frame: on a grid
# whose height is not a whole number of windows (160 x 100 with 8 px
# windows: the top row overlaps the one below it), the top row's rectangle
# starts at win_top; it was placed at 16 - 8 rows computed unsigned, i.e.
# at y = 4294967292, and the top row was never drawn.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../../lib/tool.sh"

run sim --scenario fences --seed 4 --frames 12 --size 160x100 --out "$tmp/g.mcap" \
    --gt "$tmp/g.csv" --gt-points 8 >"$tmp/sim.out" 2>&1 || { cat "$tmp/sim.out"; fail "sim"; }
run eval "$tmp/g.mcap" "$tmp/g.csv" --report "$tmp/g.html" -q >"$tmp/eval.out" 2>&1 \
    || { cat "$tmp/eval.out"; fail "eval --report"; }
# Per frame (one svg each): every window rectangle lies within its viewBox,
# and some rectangle starts at the top (the grid reaches row 0 here).
awk '
    /<figure class="frame"/ { infig = 1; top = 0 }
    infig && match($0, /viewBox="0 0 [0-9]+ [0-9]+"/) {
        split(substr($0, RSTART, RLENGTH), v, /[ "]/); W = v[4]; H = v[5]
    }
    infig {
        s = $0
        while (match(s, /<rect x="[0-9]+" y="[0-9]+" width="[0-9]+" height="[0-9]+"/)) {
            split(substr(s, RSTART, RLENGTH), a, "\"")
            if (a[2] + a[6] > W || a[4] + a[8] > H) { print "outside: " substr(s, RSTART, RLENGTH) " in " W "x" H; bad++ }
            if (a[4] == 0) top = 1
            s = substr(s, RSTART + RLENGTH)
        }
    }
    /<\/figure>/ && infig { infig = 0; frames++; if (!top) { print "no window at the top of a frame"; bad++ } }
    END { if (frames == 0) { print "no frame in the report"; bad++ } exit bad > 0 }
' "$tmp/g.html" || fail "window rectangles outside their frame"
[ "$fails" -eq 0 ] && echo "report_grid: ok"
exit "$fails"
