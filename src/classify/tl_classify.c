/*
 * Classification from the colour image alone. Windows of st->win_edge pixels
 * cover the image from the bottom row up to cfg.horizon_margin_px above the
 * horizon, edge to edge (tl_ground_init lays out the grid, tl_grid_origin
 * places each window: the last column and the top row overlap their
 * neighbours where the image is not a whole number of windows). Each window's feature vector
 * is matched to the nearest model; within match_distance it takes the
 * model's obstacle ratio and is OBSTACLE when that ratio is at least
 * obstacle_ratio_q16, else GROUND, except at least half above the horizon,
 * where the flat-ground model the projection rests on has no ground in
 * most of the window: there a ground match is OBSTACLE
 * (TL_WIN_ABOVE_HORIZON). Farther than
 * match_distance it stays UNKNOWN.
 *
 * The image is streamed once, window row by window row: the rows' pixels
 * go into the window histograms (tl_window_rows.c, stage FEATURES), then
 * the row's windows are matched (stage MATCH). Every pixel's intensity is
 * computed once, into a ring of three rows.
 */
#include "tl_internal.h"

TL_STATIC_ASSERT(TL_MAX_WINDOW * TL_MAX_WINDOW <= 65535, window_pixels_fit_the_reciprocal);

void tl_recip_init(tl_recip_t *r, uint32_t d)
{
    uint32_t l = 0;
    while (((uint32_t)1 << l) < d) {
        l++;
    }
    r->d = d;
    r->shift = 27u + l;
    r->m = ((uint64_t)1 << r->shift) / d + 1u;
}

void tl_vec_from_window(const uint16_t h[32], uint32_t contrast_sum, const tl_recip_t *n,
                        uint16_t vec[TL_VEC_LEN])
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        uint32_t s = 0;
        for (b = 0; b < 8u; b++) {
            s += h[f * 8u + b];
        }
        if (s != n->d) {
            uint32_t hist[4][8];
            for (b = 0; b < 32u; b++) {
                hist[b / 8u][b % 8u] = h[b];
            }
            tl_vec_from_counts((const uint32_t(*)[8])hist, contrast_sum, vec);
            return;
        }
    }
    /* (h * 1024 + n / 2) / n as in tl_vec_from_counts: below 2^27 */
    for (b = 0; b < 32u; b++) {
        vec[b] = (uint16_t)tl_recip_div(n, (uint32_t)h[b] * TL_Q10_ONE + n->d / 2u);
    }
    vec[TL_VEC_CONTRAST] = (uint16_t)(n->d == 0u ? 0u
        : ((uint64_t)contrast_sum * TL_Q10_ONE + (255u * n->d) / 2u) / (255u * n->d));
}

static void tl_origin(uint32_t w, uint32_t cols, uint32_t rows, uint32_t top, uint32_t width,
                      uint32_t height, uint32_t i, uint32_t *x0, uint32_t *y0)
{
    const uint32_t r = i / cols, c = i % cols, below = (rows - r) * w;
    *x0 = c * w < width - w ? c * w : width - w;
    /* rows counted up from the bottom; the top one starts at top */
    *y0 = height >= below && height - below > top ? height - below : top;
}

void tl_grid_origin(const tl_state_t *st, uint32_t i, uint32_t *x0, uint32_t *y0)
{
    tl_origin(st->win_edge, st->win_cols, st->win_rows, st->win_top, st->cfg.image_width,
              st->cfg.image_height, i, x0, y0);
}

/* A grid as tl_ground_init lays it out: within TL_MAX_WINDOWS, the
 * columns covering the image's width and the rows the height from win_top
 * down, with no window more than needed. */
static int tl_out_grid_ok(const tl_output_t *out)
{
    uint32_t w, span;
    if (out == NULL || out->window == 0u || out->window > out->image_width ||
        out->window > out->image_height || out->win_top > out->image_height - out->window ||
        (uint32_t)out->win_cols * out->win_rows > TL_MAX_WINDOWS) {
        return 0;
    }
    w = out->window;
    span = (uint32_t)out->image_height - out->win_top;
    return out->win_cols == (out->image_width + w - 1u) / w &&
           out->win_rows == (span + w - 1u) / w;
}

void tl_window_origin(const tl_output_t *out, uint32_t i, uint32_t *x0, uint32_t *y0)
{
    *x0 = 0;
    *y0 = 0;
    if (tl_out_grid_ok(out) && i < (uint32_t)out->win_cols * out->win_rows) {
        tl_origin(out->window, out->win_cols, out->win_rows, out->win_top, out->image_width,
                  out->image_height, i, x0, y0);
    }
}

int32_t tl_window_at(const tl_output_t *out, uint32_t x, uint32_t y)
{
    uint32_t c, up;
    if (!tl_out_grid_ok(out) || x >= out->image_width || y >= out->image_height ||
        y < out->win_top) {
        return -1;
    }
    c = x / out->window;
    c = c < out->win_cols ? c : out->win_cols - 1u;
    up = (out->image_height - 1u - y) / out->window; /* window rows below it */
    up = up < out->win_rows ? up : out->win_rows - 1u;
    return (int32_t)((out->win_rows - 1u - up) * out->win_cols + c);
}

/* Match the finished histograms of one window row. */
static void tl_classify_row(tl_state_t *st, uint32_t r, const tl_recip_t *n, tl_output_t *out)
{
    const uint32_t stamp = st->frame + 1u;
    uint32_t c;
    for (c = 0; c < st->win_cols; c++) {
        tl_window_t *win = &out->windows[r * st->win_cols + c];
        uint32_t dist;
        uint16_t vec[TL_VEC_LEN], id;
        tl_vec_from_window(st->win_hist[c], st->win_contrast[c], n, vec);
        /* the left neighbour's model as the hint: neighbours often share one */
        id = tl_model_nearest(st, vec, c > 0u ? win[-1].model : TL_NO_MODEL, &dist);
        win->flags = 0;
        win->model = id;
        win->distance = dist;
        if (id != TL_NO_MODEL && dist <= st->cfg.match_distance) {
            tl_model_t *m = &st->models[id];
            m->last_used = stamp;
            win->obstacle_ratio = m->obstacle_ratio;
            win->cls = m->obstacle_ratio >= st->cfg.obstacle_ratio_q16 ? TL_CLASS_OBSTACLE
                                                                        : TL_CLASS_GROUND;
            if (win->cls == TL_CLASS_GROUND && r < st->win_above[c]) {
                /* no ground above the horizon (TL_WIN_ABOVE_HORIZON) */
                win->cls = TL_CLASS_OBSTACLE;
                win->flags = TL_WIN_ABOVE_HORIZON;
            }
        } else {
            win->obstacle_ratio = 0;
            win->cls = TL_CLASS_UNKNOWN;
        }
    }
}

/* Start the ring at image row y: rows y - 1 and y (the edge row repeated
 * above the image). */
static void tl_ring_seed(const tl_image_t *img, uint32_t y, uint8_t *up, uint8_t *mid)
{
    tl_luma_row(img, y, mid);
    if (y > 0u) {
        tl_luma_row(img, y - 1u, up);
    } else {
        memcpy(up, mid, (size_t)img->width + 2u);
    }
}

void tl_classify(tl_state_t *st, const tl_image_t *img, tl_output_t *out)
{
    const uint32_t w = st->win_edge, h = img->height, cols = st->win_cols;
    uint8_t *up, *mid, *down;
    uint32_t r, y, x_end, y0;
    tl_recip_t n;
    out->window = (uint16_t)w;
    out->win_cols = st->win_cols;
    out->win_rows = st->win_rows;
    out->win_top = st->win_top;
    out->image_width = img->width;
    out->image_height = img->height;
    if (st->win_rows == 0u) {
        return;
    }
    tl_recip_init(&n, w * w);
    tl_grid_origin(st, cols - 1u, &x_end, &y0);
    x_end += w;
    /* The ring: rows y - 1, y and y + 1, the image's edge rows repeated. */
    y = st->win_top;
    up = st->luma_ring[0];
    mid = st->luma_ring[1];
    down = st->luma_ring[2];
    tl_ring_seed(img, y, up, mid);
    for (r = 0; r < st->win_rows; r++) {
        uint32_t y_end;
        tl_grid_origin(st, r * cols, &y_end, &y0);
        y_end = y0 + w;
        if (y0 < y) {
            /* The top row overlaps the one below: stream its shared rows
             * again (the counts start from zero each window row). */
            y = y0;
            tl_ring_seed(img, y, up, mid);
        }
        tl_stage_mark(st, TL_STAGE_FEATURES);
        for (; y < y_end; y++) {
            uint8_t *t;
            if (y + 1u < h) {
                tl_luma_row(img, y + 1u, down);
            } else {
                memcpy(down, mid, (size_t)img->width + 2u);
            }
            tl_row_texture(st, up, mid, down, x_end);
            tl_row_accumulate(st, img, y, cols, w);
            t = up;
            up = mid;
            mid = down;
            down = t;
        }
        tl_window_row_end(st, cols, w, x_end);
        tl_stage_mark(st, TL_STAGE_MATCH);
        tl_classify_row(st, r, &n, out);
    }
}
