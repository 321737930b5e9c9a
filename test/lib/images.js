// Images for the script tests that look at what was drawn (node's fs and
// zlib only): PNG files (chromium's screenshots, the simulator's frames)
// and Xvfb's screen (its -fbdir file, in XWD format). Each gives
// {w, h, at(x, y) -> [r, g, b]}.
'use strict';
const fs = require('fs'), zlib = require('zlib');

// An 8-bit PNG (grey, grey+alpha, RGB or RGBA; not interlaced, no palette).
function readPng(path) {
    const buf = fs.readFileSync(path);
    if (buf.length < 8 || buf.readUInt32BE(0) !== 0x89504e47) throw new Error(`${path}: not a PNG`);
    let off = 8, w = 0, h = 0, depth = 0, type = 0, interlace = 0;
    const idat = [];
    while (off + 8 <= buf.length) {
        const len = buf.readUInt32BE(off), kind = buf.toString('ascii', off + 4, off + 8);
        const data = buf.subarray(off + 8, off + 8 + len);
        if (kind === 'IHDR') {
            w = data.readUInt32BE(0); h = data.readUInt32BE(4); depth = data[8]; type = data[9]; interlace = data[12];
        }
        if (kind === 'IDAT') idat.push(data);
        off += 12 + len;
    }
    const chans = {0: 1, 2: 3, 4: 2, 6: 4}[type];
    if (depth !== 8 || !chans || interlace) throw new Error(`${path}: unsupported PNG (depth ${depth}, type ${type})`);
    const raw = zlib.inflateSync(Buffer.concat(idat)), bpp = chans, stride = w * bpp;
    const img = Buffer.alloc(h * stride);
    for (let y = 0; y < h; y++) {
        const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
        for (let x = 0; x < stride; x++) {
            const a = x >= bpp ? img[y * stride + x - bpp] : 0, b = y ? img[(y - 1) * stride + x] : 0;
            const c = x >= bpp && y ? img[(y - 1) * stride + x - bpp] : 0;
            let v = src[x];
            if (f === 1) v += a;
            else if (f === 2) v += b;
            else if (f === 3) v += (a + b) >> 1;
            else if (f === 4) {
                const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
                v += pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
            }
            img[y * stride + x] = v & 255;
        }
    }
    const grey = chans < 3;
    return {
        w, h,
        at(x, y) {
            const i = (y * w + x) * bpp;
            return grey ? [img[i], img[i], img[i]] : [img[i], img[i + 1], img[i + 2]];
        },
    };
}

// Xvfb's screen file (-fbdir DIR gives DIR/Xvfb_screen0): an XWD header
// (big-endian), a colour map, then the pixels as the server keeps them
// (TrueColor, 32 bits a pixel, masks in the header).
function readXwd(path) {
    const b = fs.readFileSync(path);
    const u32 = (i) => b.readUInt32BE(i * 4);
    const headerSize = u32(0), w = u32(4), h = u32(5), byteOrder = u32(7), bpp = u32(11);
    const bpl = u32(12), rmask = u32(14), gmask = u32(15), bmask = u32(16), ncolors = u32(19);
    if (bpp !== 32) throw new Error(`${path}: ${bpp} bits a pixel (expected 32)`);
    const shift = (m) => { let s = 0; while (m && !(m & 1)) { m >>>= 1; s++; } return s; };
    const rs = shift(rmask), gs = shift(gmask), bs = shift(bmask), off = headerSize + ncolors * 12;
    return {
        w, h,
        at(x, y) {
            const p = off + y * bpl + x * 4;
            const v = byteOrder ? b.readUInt32BE(p) : b.readUInt32LE(p);
            return [(v & rmask) >>> rs, (v & gmask) >>> gs, (v & bmask) >>> bs];
        },
    };
}

const same = (a, b) => a[0] === b[0] && a[1] === b[1] && a[2] === b[2];
const rgbOf = (hex) => [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];

module.exports = { readPng, readXwd, same, rgbOf };
