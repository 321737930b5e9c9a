/*
 * The evaluation report: one self-contained HTML file. Tables are HTML,
 * charts and frames are inline SVG, frame images are data: URIs (PNG
 * through the port layer, or BMP when that fails), so the file opens
 * anywhere without a network. Frames are shown at most REPORT_MAX_W pixels
 * wide (box-averaged) to keep the file small; overlays use the frame's
 * native pixel coordinates through the SVG viewBox.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eval.h"
#include "travlearn/image.h"
#include "travlearn/port.h"

#define REPORT_MAX_W 320u
#define CHART_W 760
#define CHART_H 220
#define CHART_POINTS 600u

/* The paper's colours: traversable yellow, not traversable magenta. */
#define COLOR_GROUND "#ffff00"
#define COLOR_OBSTACLE "#ff00ff"

static void put_html(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

static double share_pct(uint64_t k, uint64_t n)
{
    return n ? 100.0 * (double)k / (double)n : 0.0;
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* ------------------------------------------------------------------------ */
/* Images                                                                   */
/* ------------------------------------------------------------------------ */

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void put_base64(FILE *fp, const uint8_t *d, size_t n)
{
    size_t i;
    for (i = 0; i + 2 < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (uint32_t)d[i + 1] << 8 | d[i + 2];
        fputc(b64[v >> 18], fp);
        fputc(b64[(v >> 12) & 63], fp);
        fputc(b64[(v >> 6) & 63], fp);
        fputc(b64[v & 63], fp);
    }
    if (n - i == 1) {
        uint32_t v = (uint32_t)d[i] << 16;
        fputc(b64[v >> 18], fp);
        fputc(b64[(v >> 12) & 63], fp);
        fputs("==", fp);
    } else if (n - i == 2) {
        uint32_t v = (uint32_t)d[i] << 16 | (uint32_t)d[i + 1] << 8;
        fputc(b64[v >> 18], fp);
        fputc(b64[(v >> 12) & 63], fp);
        fputc(b64[(v >> 6) & 63], fp);
        fputc('=', fp);
    }
}

/* Box-average the snapshot down by an integer factor so it is at most
 * REPORT_MAX_W wide. Returns a malloc'd packed RGB image. */
static uint8_t *shrink(const tl_eval_snapshot_t *s, uint32_t *w, uint32_t *h)
{
    uint32_t f = (s->width + REPORT_MAX_W - 1) / REPORT_MAX_W, x, y, c;
    uint8_t *out;
    if (f < 1)
        f = 1;
    *w = s->width / f;
    *h = s->height / f;
    if (*w == 0 || *h == 0) {
        f = 1;
        *w = s->width;
        *h = s->height;
    }
    out = malloc((size_t)*w * *h * 3u);
    if (!out)
        return NULL;
    for (y = 0; y < *h; y++)
        for (x = 0; x < *w; x++)
            for (c = 0; c < 3; c++) {
                uint32_t sum = 0, i, j;
                for (j = 0; j < f; j++)
                    for (i = 0; i < f; i++)
                        sum += s->rgb[((size_t)(y * f + j) * s->width + x * f + i) * 3u + c];
                out[((size_t)y * *w + x) * 3u + c] = (uint8_t)((sum + f * f / 2) / (f * f));
            }
    return out;
}

/* PNG bytes of an RGB image, through the port layer's encoder (OpenCV
 * picks the format from the file name, hence a private temporary folder). */
static uint8_t *encode_png(const uint8_t *rgb, uint32_t w, uint32_t h, size_t *len)
{
    char dir[] = "/tmp/tl_report_XXXXXX", file[64], msg[160];
    const char *tmp = getenv("TMPDIR");
    char dirbuf[512];
    tl_img_t img;
    tl_read_opts_t opt;
    uint8_t *buf = NULL;
    char *d;
    if (tmp && *tmp && strlen(tmp) < sizeof dirbuf - 24) {
        snprintf(dirbuf, sizeof dirbuf, "%s/tl_report_XXXXXX", tmp);
        d = mkdtemp(dirbuf);
    } else {
        d = mkdtemp(dir);
    }
    if (!d)
        return NULL;
    if (strlen(d) + 12 >= sizeof file) {
        rmdir(d);
        return NULL;
    }
    snprintf(file, sizeof file, "%s/frame.png", d);
    img.width = w;
    img.height = h;
    img.channels = 3;
    img.depth_bytes = 1;
    img.stride = w * 3u;
    img.data = (uint8_t *)(uintptr_t)rgb;
    /* Deflate never grows the pixels by more than its block and row
     * overheads, well inside 64 KiB plus one byte a row. */
    opt.max_bytes = (size_t)w * h * 3u + h + 65536u;
    opt.allow_nul = 1;
    opt.what = "PNG";
    if (tl_img_write_png(file, &img, msg, sizeof msg) == TL_OK) {
        char *data = NULL;
        if (tl_read_file(file, &opt, &data, len, msg, sizeof msg) == TL_OK && *len > 0)
            buf = (uint8_t *)data;
        else
            free(data);
    }
    unlink(file);
    rmdir(d);
    return buf;
}

static void le16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void le32(uint8_t *p, uint32_t v)
{
    le16(p, v & 0xFFFFu);
    le16(p + 2, v >> 16);
}

/* An uncompressed 24-bit BMP: bigger, but needs nothing. */
static uint8_t *encode_bmp(const uint8_t *rgb, uint32_t w, uint32_t h, size_t *len)
{
    uint32_t row = (w * 3u + 3u) & ~3u, y, x;
    size_t size = 54u + (size_t)row * h;
    uint8_t *b = calloc(1, size);
    if (!b)
        return NULL;
    b[0] = 'B';
    b[1] = 'M';
    le32(b + 2, (uint32_t)size);
    le32(b + 10, 54);
    le32(b + 14, 40);
    le32(b + 18, w);
    le32(b + 22, h);
    le16(b + 26, 1);
    le16(b + 28, 24);
    le32(b + 34, (uint32_t)(size - 54u));
    for (y = 0; y < h; y++) {
        uint8_t *dst = b + 54 + (size_t)row * (h - 1u - y); /* bottom-up */
        for (x = 0; x < w; x++) {
            const uint8_t *px = rgb + ((size_t)y * w + x) * 3u;
            dst[x * 3u] = px[2];
            dst[x * 3u + 1] = px[1];
            dst[x * 3u + 2] = px[0];
        }
    }
    *len = size;
    return b;
}

/* ------------------------------------------------------------------------ */
/* Frames with the classification and the ground-truth points               */
/* ------------------------------------------------------------------------ */

static void put_marker(FILE *fp, const tl_eval_point_t *p, double r)
{
    double x = (double)p->x + 0.5, y = (double)p->y + 0.5;
    switch ((tl_outcome_t)p->outcome) {
    case TL_OUTCOME_CORRECT:
        fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"none\" stroke=\"#00c000\" "
                    "stroke-width=\"%.1f\"/>",
                x, y, r, r / 3.0);
        break;
    case TL_OUTCOME_NOT_CLASSIFIED:
        fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"none\" stroke=\"#00e0ff\" "
                    "stroke-width=\"%.1f\"/>",
                x, y, r, r / 3.0);
        break;
    case TL_OUTCOME_OBSTACLE_FOR_GROUND:
    case TL_OUTCOME_GROUND_FOR_OBSTACLE:
        fprintf(fp, "<path d=\"M%.1f %.1fL%.1f %.1fM%.1f %.1fL%.1f %.1f\" stroke=\"%s\" "
                    "stroke-width=\"%.1f\"/>",
                x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r,
                p->outcome == TL_OUTCOME_OBSTACLE_FOR_GROUND ? "#ff2020" : "#2040ff", r / 2.5);
        break;
    default:
        fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"#a0a0a0\"/>", x, y, r / 3.0);
    }
}

static void put_snapshot(FILE *fp, const tl_eval_run_t *run, const tl_eval_snapshot_t *s)
{
    uint32_t w, h, r, c;
    size_t len = 0, i;
    uint8_t *small = shrink(s, &w, &h), *enc = NULL;
    const char *mime = "image/png";
    double marker = (double)(s->width > s->height ? s->width : s->height) / 80.0;
    uint64_t counts[5] = {0, 0, 0, 0, 0};
    const char *log = s->log < run->n_logs ? run->logs[s->log].log_path : "";
    if (marker < 2.0)
        marker = 2.0;
    if (small) {
        enc = encode_png(small, w, h, &len);
        if (!enc) {
            enc = encode_bmp(small, w, h, &len);
            mime = "image/bmp";
        }
    }
    for (i = 0; i < run->n_points; i++) {
        const tl_eval_point_t *p = &run->points[i];
        if (p->log == s->log && p->frame == s->frame && p->outcome < 5)
            counts[p->outcome]++;
    }
    fprintf(fp, "<figure><svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %u %u\" "
                "width=\"%u\" height=\"%u\">\n",
            s->width, s->height, w < 160 ? s->width : w, w < 160 ? s->height : h);
    if (enc) {
        fprintf(fp, "<image x=\"0\" y=\"0\" width=\"%u\" height=\"%u\" "
                    "preserveAspectRatio=\"none\" href=\"data:%s;base64,",
                s->width, s->height, mime);
        put_base64(fp, enc, len);
        fprintf(fp, "\"/>\n");
    } else {
        fprintf(fp, "<rect width=\"%u\" height=\"%u\" fill=\"#404040\"/>\n", s->width, s->height);
    }
    /* Window classes, one rect per run of equal windows in a row. */
    fprintf(fp, "<g fill-opacity=\"0.45\" shape-rendering=\"crispEdges\">");
    for (r = 0; r < s->win_rows; r++) {
        for (c = 0; c < s->win_cols;) {
            uint8_t cls = s->cls[(size_t)r * s->win_cols + c];
            uint32_t end = c + 1;
            while (end < s->win_cols && s->cls[(size_t)r * s->win_cols + end] == cls)
                end++;
            if (cls == TL_CLASS_GROUND || cls == TL_CLASS_OBSTACLE)
                fprintf(fp, "<rect x=\"%u\" y=\"%u\" width=\"%u\" height=\"%u\" fill=\"%s\"/>",
                        c * s->window, s->win_top + r * s->window, (end - c) * s->window,
                        s->window, cls == TL_CLASS_GROUND ? COLOR_GROUND : COLOR_OBSTACLE);
            c = end;
        }
    }
    fprintf(fp, "</g>\n<g>");
    for (i = 0; i < run->n_points; i++) {
        const tl_eval_point_t *p = &run->points[i];
        if (p->log == s->log && p->frame == s->frame)
            put_marker(fp, p, marker);
    }
    fprintf(fp, "</g></svg>\n<figcaption>");
    put_html(fp, base_name(log));
    fprintf(fp, ", frame %u: %llu correct, %llu not classified, %llu obstacle for ground, "
                "%llu ground for obstacle, %llu unusable (U)</figcaption></figure>\n",
            s->frame, (unsigned long long)counts[TL_OUTCOME_CORRECT],
            (unsigned long long)counts[TL_OUTCOME_NOT_CLASSIFIED],
            (unsigned long long)counts[TL_OUTCOME_OBSTACLE_FOR_GROUND],
            (unsigned long long)counts[TL_OUTCOME_GROUND_FOR_OBSTACLE],
            (unsigned long long)counts[TL_OUTCOME_UNUSABLE]);
    free(small);
    free(enc);
}

/* ------------------------------------------------------------------------ */
/* Charts                                                                   */
/* ------------------------------------------------------------------------ */

/* Agreement (per frame as dots, cumulative as a line, left axis 0..100%)
 * and the model count (right axis) over the frames of one log. */
static void put_chart(FILE *fp, const tl_eval_log_t *lg)
{
    const double L = 50, R = 50, T = 15, B = 30;
    double pw = CHART_W - L - R, ph = CHART_H - T - B;
    uint32_t i, max_models = 1, step;
    uint64_t cu = 0, cc = 0;
    int first;
    if (lg->frames == 0)
        return;
    for (i = 0; i < lg->frames; i++)
        if (lg->series_models[i] > max_models)
            max_models = lg->series_models[i];
    step = (lg->frames + CHART_POINTS - 1) / CHART_POINTS;
    if (step < 1)
        step = 1;
#define XF(f) (L + (lg->frames > 1 ? pw * (double)(f) / (double)(lg->frames - 1) : pw / 2))
#define YP(p) (T + ph * (1.0 - (p) / 100.0))
#define YM(m) (T + ph * (1.0 - (double)(m) / (double)max_models))
    fprintf(fp, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                "viewBox=\"0 0 %d %d\" font-size=\"11\" font-family=\"sans-serif\">\n",
            CHART_W, CHART_H, CHART_W, CHART_H);
    fprintf(fp, "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"#fafafa\" "
                "stroke=\"#999\"/>\n",
            L, T, pw, ph);
    for (i = 0; i <= 4; i++) {
        double y = YP(25.0 * i);
        fprintf(fp, "<line x1=\"%.0f\" x2=\"%.0f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                    "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%u%%</text>"
                    "<text x=\"%.0f\" y=\"%.1f\" fill=\"#a05000\">%u</text>\n",
                L, L + pw, y, y, L - 4, y + 4, 25 * i, L + pw + 4, y + 4,
                (unsigned)((max_models * i + 2) / 4));
    }
    fprintf(fp, "<text x=\"%.0f\" y=\"%d\" text-anchor=\"middle\">frame (0 .. %u)</text>\n",
            L + pw / 2, CHART_H - 8, lg->frames - 1);
    /* per-frame agreement */
    fprintf(fp, "<g fill=\"#8080ff\">");
    for (i = 0; i < lg->frames; i++)
        if (lg->series_usable[i])
            fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.5\"/>", XF(i),
                    YP(share_pct(lg->series_correct[i], lg->series_usable[i])));
    fprintf(fp, "</g>\n");
    /* cumulative agreement */
    fprintf(fp, "<polyline fill=\"none\" stroke=\"#0000c0\" stroke-width=\"2\" points=\"");
    first = 1;
    for (i = 0; i < lg->frames; i++) {
        int last = i + 1 == lg->frames;
        cu += lg->series_usable[i];
        cc += lg->series_correct[i];
        if (cu && (lg->series_usable[i] || last) && (i % step == 0 || last)) {
            fprintf(fp, "%s%.1f,%.1f", first ? "" : " ", XF(i), YP(share_pct(cc, cu)));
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
#undef XF
#undef YP
#undef YM
}

/* Error distances as horizontal bars. */
static void put_hist(FILE *fp, const tl_eval_boundary_t *b)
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

/* ------------------------------------------------------------------------ */
/* Tables                                                                   */
/* ------------------------------------------------------------------------ */

static void td_name(FILE *fp, const char *name, int bold)
{
    fprintf(fp, "<tr%s><td class=\"l\">", bold ? " class=\"all\"" : "");
    put_html(fp, name);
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
            (unsigned long long)s.not_classified, share_pct(s.not_classified, s.incorrect),
            (unsigned long long)s.obstacle_for_ground,
            share_pct(s.obstacle_for_ground, s.incorrect),
            (unsigned long long)s.ground_for_obstacle,
            share_pct(s.ground_for_obstacle, s.incorrect));
}

static void tr_boundary(FILE *fp, const char *name, const tl_eval_boundary_t *b, int bold)
{
    uint64_t e = b->err_boundary + b->err_interior, a = b->all_boundary + b->all_interior;
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td><td>%llu</td>"
                "<td>%llu (%.1f%%)</td><td>%llu (%.1f%%)</td></tr>\n",
            (unsigned long long)b->err_boundary, share_pct(b->err_boundary, e),
            (unsigned long long)b->err_interior, share_pct(b->err_interior, e),
            (unsigned long long)b->err_outside, (unsigned long long)b->all_boundary,
            share_pct(b->all_boundary, a), (unsigned long long)b->all_interior,
            share_pct(b->all_interior, a));
}

static void tr_stereo(FILE *fp, const char *name, const uint64_t *st, int bold)
{
    uint64_t n, agree;
    double lo, hi;
    tl_eval_stereo_agreement(st, &n, &agree);
    td_name(fp, name, bold);
    fprintf(fp, "<td>%llu</td><td>%llu</td>", (unsigned long long)n, (unsigned long long)agree);
    if (tl_wilson95(agree, n, &lo, &hi) == 0)
        fprintf(fp, "<td>%.1f</td><td>%.1f &ndash; %.1f</td>", share_pct(agree, n), 100 * lo,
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
    put_html(fp, p->a);
    fprintf(fp, " / ");
    put_html(fp, p->b);
    fprintf(fp, "</td><td>%llu</td><td>%.1f</td>", (unsigned long long)n, 100.0 * po);
    if (ok)
        fprintf(fp, "<td>%.3f</td></tr>\n", kappa);
    else
        fprintf(fp, "<td>n/a</td></tr>\n");
}

static const char *css =
    "body{font-family:sans-serif;margin:20px;color:#222;background:#fff;max-width:1150px}"
    "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;font-size:13px;margin:6px 0}"
    "td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}"
    "th{background:#e8e8f0}td.l,th.l{text-align:left}tr.all{font-weight:bold;background:#f4f4f4}"
    "p.note{font-size:12px;color:#555;margin:4px 0}"
    "figure{display:inline-block;margin:6px;vertical-align:top;max-width:360px}"
    "figcaption{font-size:12px}"
    ".key span{display:inline-block;width:12px;height:12px;border:1px solid #777;"
    "vertical-align:middle;margin:0 4px 0 12px}";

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
                "frames with ground truth, %llu ground-truth rows.%s</p>\n",
            TL_VERSION_STRING, t.logs, t.logs == 1 ? "" : "s", t.frames, t.gt_frames,
            (unsigned long long)t.gt_rows,
            run->merged ? " Merged from results files: frames and points are not shown." : "");
    fprintf(fp, "<p class=\"note\">Each log is replayed from an empty model set; at every frame "
                "with ground truth, its points are classified by that frame's output, i.e. with "
                "what has been learned so far.</p>\n");

    fprintf(fp, "<h2>Agreement with the person</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>GT points</th><th>U (not usable)</th><th>usable</th><th>correct</th>"
                "<th>incorrect</th><th>%% correct</th><th>Wilson 95%% CI</th>"
                "<th>not classified</th><th>obstacle for ground</th><th>ground for obstacle</th>"
                "</tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_main(fp, base_name(run->logs[i].log_path), &run->logs[i].counts, 0);
    tr_main(fp, all, &t.counts, 1);
    fprintf(fp, "</table>\n<p class=\"note\">The person's U labels are not usable and are left "
                "out of the score. Error shares are of the incorrect points; \"not classified\" "
                "includes %llu usable points outside the classified region.</p>\n",
            (unsigned long long)t.counts.outside);

    fprintf(fp, "<h2>Where the errors are</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>errors at a boundary</th><th>errors interior</th><th>errors outside grid</th>"
                "<th>all usable at a boundary</th><th>all usable interior</th></tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_boundary(fp, base_name(run->logs[i].log_path), &run->logs[i].boundary, 0);
    tr_boundary(fp, all, &t.boundary, 1);
    fprintf(fp, "</table>\n<p class=\"note\">Distance from each error to the nearest edge between "
                "a ground and an obstacle window in the system's classified image; \"at a "
                "boundary\" is nearer than one window edge. The last two columns give the same "
                "split for every usable point, the rate to compare with.</p>\n");
    put_hist(fp, &t.boundary);

    fprintf(fp, "<h2>Stereo labeller against the person</h2>\n<table><tr><th class=\"l\">log</th>"
                "<th>points with range</th><th>agree</th><th>%% agree</th><th>Wilson 95%% CI</th>"
                "<th>person G, range O</th><th>person O, range G</th></tr>\n");
    for (i = 0; i < run->n_logs; i++)
        tr_stereo(fp, base_name(run->logs[i].log_path), &run->logs[i].stereo[0][0], 0);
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
                tr_pair(fp, base_name(run->logs[i].log_path), &run->logs[i].pairs[j], 0);
        for (j = 0; j < t.n_pairs; j++)
            tr_pair(fp, all, &t.pairs[j], 1);
        fprintf(fp, "</table>\n");
    } else {
        fprintf(fp, "<p class=\"note\">No point was labelled by more than one labeller.</p>\n");
    }

    if (t.n_variants) {
        fprintf(fp, "<h2>Ablation (%s)</h2>\n<table><tr><th class=\"l\">variant</th>"
                    "<th>GT points</th><th>U (not usable)</th><th>usable</th><th>correct</th>"
                    "<th>incorrect</th><th>%% correct</th><th>Wilson 95%% CI</th>"
                    "<th>not classified</th><th>obstacle for ground</th>"
                    "<th>ground for obstacle</th></tr>\n",
                all);
        for (j = 0; j < t.n_variants; j++)
            tr_main(fp, t.variants[j].name, &t.variants[j].counts, j == 0);
        fprintf(fp, "</table>\n");
    }

    fprintf(fp, "<h2>Over frames</h2>\n<p class=\"note\"><span style=\"color:#0000c0\">&#9632;"
                "</span> cumulative %% correct, <span style=\"color:#8080ff\">&#9679;</span> %% "
                "correct in the frame (left axis); <span style=\"color:#e07000\">&#9632;</span> "
                "models (right axis)</p>\n");
    for (i = 0; i < run->n_logs; i++) {
        fprintf(fp, "<h3 style=\"font-size:14px\">");
        put_html(fp, base_name(run->logs[i].log_path));
        fprintf(fp, "</h3>\n");
        put_chart(fp, &run->logs[i]);
    }

    if (run->n_snapshots) {
        fprintf(fp, "<h2>Frames</h2>\n<p class=\"key\">"
                    "<span style=\"background:%s\"></span>traversable (ground)"
                    "<span style=\"background:%s\"></span>not traversable (obstacle)"
                    "<span style=\"border-radius:6px;border:2px solid #00c000\"></span>correct"
                    "<span style=\"border-radius:6px;border:2px solid #00e0ff\"></span>"
                    "not classified"
                    "<span style=\"border:2px solid #ff2020\"></span>&times; obstacle for ground"
                    "<span style=\"border:2px solid #2040ff\"></span>&times; ground for obstacle"
                    "<span style=\"background:#a0a0a0;border-radius:6px\"></span>U (not usable)"
                    "</p>\n",
                COLOR_GROUND, COLOR_OBSTACLE);
        for (i = 0; i < run->n_snapshots; i++)
            put_snapshot(fp, run, &run->snapshots[i]);
    }
    fprintf(fp, "</body></html>\n");
    return ferror(fp) ? -1 : 0;
}
