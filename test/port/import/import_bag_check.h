/*
 * Writing ROS 2 bags for the bag importer's suites (check_import_bag.c,
 * check_import_cloud.c): an MCAP file in the layout of `ros2 bag record -s
 * mcap`, with the generated scene's messages (import_check.h). Included by
 * one suite file each (static functions).
 */
#ifndef TL_IMPORT_BAG_CHECK_H
#define TL_IMPORT_BAG_CHECK_H

#include "import_check.h"

typedef struct {
    tl_mcap_writer_t *w;
    tl_cdr_writer_t cdr;
    uint32_t seq;
} bag_t;

static inline uint16_t bag_channel(bag_t *b, const char *type, const char *topic)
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
static inline void bag_open_c(bag_t *b, const char *path, const char *compression)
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

static inline void bag_open(bag_t *b, const char *path)
{
    bag_open_c(b, path, "");
}

static inline void bag_put(bag_t *b, uint16_t ch, uint64_t t)
{
    ck_assert_int_eq(tl_cdr_writer_status(&b->cdr), 0);
    ck_assert_int_eq(tl_mcap_writer_write_message(b->w, ch, b->seq++, t, t, b->cdr.buf,
                                                  b->cdr.len), TL_MCAP_OK);
}

static inline void bag_close(bag_t *b)
{
    ck_assert_int_eq(tl_mcap_writer_close(b->w), TL_MCAP_OK);
    tl_cdr_writer_free(&b->cdr);
}

static inline void put_header(tl_cdr_writer_t *w, uint64_t t, const char *frame)
{
    tl_cdr_put_i32(w, (int32_t)(t / 1000000000u));
    tl_cdr_put_u32(w, (uint32_t)(t % 1000000000u));
    tl_cdr_put_string(w, frame);
}

/* sensor_msgs/Image of frame k: rgb8, bgr8, 16UC1 (mm) or 32FC1 (m). */
static inline void put_image(bag_t *b, uint16_t ch, uint64_t t, uint32_t k, const char *enc)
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

static inline void put_camera_info(bag_t *b, uint16_t ch, uint64_t t, uint32_t w_px)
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

static inline void put_odometry(bag_t *b, uint16_t ch, uint64_t t, uint32_t k)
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
static inline void write_bag_c(const char *path, const char *color_enc, const char *depth_enc,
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

static inline void write_bag(const char *path, const char *color_enc, const char *depth_enc,
                      int with_odom, uint32_t info_width)
{
    write_bag_c(path, color_enc, depth_enc, with_odom, info_width, "");
}

static inline void bag_opts(tl_import_bag_opts_t *o, const char *bag, const char *out,
                     const tl_mount_t *m)
{
    memset(o, 0, sizeof *o);
    tl_import_common_default(&o->c);
    o->c.out_path = out;
    o->c.mount = m;
    o->c.depth.step = 2;
    o->bag = bag;
}

#endif /* TL_IMPORT_BAG_CHECK_H */
