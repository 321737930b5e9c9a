/* Progress bar on stderr (see progress.h). */
#define _POSIX_C_SOURCE 200809L

#include "progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define BAR_WIDTH 24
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
    p->unit = NULL;
}

void tl_progress_unit(tl_progress_t *p, const char *unit) { p->unit = unit; }

/* "1:05" or "1:02:05". */
static void clock_text(double s, char *buf, size_t len)
{
    unsigned long t = s > 0.0 ? (unsigned long)(s + 0.5) : 0ul;
    if (t >= 3600ul)
        snprintf(buf, len, "%lu:%02lu:%02lu", t / 3600ul, t / 60ul % 60ul, t % 60ul);
    else
        snprintf(buf, len, "%lu:%02lu", t / 60ul, t % 60ul);
}

/* A count in its unit: bytes as MB, anything else as it is. */
static void count_text(uint64_t n, const char *unit, int with_unit, char *buf, size_t len)
{
    if (unit != NULL && strcmp(unit, "bytes") == 0)
        snprintf(buf, len, "%.1f%s", (double)n / 1e6, with_unit ? " MB" : "");
    else
        snprintf(buf, len, "%llu%s%s", (unsigned long long)n, with_unit && unit ? " " : "",
                 with_unit && unit ? unit : "");
}

void tl_progress_format(char *buf, size_t len, const char *label, uint64_t done, uint64_t total,
                        const char *unit, double elapsed_s)
{
    char el[32], eta[32], a[48], b[48];
    clock_text(elapsed_s, el, sizeof el);
    if (total > 0) {
        char bar[BAR_WIDTH + 1];
        uint64_t d = done > total ? total : done;
        unsigned fill = (unsigned)((d * BAR_WIDTH) / total), i;
        unsigned pct = (unsigned)((d * 100u) / total);
        for (i = 0; i < BAR_WIDTH; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[BAR_WIDTH] = '\0';
        count_text(d, unit, 0, a, sizeof a);
        count_text(total, unit, 1, b, sizeof b);
        /* the rate so far, for what is left */
        if (d > 0 && d < total)
            clock_text(elapsed_s * (double)(total - d) / (double)d, eta, sizeof eta);
        else
            snprintf(eta, sizeof eta, d >= total ? "0:00" : "?");
        snprintf(buf, len, "%s [%s] %3u%% %s/%s  %s  ETA %s", label, bar, pct, a, b, el, eta);
    } else {
        count_text(done, unit, 1, a, sizeof a);
        snprintf(buf, len, "%s %s  %s", label, a, el);
    }
}

void tl_progress_update(tl_progress_t *p, uint64_t done)
{
    char line[200];
    double t;
    if (!p->enabled)
        return;
    t = now_s();
    if (t - p->start_s < DELAY_S || (p->shown && t - p->last_draw_s < REDRAW_S))
        return;
    p->last_draw_s = t;
    p->shown = 1;
    tl_progress_format(line, sizeof line, p->label, done, p->total, p->unit, t - p->start_s);
    fprintf(stderr, "\r%s\033[K", line);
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
