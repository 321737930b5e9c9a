/*
 * Lossless range-point codec (codec.h): tl_point_t lists, in the order
 * given, whatever it is; lists that come from a depth image or a scanning
 * sensor (rows of points, left to right) cost the least.
 *
 * Stream format 1: one byte 1 (the format), one byte of flags (bit 0: some
 * point has non-zero reserved bytes; bit 1: a sensor origin follows; other
 * bits 0), with bit 1 the origin's x, y, z (int32, little endian: where
 * the rays of the points start, e.g. the camera), then bits, most
 * significant first, zero-padded to a whole byte. Every value below is an
 * adaptive Golomb-Rice code (codec_internal.h) in its own context; a
 * "difference" is the 32-bit two's complement difference of a value and
 * its prediction, zigzag-mapped (0, -1, 1, -2... -> 0, 1, 2, 3...).
 *
 * The points are cut into rows: maximal runs of consecutive points with
 * the same v. Per row, with the previous row's values as predictions (0
 * before the first row, 1 for the step):
 *   dv    difference of v - previous v from the previous row's dv
 *   n     difference of the row's point count from the previous row's
 *   u0    difference of the first point's u from the previous row's
 *   if n >= 2: for n >= 3 a bit, 1 when every u - u_left in the row is
 *         the same (n = 2: always so, no bit); then the difference of
 *         that step from the previous step, else for each point after the
 *         first the difference of its u - u_left from the previous
 *         point's (the first predicted by the previous step); the step is
 *         then the row's last u - u_left
 *   label runs until the row's n points are covered: the difference of
 *         the label from the previous run's, then the run length - 1
 *         (runs are maximal: two runs of a row differ in label)
 *   patch runs, the same way in contexts of their own (the patch is the
 *         sensor's spacing, usually one value for a row or a frame)
 *   if flag bit 0, the 2 reserved bytes of every point, 8 bits each
 *   x, y, z of every point: the difference from a prediction made from
 *         the points left of it (L, and LL left of that) in the row and
 *         above it (U at the same u in the previous row, UL at L's u):
 *           planar  L + U - UL         (L, U and UL exist)
 *           linear  2 L - LL           (L and LL exist)
 *           left    L                  (only L)
 *           up      U                  (only U)
 *           none    the previous point in the list, or 0 for the first
 *         when both planar and linear are possible, the one whose sum of
 *         |x|, |y|, |z| errors was smaller at L (linear when L could not
 *         tell). Without an origin each coordinate's difference is coded
 *         in a context of the coordinate, the kind of prediction and the
 *         size of L's summed error (6 classes: 0, <= 2, <= 8, <= 32,
 *         <= 128, more). With an origin, the error is mostly along the
 *         ray (a depth error): the axis m where the ray from the origin
 *         to the prediction is longest is coded first (a "major"
 *         context), then for each other axis a the difference from
 *         round(e_m * ray_a / ray_m), e_m clamped to +-2^20 and rounded
 *         half up (a "minor" context), both by kind and size as above.
 */
#include <stdlib.h>
#include <string.h>

#include "codec_internal.h"

#define TL_PTS_FORMAT 1u
#define TL_PTS_KINDS 5u
#define TL_PTS_MAG 6u
#define TL_PTS_UP_MIN 1024u

enum { K_PLANAR = 0, K_LINEAR = 1, K_LEFT = 2, K_UP = 3, K_NONE = 4 };

typedef struct {
    tl_golomb_t dv, n, u0, step, du, label, run, patch, patch_run;
    tl_golomb_t xyz[3][TL_PTS_KINDS][TL_PTS_MAG];
    tl_golomb_t major[TL_PTS_KINDS][TL_PTS_MAG], minor[TL_PTS_KINDS][TL_PTS_MAG];
    int have_origin;
    int64_t origin[3];
    uint32_t *up;               /* u -> 1 + index of the previous row's point there, or 0 */
    uint32_t up_n;              /* entries of up (u >= up_n: 0); grown as u needs */
    uint32_t *err;              /* per point: summed |error| (capped), for the next one's context */
    uint8_t *better;            /* per point: 1 if planar predicted it better than linear, 2 if linear */
} tl_pts_model_t;

static int tl_pts_model_init(tl_pts_model_t *m, uint32_t n)
{
    uint32_t c, k, g;
    tl_golomb_init(&m->dv, 2u);
    tl_golomb_init(&m->n, 2u);
    tl_golomb_init(&m->u0, 2u);
    tl_golomb_init(&m->step, 2u);
    tl_golomb_init(&m->du, 2u);
    tl_golomb_init(&m->label, 2u);
    tl_golomb_init(&m->run, 8u);
    tl_golomb_init(&m->patch, 2u);
    tl_golomb_init(&m->patch_run, 8u);
    for (c = 0; c < 3u; c++) {
        for (k = 0; k < TL_PTS_KINDS; k++) {
            for (g = 0; g < TL_PTS_MAG; g++) {
                tl_golomb_init(&m->xyz[c][k][g], 16u);
            }
        }
    }
    for (k = 0; k < TL_PTS_KINDS; k++) {
        for (g = 0; g < TL_PTS_MAG; g++) {
            tl_golomb_init(&m->major[k][g], 16u);
            tl_golomb_init(&m->minor[k][g], 4u);
        }
    }
    m->have_origin = 0;
    /* a row's u are the image's columns: up grows to the widest (zeroing
     * all 65,536 u a frame was a tenth of the decoder's work) */
    m->up_n = TL_PTS_UP_MIN;
    m->up = (uint32_t *)calloc(m->up_n, sizeof(uint32_t));
    m->err = (uint32_t *)malloc((size_t)(n ? n : 1u) * sizeof(uint32_t));
    m->better = (uint8_t *)malloc(n ? n : 1u);
    if (m->up == NULL || m->err == NULL || m->better == NULL) {
        free(m->up);
        free(m->err);
        free(m->better);
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

static void tl_pts_model_free(tl_pts_model_t *m)
{
    free(m->up);
    free(m->err);
    free(m->better);
}

static uint32_t tl_pts_mag_class(uint32_t e)
{
    return e == 0u ? 0u : (e <= 2u ? 1u : (e <= 8u ? 2u : (e <= 32u ? 3u : (e <= 128u ? 4u : 5u))));
}

static uint32_t tl_abs_diff(uint32_t d)
{
    return (d >> 31) ? 0u - d : d;
}

static uint32_t tl_pts_coord(const tl_point_t *p, uint32_t c)
{
    return (uint32_t)(c == 0u ? p->x_mm : (c == 1u ? p->y_mm : p->z_mm));
}

/* The row index structure shared by encoder and decoder: point i's row
 * starts at `row0` (0-based index in the list) and the previous row at
 * `prev0` with `prev_n` points; m->up maps the previous row's u values. */
typedef struct {
    uint32_t row0, prev0, prev_n;
    int have_prev;
} tl_pts_rows_t;

/* The previous row's point at u: 1 + its index, or 0. */
static uint32_t tl_pts_up(const tl_pts_model_t *m, uint32_t u)
{
    return u < m->up_n ? m->up[u] : 0u;
}

/* Move the "previous row" to the row that just ended (its points are
 * pts[r->row0 .. row0 + n - 1]). TL_OK or TL_ERR_NOMEM. */
static int tl_pts_next_row(tl_pts_model_t *m, tl_pts_rows_t *r, const tl_point_t *pts,
                           uint32_t n)
{
    uint32_t i, need = 0;
    if (r->have_prev) {
        for (i = 0; i < r->prev_n; i++) {
            m->up[pts[r->prev0 + i].u] = 0;
        }
    }
    for (i = 0; i < n; i++) {
        need = pts[r->row0 + i].u >= need ? pts[r->row0 + i].u + 1u : need;
    }
    if (need > m->up_n) {
        uint32_t grown = m->up_n * 2u > need ? m->up_n * 2u : need;
        uint32_t *up = (uint32_t *)realloc(m->up, (size_t)grown * sizeof(uint32_t));
        if (up == NULL) {
            return TL_ERR_NOMEM;
        }
        memset(up + m->up_n, 0, (size_t)(grown - m->up_n) * sizeof(uint32_t));
        m->up = up;
        m->up_n = grown;
    }
    for (i = 0; i < n; i++) {
        m->up[pts[r->row0 + i].u] = r->row0 + i + 1u;
    }
    r->prev0 = r->row0;
    r->prev_n = n;
    r->have_prev = 1;
    r->row0 += n;
    return TL_OK;
}

/* Floor of a / b for b > 0 (C99 division truncates toward zero). */
static int64_t tl_floor_div64(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* Prediction of point i (j-th of its row; its u is known) for x, y, z:
 * the kind, and the predicted values. Also the two candidates'
 * availability, so the caller can record which did better. */
static uint32_t tl_pts_predict(const tl_pts_model_t *m, const tl_point_t *pts, uint32_t i,
                               uint32_t j, uint32_t pred[3], uint32_t cand[2][3], int *both)
{
    const tl_point_t *L = j >= 1u ? &pts[i - 1u] : NULL;
    const tl_point_t *LL = j >= 2u ? &pts[i - 2u] : NULL;
    uint32_t ui = tl_pts_up(m, pts[i].u), uli = L != NULL ? tl_pts_up(m, L->u) : 0u, c, kind;
    const tl_point_t *U = ui ? &pts[ui - 1u] : NULL, *UL = uli ? &pts[uli - 1u] : NULL;
    int planar = L != NULL && U != NULL && UL != NULL, linear = LL != NULL;
    *both = planar && linear;
    for (c = 0; c < 3u; c++) {
        if (planar) {
            cand[0][c] = tl_pts_coord(L, c) + tl_pts_coord(U, c) - tl_pts_coord(UL, c);
        }
        if (linear && j >= 3u) {
            /* the slope over two steps: half the noise of one */
            int64_t l = (int32_t)tl_pts_coord(L, c), lll = (int32_t)tl_pts_coord(&pts[i - 3u], c);
            cand[1][c] = (uint32_t)(int32_t)(l + tl_floor_div64(l - lll + 1, 2));
        } else if (linear) {
            cand[1][c] = 2u * tl_pts_coord(L, c) - tl_pts_coord(LL, c);
        }
    }
    if (*both) {
        kind = m->better[i - 1u] == 1u ? K_PLANAR : K_LINEAR;
    } else if (planar) {
        kind = K_PLANAR;
    } else if (linear) {
        kind = K_LINEAR;
    } else if (L != NULL) {
        kind = K_LEFT;
    } else if (U != NULL) {
        kind = K_UP;
    } else {
        kind = K_NONE;
    }
    for (c = 0; c < 3u; c++) {
        switch (kind) {
        case K_PLANAR: pred[c] = cand[0][c]; break;
        case K_LINEAR: pred[c] = cand[1][c]; break;
        case K_LEFT: pred[c] = tl_pts_coord(L, c); break;
        case K_UP: pred[c] = tl_pts_coord(U, c); break;
        default: pred[c] = i > 0u ? tl_pts_coord(&pts[i - 1u], c) : 0u; break;
        }
    }
    return kind;
}

/* After point i is known: its summed error and which candidate did better. */
static void tl_pts_record(tl_pts_model_t *m, const tl_point_t *pts, uint32_t i,
                          const uint32_t pred[3], uint32_t cand[2][3], int both)
{
    uint32_t c, e = 0, ep = 0, el = 0;
    for (c = 0; c < 3u; c++) {
        uint32_t v = tl_pts_coord(&pts[i], c), a = tl_abs_diff(v - pred[c]);
        e = e + (a > 0x00FFFFFFu ? 0x00FFFFFFu : a);
        if (both) {
            uint32_t ap = tl_abs_diff(v - cand[0][c]), al = tl_abs_diff(v - cand[1][c]);
            ep += ap > 0x00FFFFFFu ? 0x00FFFFFFu : ap;
            el += al > 0x00FFFFFFu ? 0x00FFFFFFu : al;
        }
    }
    m->err[i] = e;
    m->better[i] = (uint8_t)(both ? (ep < el ? 1u : 2u) : 0u);
}

/* The ray from the origin to the prediction: its longest axis, and for
 * the other two axes the part of an error e along that axis they share. */
static uint32_t tl_pts_ray(const tl_pts_model_t *m, const uint32_t pred[3], int64_t d[3])
{
    uint32_t c, major = 0;
    int64_t best = -1;
    for (c = 0; c < 3u; c++) {
        int64_t a;
        d[c] = (int64_t)(int32_t)pred[c] - m->origin[c];
        a = d[c] < 0 ? -d[c] : d[c];
        if (a > best) {
            best = a;
            major = c;
        }
    }
    return major;
}

static uint32_t tl_pts_minor_pred(uint32_t e_major, const int64_t d[3], uint32_t a, uint32_t major)
{
    int64_t e = (int64_t)(int32_t)e_major, num, den = d[major];
    const int64_t lim = (int64_t)1 << 20;
    if (den == 0) {
        return 0;
    }
    e = e > lim ? lim : (e < -lim ? -lim : e);
    num = e * d[a]; /* |d[a]| <= |den| < 2^33: fits */
    if (den < 0) {
        num = -num;
        den = -den;
    }
    return (uint32_t)(int32_t)tl_floor_div64(2 * num + den, 2 * den);
}

static int tl_pts_reserved_any(const tl_point_t *pts, uint32_t n)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        if (pts[i].reserved[0] | pts[i].reserved[1]) {
            return 1;
        }
    }
    return 0;
}

/* Bits one point can take at most: 3 coordinates, u, label and patch
 * with their runs (and slack), reserved. */
#define TL_PTS_MAX_BITS_PER_POINT (10u * (TL_GOLOMB_ESCAPE + 1u + 32u) + 16u)

/* A point's label (TL_PTS_LABEL) or patch: the byte fields coded as runs. */
enum { TL_PTS_LABEL = 0, TL_PTS_PATCH = 1 };

static uint8_t *tl_pts_field(tl_point_t *p, int which)
{
    return which == TL_PTS_LABEL ? &p->label : &p->patch;
}

static uint32_t tl_pts_field_of(const tl_point_t *p, int which)
{
    return which == TL_PTS_LABEL ? p->label : p->patch;
}

/* The runs of one field over a row's rn points: per maximal run, the
 * difference of its value from the previous run's (*last, carried from row
 * to row) in context val, then its length - 1 in context run. */
static void tl_pts_put_runs(tl_bw_t *w, tl_golomb_t *val, tl_golomb_t *run,
                            const tl_point_t *row, uint32_t rn, int which, uint32_t *last)
{
    uint32_t j, left;
    for (j = 0; j < rn; j += left) {
        uint32_t l = tl_pts_field_of(&row[j], which);
        left = 1;
        while (j + left < rn && tl_pts_field_of(&row[j + left], which) == l) {
            left++;
        }
        tl_golomb_put_signed(w, val, l - *last);
        tl_golomb_put(w, left - 1u, tl_golomb_k(run), 32u);
        tl_golomb_update(run, left - 1u);
        *last = l;
    }
}

/* tl_pts_put_runs read back into the row; *bad on anything the encoder
 * would not have written. */
static void tl_pts_get_runs(tl_br_t *r, tl_golomb_t *val, tl_golomb_t *run, tl_point_t *row,
                            uint32_t rn, int which, uint32_t *last, int *bad)
{
    uint32_t j, left, k;
    for (j = 0; j < rn && !*bad; j += left) {
        uint32_t l = *last + tl_golomb_get_signed(r, val, bad);
        left = tl_golomb_get(r, tl_golomb_k(run), 32u, bad) + 1u;
        tl_golomb_update(run, left - 1u);
        /* runs are maximal: the next run of a row has another value */
        if (*bad || l > 0xFFu || left == 0u || left > rn - j || (j > 0u && l == *last)) {
            *bad = 1;
            break;
        }
        for (k = 0; k < left; k++) {
            *tl_pts_field(&row[j + k], which) = (uint8_t)l;
        }
        *last = l;
    }
}

int tl_points_encode(const tl_point_t *pts, uint32_t n, const int32_t *origin,
                     tl_codec_buf_t *out)
{
    tl_pts_model_t m;
    tl_pts_rows_t rows;
    tl_bw_t w;
    uint32_t i, prev_v = 0, prev_dv = 0, prev_n = 0, prev_u0 = 0, step = 1, label = 0, patch = 0;
    int rc, resv;
    if (out == NULL || (n > 0u && pts == NULL)) {
        return TL_ERR_NULL;
    }
    if (tl_pts_model_init(&m, n) != TL_OK) {
        return TL_ERR_NOMEM;
    }
    resv = tl_pts_reserved_any(pts, n);
    tl_bw_init(&w, out, 0);
    rc = tl_bw_reserve(&w, 16u * 8u);
    if (rc == TL_OK) {
        uint32_t c;
        out->data[out->len++] = (uint8_t)TL_PTS_FORMAT;
        out->data[out->len++] = (uint8_t)((resv ? 1u : 0u) | (origin != NULL ? 2u : 0u));
        if (origin != NULL) {
            m.have_origin = 1;
            for (c = 0; c < 3u; c++) {
                uint32_t v = (uint32_t)origin[c];
                m.origin[c] = origin[c];
                out->data[out->len++] = (uint8_t)v;
                out->data[out->len++] = (uint8_t)(v >> 8);
                out->data[out->len++] = (uint8_t)(v >> 16);
                out->data[out->len++] = (uint8_t)(v >> 24);
            }
        }
    }
    memset(&rows, 0, sizeof(rows));
    i = 0;
    while (i < n && rc == TL_OK) {
        uint32_t rn = 1, j, dv, uniform = 1;
        while (i + rn < n && pts[i + rn].v == pts[i].v) {
            rn++;
        }
        rc = tl_bw_reserve(&w, (size_t)rn * TL_PTS_MAX_BITS_PER_POINT + 256u);
        if (rc != TL_OK) {
            break;
        }
        dv = (uint32_t)pts[i].v - prev_v;
        tl_golomb_put_signed(&w, &m.dv, dv - prev_dv);
        tl_golomb_put_signed(&w, &m.n, rn - prev_n);
        tl_golomb_put_signed(&w, &m.u0, (uint32_t)pts[i].u - prev_u0);
        prev_dv = dv;
        prev_v = pts[i].v;
        prev_n = rn;
        prev_u0 = pts[i].u;
        if (rn >= 2u) {
            uint32_t du0 = (uint32_t)pts[i + 1u].u - pts[i].u;
            for (j = 2; j < rn && uniform; j++) {
                uniform = (uint32_t)pts[i + j].u - pts[i + j - 1u].u == du0;
            }
            if (rn >= 3u) {
                tl_bw_put(&w, uniform, 1u);
            }
            if (uniform) {
                tl_golomb_put_signed(&w, &m.step, du0 - step);
                step = du0;
            } else {
                for (j = 1; j < rn; j++) {
                    uint32_t du = (uint32_t)pts[i + j].u - pts[i + j - 1u].u;
                    tl_golomb_put_signed(&w, &m.du, du - step);
                    step = du;
                }
            }
        }
        tl_pts_put_runs(&w, &m.label, &m.run, pts + i, rn, TL_PTS_LABEL, &label);
        tl_pts_put_runs(&w, &m.patch, &m.patch_run, pts + i, rn, TL_PTS_PATCH, &patch);
        if (resv) {
            for (j = 0; j < rn; j++) {
                tl_bw_put(&w, pts[i + j].reserved[0], 8u);
                tl_bw_put(&w, pts[i + j].reserved[1], 8u);
            }
        }
        for (j = 0; j < rn; j++) {
            uint32_t pred[3], cand[2][3], kind, mag, c;
            int both;
            kind = tl_pts_predict(&m, pts, i + j, j, pred, cand, &both);
            mag = j >= 1u ? tl_pts_mag_class(m.err[i + j - 1u]) : 0u;
            if (m.have_origin) {
                int64_t d[3];
                uint32_t major = tl_pts_ray(&m, pred, d);
                uint32_t em = tl_pts_coord(&pts[i + j], major) - pred[major];
                tl_golomb_put_signed(&w, &m.major[kind][mag], em);
                for (c = 0; c < 3u; c++) {
                    if (c != major) {
                        tl_golomb_put_signed(&w, &m.minor[kind][mag],
                                             tl_pts_coord(&pts[i + j], c) - pred[c] -
                                                 tl_pts_minor_pred(em, d, c, major));
                    }
                }
            } else {
                for (c = 0; c < 3u; c++) {
                    tl_golomb_put_signed(&w, &m.xyz[c][kind][mag],
                                         tl_pts_coord(&pts[i + j], c) - pred[c]);
                }
            }
            tl_pts_record(&m, pts, i + j, pred, cand, both);
        }
        rc = tl_pts_next_row(&m, &rows, pts, rn);
        i += rn;
    }
    if (rc == TL_OK) {
        tl_bw_finish(&w);
    }
    tl_pts_model_free(&m);
    return rc;
}

int tl_points_decode(const uint8_t *data, size_t len, uint32_t n, tl_point_t *pts, char *msg,
                     size_t msg_len)
{
    tl_pts_model_t m;
    tl_pts_rows_t rows;
    tl_br_t r;
    uint32_t i, prev_v = 0, prev_dv = 0, prev_n = 0, prev_u0 = 0, step = 1, label = 0, patch = 0;
    int bad = 0, resv;
    if (data == NULL || (n > 0u && pts == NULL)) {
        tl_msgf(msg, msg_len, "points: NULL data");
        return TL_ERR_NULL;
    }
    if (len < 2u || data[0] != TL_PTS_FORMAT || data[1] > 3u || ((data[1] & 2u) && len < 14u)) {
        tl_msgf(msg, msg_len, "points: stream format %u (flags %u), this build reads %u",
                len ? (unsigned)data[0] : 0u, len > 1u ? (unsigned)data[1] : 0u,
                (unsigned)TL_PTS_FORMAT);
        return len >= 2u && data[0] != TL_PTS_FORMAT ? TL_ERR_UNSUPPORTED : TL_ERR_CORRUPT;
    }
    resv = data[1] & 1u;
    if (tl_pts_model_init(&m, n) != TL_OK) {
        tl_msgf(msg, msg_len, "points: out of memory");
        return TL_ERR_NOMEM;
    }
    if (data[1] & 2u) {
        uint32_t c;
        m.have_origin = 1;
        for (c = 0; c < 3u; c++) {
            const uint8_t *p = data + 2 + 4u * c;
            m.origin[c] = (int32_t)((uint32_t)p[0] | ((uint32_t)p[1] << 8) |
                                    ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24));
        }
    }
    tl_br_init(&r, data + 2 + (m.have_origin ? 12u : 0u), len - 2u - (m.have_origin ? 12u : 0u));
    memset(&rows, 0, sizeof(rows));
    i = 0;
    while (i < n && !bad) {
        uint32_t rn, j, v, u;
        uint32_t dv = prev_dv + tl_golomb_get_signed(&r, &m.dv, &bad);
        rn = prev_n + tl_golomb_get_signed(&r, &m.n, &bad);
        u = prev_u0 + tl_golomb_get_signed(&r, &m.u0, &bad);
        v = prev_v + dv;
        /* A row is at least one point, within what is left; v and u are
         * 16 bits; consecutive rows differ in v. */
        if (bad || rn == 0u || rn > n - i || v > 0xFFFFu || u > 0xFFFFu ||
            (i > 0u && v == prev_v)) {
            bad = 1;
            break;
        }
        prev_dv = dv;
        prev_v = v;
        prev_n = rn;
        prev_u0 = u;
        for (j = 0; j < rn; j++) {
            memset(&pts[i + j], 0, sizeof(pts[i + j]));
            pts[i + j].v = (uint16_t)v;
        }
        pts[i].u = (uint16_t)u;
        if (rn >= 2u) {
            uint32_t uniform = rn >= 3u ? tl_br_get(&r, 1u) : 1u, varied = 0, first = 0;
            if (uniform) {
                step += tl_golomb_get_signed(&r, &m.step, &bad);
            }
            for (j = 1; j < rn && !bad; j++) {
                if (!uniform) {
                    step += tl_golomb_get_signed(&r, &m.du, &bad);
                    if (j == 1u) {
                        first = step;
                    }
                    varied |= step != first;
                }
                u += step;
                if (u > 0xFFFFu) {
                    bad = 1;
                }
                pts[i + j].u = (uint16_t)u;
            }
            /* "not uniform" of a row whose steps are all the same is not
             * what the encoder writes */
            if (!uniform && !varied) {
                bad = 1;
            }
        }
        tl_pts_get_runs(&r, &m.label, &m.run, pts + i, rn, TL_PTS_LABEL, &label, &bad);
        tl_pts_get_runs(&r, &m.patch, &m.patch_run, pts + i, rn, TL_PTS_PATCH, &patch, &bad);
        if (resv) {
            for (j = 0; j < rn && !bad; j++) {
                pts[i + j].reserved[0] = (uint8_t)tl_br_get(&r, 8u);
                pts[i + j].reserved[1] = (uint8_t)tl_br_get(&r, 8u);
            }
        }
        for (j = 0; j < rn && !bad; j++) {
            uint32_t pred[3], cand[2][3], kind, mag, c, val[3];
            int both;
            kind = tl_pts_predict(&m, pts, i + j, j, pred, cand, &both);
            mag = j >= 1u ? tl_pts_mag_class(m.err[i + j - 1u]) : 0u;
            if (m.have_origin) {
                int64_t d[3];
                uint32_t major = tl_pts_ray(&m, pred, d);
                uint32_t em = tl_golomb_get_signed(&r, &m.major[kind][mag], &bad);
                val[major] = pred[major] + em;
                for (c = 0; c < 3u; c++) {
                    if (c != major) {
                        val[c] = pred[c] + tl_pts_minor_pred(em, d, c, major) +
                                 tl_golomb_get_signed(&r, &m.minor[kind][mag], &bad);
                    }
                }
            } else {
                for (c = 0; c < 3u; c++) {
                    val[c] = pred[c] + tl_golomb_get_signed(&r, &m.xyz[c][kind][mag], &bad);
                }
            }
            pts[i + j].x_mm = (int32_t)val[0];
            pts[i + j].y_mm = (int32_t)val[1];
            pts[i + j].z_mm = (int32_t)val[2];
            tl_pts_record(&m, pts, i + j, pred, cand, both);
        }
        if (r.overrun > 8u) {
            bad = 1;
        }
        if (!bad && tl_pts_next_row(&m, &rows, pts, rn) != TL_OK) {
            tl_pts_model_free(&m);
            tl_msgf(msg, msg_len, "points: out of memory");
            return TL_ERR_NOMEM;
        }
        i += rn;
    }
    if (!bad && tl_br_finish(&r) != TL_OK) {
        bad = 1;
    }
    /* the flag says some point has reserved bytes: one must */
    if (!bad && resv && !tl_pts_reserved_any(pts, n)) {
        bad = 1;
    }
    tl_pts_model_free(&m);
    if (bad) {
        tl_msgf(msg, msg_len, "points: the coded data is damaged (it is not %lu points; stopped "
                              "at point %lu)",
                (unsigned long)n, (unsigned long)(i < n ? i : n));
        return TL_ERR_CORRUPT;
    }
    return TL_OK;
}
