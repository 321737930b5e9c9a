/* The core's fast paths agree with their references: features through the
 * luma plane with tl_pixel_features, window streaming through the plane with
 * tl_window_features, and the kept cost layer with tl_cell_cost. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

#define FP_W 37u /* odd sizes: windows do not tile the image exactly */
#define FP_H 23u
#define FP_STRIDE (FP_W * 3u + 5u)

static uint8_t fp_buf[FP_STRIDE * FP_H];

static tl_image_t fp_random_image(uint32_t seed, uint32_t levels)
{
    tl_image_t img;
    uint32_t i;
    for (i = 0; i < sizeof(fp_buf); i++) {
        seed = seed * 1103515245u + 12345u;
        /* few levels give many equal neighbours (LBP ties, flat areas) */
        fp_buf[i] = (uint8_t)(((seed >> 16) % levels) * (255u / (levels - 1u)));
    }
    img.width = FP_W;
    img.height = FP_H;
    img.stride = FP_STRIDE;
    img.data = fp_buf;
    return img;
}

START_TEST(test_plane_features_equal_reference)
{
    tl_state_t *st = tl_check_state(NULL);
    uint32_t levels[3] = {2, 5, 256}, t, u, v, k;
    for (t = 0; t < 3u; t++) {
        tl_image_t img = fp_random_image(77u + t, levels[t]);
        tl_luma_plane_reset(st, img.height);
        /* visit in a scattered order so rows are computed on demand */
        for (k = 0; k < FP_W * FP_H; k++) {
            uint32_t idx = (k * 7919u) % (FP_W * FP_H);
            tl_pixel_features_t a, b;
            u = idx % FP_W;
            v = idx / FP_W;
            tl_pixel_features(st, &img, u, v, &a);
            tl_pixel_features_plane(st, &img, u, v, &b);
            ck_assert_mem_eq(a.bin, b.bin, 4);
            ck_assert_uint_eq(a.contrast, b.contrast);
        }
    }
    free(st);
}
END_TEST

START_TEST(test_plane_streaming_equals_reference)
{
    tl_state_t *st = tl_check_state(NULL);
    uint32_t ws[3] = {4, 8, 11}, t, y, c, f, b, hist[4][8], csum;
    for (t = 0; t < 3u; t++) {
        tl_image_t img = fp_random_image(5u + t, t == 0u ? 3u : 256u);
        const uint32_t w = ws[t], cols = FP_W / w, y0 = 3;
        tl_luma_plane_reset(st, img.height);
        memset(st->win_hist, 0, sizeof(st->win_hist));
        memset(st->win_contrast, 0, sizeof(st->win_contrast));
        for (y = y0; y < y0 + w; y++) {
            const uint8_t *up = tl_luma_plane_row(st, &img, y - 1u);
            const uint8_t *mid = tl_luma_plane_row(st, &img, y);
            const uint8_t *down = tl_luma_plane_row(st, &img, y + 1u < FP_H ? y + 1u : y);
            tl_row_texture(st, up, mid, down, img.width);
            tl_row_accumulate(st, &img, y, mid, cols, w);
        }
        for (c = 0; c < cols; c++) {
            tl_window_features(st, &img, c * w, y0, w, w, hist, &csum);
            for (f = 0; f < 4u; f++) {
                for (b = 0; b < 8u; b++) {
                    ck_assert_uint_eq(st->win_hist[c][f * 8u + b], hist[f][b]);
                }
            }
            ck_assert_uint_eq(st->win_contrast[c], csum);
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
                                  tl_cell_cost(&st->cfg, &st->cells[idx]));
            }
        }
    }
    free(out);
    free(st);
}
END_TEST

TL_SUITE("fastpath", test_plane_features_equal_reference, test_plane_streaming_equals_reference,
         test_cost_layer_matches_cells)
