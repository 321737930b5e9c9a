/*
 * The evaluation end to end on a log (tools/eval/eval_run.c): a log of the
 * core's test scenario with patterned ground truth, checked against an
 * independent replay; and bad ground truth, logs and configs named by file
 * and line.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>

#include "eval_fixtures.h"
#include "report/report.h"
#include "tl_scenario.h"
#include "travlearn/log.h"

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
    memset(&meta, 0, sizeof meta);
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
            {
                /* by hand: columns tile from the left (the last one takes
                 * the rest of the width), rows up from the bottom (the top
                 * one from win_top) */
                uint32_t c = x / out->window, up = (out->image_height - 1u - y) / out->window;
                if (c >= out->win_cols)
                    c = out->win_cols - 1u;
                if (up >= out->win_rows)
                    up = out->win_rows - 1u;
                if (y >= out->win_top && y < out->image_height && x < out->image_width)
                    sys = out->windows[(out->win_rows - 1u - up) * out->win_cols + c].cls;
            }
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
    run.max_snapshots = 2;
    opts.ablation = 1;
    ck_assert_msg(tl_eval_add_log(&run, log, gt, &opts, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(run.n_logs, 1);
    lg = &run.logs[0];
    ck_assert_uint_eq(lg->frames, E2E_FRAMES);
    ck_assert_uint_eq(lg->gt_frames, 8);
    ck_assert_uint_eq(lg->gt_rows, 8 * 20 + 6);
    ck_assert_uint_eq(lg->extra_rows, 6);
    ck_assert_uint_eq(lg->window, tl_config_window(&cfg));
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

    /* the report keeps the two worst of the 8 frames with ground truth:
     * the most wrong points, then the larger share wrong, then the earlier */
    ck_assert_uint_eq(run.frames_offered, 8);
    ck_assert_uint_eq(run.n_snapshots, 2);
    {
        uint32_t wrong[E2E_FRAMES], use[E2E_FRAMES], best[2] = {0, 0}, b, f;
        memset(wrong, 0, sizeof wrong);
        memset(use, 0, sizeof use);
        for (i = 0; i < run.n_points; i++) {
            const tl_eval_point_t *p = &run.points[i];
            use[p->frame] += p->outcome != TL_OUTCOME_UNUSABLE;
            wrong[p->frame] += p->outcome != TL_OUTCOME_UNUSABLE && p->outcome != TL_OUTCOME_CORRECT;
        }
        for (b = 0; b < 2; b++) {
            int have = 0;
            for (f = 0; f < E2E_FRAMES; f++) {
                uint32_t w = best[b];
                if (f % E2E_GT_STEP || (b == 1 && f == best[0]))
                    continue;
                if (!have || wrong[f] > wrong[w] ||
                    (wrong[f] == wrong[w] &&
                     (uint64_t)wrong[f] * use[w] > (uint64_t)wrong[w] * use[f])) {
                    best[b] = f;
                    have = 1;
                }
            }
        }
        for (b = 0; b < 2; b++) {
            int found = 0;
            for (f = 0; f < 2; f++)
                found |= run.snapshots[f].frame == best[b] &&
                         run.snapshots[f].wrong == wrong[best[b]] &&
                         run.snapshots[f].usable == use[best[b]];
            ck_assert_msg(found, "frame %u (%u wrong of %u) is not kept", best[b], wrong[best[b]],
                          use[best[b]]);
        }
    }
    ck_assert_msg(tl_report_html_write(html, &run, msg, sizeof msg) == 0, "%s", msg);
    tl_eval_run_free(&run);

    /* --config: applied on top of the log's config */
    fp = fopen(cfgp, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "window = 16\nw_texture = 0\n");
    fclose(fp);
    tl_eval_run_init(&run);
    opts.ablation = 0;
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

TL_SUITE("eval_logs", test_log_end_to_end, test_bad_ground_truth)
