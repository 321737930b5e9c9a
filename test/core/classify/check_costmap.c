/* Planner output: nav2 values, north-aligned, with its corner. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"
#include "tl_internal.h"

static tl_scn_buffers_t buf;
static tl_output_t out;

START_TEST(test_nav2_mapping)
{
    tl_config_t cfg;
    uint32_t r;
    tl_config_default(&cfg);
    ck_assert_uint_eq(tl_nav2_cost(&cfg, 0), TL_COST_FREE);
    ck_assert_uint_eq(tl_nav2_cost(&cfg, cfg.lethal_ratio_q16), TL_COST_LETHAL);
    ck_assert_uint_eq(tl_nav2_cost(&cfg, TL_Q16_ONE), TL_COST_LETHAL);
    ck_assert_uint_eq(tl_nav2_cost(&cfg, 32768), 126);
    for (r = 0; r <= TL_Q16_ONE; r += 13u) {
        uint8_t v = tl_nav2_cost(&cfg, r);
        ck_assert_uint_ne(v, 253);
        ck_assert_uint_ne(v, TL_COST_UNKNOWN);
        ck_assert(v <= TL_COST_MAX_NONLETHAL || v == TL_COST_LETHAL);
    }
    cfg.lethal_ratio_q16 = TL_Q16_ONE;
    ck_assert_uint_eq(tl_nav2_cost(&cfg, TL_Q16_ONE - 1u), TL_COST_MAX_NONLETHAL);
}
END_TEST

START_TEST(test_grid_layout_and_projection)
{
    /* after learning, a frame of grass in front of the vehicle marks cells
     * ahead of it (east, heading 0) free, and nothing behind it */
    tl_config_t cfg;
    tl_state_t *st;
    tl_frame_t f;
    uint32_t k;
    int32_t ix, iy, ahead = 0, behind = 0;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    for (k = 0; k < 8u; k++) {
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    }
    tl_scn_paint(buf.rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, TL_SCN_H, TL_SCN_GRASS, 42);
    memset(&f.pose, 0, sizeof(f.pose));
    f.pose.x_mm = 100000;    /* farther than the map: a fresh map */
    f.pose.y_mm = 1;
    f.n_points = 0;
    f.n_bumps = 0;
    ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    ck_assert_int_eq(out.origin_x_mm, (100000 / TL_CELL_MM - TL_MAP_SIZE / 2) * TL_CELL_MM);
    ck_assert_int_eq(out.origin_y_mm, (0 - TL_MAP_SIZE / 2) * TL_CELL_MM);
    for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
        for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
            uint8_t v = out.cost[iy * TL_MAP_SIZE + ix];
            int32_t x = out.origin_x_mm + ix * TL_CELL_MM + TL_CELL_MM / 2;
            if (v == TL_COST_UNKNOWN) {
                continue;
            }
            ck_assert_uint_le(v, 60); /* grass: free or nearly */
            if (x > 100000) {
                ahead++;
            } else if (x < 100000 - TL_CELL_MM) {
                behind++;
            }
        }
    }
    ck_assert_int_gt(ahead, 20);
    ck_assert_int_eq(behind, 0);
    free(st);
}
END_TEST

TL_SUITE("costmap", test_nav2_mapping, test_grid_layout_and_projection)
