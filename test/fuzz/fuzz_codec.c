/*
 * Fuzz target for the log's codecs (port/codec): the first byte picks the
 * image (both stream formats, by the stream's own first byte) or the
 * points decoder and the next give the size they expect; the
 * rest is the coded stream. Whatever the bytes, a decoder returns TL_OK or
 * an error and never reads or writes out of bounds; a stream that decodes
 * must be the one the encoder makes of what it decoded to (the codes are
 * canonical: one stream per input). The same bytes also go through the
 * encoders as pixels and as points, and must come back exactly.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/codec.h"

#define TL_FZ_MAX_SIDE 48u
#define TL_FZ_MAX_POINTS 256u

static void tl_fz_fail(void)
{
    abort(); /* libFuzzer and the regression runner both report it */
}

static void tl_fz_image(const uint8_t *data, size_t size, uint32_t w, uint32_t h)
{
    static uint8_t rgb[TL_FZ_MAX_SIDE * TL_FZ_MAX_SIDE * 3], back[sizeof rgb];
    tl_codec_buf_t b;
    tl_image_t img;
    char msg[256];
    memset(&b, 0, sizeof b);
    if (tl_image_decode(data, size, w, h, rgb, msg, sizeof msg) == TL_OK) {
        img.width = (uint16_t)w;
        img.height = (uint16_t)h;
        img.stride = w * 3u;
        img.data = rgb;
        /* in the stream's own format (1 or 2) */
        if (tl_image_encode_format(&img, data[0], &b) != TL_OK || b.len != size ||
            memcmp(b.data, data, size) != 0)
            tl_fz_fail();
    }
    /* the bytes as pixels: encode, decode, compare (in the format the
     * size's parity picks) */
    if (size >= (size_t)w * h * 3u && w * h > 0u) {
        img.width = (uint16_t)w;
        img.height = (uint16_t)h;
        img.stride = w * 3u;
        img.data = data;
        if (tl_image_encode_format(&img, 1u + (uint32_t)(size & 1u), &b) != TL_OK ||
            tl_image_decode(b.data, b.len, w, h, back, msg, sizeof msg) != TL_OK ||
            memcmp(back, data, (size_t)w * h * 3u) != 0)
            tl_fz_fail();
    }
    tl_codec_buf_free(&b);
}

static void tl_fz_points(const uint8_t *data, size_t size, uint32_t n)
{
    static tl_point_t pts[TL_FZ_MAX_POINTS], back[TL_FZ_MAX_POINTS];
    const int32_t origin[3] = {0, 0, 1500};
    tl_codec_buf_t b;
    char msg[256];
    uint32_t i, m;
    memset(&b, 0, sizeof b);
    if (tl_points_decode(data, size, n, pts, msg, sizeof msg) == TL_OK) {
        /* re-encode with the origin the stream had, or none */
        int32_t o[3];
        const int32_t *op = NULL;
        if (size >= 14u && (data[1] & 2u)) {
            for (i = 0; i < 3u; i++)
                o[i] = (int32_t)((uint32_t)data[2 + 4 * i] | ((uint32_t)data[3 + 4 * i] << 8) |
                                 ((uint32_t)data[4 + 4 * i] << 16) |
                                 ((uint32_t)data[5 + 4 * i] << 24));
            op = o;
        }
        if (tl_points_encode(pts, n, op, &b) != TL_OK || b.len != size ||
            memcmp(b.data, data, size) != 0)
            tl_fz_fail();
    }
    /* the bytes as points */
    m = (uint32_t)(size / sizeof(tl_point_t));
    m = m < TL_FZ_MAX_POINTS ? m : TL_FZ_MAX_POINTS;
    memcpy(pts, data, (size_t)m * sizeof(tl_point_t));
    if (tl_points_encode(pts, m, size & 1u ? origin : NULL, &b) != TL_OK ||
        tl_points_decode(b.data, b.len, m, back, msg, sizeof msg) != TL_OK ||
        memcmp(back, pts, (size_t)m * sizeof(tl_point_t)) != 0)
        tl_fz_fail();
    tl_codec_buf_free(&b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3u)
        return 0;
    if (data[0] & 1u)
        tl_fz_points(data + 3, size - 3u, ((uint32_t)data[1] | ((uint32_t)data[2] << 8)) %
                                              (TL_FZ_MAX_POINTS + 1u));
    else
        tl_fz_image(data + 3, size - 3u, 1u + data[1] % TL_FZ_MAX_SIDE,
                    1u + data[2] % TL_FZ_MAX_SIDE);
    return 0;
}
