/*
 * NMEA fixes to poses: WGS-84 geodetic to ECEF to a local tangent plane,
 * re-centred as the vehicle travels.
 *
 * Why ECEF: the earlier per-origin radii of curvature (east = dlon * N(lat0)
 * * cos(lat0)) ignore that the cosine changes with latitude; at 55.8 N the
 * error was 41 mm at 1 km and 1 m at 5 km. The ECEF difference rotated
 * into the origin's east-north-up axes is exact; what remains is the plane
 * itself, which shortens a geodesic of length s by s^3 / 6R^2 (4 mm at
 * 10 km), hence the re-centring distance.
 *
 * Why the re-centred frame keeps the old axes: the core's map is a torus
 * indexed by world cell, so it can follow a translation by whole map
 * extents (TL_MAP_EXTENT_MM) without touching a cell, but not a rotation.
 * The tangent plane at the new origin with the old x axis laid onto it
 * (and y = z x x) agrees with the old frame near the vehicle to second
 * order (a tilt of d/R, 0.0016 rad at 10 km, changes lengths by 1e-6), so
 * what the map holds around the vehicle stays where it is. The frame's y
 * axis drifts from true north as the vehicle travels east (by the meridian
 * convergence); headings are turned from true north to the frame at every
 * fix, so they agree with positions everywhere.
 *
 * Only + - * / and sqrt on doubles: sin, cos and atan are series here, so
 * every machine computes the same bits (the build has -ffp-contract=off).
 */
#include <math.h> /* sqrt only: IEEE-exact */
#include <string.h>

#include "nmea_internal.h"

#define TL_NMEA_PI 3.14159265358979323846
#define TL_WGS84_A 6378137.0
#define TL_WGS84_F (1.0 / 298.257223563)
#define TL_NMEA_DEG (TL_NMEA_PI / 180.0)

/* sin and cos of |x| <= pi/4 by their Taylor series to x^23 and x^22: the
 * first term left out is below 1e-27 there. */
static void tl_nmea_sincos_small(double x, double *s, double *c)
{
    const double y = x * x;
    double fs = 1.0, fc = 1.0, rs, rc, cs[12], cc[12];
    int k;
    cs[0] = 1.0;
    cc[0] = 1.0;
    for (k = 1; k < 12; k++) {
        fc *= (double)(2 * k - 1) * (double)(2 * k);   /* (2k)! */
        fs *= (double)(2 * k) * (double)(2 * k + 1);   /* (2k+1)! */
        cc[k] = ((k & 1) ? -1.0 : 1.0) / fc;
        cs[k] = ((k & 1) ? -1.0 : 1.0) / fs;
    }
    rs = cs[11];
    rc = cc[11];
    for (k = 10; k >= 0; k--) {
        rs = rs * y + cs[k];
        rc = rc * y + cc[k];
    }
    *s = rs * x;
    *c = rc;
}

void tl_nmea_sincos_deg(double deg, double *s, double *c)
{
    double q = deg / 90.0, r, a, b;
    int64_t k;
    if (!(q > -1e15 && q < 1e15)) {
        *s = 0.0; /* NaN or absurd: callers range-check first */
        *c = 1.0;
        return;
    }
    k = (int64_t)(q >= 0.0 ? q + 0.5 : q - 0.5);
    r = deg - (double)k * 90.0; /* within +-45 */
    tl_nmea_sincos_small(r * TL_NMEA_DEG, &a, &b);
    switch ((int)(((k % 4) + 4) % 4)) {
    case 0: *s = a; *c = b; break;
    case 1: *s = b; *c = -a; break;
    case 2: *s = -a; *c = -b; break;
    default: *s = -b; *c = a; break;
    }
}

double tl_nmea_atan2_deg(double y, double x)
{
    double ax = x < 0.0 ? -x : x, ay = y < 0.0 ? -y : y, t, t2, sum, term, a;
    int swap, k;
    if (!(ax > 0.0) && !(ay > 0.0)) {
        return 0.0;
    }
    swap = ay > ax;
    t = swap ? ax / ay : ay / ax;                 /* 0..1 */
    /* atan(t) = 2 atan(t / (1 + sqrt(1 + t^2))), twice: t <= tan(pi/16). */
    t = t / (1.0 + sqrt(1.0 + t * t));
    t = t / (1.0 + sqrt(1.0 + t * t));
    t2 = t * t;
    term = t;
    sum = 0.0;
    for (k = 0; k < 14; k++) {                    /* t^29 / 29 < 1e-21 */
        sum += ((k & 1) ? -term : term) / (double)(2 * k + 1);
        term *= t2;
    }
    a = 4.0 * sum / TL_NMEA_DEG;
    if (swap) {
        a = 90.0 - a;
    }
    if (x < 0.0) {
        a = 180.0 - a;
    }
    return y < 0.0 ? -a : a;
}

/* ECEF position and the east/north/up unit vectors at a geodetic point. */
static void tl_nmea_geodetic(double lat_deg, double lon_deg, double h, double p[3],
                             double east[3], double north[3], double up[3])
{
    const double e2 = TL_WGS84_F * (2.0 - TL_WGS84_F);
    double sp, cp, sl, cl, n;
    tl_nmea_sincos_deg(lat_deg, &sp, &cp);
    tl_nmea_sincos_deg(lon_deg, &sl, &cl);
    n = TL_WGS84_A / sqrt(1.0 - e2 * sp * sp);
    p[0] = (n + h) * cp * cl;
    p[1] = (n + h) * cp * sl;
    p[2] = (n * (1.0 - e2) + h) * sp;
    east[0] = -sl;
    east[1] = cl;
    east[2] = 0.0;
    north[0] = -sp * cl;
    north[1] = -sp * sl;
    north[2] = cp;
    up[0] = cp * cl;
    up[1] = cp * sl;
    up[2] = sp;
}

static double tl_nmea_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void tl_nmea_origin_clear(tl_nmea_origin_t *origin)
{
    if (origin != NULL) {
        memset(origin, 0, sizeof *origin);
        origin->recentre_m = TL_NMEA_RECENTRE_M;
    }
}

static int tl_nmea_check_geodetic(const char *what, double lat_deg, double lon_deg,
                                  double alt_m, int has_alt, char *msg, size_t msg_len)
{
    /* The negated tests also refuse NaN. */
    if (!(lat_deg >= -90.0 && lat_deg <= 90.0)) {
        tl_msgf(msg, msg_len, "%s: latitude %g is outside -90..90", what, lat_deg);
        return TL_ERR_INPUT;
    }
    if (!(lon_deg >= -180.0 && lon_deg <= 180.0)) {
        tl_msgf(msg, msg_len, "%s: longitude %g is outside -180..180", what, lon_deg);
        return TL_ERR_INPUT;
    }
    if (has_alt && !(alt_m >= -100000.0 && alt_m <= 1000000.0)) {
        tl_msgf(msg, msg_len, "%s: altitude %g m is outside -100 km..1000 km", what, alt_m);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_nmea_origin_set(tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                       double alt_m, int has_alt, char *msg, size_t msg_len)
{
    int rc;
    if (origin == NULL) {
        tl_msgf(msg, msg_len, "NMEA origin: NULL origin");
        return TL_ERR_NULL;
    }
    rc = tl_nmea_check_geodetic("NMEA origin", lat_deg, lon_deg, alt_m, has_alt, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    origin->set = 1;
    origin->has_alt = has_alt ? 1 : 0;
    origin->lat0_deg = lat_deg;
    origin->lon0_deg = lon_deg;
    origin->alt0_m = has_alt ? alt_m : 0.0;
    tl_nmea_geodetic(lat_deg, lon_deg, origin->alt0_m, origin->ecef0, origin->axis[0],
                     origin->axis[1], origin->axis[2]);
    origin->offset_x_mm = 0;
    origin->offset_y_mm = 0;
    return TL_OK;
}

void tl_nmea_frame_coords(const tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                          double h_m, double xyz[3])
{
    double p[3], e[3], n[3], u[3], d[3];
    int k;
    tl_nmea_geodetic(lat_deg, lon_deg, h_m, p, e, n, u);
    for (k = 0; k < 3; k++) {
        d[k] = p[k] - origin->ecef0[k];
    }
    for (k = 0; k < 3; k++) {
        xyz[k] = tl_nmea_dot(origin->axis[k], d);
    }
}

uint16_t tl_nmea_heading_to_bam(double deg_cw_from_north)
{
    double b = (90.0 - deg_cw_from_north) * 65536.0 / 360.0;
    int64_t r;
    if (!(b > -1e12 && b < 1e12)) {
        return 0; /* NaN or absurd: callers range-check headings first */
    }
    r = (int64_t)(b >= 0.0 ? b + 0.5 : b - 0.5);
    r %= 65536;
    if (r < 0) {
        r += 65536;
    }
    return (uint16_t)r;
}

/* Metres to millimetres, rounded half away from zero. */
static int64_t tl_nmea_mm(double m)
{
    double v = m * 1000.0;
    if (!(v > -4e15 && v < 4e15)) {
        return INT64_MAX;
    }
    return (int64_t)(v >= 0.0 ? v + 0.5 : v - 0.5);
}

static int64_t tl_nmea_floor_div(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* Move the origin to the fix at (lat, lon, h): the new frame continues the
 * old one's coordinates less (kx, ky) map extents, with its axes. */
static void tl_nmea_recentre(tl_nmea_origin_t *o, double lat, double lon, double h, int has_alt,
                             int64_t px_mm, int64_t py_mm, int32_t *kx, int32_t *ky)
{
    const int64_t extent = (int64_t)TL_MAP_SIZE * TL_CELL_MM;
    double p[3], e[3], n[3], u[3], x[3], len, along;
    int k;
    tl_nmea_geodetic(lat, lon, h, p, e, n, u);
    along = tl_nmea_dot(o->axis[0], u);
    for (k = 0; k < 3; k++) {
        x[k] = o->axis[0][k] - along * u[k];
    }
    len = sqrt(tl_nmea_dot(x, x));
    for (k = 0; k < 3; k++) {
        o->axis[0][k] = x[k] / len;
        o->axis[2][k] = u[k];
        o->ecef0[k] = p[k];
    }
    /* y = z cross x */
    o->axis[1][0] = u[1] * o->axis[0][2] - u[2] * o->axis[0][1];
    o->axis[1][1] = u[2] * o->axis[0][0] - u[0] * o->axis[0][2];
    o->axis[1][2] = u[0] * o->axis[0][1] - u[1] * o->axis[0][0];
    o->lat0_deg = lat;
    o->lon0_deg = lon;
    o->alt0_m = h;
    o->has_alt = o->has_alt || has_alt;
    /* The vehicle's pose, which is the new origin's, kept within half an
     * extent of zero. */
    *kx = (int32_t)tl_nmea_floor_div(px_mm + extent / 2, extent);
    *ky = (int32_t)tl_nmea_floor_div(py_mm + extent / 2, extent);
    o->offset_x_mm = (int32_t)(px_mm - (int64_t)*kx * extent);
    o->offset_y_mm = (int32_t)(py_mm - (int64_t)*ky * extent);
    o->recentres++;
}

int tl_nmea_to_pose(tl_nmea_origin_t *origin, const tl_nmea_fix_t *fix,
                    tl_nmea_heading_source_t heading_source, tl_pose_t *out,
                    tl_nmea_pose_info_t *info, char *msg, size_t msg_len)
{
    tl_nmea_origin_t o;
    tl_nmea_pose_info_t inf;
    double heading = 0.0, h, xyz[3], p[3], e[3], n[3], u[3];
    int64_t x, y, z;
    int have = 0, rc, has_alt;
    if (origin == NULL || fix == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "NMEA pose: NULL %s",
                origin == NULL ? "origin" : fix == NULL ? "fix" : "pose");
        return TL_ERR_NULL;
    }
    memset(&inf, 0, sizeof inf);
    if (!(fix->valid & TL_NMEA_POS)) {
        tl_msgf(msg, msg_len, "NMEA pose: the fix has no valid position");
        return TL_ERR_INPUT;
    }
    has_alt = (fix->valid & TL_NMEA_ALT) != 0;
    rc = tl_nmea_check_geodetic("NMEA pose", fix->lat_deg, fix->lon_deg, fix->alt_m, has_alt, msg,
                                msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    switch (heading_source) {
    case TL_NMEA_HEADING_HDT:
    case TL_NMEA_HEADING_BEST:
        if (fix->valid & TL_NMEA_HEADING) {
            heading = fix->heading_deg;
            inf.heading_from = TL_NMEA_FROM_HDT;
            have = 1;
        } else if (heading_source == TL_NMEA_HEADING_BEST && (fix->valid & TL_NMEA_COURSE)) {
            heading = fix->course_deg;
            inf.heading_from = TL_NMEA_FROM_COURSE;
            have = 1;
        }
        break;
    case TL_NMEA_HEADING_COURSE:
        if (fix->valid & TL_NMEA_COURSE) {
            heading = fix->course_deg;
            inf.heading_from = TL_NMEA_FROM_COURSE;
            have = 1;
        }
        break;
    default:
        tl_msgf(msg, msg_len, "NMEA pose: heading source %d is not one of 0..2",
                (int)heading_source);
        return TL_ERR_INPUT;
    }
    if (!have) {
        if (!origin->has_heading) {
            tl_msgf(msg, msg_len, "NMEA pose: %s in the fix and no earlier heading to hold",
                    heading_source == TL_NMEA_HEADING_HDT ? "no true heading (HDT)"
                    : heading_source == TL_NMEA_HEADING_COURSE
                        ? "no course over ground (RMC/VTG)"
                        : "neither a true heading nor a course");
            return TL_ERR_INPUT;
        }
        heading = origin->last_heading_deg;
        inf.heading_from = TL_NMEA_FROM_HELD;
    }
    o = *origin;
    if (!o.set) {
        rc = tl_nmea_origin_set(&o, fix->lat_deg, fix->lon_deg, fix->alt_m, has_alt, msg,
                                msg_len);
        if (rc != TL_OK) {
            return rc;
        }
    }
    h = has_alt ? fix->alt_m : o.alt0_m;
    tl_nmea_frame_coords(&o, fix->lat_deg, fix->lon_deg, h, xyz);
    inf.dist_m = sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1]);
    x = tl_nmea_mm(xyz[0]);
    y = tl_nmea_mm(xyz[1]);
    if (x == INT64_MAX || y == INT64_MAX || x + o.offset_x_mm > INT32_MAX ||
        x + o.offset_x_mm < -INT32_MAX || y + o.offset_y_mm > INT32_MAX ||
        y + o.offset_y_mm < -INT32_MAX) {
        tl_msgf(msg, msg_len, "NMEA pose: (%.6f, %.6f) is more than 2147 km from the origin",
                fix->lat_deg, fix->lon_deg);
        return TL_ERR_INPUT;
    }
    if (o.recentre_m > 0.0 && inf.dist_m > o.recentre_m) {
        tl_nmea_recentre(&o, fix->lat_deg, fix->lon_deg, h, has_alt, x + o.offset_x_mm,
                         y + o.offset_y_mm, &inf.recentre_x, &inf.recentre_y);
        tl_nmea_frame_coords(&o, fix->lat_deg, fix->lon_deg, h, xyz);
        x = tl_nmea_mm(xyz[0]);
        y = tl_nmea_mm(xyz[1]);
    }
    z = tl_nmea_mm(xyz[2]);
    if (z > INT32_MAX || z < -INT32_MAX) {
        tl_msgf(msg, msg_len, "NMEA pose: height %.3f m above the origin's plane does not fit",
                xyz[2]);
        return TL_ERR_INPUT;
    }
    /* True north at the fix, in the frame: the heading's zero. */
    tl_nmea_geodetic(fix->lat_deg, fix->lon_deg, h, p, e, n, u);
    out->heading = tl_nmea_heading_to_bam(
        heading + tl_nmea_atan2_deg(tl_nmea_dot(o.axis[0], n), tl_nmea_dot(o.axis[1], n)));
    out->x_mm = (int32_t)(x + o.offset_x_mm);
    out->y_mm = (int32_t)(y + o.offset_y_mm);
    out->z_mm = (int32_t)z;
    out->reserved = 0;
    if (inf.heading_from != TL_NMEA_FROM_HELD) {
        o.has_heading = 1;
        o.last_heading_deg = heading;
    }
    *origin = o;
    if (info != NULL) {
        *info = inf;
    }
    return TL_OK;
}
