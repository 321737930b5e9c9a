/*
 * The report's frames (kept during the evaluation by eval_frames.c: the
 * worst frames with ground truth, up to the run's cap), drawn as inline SVG
 * over the frame image: the classified windows, the region outside the
 * classified grid, and a marker for every ground-truth point.
 *
 * Markers must stay visible on any image and any overlay, U included (it
 * used to be a 1.3 pixel grey dot): each outcome has its own shape, drawn
 * in a bright colour on a black halo, and a size in screen pixels (the
 * thumbnails are REPORT_THUMB_W CSS pixels wide whatever the image size).
 * Every marker carries data-log/-frame/-x/-y/-outcome, so a test can match
 * them with the per-point file.
 *
 * A frame enlarges when clicked without any script: each figure is the
 * target of its own link, and CSS shows the :target figure over the page.
 */
#include <stdlib.h>
#include <string.h>

#include "report.h"
#include "travlearn/image.h"

#define REPORT_THUMB_W 320.0        /* CSS pixels, see report_html.c's style */
#define MARK_R 5.0                  /* marker half-size, CSS pixels of a thumbnail */
#define JPEG_QUALITY 85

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

/* An uncompressed 24-bit BMP, for builds without an encoder (no OpenCV). */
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

/* The frame image as a data: URI: JPEG (small; the overlays are vector, so
 * its artefacts touch only the photo), BMP without an encoder. */
static void put_image(FILE *fp, const tl_eval_snapshot_t *s, uint32_t f)
{
    tl_img_t img;
    uint8_t *enc = NULL;
    size_t len = 0;
    const char *mime = "image/jpeg";
    char msg[160];
    memset(&img, 0, sizeof img);
    img.width = s->img_w;
    img.height = s->img_h;
    img.channels = 3;
    img.depth_bytes = 1;
    img.stride = s->img_w * 3u;
    img.data = s->rgb;
    if (tl_img_encode(&img, "jpg", JPEG_QUALITY, &enc, &len, msg, sizeof msg) != TL_OK) {
        enc = encode_bmp(s->rgb, s->img_w, s->img_h, &len);
        mime = "image/bmp";
    }
    if (!enc) {
        fprintf(fp, "<rect width=\"%u\" height=\"%u\" fill=\"#404040\"/>\n", s->width, s->height);
        return;
    }
    fprintf(fp, "<image x=\"0\" y=\"0\" width=\"%u\" height=\"%u\" preserveAspectRatio=\"none\" "
                "href=\"data:%s;base64,",
            s->img_w * f, s->img_h * f, mime);
    put_base64(fp, enc, len);
    fprintf(fp, "\"/>\n");
    free(enc);
}

/* ------------------------------------------------------------------------ */
/* Markers                                                                  */
/* ------------------------------------------------------------------------ */

typedef struct {
    const char *label, *colour;
} outcome_style_t;

/* By tl_outcome_t; data-outcome is tl_eval_outcome_name, as in --out. */
static const outcome_style_t styles[5] = {
    {"U: the person could not tell (not scored)", "#ffffff"},
    {"correct", "#00e040"},
    {"not classified", "#00e5ff"},
    {"obstacle for ground (person G, system O)", "#ff3030"},
    {"ground for obstacle (person O, system G)", "#ffa000"},
};

/* One marker centred on (x, y), half-size r, in user units; the shape
 * names the outcome: U a square, correct a ring, not classified a diamond,
 * obstacle for ground a cross, ground for obstacle a triangle. Drawn twice,
 * a wide black halo under the colour. */
static void put_shape(FILE *fp, unsigned outcome, double x, double y, double r, double u)
{
    const char *colour = styles[outcome < 5 ? outcome : 0].colour;
    int pass;
    for (pass = 0; pass < 2; pass++) {
        const char *stroke = pass ? colour : "#000000";
        double w = pass ? 2.2 * u : 4.8 * u;
        switch (outcome) {
        case TL_OUTCOME_CORRECT:
            fprintf(fp, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"", x, y, r);
            break;
        case TL_OUTCOME_NOT_CLASSIFIED:
            fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"", x, y - r, x + r,
                    y, x, y + r, x - r, y);
            break;
        case TL_OUTCOME_OBSTACLE_FOR_GROUND:
            fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fM%.2f %.2fL%.2f %.2f\"", x - r, y - r,
                    x + r, y + r, x - r, y + r, x + r, y - r);
            break;
        case TL_OUTCOME_GROUND_FOR_OBSTACLE:
            fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"", x, y - r, x + r,
                    y + 0.8 * r, x - r, y + 0.8 * r);
            break;
        default:
            fprintf(fp, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"", x - 0.8 * r,
                    y - 0.8 * r, 1.6 * r, 1.6 * r);
        }
        fprintf(fp, " fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\"/>", stroke, w);
    }
}

static void put_marker(FILE *fp, const tl_eval_point_t *p, double u)
{
    unsigned o = p->outcome < 5 ? p->outcome : 0;
    fprintf(fp, "<g class=\"pt\" data-log=\"%u\" data-frame=\"%u\" data-x=\"%u\" data-y=\"%u\" "
                "data-outcome=\"%s\" data-colour=\"%s\">",
            p->log, p->frame, p->x, p->y, tl_eval_outcome_name((tl_outcome_t)o), styles[o].colour);
    put_shape(fp, o, (double)p->x + 0.5, (double)p->y + 0.5, MARK_R * u, u);
    fprintf(fp, "</g>");
}

/* ------------------------------------------------------------------------ */
/* Frames                                                                   */
/* ------------------------------------------------------------------------ */

static void put_frame(FILE *fp, const tl_eval_run_t *run, const tl_eval_snapshot_t *s,
                      uint32_t rank)
{
    uint32_t r, c, f = s->img_w ? s->width / s->img_w : 1;
    uint64_t counts[5] = {0, 0, 0, 0, 0};
    double u = (double)s->width / REPORT_THUMB_W;  /* user units per CSS pixel */
    const tl_eval_log_t *lg = s->log < run->n_logs ? &run->logs[s->log] : NULL;
    size_t i;
    if (f < 1)
        f = 1;
    for (i = 0; i < run->n_points; i++) {
        const tl_eval_point_t *p = &run->points[i];
        if (p->log == s->log && p->frame == s->frame && p->outcome < 5)
            counts[p->outcome]++;
    }
    fprintf(fp, "<figure class=\"frame\" id=\"f%u\" data-log=\"%u\" data-frame=\"%u\">"
                "<a class=\"open\" href=\"#f%u\" title=\"enlarge\">"
                "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %u %u\">\n",
            rank, s->log, s->frame, rank, s->width, s->height);
    /* the hatching of unknown windows, in this frame's units */
    fprintf(fp, "<defs><pattern id=\"h%u\" patternUnits=\"userSpaceOnUse\" width=\"%.2f\" "
                "height=\"%.2f\"><path d=\"M0 %.2fL%.2f 0\" stroke=\"#ffffff\" "
                "stroke-opacity=\"0.6\" stroke-width=\"%.2f\"/></pattern></defs>\n",
            rank, 9 * u, 9 * u, 9 * u, 9 * u, 1.0 * u);
    put_image(fp, s, f);
    /* window classes, one rect per run of equal windows in a row */
    fprintf(fp, "<g shape-rendering=\"crispEdges\">");
    for (r = 0; r < s->win_rows; r++) {
        for (c = 0; c < s->win_cols;) {
            uint8_t cls = s->cls[(size_t)r * s->win_cols + c];
            uint32_t end = c + 1;
            while (end < s->win_cols && s->cls[(size_t)r * s->win_cols + end] == cls)
                end++;
            {
                /* the pixels each window scores (tl_window_at): the last
                 * column and the top row only beyond their neighbours */
                uint32_t x1 = end < s->win_cols ? end * s->window : s->width;
                uint32_t y1 = s->height - (s->win_rows - 1u - r) * s->window;
                /* (the top row's y1 can be less than a window below 0) */
                uint32_t y0 = y1 > s->win_top + s->window ? y1 - s->window : s->win_top;
                fprintf(fp, "<rect x=\"%u\" y=\"%u\" width=\"%u\" height=\"%u\" ",
                        c * s->window, y0, x1 - c * s->window, y1 - y0);
            }
            if (cls == TL_CLASS_GROUND || cls == TL_CLASS_OBSTACLE)
                fprintf(fp, "fill=\"%s\" fill-opacity=\"0.45\"/>",
                        cls == TL_CLASS_GROUND ? TL_REPORT_GROUND : TL_REPORT_OBSTACLE);
            else
                fprintf(fp, "fill=\"url(#h%u)\"/>", rank);
            c = end;
        }
    }
    /* outside the classified grid: darkened (its points are not classified) */
    fprintf(fp, "</g>\n<path fill=\"#000000\" fill-opacity=\"0.4\" fill-rule=\"evenodd\" "
                "d=\"M0 0H%uV%uH0Z M0 %uH%uV%uH0Z\"/>\n<g>",
            s->width, s->height, s->win_top, s->win_cols ? s->width : 0u,
            s->win_rows ? s->height : s->win_top);
    for (i = 0; i < run->n_points; i++) {
        const tl_eval_point_t *p = &run->points[i];
        if (p->log == s->log && p->frame == s->frame)
            put_marker(fp, p, u);
    }
    fprintf(fp, "</g></svg></a>\n<figcaption>%u. ", rank + 1);
    tl_report_put_html(fp, lg ? tl_report_base_name(lg->log_path) : "?");
    fprintf(fp, ", frame %u", s->frame);
    if (lg && lg->have_times && lg->frames)
        fprintf(fp, " (%.2f s)", (double)(s->t_ns - lg->series_t_ns[0]) / 1e9);
    fprintf(fp, ": <b>%u wrong of %u usable</b> (%llu not classified, %llu obstacle for ground, "
                "%llu ground for obstacle), %llu correct, %llu U "
                "<a class=\"close\" href=\"#frames\">close &times;</a></figcaption></figure>\n",
            s->wrong, s->usable, (unsigned long long)counts[TL_OUTCOME_NOT_CLASSIFIED],
            (unsigned long long)counts[TL_OUTCOME_OBSTACLE_FOR_GROUND],
            (unsigned long long)counts[TL_OUTCOME_GROUND_FOR_OBSTACLE],
            (unsigned long long)counts[TL_OUTCOME_CORRECT],
            (unsigned long long)counts[TL_OUTCOME_UNUSABLE]);
}

/* The legend: every marker and overlay as it appears on the frames. */
static void put_legend(FILE *fp)
{
    unsigned o;
    fprintf(fp, "<div class=\"legend\">");
    for (o = 0; o < 5; o++) {
        static const unsigned order[5] = {TL_OUTCOME_CORRECT, TL_OUTCOME_NOT_CLASSIFIED,
                                          TL_OUTCOME_OBSTACLE_FOR_GROUND,
                                          TL_OUTCOME_GROUND_FOR_OBSTACLE, TL_OUTCOME_UNUSABLE};
        fprintf(fp, "<span data-legend=\"%s\"><svg viewBox=\"0 0 16 16\" width=\"16\" "
                    "height=\"16\"><rect width=\"16\" height=\"16\" fill=\"#808080\"/>",
                tl_eval_outcome_name((tl_outcome_t)order[o]));
        put_shape(fp, order[o], 8, 8, MARK_R, 1.0);
        fprintf(fp, "</svg>%s</span>", styles[order[o]].label);
    }
    fprintf(fp, "<br><span data-legend=\"ground\"><i style=\"background:%s;opacity:.6\"></i>"
                "traversable (ground)</span><span data-legend=\"obstacle\"><i style=\"background:%s;"
                "opacity:.6\"></i>not traversable (obstacle)</span><span data-legend=\"unknown\">"
                "<svg viewBox=\"0 0 16 16\" width=\"16\" height=\"16\"><rect width=\"16\" "
                "height=\"16\" fill=\"#606060\"/><path d=\"M0 6L6 0M0 12L12 0M0 18L18 0M6 18L18 "
                "6M12 18L18 12\" stroke=\"#ffffff\" stroke-opacity=\"0.8\" stroke-width=\"1.2\"/>"
                "</svg>unknown: a window no model matched (not classified)</span>"
                "<span data-legend=\"outside\"><i style=\"background:#000;opacity:.4\"></i>"
                "darkened: outside the classified grid (not classified)</span></div>\n",
            TL_REPORT_GROUND, TL_REPORT_OBSTACLE);
}

void tl_report_frames(FILE *fp, const tl_eval_run_t *run)
{
    uint32_t *order, i, j;
    fprintf(fp, "<h2 id=\"frames\">Frames</h2>\n");
    if (run->merged) {
        fprintf(fp, "<p class=\"note\">Results merged from results files hold no frames: run "
                    "<code>eval --report</code> on the logs to see them.</p>\n");
        return;
    }
    if (run->n_snapshots == 0) {
        fprintf(fp, "<p class=\"note\">No frame shown (%u frames with ground truth%s).</p>\n",
                run->frames_offered, run->max_snapshots ? "" : "; --report-frames 0");
        return;
    }
    fprintf(fp, "<p class=\"note\">The %u worst of the %u frames with ground truth%s, the most "
                "wrong points first (then the larger share wrong); click a frame to enlarge it. "
                "Each point is marked by its outcome, the windows by the system's class.</p>\n",
            run->n_snapshots, run->frames_offered,
            run->n_snapshots < run->frames_offered ? " (--report-frames sets how many)" : "");
    put_legend(fp);
    order = malloc(run->n_snapshots * sizeof *order);
    if (!order) {
        fprintf(fp, "<p>(out of memory)</p>\n");
        return;
    }
    /* worst first: an insertion sort (a few hundred frames at most) */
    for (i = 0; i < run->n_snapshots; i++) {
        for (j = i; j > 0 && tl_eval_snapshot_worse(&run->snapshots[i], &run->snapshots[order[j - 1]]);
             j--)
            order[j] = order[j - 1];
        order[j] = i;
    }
    fprintf(fp, "<div class=\"frames\">\n");
    for (i = 0; i < run->n_snapshots; i++)
        put_frame(fp, run, &run->snapshots[order[i]], i);
    fprintf(fp, "</div>\n");
    free(order);
}
