/* The core's fast paths agree with their references: per-pixel features
 * and row streaming with tl_window_features, and the kept cost layer with
 * tl_cell_cost. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

#define FP_W 37u /* odd sizes: windows do not tile the image exactly */
#define FP_H 23u
#define FP_STRIDE (FP_W * 3u + 5u)

static uint8_t fp_buf[FP_STRIDE * FP_H];

static tl_image_t fp_random_image(uint32_t seed, uint32_t levels)
{
    return tl_check_random_image(fp_buf, FP_W, FP_H, FP_STRIDE, seed, levels);
}

/* The learner's per-pixel features agree with the window reference: a
 * window of one pixel is that pixel's bins and contrast. */
START_TEST(test_pixel_features_equal_one_pixel_windows)
{
    tl_state_t *st = tl_check_state(NULL);
    uint32_t levels[3] = {2, 5, 256}, t, u, v, k;
    for (t = 0; t < 3u; t++) {
        tl_image_t img = fp_random_image(77u + t, levels[t]);
        for (v = 0; v < FP_H; v++) {
            for (u = 0; u < FP_W; u++) {
                tl_pixel_features_t a;
                uint32_t hist[4][8], csum;
                tl_pixel_features(st, &img, u, v, &a);
                tl_window_features(st, &img, u, v, 1, 1, hist, &csum);
                for (k = 0; k < 4u; k++) {
                    ck_assert_uint_eq(hist[k][a.bin[k]], 1);
                }
                ck_assert_uint_eq(a.contrast, csum);
            }
        }
    }
    free(st);
}
END_TEST

/* Stream the window row whose top image row is y0 as the classifier does
 * (a ring of three intensity rows, edges repeated). */
static void fp_stream_window_row(tl_state_t *st, const tl_image_t *img, uint32_t y0, uint32_t w,
                                 uint32_t cols, uint32_t width)
{
    static uint8_t luma[3][FP_W + 2];
    uint32_t y;
    for (y = y0; y < y0 + w; y++) {
        tl_luma_row(img, y > 0u ? y - 1u : 0u, luma[0]);
        tl_luma_row(img, y, luma[1]);
        tl_luma_row(img, y + 1u < img->height ? y + 1u : y, luma[2]);
        tl_row_texture(st, luma[0], luma[1], luma[2], width);
        tl_row_accumulate(st, img, y, cols, w);
    }
    tl_window_row_end(st, cols, w, width);
}

START_TEST(test_row_streaming_equals_reference)
{
    tl_state_t *st = tl_check_state(NULL);
    /* edges below, at and between the accumulation's 8-pixel steps */
    uint32_t ws[5] = {4, 8, 11, 16, 19}, t, c, f, b, hist[4][8], csum, y0, edge;
    for (t = 0; t < 5u; t++) {
        tl_image_t img = fp_random_image(5u + t, t == 0u ? 3u : 256u);
        const uint32_t w = ws[t];
        /* windows tiling part of the width, then the classifier's grid:
         * the last column ending at the image's right edge, overlapping
         * the one before */
        for (edge = 0; edge < 2u; edge++) {
            const uint32_t cols = edge ? (FP_W + w - 1u) / w : FP_W / w;
            const uint32_t width = edge ? FP_W : cols * w;
            /* the top row, an inner row and the bottom row of the image */
            for (y0 = 0; y0 + w <= FP_H; y0 += (FP_H - w) / 2u) {
                fp_stream_window_row(st, &img, y0, w, cols, width);
                for (c = 0; c < cols; c++) {
                    const uint32_t x0 = c * w + w <= FP_W ? c * w : FP_W - w;
                    tl_window_features(st, &img, x0, y0, w, w, hist, &csum);
                    for (f = 0; f < 4u; f++) {
                        for (b = 0; b < 8u; b++) {
                            ck_assert_uint_eq(st->win_hist[c][f * 8u + b], hist[f][b]);
                        }
                    }
                    ck_assert_uint_eq(st->win_contrast[c], csum);
                }
            }
        }
    }
    free(st);
}
END_TEST

/* After frames that learn, classify, project, bump and scroll, the kept
 * cost layer gives the cost map computed cell by cell. */
START_TEST(test_cost_layer_matches_cells)
{
    static uint8_t rgb[320 * 240 * 3];
    static tl_point_t pts[400];
    tl_config_t cfg;
    tl_state_t *st;
    tl_output_t *out = malloc(sizeof(*out));
    tl_frame_t fr;
    tl_bump_t bump;
    uint32_t k, i, seed = 99u;
    int32_t ix, iy, half = TL_MAP_SIZE / 2;
    tl_config_default(&cfg);
    cfg.min_points = 4;
    st = tl_check_state(&cfg);
    ck_assert_ptr_nonnull(out);
    memset(&fr, 0, sizeof(fr));
    memset(&bump, 0, sizeof(bump));
    fr.image.width = 320;
    fr.image.height = 240;
    fr.image.stride = 960;
    fr.image.data = rgb;
    fr.points = pts;
    fr.bumps = &bump;
    for (k = 0; k < 12u; k++) {
        for (i = 0; i < sizeof(rgb); i++) {
            seed = seed * 1103515245u + 12345u;
            rgb[i] = (uint8_t)((i / 3u / 40u % 3u) * 90u + ((seed >> 16) & 15u));
        }
        memset(pts, 0, sizeof(pts));
        for (i = 0; i < 400u; i++) {
            pts[i].u = (uint16_t)((i * 37u) % 320u);
            pts[i].v = (uint16_t)(120u + (i * 11u) % 120u);
            pts[i].label = (uint8_t)(i % 3u == 0u ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND);
            pts[i].x_mm = (int32_t)(k * 300u) + (int32_t)(i % 20u) * 200 + 1000;
            pts[i].y_mm = (int32_t)(i / 20u) * 200 - 2000;
        }
        fr.n_points = 400;
        fr.n_bumps = k % 4u == 3u ? 1u : 0u;
        fr.pose.x_mm = (int32_t)(k * 300u);
        fr.pose.heading = (uint16_t)(k * 1500u);
        ck_assert_int_eq(tl_step(st, &fr, out), TL_OK);
        for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
            for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
                int32_t idx = tl_map_index(st, st->vcell_x - half + ix, st->vcell_y - half + iy);
                ck_assert_int_ge(idx, 0);
                ck_assert_uint_eq(out->cost[iy * (int32_t)TL_MAP_SIZE + ix],
                                  tl_cell_cost(&st->cfg, &st->cell_map[idx]));
            }
        }
    }
    free(out);
    free(st);
}
END_TEST

/* The row pass's intensity is the definition, (77 R + 150 G + 29 B) >> 8,
 * for every one of the 2^24 colours: per B, two rows of 32768 pixels
 * holding every (R, G); the edges repeated. */
START_TEST(test_luma_row_every_colour)
{
    static uint8_t row[32768u * 3u], luma[32768u + 2u];
    tl_image_t img;
    uint32_t b, half, x, wrong = 0;
    img.width = 32768;
    img.height = 1;
    img.stride = sizeof(row);
    img.data = row;
    for (b = 0; b < 256u; b++) {
        for (half = 0; half < 2u; half++) {
            for (x = 0; x < 32768u; x++) {
                row[3u * x] = (uint8_t)(x & 0xFFu);
                row[3u * x + 1u] = (uint8_t)(x >> 8 | half << 7);
                row[3u * x + 2u] = (uint8_t)b;
            }
            tl_luma_row(&img, 0, luma);
            for (x = 0; x < 32768u; x++) {
                const uint32_t r = row[3u * x], g = row[3u * x + 1u];
                wrong += luma[x + 1u] != (77u * r + 150u * g + 29u * b) >> 8;
            }
            wrong += luma[0] != luma[1];
            wrong += luma[32769] != luma[32768];
        }
    }
    ck_assert_uint_eq(wrong, 0);
}
END_TEST

TL_SUITE("fastpath", test_pixel_features_equal_one_pixel_windows,
         test_row_streaming_equals_reference, test_cost_layer_matches_cells,
         test_luma_row_every_colour)
