/*
 * Lossless RGB8 image codec (codec.h): LOCO-I / JPEG-LS (ISO 14495-1,
 * lossless, 8 bits) on a colour-transformed, pixel-interleaved image.
 *
 * Stream format 1: one byte 1 (the format), then bits, most significant
 * first, padded with zeros to a whole byte. Pixels in raster order, top
 * row first; each pixel is three samples, 0..255:
 *     G,  (R - G + 128) mod 256,  (B - G + 128) mod 256
 * (subtracting green removes most of what the channels share; +128 keeps
 * grey, the common case, away from the wrap-around).
 *
 * Neighbours of a sample, in its own plane: a left, b above, c above-left,
 * d above-right. The row above the first row is all 0; left of the first
 * column is the sample above (a = b) and c is that too; d right of the
 * last column is b.
 *
 * Run mode: when a == b == c == d in all three planes, the pixel starts a
 * run: the number r of pixels from here on (to the end of the row at most)
 * whose three samples equal their left neighbours' is coded with the
 * adaptive Golomb code of the run context (codec_internal.h; escape width
 * 16 bits); those pixels repeat the left pixel, and the pixel that ends
 * the run (if the row goes on) is coded in regular mode without a new run
 * check.
 *
 * Regular mode, each sample as JPEG-LS A.4 - A.6 with the default
 * thresholds T1 = 3, T2 = 7, T3 = 21 and RESET = 64, one set of 365
 * contexts per plane:
 *   gradients d - b, b - c, c - a quantised to -4..4 each and merged by
 *   sign into a context q and a sign s; prediction: the median edge
 *   detector (min(a, b) if c >= max(a, b), max(a, b) if c <= min(a, b),
 *   else a + b - c) plus s * C[q], clamped to 0..255; error
 *   e = s * (x - prediction) reduced modulo 256 into -128..127; mapped to
 *   m >= 0 (2e, or -2e - 1; and for k = 0 with 2 B[q] <= -N[q] the other
 *   way round: 2e + 1, -2e - 2); Golomb-Rice coded with k from A[q] and
 *   N[q], escape width 8 bits (m - 1); then A, B, C, N updated (A.6.1,
 *   A.6.2: B, A halved with N at 64, floor division).
 */
#include <stdlib.h>
#include <string.h>

#include "codec_internal.h"

#define TL_IMG_FORMAT 1u
#define TL_IMG_CTX 365u
#define TL_IMG_T1 3
#define TL_IMG_T2 7
#define TL_IMG_T3 21

typedef struct {
    int32_t a, b, c, n;
} tl_ls_ctx_t;

/* A pixel's neighbourhood before sign merging: (q1 + 4) * 81 + (q2 + 4) * 9
 * + q3 + 4 for gradients quantised to q1, q2, q3; TL_IMG_FLAT when all are 0. */
#define TL_IMG_RAW 729
#define TL_IMG_FLAT 364

typedef struct {
    tl_ls_ctx_t ctx[3][TL_IMG_CTX];
    tl_golomb_t run;
    int16_t quant[3][511];      /* gradient + 255 -> its share of the raw index */
    uint16_t merged[TL_IMG_RAW]; /* raw -> context 0..364 */
    int8_t sign[TL_IMG_RAW];    /* raw -> the sign the merging took off */
    int16_t *rows;              /* 3 planes x 2 rows x (width + 2) */
    uint32_t width;
} tl_img_model_t;

static int tl_img_model_init(tl_img_model_t *m, uint32_t width)
{
    uint32_t p, i;
    for (p = 0; p < 3u; p++) {
        for (i = 0; i < TL_IMG_CTX; i++) {
            m->ctx[p][i].a = 4; /* max(2, (RANGE + 32) / 64) */
            m->ctx[p][i].b = 0;
            m->ctx[p][i].c = 0;
            m->ctx[p][i].n = 1;
        }
    }
    tl_golomb_init(&m->run, 4u);
    for (i = 0; i < 511u; i++) {
        int32_t g = (int32_t)i - 255, a = g < 0 ? -g : g, q;
        q = a == 0 ? 0 : (a < TL_IMG_T1 ? 1 : (a < TL_IMG_T2 ? 2 : (a < TL_IMG_T3 ? 3 : 4)));
        q = g < 0 ? -q : q;
        m->quant[0][i] = (int16_t)(81 * q);
        m->quant[1][i] = (int16_t)(9 * q);
        m->quant[2][i] = (int16_t)q;
    }
    /* Sign merging (JPEG-LS A.3.4): the first non-zero of (q1, q2, q3)
     * made positive; 81 q1 + 9 q2 + q3 is then 0..364. */
    for (i = 0; i < (uint32_t)TL_IMG_RAW; i++) {
        int32_t q1 = (int32_t)(i / 81u) - 4, q2 = (int32_t)(i / 9u % 9u) - 4, q3 = (int32_t)(i % 9u) - 4;
        int32_t sg = (q1 < 0 || (q1 == 0 && (q2 < 0 || (q2 == 0 && q3 < 0)))) ? -1 : 1;
        m->merged[i] = (uint16_t)(81 * sg * q1 + 9 * sg * q2 + sg * q3);
        m->sign[i] = (int8_t)sg;
    }
    m->width = width;
    m->rows = (int16_t *)calloc((size_t)6u * (width + 2u), sizeof(int16_t));
    return m->rows != NULL ? TL_OK : TL_ERR_NOMEM;
}

static int16_t *tl_img_row(const tl_img_model_t *m, uint32_t plane, uint32_t y)
{
    return m->rows + ((size_t)plane * 2u + (y & 1u)) * (m->width + 2u);
}

/* Before row y: the padding of the row above and of this row. */
static void tl_img_row_begin(const tl_img_model_t *m, uint32_t y, int16_t *cur[3],
                             int16_t *up[3])
{
    uint32_t p;
    for (p = 0; p < 3u; p++) {
        cur[p] = tl_img_row(m, p, y);
        up[p] = tl_img_row(m, p, y + 1u);
        if (y == 0u) {
            memset(up[p], 0, (m->width + 2u) * sizeof(int16_t));
        }
        up[p][0] = up[p][1];
        up[p][m->width + 1u] = up[p][m->width];
        cur[p][0] = up[p][1];
    }
}

/* The raw neighbourhood index of the sample at x of a plane. */
static inline int32_t tl_img_raw(const tl_img_model_t *m, const int16_t *cur, const int16_t *up,
                                 uint32_t x)
{
    const int32_t a = cur[x], b = up[x + 1u], c = up[x], d = up[x + 2u];
    return TL_IMG_FLAT + m->quant[0][d - b + 255] + m->quant[1][b - c + 255] +
           m->quant[2][c - a + 255];
}

/* Regular-mode context, sign and prediction of the sample at x whose raw
 * neighbourhood index is raw. */
static inline int32_t tl_img_predict(tl_img_model_t *m, uint32_t p, const int16_t *cur,
                                     const int16_t *up, uint32_t x, int32_t raw,
                                     tl_ls_ctx_t **ctx, int32_t *sign)
{
    const int32_t a = cur[x], b = up[x + 1u], c = up[x];
    const int32_t mx = a > b ? a : b, mn = a < b ? a : b;
    int32_t pred = c >= mx ? mn : (c <= mn ? mx : a + b - c);
    *sign = m->sign[raw] < 0 ? -1 : 1; /* (no signed-char widening) */
    *ctx = &m->ctx[p][m->merged[raw]];
    pred += *sign * (*ctx)->c;
    return pred < 0 ? 0 : (pred > 255 ? 255 : pred);
}

static inline uint32_t tl_img_k(const tl_ls_ctx_t *t)
{
    uint32_t k = 0;
    while ((t->n << k) < t->a) {
        k++;
    }
    return k;
}

static inline uint32_t tl_img_map(int32_t e, uint32_t k, const tl_ls_ctx_t *t)
{
    if (k == 0u && 2 * t->b <= -t->n) {
        return e >= 0 ? (uint32_t)(2 * e + 1) : (uint32_t)(-2 * (e + 1));
    }
    return e >= 0 ? (uint32_t)(2 * e) : (uint32_t)(-2 * e - 1);
}

static inline int32_t tl_img_unmap(uint32_t m, uint32_t k, const tl_ls_ctx_t *t)
{
    int32_t v = (int32_t)(m >> 1);
    if (k == 0u && 2 * t->b <= -t->n) {
        return (m & 1u) ? v : -v - 1;
    }
    return (m & 1u) ? -v - 1 : v;
}

/* Floor of v / 2 for either sign (>> of a negative value is
 * implementation-defined in C). */
static inline int32_t tl_half_floor(int32_t v)
{
    return v >= 0 ? v / 2 : -((-v + 1) / 2);
}

static inline void tl_img_update(tl_ls_ctx_t *t, int32_t e)
{
    t->b += e;
    t->a += e < 0 ? -e : e;
    if (t->n == TL_GOLOMB_RESET) {
        t->a >>= 1;
        t->b = tl_half_floor(t->b);
        t->n >>= 1;
    }
    t->n++;
    if (t->b <= -t->n) {
        t->b += t->n;
        if (t->c > -128) {
            t->c--;
        }
        if (t->b <= -t->n) {
            t->b = -t->n + 1;
        }
    } else if (t->b > 0) {
        t->b -= t->n;
        if (t->c < 127) {
            t->c++;
        }
        if (t->b > 0) {
            t->b = 0;
        }
    }
}

static inline int32_t tl_img_mod_error(int32_t e)
{
    if (e < -128) {
        e += 256;
    } else if (e > 127) {
        e -= 256;
    }
    return e;
}

int tl_image_encode(const tl_image_t *img, tl_codec_buf_t *out)
{
    tl_img_model_t *m;
    tl_bw_t w;
    uint32_t x, y, p;
    int rc = TL_OK;
    if (img == NULL || out == NULL || (img->data == NULL && img->width && img->height)) {
        return TL_ERR_NULL;
    }
    m = (tl_img_model_t *)malloc(sizeof(*m));
    if (m == NULL || tl_img_model_init(m, img->width) != TL_OK) {
        free(m);
        return TL_ERR_NOMEM;
    }
    tl_bw_init(&w, out, 0);
    rc = tl_bw_reserve(&w, 8u);
    if (rc == TL_OK) {
        out->data[out->len++] = (uint8_t)TL_IMG_FORMAT;
    }
    for (y = 0; y < img->height && rc == TL_OK; y++) {
        const uint8_t *row = img->data + (size_t)y * img->stride;
        int16_t *cur[3], *up[3];
        /* worst case: every sample escaped (24 + 8 bits), one run code */
        rc = tl_bw_reserve(&w, (size_t)img->width * 3u * 32u + 64u);
        if (rc != TL_OK) {
            break;
        }
        tl_img_row_begin(m, y, cur, up);
        for (x = 0; x < img->width; x++) {
            const uint8_t *px = row + (size_t)x * 3u;
            int16_t v[3];
            int32_t raw[3];
            for (p = 0; p < 3u; p++) {
                raw[p] = tl_img_raw(m, cur[p], up[p], x);
            }
            if (raw[0] == TL_IMG_FLAT && raw[1] == TL_IMG_FLAT && raw[2] == TL_IMG_FLAT) {
                uint32_t r = 0, k = tl_golomb_k(&m->run);
                while (x + r < img->width) {
                    const uint8_t *q = row + (size_t)(x + r) * 3u;
                    if (q[1] != cur[0][x] || ((q[0] - q[1] + 128) & 255) != cur[1][x] ||
                        ((q[2] - q[1] + 128) & 255) != cur[2][x]) {
                        break;
                    }
                    r++;
                }
                tl_golomb_put(&w, r, k, 16u);
                tl_golomb_update(&m->run, r);
                for (; r > 0u; r--, x++) {
                    for (p = 0; p < 3u; p++) {
                        cur[p][x + 1u] = cur[p][x];
                    }
                }
                if (x == img->width) {
                    break;
                }
                px = row + (size_t)x * 3u;
                for (p = 0; p < 3u; p++) {
                    raw[p] = tl_img_raw(m, cur[p], up[p], x);
                }
            }
            v[0] = px[1];
            v[1] = (int16_t)((px[0] - px[1] + 128) & 255);
            v[2] = (int16_t)((px[2] - px[1] + 128) & 255);
            for (p = 0; p < 3u; p++) {
                tl_ls_ctx_t *t;
                int32_t sign, pred = tl_img_predict(m, p, cur[p], up[p], x, raw[p], &t, &sign);
                int32_t e = tl_img_mod_error(sign * (v[p] - pred));
                uint32_t k = tl_img_k(t);
                tl_golomb_put(&w, tl_img_map(e, k, t), k, 8u);
                tl_img_update(t, e);
                cur[p][x + 1u] = v[p];
            }
        }
    }
    if (rc == TL_OK) {
        tl_bw_finish(&w);
    }
    free(m->rows);
    free(m);
    return rc;
}

int tl_image_decode(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                    uint8_t *rgb, char *msg, size_t msg_len)
{
    tl_img_model_t *m;
    tl_br_t r;
    uint32_t x, y, p;
    int rc = TL_OK, bad = 0;
    if (data == NULL || (rgb == NULL && width && height)) {
        tl_msgf(msg, msg_len, "image: NULL data");
        return TL_ERR_NULL;
    }
    if (len < 1u || data[0] != TL_IMG_FORMAT) {
        tl_msgf(msg, msg_len, "image: stream format %u, this build reads %u",
                len ? (unsigned)data[0] : 0u, (unsigned)TL_IMG_FORMAT);
        return len ? TL_ERR_UNSUPPORTED : TL_ERR_CORRUPT;
    }
    m = (tl_img_model_t *)malloc(sizeof(*m));
    if (m == NULL || tl_img_model_init(m, width) != TL_OK) {
        free(m);
        tl_msgf(msg, msg_len, "image: out of memory");
        return TL_ERR_NOMEM;
    }
    tl_br_init(&r, data + 1, len - 1u);
    for (y = 0; y < height && !bad; y++) {
        uint8_t *row = rgb + (size_t)y * width * 3u;
        int16_t *cur[3], *up[3];
        tl_img_row_begin(m, y, cur, up);
        for (x = 0; x < width; x++) {
            int16_t v[3];
            int32_t raw[3];
            int interrupted = 0;
            for (p = 0; p < 3u; p++) {
                raw[p] = tl_img_raw(m, cur[p], up[p], x);
            }
            if (raw[0] == TL_IMG_FLAT && raw[1] == TL_IMG_FLAT && raw[2] == TL_IMG_FLAT) {
                uint32_t run = tl_golomb_get(&r, tl_golomb_k(&m->run), 16u, &bad);
                if (bad || run > width - x) {
                    bad = 1;
                    break;
                }
                tl_golomb_update(&m->run, run);
                for (; run > 0u; run--, x++) {
                    for (p = 0; p < 3u; p++) {
                        cur[p][x + 1u] = cur[p][x];
                    }
                    row[3u * x] = (uint8_t)(cur[1][x + 1u] + cur[0][x + 1u] - 128);
                    row[3u * x + 1u] = (uint8_t)cur[0][x + 1u];
                    row[3u * x + 2u] = (uint8_t)(cur[2][x + 1u] + cur[0][x + 1u] - 128);
                }
                if (x == width) {
                    break;
                }
                for (p = 0; p < 3u; p++) {
                    raw[p] = tl_img_raw(m, cur[p], up[p], x);
                }
                interrupted = 1;
            }
            for (p = 0; p < 3u; p++) {
                tl_ls_ctx_t *t;
                int32_t sign, pred = tl_img_predict(m, p, cur[p], up[p], x, raw[p], &t, &sign);
                uint32_t k = tl_img_k(t);
                uint32_t mv = tl_golomb_get(&r, k, 8u, &bad);
                int32_t e;
                if (mv > 255u) {
                    bad = 1;
                }
                e = tl_img_unmap(mv, k, t);
                tl_img_update(t, e);
                v[p] = (int16_t)((pred + sign * e) & 255);
                cur[p][x + 1u] = v[p];
            }
            /* The pixel that ends a run differs from the run's (else the
             * encoder would have made the run longer). */
            if (interrupted && v[0] == cur[0][x] && v[1] == cur[1][x] && v[2] == cur[2][x]) {
                bad = 1;
            }
            if (bad) {
                break;
            }
            row[3u * x] = (uint8_t)(v[1] + v[0] - 128);
            row[3u * x + 1u] = (uint8_t)v[0];
            row[3u * x + 2u] = (uint8_t)(v[2] + v[0] - 128);
        }
        if (r.overrun > 8u) {
            bad = 1; /* far past the end: stop early */
        }
    }
    if (bad || tl_br_finish(&r) != TL_OK) {
        tl_msgf(msg, msg_len,
                "image: the coded data is damaged (it is not a %lux%lu image; stopped at row %lu)",
                (unsigned long)width, (unsigned long)height,
                (unsigned long)(y < height ? y : height));
        rc = TL_ERR_CORRUPT;
    }
    free(m->rows);
    free(m);
    return rc;
}
