/*
 * The frames the report shows, kept during the evaluation (eval.h,
 * tl_eval_run_offer_snapshot): the worst frames with ground truth up to the
 * run's cap, whatever order they come in, each image shrunk by a whole
 * factor to at most TL_EVAL_SNAPSHOT_MAX_W wide so that a cap of a few
 * thousand 1280 x 720 frames stays within memory. tools/report draws them.
 */
#include <stdlib.h>
#include <string.h>

#include "eval.h"

int tl_eval_snapshot_worse(const tl_eval_snapshot_t *a, const tl_eval_snapshot_t *b)
{
    uint64_t sa = (uint64_t)a->wrong * b->usable, sb = (uint64_t)b->wrong * a->usable;
    if (a->wrong != b->wrong)
        return a->wrong > b->wrong;
    if (sa != sb)
        return sa > sb;
    if (a->log != b->log)
        return a->log < b->log;
    return a->frame < b->frame;
}

static void snapshot_free(tl_eval_snapshot_t *s)
{
    free(s->rgb);
    free(s->cls);
    s->rgb = NULL;
    s->cls = NULL;
}

/* Copy the frame into *s, box-averaged by a whole factor to at most
 * TL_EVAL_SNAPSHOT_MAX_W wide. 0, or -1 (memory; nothing allocated). */
static int snapshot_fill(tl_eval_snapshot_t *s, const tl_image_t *img, const tl_output_t *out)
{
    uint32_t f = (img->width + TL_EVAL_SNAPSHOT_MAX_W - 1u) / TL_EVAL_SNAPSHOT_MAX_W, x, y, c;
    size_t n_win = (size_t)out->win_cols * out->win_rows, i;
    if (f < 1)
        f = 1;
    s->width = img->width;
    s->height = img->height;
    s->img_w = img->width / f;
    s->img_h = img->height / f;
    if (s->img_w == 0 || s->img_h == 0) {
        f = 1;
        s->img_w = img->width;
        s->img_h = img->height;
    }
    if (n_win > TL_MAX_WINDOWS)
        n_win = 0;
    s->rgb = malloc((size_t)s->img_w * s->img_h * 3u);
    s->cls = malloc(n_win ? n_win : 1);
    if (!s->rgb || !s->cls) {
        snapshot_free(s);
        return -1;
    }
    for (y = 0; y < s->img_h; y++)
        for (x = 0; x < s->img_w; x++)
            for (c = 0; c < 3; c++) {
                uint32_t sum = 0, i2, j;
                for (j = 0; j < f; j++)
                    for (i2 = 0; i2 < f; i2++)
                        sum += img->data[(size_t)(y * f + j) * img->stride + (x * f + i2) * 3u + c];
                s->rgb[((size_t)y * s->img_w + x) * 3u + c] = (uint8_t)((sum + f * f / 2) / (f * f));
            }
    for (i = 0; i < n_win; i++)
        s->cls[i] = out->windows[i].cls;
    s->window = out->window;
    s->win_cols = n_win ? out->win_cols : 0;
    s->win_rows = n_win ? out->win_rows : 0;
    s->win_top = out->win_top;
    return 0;
}

int tl_eval_run_offer_snapshot(tl_eval_run_t *run, uint32_t log, uint32_t frame, uint64_t t_ns,
                               const tl_image_t *img, const tl_output_t *out, uint32_t usable,
                               uint32_t wrong)
{
    tl_eval_snapshot_t cand;
    uint32_t i, least = 0;
    run->frames_offered++;
    if (run->max_snapshots == 0 || !img->data || img->width == 0 || img->height == 0 ||
        img->stride < (uint32_t)img->width * 3u)
        return 1;
    memset(&cand, 0, sizeof cand);
    cand.log = log;
    cand.frame = frame;
    cand.t_ns = t_ns;
    cand.usable = usable;
    cand.wrong = wrong;
    if (!run->snapshots) {
        run->snapshots = calloc(run->max_snapshots, sizeof *run->snapshots);
        if (!run->snapshots)
            return -1;
    }
    if (run->n_snapshots < run->max_snapshots) {
        if (snapshot_fill(&cand, img, out) != 0)
            return -1;
        run->snapshots[run->n_snapshots++] = cand;
        return 0;
    }
    /* full: the candidate replaces the least bad frame kept, if worse */
    for (i = 1; i < run->n_snapshots; i++)
        if (tl_eval_snapshot_worse(&run->snapshots[least], &run->snapshots[i]))
            least = i;
    if (!tl_eval_snapshot_worse(&cand, &run->snapshots[least]))
        return 1;
    if (snapshot_fill(&cand, img, out) != 0)
        return -1;
    snapshot_free(&run->snapshots[least]);
    run->snapshots[least] = cand;
    return 0;
}

void tl_eval_run_drop_snapshots(tl_eval_run_t *run, uint32_t log)
{
    uint32_t k, kept = 0;
    for (k = 0; k < run->n_snapshots; k++) {
        if (run->snapshots[k].log == log)
            snapshot_free(&run->snapshots[k]);
        else
            run->snapshots[kept++] = run->snapshots[k];
    }
    run->n_snapshots = kept;
}
