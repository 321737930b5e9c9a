/*
 * `travlearn bench`: times tl_step on synthetic frames with a full model
 * table and prints per-stage and per-frame figures. A benchmark, not a
 * test: it prints numbers and never fails on them.
 *
 * Each frame is a mosaic of blocks of random colour and texture, with range
 * points on a 4-pixel grid, each block's points in a cell of its own, so
 * every frame creates (and, once the table is full, evicts) models: the
 * worst case for learning and for matching.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "travlearn/core.h"
#include "commands.h"
#include "common/cli_tables.h"

#define TL_BENCH_BLOCK 20u
#define TL_BENCH_GRID 4u

typedef struct {
    double stage_ms[TL_STAGE_COUNT];
    double t_last;
    int stage;
} tl_bench_timer_t;

static double tl_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static void tl_bench_hook(void *ctx, tl_stage_t s)
{
    tl_bench_timer_t *t = ctx;
    double now = tl_now_ms();
    if (t->stage >= 0) {
        t->stage_ms[t->stage] += now - t->t_last;
    }
    t->stage = s == TL_STAGE_DONE ? -1 : (int)s;
    t->t_last = now;
}

static uint32_t tl_bench_rand(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

/* Paint frame k and its points; returns the number of points. */
static uint32_t tl_bench_frame(uint8_t *rgb, uint32_t w, uint32_t h, uint32_t k, tl_point_t *pts,
                               uint32_t max_pts)
{
    uint32_t seed = 0x9e3779b9u ^ (k * 2654435761u), bx, by, x, y, n = 0;
    uint32_t cols = w / TL_BENCH_BLOCK;
    for (by = 0; by * TL_BENCH_BLOCK < h; by++) {
        for (bx = 0; bx * TL_BENCH_BLOCK < w; bx++) {
            uint32_t base_r = tl_bench_rand(&seed) & 0xFF, base_g = tl_bench_rand(&seed) & 0xFF;
            uint32_t base_b = tl_bench_rand(&seed) & 0xFF, amp = 1u + (tl_bench_rand(&seed) & 63u);
            uint8_t label = (tl_bench_rand(&seed) & 1u) ? TL_LABEL_GROUND : TL_LABEL_OBSTACLE;
            int32_t cell = (int32_t)((k * 1000u + by * cols + bx) % 150u) - 75;
            for (y = by * TL_BENCH_BLOCK; y < (by + 1u) * TL_BENCH_BLOCK && y < h; y++) {
                for (x = bx * TL_BENCH_BLOCK; x < (bx + 1u) * TL_BENCH_BLOCK && x < w; x++) {
                    uint8_t *p = rgb + ((size_t)y * w + x) * 3u;
                    uint32_t noise = tl_bench_rand(&seed) % amp;
                    p[0] = (uint8_t)((base_r + noise) & 0xFF);
                    p[1] = (uint8_t)((base_g + noise) & 0xFF);
                    p[2] = (uint8_t)((base_b + noise / 2u) & 0xFF);
                    if (x % TL_BENCH_GRID == 0u && y % TL_BENCH_GRID == 0u && n < max_pts) {
                        tl_point_t *q = &pts[n++];
                        memset(q, 0, sizeof(*q));
                        q->u = (uint16_t)x;
                        q->v = (uint16_t)y;
                        q->label = label;
                        q->x_mm = cell * TL_CELL_MM + 100;
                        q->y_mm = (int32_t)(by + 10u * (k % 5u)) * TL_CELL_MM - 2000;
                        q->z_mm = label == TL_LABEL_OBSTACLE ? 400 : 0;
                    }
                }
            }
        }
    }
    return n;
}

static int tl_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static double tl_median(double *v, uint32_t n)
{
    qsort(v, n, sizeof(double), tl_cmp_double);
    return n % 2u ? v[n / 2u] : (v[n / 2u - 1u] + v[n / 2u]) / 2.0;
}

static double tl_min(const double *v, uint32_t n)
{
    double m = v[0];
    uint32_t i;
    for (i = 1; i < n; i++) {
        m = v[i] < m ? v[i] : m;
    }
    return m;
}

static const char *const tl_stage_names[TL_STAGE_COUNT] = {
    "scroll", "learn", "experience", "features", "match", "smooth", "project", "output", "done"};

/* The timed steps go through this function, called through a volatile
 * pointer so that it is never inlined: scripts/callgrind.sh counts
 * instructions with --toggle-collect=tl_bench_timed_step, which leaves out
 * the warm-up and the painting of frames. */
int tl_bench_timed_step(tl_state_t *st, const tl_frame_t *f, tl_output_t *out);
int tl_bench_timed_step(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    return tl_step(st, f, out);
}
static int (*volatile tl_bench_step_fn)(tl_state_t *, const tl_frame_t *,
                                        tl_output_t *) = tl_bench_timed_step;

/* What one size gives, per round: the median frame and each stage's mean. */
typedef struct {
    uint32_t rounds, frames;
    double *frame_ms;                   /* rounds * frames */
    double *round_median;               /* rounds */
    double *stage_mean;                 /* rounds * TL_STAGE_DONE */
    /* each stage's time in its fastest frame: on a shared machine the
     * frames that ran without being preempted */
    double stage_fastest[TL_STAGE_DONE];
} tl_bench_result_t;

typedef struct {
    uint16_t w, h;
    int whole_image;                    /* classify every row (all windows) */
} tl_bench_setup_t;

/* Warm up (fill the model table), then `rounds` rounds of `frames` timed
 * steps of the same frames; round r times frames warm .. warm + frames - 1
 * again, so every round does the same work. */
static int tl_bench_run(const tl_bench_setup_t *su, tl_state_t *st, tl_output_t *out,
                        tl_bench_result_t *res, uint32_t *warm_out)
{
    const uint16_t w = su->w, h = su->h;
    tl_config_t cfg;
    tl_frame_t f;
    tl_bench_timer_t timer;
    uint32_t max_pts = (uint32_t)w * h / (TL_BENCH_GRID * TL_BENCH_GRID) + 1u, k, r, warm = 0;
    uint8_t *rgb = malloc((size_t)w * h * 3u);
    tl_point_t *pts = malloc(sizeof(tl_point_t) * max_pts);
    int err, s;
    if (rgb == NULL || pts == NULL) {
        free(rgb);
        free(pts);
        fprintf(stderr, "bench: out of memory\n");
        return -1;
    }
    tl_config_default(&cfg);
    /* Same 90 degree field of view at every size; classify the whole image
     * below the horizon (or all of it). */
    cfg.image_width = w;
    cfg.image_height = h;
    cfg.fx_milli = cfg.fy_milli = (int32_t)w * 500;
    cfg.cx_milli = (int32_t)w * 500;
    cfg.cy_milli = (int32_t)h * 500;
    cfg.remove_singletons = 1;
    if (su->whole_image) {
        cfg.horizon_margin_px = (int16_t)h;
    }
    err = tl_init(st, &cfg);
    if (err != TL_OK) {
        const char *field = NULL;
        (void)tl_config_check(&cfg, &field);
        fprintf(stderr, "travlearn bench: %ux%u: tl_init: %s%s%s\n", w, h, tl_strerror(err),
                field ? ": field " : "", field ? field : "");
        free(rgb);
        free(pts);
        return -1;
    }
    memset(&f, 0, sizeof(f));
    f.image.width = w;
    f.image.height = h;
    f.image.stride = (uint32_t)w * 3u;
    f.image.data = rgb;
    f.points = pts;
    /* Fill the model table first. */
    while (tl_model_count(st) < TL_MAX_MODELS && warm < 1000u) {
        f.n_points = tl_bench_frame(rgb, w, h, warm, pts, max_pts);
        f.pose.x_mm = (int32_t)warm * 50;
        tl_step(st, &f, out);
        warm++;
    }
    tl_set_stage_hook(st, tl_bench_hook, &timer);
    for (r = 0; r < res->rounds; r++) {
        double *ms = &res->frame_ms[(size_t)r * res->frames];
        memset(&timer, 0, sizeof(timer));
        timer.stage = -1;
        for (k = 0; k < res->frames; k++) {
            double t0, before[TL_STAGE_DONE];
            memcpy(before, timer.stage_ms, sizeof(before));
            f.n_points = tl_bench_frame(rgb, w, h, warm + k, pts, max_pts);
            f.pose.x_mm = (int32_t)(warm + k) * 50;
            f.t_ns = (uint64_t)(warm + k) * 100000000ull;
            t0 = tl_now_ms();
            err = tl_bench_step_fn(st, &f, out);
            ms[k] = tl_now_ms() - t0;
            for (s = 0; s < TL_STAGE_DONE; s++) {
                double d = timer.stage_ms[s] - before[s];
                if ((r == 0u && k == 0u) || d < res->stage_fastest[s]) {
                    res->stage_fastest[s] = d;
                }
            }
            if (err != TL_OK) {
                fprintf(stderr, "bench: tl_step: %s\n", tl_strerror(err));
                tl_set_stage_hook(st, NULL, NULL);
                free(rgb);
                free(pts);
                return -1;
            }
        }
        for (s = 0; s < TL_STAGE_DONE; s++) {
            res->stage_mean[r * TL_STAGE_DONE + (uint32_t)s] = timer.stage_ms[s] / res->frames;
        }
        {
            double *tmp = malloc(sizeof(double) * res->frames);
            if (tmp == NULL) {
                fprintf(stderr, "bench: out of memory\n");
                free(rgb);
                free(pts);
                return -1;
            }
            memcpy(tmp, ms, sizeof(double) * res->frames);
            res->round_median[r] = tl_median(tmp, res->frames);
            free(tmp);
        }
    }
    tl_set_stage_hook(st, NULL, NULL);
    *warm_out = warm;
    free(rgb);
    free(pts);
    return 0;
}

static int tl_bench_alloc(tl_bench_result_t *res, uint32_t rounds, uint32_t frames)
{
    res->rounds = rounds;
    res->frames = frames;
    res->frame_ms = malloc(sizeof(double) * rounds * frames);
    res->round_median = malloc(sizeof(double) * rounds);
    res->stage_mean = malloc(sizeof(double) * rounds * TL_STAGE_DONE);
    return res->frame_ms && res->round_median && res->stage_mean ? 0 : -1;
}

static void tl_bench_free(tl_bench_result_t *res)
{
    free(res->frame_ms);
    free(res->round_median);
    free(res->stage_mean);
}

/* min and median over rounds of stage s (or of the round medians, s < 0) */
static void tl_bench_minmed(const tl_bench_result_t *res, int s, double *mn, double *med)
{
    double *v = calloc(res->rounds, sizeof(double));
    uint32_t r;
    if (v == NULL) {
        *mn = *med = 0.0;
        return;
    }
    for (r = 0; r < res->rounds; r++) {
        v[r] = s < 0 ? res->round_median[r] : res->stage_mean[r * TL_STAGE_DONE + (uint32_t)s];
    }
    *mn = tl_min(v, res->rounds);
    *med = tl_median(v, res->rounds);
    free(v);
}

static int tl_bench_size(uint16_t w, uint16_t h, uint32_t rounds, uint32_t frames, int whole_too,
                         tl_state_t *st, tl_output_t *out)
{
    tl_bench_setup_t su;
    tl_bench_result_t res, whole;
    uint32_t warm = 0, windows, models, n_all = rounds * frames;
    double mn, med, all_med, worst, wmn, wmed;
    int s, rc = -1;
    memset(&res, 0, sizeof(res));
    memset(&whole, 0, sizeof(whole));
    su.w = w;
    su.h = h;
    su.whole_image = 0;
    if (tl_bench_alloc(&res, rounds, frames) != 0 || tl_bench_alloc(&whole, rounds, frames) != 0) {
        fprintf(stderr, "bench: out of memory\n");
        goto done;
    }
    if (tl_bench_run(&su, st, out, &res, &warm) != 0) {
        goto done;
    }
    windows = (uint32_t)out->win_cols * out->win_rows;
    models = tl_model_count(st);
    printf("%ux%u: %u models, %u windows, %u points/frame, warm-up %u frames\n", w, h, models,
           windows, out->points_used + out->points_unlabelled + out->points_off_image +
                        out->points_off_map, warm);
    if (models < TL_MAX_MODELS) {
        /* small frames have too few blocks to fill the table in the warm-up */
        printf("  note: the model table is not full (%u of %u): matching is cheaper than the "
               "worst case\n",
               models, (unsigned)TL_MAX_MODELS);
    }
    printf("  %-11s %9s %9s %9s   (ms/frame: min and median over %u rounds of each round's\n"
           "  %-11s %9s %9s %9s    mean; fastest: the stage in its fastest frame)\n",
           "stage", "min", "median", "fastest", rounds, "", "", "", "");
    for (s = 0; s < TL_STAGE_DONE; s++) {
        tl_bench_minmed(&res, s, &mn, &med);
        printf("  %-11s %9.3f %9.3f %9.3f ms/frame\n", tl_stage_names[s], mn, med,
               res.stage_fastest[s]);
    }
    tl_bench_minmed(&res, -1, &mn, &med);
    all_med = tl_median(res.frame_ms, n_all); /* sorts frame_ms */
    printf("  %-11s %9.3f %9.3f %9.3f ms (each round's median frame; the fastest frame)\n", "step",
           mn, med, res.frame_ms[0]);
    worst = res.frame_ms[n_all - 1u];
    printf("  worst frame %.3f ms = %.2f x the median of all %u frames\n", worst,
           all_med > 0.0 ? worst / all_med : 0.0, n_all);
    /* The same frames with every image row classified: the window features
     * of all the image's windows. */
    if (whole_too) {
        su.whole_image = 1;
        if (tl_bench_run(&su, st, out, &whole, &warm) != 0) {
            goto done;
        }
        tl_bench_minmed(&whole, TL_STAGE_FEATURES, &wmn, &wmed);
        printf("  features of the whole image (%u windows): %.3f min, %.3f median, %.3f fastest "
               "ms/frame\n",
               (unsigned)out->win_cols * out->win_rows, wmn, wmed,
               whole.stage_fastest[TL_STAGE_FEATURES]);
    }
    printf("size=%ux%u median_ms=%.3f max_ms=%.3f min_round_median_ms=%.3f\n", w, h, all_med, worst,
           mn);
    rc = 0;
done:
    tl_bench_free(&res);
    tl_bench_free(&whole);
    return rc;
}

static void tl_bench_print_load(void)
{
    /* The first three fields of /proc/loadavg, as the kernel wrote them. */
    FILE *fp = fopen("/proc/loadavg", "r");
    char line[128];
    size_t n = 0, fields = 0;
    if (fp == NULL) {
        return;
    }
    if (fgets(line, sizeof line, fp) != NULL) {
        while (line[n] != '\0' && line[n] != '\n' && !(line[n] == ' ' && ++fields == 3)) {
            n++;
        }
        line[n] = '\0';
        printf("machine: load average %s (other processes share the cores)\n", line);
    }
    fclose(fp);
}

int tl_cmd_bench(int argc, char **argv)
{
    uint16_t sizes[3][2] = {{320, 240}, {640, 480}, {1280, 720}};
    uint32_t frames, rounds;
    int i, rc, n_sizes = 3, whole_too;
    tl_cli_args_t args;
    tl_state_t *st;
    tl_output_t *out;
    rc = tl_cli_start(&tl_cli_bench, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO) {
        return TL_CLI_EXIT(rc);
    }
    frames = (uint32_t)args.v[TL_BENCH_FRAMES].u;
    rounds = (uint32_t)args.v[TL_BENCH_ROUNDS].u;
    whole_too = !tl_cli_given(&args, TL_BENCH_NO_WHOLE);
    if (tl_cli_given(&args, TL_BENCH_SIZE)) {
        unsigned long w = 0, h = 0;
        char *end = NULL;
        const char *size = tl_cli_text(&args, TL_BENCH_SIZE);
        /* within the capacity (the buffers); the core's tl_init judges the
         * rest. strtoul, not sscanf: a number too large is refused, not wrapped. */
        if (size[0] >= '0' && size[0] <= '9') {
            w = strtoul(size, &end, 10);
            if ((*end == 'x' || *end == 'X') && end[1] >= '0' && end[1] <= '9')
                h = strtoul(end + 1, &end, 10);
        }
        if (h < 1 || *end != '\0' || w < 1 || w > TL_MAX_IMAGE_W || h > TL_MAX_IMAGE_H) {
            tl_cli_usage_error(&tl_cli_bench, "--size needs WxH within 16x16..%ux%u, not '%s'",
                               (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H, size);
            return TL_EXIT_USAGE;
        }
        sizes[0][0] = (uint16_t)w;
        sizes[0][1] = (uint16_t)h;
        n_sizes = 1;
    }
    st = malloc(sizeof(*st));
    out = malloc(sizeof(*out));
    if (st == NULL || out == NULL) {
        free(st);
        free(out);
        fprintf(stderr, "bench: out of memory\n");
        return TL_EXIT_FAIL;
    }
    printf("travlearn %s bench: %u rounds of %u timed frames per size, one core\n",
           TL_VERSION_STRING, rounds, frames);
    tl_bench_print_load();
    printf("sizeof(tl_state_t) = %zu bytes (budget %u), sizeof(tl_output_t) = %zu bytes\n",
           sizeof(tl_state_t), (unsigned)TL_STATE_BUDGET_BYTES, sizeof(tl_output_t));
    for (i = 0; i < n_sizes; i++) {
        if (args.verbosity > 0) {
            fprintf(stderr, "travlearn bench: timing %ux%u, %u rounds of %u frames\n",
                    sizes[i][0], sizes[i][1], rounds, frames);
        }
        if (tl_bench_size(sizes[i][0], sizes[i][1], rounds, frames, whole_too, st, out) != 0) {
            free(st);
            free(out);
            return TL_EXIT_FAIL;
        }
    }
    tl_bench_print_load();
    free(st);
    free(out);
    return TL_EXIT_OK;
}
