/*
 * Evaluation statistics: outcomes, confusion counts, the Wilson interval,
 * Cohen's kappa, and reading a classified frame (window lookup, boundary
 * distance, nearest range point). See eval.h for the definitions.
 */
#include <math.h>
#include <string.h>

#include "eval.h"

tl_outcome_t tl_eval_outcome(uint8_t person, uint8_t system)
{
    if (person != TL_CLASS_GROUND && person != TL_CLASS_OBSTACLE)
        return TL_OUTCOME_UNUSABLE;
    if (system == person)
        return TL_OUTCOME_CORRECT;
    if (system != TL_CLASS_GROUND && system != TL_CLASS_OBSTACLE)
        return TL_OUTCOME_NOT_CLASSIFIED;
    return person == TL_CLASS_GROUND ? TL_OUTCOME_OBSTACLE_FOR_GROUND
                                     : TL_OUTCOME_GROUND_FOR_OBSTACLE;
}

const char *tl_eval_outcome_name(tl_outcome_t o)
{
    switch (o) {
    case TL_OUTCOME_UNUSABLE: return "unusable";
    case TL_OUTCOME_CORRECT: return "correct";
    case TL_OUTCOME_NOT_CLASSIFIED: return "not_classified";
    case TL_OUTCOME_OBSTACLE_FOR_GROUND: return "obstacle_for_ground";
    case TL_OUTCOME_GROUND_FOR_OBSTACLE: return "ground_for_obstacle";
    }
    return "?";
}

char tl_eval_class_letter(uint8_t cls)
{
    switch (cls) {
    case TL_CLASS_UNKNOWN: return 'U';
    case TL_CLASS_GROUND: return 'G';
    case TL_CLASS_OBSTACLE: return 'O';
    default: return '?';
    }
}

int tl_eval_class_from_letter(char c)
{
    switch (c) {
    case 'U': case 'u': return TL_CLASS_UNKNOWN;
    case 'G': case 'g': return TL_CLASS_GROUND;
    case 'O': case 'o': return TL_CLASS_OBSTACLE;
    default: return -1;
    }
}

/* Anything that is not a class code is treated as UNKNOWN, so a corrupt
 * value can never index outside the matrix. */
static unsigned class_index(uint8_t cls)
{
    return cls <= TL_CLASS_OBSTACLE ? cls : TL_CLASS_UNKNOWN;
}

void tl_eval_counts_add(tl_eval_counts_t *c, uint8_t person, uint8_t system, int in_grid)
{
    unsigned p = class_index(person), s = class_index(system);
    c->m[p][s]++;
    if (p != TL_CLASS_UNKNOWN && !in_grid)
        c->outside++;
}

void tl_eval_counts_sum(tl_eval_counts_t *acc, const tl_eval_counts_t *c)
{
    unsigned i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            acc->m[i][j] += c->m[i][j];
    acc->outside += c->outside;
}

void tl_eval_summarize(const tl_eval_counts_t *c, tl_eval_summary_t *s)
{
    unsigned i, j;
    double lo, hi;
    memset(s, 0, sizeof *s);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            s->gt_points += c->m[i][j];
    s->unusable = c->m[0][0] + c->m[0][1] + c->m[0][2];
    s->usable = s->gt_points - s->unusable;
    s->correct = c->m[1][1] + c->m[2][2];
    s->incorrect = s->usable - s->correct;
    s->not_classified = c->m[1][0] + c->m[2][0];
    s->obstacle_for_ground = c->m[1][2];
    s->ground_for_obstacle = c->m[2][1];
    s->outside = c->outside;
    if (s->usable > 0)
        s->pct_correct = 100.0 * (double)s->correct / (double)s->usable;
    tl_wilson95(s->correct, s->usable, &lo, &hi);
    s->ci_lo = 100.0 * lo;
    s->ci_hi = 100.0 * hi;
    s->majority = tl_eval_majority(c, &s->baseline_correct);
    if (s->usable > 0)
        s->pct_baseline = 100.0 * (double)s->baseline_correct / (double)s->usable;
    for (i = TL_CLASS_GROUND; i <= TL_CLASS_OBSTACLE; i++) {
        s->truth_n[i] = c->m[i][0] + c->m[i][1] + c->m[i][2];
        s->said_n[i] = c->m[1][i] + c->m[2][i];
        if (s->truth_n[i] > 0)
            s->recall[i] = 100.0 * (double)c->m[i][i] / (double)s->truth_n[i];
        if (s->said_n[i] > 0)
            s->precision[i] = 100.0 * (double)c->m[i][i] / (double)s->said_n[i];
    }
}

uint8_t tl_eval_majority(const tl_eval_counts_t *c, uint64_t *correct)
{
    uint64_t g = c->m[1][0] + c->m[1][1] + c->m[1][2];
    uint64_t o = c->m[2][0] + c->m[2][1] + c->m[2][2];
    if (g + o == 0) {
        *correct = 0;
        return TL_CLASS_UNKNOWN;
    }
    *correct = o > g ? o : g;
    return o > g ? TL_CLASS_OBSTACLE : TL_CLASS_GROUND;
}

int tl_wilson95(uint64_t k, uint64_t n, double *lo, double *hi)
{
    const double z = 1.96;
    double nn, p, z2n, denom, centre, half;
    if (n == 0 || k > n) {
        *lo = 0.0;
        *hi = 1.0;
        return -1;
    }
    nn = (double)n;
    p = (double)k / nn;
    z2n = z * z / nn;
    denom = 1.0 + z2n;
    centre = (p + z2n / 2.0) / denom;
    half = z / denom * sqrt(p * (1.0 - p) / nn + z2n / (4.0 * nn));
    *lo = centre - half;
    *hi = centre + half;
    /* The exact bounds at k = 0 and k = n are 0 and 1; keep rounding from
     * putting them a hair outside [0, 1]. */
    if (*lo < 0.0 || k == 0)
        *lo = 0.0;
    if (*hi > 1.0 || k == n)
        *hi = 1.0;
    return 0;
}

int tl_cohen_kappa(const uint64_t *m, unsigned k, double *kappa, double *po)
{
    unsigned i, j;
    double n = 0.0, diag = 0.0, pe = 0.0, p_obs;
    *kappa = 0.0;
    if (po)
        *po = 0.0;
    for (i = 0; i < k; i++)
        for (j = 0; j < k; j++) {
            n += (double)m[i * k + j];
            if (i == j)
                diag += (double)m[i * k + j];
        }
    if (n <= 0.0)
        return -1;
    p_obs = diag / n;
    if (po)
        *po = p_obs;
    for (i = 0; i < k; i++) {
        double row = 0.0, col = 0.0;
        for (j = 0; j < k; j++) {
            row += (double)m[i * k + j];
            col += (double)m[j * k + i];
        }
        pe += (row / n) * (col / n);
    }
    if (pe >= 1.0)
        return -1;
    *kappa = (p_obs - pe) / (1.0 - pe);
    return 0;
}

int32_t tl_eval_window_index(const tl_output_t *out, uint32_t x, uint32_t y)
{
    return tl_window_at(out, x, y);
}

/* The pixels window (r, c) scores (tl_window_at): its tile of the grid,
 * the last column and the top row only beyond their neighbours. */
static void score_rect(const tl_output_t *out, uint32_t r, uint32_t c, double *x0, double *y0,
                       double *x1, double *y1)
{
    const double w = (double)out->window;
    double top = (double)out->image_height - (double)(out->win_rows - r) * w;
    *x0 = (double)c * w;
    *x1 = c + 1u < out->win_cols ? (double)(c + 1u) * w : (double)out->image_width;
    *y0 = top > (double)out->win_top ? top : (double)out->win_top;
    *y1 = top + w;
}

/* Distance from (px, py) to the axis-aligned segment from (x0, y0) to
 * (x1, y1) (x0 == x1 or y0 == y1, x0 <= x1, y0 <= y1). */
static double seg_distance(double px, double py, double x0, double y0, double x1, double y1)
{
    double dx = px < x0 ? x0 - px : (px > x1 ? px - x1 : 0.0);
    double dy = py < y0 ? y0 - py : (py > y1 ? py - y1 : 0.0);
    return sqrt(dx * dx + dy * dy);
}

static int is_pair(uint8_t a, uint8_t b)
{
    return (a == TL_CLASS_GROUND && b == TL_CLASS_OBSTACLE) ||
           (a == TL_CLASS_OBSTACLE && b == TL_CLASS_GROUND);
}

tl_bd_status_t tl_eval_boundary_distance(const tl_output_t *out, uint32_t x, uint32_t y,
                                         double *px)
{
    uint32_t c, r, cols = out->win_cols, rows = out->win_rows;
    double qx = (double)x + 0.5, qy = (double)y + 0.5, best = -1.0;
    *px = 0.0;
    if (tl_eval_window_index(out, x, y) < 0)
        return TL_BD_OUTSIDE;
    /* A plain scan: at most TL_MAX_WINDOWS edges of each kind, and only a
     * few ground-truth points per frame. */
    for (r = 0; r < rows; r++) {
        for (c = 0; c < cols; c++) {
            uint8_t here = out->windows[r * cols + c].cls;
            double x0, y0, x1, y1, d;
            score_rect(out, r, c, &x0, &y0, &x1, &y1);
            if (c + 1 < cols && is_pair(here, out->windows[r * cols + c + 1].cls)) {
                d = seg_distance(qx, qy, x1, y0, x1, y1);
                if (best < 0.0 || d < best)
                    best = d;
            }
            if (r + 1 < rows && is_pair(here, out->windows[(r + 1) * cols + c].cls)) {
                d = seg_distance(qx, qy, x0, y1, x1, y1);
                if (best < 0.0 || d < best)
                    best = d;
            }
        }
    }
    if (best < 0.0)
        return TL_BD_NONE;
    *px = best;
    return TL_BD_OK;
}

const char *const tl_bd_bin_names[TL_BD_BINS] = {
    "0-4 px", "4-8 px", "8-16 px", "16-32 px", "32-64 px", ">=64 px", "no boundary", "outside grid"
};

unsigned tl_bd_bin(tl_bd_status_t st, double px)
{
    if (st == TL_BD_OUTSIDE)
        return 7;
    if (st == TL_BD_NONE)
        return 6;
    if (px < 4.0) return 0;
    if (px < 8.0) return 1;
    if (px < 16.0) return 2;
    if (px < 32.0) return 3;
    if (px < 64.0) return 4;
    return 5;
}

void tl_eval_boundary_add(tl_eval_boundary_t *b, tl_outcome_t o, tl_bd_status_t st, double px,
                          uint32_t window)
{
    int err = o == TL_OUTCOME_NOT_CLASSIFIED || o == TL_OUTCOME_OBSTACLE_FOR_GROUND ||
              o == TL_OUTCOME_GROUND_FOR_OBSTACLE;
    int at_boundary = st == TL_BD_OK && px < (double)window;
    if (o == TL_OUTCOME_UNUSABLE)
        return;
    if (st == TL_BD_OUTSIDE)
        b->all_outside++;
    else if (at_boundary)
        b->all_boundary++;
    else
        b->all_interior++;
    if (!err)
        return;
    if (st == TL_BD_OUTSIDE)
        b->err_outside++;
    else if (at_boundary)
        b->err_boundary++;
    else
        b->err_interior++;
    b->err_hist[tl_bd_bin(st, px)]++;
}

void tl_eval_boundary_sum(tl_eval_boundary_t *acc, const tl_eval_boundary_t *b)
{
    unsigned i;
    acc->err_boundary += b->err_boundary;
    acc->err_interior += b->err_interior;
    acc->err_outside += b->err_outside;
    acc->all_boundary += b->all_boundary;
    acc->all_interior += b->all_interior;
    acc->all_outside += b->all_outside;
    for (i = 0; i < TL_BD_BINS; i++)
        acc->err_hist[i] += b->err_hist[i];
}

uint8_t tl_eval_range_label(const tl_frame_t *f, uint32_t x, uint32_t y, uint32_t radius,
                            uint32_t *d2)
{
    uint32_t i, best = UINT32_MAX, r2 = radius * radius;
    uint8_t label = TL_LABEL_NONE;
    if (d2)
        *d2 = 0;
    if (!f || !f->points)
        return TL_LABEL_NONE;
    for (i = 0; i < f->n_points; i++) {
        const tl_point_t *q = &f->points[i];
        int64_t dx, dy;
        uint64_t dd;
        if (q->label != TL_LABEL_GROUND && q->label != TL_LABEL_OBSTACLE)
            continue;
        if (q->u >= f->image.width || q->v >= f->image.height)
            continue;
        dx = (int64_t)q->u - (int64_t)x;
        dy = (int64_t)q->v - (int64_t)y;
        dd = (uint64_t)(dx * dx + dy * dy);
        if (dd <= r2 && dd < best) {
            best = (uint32_t)dd;
            label = q->label;
        }
    }
    if (d2 && label != TL_LABEL_NONE)
        *d2 = best;
    return label;
}

void tl_eval_point_classify(tl_eval_point_t *p, const tl_output_t *out, const tl_frame_t *f)
{
    int32_t idx = tl_eval_window_index(out, p->x, p->y);
    if (idx < 0) {
        p->in_grid = 0;
        p->system = TL_CLASS_UNKNOWN;
        p->model = TL_NO_MODEL;
        p->distance = 0;
    } else {
        const tl_window_t *w = &out->windows[idx];
        p->in_grid = 1;
        p->system = (uint8_t)class_index(w->cls);
        p->model = w->model;
        p->distance = w->distance;
    }
    p->outcome = (uint8_t)tl_eval_outcome(p->person, p->system);
    p->bd_status = (uint8_t)tl_eval_boundary_distance(out, p->x, p->y, &p->bd_px);
    p->range_label = tl_eval_range_label(f, p->x, p->y, TL_EVAL_RANGE_RADIUS_PX, NULL);
}

void tl_eval_stereo_agreement(const uint64_t *stereo, uint64_t *n, uint64_t *agree)
{
    *n = stereo[1 * 3 + 1] + stereo[1 * 3 + 2] + stereo[2 * 3 + 1] + stereo[2 * 3 + 2];
    *agree = stereo[1 * 3 + 1] + stereo[2 * 3 + 2];
}
