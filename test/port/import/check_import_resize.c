/*
 * Resizing frames (port/import/resize.c, folder_read.c): the size plan,
 * the intrinsics, colour area averaging, nearest-valid depth and the pixel
 * mapping against hand-computed values, and a folder imported at half size
 * whose log holds exactly those pixels and intrinsics.
 */
#define _POSIX_C_SOURCE 200809L
#include <sys/stat.h>

#include "import_check.h"

START_TEST(test_plan)
{
    tl_resize_t r;
    char msg[256];
    uint32_t w, h;
    /* 1920 x 1200 into 1280 x 720: the height limits, 1920 * 720 / 1200 */
    ck_assert_int_eq(tl_resize_plan(1920, 1200, 0, 0, &r, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(r.dst_w, 1152);
    ck_assert_uint_eq(r.dst_h, 720);
    ck_assert(tl_resize_active(&r));
    /* a wide frame: the width limits, 400 * 1280 / 2000 = 256 */
    ck_assert_int_eq(tl_resize_plan(2000, 400, 0, 0, &r, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(r.dst_w, 1280);
    ck_assert_uint_eq(r.dst_h, 256);
    /* KITTI fits: nothing to do */
    ck_assert_int_eq(tl_resize_plan(1242, 375, 0, 0, &r, msg, sizeof msg), TL_OK);
    ck_assert(!tl_resize_active(&r));
    ck_assert_uint_eq(r.dst_w, 1242);
    /* asked for */
    ck_assert_int_eq(tl_resize_plan(1920, 1200, 960, 600, &r, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(r.dst_w, 960);
    /* refused, by name */
    ck_assert_int_eq(tl_resize_plan(640, 480, 800, 600, &r, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "only made smaller"));
    ck_assert_int_eq(tl_resize_plan(640, 480, 8, 6, &r, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_resize_plan(3000, 2000, 1500, 1000, &r, msg, sizeof msg),
                     TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_IMAGE_W"));
    ck_assert_int_eq(tl_resize_parse("1152x720", &w, &h, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(w, 1152);
    ck_assert_uint_eq(h, 720);
    ck_assert_int_eq(tl_resize_parse("1152", &w, &h, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_resize_parse("12x720", &w, &h, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_resize_parse("1152x720px", &w, &h, msg, sizeof msg), TL_ERR_INPUT);
}
END_TEST

START_TEST(test_intrinsics)
{
    /* RELLIS at half size: fx and fy halve; the centre is (c + 0.5) / 2 -
     * 0.5 = c / 2 - 0.25 in ROS's whole-number pixel centres */
    tl_resize_t r = {1920, 1200, 960, 600};
    tl_camera_info_t ci;
    tl_config_t cfg;
    char msg[256];
    memset(&ci, 0, sizeof ci);
    ci.width = 1920;
    ci.height = 1200;
    ci.fx = 2813.643275;
    ci.fy = 2808.326079;
    ci.cx = 969.285772;
    ci.cy = 624.049972;
    tl_resize_camera_info(&r, &ci);
    ck_assert_uint_eq(ci.width, 960);
    ck_assert_uint_eq(ci.height, 600);
    ck_assert_double_eq_tol(ci.fx, 1406.8216375, 1e-9);
    ck_assert_double_eq_tol(ci.fy, 1404.1630395, 1e-9);
    ck_assert_double_eq_tol(ci.cx, 484.392886, 1e-9);
    ck_assert_double_eq_tol(ci.cy, 311.774986, 1e-9);
    /* the core's centre (u + 0.5 convention) is exactly halved */
    tl_config_default(&cfg);
    ck_assert_int_eq(tl_camera_info_to_config(&ci, &cfg, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(cfg.cx_milli, 484893); /* (969.285772 + 0.5) / 2 = 484.892886 */
    ck_assert_int_eq(cfg.cy_milli, 312275);
    /* 1920 -> 1152 is 3/5 */
    {
        tl_resize_t r2 = {1920, 1200, 1152, 720};
        memset(&ci, 0, sizeof ci);
        ci.width = 1920;
        ci.height = 1200;
        ci.fx = 1000.0;
        ci.fy = 1000.0;
        ci.cx = 959.5;
        ci.cy = 599.5;
        tl_resize_camera_info(&r2, &ci);
        ck_assert_double_eq_tol(ci.fx, 600.0, 1e-12);
        ck_assert_double_eq_tol(ci.cx, 575.5, 1e-12); /* the image centre stays the centre */
        ck_assert_double_eq_tol(ci.cy, 359.5, 1e-12);
    }
}
END_TEST

START_TEST(test_rgb_area_average)
{
    /* 3 x 3 into 2 x 2 (a ratio of 1.5): per axis the weights are (2, 1, 0)
     * and (0, 1, 2) in halves of a pixel. R = 9 * column, G = 9 * row, B =
     * 200: R out = (0 * 2 + 9) / 3 = 3 and (9 + 18 * 2) / 3 = 15. */
    tl_resize_t r = {3, 3, 2, 2};
    uint8_t src[27], dst[12];
    uint32_t x, y;
    for (y = 0; y < 3; y++)
        for (x = 0; x < 3; x++) {
            src[(y * 3 + x) * 3 + 0] = (uint8_t)(9 * x);
            src[(y * 3 + x) * 3 + 1] = (uint8_t)(9 * y);
            src[(y * 3 + x) * 3 + 2] = 200;
        }
    ck_assert_int_eq(tl_resize_rgb(&r, src, 9, dst, 6), TL_OK);
    for (y = 0; y < 2; y++)
        for (x = 0; x < 2; x++) {
            ck_assert_uint_eq(dst[(y * 2 + x) * 3 + 0], x == 0 ? 3 : 15);
            ck_assert_uint_eq(dst[(y * 2 + x) * 3 + 1], y == 0 ? 3 : 15);
            ck_assert_uint_eq(dst[(y * 2 + x) * 3 + 2], 200);
        }
    /* 2 x 1 into 1 x 1: (1 + 2) / 2 = 1.5 rounds up; (1 + 1) / 2 stays 1 */
    {
        tl_resize_t r2 = {2, 1, 1, 1};
        const uint8_t s2[6] = {1, 1, 255, 2, 1, 254};
        uint8_t d2[3];
        ck_assert_int_eq(tl_resize_rgb(&r2, s2, 6, d2, 3), TL_OK);
        ck_assert_uint_eq(d2[0], 2);
        ck_assert_uint_eq(d2[1], 1);
        ck_assert_uint_eq(d2[2], 255); /* 254.5 */
    }
}
END_TEST

static tl_depth_view_t u16_view(const uint16_t *d, uint32_t w, uint32_t h)
{
    tl_depth_view_t v;
    const uint16_t probe = 1;
    uint8_t b;
    memcpy(&b, &probe, 1);
    memset(&v, 0, sizeof v);
    v.width = w;
    v.height = h;
    v.stride = w * 2;
    v.kind = TL_DEPTH_U16;
    v.big_endian = (uint8_t)(b == 0);
    v.data = (const uint8_t *)d;
    v.units_per_metre = 1000.0;
    return v;
}

START_TEST(test_depth_nearest_valid)
{
    /* 4 x 2 into 2 x 1: each output pixel keeps the nearest valid return of
     * its 2 x 2 block; no depth is averaged, none made up */
    const uint16_t a[8] = {0, 500, 700, 0, 300, 0, 0, 0};
    /* 3 x 1 into 2 x 1: centres 0.5, 1.5, 2.5 times 2/3 fall in pixels 0,
     * 1, 1, so pixel 0 has only source pixel 0: a hole stays a hole */
    const uint16_t b[3] = {0, 500, 300};
    uint16_t out[2];
    tl_depth_view_t src = u16_view(a, 4, 2), res;
    tl_resize_t r = {4, 2, 2, 1}, r3 = {3, 1, 2, 1};
    char msg[256];
    uint32_t ox, oy;
    ck_assert_int_eq(tl_resize_depth(&r, &src, out, &res, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(out[0], 300);
    ck_assert_uint_eq(out[1], 700);
    ck_assert_uint_eq(res.width, 2);
    ck_assert_uint_eq(res.height, 1);
    ck_assert_double_eq_tol(tl_depth_at(&res, 0, 0), 0.3, 1e-12);
    src = u16_view(b, 3, 1);
    ck_assert_int_eq(tl_resize_depth(&r3, &src, out, &res, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(out[0], 0);
    ck_assert_uint_eq(out[1], 300);
    /* labels follow the depth's mapping */
    tl_resize_pixel(&r3, 0, 0, &ox, &oy);
    ck_assert_uint_eq(ox, 0);
    tl_resize_pixel(&r3, 1, 0, &ox, &oy);
    ck_assert_uint_eq(ox, 1);
    tl_resize_pixel(&r3, 2, 0, &ox, &oy);
    ck_assert_uint_eq(ox, 1);
    {
        tl_resize_t big = {1920, 1200, 1152, 720};
        tl_resize_pixel(&big, 1919, 1199, &ox, &oy);
        ck_assert_uint_eq(ox, 1151);
        ck_assert_uint_eq(oy, 719);
        tl_resize_pixel(&big, 2, 0, &ox, &oy); /* 2.5 * 0.6 = 1.5 */
        ck_assert_uint_eq(ox, 1);
        ck_assert_uint_eq(oy, 0);
    }
    /* the wrong size is named */
    ck_assert_int_eq(tl_resize_depth(&r, &src, out, &res, msg, sizeof msg), TL_ERR_IMAGE_SIZE);
}
END_TEST

/* A tl_resize_t made by hand, not by tl_resize_plan, is refused: a zero
 * source divided by zero (SIGFPE), a zero height wrote past dst. */
START_TEST(test_unplanned_refused)
{
    const tl_resize_t zero_src = {0, 0, 16, 16}, zero_h = {16, 16, 16, 0}, grow = {2, 2, 4, 4};
    uint8_t src[16 * 16 * 3], dst[16 * 16 * 3];
    uint16_t depth[16 * 16], out[16 * 16];
    tl_depth_view_t v, res;
    char msg[256];
    memset(src, 7, sizeof src);
    memset(depth, 1, sizeof depth);
    ck_assert_int_eq(tl_resize_rgb(&zero_src, src, 48, dst, 48), TL_ERR_INPUT);
    ck_assert_int_eq(tl_resize_rgb(&zero_h, src, 48, dst, 48), TL_ERR_INPUT);
    ck_assert_int_eq(tl_resize_rgb(&grow, src, 6, dst, 12), TL_ERR_INPUT);
    v = u16_view(depth, 16, 16);
    ck_assert_int_eq(tl_resize_depth(&zero_h, &v, out, &res, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "16x16 to 16x0") != NULL, "%s", msg);
    v = u16_view(depth, 0, 0);
    ck_assert_int_eq(tl_resize_depth(&zero_src, &v, out, &res, msg, sizeof msg), TL_ERR_INPUT);
}
END_TEST

/* A 64 x 48 folder imported at 32 x 24: the log holds the 2 x 2 averages
 * and the halved intrinsics. */
START_TEST(test_folder_half_size)
{
    const char *dir = tpath("%s", "rz");
    tl_import_folder_opts_t o;
    tl_import_result_t res;
    tl_mount_t m = level_mount();
    tl_img_t c, d;
    tl_log_reader_t *rd = NULL;
    tl_log_frame_t fr;
    char p[700], msg[1024];
    uint32_t x, y, k;
    ck_assert_int_eq(mkdir(dir, 0700), 0);
    snprintf(p, sizeof p, "%s/color", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/depth", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    memset(&c, 0, sizeof c);
    c.width = 64;
    c.height = 48;
    c.channels = 3;
    c.depth_bytes = 1;
    c.stride = 192;
    c.data = malloc(192 * 48);
    d = c;
    d.channels = 1;
    d.depth_bytes = 2;
    d.stride = 128;
    d.data = malloc(128 * 48);
    ck_assert_ptr_nonnull(c.data);
    ck_assert_ptr_nonnull(d.data);
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++) {
            uint16_t z = (uint16_t)(2000 + 10 * x + y);
            for (k = 0; k < 3; k++)
                c.data[y * 192 + x * 3 + k] = (uint8_t)(x * 4 + y * (k + 1));
            memcpy(d.data + y * 128 + x * 2, &z, 2);
        }
    snprintf(p, sizeof p, "%s/color/a.png", dir);
    ck_assert_int_eq(tl_img_write_png(p, &c, msg, sizeof msg), TL_OK);
    snprintf(p, sizeof p, "%s/depth/a.png", dir);
    ck_assert_int_eq(tl_img_write_png(p, &d, msg, sizeof msg), TL_OK);
    free(d.data);
    snprintf(p, sizeof p, "%s/camera.yaml", dir);
    write_text(p, "image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
                  "  data: [80.0, 0.0, 31.5, 0.0, 80.0, 23.5, 0.0, 0.0, 1.0]\n");
    memset(&o, 0, sizeof o);
    tl_import_common_default(&o.c);
    o.c.out_path = tpath("%s", "rz.mcap");
    o.c.mount = &m;
    o.c.depth.step = 1;
    o.dir = dir;
    o.camera_info = p;
    o.depth_scale = 1000.0;
    o.resize_w = 32;
    o.resize_h = 24;
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.resize.src_w, 64);
    ck_assert_uint_eq(res.resize.dst_w, 32);
    ck_assert_uint_eq(res.cfg.image_width, 32);
    ck_assert_uint_eq(res.cfg.image_height, 24);
    ck_assert_int_eq(res.cfg.fx_milli, 40000);
    ck_assert_int_eq(res.cfg.cx_milli, 16000); /* (31.5 + 0.5) / 2 in the core's convention */
    ck_assert_int_eq(res.cfg.cy_milli, 12000);
    /* every output pixel holds a return: 32 x 24 points at step 1 */
    ck_assert_uint_eq(res.points, 32 * 24);

    ck_assert_int_eq(tl_log_reader_open(&rd, o.c.out_path, NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(rd, &fr), 1);
    ck_assert_uint_eq(fr.frame.image.width, 32);
    for (y = 0; y < 24; y++)
        for (x = 0; x < 32; x++)
            for (k = 0; k < 3; k++) {
                unsigned sum = 0, i, j;
                for (j = 0; j < 2; j++)
                    for (i = 0; i < 2; i++)
                        sum += c.data[(2 * y + j) * 192 + (2 * x + i) * 3 + k];
                ck_assert_uint_eq(fr.frame.image.data[y * fr.frame.image.stride + x * 3 + k],
                                  (sum + 2) / 4);
            }
    ck_assert_uint_eq(fr.frame.n_points, 32 * 24);
    tl_log_reader_close(rd);
    free(c.data);
}
END_TEST

IMPORT_SUITE("resize", 1, 120, test_plan, test_intrinsics, test_rgb_area_average,
             test_depth_nearest_valid, test_unplanned_refused, test_folder_half_size)
