/*
 * Image files and in-memory encoding (travlearn/image.h), on the OpenCV
 * primitives of cv_opencv.cpp.
 *
 * Size limits are enforced BEFORE decoding: the file's header is parsed here
 * in plain code (PNG: the IHDR chunk; JPEG: the first SOFn marker), so an
 * oversized or hostile image is refused without OpenCV allocating its pixels.
 * Only PNG and JPEG are accepted for that reason: for other formats we could
 * not read the size without decoding. After decoding, the decoded size is
 * checked against the header too (a disagreement means a corrupt file).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cv_internal.h"
#include "travlearn/image.h"

/* Files larger than this are refused before reading: no PNG/JPEG within the
 * core's capacity comes anywhere near it, and it bounds what a hostile file
 * can make us allocate. */
#define TL_IMG_MAX_FILE_BYTES ((size_t)512 * 1024 * 1024)

typedef enum { TL_IMG_PNG, TL_IMG_JPEG } tl_img_kind_t;

/* What the header says, before any pixel is decoded. */
typedef struct {
    tl_img_kind_t kind;
    uint32_t width, height;
    uint32_t channels; /* as stored: 1 (gray), 2 (gray+alpha), 3, 4 */
    uint32_t bits;     /* per channel as stored */
} tl_img_header_t;

static uint32_t be32(const unsigned char *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

static uint32_t be16(const unsigned char *p)
{
    return ((uint32_t)p[0] << 8) | (uint32_t)p[1];
}

static const char *kind_name(tl_img_kind_t k)
{
    return k == TL_IMG_PNG ? "PNG" : "JPEG";
}

/* Parse the PNG signature and IHDR (the first chunk, by the PNG spec). */
static int parse_png_header(const unsigned char *buf, size_t n, tl_img_header_t *h, char *msg,
                            size_t msg_len, const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    const unsigned char *c, *d;
    if (n < 8 + 8 + 13 || memcmp(buf, sig, 8) != 0) {
        tl_msgf(msg, msg_len, "%s: truncated PNG header", path);
        return TL_ERR_CORRUPT;
    }
    c = buf + 8;
    if (be32(c) != 13 || memcmp(c + 4, "IHDR", 4) != 0) {
        tl_msgf(msg, msg_len, "%s: PNG does not start with an IHDR chunk", path);
        return TL_ERR_CORRUPT;
    }
    d = c + 8;
    h->kind = TL_IMG_PNG;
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
static int parse_jpeg_header(const unsigned char *buf, size_t n, tl_img_header_t *h, char *msg,
                             size_t msg_len, const char *path)
{
    size_t i = 2; /* after SOI */
    while (i + 4 <= n) {
        unsigned m;
        uint32_t seglen;
        if (buf[i] != 0xFF) {
            tl_msgf(msg, msg_len, "%s: JPEG marker expected at byte %lu", path, (unsigned long)i);
            return TL_ERR_CORRUPT;
        }
        m = buf[i + 1];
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
        seglen = be16(&buf[i + 2]);
        if (seglen < 2 || i + 2 + seglen > n) {
            tl_msgf(msg, msg_len, "%s: truncated JPEG segment at byte %lu", path, (unsigned long)i);
            return TL_ERR_CORRUPT;
        }
        if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
            const unsigned char *d = &buf[i + 4];
            if (seglen < 8) {
                tl_msgf(msg, msg_len, "%s: JPEG frame header too short", path);
                return TL_ERR_CORRUPT;
            }
            h->kind = TL_IMG_JPEG;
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

/* The header of the file in buf, and whether the layout asked for can be
 * read from it without inventing values and within the limits. */
static int check_header(const unsigned char *buf, size_t n, uint32_t want_channels,
                        uint32_t want_depth_bytes, uint32_t max_w, uint32_t max_h,
                        tl_img_header_t *h, char *msg, size_t msg_len, const char *path)
{
    int rc;
    if (n >= 8 && buf[0] == 0x89 && buf[1] == 'P' && buf[2] == 'N' && buf[3] == 'G') {
        rc = parse_png_header(buf, n, h, msg, msg_len, path);
    } else if (n >= 3 && buf[0] == 0xFF && buf[1] == 0xD8 && buf[2] == 0xFF) {
        rc = parse_jpeg_header(buf, n, h, msg, msg_len, path);
    } else {
        tl_msgf(msg, msg_len, "%s: not a PNG or JPEG file%s", path, n == 0 ? " (empty)" : "");
        return TL_ERR_FORMAT;
    }
    if (rc != TL_OK) {
        return rc;
    }
    if ((max_w != 0 && h->width > max_w) || (max_h != 0 && h->height > max_h)) {
        tl_msgf(msg, msg_len, "%s: image is %ux%u, larger than the limit %ux%u", path,
                (unsigned)h->width, (unsigned)h->height, (unsigned)max_w, (unsigned)max_h);
        return TL_ERR_IMAGE_CAPACITY;
    }
    /* Keep the sizes within what OpenCV's int-based Mat and our uint32
     * stride can hold even without a caller limit. */
    if (h->width > 65535u || h->height > 65535u) {
        tl_msgf(msg, msg_len, "%s: image is %ux%u, larger than 65535 pixels on a side", path,
                (unsigned)h->width, (unsigned)h->height);
        return TL_ERR_IMAGE_CAPACITY;
    }
    /* 16-bit single channel is for depth maps: the stored data must already
     * be exactly that, a silent gray conversion of colour or an 8-bit
     * rescale would invent depths. */
    if (want_channels == 1 && want_depth_bytes == 2) {
        if (h->kind != TL_IMG_PNG || h->channels != 1 || h->bits != 16) {
            tl_msgf(msg, msg_len,
                    "%s: expected a 16-bit single-channel PNG, file is a %u-bit %u-channel %s",
                    path, (unsigned)h->bits, (unsigned)h->channels, kind_name(h->kind));
            return TL_ERR_UNSUPPORTED;
        }
    } else if (want_depth_bytes == 2 && h->bits != 16) {
        tl_msgf(msg, msg_len, "%s: expected 16 bits per channel, file has %u", path,
                (unsigned)h->bits);
        return TL_ERR_UNSUPPORTED;
    }
    return TL_OK;
}

static int read_impl(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
                     uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len)
{
    tl_read_opts_t opt;
    tl_img_header_t h;
    char *data = NULL;
    size_t len = 0;
    int rc;
    if (!((want_channels == 1 || want_channels == 3) &&
          (want_depth_bytes == 1 || want_depth_bytes == 2))) {
        tl_msgf(msg, msg_len, "%s: cannot read as %u channel(s) of %u byte(s)", path,
                (unsigned)want_channels, (unsigned)want_depth_bytes);
        return TL_ERR_UNSUPPORTED;
    }
    opt.max_bytes = TL_IMG_MAX_FILE_BYTES;
    opt.allow_nul = 1;
    opt.what = "image";
    rc = tl_read_file(path, &opt, &data, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc == TL_ERR_INPUT ? TL_ERR_IMAGE_CAPACITY : rc;
    }
    rc = check_header((const unsigned char *)data, len, want_channels, want_depth_bytes, max_w,
                      max_h, &h, msg, msg_len, path);
    if (rc == TL_OK) {
        rc = tl_cv_decode((const uint8_t *)data, len, want_channels, want_depth_bytes, path, out,
                          msg, msg_len);
        if (rc == TL_ERR_CORRUPT && msg != NULL && msg_len > 0 && msg[0] == '\0') {
            tl_msgf(msg, msg_len, "%s: cannot decode the %s data (corrupt or truncated file)",
                    path, kind_name(h.kind));
        }
    }
    free(data);
    if (rc == TL_OK && (out->width != h.width || out->height != h.height)) {
        tl_msgf(msg, msg_len, "%s: decoded size %ux%u differs from the header's %ux%u", path,
                (unsigned)out->width, (unsigned)out->height, (unsigned)h.width,
                (unsigned)h.height);
        tl_img_free(out);
        return TL_ERR_CORRUPT;
    }
    return rc;
}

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
    memset(out, 0, sizeof *out);
    return read_impl(path, want_channels, want_depth_bytes, max_w, max_h, out, msg, msg_len);
}

int tl_img_encode(const tl_img_t *img, const char *format, int quality, uint8_t **buf,
                  size_t *len, char *msg, size_t msg_len)
{
    int png;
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
    png = strcmp(format, "png") == 0;
    if (!png && strcmp(format, "jpg") != 0) {
        tl_msgf(msg, msg_len, "cannot encode images as \"%s\" (png or jpg)", format);
        return TL_ERR_UNSUPPORTED;
    }
    return tl_cv_encode(img, png, quality, buf, len, msg, msg_len);
}

int tl_img_write_png(const char *path, const tl_img_t *img, char *msg, size_t msg_len)
{
    uint8_t *enc = NULL;
    size_t len = 0, wrote;
    char why[256];
    FILE *f;
    int rc, werr;
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (path == NULL || img == NULL) {
        tl_msgf(msg, msg_len, "tl_img_write_png: NULL %s", path == NULL ? "path" : "image");
        return TL_ERR_NULL;
    }
    why[0] = '\0';
    rc = tl_cv_encode(img, 1, 0, &enc, &len, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", path, why);
        return rc;
    }
    f = fopen(path, "wb");
    if (f == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot create: %s", path, strerror(errno));
        free(enc);
        return TL_ERR_IO;
    }
    wrote = fwrite(enc, 1, len, f);
    werr = errno;
    free(enc);
    if (wrote != len) {
        fclose(f);
        tl_msgf(msg, msg_len, "%s: write failed: %s", path, strerror(werr));
        return TL_ERR_IO;
    }
    if (fclose(f) != 0) {
        tl_msgf(msg, msg_len, "%s: close failed: %s", path, strerror(errno));
        return TL_ERR_IO;
    }
    return TL_OK;
}

void tl_img_free(tl_img_t *img)
{
    if (img == NULL) {
        return;
    }
    free(img->data);
    memset(img, 0, sizeof *img);
}
