/*
 * Image I/O of the port layer (port/opencv/img_file.c on cv_opencv.cpp): PNG round trips in
 * every supported layout, in-memory PNG/JPEG encoding, JPEG decoding with the RGB channel order, the
 * size limit enforced from the header before any pixel is decoded, and
 * corrupt, truncated, missing and wrong-kind files named clearly. The
 * labelling window must fail cleanly without a display.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, setenv */

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "travlearn/image.h"
#include "tl_check_tmp.h"

/* A 16x8 JPEG, left half pure red, right half pure blue (written once by
 * OpenCV's imencode, quality 95). */
static const unsigned char red_blue_jpg[] = {
  0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10, 0x4a, 0x46, 0x49, 0x46, 0x00, 0x01,
  0x01, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0xff, 0xdb, 0x00, 0x43,
  0x00, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01, 0x02, 0x01, 0x01, 0x01, 0x02,
  0x02, 0x02, 0x02, 0x02, 0x04, 0x03, 0x02, 0x02, 0x02, 0x02, 0x05, 0x04,
  0x04, 0x03, 0x04, 0x06, 0x05, 0x06, 0x06, 0x06, 0x05, 0x06, 0x06, 0x06,
  0x07, 0x09, 0x08, 0x06, 0x07, 0x09, 0x07, 0x06, 0x06, 0x08, 0x0b, 0x08,
  0x09, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x06, 0x08, 0x0b, 0x0c, 0x0b, 0x0a,
  0x0c, 0x09, 0x0a, 0x0a, 0x0a, 0xff, 0xdb, 0x00, 0x43, 0x01, 0x02, 0x02,
  0x02, 0x02, 0x02, 0x02, 0x05, 0x03, 0x03, 0x05, 0x0a, 0x07, 0x06, 0x07,
  0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a,
  0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a,
  0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a,
  0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a,
  0x0a, 0x0a, 0xff, 0xc0, 0x00, 0x11, 0x08, 0x00, 0x08, 0x00, 0x10, 0x03,
  0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01, 0xff, 0xc4, 0x00,
  0x15, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x08, 0xff, 0xc4, 0x00, 0x14,
  0x10, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0xc4, 0x00, 0x14, 0x01, 0x01,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x08, 0xff, 0xc4, 0x00, 0x18, 0x11, 0x00, 0x02, 0x03,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x09, 0x46, 0x84, 0xc4, 0xff, 0xda, 0x00, 0x0c, 0x03, 0x01,
  0x00, 0x02, 0x11, 0x03, 0x11, 0x00, 0x3f, 0x00, 0x8b, 0xd2, 0x18, 0x15,
  0x0b, 0x2e, 0x57, 0x47, 0x60, 0xd4, 0x61, 0x91, 0x9b, 0xb9, 0x0f, 0xff,
  0xd9
};


static char tmpdir[256];

static void setup(void)
{
    tl_tmpdir_make(tmpdir, sizeof tmpdir, "tl_check_port");
}

static void teardown(void)
{
    tl_tmpdir_remove(tmpdir);
}

static const char *tmp_path(const char *name)
{
    static char p[4][512];
    static int k = 0;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", tmpdir, name);
    return p[k];
}

static void write_bytes(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(data, 1, n, f), n);
    ck_assert_int_eq(fclose(f), 0);
}

static size_t read_bytes(const char *path, unsigned char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    ck_assert_ptr_nonnull(f);
    n = fread(buf, 1, cap, f);
    fclose(f);
    return n;
}

/* An image with every byte different from its neighbours, so a swapped
 * channel, a shifted row or a lost bit shows. */
static tl_img_t make_img(uint32_t w, uint32_t h, uint32_t ch, uint32_t bytes)
{
    tl_img_t im;
    uint32_t i, n;
    memset(&im, 0, sizeof im);
    im.width = w;
    im.height = h;
    im.channels = ch;
    im.depth_bytes = bytes;
    im.stride = w * ch * bytes;
    n = im.stride * h;
    im.data = (uint8_t *)malloc(n);
    ck_assert_ptr_nonnull(im.data);
    for (i = 0; i < n; i++) {
        im.data[i] = (uint8_t)((i * 37u + (i / im.stride) * 11u + 5u) & 0xFFu);
    }
    return im;
}

static void assert_same(const tl_img_t *a, const tl_img_t *b)
{
    ck_assert_uint_eq(a->width, b->width);
    ck_assert_uint_eq(a->height, b->height);
    ck_assert_uint_eq(a->channels, b->channels);
    ck_assert_uint_eq(a->depth_bytes, b->depth_bytes);
    ck_assert_uint_eq(b->stride, b->width * b->channels * b->depth_bytes);
    ck_assert_int_eq(memcmp(a->data, b->data, (size_t)a->stride * a->height), 0);
}

START_TEST(test_png_rgb8_roundtrip)
{
    tl_img_t a = make_img(37, 23, 3, 1), b;
    char msg[256];
    ck_assert_int_eq(tl_img_write_png(tmp_path("rgb.png"), &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_read(tmp_path("rgb.png"), 3, 1, 0, 0, &b, msg, sizeof msg), TL_OK);
    assert_same(&a, &b);
    tl_img_free(&b);
    ck_assert_ptr_null(b.data);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_png_gray8_roundtrip)
{
    tl_img_t a = make_img(16, 9, 1, 1), b;
    char msg[256];
    ck_assert_int_eq(tl_img_write_png(tmp_path("g8.png"), &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_read(tmp_path("g8.png"), 1, 1, 16, 9, &b, msg, sizeof msg), TL_OK);
    assert_same(&a, &b);
    tl_img_free(&b);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_png_depth16_roundtrip)
{
    tl_img_t a = make_img(20, 10, 1, 2), b;
    uint16_t v;
    char msg[256];
    /* Depth values a 16-bit map really holds: 0 (no depth), 1, 255, 256,
     * 65535 (KITTI's far end) and values above 32767. */
    v = 0;
    memcpy(a.data, &v, 2);
    v = 1;
    memcpy(a.data + 2, &v, 2);
    v = 256;
    memcpy(a.data + 4, &v, 2);
    v = 65535;
    memcpy(a.data + 6, &v, 2);
    v = 40000;
    memcpy(a.data + 8, &v, 2);
    ck_assert_int_eq(tl_img_write_png(tmp_path("d16.png"), &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_read(tmp_path("d16.png"), 1, 2, 0, 0, &b, msg, sizeof msg), TL_OK);
    assert_same(&a, &b);
    memcpy(&v, b.data + 6, 2);
    ck_assert_uint_eq(v, 65535);
    memcpy(&v, b.data + 8, 2);
    ck_assert_uint_eq(v, 40000);
    tl_img_free(&b);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_png_write_is_deterministic)
{
    tl_img_t a = make_img(33, 17, 3, 1);
    unsigned char x[65536], y[65536];
    size_t nx, ny;
    char msg[256];
    ck_assert_int_eq(tl_img_write_png(tmp_path("a.png"), &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_write_png(tmp_path("b.png"), &a, msg, sizeof msg), TL_OK);
    nx = read_bytes(tmp_path("a.png"), x, sizeof x);
    ny = read_bytes(tmp_path("b.png"), y, sizeof y);
    ck_assert_uint_gt(nx, 8);
    ck_assert_uint_eq(nx, ny);
    ck_assert_int_eq(memcmp(x, y, nx), 0);
    tl_img_free(&a);
}
END_TEST

/* In-memory encoding: PNG gives the bytes tl_img_write_png writes (so it
 * decodes to the same pixels); JPEG decodes close to the pixels. */
START_TEST(test_encode_in_memory)
{
    tl_img_t a = make_img(33, 17, 3, 1), b, flat;
    unsigned char file[65536];
    uint8_t *buf = NULL;
    size_t len = 0, n, i;
    char msg[256];
    ck_assert_int_eq(tl_img_encode(&a, "png", 0, &buf, &len, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_write_png(tmp_path("e.png"), &a, msg, sizeof msg), TL_OK);
    n = read_bytes(tmp_path("e.png"), file, sizeof file);
    ck_assert_uint_eq(len, n);
    ck_assert_int_eq(memcmp(buf, file, n), 0);
    free(buf);
    /* JPEG of a smooth image: each channel within a few levels */
    flat = make_img(32, 16, 3, 1);
    for (i = 0; i < (size_t)flat.stride * flat.height; i += 3) {
        flat.data[i] = 200;
        flat.data[i + 1] = (uint8_t)(i / flat.stride * 8u);
        flat.data[i + 2] = 40;
    }
    ck_assert_int_eq(tl_img_encode(&flat, "jpg", 90, &buf, &len, msg, sizeof msg), TL_OK);
    ck_assert(len > 3 && buf[0] == 0xFF && buf[1] == 0xD8);
    write_bytes(tmp_path("e.jpg"), buf, len);
    free(buf);
    ck_assert_int_eq(tl_img_read(tmp_path("e.jpg"), 3, 1, 0, 0, &b, msg, sizeof msg), TL_OK);
    for (i = 0; i < (size_t)flat.stride * flat.height; i++)
        ck_assert_int_le(abs((int)b.data[i] - (int)flat.data[i]), 12);
    tl_img_free(&b);
    /* refused: another format, 16-bit JPEG, NULLs */
    ck_assert_int_eq(tl_img_encode(&a, "bmp", 0, &buf, &len, msg, sizeof msg), TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "bmp"));
    ck_assert_ptr_null(buf);
    ck_assert_uint_eq(len, 0);
    tl_img_free(&flat);
    flat = make_img(8, 8, 1, 2);
    ck_assert_int_eq(tl_img_encode(&flat, "jpg", 90, &buf, &len, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_int_eq(tl_img_encode(NULL, "png", 0, &buf, &len, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_img_encode(&a, "png", 0, NULL, &len, msg, sizeof msg), TL_ERR_NULL);
    tl_img_free(&flat);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_png_write_with_stride)
{
    /* A view with padding at the end of each row is written without it. */
    tl_img_t a = make_img(10, 4, 3, 1), padded, b;
    uint32_t y;
    char msg[256];
    padded = a;
    padded.stride = a.stride + 7;
    padded.data = (uint8_t *)calloc(padded.stride, a.height);
    ck_assert_ptr_nonnull(padded.data);
    for (y = 0; y < a.height; y++) {
        memcpy(padded.data + y * padded.stride, a.data + y * a.stride, a.stride);
    }
    ck_assert_int_eq(tl_img_write_png(tmp_path("s.png"), &padded, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_read(tmp_path("s.png"), 3, 1, 0, 0, &b, msg, sizeof msg), TL_OK);
    assert_same(&a, &b);
    tl_img_free(&b);
    free(padded.data);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_jpeg_rgb_order)
{
    tl_img_t b;
    char msg[256];
    uint32_t x, y;
    write_bytes(tmp_path("rb.jpg"), red_blue_jpg, sizeof red_blue_jpg);
    ck_assert_int_eq(tl_img_read(tmp_path("rb.jpg"), 3, 1, 16, 8, &b, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(b.width, 16);
    ck_assert_uint_eq(b.height, 8);
    /* JPEG is lossy: colours within a few levels, away from the edge
     * between the halves. The order must be R, G, B. */
    for (y = 0; y < 8; y++) {
        for (x = 0; x < 16; x++) {
            const uint8_t *p = b.data + y * b.stride + x * 3;
            if (x == 7 || x == 8) {
                continue;
            }
            if (x < 7) {
                ck_assert_uint_ge(p[0], 230);
                ck_assert_uint_le(p[2], 25);
            } else {
                ck_assert_uint_le(p[0], 25);
                ck_assert_uint_ge(p[2], 230);
            }
            ck_assert_uint_le(p[1], 25);
        }
    }
    tl_img_free(&b);
    /* Read as grey too. */
    ck_assert_int_eq(tl_img_read(tmp_path("rb.jpg"), 1, 1, 0, 0, &b, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(b.channels, 1);
    tl_img_free(&b);
}
END_TEST

START_TEST(test_too_large_refused)
{
    tl_img_t a = make_img(100, 50, 3, 1), b;
    char msg[256];
    ck_assert_int_eq(tl_img_write_png(tmp_path("big.png"), &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_read(tmp_path("big.png"), 3, 1, 64, 64, &b, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "100x50"));
    ck_assert_ptr_nonnull(strstr(msg, "big.png"));
    ck_assert_ptr_null(b.data);
    ck_assert_int_eq(tl_img_read(tmp_path("big.png"), 3, 1, 100, 49, &b, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_int_eq(tl_img_read(tmp_path("big.png"), 3, 1, 100, 50, &b, msg, sizeof msg), TL_OK);
    tl_img_free(&b);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_size_from_header_without_decoding)
{
    /* Headers that claim a huge image, followed by nothing decodable: a
     * refusal by size (not a decode error) shows the header was read
     * first and no pixels were decoded. */
    static const unsigned char png[] = {
        0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
        0x00, 0x01, 0x86, 0xA0, /* width 100000 */
        0x00, 0x01, 0x86, 0xA0, /* height 100000 */
        8, 2, 0, 0, 0, 0xDE, 0xAD, 0xBE, 0xEF, 'j', 'u', 'n', 'k'};
    static const unsigned char jpg[] = {
        0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x04, 'J', 'F', /* APP0 with 2 bytes */
        0xFF, 0xC0, 0x00, 0x11, 8, 0xEA, 0x60, 0xEA, 0x60, 3, /* SOF0 60000 x 60000 */
        1, 0x22, 0, 2, 0x11, 1, 3, 0x11, 1, 'j', 'u', 'n', 'k'};
    tl_img_t b;
    char msg[256];
    write_bytes(tmp_path("huge.png"), png, sizeof png);
    write_bytes(tmp_path("huge.jpg"), jpg, sizeof jpg);
    ck_assert_int_eq(tl_img_read(tmp_path("huge.png"), 3, 1, 1280, 720, &b, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "100000x100000"));
    ck_assert_int_eq(tl_img_read(tmp_path("huge.jpg"), 3, 1, 1280, 720, &b, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "60000x60000"));
    /* Without a caller limit, sizes beyond 65535 are still refused. */
    ck_assert_int_eq(tl_img_read(tmp_path("huge.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
}
END_TEST

START_TEST(test_corrupt_files)
{
    tl_img_t a = make_img(40, 30, 3, 1), b;
    unsigned char buf[65536];
    size_t n;
    char msg[256];
    static const unsigned char junk[] = "this is not an image at all";
    ck_assert_int_eq(tl_img_write_png(tmp_path("ok.png"), &a, msg, sizeof msg), TL_OK);
    n = read_bytes(tmp_path("ok.png"), buf, sizeof buf);
    ck_assert_uint_gt(n, 100);

    /* Truncated after the header: the header is fine, the data is not. */
    write_bytes(tmp_path("trunc.png"), buf, 60);
    ck_assert_int_eq(tl_img_read(tmp_path("trunc.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "trunc.png"));
    ck_assert_ptr_null(b.data);

    /* Compressed data damaged (CRCs no longer match). */
    memset(buf + 50, 0x5A, 20);
    write_bytes(tmp_path("bad.png"), buf, n);
    ck_assert_int_eq(tl_img_read(tmp_path("bad.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_CORRUPT);

    /* A header cut short. */
    write_bytes(tmp_path("short.png"), buf, 12);
    ck_assert_int_eq(tl_img_read(tmp_path("short.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_CORRUPT);

    /* A truncated JPEG. */
    write_bytes(tmp_path("trunc.jpg"), red_blue_jpg, 200);
    ck_assert_int_eq(tl_img_read(tmp_path("trunc.jpg"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "trunc.jpg"));

    /* Not an image, empty, missing. */
    write_bytes(tmp_path("junk.png"), junk, sizeof junk);
    ck_assert_int_eq(tl_img_read(tmp_path("junk.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_FORMAT);
    ck_assert_ptr_nonnull(strstr(msg, "not a PNG or JPEG"));
    write_bytes(tmp_path("empty.png"), junk, 0);
    ck_assert_int_eq(tl_img_read(tmp_path("empty.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_FORMAT);
    ck_assert_int_eq(tl_img_read(tmp_path("missing.png"), 3, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "missing.png"));
    /* A folder is not an image either. */
    ck_assert_int_lt(tl_img_read(tmpdir, 3, 1, 0, 0, &b, msg, sizeof msg), 0);
    ck_assert_ptr_null(b.data);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_wrong_kind)
{
    tl_img_t rgb = make_img(8, 8, 3, 1), g8 = make_img(8, 8, 1, 1), b;
    char msg[256];
    ck_assert_int_eq(tl_img_write_png(tmp_path("rgb.png"), &rgb, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_img_write_png(tmp_path("g8.png"), &g8, msg, sizeof msg), TL_OK);
    write_bytes(tmp_path("rb.jpg"), red_blue_jpg, sizeof red_blue_jpg);
    /* A depth map must be 16-bit single channel: no silent conversion. */
    ck_assert_int_eq(tl_img_read(tmp_path("rgb.png"), 1, 2, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "16-bit single-channel"));
    ck_assert_int_eq(tl_img_read(tmp_path("g8.png"), 1, 2, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_int_eq(tl_img_read(tmp_path("rb.jpg"), 1, 2, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_int_eq(tl_img_read(tmp_path("rgb.png"), 2, 1, 0, 0, &b, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    /* Grey PNG read as colour: replicated channels. */
    ck_assert_int_eq(tl_img_read(tmp_path("g8.png"), 3, 1, 0, 0, &b, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(b.data[0], g8.data[0]);
    ck_assert_uint_eq(b.data[1], g8.data[0]);
    ck_assert_uint_eq(b.data[2], g8.data[0]);
    tl_img_free(&b);
    tl_img_free(&rgb);
    tl_img_free(&g8);
}
END_TEST

START_TEST(test_bad_arguments)
{
    tl_img_t a = make_img(8, 8, 3, 1), b;
    char msg[256];
    ck_assert_int_eq(tl_img_read(NULL, 3, 1, 0, 0, &b, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_img_read(tmp_path("x.png"), 3, 1, 0, 0, NULL, msg, sizeof msg),
                     TL_ERR_NULL);
    ck_assert_int_eq(tl_img_write_png(NULL, &a, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_img_write_png(tmp_path("x.png"), NULL, msg, sizeof msg), TL_ERR_NULL);
    a.stride = 5;
    ck_assert_int_eq(tl_img_write_png(tmp_path("x.png"), &a, msg, sizeof msg), TL_ERR_STRIDE);
    a.stride = 24;
    a.channels = 2;
    ck_assert_int_eq(tl_img_write_png(tmp_path("x.png"), &a, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    a.channels = 3;
    ck_assert_int_eq(tl_img_write_png("/nonexistent-dir/x.png", &a, msg, sizeof msg), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "/nonexistent-dir/x.png"));
    /* NULL message buffers are fine. */
    ck_assert_int_eq(tl_img_read(tmp_path("missing.png"), 3, 1, 0, 0, &b, NULL, 0), TL_ERR_IO);
    tl_img_free(NULL);
    tl_img_free(&a);
}
END_TEST

START_TEST(test_gui_without_display)
{
    /* Qt would abort() without a display: the port layer must refuse
     * first, with a message. */
    tl_img_t a = make_img(8, 8, 3, 1);
    tl_gui_view_t view;
    char msg[256];
    memset(&view, 0, sizeof view);
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    unsetenv("QT_QPA_PLATFORM");
    ck_assert_int_eq(tl_gui_open("travlearn test", msg, sizeof msg), TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "DISPLAY"));
    setenv("DISPLAY", ":987", 1); /* no such server */
    ck_assert_int_eq(tl_gui_open("travlearn test", msg, sizeof msg), TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, ":987"));
    ck_assert_int_eq(tl_gui_open(NULL, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_gui_show(NULL, &a, &view, NULL), TL_ERR_NULL);
    ck_assert_int_eq(tl_gui_show("travlearn test", &a, NULL, NULL), TL_ERR_NULL);
    tl_gui_close(NULL);
    tl_img_free(&a);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("port");
    TCase *tc = tcase_create("images");
    SRunner *sr;
    int failed;
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_png_rgb8_roundtrip);
    tcase_add_test(tc, test_png_gray8_roundtrip);
    tcase_add_test(tc, test_png_depth16_roundtrip);
    tcase_add_test(tc, test_png_write_is_deterministic);
    tcase_add_test(tc, test_png_write_with_stride);
    tcase_add_test(tc, test_encode_in_memory);
    tcase_add_test(tc, test_jpeg_rgb_order);
    tcase_add_test(tc, test_too_large_refused);
    tcase_add_test(tc, test_size_from_header_without_decoding);
    tcase_add_test(tc, test_corrupt_files);
    tcase_add_test(tc, test_wrong_kind);
    tcase_add_test(tc, test_bad_arguments);
    tcase_add_test(tc, test_gui_without_display);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
