/*
 * Numbers, angles and times for the importers and the vehicle inputs.
 *
 * Why no libm: whatever these functions compute ends up in a log that must
 * be the same bytes on every machine. Rounding is done by truncation and a
 * comparison (exact for every double below 2^52), and angles go through
 * the core's integer tl_atan2 after scaling to Q30 integers, so the only
 * floating-point operations are +, -, *, / and sqrt, which IEEE 754
 * defines to the last bit.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

#define TL_PI 3.14159265358979323846

static int tl_finite(double x)
{
    return x == x && x - x == 0.0;
}

int64_t tl_round_i64(double x)
{
    int64_t t;
    double frac;
    if (!tl_finite(x)) {
        return x > 0.0 ? INT64_MAX : (x < 0.0 ? INT64_MIN : 0);
    }
    if (x >= 9.2e18) {
        return INT64_MAX;
    }
    if (x <= -9.2e18) {
        return INT64_MIN;
    }
    t = (int64_t)x; /* toward zero */
    frac = x - (double)t;
    if (frac >= 0.5) {
        t += 1;
    } else if (frac <= -0.5) {
        t -= 1;
    }
    return t;
}

int32_t tl_round_i32(double x)
{
    int64_t v = tl_round_i64(x);
    if (v > INT32_MAX) {
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        return INT32_MIN;
    }
    return (int32_t)v;
}

static uint16_t tl_wrap_angle(double turns_65536)
{
    int64_t v = tl_round_i64(turns_65536);
    return (uint16_t)((uint64_t)v & 0xFFFFu);
}

uint16_t tl_deg_to_angle(double deg)
{
    /* Reduce first so large inputs keep their precision. */
    if (tl_finite(deg) && (deg > 1e6 || deg < -1e6)) {
        return 0;
    }
    return tl_wrap_angle(deg * 65536.0 / 360.0);
}

uint16_t tl_rad_to_angle(double rad)
{
    if (tl_finite(rad) && (rad > 1e5 || rad < -1e5)) {
        return 0;
    }
    return tl_wrap_angle(rad * (32768.0 / TL_PI));
}

double tl_angle_to_deg(uint16_t a)
{
    int32_t s = (int32_t)a;
    if (s > 32768) {
        s -= 65536;
    }
    return (double)s * 360.0 / 65536.0;
}

uint16_t tl_atan2_d(double y, double x)
{
    double ax = x < 0.0 ? -x : x;
    double ay = y < 0.0 ? -y : y;
    double m = ax > ay ? ax : ay;
    double s;
    if (!tl_finite(x) || !tl_finite(y) || m == 0.0) {
        return 0;
    }
    s = 1073741824.0 / m; /* 2^30 */
    return tl_atan2(tl_round_i32(y * s), tl_round_i32(x * s));
}

int tl_quat_to_rpy(double qx, double qy, double qz, double qw, uint16_t *roll,
                   uint16_t *pitch, uint16_t *yaw)
{
    double n2 = qx * qx + qy * qy + qz * qz + qw * qw;
    double n, sinp, cosp;
    if (!tl_finite(n2) || n2 < 1e-12) {
        return TL_ERR_INPUT;
    }
    n = sqrt(n2);
    qx /= n;
    qy /= n;
    qz /= n;
    qw /= n;
    sinp = 2.0 * (qw * qy - qz * qx);
    if (sinp > 1.0) {
        sinp = 1.0;
    } else if (sinp < -1.0) {
        sinp = -1.0;
    }
    cosp = sqrt(1.0 - sinp * sinp);
    if (roll != NULL) {
        *roll = tl_atan2_d(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy));
    }
    if (pitch != NULL) {
        *pitch = tl_atan2_d(sinp, cosp);
    }
    if (yaw != NULL) {
        *yaw = tl_atan2_d(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    }
    return TL_OK;
}

int tl_matrix_to_rpy(const double r[9], uint16_t *roll, uint16_t *pitch, uint16_t *yaw,
                     char *msg, size_t msg_len)
{
    int i, j, k;
    double det;
    for (i = 0; i < 9; i++) {
        if (!tl_finite(r[i])) {
            tl_msgf(msg, msg_len, "rotation element %d is not a finite number", i);
            return TL_ERR_INPUT;
        }
    }
    /* R R^T must be the identity and det R = +1 (a rotation, not a
     * reflection): anything else is a typo or a different convention. */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double d = 0.0;
            for (k = 0; k < 3; k++) {
                d += r[i * 3 + k] * r[j * 3 + k];
            }
            d -= (i == j) ? 1.0 : 0.0;
            if (d > 1e-3 || d < -1e-3) {
                tl_msgf(msg, msg_len, "the 3x3 part is not a rotation (rows %d and %d "
                              "are not orthonormal)", i, j);
                return TL_ERR_INPUT;
            }
        }
    }
    det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
          r[2] * (r[3] * r[7] - r[4] * r[6]);
    if (det < 0.0) {
        tl_msgf(msg, msg_len, "the 3x3 part is a reflection (determinant %.3f)", det);
        return TL_ERR_INPUT;
    }
    if (pitch != NULL) {
        *pitch = tl_atan2_d(-r[6], sqrt(r[0] * r[0] + r[3] * r[3]));
    }
    if (roll != NULL) {
        *roll = tl_atan2_d(r[7], r[8]);
    }
    if (yaw != NULL) {
        *yaw = tl_atan2_d(r[3], r[0]);
    }
    return TL_OK;
}

int tl_parse_seconds_ns(const char *s, size_t len, uint64_t *ns)
{
    uint64_t sec = 0, frac = 0;
    size_t i = 0, nfrac = 0, nint = 0;
    if (s == NULL || ns == NULL) {
        return TL_ERR_NULL;
    }
    while (i < len && s[i] >= '0' && s[i] <= '9') {
        if (sec > (UINT64_MAX / 1000000000u - 9u) / 10u) {
            return TL_ERR_INPUT;
        }
        sec = sec * 10u + (uint64_t)(s[i] - '0');
        i++;
        nint++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && s[i] >= '0' && s[i] <= '9') {
            if (nfrac < 9) {
                frac = frac * 10u + (uint64_t)(s[i] - '0');
                nfrac++;
            } else if (s[i] != '0') {
                return TL_ERR_INPUT; /* finer than a nanosecond */
            }
            i++;
        }
    }
    if (i != len || nint == 0) {
        return TL_ERR_INPUT;
    }
    while (nfrac < 9) {
        frac *= 10u;
        nfrac++;
    }
    if (sec > (UINT64_MAX - frac) / 1000000000u) {
        return TL_ERR_INPUT;
    }
    *ns = sec * 1000000000u + frac;
    return TL_OK;
}

int tl_parse_double(const char *s, size_t len, double *out)
{
    char buf[80];
    char *end = NULL;
    double v;
    if (s == NULL || out == NULL) {
        return TL_ERR_NULL;
    }
    if (len == 0 || len >= sizeof buf) {
        return TL_ERR_INPUT;
    }
    memcpy(buf, s, len);
    buf[len] = '\0';
    /* strtod skips leading blanks: the caller trims, we refuse them. */
    if (buf[0] == ' ' || buf[0] == '\t') {
        return TL_ERR_INPUT;
    }
    errno = 0;
    v = strtod(buf, &end);
    if (end != buf + len || !tl_finite(v) || errno == ERANGE) {
        return TL_ERR_INPUT;
    }
    *out = v;
    return TL_OK;
}
