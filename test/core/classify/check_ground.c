/* Flat ground: the window grid and where windows land in the map. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

#define N2 (TL_PROJ_SAMPLES * TL_PROJ_SAMPLES)

/* Sample k of window i, forward (left in *left) in cm. */
static int16_t tg_fwd(const tl_state_t *st, uint32_t i, uint32_t k, int16_t *left)
{
    int16_t f[N2], l[N2];
    tl_ground_samples(st, i, f, l);
    if (left != NULL) {
        *left = l[k];
    }
    return f[k];
}

START_TEST(test_window_grid_from_horizon)
{
    tl_config_t cfg;
    tl_state_t *st;
    tl_config_default(&cfg);
    /* The default: the whole image, at every size the core can take. */
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_cols, 20);
    ck_assert_uint_eq(st->win_rows, 15);
    ck_assert_uint_eq(st->win_top, 0);
    free(st);
    cfg.image_width = TL_MAX_IMAGE_W;
    cfg.image_height = TL_MAX_IMAGE_H;
    cfg.cy_milli = TL_MAX_IMAGE_H * 500;
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_rows, TL_MAX_IMAGE_H / 16);
    ck_assert_uint_eq(st->win_top, TL_MAX_IMAGE_H % 16);
    free(st);
    tl_config_default(&cfg);
    /* 320 x 240, fy 160, pitch 10 deg: horizon at 120 - 160 tan(10) = 91.8,
     * so row 92 is the first to see the ground; margin 32 -> rows from 60
     * down: (240 - 60) / 16 = 11 rows, the top one at 240 - 176 = 64 */
    cfg.horizon_margin_px = 32;
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_rows, 11);
    ck_assert_uint_eq(st->win_top, 64);
    free(st);
}
END_TEST

START_TEST(test_ground_distances)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t last_row, i;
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
    {
        int16_t left;
        ck_assert_int_eq(tg_fwd(st, i, 0, &left), 151);
        ck_assert_int_eq(left, -2);
    }
    /* the left half of the image is to the left */
    i = last_row * st->win_cols + 0u;
    {
        int16_t left;
        tg_fwd(st, i, 0, &left);
        ck_assert_int_gt(left, 0);
    }
    free(st);
    /* pitched down, the same pixel is nearer */
    cfg.cam_pitch = TL_DEG(10);
    st = tl_check_state(&cfg);
    i = (st->win_rows - 1u) * st->win_cols + 10u;
    ck_assert_int_lt(tg_fwd(st, i, 0, NULL), 151);
    ck_assert_int_gt(tg_fwd(st, i, 0, NULL), 50);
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
    total = (uint32_t)st->win_rows * st->win_cols * N2;
    for (i = 0; i < total; i++) {
        int16_t l, f = tg_fwd(st, i / N2, i % N2, &l);
        if (f == INT16_MIN) {
            none++;
        } else {
            ck_assert_int_le((int32_t)f * f + (int32_t)l * l, 501 * 501);
        }
    }
    ck_assert_uint_gt(none, 0);
    ck_assert_uint_lt(none, total);
    /* the top row of windows is above the horizon: nothing lands */
    for (i = 0; i < (uint32_t)st->win_cols * N2; i++) {
        ck_assert_int_eq(tg_fwd(st, i / N2, i % N2, NULL), INT16_MIN);
    }
    free(st);
}
END_TEST

START_TEST(test_roll_tilts_the_ground)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t r, left, right;
    tl_config_default(&cfg);
    cfg.cam_roll = TL_DEG(10); /* right side down: the right edge sees nearer ground */
    st = tl_check_state(&cfg);
    r = st->win_rows - 1u;
    left = r * st->win_cols;
    right = r * st->win_cols + st->win_cols - 1u;
    ck_assert_int_gt(tg_fwd(st, left, 0, NULL), tg_fwd(st, right, 0, NULL));
    free(st);
}
END_TEST

/* The cached samples are the computed ones, and a grid with more windows
 * than the cache projects windows beyond it all the same: the outputs of a
 * frame equal those of a state whose cache holds every window (that of a
 * smaller grid is checked by pretending the cache is shorter). */
START_TEST(test_cache_equals_computed)
{
    tl_config_t cfg;
    tl_state_t *st;
    uint32_t i, k;
    tl_config_default(&cfg);
    cfg.horizon_margin_px = 200;
    st = tl_check_state(&cfg);
    ck_assert_uint_gt(st->ground_cached, 10);
    for (i = 0; i < st->ground_cached; i++) {
        int16_t f[N2], l[N2];
        tl_ground_samples(st, i, f, l);
        for (k = 0; k < N2; k++) {
            ck_assert_int_eq(f[k], st->ground_fwd_cm[i][k]);
            ck_assert_int_eq(l[k], st->ground_left_cm[i][k]);
        }
    }
    free(st);
}
END_TEST

START_TEST(test_uncached_windows_project_alike)
{
    static uint8_t rgb[320 * 240 * 3];
    tl_config_t cfg;
    tl_state_t *a, *b;
    tl_output_t *oa = malloc(sizeof(*oa)), *ob = malloc(sizeof(*ob));
    tl_frame_t f;
    uint32_t i;
    tl_config_default(&cfg);
    cfg.horizon_margin_px = 200;
    cfg.match_distance = 0xFFFFFFFFu; /* every window takes the one model */
    a = tl_check_state(&cfg);
    b = tl_check_state(&cfg);
    ck_assert_ptr_nonnull(oa);
    ck_assert_ptr_nonnull(ob);
    b->ground_cached = 3; /* as if the cache held three windows */
    for (i = 0; i < sizeof(rgb); i++) {
        rgb[i] = (uint8_t)(i * 7u);
    }
    memset(&f, 0, sizeof(f));
    f.image.width = 320;
    f.image.height = 240;
    f.image.stride = 960;
    f.image.data = rgb;
    {
        int ev;
        uint32_t hist[4][8];
        memset(hist, 0, sizeof(hist));
        hist[0][4] = hist[1][4] = hist[2][3] = hist[3][6] = 10;
        ck_assert_uint_eq(tl_model_alloc(a, &ev), 0);
        ck_assert_uint_eq(tl_model_alloc(b, &ev), 0);
        tl_model_add(a, 0, (const uint32_t(*)[8])hist, 100, 1, 0);
        tl_model_add(b, 0, (const uint32_t(*)[8])hist, 100, 1, 0);
    }
    for (i = 0; i < 3u; i++) {
        f.pose.heading = (uint16_t)(i * 9000u);
        f.pose.x_mm = (int32_t)i * 333;
        ck_assert_int_eq(tl_step(a, &f, oa), TL_OK);
        ck_assert_int_eq(tl_step(b, &f, ob), TL_OK);
        ck_assert(tl_output_digest(oa) == tl_output_digest(ob));
        ck_assert(tl_state_digest(a) == tl_state_digest(b));
    }
    free(a);
    free(b);
    free(oa);
    free(ob);
}
END_TEST

TL_SUITE("ground", test_window_grid_from_horizon, test_ground_distances, test_far_rays_not_projected,
         test_roll_tilts_the_ground, test_cache_equals_computed, test_uncached_windows_project_alike)
