/*
 * The simulator (tools/sim_*.c) and the ground-truth CSV (tools/gt_csv.c):
 * determinism, seeds, geometry against the core's projection and labeller,
 * truth, bumpers, ground-truth sampling, and every refusal of bad input.
 */
#define _POSIX_C_SOURCE 200809L   /* mkstemp, close */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tl_check.h"

#include "common/gt_csv.h"
#include "sim/sim_args.h"
#include "sim/sim_internal.h"
#include "sim/sim_world.h"

/* ---- helpers -------------------------------------------------------------- */

static uint64_t fnv(uint64_t h, const void *data, size_t n)
{
    const uint8_t *p = (const uint8_t *)data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

static uint64_t fnv_u32(uint64_t h, uint32_t v)
{
    uint8_t b[4];
    b[0] = (uint8_t)v;
    b[1] = (uint8_t)(v >> 8);
    b[2] = (uint8_t)(v >> 16);
    b[3] = (uint8_t)(v >> 24);
    return fnv(h, b, 4);
}

/* Field by field (never raw structs: padding). */
static uint64_t frame_digest(const tl_sim_frame_t *f)
{
    uint64_t h = 1469598103934665603ull;
    size_t n = (size_t)f->width * f->height;
    uint32_t i;
    h = fnv(h, f->rgb, n * 3u);
    h = fnv(h, f->truth, n);
    h = fnv(h, f->scene, n);
    h = fnv_u32(h, f->n_points);
    for (i = 0; i < f->n_points; i++) {
        const tl_point_t *p = &f->points[i];
        h = fnv_u32(h, (uint32_t)p->x_mm);
        h = fnv_u32(h, (uint32_t)p->y_mm);
        h = fnv_u32(h, (uint32_t)p->z_mm);
        h = fnv_u32(h, ((uint32_t)p->u << 16) | p->v);
        h = fnv_u32(h, p->label);
    }
    h = fnv_u32(h, (uint32_t)f->pose.x_mm);
    h = fnv_u32(h, (uint32_t)f->pose.y_mm);
    h = fnv_u32(h, (uint32_t)f->pose.z_mm);
    h = fnv_u32(h, f->pose.heading);
    h = fnv_u32(h, f->n_bumps);
    for (i = 0; i < f->n_bumps; i++) {
        h = fnv_u32(h, ((uint32_t)f->bumps[i].kind << 8) | f->bumps[i].side);
    }
    return fnv_u32(h, f->bumper_levels);
}

static tl_sim_world_t *make_world(const char *scenario, uint64_t seed, uint32_t w, uint32_t h)
{
    tl_sim_world_t *wd = NULL;
    char msg[256];
    int rc = tl_sim_world_create(&wd, scenario, seed, w, h, msg, sizeof(msg));
    ck_assert_msg(rc == TL_OK, "create %s: %s", scenario, msg);
    return wd;
}

static void make_frame(const tl_sim_world_t *w, tl_sim_frame_t *f)
{
    char msg[256];
    int rc = tl_sim_frame_alloc(w, f, msg, sizeof(msg));
    ck_assert_msg(rc == TL_OK, "alloc: %s", msg);
}

static const char *const scenarios[] = {"fences", "barrier", "desert", "posts"};
#define N_SCENARIOS 4u

/* ---- scenarios ------------------------------------------------------------ */

START_TEST(test_scenario_list)
{
    size_t i;
    ck_assert_uint_eq(tl_sim_scenario_count(), N_SCENARIOS);
    for (i = 0; i < N_SCENARIOS; i++) {
        ck_assert_str_eq(tl_sim_scenario_name(i), scenarios[i]);
        ck_assert_ptr_nonnull(tl_sim_scenario_summary(i));
        ck_assert_uint_gt(strlen(tl_sim_scenario_summary(i)), 10u);
    }
    ck_assert_ptr_null(tl_sim_scenario_name(N_SCENARIOS));
    ck_assert_ptr_null(tl_sim_scenario_summary(N_SCENARIOS));
}
END_TEST

/* Every scenario renders its first, a middle and its last frame, and one
 * past the route's end (the vehicle parked), with sky, ground, obstacles
 * and points where they belong. */
START_TEST(test_every_scenario_renders)
{
    size_t s;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *w = make_world(scenarios[s], 7, 320, 240);
        tl_sim_frame_t f;
        uint32_t n = tl_sim_world_route_frames(w), j;
        const uint32_t ks[4] = {0, n / 2u, n - 1u, n + 50u};
        uint32_t seen_obstacle = 0;
        ck_assert_uint_gt(n, 100u);
        ck_assert_uint_lt(n, 2000u);
        make_frame(w, &f);
        for (j = 0; j < 4; j++) {
            tl_sim_census_t c;
            uint32_t i;
            ck_assert_int_eq(tl_sim_render(w, ks[j], &f), TL_OK);
            ck_assert_uint_eq(f.index, ks[j]);
            ck_assert(f.t_ns == TL_SIM_T0_NS + (uint64_t)ks[j] * TL_SIM_FRAME_PERIOD_NS);
            tl_sim_census(&f, &c);
            ck_assert_uint_eq(c.total, 320u * 240u);
            ck_assert_uint_eq(c.sky + c.ground + c.obstacle, c.total);
            ck_assert_uint_eq(c.truth_ground + c.truth_obstacle + c.truth_unknown, c.total);
            ck_assert_uint_gt(c.ground, c.total / 5u);      /* ground below the horizon */
            ck_assert_uint_gt(f.n_points, 500u);
            ck_assert_uint_le(f.n_points, f.max_points);
            seen_obstacle += c.obstacle;
            /* Sky above the horizon, ground at the bottom: the top row is
             * mostly sky or obstacle, the bottom row mostly ground. */
            {
                uint32_t top_ground = 0, bottom_ground = 0, u;
                for (u = 0; u < 320u; u++) {
                    top_ground += f.scene[u] == TL_SIM_CLASS_GROUND;
                    bottom_ground += f.scene[239u * 320u + u] == TL_SIM_CLASS_GROUND;
                }
                ck_assert_uint_eq(top_ground, 0u);
                ck_assert_msg(bottom_ground > 200u, "%s frame %u: bottom row %u ground",
                              scenarios[s], ks[j], bottom_ground);
            }
            for (i = 0; i < f.n_points; i++) {
                const tl_point_t *p = &f.points[i];
                double dx = (double)(p->x_mm - f.pose.x_mm), dy = (double)(p->y_mm - f.pose.y_mm);
                ck_assert_uint_lt(p->u, 320u);
                ck_assert_uint_lt(p->v, 240u);
                ck_assert_uint_eq(p->u % tl_sim_world_point_step(w), tl_sim_world_point_step(w) / 2u);
                ck_assert(p->label == TL_LABEL_GROUND || p->label == TL_LABEL_OBSTACLE);
                ck_assert(f.scene[(size_t)p->v * 320u + p->u] != TL_SIM_CLASS_SKY ||
                          f.point_source[i] != TL_SIM_CLASS_SKY);
                /* within the stereo range (plus the camera's own offset) */
                ck_assert(dx * dx + dy * dy <= 10100.0 * 10100.0);
            }
        }
        ck_assert_uint_gt(seen_obstacle, 0u);
        tl_sim_frame_free(&f);
        tl_sim_frame_free(&f);  /* twice is safe */
        tl_sim_world_free(w);
    }
}
END_TEST

/* ---- determinism ---------------------------------------------------------- */

START_TEST(test_same_seed_same_bytes)
{
    size_t s;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *a = make_world(scenarios[s], 42, 160, 120);
        tl_sim_world_t *b = make_world(scenarios[s], 42, 160, 120);
        tl_sim_frame_t fa, fb;
        const uint32_t ks[3] = {0, 37, 150};
        uint64_t da[3], db[3];
        int j;
        make_frame(a, &fa);
        make_frame(b, &fb);
        for (j = 0; j < 3; j++) {
            ck_assert_int_eq(tl_sim_render(a, ks[j], &fa), TL_OK);
            da[j] = frame_digest(&fa);
        }
        /* b renders in another order: a frame depends only on (world, k). */
        for (j = 2; j >= 0; j--) {
            ck_assert_int_eq(tl_sim_render(b, ks[j], &fb), TL_OK);
            db[j] = frame_digest(&fb);
        }
        for (j = 0; j < 3; j++) {
            ck_assert_msg(da[j] == db[j], "%s frame %u differs", scenarios[s], ks[j]);
        }
        ck_assert(da[0] != da[1] && da[1] != da[2]);
        tl_sim_frame_free(&fa);
        tl_sim_frame_free(&fb);
        tl_sim_world_free(a);
        tl_sim_world_free(b);
    }
}
END_TEST

/* The bytes themselves, so that another compiler, optimisation level or
 * architecture that renders differently fails here. These change only when
 * the simulator (or the core's trigonometry or labeller) changes on
 * purpose: regenerate them then, in a commit that says why. */
#define GOLDEN_FENCES_1_F40 0xbfbcfb5c7d4c8a17ull
#define GOLDEN_DESERT_9_F200 0x0370929d075a17baull

START_TEST(test_golden_digests)
{
    tl_sim_world_t *w = make_world("fences", 1, 160, 120);
    tl_sim_frame_t f;
    uint64_t d1, d2;
    make_frame(w, &f);
    ck_assert_int_eq(tl_sim_render(w, 40, &f), TL_OK);
    d1 = frame_digest(&f);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
    w = make_world("desert", 9, 160, 120);
    make_frame(w, &f);
    ck_assert_int_eq(tl_sim_render(w, 200, &f), TL_OK);
    d2 = frame_digest(&f);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
    ck_assert_msg(d1 == GOLDEN_FENCES_1_F40, "fences seed 1 frame 40: 0x%016llx",
                  (unsigned long long)d1);
    ck_assert_msg(d2 == GOLDEN_DESERT_9_F200, "desert seed 9 frame 200: 0x%016llx",
                  (unsigned long long)d2);
}
END_TEST

START_TEST(test_different_seeds_differ)
{
    size_t s;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *a = make_world(scenarios[s], 1, 160, 120);
        tl_sim_world_t *b = make_world(scenarios[s], 2, 160, 120);
        tl_sim_frame_t fa, fb;
        size_t i, n = 160u * 120u, diff = 0, scene_diff = 0;
        make_frame(a, &fa);
        make_frame(b, &fb);
        ck_assert_int_eq(tl_sim_render(a, 60, &fa), TL_OK);
        ck_assert_int_eq(tl_sim_render(b, 60, &fb), TL_OK);
        for (i = 0; i < n * 3u; i++) {
            diff += fa.rgb[i] != fb.rgb[i];
        }
        for (i = 0; i < n; i++) {
            scene_diff += fa.scene[i] != fb.scene[i];
        }
        /* Another world, not just other sensor noise: most pixels differ and
         * the obstacles stand elsewhere. */
        ck_assert_msg(diff > n * 3u / 2u, "%s: %lu bytes differ", scenarios[s], (unsigned long)diff);
        ck_assert_msg(scene_diff > n / 50u, "%s: %lu scene pixels differ", scenarios[s],
                      (unsigned long)scene_diff);
        ck_assert(tl_sim_world_seed(a) == 1u && tl_sim_world_seed(b) == 2u);
        tl_sim_frame_free(&fa);
        tl_sim_frame_free(&fb);
        tl_sim_world_free(a);
        tl_sim_world_free(b);
    }
}
END_TEST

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
        const uint32_t n = TL_PROJ_SAMPLES, win = cfg->window;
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
            uint32_t x0 = (i % st->win_cols) * win, y0 = st->win_top + (i / st->win_cols) * win;
            uint32_t si, sj;
            for (sj = 0; sj < n; sj++) {
                for (si = 0; si < n; si++) {
                    uint32_t k = (i * n + sj) * n + si;
                    double u = (double)x0 + (double)(2u * si + 1u) * win / (2.0 * n);
                    double v = (double)y0 + (double)(2u * sj + 1u) * win / (2.0 * n);
                    double d[3], t, fwd, left, ef, el;
                    if (st->ground_fwd_cm[k] == INT16_MIN) {
                        continue;
                    }
                    /* tl_sim_pixel_ray takes pixel indices (centre at +0.5). */
                    tl_sim_pixel_ray(&cam, u - 0.5, v - 0.5, d);
                    ck_assert(d[2] < 0.0);
                    t = -cam.pos[2] / d[2];
                    fwd = (cam.pos[0] + t * d[0]) * 100.0;
                    left = (cam.pos[1] + t * d[1]) * 100.0;
                    ef = fwd - st->ground_fwd_cm[k];
                    el = left - st->ground_left_cm[k];
                    /* 1 cm of rounding plus 0.5% of range for Q16 rays */
                    ck_assert_msg(ef * ef + el * el <= (1.5 + 0.005 * fwd) * (1.5 + 0.005 * fwd),
                                  "%ux%u window %u sample %u: sim (%.1f, %.1f) cm, core (%d, %d)",
                                  sizes[z][0], sizes[z][1], i, k, fwd, left,
                                  st->ground_fwd_cm[k], st->ground_left_cm[k]);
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
 * points really hit: ground points are GROUND, obstacle points mostly
 * OBSTACLE (low points at an obstacle's foot, range noise and pose error
 * make a detector err a little, as a real one does). */
START_TEST(test_labels_agree_with_geometry)
{
    size_t s;
    uint64_t tot_gg = 0, tot_g = 0, tot_oo = 0, tot_o = 0;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *w = make_world(scenarios[s], 5, 320, 240);
        tl_sim_frame_t f;
        uint32_t n = tl_sim_world_route_frames(w), k;
        uint64_t gg = 0, g = 0, oo = 0, o = 0;
        make_frame(w, &f);
        for (k = 0; k < n; k += n / 12u) {
            uint32_t i;
            ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
            for (i = 0; i < f.n_points; i++) {
                ck_assert(f.point_source[i] != TL_SIM_CLASS_SKY);
                if (f.point_source[i] == TL_SIM_CLASS_GROUND) {
                    g++;
                    gg += f.points[i].label == TL_LABEL_GROUND;
                } else {
                    o++;
                    oo += f.points[i].label == TL_LABEL_OBSTACLE;
                }
            }
        }
        ck_assert_msg(gg * 1000u >= g * 990u, "%s: %llu of %llu ground points GROUND", scenarios[s],
                      (unsigned long long)gg, (unsigned long long)g);
        if (o >= 200u) {
            ck_assert_msg(oo * 100u >= o * 85u, "%s: %llu of %llu obstacle points OBSTACLE",
                          scenarios[s], (unsigned long long)oo, (unsigned long long)o);
        }
        tot_gg += gg;
        tot_g += g;
        tot_oo += oo;
        tot_o += o;
        tl_sim_frame_free(&f);
        tl_sim_world_free(w);
    }
    ck_assert_msg(tot_oo * 100u >= tot_o * 90u, "%llu of %llu obstacle points OBSTACLE",
                  (unsigned long long)tot_oo, (unsigned long long)tot_o);
    ck_assert_msg(tot_gg * 1000u >= tot_g * 995u, "%llu of %llu ground points GROUND",
                  (unsigned long long)tot_gg, (unsigned long long)tot_g);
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

/* ---- vehicle -------------------------------------------------------------- */

/* The route meets the obstacles it should: the fences scenario bumps both
 * fences head-on (all three thirds of the bumper, IR first), the others
 * their barrier, bush or post. Bump events are exactly the rising edges of
 * the contact levels the bumper CAN frame carries. */
START_TEST(test_bumps)
{
    const uint32_t want_phys[N_SCENARIOS] = {2, 1, 1, 1};
    size_t s;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *w = make_world(scenarios[s], 11, 64, 48);
        tl_sim_frame_t f;
        uint32_t n = tl_sim_world_route_frames(w), k, phys = 0, ir = 0, first_ir = 0, first_phys = 0;
        uint8_t prev = 0;
        make_frame(w, &f);
        for (k = 0; k < n; k++) {
            tl_can_frame_t can;
            uint8_t rising;
            uint32_t i, bits = 0;
            ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
            tl_sim_bumper_can(&f, &can);
            ck_assert_uint_eq(can.id, TL_SIM_BUMPER_CAN_ID);
            ck_assert_uint_eq(can.dlc, 1u);
            ck_assert_uint_eq(can.data[0], f.bumper_levels);
            ck_assert(can.t_ns == f.t_ns);
            ck_assert_uint_eq(f.bumper_levels & 0xC0u, 0u);
            rising = (uint8_t)(f.bumper_levels & ~prev);
            for (i = 0; i < f.n_bumps; i++) {
                ck_assert_uint_le(f.bumps[i].kind, TL_BUMP_IR);
                ck_assert_uint_le(f.bumps[i].side, TL_SIDE_RIGHT);
                bits |= 1u << (f.bumps[i].kind * 3u + f.bumps[i].side);
                if (f.bumps[i].kind == TL_BUMP_PHYSICAL && f.bumps[i].side == TL_SIDE_CENTER) {
                    phys++;
                    first_phys = first_phys ? first_phys : k;
                }
                if (f.bumps[i].kind == TL_BUMP_IR && f.bumps[i].side == TL_SIDE_CENTER) {
                    ir++;
                    first_ir = first_ir ? first_ir : k;
                }
            }
            ck_assert_uint_eq(bits, rising);
            prev = f.bumper_levels;
        }
        ck_assert_msg(phys == want_phys[s], "%s: %u physical centre bumps", scenarios[s], phys);
        ck_assert_uint_eq(ir, want_phys[s]);
        ck_assert_uint_lt(first_ir, first_phys);
        tl_sim_frame_free(&f);
        tl_sim_world_free(w);
    }
}
END_TEST

/* The recorded pose is the true pose plus a small GPS/INS error. */
START_TEST(test_pose_noise)
{
    tl_sim_world_t *w = make_world("barrier", 4, 64, 48);
    tl_sim_frame_t f;
    uint32_t n = tl_sim_world_route_frames(w), k, differ = 0;
    make_frame(w, &f);
    for (k = 0; k < n; k += 7u) {
        double dx, dy;
        int32_t dh;
        ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
        dx = (double)(f.pose.x_mm - f.true_pose.x_mm);
        dy = (double)(f.pose.y_mm - f.true_pose.y_mm);
        dh = (int16_t)(uint16_t)(f.pose.heading - f.true_pose.heading);
        ck_assert(dx * dx + dy * dy < 300.0 * 300.0);
        ck_assert_int_lt(dh < 0 ? -dh : dh, (int32_t)TL_DEG(1));
        differ += dx != 0.0 || dy != 0.0;
        ck_assert_uint_eq(f.true_pose.reserved, 0u);
    }
    ck_assert_uint_gt(differ, 0u);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

/* The core takes simulated frames as they are. */
START_TEST(test_core_accepts_frames)
{
    tl_sim_world_t *w = make_world("barrier", 2, 320, 240);
    tl_state_t *st = tl_check_state(tl_sim_world_config(w));
    tl_output_t *out = (tl_output_t *)malloc(sizeof(*out));
    tl_sim_frame_t f;
    uint32_t k;
    ck_assert_ptr_nonnull(out);
    make_frame(w, &f);
    for (k = 0; k < 30u; k++) {
        tl_frame_t in;
        ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
        tl_sim_frame_input(&f, &in);
        ck_assert_int_eq(tl_step(st, &in, out), TL_OK);
        ck_assert_uint_eq(out->points_off_image, 0u);
        ck_assert_uint_eq(out->points_unlabelled, 0u);
        ck_assert_uint_eq(out->points_used + out->points_off_map, f.n_points);
    }
    ck_assert_uint_gt(tl_model_count(st), 0u);
    tl_sim_frame_free(&f);
    free(out);
    free(st);
    tl_sim_world_free(w);
}
END_TEST

/* ---- ground-truth sampling ------------------------------------------------ */

START_TEST(test_gt_points)
{
    tl_sim_world_t *w = make_world("posts", 8, 320, 240);
    tl_sim_frame_t f;
    tl_gt_point_t a[64], b[64];
    uint32_t i, flipped = 0;
    make_frame(w, &f);
    ck_assert_int_eq(tl_sim_render(w, 12, &f), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, a), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, b), TL_OK);
    ck_assert_mem_eq(a, b, sizeof(a));
    for (i = 0; i < 64u; i++) {
        ck_assert_uint_eq(a[i].frame, 12u);
        ck_assert_uint_lt(a[i].x, 320u);
        ck_assert_uint_lt(a[i].y, 240u);
        ck_assert_str_eq(a[i].labeler, "sim");
        ck_assert_int_eq(a[i].label, tl_sim_truth_char(tl_sim_truth_at(&f, a[i].x, a[i].y)));
    }
    /* Noise 1: every label is another; 0.25: about a quarter. */
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 1000000u, b), TL_OK);
    for (i = 0; i < 64u; i++) {
        ck_assert(b[i].x == a[i].x && b[i].y == a[i].y);
        ck_assert_int_ne(b[i].label, a[i].label);
        ck_assert(tl_gt_label_valid(b[i].label));
    }
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 250000u, b), TL_OK);
    for (i = 0; i < 64u; i++) {
        flipped += b[i].label != a[i].label;
    }
    ck_assert_uint_gt(flipped, 5u);
    ck_assert_uint_lt(flipped, 30u);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 1000001u, b), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 0, NULL), TL_ERR_NULL);
    /* another frame, other pixels */
    ck_assert_int_eq(tl_sim_render(w, 13, &f), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, b), TL_OK);
    ck_assert(memcmp(a, b, sizeof(a)) != 0);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

/* ---- bad input: worlds and arguments -------------------------------------- */

START_TEST(test_world_refusals)
{
    tl_sim_world_t *w = (tl_sim_world_t *)&w;
    tl_sim_frame_t f;
    char msg[256];
    ck_assert_int_eq(tl_sim_world_create(&w, "nope", 1, 320, 240, msg, sizeof(msg)), TL_ERR_INPUT);
    ck_assert_ptr_null(w);
    ck_assert_ptr_nonnull(strstr(msg, "unknown scenario 'nope'"));
    ck_assert_ptr_nonnull(strstr(msg, "fences"));
    ck_assert_ptr_nonnull(strstr(msg, "posts"));
    ck_assert_int_eq(tl_sim_world_create(&w, "fences", 1, TL_MAX_IMAGE_W + 1u, 240, msg,
                                         sizeof(msg)),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "capacity"));
    ck_assert_int_eq(tl_sim_world_create(&w, "fences", 1, 320, TL_MAX_IMAGE_H + 1u, msg,
                                         sizeof(msg)),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_int_eq(tl_sim_world_create(&w, "fences", 1, 16, 16, msg, sizeof(msg)),
                     TL_ERR_IMAGE_SIZE);
    ck_assert_ptr_nonnull(strstr(msg, "minimum"));
    ck_assert_int_eq(tl_sim_world_create(NULL, "fences", 1, 320, 240, msg, sizeof(msg)),
                     TL_ERR_NULL);
    ck_assert_int_eq(tl_sim_world_create(&w, NULL, 1, 320, 240, NULL, 0), TL_ERR_NULL);
    /* The largest size works, and a frame of another size is refused. */
    w = make_world("desert", 1, TL_MAX_IMAGE_W, TL_MAX_IMAGE_H);
    ck_assert_int_eq(tl_sim_frame_alloc(NULL, &f, msg, sizeof(msg)), TL_ERR_NULL);
    make_frame(w, &f);
    ck_assert_int_eq(tl_sim_render(w, 3, &f), TL_OK);
    ck_assert_uint_gt(f.n_points, 1000u);
    {
        tl_sim_world_t *small = make_world("desert", 1, 320, 240);
        ck_assert_int_eq(tl_sim_render(small, 3, &f), TL_ERR_IMAGE_SIZE);
        tl_sim_world_free(small);
    }
    ck_assert_int_eq(tl_sim_render(NULL, 3, &f), TL_ERR_NULL);
    tl_sim_frame_free(&f);
    ck_assert_int_eq(tl_sim_render(w, 3, &f), TL_ERR_NULL);
    tl_sim_world_free(w);
    tl_sim_world_free(NULL);
    tl_sim_frame_free(NULL);
}
END_TEST

/* Parse argv built from one string (space-separated). */
static int parse(const char *line, tl_sim_args_t *a, char *msg, size_t len)
{
    static char buf[512];
    char *argv[32];
    int argc = 0;
    char *p;
    strcpy(buf, line);
    argv[argc++] = (char *)"sim";
    for (p = strtok(buf, " "); p != NULL && argc < 32; p = strtok(NULL, " ")) {
        argv[argc++] = p;
    }
    return tl_sim_args_parse(argc, argv, a, msg, len);
}

static void expect_refusal(const char *line, const char *says)
{
    tl_sim_args_t a;
    char msg[256] = "";
    ck_assert_msg(parse(line, &a, msg, sizeof(msg)) == TL_ERR_INPUT, "accepted: %s", line);
    ck_assert_msg(strstr(msg, says) != NULL, "'%s': message '%s' lacks '%s'", line, msg, says);
}

START_TEST(test_argument_refusals)
{
    tl_sim_args_t a;
    char msg[256];
    uint32_t w, h, ppm;
    ck_assert_int_eq(parse("--scenario fences --seed 3 --out x.mcap", &a, msg, sizeof(msg)), TL_OK);
    ck_assert_str_eq(a.scenario, "fences");
    ck_assert(a.seed == 3u && a.have_seed);
    ck_assert_uint_eq(a.width, 320u);
    ck_assert_uint_eq(a.height, 240u);
    ck_assert_uint_eq(a.frames, 0u);
    ck_assert_uint_eq(a.gt_points, TL_SIM_DEFAULT_GT_POINTS);
    ck_assert_int_eq(parse("--scenario=posts --seed=18446744073709551615 --frames=5 --size=640x480 "
                           "--out=a.mcap --gt g.csv --gt-points 0 --gt-noise 0.05",
                           &a, msg, sizeof(msg)),
                     TL_OK);
    ck_assert(a.seed == UINT64_MAX);
    ck_assert_uint_eq(a.frames, 5u);
    ck_assert_uint_eq(a.width, 640u);
    ck_assert_uint_eq(a.height, 480u);
    ck_assert_uint_eq(a.gt_points, 0u);
    ck_assert_uint_eq(a.gt_noise_ppm, 50000u);
    ck_assert_int_eq(parse("--list", &a, msg, sizeof(msg)), TL_OK);
    ck_assert(a.list);
    ck_assert_int_eq(parse("--help", &a, msg, sizeof(msg)), TL_OK);
    ck_assert(a.help);

    expect_refusal("--scenario fences --seed 1 --size 320x --out x", "bad --size '320x'");
    expect_refusal("--scenario fences --seed 1 --size abc --out x", "expected WxH");
    expect_refusal("--scenario fences --seed 1 --size 0x240 --out x", "bad --size");
    expect_refusal("--scenario fences --seed 1 --size 320x240x3 --out x", "bad --size");
    expect_refusal("--scenario fences --seed 1 --size 2000x100 --out x", "capacity");
    expect_refusal("--scenario fences --seed 1 --size 16x16 --out x", "minimum");
    expect_refusal("--scenario fences --seed -1 --out x", "bad --seed '-1'");
    expect_refusal("--scenario fences --seed 18446744073709551616 --out x", "bad --seed");
    expect_refusal("--scenario fences --seed 1 --frames 0 --out x", "bad --frames '0'");
    expect_refusal("--scenario fences --seed 1 --frames 1x --out x", "bad --frames");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise 2", "bad --gt-noise '2'");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise -0.1", "bad --gt-noise");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise nan", "bad --gt-noise");
    expect_refusal("--scenario fences --seed 1 --out x --gt-points 3", "need --gt");
    expect_refusal("--scenario fences --seed 1 --out x --colour red", "unknown option '--colour'");
    expect_refusal("--scenario fences --seed 1 --out x extra", "unexpected argument 'extra'");
    expect_refusal("--scenario fences --seed", "--seed needs a value");
    expect_refusal("--scenario fences --seed= --out x", "--seed needs a value");
    expect_refusal("--seed 1 --out x", "missing --scenario");
    expect_refusal("--scenario fences --out x", "missing --seed");
    expect_refusal("--scenario fences --seed 1", "missing --out");

    ck_assert_int_eq(tl_sim_parse_size("1280X720", &w, &h, msg, sizeof(msg)), TL_OK);
    ck_assert(w == 1280u && h == 720u);
    ck_assert_int_eq(tl_sim_parse_rate("1", &ppm), TL_OK);
    ck_assert_uint_eq(ppm, 1000000u);
    ck_assert_int_eq(tl_sim_parse_rate("5e-2", &ppm), TL_OK);
    ck_assert_uint_eq(ppm, 50000u);
    ck_assert_int_eq(tl_sim_parse_rate("", &ppm), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_parse_rate("0.1x", &ppm), TL_ERR_INPUT);
}
END_TEST

/* ---- ground-truth CSV ----------------------------------------------------- */

static int gt_parse(const char *text, const tl_gt_limits_t *lim, tl_gt_set_t *set, char *msg,
                    size_t len)
{
    return tl_gt_parse(text, strlen(text), "gt.csv", lim, set, msg, len);
}

static void expect_gt_error(const char *text, const char *says)
{
    tl_gt_limits_t lim = {100, 320, 240};
    tl_gt_set_t set = {NULL, 0, 0};
    char msg[256] = "";
    ck_assert_msg(gt_parse(text, &lim, &set, msg, sizeof(msg)) == TL_ERR_FORMAT, "accepted: %s",
                  text);
    ck_assert_msg(strstr(msg, says) != NULL, "message '%s' lacks '%s'", msg, says);
    ck_assert_uint_eq(set.n, 0u);
    tl_gt_set_free(&set);
}

START_TEST(test_gt_csv_reader)
{
    tl_gt_limits_t lim = {100, 320, 240};
    tl_gt_set_t set = {NULL, 0, 0};
    char msg[256];
    const char *good = "\xEF\xBB\xBF" "frame,x,y,label,labeler\r\n"
                       "0,10,20,G,sim\r\n"
                       "\r\n"
                       " 99 , 319 , 239 , O , alice.b-2\n"
                       "5,0,0,U,bob";
    ck_assert_int_eq(gt_parse(good, &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 3u);
    ck_assert_uint_eq(set.points[0].frame, 0u);
    ck_assert_uint_eq(set.points[0].x, 10u);
    ck_assert_uint_eq(set.points[0].y, 20u);
    ck_assert_int_eq(set.points[0].label, 'G');
    ck_assert_str_eq(set.points[0].labeler, "sim");
    ck_assert_uint_eq(set.points[1].frame, 99u);
    ck_assert_int_eq(set.points[1].label, 'O');
    ck_assert_str_eq(set.points[1].labeler, "alice.b-2");
    ck_assert_str_eq(set.points[2].labeler, "bob");
    /* only a header: no points; no limits: anything goes */
    ck_assert_int_eq(gt_parse("frame,x,y,label,labeler\n", &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 0u);
    ck_assert_int_eq(gt_parse("frame,x,y,label,labeler\n7000,9000,9000,G,x\n", NULL, &set, msg,
                              sizeof(msg)),
                     TL_OK);
    ck_assert_uint_eq(set.n, 1u);
    tl_gt_set_free(&set);

    expect_gt_error("", "empty");
    expect_gt_error("frame,x,y,label\n0,1,2,G\n", "gt.csv:1: expected the header");
    expect_gt_error("x,y,frame,label,labeler\n", "gt.csv:1:");
    expect_gt_error("frame,x,y,label,labeler\n0,1,2,G,sim\n100,1,2,G,sim\n",
                    "gt.csv:3: frame 100 is out of range (the log has 100 frames, 0..99)");
    expect_gt_error("frame,x,y,label,labeler\n0,320,2,G,sim\n",
                    "gt.csv:2: point (320, 2) is outside the 320x240 image");
    expect_gt_error("frame,x,y,label,labeler\n0,3,240,G,sim\n", "gt.csv:2: point (3, 240)");
    expect_gt_error("frame,x,y,label,labeler\n\n0,3,4,X,sim\n",
                    "gt.csv:3: unknown label 'X' (expected G, O or U)");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,g,sim\n", "unknown label 'g'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,GO,sim\n", "unknown label 'GO'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G\n", "gt.csv:2: expected 5 fields");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,sim,extra\n", "found 6");
    expect_gt_error("frame,x,y,label,labeler\n-1,3,4,G,sim\n", "frame '-1' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3.5,4,G,sim\n", "x '3.5' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3,,G,sim\n", "y '' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3,99999999999,G,sim\n", "y '99999999999'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,\n", "labeler '' must have");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,a b\n", "labeler 'a b' may only");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,abcdefghijklmnopqrstuvwxyz0123456\n",
                    "must have 1 to 31");
    {
        static const char nul[] = "frame,x,y,label,labeler\n0,1,2,G,s\0m\n";
        tl_gt_set_t s2 = {NULL, 0, 0};
        ck_assert_int_eq(tl_gt_parse(nul, sizeof(nul) - 1u, "gt.csv", &lim, &s2, msg, sizeof(msg)),
                         TL_ERR_FORMAT);
        ck_assert_ptr_nonnull(strstr(msg, "gt.csv:2: holds a NUL byte"));
        tl_gt_set_free(&s2);
    }
    ck_assert_int_eq(tl_gt_parse(NULL, 3, "x", NULL, &set, msg, sizeof(msg)), TL_ERR_NULL);
    ck_assert_int_eq(tl_gt_read_file("/nonexistent/gt.csv", NULL, &set, msg, sizeof(msg)),
                     TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "/nonexistent/gt.csv"));
}
END_TEST

START_TEST(test_gt_csv_round_trip)
{
    tl_sim_world_t *w = make_world("barrier", 6, 160, 120);
    tl_sim_frame_t f;
    tl_gt_point_t pts[40];
    tl_gt_set_t set = {NULL, 0, 0};
    tl_gt_limits_t lim = {20, 160, 120};
    char path[] = "/tmp/check_sim_gt_XXXXXX";
    char msg[256];
    uint32_t k, i;
    FILE *fp;
    int fd;
    make_frame(w, &f);
    for (k = 0; k < 10u; k++) {
        ck_assert_int_eq(tl_sim_render(w, k * 2u, &f), TL_OK);
        ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 100000u, pts + 4u * k), TL_OK);
    }
    fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    close(fd);
    ck_assert_int_eq(tl_gt_write_file(path, pts, 40, msg, sizeof(msg)), TL_OK);
    ck_assert_int_eq(tl_gt_read_file(path, &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 40u);
    for (i = 0; i < 40u; i++) {
        ck_assert_uint_eq(set.points[i].frame, pts[i].frame);
        ck_assert_uint_eq(set.points[i].x, pts[i].x);
        ck_assert_uint_eq(set.points[i].y, pts[i].y);
        ck_assert_int_eq(set.points[i].label, pts[i].label);
        ck_assert_str_eq(set.points[i].labeler, pts[i].labeler);
    }
    /* the reader applies the log's limits */
    lim.n_frames = 10;
    ck_assert_int_eq(tl_gt_read_file(path, &lim, &set, msg, sizeof(msg)), TL_ERR_FORMAT);
    ck_assert_ptr_nonnull(strstr(msg, "out of range"));
    ck_assert_ptr_nonnull(strstr(msg, path));
    /* writers refuse what the reader would */
    pts[3].label = 'X';
    ck_assert_int_eq(tl_gt_write_file(path, pts, 40, msg, sizeof(msg)), TL_ERR_FORMAT);
    fp = fopen(path, "rb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_int_eq(tl_gt_write_point(fp, &pts[3]), TL_ERR_FORMAT);
    fclose(fp);
    ck_assert_int_eq(tl_gt_write_file("/nonexistent/dir/gt.csv", pts, 3, msg, sizeof(msg)),
                     TL_ERR_IO);
    (void)remove(path);
    tl_gt_set_free(&set);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

TL_SUITE("sim", test_scenario_list, test_every_scenario_renders, test_same_seed_same_bytes,
         test_golden_digests, test_different_seeds_differ, test_camera_matches_core_projection,
         test_labels_agree_with_geometry, test_truth, test_bumps, test_pose_noise,
         test_core_accepts_frames, test_gt_points, test_world_refusals, test_argument_refusals,
         test_gt_csv_reader, test_gt_csv_round_trip)
