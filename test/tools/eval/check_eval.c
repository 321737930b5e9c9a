/*
 * The evaluation: statistics against hand-computed values, a crafted
 * classified frame with known confusion counts, boundary distances, the
 * results file round trip and merge, the per-point file and the report.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tl_check.h"
#include "tl_scenario.h"
#include "travlearn/log.h"

#include "commands.h"
#include "eval/eval.h"
#include "common/gt_csv.h"
#include "sim/sim_world.h"

/* ------------------------------------------------------------------------ */
/* Helpers                                                                  */
/* ------------------------------------------------------------------------ */

static tl_output_t *new_output(void)
{
    tl_output_t *o = calloc(1, sizeof *o);
    ck_assert_ptr_nonnull(o);
    return o;
}

/* A classified grid from strings of G / O / . (unknown), one per row. */
static void set_grid(tl_output_t *o, uint16_t window, uint16_t top, const char *rows[],
                     uint16_t n_rows)
{
    uint16_t r, c;
    o->window = window;
    o->win_top = top;
    o->win_rows = n_rows;
    o->win_cols = (uint16_t)strlen(rows[0]);
    for (r = 0; r < n_rows; r++)
        for (c = 0; c < o->win_cols; c++) {
            tl_window_t *w = &o->windows[r * o->win_cols + c];
            char ch = rows[r][c];
            w->cls = ch == 'G' ? TL_CLASS_GROUND : ch == 'O' ? TL_CLASS_OBSTACLE : TL_CLASS_UNKNOWN;
            w->model = ch == '.' ? TL_NO_MODEL : (uint16_t)(r * 10 + c);
            w->distance = (uint32_t)(r * 1000 + c);
        }
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    long n;
    char *buf;
    ck_assert_ptr_nonnull(fp);
    ck_assert_int_eq(fseek(fp, 0, SEEK_END), 0);
    n = ftell(fp);
    ck_assert_int_ge(n, 0);
    rewind(fp);
    buf = malloc((size_t)n + 1);
    ck_assert_ptr_nonnull(buf);
    ck_assert_uint_eq(fread(buf, 1, (size_t)n, fp), (size_t)n);
    buf[n] = '\0';
    fclose(fp);
    return buf;
}

static void tmp_path(char *buf, size_t len, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(buf, len, "%s/tl_check_eval_%ld_%s", dir && *dir ? dir : "/tmp", (long)getpid(),
             name);
}

/* The crafted frame: a 64 x 40 image, 16-pixel windows from row 8 down.
 *     row 0 (y  8..23): G G O .
 *     row 1 (y 24..39): G O O G           */
static const char *crafted_rows[] = {"GGO.", "GOOG"};

typedef struct {
    uint32_t x, y;
    char person;
    tl_outcome_t want;
} crafted_point_t;

static const crafted_point_t crafted[] = {
    {5, 10, 'G', TL_OUTCOME_CORRECT},
    {20, 12, 'G', TL_OUTCOME_CORRECT},
    {40, 12, 'G', TL_OUTCOME_OBSTACLE_FOR_GROUND},
    {50, 12, 'O', TL_OUTCOME_NOT_CLASSIFIED},  /* an UNKNOWN window */
    {5, 30, 'O', TL_OUTCOME_GROUND_FOR_OBSTACLE},
    {20, 30, 'O', TL_OUTCOME_CORRECT},
    {40, 30, 'O', TL_OUTCOME_CORRECT},
    {60, 30, 'U', TL_OUTCOME_UNUSABLE},
    {10, 3, 'G', TL_OUTCOME_NOT_CLASSIFIED},   /* above the grid */
    {63, 39, 'G', TL_OUTCOME_CORRECT},         /* the last pixel of the grid */
    {66, 30, 'O', TL_OUTCOME_NOT_CLASSIFIED},  /* right of the grid */
};
#define N_CRAFTED (sizeof crafted / sizeof crafted[0])

/* Score the crafted points into a new log of run (frame 0). */
static tl_eval_log_t *crafted_log(tl_eval_run_t *run, const char *name)
{
    tl_output_t *o = new_output();
    tl_eval_log_t *lg = tl_eval_run_add_log(run, 3);
    size_t i;
    ck_assert_ptr_nonnull(lg);
    snprintf(lg->log_path, sizeof lg->log_path, "%s", name);
    snprintf(lg->gt_path, sizeof lg->gt_path, "%s.csv", name);
    lg->window = 16;
    lg->gt_rows = N_CRAFTED;
    lg->gt_frames = 1;
    set_grid(o, 16, 8, crafted_rows, 2);
    for (i = 0; i < N_CRAFTED; i++) {
        tl_eval_point_t p;
        memset(&p, 0, sizeof p);
        p.log = run->n_logs - 1;
        p.frame = 1;
        p.x = crafted[i].x;
        p.y = crafted[i].y;
        p.person = (uint8_t)tl_eval_class_from_letter(crafted[i].person);
        snprintf(p.labeler, sizeof p.labeler, "alice");
        tl_eval_point_classify(&p, o, NULL);
        ck_assert_msg(p.outcome == crafted[i].want, "point %zu: outcome %d, want %d", i,
                      p.outcome, crafted[i].want);
        tl_eval_log_add_point(lg, &p);
        ck_assert_int_eq(tl_eval_run_add_point(run, &p), 0);
    }
    lg->series_models[0] = 0;
    lg->series_models[1] = 3;
    lg->series_models[2] = 4;
    free(o);
    return lg;
}

/* ------------------------------------------------------------------------ */
/* Statistics                                                               */
/* ------------------------------------------------------------------------ */

START_TEST(test_wilson)
{
    double lo, hi;
    /* 8 of 10, by hand with z = 1.96: z^2/n = 0.38416, centre =
     * (0.8 + 0.19208) / 1.38416 = 0.716738, half width = 1.96 / 1.38416 *
     * sqrt(0.016 + 0.009604) = 0.226580. */
    ck_assert_int_eq(tl_wilson95(8, 10, &lo, &hi), 0);
    ck_assert_double_eq_tol(lo, 0.490158, 1e-5);
    ck_assert_double_eq_tol(hi, 0.943318, 1e-5);
    /* k = 0 and k = n have closed forms: [0, z^2 / (n + z^2)] and
     * [n / (n + z^2), 1]. */
    ck_assert_int_eq(tl_wilson95(0, 10, &lo, &hi), 0);
    ck_assert_double_eq(lo, 0.0);
    ck_assert_double_eq_tol(hi, 3.8416 / 13.8416, 1e-12);
    ck_assert_int_eq(tl_wilson95(10, 10, &lo, &hi), 0);
    ck_assert_double_eq_tol(lo, 10.0 / 13.8416, 1e-12);
    ck_assert_double_eq(hi, 1.0);
    /* 1 of 2: centre 0.5, half width 0.98/1.9208 * sqrt(0.125 + 0.4802) /
     * ... computed: z/(1+z^2/n) * sqrt(p(1-p)/n + z^2/(4n^2)) */
    ck_assert_int_eq(tl_wilson95(1, 2, &lo, &hi), 0);
    ck_assert_double_eq_tol(lo, 0.5 - 1.96 / 2.9208 * sqrt(0.125 + 3.8416 / 16.0), 1e-12);
    ck_assert_double_eq_tol(hi, 0.5 + 1.96 / 2.9208 * sqrt(0.125 + 3.8416 / 16.0), 1e-12);
    /* symmetric about p = 0.5 */
    ck_assert_double_eq_tol(lo + hi, 1.0, 1e-12);
    /* nothing known */
    ck_assert_int_eq(tl_wilson95(0, 0, &lo, &hi), -1);
    ck_assert_double_eq(lo, 0.0);
    ck_assert_double_eq(hi, 1.0);
    ck_assert_int_eq(tl_wilson95(3, 2, &lo, &hi), -1);
}
END_TEST

START_TEST(test_kappa)
{
    /* The textbook 2 x 2 case: 50 items, 20 + 15 agreements; po = 0.7;
     * A says yes 25/50, B 30/50: pe = 0.5 * 0.6 + 0.5 * 0.4 = 0.5; kappa = 0.4. */
    const uint64_t two[4] = {20, 5, 10, 15};
    /* 3 x 3: n = 20, po = 15/20; rows 6 9 5, columns 7 8 5: pe = (42 + 72
     * + 25) / 400 = 0.3475; kappa = 0.4025 / 0.6525. */
    const uint64_t three[9] = {5, 1, 0, 2, 6, 1, 0, 1, 4};
    const uint64_t perfect[9] = {10, 0, 0, 0, 10, 0, 0, 0, 10};
    const uint64_t one_class[9] = {0, 0, 0, 0, 12, 0, 0, 0, 0};
    const uint64_t none[9] = {0};
    /* agreement exactly at chance: A always G; B half G half O */
    const uint64_t chance[9] = {0, 0, 0, 0, 5, 5, 0, 0, 0};
    double k, po;
    ck_assert_int_eq(tl_cohen_kappa(two, 2, &k, &po), 0);
    ck_assert_double_eq_tol(po, 0.7, 1e-12);
    ck_assert_double_eq_tol(k, 0.4, 1e-12);
    ck_assert_int_eq(tl_cohen_kappa(three, 3, &k, &po), 0);
    ck_assert_double_eq_tol(po, 0.75, 1e-12);
    ck_assert_double_eq_tol(k, 0.4025 / 0.6525, 1e-12);
    ck_assert_int_eq(tl_cohen_kappa(perfect, 3, &k, &po), 0);
    ck_assert_double_eq_tol(k, 1.0, 1e-12);
    ck_assert_int_eq(tl_cohen_kappa(chance, 3, &k, &po), 0);
    ck_assert_double_eq_tol(po, 0.5, 1e-12);
    ck_assert_double_eq_tol(k, 0.0, 1e-12);
    /* undefined: both raters used a single category; no items */
    ck_assert_int_eq(tl_cohen_kappa(one_class, 3, &k, &po), -1);
    ck_assert_double_eq_tol(po, 1.0, 1e-12);
    ck_assert_int_eq(tl_cohen_kappa(none, 3, &k, &po), -1);
}
END_TEST

START_TEST(test_crafted_confusion)
{
    tl_eval_run_t run;
    tl_eval_summary_t s;
    tl_eval_log_t *lg;
    tl_eval_run_init(&run);
    lg = crafted_log(&run, "crafted.mcap");
    tl_eval_summarize(&lg->counts, &s);
    ck_assert_uint_eq(s.gt_points, 11);
    ck_assert_uint_eq(s.unusable, 1);
    ck_assert_uint_eq(s.usable, 10);
    ck_assert_uint_eq(s.correct, 5);
    ck_assert_uint_eq(s.incorrect, 5);
    ck_assert_uint_eq(s.not_classified, 3);
    ck_assert_uint_eq(s.outside, 2);
    ck_assert_uint_eq(s.obstacle_for_ground, 1);
    ck_assert_uint_eq(s.ground_for_obstacle, 1);
    ck_assert_double_eq_tol(s.pct_correct, 50.0, 1e-12);
    /* Wilson for 5/10: centre 0.5, half 1.96/1.38416 * sqrt(0.025 + 0.009604) */
    ck_assert_double_eq_tol(s.ci_lo, 100.0 * (0.5 - 1.96 / 1.38416 * sqrt(0.025 + 0.009604)),
                            1e-9);
    /* the confusion matrix itself: person G row, person O row */
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_GROUND][TL_CLASS_GROUND], 3);
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_GROUND][TL_CLASS_OBSTACLE], 1);
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_GROUND][TL_CLASS_UNKNOWN], 1);
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_OBSTACLE][TL_CLASS_OBSTACLE], 2);
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_OBSTACLE][TL_CLASS_GROUND], 1);
    ck_assert_uint_eq(lg->counts.m[TL_CLASS_OBSTACLE][TL_CLASS_UNKNOWN], 2);
    /* series: frame 1 had 10 usable, 5 correct */
    ck_assert_uint_eq(lg->series_usable[1], 10);
    ck_assert_uint_eq(lg->series_correct[1], 5);
    ck_assert_uint_eq(lg->series_usable[0], 0);
    /* model and distance come from the window */
    ck_assert_uint_eq(run.points[5].model, 11);      /* (20, 30): row 1, column 1 */
    ck_assert_uint_eq(run.points[5].distance, 1001);
    ck_assert_uint_eq(run.points[3].model, TL_NO_MODEL);
    ck_assert_uint_eq(run.points[8].in_grid, 0);
    tl_eval_run_free(&run);
}
END_TEST

START_TEST(test_window_lookup)
{
    tl_output_t *o = new_output();
    set_grid(o, 16, 8, crafted_rows, 2);
    ck_assert_int_eq(tl_eval_window_index(o, 0, 8), 0);
    ck_assert_int_eq(tl_eval_window_index(o, 15, 23), 0);
    ck_assert_int_eq(tl_eval_window_index(o, 16, 23), 1);
    ck_assert_int_eq(tl_eval_window_index(o, 0, 24), 4);
    ck_assert_int_eq(tl_eval_window_index(o, 63, 39), 7);
    ck_assert_int_eq(tl_eval_window_index(o, 64, 39), -1);
    ck_assert_int_eq(tl_eval_window_index(o, 0, 40), -1);
    ck_assert_int_eq(tl_eval_window_index(o, 0, 7), -1);
    ck_assert_int_eq(tl_eval_window_index(o, UINT32_MAX, UINT32_MAX), -1);
    o->window = 0;  /* never classified */
    ck_assert_int_eq(tl_eval_window_index(o, 0, 8), -1);
    free(o);
}
END_TEST

START_TEST(test_boundary_distance)
{
    tl_output_t *o = new_output();
    const char *all_ground[] = {"GGG", "G.G"};
    tl_eval_boundary_t b;
    double d;
    set_grid(o, 16, 8, crafted_rows, 2);
    /* (2, 10), centre (2.5, 10.5): nearest G/O edges are x = 16 for y in
     * [24, 40] and y = 24 for x in [16, 32], both 13.5 px away in x and y. */
    ck_assert_int_eq(tl_eval_boundary_distance(o, 2, 10, &d), TL_BD_OK);
    ck_assert_double_eq_tol(d, 13.5 * sqrt(2.0), 1e-9);
    /* (31, 10): half a pixel left of the G|O edge at x = 32 */
    ck_assert_int_eq(tl_eval_boundary_distance(o, 31, 10, &d), TL_BD_OK);
    ck_assert_double_eq_tol(d, 0.5, 1e-12);
    /* (40, 12) inside the O window (2, 0): the edge x = 32 is 8.5 away; the
     * UNKNOWN window (3, 0) makes no boundary. */
    ck_assert_int_eq(tl_eval_boundary_distance(o, 40, 12, &d), TL_BD_OK);
    ck_assert_double_eq_tol(d, 8.5, 1e-12);
    /* (60, 12) in the UNKNOWN window: nearest is the O|G edge x = 48, y in
     * [24, 40]: dx = 12.5, dy = 11.5 */
    ck_assert_int_eq(tl_eval_boundary_distance(o, 60, 12, &d), TL_BD_OK);
    ck_assert_double_eq_tol(d, sqrt(12.5 * 12.5 + 11.5 * 11.5), 1e-9);
    ck_assert_int_eq(tl_eval_boundary_distance(o, 10, 3, &d), TL_BD_OUTSIDE);
    set_grid(o, 16, 8, all_ground, 2);
    ck_assert_int_eq(tl_eval_boundary_distance(o, 10, 10, &d), TL_BD_NONE);

    /* the boundary/interior split: nearer than one window edge */
    memset(&b, 0, sizeof b);
    tl_eval_boundary_add(&b, TL_OUTCOME_OBSTACLE_FOR_GROUND, TL_BD_OK, 0.5, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_GROUND_FOR_OBSTACLE, TL_BD_OK, 15.9, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_NOT_CLASSIFIED, TL_BD_OK, 16.0, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_NOT_CLASSIFIED, TL_BD_NONE, 0.0, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_NOT_CLASSIFIED, TL_BD_OUTSIDE, 0.0, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_CORRECT, TL_BD_OK, 3.0, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_CORRECT, TL_BD_OK, 40.0, 16);
    tl_eval_boundary_add(&b, TL_OUTCOME_UNUSABLE, TL_BD_OK, 1.0, 16);
    ck_assert_uint_eq(b.err_boundary, 2);
    ck_assert_uint_eq(b.err_interior, 2);
    ck_assert_uint_eq(b.err_outside, 1);
    ck_assert_uint_eq(b.all_boundary, 3);
    ck_assert_uint_eq(b.all_interior, 3);
    ck_assert_uint_eq(b.all_outside, 1);
    ck_assert_uint_eq(b.err_hist[0], 1);   /* 0.5 */
    ck_assert_uint_eq(b.err_hist[2], 1);   /* 15.9 */
    ck_assert_uint_eq(b.err_hist[3], 1);   /* 16.0 */
    ck_assert_uint_eq(b.err_hist[6], 1);   /* no boundary */
    ck_assert_uint_eq(b.err_hist[7], 1);   /* outside */
    free(o);
}
END_TEST

START_TEST(test_range_label)
{
    tl_point_t pts[5];
    tl_frame_t f;
    uint32_t d2;
    memset(pts, 0, sizeof pts);
    memset(&f, 0, sizeof f);
    f.image.width = 64;
    f.image.height = 40;
    pts[0].u = 10; pts[0].v = 10; pts[0].label = TL_LABEL_GROUND;
    pts[1].u = 12; pts[1].v = 10; pts[1].label = TL_LABEL_OBSTACLE;
    pts[2].u = 11; pts[2].v = 11; pts[2].label = TL_LABEL_NONE;
    pts[3].u = 70; pts[3].v = 10; pts[3].label = TL_LABEL_OBSTACLE;   /* off the image */
    pts[4].u = 5; pts[4].v = 30; pts[4].label = 7;                   /* not a label */
    f.points = pts;
    f.n_points = 5;
    /* a tie at distance 1 goes to the lower index */
    ck_assert_uint_eq(tl_eval_range_label(&f, 11, 10, 2, &d2), TL_LABEL_GROUND);
    ck_assert_uint_eq(d2, 1);
    ck_assert_uint_eq(tl_eval_range_label(&f, 13, 10, 2, &d2), TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(tl_eval_range_label(&f, 10, 10, 0, &d2), TL_LABEL_GROUND);
    ck_assert_uint_eq(d2, 0);
    /* (11, 12): both labelled points are sqrt(5) away, beyond 2 px; the
     * unlabelled one is nearer but does not count */
    ck_assert_uint_eq(tl_eval_range_label(&f, 11, 12, 2, &d2), TL_LABEL_NONE);
    ck_assert_uint_eq(tl_eval_range_label(&f, 69, 10, 2, &d2), TL_LABEL_NONE);
    ck_assert_uint_eq(tl_eval_range_label(&f, 5, 30, 2, &d2), TL_LABEL_NONE);
    ck_assert_uint_eq(tl_eval_range_label(NULL, 5, 30, 2, &d2), TL_LABEL_NONE);
}
END_TEST

START_TEST(test_labeler_pairs)
{
    tl_eval_run_t run;
    tl_eval_total_t t;
    tl_eval_log_t *lg;
    double k, po;
    int i;
    tl_eval_run_init(&run);
    lg = tl_eval_run_add_log(&run, 1);
    ck_assert_ptr_nonnull(lg);
    /* the 2 x 2 textbook case over G/O, given in both name orders */
    for (i = 0; i < 20; i++)
        tl_eval_log_add_pair(lg, "ann", TL_CLASS_GROUND, "bob", TL_CLASS_GROUND);
    for (i = 0; i < 5; i++)
        tl_eval_log_add_pair(lg, "bob", TL_CLASS_OBSTACLE, "ann", TL_CLASS_GROUND);
    for (i = 0; i < 10; i++)
        tl_eval_log_add_pair(lg, "ann", TL_CLASS_OBSTACLE, "bob", TL_CLASS_GROUND);
    for (i = 0; i < 15; i++)
        tl_eval_log_add_pair(lg, "bob", TL_CLASS_OBSTACLE, "ann", TL_CLASS_OBSTACLE);
    ck_assert_uint_eq(lg->n_pairs, 1);
    ck_assert_str_eq(lg->pairs[0].a, "ann");
    ck_assert_uint_eq(lg->pairs[0].m[TL_CLASS_GROUND][TL_CLASS_OBSTACLE], 5);
    ck_assert_uint_eq(lg->pairs[0].m[TL_CLASS_OBSTACLE][TL_CLASS_GROUND], 10);
    ck_assert_int_eq(tl_cohen_kappa(&lg->pairs[0].m[0][0], 3, &k, &po), 0);
    ck_assert_double_eq_tol(k, 0.4, 1e-12);
    /* a second log with the names the other way round sums into one pair */
    lg = tl_eval_run_add_log(&run, 1);
    ck_assert_ptr_nonnull(lg);
    tl_eval_log_add_pair(lg, "bob", TL_CLASS_UNKNOWN, "ann", TL_CLASS_GROUND);
    tl_eval_total(&run, &t);
    ck_assert_uint_eq(t.n_pairs, 1);
    ck_assert_uint_eq(t.pairs[0].m[TL_CLASS_GROUND][TL_CLASS_UNKNOWN], 1);
    ck_assert_uint_eq(t.pairs[0].m[TL_CLASS_GROUND][TL_CLASS_GROUND], 20);
    tl_eval_run_free(&run);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Results files, points, tables, report                                   */
/* ------------------------------------------------------------------------ */

static void fill_extras(tl_eval_log_t *lg)
{
    unsigned i;
    tl_eval_log_add_pair(lg, "alice", TL_CLASS_GROUND, "bob \"b\"", TL_CLASS_OBSTACLE);
    lg->n_variants = 2;
    snprintf(lg->variants[0].name, TL_EVAL_NAME_LEN, "as configured");
    lg->variants[0].counts = lg->counts;
    snprintf(lg->variants[1].name, TL_EVAL_NAME_LEN, "colour off (w_color=0)");
    lg->variants[1].counts.m[1][1] = 2;
    lg->variants[1].counts.m[2][1] = 7;
    lg->variants[1].counts.outside = 1;
    for (i = 0; i < 3; i++)
        lg->stereo[1][i] += i + 1;
}

START_TEST(test_json_merge)
{
    tl_eval_run_t a, b, m;
    tl_eval_total_t ta, tb, tm;
    char pa[256], pb[256], bad[256], msg[512];
    FILE *fp;
    uint32_t i;
    tmp_path(pa, sizeof pa, "a.json");
    tmp_path(pb, sizeof pb, "b.json");
    tmp_path(bad, sizeof bad, "bad.json");

    tl_eval_run_init(&a);
    fill_extras(crafted_log(&a, "dir/one.mcap"));
    tl_eval_run_init(&b);
    crafted_log(&b, "two.mcap");
    fill_extras(crafted_log(&b, "three.mcap"));
    ck_assert_int_eq(tl_eval_write_json(pa, &a, msg, sizeof msg), 0);
    ck_assert_int_eq(tl_eval_write_json(pb, &b, msg, sizeof msg), 0);

    tl_eval_run_init(&m);
    ck_assert_msg(tl_eval_read_json(pa, &m, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_msg(tl_eval_read_json(pb, &m, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(m.n_logs, 3);
    ck_assert(m.merged);
    ck_assert(m.ablation);
    ck_assert_str_eq(m.logs[0].log_path, "dir/one.mcap");
    ck_assert_str_eq(m.logs[2].gt_path, "three.mcap.csv");
    ck_assert_str_eq(m.logs[0].pairs[0].b, "bob \"b\"");
    for (i = 0; i < 3; i++)
        ck_assert_uint_eq(m.logs[1].series_models[i], i == 0 ? 0 : i + 2);
    ck_assert_uint_eq(m.logs[1].series_usable[1], 10);

    /* the merge equals the sum of the parts, field by field */
    tl_eval_total(&a, &ta);
    tl_eval_total(&b, &tb);
    tl_eval_total(&m, &tm);
    ck_assert_uint_eq(tm.logs, 3);
    ck_assert_uint_eq(tm.frames, ta.frames + tb.frames);
    ck_assert_uint_eq(tm.gt_rows, ta.gt_rows + tb.gt_rows);
    tl_eval_counts_sum(&ta.counts, &tb.counts);
    ck_assert_mem_eq(&tm.counts, &ta.counts, sizeof tm.counts);
    tl_eval_boundary_sum(&ta.boundary, &tb.boundary);
    ck_assert_mem_eq(&tm.boundary, &ta.boundary, sizeof tm.boundary);
    ck_assert_uint_eq(tm.stereo[1][2], ta.stereo[1][2] + tb.stereo[1][2]);
    ck_assert_uint_eq(tm.n_variants, 2);
    ck_assert_uint_eq(tm.variants[1].counts.m[2][1], 14);
    ck_assert_uint_eq(tm.n_pairs, 1);
    ck_assert_uint_eq(tm.pairs[0].m[1][2], 2);

    /* bad files are named with the line */
    fp = fopen(bad, "w");
    ck_assert_ptr_nonnull(fp);
    fputs("{\n  \"travlearn_eval\": 1,\n  \"logs\": [\n    {\"frames\": 2,,\n", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "line 4") != NULL, "%s", msg);
    ck_assert_uint_eq(m.n_logs, 3);  /* unchanged */
    fp = fopen(bad, "w");
    fputs("{\"travlearn_eval\": 1, \"logs\": [{\"frames\": 1, \"log\": \"x\", \"gt\": \"y\",\n"
          "\"gt_frames\": -1}]}", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "gt_frames") != NULL && strstr(msg, ":2:") != NULL, "%s", msg);
    fp = fopen(bad, "w");
    fputs("{\"travlearn_eval\": 7, \"logs\": []}", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "format 7") != NULL, "%s", msg);
    fp = fopen(bad, "w");
    fputs("[1, 2]", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "not a travlearn eval results file") != NULL, "%s", msg);
    ck_assert_int_ne(tl_eval_read_json("/nonexistent/x.json", &m, msg, sizeof msg), 0);
    ck_assert_uint_eq(m.n_logs, 3);

    unlink(pa);
    unlink(pb);
    unlink(bad);
    tl_eval_run_free(&a);
    tl_eval_run_free(&b);
    tl_eval_run_free(&m);
}
END_TEST

START_TEST(test_points_csv)
{
    tl_eval_run_t run;
    char path[256], msg[256], *text;
    tl_eval_run_init(&run);
    crafted_log(&run, "a,b.mcap");
    tmp_path(path, sizeof path, "points.csv");
    ck_assert_int_eq(tl_eval_write_points_csv(path, &run, msg, sizeof msg), 0);
    text = slurp(path);
    ck_assert_msg(strncmp(text, "frame,x,y,label,labeler,system,model,distance,outcome,"
                                "boundary_px,range_label,log\n", 77) == 0, "%s", text);
    /* (40, 12): person G, window (2, 0) O, model 2, distance 2 / 2^20 */
    ck_assert_msg(strstr(text, "\n1,40,12,G,alice,O,2,0.000002,obstacle_for_ground,8.5,-,"
                               "\"a,b.mcap\"\n") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "\n1,10,3,G,alice,U,,,not_classified,outside,-,") != NULL, "%s",
                  text);
    ck_assert_msg(strstr(text, "\n1,60,30,U,alice,G,13,0.000957,unusable,12.5,-,") != NULL, "%s",
                  text);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
}
END_TEST

START_TEST(test_tables)
{
    tl_eval_run_t run;
    char path[256], *text;
    FILE *fp;
    tl_eval_run_init(&run);
    fill_extras(crafted_log(&run, "crafted.mcap"));
    tmp_path(path, sizeof path, "tables.txt");
    fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    tl_eval_print_tables(fp, &run);
    fclose(fp);
    text = slurp(path);
    ck_assert_msg(strstr(text, "U labels are not usable") != NULL, "%s", text);
    /* 11 points, 10 usable, 5 correct, 5 incorrect, 50.0 %, Wilson [23.7, 76.3] */
    ck_assert_msg(strstr(text, "crafted.mcap                    11      10        5         5"
                               "      50.0  [ 23.7,  76.3]") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "all (1 log)") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "Ablation") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "alice / bob") != NULL, "%s", text);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
}
END_TEST

START_TEST(test_report_html)
{
    tl_eval_run_t run;
    tl_output_t *o = new_output();
    uint8_t *rgb = malloc(64 * 40 * 3);
    tl_image_t img;
    char path[256], msg[256], *text;
    uint32_t i;
    size_t len;
    ck_assert_ptr_nonnull(rgb);
    for (i = 0; i < 64 * 40 * 3; i++)
        rgb[i] = (uint8_t)(i * 7u);
    img.width = 64;
    img.height = 40;
    img.stride = 64 * 3;
    img.data = rgb;
    set_grid(o, 16, 8, crafted_rows, 2);
    tl_eval_run_init(&run);
    fill_extras(crafted_log(&run, "crafted<1>.mcap"));
    ck_assert_int_eq(tl_eval_run_add_snapshot(&run, 0, 1, &img, o), 0);
    tmp_path(path, sizeof path, "report.html");
    ck_assert_msg(tl_report_html_write(path, &run, msg, sizeof msg) == 0, "%s", msg);
    text = slurp(path);
    len = strlen(text);
    ck_assert(strncmp(text, "<!DOCTYPE html>", 15) == 0);
    ck_assert(strstr(text, "</html>") != NULL);
    ck_assert(strstr(text, "<svg") != NULL);
    ck_assert(strstr(text, "data:image/") != NULL);
    /* the paper's colours and the escaped log name */
    ck_assert(strstr(text, "#ffff00") != NULL);
    ck_assert(strstr(text, "#ff00ff") != NULL);
    ck_assert(strstr(text, "crafted&lt;1&gt;.mcap") != NULL);
    ck_assert(strstr(text, "crafted<1>") == NULL);
    /* self-contained: nothing to fetch, no scripts */
    ck_assert(strstr(text, "<script") == NULL);
    ck_assert(strstr(text, "src=") == NULL);
    ck_assert(strstr(text, "href=\"http") == NULL);
    ck_assert(strstr(text, "url(") == NULL);
    ck_assert_uint_lt(len, 100000);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
    free(rgb);
    free(o);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* End to end: a log of the core's test scenario, ground truth, replay      */
/* ------------------------------------------------------------------------ */

#define E2E_FRAMES TL_SCN_FRAMES
#define E2E_GT_STEP 3u
static const uint32_t e2e_xs[] = {3, 41, 80, 119, 158};
static const uint32_t e2e_ys[] = {5, 50, 90, 119};

static char e2e_person(uint32_t k, uint32_t x, uint32_t y)
{
    return "GOU"[(k + x + y) % 3u];
}

static void write_scn_log(const char *path)
{
    tl_config_t cfg;
    tl_scn_buffers_t *b = malloc(sizeof *b);
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    tl_frame_t f;
    uint32_t k;
    ck_assert_ptr_nonnull(b);
    tl_scn_config(&cfg);
    meta.source = "check_eval: the core's test scenario";
    ck_assert_int_eq(tl_log_writer_open(&w, path, &cfg, &meta, NULL), TL_OK);
    for (k = 0; k < E2E_FRAMES; k++) {
        tl_scn_frame(k, b, &f);
        ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_OK);
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    free(b);
}

/* Ground truth: 20 pixels on every third frame labelled by a pattern; on
 * frame 6 a second labeller (bob) at five of them, and a repeated row of
 * alice that must not count. */
static const char bob_labels[5] = {'G', 'G', 'O', 'U', 'G'};

static void write_gt(const char *path)
{
    FILE *fp = fopen(path, "w");
    uint32_t k, i, j;
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "frame,x,y,label,labeler\n");
    for (k = 0; k < E2E_FRAMES; k += E2E_GT_STEP)
        for (j = 0; j < 4; j++)
            for (i = 0; i < 5; i++)
                fprintf(fp, "%u,%u,%u,%c,alice\n", k, e2e_xs[i], e2e_ys[j],
                        e2e_person(k, e2e_xs[i], e2e_ys[j]));
    for (i = 0; i < 5; i++)
        fprintf(fp, "6,%u,%u,%c,bob\n", e2e_xs[i], e2e_ys[1], bob_labels[i]);
    fprintf(fp, "6,%u,%u,%c,alice\n", e2e_xs[0], e2e_ys[1],
            e2e_person(6, e2e_xs[0], e2e_ys[1]) == 'G' ? 'O' : 'G');
    fclose(fp);
}

/* An independent account of what the evaluation must find: replay the log
 * and look each ground-truth pixel up in the window grid by hand. */
typedef struct {
    uint64_t m[3][3];
    uint64_t stereo[3][3];
    uint16_t models[E2E_FRAMES];
} oracle_t;

static int oracle_step(void *ctx, const tl_log_replay_step_t *s)
{
    oracle_t *o = ctx;
    const tl_output_t *out = s->out;
    const tl_frame_t *f = &s->in->frame;
    uint32_t k = s->in->index, i, j, n;
    o->models[k] = s->digest.n_models;
    if (k % E2E_GT_STEP != 0)
        return 0;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 5; i++) {
            uint32_t x = e2e_xs[i], y = e2e_ys[j], best = 5;
            int person = tl_eval_class_from_letter(e2e_person(k, x, y));
            uint8_t sys = TL_CLASS_UNKNOWN, range = 0;
            if (y >= out->win_top && x / out->window < out->win_cols &&
                (y - out->win_top) / out->window < out->win_rows)
                sys = out->windows[(y - out->win_top) / out->window * out->win_cols +
                                   x / out->window].cls;
            o->m[person][sys]++;
            for (n = 0; n < f->n_points; n++) {
                const tl_point_t *p = &f->points[n];
                int32_t dx = (int32_t)p->u - (int32_t)x, dy = (int32_t)p->v - (int32_t)y;
                uint32_t d2 = (uint32_t)(dx * dx + dy * dy);
                if ((p->label == 1 || p->label == 2) && p->u < f->image.width &&
                    p->v < f->image.height && d2 < best) {
                    best = d2;
                    range = p->label;
                }
            }
            o->stereo[person][range]++;
        }
    return 0;
}

static void run_oracle(const char *log, const tl_config_t *cfg, oracle_t *o)
{
    tl_log_reader_t *r = NULL;
    tl_state_t *st = malloc(sizeof *st);
    tl_output_t *out = malloc(sizeof *out);
    tl_log_replay_opts_t ro;
    char msg[256];
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(out);
    memset(o, 0, sizeof *o);
    memset(&ro, 0, sizeof ro);
    ro.config = cfg;
    ro.on_step = oracle_step;
    ro.ctx = o;
    ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
    ck_assert_msg(tl_log_replay(r, st, out, &ro, NULL, msg, sizeof msg) == TL_OK, "%s", msg);
    tl_log_reader_close(r);
    free(st);
    free(out);
}

START_TEST(test_log_end_to_end)
{
    char log[256], gt[256], cfgp[256], html[256], msg[512];
    tl_eval_run_t run;
    tl_eval_opts_t opts;
    tl_eval_log_t *lg;
    tl_config_t cfg;
    oracle_t o;
    uint64_t usable = 0;
    uint32_t k, i;
    double kappa, po;
    uint64_t want_pair[3][3];
    FILE *fp;

    tmp_path(log, sizeof log, "scn.mcap");
    tmp_path(gt, sizeof gt, "scn.csv");
    tmp_path(cfgp, sizeof cfgp, "scn.cfg");
    tmp_path(html, sizeof html, "scn.html");
    write_scn_log(log);
    write_gt(gt);
    tl_scn_config(&cfg);
    run_oracle(log, &cfg, &o);

    tl_eval_run_init(&run);
    memset(&opts, 0, sizeof opts);
    opts.snapshots = 2;
    opts.ablation = 1;
    ck_assert_msg(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(run.n_logs, 1);
    lg = &run.logs[0];
    ck_assert_uint_eq(lg->frames, E2E_FRAMES);
    ck_assert_uint_eq(lg->gt_frames, 8);
    ck_assert_uint_eq(lg->gt_rows, 8 * 20 + 6);
    ck_assert_uint_eq(lg->extra_rows, 6);
    ck_assert_uint_eq(lg->window, cfg.window);
    ck_assert_uint_eq(run.n_points, 8 * 20);
    /* the counts are what a hand lookup in the replayed windows gives */
    ck_assert_mem_eq(lg->counts.m, o.m, sizeof o.m);
    ck_assert_mem_eq(lg->stereo, o.stereo, sizeof o.stereo);
    for (k = 0; k < E2E_FRAMES; k++) {
        ck_assert_uint_eq(lg->series_models[k], o.models[k]);
        usable += lg->series_usable[k];
        if (k % E2E_GT_STEP)
            ck_assert_uint_eq(lg->series_usable[k], 0);
    }
    ck_assert_uint_eq(usable, lg->counts.m[1][0] + lg->counts.m[1][1] + lg->counts.m[1][2] +
                                  lg->counts.m[2][0] + lg->counts.m[2][1] + lg->counts.m[2][2]);
    /* the scenario is learnable: some points are classified, some correctly */
    ck_assert_uint_gt(lg->counts.m[1][1] + lg->counts.m[2][2], 0);
    ck_assert_uint_gt(o.models[E2E_FRAMES - 1], 0);

    /* alice against bob at frame 6, row y = 50; alice's repeated row is
     * not a pair */
    memset(want_pair, 0, sizeof want_pair);
    for (i = 0; i < 5; i++)
        want_pair[tl_eval_class_from_letter(e2e_person(6, e2e_xs[i], e2e_ys[1]))]
                 [tl_eval_class_from_letter(bob_labels[i])]++;
    ck_assert_uint_eq(lg->n_pairs, 1);
    ck_assert_str_eq(lg->pairs[0].a, "alice");
    ck_assert_str_eq(lg->pairs[0].b, "bob");
    ck_assert_mem_eq(lg->pairs[0].m, want_pair, sizeof want_pair);
    /* alice there: (6+3+50)%3=2 U, (6+41+50)%3=1 O, (6+80+50)%3=1 O,
     * (6+119+50)%3=1 O, (6+158+50)%3=1 O; bob: G G O U G. One agreement
     * (O, O) in five: po = 0.2. Alice's marginals U 1/5, O 4/5; bob's G 3/5,
     * O 1/5, U 1/5: pe = 0.2 * 0.2 + 0.8 * 0.2 = 0.2, so kappa = 0. */
    ck_assert_int_eq(tl_cohen_kappa(&lg->pairs[0].m[0][0], 3, &kappa, &po), 0);
    ck_assert_double_eq_tol(po, 0.2, 1e-12);
    ck_assert_double_eq_tol(kappa, 0.0, 1e-12);

    /* ablation: six rows over the same usable points; the configured one
     * equals the evaluation, and the colour-off one what a replay with
     * w_color = 0 gives */
    ck_assert_uint_eq(lg->n_variants, 6);
    ck_assert_str_eq(lg->variants[0].name, "as configured");
    ck_assert_mem_eq(lg->variants[0].counts.m, lg->counts.m, sizeof o.m);
    for (i = 0; i < 6; i++) {
        tl_eval_summary_t s;
        tl_eval_summarize(&lg->variants[i].counts, &s);
        ck_assert_uint_eq(s.usable, usable);
    }
    ck_assert_str_eq(lg->variants[2].name, "colour off (w_color=0)");
    cfg.w_color = 0;
    run_oracle(log, &cfg, &o);
    ck_assert_mem_eq(lg->variants[2].counts.m, o.m, sizeof o.m);

    /* two frames kept for the report, the last one the last GT frame */
    ck_assert_uint_eq(run.n_snapshots, 2);
    ck_assert_uint_eq(run.snapshots[1].frame, 21);
    ck_assert_uint_eq(run.snapshots[0].frame, 9);
    ck_assert_msg(tl_report_html_write(html, &run, msg, sizeof msg) == 0, "%s", msg);
    tl_eval_run_free(&run);

    /* --config: applied on top of the log's config */
    fp = fopen(cfgp, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "window = 16\nw_texture = 0\n");
    fclose(fp);
    tl_eval_run_init(&run);
    opts.ablation = 0;
    opts.snapshots = 0;
    opts.config_path = cfgp;
    ck_assert_msg(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(run.logs[0].window, 16);
    tl_scn_config(&cfg);
    cfg.window = 16;
    cfg.w_texture = 0;
    run_oracle(log, &cfg, &o);
    ck_assert_mem_eq(run.logs[0].counts.m, o.m, sizeof o.m);
    tl_eval_run_free(&run);

    unlink(log);
    unlink(gt);
    unlink(cfgp);
    unlink(html);
}
END_TEST

/* Bad ground truth is named by file and line; a bad log or config too. */
START_TEST(test_bad_ground_truth)
{
    static const struct {
        const char *text;
        const char *want;       /* in the message */
    } cases[] = {
        {"frame,x,y,label\n0,1,1,G\n", ":1:"},                              /* wrong header */
        {"frame,x,y,label,labeler\n0,1,1,G,a\n24,1,1,G,a\n", ":3:"},        /* frame out of range */
        {"frame,x,y,label,labeler\n0,160,5,G,a\n", ":2:"},                  /* x outside */
        {"frame,x,y,label,labeler\n0,1,120,G,a\n", ":2:"},                  /* y outside */
        {"frame,x,y,label,labeler\n0,1,1,G,a\n\n5,1,1,X,a\n", ":4:"},        /* unknown label */
    };
    char log[256], gt[256], cfgp[256], msg[512];
    tl_eval_run_t run;
    tl_eval_opts_t opts;
    size_t i;
    FILE *fp;
    tmp_path(log, sizeof log, "bad.mcap");
    tmp_path(gt, sizeof gt, "bad.csv");
    tmp_path(cfgp, sizeof cfgp, "bad.cfg");
    write_scn_log(log);
    memset(&opts, 0, sizeof opts);
    tl_eval_run_init(&run);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fp = fopen(gt, "w");
        ck_assert_ptr_nonnull(fp);
        fputs(cases[i].text, fp);
        fclose(fp);
        msg[0] = '\0';
        ck_assert_int_ne(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg), 0);
        ck_assert_msg(strstr(msg, gt) != NULL && strstr(msg, cases[i].want) != NULL,
                      "case %zu: %s", i, msg);
        ck_assert_uint_eq(run.n_logs, 0);
        ck_assert_uint_eq(run.n_points, 0);
    }
    /* a log that is not one */
    ck_assert_int_ne(tl_eval_add_log(&run, gt, gt, &opts, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, gt) != NULL, "%s", msg);
    /* a config file with a bad key */
    fp = fopen(gt, "w");
    fputs("frame,x,y,label,labeler\n0,1,1,G,a\n", fp);
    fclose(fp);
    fp = fopen(cfgp, "w");
    fputs("windoww = 16\n", fp);
    fclose(fp);
    opts.config_path = cfgp;
    ck_assert_int_ne(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "windoww") != NULL, "%s", msg);
    ck_assert_uint_eq(run.n_logs, 0);
    tl_eval_run_free(&run);
    unlink(log);
    unlink(gt);
    unlink(cfgp);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Simulator logs with perfect ground truth                                 */
/* ------------------------------------------------------------------------ */

#define SIM_FRAMES 30u
#define SIM_GT_POINTS 10u

/* The simulator's own command writes the log and its (noise-free) ground
 * truth; the scene truth, rendered again here, says what the evaluation's
 * counts must be whatever the learner does: every point counted once, the
 * U points unusable, the person's G and O rows of the confusion matrix the
 * scene's ground and obstacle pixels, and "outside" the usable points the
 * core's window grid does not cover. */
START_TEST(test_sim_perfect_ground_truth)
{
    static const char *const scenarios[] = {"fences", "barrier"};
    size_t sc;
    for (sc = 0; sc < 2; sc++) {
        char log[256], gt[256], msg[512], frames_s[16], points_s[16];
        char *argv[16];
        int argc = 0;
        tl_sim_world_t *w = NULL;
        tl_sim_frame_t f;
        tl_gt_set_t set;
        tl_eval_run_t run;
        tl_eval_opts_t opts;
        tl_eval_summary_t s;
        tl_state_t *st = malloc(sizeof *st);
        uint64_t want_g = 0, want_o = 0, want_u = 0, want_outside = 0, n, agree;
        uint32_t grid_x1, grid_y0, grid_y1;
        size_t i;
        ck_assert_ptr_nonnull(st);
        tmp_path(log, sizeof log, "sim.mcap");
        tmp_path(gt, sizeof gt, "sim.csv");
        snprintf(frames_s, sizeof frames_s, "%u", SIM_FRAMES);
        snprintf(points_s, sizeof points_s, "%u", SIM_GT_POINTS);
        argv[argc++] = (char *)"sim";
        argv[argc++] = (char *)"--scenario";
        argv[argc++] = (char *)scenarios[sc];
        argv[argc++] = (char *)"--seed";
        argv[argc++] = (char *)"7";
        argv[argc++] = (char *)"--frames";
        argv[argc++] = frames_s;
        argv[argc++] = (char *)"--size";
        argv[argc++] = (char *)"160x120";
        argv[argc++] = (char *)"--out";
        argv[argc++] = log;
        argv[argc++] = (char *)"--gt";
        argv[argc++] = gt;
        argv[argc++] = (char *)"--gt-points";
        argv[argc++] = points_s;
        argv[argc] = NULL;
        ck_assert_int_eq(tl_cmd_sim(argc, argv), TL_EXIT_OK);

        /* the scene's account */
        ck_assert_int_eq(tl_sim_world_create(&w, scenarios[sc], 7, 160, 120, msg, sizeof msg),
                         TL_OK);
        memset(&f, 0, sizeof f);
        ck_assert_int_eq(tl_sim_frame_alloc(w, &f, msg, sizeof msg), TL_OK);
        ck_assert_int_eq(tl_init(st, tl_sim_world_config(w)), TL_OK);
        grid_x1 = (uint32_t)st->win_cols * st->cfg.window;
        grid_y0 = st->win_top;
        grid_y1 = st->win_top + (uint32_t)st->win_rows * st->cfg.window;
        memset(&set, 0, sizeof set);
        ck_assert_int_eq(tl_gt_read_file(gt, NULL, &set, msg, sizeof msg), TL_OK);
        ck_assert_uint_eq(set.n, SIM_FRAMES * SIM_GT_POINTS);
        for (i = 0; i < set.n; i++) {
            const tl_gt_point_t *p = &set.points[i];
            int truth;
            if (f.index != p->frame || i == 0)
                ck_assert_int_eq(tl_sim_render(w, p->frame, &f), TL_OK);
            truth = tl_sim_truth_at(&f, p->x, p->y);
            /* noise-free ground truth is the scene's truth */
            ck_assert_int_eq(p->label, tl_sim_truth_char(truth));
            if (truth == TL_SIM_TRUTH_GROUND)
                want_g++;
            else if (truth == TL_SIM_TRUTH_OBSTACLE)
                want_o++;
            else
                want_u++;
            if (truth != TL_SIM_TRUTH_UNKNOWN &&
                (p->y < grid_y0 || p->y >= grid_y1 || p->x >= grid_x1))
                want_outside++;
        }
        /* a scene worth the test: all three kinds of point occur */
        ck_assert_uint_gt(want_g, 0);
        ck_assert_uint_gt(want_o, 0);
        ck_assert_uint_gt(want_u, 0);

        tl_eval_run_init(&run);
        memset(&opts, 0, sizeof opts);
        ck_assert_msg(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg) == 0, "%s", msg);
        tl_eval_summarize(&run.logs[0].counts, &s);
        ck_assert_uint_eq(s.gt_points, SIM_FRAMES * SIM_GT_POINTS);
        ck_assert_uint_eq(s.unusable, want_u);
        ck_assert_uint_eq(s.usable, want_g + want_o);
        ck_assert_uint_eq(run.logs[0].counts.m[1][0] + run.logs[0].counts.m[1][1] +
                              run.logs[0].counts.m[1][2], want_g);
        ck_assert_uint_eq(run.logs[0].counts.m[2][0] + run.logs[0].counts.m[2][1] +
                              run.logs[0].counts.m[2][2], want_o);
        ck_assert_uint_eq(s.outside, want_outside);
        ck_assert_uint_eq(s.correct + s.not_classified + s.obstacle_for_ground +
                              s.ground_for_obstacle, s.usable);
        ck_assert_uint_eq(run.logs[0].gt_frames, SIM_FRAMES);
        ck_assert_uint_eq(run.logs[0].extra_rows, 0);
        ck_assert_uint_eq(run.logs[0].n_pairs, 0);
        /* the learner learns something in 30 frames */
        ck_assert_uint_gt(run.logs[0].series_models[SIM_FRAMES - 1], 0);
        ck_assert_uint_gt(s.correct, 0);
        /* the stereo labeller mostly agrees with the scene (the paper: 91%) */
        tl_eval_stereo_agreement(&run.logs[0].stereo[0][0], &n, &agree);
        ck_assert_uint_gt(n, 0);
        ck_assert_msg(agree * 10 >= n * 7, "%s: stereo agrees at %llu of %llu", scenarios[sc],
                      (unsigned long long)agree, (unsigned long long)n);
        printf("%s: %llu points, %llu usable, %llu correct, %llu outside the grid; stereo %llu/%llu\n",
               scenarios[sc], (unsigned long long)s.gt_points, (unsigned long long)s.usable,
               (unsigned long long)s.correct, (unsigned long long)s.outside,
               (unsigned long long)agree, (unsigned long long)n);
        tl_eval_run_free(&run);
        tl_gt_set_free(&set);
        tl_sim_frame_free(&f);
        tl_sim_world_free(w);
        free(st);
        unlink(log);
        unlink(gt);
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Ablation on a scene built to need colour                                 */
/* ------------------------------------------------------------------------ */

/* Two looks with the same texture and, to within one grey level, the same
 * luma (I = (77 R + 150 G + 29 B) >> 8): a teal ground (v - 30, v + 15, v)
 * and a pink obstacle (v + 30, v - 15, v) over the same noise v. Only the
 * colour ratios tell them apart. */
static void paint_look(uint8_t *rgb, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1,
                       int obstacle, uint32_t seed)
{
    uint32_t x, y;
    for (y = y0; y < y1; y++)
        for (x = x0; x < x1; x++) {
            uint8_t *p = rgb + (y * TL_SCN_W + x) * 3u;
            uint32_t hsh = (y * 7919u + x * 104729u) ^ (seed * 0x9E3779B9u);
            int32_t v;
            hsh ^= hsh >> 15;
            hsh *= 0x2C1B3C6Du;
            hsh ^= hsh >> 12;
            v = 100 + (int32_t)(hsh % 61u);
            p[0] = (uint8_t)(obstacle ? v + 30 : v - 30);
            p[1] = (uint8_t)(obstacle ? v - 15 : v + 15);
            p[2] = (uint8_t)v;
        }
}

#define COLOUR_FRAMES 30u

static void colour_frame(uint32_t k, tl_scn_buffers_t *b, tl_frame_t *f)
{
    uint32_t ox = 16u + (k * 5u) % 96u, n = 0;
    memset(f, 0, sizeof *f);
    tl_scn_paint(b->rgb, TL_SCN_W, TL_SCN_H, 0, 0, TL_SCN_W, 40, TL_SCN_SKY, k);
    paint_look(b->rgb, 0, 40, TL_SCN_W, TL_SCN_H, 0, k);
    paint_look(b->rgb, ox, 56, ox + 32u, 88, 1, k + 1000u);
    n = tl_scn_points(b->points, n, TL_SCN_MAX_POINTS, ox, 56, ox + 32u, 88, TL_LABEL_OBSTACLE, 10,
                      4);
    n = tl_scn_points(b->points, n, TL_SCN_MAX_POINTS, 0, 96, 64, 120, TL_LABEL_GROUND,
                      -3 + (int32_t)(k / 4u), -2);
    f->t_ns = (uint64_t)k * 100000000ull + 1700000000000000000ull;
    f->image.width = TL_SCN_W;
    f->image.height = TL_SCN_H;
    f->image.stride = TL_SCN_W * 3u;
    f->image.data = b->rgb;
    f->points = b->points;
    f->n_points = n;
    f->pose.x_mm = (int32_t)k * 150 - 700;
    f->pose.y_mm = -(int32_t)k * 40;
}

START_TEST(test_ablation_needs_colour)
{
    char log[256], gt[256], msg[512];
    tl_config_t cfg;
    tl_scn_buffers_t *b = malloc(sizeof *b);
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    tl_frame_t f;
    tl_eval_run_t run;
    tl_eval_opts_t opts;
    tl_eval_summary_t sv[6];
    uint32_t k, i, x, y;
    FILE *fp;
    ck_assert_ptr_nonnull(b);
    tmp_path(log, sizeof log, "colour.mcap");
    tmp_path(gt, sizeof gt, "colour.csv");
    tl_scn_config(&cfg);
    meta.source = "check_eval: a scene that needs colour";
    ck_assert_int_eq(tl_log_writer_open(&w, log, &cfg, &meta, NULL), TL_OK);
    fp = fopen(gt, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "frame,x,y,label,labeler\n");
    for (k = 0; k < COLOUR_FRAMES; k++) {
        uint32_t ox = 16u + (k * 5u) % 96u;
        colour_frame(k, b, &f);
        ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_OK);
        /* perfect ground truth from the second half on, away from edges:
         * the obstacle's inside and the ground beside it */
        if (k < COLOUR_FRAMES / 2)
            continue;
        for (i = 0; i < 4; i++) {
            x = ox + 8u + (i % 2u) * 16u;
            y = 64u + (i / 2u) * 16u;
            fprintf(fp, "%u,%u,%u,O,truth\n", k, x, y);
        }
        for (i = 0; i < 4; i++) {
            x = (ox + 48u + i * 20u) % TL_SCN_W;
            if (x + 8u >= ox && x <= ox + 40u)
                continue;
            fprintf(fp, "%u,%u,%u,G,truth\n", k, x, 60u + i * 12u);
        }
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    fclose(fp);
    free(b);

    tl_eval_run_init(&run);
    memset(&opts, 0, sizeof opts);
    opts.ablation = 1;
    ck_assert_msg(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(run.logs[0].n_variants, 6);
    for (i = 0; i < 6; i++) {
        tl_eval_summarize(&run.logs[0].variants[i].counts, &sv[i]);
        printf("colour scene: %-50s %3llu/%3llu correct\n", run.logs[0].variants[i].name,
               (unsigned long long)sv[i].correct, (unsigned long long)sv[i].usable);
    }
    ck_assert_str_eq(run.logs[0].variants[2].name, "colour off (w_color=0)");
    ck_assert_str_eq(run.logs[0].variants[3].name,
                     "colour only (w_intensity=w_texture=w_contrast=0)");
    ck_assert_uint_gt(sv[0].usable, 100);
    /* with colour the two looks are told apart, without it they are not */
    ck_assert_msg(sv[0].pct_correct >= 80.0, "as configured: %.1f%%", sv[0].pct_correct);
    ck_assert_msg(sv[3].pct_correct >= 80.0, "colour only: %.1f%%", sv[3].pct_correct);
    ck_assert_msg(sv[2].pct_correct + 20.0 <= sv[0].pct_correct,
                  "colour off %.1f%% is not clearly worse than %.1f%%", sv[2].pct_correct,
                  sv[0].pct_correct);
    /* texture adds nothing here: turning it off costs little */
    ck_assert_msg(sv[1].pct_correct + 10.0 >= sv[0].pct_correct, "texture off: %.1f%%",
                  sv[1].pct_correct);
    tl_eval_run_free(&run);
    unlink(log);
    unlink(gt);
}
END_TEST

TL_SUITE("eval", test_wilson, test_kappa, test_crafted_confusion, test_window_lookup,
         test_boundary_distance, test_range_label, test_labeler_pairs, test_json_merge,
         test_points_csv, test_tables, test_report_html, test_log_end_to_end,
         test_bad_ground_truth, test_sim_perfect_ground_truth, test_ablation_needs_colour)
