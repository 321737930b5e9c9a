/*
 * Window histograms, streamed row by row: the classifier walks the image
 * once from the top window row down, keeping the intensity of three image
 * rows (above, this, below) in a ring, and adds every pixel's four bins and
 * its contrast to the histograms of the window it lies in.
 *
 * Each row costs three passes, split by what compilers can vectorise:
 *  - tl_luma_row: the intensity of one row (scalar: SSE2 has no interleaved
 *    loads to vectorise its stride-3 reads);
 *  - tl_row_texture: the LBP code of every pixel and the contrast of its
 *    3 x 3 neighbourhood, branch-free over padded rows in one pass, and
 *    each column's contrast added up over the window row (so a window's
 *    contrast is a sum of w column sums, not of w * w pixels);
 *  - tl_row_accumulate: the table lookups and increments, the only scalar
 *    part: two increments per pixel, since the two colour ratios are
 *    counted as one joint bin of 64, and intensity and LBP as another, each
 *    split into its two histograms once per window.
 * The results equal tl_window_features pixel for pixel (test/core/learn/
 * check_fastpath.c).
 */
#include "tl_internal.h"

TL_STATIC_ASSERT(TL_MAX_WINDOW * TL_MAX_WINDOW <= 65535, window_counts_fit_uint16);
TL_STATIC_ASSERT(TL_MAX_WINDOW * 255 <= 65535, column_contrast_fits_uint16);

/* One loop for every target: aarch64 vectorises it (ld3 reads the
 * interleaved channels), x86's SSE2 cannot (it has no interleaved loads,
 * and gcc 12 finds no cheaper shuffle), and there gcc unrolling it eight
 * times leaves nine instructions a pixel and a twelfth of one for the
 * loop (four times: a quarter). */
void tl_luma_row(const tl_image_t *img, uint32_t y, uint8_t *buf)
{
    const uint8_t *p = img->data + (size_t)y * img->stride;
    const size_t width = img->width;
    uint8_t *out = buf + 1;
    size_t x;
    TL_UNROLL8
    for (x = 0; x < width; x++) {
        out[x] = (uint8_t)tl_luma_rgb(p + 3u * x);
    }
    buf[0] = buf[1];
    buf[width + 1u] = buf[width];
}

static uint8_t tl_max(uint8_t a, uint8_t b)
{
    return a > b ? a : b;
}

static uint8_t tl_min(uint8_t a, uint8_t b)
{
    return a < b ? a : b;
}

/* One pass over the row, every value loaded once for the LBP code and the
 * contrast of its 3 x 3 neighbourhood (the maximum and minimum of the nine
 * values). The key goes out as two bytes, the LBP code and the intensity
 * bin: the little-endian 11-bit word (intensity >> 5) << 8 | code, which
 * indexes the table of joint (intensity, LBP) bins the scalar pass counts;
 * bytes, so the whole loop stays in 16-lane byte vectors on x86 (the key's
 * two bytes are one interleave, the column sums one widening add). */
void tl_row_texture(tl_state_t *st, const uint8_t *up, const uint8_t *mid, const uint8_t *down,
                    uint32_t width)
{
    uint8_t *key = st->row_key;
    uint16_t *colsum = st->col_contrast;
    const size_t n = width;
    size_t x;
    for (x = 0; x < n; x++) {
        const uint8_t c = mid[x + 1u];
        const uint8_t u0 = up[x], u1 = up[x + 1u], u2 = up[x + 2u];
        const uint8_t m0 = mid[x], m2 = mid[x + 2u];
        const uint8_t d0 = down[x], d1 = down[x + 1u], d2 = down[x + 2u];
        const uint8_t hi = tl_max(tl_max(tl_max(u0, u1), tl_max(u2, m0)),
                                  tl_max(tl_max(m2, d0), tl_max(d1, tl_max(d2, c))));
        const uint8_t lo = tl_min(tl_min(tl_min(u0, u1), tl_min(u2, m0)),
                                  tl_min(tl_min(m2, d0), tl_min(d1, tl_min(d2, c))));
        key[2u * x] = (uint8_t)((u0 >= c) | (u1 >= c) << 1 | (u2 >= c) << 2 | (m2 >= c) << 3 |
                                (d2 >= c) << 4 | (d1 >= c) << 5 | (d0 >= c) << 6 |
                                (m0 >= c) << 7);
        key[2u * x + 1u] = (uint8_t)(c >> 5);
        colsum[x] = (uint16_t)(colsum[x] + (uint8_t)(hi - lo));
    }
}

/* One pixel's two counts: its joint colour bin, R/G bin * 8 + G/B bin (the
 * table is indexed by the 16-bit words R | G << 8 and G | B << 8, read
 * straight from the image), and the joint (intensity, LBP) bin of its key;
 * tl_window_row_end splits each into its two histograms. Both tables hold
 * doubled bins, so the sums are byte offsets (tl_count_at). */
static inline void tl_acc_pixel(uint16_t *colour, uint16_t *texture, const uint8_t *chroma,
                                const uint8_t *joint, const uint8_t *p, const uint8_t *key)
{
    tl_count_at(colour, chroma[tl_get_le16(p)] * 8u + chroma[tl_get_le16(p + 1)]);
    tl_count_at(texture, joint[tl_get_le16(key)]);
}

/* Eight pixels per step, alternately into two copies of the counts (even
 * and odd columns, summed when the window row ends): neighbouring pixels
 * usually fall in the same bins, and with one copy every increment would
 * wait for the previous one to be stored. The step is written out, not
 * left to the compiler's unrolling, whose remainder handling cost more
 * than a tenth of the loop. */
void tl_row_accumulate(tl_state_t *st, const tl_image_t *img, uint32_t y, uint32_t cols,
                       uint32_t w)
{
    const uint8_t *rgb = img->data + (size_t)y * img->stride;
    const uint8_t *chroma = st->chroma_bin, *joint = st->int_lbp_bin;
    uint32_t c;
    for (c = 0; c < cols; c++) {
        uint16_t *h0 = st->win_acc[0][c], *h1 = st->win_acc[1][c];
        uint16_t *j0 = h0 + TL_ACC_JOINT, *j1 = h1 + TL_ACC_JOINT;
        /* the last column ends at the image's right edge (tl_grid_origin) */
        const size_t x0 = (size_t)c * w + w <= img->width ? (size_t)c * w : (size_t)img->width - w;
        const uint8_t *p = rgb + 3u * x0, *key = st->row_key + 2u * x0;
        uint32_t n;
        for (n = w; n >= 8u; n -= 8u, p += 24, key += 16) {
            tl_acc_pixel(h0, j0, chroma, joint, p, key);
            tl_acc_pixel(h1, j1, chroma, joint, p + 3, key + 2);
            tl_acc_pixel(h0, j0, chroma, joint, p + 6, key + 4);
            tl_acc_pixel(h1, j1, chroma, joint, p + 9, key + 6);
            tl_acc_pixel(h0, j0, chroma, joint, p + 12, key + 8);
            tl_acc_pixel(h1, j1, chroma, joint, p + 15, key + 10);
            tl_acc_pixel(h0, j0, chroma, joint, p + 18, key + 12);
            tl_acc_pixel(h1, j1, chroma, joint, p + 21, key + 14);
        }
        for (; n > 0u; n--, p += 3, key += 2) {
            tl_acc_pixel(h0, j0, chroma, joint, p, key);
        }
    }
}

/* The counts and the column sums are left zero by every tl_window_row_end
 * (it clears what it reads), so a window row starts without clearing
 * anything; tl_window_rows_init zeroes them once. */
void tl_window_rows_init(tl_state_t *st)
{
    memset(st->win_acc, 0, sizeof(st->win_acc));
    memset(st->col_contrast, 0, sizeof(st->col_contrast));
}

/* The 64 counts of a joint bin i * 8 + l (the sums of the two copies a and
 * b) as the histograms of i (sums over l) and of l (sums over i): loops
 * gcc vectorises (across l), but for the eight sums of eight. */
static void tl_split_joint(const uint16_t *a, const uint16_t *b, uint16_t *hist_i,
                           uint16_t *hist_l)
{
    uint16_t n[64];
    uint32_t i, l;
    for (i = 0; i < 64u; i++) {
        n[i] = (uint16_t)(a[i] + b[i]);
    }
    for (l = 0; l < 8u; l++) {
        hist_l[l] = n[l];
    }
    for (i = 1; i < 8u; i++) {
        for (l = 0; l < 8u; l++) {
            hist_l[l] = (uint16_t)(hist_l[l] + n[i * 8u + l]);
        }
    }
    for (i = 0; i < 8u; i++) {
        uint32_t row = 0;
        for (l = 0; l < 8u; l++) {
            row += n[i * 8u + l];
        }
        hist_i[i] = (uint16_t)row;
    }
}

/* The two copies summed, the joint colour bins split into the R/G and G/B
 * histograms and the joint texture bins into the intensity and LBP ones,
 * and each window's contrast from its columns; the counts are cleared for
 * the next window row. */
void tl_window_row_end(tl_state_t *st, uint32_t cols, uint32_t w, uint32_t width)
{
    uint16_t *colsum = st->col_contrast;
    uint32_t c, x, k;
    for (c = 0; c < cols; c++) {
        uint16_t *a = st->win_acc[0][c], *b = st->win_acc[1][c];
        uint16_t *h = st->win_hist[c];
        uint32_t s = 0;
        tl_split_joint(a, b, h + 8u * TL_HIST_RG, h + 8u * TL_HIST_GB);
        tl_split_joint(a + TL_ACC_JOINT, b + TL_ACC_JOINT, h + 8u * TL_HIST_INT,
                       h + 8u * TL_HIST_LBP);
        memset(a, 0, sizeof(st->win_acc[0][0]));
        memset(b, 0, sizeof(st->win_acc[1][0]));
        /* the last column may overlap the one before: cleared below */
        x = c * w + w <= width ? c * w : width - w;
        for (k = x + w; x < k; x++) {
            s += colsum[x];
        }
        st->win_contrast[c] = s;
    }
    memset(colsum, 0, (size_t)width * sizeof(colsum[0]));
}
