/*
 * The pixels a person labels: seeded per frame (the paper's protocol), or
 * a given list (--points FILE).
 */
#include <stdlib.h>
#include <string.h>

#include "label.h"

/* ---- seeded ---------------------------------------------------------------- */

static uint64_t mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* n distinct pixels of frame k (distinct while the image has n pixels).
 * Files labelled before depend on these exact pixels: do not change. */
static void frame_points(uint64_t seed, uint32_t frame, uint32_t n, uint32_t w, uint32_t h,
                         uint32_t *xs, uint32_t *ys)
{
    uint32_t i, j, attempt;
    for (i = 0; i < n; i++) {
        for (attempt = 0;; attempt++) {
            uint64_t r =
                mix64(seed ^ mix64(((uint64_t)frame << 32) ^ ((uint64_t)i << 16) ^ attempt));
            int clash = 0;
            xs[i] = (uint32_t)((r & 0xFFFFFFFFu) % w);
            ys[i] = (uint32_t)((r >> 32) % h);
            for (j = 0; j < i; j++)
                clash |= xs[j] == xs[i] && ys[j] == ys[i];
            if (!clash || attempt >= 64 || (uint64_t)w * h <= i)
                break;
        }
    }
}

void tl_label_points_seeded(tl_label_points_t *pts, uint64_t seed, uint32_t per_frame,
                            uint32_t frames, uint32_t width, uint32_t height)
{
    memset(pts, 0, sizeof *pts);
    pts->seed = seed;
    pts->per_frame = per_frame > TL_LABEL_MAX_POINTS ? TL_LABEL_MAX_POINTS : per_frame;
    pts->frames = frames;
    pts->width = width;
    pts->height = height;
}

/* ---- a list ---------------------------------------------------------------- */

typedef struct {
    uint32_t frame, x, y;
    size_t row;
} px_row_t;

static int by_pixel(const void *a, const void *b)
{
    const px_row_t *p = a, *q = b;
    if (p->frame != q->frame)
        return p->frame < q->frame ? -1 : 1;
    if (p->y != q->y)
        return p->y < q->y ? -1 : 1;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return p->row < q->row ? -1 : (p->row > q->row);
}

static int by_frame_row(const void *a, const void *b)
{
    const px_row_t *p = a, *q = b;
    if (p->frame != q->frame)
        return p->frame < q->frame ? -1 : 1;
    return p->row < q->row ? -1 : (p->row > q->row);
}

int tl_label_points_read(tl_label_points_t *pts, const char *path, uint32_t frames,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    tl_gt_limits_t lim;
    tl_gt_set_t gt;
    px_row_t *tmp;
    size_t i, n = 0, k;
    int rc;
    memset(pts, 0, sizeof *pts);
    memset(&gt, 0, sizeof gt);
    memset(&lim, 0, sizeof lim);
    lim.n_frames = frames;
    lim.width = width;
    lim.height = height;
    rc = tl_gt_read_file(path, &lim, &gt, msg, msg_len);
    if (rc != TL_OK) {
        tl_gt_set_free(&gt);
        return rc;
    }
    if (gt.n == 0) {
        tl_gt_set_free(&gt);
        snprintf(msg, msg_len, "%s: no points to label (the file has no rows)", path);
        return TL_ERR_INPUT;
    }
    tmp = malloc(gt.n * sizeof *tmp);
    pts->first = calloc((size_t)frames + 1u, sizeof *pts->first);
    if (!tmp || !pts->first) {
        free(tmp);
        free(pts->first);
        pts->first = NULL;
        tl_gt_set_free(&gt);
        snprintf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    }
    for (i = 0; i < gt.n; i++) {
        tmp[i].frame = gt.points[i].frame;
        tmp[i].x = gt.points[i].x;
        tmp[i].y = gt.points[i].y;
        tmp[i].row = i;
    }
    tl_gt_set_free(&gt);
    /* one point per pixel (several labellers may have rows there), then
     * frame order and, within a frame, the file's order */
    qsort(tmp, i, sizeof *tmp, by_pixel);
    for (k = 0; k < i; k++)
        if (n == 0 || tmp[k].frame != tmp[n - 1].frame || tmp[k].x != tmp[n - 1].x ||
            tmp[k].y != tmp[n - 1].y)
            tmp[n++] = tmp[k];
    qsort(tmp, n, sizeof *tmp, by_frame_row);
    pts->list = malloc(n * sizeof *pts->list);
    if (!pts->list) {
        free(tmp);
        free(pts->first);
        pts->first = NULL;
        snprintf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    }
    for (k = 0; k < n; k++) {
        pts->list[k].frame = tmp[k].frame;
        pts->list[k].x = tmp[k].x;
        pts->list[k].y = tmp[k].y;
    }
    free(tmp);
    pts->n_list = n;
    pts->frames = frames;
    pts->width = width;
    pts->height = height;
    /* first[f] = index of frame f's first point; first[frames] = n */
    for (k = 0; k < n; k++)
        pts->first[pts->list[k].frame + 1u]++;
    for (k = 1; k <= frames; k++)
        pts->first[k] += pts->first[k - 1];
    return TL_OK;
}

void tl_label_points_free(tl_label_points_t *pts)
{
    free(pts->list);
    free(pts->first);
    memset(pts, 0, sizeof *pts);
}

/* ---- queries --------------------------------------------------------------- */

uint32_t tl_label_points_count(const tl_label_points_t *pts, uint32_t k)
{
    if (k >= pts->frames)
        return 0;
    if (pts->list)
        return (uint32_t)(pts->first[k + 1u] - pts->first[k]);
    return pts->per_frame;
}

void tl_label_points_get(const tl_label_points_t *pts, uint32_t k, uint32_t i, uint32_t *x,
                         uint32_t *y)
{
    uint32_t xs[TL_LABEL_MAX_POINTS], ys[TL_LABEL_MAX_POINTS];
    *x = *y = 0;
    if (i >= tl_label_points_count(pts, k))
        return;
    if (pts->list) {
        *x = pts->list[pts->first[k] + i].x;
        *y = pts->list[pts->first[k] + i].y;
        return;
    }
    frame_points(pts->seed, k, pts->per_frame, pts->width, pts->height, xs, ys);
    *x = xs[i];
    *y = ys[i];
}

int tl_label_points_index(const tl_label_points_t *pts, uint32_t k, uint32_t x, uint32_t y)
{
    uint32_t i, n = tl_label_points_count(pts, k), px, py;
    for (i = 0; i < n; i++) {
        tl_label_points_get(pts, k, i, &px, &py);
        if (px == x && py == y)
            return (int)i;
    }
    return -1;
}

uint32_t tl_label_points_next_frame(const tl_label_points_t *pts, uint32_t k)
{
    while (k < pts->frames && tl_label_points_count(pts, k) == 0)
        k++;
    return k < pts->frames ? k : pts->frames;
}

int64_t tl_label_points_prev_frame(const tl_label_points_t *pts, uint32_t k)
{
    int64_t f = k < pts->frames ? (int64_t)k : (int64_t)pts->frames - 1;
    while (f >= 0 && tl_label_points_count(pts, (uint32_t)f) == 0)
        f--;
    return f;
}

uint64_t tl_label_points_total(const tl_label_points_t *pts)
{
    return pts->list ? (uint64_t)pts->n_list : (uint64_t)pts->per_frame * pts->frames;
}
