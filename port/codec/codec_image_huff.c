/*
 * Lossless RGB8 image stream, format 2 (what tl_image_encode writes since
 * log format 4): the prediction of LOCO-I without its adaptive coder, so
 * that a decoder spends a table lookup a sample instead of JPEG-LS's serial
 * context updates (codec_image.c, about 160 instructions a sample).
 *
 * The same planes and neighbours as format 1: G, (R - G + 128) mod 256,
 * (B - G + 128) mod 256; a left, b above, c above-left, d above-right in
 * the sample's own plane; the row above the first row is all 0, left of
 * the first column is the sample above (a = c = b), d right of the last
 * column is b. Each sample's residual e = (x - MED(a, b, c)) mod 256 is
 * coded with one of eight static Huffman tables of its plane, chosen by
 * the local activity |d - b| + |b - c| + |c - a|:
 *     0, 1-2, 3-5, 6-9, 10-15, 16-26, 27-48, 49 and more
 * (busy areas have wide residuals, smooth ones narrow: the tables follow
 * the image instead of adapting sample by sample).
 *
 * Stream: one byte 2 (the format), then bits, most significant first,
 * padded with zeros to a whole byte:
 *   24 tables, plane by plane (G, R - G, B - G), activity class in order:
 *     one bit 1 if a sample uses it, then its 256 code lengths
 *     (codec_huff.c: the Huffman lengths of the table's residual counts,
 *     at most 12 bits; a table of one residual codes it in no bits);
 *   the pixels in raster order, each as its G, R - G, B - G codes
 *   (canonical codes: by length, then by residual 0..255).
 * The decoder checks that the lengths are the ones the decoded residuals
 * give, so one image has one stream and damage is an error.
 */
#include <stdlib.h>
#include <string.h>

#include "codec_internal.h"

#define TL_HIMG_CLASSES 8u
#define TL_HIMG_TABLES (3u * TL_HIMG_CLASSES)
#define TL_HIMG_ACT_MAX 766u /* 3 x 255 + 1 */
#define TL_HIMG_LOOKUP (1u << TL_HUFF_MAX_LEN)

/* What both directions keep: two rows of the three planes and the row
 * above's part of the activity. */
typedef struct {
    int16_t *rows;              /* 3 planes x 2 rows x (width + 2) */
    uint16_t *upact;            /* 3 planes x width: |d - b| + |b - c| */
    uint32_t width;
    /* activity -> the class's table index: plane * 8 + class, times the
     * lookup size (the decoder's table offset; the encoder shifts it back) */
    uint16_t cls[TL_HIMG_ACT_MAX];
    uint32_t hist[TL_HIMG_TABLES][TL_HUFF_SYMBOLS];
    uint8_t len[TL_HIMG_TABLES][TL_HUFF_SYMBOLS];
} tl_himg_t;

static tl_himg_t *tl_himg_new(uint32_t width)
{
    static const uint16_t bound[TL_HIMG_CLASSES - 1u] = {1, 3, 6, 10, 16, 27, 49};
    tl_himg_t *m = (tl_himg_t *)calloc(1u, sizeof(*m));
    uint32_t i, c = 0;
    if (m == NULL) {
        return NULL;
    }
    m->width = width;
    m->rows = (int16_t *)calloc((size_t)6u * (width + 2u), sizeof(int16_t));
    m->upact = (uint16_t *)malloc((size_t)3u * (width + 1u) * sizeof(uint16_t));
    if (m->rows == NULL || m->upact == NULL) {
        free(m->rows);
        free(m->upact);
        free(m);
        return NULL;
    }
    for (i = 0; i < TL_HIMG_ACT_MAX; i++) {
        while (c < TL_HIMG_CLASSES - 1u && i >= bound[c]) {
            c++;
        }
        m->cls[i] = (uint16_t)(c * TL_HIMG_LOOKUP);
    }
    return m;
}

static void tl_himg_free(tl_himg_t *m)
{
    if (m != NULL) {
        free(m->rows);
        free(m->upact);
        free(m);
    }
}

/* |d - b| + |b - c| along a row above u (padded), for every x. */
static void tl_himg_act_row(const int16_t *restrict u, uint16_t *restrict q, size_t w)
{
    size_t x; /* not uint32_t: its wrap-around keeps gcc from vectorising */
    for (x = 0; x < w; x++) {
        /* in 16 bits (samples are 0..255), so that it vectorises as such */
        const int16_t db = (int16_t)(u[x + 2u] - u[x + 1u]), bc = (int16_t)(u[x + 1u] - u[x]);
        const int16_t adb = (int16_t)(db < 0 ? -db : db), abc = (int16_t)(bc < 0 ? -bc : bc);
        q[x] = (uint16_t)(adb + abc);
    }
}

/* Before row y: the rows' padding and each plane's row-above activity. */
static void tl_himg_row_begin(tl_himg_t *m, uint32_t y, int16_t *cur[3], const int16_t *up[3],
                              const uint16_t *act[3])
{
    const uint32_t w = m->width;
    uint32_t p;
    for (p = 0; p < 3u; p++) {
        int16_t *u = m->rows + ((size_t)p * 2u + ((y + 1u) & 1u)) * (w + 2u);
        uint16_t *q = m->upact + (size_t)p * (w + 1u);
        cur[p] = m->rows + ((size_t)p * 2u + (y & 1u)) * (w + 2u);
        if (y == 0u) {
            memset(u, 0, (w + 2u) * sizeof(int16_t));
        }
        u[0] = u[1];
        u[w + 1u] = u[w];
        cur[p][0] = u[1];
        tl_himg_act_row(u, q, w);
        up[p] = u;
        act[p] = q;
    }
}

/* Plane p's sample at x: the table offset of its class (through *t) and
 * its prediction, from the rows. */
static inline int32_t tl_himg_predict(const tl_himg_t *m, int16_t *const cur[3],
                                      const int16_t *const up[3], const uint16_t *const act[3],
                                      uint32_t p, uint32_t x, uint32_t *t)
{
    const int32_t a = cur[p][x], b = up[p][x + 1u], c = up[p][x];
    *t = (uint32_t)m->cls[act[p][x] + (uint32_t)(c < a ? a - c : c - a)] +
         p * TL_HIMG_CLASSES * TL_HIMG_LOOKUP;
    return tl_img_med(a, b, c);
}

int tl_image_encode_huff(const tl_image_t *img, tl_codec_buf_t *out)
{
    const uint32_t w = img->width, h = img->height;
    uint16_t code[TL_HIMG_TABLES][TL_HUFF_SYMBOLS];
    uint8_t bits[TL_HIMG_TABLES][TL_HUFF_SYMBOLS];
    tl_himg_t *m = tl_himg_new(w);
    uint16_t *sym = (uint16_t *)malloc((size_t)w * h * 3u * sizeof(uint16_t) + 1u);
    size_t i = 0, n, total = 64;
    uint32_t x, y, t;
    tl_bw_t bw;
    int rc;
    if (m == NULL || sym == NULL) {
        tl_himg_free(m);
        free(sym);
        return TL_ERR_NOMEM;
    }
    /* Pass 1: every sample's table and residual, and the tables' counts. */
    for (y = 0; y < h; y++) {
        const uint8_t *row = img->data + (size_t)y * img->stride;
        int16_t *cur[3];
        const int16_t *up[3];
        const uint16_t *act[3];
        tl_himg_row_begin(m, y, cur, up, act);
        for (x = 0; x < w; x++) {
            const uint8_t *px = row + (size_t)x * 3u;
            const int32_t v[3] = {px[1], (px[0] - px[1] + 128) & 255, (px[2] - px[1] + 128) & 255};
            uint32_t p;
            for (p = 0; p < 3u; p++) {
                const int32_t pred = tl_himg_predict(m, cur, up, act, p, x, &t);
                const uint32_t e = (uint32_t)(v[p] - pred) & 255u;
                t /= TL_HIMG_LOOKUP;
                m->hist[t][e]++;
                sym[i++] = (uint16_t)(t << 8 | e);
                cur[p][x + 1u] = (int16_t)v[p];
            }
        }
    }
    for (t = 0; t < TL_HIMG_TABLES; t++) {
        uint32_t s, one;
        tl_huff_lengths(m->hist[t], m->len[t]);
        tl_huff_codes(m->len[t], code[t]);
        one = tl_huff_used(m->len[t]) == 1u;
        for (s = 0; s < TL_HUFF_SYMBOLS; s++) {
            bits[t][s] = one ? 0u : m->len[t][s];
            total += (size_t)m->hist[t][s] * bits[t][s];
        }
    }
    tl_bw_init(&bw, out, 0);
    rc = tl_bw_reserve(&bw, 8u + TL_HIMG_TABLES * (9u + TL_HUFF_SYMBOLS * 6u) + total);
    if (rc == TL_OK) {
        out->data[out->len++] = (uint8_t)TL_IMAGE_FORMAT_HUFF;
        for (t = 0; t < TL_HIMG_TABLES; t++) {
            const uint32_t used = tl_huff_used(m->len[t]) != 0u;
            tl_bw_put(&bw, used, 1u);
            if (used) {
                tl_huff_put_lengths(&bw, m->len[t]);
            }
        }
        /* Pass 2: the codes. */
        for (n = i, i = 0; i < n; i++) {
            const uint32_t tt = sym[i] >> 8, e = sym[i] & 255u;
            tl_bw_put(&bw, code[tt][e], bits[tt][e]);
        }
        tl_bw_finish(&bw);
    }
    tl_himg_free(m);
    free(sym);
    return rc;
}

/* A decoded row (from index 1 of the planes' rows) as RGB. */
static void tl_himg_rgb_row(int16_t *const cur[3], size_t w, uint8_t *restrict row)
{
    const int16_t *restrict g = cur[0] + 1, *restrict rg = cur[1] + 1, *restrict bg = cur[2] + 1;
    size_t x;
    for (x = 0; x < w; x++) {
        row[3u * x] = (uint8_t)(rg[x] + g[x] - 128);
        row[3u * x + 1u] = (uint8_t)g[x];
        row[3u * x + 2u] = (uint8_t)(bg[x] + g[x] - 128);
    }
}

/* The code tables from the stream; TL_OK or TL_ERR_CORRUPT. */
static int tl_himg_get_tables(tl_himg_t *m, tl_br_t *r, uint16_t *lookup)
{
    uint32_t t, i;
    for (t = 0; t < TL_HIMG_TABLES; t++) {
        uint16_t *tab = lookup + (size_t)t * TL_HIMG_LOOKUP;
        if (!tl_br_get(r, 1u)) {
            for (i = 0; i < TL_HIMG_LOOKUP; i++) {
                tab[i] = TL_HUFF_INVALID; /* a sample here is damage */
            }
            continue;
        }
        if (tl_huff_get_lengths(r, m->len[t]) != TL_OK || tl_huff_used(m->len[t]) == 0u ||
            tl_huff_table(m->len[t], tab) != TL_OK) {
            return TL_ERR_CORRUPT;
        }
    }
    return TL_OK;
}

/* One sample from its neighbours and its plane's row-above activity q:
 * the value; *bad collects invalid codes. Everything in registers (the
 * caller's reader is a local): this is the decoder's whole per-sample
 * work, a lookup and a count. */
static inline int32_t tl_himg_sample(tl_br_t *r, const uint16_t *restrict lookup,
                                     const uint16_t *restrict cls, uint32_t *restrict hist,
                                     uint32_t plane_off, int32_t a, int32_t b, int32_t c,
                                     uint32_t q, uint32_t *bad)
{
    const uint32_t t = cls[q + (uint32_t)(c < a ? a - c : c - a)] + plane_off;
    const uint32_t e = lookup[t + (uint32_t)(r->acc >> (64u - TL_HUFF_MAX_LEN))];
    const uint32_t len = e & 15u, res = e >> 8;
    r->acc <<= len;
    r->n -= len;
    *bad |= e;
    hist[(t >> (TL_HUFF_MAX_LEN - 8u)) + res]++;
    return (tl_img_med(a, b, c) + (int32_t)res) & 255;
}

/* Bits in the reader before a pixel: three codes of at most 12 bits. */
#define TL_HIMG_PIXEL_BITS (3u * TL_HUFF_MAX_LEN)

/* One row of pixels into cur; the codes' TL_HUFF_INVALID bit if any. */
static uint32_t tl_himg_decode_row(tl_himg_t *m, tl_br_t *rd, const uint16_t *restrict lookup,
                                   int16_t *const cur[3], const int16_t *const up[3],
                                   const uint16_t *const act[3])
{
    int16_t *restrict g = cur[0], *restrict rg = cur[1], *restrict bg = cur[2];
    const int16_t *restrict ug = up[0], *restrict urg = up[1], *restrict ubg = up[2];
    const uint16_t *restrict qg = act[0], *restrict qrg = act[1], *restrict qbg = act[2];
    const uint16_t *restrict cls = m->cls;
    uint32_t *restrict hist = &m->hist[0][0];
    const size_t w = m->width;
    const uint32_t off = TL_HIMG_CLASSES * TL_HIMG_LOOKUP;
    int32_t a0 = g[0], a1 = rg[0], a2 = bg[0];
    uint32_t bad = 0;
    size_t x;
    tl_br_t r = *rd;
    for (x = 0; x < w; x++) {
        if (r.n < TL_HIMG_PIXEL_BITS) {
            tl_br_refill(&r);
        }
        a0 = tl_himg_sample(&r, lookup, cls, hist, 0u, a0, ug[x + 1u], ug[x], qg[x], &bad);
        a1 = tl_himg_sample(&r, lookup, cls, hist, off, a1, urg[x + 1u], urg[x], qrg[x], &bad);
        a2 = tl_himg_sample(&r, lookup, cls, hist, 2u * off, a2, ubg[x + 1u], ubg[x], qbg[x],
                            &bad);
        g[x + 1u] = (int16_t)a0;
        rg[x + 1u] = (int16_t)a1;
        bg[x + 1u] = (int16_t)a2;
    }
    *rd = r;
    return bad;
}

int tl_image_decode_huff(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                         uint8_t *rgb, char *msg, size_t msg_len)
{
    tl_himg_t *m = tl_himg_new(width);
    uint16_t *lookup = (uint16_t *)malloc((size_t)TL_HIMG_TABLES * TL_HIMG_LOOKUP *
                                          sizeof(uint16_t));
    uint32_t y, t, bad = 0;
    const char *why = NULL;
    tl_br_t r;
    int rc = TL_OK;
    if (m == NULL || lookup == NULL) {
        tl_himg_free(m);
        free(lookup);
        tl_msgf(msg, msg_len, "image: out of memory");
        return TL_ERR_NOMEM;
    }
    tl_br_init(&r, data + 1, len - 1u);
    if (tl_himg_get_tables(m, &r, lookup) != TL_OK) {
        why = "its code tables are damaged";
        y = 0;
    } else {
        for (y = 0; y < height && !(bad & TL_HUFF_INVALID); y++) {
            uint8_t *restrict row = rgb + (size_t)y * width * 3u;
            int16_t *cur[3];
            const int16_t *up[3];
            const uint16_t *act[3];
            tl_himg_row_begin(m, y, cur, up, act);
            bad |= tl_himg_decode_row(m, &r, lookup, cur, up, act);
            if (!(bad & TL_HUFF_INVALID)) {
                tl_himg_rgb_row(cur, width, row);
            }
            if (r.overrun > 8u) {
                break; /* far past the end: stop early */
            }
        }
        if ((bad & TL_HUFF_INVALID) || r.overrun > 8u || tl_br_finish(&r) != TL_OK) {
            why = "the coded data is damaged";
        }
    }
    /* The tables must be the ones the decoded residuals give. */
    for (t = 0; t < TL_HIMG_TABLES && why == NULL; t++) {
        uint8_t derived[TL_HUFF_SYMBOLS];
        tl_huff_lengths(m->hist[t], derived);
        if (memcmp(derived, m->len[t], sizeof derived) != 0) {
            why = "its code tables do not match its pixels (damaged)";
        }
    }
    if (why != NULL) {
        tl_msgf(msg, msg_len, "image: %s (not a %lux%lu image; stopped at row %lu)", why,
                (unsigned long)width, (unsigned long)height,
                (unsigned long)(y < height ? y : height));
        rc = TL_ERR_CORRUPT;
    }
    tl_himg_free(m);
    free(lookup);
    return rc;
}
