/*
 * The evaluation report: one self-contained HTML file (no scripts, nothing
 * fetched: tables are HTML, charts and frames inline SVG, frame images
 * data: URIs). This file writes the document and its tables; the frames,
 * the charts and the provenance block are report_frames.c, report_chart.c
 * and report_prov.c, the text helpers report_text.c (report.h).
 */
#include <string.h>

#include "report.h"

/* ------------------------------------------------------------------------ */
/* Tables                                                                   */
/* ------------------------------------------------------------------------ */

static void td_name(FILE *fp, const char *name, int bold)
{
    fprintf(fp, "<tr%s><td class=\"l\">", bold ? " class=\"all\"" : "");
    tl_report_put_html(fp, name);
    fprintf(fp, "</td>");
}

static void tr_main(FILE *fp, const char *name, const tl_eval_counts_t *c, int bold)
{
    tl_eval_summary_t s;
    tl_eval_summarize(c, &s);
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu</td><td>%llu</td><td>%llu</td><td>%llu</td><td>%llu</td>",
            (unsigned long long)s.gt_points, (unsigned long long)s.unusable,
            (unsigned long long)s.usable, (unsigned long long)s.correct,
            (unsigned long long)s.incorrect);
    if (s.usable)
        fprintf(fp, "<td>%.1f</td><td>%.1f &ndash; %.1f</td>", s.pct_correct, s.ci_lo, s.ci_hi);
    else
        fprintf(fp, "<td>&ndash;</td><td>&ndash;</td>");
    fprintf(fp, "<td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td></tr>\n",
            (unsigned long long)s.not_classified, tl_report_pct(s.not_classified, s.incorrect),
            (unsigned long long)s.obstacle_for_ground,
            tl_report_pct(s.obstacle_for_ground, s.incorrect),
            (unsigned long long)s.ground_for_obstacle,
            tl_report_pct(s.ground_for_obstacle, s.incorrect));
}

static void tr_boundary(FILE *fp, const char *name, const tl_eval_boundary_t *b, int bold)
{
    uint64_t e = b->err_boundary + b->err_interior, a = b->all_boundary + b->all_interior;
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td><td>%llu</td>"
                "<td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td></tr>\n",
            (unsigned long long)b->err_boundary, tl_report_pct(b->err_boundary, e),
            (unsigned long long)b->err_interior, tl_report_pct(b->err_interior, e),
            (unsigned long long)b->err_outside, (unsigned long long)b->all_boundary,
            tl_report_pct(b->all_boundary, a), (unsigned long long)b->all_interior,
            tl_report_pct(b->all_interior, a));
}

static void tr_stereo(FILE *fp, const char *name, const uint64_t *st, int bold)
{
    uint64_t n, agree;
    double lo, hi;
    tl_eval_stereo_agreement(st, &n, &agree);
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu</td><td>%llu</td>", (unsigned long long)n, (unsigned long long)agree);
    if (tl_wilson95(agree, n, &lo, &hi) == 0)
        fprintf(fp, "<td>%.1f</td><td>%.1f &ndash; %.1f</td>", tl_report_pct(agree, n), 100 * lo,
                100 * hi);
    else
        fprintf(fp, "<td>&ndash;</td><td>&ndash;</td>");
    fprintf(fp, "<td>%llu</td><td>%llu</td></tr>\n", (unsigned long long)st[1 * 3 + 2],
            (unsigned long long)st[2 * 3 + 1]);
}

static void tr_pair(FILE *fp, const char *name, const tl_eval_pair_t *p, int bold)
{
    double kappa, po;
    uint64_t n = 0;
    unsigned i, j;
    int ok = tl_cohen_kappa(&p->m[0][0], 3, &kappa, &po) == 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            n += p->m[i][j];
    td_name(fp, name, bold);
    fprintf(fp, "<td class=\"l\">");
    tl_report_put_html(fp, p->a);
    fprintf(fp, " / ");
    tl_report_put_html(fp, p->b);
    fprintf(fp, "</td><td>%llu</td><td>%.1f</td>", (unsigned long long)n, 100.0 * po);
    if (ok)
        fprintf(fp, "<td>%.3f</td></tr>\n", kappa);
    else
        fprintf(fp, "<td>n/a</td></tr>\n");
}

static void td_pct_or_dash(FILE *fp, uint64_t den, double v)
{
    if (den)
        fprintf(fp, "<td>%.1f</td>", v);
    else
        fprintf(fp, "<td>&ndash;</td>");
}

/* Against chance (tl_eval_summarize): % correct beside the majority-class
 * baseline, and recall and precision per class. */
static void tr_chance(FILE *fp, const char *name, const tl_eval_summary_t *s, int bold)
{
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu</td>", (unsigned long long)s->usable);
    if (!s->usable) {
        fprintf(fp, "<td colspan=\"8\" class=\"l\">no usable points</td></tr>\n");
        return;
    }
    fprintf(fp, "<td>%.1f</td><td>%s</td><td>%.1f</td><td>%+.1f</td>", s->pct_correct,
            s->majority == TL_CLASS_GROUND     ? "G"
            : s->majority == TL_CLASS_OBSTACLE ? "O"
                                               : "per log",
            s->pct_baseline, s->pct_correct - s->pct_baseline);
    td_pct_or_dash(fp, s->truth_n[TL_CLASS_GROUND], s->recall[TL_CLASS_GROUND]);
    td_pct_or_dash(fp, s->said_n[TL_CLASS_GROUND], s->precision[TL_CLASS_GROUND]);
    td_pct_or_dash(fp, s->truth_n[TL_CLASS_OBSTACLE], s->recall[TL_CLASS_OBSTACLE]);
    td_pct_or_dash(fp, s->said_n[TL_CLASS_OBSTACLE], s->precision[TL_CLASS_OBSTACLE]);
    fprintf(fp, "</tr>\n");
}

/* The confusion matrix: the person's label (rows; U is not scored) by the
 * system's (columns), counts and the share of the row. */
static void put_confusion(FILE *fp, const char *name, const tl_eval_counts_t *c)
{
    static const char *const rows[3] = {"person G", "person O", "person U (not scored)"};
    static const uint8_t row_cls[3] = {TL_CLASS_GROUND, TL_CLASS_OBSTACLE, TL_CLASS_UNKNOWN};
    static const uint8_t col_cls[3] = {TL_CLASS_GROUND, TL_CLASS_OBSTACLE, TL_CLASS_UNKNOWN};
    unsigned r, k;
    fprintf(fp, "<table class=\"confusion\"><caption>");
    tl_report_put_html(fp, name);
    fprintf(fp, "</caption><tr><th></th><th>system G</th><th>system O</th><th>not classified"
                "</th><th>total</th></tr>\n");
    for (r = 0; r < 3; r++) {
        const uint64_t *m = c->m[row_cls[r]];
        uint64_t total = m[0] + m[1] + m[2];
        fprintf(fp, "<tr%s><th class=\"l\">%s</th>", r == 2 ? " class=\"u\"" : "", rows[r]);
        for (k = 0; k < 3; k++) {
            uint64_t v = m[col_cls[k]];
            int hit = r < 2 && col_cls[k] == row_cls[r];
            fprintf(fp, "<td%s>%llu <small>(%.0f%%)</small></td>", hit ? " class=\"hit\"" : "",
                    (unsigned long long)v, tl_report_pct(v, total));
        }
        fprintf(fp, "<td>%llu</td></tr>\n", (unsigned long long)total);
    }
    fprintf(fp, "</table>\n");
}

/* Where variant `name` of a log is, or NULL. */
static const tl_eval_variant_t *find_variant(const tl_eval_log_t *lg, const char *name)
{
    uint32_t j;
    for (j = 0; j < lg->n_variants; j++)
        if (strcmp(lg->variants[j].name, name) == 0)
            return &lg->variants[j];
    return NULL;
}

static void td_pct(FILE *fp, const tl_eval_counts_t *c, int bold)
{
    tl_eval_summary_t s;
    tl_eval_summarize(c, &s);
    if (s.usable)
        fprintf(fp, "<td%s>%.1f <small>(%llu)</small></td>", bold ? " class=\"b\"" : "",
                s.pct_correct, (unsigned long long)s.usable);
    else
        fprintf(fp, "<td>&ndash;</td>");
}

/* The paper's Table VI, per log: a row per log, a column per variant,
 * % correct of the usable points; then the total. */
static void put_ablation(FILE *fp, const tl_eval_run_t *run, const tl_eval_total_t *t,
                         const char *all)
{
    uint32_t i, j;
    fprintf(fp, "<h2>Ablation</h2>\n<table><tr><th class=\"l\">log</th><th>majority "
                "baseline</th>");
    for (j = 0; j < t->n_variants; j++) {
        fprintf(fp, "<th>");
        tl_report_put_html(fp, t->variants[j].name);
        fprintf(fp, "</th>");
    }
    fprintf(fp, "</tr>\n");
    for (i = 0; i < run->n_logs; i++) {
        tl_eval_summary_t s;
        tl_eval_summarize(&run->logs[i].counts, &s);
        td_name(fp, tl_report_base_name(run->logs[i].log_path), 0);
        td_pct_or_dash(fp, s.usable, s.pct_baseline);
        for (j = 0; j < t->n_variants; j++) {
            const tl_eval_variant_t *v = find_variant(&run->logs[i], t->variants[j].name);
            if (v)
                td_pct(fp, &v->counts, 0);
            else
                fprintf(fp, "<td>&ndash;</td>");
        }
        fprintf(fp, "</tr>\n");
    }
    td_name(fp, all, 1);
    {
        tl_eval_summary_t s;
        tl_eval_summarize_total(t, &s);
        td_pct_or_dash(fp, s.usable, s.pct_baseline);
    }
    for (j = 0; j < t->n_variants; j++)
        td_pct(fp, &t->variants[j].counts, 1);
    fprintf(fp, "</tr>\n</table>\n<p class=\"note\">%% correct of the usable points (their "
                "number in brackets), each log replayed once per variant from no models. A "
                "variant whose config is invalid for a log is left out (&ndash;).</p>\n");
    fprintf(fp, "<table><tr><th class=\"l\">variant (%s)</th><th>GT points</th>"
                "<th>U (not usable)</th><th>usable</th><th>correct</th><th>incorrect</th>"
                "<th>%% correct</th><th>Wilson 95%% CI</th><th>not classified</th>"
                "<th>obstacle for ground</th><th>ground for obstacle</th></tr>\n",
            all);
    for (j = 0; j < t->n_variants; j++)
        tr_main(fp, t->variants[j].name, &t->variants[j].counts, j == 0);
    fprintf(fp, "</table>\n");
}

static const char *css =
    "body{font-family:sans-serif;margin:20px;color:#222;background:#fff;max-width:1150px}"
    "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}"
    "h3{font-size:14px}"
    "table{border-collapse:collapse;font-size:13px;margin:6px 0}"
    "td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}"
    "th{background:#e8e8f0}td.l,th.l{text-align:left}tr.all{font-weight:bold;background:#f4f4f4}"
    "td.b{font-weight:bold}td.hit{background:#e4f4e4}tr.u{color:#777}"
    "table.confusion{display:inline-table;margin:6px 14px 6px 0;vertical-align:top}"
    "caption{font-size:12px;font-weight:bold;text-align:left}"
    "table.prov td{font-size:12px}code{font-size:12px}"
    "p.note{font-size:12px;color:#555;margin:4px 0}"
    ".legend{font-size:12px;margin:6px 0 10px}"
    ".legend span{display:inline-block;margin:2px 14px 2px 0;white-space:nowrap}"
    ".legend svg,.legend i{display:inline-block;width:16px;height:16px;vertical-align:middle;"
    "margin-right:5px;border:1px solid #777}"
    /* frames: thumbnails that open over the page when clicked (:target) */
    "figure.frame{display:inline-block;width:320px;margin:10px;vertical-align:top}"
    /* markers at the image's edge show whole, over the margin */
    "figure.frame svg{display:block;width:100%;height:auto;outline:1px solid #999;"
    "overflow:visible}"
    "figure.frame a.open{display:block;cursor:zoom-in}"
    "figcaption{font-size:12px}a.close{display:none}"
    "figure.frame:target{position:fixed;left:0;top:0;right:0;bottom:0;width:auto;margin:0;"
    "z-index:10;background:rgba(0,0,0,.95);color:#fff;display:flex;flex-direction:column;"
    "align-items:center;justify-content:center}"
    "figure.frame:target svg{width:94vw;max-height:86vh}"
    "figure.frame:target a.open{cursor:default}"
    "figure.frame:target a.close{display:inline;color:#fff;margin-left:12px}";

int tl_report_html_write(const char *path, const tl_eval_run_t *run, char *msg, size_t msg_len)
{
    return tl_eval_write_file(path, tl_report_html_write_fp, run, msg, msg_len);
}

int tl_report_html_write_fp(FILE *fp, const tl_eval_run_t *run)
{
    tl_eval_total_t t;
    char all[64];
    uint32_t i, j;
    int any_pairs = 0;
    tl_eval_total(run, &t);
    snprintf(all, sizeof all, "all (%u log%s)", t.logs, t.logs == 1 ? "" : "s");

    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                "<title>travlearn evaluation</title>\n<style>%s</style></head><body>\n",
            css);
    fprintf(fp, "<h1>travlearn evaluation</h1>\n<p>travlearn %s. %u log%s, %u frames, %u "
                "frames with ground truth, %llu ground-truth rows.%s "
                "<a href=\"#provenance\">What produced this report</a>.</p>\n",
            TL_VERSION_STRING, t.logs, t.logs == 1 ? "" : "s", t.frames, t.gt_frames,
            (unsigned long long)t.gt_rows,
            run->merged ? " Merged from results files: frames and points are not shown." : "");
    fprintf(fp, "<p class=\"note\">Each log is replayed from the model set its run started from "
                "(empty unless the log records one; --models replaces it); at every frame "
                "with ground truth, its points are classified by that frame's output, i.e. with "
                "what has been learned so far.</p>\n");

    fprintf(fp, "<h2>Agreement with the person</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>GT points</th><th>U (not usable)</th><th>usable</th><th>correct</th>"
                "<th>incorrect</th><th>%% correct</th><th>Wilson 95%% CI</th>"
                "<th>not classified</th><th>obstacle for ground</th><th>ground for obstacle</th>"
                "</tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_main(fp, tl_report_base_name(run->logs[i].log_path), &run->logs[i].counts, 0);
    tr_main(fp, all, &t.counts, 1);
    fprintf(fp, "</table>\n<p class=\"note\">The person's U labels are not usable and are left "
                "out of the score. Error shares are of the incorrect points; \"not classified\" "
                "includes %llu usable points outside the classified region.</p>\n",
            (unsigned long long)t.counts.outside);

    fprintf(fp, "<h2>Against chance</h2>\n<table><tr><th class=\"l\">log</th><th>usable</th>"
                "<th>%% correct</th><th>majority class</th><th>%% baseline</th><th>above</th>"
                "<th>G recall</th><th>G precision</th><th>O recall</th><th>O precision</th>"
                "</tr>\n");
    for (i = 0; i < run->n_logs; i++) {
        tl_eval_summary_t s;
        tl_eval_summarize(&run->logs[i].counts, &s);
        tr_chance(fp, tl_report_base_name(run->logs[i].log_path), &s, 0);
    }
    {
        tl_eval_summary_t s;
        tl_eval_summarize_total(&t, &s);
        tr_chance(fp, all, &s, 1);
    }
    fprintf(fp, "</table>\n<p class=\"note\">The majority baseline always answers the more "
                "frequent usable class of the log's truth (in total, each log its own). Recall "
                "of a class: its points the system called so; precision: the points the system "
                "called so that are; \"not classified\" counts as wrong (%%).</p>\n");

    fprintf(fp, "<h2>Confusion matrix</h2>\n");
    if (run->n_logs > 1)
        for (i = 0; i < run->n_logs; i++)
            put_confusion(fp, tl_report_base_name(run->logs[i].log_path), &run->logs[i].counts);
    put_confusion(fp, all, &t.counts);
    fprintf(fp, "<p class=\"note\">Rows: what the person said; columns: what the system said "
                "(\"not classified\": no model matched the window, or the point is outside the "
                "classified grid); in brackets the share of the row. The green cells are the "
                "correct points.</p>\n");

    fprintf(fp, "<h2>Where the errors are</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>errors at a boundary</th><th>errors interior</th><th>errors outside grid</th>"
                "<th>all usable at a boundary</th><th>all usable interior</th></tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_boundary(fp, tl_report_base_name(run->logs[i].log_path), &run->logs[i].boundary, 0);
    tr_boundary(fp, all, &t.boundary, 1);
    fprintf(fp, "</table>\n<p class=\"note\">Distance from each error to the nearest edge between "
                "a ground and an obstacle window in the system's classified image; \"at a "
                "boundary\" is nearer than one window edge. The last two columns give the same "
                "split for every usable point, the rate to compare with.</p>\n");
    tl_report_histogram(fp, &t.boundary);

    fprintf(fp, "<h2>Stereo labeller against the person</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>points with range</th><th>agree</th><th>%% agree</th><th>Wilson 95%% CI</th>"
                "<th>person G, range O</th><th>person O, range G</th></tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_stereo(fp, tl_report_base_name(run->logs[i].log_path), &run->logs[i].stereo[0][0], 0);
    tr_stereo(fp, all, &t.stereo[0][0], 1);
    fprintf(fp, "</table>\n<p class=\"note\">Ground-truth points labelled G or O with a labelled "
                "range point within %d px (the paper found 91%% for its stereo detector).</p>\n",
            TL_EVAL_RANGE_RADIUS_PX);

    for (i = 0; i < run->n_logs; i++)
        any_pairs |= run->logs[i].n_pairs > 0;
    fprintf(fp, "<h2>Two labellers</h2>\n");
    if (any_pairs) {
        fprintf(fp, "<table><tr><th class=\"l\">log</th><th class=\"l\">labellers</th>"
                    "<th>points</th><th>%% agreement</th><th>Cohen's kappa</th></tr>\n");
        for (i = 0; i < run->n_logs; i++)
            for (j = 0; j < run->logs[i].n_pairs; j++)
                tr_pair(fp, tl_report_base_name(run->logs[i].log_path), &run->logs[i].pairs[j], 0);
        for (j = 0; j < t.n_pairs; j++)
            tr_pair(fp, all, &t.pairs[j], 1);
        fprintf(fp, "</table>\n");
    } else {
        fprintf(fp, "<p class=\"note\">No point was labelled by more than one labeller.</p>\n");
    }

    if (t.n_variants)
        put_ablation(fp, run, &t, all);
    tl_report_charts(fp, run);
    tl_report_frames(fp, run);
    tl_report_provenance(fp, run);
    fprintf(fp, "</body></html>\n");
    return ferror(fp) ? -1 : 0;
}
