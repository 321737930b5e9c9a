/*
 * Bag import from sensor_msgs/msg/PointCloud2 (lidar, stereo) instead of
 * depth images (import_bag.c, bag_cloud.c, cloud_points.c): the scene's
 * points are written as a cloud in another sensor's frame, with the
 * transform to the camera in the bag's /tf_static (through base_link) or
 * on the command line, or in the camera's own frame as float64, big endian
 * and organised; the imported log must hold exactly the scene, as the
 * depth-image import does (pixels from the projection, world positions
 * from the points). Points behind the camera, outside the image or NaN are
 * dropped; the ground is fitted from a cloud; bad clouds and missing
 * transforms are named.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir */

#include "import_bag_check.h"

/* /tf_static of the test bags: the camera (optical frame) and the lidar in
 * base_link, the lidar turned 90 degrees to the left. */
static const double cam_t[3] = {0.2, 0.0, 0.5}, cam_q[4] = {-0.5, 0.5, -0.5, 0.5};
static const double lidar_t[3] = {0.0, 0.1, 0.8},
                    lidar_q[4] = {0.0, 0.0, 0.70710678118654752, 0.70710678118654752};

/* R of a unit quaternion, row-major, written out here (not the importer's). */
static void quat_r(const double q[4], double r[9])
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    r[0] = 1 - 2 * (y * y + z * z);
    r[1] = 2 * (x * y - z * w);
    r[2] = 2 * (x * z + y * w);
    r[3] = 2 * (x * y + z * w);
    r[4] = 1 - 2 * (x * x + z * z);
    r[5] = 2 * (y * z - x * w);
    r[6] = 2 * (x * z - y * w);
    r[7] = 2 * (y * z + x * w);
    r[8] = 1 - 2 * (x * x + y * y);
}

/* A camera-frame point (m) in the lidar's frame: base_link = Rc p + tc,
 * lidar = Rl^T (base_link - tl). */
static void cam_to_lidar(const double p[3], double o[3])
{
    double rc[9], rl[9], b[3];
    int i;
    quat_r(cam_q, rc);
    quat_r(lidar_q, rl);
    for (i = 0; i < 3; i++)
        b[i] = rc[i * 3] * p[0] + rc[i * 3 + 1] * p[1] + rc[i * 3 + 2] * p[2] + cam_t[i] -
               lidar_t[i];
    for (i = 0; i < 3; i++)
        o[i] = rl[i] * b[0] + rl[3 + i] * b[1] + rl[6 + i] * b[2];
}

/* The scene's points of frame k as a camera-frame cloud (m), in the order
 * of expected_points, with three that must be dropped: behind the camera,
 * outside the image, NaN. Returns the count. */
static uint32_t scene_cloud(uint32_t k, double *xyz)
{
    uint32_t u, v, n = 0;
    for (v = 1; v < H; v += 2) {
        for (u = 1; u < W; u += 2) {
            double d = depth_mm(k, u, v);
            if (d == 0) {
                continue;
            }
            xyz[3 * n] = (2.0 * u - 63.0) * d / 200.0 / 1000.0;
            xyz[3 * n + 1] = (2.0 * v - 47.0) * d / 200.0 / 1000.0;
            xyz[3 * n + 2] = d / 1000.0;
            n++;
            if (n == 5) { /* behind the camera */
                xyz[3 * n] = 0.1;
                xyz[3 * n + 1] = 0.1;
                xyz[3 * n + 2] = -1.0;
                n++;
                xyz[3 * n] = 3.0; /* far right of the image */
                xyz[3 * n + 1] = 0.0;
                xyz[3 * n + 2] = 1.0;
                n++;
                xyz[3 * n] = 0.0 / 0.0;
                xyz[3 * n + 1] = 0.0;
                xyz[3 * n + 2] = 1.0;
                n++;
            }
        }
    }
    return n;
}

typedef struct {
    int f64;          /* FLOAT64 fields, else FLOAT32 */
    int big_endian;
    uint32_t rows;    /* height (organised), 1 unordered */
    int no_z;         /* leave out the z field */
} cloud_fmt_t;

static void store(uint8_t *p, double v, int f64, int be)
{
    uint8_t b[8];
    size_t n = f64 ? 8 : 4, i;
    if (f64)
        memcpy(b, &v, 8);
    else {
        float f = (float)v;
        memcpy(b, &f, 4);
    }
    for (i = 0; i < n; i++)
        p[i] = be ? b[n - 1 - i] : b[i];
}

/* sensor_msgs/PointCloud2: x, y, z and an intensity field, points padded to
 * point_step; n points in `rows` rows, NaN points filling the last. */
static void put_cloud(bag_t *b, uint16_t ch, uint64_t t, const char *frame, const double *xyz,
                      uint32_t n, const cloud_fmt_t *fmt)
{
    static const char *const names[4] = {"x", "y", "z", "intensity"};
    tl_cdr_writer_t *w = &b->cdr;
    uint32_t size = fmt->f64 ? 8u : 4u, step = 4u * size + 4u, rows = fmt->rows ? fmt->rows : 1u;
    uint32_t width = (n + rows - 1) / rows, i, nfields = fmt->no_z ? 3u : 4u, f;
    uint8_t *d;
    tl_cdr_writer_begin(w);
    put_header(w, t, frame);
    tl_cdr_put_u32(w, rows);
    tl_cdr_put_u32(w, width);
    tl_cdr_put_seq_len(w, nfields);
    for (f = 0; f < 4; f++) {
        if (fmt->no_z && f == 2)
            continue;
        tl_cdr_put_string(w, names[f]);
        tl_cdr_put_u32(w, f * size);
        tl_cdr_put_u8(w, fmt->f64 ? 8 : 7);
        tl_cdr_put_u32(w, 1);
    }
    tl_cdr_put_bool(w, fmt->big_endian);
    tl_cdr_put_u32(w, step);
    tl_cdr_put_u32(w, step * width);
    tl_cdr_put_seq_len(w, (size_t)step * width * rows);
    d = tl_cdr_put_space(w, (size_t)step * width * rows);
    ck_assert_ptr_nonnull(d);
    memset(d, 0x5A, (size_t)step * width * rows);
    for (i = 0; i < width * rows; i++) {
        uint8_t *p = d + (size_t)i * step;
        double nan = 0.0 / 0.0;
        store(p, i < n ? xyz[3 * i] : nan, fmt->f64, fmt->big_endian);
        store(p + size, i < n ? xyz[3 * i + 1] : nan, fmt->f64, fmt->big_endian);
        store(p + 2 * size, i < n ? xyz[3 * i + 2] : nan, fmt->f64, fmt->big_endian);
        store(p + 3 * size, 42.0, fmt->f64, fmt->big_endian);
    }
    tl_cdr_put_bool(w, 0); /* is_dense: there are NaN points */
    bag_put(b, ch, t);
}

/* tf2_msgs/TFMessage with the camera and the lidar in base_link. */
static void put_tf_static(bag_t *b, uint16_t ch, uint64_t t)
{
    tl_cdr_writer_t *w = &b->cdr;
    const char *child[2] = {"camera", "lidar"};
    const double *tt[2] = {cam_t, lidar_t}, *qq[2] = {cam_q, lidar_q};
    int i, j;
    tl_cdr_writer_begin(w);
    tl_cdr_put_seq_len(w, 2);
    for (i = 0; i < 2; i++) {
        put_header(w, t, "base_link");
        tl_cdr_put_string(w, child[i]);
        for (j = 0; j < 3; j++)
            tl_cdr_put_f64(w, tt[i][j]);
        for (j = 0; j < 4; j++)
            tl_cdr_put_f64(w, qq[i][j]);
    }
    bag_put(b, ch, t);
}

/* The scene with clouds instead of depth images: in the lidar's frame, or
 * the camera's (frame "camera", as the camera info says). */
static void write_cloud_bag(const char *path, int in_lidar, int with_tf, int with_depth,
                            const cloud_fmt_t *fmt)
{
    bag_t b;
    uint16_t c_img, c_cloud, c_info, c_odom, c_tf = 0, c_depth = 0;
    double *xyz = (double *)malloc((size_t)W * H * 3 * sizeof *xyz);
    double *out = (double *)malloc((size_t)W * H * 3 * sizeof *out);
    uint32_t k, i;
    ck_assert_ptr_nonnull(xyz);
    ck_assert_ptr_nonnull(out);
    bag_open(&b, path);
    c_img = bag_channel(&b, "sensor_msgs/msg/Image", "/camera/color/image_raw");
    c_info = bag_channel(&b, "sensor_msgs/msg/CameraInfo", "/camera/color/camera_info");
    c_cloud = bag_channel(&b, "sensor_msgs/msg/PointCloud2", "/lidar/points");
    c_odom = bag_channel(&b, "nav_msgs/msg/Odometry", "/odom");
    if (with_tf) {
        c_tf = bag_channel(&b, "tf2_msgs/msg/TFMessage", "/tf_static");
        put_tf_static(&b, c_tf, T0 - DT);
    }
    if (with_depth)
        c_depth = bag_channel(&b, "sensor_msgs/msg/Image", "/camera/depth/image_rect_raw");
    for (k = 0; k < NF; k++) {
        uint64_t t = T0 + k * DT;
        uint32_t n = scene_cloud(k, xyz);
        for (i = 0; i < n; i++) {
            if (in_lidar)
                cam_to_lidar(xyz + 3 * i, out + 3 * i);
            else
                memcpy(out + 3 * i, xyz + 3 * i, 3 * sizeof *out);
        }
        put_camera_info(&b, c_info, t, W);
        put_odometry(&b, c_odom, t, k);
        put_image(&b, c_img, t, k, "rgb8");
        put_cloud(&b, c_cloud, t + 10000000ull, in_lidar ? "lidar" : "camera", out, n, fmt);
        if (with_depth)
            put_image(&b, c_depth, t + 10000000ull, k, "16UC1");
        ck_assert_int_eq(tl_mcap_writer_flush_chunk(b.w), TL_MCAP_OK);
    }
    bag_close(&b);
    free(xyz);
    free(out);
}

static const uint64_t times[NF] = {T0, T0 + DT, T0 + 2 * DT};

/* A rotation matrix as a quaternion (x, y, z, w), from its largest
 * diagonal term so that no division is by a small number. */
static void rot_to_quat(const double r[9], double q[4])
{
    double tr = r[0] + r[4] + r[8], s;
    if (tr > 0) {
        s = sqrt(tr + 1.0) * 2;
        q[3] = s / 4;
        q[0] = (r[7] - r[5]) / s;
        q[1] = (r[2] - r[6]) / s;
        q[2] = (r[3] - r[1]) / s;
    } else if (r[0] > r[4] && r[0] > r[8]) {
        s = sqrt(1.0 + r[0] - r[4] - r[8]) * 2;
        q[3] = (r[7] - r[5]) / s;
        q[0] = s / 4;
        q[1] = (r[1] + r[3]) / s;
        q[2] = (r[2] + r[6]) / s;
    } else if (r[4] > r[8]) {
        s = sqrt(1.0 + r[4] - r[0] - r[8]) * 2;
        q[3] = (r[2] - r[6]) / s;
        q[0] = (r[1] + r[3]) / s;
        q[1] = s / 4;
        q[2] = (r[5] + r[7]) / s;
    } else {
        s = sqrt(1.0 + r[8] - r[0] - r[4]) * 2;
        q[3] = (r[3] - r[1]) / s;
        q[0] = (r[2] + r[6]) / s;
        q[1] = (r[5] + r[7]) / s;
        q[2] = s / 4;
    }
}

START_TEST(test_cloud_through_tf_static)
{
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    cloud_fmt_t fmt = {0, 0, 1, 0};
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    /* lidar -> base_link -> camera: one link each way. */
    write_cloud_bag(bag, 1, 1, 0, &fmt);
    bag_opts(&o, bag, out, &m);
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.frames, NF);
    check_log(out, NF, 1, times);
}
END_TEST

START_TEST(test_cloud_transform_given)
{
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    cloud_fmt_t fmt = {0, 0, 1, 0};
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    tl_rigid_t cam, lidar, inv, xf;
    char msg[1024], spec[256];
    double q[4];
    int i;
    /* The same transform as /tf_static would give, as the user would type
     * it (the lidar's pose in the camera frame). */
    ck_assert_int_eq(tl_rigid_from_quat(&cam, cam_t, cam_q), TL_OK);
    ck_assert_int_eq(tl_rigid_from_quat(&lidar, lidar_t, lidar_q), TL_OK);
    tl_rigid_invert(&cam, &inv);
    tl_rigid_compose(&inv, &lidar, &xf);
    rot_to_quat(xf.r, q);
    snprintf(spec, sizeof spec, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g", xf.t[0], xf.t[1],
             xf.t[2], q[0], q[1], q[2], q[3]);
    ck_assert_msg(tl_rigid_parse(spec, "--cloud-transform", &xf, msg, sizeof msg) == TL_OK, "%s",
                  msg);
    write_cloud_bag(bag, 1, 0, 0, &fmt);
    bag_opts(&o, bag, out, &m);
    /* Without it: the frames are not connected, and the message says so. */
    ck_assert_int_eq(tl_import_bag(&o, &res, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "no /tf_static chain from the cloud's frame 'lidar' to the "
                              "camera's frame 'camera'") != NULL &&
                      strstr(msg, "--cloud-transform") != NULL,
                  "%s", msg);
    ck_assert(!exists(out));
    o.cloud_transform = &xf;
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    check_log(out, NF, 1, times);
    /* The parser refuses what is not a rigid transform. */
    ck_assert_int_eq(tl_rigid_parse("1 2 3 0 0 0 0", "--cloud-transform", &xf, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "quaternion"));
    ck_assert_int_eq(tl_rigid_parse("2 0 0 0 0 1 0 0 0 0 1 0", "--cloud-transform", &xf, msg,
                                    sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "not a rotation"));
    ck_assert_int_eq(tl_rigid_parse("1 2 3", "--cloud-transform", &xf, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "expected 7 numbers"));
    ck_assert_int_eq(tl_rigid_parse("0 1 0 0.5  -1 0 0 0  0 0 1 2", "--cloud-transform", &xf,
                                    msg, sizeof msg),
                     TL_OK);
    ck_assert(xf.r[1] == 1.0 && xf.t[0] == 0.5 && xf.t[2] == 2.0);
    for (i = 0; i < 9; i++)
        ck_assert(xf.r[i] == (i == 1 ? 1.0 : i == 3 ? -1.0 : i == 8 ? 1.0 : 0.0));
}
END_TEST

START_TEST(test_cloud_formats)
{
    /* In the camera's frame (no transform needed), FLOAT64, big endian,
     * organised in 3 rows with NaN padding; then FLOAT32 organised. */
    static const cloud_fmt_t fmts[3] = {{1, 1, 3, 0}, {0, 0, 2, 0}, {1, 0, 1, 0}};
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    int i;
    for (i = 0; i < 3; i++) {
        write_cloud_bag(bag, 0, 0, 0, &fmts[i]);
        bag_opts(&o, bag, out, &m);
        ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "format %d: %s", i, msg);
        check_log(out, NF, 1, times);
        ck_assert_int_eq(unlink(out), 0);
    }
}
END_TEST

START_TEST(test_cloud_or_depth)
{
    /* A bag with both: depth images by default, the cloud when named; both
     * give the scene. Naming both is refused. */
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    cloud_fmt_t fmt = {0, 0, 1, 0};
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    char msg[1024];
    write_cloud_bag(bag, 1, 1, 1, &fmt);
    bag_opts(&o, bag, out, &m);
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    check_log(out, NF, 1, times);
    ck_assert_int_eq(unlink(out), 0);
    o.cloud_topic = "/lidar/points";
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    check_log(out, NF, 1, times);
    o.depth_topic = "/camera/depth/image_rect_raw";
    ck_assert_int_eq(tl_import_bag(&o, &res, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "not both"));
    o.depth_topic = NULL;
    o.cloud_topic = "/camera/color/image_raw";
    ck_assert_int_eq(tl_import_bag(&o, &res, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "not a point cloud"));
}
END_TEST

START_TEST(test_cloud_bad)
{
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    cloud_fmt_t fmt = {0, 0, 1, 1}; /* no z */
    tl_import_bag_opts_t o;
    tl_mount_t m = level_mount();
    char msg[1024];
    write_cloud_bag(bag, 0, 0, 0, &fmt);
    bag_opts(&o, bag, out, &m);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "/lidar/points message 1: the cloud has no z field") != NULL, "%s",
                  msg);
    ck_assert(!exists(out));
}
END_TEST

START_TEST(test_cloud_ground_fit)
{
    /* Flat ground seen from 1.2 m with the camera pitched 10 degrees down:
     * one point per pixel of the lower two thirds, in the camera frame.
     * Without --mount the importer fits that plane. */
    const char *bag = tpath("%s", "in.mcap"), *out = tpath("%s", "out.mcap");
    const double h = 1.2, pitch = 10.0 * 3.14159265358979323846 / 180.0;
    double *xyz = (double *)malloc((size_t)W * H * 3 * sizeof *xyz);
    cloud_fmt_t fmt = {1, 0, 1, 0};
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    bag_t b;
    uint16_t c_img, c_cloud, c_info;
    uint32_t k, u, v, n = 0;
    char msg[1024];
    ck_assert_ptr_nonnull(xyz);
    for (v = H / 3; v < H; v++) {
        for (u = 0; u < W; u++) {
            /* the ray of the pixel centre, optical (x', y', 1); in the
             * vehicle frame (1, -x', -y') pitched down: its z */
            double xp = (u + 0.5 - 32.0) / 100.0, yp = (v + 0.5 - 24.0) / 100.0;
            double rz = -sin(pitch) * 1.0 + cos(pitch) * -yp, t;
            if (rz > -1e-3)
                continue;
            t = -h / rz;
            xyz[3 * n] = xp * t;
            xyz[3 * n + 1] = yp * t;
            xyz[3 * n + 2] = t;
            n++;
        }
    }
    bag_open(&b, bag);
    c_img = bag_channel(&b, "sensor_msgs/msg/Image", "/camera/color/image_raw");
    c_info = bag_channel(&b, "sensor_msgs/msg/CameraInfo", "/camera/color/camera_info");
    c_cloud = bag_channel(&b, "sensor_msgs/msg/PointCloud2", "/stereo/points");
    for (k = 0; k < NF; k++) {
        uint64_t t = T0 + k * DT;
        put_camera_info(&b, c_info, t, W);
        put_image(&b, c_img, t, k, "rgb8");
        put_cloud(&b, c_cloud, t, "camera", xyz, n, &fmt);
    }
    bag_close(&b);
    bag_opts(&o, bag, out, NULL);
    ck_assert_msg(tl_import_bag(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert(res.fitted);
    ck_assert_msg(abs(res.fit.mount.height_mm - 1200) <= 5, "height %d mm",
                  (int)res.fit.mount.height_mm);
    ck_assert_msg(fabs(tl_angle_to_deg(res.fit.mount.pitch) - 10.0) < 0.2, "pitch %.3f deg",
                  tl_angle_to_deg(res.fit.mount.pitch));
    ck_assert_msg(fabs(tl_angle_to_deg(res.fit.mount.roll)) < 0.2, "roll %.3f deg",
                  tl_angle_to_deg(res.fit.mount.roll));
    ck_assert_uint_eq(res.frames, NF);
    free(xyz);
}
END_TEST

/* The patch each point stands for: a depth image read every 4th pixel,
 * all valid, stands for 4 x 4 pixels a point; sparse returns spread over
 * some rows stand for the spacing there; nothing to do without points. */
START_TEST(test_point_patch)
{
    static tl_point_t pts[80 * 60];
    uint32_t i, n = 0, u, v;
    for (v = 2; v < 240; v += 4) {
        for (u = 2; u < 320; u += 4) {
            memset(&pts[n], 0, sizeof pts[n]);
            pts[n].u = (uint16_t)u;
            pts[n].v = (uint16_t)v;
            n++;
        }
    }
    ck_assert_uint_eq(tl_import_patch(320, pts, n), 4);
    ck_assert_uint_eq(pts[0].patch, 4);
    ck_assert_uint_eq(pts[n - 1].patch, 4);
    /* 100 returns over rows 100..199 of a 640 px wide image: 640 px each,
     * about 25 x 25 */
    for (i = 0; i < 100; i++) {
        pts[i].u = (uint16_t)(i * 6u);
        pts[i].v = (uint16_t)(100u + i);
    }
    ck_assert_uint_eq(tl_import_patch(640, pts, 100), 25);
    ck_assert_uint_eq(tl_import_patch(640, pts, 0), 0);
    /* one point spans one row: sqrt(1280) = 35.8; wider: capped at 255 */
    ck_assert_uint_eq(tl_import_patch(1280, pts, 1), 36);
    ck_assert_uint_eq(tl_import_patch(70000, pts, 1), 255);
}
END_TEST

IMPORT_SUITE("bag clouds", 1, 300, test_cloud_through_tf_static, test_cloud_transform_given,
             test_cloud_formats, test_cloud_or_depth, test_cloud_bad, test_cloud_ground_fit,
             test_point_patch)
