/*
 * The folder importer (import_folder.c): a generated folder of PNG (and
 * JPEG) images with a camera_info YAML, poses CSV and candump log is
 * imported and the log read back must hold exactly the images, poses and
 * points of the scene; the ground-plane fit without a mounting; bad inputs
 * fail with messages that name the file or line.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir, open_memstream */

#include "import_check.h"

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

/* An import expected to fail whose output exists already (or is an
 * input): it must still be there. */
static const char *import_fails_keeping(tl_import_folder_opts_t *o, int want_rc)
{
    static char msg[2048];
    int rc = tl_import_folder(o, NULL, msg, sizeof msg);
    ck_assert_msg(rc == want_rc, "rc %d, expected %d: %s", rc, want_rc, msg);
    ck_assert_msg(exists(o->c.out_path), "a failed import removed %s", o->c.out_path);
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

/* A depth image at half the scene's size (32x24), at path. */
static void write_half_depth(const char *path)
{
    tl_img_t small;
    char emsg[256];
    memset(&small, 0, sizeof small);
    small.width = 32;
    small.height = 24;
    small.channels = 1;
    small.depth_bytes = 2;
    small.stride = 64;
    small.data = (uint8_t *)calloc(64, 24);
    ck_assert_ptr_nonnull(small.data);
    ck_assert_int_eq(tl_img_write_png(path, &small, emsg, sizeof emsg), TL_OK);
    free(small.data);
}

START_TEST(test_folder_size_mismatch)
{
    const char *dir = tpath("%s", "s");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    /* Depth of f002 at half size. */
    write_half_depth(tpath("%s", "s/depth/f002.png"));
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

static int same_bytes(const char *a, const char *b)
{
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", a, b);
    return system(cmd) == 0;
}

/* The output policy (issue 13 defects 1 and 6): the output is none of the
 * inputs (the YAML, an image, also through a link), and an import that
 * fails after frames were written leaves the old log whole and no partial
 * file; the defect 8 range message for the depth scale. */
START_TEST(test_folder_output_policy)
{
    const char *dir = tpath("%s", "s");
    const char *out = tpath("%s", "o.mcap");
    tl_import_folder_opts_t o;
    tl_mount_t m = level_mount();
    char emsg[256], cmd[800];
    const char *msg;
    write_folder(dir, stems3, NF, 1);
    snprintf(cmd, sizeof cmd, "cp -r '%s' '%s/orig'", dir, tmpdir);
    ck_assert_int_eq(system(cmd), 0);
    folder_opts(&o, dir, tpath("%s", "s/camera.yaml"), &m);
    msg = import_fails_keeping(&o, TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "is the same file as --camera-info"), "%s", msg);
    folder_opts(&o, dir, tpath("%s", "s/color/f001.png"), &m);
    msg = import_fails_keeping(&o, TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "is the same file as input") && strstr(msg, "color/f001.png"),
                  "%s", msg);
    ck_assert_int_eq(symlink(tpath("%s", "s/depth/f002.png"), tpath("%s", "d.mcap")), 0);
    folder_opts(&o, dir, tpath("%s", "d.mcap"), &m);
    msg = import_fails_keeping(&o, TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "depth/f002.png"), "%s", msg);
    snprintf(cmd, sizeof cmd, "diff -r '%s' '%s/orig'", dir, tmpdir);
    ck_assert_msg(system(cmd) == 0, "an input changed");

    /* an old log (written verbosely: a line per frame), then an import
     * that fails at the third frame */
    folder_opts(&o, dir, out, &m);
    {
        char *text = NULL;
        size_t len = 0;
        o.c.info = open_memstream(&text, &len);
        o.c.verbose = 1;
        ck_assert_msg(tl_import_folder(&o, NULL, emsg, sizeof emsg) == TL_OK, "%s", emsg);
        fclose(o.c.info);
        ck_assert_msg(strstr(text, "import: frame 0 at 0.000000000 s: ") &&
                          strstr(text, "import: frame 2 at 0.200000000 s: ") &&
                          strstr(text, " ground, "),
                      "%s", text);
        free(text);
        o.c.info = NULL;
        o.c.verbose = 0;
    }
    snprintf(cmd, sizeof cmd, "cp '%s' '%s/old.mcap'", out, tmpdir);
    ck_assert_int_eq(system(cmd), 0);
    write_half_depth(tpath("%s", "s/depth/f002.png"));
    msg = import_fails_keeping(&o, TL_ERR_IMAGE_SIZE);
    ck_assert_msg(strstr(msg, "f002.png"), "%s", msg);
    ck_assert_msg(same_bytes(out, tpath("%s", "old.mcap")), "a failed import changed %s", out);
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -q partial", tmpdir);
    ck_assert_msg(system(cmd) != 0, "a failed import left a temporary file");

    /* issue 13 defect 8: a bad scale is out of range, not "required" */
    folder_opts(&o, dir, tpath("%s", "x.mcap"), &m);
    o.depth_scale = -5.0;
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "--depth-scale -5 is out of range"), "%s", msg);
    o.depth_scale = 1e308;
    msg = import_fails(&o, TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "--depth-scale 1e+308 is out of range"), "%s", msg);
}
END_TEST

IMPORT_SUITE("folder", 1, 300, test_folder_roundtrip, test_folder_is_deterministic,
             test_folder_stationary_and_name_times, test_folder_ground_fit, test_folder_jpeg,
             test_folder_missing_depth, test_folder_size_mismatch, test_folder_bad_yaml,
             test_folder_unreadable_and_too_large, test_folder_other_bad_inputs,
             test_folder_output_policy)
