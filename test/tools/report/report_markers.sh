#!/bin/bash
# Every ground-truth point of every frame in the report has a marker a
# person can see, whatever its outcome (U markers used to be invisible).
# A known truth set (the simulator's, with labels flipped and set to U so
# that every outcome occurs) is evaluated with --report and --out; the
# report, with a probe script added to a copy, is laid out in headless
# Chromium: from the DOM, every point of each frame shown (eval --out) has
# a marker at its pixel with its outcome and a size of at least 6 CSS
# pixels, and the legend names every outcome and the unknown windows; from
# two screenshots, with the markers and with them hidden, each marker
# changes the pixels where it is, in its own colour and in its black halo.
# A frame opened by its link (#f0) fills most of the window. Skips (77)
# without chromium, node or the tool.
set -u

TOOL=${TL_TOOL:-${TL_BUILD_DIR:-.}/travlearn}
. "${TL_SOURCE_DIR:-$(dirname "${BASH_SOURCE[0]}")/../../..}/test/lib/chromium.sh"

"$TOOL" sim --scenario fences --seed 4 --frames 24 --size 160x120 --out "$T/m.mcap" \
    --gt "$T/sim.csv" --gt-points 8 >"$T/sim.out" 2>&1 || { cat "$T/sim.out"; fail "sim"; }
# every 5th row's label flipped (wrong classes), every 7th made U
awk -F, -v OFS=, 'NR > 1 && NR % 7 == 0 { $4 = "U" }
                  NR > 1 && NR % 7 && NR % 5 == 0 { $4 = ($4 == "G") ? "O" : ($4 == "O" ? "G" : $4) }
                  { print }' "$T/sim.csv" >"$T/truth.csv"
"$TOOL" eval "$T/m.mcap" "$T/truth.csv" --report "$T/report.html" --report-frames 100 \
    --out "$T/points.csv" -q >"$T/eval.out" 2>&1 || { cat "$T/eval.out"; fail "eval --report"; }
for o in correct not_classified obstacle_for_ground ground_for_obstacle unusable; do
    grep -q ",$o," "$T/points.csv" || fail "the truth set has no point with outcome $o"
done

# the probe: rectangles and data of every marker, figure and legend entry
sed 's|</body>|<script>(function () {\
  const box = (e) => { const b = e.getBoundingClientRect(); return [b.left + scrollX, b.top + scrollY, b.width, b.height]; };\
  const out = { height: document.documentElement.scrollHeight, width: innerWidth, figures: [], marks: [], legend: [] };\
  document.querySelectorAll("figure.frame").forEach((f) => out.figures.push({ id: f.id, log: +f.dataset.log, frame: +f.dataset.frame, svg: box(f.querySelector("svg")) }));\
  document.querySelectorAll("g.pt").forEach((g) => { const s = getComputedStyle(g);\
    out.marks.push({ log: +g.dataset.log, frame: +g.dataset.frame, x: +g.dataset.x, y: +g.dataset.y, outcome: g.dataset.outcome,\
      colour: g.dataset.colour, box: box(g), shown: s.display !== "none" \&\& s.visibility !== "hidden" \&\& +s.opacity > 0.5 }); });\
  document.querySelectorAll("[data-legend]").forEach((e) => out.legend.push(e.dataset.legend));\
  location.hash = "#f0"; out.opened = box(document.querySelector("#f0 svg")); location.hash = "";\
  const pre = document.createElement("pre"); pre.id = "probe"; pre.textContent = JSON.stringify(out); document.body.appendChild(pre);\
})();</script></body>|' "$T/report.html" >"$T/probe.html"
# the same page with the markers hidden (layout unchanged)
sed 's|</head>|<style>g.pt{visibility:hidden}</style></head>|' "$T/probe.html" >"$T/bare.html"

chrome "$T/dom.html" --window-size=1200,900 --dump-dom "file://$T/probe.html"
grep -q '<pre id="probe">' "$T/dom.html" || { tail -5 "$T/dom.html.err"; fail "chromium gave no DOM"; }
H=$(sed -n 's/.*<pre id="probe">{&quot;height&quot;:\([0-9]*\).*/\1/p; s/.*<pre id="probe">{"height":\([0-9]*\).*/\1/p' "$T/dom.html" | head -1)
[ -n "$H" ] && [ "$H" -gt 100 ] || fail "no page height in the probe"
[ "$H" -le 16000 ] || fail "the page is $H pixels tall: too tall for one screenshot"
chrome "$T/shot.out" --window-size=1200,"$H" --screenshot="$T/marks.png" "file://$T/probe.html"
chrome "$T/shot2.out" --window-size=1200,"$H" --screenshot="$T/bare.png" "file://$T/bare.html"
[ -s "$T/marks.png" ] && [ -s "$T/bare.png" ] || fail "chromium wrote no screenshot"

node - "$T" "$SRC/test/lib/images.js" <<'EOF' || fail "a marker is missing or cannot be seen"
const fs = require('fs'), path = require('path');
const dir = process.argv[2];
const { readPng } = require(process.argv[3]);
const probe = (file) => {
    const m = fs.readFileSync(path.join(dir, file), 'utf8').match(/<pre id="probe">([^<]*)<\/pre>/);
    if (!m) throw new Error(`${file}: no probe`);
    return JSON.parse(m[1].replace(/&quot;/g, '"').replace(/&lt;/g, '<').replace(/&gt;/g, '>').replace(/&amp;/g, '&'));
};
const dom = probe('dom.html');
let bad = 0;
const fail = (why) => { if (bad++ < 20) console.log(`FAIL: ${why}`); };

// the legend: every outcome, the classes and the unknown windows
for (const k of ['correct', 'not_classified', 'obstacle_for_ground', 'ground_for_obstacle', 'unusable',
                 'ground', 'obstacle', 'unknown', 'outside'])
    if (!dom.legend.includes(k)) fail(`the legend has no entry for ${k}`);

// every point of every frame shown has its marker (eval --out says which)
const rows = fs.readFileSync(path.join(dir, 'points.csv'), 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
const shown = new Set(dom.figures.map((f) => `${f.log}:${f.frame}`));
if (dom.figures.length !== 24) fail(`${dom.figures.length} frames shown, expected all 24`);
const key = (log, frame, x, y) => `${log}:${frame}:${x}:${y}`;
const marks = new Map(dom.marks.map((m) => [key(m.log, m.frame, m.x, m.y), m]));
let expected = 0;
for (const r of rows) {
    const [frame, x, y, , , , , , outcome] = r;
    if (!shown.has(`0:${frame}`)) continue;
    expected++;
    const m = marks.get(key(0, +frame, +x, +y));
    if (!m) { fail(`frame ${frame} (${x},${y}) ${outcome}: no marker`); continue; }
    if (m.outcome !== outcome) fail(`frame ${frame} (${x},${y}): marker says ${m.outcome}, eval ${outcome}`);
    if (!m.shown) fail(`frame ${frame} (${x},${y}) ${outcome}: the marker is hidden`);
    if (m.box[2] < 6 || m.box[3] < 6) fail(`frame ${frame} (${x},${y}) ${outcome}: marker ${m.box[2].toFixed(1)} x ${m.box[3].toFixed(1)} px`);
}
if (dom.marks.length !== expected) fail(`${dom.marks.length} markers for ${expected} points`);

// each marker changes the screen where it is, in its colour and its halo
const A = readPng(path.join(dir, 'marks.png')), B = readPng(path.join(dir, 'bare.png'));
if (A.w !== B.w || A.h !== B.h) fail('the two screenshots differ in size');
const hex = (s) => [parseInt(s.slice(1, 3), 16), parseInt(s.slice(3, 5), 16), parseInt(s.slice(5, 7), 16)];
const dist = (p, q) => Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]);
const overlaps = (a, b) => a.box[0] < b.box[0] + b.box[2] && b.box[0] < a.box[0] + a.box[2] &&
                           a.box[1] < b.box[1] + b.box[3] && b.box[1] < a.box[1] + a.box[3];
const byOutcome = {};
for (const m of dom.marks) {
    const c = hex(m.colour);
    let changed = 0, coloured = 0, dark = 0;
    const x0 = Math.max(0, Math.floor(m.box[0]) - 2), y0 = Math.max(0, Math.floor(m.box[1]) - 2);
    const x1 = Math.min(A.w - 1, Math.ceil(m.box[0] + m.box[2]) + 2), y1 = Math.min(A.h - 1, Math.ceil(m.box[1] + m.box[3]) + 2);
    for (let y = y0; y <= y1; y++)
        for (let x = x0; x <= x1; x++) {
            const p = A.at(x, y), q = B.at(x, y);
            // Dark around the marker: its halo, or a background already as
            // dark as the halo (dark canopy under a hatched unknown window),
            // where the halo is drawn but cannot change the pixels.
            if (Math.max(p[0], p[1], p[2]) < 70 && (dist(p, q) >= 60 || Math.max(q[0], q[1], q[2]) < 70)) dark++;
            if (dist(p, q) < 60) continue;
            changed++;
            if (dist(p, c) < 90) coloured++;
        }
    const crowded = dom.marks.some((o) => o !== m && o.frame === m.frame && overlaps(o, m));
    const s = (byOutcome[m.outcome] = byOutcome[m.outcome] || { n: 0, ok: 0 });
    s.n++;
    const ok = changed >= 20 && (crowded || (coloured >= 5 && dark >= 5));
    if (ok) s.ok++;
    else fail(`frame ${m.frame} (${m.x},${m.y}) ${m.outcome}: ${changed} pixels changed, ${coloured} in its colour, ${dark} dark${crowded ? ' (overlapping)' : ''}`);
}
console.log('markers seen by outcome: ' + Object.entries(byOutcome).map(([k, v]) => `${k} ${v.ok}/${v.n}`).join(', '));

// a frame opened by its link (#f0) fills most of the window
const thumb = dom.figures.find((f) => f.id === 'f0');
if (!thumb || !dom.opened) fail('no figure f0');
else {
    console.log(`frame f0: ${thumb.svg[2].toFixed(0)} px wide as a thumbnail, ${dom.opened[2].toFixed(0)} px opened`);
    if (thumb.svg[2] > 400 || dom.opened[2] < 2.5 * thumb.svg[2]) fail('the opened frame is not enlarged');
}
process.exit(bad ? 1 : 0);
EOF
echo "PASS: every marker of $(tail -n +2 "$T/points.csv" | wc -l) points is there and visible; frames enlarge"
exit 0
