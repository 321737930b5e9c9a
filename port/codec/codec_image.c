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

#define TL_IMG_FORMAT TL_IMAGE_FORMAT_LOCO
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
    /* raw -> 2 * context (0..364) + 1 if the merging took a minus sign off */
    uint16_t merged[TL_IMG_RAW];
    int16_t *rows;              /* 3 planes x 2 rows x (width + 2) */
    /* 3 planes x width: TL_IMG_FLAT + the shares of d - b and b - c in the
     * raw index, for the whole row at once (they depend on the row above
     * only); the sample then adds the share of c - a. */
    int16_t *upq;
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
        m->merged[i] = (uint16_t)(2 * (81 * sg * q1 + 9 * sg * q2 + sg * q3) + (sg < 0));
    }
    m->width = width;
    m->rows = (int16_t *)calloc((size_t)6u * (width + 2u), sizeof(int16_t));
    m->upq = (int16_t *)malloc((size_t)3u * (width + 1u) * sizeof(int16_t));
    return m->rows != NULL && m->upq != NULL ? TL_OK : TL_ERR_NOMEM;
}

static void tl_img_model_free(tl_img_model_t *m)
{
    if (m != NULL) {
        free(m->rows);
        free(m->upq);
        free(m);
    }
}

static int16_t *tl_img_row(const tl_img_model_t *m, uint32_t plane, uint32_t y)
{
    return m->rows + ((size_t)plane * 2u + (y & 1u)) * (m->width + 2u);
}

/* Before row y: the padding of the row above and of this row, and the
 * row above's part of every sample's raw neighbourhood index. */
static void tl_img_row_begin(tl_img_model_t *m, uint32_t y, int16_t *cur[3], int16_t *up[3],
                             const int16_t *upq[3])
{
    uint32_t p, x;
    for (p = 0; p < 3u; p++) {
        int16_t *restrict q = m->upq + (size_t)p * (m->width + 1u);
        const int16_t *restrict q2 = m->quant[2];
        const int16_t *restrict u;
        cur[p] = tl_img_row(m, p, y);
        up[p] = tl_img_row(m, p, y + 1u);
        if (y == 0u) {
            memset(up[p], 0, (m->width + 2u) * sizeof(int16_t));
        }
        up[p][0] = up[p][1];
        up[p][m->width + 1u] = up[p][m->width];
        cur[p][0] = up[p][1];
        u = up[p];
        /* b = u[x + 1], c = u[x], d = u[x + 2]: d - b at x is b - c at
         * x + 1, so each step of the row is quantised once (to -4..4), then
         * q[x] = 81 q(d - b) + 9 q(b - c), in place. */
        for (x = 0; x <= m->width; x++) {
            q[x] = q2[u[x + 1u] - u[x] + 255];
        }
        for (x = 0; x < m->width; x++) {
            q[x] = (int16_t)(TL_IMG_FLAT + 81 * q[x + 1u] + 9 * q[x]);
        }
        upq[p] = q;
    }
}

/* A decoded row's samples (from index 1 of the planes' rows) as RGB. */
static void tl_img_row_rgb(int16_t *const cur[3], uint32_t width, uint8_t *restrict row)
{
    const int16_t *restrict g = cur[0] + 1, *restrict rg = cur[1] + 1, *restrict bg = cur[2] + 1;
    uint32_t x;
    for (x = 0; x < width; x++) {
        row[3u * x] = (uint8_t)(rg[x] + g[x] - 128);
        row[3u * x + 1u] = (uint8_t)g[x];
        row[3u * x + 2u] = (uint8_t)(bg[x] + g[x] - 128);
    }
}

static inline uint32_t tl_img_k(const tl_ls_ctx_t *t)
{
    const uint32_t n = (uint32_t)t->n, a = (uint32_t)t->a;
    uint32_t k;
    if (n >= a) {
        return 0;
    }
#if defined(__GNUC__)
    k = (uint32_t)(__builtin_clz(n) - __builtin_clz(a));
#else
    for (k = 0; (a >> k) > 1u; k++) {
    }
    {
        uint32_t kn;
        for (kn = 0; (n >> kn) > 1u; kn++) {
        }
        k -= kn;
    }
#endif
    return k + ((n << k) < a ? 1u : 0u);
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

/* The regular-mode context of a sample and its corrected prediction, from
 * its raw neighbourhood index; *neg says the context's sign is minus. */
static inline int32_t tl_img_predict(tl_img_model_t *m, tl_ls_ctx_t *ctx, int32_t a, int32_t b,
                                     int32_t c, int32_t raw, tl_ls_ctx_t **t, int32_t *neg)
{
    const uint32_t cs = m->merged[raw];
    int32_t pred = tl_img_med(a, b, c);
    *t = &ctx[cs >> 1];
    *neg = (int32_t)(cs & 1u);
    pred += *neg ? -(*t)->c : (*t)->c;
    return pred < 0 ? 0 : (pred > 255 ? 255 : pred);
}

/* Regular mode, one sample v of a plane with contexts ctx. */
static inline void tl_img_put_sample(tl_img_model_t *m, tl_ls_ctx_t *ctx, tl_bw_t *w, int32_t a,
                                     int32_t b, int32_t c, int32_t raw, int32_t v)
{
    tl_ls_ctx_t *t;
    int32_t neg, pred = tl_img_predict(m, ctx, a, b, c, raw, &t, &neg);
    int32_t e = tl_img_mod_error(neg ? pred - v : v - pred);
    uint32_t k = tl_img_k(t);
    tl_golomb_put(w, tl_img_map(e, k, t), k, 8u);
    tl_img_update(t, e);
}

/* tl_golomb_get(r, k, 8, bad) with the common case (a quotient under
 * TL_GOLOMB_ESCAPE) read from one refill: the same bits, the same result. */
static inline uint32_t tl_img_golomb_get(tl_br_t *r, uint32_t k, int *bad)
{
    uint32_t z, len, v;
    if (r->n < 32u) {
        tl_br_refill(r);
    }
    /* n >= 32: the first 24 bits are the stream's; a one among them is
     * found by clz, whatever lies below n. */
    z = r->acc != 0u ? tl_clz64(r->acc) : 64u;
    if (z >= TL_GOLOMB_ESCAPE) {
        return tl_golomb_get(r, k, 8u, bad);
    }
    len = z + 1u + k;
    if (len > r->n) {
        tl_br_refill(r);
    }
    v = (z << k) | (uint32_t)(((r->acc << (z + 1u)) >> 1) >> (63u - k));
    r->acc <<= len;
    r->n -= len;
    return v;
}

/* The inverse: the sample's value 0..255; *bad set when the code cannot be
 * one the encoder writes. */
static inline int32_t tl_img_get_sample(tl_img_model_t *m, tl_ls_ctx_t *ctx, tl_br_t *r, int32_t a,
                                        int32_t b, int32_t c, int32_t raw, int *bad)
{
    tl_ls_ctx_t *t;
    int32_t neg, pred = tl_img_predict(m, ctx, a, b, c, raw, &t, &neg);
    uint32_t k = tl_img_k(t);
    uint32_t mv = tl_img_golomb_get(r, k, bad);
    int32_t e;
    if (mv > 255u) {
        *bad = 1;
    }
    e = tl_img_unmap(mv, k, t);
    tl_img_update(t, e);
    return (pred + (neg ? -e : e)) & 255;
}

/* The raw neighbourhood index of a sample: the row above's part q and
 * the share of c - a. */
#define TL_IMG_RAW_AT(m, q, c, a) ((int32_t)(q) + (m)->quant[2][(c) - (a) + 255])

/* A pixel's neighbours in the three planes (a left, b above, c above
 * left) and its raw neighbourhood indexes; a local, kept in registers. */
typedef struct {
    int32_t a0, a1, a2, b0, b1, b2, c0, c1, c2, raw0, raw1, raw2;
} tl_img_nb_t;

/* The neighbours of pixel x from the row above (a0..a2 are set); 1 when
 * all three planes are flat there (run mode). */
static inline int tl_img_nb_at(const tl_img_model_t *m, int16_t *const up[3],
                               const int16_t *const upq[3], uint32_t x, tl_img_nb_t *n)
{
    n->c0 = up[0][x];
    n->c1 = up[1][x];
    n->c2 = up[2][x];
    n->b0 = up[0][x + 1u];
    n->b1 = up[1][x + 1u];
    n->b2 = up[2][x + 1u];
    n->raw0 = TL_IMG_RAW_AT(m, upq[0][x], n->c0, n->a0);
    n->raw1 = TL_IMG_RAW_AT(m, upq[1][x], n->c1, n->a1);
    n->raw2 = TL_IMG_RAW_AT(m, upq[2][x], n->c2, n->a2);
    return n->raw0 == TL_IMG_FLAT && n->raw1 == TL_IMG_FLAT && n->raw2 == TL_IMG_FLAT;
}

/* Pixel x's samples into the planes' rows; they are the next pixel's a. */
static inline void tl_img_nb_set(int16_t *const cur[3], uint32_t x, tl_img_nb_t *n, int32_t v0,
                                 int32_t v1, int32_t v2)
{
    cur[0][x + 1u] = (int16_t)v0;
    cur[1][x + 1u] = (int16_t)v1;
    cur[2][x + 1u] = (int16_t)v2;
    n->a0 = v0;
    n->a1 = v1;
    n->a2 = v2;
}

/* A run of r pixels from x: each repeats the left one. */
static inline void tl_img_nb_run(int16_t *const cur[3], uint32_t x, uint32_t r, tl_img_nb_t *n)
{
    for (; r > 0u; r--, x++) {
        tl_img_nb_set(cur, x, n, n->a0, n->a1, n->a2);
    }
}

int tl_image_encode_loco(const tl_image_t *img, tl_codec_buf_t *out)
{
    tl_img_model_t *m;
    tl_bw_t w;
    uint32_t x, y;
    int rc = TL_OK;
    if (img == NULL || out == NULL || (img->data == NULL && img->width && img->height)) {
        return TL_ERR_NULL;
    }
    m = (tl_img_model_t *)calloc(1u, sizeof(*m));
    if (m == NULL || tl_img_model_init(m, img->width) != TL_OK) {
        tl_img_model_free(m);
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
        const int16_t *upq[3];
        tl_img_nb_t n;
        /* worst case: every sample escaped (24 + 8 bits), one run code */
        rc = tl_bw_reserve(&w, (size_t)img->width * 3u * 32u + 64u);
        if (rc != TL_OK) {
            break;
        }
        tl_img_row_begin(m, y, cur, up, upq);
        n.a0 = cur[0][0];
        n.a1 = cur[1][0];
        n.a2 = cur[2][0];
        for (x = 0; x < img->width; x++) {
            const uint8_t *px = row + (size_t)x * 3u;
            if (tl_img_nb_at(m, up, upq, x, &n)) {
                uint32_t r = 0, k = tl_golomb_k(&m->run);
                while (x + r < img->width) {
                    const uint8_t *q = row + (size_t)(x + r) * 3u;
                    if (q[1] != n.a0 || ((q[0] - q[1] + 128) & 255) != n.a1 ||
                        ((q[2] - q[1] + 128) & 255) != n.a2) {
                        break;
                    }
                    r++;
                }
                tl_golomb_put(&w, r, k, 16u);
                tl_golomb_update(&m->run, r);
                tl_img_nb_run(cur, x, r, &n);
                x += r;
                if (x == img->width) {
                    break;
                }
                px = row + (size_t)x * 3u;
                (void)tl_img_nb_at(m, up, upq, x, &n);
            }
            {
                const int32_t v0 = px[1], v1 = (px[0] - px[1] + 128) & 255,
                              v2 = (px[2] - px[1] + 128) & 255;
                tl_img_put_sample(m, m->ctx[0], &w, n.a0, n.b0, n.c0, n.raw0, v0);
                tl_img_put_sample(m, m->ctx[1], &w, n.a1, n.b1, n.c1, n.raw1, v1);
                tl_img_put_sample(m, m->ctx[2], &w, n.a2, n.b2, n.c2, n.raw2, v2);
                tl_img_nb_set(cur, x, &n, v0, v1, v2);
            }
        }
    }
    if (rc == TL_OK) {
        tl_bw_finish(&w);
    }
    tl_img_model_free(m);
    return rc;
}

int tl_image_decode_loco(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                         uint8_t *rgb, char *msg, size_t msg_len)
{
    tl_img_model_t *m;
    tl_br_t r;
    uint32_t x, y;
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
    m = (tl_img_model_t *)calloc(1u, sizeof(*m));
    if (m == NULL || tl_img_model_init(m, width) != TL_OK) {
        tl_img_model_free(m);
        tl_msgf(msg, msg_len, "image: out of memory");
        return TL_ERR_NOMEM;
    }
    tl_br_init(&r, data + 1, len - 1u);
    for (y = 0; y < height && !bad; y++) {
        uint8_t *row = rgb + (size_t)y * width * 3u;
        int16_t *cur[3], *up[3];
        const int16_t *upq[3];
        tl_img_nb_t n;
        tl_img_row_begin(m, y, cur, up, upq);
        n.a0 = cur[0][0];
        n.a1 = cur[1][0];
        n.a2 = cur[2][0];
        for (x = 0; x < width; x++) {
            int32_t v0, v1, v2;
            int interrupted = 0;
            if (tl_img_nb_at(m, up, upq, x, &n)) {
                uint32_t run = tl_golomb_get(&r, tl_golomb_k(&m->run), 16u, &bad);
                if (bad || run > width - x) {
                    bad = 1;
                    break;
                }
                tl_golomb_update(&m->run, run);
                tl_img_nb_run(cur, x, run, &n);
                x += run;
                if (x == width) {
                    break;
                }
                (void)tl_img_nb_at(m, up, upq, x, &n);
                interrupted = 1;
            }
            v0 = tl_img_get_sample(m, m->ctx[0], &r, n.a0, n.b0, n.c0, n.raw0, &bad);
            v1 = tl_img_get_sample(m, m->ctx[1], &r, n.a1, n.b1, n.c1, n.raw1, &bad);
            v2 = tl_img_get_sample(m, m->ctx[2], &r, n.a2, n.b2, n.c2, n.raw2, &bad);
            /* The pixel that ends a run differs from the run's (else the
             * encoder would have made the run longer). */
            if (interrupted && v0 == n.a0 && v1 == n.a1 && v2 == n.a2) {
                bad = 1;
            }
            if (bad) {
                break;
            }
            tl_img_nb_set(cur, x, &n, v0, v1, v2);
        }
        /* The row's pixels, once it is decoded: byte stores inside the loop
         * above could alias the model and the reader, which would then be
         * reloaded at every sample. */
        if (!bad) {
            tl_img_row_rgb(cur, width, row);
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
    tl_img_model_free(m);
    return rc;
}
