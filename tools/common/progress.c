/* Progress bar on stderr (see progress.h). */
#define _POSIX_C_SOURCE 200809L

#include "progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#define BAR_WIDTH 30
#define DELAY_S 1.0      /* quick jobs never show a bar */
#define REDRAW_S 0.1

static double now_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + (double)ts.tv_nsec / 1e9;
}

int tl_progress_isatty_stdout(void) { return isatty(STDOUT_FILENO) == 1; }

void tl_progress_begin(tl_progress_t *p, const char *label, uint64_t total, int enable)
{
    const char *off = getenv("TL_NO_PROGRESS");
    p->enabled = enable && isatty(STDERR_FILENO) == 1 && !(off && *off && *off != '0');
    p->shown = 0;
    p->start_s = p->enabled ? now_s() : 0.0;
    p->last_draw_s = 0.0;
    p->total = total;
    p->label = label ? label : "";
}

void tl_progress_update(tl_progress_t *p, uint64_t done)
{
    double t;
    if (!p->enabled)
        return;
    t = now_s();
    if (t - p->start_s < DELAY_S || (p->shown && t - p->last_draw_s < REDRAW_S))
        return;
    p->last_draw_s = t;
    p->shown = 1;
    if (p->total > 0) {
        char bar[BAR_WIDTH + 1];
        uint64_t d = done > p->total ? p->total : done;
        unsigned fill = (unsigned)((d * BAR_WIDTH) / p->total), i;
        unsigned pct = (unsigned)((d * 100u) / p->total);
        for (i = 0; i < BAR_WIDTH; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[BAR_WIDTH] = '\0';
        fprintf(stderr, "\r%s [%s] %3u%% %.0fs\033[K", p->label, bar, pct, t - p->start_s);
    } else {
        fprintf(stderr, "\r%s %llu %.0fs\033[K", p->label, (unsigned long long)done,
                t - p->start_s);
    }
    fflush(stderr);
}

void tl_progress_clear(tl_progress_t *p)
{
    if (!p->enabled || !p->shown)
        return;
    fputs("\r\033[K", stderr);
    fflush(stderr);
    p->shown = 0;
}

void tl_progress_end(tl_progress_t *p)
{
    tl_progress_clear(p);
    p->enabled = 0;
}
