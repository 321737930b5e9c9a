/* The scrolling map: floor cells, centre cell, forgetting and clearing. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

static tl_pose_t tl_pose(int32_t x, int32_t y)
{
    tl_pose_t p;
    memset(&p, 0, sizeof(p));
    p.x_mm = x;
    p.y_mm = y;
    return p;
}

START_TEST(test_floor_div)
{
    ck_assert_int_eq(tl_floor_div(0, 200), 0);
    ck_assert_int_eq(tl_floor_div(199, 200), 0);
    ck_assert_int_eq(tl_floor_div(200, 200), 1);
    ck_assert_int_eq(tl_floor_div(-1, 200), -1);
    ck_assert_int_eq(tl_floor_div(-200, 200), -1);
    ck_assert_int_eq(tl_floor_div(-201, 200), -2);
}
END_TEST

START_TEST(test_vehicle_in_centre_cell)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_pose_t p = tl_pose(-50, 450); /* world cell (-1, 2) */
    const int32_t half = TL_MAP_SIZE / 2;
    tl_map_scroll(st, &p);
    ck_assert_int_eq(st->vcell_x, -1);
    ck_assert_int_eq(st->vcell_y, 2);
    /* coverage: vcell - N/2 .. vcell + N/2 - 1 */
    ck_assert_int_ge(tl_map_index(st, -1 - half, 2), 0);
    ck_assert_int_lt(tl_map_index(st, -1 - half - 1, 2), 0);
    ck_assert_int_ge(tl_map_index(st, -1 + half - 1, 2), 0);
    ck_assert_int_lt(tl_map_index(st, -1 + half, 2), 0);
    ck_assert_int_lt(tl_map_index(st, -1, 2 + half), 0);
    {
        tl_cell_t c;
        ck_assert_int_eq(tl_cell_at(st, -50, 450, &c), 1);
        ck_assert_int_eq(tl_cell_at(st, -50, 450 + half * TL_CELL_MM, &c), 0);
    }
    free(st);
}
END_TEST

/* Mark every cell with its world coordinates, move, and check that cells
 * still in the map kept their content and entering ones are clear. */
static void tl_mark_all(tl_state_t *st)
{
    int32_t ix, iy, half = TL_MAP_SIZE / 2;
    for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
        for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
            int32_t wx = st->vcell_x - half + ix, wy = st->vcell_y - half + iy;
            tl_cell_acc_t *c = &st->cell_acc[tl_map_index(st, wx, wy)];
            c->contrast_sum = (uint32_t)(wx * 7919 + wy * 104729) | 1u;
        }
    }
}

static void tl_check_after_move(tl_state_t *st, int32_t ox, int32_t oy)
{
    int32_t ix, iy, half = TL_MAP_SIZE / 2;
    for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
        for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
            int32_t wx = st->vcell_x - half + ix, wy = st->vcell_y - half + iy;
            const tl_cell_acc_t *c = &st->cell_acc[tl_map_index(st, wx, wy)];
            int was_in = wx >= ox - half && wx < ox + half && wy >= oy - half && wy < oy + half;
            if (was_in) {
                ck_assert_uint_eq(c->contrast_sum, (uint32_t)(wx * 7919 + wy * 104729) | 1u);
            } else {
                ck_assert_uint_eq(c->contrast_sum, 0);
                ck_assert_uint_eq(c->model, TL_NO_MODEL);
            }
        }
    }
}

START_TEST(test_scroll_keeps_and_clears)
{
    static const int32_t moves[][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {7, -3},
                                       {-150, 20}, {199, 199}, {-60, 140}};
    tl_state_t *st = tl_check_state(NULL);
    tl_pose_t p = tl_pose(10, 10);
    size_t i;
    ck_assert_int_eq(tl_map_scroll(st, &p), 0);
    for (i = 0; i < sizeof(moves) / sizeof(moves[0]); i++) {
        int32_t ox = st->vcell_x, oy = st->vcell_y;
        tl_mark_all(st);
        p = tl_pose((ox + moves[i][0]) * TL_CELL_MM + 13, (oy + moves[i][1]) * TL_CELL_MM + 190);
        ck_assert_int_eq(tl_map_scroll(st, &p), 0);
        ck_assert_int_eq(st->vcell_x, ox + moves[i][0]);
        ck_assert_int_eq(st->vcell_y, oy + moves[i][1]);
        tl_check_after_move(st, ox, oy);
    }
    free(st);
}
END_TEST

START_TEST(test_jump_clears_everything)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_pose_t p = tl_pose(0, 0);
    uint32_t i;
    tl_map_scroll(st, &p);
    tl_mark_all(st);
    p = tl_pose(TL_MAP_SIZE * TL_CELL_MM, 0); /* exactly one map width */
    ck_assert_int_eq(tl_map_scroll(st, &p), 1);
    for (i = 0; i < TL_MAP_CELLS; i++) {
        ck_assert_uint_eq(st->cell_acc[i].contrast_sum, 0);
    }
    free(st);
}
END_TEST

START_TEST(test_negative_coordinates)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_pose_t p = tl_pose(-1, -1);
    tl_map_scroll(st, &p);
    ck_assert_int_eq(st->vcell_x, -1);
    ck_assert_int_eq(st->vcell_y, -1);
    /* -1 mm and +1 mm are different cells: no truncation toward zero. */
    ck_assert_int_ne(tl_map_index_mm(st, -1, 0), tl_map_index_mm(st, 1, 0));
    ck_assert_int_eq(tl_map_index_mm(st, -1, 0), tl_map_index_mm(st, -199, 0));
    free(st);
}
END_TEST

/* The locator (learning's per-point lookup) agrees with tl_map_index_mm
 * everywhere: inside, on every edge, far off, at the int32 extremes, and
 * with the vehicle at the pose limits. */
START_TEST(test_locator_equals_index)
{
    static const int32_t poses[][2] = {{0, 0}, {-1, -1}, {123457, -98765}, {2000000000, -2000000000},
                                       {-2000000000, 2000000000}, {199, -201}};
    static const int32_t far[] = {INT32_MIN, INT32_MIN + 1, -2000000000, -1, 0, 1, 2000000000,
                                  INT32_MAX};
    tl_state_t *st = tl_check_state(NULL);
    const int32_t extent = TL_MAP_SIZE * TL_CELL_MM;
    size_t k, a, b;
    for (k = 0; k < sizeof(poses) / sizeof(poses[0]); k++) {
        tl_pose_t p = tl_pose(poses[k][0], poses[k][1]);
        tl_map_locator_t loc;
        int32_t x0, y0, dx, dy;
        st->map_valid = 0;
        tl_map_scroll(st, &p);
        tl_map_locator(st, &loc);
        x0 = (st->vcell_x - TL_MAP_SIZE / 2) * TL_CELL_MM;
        y0 = (st->vcell_y - TL_MAP_SIZE / 2) * TL_CELL_MM;
        for (dx = -3; dx <= extent + 3; dx += (dx > 3 && dx < extent - 3) ? 97 : 1) {
            for (dy = -3; dy <= extent + 3; dy += (dy > 3 && dy < extent - 3) ? 89 : 1) {
                ck_assert_int_eq(tl_map_locate(&loc, x0 + dx, y0 + dy),
                                 tl_map_index_mm(st, x0 + dx, y0 + dy));
            }
        }
        for (a = 0; a < sizeof(far) / sizeof(far[0]); a++) {
            for (b = 0; b < sizeof(far) / sizeof(far[0]); b++) {
                ck_assert_int_eq(tl_map_locate(&loc, far[a], far[b]),
                                 tl_map_index_mm(st, far[a], far[b]));
                ck_assert_int_eq(tl_map_locate(&loc, far[a], y0 + 5),
                                 tl_map_index_mm(st, far[a], y0 + 5));
            }
        }
    }
    free(st);
}
END_TEST

TL_SUITE("map", test_floor_div, test_vehicle_in_centre_cell, test_scroll_keeps_and_clears,
         test_jump_clears_everything, test_negative_coordinates, test_locator_equals_index)
