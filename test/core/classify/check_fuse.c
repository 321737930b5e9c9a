/* Evidence fused over frames (src/classify/tl_fuse.c): a cell seen as
 * obstacle in several frames stays obstacle (and lethal) through one ground
 * frame, its confidence rises with frames that agree and falls when they
 * disagree, a frame's worst window wins within the frame, and the output's
 * confidence layer is every cell's. */
#include <string.h>
#include "tl_check.h"
#include "tl_scenario.h"
#include "tl_internal.h"

static tl_cell_map_t fu_cell(void)
{
    tl_cell_map_t c;
    memset(&c, 0, sizeof(c));
    c.seen_model = TL_NO_MODEL;
    return c;
}

START_TEST(test_obstacle_survives_one_ground_frame)
{
    tl_config_t cfg;
    tl_cell_map_t c = fu_cell();
    uint32_t k;
    uint8_t last = 0;
    tl_config_default(&cfg);
    ck_assert_uint_eq(tl_cell_confidence(&c), 0);
    ck_assert_uint_eq(tl_cell_cost(&cfg, &c), TL_COST_UNKNOWN);
    /* three frames of obstacle: lethal, confidence 25, 50, 75 */
    for (k = 1; k <= 3u; k++) {
        tl_cell_observe(&c, k, TL_Q16_ONE);
        ck_assert_uint_eq(tl_cell_fused_ratio(&c), TL_Q16_ONE);
        ck_assert_uint_eq(tl_cell_cost(&cfg, &c), TL_COST_LETHAL);
        ck_assert_uint_gt(tl_cell_confidence(&c), last);
        last = tl_cell_confidence(&c);
        ck_assert_uint_eq(last, 25u * k);
    }
    /* one ground frame: still an obstacle, still lethal, less sure */
    tl_cell_observe(&c, 4, 0);
    ck_assert_uint_ge(tl_cell_fused_ratio(&c), cfg.obstacle_ratio_q16);
    ck_assert_uint_eq(tl_cell_cost(&cfg, &c), TL_COST_LETHAL);
    ck_assert_uint_lt(tl_cell_confidence(&c), last);
    /* ground frames that go on agreeing win it back */
    for (k = 5; k <= 12u; k++) {
        tl_cell_observe(&c, k, 0);
    }
    ck_assert_uint_lt(tl_cell_fused_ratio(&c), TL_Q16_ONE / 10u);
    ck_assert_uint_lt(tl_cell_cost(&cfg, &c), 26u);
    ck_assert_uint_ge(tl_cell_confidence(&c), 80u);
}
END_TEST

START_TEST(test_confidence_rises_with_agreeing_frames)
{
    tl_cell_map_t c = fu_cell(), d = fu_cell();
    uint32_t k;
    uint8_t prev = 0;
    /* ground from a model with ratio 0.1: confidence grows to 80 */
    for (k = 1; k <= 6u; k++) {
        tl_cell_observe(&c, k, TL_Q16_ONE / 10u);
        ck_assert_uint_ge(tl_cell_confidence(&c), prev);
        prev = tl_cell_confidence(&c);
    }
    ck_assert_uint_ge(prev, 79u);
    ck_assert_uint_le(prev, 80u);
    /* alternating frames disagree: the fused ratio stays near 0.5 and the
     * confidence low, however many frames */
    for (k = 1; k <= 9u; k++) {
        tl_cell_observe(&d, k, (k & 1u) ? TL_Q16_ONE : 0u);
    }
    ck_assert_uint_lt(tl_cell_confidence(&d), 40u);
}
END_TEST

START_TEST(test_worst_window_of_a_frame_wins)
{
    tl_cell_map_t c = fu_cell();
    tl_cell_observe(&c, 1, 0);
    tl_cell_observe(&c, 2, 1000);
    tl_cell_observe(&c, 2, 40000);
    tl_cell_observe(&c, 2, 2000); /* lower: ignored */
    ck_assert_uint_eq(c.flags & TL_CELL_RATIO_MASK, 40000);
    /* frame 1 counts once: (0 * 1 + 40000) / 2 */
    ck_assert_uint_eq(tl_cell_fused_ratio(&c), 20000);
    ck_assert_uint_eq((c.flags & TL_CELL_FRAMES_MASK) >> TL_CELL_FRAMES_SHIFT, 1);
}
END_TEST

/* The scenario's frames: the output's confidence layer is each cell's, 0
 * where the cost is unknown, and some cells get past one frame's worth. */
START_TEST(test_outputs_carry_the_confidence)
{
    static tl_scn_buffers_t buf;
    static tl_output_t out;
    tl_config_t cfg;
    tl_state_t *st;
    tl_frame_t f;
    uint32_t k, i, sure = 0, known = 0;
    tl_scn_config(&cfg);
    st = tl_check_state(&cfg);
    for (k = 0; k < 12u; k++) {
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
    }
    for (i = 0; i < TL_MAP_CELLS; i++) {
        const int32_t x = out.origin_x_mm + (int32_t)(i % TL_MAP_SIZE) * TL_CELL_MM + TL_CELL_MM / 2;
        const int32_t y = out.origin_y_mm + (int32_t)(i / TL_MAP_SIZE) * TL_CELL_MM + TL_CELL_MM / 2;
        tl_cell_t cell;
        ck_assert_int_eq(tl_cell_at(st, x, y, &cell), 1);
        ck_assert_uint_eq(out.confidence[i], cell.confidence);
        ck_assert_uint_le(out.confidence[i], 100);
        if (out.cost[i] == TL_COST_UNKNOWN) {
            ck_assert_uint_eq(out.confidence[i], 0);
        } else {
            known++;
            sure += out.confidence[i] > 25u;
            if (!cell.bumped) {
                ck_assert_uint_eq(out.cost[i], tl_nav2_cost(&cfg, cell.fused_ratio));
            }
        }
    }
    ck_assert_uint_gt(known, 0);
    ck_assert_uint_gt(sure, 0);
    free(st);
}
END_TEST

TL_SUITE("fuse", test_obstacle_survives_one_ground_frame, test_confidence_rises_with_agreeing_frames,
         test_worst_window_of_a_frame_wins, test_outputs_carry_the_confidence)
