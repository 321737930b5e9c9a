/*
 * travlearn run: the vehicle loop (tl_run, include/travlearn/run.h) on the
 * sources a vehicle config names, until the camera ends, --frames,
 * --duration or SIGINT/SIGTERM (which close the log with its summary).
 *
 * The options are tools/common/cli_tables.c's run table; run_args turns
 * them into what the loop needs.
 */
#define _DEFAULT_SOURCE 1

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "travlearn/import.h"
#include "travlearn/run.h"

static volatile sig_atomic_t run_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    run_stop = 1;
}

typedef struct {
    const char *config, *log;
    uint32_t frames;            /* 0: [run] frames */
    double duration;            /* 0: [run] duration_s */
    int stats, quiet, verbose;
} run_args_t;

/* The command line (tools/common/cli_tables.c's table) onto a: 0 to run,
 * else the exit code. */
static int run_args(int argc, char **argv, run_args_t *a)
{
    tl_cli_args_t c;
    int rc = tl_cli_start(&tl_cli_run, argc, argv, &c, NULL);
    memset(a, 0, sizeof *a);
    if (rc != TL_CLI_GO)
        return rc == TL_CLI_HELP ? -1 : TL_CLI_EXIT(rc);
    if (!tl_cli_given(&c, TL_RUN_CONFIG)) {
        tl_cli_usage_error(&tl_cli_run, "--config VEHICLE.cfg is required");
        return TL_EXIT_USAGE;
    }
    if (tl_cli_check_files(&c) != 0)
        return TL_EXIT_FAIL;
    a->config = tl_cli_text(&c, TL_RUN_CONFIG);
    a->log = tl_cli_given(&c, TL_RUN_LOG) ? tl_cli_text(&c, TL_RUN_LOG) : NULL;
    a->frames = tl_cli_given(&c, TL_RUN_FRAMES) ? (uint32_t)c.v[TL_RUN_FRAMES].u : 0u;
    a->duration = tl_cli_given(&c, TL_RUN_DURATION) ? c.v[TL_RUN_DURATION].d : 0.0;
    a->stats = tl_cli_given(&c, TL_RUN_STATS);
    a->quiet = c.verbosity < 0;
    a->verbose = c.verbosity > 0;
    return 0;
}

typedef struct {
    const run_args_t *a;
    tl_labeler_t *labeler;
} run_ctx_t;

static void on_event(void *ctx, const char *text)
{
    const run_ctx_t *c = (const run_ctx_t *)ctx;
    if (!c->a->quiet)
        fprintf(stderr, "travlearn run: %s\n", text);
}

static int on_frame(void *ctx, const tl_run_frame_t *f)
{
    const run_ctx_t *c = (const run_ctx_t *)ctx;
    if (c->a->verbose)
        printf("frame %u t %.3f points %u bumps %u models %u latency_ms %.2f%s\n",
               (unsigned)f->frame, (double)f->in->t_ns / 1e9, (unsigned)f->in->n_points,
               (unsigned)f->in->n_bumps, (unsigned)tl_model_count(f->state),
               (double)f->latency_ns / 1e6,
               (f->flags & TL_RUN_POSE_STALE) ? " no-pose" : "");
    if (c->a->verbose)
        fflush(stdout); /* a line per frame, also into a pipe */
    return 0;
}

/* [range] depth: port/import's back-projection, labelled by the core's
 * geometric labeller. */
static int depth_to_points(void *ctx, const tl_img_t *depth, double scale, const tl_config_t *cfg,
                           const tl_pose_t *pose, tl_point_t *pts, uint32_t cap, uint32_t *n,
                           char *msg, size_t msg_len)
{
    run_ctx_t *c = (run_ctx_t *)ctx;
    tl_depth_view_t v;
    tl_depth_opts_t o;
    memset(&v, 0, sizeof v);
    v.width = depth->width;
    v.height = depth->height;
    v.stride = depth->stride;
    v.kind = TL_DEPTH_U16;
    v.data = depth->data;
    v.units_per_metre = scale;
    tl_depth_opts_default(&o);
    return tl_depth_to_points(&v, cfg, pose, &o, c->labeler, pts, cap, n, msg, msg_len);
}

static void print_summary(const run_args_t *a, const tl_run_config_t *cfg,
                          const tl_run_stats_t *s)
{
    char counts[512];
    if (a->quiet)
        return;
    printf("run: %u frames stepped, %u published, %u dropped, %u without a pose "
           "(%u interpolated, %u held)%s\n",
           (unsigned)s->frames, (unsigned)s->published, (unsigned)s->dropped,
           (unsigned)s->no_pose, (unsigned)s->interpolated, (unsigned)s->held,
           s->stopped_by_signal ? "; stopped by a signal" : "");
    if (cfg->log_path[0])
        printf("log: %s: %u frames\n", cfg->log_path, (unsigned)s->log_frames);
    if (cfg->have_gps)
        printf("gps: %s; %u epochs, %u fixes kept, gated: quality %u, satellites %u, hdop %u; "
               "%u attitudes; %u unplugs, %u reconnects\n",
               tl_nmea_counts_format(&s->gps.counts, counts, sizeof counts),
               (unsigned)s->gps.epochs, (unsigned)s->gps.fixes, (unsigned)s->gps.gated_quality,
               (unsigned)s->gps.gated_satellites, (unsigned)s->gps.gated_hdop,
               (unsigned)s->gps.attitudes, (unsigned)s->gps.unplugs,
               (unsigned)s->gps.reconnects);
    if (cfg->have_bumpers)
        printf("bumpers: %u CAN frames (%u bumper, %u ignored, %u bad), %u bumps; "
               "%llu error frames, %llu overflow drops\n",
               (unsigned)s->bumpers.frames, (unsigned)s->bumpers.bumper_frames,
               (unsigned)s->bumpers.ignored, (unsigned)s->bumpers.bad, (unsigned)s->bumps,
               (unsigned long long)s->bumpers.can.error_frames,
               (unsigned long long)s->bumpers.can.drops);
    if (cfg->range == TL_RANGE_POINTS)
        printf("range: %u datagrams, %u sets (%u used, %u stale, %u incomplete), %u bad%s%s\n",
               (unsigned)s->points.datagrams, (unsigned)s->points.sets,
               (unsigned)s->points.used, (unsigned)s->points.stale,
               (unsigned)s->points.incomplete, (unsigned)s->points.bad,
               s->points.bad ? ": " : "", s->points.first_bad);
    if (cfg->range == TL_RANGE_DEPTH)
        printf("range: %u depth frames\n", (unsigned)s->depth_frames);
    if (s->camera_end[0])
        printf("camera: %s\n", s->camera_end);
}

int tl_cmd_run(int argc, char **argv)
{
    run_args_t a;
    run_ctx_t ctx;
    tl_run_config_t *cfg;
    tl_run_hooks_t hooks;
    tl_run_stats_t stats;
    tl_state_t *state;
    tl_output_t *out;
    struct sigaction sa;
    char msg[1024];
    int rc = run_args(argc, argv, &a);
    if (rc != 0)
        return rc < 0 ? TL_EXIT_OK : rc;

    cfg = (tl_run_config_t *)malloc(sizeof *cfg);
    state = (tl_state_t *)malloc(sizeof *state);
    out = (tl_output_t *)malloc(sizeof *out);
    ctx.labeler = (tl_labeler_t *)malloc(sizeof *ctx.labeler);
    ctx.a = &a;
    if (!cfg || !state || !out || !ctx.labeler) {
        fprintf(stderr, "travlearn run: out of memory\n");
        rc = TL_EXIT_FAIL;
        goto done;
    }
    tl_labeler_init(ctx.labeler);
    tl_run_config_default(cfg);
    if (tl_run_config_read(a.config, cfg, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "travlearn run: %s\n", msg);
        rc = TL_EXIT_FAIL;
        goto done;
    }
    if (a.log)
        snprintf(cfg->log_path, sizeof cfg->log_path, "%s", a.log);
    if (a.frames)
        cfg->max_frames = a.frames;
    if (a.duration > 0)
        cfg->duration_s = a.duration;

    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
    memset(&hooks, 0, sizeof hooks);
    hooks.on_frame = on_frame;
    hooks.on_event = on_event;
    hooks.ctx = &ctx;
    hooks.depth_to_points = depth_to_points;
    hooks.depth_ctx = &ctx;
    hooks.stop = &run_stop;
    rc = tl_run(cfg, &hooks, state, out, &stats, msg, sizeof msg);
    print_summary(&a, cfg, &stats);
    if (a.stats && stats.frames)
        printf("loop: %ux%u at %.1f Hz: latency median_ms=%.3f max_ms=%.3f; published "
               "median_ms=%.3f max_ms=%.3f; tl_step median_ms=%.3f max_ms=%.3f; gps wait "
               "median_ms=%.3f; outside tl_step %.1f%% of the frame period\n",
               (unsigned)cfg->core.image_width, (unsigned)cfg->core.image_height,
               1000.0 / stats.frame_period_ms, (double)stats.latency_median_ns / 1e6,
               (double)stats.latency_max_ns / 1e6, (double)stats.publish_median_ns / 1e6,
               (double)stats.publish_max_ns / 1e6, (double)stats.step_median_ns / 1e6,
               (double)stats.step_max_ns / 1e6, (double)stats.wait_median_ns / 1e6,
               100.0 * stats.outside_step_share);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn run: %s\n", msg);
        rc = TL_EXIT_FAIL;
    } else {
        rc = TL_EXIT_OK;
    }
done:
    free(cfg);
    free(state);
    free(out);
    free(ctx.labeler);
    return rc;
}
