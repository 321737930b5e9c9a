/* tl_step on bad input: a defined error and an untouched state. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"

static tl_scn_buffers_t buf;
static tl_output_t out;

static tl_state_t *tl_stepped_state(tl_frame_t *f)
{
    tl_config_t cfg;
    tl_state_t *st;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    tl_scn_frame(0, &buf, f);
    ck_assert_int_eq(tl_step(st, f, &out), TL_OK);
    tl_scn_frame(1, &buf, f);
    return st;
}

START_TEST(test_bad_frames)
{
    tl_frame_t f, g;
    tl_state_t *st = tl_stepped_state(&f);
    uint64_t d = tl_state_digest(st);
    ck_assert_int_eq(tl_step(NULL, &f, &out), TL_ERR_NULL);
    ck_assert_int_eq(tl_step(st, NULL, &out), TL_ERR_NULL);
    ck_assert_int_eq(tl_step(st, &f, NULL), TL_ERR_NULL);
    g = f; g.image.data = NULL;                 ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_NULL);
    g = f; g.points = NULL;                     ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_NULL);
    g = f; g.n_bumps = 1; g.bumps = NULL;       ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_NULL);
    g = f; g.image.width = TL_MAX_IMAGE_W + 1;  ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_IMAGE_CAPACITY);
    g = f; g.image.height = TL_MAX_IMAGE_H + 1; ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_IMAGE_CAPACITY);
    g = f; g.image.width = TL_SCN_W - 1;        ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_IMAGE_SIZE);
    g = f; g.image.stride = TL_SCN_W * 3 - 1;   ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_STRIDE);
    g = f; g.pose.x_mm = 2100000000;            ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_INPUT);
    g = f; g.pose.y_mm = -2100000000;           ck_assert_int_eq(tl_step(st, &g, &out), TL_ERR_INPUT);
    ck_assert(tl_state_digest(st) == d);
    /* the good frame still steps */
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.frame, 1);
    free(st);
}
END_TEST

START_TEST(test_uninitialised_state)
{
    tl_frame_t f;
    tl_state_t *st = calloc(1, sizeof(*st));
    tl_scn_frame(0, &buf, &f);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_ERR_STATE);
    free(st);
}
END_TEST

START_TEST(test_wild_pose_clears_map)
{
    tl_frame_t f;
    tl_state_t *st = tl_stepped_state(&f);
    f.pose.x_mm = 1999999999;                   /* within the limit, far away */
    f.pose.y_mm = -1999999999;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.map_cleared, 1);
    ck_assert_uint_gt(out.points_off_map, 0); /* the points are now far off the map */
    ck_assert_uint_eq(out.points_used, 0);
    ck_assert_int_lt(out.origin_x_mm, 1999999999);
    f.pose.x_mm = 0;
    f.pose.y_mm = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.map_cleared, 1);
    free(st);
}
END_TEST

START_TEST(test_padded_stride)
{
    /* the same picture with a padded stride classifies identically */
    static uint8_t padded[TL_SCN_H * (TL_SCN_W * 3 + 64)];
    tl_frame_t f;
    tl_state_t *a = tl_stepped_state(&f), *b;
    tl_output_t *oa = malloc(sizeof(*oa));
    uint32_t y;
    b = malloc(sizeof(*b));
    memcpy(b, a, sizeof(*b));
    ck_assert_int_eq(tl_step(a, &f, oa), TL_OK);
    for (y = 0; y < TL_SCN_H; y++) {
        memcpy(padded + y * (TL_SCN_W * 3 + 64), buf.rgb + y * TL_SCN_W * 3, TL_SCN_W * 3);
    }
    f.image.data = padded;
    f.image.stride = TL_SCN_W * 3 + 64;
    ck_assert_int_eq(tl_step(b, &f, &out), TL_OK);
    ck_assert(tl_output_digest(oa) == tl_output_digest(&out));
    ck_assert(tl_state_digest(a) == tl_state_digest(b));
    free(a);
    free(b);
    free(oa);
}
END_TEST

static int tl_stages_seen[TL_STAGE_COUNT];
static void tl_count_stage(void *ctx, tl_stage_t s)
{
    (void)ctx;
    tl_stages_seen[s]++;
}

START_TEST(test_stage_hook)
{
    tl_frame_t f;
    tl_state_t *st = tl_stepped_state(&f);
    int i;
    uint64_t d = tl_state_digest(st);
    tl_set_stage_hook(st, tl_count_stage, NULL);
    ck_assert(tl_state_digest(st) == d); /* the hook is not state */
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_gt(out.win_rows, 1);
    for (i = 0; i < TL_STAGE_COUNT - 1; i++) {
        /* features and matching alternate, once per window row */
        int expect = i == TL_STAGE_FEATURES || i == TL_STAGE_MATCH ? out.win_rows : 1;
        ck_assert_int_eq(tl_stages_seen[i], expect);
    }
    free(st);
}
END_TEST

TL_SUITE("step", test_bad_frames, test_uninitialised_state, test_wild_pose_clears_map, test_padded_stride,
         test_stage_hook)
