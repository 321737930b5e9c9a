#!/bin/bash
# The evaluation report renders: simulate a short log with ground truth,
# evaluate it with --report, check the HTML fetches nothing, render it in
# headless Chromium and check the screenshot is not blank. Skips (77)
# without chromium, node (the PNG check) or the tool.
set -u

TOOL=${TL_TOOL:-${TL_BUILD_DIR:-.}/travlearn}
if [ ! -x "$TOOL" ]; then echo "SKIP: no travlearn tool at $TOOL"; exit 77; fi
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then echo "SKIP: chromium is not installed"; exit 77; fi
if ! command -v node >/dev/null 2>&1; then echo "SKIP: node is not installed (PNG check)"; exit 77; fi

T=$(mktemp -d "${TMPDIR:-/tmp}/tl_report_render.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$TOOL" sim --scenario fences --seed 4 --frames 40 --size 160x120 --out "$T/r.mcap" \
    --gt "$T/r.csv" --gt-points 8 >"$T/sim.out" 2>&1 || { cat "$T/sim.out"; fail "sim"; }
"$TOOL" eval "$T/r.mcap" "$T/r.csv" --report "$T/report.html" >"$T/eval.out" 2>&1 \
    || { cat "$T/eval.out"; fail "eval --report"; }
[ -s "$T/report.html" ] || fail "no report written"
SIZE=$(wc -c <"$T/report.html")
[ "$SIZE" -lt 2000000 ] || fail "report is $SIZE bytes"
# self-contained: no scripts, nothing loaded from anywhere
grep -Eiq '<script|<link|(src|href)="(https?:|//)|url\(' "$T/report.html" && fail "the report loads something"
grep -q 'data:image/' "$T/report.html" || fail "no frame images embedded"

PROFILE=$(mktemp -d "$T/profile.XXXXXX")
timeout 180 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$PROFILE" \
    --screenshot="$T/out.png" --window-size=1200,2000 "file://$T/report.html" >"$T/chromium.out" 2>&1
[ -s "$T/out.png" ] || { tail -20 "$T/chromium.out"; fail "chromium wrote no screenshot"; }

# Decode the PNG (node's zlib only) and count colours and non-white pixels.
node - "$T/out.png" <<'EOF' || fail "the screenshot looks blank"
const fs = require('fs'), zlib = require('zlib');
const buf = fs.readFileSync(process.argv[2]);
if (buf.readUInt32BE(0) !== 0x89504e47) { console.log('not a PNG'); process.exit(1); }
let off = 8, w = 0, h = 0, depth = 0, type = 0; const idat = [];
while (off < buf.length) {
    const len = buf.readUInt32BE(off), kind = buf.toString('ascii', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') { w = data.readUInt32BE(0); h = data.readUInt32BE(4); depth = data[8]; type = data[9]; }
    if (kind === 'IDAT') idat.push(data);
    off += 12 + len;
}
const chans = {0: 1, 2: 3, 4: 2, 6: 4}[type];
if (depth !== 8 || !chans) { console.log(`unsupported PNG: depth ${depth} type ${type}`); process.exit(1); }
const raw = zlib.inflateSync(Buffer.concat(idat)), bpp = chans, stride = w * bpp;
const img = Buffer.alloc(h * stride);
for (let y = 0; y < h; y++) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
        const a = x >= bpp ? img[y * stride + x - bpp] : 0, b = y ? img[(y - 1) * stride + x] : 0;
        const c = x >= bpp && y ? img[(y - 1) * stride + x - bpp] : 0;
        let v = src[x];
        if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
        else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
            v += pa <= pb && pa <= pc ? a : (pb <= pc ? b : c); }
        img[y * stride + x] = v & 255;
    }
}
const colours = new Set(); let inked = 0, yellowish = 0, magentaish = 0;
for (let i = 0; i < w * h; i++) {
    const r = img[i * bpp], g = img[i * bpp + (chans >= 3 ? 1 : 0)], b = img[i * bpp + (chans >= 3 ? 2 : 0)];
    colours.add((r << 16) | (g << 8) | b);
    if (r < 235 || g < 235 || b < 235) inked++;
    if (r > 150 && g > 150 && b < 110) yellowish++;
    if (r > 150 && g < 110 && b > 150) magentaish++;
}
const share = inked / (w * h);
console.log(`screenshot ${w}x${h}: ${colours.size} colours, ${(100 * share).toFixed(1)}% inked, ` +
            `${yellowish} yellowish and ${magentaish} magentaish pixels`);
process.exit(w === 1200 && colours.size >= 64 && share >= 0.03 && yellowish > 0 ? 0 : 1);
EOF
echo "PASS: report of $SIZE bytes rendered"
exit 0
