/* Learning's per-point fast paths (the unrolled interior pixel, the shared
 * intensity block of a patch, the room test) agree with the per-pixel
 * reference, tl_pixel_features at each sample of the patch, for points on
 * the border and inside, of every patch size. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

#define LP_W 37u /* odd sizes, and small: many points near the border */
#define LP_H 23u
#define LP_STRIDE (LP_W * 3u + 5u)

static uint8_t lp_buf[LP_STRIDE * LP_H];
static tl_point_t lp_pts[9000];
static tl_output_t lp_out;

static tl_image_t lp_random_image(uint32_t seed, uint32_t levels)
{
    return tl_check_random_image(lp_buf, LP_W, LP_H, LP_STRIDE, seed, levels);
}

/* The reference accumulator of one cell. */
typedef struct {
    uint32_t hist[4][8];
    uint32_t contrast_sum, n_ground, n_obstacle;
    uint32_t halvings; /* not in the cell: how often the reference halved */
} lp_ref_t;

/* The samples of a point as core.h states them: the point's pixel, or the
 * n x n centres of an n x n split of its patch (edge clipped to the
 * window edge), those off the image skipped; a cell halves its counts
 * first when the point's n x n could overflow them. */
static void lp_ref_point(const tl_state_t *st, const tl_image_t *img, const tl_point_t *p,
                         lp_ref_t *r)
{
    uint32_t kk = p->patch, n, i, j, k, b, taken = 0;
    int32_t half;
    if (kk <= 1u) {
        kk = 1u;
    }
    kk = kk < st->win_edge ? kk : st->win_edge;
    n = kk < TL_PATCH_SAMPLES ? kk : TL_PATCH_SAMPLES;
    half = (int32_t)(kk / 2u);
    if (r->n_ground + r->n_obstacle + n * n > 0xFFFFu) {
        for (k = 0; k < 4u; k++) {
            for (b = 0; b < 8u; b++) {
                r->hist[k][b] >>= 1;
            }
        }
        r->contrast_sum >>= 1;
        r->n_ground >>= 1;
        r->n_obstacle >>= 1;
        r->halvings++;
    }
    for (j = 0; j < n; j++) {
        const int32_t y = (int32_t)p->v - half + (int32_t)((2u * j + 1u) * kk / (2u * n));
        for (i = 0; i < n; i++) {
            const int32_t x = (int32_t)p->u - half + (int32_t)((2u * i + 1u) * kk / (2u * n));
            tl_pixel_features_t pf;
            if (x < 0 || y < 0 || x >= (int32_t)img->width || y >= (int32_t)img->height) {
                continue;
            }
            tl_pixel_features(st, img, (uint32_t)x, (uint32_t)y, &pf);
            for (k = 0; k < 4u; k++) {
                r->hist[k][pf.bin[k]]++;
            }
            r->contrast_sum += pf.contrast;
            taken++;
        }
    }
    if (p->label == TL_LABEL_GROUND) {
        r->n_ground += taken;
    } else {
        r->n_obstacle += taken;
    }
}

static void lp_assert_cell(const tl_cell_acc_t *c, const lp_ref_t *r)
{
    uint32_t k, b;
    for (k = 0; k < 4u; k++) {
        for (b = 0; b < 8u; b++) {
            ck_assert_uint_eq(c->hist[k][b], r->hist[k][b]);
        }
    }
    ck_assert_uint_eq(c->contrast_sum, r->contrast_sum);
    ck_assert_uint_eq(c->n_ground, r->n_ground);
    ck_assert_uint_eq(c->n_obstacle, r->n_obstacle);
}

static tl_state_t *lp_state(void)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_pose_t pose;
    memset(&pose, 0, sizeof(pose));
    ck_assert_int_eq(tl_map_scroll(st, &pose), 0);
    return st;
}

static void lp_learn(tl_state_t *st, const tl_image_t *img, uint32_t n)
{
    tl_frame_t f;
    memset(&f, 0, sizeof(f));
    f.image = *img;
    f.points = lp_pts;
    f.n_points = n;
    memset(&lp_out, 0, sizeof(lp_out));
    tl_learn_points(st, &f, &lp_out);
    ck_assert_uint_eq(lp_out.points_used, n);
}

/* One point at every pixel, of every patch size (past the window edge
 * too), alone in its cell. */
START_TEST(test_every_pixel_and_patch)
{
    static const uint8_t patches[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 16, 17, 40, 255};
    tl_state_t *st = lp_state();
    const int32_t idx = tl_map_index_mm(st, 100, 100);
    uint32_t levels[3] = {2, 5, 256}, t, q, u, v;
    ck_assert_int_ge(idx, 0);
    ck_assert_uint_ge(st->win_edge, 9u);  /* blocks up to TL_BLOCK_MAX unclipped */
    ck_assert_uint_lt(st->win_edge, 40u); /* larger patches clipped */
    for (t = 0; t < 3u; t++) {
        tl_image_t img = lp_random_image(91u + t, levels[t]);
        for (q = 0; q < sizeof(patches); q++) {
            for (v = 0; v < LP_H; v++) {
                for (u = 0; u < LP_W; u++) {
                    lp_ref_t r;
                    memset(&r, 0, sizeof(r));
                    memset(&lp_pts[0], 0, sizeof(lp_pts[0]));
                    lp_pts[0].u = (uint16_t)u;
                    lp_pts[0].v = (uint16_t)v;
                    lp_pts[0].patch = patches[q];
                    lp_pts[0].label = (u + v) % 2u ? TL_LABEL_GROUND : TL_LABEL_OBSTACLE;
                    lp_pts[0].x_mm = 100;
                    lp_pts[0].y_mm = 100;
                    tl_cell_clear(st, (uint32_t)idx);
                    lp_learn(st, &img, 1);
                    lp_ref_point(st, &img, &lp_pts[0], &r);
                    lp_assert_cell(&st->cell_acc[idx], &r);
                    ck_assert_uint_eq(st->n_touched, 1);
                    ck_assert_uint_eq(st->touched_list[0], (uint32_t)idx);
                }
            }
        }
    }
    free(st);
}
END_TEST

/* Many points of mixed patches into a few cells, over frames: the sums
 * and the halving when a cell's counts would overflow match the
 * reference point by point in order; the touched list is in order of
 * first point. */
START_TEST(test_many_points_halving)
{
    tl_state_t *st = lp_state();
    tl_image_t img = lp_random_image(5u, 256u);
    static lp_ref_t ref[4];
    uint32_t frame, i, seed = 7u, cell;
    int32_t idx[4];
    memset(ref, 0, sizeof(ref));
    for (cell = 0; cell < 4u; cell++) {
        idx[cell] = tl_map_index_mm(st, (int32_t)cell * TL_CELL_MM + 50, -300);
        ck_assert_int_ge(idx[cell], 0);
    }
    for (frame = 0; frame < 6u; frame++) {
        const uint32_t n = sizeof(lp_pts) / sizeof(lp_pts[0]);
        memset(lp_pts, 0, sizeof(lp_pts));
        for (i = 0; i < n; i++) {
            seed = seed * 1103515245u + 12345u;
            lp_pts[i].u = (uint16_t)((seed >> 8) % LP_W);
            lp_pts[i].v = (uint16_t)((seed >> 16) % LP_H);
            lp_pts[i].patch = (uint8_t)((seed >> 24) % 12u);
            lp_pts[i].label = (seed >> 5) & 1u ? TL_LABEL_GROUND : TL_LABEL_OBSTACLE;
            /* most points in cell 0, so that it halves within a frame */
            cell = (seed >> 28) < 10u ? 0u : ((seed >> 28) & 3u);
            cell = (frame + cell) % 4u == 3u && i < 100u ? (cell + 1u) % 4u : cell;
            lp_pts[i].x_mm = (int32_t)cell * TL_CELL_MM + (int32_t)(seed % (uint32_t)TL_CELL_MM);
            lp_pts[i].y_mm = -300;
            lp_ref_point(st, &img, &lp_pts[i], &ref[cell]);
        }
        st->frame = frame;
        lp_learn(st, &img, n);
        for (cell = 0; cell < 4u; cell++) {
            lp_assert_cell(&st->cell_acc[idx[cell]], &ref[cell]);
        }
        ck_assert_uint_le(st->n_touched, 4u);
        for (i = 0; i < st->n_touched; i++) {
            uint32_t first = 0;
            while (tl_map_index_mm(st, lp_pts[first].x_mm, lp_pts[first].y_mm) !=
                   (int32_t)st->touched_list[i]) {
                first++;
            }
            if (i > 0u) {
                uint32_t before = 0;
                while (tl_map_index_mm(st, lp_pts[before].x_mm, lp_pts[before].y_mm) !=
                       (int32_t)st->touched_list[i - 1u]) {
                    before++;
                }
                ck_assert_uint_lt(before, first);
            }
        }
    }
    /* cell 0 took more than 65,535 samples: it halved, within a frame */
    ck_assert_uint_ge(ref[0].halvings, 2u);
    free(st);
}
END_TEST

TL_SUITE("learn_points", test_every_pixel_and_patch, test_many_points_halving)
