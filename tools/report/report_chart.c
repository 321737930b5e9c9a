/*
 * The report's charts, inline SVG: per log, agreement with the person over
 * time (per frame as dots, cumulative as a line, left axis) and the model
 * count (right axis), with axis titles and time ticks; the histogram of
 * the errors' distances to a class boundary.
 *
 * The time axis is the frames' own times (since the log's first frame);
 * results merged from files carry no times, and then the axis counts
 * frames.
 */
#include <math.h>
#include <string.h>

#include "report.h"

#define CHART_W 760
#define CHART_H 250
#define CHART_POINTS 600u

/* A tick step of 1, 2 or 5 times a power of ten giving at most ~8 ticks. */
static double nice_step(double span)
{
    double raw = span / 8.0, p, m;
    if (!(raw > 0))
        return 1.0;
    p = pow(10.0, floor(log10(raw)));
    m = raw / p;
    return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

/* A time tick's label: seconds, or minutes:seconds past two minutes. */
static void tick_label(char *buf, size_t n, double t, double step, double span)
{
    if (span >= 120.0 && step >= 1.0)
        snprintf(buf, n, "%u:%02u", (unsigned)(t / 60.0), (unsigned)fmod(t, 60.0));
    else if (step >= 1.0)
        snprintf(buf, n, "%.0f", t);
    else
        snprintf(buf, n, "%.*f", step >= 0.1 ? 1 : 2, t);
}

/* Is the log's time series usable for an axis (known, non-decreasing)? */
static int has_times(const tl_eval_log_t *lg)
{
    uint32_t i;
    if (!lg->have_times || !lg->series_t_ns || lg->frames < 2)
        return 0;
    for (i = 1; i < lg->frames; i++)
        if (lg->series_t_ns[i] < lg->series_t_ns[i - 1])
            return 0;
    return lg->series_t_ns[lg->frames - 1] > lg->series_t_ns[0];
}

static void put_chart(FILE *fp, const tl_eval_log_t *lg)
{
    const double L = 58, R = 58, T = 14, B = 46;
    const double pw = CHART_W - L - R, ph = CHART_H - T - B;
    const int timed = has_times(lg);
    const double span = timed ? (double)(lg->series_t_ns[lg->frames - 1] - lg->series_t_ns[0]) / 1e9
                              : (double)(lg->frames > 1 ? lg->frames - 1 : 1);
    uint32_t i, max_models = 1, step;
    uint64_t cu = 0, cc = 0;
    double tick;
    uint32_t k, n_ticks;
    int first;
    if (lg->frames == 0)
        return;
    for (i = 0; i < lg->frames; i++)
        if (lg->series_models[i] > max_models)
            max_models = lg->series_models[i];
    step = (lg->frames + CHART_POINTS - 1) / CHART_POINTS;
    if (step < 1)
        step = 1;
/* x of frame f: by its time, or by its index */
#define XT(s) (L + pw * (s) / span)
#define XF(f)                                                                                 \
    (lg->frames < 2 ? L + pw / 2                                                              \
     : timed        ? XT((double)(lg->series_t_ns[f] - lg->series_t_ns[0]) / 1e9)             \
                    : XT((double)(f)))
#define YP(p) (T + ph * (1.0 - (p) / 100.0))
#define YM(m) (T + ph * (1.0 - (double)(m) / (double)max_models))
    fprintf(fp, "<svg class=\"chart\" xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
                "height=\"%d\" viewBox=\"0 0 %d %d\" font-size=\"11\" font-family=\"sans-serif\">\n",
            CHART_W, CHART_H, CHART_W, CHART_H);
    fprintf(fp, "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"#fafafa\" "
                "stroke=\"#999\"/>\n",
            L, T, pw, ph);
    /* left axis: % correct; right axis: models */
    for (i = 0; i <= 4; i++) {
        double y = YP(25.0 * i);
        fprintf(fp, "<line x1=\"%.0f\" x2=\"%.0f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                    "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%u%%</text>"
                    "<text x=\"%.0f\" y=\"%.1f\" fill=\"#a05000\">%u</text>\n",
                L, L + pw, y, y, L - 4, y + 4, 25 * i, L + pw + 4, y + 4,
                (unsigned)((max_models * i + 2) / 4));
    }
    fprintf(fp, "<text class=\"axis-title\" transform=\"translate(14 %.0f) rotate(-90)\" "
                "text-anchor=\"middle\">%% correct</text>\n"
                "<text class=\"axis-title\" transform=\"translate(%d %.0f) rotate(90)\" "
                "text-anchor=\"middle\" fill=\"#a05000\">models</text>\n",
            T + ph / 2, CHART_W - 12, T + ph / 2);
    /* bottom axis: time (or frames) with ticks */
    tick = nice_step(span);
    if (!timed && tick < 1.0)
        tick = 1.0;
    /* An integer counter (nice_step keeps it to about 8 ticks). */
    n_ticks = (uint32_t)(span * (1.0 + 1e-9) / tick);
    for (k = 0; k <= n_ticks; k++) {
        char label[32];
        const double t = tick * (double)k;
        double x = lg->frames < 2 ? L + pw / 2 : XT(t);
        if (timed)
            tick_label(label, sizeof label, t, tick, span);
        else
            snprintf(label, sizeof label, "%.0f", t);
        fprintf(fp, "<line class=\"tick\" x1=\"%.1f\" x2=\"%.1f\" y1=\"%.0f\" y2=\"%.0f\" "
                    "stroke=\"#999\"/><text x=\"%.1f\" y=\"%.0f\" text-anchor=\"middle\">%s</text>\n",
                x, x, T + ph, T + ph + 5, x, T + ph + 17, label);
        if (lg->frames < 2)
            break;
    }
    if (timed)
        fprintf(fp, "<text class=\"axis-title\" x=\"%.0f\" y=\"%d\" text-anchor=\"middle\">time "
                    "since the first frame (%s); frames 0 .. %u</text>\n",
                L + pw / 2, CHART_H - 8, span >= 120.0 && tick >= 1.0 ? "min:s" : "s",
                lg->frames - 1);
    else
        fprintf(fp, "<text class=\"axis-title\" x=\"%.0f\" y=\"%d\" text-anchor=\"middle\">frame "
                    "(0 .. %u; these results carry no frame times)</text>\n",
                L + pw / 2, CHART_H - 8, lg->frames - 1);
    /* per-frame agreement */
    fprintf(fp, "<g fill=\"#8080ff\">");
    for (i = 0; i < lg->frames; i++)
        if (lg->series_usable[i])
            fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.8\"/>", XF(i),
                    YP(tl_report_pct(lg->series_correct[i], lg->series_usable[i])));
    fprintf(fp, "</g>\n");
    /* cumulative agreement */
    fprintf(fp, "<polyline fill=\"none\" stroke=\"#0000c0\" stroke-width=\"2\" points=\"");
    first = 1;
    for (i = 0; i < lg->frames; i++) {
        int last = i + 1 == lg->frames;
        cu += lg->series_usable[i];
        cc += lg->series_correct[i];
        if (cu && (lg->series_usable[i] || last) && (i % step == 0 || last)) {
            fprintf(fp, "%s%.1f,%.1f", first ? "" : " ", XF(i), YP(tl_report_pct(cc, cu)));
            first = 0;
        }
    }
    fprintf(fp, "\"/>\n");
    /* model count */
    fprintf(fp, "<polyline fill=\"none\" stroke=\"#e07000\" stroke-width=\"1.5\" points=\"");
    for (i = 0; i < lg->frames; i += step)
        fprintf(fp, "%s%.1f,%.1f", i ? " " : "", XF(i), YM(lg->series_models[i]));
    if ((lg->frames - 1) % step)
        fprintf(fp, " %.1f,%.1f", XF(lg->frames - 1), YM(lg->series_models[lg->frames - 1]));
    fprintf(fp, "\"/>\n</svg>\n");
#undef XT
#undef XF
#undef YP
#undef YM
}

void tl_report_charts(FILE *fp, const tl_eval_run_t *run)
{
    uint32_t i;
    fprintf(fp, "<h2>Over time</h2>\n<p class=\"note\"><span style=\"color:#0000c0\">&#9632;"
                "</span> cumulative %% correct, <span style=\"color:#8080ff\">&#9679;</span> %% "
                "correct in the frame (left axis); <span style=\"color:#e07000\">&#9632;</span> "
                "models (right axis)</p>\n");
    for (i = 0; i < run->n_logs; i++) {
        fprintf(fp, "<h3>");
        tl_report_put_html(fp, tl_report_base_name(run->logs[i].log_path));
        fprintf(fp, "</h3>\n");
        put_chart(fp, &run->logs[i]);
    }
}

void tl_report_histogram(FILE *fp, const tl_eval_boundary_t *b)
{
    uint64_t max = 1;
    unsigned i;
    for (i = 0; i < TL_BD_BINS; i++)
        if (b->err_hist[i] > max)
            max = b->err_hist[i];
    fprintf(fp, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"420\" height=\"%u\" "
                "font-size=\"11\" font-family=\"sans-serif\">\n",
            TL_BD_BINS * 18u + 4u);
    for (i = 0; i < TL_BD_BINS; i++) {
        double w = 250.0 * (double)b->err_hist[i] / (double)max;
        fprintf(fp, "<text x=\"90\" y=\"%u\" text-anchor=\"end\">%s</text>"
                    "<rect x=\"96\" y=\"%u\" width=\"%.1f\" height=\"13\" fill=\"#c04040\"/>"
                    "<text x=\"%.1f\" y=\"%u\">%llu</text>\n",
                i * 18u + 14u, tl_bd_bin_names[i], i * 18u + 3u, w, 100.0 + w, i * 18u + 14u,
                (unsigned long long)b->err_hist[i]);
    }
    fprintf(fp, "</svg>\n");
}
