/*
 * What the import suites (check_import_*.c) share: a scratch directory per
 * test with paths in it, the generated scene (colour and depth images of
 * frame k, its poses, the points the pinhole geometry gives for it, chosen
 * so that every coordinate is a whole number of millimetres), reading a log
 * back against the scene, and the runner. The includer defines
 * _POSIX_C_SOURCE 200809L (mkdtemp, mkdir) before any system header.
 */
#ifndef TL_IMPORT_CHECK_H
#define TL_IMPORT_CHECK_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tl_check.h"
#include "tl_check_tmp.h"
#include "travlearn/cdr.h"
#include "travlearn/image.h"
#include "travlearn/import.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"
#include "travlearn/vehicle.h"

/* ------------------------------------------------------------------------ */
/* Fixture and file helpers                                                 */
/* ------------------------------------------------------------------------ */

static char tmpdir[256];

static inline void setup(void)
{
    tl_tmpdir_make(tmpdir, sizeof tmpdir, "tl_check_import");
}

static inline void teardown(void)
{
    tl_tmpdir_remove(tmpdir);
}

static inline const char *tpath(const char *fmt, const char *a)
{
    static char p[8][600];
    static int k = 0;
    char rel[300];
    k = (k + 1) % 8;
    snprintf(rel, sizeof rel, fmt, a);
    snprintf(p[k], sizeof p[k], "%s/%s", tmpdir, rel);
    return p[k];
}

static inline void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fputs(text, f) >= 0, 1);
    ck_assert_int_eq(fclose(f), 0);
}

static inline int exists(const char *path)
{
    return access(path, F_OK) == 0;
}

/* ------------------------------------------------------------------------ */
/* The generated scene                                                      */
/* ------------------------------------------------------------------------ */

#define W 64
#define H 48
#define NF 3

static inline uint8_t color_px(uint32_t k, uint32_t u, uint32_t v, uint32_t c)
{
    switch (c) {
    case 0: return (uint8_t)((u * 5u + k * 40u) & 255u);
    case 1: return (uint8_t)((v * 7u + k) & 255u);
    default: return (uint8_t)((u * v + 3u * k + 1u) & 255u);
    }
}

/* Depth in mm: 0 (none) on a diagonal pattern, else 1.0 .. 2.8 m in steps
 * of 200 mm; some points end up high (obstacles), some low. */
static inline uint16_t depth_mm(uint32_t k, uint32_t u, uint32_t v)
{
    if ((u + v + k) % 11u == 0u) {
        return 0;
    }
    return (uint16_t)(1000u + 200u * ((u * 7u + v * 3u + k) % 10u));
}

static inline tl_img_t gen_color(uint32_t k)
{
    tl_img_t im;
    uint32_t u, v, c;
    memset(&im, 0, sizeof im);
    im.width = W;
    im.height = H;
    im.channels = 3;
    im.depth_bytes = 1;
    im.stride = W * 3;
    im.data = (uint8_t *)malloc(W * 3 * H);
    ck_assert_ptr_nonnull(im.data);
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            for (c = 0; c < 3; c++) {
                im.data[v * W * 3 + u * 3 + c] = color_px(k, u, v, c);
            }
        }
    }
    return im;
}

static inline tl_img_t gen_depth(uint32_t k)
{
    tl_img_t im;
    uint32_t u, v;
    memset(&im, 0, sizeof im);
    im.width = W;
    im.height = H;
    im.channels = 1;
    im.depth_bytes = 2;
    im.stride = W * 2;
    im.data = (uint8_t *)malloc(W * 2 * H);
    ck_assert_ptr_nonnull(im.data);
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            uint16_t d = depth_mm(k, u, v);
            memcpy(im.data + v * W * 2 + u * 2, &d, 2);
        }
    }
    return im;
}

/* The poses of the scene: x 0, 1, 2 m; y 0.5 m; heading east, north, west. */
static inline tl_pose_t scene_pose(uint32_t k)
{
    tl_pose_t p;
    memset(&p, 0, sizeof p);
    p.x_mm = (int32_t)(1000 * k);
    p.y_mm = 500;
    p.z_mm = 0;
    p.heading = (uint16_t)(16384u * k);
    return p;
}

/* The points the importer must produce for frame k, by exact integer
 * arithmetic (camera 0.5 m up, level, at the vehicle origin; step 2). */
static inline uint32_t expected_points(uint32_t k, const tl_pose_t *pose, tl_point_t *pts)
{
    int32_t c = tl_cos_q16(pose->heading), s = tl_sin_q16(pose->heading);
    uint32_t u, v, n = 0;
    /* The scene uses right angles only, where the core's trig is exact. */
    ck_assert(c == 0 || c == 65536 || c == -65536);
    ck_assert(s == 0 || s == 65536 || s == -65536);
    for (v = 1; v < H; v += 2) {
        for (u = 1; u < W; u += 2) {
            int64_t d = depth_mm(k, u, v), x, y, fwd, left, up;
            if (d == 0) {
                continue;
            }
            x = (2 * (int64_t)u - 63) * d / 200;
            y = (2 * (int64_t)v - 47) * d / 200;
            ck_assert_int_eq((2 * (int64_t)u - 63) * d % 200, 0);
            fwd = d;
            left = -x;
            up = 500 - y;
            memset(&pts[n], 0, sizeof pts[n]);
            pts[n].x_mm = (int32_t)(pose->x_mm + (c * fwd - s * left) / 65536);
            pts[n].y_mm = (int32_t)(pose->y_mm + (s * fwd + c * left) / 65536);
            pts[n].z_mm = (int32_t)(pose->z_mm + up);
            pts[n].u = (uint16_t)u;
            pts[n].v = (uint16_t)v;
            n++;
        }
    }
    return n;
}
static inline tl_mount_t level_mount(void)
{
    tl_mount_t m;
    memset(&m, 0, sizeof m);
    m.height_mm = 500;
    return m;
}

/* Read the log back and compare every frame with the scene. */
static inline void check_log(const char *path, uint32_t n_frames, int with_poses,
                      const uint64_t *times_ns)
{
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    const tl_config_t *cfg;
    tl_labeler_t *lab = (tl_labeler_t *)malloc(sizeof *lab);
    tl_point_t *exp = (tl_point_t *)malloc(W * H * sizeof *exp);
    uint32_t k;
    ck_assert_ptr_nonnull(lab);
    ck_assert_ptr_nonnull(exp);
    ck_assert_int_eq(tl_log_reader_open(&r, path, NULL), TL_OK);
    cfg = tl_log_config(r);
    ck_assert_uint_eq(cfg->image_width, W);
    ck_assert_uint_eq(cfg->image_height, H);
    ck_assert_int_eq(cfg->fx_milli, 100000);
    ck_assert_int_eq(cfg->fy_milli, 100000);
    ck_assert_int_eq(cfg->cx_milli, 32000);
    ck_assert_int_eq(cfg->cy_milli, 24000);
    ck_assert_int_eq(cfg->cam_height_mm, 500);
    ck_assert_uint_eq(cfg->cam_pitch, 0);
    ck_assert_uint_eq(cfg->cam_roll, 0);
    {
        /* Everything else is tl_config_default. */
        tl_config_t d;
        tl_config_default(&d);
        ck_assert_uint_eq(cfg->min_points, d.min_points);
        ck_assert_uint_eq(cfg->window, d.window);
        ck_assert_int_eq(cfg->label_obstacle_height_mm, d.label_obstacle_height_mm);
    }
    tl_labeler_init(lab);
    for (k = 0; k < n_frames; k++) {
        tl_img_t c = gen_color(k);
        tl_pose_t pose;
        uint32_t n, i;
        ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
        ck_assert_uint_eq(fr.index, k);
        ck_assert_uint_eq(fr.frame.t_ns, times_ns[k]);
        /* The image, exactly. */
        ck_assert_uint_eq(fr.frame.image.width, W);
        ck_assert_uint_eq(fr.frame.image.height, H);
        for (i = 0; i < H; i++) {
            ck_assert_int_eq(memcmp(fr.frame.image.data + i * fr.frame.image.stride,
                                    c.data + i * c.stride, W * 3), 0);
        }
        tl_img_free(&c);
        /* The pose, exactly. */
        if (with_poses) {
            pose = scene_pose(k);
        } else {
            memset(&pose, 0, sizeof pose);
        }
        ck_assert_int_eq(fr.frame.pose.x_mm, pose.x_mm);
        ck_assert_int_eq(fr.frame.pose.y_mm, pose.y_mm);
        ck_assert_int_eq(fr.frame.pose.z_mm, pose.z_mm);
        ck_assert_uint_eq(fr.frame.pose.heading, pose.heading);
        /* The points, exactly, labelled as the core's labeller does. */
        n = expected_points(k, &pose, exp);
        ck_assert_int_eq(tl_label_points(lab, cfg, &pose, exp, n), TL_OK);
        ck_assert_uint_eq(fr.frame.n_points, n);
        for (i = 0; i < n; i++) {
            const tl_point_t *a = &fr.frame.points[i], *e = &exp[i];
            if (a->x_mm != e->x_mm || a->y_mm != e->y_mm || a->z_mm != e->z_mm || a->u != e->u ||
                a->v != e->v || a->label != e->label) {
                ck_abort_msg("frame %u point %u (u %u v %u): got (%d, %d, %d) label %u, "
                             "expected (%d, %d, %d) label %u", k, i, e->u, e->v, a->x_mm,
                             a->y_mm, a->z_mm, a->label, e->x_mm, e->y_mm, e->z_mm, e->label);
            }
        }
    }
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 0);
    tl_log_reader_close(r);
    free(lab);
    free(exp);
}

/* main() of a suite: the tests in one test case, timeout_s each; with_tmpdir:
 * each test runs in a fresh scratch directory (setup, teardown). */
static inline int import_check_run(const char *name, int with_tmpdir, double timeout_s,
                                   const TTest *const *tests, size_t n)
{
    Suite *s = suite_create("import");
    TCase *tc = tcase_create(name);
    size_t i;
    tcase_set_timeout(tc, timeout_s);
    if (with_tmpdir) {
        tcase_add_checked_fixture(tc, setup, teardown);
    }
    for (i = 0; i < n; i++) {
        _tcase_add_test(tc, tests[i], 0, 0, 0, 1);
    }
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}

#define IMPORT_SUITE(name, with_tmpdir, timeout_s, ...)                                  \
    int main(void)                                                                       \
    {                                                                                    \
        const TTest *tests[] = {__VA_ARGS__};                                            \
        return import_check_run(name, with_tmpdir, timeout_s, tests,                     \
                                sizeof tests / sizeof tests[0]);                         \
    }

#endif /* TL_IMPORT_CHECK_H */
