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
     * down: 11 whole rows from 64 and one more, overlapping, at 60 so that
     * the 4 rows left above them are covered too */
    cfg.horizon_margin_px = 32;
    st = tl_check_state(&cfg);
    ck_assert_uint_eq(st->win_rows, 12);
    ck_assert_uint_eq(st->win_top, 60);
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
    /* horizon at row 120: rows 120..239 are classified (7 whole window
     * rows from 128 up, and an overlapping top row at 120) */
    ck_assert_uint_eq(st->win_top, 120);
    ck_assert_uint_eq(st->win_rows, 8);
    last_row = st->win_rows - 1u;
    /* bottom window of the centre column, its first sample at its top-left
     * corner, image point (160.0, 224.0): 104 px below the centre, on the
     * centre column, so forward = 1000 * 160 / 104 = 1538 mm and left = 0;
     * sample 5 (one third in, at (165.33, 229.33)): forward 1000 * 160 /
     * 109.33 = 1463 mm, left = -1463 * 5.33 / 160 = -49 mm */
    i = last_row * st->win_cols + 10u;
    {
        int16_t left;
        ck_assert_int_eq(tg_fwd(st, i, 0, &left), 154);
        ck_assert_int_eq(left, 0);
        ck_assert_int_eq(tg_fwd(st, i, TL_PROJ_SAMPLES + 1u, &left), 146);
        ck_assert_int_eq(left, -5);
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

/* A state at (0, 0) facing east whose one model every window takes
 * (ground when obstacle is 0), after one frame of the image rgb. */
static tl_state_t *tg_one_model_frame(tl_config_t *cfg, uint8_t *rgb, int obstacle,
                                      tl_output_t *out)
{
    tl_state_t *st;
    tl_frame_t f;
    uint32_t i, hist[4][8];
    int ev;
    cfg->match_distance = 0xFFFFFFFFu;
    st = tl_check_state(cfg);
    for (i = 0; i < (uint32_t)cfg->image_width * cfg->image_height * 3u; i++) {
        rgb[i] = (uint8_t)(i * 7u);
    }
    memset(&f, 0, sizeof(f));
    f.image.width = cfg->image_width;
    f.image.height = cfg->image_height;
    f.image.stride = (uint32_t)cfg->image_width * 3u;
    f.image.data = rgb;
    memset(hist, 0, sizeof(hist));
    hist[0][4] = hist[1][4] = hist[2][3] = hist[3][6] = 10;
    ck_assert_uint_eq(tl_model_alloc(st, &ev), 0);
    tl_model_add(st, 0, (const uint32_t(*)[8])hist, 100, obstacle ? 0u : 1u, obstacle ? 1u : 0u);
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    return st;
}

/* Seen in the state's last frame, and its ratio (-1 if not seen). */
static int64_t tg_seen_ratio(const tl_state_t *st, int32_t x_mm, int32_t y_mm)
{
    tl_cell_t c;
    ck_assert_int_eq(tl_cell_at(st, x_mm, y_mm, &c), 1);
    return c.seen == st->frame ? (int64_t)c.seen_ratio : -1;
}

/* Every cell of the classified wedge is reached, out to max_range: no band
 * of unknown cells between the windows of far rows, at 320 x 240 (16 px
 * windows) and 1280 x 720 (64 px windows: 3.6 m deep at 15 m). */
START_TEST(test_no_unknown_bands)
{
    static uint8_t rgb[TL_MAX_IMAGE_W * TL_MAX_IMAGE_H * 3];
    const uint32_t sizes[2][2] = {{320, 240}, {1280, 720}};
    tl_output_t *out = malloc(sizeof(*out));
    uint32_t z;
    ck_assert_ptr_nonnull(out);
    for (z = 0; z < 2u; z++) {
        tl_config_t cfg;
        tl_state_t *st;
        int32_t deg, d, missed = 0, reached = 0;
        tl_config_default(&cfg);
        cfg.image_width = (uint16_t)sizes[z][0];
        cfg.image_height = (uint16_t)sizes[z][1];
        cfg.fx_milli = cfg.fy_milli = cfg.cx_milli = (int32_t)sizes[z][0] * 500;
        cfg.cy_milli = (int32_t)sizes[z][1] * 500;
        st = tg_one_model_frame(&cfg, rgb, 0, out);
        /* rays 40 degrees either side of the axis (the view is +-45), from
         * where the image's bottom row meets the ground (1000 / tan(10 +
         * 36.9) m ahead: 0.94 m) to max_range less a cell */
        for (deg = -40; deg <= 40; deg += 5) {
            const int32_t c = tl_cos_q16(TL_DEG(deg < 0 ? 360 + deg : deg));
            const int32_t s = tl_sin_q16(TL_DEG(deg < 0 ? 360 + deg : deg));
            const int32_t near = 1300 * 65536 / c;
            for (d = near; d <= cfg.max_range_mm - 300; d += 50) {
                int32_t x = (int32_t)((int64_t)d * c / 65536), y = (int32_t)((int64_t)d * s / 65536);
                if (tg_seen_ratio(st, x, y) < 0) {
                    missed++;
                } else {
                    reached++;
                }
            }
        }
        ck_assert_msg(missed == 0, "%ux%u: %d of %d wedge cells left unknown", sizes[z][0],
                      sizes[z][1], missed, missed + reached);
        free(st);
    }
    free(out);
}
END_TEST

/* The longest range the config allows (300 m): a window under the horizon
 * spans up to the range between its samples, and the fill's int32
 * interpolation (a difference times a step count, at most about 1.8e9
 * there) must not overflow; the UBSan build traps on a signed overflow, so
 * raising the range limit without widening it fails here. */
START_TEST(test_longest_range_projects)
{
    static uint8_t rgb[320 * 240 * 3];
    tl_output_t *out = malloc(sizeof(*out));
    tl_config_t cfg;
    tl_state_t *st;
    ck_assert_ptr_nonnull(out);
    tl_config_default(&cfg);
    cfg.max_range_mm = 300000;
    cfg.cam_pitch = 0; /* level: the rows under the horizon reach out to the range */
    ck_assert_int_eq(tl_config_check(&cfg, NULL), TL_OK);
    st = tg_one_model_frame(&cfg, rgb, 0, out);
    /* near ground is reached, and so is the map's far edge ahead */
    ck_assert_int_ge(tg_seen_ratio(st, 5000, 0), 0);
    ck_assert_int_ge(tg_seen_ratio(st, 19000, 0), 0);
    free(st);
    free(out);
}
END_TEST

/* Obstacle windows stand upright at their base: a block of obstacle windows
 * lands on the line under its lowest row, not on the ground the block's
 * upper windows would cover if they lay flat; ground windows lie flat. With
 * every window an obstacle, only the line under the image's bottom row is
 * reached. */
START_TEST(test_upright_obstacles)
{
    static uint8_t rgb[320 * 240 * 3];
    tl_output_t *out = malloc(sizeof(*out));
    tl_config_t cfg;
    tl_state_t *st;
    tl_pose_t pose;
    int16_t f[N2], l[N2];
    uint32_t r, c, k;
    ck_assert_ptr_nonnull(out);
    tl_config_default(&cfg);
    st = tg_one_model_frame(&cfg, rgb, 1, out);
    /* the bottom row's base line (its bottom edge) is obstacle */
    tl_ground_samples(st, (st->win_rows - 1u) * st->win_cols + 10u, f, l);
    ck_assert_int_ne(f[N2 - 2u], INT16_MIN);
    ck_assert_int_eq(tg_seen_ratio(st, f[N2 - 2u] * 10, l[N2 - 2u] * 10), TL_Q16_ONE);
    /* the ground 5 m ahead is never reached */
    ck_assert_int_eq(tg_seen_ratio(st, 5000, 0), -1);
    ck_assert_int_eq(tg_seen_ratio(st, 3000, 0), -1);
    free(st);

    /* ground windows, and a block of obstacle windows (rows 7..13,
     * columns 6..14: 144 x 112 px) standing on the ground row 14 */
    tl_config_default(&cfg);
    st = tg_one_model_frame(&cfg, rgb, 0, out);
    memset(&pose, 0, sizeof(pose));
    for (r = 7; r <= 13u; r++) {
        for (c = 6; c <= 14u; c++) {
            tl_window_t *w = &out->windows[r * st->win_cols + c];
            w->cls = TL_CLASS_OBSTACLE;
            w->obstacle_ratio = TL_Q16_ONE;
        }
    }
    st->frame++;
    tl_ground_project(st, &pose, out);
    st->frame++; /* tg_seen_ratio reads the last frame's stamp */
    /* the base: the bottom edge of row 13 */
    tl_ground_samples(st, 13u * st->win_cols + 10u, f, l);
    for (k = (TL_PROJ_SAMPLES - 1u) * TL_PROJ_SAMPLES; k < N2; k++) {
        ck_assert_int_eq(tg_seen_ratio(st, f[k] * 10, l[k] * 10), TL_Q16_ONE);
    }
    /* the middle of windows (9, 10) and (10, 10), where they would lie
     * flat (2.2 to 3.0 m and 1.8 to 2.2 m ahead): not reached (no other
     * window covers that ground) */
    for (r = 9; r <= 10u; r++) {
        int32_t sf = 0, sl = 0;
        tl_ground_samples(st, r * st->win_cols + 10u, f, l);
        for (k = 0; k < N2; k++) {
            ck_assert_int_ne(f[k], INT16_MIN);
            sf += f[k];
            sl += l[k];
        }
        ck_assert_int_eq(tg_seen_ratio(st, sf * 10 / (int32_t)N2, sl * 10 / (int32_t)N2), -1);
    }
    /* ground beyond the block (row 6) and beside it (column 3) is ground */
    tl_ground_samples(st, 6u * st->win_cols + 10u, f, l);
    ck_assert_int_eq(tg_seen_ratio(st, f[N2 / 2u] * 10, l[N2 / 2u] * 10), 0);
    tl_ground_samples(st, 10u * st->win_cols + 3u, f, l);
    ck_assert_int_eq(tg_seen_ratio(st, f[N2 / 2u] * 10, l[N2 / 2u] * 10), 0);
    free(st);
    free(out);
}
END_TEST

TL_SUITE("ground", test_window_grid_from_horizon, test_ground_distances, test_far_rays_not_projected,
         test_roll_tilts_the_ground, test_cache_equals_computed, test_uncached_windows_project_alike,
         test_no_unknown_bands, test_longest_range_projects, test_upright_obstacles)
