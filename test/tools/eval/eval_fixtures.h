/*
 * What the evaluation's suites (check_eval_*.c) share: classified grids,
 * scratch paths, reading a file the evaluation wrote, and the crafted frame
 * with known outcomes.
 */
#ifndef TL_EVAL_FIXTURES_H
#define TL_EVAL_FIXTURES_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tl_check.h"
#include "travlearn/port.h"

#include "eval/eval.h"

static inline tl_output_t *new_output(void)
{
    tl_output_t *o = calloc(1, sizeof *o);
    ck_assert_ptr_nonnull(o);
    return o;
}

/* A classified grid from strings of G / O / . (unknown), one per row. */
static inline void set_grid(tl_output_t *o, uint16_t window, uint16_t top,
                            const char *const rows[], uint16_t n_rows)
{
    uint16_t r, c;
    o->window = window;
    o->win_top = top;
    o->win_rows = n_rows;
    o->win_cols = (uint16_t)strlen(rows[0]);
    /* an image the grid tiles exactly */
    o->image_width = (uint16_t)(o->win_cols * window);
    o->image_height = (uint16_t)(top + n_rows * window);
    for (r = 0; r < n_rows; r++)
        for (c = 0; c < o->win_cols; c++) {
            tl_window_t *w = &o->windows[r * o->win_cols + c];
            char ch = rows[r][c];
            w->cls = ch == 'G' ? TL_CLASS_GROUND : ch == 'O' ? TL_CLASS_OBSTACLE : TL_CLASS_UNKNOWN;
            w->model = ch == '.' ? TL_NO_MODEL : (uint16_t)(r * 10 + c);
            w->distance = (uint32_t)(r * 1000 + c);
        }
}

/* A text file the evaluation wrote, whole (free() it). */
static inline char *slurp(const char *path)
{
    const tl_read_opts_t opt = {
        .max_bytes = (size_t)64u << 20, .allow_nul = 0, .what = "text output"};
    char *buf = NULL, msg[300];
    size_t len = 0;
    int rc = tl_read_file(path, &opt, &buf, &len, msg, sizeof msg);
    ck_assert_msg(rc == TL_OK, "%s", msg);
    return buf;
}

static inline void tmp_path(char *buf, size_t len, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(buf, len, "%s/tl_check_eval_%ld_%s", dir && *dir ? dir : "/tmp", (long)getpid(),
             name);
}

/* The crafted frame: a 64 x 40 image, 16-pixel windows from row 8 down.
 *     row 0 (y  8..23): G G O .
 *     row 1 (y 24..39): G O O G           */
static const char *const crafted_rows[] = {"GGO.", "GOOG"};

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
static inline tl_eval_log_t *crafted_log(tl_eval_run_t *run, const char *name)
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

#endif
