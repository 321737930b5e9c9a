/* Per-pixel features: the documented binning, exactly. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

static uint8_t img_buf[16 * 16 * 3];

static tl_image_t tl_flat_image(uint8_t r, uint8_t g, uint8_t b)
{
    tl_image_t img;
    uint32_t i;
    for (i = 0; i < 16u * 16u; i++) {
        img_buf[i * 3u] = r;
        img_buf[i * 3u + 1u] = g;
        img_buf[i * 3u + 2u] = b;
    }
    img.width = 16;
    img.height = 16;
    img.stride = 48;
    img.data = img_buf;
    return img;
}

START_TEST(test_chroma_bins)
{
    tl_state_t *st = tl_check_state(NULL);
    uint32_t a, b;
    for (a = 0; a < 256u; a++) {
        ck_assert_uint_eq(tl_chroma_bin_ref(a, a), 4); /* neutral grey: bin 4 */
    }
    ck_assert_uint_eq(tl_chroma_bin_ref(0, 255u), 0);
    ck_assert_uint_eq(tl_chroma_bin_ref(255u, 0), 7);
    /* r = 1.2 (edge 1.118 passed, 1.397 not): bin 5; r = 0.8: bin 3 */
    ck_assert_uint_eq(tl_chroma_bin_ref(119u, 99u), 5);
    ck_assert_uint_eq(tl_chroma_bin_ref(79u, 99u), 3);
    /* the exact edge: 229 / 256 = 3664 / 4096 goes up */
    ck_assert_uint_eq(tl_chroma_bin_ref(228u, 255u), 4);
    ck_assert_uint_eq(tl_chroma_bin_ref(227u, 255u), 3);
    for (b = 0; b < 256u; b++) {
        for (a = 0; a < 256u; a++) {
            /* the table is the definition, for every pair */
            ck_assert_uint_eq(tl_chroma_lookup(st, a, b), tl_chroma_bin_ref(a, b));
            /* monotonic in the numerator */
            if (a > 0u) {
                ck_assert_uint_ge(tl_chroma_bin_ref(a, b), tl_chroma_bin_ref(a - 1u, b));
            }
        }
    }
    free(st);
}
END_TEST

START_TEST(test_lbp_bins)
{
    tl_state_t *st = tl_check_state(NULL);
    ck_assert_uint_eq(st->lbp_bin[0xFF], 6);    /* flat: all neighbours >= centre */
    ck_assert_uint_eq(st->lbp_bin[0x00], 0);    /* local maximum */
    ck_assert_uint_eq(st->lbp_bin[0x01], 0);    /* uniform, one bit */
    ck_assert_uint_eq(st->lbp_bin[0x03], 1);    /* uniform, two bits */
    ck_assert_uint_eq(st->lbp_bin[0x0F], 3);    /* an edge: uniform, four bits */
    ck_assert_uint_eq(st->lbp_bin[0xF0], 3);
    ck_assert_uint_eq(st->lbp_bin[0x7F], 6);    /* uniform, seven bits */
    ck_assert_uint_eq(st->lbp_bin[0x55], 7);    /* alternating: non-uniform */
    ck_assert_uint_eq(st->lbp_bin[0x05], 7);
    free(st);
}
END_TEST

START_TEST(test_pixel_features)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_image_t img = tl_flat_image(200, 100, 50);
    tl_pixel_features_t pf;
    /* I = (77*200 + 150*100 + 29*50) >> 8 = 124 -> bin 3 */
    tl_pixel_features(st, &img, 5, 5, &pf);
    ck_assert_uint_eq(pf.bin[TL_HIST_INT], 3);
    ck_assert_uint_eq(pf.bin[TL_HIST_RG], 7);   /* 201/101 = 1.99 */
    ck_assert_uint_eq(pf.bin[TL_HIST_GB], 7);
    ck_assert_uint_eq(pf.bin[TL_HIST_LBP], 6);
    ck_assert_uint_eq(pf.contrast, 0);
    /* a bright pixel: contrast around it, local maximum at it */
    img_buf[(5 * 16 + 5) * 3] = 255;
    img_buf[(5 * 16 + 5) * 3 + 1] = 255;
    img_buf[(5 * 16 + 5) * 3 + 2] = 255;
    tl_pixel_features(st, &img, 5, 5, &pf);
    ck_assert_uint_eq(pf.contrast, 255 - 124);
    ck_assert_uint_eq(pf.bin[TL_HIST_LBP], 0);
    ck_assert_uint_eq(pf.bin[TL_HIST_INT], 7);
    /* image corners repeat the edge and stay in bounds */
    tl_pixel_features(st, &img, 0, 0, &pf);
    ck_assert_uint_eq(pf.contrast, 0);
    tl_pixel_features(st, &img, 15, 15, &pf);
    ck_assert_uint_eq(pf.contrast, 0);
    free(st);
}
END_TEST

START_TEST(test_window_features)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_image_t img = tl_flat_image(10, 10, 10);
    uint32_t hist[4][8], csum, f, b;
    tl_window_features(st, &img, 0, 0, 16, 16, hist, &csum);
    ck_assert_uint_eq(csum, 0);
    for (f = 0; f < 4u; f++) {
        uint32_t total = 0;
        for (b = 0; b < 8u; b++) {
            total += hist[f][b];
        }
        ck_assert_uint_eq(total, 256);
    }
    ck_assert_uint_eq(hist[TL_HIST_RG][4], 256);
    ck_assert_uint_eq(hist[TL_HIST_INT][0], 256);
    ck_assert_uint_eq(hist[TL_HIST_LBP][6], 256);
    free(st);
}
END_TEST

/* The classifier's row streaming gives the same histograms as the per-pixel
 * reference, edges included. */
START_TEST(test_streaming_equals_reference)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_image_t img = tl_flat_image(0, 0, 0);
    uint32_t i, y, f, b, hist[4][8], csum;
    uint32_t seed = 12345u;
    for (i = 0; i < sizeof(img_buf); i++) {
        seed = seed * 1103515245u + 12345u;
        img_buf[i] = (uint8_t)(seed >> 24);
    }
    static uint8_t luma[3][16 + 2];
    for (y = 0; y < 16u; y++) {
        tl_luma_row(&img, y > 0u ? y - 1u : 0u, luma[0]);
        tl_luma_row(&img, y, luma[1]);
        tl_luma_row(&img, y + 1u < 16u ? y + 1u : y, luma[2]);
        tl_row_texture(st, luma[0], luma[1], luma[2], 16);
        tl_row_accumulate(st, &img, y, 2, 8); /* two 8-wide windows */
    }
    tl_window_row_end(st, 2, 8, 16);
    tl_window_features(st, &img, 0, 0, 8, 16, hist, &csum);
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            ck_assert_uint_eq(st->win_hist[0][f * 8u + b], hist[f][b]);
        }
    }
    ck_assert_uint_eq(st->win_contrast[0], csum);
    tl_window_features(st, &img, 8, 0, 8, 16, hist, &csum);
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            ck_assert_uint_eq(st->win_hist[1][f * 8u + b], hist[f][b]);
        }
    }
    ck_assert_uint_eq(st->win_contrast[1], csum);
    free(st);
}
END_TEST

TL_SUITE("features", test_chroma_bins, test_lbp_bins, test_pixel_features, test_window_features,
         test_streaming_equals_reference)
