/*
 * The evaluation's statistics (tools/eval/eval_stats.c, eval_result.c):
 * Wilson intervals and kappa against hand-computed values, the crafted
 * classified frame with known outcomes, window lookup, boundary distances,
 * range labels and labeller pairs.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>

#include "eval_fixtures.h"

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

/* counts from rows of person G and O: {not classified, G, O} each */
static void set_counts(tl_eval_counts_t *c, const uint64_t g[3], const uint64_t o[3],
                       uint64_t unusable)
{
    unsigned j;
    memset(c, 0, sizeof *c);
    for (j = 0; j < 3; j++) {
        c->m[TL_CLASS_GROUND][j] = g[j];
        c->m[TL_CLASS_OBSTACLE][j] = o[j];
    }
    c->m[TL_CLASS_UNKNOWN][TL_CLASS_GROUND] = unusable;
}

START_TEST(test_chance)
{
    tl_eval_counts_t c;
    tl_eval_summary_t s;
    uint64_t k;
    /* person G: 2 not classified, 30 G, 8 O (40); person O: 5, 15, 40 (60);
     * 7 unusable. Usable 100, correct 70. Majority O: 60 of 100. Recall G
     * 30/40, O 40/60; precision G 30/(30+15), O 40/(8+40). */
    const uint64_t g1[3] = {2, 30, 8}, o1[3] = {5, 15, 40};
    /* the system never says O: its precision is undefined, its recall 0 */
    const uint64_t g2[3] = {0, 10, 0}, o2[3] = {3, 2, 0};
    /* a tie goes to GROUND */
    const uint64_t g3[3] = {5, 0, 0}, o3[3] = {0, 0, 5};
    const uint64_t none[3] = {0, 0, 0};

    set_counts(&c, g1, o1, 7);
    tl_eval_summarize(&c, &s);
    ck_assert_uint_eq(s.usable, 100);
    ck_assert_uint_eq(s.correct, 70);
    ck_assert_uint_eq(s.majority, TL_CLASS_OBSTACLE);
    ck_assert_uint_eq(s.baseline_correct, 60);
    ck_assert_double_eq_tol(s.pct_baseline, 60.0, 1e-12);
    ck_assert_uint_eq(s.truth_n[TL_CLASS_GROUND], 40);
    ck_assert_uint_eq(s.truth_n[TL_CLASS_OBSTACLE], 60);
    ck_assert_uint_eq(s.said_n[TL_CLASS_GROUND], 45);
    ck_assert_uint_eq(s.said_n[TL_CLASS_OBSTACLE], 48);
    ck_assert_double_eq_tol(s.recall[TL_CLASS_GROUND], 75.0, 1e-12);
    ck_assert_double_eq_tol(s.recall[TL_CLASS_OBSTACLE], 200.0 / 3.0, 1e-12);
    ck_assert_double_eq_tol(s.precision[TL_CLASS_GROUND], 200.0 / 3.0, 1e-12);
    ck_assert_double_eq_tol(s.precision[TL_CLASS_OBSTACLE], 250.0 / 3.0, 1e-12);

    set_counts(&c, g2, o2, 0);
    tl_eval_summarize(&c, &s);
    ck_assert_uint_eq(s.majority, TL_CLASS_GROUND);
    ck_assert_uint_eq(s.baseline_correct, 10);
    ck_assert_double_eq_tol(s.pct_baseline, 100.0 * 10.0 / 15.0, 1e-12);
    ck_assert_uint_eq(s.said_n[TL_CLASS_OBSTACLE], 0);
    ck_assert_double_eq(s.precision[TL_CLASS_OBSTACLE], 0.0);
    ck_assert_double_eq(s.recall[TL_CLASS_OBSTACLE], 0.0);
    ck_assert_double_eq_tol(s.precision[TL_CLASS_GROUND], 100.0 * 10.0 / 12.0, 1e-12);

    set_counts(&c, g3, o3, 0);
    ck_assert_uint_eq(tl_eval_majority(&c, &k), TL_CLASS_GROUND);
    ck_assert_uint_eq(k, 5);

    set_counts(&c, none, none, 3);
    tl_eval_summarize(&c, &s);
    ck_assert_uint_eq(s.majority, TL_CLASS_UNKNOWN);
    ck_assert_uint_eq(s.baseline_correct, 0);
    ck_assert_double_eq(s.pct_baseline, 0.0);
}
END_TEST

START_TEST(test_chance_total)
{
    tl_eval_run_t run;
    tl_eval_total_t t;
    tl_eval_summary_t s;
    tl_eval_log_t *lg;
    /* log A: 8 G, 2 O (majority G, 8); log B: 3 G, 9 O (majority O, 9).
     * The total answers each log with its own majority: 17 of 22, where the
     * pooled truth (11 G, 11 O, a tie) would give 11. */
    const uint64_t ga[3] = {0, 8, 0}, oa[3] = {0, 2, 0};
    const uint64_t gb[3] = {1, 1, 1}, ob[3] = {0, 0, 9};
    tl_eval_run_init(&run);
    lg = tl_eval_run_add_log(&run, 1);
    ck_assert_ptr_nonnull(lg);
    set_counts(&lg->counts, ga, oa, 0);
    lg = tl_eval_run_add_log(&run, 1);
    ck_assert_ptr_nonnull(lg);
    set_counts(&lg->counts, gb, ob, 4);
    tl_eval_total(&run, &t);
    ck_assert_uint_eq(t.baseline_correct, 17);
    ck_assert_uint_eq(t.majority, TL_CLASS_UNKNOWN);
    tl_eval_summarize_total(&t, &s);
    ck_assert_uint_eq(s.usable, 22);
    ck_assert_uint_eq(s.baseline_correct, 17);
    ck_assert_double_eq_tol(s.pct_baseline, 1700.0 / 22.0, 1e-12);
    ck_assert_uint_eq(s.majority, TL_CLASS_UNKNOWN);
    ck_assert_uint_eq(s.correct, 8 + 1 + 9);
    /* the same majority in every log is named; a log without usable
     * points does not vote */
    set_counts(&run.logs[1].counts, gb, oa, 0);
    lg = tl_eval_run_add_log(&run, 1);
    ck_assert_ptr_nonnull(lg);
    tl_eval_total(&run, &t);
    ck_assert_uint_eq(t.majority, TL_CLASS_GROUND);
    ck_assert_uint_eq(t.baseline_correct, 8 + 3);
    tl_eval_run_free(&run);
}
END_TEST

TL_SUITE("eval_stats", test_wilson, test_kappa, test_crafted_confusion, test_window_lookup,
         test_boundary_distance, test_range_label, test_labeler_pairs, test_chance,
         test_chance_total)
