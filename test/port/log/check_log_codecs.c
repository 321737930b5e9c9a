/*
 * The log layer's encodings: CDR round trips and bounds, the ros2msg
 * schema texts, the config table and config files.
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"

/* ------------------------------------------------------------------------ */
/* CDR                                                                      */
/* ------------------------------------------------------------------------ */

START_TEST(test_cdr_round_trip)
{
    tl_cdr_writer_t w;
    tl_cdr_reader_t r;
    uint32_t n;
    const char *s;
    const uint8_t *b;
    memset(&w, 0, sizeof w);
    tl_cdr_writer_begin(&w);
    tl_cdr_put_u8(&w, 0xAB);
    tl_cdr_put_u32(&w, 0x11223344u);     /* aligned to 4: 3 pad bytes */
    tl_cdr_put_u8(&w, 1);
    tl_cdr_put_u64(&w, 0x0102030405060708ull); /* aligned to 8 */
    tl_cdr_put_i16(&w, -2);
    tl_cdr_put_string(&w, "rgb8");
    tl_cdr_put_bytes(&w, "xyz", 3);
    tl_cdr_put_f64(&w, -1.5);
    tl_cdr_put_i32(&w, INT32_MIN);
    tl_cdr_put_i64(&w, INT64_MIN);
    tl_cdr_put_bool(&w, 1);
    ck_assert_int_eq(tl_cdr_writer_status(&w), 0);
    /* header 00 01 00 00, u8 at 4, u32 at 8 (4 relative), u8 at 12, u64 at 20 */
    ck_assert_uint_eq(w.buf[0], 0);
    ck_assert_uint_eq(w.buf[1], 1);
    ck_assert_uint_eq(w.buf[4], 0xAB);
    ck_assert_uint_eq(w.buf[8], 0x44);
    ck_assert_uint_eq(w.buf[12], 1);
    ck_assert_uint_eq(w.buf[20], 0x08);
    ck_assert_int_eq(tl_cdr_reader_init(&r, w.buf, w.len), 0);
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 0xAB);
    ck_assert_uint_eq(tl_cdr_get_u32(&r), 0x11223344u);
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 1);
    ck_assert_uint_eq(tl_cdr_get_u64(&r), 0x0102030405060708ull);
    ck_assert_int_eq(tl_cdr_get_i16(&r), -2);
    s = tl_cdr_get_string(&r, &n);
    ck_assert_ptr_nonnull(s);
    ck_assert_uint_eq(n, 4);
    ck_assert_str_eq(s, "rgb8");
    b = tl_cdr_get_bytes(&r, &n);
    ck_assert_uint_eq(n, 3);
    ck_assert(memcmp(b, "xyz", 3) == 0);
    ck_assert(tl_cdr_get_f64(&r) == -1.5);
    ck_assert_int_eq(tl_cdr_get_i32(&r), INT32_MIN);
    ck_assert(tl_cdr_get_i64(&r) == INT64_MIN);
    ck_assert_uint_eq(tl_cdr_get_bool(&r), 1);
    ck_assert_int_eq(tl_cdr_reader_status(&r), 0);
    ck_assert_uint_eq(tl_cdr_remaining(&r), 0);
    /* Reading past the end is an error, and sticky. */
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
    ck_assert_uint_eq(tl_cdr_get_u32(&r), 0);
    tl_cdr_writer_free(&w);
}
END_TEST

START_TEST(test_cdr_bounds)
{
    static const uint8_t be[] = {0x00, 0x00, 0x00, 0x00, 1, 2, 3, 4};
    static const uint8_t huge_seq[] = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 1, 2};
    static const uint8_t no_nul[] = {0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'a', 'b', 'c'};
    static const uint8_t inner_nul[] = {0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'a', 0, 0};
    static const uint8_t bad_bool[] = {0x00, 0x01, 0x00, 0x00, 2};
    tl_cdr_reader_t r;
    uint32_t n;
    ck_assert_int_eq(tl_cdr_reader_init(&r, be, 3), TL_ERR_CORRUPT);
    ck_assert_int_eq(tl_cdr_reader_init(&r, be, sizeof be), TL_ERR_UNSUPPORTED);
    ck_assert_int_eq(tl_cdr_reader_init(&r, huge_seq, sizeof huge_seq), 0);
    ck_assert_uint_eq(tl_cdr_get_seq_len(&r, 1), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
    ck_assert_int_eq(tl_cdr_reader_init(&r, huge_seq, sizeof huge_seq), 0);
    ck_assert_ptr_null(tl_cdr_get_bytes(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, no_nul, sizeof no_nul), 0);
    ck_assert_ptr_null(tl_cdr_get_string(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, inner_nul, sizeof inner_nul), 0);
    ck_assert_ptr_null(tl_cdr_get_string(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, bad_bool, sizeof bad_bool), 0);
    ck_assert_uint_eq(tl_cdr_get_bool(&r), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Schemas                                                                  */
/* ------------------------------------------------------------------------ */

START_TEST(test_schema_texts)
{
    static const char sep[] =
        "\n================================================================================\nMSG: ";
    int id;
    for (id = 0; id < TL_SCHEMA_COUNT; id++) {
        char *text;
        size_t len;
        const char *p;
        ck_assert_int_eq(tl_schema_text((tl_schema_id_t)id, &text, &len), TL_OK);
        ck_assert_uint_eq(strlen(text), len);
        /* The top-level definition comes first, without a delimiter. */
        ck_assert(strncmp(text, "====", 4) != 0);
        ck_assert(strncmp(text, "MSG:", 4) != 0);
        /* Every delimiter: 80 '=' on their own line, then "MSG: pkg/Type",
         * the type as fields name it (as rosbag2 writes it). */
        for (p = strstr(text, "\n="); p; p = strstr(p + 1, "\n=")) {
            const char *type, *nl, *slash;
            ck_assert_msg(strncmp(p, sep, sizeof sep - 1) == 0, "schema %s: bad delimiter",
                          tl_schema_name((tl_schema_id_t)id));
            type = p + sizeof sep - 1;
            nl = strchr(type, '\n');
            slash = strchr(type, '/');
            ck_assert_ptr_nonnull(nl);
            ck_assert_msg(slash && slash < nl && !memchr(slash + 1, '/', (size_t)(nl - slash - 1)),
                          "schema %s: MSG line is not pkg/Type", tl_schema_name((tl_schema_id_t)id));
        }
        free(text);
    }
    /* Dependencies are listed: the image carries Header and Time. */
    {
        char *text;
        size_t len;
        ck_assert_int_eq(tl_schema_text(TL_SCHEMA_IMAGE, &text, &len), TL_OK);
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: std_msgs/Header\n"));
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: builtin_interfaces/Time\n"));
        ck_assert_ptr_nonnull(strstr(text, "uint8[] data"));
        free(text);
        ck_assert_int_eq(tl_schema_text(TL_SCHEMA_FRAME_INPUT, &text, &len), TL_OK);
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: travlearn_msgs/FramePose\n"));
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: travlearn_msgs/FrameBump\n"));
        /* format 3: image and points each with a codec, no FramePoint */
        ck_assert_ptr_nonnull(strstr(text, "\nuint8 image_codec\nuint8[] image_data\n"));
        ck_assert_ptr_nonnull(
            strstr(text, "\nuint32 n_points\nuint8 points_codec\nuint8[] points_data\n"));
        ck_assert_ptr_null(strstr(text, "FramePoint"));
        ck_assert_ptr_null(strstr(text, "float"));  /* integers only */
        free(text);
    }
    ck_assert_str_eq(tl_schema_name(TL_SCHEMA_OCCUPANCY_GRID), "nav_msgs/msg/OccupancyGrid");
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Config table and config files                                            */
/* ------------------------------------------------------------------------ */

START_TEST(test_config_table_covers_struct)
{
    /* Every byte of tl_config_t is a field in the table or alignment
     * padding: a field missing from the table leaves a gap no padding rule
     * explains (its bytes would never reach logs or config files). */
    uint8_t covered[sizeof(tl_config_t)];
    size_t i, at;
    memset(covered, 0, sizeof covered);
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        size_t size = f->type == TL_CFG_U8 ? 1 : (f->type == TL_CFG_U32 || f->type == TL_CFG_I32) ? 4 : 2;
        size_t b;
        ck_assert_uint_le(f->offset + size, sizeof(tl_config_t));
        if (i > 0)
            ck_assert_msg(f->offset > tl_config_fields[i - 1].offset, "table order: %s", f->name);
        for (b = 0; b < size; b++) {
            ck_assert_msg(!covered[f->offset + b], "field %s overlaps another", f->name);
            covered[f->offset + b] = (uint8_t)(size);
        }
        ck_assert_ptr_eq(tl_config_field_find(f->name), f);
    }
    for (at = 0; at < sizeof covered;) {
        size_t gap = 0, next;
        while (at + gap < sizeof covered && !covered[at + gap])
            gap++;
        next = at + gap;
        if (gap) {
            /* padding is shorter than the next field and ends aligned to it */
            size_t align = next < sizeof covered ? covered[next] : 4;
            ck_assert_msg(gap < align && next % align == 0,
                          "bytes %zu..%zu of tl_config_t are in no table entry", at, next - 1);
        }
        at = next < sizeof covered ? next + covered[next] : next;
    }
    ck_assert_ptr_null(tl_config_field_find("nope"));
}
END_TEST

START_TEST(test_config_file_parse)
{
    static const char good[] =
        "# a study\n"
        "\n"
        "window = 32   # bigger windows\n"
        "  horizon_margin=-8\n"
        "cam_pitch = -10 deg\r\n"
        "min_points = 100";
    tl_config_t cfg, def;
    char msg[256];
    tl_config_default(&def);
    cfg = def;
    ck_assert_int_eq(tl_config_parse(good, strlen(good), "study.cfg", &cfg, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(cfg.window, 32);
    ck_assert_int_eq(cfg.horizon_margin_px, -8);
    ck_assert_uint_eq(cfg.cam_pitch, 65536u - 1820u);
    ck_assert_uint_eq(cfg.min_points, 100);
    ck_assert_uint_eq(cfg.image_width, def.image_width); /* untouched */
}
END_TEST

static void expect_bad_config(const char *text, int code, const char *want)
{
    tl_config_t cfg, before;
    char msg[256];
    tl_config_default(&cfg);
    before = cfg;
    ck_assert_int_eq(tl_config_parse(text, strlen(text), "bad.cfg", &cfg, msg, sizeof msg), code);
    ck_assert_msg(strstr(msg, want) != NULL, "message '%s' lacks '%s'", msg, want);
    ck_assert_msg(memcmp(&cfg, &before, sizeof cfg) == 0, "config changed on error");
}

START_TEST(test_config_file_errors)
{
    expect_bad_config("window = 16\nwindw = 16\n", TL_ERR_INPUT, "bad.cfg:2: unknown key 'windw'");
    expect_bad_config("# c\n\nwindow = big\n", TL_ERR_INPUT, "bad.cfg:3: key 'window': bad value 'big'");
    expect_bad_config("window = 70000\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': bad value '70000'");
    expect_bad_config("min_points = -1\n", TL_ERR_INPUT, "bad.cfg:1: key 'min_points'");
    expect_bad_config("window = 16 16\n", TL_ERR_INPUT, "bad.cfg:1: key 'window'");
    expect_bad_config("window 16\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': expected '='");
    expect_bad_config("window =\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': missing value");
    expect_bad_config("= 3\n", TL_ERR_INPUT, "bad.cfg:1: expected 'key = value'");
    expect_bad_config("window = 16\nwindow = 8\n", TL_ERR_INPUT,
                      "bad.cfg:2: key 'window' is already set on line 1");
    /* Parses, but tl_config_check refuses: the field and its line. */
    expect_bad_config("\nwindow = 3\n", TL_ERR_CONFIG, "bad.cfg:2: key 'window'");
    expect_bad_config("\nwindow = 3\n", TL_ERR_CONFIG, "invalid in field 'window'");
    expect_bad_config("x = 1\0window = 3", TL_ERR_INPUT, "unknown key 'x'");
}
END_TEST

START_TEST(test_config_file_round_trip)
{
    tl_config_t a, b;
    char msg[256];
    size_t i;
    make_tmp_dir();
    tl_config_default(&a);
    a.cam_pitch = TL_DEG(-5);
    a.horizon_margin_px = -3;
    a.label_min_height_mm = 123;
    ck_assert_int_eq(tl_config_file_write(tmp_path("all.cfg"), &a, msg, sizeof msg), TL_OK);
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_config_file_read(tmp_path("all.cfg"), &b, msg, sizeof msg), TL_OK);
    for (i = 0; i < tl_config_field_count; i++)
        ck_assert_int_eq(tl_config_field_get(&a, &tl_config_fields[i]),
                         tl_config_field_get(&b, &tl_config_fields[i]));
    ck_assert_int_eq(tl_config_file_read(tmp_path("missing.cfg"), &b, msg, sizeof msg), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "missing.cfg"));
    remove_tmp_dir();
}
END_TEST

LOG_SUITE("log codecs", test_cdr_round_trip, test_cdr_bounds, test_schema_texts,
          test_config_table_covers_struct, test_config_file_parse, test_config_file_errors,
          test_config_file_round_trip)
