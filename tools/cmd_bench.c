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

static int tl_bench_size(uint16_t w, uint16_t h, uint32_t frames, tl_state_t *st, tl_output_t *out,
                         double *median, double *max)
{
    tl_config_t cfg;
    tl_frame_t f;
    tl_bench_timer_t timer;
    uint32_t max_pts = (uint32_t)w * h / (TL_BENCH_GRID * TL_BENCH_GRID) + 1u, k, warm = 0;
    uint8_t *rgb = malloc((size_t)w * h * 3u);
    tl_point_t *pts = malloc(sizeof(tl_point_t) * max_pts);
    double *ms = malloc(sizeof(double) * frames);
    int err, s;
    if (rgb == NULL || pts == NULL || ms == NULL) {
        free(rgb);
        free(pts);
        free(ms);
        fprintf(stderr, "bench: out of memory\n");
        return -1;
    }
    tl_config_default(&cfg);
    /* Same 90 degree field of view at every size; classify the whole image
     * below the horizon. */
    cfg.image_width = w;
    cfg.image_height = h;
    cfg.fx_milli = cfg.fy_milli = (int32_t)w * 500;
    cfg.cx_milli = (int32_t)w * 500;
    cfg.cy_milli = (int32_t)h * 500;
    cfg.remove_singletons = 1;
    err = tl_init(st, &cfg);
    if (err != TL_OK) {
        const char *field = NULL;
        (void)tl_config_check(&cfg, &field);
        fprintf(stderr, "travlearn bench: %ux%u: tl_init: %s%s%s\n", w, h, tl_strerror(err),
                field ? ": field " : "", field ? field : "");
        free(rgb);
        free(pts);
        free(ms);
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
    memset(&timer, 0, sizeof(timer));
    timer.stage = -1;
    tl_set_stage_hook(st, tl_bench_hook, &timer);
    for (k = 0; k < frames; k++) {
        double t0;
        f.n_points = tl_bench_frame(rgb, w, h, warm + k, pts, max_pts);
        f.pose.x_mm = (int32_t)(warm + k) * 50;
        f.t_ns = (uint64_t)(warm + k) * 100000000ull;
        t0 = tl_now_ms();
        err = tl_bench_step_fn(st, &f, out);
        ms[k] = tl_now_ms() - t0;
        if (err != TL_OK) {
            fprintf(stderr, "bench: tl_step: %s\n", tl_strerror(err));
            break;
        }
    }
    tl_set_stage_hook(st, NULL, NULL);
    qsort(ms, frames, sizeof(double), tl_cmp_double);
    *median = ms[frames / 2u];
    *max = ms[frames - 1u];
    printf("%ux%u: %u models, %u windows, %u points/frame, warm-up %u frames\n", w, h,
           tl_model_count(st), (unsigned)out->win_cols * out->win_rows, f.n_points, warm);
    if (tl_model_count(st) < TL_MAX_MODELS) {
        /* small frames have too few blocks to fill the table in the warm-up */
        printf("  note: the model table is not full (%u of %u): matching is cheaper than the "
               "worst case\n",
               tl_model_count(st), (unsigned)TL_MAX_MODELS);
    }
    for (s = 0; s < TL_STAGE_DONE; s++) {
        printf("  %-11s %8.3f ms/frame (mean)\n", tl_stage_names[s], timer.stage_ms[s] / frames);
    }
    free(rgb);
    free(pts);
    free(ms);
    return 0;
}

int tl_cmd_bench(int argc, char **argv)
{
    uint16_t sizes[3][2] = {{320, 240}, {640, 480}, {1280, 720}};
    double med[3], mx[3];
    uint32_t frames;
    int i, rc, n_sizes = 3;
    tl_cli_args_t args;
    tl_state_t *st;
    tl_output_t *out;
    rc = tl_cli_start(&tl_cli_bench, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO) {
        return TL_CLI_EXIT(rc);
    }
    frames = (uint32_t)args.v[TL_BENCH_FRAMES].u;
    if (tl_cli_given(&args, TL_BENCH_SIZE)) {
        unsigned w = 0, h = 0;
        char extra;
        const char *size = tl_cli_text(&args, TL_BENCH_SIZE);
        /* within the capacity (the buffers); the core's tl_init judges the rest */
        if (sscanf(size, "%ux%u%c", &w, &h, &extra) != 2 || w < 1 || h < 1 ||
            w > TL_MAX_IMAGE_W || h > TL_MAX_IMAGE_H) {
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
    printf("travlearn %s bench: %u timed frames per size, one core\n", TL_VERSION_STRING, frames);
    printf("sizeof(tl_state_t) = %zu bytes (budget %u), sizeof(tl_output_t) = %zu bytes\n",
           sizeof(tl_state_t), (unsigned)TL_STATE_BUDGET_BYTES, sizeof(tl_output_t));
    for (i = 0; i < n_sizes; i++) {
        if (args.verbosity > 0) {
            fprintf(stderr, "travlearn bench: timing %ux%u, %u frames\n", sizes[i][0],
                    sizes[i][1], frames);
        }
        if (tl_bench_size(sizes[i][0], sizes[i][1], frames, st, out, &med[i], &mx[i]) != 0) {
            free(st);
            free(out);
            return TL_EXIT_FAIL;
        }
    }
    for (i = 0; i < n_sizes; i++) {
        printf("size=%ux%u median_ms=%.3f max_ms=%.3f\n", sizes[i][0], sizes[i][1], med[i], mx[i]);
    }
    free(st);
    free(out);
    return TL_EXIT_OK;
}
