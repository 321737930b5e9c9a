#!/bin/bash
# The evaluation report renders: simulate a short log with ground truth,
# evaluate it with --report, check the HTML fetches nothing, render it in
# headless Chromium and check the screenshot is not blank (report_markers.sh
# checks every marker). Skips (77) without chromium, node (the PNG check) or
# the tool.
set -u

TOOL=${TL_TOOL:-${TL_BUILD_DIR:-.}/travlearn}
. "${TL_SOURCE_DIR:-$(dirname "${BASH_SOURCE[0]}")/../../..}/test/lib/chromium.sh"

"$TOOL" sim --scenario fences --seed 4 --frames 40 --size 160x120 --out "$T/r.mcap" \
    --gt "$T/r.csv" --gt-points 8 >"$T/sim.out" 2>&1 || { cat "$T/sim.out"; fail "sim"; }
"$TOOL" eval "$T/r.mcap" "$T/r.csv" --report "$T/report.html" >"$T/eval.out" 2>&1 \
    || { cat "$T/eval.out"; fail "eval --report"; }
[ -s "$T/report.html" ] || fail "no report written"
SIZE=$(wc -c <"$T/report.html")
[ "$SIZE" -lt 2000000 ] || fail "report is $SIZE bytes"
# self-contained: no scripts, nothing loaded from anywhere (url(#...) names
# a pattern of the same document)
grep -Eiq '<script|<link|(src|href)="(https?:|//)|url\([^#]' "$T/report.html" && fail "the report loads something"
grep -q 'data:image/' "$T/report.html" || fail "no frame images embedded"

chrome "$T/chromium.out" --screenshot="$T/out.png" --window-size=1200,2000 "file://$T/report.html"
[ -s "$T/out.png" ] || { tail -20 "$T/chromium.out.err"; fail "chromium wrote no screenshot"; }

# Count colours and non-white pixels (test/lib/images.js decodes the PNG).
node - "$T/out.png" "$SRC/test/lib/images.js" <<'EOF' || fail "the screenshot looks blank"
const { readPng } = require(process.argv[3]);
const img = readPng(process.argv[2]);
const colours = new Set(); let inked = 0, yellowish = 0, magentaish = 0;
for (let y = 0; y < img.h; y++)
    for (let x = 0; x < img.w; x++) {
        const [r, g, b] = img.at(x, y);
        colours.add((r << 16) | (g << 8) | b);
        if (r < 235 || g < 235 || b < 235) inked++;
        if (r > 150 && g > 150 && b < 110) yellowish++;
        if (r > 150 && g < 110 && b > 150) magentaish++;
    }
const share = inked / (img.w * img.h);
console.log(`screenshot ${img.w}x${img.h}: ${colours.size} colours, ${(100 * share).toFixed(1)}% inked, ` +
            `${yellowish} yellowish and ${magentaish} magentaish pixels`);
process.exit(img.w === 1200 && colours.size >= 64 && share >= 0.03 && yellowish > 0 ? 0 : 1);
EOF
echo "PASS: report of $SIZE bytes rendered"
exit 0
