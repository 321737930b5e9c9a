/*
 * The image, capture, video and GUI functions of image.h for builds without OpenCV
 * (TL_WITH_OPENCV=OFF: cross builds for vehicle computers, which replay and
 * certify logs but do not decode PNGs or open windows). Each one fails with
 * a message saying so, never silently.
 */
#include <stdio.h>
#include <string.h>

#include "travlearn/image.h"

static int tl_no_opencv(char *msg, size_t msg_len, const char *what)
{
    if (msg != NULL && msg_len > 0) {
        snprintf(msg, msg_len, "%s: this build of travlearn has no OpenCV (TL_WITH_OPENCV=OFF)",
                 what);
    }
    return TL_ERR_UNSUPPORTED;
}

int tl_img_read(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
                uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len)
{
    (void)want_channels;
    (void)want_depth_bytes;
    (void)max_w;
    (void)max_h;
    if (out != NULL) {
        memset(out, 0, sizeof(*out));
    }
    return tl_no_opencv(msg, msg_len, path != NULL ? path : "image");
}

int tl_img_write_png(const char *path, const tl_img_t *img, char *msg, size_t msg_len)
{
    (void)img;
    return tl_no_opencv(msg, msg_len, path != NULL ? path : "image");
}

void tl_img_free(tl_img_t *img)
{
    if (img != NULL) {
        memset(img, 0, sizeof(*img));
    }
}

int tl_img_encode(const tl_img_t *img, const char *format, int quality, uint8_t **buf,
                  size_t *len, char *msg, size_t msg_len)
{
    (void)img;
    (void)format;
    (void)quality;
    if (buf != NULL) {
        *buf = NULL;
    }
    if (len != NULL) {
        *len = 0;
    }
    return tl_no_opencv(msg, msg_len, "image encoding");
}

int tl_gui_render(const tl_img_t *rgb, const tl_gui_view_t *view, tl_img_t *out,
                  tl_gui_layout_t *lay, char *msg, size_t msg_len)
{
    (void)rgb;
    (void)view;
    if (out != NULL) {
        memset(out, 0, sizeof(*out));
    }
    if (lay != NULL) {
        memset(lay, 0, sizeof(*lay));
    }
    return tl_no_opencv(msg, msg_len, "window");
}

int tl_gui_open(const char *title, char *msg, size_t msg_len)
{
    (void)title;
    return tl_no_opencv(msg, msg_len, "window");
}

int tl_gui_show(const char *title, const tl_img_t *rgb, const tl_gui_view_t *view,
                tl_gui_layout_t *lay)
{
    (void)title;
    (void)rgb;
    (void)view;
    if (lay != NULL) {
        memset(lay, 0, sizeof(*lay));
    }
    return TL_ERR_UNSUPPORTED;
}

int tl_gui_wait_key(int ms)
{
    (void)ms;
    return -1;
}

int tl_gui_is_open(const char *title)
{
    (void)title;
    return 0;
}

void tl_gui_close(const char *title)
{
    (void)title;
}

struct tl_capture {
    int unused;
};
struct tl_video_writer {
    int unused;
};

int tl_capture_open(tl_capture_t **c, const tl_capture_opts_t *o, char *msg, size_t msg_len)
{
    if (c != NULL) {
        *c = NULL;
    }
    return tl_no_opencv(msg, msg_len, o != NULL && o->source != NULL ? o->source : "capture");
}

int tl_capture_read(tl_capture_t *c, tl_img_t *img, double *pos_ms, char *msg, size_t msg_len)
{
    (void)c;
    (void)img;
    (void)pos_ms;
    return tl_no_opencv(msg, msg_len, "capture");
}

double tl_capture_fps(const tl_capture_t *c)
{
    (void)c;
    return 0.0;
}

void tl_capture_close(tl_capture_t *c)
{
    (void)c;
}

int tl_video_writer_open(tl_video_writer_t **v, const char *path, const char *fourcc, double fps,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    (void)fourcc;
    (void)fps;
    (void)width;
    (void)height;
    if (v != NULL) {
        *v = NULL;
    }
    return tl_no_opencv(msg, msg_len, path != NULL ? path : "video");
}

int tl_video_writer_write(tl_video_writer_t *v, const tl_img_t *rgb, char *msg, size_t msg_len)
{
    (void)v;
    (void)rgb;
    return tl_no_opencv(msg, msg_len, "video");
}

void tl_video_writer_close(tl_video_writer_t *v)
{
    (void)v;
}
