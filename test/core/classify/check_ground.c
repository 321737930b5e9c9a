/* Flat ground: the window grid and where windows land in the map. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

START_TEST(test_window_grid_from_horizon)
{
    tl_config_t cfg;
    tl_state_t *st;
    tl_config_default(&cfg);
    /* 320 x 240, fy 160, pitch 10 deg: horizon at 120 - 160 tan(10) = 91.8,
     * so row 92 is the first to see the ground; margin 32 -> rows from 60
     * down: (240 - 60) / 16 = 11 rows, the top one at 240 - 176 = 64 */
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_cols, 20);
    ck_assert_uint_eq(st->win_rows, 11);
    ck_assert_uint_eq(st->win_top, 64);
    free(st);
    cfg.horizon_margin_px = 200; /* the whole image */
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_rows, 15);
    ck_assert_uint_eq(st->win_top, 0);
    free(st);
}
END_TEST

START_TEST(test_ground_distances)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t n = TL_PROJ_SAMPLES, last_row, i;
    tl_config_default(&cfg);
    cfg.cam_pitch = 0;           /* level camera, 1 m high, fy = 160 */
    cfg.horizon_margin_px = 0;
    st = tl_check_state(&cfg);
    /* horizon at row 120: rows 120..239 are classified */
    ck_assert_uint_eq(st->win_top, 128);
    last_row = st->win_rows - 1u;
    /* bottom window of the centre column, its first sample at image point
     * (162.0, 226.0): 106 px below the centre, 2 px right of it, so
     * forward = 1000 * 160 / 106 = 1509 mm and left = -1509 * 2 / 160 = -19 mm */
    i = last_row * st->win_cols + 10u;
    ck_assert_int_eq(st->ground_fwd_cm[i * n * n], 151);
    ck_assert_int_eq(st->ground_left_cm[i * n * n], -2);
    /* the left half of the image is to the left */
    i = last_row * st->win_cols + 0u;
    ck_assert_int_gt(st->ground_left_cm[i * n * n], 0);
    free(st);
    /* pitched down, the same pixel is nearer */
    cfg.cam_pitch = TL_DEG(10);
    st = tl_check_state(&cfg);
    i = (st->win_rows - 1u) * st->win_cols + 10u;
    ck_assert_int_lt(st->ground_fwd_cm[i * n * n], 151);
    ck_assert_int_gt(st->ground_fwd_cm[i * n * n], 50);
    free(st);
}
END_TEST

START_TEST(test_far_rays_not_projected)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t i, none = 0, total;
    tl_config_default(&cfg);
    cfg.horizon_margin_px = 32; /* windows above the horizon too */
    cfg.max_range_mm = 5000;
    st = tl_check_state(&cfg);
    total = (uint32_t)st->win_rows * st->win_cols * TL_PROJ_SAMPLES * TL_PROJ_SAMPLES;
    for (i = 0; i < total; i++) {
        if (st->ground_fwd_cm[i] == INT16_MIN) {
            none++;
        } else {
            int32_t f = st->ground_fwd_cm[i], l = st->ground_left_cm[i];
            ck_assert_int_le(f * f + l * l, 501 * 501);
        }
    }
    ck_assert_uint_gt(none, 0);
    ck_assert_uint_lt(none, total);
    /* the top row of windows is above the horizon: nothing lands */
    for (i = 0; i < (uint32_t)st->win_cols * TL_PROJ_SAMPLES * TL_PROJ_SAMPLES; i++) {
        ck_assert_int_eq(st->ground_fwd_cm[i], INT16_MIN);
    }
    free(st);
}
END_TEST

START_TEST(test_roll_tilts_the_ground)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t n = TL_PROJ_SAMPLES * TL_PROJ_SAMPLES, r, left, right;
    tl_config_default(&cfg);
    cfg.cam_roll = TL_DEG(10); /* right side down: the right edge sees nearer ground */
    st = tl_check_state(&cfg);
    r = st->win_rows - 1u;
    left = r * st->win_cols;
    right = r * st->win_cols + st->win_cols - 1u;
    ck_assert_int_gt(st->ground_fwd_cm[left * n], st->ground_fwd_cm[right * n]);
    free(st);
}
END_TEST

TL_SUITE("ground", test_window_grid_from_horizon, test_ground_distances, test_far_rays_not_projected,
         test_roll_tilts_the_ground)
