/*
 * The evaluation on the simulator's logs: perfect ground truth from
 * `travlearn sim` fixes what the counts must be, and the ablation on a
 * scene built to need colour.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>

#include "eval_fixtures.h"
#include "tl_scenario.h"
#include "travlearn/log.h"

#include "commands.h"
#include "common/gt_csv.h"
#include "sim/sim_world.h"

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
        grid_x1 = (uint32_t)st->win_cols * st->win_edge;
        grid_y0 = st->win_top;
        grid_y1 = st->win_top + (uint32_t)st->win_rows * st->win_edge;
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
    memset(&meta, 0, sizeof meta);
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

TL_SUITE("eval_sim", test_sim_perfect_ground_truth, test_ablation_needs_colour)
