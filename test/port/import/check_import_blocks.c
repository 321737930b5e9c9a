/*
 * The importers' building blocks: numbers and angles, camera_info YAML,
 * mounting and transforms, depth to points, the ground-plane fit's
 * failures, pose CSVs, candump lines, the bumper CAN layout and mapping,
 * SocketCAN frame decoding.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir */

#include "import_check.h"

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

/* A w x h depth view of millimetres, rows packed. */
static void u16_view(tl_depth_view_t *d, const uint16_t *img, uint32_t w, uint32_t h)
{
    memset(d, 0, sizeof *d);
    d->width = w;
    d->height = h;
    d->stride = w * 2u;
    d->kind = TL_DEPTH_U16;
    d->units_per_metre = 1000.0;
    d->data = (const uint8_t *)img;
}

/* The automatic step follows the density of the returns: a dense 1280 x 720
 * depth image is read every 4th pixel (at most TL_DEPTH_AUTO_BUDGET points),
 * a sparse one (lidar: 1 pixel in 64) keeps every return. */
START_TEST(test_depth_auto_step)
{
    static uint16_t img[1280 * 720];
    tl_depth_view_t d;
    tl_depth_opts_t o;
    uint32_t i;
    u16_view(&d, img, 1280, 720);
    tl_depth_opts_default(&o);
    ck_assert_uint_eq(o.step, 0);
    for (i = 0; i < 1280u * 720u; i++)
        img[i] = 5000;
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 4);
    d.width = 640; /* the top-left 640 x 720: 460800 returns */
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 3);
    d.width = 320;
    d.height = 240;
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 1);
    d.width = 1280;
    d.height = 720;
    for (i = 0; i < 1280u * 720u; i++)
        img[i] = (uint16_t)(i % 64u == 0 ? 5000 : 0);
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 1);
    /* Returns outside the depth range do not count. */
    for (i = 0; i < 1280u * 720u; i++)
        img[i] = (uint16_t)(i % 64u == 0 ? 5000 : 900);
    o.min_depth_m = 1.0;
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 1);
    o.min_depth_m = 0.0;
    ck_assert_uint_eq(tl_depth_auto_step(&d, &o), 4);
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
    u16_view(&d, wall, 64, 48);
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

IMPORT_SUITE("blocks", 0, 120, test_numbers_and_angles, test_camera_info_formats,
             test_camera_info_errors, test_mount_and_transform, test_depth_points, test_depth_auto_step,
             test_ground_fit_fails_clearly, test_pose_csv, test_candump_lines,
             test_bumper_layout_and_mapping, test_socketcan)
