/*
 * Per-pixel appearance features, exactly:
 *
 *  intensity I = (77 R + 150 G + 29 B) >> 8            (BT.601 luma, 0..255)
 *  intensity bin = I >> 5                               (8 bins of 32 levels)
 *  R/G bin, G/B bin: the ratio r = (a + 1) / (b + 1) (the +1 keeps dark
 *    pixels finite) against 7 edges spaced by a factor 1.25 and placed so that
 *    neutral grey (r = 1) sits in the middle of bin 4:
 *      bin k covers 1.25^(k - 4.5) <= r < 1.25^(k - 3.5)
 *    i.e. edges 0.458 0.572 0.716 0.894 1.118 1.397 1.747, held as Q12
 *    integers and compared exactly as (a + 1) * 4096 >= edge * (b + 1).
 *  LBP code: bit i set when neighbour i >= centre (intensity), neighbours
 *    clockwise from the top-left; pixels off the image edge repeat the edge.
 *  LBP bin: uniform codes (at most 2 circular 0/1 transitions) by their
 *    number of set bits p: p <= 1 -> 0, p = 2..6 -> p - 1, p >= 7 -> 6
 *    (flat areas land here); every non-uniform code -> 7 (fine, noisy
 *    texture).
 *  contrast: max - min of the 3x3 intensities (0..255); cells and windows
 *    average it and normalise to [0, 1] in Q10.
 *
 * This file holds the tables and the two ways of computing them: per pixel
 * from the RGB image (learning's range points, which fall anywhere) and row
 * by row (the classifier, tl_window_rows.c).
 */
#include "tl_internal.h"

static const uint16_t tl_chroma_edges_q12[7] = {1876, 2345, 2931, 3664, 4579, 5724, 7155};

uint8_t tl_chroma_bin_ref(uint32_t a, uint32_t b)
{
    uint8_t bin = 0;
    uint32_t k;
    for (k = 0; k < 7u; k++) {
        if ((a + 1u) * 4096u >= (uint32_t)tl_chroma_edges_q12[k] * (b + 1u)) {
            bin++;
        }
    }
    return bin;
}

static uint8_t tl_lbp_bin_of(uint32_t code)
{
    uint32_t i, p = 0, transitions = 0;
    for (i = 0; i < 8u; i++) {
        uint32_t bit = (code >> i) & 1u;
        uint32_t next = (code >> ((i + 1u) & 7u)) & 1u;
        p += bit;
        transitions += bit ^ next;
    }
    if (transitions > 2u) {
        return 7;
    }
    if (p <= 1u) {
        return 0;
    }
    if (p >= 7u) {
        return 6;
    }
    return (uint8_t)(p - 1u);
}

void tl_features_init(tl_state_t *st)
{
    uint32_t a, b;
    /* Indexed by a | b << 8: for the pairs (R, G) and (G, B) of a pixel
     * that is the 16-bit little-endian word at R or at G. */
    for (b = 0; b < 256u; b++) {
        for (a = 0; a < 256u; a++) {
            st->chroma_bin[b << 8 | a] = (uint8_t)(2u * tl_chroma_bin_ref(a, b));
        }
    }
    for (a = 0; a < 256u; a++) {
        st->lbp_bin[a] = tl_lbp_bin_of(a);
    }
    for (b = 0; b < 8u; b++) {
        for (a = 0; a < 256u; a++) {
            st->int_lbp_bin[b << 8 | a] = (uint8_t)(2u * (b * 8u + st->lbp_bin[a]));
        }
    }
}

/* The features of a pixel from its RGB, its intensity c and its eight
 * neighbours' intensities n (clockwise from the top-left). */
static void tl_pixel_finish(const tl_state_t *st, const uint8_t *rgb, uint32_t c,
                            const uint32_t n[8], tl_pixel_features_t *pf)
{
    uint32_t lo = c, hi = c, code = 0, i;
    for (i = 0; i < 8u; i++) {
        code |= (uint32_t)(n[i] >= c) << i;
        lo = n[i] < lo ? n[i] : lo;
        hi = n[i] > hi ? n[i] : hi;
    }
    pf->bin[TL_HIST_RG] = tl_chroma_lookup(st, rgb[0], rgb[1]);
    pf->bin[TL_HIST_GB] = tl_chroma_lookup(st, rgb[1], rgb[2]);
    pf->bin[TL_HIST_INT] = (uint8_t)(c >> 5);
    pf->bin[TL_HIST_LBP] = st->lbp_bin[code];
    pf->contrast = (uint8_t)(hi - lo);
}

/* The LBP code and contrast of (u, v), computing the nine intensities from
 * the RGB image; pixels off the edge repeat the edge. Interior pixels (all
 * but the image border) take a path without clamping. */
void tl_pixel_features(const tl_state_t *st, const tl_image_t *img, uint32_t u, uint32_t v,
                       tl_pixel_features_t *pf)
{
    static const int8_t du[8] = {-1, 0, 1, 1, 1, 0, -1, -1};
    static const int8_t dv[8] = {-1, -1, -1, 0, 1, 1, 1, 0};
    const uint8_t *rgb = img->data + (size_t)v * img->stride + (size_t)u * 3u;
    uint32_t c = tl_luma_rgb(rgb), i;
    uint32_t n[8];
    if (u > 0u && v > 0u && u + 1u < img->width && v + 1u < img->height) {
        const size_t s = img->stride;
        n[0] = tl_luma_rgb(rgb - s - 3u);
        n[1] = tl_luma_rgb(rgb - s);
        n[2] = tl_luma_rgb(rgb - s + 3u);
        n[3] = tl_luma_rgb(rgb + 3u);
        n[4] = tl_luma_rgb(rgb + s + 3u);
        n[5] = tl_luma_rgb(rgb + s);
        n[6] = tl_luma_rgb(rgb + s - 3u);
        n[7] = tl_luma_rgb(rgb - 3u);
    } else {
        for (i = 0; i < 8u; i++) {
            int32_t x = (int32_t)u + du[i], y = (int32_t)v + dv[i];
            x = x < 0 ? 0 : (x >= (int32_t)img->width ? (int32_t)img->width - 1 : x);
            y = y < 0 ? 0 : (y >= (int32_t)img->height ? (int32_t)img->height - 1 : y);
            n[i] = tl_luma_rgb(img->data + (size_t)y * img->stride + (size_t)x * 3u);
        }
    }
    tl_pixel_finish(st, rgb, c, n, pf);
}

void tl_window_features(const tl_state_t *st, const tl_image_t *img, uint32_t x0, uint32_t y0,
                        uint32_t w, uint32_t h, uint32_t hist[4][8], uint32_t *contrast_sum)
{
    uint32_t x, y, k, csum = 0;
    memset(hist, 0, sizeof(uint32_t) * 32u);
    for (y = y0; y < y0 + h; y++) {
        for (x = x0; x < x0 + w; x++) {
            tl_pixel_features_t pf;
            tl_pixel_features(st, img, x, y, &pf);
            for (k = 0; k < 4u; k++) {
                hist[k][pf.bin[k]]++;
            }
            csum += pf.contrast;
        }
    }
    *contrast_sum = csum;
}
