/* Learning by experience: driving over a cell and bumping into one. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"
#include "tl_internal.h"

static tl_scn_buffers_t buf;
static tl_output_t out;

static void tl_frame_at(tl_frame_t *f, int32_t x, int32_t y, uint16_t heading)
{
    memset(f, 0, sizeof(*f));
    f->image.width = TL_SCN_W;
    f->image.height = TL_SCN_H;
    f->image.stride = TL_SCN_W * 3;
    f->image.data = buf.rgb;
    f->pose.x_mm = x;
    f->pose.y_mm = y;
    f->pose.heading = heading;
}

/* A state with one model in the cell at world cell (cx, cy). */
static tl_state_t *tl_state_with_model(int32_t cx, int32_t cy, uint32_t obstacles)
{
    tl_config_t cfg;
    tl_state_t *st;
    tl_frame_t f;
    uint32_t i;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_GRASS, 3);
    for (i = 0; i < 100u; i++) {
        tl_point_t *p = &buf.points[i];
        memset(p, 0, sizeof(*p));
        p->u = (uint16_t)(i % 20u);
        p->v = (uint16_t)(70u + i / 20u);
        p->x_mm = cx * TL_CELL_MM + 50;
        p->y_mm = cy * TL_CELL_MM + 50;
        p->label = i < obstacles ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND;
    }
    tl_frame_at(&f, -8000, -8000, 0);
    f.points = buf.points;
    f.n_points = 100;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(st->n_models, 1);
    return st;
}

START_TEST(test_driving_over_raises_traversability)
{
    tl_state_t *st = tl_state_with_model(10, 0, 5);   /* 5% obstacle */
    uint32_t before = st->models[0].obstacle_ratio, n_ground = st->models[0].n_ground;
    tl_frame_t f;
    tl_frame_at(&f, 10 * TL_CELL_MM + 100, 100, 0);
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_gt(out.cells_traversed, 0);
    /* every traversed cell that stands for the model adds one step: the
     * learned cell and the cells the classifier saw grass in */
    ck_assert_uint_ge(st->models[0].n_ground, n_ground + st->cfg.traverse_weight);
    ck_assert_uint_eq((st->models[0].n_ground - n_ground) % st->cfg.traverse_weight, 0);
    ck_assert_uint_lt(st->models[0].obstacle_ratio, before);
    /* standing still does not count again */
    n_ground = st->models[0].n_ground;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_uint_eq(out.cells_traversed, 0);
    ck_assert_uint_eq(st->models[0].n_ground, n_ground);
    {
        tl_cell_t c;
        ck_assert_int_eq(tl_cell_at(st, 10 * TL_CELL_MM + 100, 100, &c), 1);
        ck_assert(c.traversed);
    }
    free(st);
}
END_TEST

START_TEST(test_bump_lowers_traversability)
{
    /* the vehicle faces north (heading 90 degrees) from 1 m south of the cell
     * centre; the bumper is 650 mm ahead, the IR bumper 1000 mm ahead */
    static const uint8_t kinds[2] = {TL_BUMP_PHYSICAL, TL_BUMP_IR};
    int k;
    for (k = 0; k < 2; k++) {
        int32_t ahead = kinds[k] == TL_BUMP_IR ? 1000 : 650;
        tl_state_t *st = tl_state_with_model(0, 20, 0);
        tl_frame_t f;
        tl_bump_t b;
        uint32_t before = st->models[0].obstacle_ratio;
        tl_cell_t c;
        b.kind = kinds[k];
        b.side = TL_SIDE_CENTER;
        b.reserved[0] = b.reserved[1] = 0;
        tl_frame_at(&f, 100, 20 * TL_CELL_MM + 100 - ahead, TL_DEG(90));
        f.bumps = &b;
        f.n_bumps = 1;
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
        ck_assert_uint_eq(out.bumps_applied, 1);
        ck_assert_uint_eq(st->models[0].n_obstacle, st->cfg.bump_weight);
        ck_assert_uint_gt(st->models[0].obstacle_ratio, before);
        ck_assert_int_eq(tl_cell_at(st, 100, 20 * TL_CELL_MM + 100, &c), 1);
        ck_assert(c.bumped);
        /* the bumped cell is lethal in the planner's grid */
        {
            int32_t ix = (100 - out.origin_x_mm) / TL_CELL_MM;
            int32_t iy = (20 * TL_CELL_MM + 100 - out.origin_y_mm) / TL_CELL_MM;
            ck_assert_uint_eq(out.cost[iy * TL_MAP_SIZE + ix], TL_COST_LETHAL);
        }
        free(st);
    }
}
END_TEST

START_TEST(test_side_bumps_hit_the_corners)
{
    tl_pose_t p;
    int32_t x, y;
    memset(&p, 0, sizeof(p));
    p.heading = 0; /* east */
    tl_vehicle_to_world(&p, 650, 400, &x, &y);
    ck_assert_int_eq(x, 650);
    ck_assert_int_eq(y, 400);
    p.heading = TL_DEG(90); /* north: forward is +y, left is -x */
    tl_vehicle_to_world(&p, 650, 400, &x, &y);
    ck_assert_int_eq(x, -400);
    ck_assert_int_eq(y, 650);
    p.heading = TL_DEG(180);
    p.x_mm = -7;
    tl_vehicle_to_world(&p, 1000, 0, &x, &y);
    ck_assert_int_eq(x, -1007);
    ck_assert_int_eq(y, 0);
}
END_TEST

START_TEST(test_bad_bump_rejected_state_untouched)
{
    tl_state_t *st = tl_state_with_model(0, 20, 0);
    uint64_t d = tl_state_digest(st);
    tl_frame_t f;
    tl_bump_t b;
    memset(&b, 0, sizeof(b));
    b.side = 3;
    tl_frame_at(&f, 0, 0, 0);
    f.bumps = &b;
    f.n_bumps = 1;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_ERR_INPUT);
    b.side = 0;
    b.kind = 2;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_ERR_INPUT);
    ck_assert(tl_state_digest(st) == d);
    free(st);
}
END_TEST

TL_SUITE("experience", test_driving_over_raises_traversability, test_bump_lowers_traversability,
         test_side_bumps_hit_the_corners, test_bad_bump_rejected_state_untouched)
