// What gui_label.sh sees of the label window on Xvfb's screen: the judged
// pixel must be visible. The crosshairs are found by their colours, as a
// person finds them: the screen row and column with the most pixels of the
// colour (include/travlearn/image.h: TL_GUI_CROSS_RGB in the frame,
// TL_GUI_INSET_CROSS_RGB at the zoom inset).
//
//   node gui_screen.js ready SCREEN.xwd
//       exit 0 when both crosshairs are on the screen (the window is drawn)
//   node gui_screen.js check SCREEN.xwd FRAME.png X Y exact|shrunk
//       the judged pixel (X, Y) of FRAME: at the inset's centre, a square
//       of at least 9 x 9 screen pixels of exactly its colour; in the frame,
//       nothing drawn within the gap around the crosshair's centre; with
//       `exact` (a frame shown enlarged) that centre is the pixel's colour.
'use strict';
const path = require('path');
const { readPng, readXwd, same, rgbOf } = require(path.join(__dirname, '..', 'lib', 'images.js'));

const CROSS = rgbOf(0x00ffff), INSET = rgbOf(0xffff00), BLACK = [0, 0, 0], GAP = 5;

function find(img, colour) {
    const cols = new Array(img.w).fill(0);
    let bestRow = -1, bestRowN = 0;
    for (let y = 0; y < img.h; y++) {
        let n = 0;
        for (let x = 0; x < img.w; x++)
            if (same(img.at(x, y), colour)) { n++; cols[x]++; }
        if (n > bestRowN) { bestRowN = n; bestRow = y; }
    }
    let bestCol = -1, bestColN = 0;
    cols.forEach((n, x) => { if (n > bestColN) { bestColN = n; bestCol = x; } });
    return bestRowN >= 5 && bestColN >= 5 ? { x: bestCol, y: bestRow } : null;
}

const [mode, screenPath] = process.argv.slice(2);
const screen = readXwd(screenPath);
const cross = find(screen, CROSS), inset = find(screen, INSET);
if (mode === 'ready') process.exit(cross && inset ? 0 : 1);

const [, , framePath, xs, ys, how] = process.argv.slice(2);
const frame = readPng(framePath), X = Number(xs), Y = Number(ys);
const fail = (why) => { console.log(`FAIL: ${why}`); process.exit(1); };
// the marker colours must be the window's own, not the frame's
for (let y = 0; y < frame.h; y++)
    for (let x = 0; x < frame.w; x++) {
        const p = frame.at(x, y);
        if (same(p, CROSS) || same(p, INSET) || same(p, BLACK))
            fail(`${framePath} has a pixel of a marker colour at (${x},${y}): pick another frame`);
    }
if (!cross || !inset) fail(`crosshairs not found (frame ${JSON.stringify(cross)}, inset ${JSON.stringify(inset)})`);
const want = frame.at(X, Y);

// the inset: a magnified square of the pixel's exact colour at its centre
const got = screen.at(inset.x, inset.y);
if (!same(got, want)) fail(`inset centre (${inset.x},${inset.y}) is ${got}, pixel (${X},${Y}) is ${want}`);
let x0 = inset.x, x1 = inset.x, y0 = inset.y, y1 = inset.y;
while (x0 > 0 && same(screen.at(x0 - 1, inset.y), want)) x0--;
while (x1 + 1 < screen.w && same(screen.at(x1 + 1, inset.y), want)) x1++;
while (y0 > 0 && same(screen.at(inset.x, y0 - 1), want)) y0--;
while (y1 + 1 < screen.h && same(screen.at(inset.x, y1 + 1), want)) y1++;
if (x1 - x0 + 1 < 9 || y1 - y0 + 1 < 9) fail(`the inset shows the pixel ${x1 - x0 + 1} x ${y1 - y0 + 1} screen pixels large`);

// the frame: no marker pixel within the gap around the crosshair's centre
for (let dy = -GAP; dy <= GAP; dy++)
    for (let dx = -GAP; dx <= GAP; dx++) {
        const p = screen.at(cross.x + dx, cross.y + dy);
        if (same(p, CROSS) || same(p, BLACK)) fail(`a marker pixel at (${cross.x + dx},${cross.y + dy}), inside the gap`);
    }
if (how === 'exact' && !same(screen.at(cross.x, cross.y), want))
    fail(`crosshair centre (${cross.x},${cross.y}) is ${screen.at(cross.x, cross.y)}, pixel (${X},${Y}) is ${want}`);
console.log(`pixel (${X},${Y}) ${want}: crosshair at (${cross.x},${cross.y}), inset centre at ` +
            `(${inset.x},${inset.y}) shows it ${x1 - x0 + 1} x ${y1 - y0 + 1} screen pixels large`);
