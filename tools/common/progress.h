/*
 * A progress bar on stderr for long jobs, with counts, the time so far and
 * an estimate of the time left:
 *   replay [##########..............]  42% 4.2/10.0 MB  0:12  ETA 0:17
 * It appears only when stderr is a terminal (and TL_NO_PROGRESS is unset
 * or 0) and the job has run for more than a second, redraws at most ten
 * times a second, and erases itself at the end, so logs, pipes and quick
 * runs never see it.
 */
#ifndef TRAVLEARN_TOOLS_PROGRESS_H
#define TRAVLEARN_TOOLS_PROGRESS_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    int enabled;                /* stderr is a terminal (and not disabled) */
    int shown;                  /* the bar is on screen */
    double start_s, last_draw_s;
    uint64_t total;
    const char *label;
    const char *unit;           /* of the counts ("frames"; "bytes" shows MB), or NULL */
} tl_progress_t;

/* Start a job of `total` units (0 = unknown: a counter is shown instead of a
 * bar). `enable` 0 disables the bar (e.g. when stdout shares the terminal). */
void tl_progress_begin(tl_progress_t *p, const char *label, uint64_t total, int enable);
/* The unit of the counts (kept, not copied), after begin. */
void tl_progress_unit(tl_progress_t *p, const char *unit);
/* `done` units finished. */
void tl_progress_update(tl_progress_t *p, uint64_t done);
/* Erase the bar (if shown) so normal output can follow; it comes back on
 * the next update. */
void tl_progress_clear(tl_progress_t *p);
/* Erase the bar for good. */
void tl_progress_end(tl_progress_t *p);

/* The bar's text for `done` of `total` (0: unknown, a count instead)
 * after elapsed_s seconds; the time left assumes the rate so far. */
void tl_progress_format(char *buf, size_t len, const char *label, uint64_t done, uint64_t total,
                        const char *unit, double elapsed_s);

/* 1 if stdout is a terminal. */
int tl_progress_isatty_stdout(void);

#endif /* TRAVLEARN_TOOLS_PROGRESS_H */
