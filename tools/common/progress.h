/*
 * A progress bar on stderr for long jobs. It appears only when stderr is a
 * terminal and the job has run for more than a second, redraws at most ten
 * times a second, and erases itself at the end, so logs, pipes and quick
 * runs never see it.
 */
#ifndef TRAVLEARN_TOOLS_PROGRESS_H
#define TRAVLEARN_TOOLS_PROGRESS_H

#include <stdint.h>

typedef struct {
    int enabled;                /* stderr is a terminal (and not disabled) */
    int shown;                  /* the bar is on screen */
    double start_s, last_draw_s;
    uint64_t total;
    const char *label;
} tl_progress_t;

/* Start a job of `total` units (0 = unknown: a counter is shown instead of a
 * bar). `enable` 0 disables the bar (e.g. when stdout shares the terminal). */
void tl_progress_begin(tl_progress_t *p, const char *label, uint64_t total, int enable);
/* `done` units finished. */
void tl_progress_update(tl_progress_t *p, uint64_t done);
/* Erase the bar (if shown) so normal output can follow; it comes back on
 * the next update. */
void tl_progress_clear(tl_progress_t *p);
/* Erase the bar for good. */
void tl_progress_end(tl_progress_t *p);

/* 1 if stdout is a terminal. */
int tl_progress_isatty_stdout(void);

#endif /* TRAVLEARN_TOOLS_PROGRESS_H */
