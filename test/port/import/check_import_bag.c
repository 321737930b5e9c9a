/*
 * The ROS 2 bag importer (import_bag.c and bag_*.c): a generated bag in
 * the layout of `ros2 bag record -s mcap` (uncompressed and compressed) is
 * imported and the log read back must hold exactly the scene; topics by
 * name and by type, depth pairing by stamp, bumper CAN frames; bad inputs
 * fail with messages that name the topic and message.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkdir */

#include "import_bag_check.h"

/* ------------------------------------------------------------------------ */
/* ROS 2 bag import                                                         */
/* ------------------------------------------------------------------------ */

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

/* Issue 13 defect 1: `import --bag B --out B` truncated B on open and the
 * failure cleanup then deleted it. The output policy refuses it (also
 * through a link) and B stays as it was; a good import over an old log
 * replaces it whole, a failed one leaves it whole and nothing else (the
 * folder suite fails one after frames were written). */
START_TEST(test_bag_output_policy)
{
    const char *bag = tpath("%s", "in.mcap");
    const char *out = tpath("%s", "out.mcap");
    const char *link = tpath("%s", "link.mcap");
    tl_import_bag_opts_t o;
    tl_mount_t m = level_mount();
    unsigned char *before, *after;
    size_t nb, na;
    char msg[1024];
    write_bag(bag, "rgb8", "16UC1", 1, W);
    before = slurp(bag, &nb);
    bag_opts(&o, bag, bag, &m);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "--out") && strstr(msg, "is the same file as --bag") &&
                      strstr(msg, "refusing to write over an input"),
                  "%s", msg);
    ck_assert_int_eq(symlink(bag, link), 0);
    bag_opts(&o, bag, link, &m);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    after = slurp(bag, &na);
    ck_assert_msg(na == nb && memcmp(before, after, nb) == 0, "the bag changed");
    free(after);
    free(before);

    /* an old log at out: replaced whole by a good import ... */
    write_text(out, "the old log\n");
    bag_opts(&o, bag, out, &m);
    ck_assert_msg(tl_import_bag(&o, NULL, msg, sizeof msg) == TL_OK, "%s", msg);
    {
        const uint64_t times[NF] = {T0, T0 + DT, T0 + 2 * DT};
        check_log(out, NF, 1, times);
    }
    /* ... and kept whole by a failed one (camera info of another size) */
    before = slurp(out, &nb);
    write_bag(bag, "rgb8", "16UC1", 1, W - 2);
    ck_assert_int_eq(tl_import_bag(&o, NULL, msg, sizeof msg), TL_ERR_IMAGE_SIZE);
    after = slurp(out, &na);
    ck_assert_msg(na == nb && memcmp(before, after, nb) == 0, "a failed import changed %s", out);
    free(after);
    free(before);
    {
        char cmd[700];
        snprintf(cmd, sizeof cmd, "ls '%s' | grep -q partial", tmpdir);
        ck_assert_msg(system(cmd) != 0, "a failed import left a temporary file in %s", tmpdir);
    }
}
END_TEST

IMPORT_SUITE("bag", 1, 300, test_bag_roundtrip, test_bag_compressed,
             test_bag_topics_named_and_stationary, test_bag_bad_inputs, test_bag_depth_pairing,
             test_bag_bumper_can, test_bag_output_policy)
