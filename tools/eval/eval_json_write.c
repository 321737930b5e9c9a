/*
 * Machine-readable evaluation results: writing them (format
 * TL_EVAL_JSON_FORMAT). eval_json_read.c reads them back for --merge.
 *
 * Each log's integer counts are the record; percentages, intervals and
 * kappa are written for people and scripts but ignored on reading, so a
 * merge of results files computes exactly what one run over all the logs
 * would have.
 */
#include <errno.h>
#include <string.h>

#include "eval.h"

static void put_str(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

static void put_matrix9(FILE *fp, const uint64_t *m)
{
    fprintf(fp, "[[%llu,%llu,%llu],[%llu,%llu,%llu],[%llu,%llu,%llu]]",
            (unsigned long long)m[0], (unsigned long long)m[1], (unsigned long long)m[2],
            (unsigned long long)m[3], (unsigned long long)m[4], (unsigned long long)m[5],
            (unsigned long long)m[6], (unsigned long long)m[7], (unsigned long long)m[8]);
}
#define put_matrix(fp, m) put_matrix9((fp), &(m)[0][0])

/* A derived percentage, or null when its denominator is 0. */
static void put_pct(FILE *fp, uint64_t den, double v)
{
    if (den)
        fprintf(fp, "%.4f", v);
    else
        fprintf(fp, "null");
}

static const char *class_json(uint8_t cls)
{
    return cls == TL_CLASS_GROUND ? "\"G\"" : cls == TL_CLASS_OBSTACLE ? "\"O\"" : "null";
}

/* The counts (the record), then what is derived from them; s is their
 * summary (a total's carries the per-log baseline). */
static void put_counts_s(FILE *fp, const char *ind, const tl_eval_counts_t *c,
                         const tl_eval_summary_t *sp)
{
    const tl_eval_summary_t s = *sp;
    fprintf(fp, "%s\"confusion\": ", ind);
    put_matrix(fp, c->m);
    fprintf(fp, ",\n%s\"outside\": %llu,\n", ind, (unsigned long long)c->outside);
    fprintf(fp,
            "%s\"summary\": {\"gt_points\": %llu, \"unusable\": %llu, \"usable\": %llu, "
            "\"correct\": %llu, \"incorrect\": %llu, \"not_classified\": %llu, "
            "\"obstacle_for_ground\": %llu, \"ground_for_obstacle\": %llu, "
            "\"pct_correct\": %.4f, \"ci95\": [%.4f, %.4f]}",
            ind, (unsigned long long)s.gt_points, (unsigned long long)s.unusable,
            (unsigned long long)s.usable, (unsigned long long)s.correct,
            (unsigned long long)s.incorrect, (unsigned long long)s.not_classified,
            (unsigned long long)s.obstacle_for_ground, (unsigned long long)s.ground_for_obstacle,
            s.pct_correct, s.ci_lo, s.ci_hi);
    fprintf(fp, ",\n%s\"chance\": {\"majority\": %s, \"baseline_correct\": %llu, "
                "\"pct_baseline\": ",
            ind, class_json(s.majority), (unsigned long long)s.baseline_correct);
    put_pct(fp, s.usable, s.pct_baseline);
    fprintf(fp, ", \"truth_G\": %llu, \"truth_O\": %llu, \"said_G\": %llu, \"said_O\": %llu, "
                "\"recall_G\": ",
            (unsigned long long)s.truth_n[1], (unsigned long long)s.truth_n[2],
            (unsigned long long)s.said_n[1], (unsigned long long)s.said_n[2]);
    put_pct(fp, s.truth_n[1], s.recall[1]);
    fprintf(fp, ", \"precision_G\": ");
    put_pct(fp, s.said_n[1], s.precision[1]);
    fprintf(fp, ", \"recall_O\": ");
    put_pct(fp, s.truth_n[2], s.recall[2]);
    fprintf(fp, ", \"precision_O\": ");
    put_pct(fp, s.said_n[2], s.precision[2]);
    fprintf(fp, "}");
}

static void put_counts(FILE *fp, const char *ind, const tl_eval_counts_t *c)
{
    tl_eval_summary_t s;
    tl_eval_summarize(c, &s);
    put_counts_s(fp, ind, c, &s);
}

static void put_boundary(FILE *fp, const char *ind, const tl_eval_boundary_t *b)
{
    unsigned i;
    fprintf(fp,
            "%s\"boundary\": {\"err_boundary\": %llu, \"err_interior\": %llu, "
            "\"err_outside\": %llu, \"all_boundary\": %llu, \"all_interior\": %llu, "
            "\"all_outside\": %llu, \"err_hist\": [",
            ind, (unsigned long long)b->err_boundary, (unsigned long long)b->err_interior,
            (unsigned long long)b->err_outside, (unsigned long long)b->all_boundary,
            (unsigned long long)b->all_interior, (unsigned long long)b->all_outside);
    for (i = 0; i < TL_BD_BINS; i++)
        fprintf(fp, "%s%llu", i ? ", " : "", (unsigned long long)b->err_hist[i]);
    fprintf(fp, "]}");
}

static void put_stereo(FILE *fp, const char *ind, const uint64_t *st)
{
    uint64_t n, agree;
    tl_eval_stereo_agreement(st, &n, &agree);
    fprintf(fp, "%s\"stereo\": ", ind);
    put_matrix9(fp, st);
    fprintf(fp, ",\n%s\"stereo_summary\": {\"points\": %llu, \"agree\": %llu, \"pct\": %.4f}", ind,
            (unsigned long long)n, (unsigned long long)agree,
            n ? 100.0 * (double)agree / (double)n : 0.0);
}

static void put_pairs(FILE *fp, const char *ind, const tl_eval_pair_t *p, uint32_t n)
{
    uint32_t i;
    fprintf(fp, "%s\"labeler_pairs\": [", ind);
    for (i = 0; i < n; i++) {
        double kappa, po;
        int ok = tl_cohen_kappa(&p[i].m[0][0], 3, &kappa, &po) == 0;
        fprintf(fp, "%s{\"a\": ", i ? ", " : "");
        put_str(fp, p[i].a);
        fprintf(fp, ", \"b\": ");
        put_str(fp, p[i].b);
        fprintf(fp, ", \"matrix\": ");
        put_matrix(fp, p[i].m);
        fprintf(fp, ", \"pct_agreement\": %.4f, \"kappa\": ", 100.0 * po);
        if (ok)
            fprintf(fp, "%.4f}", kappa);
        else
            fprintf(fp, "null}");
    }
    fprintf(fp, "]");
}

static void put_variants(FILE *fp, const char *ind, const tl_eval_variant_t *v, uint32_t n)
{
    uint32_t i;
    char ind2[32];
    snprintf(ind2, sizeof ind2, "%s  ", ind);
    fprintf(fp, "%s\"variants\": [", ind);
    for (i = 0; i < n; i++) {
        fprintf(fp, "%s\n%s{\"name\": ", i ? "," : "", ind2);
        put_str(fp, v[i].name);
        fprintf(fp, ",\n");
        put_counts(fp, ind2, &v[i].counts);
        fprintf(fp, "}");
    }
    fprintf(fp, "]");
}

static void put_u32_array(FILE *fp, const uint32_t *a, uint32_t n)
{
    uint32_t i;
    fputc('[', fp);
    for (i = 0; i < n; i++)
        fprintf(fp, "%s%u", i ? "," : "", a[i]);
    fputc(']', fp);
}

int tl_eval_write_json_fp(FILE *fp, const tl_eval_run_t *run)
{
    tl_eval_total_t t;
    tl_eval_summary_t ts;
    uint32_t i, j;
    const char *ind = "      ";
    tl_eval_total(run, &t);
    fprintf(fp, "{\n  \"travlearn_eval\": %d,\n  \"version\": \"%s\",\n", TL_EVAL_JSON_FORMAT,
            TL_VERSION_STRING);
    fprintf(fp, "  \"range_radius_px\": %d,\n  \"logs\": [", TL_EVAL_RANGE_RADIUS_PX);
    for (i = 0; i < run->n_logs; i++) {
        const tl_eval_log_t *lg = &run->logs[i];
        fprintf(fp, "%s\n    {\n%s\"log\": ", i ? "," : "", ind);
        put_str(fp, lg->log_path);
        fprintf(fp, ",\n%s\"gt\": ", ind);
        put_str(fp, lg->gt_path);
        fprintf(fp, ",\n%s\"frames\": %u, \"gt_frames\": %u, \"window\": %u, \"gt_rows\": %llu, "
                    "\"extra_rows\": %llu,\n",
                ind, lg->frames, lg->gt_frames, lg->window, (unsigned long long)lg->gt_rows,
                (unsigned long long)lg->extra_rows);
        put_counts(fp, ind, &lg->counts);
        fprintf(fp, ",\n");
        put_boundary(fp, ind, &lg->boundary);
        fprintf(fp, ",\n");
        put_stereo(fp, ind, &lg->stereo[0][0]);
        fprintf(fp, ",\n");
        put_pairs(fp, ind, lg->pairs, lg->n_pairs);
        fprintf(fp, ",\n");
        put_variants(fp, ind, lg->variants, lg->n_variants);
        fprintf(fp, ",\n%s\"series\": {\"models\": [", ind);
        for (j = 0; j < lg->frames; j++)
            fprintf(fp, "%s%u", j ? "," : "", lg->series_models[j]);
        fprintf(fp, "],\n%s  \"usable\": ", ind);
        put_u32_array(fp, lg->series_usable, lg->frames);
        fprintf(fp, ",\n%s  \"correct\": ", ind);
        put_u32_array(fp, lg->series_correct, lg->frames);
        fprintf(fp, "}\n    }");
    }
    fprintf(fp, "\n  ],\n  \"total\": {\n    \"logs\": %u, \"frames\": %u, \"gt_frames\": %u, "
                "\"gt_rows\": %llu, \"extra_rows\": %llu,\n",
            t.logs, t.frames, t.gt_frames, (unsigned long long)t.gt_rows,
            (unsigned long long)t.extra_rows);
    tl_eval_summarize_total(&t, &ts);
    put_counts_s(fp, "    ", &t.counts, &ts);
    fprintf(fp, ",\n");
    put_boundary(fp, "    ", &t.boundary);
    fprintf(fp, ",\n");
    put_stereo(fp, "    ", &t.stereo[0][0]);
    fprintf(fp, ",\n");
    put_pairs(fp, "    ", t.pairs, t.n_pairs);
    fprintf(fp, ",\n");
    put_variants(fp, "    ", t.variants, t.n_variants);
    fprintf(fp, "\n  }\n}\n");
    return ferror(fp) ? -1 : 0;
}

int tl_eval_write_json(const char *path, const tl_eval_run_t *run, char *msg, size_t msg_len)
{
    return tl_eval_write_file(path, tl_eval_write_json_fp, run, msg, msg_len);
}
