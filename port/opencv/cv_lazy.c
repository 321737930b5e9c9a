/*
 * The image.h functions for the `travlearn` command: OpenCV loaded on first
 * use, from the module libtravlearn-opencv.so (port/opencv's sources built
 * as a shared module), not at start-up.
 *
 * Why: linked into the command, OpenCV brings in some 250 shared libraries
 * whose loading and relocation took 450 to 600 ms of every run, even of the
 * commands that never touch an image (replay, info, eval); without it a
 * run starts in about 20 to 40 ms. The command's executable compiles this
 * file in, so the linker never pulls the objects that define them out of
 * libtravlearn_opencv.a, and links with --as-needed, so OpenCV is not among
 * its libraries (test/tools/cmd/opencv_lazy.sh checks both). Library users
 * and the tests link libtravlearn_opencv.a itself, as before.
 *
 * The module is looked for, in order: $TL_OPENCV_MODULE; next to the
 * executable (the build tree); in TL_CV_MODULE_REL from the executable's
 * folder (an installation: ../lib/travlearn). When it cannot be loaded,
 * each function fails as in a build without OpenCV, its message naming the
 * module and the loader's reason.
 */
#define _POSIX_C_SOURCE 200809L /* readlink */
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "travlearn/image.h"

#ifndef TL_CV_MODULE_NAME
#define TL_CV_MODULE_NAME "libtravlearn-opencv.so"
#endif
#ifndef TL_CV_MODULE_REL
#define TL_CV_MODULE_REL "../lib/travlearn"
#endif

typedef struct {
    int (*img_read)(const char *, uint32_t, uint32_t, uint32_t, uint32_t, tl_img_t *, char *,
                    size_t);
    int (*img_write_png)(const char *, const tl_img_t *, char *, size_t);
    int (*img_encode)(const tl_img_t *, const char *, int, uint8_t **, size_t *, char *, size_t);
    void (*img_free)(tl_img_t *);
    int (*capture_open)(tl_capture_t **, const tl_capture_opts_t *, char *, size_t);
    int (*capture_read)(tl_capture_t *, tl_img_t *, double *, char *, size_t);
    double (*capture_fps)(const tl_capture_t *);
    void (*capture_close)(tl_capture_t *);
    int (*video_writer_open)(tl_video_writer_t **, const char *, const char *, double, uint32_t,
                             uint32_t, char *, size_t);
    int (*video_writer_write)(tl_video_writer_t *, const tl_img_t *, char *, size_t);
    void (*video_writer_close)(tl_video_writer_t *);
    int (*gui_render)(const tl_img_t *, const tl_gui_view_t *, tl_img_t *, tl_gui_layout_t *,
                      char *, size_t);
    int (*gui_open)(const char *, char *, size_t);
    int (*gui_show)(const char *, const tl_img_t *, const tl_gui_view_t *, tl_gui_layout_t *);
    int (*gui_wait_key)(int);
    int (*gui_is_open)(const char *);
    void (*gui_close)(const char *);
} tl_cv_api_t;

/* The symbol of each member, in member order. */
static const char *const tl_cv_names[] = {
    "tl_img_read", "tl_img_write_png", "tl_img_encode", "tl_img_free", "tl_capture_open",
    "tl_capture_read", "tl_capture_fps", "tl_capture_close", "tl_video_writer_open",
    "tl_video_writer_write", "tl_video_writer_close", "tl_gui_render", "tl_gui_open",
    "tl_gui_show", "tl_gui_wait_key", "tl_gui_is_open", "tl_gui_close"};

/* tl_cv_resolve fills the struct as an array of function pointers. */
typedef char tl_cv_api_is_an_array[sizeof(tl_cv_api_t) ==
                                           sizeof(tl_cv_names) / sizeof(tl_cv_names[0]) *
                                               sizeof(void (*)(void))
                                       ? 1
                                       : -1];

static tl_cv_api_t tl_cv;
static int tl_cv_ok;
static char tl_cv_why[PATH_MAX + 256];
static pthread_once_t tl_cv_once = PTHREAD_ONCE_INIT;

/* Fill tl_cv from an opened module: 0, or -1 naming the missing symbol. */
static int tl_cv_resolve(void *h, const char *path)
{
    void (*fns[sizeof(tl_cv_names) / sizeof(tl_cv_names[0])])(void);
    size_t i;
    for (i = 0; i < sizeof(tl_cv_names) / sizeof(tl_cv_names[0]); i++) {
        void *p = dlsym(h, tl_cv_names[i]);
        if (p == NULL) {
            snprintf(tl_cv_why, sizeof tl_cv_why, "OpenCV module %s has no %s", path,
                     tl_cv_names[i]);
            return -1;
        }
        /* POSIX: a function's address from dlsym, copied bit for bit */
        memcpy(&fns[i], &p, sizeof(fns[i]));
    }
    memcpy(&tl_cv, fns, sizeof(tl_cv));
    return 0;
}

static int tl_cv_try(const char *path)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (h == NULL) {
        const char *e = dlerror();
        snprintf(tl_cv_why, sizeof tl_cv_why, "OpenCV module %s: %s", path,
                 e != NULL ? e : "cannot be loaded");
        return -1;
    }
    if (tl_cv_resolve(h, path) != 0) {
        dlclose(h);
        return -1;
    }
    return 0;
}

static void tl_cv_load(void)
{
    char exe[PATH_MAX], path[PATH_MAX + 64];
    const char *env = getenv("TL_OPENCV_MODULE");
    ssize_t n;
    char *slash;
    if (env != NULL && env[0] != '\0') {
        tl_cv_ok = tl_cv_try(env) == 0;
        return;
    }
    n = readlink("/proc/self/exe", exe, sizeof exe - 1u);
    if (n <= 0) {
        snprintf(tl_cv_why, sizeof tl_cv_why,
                 "OpenCV module %s: cannot locate the executable (/proc/self/exe); set "
                 "TL_OPENCV_MODULE", TL_CV_MODULE_NAME);
        return;
    }
    exe[n] = '\0';
    slash = strrchr(exe, '/');
    if (slash != NULL) {
        *slash = '\0';
    }
    snprintf(path, sizeof path, "%s/%s", exe, TL_CV_MODULE_NAME);
    if (access(path, F_OK) == 0) {
        tl_cv_ok = tl_cv_try(path) == 0;
        return;
    }
    snprintf(path, sizeof path, "%s/%s/%s", exe, TL_CV_MODULE_REL, TL_CV_MODULE_NAME);
    tl_cv_ok = tl_cv_try(path) == 0;
}

/* 1 when the module is loaded; else 0 with msg saying why. */
static int tl_cv_ready(char *msg, size_t msg_len, const char *what)
{
    (void)pthread_once(&tl_cv_once, tl_cv_load);
    if (!tl_cv_ok && msg != NULL && msg_len > 0) {
        snprintf(msg, msg_len, "%s: %s", what, tl_cv_why);
    }
    return tl_cv_ok;
}

int tl_img_read(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
                uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, path != NULL ? path : "image")) {
        if (out != NULL) {
            memset(out, 0, sizeof(*out));
        }
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.img_read(path, want_channels, want_depth_bytes, max_w, max_h, out, msg, msg_len);
}

int tl_img_write_png(const char *path, const tl_img_t *img, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, path != NULL ? path : "image")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.img_write_png(path, img, msg, msg_len);
}

int tl_img_encode(const tl_img_t *img, const char *format, int quality, uint8_t **buf,
                  size_t *len, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, format != NULL ? format : "encode")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.img_encode(img, format, quality, buf, len, msg, msg_len);
}

/* An image's pixels are malloc'd (by the module or by the caller): free()
 * releases them without loading anything. */
void tl_img_free(tl_img_t *img)
{
    if (img != NULL) {
        free(img->data);
        memset(img, 0, sizeof(*img));
    }
}

int tl_capture_open(tl_capture_t **c, const tl_capture_opts_t *o, char *msg, size_t msg_len)
{
    if (c != NULL) {
        *c = NULL;
    }
    if (!tl_cv_ready(msg, msg_len, o != NULL && o->source != NULL ? o->source : "capture")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.capture_open(c, o, msg, msg_len);
}

/* A capture or writer exists only once the module is loaded. */
int tl_capture_read(tl_capture_t *c, tl_img_t *img, double *pos_ms, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, "capture")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.capture_read(c, img, pos_ms, msg, msg_len);
}

double tl_capture_fps(const tl_capture_t *c)
{
    return c != NULL && tl_cv_ready(NULL, 0, "capture") ? tl_cv.capture_fps(c) : 0.0;
}

void tl_capture_close(tl_capture_t *c)
{
    if (c != NULL && tl_cv_ready(NULL, 0, "capture")) {
        tl_cv.capture_close(c);
    }
}

int tl_video_writer_open(tl_video_writer_t **v, const char *path, const char *fourcc, double fps,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    if (v != NULL) {
        *v = NULL;
    }
    if (!tl_cv_ready(msg, msg_len, path != NULL ? path : "video")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.video_writer_open(v, path, fourcc, fps, width, height, msg, msg_len);
}

int tl_video_writer_write(tl_video_writer_t *v, const tl_img_t *rgb, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, "video")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.video_writer_write(v, rgb, msg, msg_len);
}

void tl_video_writer_close(tl_video_writer_t *v)
{
    if (v != NULL && tl_cv_ready(NULL, 0, "video")) {
        tl_cv.video_writer_close(v);
    }
}

int tl_gui_render(const tl_img_t *rgb, const tl_gui_view_t *view, tl_img_t *out,
                  tl_gui_layout_t *lay, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, "render")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.gui_render(rgb, view, out, lay, msg, msg_len);
}

int tl_gui_open(const char *title, char *msg, size_t msg_len)
{
    if (!tl_cv_ready(msg, msg_len, title != NULL ? title : "window")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.gui_open(title, msg, msg_len);
}

int tl_gui_show(const char *title, const tl_img_t *rgb, const tl_gui_view_t *view,
                tl_gui_layout_t *lay)
{
    if (!tl_cv_ready(NULL, 0, "window")) {
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv.gui_show(title, rgb, view, lay);
}

int tl_gui_wait_key(int ms)
{
    return tl_cv_ready(NULL, 0, "window") ? tl_cv.gui_wait_key(ms) : -1;
}

int tl_gui_is_open(const char *title)
{
    return tl_cv_ready(NULL, 0, "window") ? tl_cv.gui_is_open(title) : 0;
}

void tl_gui_close(const char *title)
{
    if (tl_cv_ready(NULL, 0, "window")) {
        tl_cv.gui_close(title);
    }
}
