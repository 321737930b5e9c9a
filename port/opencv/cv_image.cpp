/*
 * Image files and in-memory encoding, camera capture and video files, behind
 * the plain C functions of travlearn/image.h (the labelling window is
 * cv_gui.cpp). OpenCV 4 has no C API, so these two are the project's only
 * C++ files. Every exported function catches every exception
 * (cv::Exception, std::bad_alloc, anything else) and turns it into a
 * negative code plus a message: no exception ever crosses into C.
 *
 * Size limits are enforced BEFORE decoding: the file's header is parsed here
 * in plain code (PNG: the IHDR chunk; JPEG: the first SOFn marker), so an
 * oversized or hostile image is refused without OpenCV allocating its pixels.
 * Only PNG and JPEG are accepted for that reason: for other formats we could
 * not read the size without decoding. After decoding, the decoded size is
 * checked against the header too (a disagreement means a corrupt file).
 *
 * OpenCV's pixel order is BGR; the port layer's is RGB. The conversion is a
 * pure byte shuffle (cv::cvtColor with COLOR_BGR2RGB), so it is exact.
 */
#include "travlearn/image.h"
#include "cv_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/videoio.hpp>

#include <cerrno>
#include <cstddef>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>


namespace {

/* Files larger than this are refused before reading: no PNG/JPEG within the
 * core's capacity comes anywhere near it, and it bounds what a hostile file
 * can make us allocate. */
const size_t TL_IMG_MAX_FILE_BYTES = (size_t)512 * 1024 * 1024;

uint32_t be32(const unsigned char *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

uint32_t be16(const unsigned char *p)
{
    return ((uint32_t)p[0] << 8) | (uint32_t)p[1];
}

enum img_kind { KIND_PNG, KIND_JPEG };

/* What the header says, before any pixel is decoded. */
struct img_header {
    img_kind kind;
    uint32_t width, height;
    uint32_t channels;      /* as stored: 1 (gray), 2 (gray+alpha), 3, 4 */
    uint32_t bits;          /* per channel as stored */
};

/* Parse the PNG signature and IHDR (the first chunk, by the PNG spec). */
int parse_png_header(const std::vector<unsigned char> &buf, img_header *h, char *msg,
                     size_t msg_len, const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (buf.size() < 8 + 8 + 13 || std::memcmp(buf.data(), sig, 8) != 0) {
        tl_msgf(msg, msg_len, "%s: truncated PNG header", path);
        return TL_ERR_CORRUPT;
    }
    const unsigned char *c = buf.data() + 8;
    if (be32(c) != 13 || std::memcmp(c + 4, "IHDR", 4) != 0) {
        tl_msgf(msg, msg_len, "%s: PNG does not start with an IHDR chunk", path);
        return TL_ERR_CORRUPT;
    }
    const unsigned char *d = c + 8;
    h->kind = KIND_PNG;
    h->width = be32(d);
    h->height = be32(d + 4);
    h->bits = d[8];
    switch (d[9]) {
    case 0: h->channels = 1; break;
    case 2: h->channels = 3; break;
    case 3: h->channels = 3; h->bits = 8; break; /* palette expands to RGB8 */
    case 4: h->channels = 2; break;
    case 6: h->channels = 4; break;
    default:
        tl_msgf(msg, msg_len, "%s: PNG colour type %u is invalid", path, (unsigned)d[9]);
        return TL_ERR_CORRUPT;
    }
    if (h->width == 0 || h->height == 0) {
        tl_msgf(msg, msg_len, "%s: PNG header gives an empty image (%ux%u)", path,
                (unsigned)h->width, (unsigned)h->height);
        return TL_ERR_CORRUPT;
    }
    return TL_OK;
}

/* Walk JPEG markers to the first start-of-frame (SOF0..SOF15 except DHT,
 * JPG and DAC, which share the 0xC4/0xC8/0xCC codes). */
int parse_jpeg_header(const std::vector<unsigned char> &buf, img_header *h, char *msg,
                      size_t msg_len, const char *path)
{
    size_t i = 2; /* after SOI */
    const size_t n = buf.size();
    while (i + 4 <= n) {
        if (buf[i] != 0xFF) {
            tl_msgf(msg, msg_len, "%s: JPEG marker expected at byte %lu", path, (unsigned long)i);
            return TL_ERR_CORRUPT;
        }
        unsigned m = buf[i + 1];
        if (m == 0xFF) { /* fill byte */
            i++;
            continue;
        }
        if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) { /* no length */
            i += 2;
            continue;
        }
        if (m == 0xD9 || m == 0xDA) {
            tl_msgf(msg, msg_len, "%s: JPEG has no frame header before its scan data", path);
            return TL_ERR_CORRUPT;
        }
        uint32_t seglen = be16(&buf[i + 2]);
        if (seglen < 2 || i + 2 + seglen > n) {
            tl_msgf(msg, msg_len, "%s: truncated JPEG segment at byte %lu", path, (unsigned long)i);
            return TL_ERR_CORRUPT;
        }
        if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
            if (seglen < 8) {
                tl_msgf(msg, msg_len, "%s: JPEG frame header too short", path);
                return TL_ERR_CORRUPT;
            }
            const unsigned char *d = &buf[i + 4];
            h->kind = KIND_JPEG;
            h->bits = d[0];
            h->height = be16(d + 1);
            h->width = be16(d + 3);
            h->channels = d[5];
            if (h->height == 0) {
                /* Height given later by a DNL marker: legal but rare, and
                 * it would force a decode to learn the size. */
                tl_msgf(msg, msg_len, "%s: JPEG with the height in a DNL marker is not supported",
                        path);
                return TL_ERR_UNSUPPORTED;
            }
            if (h->width == 0 || h->channels == 0) {
                tl_msgf(msg, msg_len, "%s: JPEG frame header gives an empty image", path);
                return TL_ERR_CORRUPT;
            }
            return TL_OK;
        }
        i += 2 + seglen;
    }
    tl_msgf(msg, msg_len, "%s: truncated JPEG (no frame header)", path);
    return TL_ERR_CORRUPT;
}

/* The project's one whole-file reader, with binary content allowed; the
 * decoders take a vector, so the bytes are moved into one. */
int read_file(const char *path, std::vector<unsigned char> *buf, char *msg, size_t msg_len)
{
    tl_read_opts_t opt;
    char *data = NULL;
    size_t len = 0;
    opt.max_bytes = TL_IMG_MAX_FILE_BYTES;
    opt.allow_nul = 1;
    opt.what = "image";
    int rc = tl_read_file(path, &opt, &data, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc == TL_ERR_INPUT ? TL_ERR_IMAGE_CAPACITY : rc;
    }
    buf->assign(reinterpret_cast<unsigned char *>(data),
                reinterpret_cast<unsigned char *>(data) + len);
    std::free(data);
    return TL_OK;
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

int read_impl(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
              uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len)
{
    if (!((want_channels == 1 || want_channels == 3) &&
          (want_depth_bytes == 1 || want_depth_bytes == 2))) {
        tl_msgf(msg, msg_len, "%s: cannot read as %u channel(s) of %u byte(s)", path,
                (unsigned)want_channels, (unsigned)want_depth_bytes);
        return TL_ERR_UNSUPPORTED;
    }
    std::vector<unsigned char> buf;
    int rc = read_file(path, &buf, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }

    img_header h;
    if (buf.size() >= 8 && buf[0] == 0x89 && buf[1] == 'P' && buf[2] == 'N' && buf[3] == 'G') {
        rc = parse_png_header(buf, &h, msg, msg_len, path);
    } else if (buf.size() >= 3 && buf[0] == 0xFF && buf[1] == 0xD8 && buf[2] == 0xFF) {
        rc = parse_jpeg_header(buf, &h, msg, msg_len, path);
    } else {
        tl_msgf(msg, msg_len, "%s: not a PNG or JPEG file%s", path,
                buf.empty() ? " (empty)" : "");
        return TL_ERR_FORMAT;
    }
    if (rc != TL_OK) {
        return rc;
    }
    if ((max_w != 0 && h.width > max_w) || (max_h != 0 && h.height > max_h)) {
        tl_msgf(msg, msg_len, "%s: image is %ux%u, larger than the limit %ux%u", path,
                (unsigned)h.width, (unsigned)h.height, (unsigned)max_w, (unsigned)max_h);
        return TL_ERR_IMAGE_CAPACITY;
    }
    /* Keep the sizes within what OpenCV's int-based Mat and our uint32
     * stride can hold even without a caller limit. */
    if (h.width > 65535u || h.height > 65535u) {
        tl_msgf(msg, msg_len, "%s: image is %ux%u, larger than 65535 pixels on a side", path,
                (unsigned)h.width, (unsigned)h.height);
        return TL_ERR_IMAGE_CAPACITY;
    }

    /* 16-bit single channel is for depth maps: the stored data must already
     * be exactly that, a silent gray conversion of colour or an 8-bit
     * rescale would invent depths. */
    int flags;
    if (want_channels == 1 && want_depth_bytes == 2) {
        if (h.kind != KIND_PNG || h.channels != 1 || h.bits != 16) {
            tl_msgf(msg, msg_len,
                    "%s: expected a 16-bit single-channel PNG, file is a %u-bit %u-channel %s",
                    path, (unsigned)h.bits, (unsigned)h.channels,
                    h.kind == KIND_PNG ? "PNG" : "JPEG");
            return TL_ERR_UNSUPPORTED;
        }
        flags = cv::IMREAD_UNCHANGED;
    } else if (want_depth_bytes == 2) {
        if (h.bits != 16) {
            tl_msgf(msg, msg_len, "%s: expected 16 bits per channel, file has %u", path,
                    (unsigned)h.bits);
            return TL_ERR_UNSUPPORTED;
        }
        flags = cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH | cv::IMREAD_IGNORE_ORIENTATION;
    } else if (want_channels == 3) {
        /* EXIF orientation is ignored so pixels stay registered with the
         * depth image and with pixel coordinates recorded elsewhere. */
        flags = cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION;
    } else {
        flags = cv::IMREAD_GRAYSCALE | cv::IMREAD_IGNORE_ORIENTATION;
    }

    cv::Mat m = cv::imdecode(buf, flags);
    if (m.empty()) {
        tl_msgf(msg, msg_len, "%s: cannot decode the %s data (corrupt or truncated file)", path,
                h.kind == KIND_PNG ? "PNG" : "JPEG");
        return TL_ERR_CORRUPT;
    }
    const int want_cv_depth = want_depth_bytes == 2 ? CV_16U : CV_8U;
    if (m.depth() != want_cv_depth || (uint32_t)m.channels() != want_channels) {
        tl_msgf(msg, msg_len, "%s: decoded as %d channel(s) %s, wanted %u channel(s) %s", path,
                m.channels(), cv_depth_name(m.depth()), (unsigned)want_channels,
                want_depth_bytes == 2 ? "16-bit" : "8-bit");
        return TL_ERR_UNSUPPORTED;
    }
    if ((uint32_t)m.cols != h.width || (uint32_t)m.rows != h.height) {
        tl_msgf(msg, msg_len, "%s: decoded size %dx%d differs from the header's %ux%u", path,
                m.cols, m.rows, (unsigned)h.width, (unsigned)h.height);
        return TL_ERR_CORRUPT;
    }
    if (want_channels == 3) {
        cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
    }

    const uint32_t w = (uint32_t)m.cols;
    const uint32_t ht = (uint32_t)m.rows;
    const size_t row = (size_t)w * want_channels * want_depth_bytes;
    uint8_t *data = static_cast<uint8_t *>(std::malloc(row * ht));
    if (data == NULL) {
        tl_msgf(msg, msg_len, "%s: out of memory for %ux%u pixels", path, (unsigned)w,
                (unsigned)ht);
        return TL_ERR_NOMEM;
    }
    for (uint32_t y = 0; y < ht; y++) {
        std::memcpy(data + (size_t)y * row, m.ptr((int)y), row);
    }
    out->width = w;
    out->height = ht;
    out->channels = want_channels;
    out->depth_bytes = want_depth_bytes;
    out->stride = (uint32_t)row;
    out->data = data;
    return TL_OK;
}

int encode_impl(const tl_img_t *img, const char *format, int quality,
                std::vector<unsigned char> *enc, char *msg, size_t msg_len)
{
    const bool png = std::strcmp(format, "png") == 0;
    if (!png && std::strcmp(format, "jpg") != 0) {
        tl_msgf(msg, msg_len, "cannot encode images as \"%s\" (png or jpg)", format);
        return TL_ERR_UNSUPPORTED;
    }
    cv::Mat m;
    int rc = tl_cv::img_to_mat(img, &m, msg, msg_len);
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
    /* Fixed parameters, so the same pixels give the same bytes with the
     * same codec library. */
    std::vector<int> params;
    if (png) {
        params.push_back(cv::IMWRITE_PNG_COMPRESSION);
        params.push_back(6);
    } else {
        params.push_back(cv::IMWRITE_JPEG_QUALITY);
        params.push_back(quality < 1 ? 1 : (quality > 100 ? 100 : quality));
    }
    if (!cv::imencode(png ? ".png" : ".jpg", *src, *enc, params) || enc->empty()) {
        tl_msgf(msg, msg_len, "%s encoding failed", png ? "PNG" : "JPEG");
        return TL_ERR_IO;
    }
    return TL_OK;
}

int write_png_impl(const char *path, const tl_img_t *img, char *msg, size_t msg_len)
{
    std::vector<unsigned char> enc;
    char why[256];
    int rc = encode_impl(img, "png", 0, &enc, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", path, why);
        return rc;
    }
    FILE *f = std::fopen(path, "wb");
    if (f == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot create: %s", path, std::strerror(errno));
        return TL_ERR_IO;
    }
    size_t wrote = std::fwrite(enc.data(), 1, enc.size(), f);
    int werr = errno;
    if (wrote != enc.size()) {
        std::fclose(f);
        tl_msgf(msg, msg_len, "%s: write failed: %s", path, std::strerror(werr));
        return TL_ERR_IO;
    }
    if (std::fclose(f) != 0) {
        tl_msgf(msg, msg_len, "%s: close failed: %s", path, std::strerror(errno));
        return TL_ERR_IO;
    }
    return TL_OK;
}

} /* namespace */

namespace tl_cv {

/* A cv::Mat header over a tl_img_t (no copy). */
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

} /* namespace tl_cv */

extern "C" {

int tl_img_read(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
                uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (path == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "tl_img_read: NULL %s", path == NULL ? "path" : "output");
        return TL_ERR_NULL;
    }
    std::memset(out, 0, sizeof *out);
    try {
        return read_impl(path, want_channels, want_depth_bytes, max_w, max_h, out, msg, msg_len);
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "%s: OpenCV error: %s", path, e.what());
        return TL_ERR_CORRUPT;
    } catch (const std::bad_alloc &) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "%s: %s", path, e.what());
        return TL_ERR_IO;
    } catch (...) {
        tl_msgf(msg, msg_len, "%s: unknown error while reading", path);
        return TL_ERR_IO;
    }
}

int tl_img_write_png(const char *path, const tl_img_t *img, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (path == NULL || img == NULL) {
        tl_msgf(msg, msg_len, "tl_img_write_png: NULL %s", path == NULL ? "path" : "image");
        return TL_ERR_NULL;
    }
    try {
        return write_png_impl(path, img, msg, msg_len);
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "%s: OpenCV error: %s", path, e.what());
        return TL_ERR_IO;
    } catch (const std::bad_alloc &) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    } catch (const std::exception &e) {
        tl_msgf(msg, msg_len, "%s: %s", path, e.what());
        return TL_ERR_IO;
    } catch (...) {
        tl_msgf(msg, msg_len, "%s: unknown error while writing", path);
        return TL_ERR_IO;
    }
}

int tl_img_encode(const tl_img_t *img, const char *format, int quality, uint8_t **buf,
                  size_t *len, char *msg, size_t msg_len)
{
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (buf == NULL || len == NULL) {
        tl_msgf(msg, msg_len, "tl_img_encode: NULL output");
        return TL_ERR_NULL;
    }
    *buf = NULL;
    *len = 0;
    if (img == NULL || format == NULL) {
        tl_msgf(msg, msg_len, "tl_img_encode: NULL %s", img == NULL ? "image" : "format");
        return TL_ERR_NULL;
    }
    try {
        std::vector<unsigned char> enc;
        int rc = encode_impl(img, format, quality, &enc, msg, msg_len);
        if (rc != TL_OK) {
            return rc;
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
    } catch (const cv::Exception &e) {
        tl_msgf(msg, msg_len, "OpenCV error: %s", e.what());
        return TL_ERR_IO;
    } catch (const std::bad_alloc &) {
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    } catch (...) {
        tl_msgf(msg, msg_len, "unknown error while encoding");
        return TL_ERR_IO;
    }
}

void tl_img_free(tl_img_t *img)
{
    if (img == NULL) {
        return;
    }
    std::free(img->data);
    std::memset(img, 0, sizeof *img);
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
        int rc = tl_cv::img_to_mat(rgb, &m, msg, msg_len);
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
