/*
 * travlearn demo: the whole loop on a simulated run, in well under a
 * minute. It simulates a scenario (log + ground truth), replays the log
 * through a fresh core writing the outputs Foxglove shows, prints what was
 * learned, then evaluates the run against the scene's truth as the paper
 * does and writes the HTML report. Each step is the same code as the
 * subcommand of that name.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "travlearn/core.h"
#include "travlearn/log.h"

typedef struct {
    tl_log_outputs_t *outputs;
    uint64_t windows, ground, obstacle;
    uint32_t frames;
    char msg[512];
} demo_ctx_t;

static int demo_step(void *vctx, const tl_log_replay_step_t *s)
{
    demo_ctx_t *c = (demo_ctx_t *)vctx;
    uint32_t i, n = (uint32_t)s->out->win_cols * s->out->win_rows;
    for (i = 0; i < n; i++) {
        c->ground += s->out->windows[i].cls == TL_CLASS_GROUND;
        c->obstacle += s->out->windows[i].cls == TL_CLASS_OBSTACLE;
    }
    c->windows += n;
    c->frames++;
    if (tl_log_outputs_write(c->outputs, s->in, s->out, &s->digest) != TL_OK) {
        snprintf(c->msg, sizeof c->msg, "%s", tl_log_outputs_error(c->outputs));
        return -1;
    }
    return 0;
}

static double pct(uint64_t part, uint64_t whole)
{
    return whole == 0 ? 0.0 : 100.0 * (double)part / (double)whole;
}

/* Replay run.mcap into outputs.mcap and print what the learner ended with. */
static int demo_replay(const char *log_path, const char *out_path)
{
    tl_log_reader_t *r = NULL;
    tl_state_t *st = malloc(sizeof *st);
    tl_output_t *out = malloc(sizeof *out);
    tl_log_replay_opts_t opts;
    tl_log_replay_result_t res;
    demo_ctx_t ctx;
    char msg[512];
    uint32_t i, ground_models = 0, obstacle_models = 0;
    int rc;
    memset(&ctx, 0, sizeof ctx);
    if (st == NULL || out == NULL) {
        fprintf(stderr, "travlearn demo: out of memory\n");
        free(st);
        free(out);
        return TL_EXIT_FAIL;
    }
    {
        /* DIR's names could be links to each other */
        tl_files_t files;
        tl_files_init(&files);
        rc = tl_files_input(&files, log_path, "the log", msg, sizeof msg);
        if (rc == TL_OK)
            rc = tl_files_output(&files, out_path, "the outputs", msg, sizeof msg);
        tl_files_free(&files);
        if (rc != TL_OK)
            fprintf(stderr, "travlearn demo: %s\n", msg);
    }
    if (rc == TL_OK)
        rc = tl_log_reader_open(&r, log_path, NULL);
    if (rc != TL_OK) {
        if (r != NULL)
            fprintf(stderr, "travlearn demo: %s\n", tl_log_reader_error(r));
    } else {
        tl_log_meta_t meta;
        /* Inputs and outputs in one file: the Foxglove layout shows it all. */
        tl_log_outputs_opts_t oopts = {1};
        meta.source = "travlearn demo";
        rc = tl_log_outputs_open(&ctx.outputs, out_path, tl_log_config(r), &meta, &oopts, msg,
                                 sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn demo: %s\n", msg);
        }
    }
    if (rc == TL_OK) {
        memset(&opts, 0, sizeof opts);
        opts.verify = 1; /* the log carries the digests the simulator's core saw */
        opts.on_step = demo_step;
        opts.ctx = &ctx;
        rc = tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn demo: replay: %s\n", ctx.msg[0] ? ctx.msg : msg);
        }
    }
    if (ctx.outputs != NULL && rc != TL_OK) {
        tl_log_outputs_abandon(ctx.outputs); /* nothing left behind */
    } else if (ctx.outputs != NULL && tl_log_outputs_close(ctx.outputs, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "travlearn demo: %s\n", msg);
        rc = TL_ERR_IO;
    }
    tl_log_reader_close(r);
    if (rc == TL_OK) {
        for (i = 0; i < TL_MAX_MODELS; i++) {
            const tl_model_t *m = tl_model_get(st, (uint16_t)i);
            if (m != NULL) {
                ground_models += m->obstacle_ratio < st->cfg.obstacle_ratio_q16;
                obstacle_models += m->obstacle_ratio >= st->cfg.obstacle_ratio_q16;
            }
        }
        printf("\n== replay: %u frames, digests verified against the log: %u of %u\n",
               (unsigned)res.frames, (unsigned)res.frames_verified, (unsigned)res.frames);
        printf("learned %u models: %u ground (traversable), %u obstacle\n",
               (unsigned)tl_model_count(st), ground_models, obstacle_models);
        printf("image classified: %.1f%% of the windows (%.1f%% ground, %.1f%% obstacle), "
               "%.1f%% unknown\n",
               pct(ctx.ground + ctx.obstacle, ctx.windows), pct(ctx.ground, ctx.windows),
               pct(ctx.obstacle, ctx.windows),
               pct(ctx.windows - ctx.ground - ctx.obstacle, ctx.windows));
        printf("outputs for Foxglove: %s\n", out_path);
    }
    free(st);
    free(out);
    return rc == TL_OK ? TL_EXIT_OK : TL_EXIT_FAIL;
}

int tl_cmd_demo(int argc, char **argv)
{
    const char *scenario, *seed, *frames, *dir;
    char log_path[4096], gt_path[4096], out_path[4096], pts_path[4096], report_path[4096];
    char quiet[] = "--quiet", verbose[] = "--verbose", normal[] = "--";
    char *level;
    tl_cli_args_t a;
    int rc = tl_cli_start(&tl_cli_demo, argc, argv, &a, NULL);
    if (rc != TL_CLI_GO) {
        return TL_CLI_EXIT(rc);
    }
    scenario = tl_cli_text(&a, TL_DEMO_SCENARIO);
    seed = tl_cli_text(&a, TL_DEMO_SEED);
    frames = tl_cli_text(&a, TL_DEMO_FRAMES);
    dir = tl_cli_text(&a, TL_DEMO_DIR);
    /* the steps get the same verbosity ("--" when neither: ends their options) */
    level = a.verbosity < 0 ? quiet : a.verbosity > 0 ? verbose : normal;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "travlearn demo: cannot create %s: %s\n", dir, strerror(errno));
        return TL_EXIT_FAIL;
    }
    snprintf(log_path, sizeof log_path, "%s/run.mcap", dir);
    snprintf(gt_path, sizeof gt_path, "%s/truth.csv", dir);
    snprintf(out_path, sizeof out_path, "%s/outputs.mcap", dir);
    snprintf(pts_path, sizeof pts_path, "%s/points.csv", dir);
    snprintf(report_path, sizeof report_path, "%s/report.html", dir);

    printf("== simulate: travlearn sim --scenario %s --seed %s --frames %s\n", scenario, seed,
           frames);
    fflush(stdout);
    {
        char *sim_argv[] = {"sim",   "--scenario", (char *)scenario, "--seed", (char *)seed,
                            "--frames", (char *)frames, "--out", log_path, "--gt", gt_path,
                            level,   NULL};
        rc = tl_cmd_sim((int)(sizeof sim_argv / sizeof sim_argv[0]) - 1, sim_argv);
        if (rc != TL_EXIT_OK) {
            return rc;
        }
    }
    rc = demo_replay(log_path, out_path);
    if (rc != TL_EXIT_OK) {
        return rc;
    }
    printf("\n== evaluate: travlearn eval %s %s --report %s\n\n", log_path, gt_path, report_path);
    fflush(stdout);
    {
        char *eval_argv[] = {"eval",   "--out", pts_path, "--report", report_path,
                             level,    log_path, gt_path, NULL};
        rc = tl_cmd_eval((int)(sizeof eval_argv / sizeof eval_argv[0]) - 1, eval_argv);
    }
    return rc;
}
