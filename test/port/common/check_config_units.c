/*
 * Config files in units (port/common/config_units.c, config_file.c,
 * config_ref.c): the exact conversions, the round trip through units (every
 * default, and every value a valid config holds in the fields of 16-bit
 * range, written and read back to the same bits), a number without its unit refused, errors giving the range in
 * the key's units, and docs/config.md up to date.
 *
 *   check_config_units --write-reference FILE   writes the reference
 *                                                (docs/config.md)
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"
#include "tl_check_tmp.h"
#include "travlearn/config_file.h"
#include "travlearn/port.h"

static const tl_config_field_t *field(const char *key)
{
    const tl_config_field_t *f = tl_config_field_find_key(key);
    ck_assert_msg(f != NULL, "no field with key %s", key);
    return f;
}

/* The raw value text gives for key, or fails the test with why. */
static int64_t parse_ok(const char *key, const char *text)
{
    int64_t raw = 0;
    char why[128];
    ck_assert_msg(tl_config_parse_value(field(key), text, &raw, why, sizeof why) == TL_OK,
                  "%s = %s: %s", key, text, why);
    return raw;
}

static void parse_bad(const char *key, const char *text, const char *want)
{
    int64_t raw = 12345;
    char why[128];
    ck_assert_msg(tl_config_parse_value(field(key), text, &raw, why, sizeof why) == TL_ERR_INPUT,
                  "%s = %s was accepted", key, text);
    ck_assert_msg(strstr(why, want) != NULL, "%s = %s: '%s' lacks '%s'", key, text, why, want);
    ck_assert_int_eq(raw, 12345);
}

static void expect_parse(const char *text, tl_config_t *cfg, int code, const char *want)
{
    tl_config_t before;
    char msg[512];
    before = *cfg;
    ck_assert_int_eq(tl_config_parse(text, strlen(text), "u.cfg", cfg, msg, sizeof msg), code);
    if (code != TL_OK) {
        ck_assert_msg(strstr(msg, want) != NULL, "message '%s' lacks '%s'", msg, want);
        ck_assert_msg(memcmp(cfg, &before, sizeof *cfg) == 0, "config changed on error");
    }
}

START_TEST(test_conversions_exact)
{
    /* Lengths: m, cm, mm, to the nearest mm, ties away from zero. */
    ck_assert_int_eq(parse_ok("cam_height", "1.15 m"), 1150);
    ck_assert_int_eq(parse_ok("cam_height", "1.15m"), 1150);
    ck_assert_int_eq(parse_ok("cam_height", "115 cm"), 1150);
    ck_assert_int_eq(parse_ok("cam_height", "1150 mm"), 1150);
    ck_assert_int_eq(parse_ok("cam_height", "1.1505 m"), 1151);
    ck_assert_int_eq(parse_ok("cam_height", "1.15049 m"), 1150);
    ck_assert_int_eq(parse_ok("cam_left", "-0.0005 m"), -1);
    ck_assert_int_eq(parse_ok("cam_left", "-0.00049 m"), 0);
    ck_assert_int_eq(parse_ok("cam_forward", "+.5 m"), 500);
    /* Angles: x 65536 / 360 = 8192 / 45. */
    ck_assert_int_eq(parse_ok("cam_pitch", "10 deg"), 1820);   /* 1820.44 */
    ck_assert_int_eq(parse_ok("cam_pitch", "-10 deg"), -1820);
    ck_assert_int_eq(parse_ok("cam_pitch", "45 deg"), 8192);
    /* Half a unit is 0.00274658203125 deg. */
    ck_assert_int_eq(parse_ok("cam_pitch", "0.002746582 deg"), 0);
    ck_assert_int_eq(parse_ok("cam_roll", "0.002746583 deg"), 1);
    ck_assert_int_eq(parse_ok("cam_roll", "-0.002746583 deg"), -1);
    /* Plain numbers. */
    ck_assert_int_eq(parse_ok("match_distance", "2.0"), 2097152);
    ck_assert_int_eq(parse_ok("match_distance", "1"), 1048576);
    ck_assert_int_eq(parse_ok("merge_distance", "0.15"), 157286); /* 157286.4 */
    ck_assert_int_eq(parse_ok("obstacle_ratio", "0.5"), 32768);
    ck_assert_int_eq(parse_ok("lethal_ratio", "0.75"), 49152);
    ck_assert_int_eq(parse_ok("purity", "0.95"), 950);
    ck_assert_int_eq(parse_ok("w_texture", "0.5"), 128);
    ck_assert_int_eq(parse_ok("w_texture", "0"), 0);
    ck_assert_int_eq(parse_ok("fx", "525.5 px"), 525500);
    ck_assert_int_eq(parse_ok("fx", "525.5"), 525500);
    ck_assert_int_eq(parse_ok("cx", "319.9995"), 320000);
    ck_assert_int_eq(parse_ok("window", "16 px"), 16);
    ck_assert_int_eq(parse_ok("window", "16.0"), 16);
    ck_assert_int_eq(parse_ok("horizon_margin", "-8"), -8);
    ck_assert_int_eq(parse_ok("min_points", "0073"), 73);
    ck_assert_int_eq(parse_ok("remove_singletons", "true"), 1);
    ck_assert_int_eq(parse_ok("remove_singletons", "0"), 0);
}
END_TEST

START_TEST(test_units_refused)
{
    /* Ambiguous numbers: the unit is required, and named. */
    parse_bad("cam_pitch", "10", "needs a unit: deg");
    parse_bad("cam_roll", "-2", "needs a unit: deg");
    parse_bad("cam_height", "1.15", "needs a unit: m, cm or mm");
    parse_bad("max_range", "19000", "needs a unit: m, cm or mm");
    parse_bad("cam_pitch", "0.17 rad", "give degrees");
    parse_bad("cam_height", "4 ft", "not a length");
    parse_bad("cam_pitch", "10 m", "not an angle");
    /* Plain numbers take no unit. */
    parse_bad("match_distance", "2.0 m", "plain number");
    parse_bad("purity", "95 %", "plain number");
    /* Whole numbers, flags, syntax. */
    parse_bad("window", "16.5", "whole number");
    parse_bad("min_points", "7.3", "whole number");
    parse_bad("remove_singletons", "2", "0 or 1");
    parse_bad("window", "big", "not a number");
    parse_bad("window", "-", "not a number");
    parse_bad("window", ".", "not a number");
    parse_bad("cam_height", "1.0000000001 m", "at most 9 decimals");
    parse_bad("cam_height", "1e3 mm", "unit 'e3 mm'");
    parse_bad("cam_pitch", "200 deg", "out of range");
    parse_bad("window", "70000", "out of range");
    parse_bad("min_points", "-1", "out of range");
    parse_bad("match_distance", "99999999999999999", "out of range");
}
END_TEST

START_TEST(test_config_file_in_units)
{
    tl_config_t cfg, def;
    tl_config_default(&def);
    cfg = def;
    expect_parse("# a study\n"
                 "cam_height = 1.15 m   # higher\n"
                 "cam_pitch = 12.5 deg\n"
                 "match_distance = 2.0\n"
                 "  horizon_margin=-8\r\n"
                 "w_texture = 0\n",
                 &cfg, TL_OK, "");
    ck_assert_int_eq(cfg.cam_height_mm, 1150);
    ck_assert_uint_eq(cfg.cam_pitch, 2276); /* 2275.56 */
    ck_assert_uint_eq(cfg.match_distance, 2097152u);
    ck_assert_int_eq(cfg.horizon_margin_px, -8);
    ck_assert_uint_eq(cfg.w_texture, 0);
    ck_assert_uint_eq(cfg.window, def.window); /* untouched */

    /* The example: 10 without a unit was silently 0.05 deg. */
    cfg = def;
    expect_parse("cam_pitch = 10\n", &cfg, TL_ERR_INPUT,
                 "u.cfg:1: key 'cam_pitch': bad value '10': needs a unit: deg (e.g. cam_pitch = "
                 "10 deg)");
    /* Out of the type, then out of tl_config_check: the range in units. */
    expect_parse("\nwindow = 70000\n", &cfg, TL_ERR_INPUT,
                 "u.cfg:2: key 'window': bad value '70000': out of range (allowed 0 or 8 .. 64 px)");
    expect_parse("window = 3\n", &cfg, TL_ERR_CONFIG,
                 "u.cfg:1: key 'window': 3 px is out of range, allowed 0 or 8 .. 64 px");
    expect_parse("window = 3\n", &cfg, TL_ERR_CONFIG, "invalid in field 'window'");
    expect_parse("cam_pitch = 85 deg\n", &cfg, TL_ERR_CONFIG,
                 "key 'cam_pitch': 85 deg is out of range, allowed -79.997 .. 79.997 deg");
    expect_parse("cam_height = 20 m\n", &cfg, TL_ERR_CONFIG,
                 "key 'cam_height': 20 m is out of range, allowed 0.001 .. 10 m");
    expect_parse("purity = 0.5\n", &cfg, TL_ERR_CONFIG, "allowed 0.501 .. 1");
    expect_parse("match_distance = 2097152\n", &cfg, TL_ERR_INPUT,
                 "key 'match_distance': bad value '2097152': out of range (allowed 0 .. "
                 "4095.999999)");
    /* The range depends on the other settings: window within the image. */
    expect_parse("image_width = 32\nimage_height = 24\nwindow = 32\n", &cfg, TL_ERR_CONFIG,
                 "u.cfg:3: key 'window': 32 px is out of range, allowed 0 or 8 .. 24 px");
    /* A field the file did not set, made invalid by one it did. */
    expect_parse("image_height = 10\n", &cfg, TL_ERR_CONFIG, "u.cfg:1: key 'image_height'");
    /* Raw integer names are refused with the key to use. */
    expect_parse("cam_height_mm = 1150\n", &cfg, TL_ERR_INPUT,
                 "u.cfg:1: key 'cam_height_mm' is the integer field logs record; config files "
                 "take 'cam_height' in m units (e.g. cam_height = 1 m)");
    expect_parse("obstacle_ratio_q16 = 32768\n", &cfg, TL_ERR_INPUT, "take 'obstacle_ratio'");
    expect_parse("reserved0 = 0\n", &cfg, TL_ERR_INPUT, "key 'reserved0' is reserved");
    expect_parse("windw = 16\n", &cfg, TL_ERR_INPUT, "u.cfg:1: unknown key 'windw'");
    expect_parse("window = 16\nwindow = 8\n", &cfg, TL_ERR_INPUT,
                 "u.cfg:2: key 'window' is already set on line 1");
}
END_TEST

/* Every settable field: format then parse gives the same raw value. */
static void round_trip_value(const tl_config_field_t *f, int64_t raw)
{
    char text[64], why[128];
    int64_t back = 0;
    tl_config_format_raw(f, raw, text, sizeof text);
    ck_assert_msg(tl_config_parse_value(f, text, &back, why, sizeof why) == TL_OK,
                  "%s: %lld written as '%s' does not read back: %s", f->key, (long long)raw, text,
                  why);
    ck_assert_msg(back == raw, "%s: %lld written as '%s' reads back as %lld", f->key,
                  (long long)raw, text, (long long)back);
}

START_TEST(test_round_trip_through_units)
{
    tl_config_t def, back;
    char dir[256], path[300], msg[512], text[64];
    size_t i;
    tl_config_default(&def);

    /* The defaults, through a file: the same bits. */
    tl_tmpdir_make(dir, sizeof dir, "tl_check_config_units");
    snprintf(path, sizeof path, "%s/defaults.cfg", dir);
    ck_assert_int_eq(tl_config_file_write(path, &def, msg, sizeof msg), TL_OK);
    memset(&back, 0xA5, sizeof back);
    back.reserved0 = 0;
    ck_assert_msg(tl_config_file_read(path, &back, msg, sizeof msg) == TL_OK, "%s", msg);
    for (i = 0; i < tl_config_field_count; i++)
        ck_assert_msg(tl_config_field_get(&back, &tl_config_fields[i]) ==
                          tl_config_field_get(&def, &tl_config_fields[i]),
                      "%s differs after the round trip", tl_config_fields[i].name);
    tl_tmpdir_remove(dir);

    /* The defaults read as people write them. */
    tl_config_field_format(&def, field("cam_pitch"), text, sizeof text);
    ck_assert_str_eq(text, "10 deg");
    tl_config_field_format(&def, field("cam_height"), text, sizeof text);
    ck_assert_str_eq(text, "1 m");
    tl_config_field_format(&def, field("merge_distance"), text, sizeof text);
    ck_assert_str_eq(text, "0.15");
    tl_config_field_format(&def, field("match_distance"), text, sizeof text);
    ck_assert_str_eq(text, "1");
    tl_config_field_format(&def, field("purity"), text, sizeof text);
    ck_assert_str_eq(text, "0.95");
    tl_config_field_format(&def, field("fx"), text, sizeof text);
    ck_assert_str_eq(text, "160 px");

    /* Every value a valid config can hold in the fields whose range is
     * 16 bits or less (tl_config_check's range), the ends of their types,
     * and a spread over the others (the ends, powers of two and their
     * neighbours, a fixed sequence). */
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        int64_t lo, hi, v, clo, chi;
        uint64_t x;
        unsigned b;
        if (!f->key || f->unit == TL_UNIT_FLAG)
            continue;
        tl_config_type_range(f->type, &lo, &hi);
        if (f->type == TL_CFG_ANGLE)
            hi = 32767;
        round_trip_value(f, lo);
        round_trip_value(f, hi);
        ck_assert_int_eq(tl_config_field_range(&def, f, &clo, &chi), 0);
        if (chi - clo <= 65536) {
            for (v = clo; v <= chi; v++)
                round_trip_value(f, v);
            continue;
        }
        for (b = 0; b < 32; b++) {
            int64_t p = (int64_t)1 << b;
            if (p - 1 <= hi)
                round_trip_value(f, p - 1);
            if (p <= hi)
                round_trip_value(f, p);
            if (p + 1 <= hi)
                round_trip_value(f, p + 1);
            if (-p >= lo)
                round_trip_value(f, -p);
        }
        for (x = 0, b = 0; b < 5000; b++) {
            x = x * 6364136223846793005u + 1442695040888963407u;
            round_trip_value(f, lo + (int64_t)((x >> 16) % (uint64_t)(hi - lo + 1)));
        }
    }
}
END_TEST

START_TEST(test_ranges_from_the_core)
{
    tl_config_t def;
    int64_t lo, hi;
    tl_config_default(&def);
    ck_assert_int_eq(tl_config_field_range(&def, field("cam_pitch"), &lo, &hi), 0);
    ck_assert_int_eq(lo, -14563);
    ck_assert_int_eq(hi, 14563);
    ck_assert_int_eq(tl_config_field_range(&def, field("window"), &lo, &hi), 0);
    ck_assert_int_eq(lo, 0); /* 0: the automatic edge (1 .. TL_MIN_WINDOW - 1 are refused) */
    ck_assert_int_eq(hi, TL_MAX_WINDOW);
    ck_assert_int_eq(tl_config_field_range(&def, field("cam_height"), &lo, &hi), 0);
    ck_assert_int_eq(lo, 1);
    ck_assert_int_eq(hi, 10000);
    ck_assert_int_eq(tl_config_field_range(&def, field("obstacle_ratio"), &lo, &hi), 0);
    ck_assert_int_eq(lo, 1);
    ck_assert_int_eq(hi, 65536);
    /* Unbounded by the check: the whole type. */
    ck_assert_int_eq(tl_config_field_range(&def, field("match_distance"), &lo, &hi), 0);
    ck_assert_int_eq(lo, 0);
    ck_assert_int_eq(hi, UINT32_MAX);
    /* With every weight but one at 0, that one must stay above 0. */
    def.w_intensity = def.w_texture = def.w_contrast = 0;
    ck_assert_int_eq(tl_config_field_range(&def, field("w_color"), &lo, &hi), 0);
    ck_assert_int_eq(lo, 1);
    ck_assert_int_eq(hi, 256);
}
END_TEST

/* What tl_config_reference_write writes, as a malloc'd string. */
static char *reference_text(size_t *len)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&buf, &n);
    ck_assert_ptr_nonnull(fp);
    ck_assert_int_eq(tl_config_reference_write(fp), 0);
    ck_assert_int_eq(fclose(fp), 0);
    *len = n;
    return buf;
}

START_TEST(test_reference_up_to_date)
{
    static const tl_read_opts_t opt = {.max_bytes = 1u << 20, .allow_nul = 0, .what = "reference"};
    const char *src = getenv("TL_SOURCE_DIR");
    char path[512], msg[512], *committed = NULL;
    size_t len = 0, n, i;
    char *want = reference_text(&n);
    /* Every settable field is in it, with its key and raw name. */
    for (i = 0; i < tl_config_field_count; i++) {
        char row[128];
        if (!tl_config_fields[i].key)
            continue;
        snprintf(row, sizeof row, "| `%s` |", tl_config_fields[i].key);
        ck_assert_msg(strstr(want, row) != NULL, "reference lacks %s", row);
        snprintf(row, sizeof row, "`%s` ", tl_config_fields[i].name);
        ck_assert_msg(strstr(want, row) != NULL, "reference lacks %s", row);
    }
    if (!src) {
        free(want);
        fprintf(stderr, "TL_SOURCE_DIR unset: not comparing docs/config.md\n");
        return;
    }
    snprintf(path, sizeof path, "%s/docs/config.md", src);
    ck_assert_msg(tl_read_file(path, &opt, &committed, &len, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_msg(len == n && memcmp(committed, want, n) == 0,
                  "%s is out of date: regenerate it with "
                  "'build/test/port/common/check_config_units --write-reference docs/config.md'",
                  path);
    free(committed);
    free(want);
}
END_TEST

static int write_reference(const char *path)
{
    FILE *fp = fopen(path, "w");
    if (!fp || tl_config_reference_write(fp) != 0 || fclose(fp) != 0) {
        fprintf(stderr, "check_config_units: cannot write %s\n", path);
        return 1;
    }
    printf("wrote %s\n", path);
    return 0;
}

int main(int argc, char **argv)
{
    Suite *s;
    TCase *tc;
    if (argc == 3 && strcmp(argv[1], "--write-reference") == 0)
        return write_reference(argv[2]);
    if (argc != 1) {
        fprintf(stderr, "usage: check_config_units [--write-reference FILE]\n");
        return 2;
    }
    s = suite_create("config units");
    tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_conversions_exact);
    tcase_add_test(tc, test_units_refused);
    tcase_add_test(tc, test_config_file_in_units);
    tcase_add_test(tc, test_round_trip_through_units);
    tcase_add_test(tc, test_ranges_from_the_core);
    tcase_add_test(tc, test_reference_up_to_date);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
