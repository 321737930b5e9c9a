/*
 * The paper's tables as text, per log and cumulatively.
 */
#include <string.h>

#include "eval.h"

#define NAME_W 24

/* The file name of a path, cut to fit the first column. */
static void short_name(const char *path, char *buf, size_t len)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    size_t n = strlen(base);
    if (n < len) {
        memcpy(buf, base, n + 1);
        return;
    }
    /* keep the end, which usually tells logs apart */
    buf[0] = '~';
    memcpy(buf + 1, base + n - (len - 2), len - 1);
}

static double pct(uint64_t k, uint64_t n)
{
    return n ? 100.0 * (double)k / (double)n : 0.0;
}

static void row_main(FILE *fp, const char *name, const tl_eval_counts_t *c)
{
    tl_eval_summary_t s;
    tl_eval_summarize(c, &s);
    if (s.usable)
        fprintf(fp, "%-*s %9llu %7llu %8llu %9llu %9.1f  [%5.1f, %5.1f]\n", NAME_W, name,
                (unsigned long long)s.gt_points, (unsigned long long)s.usable,
                (unsigned long long)s.correct, (unsigned long long)s.incorrect, s.pct_correct,
                s.ci_lo, s.ci_hi);
    else
        fprintf(fp, "%-*s %9llu %7llu %8llu %9llu %9s  %s\n", NAME_W, name,
                (unsigned long long)s.gt_points, (unsigned long long)s.usable,
                (unsigned long long)s.correct, (unsigned long long)s.incorrect, "-",
                "(no usable points)");
}

static const char *majority_name(uint8_t cls)
{
    return cls == TL_CLASS_GROUND ? "G" : cls == TL_CLASS_OBSTACLE ? "O" : "per-log";
}

/* A percentage, or "-" when its denominator is 0. */
static void put_pct(FILE *fp, int width, uint64_t den, double v)
{
    if (den)
        fprintf(fp, " %*.1f", width, v);
    else
        fprintf(fp, " %*s", width, "-");
}

static void row_chance(FILE *fp, const char *name, const tl_eval_counts_t *c,
                       const tl_eval_summary_t *s)
{
    fprintf(fp, "%-*s %7llu", NAME_W, name, (unsigned long long)s->usable);
    if (!s->usable) {
        fprintf(fp, "  (no usable points)\n");
        return;
    }
    fprintf(fp, " %9.1f %8s %10.1f %+9.1f", s->pct_correct, majority_name(s->majority),
            s->pct_baseline, s->pct_correct - s->pct_baseline);
    put_pct(fp, 8, s->truth_n[TL_CLASS_GROUND], s->recall[TL_CLASS_GROUND]);
    put_pct(fp, 8, s->said_n[TL_CLASS_GROUND], s->precision[TL_CLASS_GROUND]);
    put_pct(fp, 8, s->truth_n[TL_CLASS_OBSTACLE], s->recall[TL_CLASS_OBSTACLE]);
    put_pct(fp, 8, s->said_n[TL_CLASS_OBSTACLE], s->precision[TL_CLASS_OBSTACLE]);
    fprintf(fp, " %6llu of %llu\n", (unsigned long long)c->m[2][2],
            (unsigned long long)s->truth_n[TL_CLASS_OBSTACLE]);
}

static void row_confusion(FILE *fp, const char *name, const tl_eval_counts_t *c)
{
    fprintf(fp, "%-*s %8llu %8llu %8llu   %8llu %8llu %8llu\n", NAME_W, name,
            (unsigned long long)c->m[1][1], (unsigned long long)c->m[1][2],
            (unsigned long long)c->m[1][0], (unsigned long long)c->m[2][1],
            (unsigned long long)c->m[2][2], (unsigned long long)c->m[2][0]);
}

/* The paper's Table VI: a row per log, a column per variant (matched by
 * name to the total's order, so merged results line up). */
static void row_ablation(FILE *fp, const char *name, const tl_eval_summary_t *base,
                         const tl_eval_variant_t *vars, uint32_t n_vars,
                         const tl_eval_total_t *t)
{
    uint32_t j, k;
    fprintf(fp, "%-*s %7llu", NAME_W, name, (unsigned long long)base->usable);
    put_pct(fp, 8, base->usable, base->pct_baseline);
    for (j = 0; j < t->n_variants; j++) {
        for (k = 0; k < n_vars; k++)
            if (strcmp(vars[k].name, t->variants[j].name) == 0)
                break;
        if (k == n_vars) {
            fprintf(fp, " %8s", "-");
        } else {
            tl_eval_summary_t s;
            tl_eval_summarize(&vars[k].counts, &s);
            put_pct(fp, 8, s.usable, s.pct_correct);
        }
    }
    fprintf(fp, "\n");
}

static void row_errors(FILE *fp, const char *name, const tl_eval_counts_t *c)
{
    tl_eval_summary_t s;
    tl_eval_summarize(c, &s);
    fprintf(fp, "%-*s %7llu %8llu (%5.1f%%) %8llu (%5.1f%%) %8llu (%5.1f%%) %9llu\n", NAME_W, name,
            (unsigned long long)s.incorrect, (unsigned long long)s.not_classified,
            pct(s.not_classified, s.incorrect), (unsigned long long)s.obstacle_for_ground,
            pct(s.obstacle_for_ground, s.incorrect), (unsigned long long)s.ground_for_obstacle,
            pct(s.ground_for_obstacle, s.incorrect), (unsigned long long)s.outside);
}

static void row_boundary(FILE *fp, const char *name, const tl_eval_boundary_t *b)
{
    uint64_t err_in = b->err_boundary + b->err_interior;
    uint64_t all_in = b->all_boundary + b->all_interior;
    fprintf(fp, "%-*s %8llu (%5.1f%%) %8llu (%5.1f%%) %8llu   %8llu (%5.1f%%) %8llu\n", NAME_W,
            name, (unsigned long long)b->err_boundary, pct(b->err_boundary, err_in),
            (unsigned long long)b->err_interior, pct(b->err_interior, err_in),
            (unsigned long long)b->err_outside, (unsigned long long)b->all_boundary,
            pct(b->all_boundary, all_in), (unsigned long long)b->all_interior);
}

static void row_stereo(FILE *fp, const char *name, const uint64_t *stereo)
{
    uint64_t n, agree;
    double lo, hi;
    tl_eval_stereo_agreement(stereo, &n, &agree);
    if (tl_wilson95(agree, n, &lo, &hi) == 0)
        fprintf(fp, "%-*s %10llu %8llu %9.1f  [%5.1f, %5.1f] %9llu %9llu\n", NAME_W, name,
                (unsigned long long)n, (unsigned long long)agree, pct(agree, n), 100.0 * lo,
                100.0 * hi, (unsigned long long)stereo[1 * 3 + 2],
                (unsigned long long)stereo[2 * 3 + 1]);
    else
        fprintf(fp, "%-*s %10llu %8s %9s  %s\n", NAME_W, name, 0ull, "-", "-",
                "(no ground-truth point has range)");
}

static void row_pair(FILE *fp, const char *name, const tl_eval_pair_t *p)
{
    double kappa, po;
    uint64_t n = 0;
    unsigned i, j;
    char who[2 * TL_EVAL_NAME_LEN + 8];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            n += p->m[i][j];
    snprintf(who, sizeof who, "%s / %s", p->a, p->b);
    if (tl_cohen_kappa(&p->m[0][0], 3, &kappa, &po) == 0)
        fprintf(fp, "%-*s %-24s %7llu %11.1f %8.3f\n", NAME_W, name, who, (unsigned long long)n,
                100.0 * po, kappa);
    else
        fprintf(fp, "%-*s %-24s %7llu %11.1f %8s\n", NAME_W, name, who, (unsigned long long)n,
                100.0 * po, "n/a");
}

void tl_eval_print_tables(FILE *fp, const tl_eval_run_t *run)
{
    tl_eval_total_t t;
    tl_eval_summary_t ts;
    char name[NAME_W + 1], all[NAME_W + 1];
    uint32_t i, j;
    unsigned b;
    int any_pairs = 0;

    tl_eval_total(run, &t);
    snprintf(all, sizeof all, "all (%u log%s)", t.logs, t.logs == 1 ? "" : "s");

    fprintf(fp, "\nGround truth against the system, each log replayed from the model set its run\n"
                "started from (empty unless the log records one; --models replaces it)\n");
    fprintf(fp, "(the person's U labels are not usable: they count in \"GT points\" but not in "
                "\"usable\")\n");
    fprintf(fp, "%-*s %9s %7s %8s %9s %9s  %s\n", NAME_W, "log", "GT points", "usable", "correct",
            "incorrect", "% correct", "Wilson 95% CI");
    for (i = 0; i < run->n_logs; i++) {
        short_name(run->logs[i].log_path, name, sizeof name);
        row_main(fp, name, &run->logs[i].counts);
    }
    row_main(fp, all, &t.counts);

    fprintf(fp, "\nAgainst chance: the majority baseline always answers the more frequent "
                "usable class of\nthe log's truth (the total: each log its own); recall and "
                "precision per class, \"not\nclassified\" counted as wrong\n");
    fprintf(fp, "%-*s %7s %9s %8s %10s %9s %8s %8s %8s %8s %s\n", NAME_W, "log", "usable",
            "% correct", "majority", "% baseline", "above", "G recall", "G prec.", "O recall",
            "O prec.", "  obstacles found");
    for (i = 0; i < run->n_logs; i++) {
        tl_eval_summary_t s;
        short_name(run->logs[i].log_path, name, sizeof name);
        tl_eval_summarize(&run->logs[i].counts, &s);
        row_chance(fp, name, &run->logs[i].counts, &s);
    }
    tl_eval_summarize_total(&t, &ts);
    row_chance(fp, all, &t.counts, &ts);

    fprintf(fp, "\nConfusion matrix (usable points; person's class, then the system's: G, O, "
                "not classified)\n");
    fprintf(fp, "%-*s %8s %8s %8s   %8s %8s %8s\n", NAME_W, "log", "G as G", "G as O", "G as -",
            "O as G", "O as O", "O as -");
    for (i = 0; i < run->n_logs; i++) {
        short_name(run->logs[i].log_path, name, sizeof name);
        row_confusion(fp, name, &run->logs[i].counts);
    }
    row_confusion(fp, all, &t.counts);

    fprintf(fp, "\nError distribution (share of the incorrect points)\n");
    fprintf(fp, "%-*s %7s %17s %17s %17s %9s\n", NAME_W, "log", "errors", "not classified",
            "obst. for ground", "ground for obst.", "(outside)");
    for (i = 0; i < run->n_logs; i++) {
        short_name(run->logs[i].log_path, name, sizeof name);
        row_errors(fp, name, &run->logs[i].counts);
    }
    row_errors(fp, all, &t.counts);
    fprintf(fp, "(outside: not classified because the point lies outside the classified region)\n");

    fprintf(fp, "\nWhere the errors are: distance to the nearest ground/obstacle boundary in the "
                "system's classified windows\n");
    fprintf(fp, "(at boundary: nearer than one window edge; the last columns are the same split "
                "for all usable points)\n");
    fprintf(fp, "%-*s %17s %17s %8s   %17s %8s\n", NAME_W, "log", "errors at boundary",
            "errors interior", "outside", "all at boundary", "interior");
    for (i = 0; i < run->n_logs; i++) {
        short_name(run->logs[i].log_path, name, sizeof name);
        row_boundary(fp, name, &run->logs[i].boundary);
    }
    row_boundary(fp, all, &t.boundary);
    fprintf(fp, "error distances (%s):", all);
    for (b = 0; b < TL_BD_BINS; b++)
        fprintf(fp, "%s %s %llu", b ? "," : "", tl_bd_bin_names[b],
                (unsigned long long)t.boundary.err_hist[b]);
    fprintf(fp, "\n");

    fprintf(fp, "\nStereo labeller against the person, at ground-truth points (G or O) with a "
                "labelled range point within %d px\n", TL_EVAL_RANGE_RADIUS_PX);
    fprintf(fp, "%-*s %10s %8s %9s  %-14s %9s %9s\n", NAME_W, "log", "with range", "agree",
            "% agree", "Wilson 95% CI", "G as O", "O as G");
    for (i = 0; i < run->n_logs; i++) {
        short_name(run->logs[i].log_path, name, sizeof name);
        row_stereo(fp, name, &run->logs[i].stereo[0][0]);
    }
    row_stereo(fp, all, &t.stereo[0][0]);

    for (i = 0; i < run->n_logs; i++)
        any_pairs |= run->logs[i].n_pairs > 0;
    fprintf(fp, "\nTwo labellers (points labelled by both, G/O/U)\n");
    if (!any_pairs) {
        fprintf(fp, "(no point was labelled by more than one labeller)\n");
    } else {
        fprintf(fp, "%-*s %-24s %7s %11s %8s\n", NAME_W, "log", "labellers", "points",
                "% agreement", "kappa");
        for (i = 0; i < run->n_logs; i++) {
            short_name(run->logs[i].log_path, name, sizeof name);
            for (j = 0; j < run->logs[i].n_pairs; j++)
                row_pair(fp, name, &run->logs[i].pairs[j]);
        }
        for (j = 0; j < t.n_pairs; j++)
            row_pair(fp, all, &t.pairs[j]);
    }

    if (t.n_variants) {
        fprintf(fp, "\nAblation per log (the paper's Table VI): %% correct of each variant\n");
        for (j = 0; j < t.n_variants; j++)
            fprintf(fp, "  [%u] %s\n", j + 1, t.variants[j].name);
        fprintf(fp, "%-*s %7s %8s", NAME_W, "log", "usable", "baseline");
        for (j = 0; j < t.n_variants; j++) {
            char col[16];
            snprintf(col, sizeof col, "[%u]", j + 1);
            fprintf(fp, " %8s", col);
        }
        fprintf(fp, "\n");
        for (i = 0; i < run->n_logs; i++) {
            tl_eval_summary_t s;
            short_name(run->logs[i].log_path, name, sizeof name);
            tl_eval_summarize(&run->logs[i].counts, &s);
            row_ablation(fp, name, &s, run->logs[i].variants, run->logs[i].n_variants, &t);
        }
        row_ablation(fp, all, &ts, t.variants, t.n_variants, &t);

        fprintf(fp, "\nAblation (%s)\n", all);
        fprintf(fp, "%-*s %7s %8s %9s  %-14s %17s %17s %17s\n", 48, "variant", "usable",
                "correct", "% correct", "Wilson 95% CI", "not classified", "obst. for ground",
                "ground for obst.");
        for (j = 0; j < t.n_variants; j++) {
            tl_eval_summary_t s;
            tl_eval_summarize(&t.variants[j].counts, &s);
            fprintf(fp, "%-*s %7llu %8llu %9.1f  [%5.1f, %5.1f] %8llu (%5.1f%%) %8llu (%5.1f%%) "
                        "%8llu (%5.1f%%)\n",
                    48, t.variants[j].name, (unsigned long long)s.usable,
                    (unsigned long long)s.correct, s.pct_correct, s.ci_lo, s.ci_hi,
                    (unsigned long long)s.not_classified, pct(s.not_classified, s.incorrect),
                    (unsigned long long)s.obstacle_for_ground,
                    pct(s.obstacle_for_ground, s.incorrect),
                    (unsigned long long)s.ground_for_obstacle,
                    pct(s.ground_for_obstacle, s.incorrect));
        }
    }
    fprintf(fp, "\n");
}
