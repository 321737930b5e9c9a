/*
 * Re-centring (tl_frame_t.recentre_x/y): the world frame moves by whole map
 * extents and the map follows without losing or moving a cell. Two runs of
 * the determinism scenario, one in the original frame and one that
 * re-centres at frame 10 (so every later pose and point is shifted by the
 * extents), must give the same windows, cost grid, models and cells, with
 * the grid origin shifted by exactly the extents; and an out-of-range
 * re-centre is refused before anything changes.
 */
#include <check.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"
#include "tl_internal.h"
#include "tl_scenario.h"

static tl_scn_buffers_t ba, bb;

/* Frame k, in a world frame moved by (kx, ky) extents from frame `at` on. */
static void shifted_frame(uint32_t k, tl_scn_buffers_t *b, tl_frame_t *f, uint32_t at,
                          int32_t kx, int32_t ky)
{
    uint32_t i;
    int32_t dx = kx * TL_MAP_EXTENT_MM, dy = ky * TL_MAP_EXTENT_MM;
    tl_scn_frame(k, b, f);
    if (k < at) {
        return;
    }
    f->pose.x_mm -= dx;
    f->pose.y_mm -= dy;
    for (i = 0; i < f->n_points; i++) {
        b->points[i].x_mm -= dx;
        b->points[i].y_mm -= dy;
    }
    if (k == at) {
        f->recentre_x = kx;
        f->recentre_y = ky;
    }
}

START_TEST(test_recentre_keeps_the_map)
{
    static const int32_t shifts[][2] = {{250, 0}, {-3, 7}, {1, -1}};
    tl_config_t cfg;
    tl_state_t *a, *b;
    tl_output_t *oa = malloc(sizeof *oa), *ob = malloc(sizeof *ob);
    tl_frame_t fa, fb;
    uint32_t k, s, i;
    ck_assert_ptr_nonnull(oa);
    ck_assert_ptr_nonnull(ob);
    tl_scn_config(&cfg);
    for (s = 0; s < sizeof shifts / sizeof shifts[0]; s++) {
        const int32_t kx = shifts[s][0], ky = shifts[s][1];
        a = tl_check_state(&cfg);
        b = tl_check_state(&cfg);
        for (k = 0; k < TL_SCN_FRAMES; k++) {
            shifted_frame(k, &ba, &fa, 10, 0, 0);
            shifted_frame(k, &bb, &fb, 10, kx, ky);
            ck_assert_int_eq(tl_step(a, &fa, oa), TL_OK);
            ck_assert_int_eq(tl_step(b, &fb, ob), TL_OK);
            ck_assert_uint_eq(ob->map_cleared, oa->map_cleared);
            ck_assert_uint_eq(ob->points_used, oa->points_used);
            ck_assert_uint_eq(ob->points_off_map, oa->points_off_map);
            ck_assert_uint_eq(ob->n_models, oa->n_models);
            ck_assert_uint_eq(ob->cells_traversed, oa->cells_traversed);
            ck_assert_uint_eq(ob->bumps_applied, oa->bumps_applied);
            ck_assert(memcmp(ob->windows, oa->windows,
                             sizeof(tl_window_t) * oa->win_cols * oa->win_rows) == 0);
            ck_assert(memcmp(ob->cost, oa->cost, sizeof oa->cost) == 0);
            if (k >= 10) {
                ck_assert_int_eq(ob->origin_x_mm, oa->origin_x_mm - kx * TL_MAP_EXTENT_MM);
                ck_assert_int_eq(ob->origin_y_mm, oa->origin_y_mm - ky * TL_MAP_EXTENT_MM);
            } else {
                ck_assert(tl_output_digest(ob) == tl_output_digest(oa));
                ck_assert(tl_state_digest(b) == tl_state_digest(a));
            }
        }
        /* Models, and every cell at its shifted world position. */
        ck_assert(memcmp(a->models, b->models, sizeof a->models) == 0);
        for (i = 0; i < TL_MAP_CELLS; i++) {
            int32_t x = (a->vcell_x - (int32_t)TL_MAP_SIZE / 2 + (int32_t)(i % TL_MAP_SIZE)) *
                        TL_CELL_MM, y = (a->vcell_y - (int32_t)TL_MAP_SIZE / 2 +
                                         (int32_t)(i / TL_MAP_SIZE)) * TL_CELL_MM;
            int32_t bx = x - kx * TL_MAP_EXTENT_MM, by = y - ky * TL_MAP_EXTENT_MM;
            tl_cell_t ca, cb;
            ck_assert_int_eq(tl_cell_at(a, x, y, &ca), 1);
            ck_assert_int_eq(tl_cell_at(b, bx, by, &cb), 1);
            /* the same torus slot */
            ck_assert_int_eq(tl_map_index_mm(a, x, y), tl_map_index_mm(b, bx, by));
            ck_assert(memcmp(&ca, &cb, sizeof ca) == 0);
        }
        free(a);
        free(b);
    }
    free(oa);
    free(ob);
}
END_TEST

START_TEST(test_recentre_limits)
{
    tl_config_t cfg;
    tl_state_t *st;
    tl_output_t *out = malloc(sizeof *out);
    tl_frame_t f;
    uint64_t d;
    int32_t limit = (int32_t)(2 * (int64_t)TL_POSE_LIMIT_MM / TL_MAP_EXTENT_MM);
    ck_assert_ptr_nonnull(out);
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    tl_scn_frame(0, &ba, &f);
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    d = tl_state_digest(st);
    tl_scn_frame(1, &ba, &f);
    f.recentre_x = limit + 1;
    ck_assert_int_eq(tl_step(st, &f, out), TL_ERR_INPUT);
    f.recentre_x = 0;
    f.recentre_y = -limit - 1;
    ck_assert_int_eq(tl_step(st, &f, out), TL_ERR_INPUT);
    ck_assert(tl_state_digest(st) == d);
    /* The largest re-centre is taken (the map then lies far off). */
    f.recentre_y = -limit;
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    ck_assert_uint_eq(out->map_cleared, 1);
    /* Before any frame there is no map to move. */
    free(st);
    st = tl_check_state(&cfg);
    tl_scn_frame(0, &ba, &f);
    f.recentre_x = 5;
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    ck_assert_int_eq(st->vcell_x, tl_floor_div(f.pose.x_mm, TL_CELL_MM));
    free(st);
    free(out);
}
END_TEST

TL_SUITE("recentre", test_recentre_keeps_the_map, test_recentre_limits)
