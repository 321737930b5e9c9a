/*
 * NMEA 0183 parser and ENU conversion (port/vehicle/nmea*.c): GGA, RMC, HDT
 * and VTG from several talkers, empty fields, checksum errors, every bad
 * field named and dropped, bounded reads, the tangent-plane conversion
 * against hand-computed distances, REP-103 headings and golden integers for
 * determinism. The receiver defects of issue 14 are in check_nmea_defects.c,
 * the accuracy against Vincenty in check_nmea_enu.c, gpsd's captures in
 * check_nmea_reference.c.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/nmea.h"
#include "nmea_sentence.h"
#include "tl_check.h"

static int parse_body(const char *body, tl_nmea_fix_t *fix, char *msg, size_t len)
{
    return tl_nmea_parse(sentence(body, ""), fix, msg, len);
}

/* Parse must fail with rc and a message containing `want`. */
static void expect_error(const char *line, int rc, const char *want)
{
    tl_nmea_fix_t fix, before;
    char msg[256] = "";
    tl_nmea_fix_clear(&fix);
    fix.valid = 0x5a5u;
    fix.lat_deg = 1.25;
    before = fix;
    ck_assert_int_eq(tl_nmea_parse(line, &fix, msg, sizeof msg), rc);
    ck_assert_msg(strstr(msg, want) != NULL, "'%s': message '%s' lacks '%s'", line, msg, want);
    ck_assert_msg(memcmp(&fix, &before, sizeof fix) == 0, "fix changed on error");
}

#define NEAR(a, b, tol) ck_assert_msg(fabs((a) - (b)) <= (tol), "%.12f != %.12f", (a), (b))

START_TEST(test_gga)
{
    tl_nmea_fix_t fix;
    char msg[200] = "";
    tl_nmea_fix_clear(&fix);
    /* The classic example with its published checksum. */
    ck_assert_int_eq(tl_nmea_parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n",
                                   &fix, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(fix.talker, "GP");
    ck_assert_str_eq(fix.type, "GGA");
    ck_assert_uint_eq(fix.valid, TL_NMEA_TIME | TL_NMEA_POS | TL_NMEA_ALT | TL_NMEA_QUALITY |
                                 TL_NMEA_SATS | TL_NMEA_HDOP);
    ck_assert_uint_eq(fix.time_ms, (12u * 3600u + 35u * 60u + 19u) * 1000u);
    NEAR(fix.lat_deg, 48.0 + 7.038 / 60.0, 1e-12);
    NEAR(fix.lon_deg, 11.0 + 31.0 / 60.0, 1e-12);
    ck_assert_uint_eq(fix.quality, 1);
    ck_assert_uint_eq(fix.satellites, 8);
    NEAR(fix.hdop, 0.9, 1e-15);
    NEAR(fix.alt_m, 545.4, 1e-12);

    /* GN talker, southern/western hemispheres, fractional seconds, RTK. */
    ck_assert_int_eq(parse_body("GNGGA,235959.125,3351.1234,S,15112.5678,W,4,12,0.6,-12.5,M,20.1,M,1.0,0001",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(fix.talker, "GN");
    ck_assert_uint_eq(fix.time_ms, 86399125u);
    NEAR(fix.lat_deg, -(33.0 + 51.1234 / 60.0), 1e-12);
    NEAR(fix.lon_deg, -(151.0 + 12.5678 / 60.0), 1e-12);
    ck_assert_uint_eq(fix.quality, 4);
    NEAR(fix.alt_m, -12.5, 1e-12);
    /* Lowercase checksum digits are accepted. */
    ck_assert_int_eq(tl_nmea_parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",
                                   &fix, msg, sizeof msg), TL_OK);
}
END_TEST

START_TEST(test_rmc_hdt_vtg)
{
    tl_nmea_fix_t fix;
    char msg[200] = "";
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(tl_nmea_parse("$GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E*68",
                                   &fix, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(fix.valid, TL_NMEA_TIME | TL_NMEA_STATUS | TL_NMEA_POS | TL_NMEA_SPEED |
                                 TL_NMEA_COURSE | TL_NMEA_DATE);
    ck_assert_int_eq(fix.status, 'A');
    NEAR(fix.lat_deg, 49.0 + 16.45 / 60.0, 1e-12);
    NEAR(fix.lon_deg, -(123.0 + 11.12 / 60.0), 1e-12);
    NEAR(fix.speed_mps, 0.5 * 1852.0 / 3600.0, 1e-12);
    NEAR(fix.course_deg, 54.7, 1e-12);
    ck_assert_uint_eq(fix.year, 1994);
    ck_assert_uint_eq(fix.month, 11);
    ck_assert_uint_eq(fix.day, 19);
    /* NMEA 2.3 mode and 4.1 navigational status fields. */
    ck_assert_int_eq(parse_body("GNRMC,083559.00,A,4717.11437,N,00833.91522,E,0.004,77.52,091202,,,A,V",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(fix.year, 2002);

    ck_assert_int_eq(parse_body("HEHDT,274.07,T", &fix, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(fix.talker, "HE");
    ck_assert(fix.valid & TL_NMEA_HEADING);
    ck_assert(fix.valid & TL_NMEA_POS); /* kept from the RMC */
    NEAR(fix.heading_deg, 274.07, 1e-12);

    ck_assert_int_eq(parse_body("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A", &fix, msg, sizeof msg),
                     TL_OK);
    NEAR(fix.course_deg, 54.7, 1e-12);
    NEAR(fix.speed_mps, 5.5 * 1852.0 / 3600.0, 1e-12); /* knots, not km/h */
    ck_assert_int_eq(parse_body("GPVTG,,T,,M,5.0,N,,K", &fix, msg, sizeof msg), TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_COURSE));
    NEAR(fix.speed_mps, 5.0 * 1852.0 / 3600.0, 1e-12);
}
END_TEST

START_TEST(test_ignored_and_empty)
{
    tl_nmea_fix_t fix, before;
    char msg[200] = "";
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(parse_body("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    before = fix;
    ck_assert_int_eq(parse_body("GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00",
                                &fix, msg, sizeof msg), TL_NMEA_IGNORED);
    ck_assert(strstr(msg, "GSV") != NULL);
    ck_assert_int_eq(parse_body("PUBX,00,081350.00,4717.113210,N", &fix, msg, sizeof msg),
                     TL_NMEA_IGNORED);
    ck_assert(memcmp(&fix, &before, sizeof fix) == 0);

    /* No fix yet: everything empty except quality 0. */
    ck_assert_int_eq(parse_body("GPGGA,,,,,,0,00,99.99,,,,,,", &fix, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(fix.valid, TL_NMEA_QUALITY | TL_NMEA_SATS | TL_NMEA_HDOP);
    ck_assert_uint_eq(fix.quality, 0);
    /* Coordinates with quality 0 are not a position. */
    ck_assert_int_eq(parse_body("GPGGA,123519,4807.038,N,01131.000,E,0,00,,545.4,M,,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert(!(fix.valid & (TL_NMEA_POS | TL_NMEA_ALT)));
    ck_assert(fix.valid & TL_NMEA_TIME);
    ck_assert_int_eq(parse_body("GPRMC,,V,,,,,,,,,,N", &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(fix.status, 'V');
    ck_assert(!(fix.valid & (TL_NMEA_POS | TL_NMEA_TIME | TL_NMEA_DATE | TL_NMEA_COURSE)));
    /* A position flagged 'V' (warning) is not valid either. */
    ck_assert_int_eq(parse_body("GPRMC,225446,V,4916.45,N,12311.12,W,,,191194,,", &fix, msg,
                                sizeof msg), TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_POS));
    ck_assert_int_eq(parse_body("GPHDT,,T", &fix, msg, sizeof msg), TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_HEADING));
}
END_TEST

START_TEST(test_checksum)
{
    expect_error("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48", TL_ERR_CORRUPT,
                 "expected 47, found 48");
    expect_error("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_ERR_FORMAT,
                 "checksum missing: expected '*47'");
    expect_error("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4G", TL_ERR_FORMAT,
                 "expected 47, found '4G'");
    expect_error("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4", TL_ERR_FORMAT,
                 "expected '*47'");
    expect_error("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47x", TL_ERR_FORMAT,
                 "expected '*47'");
    /* A flipped digit in a field is caught by the checksum. */
    expect_error("$GPGGA,123519,4807.039,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47", TL_ERR_CORRUPT,
                 "found 47");
}
END_TEST

/* A field-level problem drops the field: the sentence is still read
 * (TL_NMEA_PARTIAL), the field's bit is clear, msg names it. */
static void expect_dropped(const char *body, uint32_t gone, const char *want)
{
    tl_nmea_fix_t fix;
    char msg[256] = "";
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(tl_nmea_parse(sentence(body, ""), &fix, msg, sizeof msg), TL_NMEA_PARTIAL);
    ck_assert_msg(strstr(msg, want) != NULL, "'%s': message '%s' lacks '%s'", body, msg, want);
    ck_assert_msg(strstr(msg, "dropped") != NULL, "'%s': message '%s'", body, msg);
    ck_assert_msg(!(fix.valid & gone), "'%s': valid 0x%x still has 0x%x", body, fix.valid, gone);
}

START_TEST(test_bad_fields)
{
    char line[400];
    char msg[64];
    char *unterminated;
    tl_nmea_fix_t fix;
    expect_dropped("GPGGA,123519,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "latitude");
    expect_dropped("GPGGA,123519,4867.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "latitude: '4867.038' has 67.038 minutes");
    expect_dropped("GPGGA,123519,48.1173,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "latitude: '48.1173' is not ddmm.mmmm");
    expect_dropped("GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "latitude: hemisphere 'X'");
    expect_dropped("GPGGA,123519,4807.038,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "latitude: value '4807.038' and hemisphere ''");
    expect_dropped("GPGGA,123519,4807.038,N,18131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "longitude: '18131.000' is 181.516667 degrees, beyond 180");
    expect_dropped("GPGGA,123519,4807.038,N,0113-1.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "longitude");
    expect_dropped("GPGGA,123519,,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_POS,
                   "longitude is given without latitude");
    expect_dropped("GPGGA,123519,4807.038,N,01131.000,E,12,08,0.9,545.4,M,46.9,M,,",
                   TL_NMEA_POS | TL_NMEA_QUALITY, "fix quality: 12 is above 9");
    expect_dropped("GPGGA,123519,4807.038,N,01131.000,E,1,8.5,0.9,545.4,M,46.9,M,,", TL_NMEA_SATS,
                   "satellites: '8.5' is not an integer");
    expect_dropped("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9x,545.4,M,46.9,M,,", TL_NMEA_HDOP,
                   "hdop: '0.9x'");
    expect_dropped("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,5.4.5,M,46.9,M,,", TL_NMEA_ALT,
                   "altitude: '5.4.5'");
    expect_dropped("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,F,46.9,M,,", TL_NMEA_ALT,
                   "altitude unit: 'F'");
    expect_dropped("GPGGA,1235,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_TIME,
                   "time: '1235' is not hhmmss");
    expect_dropped("GPGGA,246000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", TL_NMEA_TIME,
                   "time: '246000' is not a time of day");
    expect_error(sentence("GPGGA,123519,4807.038,N,01131.000,E,1,08", ""), TL_ERR_FORMAT,
                 "GGA: 7 fields after the address, expected at least 9");
    expect_dropped("GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,321194,020.3,E", TL_NMEA_DATE,
                   "date: '321194'");
    expect_dropped("GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,300294,020.3,E", TL_NMEA_DATE,
                   "date: '300294' has no such day");
    expect_dropped("GPRMC,225446,X,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E",
                   TL_NMEA_STATUS | TL_NMEA_POS, "status: 'X'");
    expect_dropped("GPRMC,225446,A,4916.45,N,12311.12,W,000.5,361.0,191194,020.3,E",
                   TL_NMEA_COURSE, "course: 361.0 is outside 0..360");
    expect_dropped("GPRMC,225446,A,4916.45,N,12311.12,W,-1,054.7,191194,020.3,E", TL_NMEA_SPEED,
                   "speed: '-1'");
    expect_dropped("GPHDT,274.07,M", TL_NMEA_HEADING, "heading reference: 'M'");
    expect_dropped("GPHDT,abc,T", TL_NMEA_HEADING, "heading: 'abc'");
    expect_dropped("GPVTG,054.7,T,034.4,M,,N,010.2,X", TL_NMEA_SPEED, "speed unit: 'X'");
    expect_error(sentence("GPGG,1", ""), TL_ERR_FORMAT, "address 'GPGG'");
    expect_error(sentence("GPgga,1", ""), TL_ERR_FORMAT, "address 'GPgga'");
    expect_error("GPGGA,1*00", TL_ERR_FORMAT, "does not start with '$'");
    expect_error("", TL_ERR_FORMAT, "does not start with '$'");
    expect_error("$GPHDT,1\t,T*00", TL_ERR_FORMAT, "byte 0x09 at column 9");
    expect_error(sentence("GPHDT,1", "\r\nx\r\n"), TL_ERR_FORMAT, "byte 0x0D");
    /* 15 significant digits at most. */
    expect_dropped("GPHDT,1.000000000000000,T", TL_NMEA_HEADING, "heading");

    /* Length: TL_NMEA_MAX_LEN characters pass (with CR LF after them), one
     * more does not for a type that is read, an unknown type is ignored. */
    memset(line, 0, sizeof line);
    strcpy(line, "GPHDT,1.5,T,");
    while (strlen(sentence(line, "")) < TL_NMEA_MAX_LEN) {
        strcat(line, ",");
    }
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(tl_nmea_parse(sentence(line, "\r\n"), &fix, msg, sizeof msg), TL_OK);
    strcat(line, ",");
    expect_error(sentence(line, "\r\n"), TL_ERR_FORMAT, "longer than 255");
    while (strlen(sentence(line, "")) < 350) {
        strcat(line, ",");
    }
    expect_error(sentence(line, ""), TL_ERR_FORMAT, "longer than 255");
    memcpy(line, "GPTXT", 5);
    ck_assert_int_eq(tl_nmea_parse(sentence(line, ""), &fix, msg, sizeof msg), TL_NMEA_IGNORED);

    /* A buffer with no NUL at all: the scan stops at the limit (ASan would
     * flag a read past the allocation). */
    unterminated = (char *)malloc(TL_NMEA_MAX_LEN + 64);
    ck_assert_ptr_nonnull(unterminated);
    memset(unterminated, '$', TL_NMEA_MAX_LEN + 64);
    ck_assert_int_eq(tl_nmea_parse(unterminated, &fix, msg, sizeof msg), TL_ERR_FORMAT);
    memcpy(unterminated, "$GPGGA,", 7);
    ck_assert_int_eq(tl_nmea_parse(unterminated, &fix, msg, sizeof msg), TL_ERR_FORMAT);
    memcpy(unterminated, "$GPGSV,", 7);
    ck_assert_int_eq(tl_nmea_parse(unterminated, &fix, msg, sizeof msg), TL_NMEA_IGNORED);
    free(unterminated);

    ck_assert_int_eq(tl_nmea_parse(NULL, &fix, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_nmea_parse("$GPHDT,1,T*00", NULL, msg, sizeof msg), TL_ERR_NULL);
    /* A tiny message buffer is truncated, never overrun. */
    ck_assert_int_eq(tl_nmea_parse("$GPHDT,1,T*00", &fix, msg, 4), TL_ERR_CORRUPT);
    ck_assert_uint_eq(strlen(msg), 3);
    ck_assert_int_eq(tl_nmea_parse("$GPHDT,1,T*00", &fix, NULL, 0), TL_ERR_CORRUPT);
}
END_TEST

START_TEST(test_origin_radii)
{
    tl_nmea_origin_t o;
    double xyz[3];
    char msg[200] = "";
    /* Published lengths of one degree on WGS-84 (from the radii of
     * curvature): latitude 110574 m at the equator and 111694 m at the pole;
     * longitude 111319.49 m (a * pi / 180) at the equator and 55800 m at 60
     * degrees. A thousandth of a degree is a thousandth of those (to the
     * plane's shortening, far below the tolerances). */
    tl_nmea_origin_clear(&o);
    ck_assert_int_eq(tl_nmea_origin_set(&o, 0.0, 0.0, 0.0, 0, msg, sizeof msg), TL_OK);
    tl_nmea_frame_coords(&o, 0.001, 0.0, 0.0, xyz);
    NEAR(xyz[1], 110.574, 0.001);
    NEAR(xyz[0], 0.0, 1e-9);
    tl_nmea_frame_coords(&o, 0.0, 0.001, 0.0, xyz);
    NEAR(xyz[0], 111.3194908, 0.00001);
    NEAR(xyz[1], 0.0, 1e-9);
    ck_assert_int_eq(tl_nmea_origin_set(&o, 89.999, 0.0, 0.0, 0, msg, sizeof msg), TL_OK);
    tl_nmea_frame_coords(&o, 90.0, 0.0, 0.0, xyz);
    NEAR(xyz[1], 111.694, 0.001);
    ck_assert_int_eq(tl_nmea_origin_set(&o, 60.0, 0.0, 0.0, 0, msg, sizeof msg), TL_OK);
    tl_nmea_frame_coords(&o, 60.0, 0.001, 0.0, xyz);
    NEAR(xyz[0], 55.800, 0.005);
    /* Up is up: 10 m higher at the origin. */
    tl_nmea_frame_coords(&o, 60.0, 0.0, 10.0, xyz);
    NEAR(xyz[2], 10.0, 1e-9);
    NEAR(xyz[0], 0.0, 1e-9);
    NEAR(xyz[1], 0.0, 1e-9);

    ck_assert_int_eq(tl_nmea_origin_set(&o, 90.5, 0.0, 0.0, 0, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert(strstr(msg, "latitude 90.5") != NULL);
    ck_assert_int_eq(tl_nmea_origin_set(&o, 0.0, -181.0, 0.0, 0, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert(strstr(msg, "longitude -181") != NULL);
    ck_assert_int_eq(tl_nmea_origin_set(&o, NAN, 0.0, 0.0, 0, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_int_eq(tl_nmea_origin_set(NULL, 0.0, 0.0, 0.0, 0, msg, sizeof msg), TL_ERR_NULL);
}
END_TEST

START_TEST(test_enu)
{
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_pose_t p;
    char msg[200] = "";
    tl_nmea_origin_clear(&o);
    tl_nmea_fix_clear(&fix);
    /* The first fix defines the origin: lat 48 N, lon 11 E, 500 m. */
    ck_assert_int_eq(parse_body("GPGGA,100000,4800.000,N,01100.000,E,1,10,0.8,500.0,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(parse_body("GPHDT,0.0,T", &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert(o.set && o.has_alt);
    ck_assert_int_eq(p.x_mm, 0);
    ck_assert_int_eq(p.y_mm, 0);
    ck_assert_int_eq(p.z_mm, 0);
    ck_assert_uint_eq(p.heading, 16384);

    /* 0.001 degree north (0.06 minutes) is 111.2 m; 2.5 m up. */
    ck_assert_int_eq(parse_body("GPGGA,100001,4800.060,N,01100.000,E,1,10,0.8,502.5,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(p.x_mm, 0);
    ck_assert_msg(abs(p.y_mm - 111200) <= 500, "north %d mm", p.y_mm);
    ck_assert_msg(abs(p.z_mm - 2499) <= 1, "up %d mm", p.z_mm); /* 1 mm of curvature */

    /* 0.001 degree east scales with cos(48) = 0.66913: 74.5 m (N(48) > M). */
    ck_assert_int_eq(parse_body("GPGGA,100002,4800.000,N,01100.060,E,1,10,0.8,500.0,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert_msg(abs(p.x_mm - 74550) <= 300, "east %d mm", p.x_mm);
    ck_assert_int_eq(p.y_mm, 0);
    /* West and south are negative. */
    ck_assert_int_eq(parse_body("GPGGA,100003,4759.940,N,01059.940,E,1,10,0.8,499.0,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert_msg(abs(p.x_mm + 74550) <= 300, "east %d mm", p.x_mm);
    ck_assert_msg(abs(p.y_mm + 111200) <= 500, "north %d mm", p.y_mm);
    ck_assert_msg(abs(p.z_mm + 1001) <= 1, "up %d mm", p.z_mm); /* 1.5 mm of curvature */

    /* Across the antimeridian: 179.999 E to 179.999 W is 0.002 degrees east. */
    ck_assert_int_eq(tl_nmea_origin_set(&o, 0.0, 179.999, 0.0, 0, msg, sizeof msg), TL_OK);
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(parse_body("GPRMC,000000,A,0000.000,N,17959.940,W,1.0,90.0,010124,,", &fix,
                                msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_COURSE, &p, NULL, msg, sizeof msg),
                     TL_OK);
    ck_assert_msg(abs(p.x_mm - 222639) <= 2, "east %d mm", p.x_mm);
    ck_assert_int_eq(p.z_mm, -4); /* no altitude in RMC: at the origin's, 4 mm below the plane */
    ck_assert_uint_eq(p.heading, 0);
}
END_TEST

START_TEST(test_pose_errors)
{
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_pose_t p, before;
    char msg[200] = "";
    tl_nmea_origin_clear(&o);
    tl_nmea_fix_clear(&fix);
    memset(&p, 0x11, sizeof p);
    before = p;
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert(strstr(msg, "no valid position") != NULL);
    ck_assert_int_eq(parse_body("GPGGA,100000,4800.000,N,01100.000,E,1,10,0.8,500.0,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert(strstr(msg, "HDT") != NULL);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_COURSE, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert(strstr(msg, "course") != NULL);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, (tl_nmea_heading_source_t)7, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert(memcmp(&p, &before, sizeof p) == 0);
    ck_assert(!o.set); /* a failed conversion does not define the origin */
    ck_assert_int_eq(tl_nmea_to_pose(NULL, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg),
                     TL_ERR_NULL);
    /* BEST falls back to the course when there is no HDT. */
    ck_assert_int_eq(parse_body("GPVTG,270.0,T,,M,1.0,N,,K", &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(p.heading, 32768);
    /* and prefers HDT when both are there. */
    ck_assert_int_eq(parse_body("GPHDT,180.0,T", &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(p.heading, 49152);
    /* Farther than int32 millimetres reach. */
    ck_assert_int_eq(tl_nmea_origin_set(&o, 0.0, 0.0, 0.0, 0, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(parse_body("GPGGA,100000,4800.000,N,01100.000,E,1,10,0.8,500.0,M,47.0,M,,",
                                &fix, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert(strstr(msg, "2147 km") != NULL);
}
END_TEST

START_TEST(test_heading)
{
    ck_assert_uint_eq(tl_nmea_heading_to_bam(0.0), 16384);    /* north */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(90.0), 0);       /* east */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(180.0), 49152);  /* south */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(270.0), 32768);  /* west */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(360.0), 16384);
    ck_assert_uint_eq(tl_nmea_heading_to_bam(45.0), 8192);    /* north-east */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(315.0), 24576);  /* north-west */
    /* Rounded to nearest: 0.001 deg is 0.18 units, 0.003 deg is 0.55. */
    ck_assert_uint_eq(tl_nmea_heading_to_bam(0.001), 16384);
    ck_assert_uint_eq(tl_nmea_heading_to_bam(0.003), 16383);
    ck_assert_uint_eq(tl_nmea_heading_to_bam(90.003), 65535);
    ck_assert_uint_eq(tl_nmea_heading_to_bam(NAN), 0);
}
END_TEST

/* Golden integers: computed once from this implementation and checked to
 * be plausible by the hand estimates in test_enu and against Vincenty in
 * check_nmea_enu.c; any change in parsing or arithmetic on any machine
 * shows up here. (The ECEF conversion moved the third point by 10 mm from
 * the old radii-of-curvature one: the old error at 300 m, 52.5 N.) */
START_TEST(test_determinism)
{
    static const char *const bodies[] = {
        "GNGGA,101010.10,5230.12345,N,01323.45678,E,4,14,0.7,34.567,M,39.1,M,1.2,0042",
        "GNHDT,123.456,T",
        "GNGGA,101010.20,5230.13000,N,01323.40000,E,4,14,0.7,35.001,M,39.1,M,1.2,0042",
        "GNRMC,101010.30,A,5229.98765,N,01323.60001,E,3.21,301.99,150624,,,R",
        "GNGGA,101010.40,5229.98765,N,01323.60001,E,4,14,0.7,33.333,M,39.1,M,1.2,0042",
    };
    static const int32_t golden[][5] = {
        /* x, y, z mm, heading, where it came from */
        {0, 0, 0, 59446, TL_NMEA_FROM_HDT},
        /* 64 m west: the meridians' convergence turns the heading by 0.14 unit */
        {-64263, 12148, 434, 59445, TL_NMEA_FROM_HDT},
        /* RMC: a new epoch without altitude (put at the origin's: z is the
         * 7 mm the plane rises over 300 m); the HDT of two epochs ago expired */
        {162115, -251855, -7, 26945, TL_NMEA_FROM_COURSE},
        /* GGA-only epoch: no course, the last one held */
        {162115, -251855, -1241, 26945, TL_NMEA_FROM_HELD},
    };
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_nmea_pose_info_t info;
    tl_pose_t p;
    char msg[200] = "";
    size_t i, k = 0;
    tl_nmea_origin_clear(&o);
    tl_nmea_fix_clear(&fix);
    for (i = 0; i < sizeof bodies / sizeof bodies[0]; i++) {
        ck_assert_int_eq(parse_body(bodies[i], &fix, msg, sizeof msg), TL_OK);
        if (i == 0) {
            continue; /* no heading yet */
        }
        ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, &info, msg,
                                         sizeof msg), TL_OK);
        ck_assert_int_eq((int)info.heading_from, golden[k][4]);
        ck_assert_int_eq(p.x_mm, golden[k][0]);
        ck_assert_int_eq(p.y_mm, golden[k][1]);
        ck_assert_int_eq(p.z_mm, golden[k][2]);
        ck_assert_int_eq(p.heading, golden[k][3]);
        k++;
    }
    ck_assert_int_eq(o.set, 1);
}
END_TEST

TL_SUITE("nmea", test_gga, test_rmc_hdt_vtg, test_ignored_and_empty, test_checksum,
         test_bad_fields, test_origin_radii, test_enu, test_pose_errors, test_heading,
         test_determinism)
