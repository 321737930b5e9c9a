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
 */
#include "tl_internal.h"

static const uint16_t tl_chroma_edges_q12[7] = {1876, 2345, 2931, 3664, 4579, 5724, 7155};

static uint8_t tl_chroma_bin(uint32_t a, uint32_t b)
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
    for (a = 0; a < 256u; a++) {
        for (b = 0; b < 256u; b++) {
            st->chroma_bin[a * 256u + b] = tl_chroma_bin(a, b);
        }
    }
    for (a = 0; a < 256u; a++) {
        st->lbp_bin[a] = tl_lbp_bin_of(a);
    }
}

void tl_features_intensity(tl_state_t *st, const tl_image_t *img)
{
    uint32_t x, y;
    for (y = 0; y < img->height; y++) {
        const uint8_t *p = img->data + (size_t)y * img->stride;
        uint8_t *q = st->intensity + (size_t)y * img->width;
        for (x = 0; x < img->width; x++) {
            q[x] = (uint8_t)((77u * p[0] + 150u * p[1] + 29u * p[2]) >> 8);
            p += 3;
        }
    }
}

/* LBP code and contrast of pixel x in row `mid`, with `up`/`down` the
 * neighbouring rows and xl/xr the neighbouring columns (edge-repeated). */
static void tl_lbp_contrast(const uint8_t *up, const uint8_t *mid, const uint8_t *down,
                            uint32_t xl, uint32_t x, uint32_t xr, uint32_t *code,
                            uint32_t *contrast)
{
    uint32_t c = mid[x];
    uint32_t n[8];
    uint32_t i, lo = c, hi = c, k = 0;
    n[0] = up[xl];
    n[1] = up[x];
    n[2] = up[xr];
    n[3] = mid[xr];
    n[4] = down[xr];
    n[5] = down[x];
    n[6] = down[xl];
    n[7] = mid[xl];
    for (i = 0; i < 8u; i++) {
        k |= (uint32_t)(n[i] >= c) << i;
        lo = n[i] < lo ? n[i] : lo;
        hi = n[i] > hi ? n[i] : hi;
    }
    *code = k;
    *contrast = hi - lo;
}

void tl_pixel_features(const tl_state_t *st, const tl_image_t *img, uint32_t u, uint32_t v,
                       tl_pixel_features_t *pf)
{
    const uint8_t *rgb = img->data + (size_t)v * img->stride + (size_t)u * 3u;
    const uint8_t *mid = st->intensity + (size_t)v * img->width;
    const uint8_t *up = v > 0u ? mid - img->width : mid;
    const uint8_t *down = v + 1u < img->height ? mid + img->width : mid;
    uint32_t xl = u > 0u ? u - 1u : u;
    uint32_t xr = u + 1u < img->width ? u + 1u : u;
    uint32_t code, contrast;
    tl_lbp_contrast(up, mid, down, xl, u, xr, &code, &contrast);
    pf->bin[TL_HIST_RG] = st->chroma_bin[(uint32_t)rgb[0] * 256u + rgb[1]];
    pf->bin[TL_HIST_GB] = st->chroma_bin[(uint32_t)rgb[1] * 256u + rgb[2]];
    pf->bin[TL_HIST_INT] = (uint8_t)(mid[u] >> 5);
    pf->bin[TL_HIST_LBP] = st->lbp_bin[code];
    pf->contrast = (uint8_t)contrast;
}

void tl_window_features(const tl_state_t *st, const tl_image_t *img, uint32_t x0, uint32_t y0,
                        uint32_t w, uint32_t h, uint32_t hist[4][8], uint32_t *contrast_sum)
{
    uint32_t x, y, csum = 0;
    const uint32_t width = img->width;
    memset(hist, 0, sizeof(uint32_t) * 32u);
    for (y = y0; y < y0 + h; y++) {
        const uint8_t *rgb = img->data + (size_t)y * img->stride + (size_t)x0 * 3u;
        const uint8_t *mid = st->intensity + (size_t)y * width;
        const uint8_t *up = y > 0u ? mid - width : mid;
        const uint8_t *down = y + 1u < img->height ? mid + width : mid;
        for (x = x0; x < x0 + w; x++) {
            uint32_t xl = x > 0u ? x - 1u : x;
            uint32_t xr = x + 1u < width ? x + 1u : x;
            uint32_t code, contrast;
            tl_lbp_contrast(up, mid, down, xl, x, xr, &code, &contrast);
            hist[TL_HIST_RG][st->chroma_bin[(uint32_t)rgb[0] * 256u + rgb[1]]]++;
            hist[TL_HIST_GB][st->chroma_bin[(uint32_t)rgb[1] * 256u + rgb[2]]]++;
            hist[TL_HIST_INT][mid[x] >> 5]++;
            hist[TL_HIST_LBP][st->lbp_bin[code]]++;
            csum += contrast;
            rgb += 3;
        }
    }
    *contrast_sum = csum;
}
