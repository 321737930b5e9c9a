/*
 * The labelling window's image (tl_gui_render in travlearn/image.h), drawn
 * in plain C on RGB pixels, testable without a display; OpenCV (through
 * cv_opencv.cpp) only shrinks the frame, draws the rings and the text.
 *
 * What the window must never do is hide the pixel a person judges: at
 * 1280 x 720 shown at 0.8 the pixel is smaller than a window pixel, and a
 * marker drawn over it (the old highlight ring was about 32 image pixels
 * across) left no way to tell which side of a post edge it was on. So:
 * - the frame carries a crosshair whose arms stop TL_GUI_GAP window pixels
 *   from the pixel's edge, and that gap box is restored from the clean
 *   frame after every other mark is drawn;
 * - a side panel holds a zoom inset of the neighbourhood, nearest neighbour
 *   (exact colours), with the crosshair's ticks outside the inset, so no
 *   drawn pixel covers any pixel of the neighbourhood.
 * Enlarging uses a nearest-neighbour map of our own (window pixel d shows
 * image pixel floor((d + 0.5) * image size / window size)), so the focus
 * pixel's footprint in the window is known exactly; shrinking uses area
 * averaging.
 */
#include <stdlib.h>
#include <string.h>

#include "cv_internal.h"
#include "travlearn/image.h"

#define MAX_SIDE 16384u     /* window image side limit */
#define DEFAULT_RADIUS 8u   /* inset: 17 x 17 image pixels */
#define DEFAULT_ZOOM 13u    /* of 13 x 13 window pixels each */
#define MAX_INSET 640u      /* inset side limit, window pixels */
#define ARM 18              /* crosshair arm length, window pixels */
#define MARGIN 9            /* around the inset; holds its ticks */
#define TICK 7              /* inset tick length (< MARGIN) */
#define LINE_H 18           /* panel text line */
#define BAND_LINE_H 20      /* help band line */
#define PANEL_MIN_W 230

#define BLACK 0x000000u
#define WHITE 0xFFFFFFu
#define PANEL_BG 0x2C2C2Cu
#define CHECKER_LIGHT 0x464646u /* the inset outside the frame */
#define CHECKER_DARK 0x181818u  /* ...and the inset without a focus */

/* Scale (Q16) that fits w x h into max_w x max_h keeping the aspect; a zero
 * limit leaves that side free; with both free the scale is 1.0. */
static uint32_t fit_scale_q16(uint32_t w, uint32_t h, uint32_t max_w, uint32_t max_h)
{
    uint64_t s = UINT64_MAX;
    if (max_w != 0) {
        s = ((uint64_t)max_w << 16) / w;
    }
    if (max_h != 0) {
        uint64_t sh = ((uint64_t)max_h << 16) / h;
        if (sh < s) {
            s = sh;
        }
    }
    if (s == UINT64_MAX) {
        s = 65536u;
    }
    if (s > 64u * 65536u) { /* a 1-pixel image need not fill the screen */
        s = 64u * 65536u;
    }
    if (s == 0) {
        s = 1;
    }
    return (uint32_t)s;
}

/* One axis of the scaled frame: n_win window pixels showing n_img image
 * pixels, and when enlarging (n_win >= n_img) the image index each window
 * index shows (map, n_win entries; NULL when shrinking). */
typedef struct {
    uint32_t n_win, n_img;
    uint32_t *map;
} tl_gui_axis_t;

/* The axis, its map floor((d + 0.5) * n_img / n_win) when enlarging: the
 * ratio of the sizes, not the rounded scale, so every image index, the
 * last included, gets at least one window index. */
static int axis_init(tl_gui_axis_t *a, uint32_t n_win, uint32_t n_img, int enlarge)
{
    uint32_t d;
    a->n_win = n_win;
    a->n_img = n_img;
    a->map = NULL;
    if (!enlarge) {
        return TL_OK;
    }
    a->map = malloc(sizeof *a->map * n_win);
    if (a->map == NULL) {
        return TL_ERR_NOMEM;
    }
    for (d = 0; d < n_win; d++) {
        a->map[d] = (uint32_t)(((uint64_t)(2u * d + 1u) * n_img) / (2u * (uint64_t)n_win));
    }
    return TL_OK;
}

/* The window indices [*lo, *hi] that show image index x along the axis. */
static void footprint(uint32_t x, const tl_gui_axis_t *ax, int32_t *lo, int32_t *hi)
{
    uint64_t c;
    if (ax->map != NULL) {
        int32_t a = -1, b = -1;
        uint32_t d;
        for (d = 0; d < ax->n_win; d++) {
            if (ax->map[d] == x) {
                if (a < 0) {
                    a = (int32_t)d;
                }
                b = (int32_t)d;
            }
        }
        if (a >= 0) {
            *lo = a;
            *hi = b;
            return;
        }
    }
    /* shrinking: the window pixel at the pixel's centre */
    c = ((uint64_t)(2u * x + 1u) * ax->n_win) / (2u * (uint64_t)ax->n_img);
    if (c >= ax->n_win) {
        c = ax->n_win - 1u;
    }
    *lo = *hi = (int32_t)c;
}

static uint8_t *at(const tl_img_t *m, int x, int y)
{
    return m->data + (size_t)y * m->stride + (size_t)x * 3u;
}

/* The w x h part of m at (x, y), which must lie inside it. */
static tl_img_t part(const tl_img_t *m, int x, int y, int w, int h)
{
    tl_img_t v = *m;
    v.data = at(m, x, y);
    v.width = (uint32_t)w;
    v.height = (uint32_t)h;
    return v;
}

/* Fill the rectangle (x, y, w, h), clipped to m. */
static void fill(const tl_img_t *m, int x, int y, int w, int h, uint32_t rgb)
{
    const uint8_t c[3] = {(uint8_t)(rgb >> 16), (uint8_t)(rgb >> 8), (uint8_t)rgb};
    int x1 = x + w, y1 = y + h, i, j;
    if (x < 0) x = 0;
    if (y < 0) y = 0;
    if (x1 > (int)m->width) x1 = (int)m->width;
    if (y1 > (int)m->height) y1 = (int)m->height;
    for (j = y; j < y1; j++) {
        for (i = x; i < x1; i++) {
            memcpy(at(m, i, j), c, 3);
        }
    }
}

/* A line of `colour` 1 pixel wide on a black one 3 pixels wide, from (x0, y0)
 * to (x1, y1) inclusive, horizontal or vertical, clipped to m. */
static void two_tone(const tl_img_t *m, int x0, int y0, int x1, int y1, uint32_t colour)
{
    if (y0 == y1) {
        fill(m, x0, y0 - 1, x1 - x0 + 1, 3, BLACK);
        fill(m, x0, y0, x1 - x0 + 1, 1, colour);
    } else {
        fill(m, x0 - 1, y0, 3, y1 - y0 + 1, BLACK);
        fill(m, x0, y0, 1, y1 - y0 + 1, colour);
    }
}

static int count_lines(const char *s)
{
    int n;
    if (s == NULL || s[0] == '\0') {
        return 0;
    }
    for (n = 1; *s; s++) {
        n += *s == '\n';
    }
    return n;
}

/* The lines of s ('\n' between them; NULL: none), one every line_h pixels
 * from baseline y. */
static int put_lines(tl_img_t *m, const char *s, int x, int y, int line_h)
{
    char *copy, *line;
    size_t n;
    int rc = TL_OK;
    if (s == NULL || s[0] == '\0') {
        return TL_OK;
    }
    n = strlen(s);
    copy = malloc(n + 1);
    if (copy == NULL) {
        return TL_ERR_NOMEM;
    }
    memcpy(copy, s, n + 1);
    for (line = copy; rc == TL_OK; y += line_h) {
        char *end = strchr(line, '\n');
        if (end != NULL) {
            *end = '\0';
        }
        if (line[0] != '\0') {
            rc = tl_cv_text(m, line, x, y, WHITE);
        }
        if (end == NULL) {
            break;
        }
        line = end + 1;
    }
    free(copy);
    return rc;
}

/* The frame scaled into view: nearest neighbour by the maps when
 * enlarging, area averaging when shrinking. */
static int scale_frame(const tl_img_t *rgb, const tl_img_t *view, const tl_gui_axis_t *xa,
                       const tl_gui_axis_t *ya)
{
    uint32_t x, y;
    if (xa->map == NULL || ya->map == NULL) {
        return tl_cv_resize_area(rgb, (tl_img_t *)view);
    }
    for (y = 0; y < ya->n_win; y++) {
        const uint8_t *src = rgb->data + (size_t)ya->map[y] * rgb->stride;
        uint8_t *dst = at(view, 0, (int)y);
        for (x = 0; x < xa->n_win; x++) {
            memcpy(dst + 3u * x, src + 3u * xa->map[x], 3);
        }
    }
    return TL_OK;
}

/* The marks: rings just outside their pixel's footprint (none on the
 * focus pixel). */
static int draw_marks(tl_img_t *view, const tl_img_t *rgb, const tl_gui_view_t *v, int focus,
                      const tl_gui_axis_t *xa, const tl_gui_axis_t *ya)
{
    size_t i;
    for (i = 0; v->marks != NULL && i < v->n_marks; i++) {
        const tl_gui_mark_t *mk = &v->marks[i];
        int32_t x0, x1, y0, y1;
        int rad, rc;
        if (mk->x >= rgb->width || mk->y >= rgb->height ||
            (focus && mk->x == (uint32_t)v->focus_x && mk->y == (uint32_t)v->focus_y)) {
            continue;
        }
        footprint(mk->x, xa, &x0, &x1);
        footprint(mk->y, ya, &y0, &y1);
        rad = (x1 - x0 + 1) / 2 + 4;
        if (rad < 6) {
            rad = 6;
        }
        rc = tl_cv_circle(view, (x0 + x1) / 2, (y0 + y1) / 2, rad, BLACK, 3);
        if (rc == TL_OK) {
            rc = tl_cv_circle(view, (x0 + x1) / 2, (y0 + y1) / 2, rad,
                              ((uint32_t)mk->rgb[0] << 16) | ((uint32_t)mk->rgb[1] << 8) |
                                  mk->rgb[2],
                              1);
        }
        if (rc != TL_OK) {
            return rc;
        }
    }
    return TL_OK;
}

/* The inset at (ix, iy): the frame's own pixels around the focus, z x z
 * window pixels each, r on each side, and its ticks in the margin. */
static void draw_inset(const tl_img_t *canvas, const tl_img_t *rgb, const tl_gui_view_t *v,
                       int ix, int iy, int r, int z)
{
    const int S = (2 * r + 1) * z, c = r * z + z / 2;
    int i, j;
    for (j = -r; j <= r; j++) {
        for (i = -r; i <= r; i++) {
            const int64_t px = (int64_t)v->focus_x + i, py = (int64_t)v->focus_y + j;
            const int cx = ix + (i + r) * z, cy = iy + (j + r) * z;
            if (px < 0 || py < 0 || px >= (int64_t)rgb->width || py >= (int64_t)rgb->height) {
                /* outside the frame: a dark checker, not a colour */
                fill(canvas, cx, cy, z, z, ((i + j) & 1) ? CHECKER_LIGHT : CHECKER_DARK);
            } else {
                const uint8_t *p = at(rgb, (int)px, (int)py);
                fill(canvas, cx, cy, z, z,
                     ((uint32_t)p[0] << 16) | ((uint32_t)p[1] << 8) | p[2]);
            }
        }
    }
    two_tone(canvas, ix + c, iy - TICK, ix + c, iy - 1, TL_GUI_INSET_CROSS_RGB);
    two_tone(canvas, ix + c, iy + S, ix + c, iy + S + TICK - 1, TL_GUI_INSET_CROSS_RGB);
    two_tone(canvas, ix - TICK, iy + c, ix - 1, iy + c, TL_GUI_INSET_CROSS_RGB);
    two_tone(canvas, ix + S, iy + c, ix + S + TICK - 1, iy + c, TL_GUI_INSET_CROSS_RGB);
}

/* The gap box around the focus restored from the clean frame, and the
 * crosshair's four arms outside it. */
static void draw_crosshair(const tl_img_t *view, const uint8_t *clean, int32_t fx0, int32_t fx1,
                           int32_t fy0, int32_t fy1)
{
    const int g = (int)TL_GUI_GAP, fcx = (fx0 + fx1) / 2, fcy = (fy0 + fy1) / 2;
    int x0 = fx0 - g, y0 = fy0 - g, x1 = fx1 + g + 1, y1 = fy1 + g + 1, y;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > (int)view->width) x1 = (int)view->width;
    if (y1 > (int)view->height) y1 = (int)view->height;
    for (y = y0; y < y1 && x0 < x1; y++) {
        memcpy(at(view, x0, y), clean + ((size_t)y * view->width + (size_t)x0) * 3u,
               (size_t)(x1 - x0) * 3u);
    }
    two_tone(view, fx0 - g - ARM, fcy, fx0 - g - 1, fcy, TL_GUI_CROSS_RGB);
    two_tone(view, fx1 + g + 1, fcy, fx1 + g + ARM, fcy, TL_GUI_CROSS_RGB);
    two_tone(view, fcx, fy0 - g - ARM, fcx, fy0 - g - 1, TL_GUI_CROSS_RGB);
    two_tone(view, fcx, fy1 + g + 1, fcx, fy1 + g + ARM, TL_GUI_CROSS_RGB);
}

/* What the canvas holds besides its pixels: sizes and the inset's. */
typedef struct {
    uint32_t dw, dh, s;
    int focus, S, r, z, body_h;
} tl_gui_geom_t;

static int geometry(const tl_img_t *rgb, const tl_gui_view_t *v, tl_gui_geom_t *g, char *msg,
                    size_t msg_len)
{
    const uint32_t W = rgb->width, H = rgb->height;
    uint64_t dw64, dh64;
    uint32_t r = v->inset_radius ? v->inset_radius : DEFAULT_RADIUS;
    uint32_t z = v->inset_zoom ? v->inset_zoom : DEFAULT_ZOOM;
    g->s = fit_scale_q16(W, H, v->max_w, v->max_h);
    dw64 = ((uint64_t)W * g->s) >> 16;
    dh64 = ((uint64_t)H * g->s) >> 16;
    if (dw64 < 1) dw64 = 1;
    if (dh64 < 1) dh64 = 1;
    if (dw64 > MAX_SIDE || dh64 > MAX_SIDE) {
        tl_msgf(msg, msg_len, "a %ux%u image at this scale is larger than %u pixels a side",
                (unsigned)W, (unsigned)H, (unsigned)MAX_SIDE);
        return TL_ERR_INPUT;
    }
    g->dw = (uint32_t)dw64;
    g->dh = (uint32_t)dh64;
    g->focus = v->focus_x >= 0 && v->focus_y >= 0 && (uint32_t)v->focus_x < W &&
               (uint32_t)v->focus_y < H;
    if (z % 2u == 0) {
        z++; /* odd, so the focus square has a centre pixel */
    }
    while ((2u * r + 1u) * z > MAX_INSET && r > 1) {
        r--;
    }
    while ((2u * r + 1u) * z > MAX_INSET && z > 1) {
        z -= 2;
    }
    g->r = (int)r;
    g->z = (int)z;
    g->S = (int)((2u * r + 1u) * z);
    g->body_h = MARGIN + g->S + MARGIN + count_lines(v->info) * LINE_H + 6;
    if (g->body_h < (int)g->dh) {
        g->body_h = (int)g->dh;
    }
    return TL_OK;
}

static void fill_layout(tl_gui_layout_t *lay, const tl_img_t *canvas, const tl_gui_geom_t *g,
                        int ix, int iy, int32_t fcx, int32_t fcy)
{
    memset(lay, 0, sizeof *lay);
    lay->width = canvas->width;
    lay->height = canvas->height;
    lay->view_w = g->dw;
    lay->view_h = g->dh;
    lay->scale_q16 = g->s;
    lay->focus_wx = fcx;
    lay->focus_wy = fcy;
    lay->inset_x = (uint32_t)ix;
    lay->inset_y = (uint32_t)iy;
    lay->inset_size = g->focus ? (uint32_t)g->S : 0u;
    lay->inset_zoom = (uint32_t)g->z;
    lay->inset_cx = g->focus ? ix + g->r * g->z + g->z / 2 : -1;
    lay->inset_cy = g->focus ? iy + g->r * g->z + g->z / 2 : -1;
}

/* Draw everything into canvas (allocated to the geometry's size). */
static int draw(tl_img_t *canvas, const tl_img_t *rgb, const tl_gui_view_t *v,
                const tl_gui_geom_t *g, tl_gui_layout_t *lay)
{
    const int panel_w = (int)canvas->width - (int)g->dw;
    const int ix = (int)g->dw + MARGIN, iy = MARGIN;
    tl_img_t view = part(canvas, 0, 0, (int)g->dw, (int)g->dh);
    tl_gui_axis_t xa = {0, 0, NULL}, ya = {0, 0, NULL};
    uint8_t *clean = NULL;
    int32_t fx0 = -1, fx1 = -1, fy0 = -1, fy1 = -1, fcx = -1, fcy = -1;
    int rc = TL_ERR_NOMEM;
    uint32_t y;

    fill(canvas, 0, 0, (int)canvas->width, (int)canvas->height, BLACK);
    fill(canvas, (int)g->dw, 0, panel_w, g->body_h, PANEL_BG);
    if (axis_init(&xa, g->dw, rgb->width, g->s >= 65536u) != TL_OK ||
        axis_init(&ya, g->dh, rgb->height, g->s >= 65536u) != TL_OK) {
        goto out;
    }
    rc = scale_frame(rgb, &view, &xa, &ya);
    if (rc != TL_OK) {
        goto out;
    }
    /* `clean` keeps the frame unmarked for the gap box */
    clean = malloc((size_t)g->dw * g->dh * 3u);
    if (clean == NULL) {
        rc = TL_ERR_NOMEM;
        goto out;
    }
    for (y = 0; y < g->dh; y++) {
        memcpy(clean + (size_t)y * g->dw * 3u, at(&view, 0, (int)y), (size_t)g->dw * 3u);
    }
    if (g->focus) {
        footprint((uint32_t)v->focus_x, &xa, &fx0, &fx1);
        footprint((uint32_t)v->focus_y, &ya, &fy0, &fy1);
        fcx = (fx0 + fx1) / 2;
        fcy = (fy0 + fy1) / 2;
    }
    rc = draw_marks(&view, rgb, v, g->focus, &xa, &ya);
    if (rc != TL_OK) {
        goto out;
    }
    if (g->focus) {
        draw_crosshair(&view, clean, fx0, fx1, fy0, fy1);
        draw_inset(canvas, rgb, v, ix, iy, g->r, g->z);
    } else {
        fill(canvas, ix, iy, g->S, g->S, CHECKER_DARK);
    }
    rc = put_lines(canvas, v->info, ix, iy + g->S + MARGIN + 13, LINE_H);
    if (rc == TL_OK) {
        rc = put_lines(canvas, v->help, 4, g->body_h + 15, BAND_LINE_H);
    }
    if (rc == TL_OK && lay != NULL) {
        fill_layout(lay, canvas, g, ix, iy, fcx, fcy);
    }
out:
    free(xa.map);
    free(ya.map);
    free(clean);
    return rc;
}

int tl_gui_render(const tl_img_t *rgb, const tl_gui_view_t *view, tl_img_t *out,
                  tl_gui_layout_t *lay, char *msg, size_t msg_len)
{
    tl_gui_geom_t g;
    tl_img_t canvas;
    int rc, panel_w, band;
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (out != NULL) {
        memset(out, 0, sizeof *out);
    }
    if (rgb == NULL || view == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "tl_gui_render: NULL %s",
                rgb == NULL ? "image" : (view == NULL ? "view" : "output"));
        return TL_ERR_NULL;
    }
    if (rgb->channels != 3 || rgb->depth_bytes != 1) {
        tl_msgf(msg, msg_len, "the window shows RGB8 images, not %u channel(s) of %u byte(s)",
                (unsigned)rgb->channels, (unsigned)rgb->depth_bytes);
        return TL_ERR_UNSUPPORTED;
    }
    if (rgb->data == NULL || rgb->width == 0 || rgb->height == 0 ||
        rgb->stride < rgb->width * 3u) {
        tl_msgf(msg, msg_len, "the window's frame is %s",
                rgb->data == NULL ? "without pixels" : "of no size or a short stride");
        return TL_ERR_INPUT;
    }
    rc = geometry(rgb, view, &g, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    panel_w = g.S + 2 * MARGIN > PANEL_MIN_W ? g.S + 2 * MARGIN : PANEL_MIN_W;
    band = count_lines(view->help);
    band = band ? band * BAND_LINE_H + 4 : 0;
    memset(&canvas, 0, sizeof canvas);
    canvas.width = g.dw + (uint32_t)panel_w;
    canvas.height = (uint32_t)(g.body_h + band);
    canvas.channels = 3;
    canvas.depth_bytes = 1;
    canvas.stride = canvas.width * 3u;
    canvas.data = malloc((size_t)canvas.stride * canvas.height);
    if (canvas.data == NULL) {
        tl_msgf(msg, msg_len, "out of memory for a %ux%u window image", (unsigned)canvas.width,
                (unsigned)canvas.height);
        return TL_ERR_NOMEM;
    }
    rc = draw(&canvas, rgb, view, &g, lay);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "drawing the %ux%u window image failed%s", (unsigned)canvas.width,
                (unsigned)canvas.height, rc == TL_ERR_NOMEM ? ": out of memory" : "");
        tl_img_free(&canvas);
        return rc;
    }
    *out = canvas;
    return TL_OK;
}
