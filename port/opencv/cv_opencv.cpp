/*
 * Every OpenCV call of the project, behind plain C functions: the
 * primitives of cv_internal.h (decoding, encoding, drawing, the highgui
 * window) that the C files beside this one build image.h on, and the camera
 * capture and video files of image.h, which are OpenCV objects through and
 * through. OpenCV 4 has no C API (its C headers need C++11, the imgcodecs C
 * API is gone), so this is the project's one C++ file. Every function
 * catches every exception (cv::Exception, std::bad_alloc, anything else)
 * and turns it into a negative code plus a message: none crosses into C.
 *
 * OpenCV's pixel order is BGR; ours is RGB. The conversion is a pure byte
 * shuffle (cv::cvtColor with COLOR_BGR2RGB), so it is exact. Drawing works
 * on RGB Mats directly, so its colours are given as (R, G, B) scalars.
 */
#include "travlearn/image.h"
#include "cv_internal.h"

#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

namespace {

/* A cv::Mat header over a tl_img_t (no copy): 1 or 3 channels of 8 or 16
 * bits, the stride at least a row. TL_OK or a negative code with msg
 * (which may be NULL). */
int img_to_mat(const tl_img_t *img, cv::Mat *m, char *msg, size_t msg_len)
{
    if (img->data == NULL) {
        tl_msgf(msg, msg_len, "image has no pixel data");
        return TL_ERR_NULL;
    }
    if (!(img->channels == 1 || img->channels == 3) ||
        !(img->depth_bytes == 1 || img->depth_bytes == 2)) {
        tl_msgf(msg, msg_len, "unsupported image layout: %u channel(s) of %u byte(s)",
                (unsigned)img->channels, (unsigned)img->depth_bytes);
        return TL_ERR_UNSUPPORTED;
    }
    if (img->width == 0 || img->height == 0 || img->width > 65535u || img->height > 65535u) {
        tl_msgf(msg, msg_len, "invalid image size %ux%u", (unsigned)img->width,
                (unsigned)img->height);
        return TL_ERR_INPUT;
    }
    const uint64_t row = (uint64_t)img->width * img->channels * img->depth_bytes;
    if ((uint64_t)img->stride < row) {
        tl_msgf(msg, msg_len, "stride %u is smaller than a row (%lu bytes)",
                (unsigned)img->stride, (unsigned long)row);
        return TL_ERR_STRIDE;
    }
    const int type = CV_MAKETYPE(img->depth_bytes == 2 ? CV_16U : CV_8U, (int)img->channels);
    *m = cv::Mat((int)img->height, (int)img->width, type, (void *)img->data, (size_t)img->stride);
    return TL_OK;
}

cv::Scalar rgb_scalar(uint32_t rgb)
{
    return cv::Scalar((double)((rgb >> 16) & 0xFFu), (double)((rgb >> 8) & 0xFFu),
                      (double)(rgb & 0xFFu));
}

const char *cv_depth_name(int depth)
{
    switch (depth) {
    case CV_8U: return "8-bit";
    case CV_8S: return "8-bit signed";
    case CV_16U: return "16-bit";
    case CV_16S: return "16-bit signed";
    case CV_32S: return "32-bit integer";
    case CV_32F: return "32-bit float";
    case CV_64F: return "64-bit float";
    default: return "unknown-depth";
    }
}

/* The exception a primitive caught, as a code and a message after `what`
 * (which may be empty; msg may be NULL: the code alone). Called from within
 * a catch block only. */
int caught(const char *what, int code, char *msg, size_t msg_len)
{
    const char *sep = what[0] != '\0' ? ": " : "";
    try {
        throw;
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "%s%sOpenCV error: %s", what, sep, e.what());
        return code;
    } catch (const std::bad_alloc &) {
        tl_msgf(msg, msg_len, "%s%sout of memory", what, sep);
        return TL_ERR_NOMEM;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "%s%s%s", what, sep, e.what());
        return code;
    } catch (...) {
        tl_msgf(msg, msg_len, "%s%sunknown OpenCV error", what, sep);
        return code;
    }
}

int decode_impl(const uint8_t *buf, size_t len, uint32_t want_channels, uint32_t want_depth_bytes,
                const char *what, tl_img_t *out, char *msg, size_t msg_len)
{
    int flags;
    if (want_channels == 1 && want_depth_bytes == 2) {
        flags = cv::IMREAD_UNCHANGED;
    } else if (want_depth_bytes == 2) {
        flags = cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH | cv::IMREAD_IGNORE_ORIENTATION;
    } else if (want_channels == 3) {
        flags = cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION;
    } else {
        flags = cv::IMREAD_GRAYSCALE | cv::IMREAD_IGNORE_ORIENTATION;
    }
    /* imdecode takes a Mat over the bytes (no copy) */
    cv::Mat in(1, (int)len, CV_8U, const_cast<uint8_t *>(buf));
    cv::Mat m = cv::imdecode(in, flags);
    if (m.empty()) {
        return TL_ERR_CORRUPT;
    }
    const int want_cv_depth = want_depth_bytes == 2 ? CV_16U : CV_8U;
    if (m.depth() != want_cv_depth || (uint32_t)m.channels() != want_channels) {
        tl_msgf(msg, msg_len, "%s: decoded as %d channel(s) %s, wanted %u channel(s) %s", what,
                m.channels(), cv_depth_name(m.depth()), (unsigned)want_channels,
                want_depth_bytes == 2 ? "16-bit" : "8-bit");
        return TL_ERR_UNSUPPORTED;
    }
    if (want_channels == 3) {
        cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
    }
    const uint32_t w = (uint32_t)m.cols, h = (uint32_t)m.rows;
    const size_t row = (size_t)w * want_channels * want_depth_bytes;
    uint8_t *data = static_cast<uint8_t *>(std::malloc(row * h));
    if (data == NULL) {
        tl_msgf(msg, msg_len, "%s: out of memory for %ux%u pixels", what, (unsigned)w,
                (unsigned)h);
        return TL_ERR_NOMEM;
    }
    for (uint32_t y = 0; y < h; y++) {
        std::memcpy(data + (size_t)y * row, m.ptr((int)y), row);
    }
    out->width = w;
    out->height = h;
    out->channels = want_channels;
    out->depth_bytes = want_depth_bytes;
    out->stride = (uint32_t)row;
    out->data = data;
    return TL_OK;
}

int encode_impl(const tl_img_t *img, int png, int quality, uint8_t **buf, size_t *len,
                char *msg, size_t msg_len)
{
    cv::Mat m;
    int rc = img_to_mat(img, &m, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    if (!png && img->depth_bytes != 1) {
        tl_msgf(msg, msg_len, "JPEG holds 8 bits per channel, not %u",
                (unsigned)(8 * img->depth_bytes));
        return TL_ERR_UNSUPPORTED;
    }
    cv::Mat bgr;
    const cv::Mat *src = &m;
    if (img->channels == 3) {
        cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
        src = &bgr;
    }
    std::vector<int> params;
    if (png) {
        params.push_back(cv::IMWRITE_PNG_COMPRESSION);
        params.push_back(6);
    } else {
        params.push_back(cv::IMWRITE_JPEG_QUALITY);
        params.push_back(quality < 1 ? 1 : (quality > 100 ? 100 : quality));
    }
    std::vector<unsigned char> enc;
    if (!cv::imencode(png ? ".png" : ".jpg", *src, enc, params) || enc.empty()) {
        tl_msgf(msg, msg_len, "%s encoding failed", png ? "PNG" : "JPEG");
        return TL_ERR_IO;
    }
    uint8_t *b = static_cast<uint8_t *>(std::malloc(enc.size()));
    if (b == NULL) {
        tl_msgf(msg, msg_len, "out of memory for %lu encoded bytes", (unsigned long)enc.size());
        return TL_ERR_NOMEM;
    }
    std::memcpy(b, enc.data(), enc.size());
    *buf = b;
    *len = enc.size();
    return TL_OK;
}

} /* namespace */

extern "C" {

/* ---- primitives (cv_internal.h) --------------------------------------- */

int tl_cv_decode(const uint8_t *buf, size_t len, uint32_t want_channels,
                 uint32_t want_depth_bytes, const char *what, tl_img_t *out, char *msg,
                 size_t msg_len)
{
    try {
        return decode_impl(buf, len, want_channels, want_depth_bytes, what, out, msg, msg_len);
    } catch (...) {
        return caught(what, TL_ERR_CORRUPT, msg, msg_len);
    }
}

int tl_cv_encode(const tl_img_t *img, int png, int quality, uint8_t **buf, size_t *len,
                 char *msg, size_t msg_len)
{
    try {
        return encode_impl(img, png, quality, buf, len, msg, msg_len);
    } catch (...) {
        return caught("", TL_ERR_IO, msg, msg_len);
    }
}

int tl_cv_resize_area(const tl_img_t *src, tl_img_t *dst)
{
    try {
        cv::Mat s, d;
        if (img_to_mat(src, &s, NULL, 0) != TL_OK || img_to_mat(dst, &d, NULL, 0) != TL_OK) {
            return TL_ERR_INPUT;
        }
        /* d is a header over the caller's pixels: resize writes them in
         * place as long as the size and type already match */
        cv::resize(s, d, d.size(), 0, 0, cv::INTER_AREA);
        return d.data == dst->data ? TL_OK : TL_ERR_INPUT;
    } catch (...) {
        return caught("", TL_ERR_UNSUPPORTED, NULL, 0);
    }
}

int tl_cv_circle(tl_img_t *img, int cx, int cy, int radius, uint32_t rgb, int thickness)
{
    try {
        cv::Mat m;
        if (img_to_mat(img, &m, NULL, 0) != TL_OK) {
            return TL_ERR_INPUT;
        }
        cv::circle(m, cv::Point(cx, cy), radius, rgb_scalar(rgb), thickness, cv::LINE_8);
        return TL_OK;
    } catch (...) {
        return caught("", TL_ERR_UNSUPPORTED, NULL, 0);
    }
}

int tl_cv_text(tl_img_t *img, const char *line, int x, int y, uint32_t rgb)
{
    try {
        cv::Mat m;
        if (img_to_mat(img, &m, NULL, 0) != TL_OK) {
            return TL_ERR_INPUT;
        }
        cv::putText(m, line, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, rgb_scalar(rgb), 1,
                    cv::LINE_8);
        return TL_OK;
    } catch (...) {
        return caught("", TL_ERR_UNSUPPORTED, NULL, 0);
    }
}

int tl_cv_window_open(const char *title, char *msg, size_t msg_len)
{
    try {
        cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
        return TL_OK;
    } catch (...) {
        return caught("cannot open a window", TL_ERR_UNSUPPORTED, msg, msg_len);
    }
}

int tl_cv_window_show(const char *title, const tl_img_t *rgb)
{
    try {
        cv::Mat m, bgr;
        if (img_to_mat(rgb, &m, NULL, 0) != TL_OK) {
            return TL_ERR_INPUT;
        }
        cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
        cv::imshow(title, bgr);
        return TL_OK;
    } catch (...) {
        return caught("", TL_ERR_UNSUPPORTED, NULL, 0);
    }
}

int tl_cv_window_key(int ms)
{
    try {
        /* waitKeyEx keeps the whole code: with waitKey's low byte, X keysyms
         * such as Page Up (0xff55) would read as letters ('U': a label) */
        return cv::waitKeyEx(ms);
    } catch (...) {
        return -1;
    }
}

int tl_cv_window_visible(const char *title)
{
    try {
        /* a window closed by the user is gone from highgui's list (the
         * property is then negative) or, with some backends, hidden */
        return cv::getWindowProperty(title, cv::WND_PROP_AUTOSIZE) >= 0 &&
               cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) > 0;
    } catch (...) {
        return 0;
    }
}

void tl_cv_window_destroy(const char *title)
{
    try {
        cv::destroyWindow(title);
        cv::waitKey(1); /* let the backend process the close */
    } catch (...) {
        /* nothing to report: the window is gone or never was */
    }
}

} /* extern "C" */

/* ---- capture and video files ------------------------------------------ */

struct tl_capture {
    cv::VideoCapture cap;
    tl_capture_opts_t o;
    std::string source;
    cv::Mat raw, conv, out;
    tl_img_t img;
};

struct tl_video_writer {
    cv::VideoWriter vw;
    uint32_t width, height;
    cv::Mat bgr;
};

namespace {

/* A frame from the backend to the caller's layout: colour to RGB8 (grey
 * and BGRA too), 16-bit depth kept as it is, then resized. */
int capture_convert(tl_capture_t *c, char *msg, size_t msg_len)
{
    const cv::Mat &m = c->raw;
    if (c->o.channels == 3) {
        if (m.depth() != CV_8U) {
            tl_msgf(msg, msg_len, "%s: frames are not 8-bit colour", c->source.c_str());
            return TL_ERR_FORMAT;
        }
        int code = m.channels() == 1 ? cv::COLOR_GRAY2RGB
                   : m.channels() == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB;
        cv::cvtColor(m, c->conv, code);
    } else {
        if (m.depth() != CV_16U || m.channels() != 1) {
            tl_msgf(msg, msg_len, "%s: depth frames must be 16-bit single channel",
                    c->source.c_str());
            return TL_ERR_FORMAT;
        }
        c->conv = m;
    }
    const cv::Mat *src = &c->conv;
    if (c->o.width && c->o.height &&
        ((uint32_t)src->cols != c->o.width || (uint32_t)src->rows != c->o.height)) {
        /* Area averaging for colour; nearest for depth, which must never mix
         * the two sides of a depth edge. */
        cv::resize(*src, c->out, cv::Size((int)c->o.width, (int)c->o.height), 0, 0,
                   c->o.channels == 3 ? cv::INTER_AREA : cv::INTER_NEAREST);
        src = &c->out;
    } else if (!src->isContinuous()) {
        c->out = src->clone();
        src = &c->out;
    }
    c->img.width = (uint32_t)src->cols;
    c->img.height = (uint32_t)src->rows;
    c->img.channels = c->o.channels;
    c->img.depth_bytes = c->o.depth_bytes;
    c->img.stride = (uint32_t)src->step[0];
    c->img.data = const_cast<uint8_t *>(src->ptr<uint8_t>(0));
    return TL_OK;
}

int capture_open_impl(tl_capture_t *c, char *msg, size_t msg_len)
{
    bool ok = false;
    const char *src = c->source.c_str();
    const char *what = "device";
    switch (c->o.kind) {
    case TL_CAPTURE_DEVICE: {
        char *end = NULL;
        long idx = std::strtol(src, &end, 10);
        if (end != src && *end == '\0')
            ok = c->cap.open((int)idx, cv::CAP_V4L2);
        else
            ok = c->cap.open(c->source, cv::CAP_V4L2);
        if (ok && c->o.fps > 0)
            c->cap.set(cv::CAP_PROP_FPS, c->o.fps);
        break;
    }
    case TL_CAPTURE_FILE:
        what = "video file";
        ok = c->cap.open(c->source, cv::CAP_ANY);
        break;
    case TL_CAPTURE_GSTREAMER:
        what = "GStreamer pipeline";
        ok = c->cap.open(c->source, cv::CAP_GSTREAMER);
        break;
    case TL_CAPTURE_SEQUENCE:
        what = "image sequence";
        ok = c->cap.open(c->source, cv::CAP_IMAGES);
        break;
    }
    if (!ok || !c->cap.isOpened()) {
        tl_msgf(msg, msg_len, "%s: cannot open this %s (OpenCV %s)", src, what,
                c->o.kind == TL_CAPTURE_GSTREAMER ? "needs its GStreamer backend"
                                                  : "found no backend that reads it");
        return TL_ERR_IO;
    }
    if (c->o.channels == 1)
        c->cap.set(cv::CAP_PROP_CONVERT_RGB, 0);   /* keep 16-bit depth as it is */
    return TL_OK;
}

} /* namespace */

extern "C" {

int tl_capture_open(tl_capture_t **out, const tl_capture_opts_t *o, char *msg, size_t msg_len)
{
    if (out == NULL || o == NULL || o->source == NULL)
        return TL_ERR_NULL;
    *out = NULL;
    if (!((o->channels == 3 && o->depth_bytes == 1) || (o->channels == 1 && o->depth_bytes == 2))) {
        tl_msgf(msg, msg_len, "%s: capture as RGB8 or 16-bit depth only", o->source);
        return TL_ERR_UNSUPPORTED;
    }
    tl_capture_t *c = NULL;
    try {
        c = new tl_capture_t();
        c->o = *o;
        c->source = o->source;
        c->o.source = c->source.c_str();
        int rc = capture_open_impl(c, msg, msg_len);
        if (rc != TL_OK) {
            delete c;
            return rc;
        }
        *out = c;
        return TL_OK;
    } catch (const std::exception &e) {
        delete c;
        tl_msgf(msg, msg_len, "%s: cannot open: %s", o->source, e.what());
        return TL_ERR_IO;
    } catch (...) {
        delete c;
        tl_msgf(msg, msg_len, "%s: cannot open: unknown error", o->source);
        return TL_ERR_IO;
    }
}

int tl_capture_read(tl_capture_t *c, tl_img_t *img, double *pos_ms, char *msg, size_t msg_len)
{
    if (c == NULL || img == NULL)
        return TL_ERR_NULL;
    try {
        if (!c->cap.read(c->raw) || c->raw.empty()) {
            if (c->o.kind == TL_CAPTURE_FILE || c->o.kind == TL_CAPTURE_SEQUENCE)
                return 0;
            tl_msgf(msg, msg_len, "%s: no frame from the camera (unplugged or stopped)",
                    c->source.c_str());
            return TL_ERR_IO;
        }
        if (pos_ms != NULL) {
            double p = c->cap.get(cv::CAP_PROP_POS_MSEC);
            *pos_ms = p >= 0 ? p : -1.0;
        }
        int rc = capture_convert(c, msg, msg_len);
        if (rc != TL_OK)
            return rc;
        *img = c->img;
        return 1;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "%s: capture failed: %s", c->source.c_str(), e.what());
        return TL_ERR_IO;
    } catch (...) {
        tl_msgf(msg, msg_len, "%s: capture failed", c->source.c_str());
        return TL_ERR_IO;
    }
}

double tl_capture_fps(const tl_capture_t *c)
{
    try {
        double f = c != NULL ? c->cap.get(cv::CAP_PROP_FPS) : 0.0;
        return f > 0 && f < 1000 ? f : 0.0;
    } catch (...) {
        return 0.0;
    }
}

void tl_capture_close(tl_capture_t *c)
{
    try {
        delete c;
    } catch (...) {
    }
}

int tl_video_writer_open(tl_video_writer_t **out, const char *path, const char *fourcc, double fps,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    if (out == NULL || path == NULL || fourcc == NULL || std::strlen(fourcc) != 4)
        return TL_ERR_NULL;
    *out = NULL;
    tl_video_writer_t *v = NULL;
    try {
        v = new tl_video_writer_t();
        v->width = width;
        v->height = height;
        int cc = cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
        if (!v->vw.open(path, cc, fps, cv::Size((int)width, (int)height), true)) {
            delete v;
            tl_msgf(msg, msg_len, "%s: cannot write a %s video", path, fourcc);
            return TL_ERR_IO;
        }
        *out = v;
        return TL_OK;
    } catch (const std::exception &e) {
        delete v;
        tl_msgf(msg, msg_len, "%s: %s", path, e.what());
        return TL_ERR_IO;
    }
}

int tl_video_writer_write(tl_video_writer_t *v, const tl_img_t *rgb, char *msg, size_t msg_len)
{
    if (v == NULL || rgb == NULL)
        return TL_ERR_NULL;
    if (rgb->channels != 3 || rgb->depth_bytes != 1 || rgb->width != v->width ||
        rgb->height != v->height) {
        tl_msgf(msg, msg_len, "video frames must be RGB8 of %ux%u", (unsigned)v->width,
                (unsigned)v->height);
        return TL_ERR_IMAGE_SIZE;
    }
    try {
        cv::Mat m;
        int rc = img_to_mat(rgb, &m, msg, msg_len);
        if (rc != TL_OK)
            return rc;
        cv::cvtColor(m, v->bgr, cv::COLOR_RGB2BGR);
        v->vw.write(v->bgr);
        return TL_OK;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "writing a video frame: %s", e.what());
        return TL_ERR_IO;
    }
}

void tl_video_writer_close(tl_video_writer_t *v)
{
    try {
        delete v;
    } catch (...) {
    }
}

} /* extern "C" */
