/*
 * Evaluation results: the run (logs, points; the report's frames are kept
 * by report_frames.c), adding points to a log's figures, and the
 * cumulative figures over logs.
 */
#include <stdlib.h>
#include <string.h>

#include "eval.h"

void tl_eval_run_init(tl_eval_run_t *run)
{
    memset(run, 0, sizeof *run);
}

void tl_eval_log_free(tl_eval_log_t *lg)
{
    free(lg->series_models);
    free(lg->series_usable);
    free(lg->series_correct);
    free(lg->series_t_ns);
    lg->series_models = NULL;
    lg->series_usable = NULL;
    lg->series_correct = NULL;
    lg->series_t_ns = NULL;
}

void tl_eval_run_free(tl_eval_run_t *run)
{
    uint32_t i;
    for (i = 0; i < run->n_logs; i++)
        tl_eval_log_free(&run->logs[i]);
    free(run->logs);
    free(run->points);
    for (i = 0; i < run->n_snapshots; i++) {
        free(run->snapshots[i].rgb);
        free(run->snapshots[i].cls);
    }
    free(run->snapshots);
    memset(run, 0, sizeof *run);
}

int tl_eval_log_resize_series(tl_eval_log_t *lg, uint32_t frames)
{
    size_t n = frames ? frames : 1, old = lg->frames;
    uint16_t *m = realloc(lg->series_models, n * sizeof *m);
    uint32_t *u, *c;
    uint64_t *t;
    if (!m)
        return -1;
    lg->series_models = m;
    u = realloc(lg->series_usable, n * sizeof *u);
    if (!u)
        return -1;
    lg->series_usable = u;
    c = realloc(lg->series_correct, n * sizeof *c);
    if (!c)
        return -1;
    lg->series_correct = c;
    t = realloc(lg->series_t_ns, n * sizeof *t);
    if (!t)
        return -1;
    lg->series_t_ns = t;
    if (frames > old) {
        memset(m + old, 0, (frames - old) * sizeof *m);
        memset(u + old, 0, (frames - old) * sizeof *u);
        memset(c + old, 0, (frames - old) * sizeof *c);
        memset(t + old, 0, (frames - old) * sizeof *t);
    }
    lg->frames = frames;
    return 0;
}

tl_eval_log_t *tl_eval_run_add_log(tl_eval_run_t *run, uint32_t frames)
{
    tl_eval_log_t *lg;
    if (run->n_logs == run->cap_logs) {
        uint32_t cap = run->cap_logs ? run->cap_logs * 2 : 4;
        tl_eval_log_t *nl = realloc(run->logs, cap * sizeof *nl);
        if (!nl)
            return NULL;
        run->logs = nl;
        run->cap_logs = cap;
    }
    lg = &run->logs[run->n_logs];
    memset(lg, 0, sizeof *lg);
    if (tl_eval_log_resize_series(lg, frames) != 0) {
        tl_eval_log_free(lg);
        return NULL;
    }
    run->n_logs++;
    return lg;
}

int tl_eval_run_add_point(tl_eval_run_t *run, const tl_eval_point_t *p)
{
    if (run->n_points == run->cap_points) {
        size_t cap = run->cap_points ? run->cap_points * 2 : 256;
        tl_eval_point_t *np = realloc(run->points, cap * sizeof *np);
        if (!np)
            return -1;
        run->points = np;
        run->cap_points = cap;
    }
    run->points[run->n_points++] = *p;
    return 0;
}

void tl_eval_log_add_point(tl_eval_log_t *lg, const tl_eval_point_t *p)
{
    tl_outcome_t o = (tl_outcome_t)p->outcome;
    uint8_t person = p->person <= 2 ? p->person : 0;
    uint8_t range = p->range_label <= 2 ? p->range_label : 0;
    tl_eval_counts_add(&lg->counts, p->person, p->system, p->in_grid);
    tl_eval_boundary_add(&lg->boundary, o, (tl_bd_status_t)p->bd_status, p->bd_px, lg->window);
    lg->stereo[person][range]++;
    if (o != TL_OUTCOME_UNUSABLE && p->frame < lg->frames) {
        lg->series_usable[p->frame]++;
        if (o == TL_OUTCOME_CORRECT)
            lg->series_correct[p->frame]++;
    }
}

/* Find or add the pair {a, b}; *swapped says the stored order is (b, a). */
static tl_eval_pair_t *pair_find(tl_eval_pair_t *pairs, uint32_t *n, const char *a,
                                 const char *b, int *swapped)
{
    uint32_t i;
    for (i = 0; i < *n; i++) {
        if (strcmp(pairs[i].a, a) == 0 && strcmp(pairs[i].b, b) == 0) {
            *swapped = 0;
            return &pairs[i];
        }
        if (strcmp(pairs[i].a, b) == 0 && strcmp(pairs[i].b, a) == 0) {
            *swapped = 1;
            return &pairs[i];
        }
    }
    if (*n >= TL_EVAL_MAX_PAIRS)
        return NULL;
    memset(&pairs[*n], 0, sizeof pairs[*n]);
    strncpy(pairs[*n].a, a, TL_EVAL_NAME_LEN - 1);
    strncpy(pairs[*n].b, b, TL_EVAL_NAME_LEN - 1);
    *swapped = 0;
    return &pairs[(*n)++];
}

int tl_eval_log_add_pair(tl_eval_log_t *lg, const char *a, uint8_t la, const char *b, uint8_t lb)
{
    int swapped;
    tl_eval_pair_t *pr = pair_find(lg->pairs, &lg->n_pairs, a, b, &swapped);
    if (!pr)
        return -1;
    la = la <= 2 ? la : 0;
    lb = lb <= 2 ? lb : 0;
    if (swapped)
        pr->m[lb][la]++;
    else
        pr->m[la][lb]++;
    return 0;
}

void tl_eval_total(const tl_eval_run_t *run, tl_eval_total_t *t)
{
    uint32_t i, j, k;
    int first = 1;
    memset(t, 0, sizeof *t);
    for (i = 0; i < run->n_logs; i++) {
        const tl_eval_log_t *lg = &run->logs[i];
        uint64_t base;
        uint8_t maj = tl_eval_majority(&lg->counts, &base);
        t->baseline_correct += base;
        if (maj != TL_CLASS_UNKNOWN) {
            t->majority = first || t->majority == maj ? maj : (uint8_t)TL_CLASS_UNKNOWN;
            first = 0;
        }
        t->logs++;
        t->frames += lg->frames;
        t->gt_frames += lg->gt_frames;
        t->gt_rows += lg->gt_rows;
        t->extra_rows += lg->extra_rows;
        tl_eval_counts_sum(&t->counts, &lg->counts);
        tl_eval_boundary_sum(&t->boundary, &lg->boundary);
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                t->stereo[j][k] += lg->stereo[j][k];
        for (j = 0; j < lg->n_pairs; j++) {
            const tl_eval_pair_t *src = &lg->pairs[j];
            int swapped;
            unsigned a, b;
            tl_eval_pair_t *dst = pair_find(t->pairs, &t->n_pairs, src->a, src->b, &swapped);
            if (!dst)
                continue;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    if (swapped)
                        dst->m[b][a] += src->m[a][b];
                    else
                        dst->m[a][b] += src->m[a][b];
                }
        }
        for (j = 0; j < lg->n_variants; j++) {
            const tl_eval_variant_t *v = &lg->variants[j];
            for (k = 0; k < t->n_variants; k++)
                if (strcmp(t->variants[k].name, v->name) == 0)
                    break;
            if (k == t->n_variants) {
                if (k >= TL_EVAL_MAX_VARIANTS)
                    continue;
                memset(&t->variants[k], 0, sizeof t->variants[k]);
                memcpy(t->variants[k].name, v->name, sizeof v->name);
                t->n_variants++;
            }
            tl_eval_counts_sum(&t->variants[k].counts, &v->counts);
        }
    }
}

void tl_eval_summarize_total(const tl_eval_total_t *t, tl_eval_summary_t *s)
{
    tl_eval_summarize(&t->counts, s);
    s->majority = t->majority;
    s->baseline_correct = t->baseline_correct;
    s->pct_baseline =
        s->usable > 0 ? 100.0 * (double)s->baseline_correct / (double)s->usable : 0.0;
}
