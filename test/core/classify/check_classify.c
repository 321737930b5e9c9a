/* Classification from the image alone, after learning from range labels. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"
#include "tl_internal.h"

static tl_scn_buffers_t buf;
static tl_output_t out;

static const tl_window_t *tl_win_at(const tl_output_t *o, uint32_t x, uint32_t y)
{
    int32_t i = tl_window_at(o, x, y);
    ck_assert_int_ge(i, 0);
    return &o->windows[i];
}

START_TEST(test_learned_appearances_classify)
{
    tl_state_t *st;
    tl_config_t cfg;
    tl_frame_t f;
    uint32_t k, x, y;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    /* a few frames: orange fine texture labelled OBSTACLE, green coarse
     * ground labelled GROUND */
    for (k = 0; k < 8u; k++) {
        tl_scn_frame(k, &buf, &f);
        f.n_bumps = 0;
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    }
    ck_assert_uint_ge(st->n_models, 2);
    /* a later frame, no points: grass, an orange block and a blue block the
     * learner has never seen, each covering whole windows */
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_GRASS, 99);
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 16, 56, 48, 88, TL_SCN_ORANGE, 99);
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 96, 56, 128, 88, TL_SCN_BLUE, 99);
    f.n_points = 0;
    f.n_bumps = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.window, 16);
    ck_assert_uint_eq(out.win_cols, TL_SCN_W / 16);
    for (y = 56; y < 88; y += 16) {
        for (x = 16; x < 48; x += 16) {
            const tl_window_t *w = tl_win_at(&out, x, y);
            ck_assert_uint_eq(w->cls, TL_CLASS_OBSTACLE);
            ck_assert_uint_ge(w->obstacle_ratio, cfg.obstacle_ratio_q16);
            ck_assert_uint_le(w->distance, cfg.match_distance);
            ck_assert_uint_ne(w->model, TL_NO_MODEL);
        }
        for (x = 96; x < 128; x += 16) {
            const tl_window_t *w = tl_win_at(&out, x, y);
            ck_assert_uint_eq(w->cls, TL_CLASS_UNKNOWN);
            ck_assert_uint_gt(w->distance, cfg.match_distance);
        }
    }
    for (x = 0; x < TL_SCN_W; x += 16) {
        const tl_window_t *w = tl_win_at(&out, x, TL_SCN_H - 1);
        ck_assert_uint_eq(w->cls, TL_CLASS_GROUND);
        ck_assert_uint_lt(w->obstacle_ratio, cfg.obstacle_ratio_q16);
    }
    free(st);
}
END_TEST

START_TEST(test_no_models_all_unknown)
{
    tl_state_t *st;
    tl_config_t cfg;
    tl_frame_t f;
    uint32_t i;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    tl_scn_frame(0, &buf, &f);
    f.n_points = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_gt((uint32_t)out.win_rows * out.win_cols, 0);
    for (i = 0; i < (uint32_t)out.win_rows * out.win_cols; i++) {
        ck_assert_uint_eq(out.windows[i].cls, TL_CLASS_UNKNOWN);
        ck_assert_uint_eq(out.windows[i].model, TL_NO_MODEL);
    }
    for (i = 0; i < TL_MAP_CELLS; i++) {
        ck_assert_uint_eq(out.cost[i], TL_COST_UNKNOWN);
    }
    free(st);
}
END_TEST

START_TEST(test_feature_switches_change_distance)
{
    /* with colour only, a grey window of the orange's texture is far from the
     * orange model; with texture only it is near it */
    tl_state_t *st;
    tl_config_t cfg;
    tl_frame_t f;
    uint32_t k, i, d_tex, d_col;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    for (k = 0; k < 8u; k++) {
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    }
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_ORANGE, 5);
    for (i = 0; i < (uint32_t)TL_SCN_W * TL_SCN_H; i++) {
        uint8_t g = buf.rgb[i * 3u + 1u];
        buf.rgb[i * 3u] = g;          /* make it grey, keep its texture */
        buf.rgb[i * 3u + 2u] = g;
    }
    f.n_points = 0;
    f.n_bumps = 0;
    st->cfg.w_color = 256;
    st->cfg.w_intensity = st->cfg.w_texture = st->cfg.w_contrast = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    d_col = out.windows[out.win_cols * out.win_rows - 1].distance;
    st->cfg.w_texture = 256;
    st->cfg.w_color = st->cfg.w_intensity = st->cfg.w_contrast = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    d_tex = out.windows[out.win_cols * out.win_rows - 1].distance;
    ck_assert_uint_gt(d_col, 4u * d_tex);
    free(st);
}
END_TEST

/* The window vector's multiplies by the reciprocal of the pixel count equal
 * the divisions of tl_vec_from_counts: for every window edge the build
 * allows and every count a histogram bin can hold (exhaustive), and for
 * whole vectors, including histograms whose sums differ from the count. */
START_TEST(test_window_vector_equals_division)
{
    uint32_t w, h, i, b, seed = 12345u;
    for (w = 1; w <= TL_MAX_WINDOW; w++) {
        const uint32_t n = w * w;
        tl_recip_t r;
        tl_recip_init(&r, n);
        for (h = 0; h <= n; h++) {
            uint32_t x = h * TL_Q10_ONE + n / 2u;
            ck_assert_uint_eq(tl_recip_div(&r, x), x / n);
        }
    }
    for (i = 0; i < 20000u; i++) {
        const uint32_t edge = TL_MIN_WINDOW + i % (TL_MAX_WINDOW - TL_MIN_WINDOW + 1u);
        const uint32_t n = edge * edge;
        uint32_t hist[4][8], contrast;
        uint16_t h16[32], fast[TL_VEC_LEN], ref[TL_VEC_LEN];
        tl_recip_t r;
        tl_recip_init(&r, n);
        /* four histograms of n pixels, spread at random (every tenth
         * vector one bin off, so the division path runs too) */
        memset(hist, 0, sizeof(hist));
        for (b = 0; b < 4u; b++) {
            uint32_t left = n;
            while (left > 0u) {
                uint32_t take;
                seed = seed * 1103515245u + 12345u;
                take = 1u + (seed >> 8) % left;
                hist[b][(seed >> 4) & 7u] += take;
                left -= take;
            }
        }
        if (i % 10u == 0u) {
            hist[i % 4u][0] += 1u;
        }
        seed = seed * 1103515245u + 12345u;
        contrast = (seed >> 4) % (255u * n + 1u);
        for (b = 0; b < 32u; b++) {
            h16[b] = (uint16_t)hist[b / 8u][b % 8u];
        }
        tl_vec_from_window(h16, contrast, &r, fast);
        tl_vec_from_counts((const uint32_t(*)[8])hist, contrast, ref);
        ck_assert_mem_eq(fast, ref, sizeof(ref));
    }
}
END_TEST

/* A window at least half above the horizon matched to a ground model is
 * OBSTACLE (TL_WIN_ABOVE_HORIZON): the ground can be at most the smaller
 * part of it. The camera is pitched 6 degrees so that the horizon (row
 * 51.6) crosses the window row at 40..55 below its middle: that row is
 * flagged, though its bottom rows see the ground, and the row below is not. */
START_TEST(test_no_ground_above_horizon)
{
    tl_state_t *st;
    tl_config_t cfg;
    tl_frame_t f;
    uint32_t k, i, above = 0, crossed = 0, below_ground = 0;
    double horizon;
    tl_scn_config(&cfg);
    cfg.remove_singletons = 0;
    cfg.cam_pitch = TL_DEG(6);
    st = tl_check_state(&cfg);
    for (k = 0; k < 8u; k++) {
        tl_scn_frame(k, &buf, &f);
        f.n_bumps = 0;
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    }
    /* grass everywhere: every matched window's model is a ground one */
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_GRASS, 99);
    f.n_points = 0;
    f.n_bumps = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    horizon = (double)cfg.cy_milli / 1000.0 - (double)cfg.fy_milli / 1000.0 *
                                                   (double)tl_sin_q16(cfg.cam_pitch) /
                                                   (double)tl_cos_q16(cfg.cam_pitch);
    ck_assert(horizon > 50.0 && horizon < 54.0);
    for (i = 0; i < (uint32_t)out.win_cols * out.win_rows; i++) {
        const tl_window_t *w = &out.windows[i];
        uint32_t x0, y0;
        tl_window_origin(&out, i, &x0, &y0);
        ck_assert_uint_ne(w->cls, TL_CLASS_UNKNOWN);
        ck_assert_uint_lt(w->obstacle_ratio, cfg.obstacle_ratio_q16);
        if ((double)y0 + out.window / 2.0 < horizon) {
            above++;
            crossed += (double)(y0 + out.window) > horizon;
            ck_assert_uint_eq(w->cls, TL_CLASS_OBSTACLE);
            ck_assert_uint_eq(w->flags & TL_WIN_ABOVE_HORIZON, TL_WIN_ABOVE_HORIZON);
        } else {
            ck_assert_uint_eq(w->cls, TL_CLASS_GROUND);
            ck_assert_uint_eq(w->flags & TL_WIN_ABOVE_HORIZON, 0);
            below_ground++;
        }
    }
    ck_assert_uint_eq(above, 4u * out.win_cols);
    ck_assert_uint_eq(crossed, out.win_cols);
    ck_assert_uint_eq(below_ground, 4u * out.win_cols);
    free(st);
}
END_TEST

TL_SUITE("classify", test_learned_appearances_classify, test_no_ground_above_horizon, test_no_models_all_unknown,
         test_feature_switches_change_distance, test_window_vector_equals_division)
