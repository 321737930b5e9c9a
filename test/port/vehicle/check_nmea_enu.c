/*
 * Accuracy of the NMEA ENU conversion (port/vehicle/nmea_enu.c) against an
 * ellipsoidal reference: Vincenty's inverse formula on WGS-84 (implemented
 * here with libm: it is the reference, not the code under test, and good
 * to 0.1 mm). For origins from the equator to 85 degrees and across the
 * antimeridian, points in every direction out to 10 km must lie within
 * 1 cm of s * (sin az, cos az) from the origin (s the geodesic distance, az
 * its azimuth at the origin), both in the frame coordinates and in the
 * rounded poses. Then the re-centring: a 25 km drive east re-centres twice,
 * and across each re-centre positions and headings continue (less whole
 * map extents) as if nothing happened.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/nmea.h"
#include "tl_check.h"

#define PI 3.14159265358979323846
#define WGS84_A 6378137.0
#define WGS84_F (1.0 / 298.257223563)

/* Vincenty (1975) inverse: geodesic distance s (m) and the azimuth at the
 * first point (degrees clockwise from north). 0 on convergence. */
static int vincenty(double lat1, double lon1, double lat2, double lon2, double *s, double *az1)
{
    const double a = WGS84_A, f = WGS84_F, b = (1.0 - f) * WGS84_A;
    double L = (lon2 - lon1) * PI / 180.0, U1, U2, sU1, cU1, sU2, cU2, lam, lamp;
    double sl = 0, cl = 0, ss = 0, cs = 0, sigma = 0, sa, c2a = 0, c2sm = 0, C, u2, A, B, ds;
    int it;
    if (L > PI) {
        L -= 2.0 * PI;
    } else if (L < -PI) {
        L += 2.0 * PI;
    }
    U1 = atan((1.0 - f) * tan(lat1 * PI / 180.0));
    U2 = atan((1.0 - f) * tan(lat2 * PI / 180.0));
    sU1 = sin(U1);
    cU1 = cos(U1);
    sU2 = sin(U2);
    cU2 = cos(U2);
    lam = L;
    for (it = 0; it < 200; it++) {
        sl = sin(lam);
        cl = cos(lam);
        ss = sqrt((cU2 * sl) * (cU2 * sl) + (cU1 * sU2 - sU1 * cU2 * cl) *
                                                (cU1 * sU2 - sU1 * cU2 * cl));
        if (ss == 0.0) {
            *s = 0.0;
            *az1 = 0.0;
            return 0;
        }
        cs = sU1 * sU2 + cU1 * cU2 * cl;
        sigma = atan2(ss, cs);
        sa = cU1 * cU2 * sl / ss;
        c2a = 1.0 - sa * sa;
        c2sm = c2a != 0.0 ? cs - 2.0 * sU1 * sU2 / c2a : 0.0;
        C = f / 16.0 * c2a * (4.0 + f * (4.0 - 3.0 * c2a));
        lamp = lam;
        lam = L + (1.0 - C) * f * sa *
                      (sigma + C * ss * (c2sm + C * cs * (-1.0 + 2.0 * c2sm * c2sm)));
        if (fabs(lam - lamp) < 1e-13) {
            break;
        }
    }
    if (it == 200) {
        return -1;
    }
    u2 = c2a * (a * a - b * b) / (b * b);
    A = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)));
    B = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)));
    ds = B * ss * (c2sm + B / 4.0 * (cs * (-1.0 + 2.0 * c2sm * c2sm) -
                                     B / 6.0 * c2sm * (-3.0 + 4.0 * ss * ss) *
                                         (-3.0 + 4.0 * c2sm * c2sm)));
    *s = b * A * (sigma - ds);
    *az1 = atan2(cU2 * sl, cU1 * sU2 - sU1 * cU2 * cl) * 180.0 / PI;
    return 0;
}

/* The reference itself: a quarter meridian is 10001965.729 m (WGS-84). */
START_TEST(test_vincenty_reference)
{
    double s, az;
    ck_assert_int_eq(vincenty(0.0, 0.0, 90.0 - 1e-12, 0.0, &s, &az), 0);
    ck_assert_msg(fabs(s - 10001965.729) < 0.002, "%.4f", s);
    /* One degree of longitude on the equator: a * pi / 180. */
    ck_assert_int_eq(vincenty(0.0, 0.0, 0.0, 1.0, &s, &az), 0);
    ck_assert_msg(fabs(s - 111319.4908) < 0.0001, "%.5f", s);
    ck_assert_msg(fabs(az - 90.0) < 1e-9, "%.9f", az);
}
END_TEST

typedef struct {
    double upto_m, max_err_m;
    int n;
} tl_band_t;

/* Points in 24 directions at distances to 10 km around several origins:
 * the frame's (x, y) and the rounded pose against Vincenty. */
START_TEST(test_enu_accuracy)
{
    static const double origins[][2] = {
        {0.0, 0.0},      {30.0, 121.5},  {41.57, -93.75}, {55.8, 23.6},
        {70.0, 20.0},    {85.0, -40.0},  {-33.9, 151.2},  {-27.2, 153.05},
        {0.5, 179.995},  {64.1, -179.99},
    };
    static const double dists[] = {10.0, 100.0, 500.0, 1000.0, 2000.0, 5000.0, 7500.0, 10000.0};
    tl_band_t band[8];
    double worst_pose = 0.0;
    size_t i, j, k;
    memset(band, 0, sizeof band);
    for (j = 0; j < 8; j++) {
        band[j].upto_m = dists[j];
    }
    for (i = 0; i < sizeof origins / sizeof origins[0]; i++) {
        const double lat0 = origins[i][0], lon0 = origins[i][1];
        tl_nmea_origin_t o;
        char msg[200];
        tl_nmea_origin_clear(&o);
        o.recentre_m = 0.0; /* never: the conversion itself is measured */
        ck_assert_int_eq(tl_nmea_origin_set(&o, lat0, lon0, 0.0, 1, msg, sizeof msg), TL_OK);
        for (j = 0; j < 8; j++) {
            for (k = 0; k < 24; k++) {
                const double b = (double)k * 15.0 * PI / 180.0;
                double lat = lat0 + dists[j] / 111000.0 * cos(b);
                double lon = lon0 + dists[j] / (111000.0 * cos(lat0 * PI / 180.0)) * sin(b);
                double s, az, xyz[3], ex, ey, err;
                tl_nmea_fix_t fix;
                tl_nmea_pose_info_t info;
                tl_pose_t p;
                if (lon > 180.0) {
                    lon -= 360.0;
                } else if (lon < -180.0) {
                    lon += 360.0;
                }
                ck_assert_int_eq(vincenty(lat0, lon0, lat, lon, &s, &az), 0);
                tl_nmea_frame_coords(&o, lat, lon, 0.0, xyz);
                ex = s * sin(az * PI / 180.0);
                ey = s * cos(az * PI / 180.0);
                err = hypot(xyz[0] - ex, xyz[1] - ey);
                band[j].max_err_m = err > band[j].max_err_m ? err : band[j].max_err_m;
                band[j].n++;
                /* The pose: the same to the rounding to millimetres. */
                tl_nmea_fix_clear(&fix);
                fix.valid = TL_NMEA_POS | TL_NMEA_ALT | TL_NMEA_HEADING;
                fix.lat_deg = lat;
                fix.lon_deg = lon;
                fix.alt_m = 0.0;
                fix.heading_deg = az;
                ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, &info, msg,
                                                 sizeof msg), TL_OK);
                err = hypot(p.x_mm / 1000.0 - ex, p.y_mm / 1000.0 - ey);
                worst_pose = err > worst_pose ? err : worst_pose;
                ck_assert_msg(err <= 0.010, "origin (%g, %g), %g m at %g deg: pose %.4f m off",
                              lat0, lon0, dists[j], (double)k * 15.0, err);
            }
        }
    }
    printf("ENU vs Vincenty over %u origins x 24 directions:\n",
           (unsigned)(sizeof origins / sizeof origins[0]));
    for (j = 0; j < 8; j++) {
        printf("  at %6.0f m: max %.3f mm\n", band[j].upto_m, band[j].max_err_m * 1000.0);
        ck_assert_msg(band[j].max_err_m <= 0.010, "%g m: %.4f m", band[j].upto_m,
                      band[j].max_err_m);
    }
    printf("  poses (rounded to mm): max %.3f mm\n", worst_pose * 1000.0);
    /* Short ranges are far better than the bound: the conversion is exact
     * but for the plane. */
    ck_assert_msg(band[3].max_err_m <= 0.0001, "1 km: %.5f m", band[3].max_err_m);
}
END_TEST

/* Heading: an azimuth at the fix turned into the frame agrees with the
 * direction of the geodesic in the frame (the pose's BAM of the direction
 * to a point 1 m further along). */
START_TEST(test_enu_heading)
{
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_pose_t p;
    char msg[200];
    int k;
    tl_nmea_origin_clear(&o);
    ck_assert_int_eq(tl_nmea_origin_set(&o, 55.8, 23.6, 0.0, 1, msg, sizeof msg), TL_OK);
    for (k = 0; k < 8; k++) {
        /* A point 8 km away; the local north there, in the frame. */
        const double b = k * 45.0 * PI / 180.0;
        double lat = 55.8 + 8000.0 / 111000.0 * cos(b);
        double lon = 23.6 + 8000.0 / (111000.0 * cos(55.8 * PI / 180.0)) * sin(b);
        double a[3], c[3], dir_deg, bam;
        tl_nmea_frame_coords(&o, lat, lon, 0.0, a);
        tl_nmea_frame_coords(&o, lat + 1e-4, lon, 0.0, c); /* 11 m north */
        dir_deg = atan2(c[1] - a[1], c[0] - a[0]) * 180.0 / PI; /* CCW from x */
        tl_nmea_fix_clear(&fix);
        fix.valid = TL_NMEA_POS | TL_NMEA_HEADING;
        fix.lat_deg = lat;
        fix.lon_deg = lon;
        fix.heading_deg = 0.0; /* facing true north */
        ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, NULL, msg,
                                         sizeof msg), TL_OK);
        bam = dir_deg * 65536.0 / 360.0;
        bam = fmod(bam + 65536.0, 65536.0);
        ck_assert_msg(fabs(bam - p.heading) <= 1.0, "k %d: %u vs %.2f", k, p.heading, bam);
    }
}
END_TEST

/* A 25 km drive east along 55.8 N, a fix every 5 m, facing east (HDT 90):
 * two re-centres; across each one a pose continues the last one less the
 * re-centre's whole map extents, to a millimetre; the heading to a unit;
 * poses never leave recentre_m + one extent. */
START_TEST(test_recentre)
{
    const double extent_m = (double)TL_MAP_SIZE * TL_CELL_MM / 1000.0;
    tl_nmea_origin_t o;
    tl_nmea_fix_t fix;
    tl_nmea_pose_info_t info;
    tl_pose_t p, prev;
    char msg[200];
    int i, recentres = 0;
    double step_lon = 5.0 / (111320.0 * cos(55.8 * PI / 180.0)), prev_lon = 23.6;
    tl_nmea_origin_clear(&o);
    tl_nmea_fix_clear(&fix);
    fix.valid = TL_NMEA_POS | TL_NMEA_ALT | TL_NMEA_HEADING;
    fix.lat_deg = 55.8;
    fix.alt_m = 37.0;
    fix.heading_deg = 90.0;
    memset(&prev, 0, sizeof prev);
    for (i = 0; i <= 5000; i++) {
        double s, az, dx, dy;
        fix.lon_deg = 23.6 + i * step_lon;
        ck_assert_int_eq(tl_nmea_to_pose(&o, &fix, TL_NMEA_HEADING_HDT, &p, &info, msg,
                                         sizeof msg), TL_OK);
        ck_assert_msg(fabs(p.x_mm / 1000.0) <= o.recentre_m + extent_m &&
                      fabs(p.y_mm / 1000.0) <= o.recentre_m + extent_m, "pose %d %d", p.x_mm,
                      p.y_mm);
        if (info.recentre_x != 0 || info.recentre_y != 0) {
            recentres++;
            ck_assert_msg(info.dist_m > 10000.0 && info.dist_m < 10005.1, "%.3f", info.dist_m);
            printf("re-centre at fix %d, %.3f m out: by (%d, %d) extents\n", i, info.dist_m,
                   (int)info.recentre_x, (int)info.recentre_y);
        }
        if (i > 0) {
            /* The step in the frame, with the re-centre added back, is the
             * geodesic step (5 m along the parallel). */
            ck_assert_int_eq(vincenty(55.8, prev_lon, 55.8, fix.lon_deg, &s, &az), 0);
            dx = (p.x_mm + (double)info.recentre_x * extent_m * 1000.0 - prev.x_mm) / 1000.0;
            dy = (p.y_mm + (double)info.recentre_y * extent_m * 1000.0 - prev.y_mm) / 1000.0;
            ck_assert_msg(fabs(hypot(dx, dy) - s) <= 0.0015, "fix %d: step %.4f m, geodesic "
                          "%.4f m", i, hypot(dx, dy), s);
            ck_assert_msg(abs((int16_t)(uint16_t)(p.heading - prev.heading)) <= 1,
                          "fix %d: heading %u after %u", i, p.heading, prev.heading);
        }
        prev = p;
        prev_lon = fix.lon_deg;
    }
    ck_assert_int_eq(recentres, 2);
    ck_assert_uint_eq(o.recentres, 2);
}
END_TEST

TL_SUITE("nmea_enu", test_vincenty_reference, test_enu_accuracy, test_enu_heading,
         test_recentre)
