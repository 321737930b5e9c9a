/* The lossless range-point codec: lists of every shape come back bit for
 * bit (with and without an origin), damage is refused without reading or
 * writing out of bounds, and the bytes are fixed by the format. */
#include <stdlib.h>
#include <string.h>

#include "codec_check.h"
#include "codec_internal.h"
#include "tl_check.h"

typedef enum { PTS_GRID, PTS_RANDOM, PTS_EXTREMES, PTS_LIDAR } pts_kind_t;

/* n points of a kind: a depth-image grid (rows at `step`, a plane with
 * steps in depth), random lists, extreme values, lidar-like scattered rows. */
static tl_point_t *make_points(pts_kind_t kind, uint32_t n, uint32_t step, uint32_t seed)
{
    tl_point_t *p = calloc(n ? n : 1u, sizeof *p);
    uint32_t i, s = seed | 1u;
    ck_assert_ptr_nonnull(p);
    for (i = 0; i < n; i++) {
        tl_point_t *q = &p[i];
        switch (kind) {
        case PTS_GRID: {
            uint32_t cols = 64u, u = (i % cols) * step, v = (i / cols) * step;
            q->u = (uint16_t)u;
            q->v = (uint16_t)v;
            q->x_mm = 5000 + (int32_t)(v * 37u) + (u > 100u ? 800 : 0);
            q->y_mm = -3000 + (int32_t)(u * 21u);
            q->z_mm = (int32_t)(rng(&s) % 3u) - 1 + (u > 100u ? 400 : 0);
            q->label = (uint8_t)(u > 100u ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND);
            q->patch = (uint8_t)step; /* a depth image read every step-th pixel */
            break;
        }
        case PTS_RANDOM:
            q->x_mm = (int32_t)rng(&s);
            q->y_mm = (int32_t)rng(&s);
            q->z_mm = (int32_t)rng(&s);
            q->u = (uint16_t)rng(&s);
            q->v = (uint16_t)(rng(&s) % 4u);
            q->label = (uint8_t)rng(&s);
            q->patch = (uint8_t)rng(&s);
            q->reserved[0] = (uint8_t)(i == 3u ? 9u : 0u);
            q->reserved[1] = (uint8_t)(i % 5u == 1u ? 0xFFu : 0u);
            break;
        case PTS_EXTREMES:
            q->x_mm = (i & 1u) ? INT32_MIN : INT32_MAX;
            q->y_mm = (i & 2u) ? INT32_MIN : 0;
            q->z_mm = (i & 4u) ? INT32_MAX : -1;
            q->u = (uint16_t)((i & 1u) ? 0xFFFFu : 0u);
            q->v = (uint16_t)((i & 8u) ? 0xFFFFu : 0u);
            q->label = (uint8_t)((i & 16u) ? 255u : 0u);
            q->patch = (uint8_t)((i & 32u) ? 255u : 0u);
            break;
        default: {
            uint32_t v = 100u + (i / 7u) * 3u + (rng(&s) % 2u);
            q->v = (uint16_t)v;
            q->u = (uint16_t)((i % 7u) * 50u + rng(&s) % 20u);
            q->x_mm = 10000 + (int32_t)(rng(&s) % 2000u);
            q->y_mm = -2000 + (int32_t)q->u * 5;
            q->z_mm = (int32_t)(rng(&s) % 100u);
            q->label = (uint8_t)(rng(&s) % 3u);
            q->patch = (uint8_t)(v < 130u ? 9u : 14u); /* lidar: spacing grows with range */
            break;
        }
        }
    }
    return p;
}

static size_t round_trip(const tl_point_t *pts, uint32_t n, const int32_t *origin)
{
    tl_point_t *back = malloc((n ? n : 1u) * sizeof *back);
    tl_codec_buf_t b;
    char msg[256];
    size_t len;
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_points_encode(pts, n, origin, &b), TL_OK);
    ck_assert_int_eq(tl_points_decode(b.data, b.len, n, back, msg, sizeof msg), TL_OK);
    ck_assert(n == 0 || memcmp(back, pts, (size_t)n * sizeof *pts) == 0);
    len = b.len;
    tl_codec_buf_free(&b);
    free(back);
    return len;
}

/* tl_golomb_k is the loop it replaced, for every count n a context can
 * hold and sums a around every power of two. */
static uint32_t tk_k_loop(uint32_t a, uint32_t n)
{
    uint32_t k = 0;
    while ((n << k) < a && k < 24u) {
        k++;
    }
    return k;
}

START_TEST(test_golomb_k)
{
    uint32_t n, b;
    int32_t o;
    for (n = 1; n <= (uint32_t)TL_GOLOMB_RESET; n++) {
        for (b = 0; b < 32u; b++) {
            for (o = -3; o <= 3; o++) {
                tl_golomb_t g;
                g.n = n;
                g.a = (1u << b) + (uint32_t)o;
                ck_assert_uint_eq(tl_golomb_k(&g), tk_k_loop(g.a, n));
                g.a = n * (1u << (b % 25u)) + (uint32_t)o;
                ck_assert_uint_eq(tl_golomb_k(&g), tk_k_loop(g.a, n));
            }
        }
        {
            tl_golomb_t g;
            g.n = n;
            g.a = 0xFFFFFFFFu;
            ck_assert_uint_eq(tl_golomb_k(&g), tk_k_loop(g.a, n));
        }
    }
}
END_TEST

START_TEST(test_round_trips)
{
    static const int32_t origins[][3] = {{0, 0, 1500}, {INT32_MAX, INT32_MIN, 0},
                                         {-2000000000, 2000000000, -7}};
    static const uint32_t counts[] = {0, 1, 2, 3, 63, 64, 65, 500, 4096};
    int k;
    size_t i, o;
    for (k = PTS_GRID; k <= PTS_LIDAR; k++)
        for (i = 0; i < sizeof counts / sizeof counts[0]; i++) {
            tl_point_t *p = make_points((pts_kind_t)k, counts[i], 1u + (uint32_t)i % 4u,
                                        (uint32_t)(k * 100 + (int)i));
            (void)round_trip(p, counts[i], NULL);
            for (o = 0; o < sizeof origins / sizeof origins[0]; o++)
                (void)round_trip(p, counts[i], origins[o]);
            free(p);
        }
}
END_TEST

/* A depth-image grid costs a few bits a point; random points are not
 * made much larger than their 20 raw bytes. */
START_TEST(test_sizes)
{
    const int32_t origin[3] = {0, 0, 1500};
    tl_point_t *g = make_points(PTS_GRID, 4096, 1, 5), *r = make_points(PTS_RANDOM, 4096, 1, 5);
    size_t grid = round_trip(g, 4096, origin), rnd = round_trip(r, 4096, NULL);
    ck_assert_msg(grid * 8u < 4096u * 8u, "grid: %zu bytes", grid);
    ck_assert_msg(rnd < 4096u * 20u * 3u / 2u, "random: %zu bytes", rnd);
    free(g);
    free(r);
}
END_TEST

START_TEST(test_damage)
{
    const uint32_t n = 300;
    tl_point_t *p = make_points(PTS_LIDAR, n, 1, 3), *back = malloc(n * sizeof *back);
    const int32_t origin[3] = {1, 2, 3};
    tl_codec_buf_t b;
    uint8_t *part;
    char msg[256];
    size_t cut, i;
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_points_encode(p, n, origin, &b), TL_OK);
    part = malloc(b.len + 8u);
    for (cut = 0; cut < b.len; cut++) {
        memcpy(part, b.data, cut);
        ck_assert_int_ne(tl_points_decode(part, cut, n, back, msg, sizeof msg), TL_OK);
        ck_assert_ptr_nonnull(strstr(msg, "points"));
    }
    for (i = 14; i < b.len; i++) {
        int rc;
        memcpy(part, b.data, b.len);
        part[i] ^= (uint8_t)(0x80u >> (i % 8u));
        rc = tl_points_decode(part, b.len, n, back, msg, sizeof msg);
        ck_assert(rc != TL_OK || memcmp(back, p, n * sizeof *p) != 0);
    }
    memcpy(part, b.data, b.len);
    part[b.len] = 0;
    ck_assert_int_eq(tl_points_decode(part, b.len + 1u, n, back, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    /* more points than coded, or fewer */
    ck_assert_int_ne(tl_points_decode(b.data, b.len, n + 1u, back, msg, sizeof msg), TL_OK);
    ck_assert_int_ne(tl_points_decode(b.data, b.len, n - 1u, back, msg, sizeof msg), TL_OK);
    part[0] = 7;
    ck_assert_int_eq(tl_points_decode(part, b.len, n, back, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    free(part);
    tl_codec_buf_free(&b);
    free(p);
    free(back);
}
END_TEST

START_TEST(test_arbitrary_bytes)
{
    uint8_t buf[400];
    tl_point_t out[64];
    char msg[128];
    uint32_t s = 17, t, i;
    for (t = 0; t < 3000; t++) {
        uint32_t n = rng(&s) % sizeof buf;
        for (i = 0; i < n; i++)
            buf[i] = (uint8_t)rng(&s);
        if (n > 1) {
            buf[0] = 1;
            buf[1] &= 3u;
        }
        (void)tl_points_decode(buf, n, rng(&s) % 64u, out, msg, sizeof msg);
    }
}
END_TEST

START_TEST(test_golden_bytes)
{
    const int32_t origin[3] = {100, -200, 1500};
    tl_point_t *p = make_points(PTS_GRID, 1000, 2, 11);
    tl_codec_buf_t b;
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_points_encode(p, 1000, origin, &b), TL_OK);
    ck_assert_msg(b.len == 1750u && fnv(b.data, b.len) == 0x47f6bf1f171f2e12ull, "%zu bytes, hash %016llx", b.len,
                  (unsigned long long)fnv(b.data, b.len));
    tl_codec_buf_free(&b);
    free(p);
}
END_TEST

TL_SUITE("codec_points", test_golomb_k, test_round_trips, test_sizes, test_damage, test_arbitrary_bytes,
         test_golden_bytes)
