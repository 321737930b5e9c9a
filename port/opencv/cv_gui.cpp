/*
 * The labelling window, behind the plain C functions of travlearn/image.h:
 * the window image is drawn here (tl_gui_render, testable without a
 * display) and shown with OpenCV highgui. Every exported function catches
 * every exception: none crosses into C.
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
 *
 * The image is drawn in RGB order and converted to OpenCV's BGR only for
 * imshow.
 */
#include "travlearn/image.h"
#include "cv_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>
#define TL_HAVE_UNIX_SOCKETS 1
#endif
#ifdef TL_HAVE_XCB
#include <xcb/xcb.h>
#endif

namespace {

const uint32_t MAX_SIDE = 16384;      /* window image side limit */
const uint32_t DEFAULT_RADIUS = 8;    /* inset: 17 x 17 image pixels */
const uint32_t DEFAULT_ZOOM = 13;     /* of 13 x 13 window pixels each */
const uint32_t MAX_INSET = 640;       /* inset side limit, window pixels */
const int ARM = 18;                   /* crosshair arm length, window pixels */
const int MARGIN = 9;                 /* around the inset; holds its ticks */
const int TICK = 7;                   /* inset tick length (< MARGIN) */
const int LINE_H = 18;                /* panel text line */
const int BAND_LINE_H = 20;           /* help band line */
const int PANEL_MIN_W = 230;

const cv::Scalar BLACK(0, 0, 0);
const cv::Scalar WHITE(255, 255, 255);
const cv::Scalar PANEL_BG(44, 44, 44);

cv::Scalar rgb_scalar(uint32_t rgb)
{
    return cv::Scalar((double)((rgb >> 16) & 0xFFu), (double)((rgb >> 8) & 0xFFu),
                      (double)(rgb & 0xFFu));
}

#ifdef TL_HAVE_UNIX_SOCKETS
/* Qt (OpenCV's GUI backend here) calls abort() when it cannot reach the X
 * server, which no catch block can stop. So before the first window we
 * check that a display is there: Wayland, an explicit Qt platform (e.g.
 * QT_QPA_PLATFORM=offscreen), or an X display we can connect to. Only local
 * X displays (":N") are probed; a remote "host:N" is trusted as given. */
bool display_reachable(std::string *why)
{
    const char *qpa = std::getenv("QT_QPA_PLATFORM");
    if (qpa != NULL && qpa[0] != '\0') {
        return true;
    }
    const char *wl = std::getenv("WAYLAND_DISPLAY");
    if (wl != NULL && wl[0] != '\0') {
        return true;
    }
    const char *disp = std::getenv("DISPLAY");
    if (disp == NULL || disp[0] == '\0') {
        *why = "no display: DISPLAY is not set (run under X, or xvfb-run)";
        return false;
    }
    const char *colon = std::strrchr(disp, ':');
    if (colon == NULL) {
        *why = std::string("DISPLAY=") + disp + " is not of the form [host]:N";
        return false;
    }
    std::string host(disp, (size_t)(colon - disp));
    if (!(host.empty() || host == "unix")) {
        return true;
    }
    char *end = NULL;
    long n = std::strtol(colon + 1, &end, 10);
    if (end == colon + 1 || n < 0 || n > 65535) {
        *why = std::string("DISPLAY=") + disp + " has no display number";
        return false;
    }
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd < 0) {
        return true; /* cannot probe: let Qt try */
    }
    struct sockaddr_un sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    std::snprintf(sa.sun_path, sizeof sa.sun_path, "/tmp/.X11-unix/X%ld", n);
    bool ok = connect(fd, (struct sockaddr *)&sa, (socklen_t)sizeof sa) == 0;
#ifdef __linux__
    if (!ok) { /* the abstract-namespace socket Xorg also listens on */
        std::memset(&sa, 0, sizeof sa);
        sa.sun_family = AF_UNIX;
        int len = std::snprintf(sa.sun_path + 1, sizeof sa.sun_path - 1, "/tmp/.X11-unix/X%ld", n);
        close(fd);
        fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd >= 0) {
            socklen_t alen = (socklen_t)(offsetof(struct sockaddr_un, sun_path) + 1 + (size_t)len);
            ok = connect(fd, (struct sockaddr *)&sa, alen) == 0;
        }
    }
#endif
    if (fd >= 0) {
        close(fd);
    }
    if (!ok) {
        *why = std::string("cannot connect to the X display ") + disp;
    }
    return ok;
}
#else
bool display_reachable(std::string *) { return true; }
#endif

/* Scale (Q16) that fits w x h into max_w x max_h keeping the aspect; a zero
 * limit leaves that side free; with both free the scale is 1.0. */
uint32_t fit_scale_q16(uint32_t w, uint32_t h, uint32_t max_w, uint32_t max_h)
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

/* Image index shown at each window index along one axis when enlarging
 * (n_win >= n_img): floor((d + 0.5) * n_img / n_win). The ratio of the
 * sizes, not the rounded scale, so every image index, the last included,
 * gets at least one window index. */
std::vector<uint32_t> nearest_map(uint32_t n_win, uint32_t n_img)
{
    std::vector<uint32_t> map(n_win);
    for (uint32_t d = 0; d < n_win; d++) {
        map[d] = (uint32_t)(((uint64_t)(2u * d + 1u) * n_img) / (2u * (uint64_t)n_win));
    }
    return map;
}

/* The window indices [*lo, *hi] that show image index x along one axis. */
void footprint(uint32_t x, uint32_t n_win, uint32_t n_img, const std::vector<uint32_t> &map,
               int32_t *lo, int32_t *hi)
{
    if (!map.empty()) {
        int32_t a = -1, b = -1;
        for (uint32_t d = 0; d < n_win; d++) {
            if (map[d] == x) {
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
    uint64_t c = ((uint64_t)(2u * x + 1u) * n_win) / (2u * (uint64_t)n_img);
    if (c >= n_win) {
        c = n_win - 1u;
    }
    *lo = *hi = (int32_t)c;
}

/* A line of `colour` 1 pixel wide on a black one 3 pixels wide, from (x0, y0)
 * to (x1, y1) inclusive, horizontal or vertical, clipped to m. */
void two_tone(cv::Mat &m, int x0, int y0, int x1, int y1, const cv::Scalar &colour)
{
    const bool horizontal = y0 == y1;
    cv::Rect all(0, 0, m.cols, m.rows);
    cv::Rect outer = horizontal ? cv::Rect(x0, y0 - 1, x1 - x0 + 1, 3)
                                : cv::Rect(x0 - 1, y0, 3, y1 - y0 + 1);
    cv::Rect inner = horizontal ? cv::Rect(x0, y0, x1 - x0 + 1, 1) : cv::Rect(x0, y0, 1, y1 - y0 + 1);
    outer &= all;
    inner &= all;
    if (outer.area() > 0) {
        m(outer).setTo(BLACK);
    }
    if (inner.area() > 0) {
        m(inner).setTo(colour);
    }
}

int count_lines(const char *s)
{
    int n = 0;
    if (s == NULL || s[0] == '\0') {
        return 0;
    }
    for (n = 1; *s; s++) {
        n += *s == '\n';
    }
    return n;
}

void put_lines(cv::Mat &m, const char *s, int x, int y, int line_h)
{
    std::string line;
    for (;; s++) {
        if (*s == '\n' || *s == '\0') {
            if (!line.empty()) {
                cv::putText(m, line, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, WHITE, 1,
                            cv::LINE_8);
            }
            line.clear();
            y += line_h;
            if (*s == '\0') {
                return;
            }
        } else {
            line += *s;
        }
    }
}

/* The window image of `v` over rgb, in RGB order. */
int render_impl(const tl_img_t *rgb, const tl_gui_view_t *v, cv::Mat *out, tl_gui_layout_t *lay,
                char *msg, size_t msg_len)
{
    if (rgb->channels != 3 || rgb->depth_bytes != 1) {
        tl_msgf(msg, msg_len, "the window shows RGB8 images, not %u channel(s) of %u byte(s)",
                (unsigned)rgb->channels, (unsigned)rgb->depth_bytes);
        return TL_ERR_UNSUPPORTED;
    }
    cv::Mat img;
    int rc = tl_cv::img_to_mat(rgb, &img, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    const uint32_t W = rgb->width, H = rgb->height;
    const uint32_t s = fit_scale_q16(W, H, v->max_w, v->max_h);
    uint64_t dw64 = ((uint64_t)W * s) >> 16, dh64 = ((uint64_t)H * s) >> 16;
    if (dw64 < 1) dw64 = 1;
    if (dh64 < 1) dh64 = 1;
    if (dw64 > MAX_SIDE || dh64 > MAX_SIDE) {
        tl_msgf(msg, msg_len, "a %ux%u image at this scale is larger than %u pixels a side",
                (unsigned)W, (unsigned)H, (unsigned)MAX_SIDE);
        return TL_ERR_INPUT;
    }
    const uint32_t dw = (uint32_t)dw64, dh = (uint32_t)dh64;
    const bool focus = v->focus_x >= 0 && v->focus_y >= 0 && (uint32_t)v->focus_x < W &&
                       (uint32_t)v->focus_y < H;
    uint32_t r = v->inset_radius ? v->inset_radius : DEFAULT_RADIUS;
    uint32_t z = v->inset_zoom ? v->inset_zoom : DEFAULT_ZOOM;
    if (z % 2u == 0) {
        z++; /* odd, so the focus square has a centre pixel */
    }
    while ((2u * r + 1u) * z > MAX_INSET && r > 1) {
        r--;
    }
    while ((2u * r + 1u) * z > MAX_INSET && z > 1) {
        z -= 2;
    }
    const int S = (int)((2u * r + 1u) * z);
    const int panel_w = S + 2 * MARGIN > PANEL_MIN_W ? S + 2 * MARGIN : PANEL_MIN_W;
    const int info_lines = count_lines(v->info), help_lines = count_lines(v->help);
    int body_h = MARGIN + S + MARGIN + info_lines * LINE_H + 6;
    if (body_h < (int)dh) {
        body_h = (int)dh;
    }
    const int band = help_lines ? help_lines * BAND_LINE_H + 4 : 0;
    cv::Mat canvas(body_h + band, (int)dw + panel_w, CV_8UC3, BLACK);
    canvas(cv::Rect((int)dw, 0, panel_w, body_h)).setTo(PANEL_BG);

    /* the frame, scaled; `clean` keeps it unmarked for the gap box */
    cv::Mat view = canvas(cv::Rect(0, 0, (int)dw, (int)dh));
    std::vector<uint32_t> xmap, ymap;
    if (s >= 65536u) {
        xmap = nearest_map(dw, W);
        ymap = nearest_map(dh, H);
        for (uint32_t y = 0; y < dh; y++) {
            const uint8_t *src = img.ptr<uint8_t>((int)ymap[y]);
            uint8_t *dst = view.ptr<uint8_t>((int)y);
            for (uint32_t x = 0; x < dw; x++) {
                std::memcpy(dst + 3u * x, src + 3u * xmap[x], 3);
            }
        }
    } else {
        cv::resize(img, view, cv::Size((int)dw, (int)dh), 0, 0, cv::INTER_AREA);
    }
    cv::Mat clean = view.clone();

    int32_t fx0 = -1, fx1 = -1, fy0 = -1, fy1 = -1, fcx = -1, fcy = -1;
    if (focus) {
        footprint((uint32_t)v->focus_x, dw, W, xmap, &fx0, &fx1);
        footprint((uint32_t)v->focus_y, dh, H, ymap, &fy0, &fy1);
        fcx = (fx0 + fx1) / 2;
        fcy = (fy0 + fy1) / 2;
    }

    /* marks: rings just outside their pixel's footprint */
    for (size_t i = 0; v->marks != NULL && i < v->n_marks; i++) {
        const tl_gui_mark_t *mk = &v->marks[i];
        int32_t x0, x1, y0, y1;
        if (mk->x >= W || mk->y >= H ||
            (focus && mk->x == (uint32_t)v->focus_x && mk->y == (uint32_t)v->focus_y)) {
            continue;
        }
        footprint(mk->x, dw, W, xmap, &x0, &x1);
        footprint(mk->y, dh, H, ymap, &y0, &y1);
        int rad = (x1 - x0 + 1) / 2 + 4;
        if (rad < 6) {
            rad = 6;
        }
        cv::Point c((x0 + x1) / 2, (y0 + y1) / 2);
        cv::circle(view, c, rad, BLACK, 3, cv::LINE_8);
        cv::circle(view, c, rad, cv::Scalar(mk->rgb[0], mk->rgb[1], mk->rgb[2]), 1, cv::LINE_8);
    }

    if (focus) {
        const int g = (int)TL_GUI_GAP;
        cv::Rect gap(fx0 - g, fy0 - g, fx1 - fx0 + 1 + 2 * g, fy1 - fy0 + 1 + 2 * g);
        gap &= cv::Rect(0, 0, (int)dw, (int)dh);
        if (gap.area() > 0) {
            clean(gap).copyTo(view(gap));
        }
        const cv::Scalar cross = rgb_scalar(TL_GUI_CROSS_RGB);
        two_tone(view, fx0 - g - ARM, fcy, fx0 - g - 1, fcy, cross);
        two_tone(view, fx1 + g + 1, fcy, fx1 + g + ARM, fcy, cross);
        two_tone(view, fcx, fy0 - g - ARM, fcx, fy0 - g - 1, cross);
        two_tone(view, fcx, fy1 + g + 1, fcx, fy1 + g + ARM, cross);
    }

    /* the inset: the frame's own pixels around the focus, z x z each */
    const int ix = (int)dw + MARGIN, iy = MARGIN;
    if (focus) {
        for (int j = -(int)r; j <= (int)r; j++) {
            for (int i = -(int)r; i <= (int)r; i++) {
                const int64_t px = (int64_t)v->focus_x + i, py = (int64_t)v->focus_y + j;
                cv::Rect cell(ix + (i + (int)r) * (int)z, iy + (j + (int)r) * (int)z, (int)z,
                              (int)z);
                if (px < 0 || py < 0 || px >= (int64_t)W || py >= (int64_t)H) {
                    /* outside the frame: a dark checker, not a colour */
                    canvas(cell).setTo(((i + j) & 1) ? cv::Scalar(70, 70, 70)
                                                     : cv::Scalar(24, 24, 24));
                } else {
                    const uint8_t *p = img.ptr<uint8_t>((int)py) + 3 * px;
                    canvas(cell).setTo(cv::Scalar(p[0], p[1], p[2]));
                }
            }
        }
        /* ticks in the margin at the centre row and column */
        const cv::Scalar tick = rgb_scalar(TL_GUI_INSET_CROSS_RGB);
        const int c = (int)r * (int)z + (int)z / 2;
        two_tone(canvas, ix + c, iy - TICK, ix + c, iy - 1, tick);
        two_tone(canvas, ix + c, iy + S, ix + c, iy + S + TICK - 1, tick);
        two_tone(canvas, ix - TICK, iy + c, ix - 1, iy + c, tick);
        two_tone(canvas, ix + S, iy + c, ix + S + TICK - 1, iy + c, tick);
    } else {
        canvas(cv::Rect(ix, iy, S, S)).setTo(cv::Scalar(24, 24, 24));
    }
    put_lines(canvas, v->info, ix, iy + S + MARGIN + 13, LINE_H);
    put_lines(canvas, v->help, 4, body_h + 15, BAND_LINE_H);

    if (lay != NULL) {
        std::memset(lay, 0, sizeof *lay);
        lay->width = (uint32_t)canvas.cols;
        lay->height = (uint32_t)canvas.rows;
        lay->view_w = dw;
        lay->view_h = dh;
        lay->scale_q16 = s;
        lay->focus_wx = fcx;
        lay->focus_wy = fcy;
        lay->inset_x = (uint32_t)ix;
        lay->inset_y = (uint32_t)iy;
        lay->inset_size = focus ? (uint32_t)S : 0u;
        lay->inset_zoom = z;
        lay->inset_cx = focus ? ix + (int)r * (int)z + (int)z / 2 : -1;
        lay->inset_cy = focus ? iy + (int)r * (int)z + (int)z / 2 : -1;
    }
    *out = canvas;
    return TL_OK;
}

#ifdef TL_HAVE_XCB
/* A window destroyed under the backend (XDestroyWindow by another client,
 * as `xdotool windowclose` does) is not noticed by Qt: highgui still says
 * it is open, and a process waiting for keys would outlive it. So, on X,
 * we find our window ourselves (its WM_NAME is the title and its
 * _NET_WM_PID our pid) on a connection of our own, and ask the server
 * whether it still exists. A close through the window manager (the close
 * button) needs none of this: highgui sees that one. */
struct x_watch {
    xcb_connection_t *conn = NULL;
    bool tried = false;         /* connecting was tried (once per window) */
    xcb_window_t win = 0;       /* 0 until found */
    unsigned calls = 0;
    xcb_atom_t pid_atom = 0, utf8_atom = 0;
};
x_watch watch;

xcb_atom_t intern(xcb_connection_t *c, const char *name)
{
    xcb_intern_atom_reply_t *r =
        xcb_intern_atom_reply(c, xcb_intern_atom(c, 0, (uint16_t)std::strlen(name), name), NULL);
    xcb_atom_t a = r != NULL ? r->atom : 0;
    std::free(r);
    return a;
}

bool has_text(xcb_connection_t *c, xcb_window_t w, xcb_atom_t prop, xcb_atom_t type,
              const char *want)
{
    xcb_get_property_reply_t *r =
        xcb_get_property_reply(c, xcb_get_property(c, 0, w, prop, type, 0, 256), NULL);
    bool ok = false;
    if (r != NULL && r->format == 8) {
        size_t n = (size_t)xcb_get_property_value_length(r);
        ok = n == std::strlen(want) && std::memcmp(xcb_get_property_value(r), want, n) == 0;
    }
    std::free(r);
    return ok;
}

bool is_ours(xcb_connection_t *c, xcb_window_t w, const char *title)
{
    xcb_get_property_reply_t *r = xcb_get_property_reply(
        c, xcb_get_property(c, 0, w, watch.pid_atom, XCB_ATOM_CARDINAL, 0, 1), NULL);
    bool pid_ok = r != NULL && r->format == 32 && xcb_get_property_value_length(r) == 4 &&
                  *(const uint32_t *)xcb_get_property_value(r) == (uint32_t)getpid();
    std::free(r);
    return pid_ok && (has_text(c, w, XCB_ATOM_WM_NAME, XCB_ATOM_STRING, title) ||
                      has_text(c, w, XCB_ATOM_WM_NAME, watch.utf8_atom, title));
}

/* Depth-first from w, a few levels down (window managers reparent). */
xcb_window_t find_window(xcb_connection_t *c, xcb_window_t w, const char *title, int depth)
{
    if (is_ours(c, w, title)) {
        return w;
    }
    if (depth == 0) {
        return 0;
    }
    xcb_query_tree_reply_t *t = xcb_query_tree_reply(c, xcb_query_tree(c, w), NULL);
    xcb_window_t found = 0;
    if (t != NULL) {
        const xcb_window_t *kids = xcb_query_tree_children(t);
        int n = xcb_query_tree_children_length(t);
        for (int i = 0; i < n && found == 0; i++) {
            found = find_window(c, kids[i], title, depth - 1);
        }
    }
    std::free(t);
    return found;
}

/* false once our window is known to be gone */
bool x_window_alive(const char *title)
{
    if (!watch.tried) {
        watch.tried = true;
        const char *disp = std::getenv("DISPLAY");
        const char *qpa = std::getenv("QT_QPA_PLATFORM");
        if (disp == NULL || disp[0] == '\0' || (qpa != NULL && std::strcmp(qpa, "xcb") != 0 &&
                                                qpa[0] != '\0')) {
            return true;
        }
        watch.conn = xcb_connect(NULL, NULL);
        if (xcb_connection_has_error(watch.conn)) {
            xcb_disconnect(watch.conn);
            watch.conn = NULL;
            return true;
        }
        watch.pid_atom = intern(watch.conn, "_NET_WM_PID");
        watch.utf8_atom = intern(watch.conn, "UTF8_STRING");
    }
    if (watch.conn == NULL || xcb_connection_has_error(watch.conn)) {
        return true; /* cannot tell: highgui's word stands */
    }
    if (watch.win == 0) {
        if (watch.calls++ % 5u != 0) {
            return true; /* look for it every fifth call, until found */
        }
        xcb_screen_iterator_t it = xcb_setup_roots_iterator(xcb_get_setup(watch.conn));
        for (; it.rem > 0 && watch.win == 0; xcb_screen_next(&it)) {
            watch.win = find_window(watch.conn, it.data->root, title, 4);
        }
        return true;
    }
    xcb_generic_error_t *err = NULL;
    xcb_get_window_attributes_reply_t *a = xcb_get_window_attributes_reply(
        watch.conn, xcb_get_window_attributes(watch.conn, watch.win), &err);
    bool gone = a == NULL && err != NULL && err->error_code == 3; /* BadWindow */
    std::free(a);
    std::free(err);
    return !gone;
}

void x_watch_reset()
{
    if (watch.conn != NULL) {
        xcb_disconnect(watch.conn);
    }
    watch = x_watch();
}
#else
bool x_window_alive(const char *) { return true; }
void x_watch_reset() {}
#endif

} /* namespace */

extern "C" {

int tl_gui_render(const tl_img_t *rgb, const tl_gui_view_t *view, tl_img_t *out,
                  tl_gui_layout_t *lay, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (out != NULL) {
        std::memset(out, 0, sizeof *out);
    }
    if (rgb == NULL || view == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "tl_gui_render: NULL %s",
                rgb == NULL ? "image" : (view == NULL ? "view" : "output"));
        return TL_ERR_NULL;
    }
    try {
        cv::Mat m;
        int rc = render_impl(rgb, view, &m, lay, msg, msg_len);
        if (rc != TL_OK) {
            return rc;
        }
        const size_t row = (size_t)m.cols * 3u;
        uint8_t *data = static_cast<uint8_t *>(std::malloc(row * (size_t)m.rows));
        if (data == NULL) {
            tl_msgf(msg, msg_len, "out of memory for a %dx%d window image", m.cols, m.rows);
            return TL_ERR_NOMEM;
        }
        for (int y = 0; y < m.rows; y++) {
            std::memcpy(data + row * (size_t)y, m.ptr<uint8_t>(y), row);
        }
        out->width = (uint32_t)m.cols;
        out->height = (uint32_t)m.rows;
        out->channels = 3;
        out->depth_bytes = 1;
        out->stride = (uint32_t)row;
        out->data = data;
        return TL_OK;
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "OpenCV error: %s", e.what());
        return TL_ERR_UNSUPPORTED;
    } catch (const std::bad_alloc &) {
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    } catch (...) {
        tl_msgf(msg, msg_len, "unknown error while drawing the window");
        return TL_ERR_UNSUPPORTED;
    }
}

int tl_gui_open(const char *title, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (title == NULL) {
        tl_msgf(msg, msg_len, "tl_gui_open: NULL title");
        return TL_ERR_NULL;
    }
    try {
        std::string why;
        if (!display_reachable(&why)) {
            tl_msgf(msg, msg_len, "%s", why.c_str());
            return TL_ERR_UNSUPPORTED;
        }
        cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
        return TL_OK;
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "cannot open a window: %s", e.what());
        return TL_ERR_UNSUPPORTED;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "cannot open a window: %s", e.what());
        return TL_ERR_UNSUPPORTED;
    } catch (...) {
        tl_msgf(msg, msg_len, "cannot open a window: unknown error");
        return TL_ERR_UNSUPPORTED;
    }
}

int tl_gui_show(const char *title, const tl_img_t *rgb, const tl_gui_view_t *view,
                tl_gui_layout_t *lay)
{
    if (title == NULL || rgb == NULL || view == NULL) {
        return TL_ERR_NULL;
    }
    try {
        cv::Mat m, bgr;
        int rc = render_impl(rgb, view, &m, lay, NULL, 0);
        if (rc != TL_OK) {
            return rc;
        }
        cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
        cv::imshow(title, bgr);
        return TL_OK;
    } catch (const std::bad_alloc &) {
        return TL_ERR_NOMEM;
    } catch (...) {
        return TL_ERR_UNSUPPORTED;
    }
}

int tl_gui_wait_key(int ms)
{
    try {
        /* waitKey treats ms <= 0 as "forever"; keep that. waitKeyEx keeps
         * the whole code: with waitKey's low byte, X keysyms such as Page Up
         * (0xff55) would read as letters ('U': a label). */
        int k = cv::waitKeyEx(ms);
        if (k < 0) {
            return -1;
        }
        if (k <= 0xFF) {
            return k;
        }
        switch (k & 0xFFFF) { /* X keysyms (Qt and GTK backends) */
        case 0xFF08: return TL_KEY_BACKSPACE;
        case 0xFF09: return '\t';
        case 0xFF0D: case 0xFF8D: return TL_KEY_ENTER;
        case 0xFF1B: return TL_KEY_ESCAPE;
        case 0xFFFF: return TL_KEY_DELETE;
        case 0xFF50: return TL_KEY_HOME;
        case 0xFF51: return TL_KEY_LEFT;
        case 0xFF52: return TL_KEY_UP;
        case 0xFF53: return TL_KEY_RIGHT;
        case 0xFF54: return TL_KEY_DOWN;
        case 0xFF55: return TL_KEY_PAGE_UP;
        case 0xFF56: return TL_KEY_PAGE_DOWN;
        case 0xFF57: return TL_KEY_END;
        default:
            break;
        }
        return TL_KEY_OTHER; /* function keys, keypad, other backends' codes */
    } catch (...) {
        return -1;
    }
}

int tl_gui_is_open(const char *title)
{
    if (title == NULL) {
        return 0;
    }
    try {
        /* A window closed by the user is gone from highgui's list (the
         * property is then negative) or, with some backends, hidden; one
         * destroyed under the backend only the X server knows about. */
        if (cv::getWindowProperty(title, cv::WND_PROP_AUTOSIZE) < 0 ||
            cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) <= 0) {
            return 0;
        }
        return x_window_alive(title) ? 1 : 0;
    } catch (...) {
        return 0;
    }
}

void tl_gui_close(const char *title)
{
    if (title == NULL) {
        return;
    }
    x_watch_reset();
    try {
        cv::destroyWindow(title);
        cv::waitKey(1); /* let the backend process the close */
    } catch (...) {
        /* nothing to report: the window is gone or never was */
    }
}

} /* extern "C" */
