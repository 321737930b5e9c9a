/* The lossless image codec, both stream formats (1 JPEG-LS, 2 static
 * Huffman tables): every kind of image comes back bit for bit, damaged
 * streams are refused (never read or written out of bounds), and the bytes
 * are fixed by the format, not by the machine. */
#include <stdlib.h>
#include <string.h>

#include "codec_check.h"
#include "codec_internal.h"
#include "tl_check.h"

typedef enum { IMG_NOISE, IMG_FLAT, IMG_SMOOTH, IMG_BLOCKS, IMG_EXTREMES } img_kind_t;

/* A w x h image with `pad` bytes after each row. */
static uint8_t *make_image(img_kind_t kind, uint32_t w, uint32_t h, uint32_t pad, uint32_t seed)
{
    uint32_t stride = w * 3u + pad, x, y, s = seed | 1u;
    uint8_t *p = malloc((size_t)stride * h + 1u);
    ck_assert_ptr_nonnull(p);
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            uint8_t *q = p + (size_t)y * stride + (size_t)x * 3u;
            uint32_t c;
            for (c = 0; c < 3u; c++) {
                uint32_t v;
                switch (kind) {
                case IMG_NOISE: v = rng(&s); break;
                case IMG_FLAT: v = 40u + 50u * c; break;
                case IMG_SMOOTH: v = (x * 3u + y * 2u + c * 40u + (rng(&s) & 3u)) & 255u; break;
                case IMG_BLOCKS: v = ((x / 7u + y / 5u) & 1u) ? 200u - c * 30u : 10u + c; break;
                default: v = (rng(&s) & 1u) ? 255u : 0u; break;
                }
                q[c] = (uint8_t)v;
            }
        }
        memset(p + (size_t)y * stride + (size_t)w * 3u, 0xA5, pad);
    }
    return p;
}

static void round_trip(uint32_t format, img_kind_t kind, uint32_t w, uint32_t h, uint32_t pad,
                       size_t *coded)
{
    uint8_t *img = make_image(kind, w, h, pad, w * 31u + h);
    uint8_t *back = malloc((size_t)w * h * 3u + 1u);
    tl_image_t v;
    tl_codec_buf_t b;
    char msg[256];
    uint32_t y;
    memset(&b, 0, sizeof b);
    v.width = (uint16_t)w;
    v.height = (uint16_t)h;
    v.stride = w * 3u + pad;
    v.data = img;
    ck_assert_int_eq(tl_image_encode_format(&v, format, &b), TL_OK);
    ck_assert_uint_eq(b.data[0], format);
    ck_assert_int_eq(tl_image_decode(b.data, b.len, w, h, back, msg, sizeof msg), TL_OK);
    for (y = 0; y < h; y++)
        ck_assert_msg(memcmp(back + (size_t)y * w * 3u, img + (size_t)y * v.stride, w * 3u) == 0,
                      "format %u kind %d %ux%u: row %u differs", format, (int)kind, w, h, y);
    if (coded)
        *coded = b.len;
    tl_codec_buf_free(&b);
    free(img);
    free(back);
}

START_TEST(test_round_trips)
{
    static const uint32_t sizes[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 2}, {17, 13}, {64, 48},
                                        {160, 120}};
    size_t i, flat, noise, smooth1, smooth2;
    uint32_t f;
    int k;
    for (f = 1; f <= 2u; f++)
        for (k = IMG_NOISE; k <= IMG_EXTREMES; k++)
            for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
                round_trip(f, (img_kind_t)k, sizes[i][0], sizes[i][1], 0, NULL);
                round_trip(f, (img_kind_t)k, sizes[i][0], sizes[i][1], 5, NULL);
            }
    /* noise a little more than raw in both; flat areas cost almost nothing
     * in format 1 (run mode), at most a bit a sample in format 2 (which has
     * no runs: a table of one residual costs none, two cost one bit) */
    for (f = 1; f <= 2u; f++) {
        round_trip(f, IMG_NOISE, 320, 240, 0, &noise);
        ck_assert_uint_gt(noise, 320u * 240u * 3u);
        ck_assert_uint_lt(noise, 320u * 240u * 3u * 11u / 10u);
    }
    round_trip(1, IMG_FLAT, 320, 240, 0, &flat);
    ck_assert_uint_lt(flat, 2000u);
    round_trip(2, IMG_FLAT, 320, 240, 0, &flat);
    ck_assert_uint_lt(flat, 320u * 240u * 3u / 8u + 600u);
    /* a smooth picture: format 2 within 10% of format 1 */
    round_trip(1, IMG_SMOOTH, 320, 240, 0, &smooth1);
    round_trip(2, IMG_SMOOTH, 320, 240, 0, &smooth2);
    ck_assert_uint_lt(smooth2, smooth1 * 11u / 10u);
}
END_TEST

/* Every cut, every flipped byte, trailing bytes: refused or (for a flip
 * that still decodes) a different image, never out of bounds (ASan). */
static void damage(uint32_t format)
{
    const uint32_t w = 23, h = 11;
    uint8_t *img = make_image(IMG_SMOOTH, w, h, 0, 7);
    uint8_t *back = malloc((size_t)w * (h + 1u) * 3u); /* room for the wrong size below */
    uint8_t *part;
    tl_image_t v = {(uint16_t)23, (uint16_t)11, 23u * 3u, NULL};
    tl_codec_buf_t b;
    char msg[256];
    size_t cut, i;
    memset(&b, 0, sizeof b);
    v.data = img;
    ck_assert_int_eq(tl_image_encode_format(&v, format, &b), TL_OK);
    part = malloc(b.len + 8u);
    for (cut = 0; cut < b.len; cut++) {
        memcpy(part, b.data, cut);
        ck_assert_int_ne(tl_image_decode(part, cut, w, h, back, msg, sizeof msg), TL_OK);
        ck_assert_ptr_nonnull(strstr(msg, "image"));
    }
    for (i = 0; i < b.len; i++) {
        int rc;
        memcpy(part, b.data, b.len);
        part[i] ^= (uint8_t)(1u << (i % 8u));
        rc = tl_image_decode(part, b.len, w, h, back, msg, sizeof msg);
        ck_assert(rc != TL_OK || memcmp(back, img, (size_t)w * h * 3u) != 0);
    }
    memcpy(part, b.data, b.len);
    part[b.len] = 0;
    ck_assert_int_eq(tl_image_decode(part, b.len + 1u, w, h, back, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    part[0] = 3;
    ck_assert_int_eq(tl_image_decode(part, b.len, w, h, back, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "format 3"));
    /* the other format's decoder: not this image */
    part[0] = (uint8_t)(3u - format);
    ck_assert_int_ne(tl_image_decode(part, b.len, w, h, back, msg, sizeof msg), TL_OK);
    /* another size than encoded: not this image */
    ck_assert_int_ne(tl_image_decode(b.data, b.len, w, h + 1u, back, msg, sizeof msg), TL_OK);
    free(part);
    tl_codec_buf_free(&b);
    free(img);
    free(back);
}

START_TEST(test_damage)
{
    damage(1);
    damage(2);
}
END_TEST

/* Arbitrary bytes never crash the decoder. */
START_TEST(test_arbitrary_bytes)
{
    uint8_t buf[600], out[16 * 16 * 3];
    char msg[128];
    uint32_t s = 99, t, i;
    for (t = 0; t < 3000; t++) {
        uint32_t n = rng(&s) % sizeof buf;
        for (i = 0; i < n; i++)
            buf[i] = (uint8_t)rng(&s);
        if (n)
            buf[0] = (uint8_t)(1u + (t & 1u));
        (void)tl_image_decode(buf, n, 1u + rng(&s) % 16u, 1u + rng(&s) % 16u, out, msg,
                              sizeof msg);
    }
}
END_TEST

/* The stream of a fixed image is fixed: the format, not the machine,
 * decides the bytes (this value changes only with the format). */
START_TEST(test_golden_bytes)
{
    uint8_t *img = make_image(IMG_SMOOTH, 40, 30, 0, 3);
    tl_image_t v = {40, 30, 120, NULL};
    tl_codec_buf_t b;
    memset(&b, 0, sizeof b);
    v.data = img;
    ck_assert_int_eq(tl_image_encode_format(&v, 1, &b), TL_OK);
    ck_assert_msg(b.len == 1377u && fnv(b.data, b.len) == 0xeed39dfa2b95596aull, "%zu bytes, hash %016llx", b.len,
                  (unsigned long long)fnv(b.data, b.len));
    ck_assert_int_eq(tl_image_encode(&v, &b), TL_OK);
    ck_assert_msg(b.len == 1524u && fnv(b.data, b.len) == 0xaaac6bc1d9d27b63ull, "%zu bytes, hash %016llx", b.len,
                  (unsigned long long)fnv(b.data, b.len));
    tl_codec_buf_free(&b);
    free(img);
}
END_TEST

TL_SUITE("codec_image", test_round_trips, test_damage, test_arbitrary_bytes, test_golden_bytes)
