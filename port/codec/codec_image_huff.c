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
 * coded with one of eight static Huffman tables of its plane (B - G
 * with G's: see tl_himg_t's cls), chosen by the activity of the row
 * above, |d - b| + |b - c|:
 *     0, 1, 2-3, 4-6, 7-10, 11-17, 18-32, 33 and more
 * (busy areas have wide residuals, smooth ones narrow: the tables follow
 * the image instead of adapting sample by sample; leaving the left
 * neighbour out of the choice costs 1.6% on a real frame and keeps it off
 * the decoder's serial path).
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
#define TL_HIMG_ACT_MAX 511u /* 2 x 255 + 1 */
#define TL_HIMG_LOOKUP (1u << TL_HUFF_MAX_LEN)
/* The decoder's first lookup: codes of up to 9 bits (most of them), in
 * 24 x 1 kB that stay in the L1 cache beside the counts, where the full
 * 2^12-entry tables (192 kB) do not: each lookup is on the decoder's
 * serial path, so its latency is the decoder's speed. */
#define TL_HIMG_FAST_BITS 9u
#define TL_HIMG_FAST (1u << TL_HIMG_FAST_BITS)

/* What both directions keep: two rows of the three planes, interleaved
 * (sample p of pixel x at 3 (x + 1) + p; pixel -1 and pixel w are the
 * padding), and the row above's activity of every sample. Interleaved, a
 * pixel needs one pointer per row, not one per plane and row: the decoder's
 * loop then keeps everything in registers. */
typedef struct {
    int16_t *rows;              /* 2 rows x (width + 2) x 3 */
    uint16_t *upact;            /* width x 3: |d - b| + |b - c| */
    uint32_t width;
    /* plane p's activity at [p][...] -> its table t = plane * 8 + class
     * as its offset t x TL_HIMG_FAST in the decoder's first lookup.
     * Format 2 as written took t x 2^12 in 16 bits, where B - G's
     * (16 + class) x 2^12 wraps to G's: so B - G is coded with G's tables
     * (and its counts are G's), tables 16..23 are always unused, and t
     * here is (plane * 8 + class) mod 16 */
    uint16_t cls[3][TL_HIMG_ACT_MAX];
    /* the residuals' counts, a row per table of the plane and one more
     * where the decoder counts codes that do not exist */
    uint32_t hist[3][(TL_HIMG_CLASSES + 1u) * TL_HUFF_SYMBOLS];
    uint8_t len[TL_HIMG_TABLES][TL_HUFF_SYMBOLS];
    /* the decoder's first lookup of each table (tl_huff_table): the
     * entry of the code the next TL_HIMG_FAST_BITS bits start, or
     * TL_HIMG_LONG where the code is longer (then the full lookup) */
    uint16_t fast[TL_HIMG_TABLES * TL_HIMG_FAST];
} tl_himg_t;

/* Table t's counts. */
static uint32_t *tl_himg_hist(tl_himg_t *m, uint32_t t)
{
    return m->hist[t / TL_HIMG_CLASSES] + (t % TL_HIMG_CLASSES) * TL_HUFF_SYMBOLS;
}

static tl_himg_t *tl_himg_new(uint32_t width)
{
    static const uint16_t bound[TL_HIMG_CLASSES - 1u] = {1, 2, 4, 7, 11, 18, 33};
    tl_himg_t *m = (tl_himg_t *)calloc(1u, sizeof(*m));
    uint32_t i, p, c = 0;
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
        for (p = 0; p < 3u; p++) {
            m->cls[p][i] = (uint16_t)((p * TL_HIMG_CLASSES + c) % 16u * TL_HIMG_FAST);
        }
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

/* |d - b| + |b - c| of the n = 3 w samples of a padded interleaved row
 * above u (c at u[i], b at u[i + 3], d at u[i + 6]). */
static void tl_himg_act_row(const int16_t *restrict u, uint16_t *restrict q, size_t n)
{
    size_t i; /* not uint32_t: its wrap-around keeps gcc from vectorising */
    for (i = 0; i < n; i++) {
        /* in 16 bits (samples are 0..255), so that it vectorises as such;
         * |x - y| as max - min, which SSE2 has (it has no absolute value) */
        const int16_t c = u[i], b = u[i + 3u], d = u[i + 6u];
        const int16_t adb = (int16_t)((d > b ? d : b) - (d < b ? d : b));
        const int16_t abc = (int16_t)((b > c ? b : c) - (b < c ? b : c));
        q[i] = (uint16_t)(adb + abc);
    }
}

/* Before row y: the rows' padding and the row-above activity. */
static void tl_himg_row_begin(tl_himg_t *m, uint32_t y, int16_t **cur, const int16_t **up)
{
    const size_t w = m->width, stride = 3u * (w + 2u);
    int16_t *u = m->rows + ((y + 1u) & 1u) * stride, *c = m->rows + (y & 1u) * stride;
    uint32_t p;
    if (y == 0u) {
        memset(u, 0, stride * sizeof(int16_t));
    }
    for (p = 0; p < 3u; p++) {
        u[p] = u[3u + p];                       /* c = b in the first column */
        u[3u * (w + 1u) + p] = u[3u * w + p];   /* d = b in the last */
        c[p] = u[3u + p];                       /* a = b in the first */
    }
    tl_himg_act_row(u, m->upact, 3u * w);
    *cur = c;
    *up = u;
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
        int16_t *cur;
        const int16_t *up;
        tl_himg_row_begin(m, y, &cur, &up);
        for (x = 0; x < w; x++) {
            const uint8_t *px = row + (size_t)x * 3u;
            const int32_t v[3] = {px[1], (px[0] - px[1] + 128) & 255, (px[2] - px[1] + 128) & 255};
            uint32_t p;
            for (p = 0; p < 3u; p++) {
                const size_t k = 3u * (size_t)x + p;
                const int32_t pred = tl_img_med(cur[k], up[k + 3u], up[k]);
                const uint32_t e = (uint32_t)(v[p] - pred) & 255u;
                t = m->cls[p][m->upact[k]] / TL_HIMG_FAST;
                tl_himg_hist(m, t)[e]++;
                sym[i++] = (uint16_t)(t << 8 | e);
                cur[k + 3u] = (int16_t)v[p];
            }
        }
    }
    for (t = 0; t < TL_HIMG_TABLES; t++) {
        uint32_t s, one;
        tl_huff_lengths(tl_himg_hist(m, t), m->len[t]);
        tl_huff_codes(m->len[t], code[t]);
        one = tl_huff_used(m->len[t]) == 1u;
        for (s = 0; s < TL_HUFF_SYMBOLS; s++) {
            bits[t][s] = one ? 0u : m->len[t][s];
            total += (size_t)tl_himg_hist(m, t)[s] * bits[t][s];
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

/* The decoder's lookup entry: (class << 8 | residual) << 4 | code length,
 * so that its upper bits are the index in the plane's counts (and, mod
 * 256, the residual); where no code starts, the plane's extra count row,
 * in no bits. */
#define TL_HIMG_ENTRY_BASE(cls) ((uint16_t)((cls) << 12))
#define TL_HIMG_NO_CODE TL_HIMG_ENTRY_BASE(TL_HIMG_CLASSES)
/* A first-lookup entry of a longer code (no entry is all ones: classes
 * 0..8 and lengths 0..12). */
#define TL_HIMG_LONG 0xFFFFu

/* The code tables from the stream; TL_OK or TL_ERR_CORRUPT. */
static int tl_himg_get_tables(tl_himg_t *m, tl_br_t *r, uint16_t *lookup)
{
    uint32_t t, i;
    for (t = 0; t < TL_HIMG_TABLES; t++) {
        uint16_t *fast = m->fast + (size_t)t * TL_HIMG_FAST;
        if (!tl_br_get(r, 1u)) {
            for (i = 0; i < TL_HIMG_FAST; i++) {
                fast[i] = TL_HIMG_NO_CODE; /* a sample here is damage */
            }
            continue;
        }
        if (tl_huff_get_lengths(r, m->len[t]) != TL_OK || tl_huff_used(m->len[t]) == 0u ||
            tl_huff_table(m->len[t], TL_HIMG_ENTRY_BASE(t % TL_HIMG_CLASSES), TL_HIMG_NO_CODE,
                          TL_HIMG_FAST_BITS, TL_HIMG_LONG, fast,
                          lookup + (size_t)t * TL_HIMG_LOOKUP) != TL_OK) {
            return TL_ERR_CORRUPT;
        }
    }
    return TL_OK;
}

/* One sample of plane p from its neighbours and its row-above activity q,
 * counted in the counts of plane hp (its tables' plane): the value. The
 * reader's state is the caller's locals, and the tables and counts are
 * addressed from m alone, so that the loop keeps all in registers: this
 * is the decoder's whole per-sample work, a lookup (two for a long code)
 * and a count. */
static inline int32_t tl_himg_sample(uint64_t *acc, uint32_t *n, tl_himg_t *restrict m,
                                     const uint16_t *restrict lookup, uint32_t p, uint32_t hp,
                                     uint32_t q, int32_t a, int32_t b, int32_t c)
{
    const uint32_t t = m->cls[p][q];
    uint32_t e = m->fast[t + (uint32_t)(*acc >> (64u - TL_HIMG_FAST_BITS))];
    uint32_t len, s;
    if (e == TL_HIMG_LONG) {
        e = lookup[t * (TL_HIMG_LOOKUP / TL_HIMG_FAST) +
                   (uint32_t)(*acc >> (64u - TL_HUFF_MAX_LEN))];
    }
    len = e & 15u;
    s = e >> 4;
    *acc <<= len;
    *n -= len;
    m->hist[hp][s]++;
    return (tl_img_med(a, b, c) + (int32_t)s) & 255; /* s mod 256 is the residual */
}

/* Bits in the reader before a pixel: three codes of at most 12 bits. */
#define TL_HIMG_PIXEL_BITS (3u * TL_HUFF_MAX_LEN)

/* One row of pixels into cur and, as RGB, into rgb. far: the reader is
 * far enough from the end for every refill of the row to load 8 bytes
 * (tl_himg_far), so its state stays in registers. Each plane's counts are
 * those of its tables' plane: B - G's are G's (tl_himg_t's cls;
 * check_codec_image's golden streams hold it). */
static inline void tl_himg_decode_row(tl_himg_t *restrict m, tl_br_t *rd,
                                      const uint16_t *restrict lookup, int16_t *restrict cur,
                                      const int16_t *restrict up, uint8_t *restrict rgb, int far)
{
    const uint16_t *restrict q = m->upact;
    const size_t n = 3u * (size_t)m->width;
    int32_t a0 = cur[0], a1 = cur[1], a2 = cur[2];
    uint64_t acc = rd->acc;
    uint32_t bits = rd->n;
    const uint8_t *p = rd->p;
    size_t k;
    for (k = 0; k < n; k += 3u) {
        if (bits < TL_HIMG_PIXEL_BITS) {
            if (far) {
                tl_br_refill_far(&p, &acc, &bits);
            } else {
                rd->acc = acc;
                rd->n = bits;
                rd->p = p;
                tl_br_refill(rd);
                acc = rd->acc;
                bits = rd->n;
                p = rd->p;
            }
        }
        a0 = tl_himg_sample(&acc, &bits, m, lookup, 0u, 0u, q[k], a0, up[k + 3u], up[k]);
        a1 = tl_himg_sample(&acc, &bits, m, lookup, 1u, 1u, q[k + 1u], a1, up[k + 4u],
                            up[k + 1u]);
        a2 = tl_himg_sample(&acc, &bits, m, lookup, 2u, 0u, q[k + 2u], a2, up[k + 5u],
                            up[k + 2u]);
        cur[k + 3u] = (int16_t)a0;
        cur[k + 4u] = (int16_t)a1;
        cur[k + 5u] = (int16_t)a2;
        rgb[k] = (uint8_t)(a1 + a0 - 128);
        rgb[k + 1u] = (uint8_t)a0;
        rgb[k + 2u] = (uint8_t)(a2 + a0 - 128);
    }
    rd->acc = acc;
    rd->n = bits;
    rd->p = p;
}

/* Whether a row of width w can be read with 8-byte refills only: a row
 * takes at most 36 w bits, and the reader holds at most 64 more, so its
 * position moves by at most 4.5 w + 8 bytes before its last load of 8. */
static int tl_himg_far(const tl_br_t *r, uint32_t w)
{
    return r->end - r->p >= 0 && (size_t)(r->end - r->p) >= (size_t)w * 9u / 2u + 17u;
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
        for (y = 0; y < height && bad == 0u; y++) {
            uint8_t *restrict row = rgb + (size_t)y * width * 3u;
            int16_t *cur;
            const int16_t *up;
            tl_himg_row_begin(m, y, &cur, &up);
            if (tl_himg_far(&r, width)) {
                tl_himg_decode_row(m, &r, lookup, cur, up, row, 1);
            } else {
                tl_himg_decode_row(m, &r, lookup, cur, up, row, 0);
            }
            bad = m->hist[0][TL_HIMG_CLASSES * TL_HUFF_SYMBOLS] |
                  m->hist[1][TL_HIMG_CLASSES * TL_HUFF_SYMBOLS];
            if (r.overrun > 8u) {
                break; /* far past the end: stop early */
            }
        }
        if (bad != 0u || r.overrun > 8u || tl_br_finish(&r) != TL_OK) {
            why = "the coded data is damaged";
        }
    }
    /* The tables must be the ones the decoded residuals give. */
    for (t = 0; t < TL_HIMG_TABLES && why == NULL; t++) {
        uint8_t derived[TL_HUFF_SYMBOLS];
        tl_huff_lengths(tl_himg_hist(m, t), derived);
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
