/*
 * The simulator's geometry against the core: the renderer's rays meet the
 * ground where the core's projection says, the core's labeller agrees with
 * what the stereo points hit, and the truth image.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim_fixtures.h"
#include "sim/sim_internal.h"   /* the camera and its rays */
#include "tl_internal.h"       /* tl_ground_samples: the core's ground geometry */

/* ---- geometry ------------------------------------------------------------- */

/* The renderer's rays meet the ground where the core's flat-ground
 * projection says the same pixels land. */
START_TEST(test_camera_matches_core_projection)
{
    const uint32_t sizes[3][2] = {{320, 240}, {640, 480}, {1280, 720}};
    int z;
    for (z = 0; z < 3; z++) {
        tl_sim_world_t *w = make_world("posts", 3, sizes[z][0], sizes[z][1]);
        tl_state_t *st = tl_check_state(tl_sim_world_config(w));
        const tl_config_t *cfg = tl_sim_world_config(w);
        const uint32_t n = TL_PROJ_SAMPLES, win = tl_config_window(cfg);
        tl_sim_camera_t cam;
        tl_sim_vpose_t pose;
        uint32_t i, checked = 0;
        pose.x = 0.0;
        pose.y = 0.0;
        pose.h = 0.0;
        pose.moving = 0;
        tl_sim_camera_at(w, &pose, 0.0, 0.0, &cam);
        ck_assert_uint_eq(cfg->image_width, sizes[z][0]);
        ck_assert_uint_eq(cfg->image_height, sizes[z][1]);
        for (i = 0; i < (uint32_t)st->win_rows * st->win_cols; i++) {
            uint32_t x0, y0, si, sj;
            tl_grid_origin(st, i, &x0, &y0);
            for (sj = 0; sj < n; sj++) {
                for (si = 0; si < n; si++) {
                    uint32_t k = sj * n + si;
                    /* samples at k / (n - 1) of the window, edges included */
                    double u = (double)x0 + (double)si * win / (double)(n - 1u);
                    double v = (double)y0 + (double)sj * win / (double)(n - 1u);
                    double d[3], t, fwd, left, ef, el;
                    int16_t gf[TL_PROJ_SAMPLES * TL_PROJ_SAMPLES], gl[TL_PROJ_SAMPLES * TL_PROJ_SAMPLES];
                    tl_ground_samples(st, i, gf, gl);
                    if (gf[k] == INT16_MIN ||
                        (int32_t)gf[k] * gf[k] + (int32_t)gl[k] * gl[k] >=
                            (cfg->max_range_mm / 10 - 3) * (cfg->max_range_mm / 10 - 3)) {
                        continue; /* no ground, or clipped to max_range */
                    }
                    /* tl_sim_pixel_ray takes pixel indices (centre at +0.5). */
                    tl_sim_pixel_ray(&cam, u - 0.5, v - 0.5, d);
                    ck_assert(d[2] < 0.0);
                    t = -cam.pos[2] / d[2];
                    fwd = (cam.pos[0] + t * d[0]) * 100.0;
                    left = (cam.pos[1] + t * d[1]) * 100.0;
                    ef = fwd - gf[k];
                    el = left - gl[k];
                    /* 1 cm of rounding plus 0.5% of range for Q16 rays */
                    ck_assert_msg(ef * ef + el * el <= (1.5 + 0.005 * fwd) * (1.5 + 0.005 * fwd),
                                  "%ux%u window %u sample %u: sim (%.1f, %.1f) cm, core (%d, %d)",
                                  sizes[z][0], sizes[z][1], i, k, fwd, left, gf[k], gl[k]);
                    checked++;
                }
            }
        }
        ck_assert_uint_gt(checked, 1000u);
        free(st);
        tl_sim_world_free(w);
    }
}
END_TEST

/* The core's labeller on the simulated stereo points agrees with what the
 * points really hit: ground points are GROUND (or, a few in the cell of an
 * obstacle standing there, unlabelled: its foot and the ground beside it
 * are one cell and one height), never OBSTACLE; obstacle points mostly
 * OBSTACLE (range noise and pose error make a detector err a little, as a
 * real one does). An obstacle point measured at most label_min_height_mm
 * above the wheel plane is GROUND by the labeller's definition (an
 * obstacle's foot): those are counted apart, and must stay a minority (the
 * lowest 10 cm are a fifth of a knee-high stake in posts). */
START_TEST(test_labels_agree_with_geometry)
{
    size_t s;
    uint64_t tot_gg = 0, tot_g = 0, tot_oo = 0, tot_o = 0, tot_foot = 0;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *w = make_world(scenarios[s], 5, 320, 240);
        const int32_t floor_mm = tl_sim_world_config(w)->label_min_height_mm;
        tl_sim_frame_t f;
        uint32_t n = tl_sim_world_route_frames(w), k;
        uint64_t gg = 0, g = 0, oo = 0, o = 0, foot = 0, gnone = 0;
        make_frame(w, &f);
        for (k = 0; k < n; k += n / 12u) {
            uint32_t i;
            ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
            for (i = 0; i < f.n_points; i++) {
                ck_assert(f.point_source[i] != TL_SIM_CLASS_SKY);
                if (f.point_source[i] == TL_SIM_CLASS_GROUND) {
                    g++;
                    gg += f.points[i].label == TL_LABEL_GROUND;
                    gnone += f.points[i].label == TL_LABEL_NONE;
                } else if (f.points[i].z_mm - f.pose.z_mm <= floor_mm) {
                    foot++;
                } else {
                    o++;
                    oo += f.points[i].label == TL_LABEL_OBSTACLE;
                }
            }
        }
        ck_assert_msg((gg + gnone) * 1000u >= g * 990u, "%s: %llu of %llu ground points GROUND",
                      scenarios[s], (unsigned long long)(gg + gnone), (unsigned long long)g);
        ck_assert_msg(gnone * 20u <= g, "%s: %llu of %llu ground points unlabelled", scenarios[s],
                      (unsigned long long)gnone, (unsigned long long)g);
        if (o >= 200u) {
            ck_assert_msg(oo * 100u >= o * 85u, "%s: %llu of %llu obstacle points OBSTACLE",
                          scenarios[s], (unsigned long long)oo, (unsigned long long)o);
            ck_assert_msg(foot * 4u <= o + foot, "%s: %llu of %llu obstacle points at the foot",
                          scenarios[s], (unsigned long long)foot, (unsigned long long)(o + foot));
        }
        printf("%s: %llu of %llu obstacle points OBSTACLE, %llu at the foot\n", scenarios[s],
               (unsigned long long)oo, (unsigned long long)o, (unsigned long long)foot);
        tot_gg += gg + gnone;
        tot_g += g;
        tot_oo += oo;
        tot_o += o;
        tot_foot += foot;
        tl_sim_frame_free(&f);
        tl_sim_world_free(w);
    }
    ck_assert_msg(tot_oo * 100u >= tot_o * 90u, "%llu of %llu obstacle points OBSTACLE",
                  (unsigned long long)tot_oo, (unsigned long long)tot_o);
    ck_assert_msg(tot_gg * 1000u >= tot_g * 995u, "%llu of %llu ground points not OBSTACLE",
                  (unsigned long long)tot_gg, (unsigned long long)tot_g);
    ck_assert_msg(tot_foot * 10u <= tot_o + tot_foot, "%llu of %llu obstacle points at the foot",
                  (unsigned long long)tot_foot, (unsigned long long)(tot_o + tot_foot));
    ck_assert_uint_gt(tot_o, 2000u);
    ck_assert_uint_gt(tot_g, 20000u);
}
END_TEST

/* Truth: sky is U, G only on ground, O only on obstacles, U around every
 * obstacle/ground boundary, and tl_sim_truth_at refuses pixels outside. */
START_TEST(test_truth)
{
    tl_sim_world_t *w = make_world("fences", 3, 320, 240);
    tl_sim_frame_t f;
    const uint32_t m = tl_sim_world_truth_margin(w);
    uint32_t u, v, sky = 0;
    make_frame(w, &f);
    ck_assert_uint_eq(m, 3u);
    ck_assert_int_eq(tl_sim_render(w, 100, &f), TL_OK);
    for (v = 0; v < 240u; v++) {
        for (u = 0; u < 320u; u++) {
            size_t i = (size_t)v * 320u + u;
            int t = tl_sim_truth_at(&f, u, v);
            ck_assert_int_eq(t, f.truth[i]);
            if (f.scene[i] == TL_SIM_CLASS_SKY) {
                ck_assert_int_eq(t, TL_SIM_TRUTH_UNKNOWN);
                sky++;
            } else if (t == TL_SIM_TRUTH_GROUND) {
                ck_assert_uint_eq(f.scene[i], TL_SIM_CLASS_GROUND);
            } else if (t == TL_SIM_TRUTH_OBSTACLE) {
                ck_assert_uint_eq(f.scene[i], TL_SIM_CLASS_OBSTACLE);
            }
            /* an obstacle/ground boundary here: U within the margin */
            if (u + 1u < 320u && f.scene[i] != TL_SIM_CLASS_SKY &&
                f.scene[i + 1u] != TL_SIM_CLASS_SKY && f.scene[i] != f.scene[i + 1u]) {
                uint32_t a, b;
                for (b = v >= m ? v - m : 0u; b <= v + m && b < 240u; b++) {
                    for (a = u >= m ? u - m : 0u; a <= u + 1u + m && a < 320u; a++) {
                        ck_assert_int_eq(tl_sim_truth_at(&f, a, b), TL_SIM_TRUTH_UNKNOWN);
                    }
                }
            }
        }
    }
    ck_assert_uint_gt(sky, 0u);
    ck_assert_int_eq(tl_sim_truth_at(&f, 320, 0), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_truth_at(&f, 0, 240), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_truth_at(NULL, 0, 0), TL_ERR_NULL);
    ck_assert_int_eq(tl_sim_truth_char(TL_SIM_TRUTH_GROUND), 'G');
    ck_assert_int_eq(tl_sim_truth_char(TL_SIM_TRUTH_OBSTACLE), 'O');
    ck_assert_int_eq(tl_sim_truth_char(TL_SIM_TRUTH_UNKNOWN), 'U');
    ck_assert_int_eq(tl_sim_truth_char(TL_ERR_INPUT), 'U');
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

TL_SUITE("sim_geometry", test_camera_matches_core_projection, test_labels_agree_with_geometry,
         test_truth)
