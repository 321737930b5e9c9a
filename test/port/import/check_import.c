/*
 * The importer (port/import_*.c and its parsers): a generated folder and a
 * generated ROS 2 bag are imported and the log read back must hold exactly
 * the images written and exactly the points the pinhole geometry gives
 * (chosen so that every coordinate is a whole number of millimetres), the
 * poses, bumps and config; bad inputs must fail with messages that name
 * the file, line or topic. Also the building blocks: camera_info YAML,
 * mounting and transforms, the ground-plane fit, pose CSVs, candump lines,
 * the bumper CAN layout and SocketCAN frame decoding.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir */

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "travlearn/vehicle.h"
#include "travlearn/cdr.h"
#include "travlearn/import.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"
#include "travlearn/image.h"
#include "tl_check_tmp.h"

/* ------------------------------------------------------------------------ */
/* Fixture and file helpers                                                 */
/* ------------------------------------------------------------------------ */

static char tmpdir[256];

static void setup(void)
{
    tl_tmpdir_make(tmpdir, sizeof tmpdir, "tl_check_import");
}

static void teardown(void)
{
    tl_tmpdir_remove(tmpdir);
}

static const char *tpath(const char *fmt, const char *a)
{
    static char p[8][600];
    static int k = 0;
    char rel[300];
    k = (k + 1) % 8;
    snprintf(rel, sizeof rel, fmt, a);
    snprintf(p[k], sizeof p[k], "%s/%s", tmpdir, rel);
    return p[k];
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fputs(text, f) >= 0, 1);
    ck_assert_int_eq(fclose(f), 0);
}

static int exists(const char *path)
{
    return access(path, F_OK) == 0;
}

/* ------------------------------------------------------------------------ */
/* The generated scene                                                      */
/* ------------------------------------------------------------------------ */

#define W 64
#define H 48
#define NF 3

/* ROS intrinsics fx = fy = 100, cx = 31.5, cy = 23.5: the core's cx, cy
 * are 32 and 24 (pixel centres at u + 0.5), so the ray of pixel u has
 * X / Z = (2u - 63) / 200, a whole number of mm for depths that are
 * multiples of 200 mm. */
static const char *camera_yaml =
    "image_width: 64\n"
    "image_height: 48\n"
    "camera_name: test\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [100.0, 0.0, 31.5, 0.0, 100.0, 23.5, 0.0, 0.0, 1.0]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [0, 0, 0, 0, 0]\n";

static uint8_t color_px(uint32_t k, uint32_t u, uint32_t v, uint32_t c)
{
    switch (c) {
    case 0: return (uint8_t)((u * 5u + k * 40u) & 255u);
    case 1: return (uint8_t)((v * 7u + k) & 255u);
    default: return (uint8_t)((u * v + 3u * k + 1u) & 255u);
    }
}

/* Depth in mm: 0 (none) on a diagonal pattern, else 1.0 .. 2.8 m in steps
 * of 200 mm; some points end up high (obstacles), some low. */
static uint16_t depth_mm(uint32_t k, uint32_t u, uint32_t v)
{
    if ((u + v + k) % 11u == 0u) {
        return 0;
    }
    return (uint16_t)(1000u + 200u * ((u * 7u + v * 3u + k) % 10u));
}

static tl_img_t gen_color(uint32_t k)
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

static tl_img_t gen_depth(uint32_t k)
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
static tl_pose_t scene_pose(uint32_t k)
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
static uint32_t expected_points(uint32_t k, const tl_pose_t *pose, tl_point_t *pts)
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

static void write_folder(const char *dir, const char *const *stems, uint32_t n, int with_yaml)
{
    char p[700];
    uint32_t k;
    char msg[256];
    ck_assert_int_eq(mkdir(dir, 0700), 0);
    snprintf(p, sizeof p, "%s/color", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/depth", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    for (k = 0; k < n; k++) {
        tl_img_t c = gen_color(k), d = gen_depth(k);
        snprintf(p, sizeof p, "%s/color/%s.png", dir, stems[k]);
        ck_assert_int_eq(tl_img_write_png(p, &c, msg, sizeof msg), TL_OK);
        snprintf(p, sizeof p, "%s/depth/%s.png", dir, stems[k]);
        ck_assert_int_eq(tl_img_write_png(p, &d, msg, sizeof msg), TL_OK);
        tl_img_free(&c);
        tl_img_free(&d);
    }
    if (with_yaml) {
        snprintf(p, sizeof p, "%s/camera.yaml", dir);
        write_text(p, camera_yaml);
    }
}

static const char *const stems3[NF] = {"f000", "f001", "f002"};

static tl_mount_t level_mount(void)
{
    tl_mount_t m;
    memset(&m, 0, sizeof m);
    m.height_mm = 500;
    return m;
}

static void folder_opts(tl_import_folder_opts_t *o, const char *dir, const char *out,
                        const tl_mount_t *mount)
{
    static char yaml[700];
    memset(o, 0, sizeof *o);
    tl_import_common_default(&o->c);
    o->c.out_path = out;
    o->c.mount = mount;
    o->c.depth.step = 2;
    o->dir = dir;
    snprintf(yaml, sizeof yaml, "%s/camera.yaml", dir);
    o->camera_info = yaml;
    o->depth_scale = 1000.0;
}

/* Read the log back and compare every frame with the scene. */
static void check_log(const char *path, uint32_t n_frames, int with_poses,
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

/* ------------------------------------------------------------------------ */
/* Folder import                                                            */
/* ------------------------------------------------------------------------ */

static const char *poses_csv =
    "t,x,y,z,yaw\n"
    "# the scene's poses, at the frame times\n"
    "0.0,0.0,0.5,0.0,0.0\n"
    "0.1,1.0,0.5,0.0,1.5707963267948966\n"
    "0.2,2.0,0.5,0.0,3.141592653589793\n";

static const char *candump_log =
    "(0.000000) can0 0B0#00\n"
    "(0.050000) can0 0B0#01\n"
    "(0.060000) can0 123#DEADBEEF\n"
    "(0.150000) can0 0B0#11\n";

START_TEST(test_folder_roundtrip)
{
    const char *dir = tpath("%s", "scene");
    const char *out = tpath("%s", "out.mcap");
    const uint64_t times[NF] = {0, 100000000ull, 200000000ull};
    tl_import_folder_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    char msg[1024];
    write_folder(dir, stems3, NF, 1);
    write_text(tpath("%s", "poses.csv"), poses_csv);
    write_text(tpath("%s", "bumper.log"), candump_log);
    folder_opts(&o, dir, out, &m);
    o.poses_csv = tpath("%s", "poses.csv");
    o.candump = tpath("%s", "bumper.log");
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.frames, NF);
    ck_assert_uint_eq(res.can_frames, 4);
    ck_assert_uint_eq(res.bumps, 2);
    ck_assert_uint_ge(res.warnings, 1); /* the unknown CAN id */
    ck_assert_uint_gt(res.points_ground, 0);
    ck_assert_uint_gt(res.points_obstacle, 0);
    check_log(out, NF, 1, times);

    /* The CAN frames and bumps of each frame. */
    ck_assert_int_eq(tl_log_reader_open(&r, out, NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.n_can, 1);
    ck_assert_uint_eq(fr.frame.n_bumps, 0); /* the first bumper frame only sets levels */
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.n_can, 2);
    ck_assert_uint_eq(fr.can[1].id, 0x123);
    ck_assert_uint_eq(fr.can[1].dlc, 4);
    ck_assert_uint_eq(fr.can[1].data[0], 0xDE);
    ck_assert_uint_eq(fr.frame.n_bumps, 1);
    ck_assert_uint_eq(fr.frame.bumps[0].kind, TL_BUMP_PHYSICAL);
    ck_assert_uint_eq(fr.frame.bumps[0].side, TL_SIDE_LEFT);
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.n_can, 1);
    ck_assert_uint_eq(fr.frame.n_bumps, 1);
    ck_assert_uint_eq(fr.frame.bumps[0].kind, TL_BUMP_IR);
    ck_assert_uint_eq(fr.frame.bumps[0].side, TL_SIDE_CENTER);
    tl_log_reader_close(r);
}
END_TEST

START_TEST(test_folder_is_deterministic)
{
    const char *dir = tpath("%s", "scene");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    unsigned char *a, *b;
    size_t na, nb;
    char msg[1024];
    FILE *f;
    write_folder(dir, stems3, NF, 1);
    folder_opts(&o, dir, tpath("%s", "a.mcap"), &m);
    ck_assert_msg(tl_import_folder(&o, NULL, msg, sizeof msg) == TL_OK, "%s", msg);
    o.c.out_path = tpath("%s", "b.mcap");
    ck_assert_msg(tl_import_folder(&o, NULL, msg, sizeof msg) == TL_OK, "%s", msg);
    a = (unsigned char *)malloc(4u << 20);
    b = (unsigned char *)malloc(4u << 20);
    ck_assert_ptr_nonnull(a);
    ck_assert_ptr_nonnull(b);
    f = fopen(tpath("%s", "a.mcap"), "rb");
    ck_assert_ptr_nonnull(f);
    na = fread(a, 1, 4u << 20, f);
    fclose(f);
    f = fopen(tpath("%s", "b.mcap"), "rb");
    ck_assert_ptr_nonnull(f);
    nb = fread(b, 1, 4u << 20, f);
    fclose(f);
    ck_assert_uint_gt(na, 1000);
    ck_assert_uint_eq(na, nb);
    ck_assert_int_eq(memcmp(a, b, na), 0);
    free(a);
    free(b);
}
END_TEST

START_TEST(test_folder_stationary_and_name_times)
{
    /* Stems that are times in seconds give the frame times; no poses: the
     * vehicle stays at the origin, with a warning. */
    static const char *const stems[NF] = {"1436509052.249713", "1436509052.349713",
                                          "1436509052.5"};
    const uint64_t times[NF] = {1436509052249713000ull, 1436509052349713000ull,
                                1436509052500000000ull};
    const char *dir = tpath("%s", "timed");
    const char *out = tpath("%s", "t.mcap");
    tl_import_folder_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    write_folder(dir, stems, NF, 1);
    folder_opts(&o, dir, out, &m);
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_ge(res.warnings, 1);
    check_log(out, NF, 0, times);
}
END_TEST

/* A camera at a known mounting looking at flat ground with a box on it. */
static void write_ground_scene(const char *dir, double h, double pitch_deg, double roll_deg)
{
    const double pi = 3.14159265358979323846;
    double th = pitch_deg * pi / 180.0, ph = roll_deg * pi / 180.0;
    /* Up in the camera body frame, then in the optical frame. */
    double ub[3], n[3];
    tl_img_t d = gen_depth(0), c = gen_color(0);
    char p[700], msg[256];
    uint32_t u, v;
    ub[0] = -sin(th);
    ub[1] = sin(ph) * cos(th);
    ub[2] = cos(ph) * cos(th);
    n[0] = -ub[1];
    n[1] = -ub[2];
    n[2] = ub[0];
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            double rx = ((double)u + 0.5 - 32.0) / 100.0, ry = ((double)v + 0.5 - 24.0) / 100.0;
            double nr = n[0] * rx + n[1] * ry + n[2];
            double z = nr < -1e-6 ? -h / nr : 0.0;
            uint16_t mm = 0;
            if (z > 0.0 && z < 30.0) {
                mm = (uint16_t)(z * 1000.0 + 0.5);
            }
            if (u >= 40 && u < 52 && v >= 20 && v < 40) {
                mm = 2000; /* a box front: not ground */
            }
            memcpy(d.data + v * d.stride + u * 2, &mm, 2);
        }
    }
    ck_assert_int_eq(mkdir(dir, 0700), 0);
    snprintf(p, sizeof p, "%s/color", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/depth", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/color/a.png", dir);
    ck_assert_int_eq(tl_img_write_png(p, &c, msg, sizeof msg), TL_OK);
    snprintf(p, sizeof p, "%s/depth/a.png", dir);
    ck_assert_int_eq(tl_img_write_png(p, &d, msg, sizeof msg), TL_OK);
    snprintf(p, sizeof p, "%s/camera.yaml", dir);
    write_text(p, camera_yaml);
    tl_img_free(&d);
    tl_img_free(&c);
}

START_TEST(test_folder_ground_fit)
{
    const char *dir = tpath("%s", "ground");
    const char *out = tpath("%s", "g.mcap");
    tl_import_folder_opts_t o;
    tl_import_result_t res, res2;
    tl_log_reader_t *r = NULL;
    const tl_config_t *cfg;
    char msg[1024];
    FILE *info = tmpfile();
    char text[4096];
    size_t nt;
    ck_assert_ptr_nonnull(info);
    write_ground_scene(dir, 1.2, 10.0, 2.0);
    folder_opts(&o, dir, out, NULL);
    o.c.info = info;
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_int_eq(res.fitted, 1);
    /* Within a few mm and a tenth of a degree (depth is quantised to mm). */
    ck_assert_int_le(abs(res.fit.mount.height_mm - 1200), 5);
    ck_assert_int_le(abs((int16_t)res.fit.mount.pitch - (int16_t)TL_DEG(10)), 18);
    ck_assert_int_le(abs((int16_t)res.fit.mount.roll - (int16_t)364), 18); /* 2 degrees */
    ck_assert_uint_lt(res.fit.n_inliers, res.fit.n_samples); /* the box is left out */
    ck_assert_int_eq(tl_log_reader_open(&r, out, NULL), TL_OK);
    cfg = tl_log_config(r);
    ck_assert_int_eq(cfg->cam_height_mm, res.fit.mount.height_mm);
    ck_assert_uint_eq(cfg->cam_pitch, res.fit.mount.pitch);
    ck_assert_uint_eq(cfg->cam_roll, res.fit.mount.roll);
    tl_log_reader_close(r);
    /* What it found is printed. */
    rewind(info);
    nt = fread(text, 1, sizeof text - 1, info);
    text[nt] = '\0';
    fclose(info);
    ck_assert_ptr_nonnull(strstr(text, "ground fit: camera 1.2"));
    ck_assert_ptr_nonnull(strstr(text, "--mount height="));
    /* Deterministic: the same fit again. */
    o.c.info = NULL;
    o.c.out_path = tpath("%s", "g2.mcap");
    ck_assert_msg(tl_import_folder(&o, &res2, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_int_eq(memcmp(&res.fit.mount, &res2.fit.mount, sizeof res.fit.mount), 0);
    ck_assert(res.fit.rms_m == res2.fit.rms_m);
}
END_TEST

/* A 16x16 JPEG: red 200, green 16 y, blue 16 x (written once by OpenCV's
 * imencode, quality 80). */
static const unsigned char grad16_jpg[] = {
  0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10, 0x4a, 0x46, 0x49, 0x46, 0x00, 0x01,
  0x01, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0xff, 0xdb, 0x00, 0x43,
  0x00, 0x06, 0x04, 0x05, 0x06, 0x05, 0x04, 0x06, 0x06, 0x05, 0x06, 0x07,
  0x07, 0x06, 0x08, 0x0a, 0x10, 0x0a, 0x0a, 0x09, 0x09, 0x0a, 0x14, 0x0e,
  0x0f, 0x0c, 0x10, 0x17, 0x14, 0x18, 0x18, 0x17, 0x14, 0x16, 0x16, 0x1a,
  0x1d, 0x25, 0x1f, 0x1a, 0x1b, 0x23, 0x1c, 0x16, 0x16, 0x20, 0x2c, 0x20,
  0x23, 0x26, 0x27, 0x29, 0x2a, 0x29, 0x19, 0x1f, 0x2d, 0x30, 0x2d, 0x28,
  0x30, 0x25, 0x28, 0x29, 0x28, 0xff, 0xdb, 0x00, 0x43, 0x01, 0x07, 0x07,
  0x07, 0x0a, 0x08, 0x0a, 0x13, 0x0a, 0x0a, 0x13, 0x28, 0x1a, 0x16, 0x1a,
  0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28,
  0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28,
  0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28,
  0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28, 0x28,
  0x28, 0x28, 0xff, 0xc0, 0x00, 0x11, 0x08, 0x00, 0x10, 0x00, 0x10, 0x03,
  0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01, 0xff, 0xc4, 0x00,
  0x16, 0x00, 0x01, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x05, 0x06, 0x07, 0xff, 0xc4, 0x00,
  0x19, 0x10, 0x00, 0x01, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x06, 0x22, 0x31, 0xa1,
  0xff, 0xc4, 0x00, 0x15, 0x01, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x06, 0xff,
  0xc4, 0x00, 0x1a, 0x11, 0x00, 0x02, 0x02, 0x03, 0x00, 0x00, 0x00, 0x00,
  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x06, 0x03, 0x05,
  0x21, 0x32, 0x61, 0xff, 0xda, 0x00, 0x0c, 0x03, 0x01, 0x00, 0x02, 0x11,
  0x03, 0x11, 0x00, 0x3f, 0x00, 0x98, 0x4e, 0xdd, 0xa8, 0x60, 0xa2, 0x76,
  0xed, 0x43, 0x0d, 0x45, 0x3b, 0x76, 0xa1, 0x82, 0x69, 0xdb, 0xb5, 0x0c,
  0x00, 0xab, 0x79, 0xae, 0x4a, 0xe9, 0xd8, 0xfa, 0x7f, 0xff, 0xd9
};

START_TEST(test_folder_jpeg)
{
    /* A JPEG colour image is decoded (as tl_img_read decodes it, which is
     * deterministic) and stored as RGB8 with its native size. */
    const char *dir = tpath("%s", "jpg");
    const char *out = tpath("%s", "j.mcap");
    tl_import_folder_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    tl_img_t want, depth;
    char msg[1024];
    FILE *f;
    uint32_t y;
    ck_assert_int_eq(mkdir(dir, 0700), 0);
    ck_assert_int_eq(mkdir(tpath("%s", "jpg/color"), 0700), 0);
    ck_assert_int_eq(mkdir(tpath("%s", "jpg/depth"), 0700), 0);
    f = fopen(tpath("%s", "jpg/color/a.JPG"), "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(grad16_jpg, 1, sizeof grad16_jpg, f), sizeof grad16_jpg);
    fclose(f);
    depth = gen_depth(0);
    depth.width = 16;
    depth.height = 16;
    depth.stride = W * 2; /* the top-left 16x16 of the scene's depth */
    ck_assert_int_eq(tl_img_write_png(tpath("%s", "jpg/depth/a.png"), &depth, msg, sizeof msg),
                     TL_OK);
    tl_img_free(&depth);
    write_text(tpath("%s", "jpg/camera.yaml"),
               "image_width: 16\nimage_height: 16\nK: [20, 0, 7.5, 0, 20, 7.5, 0, 0, 1]\n");
    folder_opts(&o, dir, out, &m);
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.frames, 1);
    ck_assert_int_eq(tl_img_read(tpath("%s", "jpg/color/a.JPG"), 3, 1, 0, 0, &want, msg,
                                 sizeof msg), TL_OK);
    ck_assert_int_eq(tl_log_reader_open(&r, out, NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.frame.image.width, 16);
    ck_assert_uint_eq(fr.frame.image.height, 16);
    for (y = 0; y < 16; y++) {
        ck_assert_int_eq(memcmp(fr.frame.image.data + y * fr.frame.image.stride,
                                want.data + y * want.stride, 16 * 3), 0);
    }
    /* The gradient's red is constant (200) and its blue grows with x from
     * 0: the RGB order is kept. */
    ck_assert_uint_ge(fr.frame.image.data[0], 180);
    ck_assert_uint_le(fr.frame.image.data[2], 30);
    ck_assert_uint_gt(fr.frame.n_points, 0);
    tl_log_reader_close(r);
    tl_img_free(&want);
}
END_TEST

/* Run an import expected to fail; return its message. */
static const char *import_fails(tl_import_folder_opts_t *o, int want_rc)
{
    static char msg[2048];
    int rc = tl_import_folder(o, NULL, msg, sizeof msg);
    ck_assert_msg(rc < 0, "import succeeded, expected failure");
    if (want_rc != 0) {
        ck_assert_msg(rc == want_rc, "rc %d, expected %d: %s", rc, want_rc, msg);
    }
    ck_assert_msg(!exists(o->c.out_path), "a failed import left %s behind", o->c.out_path);
    return msg;
}

START_TEST(test_folder_missing_depth)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    ck_assert_int_eq(unlink(tpath("%s", "s/depth/f001.png")), 0);
    folder_opts(&o, dir, tpath("%s", "o.mcap"), &m);
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "missing depth"));
    ck_assert_ptr_nonnull(strstr(msg, "color/f001.png"));
    ck_assert_ptr_nonnull(strstr(msg, "depth/f001.png"));
}
END_TEST

START_TEST(test_folder_size_mismatch)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    tl_img_t small;
    char emsg[256];
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    /* Depth of f002 at half size. */
    memset(&small, 0, sizeof small);
    small.width = 32;
    small.height = 24;
    small.channels = 1;
    small.depth_bytes = 2;
    small.stride = 64;
    small.data = (uint8_t *)calloc(64, 24);
    ck_assert_ptr_nonnull(small.data);
    ck_assert_int_eq(tl_img_write_png(tpath("%s", "s/depth/f002.png"), &small, emsg, sizeof emsg),
                     TL_OK);
    free(small.data);
    folder_opts(&o, dir, tpath("%s", "o.mcap"), &m);
    msg = import_fails(&o, TL_ERR_IMAGE_SIZE);
    ck_assert_ptr_nonnull(strstr(msg, "size mismatch"));
    ck_assert_ptr_nonnull(strstr(msg, "color/f002.png is 64x48"));
    ck_assert_ptr_nonnull(strstr(msg, "depth/f002.png is 32x24"));
}
END_TEST

START_TEST(test_folder_bad_yaml)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    const char *msg;
    write_folder(dir, stems3, NF, 0);
    write_text(tpath("%s", "s/camera.yaml"),
               "image_width: 64\n"
               "image_height: 48\n"
               "camera_matrix:\n"
               "  rows: 3\n"
               "  cols: 3\n"
               "  data: [100.0, 0.0, 31.5, 0.0, 1OO.0, 23.5, 0.0, 0.0, 1.0]\n");
    folder_opts(&o, dir, tpath("%s", "o.mcap"), &m);
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "camera.yaml:6: camera_matrix.data: item 5 '1OO.0' is not "
                                      "a number"));
    write_text(tpath("%s", "s/camera.yaml"), "image_width: 64\nimage_height: [48\n");
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "camera.yaml:2: image_height: '[' opened on line 2 is never "
                                      "closed"));
    write_text(tpath("%s", "s/camera.yaml"), "image_width: 64\nimage_height: 48\n");
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "no camera_matrix.data"));
    ck_assert_int_eq(unlink(tpath("%s", "s/camera.yaml")), 0);
    msg = import_fails(&o, TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "camera.yaml: cannot open"));
}
END_TEST

START_TEST(test_folder_unreadable_and_too_large)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    tl_img_t big;
    char emsg[256];
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    write_text(tpath("%s", "s/color/f001.png"), "not a png");
    folder_opts(&o, dir, tpath("%s", "o.mcap"), &m);
    msg = import_fails(&o, TL_ERR_FORMAT);
    ck_assert_ptr_nonnull(strstr(msg, "color/f001.png: not a PNG or JPEG"));

    /* A colour image beyond the build's capacity. */
    memset(&big, 0, sizeof big);
    big.width = TL_MAX_IMAGE_W + 1;
    big.height = 16;
    big.channels = 3;
    big.depth_bytes = 1;
    big.stride = big.width * 3;
    big.data = (uint8_t *)calloc(big.stride, big.height);
    ck_assert_ptr_nonnull(big.data);
    ck_assert_int_eq(tl_img_write_png(tpath("%s", "s/color/f001.png"), &big, emsg, sizeof emsg),
                     TL_OK);
    free(big.data);
    msg = import_fails(&o, TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "color/f001.png"));
    ck_assert_ptr_nonnull(strstr(msg, "x16, larger than the limit"));
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_IMAGE_W"));

    /* A colour image of another size than the camera's. */
    big.width = 60;
    big.stride = 180;
    big.data = (uint8_t *)calloc(big.stride, big.height);
    ck_assert_ptr_nonnull(big.data);
    ck_assert_int_eq(tl_img_write_png(tpath("%s", "s/color/f001.png"), &big, emsg, sizeof emsg),
                     TL_OK);
    free(big.data);
    msg = import_fails(&o, TL_ERR_IMAGE_SIZE);
    ck_assert_ptr_nonnull(strstr(msg, "color/f001.png is 60x16"));
}
END_TEST

START_TEST(test_folder_other_bad_inputs)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    folder_opts(&o, dir, tpath("%s", "o.mcap"), &m);

    o.depth_scale = 0.0;
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "--depth-scale"));
    o.depth_scale = 1000.0;

    write_text(tpath("%s", "bad.csv"), "t,x,y,z,yaw\n0.0,0,0,0,0\n0.1,1,x,0,0\n");
    o.poses_csv = tpath("%s", "bad.csv");
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "bad.csv:3: y 'x' is not a number"));
    o.poses_csv = NULL;

    /* The bumper frame with the wrong length. */
    write_text(tpath("%s", "bad.log"), "(0.000000) can0 0B0#00\n(0.050000) can0 0B0#0100\n");
    o.candump = tpath("%s", "bad.log");
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "bad.log:2: bumper CAN frame 0xB0 has 2 data bytes"));
    write_text(tpath("%s", "bad.log"), "(0.000000) can0 0B0#00\n(0.05) can0 XYZ#00\n");
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "bad.log:2: bad CAN id 'XYZ'"));
    o.candump = NULL;

    /* No colour images at all. */
    ck_assert_int_eq(system("true"), 0);
    {
        char cmd[800];
        snprintf(cmd, sizeof cmd, "rm -f '%s'/s/color/*", tmpdir);
        ck_assert_int_eq(system(cmd), 0);
    }
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "no colour images"));

    o.dir = tpath("%s", "nonexistent");
    msg = import_fails(&o, TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "nonexistent/color: cannot open folder"));
}
END_TEST

/* ------------------------------------------------------------------------ */
/* ROS 2 bag import                                                         */
/* ------------------------------------------------------------------------ */

typedef struct {
    tl_mcap_writer_t *w;
    tl_cdr_writer_t cdr;
    uint32_t seq;
} bag_t;

static uint16_t bag_channel(bag_t *b, const char *type, const char *topic)
{
    uint16_t sid, cid;
    const char *def = "# a definition (not read by the importer)\n";
    ck_assert_int_eq(tl_mcap_writer_add_schema(b->w, type, "ros2msg", def, strlen(def), &sid),
                     TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(b->w, sid, topic, "cdr", NULL, 0, &cid),
                     TL_MCAP_OK);
    return cid;
}

/* compression: "" (uncompressed), or "zstd" as rosbag2 records by default */
static void bag_open_c(bag_t *b, const char *path, const char *compression)
{
    tl_mcap_writer_options_t wo;
    char err[256];
    memset(b, 0, sizeof *b);
    tl_mcap_writer_options_default(&wo);
    wo.profile = "ros2";
    wo.library = "check_import";
    wo.compression = compression;
    ck_assert_msg(tl_mcap_writer_open(&b->w, path, &wo, err, sizeof err) == TL_MCAP_OK, "%s",
                  err);
}

static void bag_open(bag_t *b, const char *path)
{
    bag_open_c(b, path, "");
}

static void bag_put(bag_t *b, uint16_t ch, uint64_t t)
{
    ck_assert_int_eq(tl_cdr_writer_status(&b->cdr), 0);
    ck_assert_int_eq(tl_mcap_writer_write_message(b->w, ch, b->seq++, t, t, b->cdr.buf,
                                                  b->cdr.len), TL_MCAP_OK);
}

static void bag_close(bag_t *b)
{
    ck_assert_int_eq(tl_mcap_writer_close(b->w), TL_MCAP_OK);
    tl_cdr_writer_free(&b->cdr);
}

static void put_header(tl_cdr_writer_t *w, uint64_t t, const char *frame)
{
    tl_cdr_put_i32(w, (int32_t)(t / 1000000000u));
    tl_cdr_put_u32(w, (uint32_t)(t % 1000000000u));
    tl_cdr_put_string(w, frame);
}

/* sensor_msgs/Image of frame k: rgb8, bgr8, 16UC1 (mm) or 32FC1 (m). */
static void put_image(bag_t *b, uint16_t ch, uint64_t t, uint32_t k, const char *enc)
{
    tl_cdr_writer_t *w = &b->cdr;
    uint32_t u, v, bpp = strcmp(enc, "32FC1") == 0 ? 4u : (strcmp(enc, "16UC1") == 0 ||
                                                          strcmp(enc, "mono16") == 0) ? 2u : 3u;
    uint32_t step = W * bpp + 4; /* rows padded: step must be honoured */
    uint8_t *d;
    tl_cdr_writer_begin(w);
    put_header(w, t, "camera");
    tl_cdr_put_u32(w, H);
    tl_cdr_put_u32(w, W);
    tl_cdr_put_string(w, enc);
    tl_cdr_put_u8(w, 0);
    tl_cdr_put_u32(w, step);
    tl_cdr_put_seq_len(w, (size_t)step * H);
    d = tl_cdr_put_space(w, (size_t)step * H);
    ck_assert_ptr_nonnull(d);
    memset(d, 0xEE, (size_t)step * H);
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            uint8_t *p = d + v * step + u * bpp;
            if (bpp == 3) {
                int bgr = strcmp(enc, "bgr8") == 0;
                p[0] = color_px(k, u, v, bgr ? 2u : 0u);
                p[1] = color_px(k, u, v, 1);
                p[2] = color_px(k, u, v, bgr ? 0u : 2u);
            } else if (bpp == 2) {
                uint16_t mm = depth_mm(k, u, v);
                p[0] = (uint8_t)(mm & 0xFF);
                p[1] = (uint8_t)(mm >> 8);
            } else {
                uint16_t mm = depth_mm(k, u, v);
                float m = mm == 0 ? (v % 2 ? 0.0f / 0.0f : 0.0f) : (float)mm / 1000.0f;
                uint32_t bits;
                memcpy(&bits, &m, 4);
                p[0] = (uint8_t)bits;
                p[1] = (uint8_t)(bits >> 8);
                p[2] = (uint8_t)(bits >> 16);
                p[3] = (uint8_t)(bits >> 24);
            }
        }
    }
    bag_put(b, ch, t);
}

static void put_camera_info(bag_t *b, uint16_t ch, uint64_t t, uint32_t w_px)
{
    static const double k[9] = {100, 0, 31.5, 0, 100, 23.5, 0, 0, 1};
    tl_cdr_writer_t *w = &b->cdr;
    int i;
    tl_cdr_writer_begin(w);
    put_header(w, t, "camera");
    tl_cdr_put_u32(w, H);
    tl_cdr_put_u32(w, w_px);
    tl_cdr_put_string(w, "plumb_bob");
    tl_cdr_put_seq_len(w, 5);
    for (i = 0; i < 5; i++) {
        tl_cdr_put_f64(w, 0.0);
    }
    for (i = 0; i < 9; i++) {
        tl_cdr_put_f64(w, k[i]);
    }
    for (i = 0; i < 9; i++) {
        tl_cdr_put_f64(w, i % 4 == 0 ? 1.0 : 0.0);
    }
    for (i = 0; i < 12; i++) {
        tl_cdr_put_f64(w, i < 3 ? k[i] : (i >= 4 && i < 7 ? k[i - 1] : (i == 10 ? 1.0 : 0.0)));
    }
    tl_cdr_put_u32(w, 0);
    tl_cdr_put_u32(w, 0);
    for (i = 0; i < 4; i++) {
        tl_cdr_put_u32(w, 0);
    }
    tl_cdr_put_bool(w, 0);
    bag_put(b, ch, t);
}

static void put_odometry(bag_t *b, uint16_t ch, uint64_t t, uint32_t k)
{
    /* The scene's pose k: yaw k * 90 degrees as a quaternion. */
    static const double qz[3] = {0.0, 0.70710678118654752, 1.0};
    static const double qw[3] = {1.0, 0.70710678118654752, 0.0};
    tl_cdr_writer_t *w = &b->cdr;
    int i;
    tl_cdr_writer_begin(w);
    put_header(w, t, "odom");
    tl_cdr_put_string(w, "base_link");
    tl_cdr_put_f64(w, (double)k);
    tl_cdr_put_f64(w, 0.5);
    tl_cdr_put_f64(w, 0.0);
    tl_cdr_put_f64(w, 0.0);
    tl_cdr_put_f64(w, 0.0);
    tl_cdr_put_f64(w, qz[k]);
    tl_cdr_put_f64(w, qw[k]);
    for (i = 0; i < 36 + 6 + 36; i++) {
        tl_cdr_put_f64(w, 0.0);
    }
    bag_put(b, ch, t);
}

#define T0 1700000000000000000ull
#define DT 100000000ull

/* A bag in the layout of `ros2 bag record -s mcap` with the scene:
 * colour at T0 + k DT, depth 10 ms later, odometry at every 50 ms. */
static void write_bag_c(const char *path, const char *color_enc, const char *depth_enc,
                        int with_odom, uint32_t info_width, const char *compression)
{
    bag_t b;
    uint16_t c_img, c_depth, c_info, c_odom = 0, c_other;
    uint32_t k;
    bag_open_c(&b, path, compression);
    c_other = bag_channel(&b, "std_msgs/msg/String", "/rosout_like");
    c_img = bag_channel(&b, "sensor_msgs/msg/Image", "/camera/color/image_raw");
    c_depth = bag_channel(&b, "sensor_msgs/msg/Image", "/camera/depth/image_rect_raw");
    c_info = bag_channel(&b, "sensor_msgs/msg/CameraInfo", "/camera/color/camera_info");
    if (with_odom) {
        c_odom = bag_channel(&b, "nav_msgs/msg/Odometry", "/odom");
    }
    for (k = 0; k < NF; k++) {
        uint64_t t = T0 + k * DT;
        tl_cdr_writer_begin(&b.cdr);
        tl_cdr_put_string(&b.cdr, "hello");
        bag_put(&b, c_other, t);
        put_camera_info(&b, c_info, t, info_width);
        if (with_odom) {
            put_odometry(&b, c_odom, t, k);
        }
        put_image(&b, c_img, t, k, color_enc);
        put_image(&b, c_depth, t + 10000000ull, k, depth_enc);
        ck_assert_int_eq(tl_mcap_writer_flush_chunk(b.w), TL_MCAP_OK);
    }
    bag_close(&b);
}

static void write_bag(const char *path, const char *color_enc, const char *depth_enc,
                      int with_odom, uint32_t info_width)
{
    write_bag_c(path, color_enc, depth_enc, with_odom, info_width, "");
}

static void bag_opts(tl_import_bag_opts_t *o, const char *bag, const char *out,
                     const tl_mount_t *m)
{
    memset(o, 0, sizeof *o);
    tl_import_common_default(&o->c);
    o->c.out_path = out;
    o->c.mount = m;
    o->c.depth.step = 2;
    o->bag = bag;
}

START_TEST(test_bag_roundtrip)
{
    static const char *const variants[3][2] = {
        {"rgb8", "16UC1"}, {"bgr8", "32FC1"}, {"rgb8", "mono16"}};
    const uint64_t times[NF] = {T0, T0 + DT, T0 + 2 * DT};
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    int i;
    for (i = 0; i < 3; i++) {
        const char *bag = tpath("%s", "in.mcap");
        const char *out = tpath("%s", "out.mcap");
        write_bag(bag, variants[i][0], variants[i][1], 1, W);
        bag_opts(&o, bag, out, &m);
        ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s/%s: %s",
                      variants[i][0], variants[i][1], msg);
        ck_assert_uint_eq(res.frames, NF);
        check_log(out, NF, 1, times);
        ck_assert_int_eq(unlink(bag), 0);
        ck_assert_int_eq(unlink(out), 0);
    }
}
END_TEST

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    unsigned char *d = (unsigned char *)malloc(8u << 20);
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(d);
    *n = fread(d, 1, 8u << 20, f);
    ck_assert_int_eq(fclose(f), 0);
    return d;
}

/* rosbag2 compresses chunks with zstd by default: such a bag (and an lz4
 * one) imports to the very log the uncompressed bag gives. */
START_TEST(test_bag_compressed)
{
    static const char *const codecs[2] = {"zstd", "lz4"};
    const uint64_t times[NF] = {T0, T0 + DT, T0 + 2 * DT};
    char bag[1024], plain_out[1024], out[1024], msg[1024];
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    unsigned char *a, *b;
    size_t na, nb, bag_plain, bag_packed;
    int i;
    snprintf(bag, sizeof bag, "%s", tpath("%s", "in.mcap"));
    snprintf(plain_out, sizeof plain_out, "%s", tpath("%s", "plain_out.mcap"));
    write_bag(bag, "rgb8", "16UC1", 1, W);
    free(slurp(bag, &bag_plain));
    bag_opts(&o, bag, plain_out, &m);
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.frames, NF);
    a = slurp(plain_out, &na);
    ck_assert_uint_gt(na, 1000);
    for (i = 0; i < 2; i++) {
        if (!tl_mcap_compression_supported(codecs[i])) {
            printf("TL_SKIP: built without %s\n", codecs[i]);
            continue;
        }
        /* same bag path: the log may name its source */
        write_bag_c(bag, "rgb8", "16UC1", 1, W, codecs[i]);
        free(slurp(bag, &bag_packed));
        ck_assert_msg(bag_packed < bag_plain, "%s bag of %lu bytes, plain %lu", codecs[i],
                      (unsigned long)bag_packed, (unsigned long)bag_plain);
        snprintf(out, sizeof out, "%s", tpath("%s_out.mcap", codecs[i]));
        bag_opts(&o, bag, out, &m);
        ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s: %s", codecs[i],
                      msg);
        ck_assert_uint_eq(res.frames, NF);
        check_log(out, NF, 1, times);
        b = slurp(out, &nb);
        ck_assert_uint_eq(na, nb);
        ck_assert_msg(memcmp(a, b, na) == 0, "%s: the log differs from the uncompressed bag's",
                      codecs[i]);
        free(b);
        ck_assert_int_eq(unlink(out), 0);
    }
    free(a);
    ck_assert_int_eq(unlink(plain_out), 0);
    ck_assert_int_eq(unlink(bag), 0);
}
END_TEST

START_TEST(test_bag_topics_named_and_stationary)
{
    const uint64_t times[NF] = {T0, T0 + DT, T0 + 2 * DT};
    const char *bag = tpath("%s", "in.mcap");
    const char *out = tpath("%s", "out.mcap");
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    write_bag(bag, "rgb8", "16UC1", 0, W);
    bag_opts(&o, bag, out, &m);
    o.color_topic = "/camera/color/image_raw";
    o.depth_topic = "/camera/depth/image_rect_raw";
    o.info_topic = "/camera/color/camera_info";
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_ge(res.warnings, 1); /* no pose topic */
    check_log(out, NF, 0, times);
    /* A named topic of the wrong type, a missing one. */
    o.color_topic = "/camera/color/camera_info";
    ck_assert_int_lt(tl_import_bag(&o, &res, msg, sizeof msg), 0);
    ck_assert_ptr_nonnull(strstr(msg, "is sensor_msgs/msg/CameraInfo, not a colour image"));
    o.color_topic = "/nope";
    ck_assert_int_lt(tl_import_bag(&o, &res, msg, sizeof msg), 0);
    ck_assert_ptr_nonnull(strstr(msg, "no topic /nope"));
    ck_assert(!exists(out) || unlink(out) == 0);
}
END_TEST

START_TEST(test_bag_bad_inputs)
{
    const char *bag = tpath("%s", "in.mcap");
    const char *out = tpath("%s", "out.mcap");
    tl_import_bag_opts_t o;
    tl_mount_t m = level_mount();
    bag_t b;
    uint16_t ch;
    char msg[1024];

    /* A bag without images. */
    bag_open(&b, bag);
    ch = bag_channel(&b, "nav_msgs/msg/Odometry", "/odom");
    put_odometry(&b, ch, T0, 0);
    bag_close(&b);
    bag_opts(&o, bag, out, &m);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "the bag has no images"));
    ck_assert_ptr_nonnull(strstr(msg, "/odom (nav_msgs/msg/Odometry)"));
    ck_assert(!exists(out));

    /* Not an MCAP file. */
    write_text(bag, "SQLite format 3\n");
    ck_assert_int_lt(tl_import_bag(&o, NULL, msg, sizeof msg), 0);
    ck_assert_ptr_nonnull(strstr(msg, "not an MCAP file"));

    /* Images, but only colour. */
    bag_open(&b, bag);
    ch = bag_channel(&b, "sensor_msgs/msg/Image", "/image");
    put_image(&b, ch, T0, 0, "rgb8");
    bag_close(&b);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "no depth image"));

    /* Two colour topics: which one? */
    bag_open(&b, bag);
    ch = bag_channel(&b, "sensor_msgs/msg/Image", "/left");
    put_image(&b, ch, T0, 0, "rgb8");
    ch = bag_channel(&b, "sensor_msgs/msg/Image", "/right");
    put_image(&b, ch, T0, 0, "bgr8");
    bag_close(&b);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "several colour image"));
    ck_assert_ptr_nonnull(strstr(msg, "/left, /right"));
    ck_assert_ptr_nonnull(strstr(msg, "--color-topic"));

    /* Camera info of another size than the images. */
    write_bag(bag, "rgb8", "16UC1", 1, W - 2);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_IMAGE_SIZE);
    ck_assert_ptr_nonnull(strstr(msg, "size mismatch"));
    ck_assert_ptr_nonnull(strstr(msg, "/camera/color/image_raw message 1 is 64x48"));
    ck_assert(!exists(out));

    /* A bag that does not exist. */
    o.bag = tpath("%s", "missing.mcap");
    ck_assert_int_lt(tl_import_bag(&o, NULL, msg, sizeof msg), 0);
    ck_assert_ptr_nonnull(strstr(msg, "missing.mcap"));
}
END_TEST

static void put_can(bag_t *b, uint16_t ch, uint64_t t, uint32_t id, uint8_t dlc, uint8_t d0)
{
    tl_cdr_writer_t *w = &b->cdr;
    uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    data[0] = d0;
    tl_cdr_writer_begin(w);
    put_header(w, t, "can");
    tl_cdr_put_u32(w, id);
    tl_cdr_put_bool(w, 0);
    tl_cdr_put_bool(w, 0);
    tl_cdr_put_bool(w, 0);
    tl_cdr_put_u8(w, dlc);
    tl_cdr_put_raw(w, data, 8);
    bag_put(b, ch, t);
}

START_TEST(test_bag_bumper_can)
{
    const char *bag = tpath("%s", "in.mcap");
    const char *out = tpath("%s", "out.mcap");
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    bag_t b;
    uint16_t c_img, c_depth, c_info, c_can;
    uint32_t k;
    char msg[1024];
    bag_open(&b, bag);
    c_img = bag_channel(&b, "sensor_msgs/msg/Image", "/cam/image");
    c_depth = bag_channel(&b, "sensor_msgs/msg/Image", "/cam/depth");
    c_info = bag_channel(&b, "sensor_msgs/msg/CameraInfo", "/cam/camera_info");
    c_can = bag_channel(&b, "can_msgs/msg/Frame", "/vehicle/bumper_can");
    put_can(&b, c_can, T0 - 1000, 0x0B0, 1, 0x00);
    for (k = 0; k < NF; k++) {
        uint64_t t = T0 + k * DT;
        put_camera_info(&b, c_info, t, W);
        put_image(&b, c_img, t, k, "rgb8");
        put_image(&b, c_depth, t, k, "16UC1");
        if (k == 0) {
            put_can(&b, c_can, t + DT / 2, 0x0B0, 1, 0x04); /* phys right, in frame 1 */
        }
    }
    put_can(&b, c_can, T0 + 5 * DT, 0x0B0, 1, 0x00); /* after the last image */
    bag_close(&b);
    bag_opts(&o, bag, out, &m);
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.can_frames, 2);
    ck_assert_uint_eq(res.bumps, 1);
    ck_assert_int_eq(tl_log_reader_open(&r, out, NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.n_can, 1);
    ck_assert_uint_eq(fr.frame.n_bumps, 0);
    ck_assert_int_eq(tl_log_read_frame(r, &fr), 1);
    ck_assert_uint_eq(fr.n_can, 1);
    ck_assert_uint_eq(fr.can[0].t_ns, T0 + DT / 2);
    ck_assert_uint_eq(fr.frame.n_bumps, 1);
    ck_assert_uint_eq(fr.frame.bumps[0].side, TL_SIDE_RIGHT);
    tl_log_reader_close(r);
}
END_TEST

START_TEST(test_bag_depth_pairing)
{
    /* Depth stamps far from the colour ones: every colour frame is
     * skipped and the import says why. */
    const char *bag = tpath("%s", "in.mcap");
    tl_import_bag_opts_t o;
    tl_mount_t m = level_mount();
    char msg[1024];
    write_bag(bag, "rgb8", "16UC1", 1, W);
    bag_opts(&o, bag, tpath("%s", "out.mcap"), &m);
    o.max_dt = 0.005; /* depth is 10 ms after colour */
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "has a depth image"));
    o.max_dt = 0.011;
    ck_assert_msg(tl_import_bag(&o, NULL, msg, sizeof msg) == TL_OK, "%s", msg);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Building blocks                                                          */
/* ------------------------------------------------------------------------ */

START_TEST(test_numbers_and_angles)
{
    uint64_t ns = 0;
    uint16_t r = 1, p = 1, y = 1;
    double d;
    ck_assert_int_eq(tl_round_i32(2.5), 3);
    ck_assert_int_eq(tl_round_i32(-2.5), -3);
    ck_assert_int_eq(tl_round_i32(0.49999999999999994), 0);
    ck_assert_int_eq(tl_round_i32(1e12), INT32_MAX);
    ck_assert_uint_eq(tl_deg_to_angle(90.0), 16384);
    ck_assert_uint_eq(tl_deg_to_angle(-90.0), 49152);
    ck_assert_uint_eq(tl_deg_to_angle(360.0), 0);
    ck_assert_uint_eq(tl_rad_to_angle(3.141592653589793), 32768);
    ck_assert_uint_eq(tl_rad_to_angle(-1.5707963267948966), 49152);
    ck_assert(tl_angle_to_deg(49152) == -90.0);
    ck_assert_int_eq(tl_parse_seconds_ns("1436509052.249713", 17, &ns), TL_OK);
    ck_assert_uint_eq(ns, 1436509052249713000ull);
    ck_assert_int_eq(tl_parse_seconds_ns("12", 2, &ns), TL_OK);
    ck_assert_uint_eq(ns, 12000000000ull);
    ck_assert_int_eq(tl_parse_seconds_ns("0.0000000011", 12, &ns), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_seconds_ns("-1.0", 4, &ns), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_seconds_ns(".5", 2, &ns), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_seconds_ns("99999999999999999999", 20, &ns), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_double("1.5e3", 5, &d), TL_OK);
    ck_assert(d == 1500.0);
    ck_assert_int_eq(tl_parse_double("nan", 3, &d), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_double("1.5x", 4, &d), TL_ERR_INPUT);
    ck_assert_int_eq(tl_parse_double("", 0, &d), TL_ERR_INPUT);
    /* Quaternions: identity, 90 degrees of yaw, 10 degrees of pitch. */
    ck_assert_int_eq(tl_quat_to_rpy(0, 0, 0, 1, &r, &p, &y), TL_OK);
    ck_assert_uint_eq(r, 0);
    ck_assert_uint_eq(p, 0);
    ck_assert_uint_eq(y, 0);
    ck_assert_int_eq(tl_quat_to_rpy(0, 0, 0.70710678118654752, 0.70710678118654752, &r, &p, &y),
                     TL_OK);
    ck_assert_int_le(abs((int)y - 16384), 1);
    ck_assert_int_eq(tl_quat_to_rpy(0, sin(5.0 * 3.14159265358979323846 / 180.0), 0,
                                    cos(5.0 * 3.14159265358979323846 / 180.0), &r, &p, &y),
                     TL_OK);
    ck_assert_int_le(abs((int)p - (int)TL_DEG(10)), 2);
    ck_assert_int_eq(tl_quat_to_rpy(0, 0, 0, 0, &r, &p, &y), TL_ERR_INPUT);
}
END_TEST

START_TEST(test_camera_info_formats)
{
    tl_camera_info_t ci;
    tl_config_t cfg;
    char msg[1024];
    static const char *ros2 =
        "header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: cam\n"
        "height: 240\nwidth: 320\ndistortion_model: plumb_bob\n"
        "d: [0.1, -0.2, 0.0, 0.0, 0.0]\n"
        "k:\n- 160.0\n- 0.0\n- 159.5\n- 0.0\n- 161.0\n- 119.5\n- 0.0\n- 0.0\n- 1.0\n"
        "roi:\n  x_offset: 0\n  do_rectify: false\n";
    static const char *opencv =
        "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\n"
        "camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d,\n"
        "   data: [ 160., 0., 159.5, 0., 160., 119.5, 0., 0., 1. ] }\n";
    ck_assert_int_eq(tl_camera_info_parse(ros2, strlen(ros2), "r2.yaml", &ci, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(ci.width, 320);
    ck_assert_uint_eq(ci.height, 240);
    ck_assert(ci.fx == 160.0 && ci.fy == 161.0 && ci.cx == 159.5 && ci.cy == 119.5);
    ck_assert_int_eq(ci.distortion_nonzero, 1);
    ck_assert_ptr_nonnull(strstr(msg, "distortion"));
    ck_assert_ptr_nonnull(strstr(msg, "ignored"));
    ck_assert_int_eq(tl_camera_info_parse(opencv, strlen(opencv), "cv.yaml", &ci, msg,
                                          sizeof msg), TL_OK);
    ck_assert(ci.fx == 160.0 && ci.cx == 159.5);
    ck_assert_str_eq(msg, "");
    tl_config_default(&cfg);
    ck_assert_int_eq(tl_camera_info_to_config(&ci, &cfg, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(cfg.fx_milli, 160000);
    ck_assert_int_eq(cfg.cx_milli, 160000); /* ROS 159.5 is the core's 160.0 */
    ck_assert_int_eq(cfg.cy_milli, 120000);
    ci.width = TL_MAX_IMAGE_W + 1;
    ck_assert_int_eq(tl_camera_info_to_config(&ci, &cfg, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_IMAGE_W"));
}
END_TEST

START_TEST(test_camera_info_errors)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"image_width: 64\n\timage_height: 48\n", "x.yaml:2: tab in indentation"},
        {"image_width: 64\nimage_height 48\n", "x.yaml:2: expected 'key: value'"},
        {"image_width: 6x4\n", "x.yaml:1: image_width: '6x4' is not a whole number"},
        {"image_height: 48\n", "x.yaml: no image_width"},
        {"image_width: 64\nimage_height: 48\nK: [1, 0, 0, 0, 1, 0, 0, 0]\n",
         "x.yaml:3: K: expected 9 numbers, found 8"},
        {"image_width: 64\nimage_height: 48\nK: [1, 0, 0, 0, 1, 0, 0, 0, 2]\n",
         "x.yaml:3: K: not a camera matrix"},
        {"image_width: 64\nimage_width: 65\n",
         "x.yaml:2: image_width: key repeated (first at line 1)"},
        {"image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 4\n",
         "x.yaml:4: camera_matrix.rows: the camera matrix must have 3 rows"},
        {"- 1\n", "x.yaml:1: list item '-' without a key above it"},
        {"a: &x 1\n", "x.yaml:1: a: anchors, aliases and block scalars are not supported"},
        {"a: [1, 2] 3\n", "x.yaml:1: a: unexpected text after the closing bracket"},
        {"a: \"open\n", "x.yaml:1: a: unterminated quoted value"},
    };
    size_t i;
    tl_camera_info_t ci;
    char msg[1024];
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = tl_camera_info_parse(cases[i].text, strlen(cases[i].text), "x.yaml", &ci, msg,
                                      sizeof msg);
        ck_assert_msg(rc == TL_ERR_INPUT, "case %u: rc %d", (unsigned)i, rc);
        ck_assert_msg(strstr(msg, cases[i].want) != NULL, "case %u: '%s' lacks '%s'",
                      (unsigned)i, msg, cases[i].want);
    }
}
END_TEST

START_TEST(test_mount_and_transform)
{
    tl_mount_t m;
    char msg[512];
    const double s5 = sin(5.0 * 3.14159265358979323846 / 180.0);
    const double c5 = cos(5.0 * 3.14159265358979323846 / 180.0);
    char spec[256];
    ck_assert_int_eq(tl_mount_parse("height=1.2,pitch=10,roll=-2,forward=0.3", &m, msg,
                                    sizeof msg), TL_OK);
    ck_assert_int_eq(m.height_mm, 1200);
    ck_assert_uint_eq(m.pitch, TL_DEG(10));
    ck_assert_uint_eq(m.roll, (uint16_t)(65536 - 364));
    ck_assert_int_eq(m.forward_mm, 300);
    ck_assert_int_eq(tl_mount_parse("pitch=10", &m, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "height"));
    ck_assert_int_eq(tl_mount_parse("height=1,tilt=3", &m, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "unknown key 'tilt'"));
    ck_assert_int_eq(tl_mount_parse("height=1,pitch=95", &m, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_mount_parse("height=x", &m, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_mount_parse("height=-1", &m, msg, sizeof msg), TL_ERR_INPUT);
    /* A quaternion: 10 degrees of pitch, 1.1 m up, 0.2 m forward. */
    snprintf(spec, sizeof spec, "0.2 0 1.1 0 %.17g 0 %.17g", s5, c5);
    ck_assert_int_eq(tl_transform_parse(spec, &m, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(m.height_mm, 1100);
    ck_assert_int_eq(m.forward_mm, 200);
    ck_assert_int_le(abs((int)m.pitch - (int)TL_DEG(10)), 2);
    ck_assert_str_eq(msg, "");
    /* The same as a 3x4 matrix (Ry(10 deg)). */
    snprintf(spec, sizeof spec, "%.17g,0,%.17g,0.2, 0,1,0,0, %.17g,0,%.17g,1.1",
             c5 * c5 - s5 * s5, 2 * s5 * c5, -2 * s5 * c5, c5 * c5 - s5 * s5);
    ck_assert_int_eq(tl_transform_parse(spec, &m, msg, sizeof msg), TL_OK);
    ck_assert_int_le(abs((int)m.pitch - (int)TL_DEG(10)), 2);
    /* An optical frame (z forward) is not a forward-looking body frame. */
    ck_assert_int_eq(tl_transform_parse("0 0 1 -0.5 0.5 -0.5 0.5", &m, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "optical frame"));
    ck_assert_int_eq(tl_transform_parse("1 2 3", &m, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "got 3"));
    ck_assert_int_eq(tl_transform_parse("2,0,0,0, 0,1,0,0, 0,0,1,1", &m, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "not a rotation"));
}
END_TEST

START_TEST(test_depth_points)
{
    /* Pitch and heading that are not right angles, checked against an
     * independent double computation (to within rounding). */
    tl_config_t cfg;
    tl_pose_t pose;
    tl_depth_view_t d;
    tl_depth_opts_t o;
    tl_point_t pts[256];
    uint16_t raw[8 * 4];
    float fr[8 * 4];
    uint32_t n, i;
    char msg[256];
    const double pi = 3.14159265358979323846;
    tl_config_default(&cfg);
    cfg.image_width = 16;
    cfg.image_height = 16;
    cfg.cam_pitch = TL_DEG(15);
    cfg.cam_height_mm = 1300;
    cfg.cam_forward_mm = 250;
    memset(&pose, 0, sizeof pose);
    pose.x_mm = 5000;
    pose.y_mm = -3000;
    pose.z_mm = 100;
    pose.heading = TL_DEG(30);
    for (i = 0; i < 32; i++) {
        raw[i] = (uint16_t)(i == 5 ? 0 : 1000 + 97 * i);
    }
    memset(&d, 0, sizeof d);
    d.width = 16;
    d.height = 16;
    d.stride = 0; /* set below */
    d.kind = TL_DEPTH_U16;
    d.units_per_metre = 1000.0;
    {
        /* A 16x16 image: only the first two rows hold depth. */
        static uint16_t img[16 * 16];
        memset(img, 0, sizeof img);
        memcpy(img, raw, sizeof raw);
        d.data = (const uint8_t *)img;
        d.stride = 32;
        tl_depth_opts_default(&o);
        o.step = 1;
        ck_assert_int_eq(tl_depth_to_points(&d, &cfg, &pose, &o, NULL, pts, 256, &n, msg,
                                            sizeof msg), TL_OK);
        ck_assert_uint_eq(n, 31);
        for (i = 0; i < n; i++) {
            uint32_t u = pts[i].u, v = pts[i].v;
            double z = (double)img[v * 16 + u] / 1000.0;
            double x = ((double)u + 0.5 - 160.0) / 160.0 * z, y = ((double)v + 0.5 - 120.0) /
                                                                   160.0 * z;
            double bx = z, by = -x, bz = -y;
            double th = (double)cfg.cam_pitch * 2 * pi / 65536.0;
            double vx = cos(th) * bx + sin(th) * bz + 0.25;
            double vy = by;
            double vz = -sin(th) * bx + cos(th) * bz + 1.3;
            double h = (double)pose.heading * 2 * pi / 65536.0;
            double wx = 5.0 + cos(h) * vx - sin(h) * vy;
            double wy = -3.0 + sin(h) * vx + cos(h) * vy;
            double wz = 0.1 + vz;
            /* The core's Q16 sines are within 1/65536: a few mm at 4 m. */
            ck_assert_int_le(abs(pts[i].x_mm - (int32_t)lround(wx * 1000)), 3);
            ck_assert_int_le(abs(pts[i].y_mm - (int32_t)lround(wy * 1000)), 3);
            ck_assert_int_le(abs(pts[i].z_mm - (int32_t)lround(wz * 1000)), 3);
            ck_assert_uint_eq(pts[i].label, TL_LABEL_NONE);
        }
        /* Depth limits and a too-small buffer. */
        o.min_depth_m = 1.5;
        o.max_depth_m = 2.5;
        ck_assert_int_eq(tl_depth_to_points(&d, &cfg, &pose, &o, NULL, pts, 256, &n, msg,
                                            sizeof msg), TL_OK);
        for (i = 0; i < n; i++) {
            uint16_t mm = img[pts[i].v * 16 + pts[i].u];
            ck_assert(mm >= 1500 && mm <= 2500);
        }
        ck_assert_int_eq(tl_depth_to_points(&d, &cfg, &pose, &o, NULL, pts, 8, &n, msg,
                                            sizeof msg), TL_ERR_INPUT);
        d.width = 15;
        ck_assert_int_eq(tl_depth_to_points(&d, &cfg, &pose, &o, NULL, pts, 256, &n, msg,
                                            sizeof msg), TL_ERR_IMAGE_SIZE);
    }
    /* Float depth: NaN, infinity, negative and zero are no depth. */
    for (i = 0; i < 8; i++) {
        fr[i] = 1.0f + (float)i;
    }
    fr[1] = 0.0f / 0.0f;
    fr[2] = 1.0f / 0.0f;
    fr[3] = -2.0f;
    fr[4] = 0.0f;
    memset(&d, 0, sizeof d);
    d.width = 8;
    d.height = 1;
    d.stride = 32;
    d.kind = TL_DEPTH_F32;
    d.data = (const uint8_t *)fr;
    ck_assert(tl_depth_at(&d, 0, 0) == 1.0);
    ck_assert(tl_depth_at(&d, 1, 0) == 0.0);
    ck_assert(tl_depth_at(&d, 2, 0) == 0.0);
    ck_assert(tl_depth_at(&d, 3, 0) == 0.0);
    ck_assert(tl_depth_at(&d, 4, 0) == 0.0);
    ck_assert(tl_depth_at(&d, 7, 0) == 8.0);
    ck_assert(tl_depth_at(&d, 8, 0) == 0.0); /* outside */
    ck_assert_uint_eq(tl_depth_max_points(64, 48, 2), 32 * 24);
    ck_assert_uint_eq(tl_depth_max_points(65, 49, 4), 16 * 12);
}
END_TEST

START_TEST(test_ground_fit_fails_clearly)
{
    /* A wall: no ground below the camera. */
    static uint16_t wall[64 * 48];
    tl_depth_view_t d;
    tl_config_t cfg;
    tl_ground_fit_t fit;
    char msg[512];
    size_t i;
    for (i = 0; i < 64 * 48; i++) {
        wall[i] = 3000;
    }
    tl_config_default(&cfg);
    cfg.image_width = 64;
    cfg.image_height = 48;
    memset(&d, 0, sizeof d);
    d.width = 64;
    d.height = 48;
    d.stride = 128;
    d.kind = TL_DEPTH_U16;
    d.units_per_metre = 1000.0;
    d.data = (const uint8_t *)wall;
    ck_assert_int_eq(tl_ground_fit(&d, 1, &cfg, NULL, &fit, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "--mount"));
    memset(wall, 0, sizeof wall);
    ck_assert_int_eq(tl_ground_fit(&d, 1, &cfg, NULL, &fit, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "only 0 depth points"));
}
END_TEST

START_TEST(test_pose_csv)
{
    tl_pose_track_t t;
    tl_pose_t p;
    uint64_t gap;
    char msg[512];
    static const char *csv =
        "# poses\n"
        "1.0, 0.0, 0.0, 0.0, 3.0\n"
        "\n"
        "2.0, 10.0, -4.0, 1.0, -3.0\r\n";
    memset(&t, 0, sizeof t);
    ck_assert_int_eq(tl_pose_csv_parse(csv, strlen(csv), "p.csv", &t, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(t.n, 2);
    ck_assert_uint_eq(t.s[1].t_ns, 2000000000ull);
    ck_assert_int_eq(t.s[1].x_mm, 10000);
    ck_assert_int_eq(t.s[1].y_mm, -4000);
    /* Half way: positions halve, the heading takes the short way across
     * +-pi (3 rad and -3 rad are 0.28 rad apart through pi). */
    ck_assert_int_eq(tl_pose_track_at(&t, 1500000000ull, TL_POSE_LINEAR, &p, &gap), TL_OK);
    ck_assert_int_eq(p.x_mm, 5000);
    ck_assert_int_eq(p.y_mm, -2000);
    ck_assert_int_eq(p.z_mm, 500);
    ck_assert_int_le(abs((int)p.heading - 32768), 2);
    ck_assert_uint_eq(gap, 500000000ull);
    ck_assert_int_eq(tl_pose_track_at(&t, 1400000000ull, TL_POSE_NEAREST, &p, &gap), TL_OK);
    ck_assert_int_eq(p.x_mm, 0);
    ck_assert_int_eq(tl_pose_track_at(&t, 9000000000ull, TL_POSE_LINEAR, &p, &gap), TL_OK);
    ck_assert_int_eq(p.x_mm, 10000);
    ck_assert_uint_eq(gap, 7000000000ull);
    tl_pose_track_free(&t);
    {
        static const struct {
            const char *text, *want;
        } bad[] = {
            {"t,x,y,z,heading\n", "p.csv:1: header column 5 is 'heading', expected 'yaw'"},
            {"1,2,3\n", "p.csv:1: expected 5 fields t,x,y,z,yaw, found 3"},
            {"1,0,0,0,0\n1,0,0,0,0\n", "p.csv:2: time 1 does not increase"},
            {"x1,0,0,0,0\n", "p.csv:1: header column 1 is 'x1', expected 't'"},
            {"1,0,0,0,0\n-2,0,0,0,0\n", "p.csv:2: t '-2' is not a time"},
            {"1,3e9,0,0,0\n", "p.csv:1: x = 3e+09 m is more than 2000 km"},
            {"# nothing\n", "p.csv: no poses"},
        };
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            memset(&t, 0, sizeof t);
            ck_assert_int_eq(tl_pose_csv_parse(bad[i].text, strlen(bad[i].text), "p.csv", &t, msg,
                                               sizeof msg), TL_ERR_INPUT);
            ck_assert_msg(strstr(msg, bad[i].want) != NULL, "'%s' lacks '%s'", msg,
                          bad[i].want);
            tl_pose_track_free(&t);
        }
    }
}
END_TEST

START_TEST(test_candump_lines)
{
    tl_can_frame_t f;
    char iface[16], err[256];
    const char *l;
    l = "(1436509052.249713) can0 123#DEADBEEF";
    ck_assert_int_eq(tl_candump_parse_line(l, strlen(l), &f, iface, sizeof iface, err,
                                           sizeof err), TL_OK);
    ck_assert_uint_eq(f.t_ns, 1436509052249713000ull);
    ck_assert_str_eq(iface, "can0");
    ck_assert_uint_eq(f.id, 0x123);
    ck_assert_uint_eq(f.dlc, 4);
    ck_assert_uint_eq(f.data[3], 0xEF);
    ck_assert_uint_eq(f.is_extended, 0);
    l = "  (1.5) vcan1 1F334455#01.02.03 R ";
    ck_assert_int_eq(tl_candump_parse_line(l, strlen(l), &f, NULL, 0, err, sizeof err), TL_OK);
    ck_assert_uint_eq(f.id, 0x1F334455);
    ck_assert_uint_eq(f.is_extended, 1);
    ck_assert_uint_eq(f.dlc, 3);
    l = "(2.0) can0 7FF#R3";
    ck_assert_int_eq(tl_candump_parse_line(l, strlen(l), &f, NULL, 0, err, sizeof err), TL_OK);
    ck_assert_uint_eq(f.is_rtr, 1);
    ck_assert_uint_eq(f.dlc, 3);
    l = "(2.0) can0 20000080#0000000000000000";
    ck_assert_int_eq(tl_candump_parse_line(l, strlen(l), &f, NULL, 0, err, sizeof err), TL_OK);
    ck_assert_uint_eq(f.is_error, 1);
    ck_assert_uint_eq(f.id, 0x80);
    l = "(2.0) can0 123#";
    ck_assert_int_eq(tl_candump_parse_line(l, strlen(l), &f, NULL, 0, err, sizeof err), TL_OK);
    ck_assert_uint_eq(f.dlc, 0);
    {
        static const struct {
            const char *line, *want;
            int rc;
        } bad[] = {
            {"can0 123#00", "expected '(timestamp)", TL_ERR_INPUT},
            {"(1.0 can0 123#00", "no closing ')'", TL_ERR_INPUT},
            {"(abc) can0 123#00", "bad timestamp 'abc'", TL_ERR_INPUT},
            {"(1.0) can0 1234#00", "bad CAN id '1234'", TL_ERR_INPUT},
            {"(1.0) can0 800#00", "standard CAN id 800 is above 7FF", TL_ERR_INPUT},
            {"(1.0) can0 123#0", "bad data '0'", TL_ERR_INPUT},
            {"(1.0) can0 123#0011223344556677889", "more than 8 data bytes", TL_ERR_INPUT},
            {"(1.0) can0 123##10011", "CAN FD", TL_ERR_UNSUPPORTED},
            {"(1.0) can0 123 00", "has no '#'", TL_ERR_INPUT},
            {"(1.0) can0 123#00 extra", "unexpected text 'extra'", TL_ERR_INPUT},
            {"(1.0) can0", "expected an interface name and a frame", TL_ERR_INPUT},
        };
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            int rc = tl_candump_parse_line(bad[i].line, strlen(bad[i].line), &f, NULL, 0, err,
                                           sizeof err);
            ck_assert_msg(rc == bad[i].rc, "'%s': rc %d", bad[i].line, rc);
            ck_assert_msg(strstr(err, bad[i].want) != NULL, "'%s': '%s' lacks '%s'", bad[i].line,
                          err, bad[i].want);
        }
    }
    {
        tl_can_log_t log;
        char msg[512];
        static const char *text = "# candump\n(1.0) can0 123#00\n\n(0.5) can0 123#00\n";
        memset(&log, 0, sizeof log);
        ck_assert_int_eq(tl_candump_parse(text, strlen(text), "c.log", &log, msg, sizeof msg),
                         TL_ERR_INPUT);
        ck_assert_ptr_nonnull(strstr(msg, "c.log:4: timestamp goes backwards"));
        tl_can_log_free(&log);
    }
}
END_TEST

START_TEST(test_bumper_layout_and_mapping)
{
    tl_bumper_layout_t l;
    tl_bumper_state_t st;
    tl_can_frame_t f;
    tl_bump_t b[TL_BUMPS_PER_FRAME_MAX];
    uint32_t n;
    char msg[256];
    tl_bumper_layout_default(&l);
    memset(&st, 0, sizeof st);
    memset(&f, 0, sizeof f);
    f.id = 0x0B0;
    f.dlc = 1;
    f.data[0] = 0x05; /* already pressed when the log starts: levels only */
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(n, 0);
    f.data[0] = 0x07; /* phys centre pressed */
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(n, 1);
    ck_assert_uint_eq(b[0].kind, TL_BUMP_PHYSICAL);
    ck_assert_uint_eq(b[0].side, TL_SIDE_CENTER);
    f.data[0] = 0x00;
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    f.data[0] = 0x3F; /* everything at once */
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(n, 6);
    ck_assert_uint_eq(b[5].kind, TL_BUMP_IR);
    ck_assert_uint_eq(b[5].side, TL_SIDE_RIGHT);
    f.data[0] = 0x40; /* a reserved bit */
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "bits that are no input"));
    f.dlc = 2;
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "has 2 data bytes, the layout expects 1"));
    f.id = 0x321;
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), 1);
    ck_assert_ptr_nonnull(strstr(msg, "unknown id 0x321"));
    f.id = 0x0B0;
    f.is_rtr = 1;
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), 1);
    f.is_rtr = 0;
    f.is_error = 1;
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), 1);

    /* A custom layout: event frames, extended id, two bytes. */
    ck_assert_int_eq(tl_bumper_layout_parse("id=0x18FF0010,ext=1,dlc=2,edge=0,strict=0,"
                                            "phys_left=1.7,ir_right=none", &l, msg, sizeof msg),
                     TL_OK);
    memset(&st, 0, sizeof st);
    memset(&f, 0, sizeof f);
    f.id = 0x18FF0010;
    f.is_extended = 1;
    f.dlc = 2;
    f.data[1] = 0x80;
    f.data[0] = 0x20; /* ir_right's old bit: no longer an input */
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(n, 1);
    ck_assert_uint_eq(b[0].side, TL_SIDE_LEFT);
    ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(n, 1); /* event mode: every frame is a hit */
    tl_bumper_layout_default(&l);
    ck_assert_int_eq(tl_bumper_layout_parse("id=0x900", &l, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "needs ext=1"));
    tl_bumper_layout_default(&l);
    ck_assert_int_eq(tl_bumper_layout_parse("phys_left=1.0", &l, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "byte 1 but dlc is 1"));
    tl_bumper_layout_default(&l);
    ck_assert_int_eq(tl_bumper_layout_parse("ir_left=0.0", &l, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "share bit 0.0"));
    ck_assert_int_eq(tl_bumper_layout_parse("colour=red", &l, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "unknown key 'colour'"));
}
END_TEST

START_TEST(test_socketcan)
{
    tl_can_frame_t f, g;
    uint8_t raw[16];
    tl_socketcan_t *s = NULL;
    char msg[512];
    int rc;
    memset(&f, 0, sizeof f);
    f.id = 0x1ABCDEF;
    f.is_extended = 1;
    f.dlc = 3;
    f.data[0] = 1;
    f.data[1] = 2;
    f.data[2] = 3;
    tl_socketcan_encode(&f, raw);
    ck_assert_int_eq(tl_socketcan_decode(raw, 16, 42, &g), TL_OK);
    ck_assert_uint_eq(g.t_ns, 42);
    ck_assert_uint_eq(g.id, 0x1ABCDEF);
    ck_assert_uint_eq(g.is_extended, 1);
    ck_assert_uint_eq(g.dlc, 3);
    ck_assert_uint_eq(g.data[2], 3);
    f.is_extended = 0;
    f.id = 0x7FF;
    f.is_rtr = 1;
    tl_socketcan_encode(&f, raw);
    ck_assert_int_eq(tl_socketcan_decode(raw, 16, 0, &g), TL_OK);
    ck_assert_uint_eq(g.id, 0x7FF);
    ck_assert_uint_eq(g.is_rtr, 1);
    ck_assert_uint_eq(g.data[0], 0); /* a remote request carries no data */
    raw[4] = 9;
    ck_assert_int_eq(tl_socketcan_decode(raw, 16, 0, &g), TL_ERR_INPUT);
    ck_assert_int_eq(tl_socketcan_decode(raw, 8, 0, &g), TL_ERR_INPUT);
    /* No such interface here (and on this kind of machine no CAN at all):
     * a clear error either way, never a crash. */
    rc = tl_socketcan_open(&s, "tlnocan0", msg, sizeof msg);
    ck_assert_int_lt(rc, 0);
    ck_assert_ptr_null(s);
    ck_assert_msg(strstr(msg, "SocketCAN") != NULL || strstr(msg, "tlnocan0") != NULL, "%s",
                  msg);
    ck_assert_int_eq(tl_socketcan_open(&s, "a-name-longer-than-ifnamsiz", msg, sizeof msg),
                     TL_ERR_INPUT);
    tl_socketcan_close(NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("import");
    TCase *blocks = tcase_create("blocks");
    TCase *folder = tcase_create("folder");
    TCase *bag = tcase_create("bag");
    SRunner *sr;
    int failed;
    tcase_set_timeout(blocks, 120);
    tcase_set_timeout(folder, 300);
    tcase_set_timeout(bag, 300);
    tcase_add_checked_fixture(folder, setup, teardown);
    tcase_add_checked_fixture(bag, setup, teardown);
    tcase_add_test(blocks, test_numbers_and_angles);
    tcase_add_test(blocks, test_camera_info_formats);
    tcase_add_test(blocks, test_camera_info_errors);
    tcase_add_test(blocks, test_mount_and_transform);
    tcase_add_test(blocks, test_depth_points);
    tcase_add_test(blocks, test_ground_fit_fails_clearly);
    tcase_add_test(blocks, test_pose_csv);
    tcase_add_test(blocks, test_candump_lines);
    tcase_add_test(blocks, test_bumper_layout_and_mapping);
    tcase_add_test(blocks, test_socketcan);
    tcase_add_test(folder, test_folder_roundtrip);
    tcase_add_test(folder, test_folder_is_deterministic);
    tcase_add_test(folder, test_folder_stationary_and_name_times);
    tcase_add_test(folder, test_folder_ground_fit);
    tcase_add_test(folder, test_folder_jpeg);
    tcase_add_test(folder, test_folder_missing_depth);
    tcase_add_test(folder, test_folder_size_mismatch);
    tcase_add_test(folder, test_folder_bad_yaml);
    tcase_add_test(folder, test_folder_unreadable_and_too_large);
    tcase_add_test(folder, test_folder_other_bad_inputs);
    tcase_add_test(bag, test_bag_roundtrip);
    tcase_add_test(bag, test_bag_compressed);
    tcase_add_test(bag, test_bag_topics_named_and_stationary);
    tcase_add_test(bag, test_bag_bad_inputs);
    tcase_add_test(bag, test_bag_depth_pairing);
    tcase_add_test(bag, test_bag_bumper_can);
    suite_add_tcase(s, blocks);
    suite_add_tcase(s, folder);
    suite_add_tcase(s, bag);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
