/*
 * The simulator's worlds (tools/sim/): every scenario renders sensible
 * frames, the same seed gives the same bytes in any order, golden digests,
 * other seeds give other worlds, and worlds and frames refuse bad input.
 */
#include <stdint.h>
#include <string.h>

#include "sim_fixtures.h"

/* ---- frame digests -------------------------------------------------------- */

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
                ck_assert(p->label == TL_LABEL_GROUND || p->label == TL_LABEL_OBSTACLE ||
                          p->label == TL_LABEL_NONE); /* NONE: an obstacle's foot */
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
#define GOLDEN_FENCES_1_F40 0x9ebd8e9c62064ab9ull
#define GOLDEN_DESERT_9_F200 0x49fd1152b48ce762ull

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

/* ---- bad input: worlds ---------------------------------------------------- */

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

TL_SUITE("sim_world", test_scenario_list, test_every_scenario_renders, test_same_seed_same_bytes,
         test_golden_digests, test_different_seeds_differ, test_world_refusals)
