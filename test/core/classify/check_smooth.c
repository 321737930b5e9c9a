/* Singleton removal removes singletons and nothing else. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

static tl_output_t out;

static void tl_grid(const char *rows[], uint16_t n_rows)
{
    uint16_t r, c;
    memset(&out, 0, sizeof(out));
    out.win_rows = n_rows;
    out.win_cols = (uint16_t)strlen(rows[0]);
    for (r = 0; r < n_rows; r++) {
        for (c = 0; c < out.win_cols; c++) {
            tl_window_t *w = &out.windows[r * out.win_cols + c];
            char ch = rows[r][c];
            w->cls = ch == 'G' ? TL_CLASS_GROUND : ch == 'O' ? TL_CLASS_OBSTACLE : TL_CLASS_UNKNOWN;
            w->obstacle_ratio = ch == 'G' ? 1000u : ch == 'O' ? 60000u : 0u;
        }
    }
}

static void tl_expect(const char *rows[])
{
    uint16_t r, c;
    for (r = 0; r < out.win_rows; r++) {
        for (c = 0; c < out.win_cols; c++) {
            const tl_window_t *w = &out.windows[r * out.win_cols + c];
            char ch = rows[r][c];
            uint8_t cls = ch == 'G' ? TL_CLASS_GROUND : ch == 'O' ? TL_CLASS_OBSTACLE : TL_CLASS_UNKNOWN;
            ck_assert_msg(w->cls == cls, "window (%u, %u)", r, c);
        }
    }
}

START_TEST(test_removes_singletons_only)
{
    const char *in[] = {"GGGGGG", "GOGGGG", "GGGGOO", "GGOGOO", "OGGG.G", "GGGGOG"};
    const char *want[] = {"GGGGGG", "GGGGGG", "GGGGOO", "GGGGOO", "OGGG.G", "GGGGOG"};
    /* (1,1), (3,2) and the edge window (4,0) are singletons; the 2x2 block
     * is not */
    tl_grid(in, 6);
    tl_smooth_singletons(&out);
    want[4] = "GGGG.G";
    tl_expect(want);
    ck_assert(out.windows[1 * 6 + 1].flags & TL_WIN_SMOOTHED);
    ck_assert_uint_eq(out.windows[1 * 6 + 1].obstacle_ratio, 1000u);
    ck_assert(!(out.windows[0].flags & TL_WIN_SMOOTHED));
    /* (5,4) touches an UNKNOWN window: left alone */
    ck_assert_uint_eq(out.windows[5 * 6 + 4].cls, TL_CLASS_OBSTACLE);
}
END_TEST

START_TEST(test_pairs_and_thin_grids_kept)
{
    const char *in[] = {"GGGGG", "GOOGG", "GGGGG", "GGGOG"};
    const char *want[] = {"GGGGG", "GOOGG", "GGGGG", "GGGGG"};
    const char *row[] = {"GOG"};
    tl_grid(in, 4);
    tl_smooth_singletons(&out);
    tl_expect(want); /* a pair is not a singleton; the lone O at the edge is */
    tl_grid(row, 1);
    tl_smooth_singletons(&out);
    tl_expect(row);  /* two neighbours are too few to judge */
}
END_TEST

START_TEST(test_config_switch)
{
    /* the step runs the pass only when configured; see check_step for the
     * end-to-end digest difference */
    tl_config_t c;
    tl_config_default(&c);
    ck_assert_uint_eq(c.remove_singletons, 0);
}
END_TEST

TL_SUITE("smooth", test_removes_singletons_only, test_pairs_and_thin_grids_kept, test_config_switch)
