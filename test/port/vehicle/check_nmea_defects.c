/*
 * The ten NMEA defects found by feeding gpsd's receiver captures to the
 * parser (issue 14), one test each, written to fail before the fix: long
 * RTK sentences, CR CR LF, RMC with 11 and GGA with 15 fields, speed and
 * course of a no-fix sentence, fields that never expire, GLL and GNS,
 * VTG knots over km/h, one junk field losing a sentence, and a stationary
 * vehicle without a heading. The lines are taken from the captures in
 * ../shared/nmea (gpsd's regression suite), so the suite needs no file.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/nmea.h"
#include "nmea_sentence.h"
#include "tl_check.h"

static int feed(tl_nmea_fix_t *fix, const char *line)
{
    char msg[256] = "";
    return tl_nmea_parse(line, fix, msg, sizeof msg);
}

#define NEAR(a, b, tol) ck_assert_msg(fabs((a) - (b)) <= (tol), "%.12f != %.12f", (a), (b))

/* 1. Sentences over 82 characters: the RTK capture's GGA/RMC are 83-92
 * characters (others reach 203); long unknown sentences are ignored. */
START_TEST(test_long_sentences)
{
    tl_nmea_fix_t fix;
    char body[400];
    char msg[256] = "";
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, "$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,"
                                "278.161,M,-31.442,M,6.6,0133*6A\r\n"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    NEAR(fix.lat_deg, 41.0 + 34.49795459 / 60.0, 1e-12);
    NEAR(fix.lon_deg, -(93.0 + 45.03431408 / 60.0), 1e-12);
    ck_assert_int_eq(feed(&fix, "$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,"
                                "124.888,180320,11.5985,E,D*3F\r\n"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_SPEED);
    /* 203 characters of a known type are still read. */
    strcpy(body, "GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,"
                 "M,6.6,0133");
    while (strlen(sentence(body, "")) < 203) {
        strcat(body, ",");
    }
    ck_assert_int_eq(feed(&fix, sentence(body, "\r\n")), TL_OK);
    /* A long unknown or proprietary sentence is ignored, not an error. */
    strcpy(body, "GPGSV,3,1,12");
    while (strlen(body) < 150) {
        strcat(body, ",01,40,083,46");
    }
    ck_assert_int_eq(tl_nmea_parse(sentence(body, ""), &fix, msg, sizeof msg), TL_NMEA_IGNORED);
    strcpy(body, "PUBX,00");
    while (strlen(body) < 300) {
        strcat(body, ",123.456");
    }
    ck_assert_int_eq(tl_nmea_parse(sentence(body, ""), &fix, msg, sizeof msg), TL_NMEA_IGNORED);
    /* A known type beyond the limit is refused, saying so. */
    strcpy(body, "GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,"
                 "M,6.6,0133");
    while (strlen(sentence(body, "")) <= TL_NMEA_MAX_LEN) {
        strcat(body, ",");
    }
    ck_assert_int_eq(tl_nmea_parse(sentence(body, ""), &fix, msg, sizeof msg), TL_ERR_FORMAT);
    ck_assert_msg(strstr(msg, "longer than") != NULL, "%s", msg);
}
END_TEST

/* 2. The Telit PLS83-W ends its lines in CR CR LF. */
START_TEST(test_cr_cr_lf)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, "$GPGGA,043539.00,4333.190206,N,00127.618380,E,1,05,1.3,250.8,M,"
                                "50.0,M,,*62\r\r\n"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    ck_assert_int_eq(feed(&fix, "$GPVTG,,T,1.7,M,0.0,N,0.0,K,A*0B\r\r\r\n\n"), TL_OK);
    ck_assert_int_eq(feed(&fix, "$GPVTG,,T,1.7,M,0.0,N,0.0,K,A*0B\n\r"), TL_OK);
}
END_TEST

/* 3. Saab R4: RMC with 11 fields (mode letter, no variation direction);
 * SiRF-TriG: GGA with a 15th field. */
START_TEST(test_field_counts)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, "$GPRMC,130711.00,A,5012.790800,N,00806.879600,W,0.5,3.0,010611,,"
                                "A*6A"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    ck_assert_uint_eq(fix.year, 2011);
    NEAR(fix.course_deg, 3.0, 1e-12);
    ck_assert_int_eq(feed(&fix, "$GNGGA,074150.799,,,,,0,00,,,M,0.0,M,,0000,*64"), TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_POS));
    ck_assert_uint_eq(fix.time_ms, (7u * 3600u + 41u * 60u + 50u) * 1000u + 799u);
    ck_assert_int_eq(feed(&fix, "$GNGGA,074155.799,3114.8770,N,12135.2463,E,1,05,1.3,156.9,M,"
                                "8.3,M,,0000,4.9*77"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_ALT);
    NEAR(fix.alt_m, 156.9, 1e-12);
}
END_TEST

/* 4. Speed and course of a no-fix RMC (status V) or a mode-N VTG are not
 * a measurement. */
START_TEST(test_no_fix_motion)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, "$GPRMC,095257.809,V,2712.6404,S,15303.1201,E,0.00,0.00,080407,,,"
                                "A*64"), TL_OK);
    ck_assert(!(fix.valid & (TL_NMEA_POS | TL_NMEA_SPEED | TL_NMEA_COURSE)));
    ck_assert(fix.valid & (TL_NMEA_TIME | TL_NMEA_DATE));
    ck_assert_int_eq(feed(&fix, sentence("GPRMC,095258.809,A,2712.6404,S,15303.1201,E,1.50,"
                                         "90.00,080407,,,N", "")), TL_OK);
    ck_assert(!(fix.valid & (TL_NMEA_POS | TL_NMEA_SPEED | TL_NMEA_COURSE)));
    ck_assert_int_eq(feed(&fix, sentence("GPVTG,54.7,T,,M,5.5,N,10.2,K,N", "")), TL_OK);
    ck_assert(!(fix.valid & (TL_NMEA_SPEED | TL_NMEA_COURSE)));
    /* The same with mode A is valid. */
    ck_assert_int_eq(feed(&fix, sentence("GPVTG,54.7,T,,M,5.5,N,10.2,K,A", "")), TL_OK);
    ck_assert(fix.valid & TL_NMEA_SPEED);
    ck_assert(fix.valid & TL_NMEA_COURSE);
}
END_TEST

/* 5. Fields expire with their epoch; the date follows midnight. */
START_TEST(test_expiry)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    /* BT-451: the last stationary RMC, then a splice to 52 minutes earlier
     * with a GGA-only epoch. */
    ck_assert_int_eq(feed(&fix, "$GPRMC,152508.50,A,5547.82156,N,02334.14086,E,0.296,,091209,,,"
                                "A*76"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_SPEED);
    ck_assert_int_eq(feed(&fix, "$GPGGA,143306.00,5546.83315,N,02334.72613,E,1,08,1.28,129.9,M,"
                                "26.9,M,,*5B"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    ck_assert_msg(!(fix.valid & TL_NMEA_SPEED), "speed carried over from another epoch");
    ck_assert(!(fix.valid & TL_NMEA_STATUS));
    ck_assert(fix.valid & TL_NMEA_DATE); /* the same day */
    ck_assert_uint_eq(fix.day, 9);
    /* Untimed sentences belong to the epoch in progress: VTG after GGA. */
    ck_assert_int_eq(feed(&fix, "$GPVTG,221.16,T,,M,30.324,N,56.191,K,A*37"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_SPEED);
    ck_assert(fix.valid & TL_NMEA_ALT); /* from the GGA of the same epoch */

    /* Midnight: a GGA after 23:59:59 is on the next day. */
    ck_assert_int_eq(feed(&fix, sentence("GPRMC,235959.50,A,4807.038,N,01131.000,E,0.5,54.7,"
                                         "310399,,", "")), TL_OK);
    ck_assert_uint_eq(fix.year, 1999);
    ck_assert_int_eq(feed(&fix, sentence("GPGGA,000000.50,4807.038,N,01131.000,E,1,08,0.9,545.4,"
                                         "M,46.9,M,,", "")), TL_OK);
    ck_assert(fix.valid & TL_NMEA_DATE);
    ck_assert_uint_eq(fix.year, 1999);
    ck_assert_uint_eq(fix.month, 4);
    ck_assert_uint_eq(fix.day, 1);
    /* Leap years: 28 February 2024 to 29, 2100 is not one. */
    ck_assert_int_eq(feed(&fix, sentence("GPRMC,235959,A,4807.038,N,01131.000,E,0.5,54.7,280224,,",
                                         "")), TL_OK);
    ck_assert_int_eq(feed(&fix, sentence("GPGLL,4807.038,N,01131.000,E,000001,A,A", "")), TL_OK);
    ck_assert_uint_eq(fix.month, 2);
    ck_assert_uint_eq(fix.day, 29);
    ck_assert_int_eq(feed(&fix, sentence("GPRMC,235959,A,4807.038,N,01131.000,E,0.5,54.7,311299,,",
                                         "")), TL_OK);
    ck_assert_uint_eq(fix.year, 1999);
    ck_assert_int_eq(feed(&fix, sentence("GPGGA,000001,4807.038,N,01131.000,E,1,08,0.9,545.4,M,"
                                         "46.9,M,,", "")), TL_OK);
    ck_assert_uint_eq(fix.year, 2000);
    ck_assert_uint_eq(fix.month, 1);
    ck_assert_uint_eq(fix.day, 1);
}
END_TEST

/* 7. GLL and GNS give a fix. */
START_TEST(test_gll_gns)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, "$GPGLL,5547.82107,N,02334.14132,E,152504.50,A,A*67"), TL_OK);
    ck_assert_uint_eq(fix.valid & (TL_NMEA_POS | TL_NMEA_TIME), TL_NMEA_POS | TL_NMEA_TIME);
    ck_assert_uint_eq(fix.time_ms, (15u * 3600u + 25u * 60u + 4u) * 1000u + 500u);
    NEAR(fix.lat_deg, 55.0 + 47.82107 / 60.0, 1e-12);
    NEAR(fix.lon_deg, 23.0 + 34.14132 / 60.0, 1e-12);
    ck_assert_int_eq(feed(&fix, "$GPGLL,,,,,,V,N*64"), TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_POS));
    /* GLL status V or mode N: no position. */
    ck_assert_int_eq(feed(&fix, sentence("GPGLL,5547.82107,N,02334.14132,E,152505.50,V,N", "")),
                     TL_OK);
    ck_assert(!(fix.valid & TL_NMEA_POS));
    /* NMEA 2.x GLL without the mode field. */
    ck_assert_int_eq(feed(&fix, sentence("GPGLL,4916.45,N,12311.12,W,225444,A", "")), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);

    ck_assert_int_eq(feed(&fix, "$GNGNS,043539.00,4333.190206,N,00127.618380,E,AAAAN,14,1.3,"
                                "250.8,50.0,,,V*62"), TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    ck_assert(fix.valid & TL_NMEA_ALT);
    ck_assert(fix.valid & TL_NMEA_SATS);
    ck_assert_uint_eq(fix.satellites, 14);
    NEAR(fix.alt_m, 250.8, 1e-12);
    NEAR(fix.lat_deg, 43.0 + 33.190206 / 60.0, 1e-12);
    ck_assert_int_eq(feed(&fix, "$GNGNS,074150.799,,,,,NNNN,00,,,0.0,,0000*63"), TL_OK);
    ck_assert(!(fix.valid & (TL_NMEA_POS | TL_NMEA_ALT)));
    ck_assert(fix.valid & TL_NMEA_TIME);
}
END_TEST

/* 8. VTG gives knots and km/h: knots have more digits (0.12 kn = 0.0617
 * m/s; its 0.2 km/h would be 0.0556). */
START_TEST(test_vtg_knots)
{
    tl_nmea_fix_t fix;
    tl_nmea_fix_clear(&fix);
    ck_assert_int_eq(feed(&fix, sentence("GPVTG,54.7,T,,M,0.12,N,0.2,K,A", "")), TL_OK);
    NEAR(fix.speed_mps, 0.12 * 1852.0 / 3600.0, 1e-12);
    /* km/h when knots are empty. */
    ck_assert_int_eq(feed(&fix, sentence("GPVTG,54.7,T,,M,,N,0.2,K,A", "")), TL_OK);
    NEAR(fix.speed_mps, 0.2 / 3.6, 1e-12);
}
END_TEST

/* 9. One junk field drops that field, not the sentence (its time and date
 * stay); fix quality 9 is a fix. */
START_TEST(test_junk_field)
{
    tl_nmea_fix_t fix;
    char msg[256] = "";
    int rc;
    tl_nmea_fix_clear(&fix);
    rc = tl_nmea_parse(sentence("GPGGA,000012.00,8960.000000,N,00000.000000,E,0,00,99.9,,M,,M,,",
                                ""), &fix, msg, sizeof msg);
    ck_assert_msg(rc >= 0, "rejected: %s", msg);
    ck_assert(fix.valid & TL_NMEA_TIME);
    ck_assert_uint_eq(fix.time_ms, 12000u);
    ck_assert(!(fix.valid & TL_NMEA_POS));
    ck_assert_msg(strstr(msg, "latitude") != NULL, "message '%s' does not name the field", msg);
    rc = tl_nmea_parse(sentence("GPRMC,000013.00,V,,,,,,,2208-1,,,N", ""), &fix, msg, sizeof msg);
    ck_assert_msg(rc >= 0, "rejected: %s", msg);
    ck_assert(fix.valid & TL_NMEA_TIME);
    ck_assert_uint_eq(fix.time_ms, 13000u);
    ck_assert(!(fix.valid & TL_NMEA_DATE));
    ck_assert_msg(strstr(msg, "date") != NULL, "message '%s' does not name the field", msg);
    /* Quality 9 (SBAS on some receivers) is a fix. */
    rc = tl_nmea_parse(sentence("GPGGA,123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,",
                                ""), &fix, msg, sizeof msg);
    ck_assert_int_eq(rc, TL_OK);
    ck_assert(fix.valid & TL_NMEA_POS);
    ck_assert_uint_eq(fix.quality, 9);
}
END_TEST

/* 10. A stationary receiver leaves the course empty (BT-451: 15 of 26
 * epochs): the pose holds the last good heading and says so. */
START_TEST(test_stationary_heading)
{
    static const char *const lines[] = {
        "$GPRMC,152507.00,A,5547.82139,N,02334.14105,E,0.371,16.99,091209,,,A*5E",
        "$GPVTG,16.99,T,,M,0.371,N,0.687,K,A*06",
        "$GPGGA,152507.00,5547.82139,N,02334.14105,E,1,04,2.72,36.0,M,26.9,M,,*66",
        "$GPRMC,152507.50,A,5547.82145,N,02334.14098,E,0.309,,091209,,,A*73",
        "$GPVTG,,T,,M,0.309,N,0.572,K,A*29",
        "$GPGGA,152507.50,5547.82145,N,02334.14098,E,1,04,2.72,35.7,M,26.9,M,,*69",
    };
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_nmea_pose_info_t info;
    tl_pose_t p;
    char msg[256] = "";
    size_t i;
    uint16_t moving;
    tl_nmea_origin_clear(&o);
    tl_nmea_fix_clear(&fix);
    /* Standing still from the start: nothing to hold yet. */
    ck_assert_int_eq(feed(&fix, lines[3]), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, &info, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "no earlier heading") != NULL, "%s", msg);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(feed(&fix, lines[i]), TL_OK);
    }
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_COURSE, &p, &info, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq((int)info.heading_from, TL_NMEA_FROM_COURSE);
    moving = p.heading;
    ck_assert_uint_eq(moving, tl_nmea_heading_to_bam(16.99));
    for (; i < 6; i++) {
        ck_assert_int_eq(feed(&fix, lines[i]), TL_OK);
    }
    ck_assert(!(fix.valid & TL_NMEA_COURSE));
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_COURSE, &p, &info, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq((int)info.heading_from, TL_NMEA_FROM_HELD);
    /* Within a unit: the 1.5 m between the fixes turns north by 1e-7 deg. */
    ck_assert_msg(abs((int)p.heading - (int)moving) <= 1, "%u vs %u", p.heading, moving);
    /* HDT, when there is one, is used before holding. */
    ck_assert_int_eq(feed(&fix, "$HEHDT,4.0,T*2B"), TL_OK);
    ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_BEST, &p, &info, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq((int)info.heading_from, TL_NMEA_FROM_HDT);
    ck_assert_msg(abs((int)p.heading - (int)tl_nmea_heading_to_bam(4.0)) <= 1, "%u", p.heading);
}
END_TEST

TL_SUITE("nmea_defects", test_long_sentences, test_cr_cr_lf, test_field_counts,
         test_no_fix_motion, test_expiry, test_gll_gns, test_vtg_knots, test_junk_field,
         test_stationary_heading)
