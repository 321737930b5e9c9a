/* Learning from labelled points: qualification, merging, new models. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"
#include "tl_internal.h"

static tl_scn_buffers_t buf;

/* n points at pixels of the rectangle starting at (x0, y0), all in the
 * world cell (cx, cy), `obstacles` of them labelled OBSTACLE. */
static uint32_t tl_cell_points(tl_point_t *p, uint32_t at, uint32_t n, uint32_t obstacles,
                               uint32_t x0, uint32_t y0, int32_t cx, int32_t cy)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        tl_point_t *q = &p[at + i];
        memset(q, 0, sizeof(*q));
        q->u = (uint16_t)(x0 + i % 16u);
        q->v = (uint16_t)(y0 + i / 16u);
        q->x_mm = cx * TL_CELL_MM + 100;
        q->y_mm = cy * TL_CELL_MM + 100;
        q->label = i < obstacles ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND;
    }
    return at + n;
}

static void tl_frame_of(tl_frame_t *f, uint32_t n)
{
    memset(f, 0, sizeof(*f));
    f->image.width = TL_SCN_W;
    f->image.height = TL_SCN_H;
    f->image.stride = TL_SCN_W * 3;
    f->image.data = buf.rgb;
    f->points = buf.points;
    f->n_points = n;
    /* far from the cells used, so driving over them does not interfere */
    f->pose.x_mm = -5000;
    f->pose.y_mm = -5000;
}

static tl_state_t *tl_learn_state(void)
{
    tl_config_t cfg;
    tl_scn_config(&cfg);
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_GRASS, 1);
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 80, 0, TL_SCN_W, TL_SCN_H, TL_SCN_ORANGE, 1);
    return tl_check_state(&cfg);
}

static tl_output_t out;

START_TEST(test_enough_points_make_a_model)
{
    tl_state_t *st = tl_learn_state();
    tl_frame_t f;
    tl_cell_t c;
    uint32_t n = tl_cell_points(buf.points, 0, 72, 0, 0, 60, 3, 3);
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.points_used, 72);
    ck_assert_uint_eq(st->n_models, 0);      /* 72 < 73 */
    n = tl_cell_points(buf.points, 0, 1, 0, 0, 60, 3, 3);
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 1);      /* 73 over two frames */
    ck_assert_uint_eq(out.models_created, 1);
    ck_assert_uint_eq(st->models[0].n_points, 73);
    ck_assert_uint_eq(st->models[0].n_ground, 73);
    ck_assert_uint_eq(st->models[0].obstacle_ratio, 0);
    ck_assert_int_eq(tl_cell_at(st, 3 * TL_CELL_MM + 1, 3 * TL_CELL_MM + 1, &c), 1);
    ck_assert_uint_eq(c.model, 0);           /* the cell remembers its model */
    ck_assert_uint_eq(c.n_ground, 0);        /* and starts again */
    free(st);
}
END_TEST

START_TEST(test_purity)
{
    tl_state_t *st = tl_learn_state();
    tl_frame_t f;
    /* 69 of 73 = 94.5% < 95%: not a model; 70 of 73 = 95.9%: a model */
    uint32_t n = tl_cell_points(buf.points, 0, 73, 4, 0, 60, 3, 3);
    n = tl_cell_points(buf.points, n, 73, 3, 0, 60, 5, 5);
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 1);
    ck_assert_uint_eq(st->models[0].n_obstacle, 3);
    ck_assert_uint_eq(st->models[0].obstacle_ratio, tl_ratio_q16(70, 3));
    {
        tl_cell_t c;
        ck_assert_int_eq(tl_cell_at(st, 3 * TL_CELL_MM, 3 * TL_CELL_MM, &c), 1);
        ck_assert_uint_eq(c.n_ground, 69);
    }
    free(st);
}
END_TEST

START_TEST(test_merge_or_new)
{
    tl_state_t *st = tl_learn_state();
    tl_frame_t f;
    /* two grass cells: one model; an orange cell: a second */
    uint32_t n = tl_cell_points(buf.points, 0, 96, 0, 0, 60, 3, 3);
    n = tl_cell_points(buf.points, n, 96, 0, 16, 60, 4, 3);
    n = tl_cell_points(buf.points, n, 96, 96, 96, 60, 5, 3);
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 2);
    ck_assert_uint_eq(out.models_created, 2);
    ck_assert_uint_eq(out.models_merged, 1);
    ck_assert_uint_eq(st->models[0].n_points, 192);
    ck_assert_uint_eq(st->models[1].obstacle_ratio, TL_Q16_ONE);
    free(st);
}
END_TEST

START_TEST(test_points_rejected_not_learned)
{
    tl_state_t *st = tl_learn_state();
    tl_frame_t f;
    uint32_t n = tl_cell_points(buf.points, 0, 80, 0, 0, 60, 3, 3);
    buf.points[0].label = TL_LABEL_NONE;
    buf.points[1].label = 7;                 /* not a label */
    buf.points[2].u = TL_SCN_W;              /* off the image */
    buf.points[3].v = 60000;
    buf.points[4].x_mm = 2000000000;         /* off the map */
    buf.points[5].y_mm = -2000000000;
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.points_unlabelled, 2);
    ck_assert_uint_eq(out.points_off_image, 2);
    ck_assert_uint_eq(out.points_off_map, 2);
    ck_assert_uint_eq(out.points_used, 74);
    free(st);
}
END_TEST

/* A point's patch: 9 points standing for 4 x 4 pixels each give 3 x 3
 * samples apiece, 81 >= 73: a model, whose histograms hold the pixels of
 * the patches (the orange right of x = 80 seen from points just left of
 * it); patch 0 or 1 is the point's own pixel; samples off the image are
 * skipped; a patch wider than the window is clipped to it. */
START_TEST(test_patch_samples)
{
    tl_state_t *st = tl_learn_state();
    tl_frame_t f;
    uint32_t n = tl_cell_points(buf.points, 0, 9, 9, 78, 60, 3, 3), i;
    for (i = 0; i < n; i++) {
        buf.points[i].u = 79;
        buf.points[i].patch = 4;
    }
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.points_used, 9);
    ck_assert_uint_eq(st->n_models, 1);
    ck_assert_uint_eq(st->models[0].n_obstacle, 81);
    ck_assert_uint_eq(st->models[0].n_points, 81);
    free(st);

    /* 72 points of patch 1 (and 0): still one sample each, no model */
    st = tl_learn_state();
    n = tl_cell_points(buf.points, 0, 72, 0, 0, 60, 3, 3);
    for (i = 0; i < n; i++) {
        buf.points[i].patch = (uint8_t)(i % 2u);
    }
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 0);
    free(st);

    /* at the image corner a 3 x 3 patch keeps 4 of its 9 samples; a patch
     * of 200 is clipped to the window (3 x 3 samples within it) */
    st = tl_learn_state();
    n = tl_cell_points(buf.points, 0, 19, 0, 0, 0, 3, 3);
    for (i = 0; i < n; i++) {
        buf.points[i].u = 0;
        buf.points[i].v = 0;
        buf.points[i].patch = 3;
    }
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 1); /* 19 x 4 = 76 */
    ck_assert_uint_eq(st->models[0].n_ground, 76);
    n = tl_cell_points(buf.points, 0, 9, 0, 40, 60, 5, 5);
    for (i = 0; i < n; i++) {
        buf.points[i].patch = 200;
    }
    tl_frame_of(&f, n);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.models_merged + out.models_created, 1);
    free(st);
}
END_TEST

TL_SUITE("learn", test_enough_points_make_a_model, test_purity, test_merge_or_new,
         test_points_rejected_not_learned, test_patch_samples)
