/*
 * Resizing frames to a smaller size (frames larger than the build's
 * capacity, or a size the user asks for): colour by area averaging, depth
 * by the nearest valid return within each output pixel, intrinsics scaled
 * exactly, and one pixel mapping shared by depth and ground-truth labels.
 *
 * Everything here is integer arithmetic (colour, depth, the pixel mapping)
 * or + - * / on doubles (intrinsics), so the bits are the same on every
 * machine and compiler; OpenCV's resize is not used for that reason (its
 * SIMD paths round differently across builds).
 *
 * The geometry. A pixel is a unit square; the source is W x H, the output
 * w x h (w <= W, h <= H). Output column x covers source columns
 * [x W / w, (x + 1) W / w). Scaled by w, output column x is [x W, (x + 1) W)
 * and source column i is [i w, (i + 1) w): their overlaps are integers, so
 * area averaging is exact integer arithmetic (weights sum to W per axis).
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

int tl_resize_parse(const char *spec, uint32_t *w, uint32_t *h, char *msg, size_t msg_len)
{
    char *end = NULL;
    unsigned long a, b;
    if (spec == NULL || spec[0] < '0' || spec[0] > '9') {
        tl_msgf(msg, msg_len, "--resize expects WIDTHxHEIGHT, e.g. 1152x720 (got \"%s\")",
                spec != NULL ? spec : "");
        return TL_ERR_INPUT;
    }
    a = strtoul(spec, &end, 10);
    if (end == NULL || (*end != 'x' && *end != 'X') || end[1] < '0' || end[1] > '9') {
        tl_msgf(msg, msg_len, "--resize expects WIDTHxHEIGHT, e.g. 1152x720 (got \"%s\")", spec);
        return TL_ERR_INPUT;
    }
    b = strtoul(end + 1, &end, 10);
    if (*end != '\0' || a < 16 || b < 16 || a > 65535 || b > 65535) {
        tl_msgf(msg, msg_len, "--resize %s: expected WIDTHxHEIGHT, each 16..65535", spec);
        return TL_ERR_INPUT;
    }
    *w = (uint32_t)a;
    *h = (uint32_t)b;
    return TL_OK;
}

int tl_resize_plan(uint32_t src_w, uint32_t src_h, uint32_t want_w, uint32_t want_h,
                   tl_resize_t *r, char *msg, size_t msg_len)
{
    memset(r, 0, sizeof *r);
    r->src_w = src_w;
    r->src_h = src_h;
    if (want_w == 0 || want_h == 0) {
        /* The largest size within the capacity with the same aspect ratio:
         * the limiting side is exact, the other rounded down. */
        want_w = src_w;
        want_h = src_h;
        if (src_w > TL_MAX_IMAGE_W || src_h > TL_MAX_IMAGE_H) {
            if ((uint64_t)TL_MAX_IMAGE_W * src_h <= (uint64_t)TL_MAX_IMAGE_H * src_w) {
                want_w = TL_MAX_IMAGE_W;
                want_h = (uint32_t)((uint64_t)src_h * TL_MAX_IMAGE_W / src_w);
            } else {
                want_h = TL_MAX_IMAGE_H;
                want_w = (uint32_t)((uint64_t)src_w * TL_MAX_IMAGE_H / src_h);
            }
        }
    }
    if (want_w > src_w || want_h > src_h) {
        tl_msgf(msg, msg_len, "--resize %ux%u is larger than the frames (%ux%u): frames are "
                "only made smaller", (unsigned)want_w, (unsigned)want_h, (unsigned)src_w,
                (unsigned)src_h);
        return TL_ERR_INPUT;
    }
    if (want_w < 16 || want_h < 16) {
        tl_msgf(msg, msg_len, "resizing %ux%u to %ux%u leaves less than 16x16",
                (unsigned)src_w, (unsigned)src_h, (unsigned)want_w, (unsigned)want_h);
        return TL_ERR_INPUT;
    }
    if (want_w > TL_MAX_IMAGE_W || want_h > TL_MAX_IMAGE_H) {
        tl_msgf(msg, msg_len, "--resize %ux%u is larger than this build's capacity %ux%u "
                "(TL_MAX_IMAGE_W x TL_MAX_IMAGE_H)", (unsigned)want_w, (unsigned)want_h,
                (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    r->dst_w = want_w;
    r->dst_h = want_h;
    return TL_OK;
}

int tl_resize_active(const tl_resize_t *r)
{
    return r != NULL && r->dst_w != 0 && (r->dst_w != r->src_w || r->dst_h != r->src_h);
}

void tl_resize_camera_info(const tl_resize_t *r, tl_camera_info_t *ci)
{
    /* In the core's convention (pixel u spans [u, u + 1)) a resize scales
     * every coordinate: c' = c w / W. ROS puts pixel centres at whole
     * numbers, so its c is the core's minus 0.5, and c' = (c + 0.5) w / W -
     * 0.5 (not c w / W: that moves every ray by a quarter of a pixel at
     * half size). Focal lengths scale by the same factor. */
    if (!tl_resize_active(r)) {
        return;
    }
    ci->fx = ci->fx * (double)r->dst_w / (double)r->src_w;
    ci->fy = ci->fy * (double)r->dst_h / (double)r->src_h;
    ci->cx = (ci->cx + 0.5) * (double)r->dst_w / (double)r->src_w - 0.5;
    ci->cy = (ci->cy + 0.5) * (double)r->dst_h / (double)r->src_h - 0.5;
    ci->skew = ci->skew * (double)r->dst_w / (double)r->src_w; /* K[0][1] scales with x */
    ci->width = r->dst_w;
    ci->height = r->dst_h;
}

/* A resize tl_resize_plan could have made: none, or from frames that are
 * not empty to a size that is not zero and not larger on either axis.
 * Anything else would divide by zero (an empty source: the weights sum to
 * src_w * src_h) or write past dst (a zero height). */
static int resize_valid(const tl_resize_t *r)
{
    return !tl_resize_active(r) || (r->dst_h != 0 && r->dst_w <= r->src_w && r->dst_h <= r->src_h);
}

static int resize_refused(const tl_resize_t *r, char *msg, size_t msg_len)
{
    tl_msgf(msg, msg_len, "a resize of %ux%u to %ux%u is not one tl_resize_plan makes",
            (unsigned)r->src_w, (unsigned)r->src_h, (unsigned)r->dst_w, (unsigned)r->dst_h);
    return TL_ERR_INPUT;
}

/* Output index of source index i along an axis of n source and m output
 * pixels: the output pixel that contains the source pixel's centre,
 * floor((i + 0.5) m / n). Depth and labels both use it. */
static uint32_t map_axis(uint32_t i, uint32_t n, uint32_t m)
{
    return (uint32_t)(((2u * (uint64_t)i + 1u) * m) / (2u * (uint64_t)n));
}

void tl_resize_pixel(const tl_resize_t *r, uint32_t x, uint32_t y, uint32_t *ox, uint32_t *oy)
{
    if (!tl_resize_active(r)) {
        *ox = x;
        *oy = y;
        return;
    }
    *ox = map_axis(x, r->src_w, r->dst_w);
    *oy = map_axis(y, r->src_h, r->dst_h);
}

/* The source pixels that overlap output pixel o along one axis (n source,
 * m output), with their overlap in units of 1/m source pixel: [lo, hi)
 * and weights w[0 .. hi - lo). At most n / m + 2 of them. */
static uint32_t overlaps(uint32_t o, uint32_t n, uint32_t m, uint32_t *lo, uint32_t *w)
{
    uint64_t a = (uint64_t)o * n, b = (uint64_t)(o + 1) * n; /* [a, b) in 1/m units */
    uint32_t i = (uint32_t)(a / m), k = 0;
    *lo = i;
    for (; (uint64_t)i * m < b && i < n; i++) {
        uint64_t s = (uint64_t)i * m, e = s + m;
        uint64_t from = s > a ? s : a, to = e < b ? e : b;
        w[k++] = (uint32_t)(to - from);
    }
    return k;
}

int tl_resize_rgb(const tl_resize_t *r, const uint8_t *src, uint32_t src_stride, uint8_t *dst,
                  uint32_t dst_stride)
{
    uint32_t *wx, *wy, *x_lo, *nx, max_x, max_y, x, y, c;
    uint64_t den;
    if (!resize_valid(r)) {
        return resize_refused(r, NULL, 0);
    }
    if (!tl_resize_active(r)) {
        for (y = 0; y < r->src_h; y++) {
            memcpy(dst + (size_t)y * dst_stride, src + (size_t)y * src_stride,
                   (size_t)r->src_w * 3u);
        }
        return TL_OK;
    }
    max_x = r->src_w / r->dst_w + 2u;
    max_y = r->src_h / r->dst_h + 2u;
    wx = (uint32_t *)malloc((size_t)r->dst_w * max_x * sizeof *wx);
    x_lo = (uint32_t *)malloc((size_t)r->dst_w * sizeof *x_lo);
    nx = (uint32_t *)malloc((size_t)r->dst_w * sizeof *nx);
    wy = (uint32_t *)malloc((size_t)max_y * sizeof *wy);
    if (wx == NULL || x_lo == NULL || nx == NULL || wy == NULL) {
        free(wx);
        free(x_lo);
        free(nx);
        free(wy);
        return TL_ERR_NOMEM;
    }
    for (x = 0; x < r->dst_w; x++) {
        nx[x] = overlaps(x, r->src_w, r->dst_w, &x_lo[x], wx + (size_t)x * max_x);
    }
    /* Weights of one output pixel sum to src_w * src_h; half of that rounds
     * to nearest (ties up). The sum fits: 255 * 65535^2 < 2^64. */
    den = (uint64_t)r->src_w * r->src_h;
    for (y = 0; y < r->dst_h; y++) {
        uint32_t y_lo, ny = overlaps(y, r->src_h, r->dst_h, &y_lo, wy);
        uint8_t *out = dst + (size_t)y * dst_stride;
        for (x = 0; x < r->dst_w; x++) {
            const uint32_t *w = wx + (size_t)x * max_x;
            for (c = 0; c < 3; c++) {
                uint64_t acc = 0;
                uint32_t j, i;
                for (j = 0; j < ny; j++) {
                    const uint8_t *row = src + (size_t)(y_lo + j) * src_stride;
                    uint64_t sum = 0;
                    for (i = 0; i < nx[x]; i++) {
                        sum += (uint64_t)w[i] * row[(size_t)(x_lo[x] + i) * 3u + c];
                    }
                    acc += sum * wy[j];
                }
                /* den >= 1 (resize_valid: 1 <= dst <= src), which the analyser cannot derive */
                /* NOLINTNEXTLINE(clang-analyzer-core.DivideZero) */
                out[(size_t)x * 3u + c] = (uint8_t)((acc + den / 2u) / den);
            }
        }
    }
    free(wx);
    free(x_lo);
    free(nx);
    free(wy);
    return TL_OK;
}

static uint16_t depth_raw(const tl_depth_view_t *d, uint32_t u, uint32_t v)
{
    const uint8_t *p = d->data + (size_t)v * d->stride + (size_t)u * 2u;
    uint32_t hi = d->big_endian ? p[0] : p[1], lo = d->big_endian ? p[1] : p[0];
    return (uint16_t)((hi << 8) | lo);
}

int tl_resize_depth(const tl_resize_t *r, const tl_depth_view_t *src, uint16_t *dst,
                    tl_depth_view_t *out, char *msg, size_t msg_len)
{
    uint32_t u, v, *col;
    const uint16_t probe = 1;
    uint8_t first_byte;
    if (!resize_valid(r)) {
        return resize_refused(r, msg, msg_len);
    }
    if (src->kind != TL_DEPTH_U16) {
        tl_msgf(msg, msg_len, "only 16-bit depth images are resized");
        return TL_ERR_INPUT;
    }
    if (src->width != r->src_w || src->height != r->src_h) {
        tl_msgf(msg, msg_len, "depth is %ux%u, the resize expects %ux%u",
                (unsigned)src->width, (unsigned)src->height, (unsigned)r->src_w,
                (unsigned)r->src_h);
        return TL_ERR_IMAGE_SIZE;
    }
    col = (uint32_t *)malloc((size_t)r->src_w * sizeof *col);
    if (col == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    /* Every source pixel goes to the output pixel holding its centre (a
     * partition when shrinking, so every output pixel gets at least one),
     * and an output pixel keeps the nearest valid return among them: depth
     * is never averaged across an edge, and a sparse lidar return is never
     * lost, only moved by less than one output pixel. */
    memset(dst, 0, (size_t)r->dst_w * r->dst_h * sizeof *dst);
    for (u = 0; u < r->src_w; u++) {
        col[u] = tl_resize_active(r) ? map_axis(u, r->src_w, r->dst_w) : u;
    }
    for (v = 0; v < r->src_h; v++) {
        uint32_t ov = tl_resize_active(r) ? map_axis(v, r->src_h, r->dst_h) : v;
        uint16_t *row = dst + (size_t)ov * r->dst_w;
        for (u = 0; u < r->src_w; u++) {
            uint16_t d = depth_raw(src, u, v);
            uint16_t *o = &row[col[u]];
            if (d != 0 && (*o == 0 || d < *o)) {
                *o = d;
            }
        }
    }
    free(col);
    *out = *src;
    out->width = r->dst_w;
    out->height = r->dst_h;
    out->stride = r->dst_w * 2u;
    out->data = (const uint8_t *)dst;
    memcpy(&first_byte, &probe, 1);
    out->big_endian = (uint8_t)(first_byte == 0);
    return TL_OK;
}
