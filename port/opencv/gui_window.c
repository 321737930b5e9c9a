/*
 * The labelling window on screen (tl_gui_open, _show, _wait_key, _is_open,
 * _close of travlearn/image.h): highgui through cv_opencv.cpp, plus what
 * highgui does not do for us, in plain C: checking that a display is there
 * before Qt would abort, mapping the backend's key codes to image.h's, and
 * on X watching for the window being destroyed under Qt.
 */
#define _POSIX_C_SOURCE 200809L /* getpid, socket */

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cv_internal.h"
#include "travlearn/image.h"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>
#define TL_HAVE_UNIX_SOCKETS 1
#endif
#ifdef TL_HAVE_XCB
#include <xcb/xcb.h>
#endif

#ifdef TL_HAVE_UNIX_SOCKETS
/* Connect to the local X server's socket /tmp/.X11-unix/X<n>, in the file
 * system or (Linux) the abstract namespace Xorg also listens on. 1 if it
 * answered, 0 if not, -1 if we cannot probe. */
static int x_socket_answers(long n)
{
    struct sockaddr_un sa;
    int ok, fd = socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd < 0) {
        return -1;
    }
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    snprintf(sa.sun_path, sizeof sa.sun_path, "/tmp/.X11-unix/X%ld", n);
    ok = connect(fd, (struct sockaddr *)&sa, (socklen_t)sizeof sa) == 0;
#ifdef __linux__
    if (!ok) {
        int len;
        memset(&sa, 0, sizeof sa);
        sa.sun_family = AF_UNIX;
        len = snprintf(sa.sun_path + 1, sizeof sa.sun_path - 1, "/tmp/.X11-unix/X%ld", n);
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
    return ok;
}
#endif

/* Qt (OpenCV's GUI backend here) calls abort() when it cannot reach the X
 * server, which nothing can catch. So before the first window we check
 * that a display is there: Wayland, an explicit Qt platform (e.g.
 * QT_QPA_PLATFORM=offscreen), or an X display we can connect to. Only local
 * X displays (":N") are probed; a remote "host:N" is trusted as given.
 * 1, or 0 with why filled. */
static int display_reachable(char *why, size_t why_len)
{
    const char *qpa = getenv("QT_QPA_PLATFORM");
    const char *wl = getenv("WAYLAND_DISPLAY");
    const char *disp = getenv("DISPLAY");
    const char *colon;
    char *end = NULL;
    long n;
    size_t host_len;
    if ((qpa != NULL && qpa[0] != '\0') || (wl != NULL && wl[0] != '\0')) {
        return 1;
    }
    if (disp == NULL || disp[0] == '\0') {
        tl_msgf(why, why_len, "no display: DISPLAY is not set (run under X, or xvfb-run)");
        return 0;
    }
    colon = strrchr(disp, ':');
    if (colon == NULL) {
        tl_msgf(why, why_len, "DISPLAY=%s is not of the form [host]:N", disp);
        return 0;
    }
    host_len = (size_t)(colon - disp);
    if (!(host_len == 0 || (host_len == 4 && strncmp(disp, "unix", 4) == 0))) {
        return 1;
    }
    n = strtol(colon + 1, &end, 10);
    if (end == colon + 1 || n < 0 || n > 65535) {
        tl_msgf(why, why_len, "DISPLAY=%s has no display number", disp);
        return 0;
    }
#ifdef TL_HAVE_UNIX_SOCKETS
    if (x_socket_answers(n) == 0) {
        tl_msgf(why, why_len, "cannot connect to the X display %s", disp);
        return 0;
    }
#endif
    return 1; /* reached, or cannot probe: let Qt try */
}

#ifdef TL_HAVE_XCB
/* A window destroyed under the backend (XDestroyWindow by another client,
 * as `xdotool windowclose` does) is not noticed by Qt: highgui still says
 * it is open, and a process waiting for keys would outlive it. So, on X,
 * we find our window ourselves (its WM_NAME is the title and its
 * _NET_WM_PID our pid) on a connection of our own, and ask the server
 * whether it still exists. A close through the window manager (the close
 * button) needs none of this: highgui sees that one. One window at a time,
 * as the labelling tool uses it. */
typedef struct {
    xcb_connection_t *conn;
    int tried;        /* connecting was tried (once per window) */
    xcb_window_t win; /* 0 until found */
    unsigned calls;
    xcb_atom_t pid_atom, utf8_atom;
} tl_x_watch_t;

static tl_x_watch_t watch;

static xcb_atom_t intern(xcb_connection_t *c, const char *name)
{
    xcb_intern_atom_reply_t *r =
        xcb_intern_atom_reply(c, xcb_intern_atom(c, 0, (uint16_t)strlen(name), name), NULL);
    xcb_atom_t a = r != NULL ? r->atom : 0;
    free(r);
    return a;
}

static int has_text(xcb_connection_t *c, xcb_window_t w, xcb_atom_t prop, xcb_atom_t type,
                    const char *want)
{
    xcb_get_property_reply_t *r =
        xcb_get_property_reply(c, xcb_get_property(c, 0, w, prop, type, 0, 256), NULL);
    int ok = 0;
    if (r != NULL && r->format == 8) {
        size_t n = (size_t)xcb_get_property_value_length(r);
        ok = n == strlen(want) && memcmp(xcb_get_property_value(r), want, n) == 0;
    }
    free(r);
    return ok;
}

static int is_ours(xcb_connection_t *c, xcb_window_t w, const char *title)
{
    xcb_get_property_reply_t *r = xcb_get_property_reply(
        c, xcb_get_property(c, 0, w, watch.pid_atom, XCB_ATOM_CARDINAL, 0, 1), NULL);
    int pid_ok = r != NULL && r->format == 32 && xcb_get_property_value_length(r) == 4 &&
                 *(const uint32_t *)xcb_get_property_value(r) == (uint32_t)getpid();
    free(r);
    return pid_ok && (has_text(c, w, XCB_ATOM_WM_NAME, XCB_ATOM_STRING, title) ||
                      has_text(c, w, XCB_ATOM_WM_NAME, watch.utf8_atom, title));
}

/* Depth-first from w, a few levels down (window managers reparent). */
static xcb_window_t find_window(xcb_connection_t *c, xcb_window_t w, const char *title,
                                int depth)
{
    xcb_query_tree_reply_t *t;
    xcb_window_t found = 0;
    if (is_ours(c, w, title)) {
        return w;
    }
    if (depth == 0) {
        return 0;
    }
    t = xcb_query_tree_reply(c, xcb_query_tree(c, w), NULL);
    if (t != NULL) {
        const xcb_window_t *kids = xcb_query_tree_children(t);
        int i, n = xcb_query_tree_children_length(t);
        for (i = 0; i < n && found == 0; i++) {
            found = find_window(c, kids[i], title, depth - 1);
        }
    }
    free(t);
    return found;
}

/* 1 when the watch has a connection to ask (connecting on first use) */
static int x_watch_connected(void)
{
    if (!watch.tried) {
        const char *disp = getenv("DISPLAY");
        const char *qpa = getenv("QT_QPA_PLATFORM");
        watch.tried = 1;
        if (disp == NULL || disp[0] == '\0' ||
            (qpa != NULL && strcmp(qpa, "xcb") != 0 && qpa[0] != '\0')) {
            return 0;
        }
        watch.conn = xcb_connect(NULL, NULL);
        if (xcb_connection_has_error(watch.conn)) {
            xcb_disconnect(watch.conn);
            watch.conn = NULL;
            return 0;
        }
        watch.pid_atom = intern(watch.conn, "_NET_WM_PID");
        watch.utf8_atom = intern(watch.conn, "UTF8_STRING");
    }
    return watch.conn != NULL && !xcb_connection_has_error(watch.conn);
}

static void x_watch_find(const char *title)
{
    xcb_screen_iterator_t it = xcb_setup_roots_iterator(xcb_get_setup(watch.conn));
    for (; it.rem > 0 && watch.win == 0; xcb_screen_next(&it)) {
        watch.win = find_window(watch.conn, it.data->root, title, 4);
    }
}

/* After a frame is shown, the window exists on the server: find it now.
 * Waiting for the first key wait to look would miss a window destroyed
 * before then, and a window never found is never noticed gone. */
static void x_watch_shown(const char *title)
{
    if (watch.win == 0 && x_watch_connected()) {
        x_watch_find(title);
    }
}

/* 0 once our window is known to be gone */
static int x_window_alive(const char *title)
{
    xcb_generic_error_t *err = NULL;
    xcb_get_window_attributes_reply_t *a;
    int gone;
    if (!x_watch_connected()) {
        return 1; /* cannot tell: highgui's word stands */
    }
    if (watch.win == 0) {
        if (watch.calls++ % 5u == 0) {
            x_watch_find(title); /* every fifth call, until found */
        }
        return 1;
    }
    a = xcb_get_window_attributes_reply(watch.conn,
                                        xcb_get_window_attributes(watch.conn, watch.win), &err);
    gone = a == NULL && err != NULL && err->error_code == 3; /* BadWindow */
    free(a);
    free(err);
    return !gone;
}

static void x_watch_reset(void)
{
    if (watch.conn != NULL) {
        xcb_disconnect(watch.conn);
    }
    memset(&watch, 0, sizeof watch);
}
#else
static void x_watch_shown(const char *title)
{
    (void)title;
}
static int x_window_alive(const char *title)
{
    (void)title;
    return 1;
}
static void x_watch_reset(void) {}
#endif

int tl_gui_open(const char *title, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (title == NULL) {
        tl_msgf(msg, msg_len, "tl_gui_open: NULL title");
        return TL_ERR_NULL;
    }
    if (!display_reachable(msg, msg_len)) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv_window_open(title, msg, msg_len);
}

int tl_gui_show(const char *title, const tl_img_t *rgb, const tl_gui_view_t *view,
                tl_gui_layout_t *lay)
{
    tl_img_t m;
    int rc;
    if (title == NULL || rgb == NULL || view == NULL) {
        return TL_ERR_NULL;
    }
    rc = tl_gui_render(rgb, view, &m, lay, NULL, 0);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_cv_window_show(title, &m);
    tl_img_free(&m);
    if (rc == TL_OK) {
        x_watch_shown(title);
    }
    return rc;
}

int tl_gui_wait_key(int ms)
{
    /* waitKey treats ms <= 0 as "forever"; keep that */
    int k = tl_cv_window_key(ms);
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
}

int tl_gui_is_open(const char *title)
{
    if (title == NULL) {
        return 0;
    }
    /* closed by the user: highgui knows; destroyed under the backend: only
     * the X server does */
    return tl_cv_window_visible(title) && x_window_alive(title);
}

void tl_gui_close(const char *title)
{
    if (title == NULL) {
        return;
    }
    x_watch_reset();
    tl_cv_window_destroy(title);
}
