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
    ck_assert_ptr_nonnull(tl_cell_at(st, -50, 450));
    ck_assert_ptr_null(tl_cell_at(st, -50, 450 + half * TL_CELL_MM));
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
            tl_cell_t *c = &st->cells[tl_map_index(st, wx, wy)];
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
            const tl_cell_t *c = &st->cells[tl_map_index(st, wx, wy)];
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
        ck_assert_uint_eq(st->cells[i].contrast_sum, 0);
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
    ck_assert_ptr_ne(tl_cell_at(st, -1, 0), tl_cell_at(st, 1, 0));
    ck_assert_ptr_eq(tl_cell_at(st, -1, 0), tl_cell_at(st, -199, 0));
    free(st);
}
END_TEST

TL_SUITE("map", test_floor_div, test_vehicle_in_centre_cell, test_scroll_keeps_and_clears,
         test_jump_clears_everything, test_negative_coordinates)
