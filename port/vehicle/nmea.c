/*
 * NMEA 0183 sentences (GGA, RMC, HDT, VTG) to fixes, and fixes to poses.
 *
 * A sentence is checked whole before any field is read: length, printable
 * ASCII, '$', the address, the "*HH" checksum. It is then copied (it is at
 * most TL_NMEA_MAX_LEN bytes) and split at the commas. Numbers are read from
 * their digits into an integer mantissa of at most 15 digits, so the one
 * division by a power of ten that makes the double is exact-rounded and the
 * same everywhere; strtod would depend on the locale.
 */
#include <math.h> /* sqrt only: IEEE-exact */
#include <string.h>

#include "travlearn/nmea.h"

#define TL_NMEA_MAX_FIELDS 24
#define TL_NMEA_MAX_DIGITS 15
#define TL_NMEA_PI 3.14159265358979323846

/* WGS-84 ellipsoid. */
#define TL_WGS84_A 6378137.0
#define TL_WGS84_F (1.0 / 298.257223563)

static const double tl_pow10[TL_NMEA_MAX_DIGITS + 1] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15
};

void tl_nmea_fix_clear(tl_nmea_fix_t *fix)
{
    if (fix != NULL) {
        memset(fix, 0, sizeof *fix);
    }
}

/* An unsigned decimal "123.45": digits with at most one '.', at least one
 * digit, at most TL_NMEA_MAX_DIGITS digits. */
typedef struct {
    uint64_t mant;      /* all the digits */
    int int_digits;     /* before the '.' */
    int frac_digits;    /* after it */
} tl_nmea_num_t;

static int tl_nmea_digits(const char *s, tl_nmea_num_t *n)
{
    int dot = 0;
    n->mant = 0;
    n->int_digits = 0;
    n->frac_digits = 0;
    for (; *s != '\0'; s++) {
        if (*s == '.') {
            if (dot) {
                return -1;
            }
            dot = 1;
        } else if (*s >= '0' && *s <= '9') {
            if (n->int_digits + n->frac_digits == TL_NMEA_MAX_DIGITS) {
                return -1;
            }
            n->mant = n->mant * 10u + (uint64_t)(*s - '0');
            if (dot) {
                n->frac_digits++;
            } else {
                n->int_digits++;
            }
        } else {
            return -1;
        }
    }
    return n->int_digits + n->frac_digits > 0 ? 0 : -1;
}

static double tl_nmea_num_value(const tl_nmea_num_t *n)
{
    return (double)n->mant / tl_pow10[n->frac_digits];
}

/* A decimal field within [lo, hi]; *present = 0 when the field is empty. */
static int tl_nmea_number(const char *s, const char *name, int allow_negative, double lo,
                          double hi, double *out, int *present, char *msg, size_t msg_len)
{
    tl_nmea_num_t n;
    int neg = 0;
    double v;
    *present = 0;
    if (*s == '\0') {
        return TL_OK;
    }
    if (allow_negative && *s == '-') {
        neg = 1;
    }
    if (tl_nmea_digits(s + neg, &n) != 0) {
        tl_msgf(msg, msg_len, "%s: '%s' is not a decimal number of at most %d digits", name, s,
                TL_NMEA_MAX_DIGITS);
        return TL_ERR_FORMAT;
    }
    v = tl_nmea_num_value(&n);
    if (neg) {
        v = -v;
    }
    if (v < lo || v > hi) {
        tl_msgf(msg, msg_len, "%s: %s is outside %g..%g", name, s, lo, hi);
        return TL_ERR_FORMAT;
    }
    *out = v;
    *present = 1;
    return TL_OK;
}

/* A non-negative integer field within [0, hi]. */
static int tl_nmea_uint(const char *s, const char *name, uint32_t hi, uint32_t *out,
                        int *present, char *msg, size_t msg_len)
{
    tl_nmea_num_t n;
    *present = 0;
    if (*s == '\0') {
        return TL_OK;
    }
    if (tl_nmea_digits(s, &n) != 0 || n.frac_digits != 0 || strchr(s, '.') != NULL) {
        tl_msgf(msg, msg_len, "%s: '%s' is not an integer", name, s);
        return TL_ERR_FORMAT;
    }
    if (n.mant > hi) {
        tl_msgf(msg, msg_len, "%s: %s is above %u", name, s, (unsigned)hi);
        return TL_ERR_FORMAT;
    }
    *out = (uint32_t)n.mant;
    *present = 1;
    return TL_OK;
}

/* A one-letter field that must be empty or one of `allowed`. */
static int tl_nmea_letter(const char *s, const char *name, const char *allowed, char *out,
                          char *msg, size_t msg_len)
{
    *out = '\0';
    if (*s == '\0') {
        return TL_OK;
    }
    if (s[1] != '\0' || strchr(allowed, s[0]) == NULL) {
        tl_msgf(msg, msg_len, "%s: '%s' is not one of %s", name, s, allowed);
        return TL_ERR_FORMAT;
    }
    *out = s[0];
    return TL_OK;
}

/* hhmmss[.sss...] to milliseconds of the day (digits past the ms dropped). */
static int tl_nmea_time(const char *s, uint32_t *ms, int *present, char *msg, size_t msg_len)
{
    tl_nmea_num_t n;
    uint64_t whole, frac_ms;
    uint32_t hh, mm, ss;
    *present = 0;
    if (*s == '\0') {
        return TL_OK;
    }
    if (tl_nmea_digits(s, &n) != 0 || n.int_digits != 6) {
        tl_msgf(msg, msg_len, "time: '%s' is not hhmmss[.sss]", s);
        return TL_ERR_FORMAT;
    }
    whole = n.mant / (uint64_t)tl_pow10[n.frac_digits];
    frac_ms = n.mant % (uint64_t)tl_pow10[n.frac_digits];
    if (n.frac_digits > 3) {
        frac_ms /= (uint64_t)tl_pow10[n.frac_digits - 3];
    } else {
        frac_ms *= (uint64_t)tl_pow10[3 - n.frac_digits];
    }
    hh = (uint32_t)(whole / 10000u);
    mm = (uint32_t)(whole / 100u % 100u);
    ss = (uint32_t)(whole % 100u);
    if (hh > 23 || mm > 59 || ss > 60) { /* 60: a leap second */
        tl_msgf(msg, msg_len, "time: '%s' is not a time of day", s);
        return TL_ERR_FORMAT;
    }
    *ms = ((hh * 60u + mm) * 60u + ss) * 1000u + (uint32_t)frac_ms;
    *present = 1;
    return TL_OK;
}

/* ddmmyy. */
static int tl_nmea_date(const char *s, tl_nmea_fix_t *fix, int *present, char *msg,
                        size_t msg_len)
{
    tl_nmea_num_t n;
    uint32_t dd, mo, yy;
    *present = 0;
    if (*s == '\0') {
        return TL_OK;
    }
    if (tl_nmea_digits(s, &n) != 0 || n.int_digits != 6 || n.frac_digits != 0 ||
        strchr(s, '.') != NULL) {
        tl_msgf(msg, msg_len, "date: '%s' is not ddmmyy", s);
        return TL_ERR_FORMAT;
    }
    dd = (uint32_t)(n.mant / 10000u);
    mo = (uint32_t)(n.mant / 100u % 100u);
    yy = (uint32_t)(n.mant % 100u);
    if (dd < 1 || dd > 31 || mo < 1 || mo > 12) {
        tl_msgf(msg, msg_len, "date: '%s' has no such day or month", s);
        return TL_ERR_FORMAT;
    }
    fix->day = (uint8_t)dd;
    fix->month = (uint8_t)mo;
    fix->year = (uint16_t)(yy < 80u ? 2000u + yy : 1900u + yy); /* GPS began in 1980 */
    *present = 1;
    return TL_OK;
}

/* Latitude "ddmm.mmmm" + "N"/"S" or longitude "dddmm.mmmm" + "E"/"W" to
 * signed degrees. Both empty: not present. */
static int tl_nmea_angle(const char *val, const char *hemi, int is_lat, double *out,
                         int *present, char *msg, size_t msg_len)
{
    const char *name = is_lat ? "latitude" : "longitude";
    const char *letters = is_lat ? "NS" : "EW";
    const double limit = is_lat ? 90.0 : 180.0;
    tl_nmea_num_t n;
    uint64_t scale, whole, frac;
    double minutes, deg;
    *present = 0;
    if (*val == '\0' && *hemi == '\0') {
        return TL_OK;
    }
    if (*val == '\0' || *hemi == '\0') {
        tl_msgf(msg, msg_len, "%s: value '%s' and hemisphere '%s' must both be given or both "
                "be empty", name, val, hemi);
        return TL_ERR_FORMAT;
    }
    if (hemi[1] != '\0' || strchr(letters, hemi[0]) == NULL) {
        tl_msgf(msg, msg_len, "%s: hemisphere '%s' is not one of %s", name, hemi, letters);
        return TL_ERR_FORMAT;
    }
    if (tl_nmea_digits(val, &n) != 0 || n.int_digits < 3) {
        tl_msgf(msg, msg_len, "%s: '%s' is not %s", name, val,
                is_lat ? "ddmm.mmmm" : "dddmm.mmmm");
        return TL_ERR_FORMAT;
    }
    scale = (uint64_t)tl_pow10[n.frac_digits];
    whole = n.mant / scale;
    frac = n.mant % scale;
    minutes = (double)((whole % 100u) * scale + frac) / (double)scale;
    if (minutes >= 60.0) {
        tl_msgf(msg, msg_len, "%s: '%s' has %g minutes (must be below 60)", name, val, minutes);
        return TL_ERR_FORMAT;
    }
    deg = (double)(whole / 100u) + minutes / 60.0;
    if (deg > limit) {
        tl_msgf(msg, msg_len, "%s: '%s' is %.6f degrees, beyond %g", name, val, deg, limit);
        return TL_ERR_FORMAT;
    }
    *out = (hemi[0] == 'S' || hemi[0] == 'W') ? -deg : deg;
    *present = 1;
    return TL_OK;
}

static void tl_nmea_flag(tl_nmea_fix_t *fix, uint32_t bit, int present)
{
    if (present) {
        fix->valid |= bit;
    } else {
        fix->valid &= ~bit;
    }
}

static int tl_nmea_count(const char *type, int nf, int lo, int hi, char *msg, size_t msg_len)
{
    if (nf < lo || nf > hi) {
        tl_msgf(msg, msg_len, "%s: %d fields after the address, expected %d..%d", type, nf,
                lo, hi);
        return TL_ERR_FORMAT;
    }
    return TL_OK;
}

#define TL_TRY(expr)             \
    do {                         \
        int tl_try_rc_ = (expr); \
        if (tl_try_rc_ != TL_OK) \
            return tl_try_rc_;   \
    } while (0)

/* f[0] is the address; nf counts the fields after it. */
static int tl_nmea_gga(char **f, int nf, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    uint32_t ms = 0, q = 0, sats = 0;
    double lat = 0, lon = 0, hdop = 0, alt = 0;
    int has_t, has_lat, has_lon, has_q, has_s, has_h, has_a;
    char unit;
    TL_TRY(tl_nmea_count("GGA", nf, 9, 14, msg, msg_len));
    TL_TRY(tl_nmea_time(f[1], &ms, &has_t, msg, msg_len));
    TL_TRY(tl_nmea_angle(f[2], f[3], 1, &lat, &has_lat, msg, msg_len));
    TL_TRY(tl_nmea_angle(f[4], f[5], 0, &lon, &has_lon, msg, msg_len));
    TL_TRY(tl_nmea_uint(f[6], "fix quality", 8, &q, &has_q, msg, msg_len));
    TL_TRY(tl_nmea_uint(f[7], "satellites", 99, &sats, &has_s, msg, msg_len));
    TL_TRY(tl_nmea_number(f[8], "hdop", 0, 0.0, 9999.0, &hdop, &has_h, msg, msg_len));
    TL_TRY(tl_nmea_number(f[9], "altitude", 1, -100000.0, 1000000.0, &alt, &has_a, msg,
                          msg_len));
    if (nf >= 10) {
        TL_TRY(tl_nmea_letter(f[10], "altitude unit", "M", &unit, msg, msg_len));
    }
    if (has_lat != has_lon) {
        tl_msgf(msg, msg_len, "GGA: %s is given without %s", has_lat ? "latitude" : "longitude",
                has_lat ? "longitude" : "latitude");
        return TL_ERR_FORMAT;
    }
    {
        int with_fix = has_q && q > 0;
        tl_nmea_flag(fix, TL_NMEA_TIME, has_t);
        tl_nmea_flag(fix, TL_NMEA_POS, has_lat && with_fix);
        tl_nmea_flag(fix, TL_NMEA_ALT, has_a && with_fix);
        tl_nmea_flag(fix, TL_NMEA_QUALITY, has_q);
        tl_nmea_flag(fix, TL_NMEA_SATS, has_s);
        tl_nmea_flag(fix, TL_NMEA_HDOP, has_h);
    }
    fix->time_ms = has_t ? ms : 0;
    fix->lat_deg = lat;
    fix->lon_deg = lon;
    fix->quality = (uint8_t)q;
    fix->satellites = (uint8_t)sats;
    fix->hdop = hdop;
    fix->alt_m = alt;
    return TL_OK;
}

static int tl_nmea_rmc(char **f, int nf, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    uint32_t ms = 0;
    double lat = 0, lon = 0, knots = 0, course = 0, magvar = 0;
    int has_t, has_lat, has_lon, has_sp, has_c, has_d, has_mv;
    char status, mode = '\0', dummy;
    tl_nmea_fix_t dated = *fix;
    TL_TRY(tl_nmea_count("RMC", nf, 9, 13, msg, msg_len));
    TL_TRY(tl_nmea_time(f[1], &ms, &has_t, msg, msg_len));
    TL_TRY(tl_nmea_letter(f[2], "status", "AV", &status, msg, msg_len));
    TL_TRY(tl_nmea_angle(f[3], f[4], 1, &lat, &has_lat, msg, msg_len));
    TL_TRY(tl_nmea_angle(f[5], f[6], 0, &lon, &has_lon, msg, msg_len));
    TL_TRY(tl_nmea_number(f[7], "speed", 0, 0.0, 100000.0, &knots, &has_sp, msg, msg_len));
    TL_TRY(tl_nmea_number(f[8], "course", 0, 0.0, 360.0, &course, &has_c, msg, msg_len));
    TL_TRY(tl_nmea_date(f[9], &dated, &has_d, msg, msg_len));
    if (nf >= 10) {
        TL_TRY(tl_nmea_number(f[10], "magnetic variation", 0, 0.0, 180.0, &magvar, &has_mv,
                              msg, msg_len));
    }
    if (nf >= 11) {
        TL_TRY(tl_nmea_letter(f[11], "magnetic variation direction", "EW", &dummy, msg,
                              msg_len));
    }
    if (nf >= 12) {
        TL_TRY(tl_nmea_letter(f[12], "mode", "ADEFMNPRS", &mode, msg, msg_len));
    }
    if (has_lat != has_lon) {
        tl_msgf(msg, msg_len, "RMC: %s is given without %s", has_lat ? "latitude" : "longitude",
                has_lat ? "longitude" : "latitude");
        return TL_ERR_FORMAT;
    }
    tl_nmea_flag(fix, TL_NMEA_TIME, has_t);
    tl_nmea_flag(fix, TL_NMEA_STATUS, status != '\0');
    tl_nmea_flag(fix, TL_NMEA_POS, has_lat && status == 'A' && mode != 'N');
    tl_nmea_flag(fix, TL_NMEA_SPEED, has_sp);
    tl_nmea_flag(fix, TL_NMEA_COURSE, has_c);
    tl_nmea_flag(fix, TL_NMEA_DATE, has_d);
    fix->time_ms = has_t ? ms : 0;
    fix->status = status;
    fix->lat_deg = lat;
    fix->lon_deg = lon;
    fix->speed_mps = knots * 1852.0 / 3600.0;
    fix->course_deg = course;
    fix->year = has_d ? dated.year : 0;
    fix->month = has_d ? dated.month : 0;
    fix->day = has_d ? dated.day : 0;
    return TL_OK;
}

static int tl_nmea_hdt(char **f, int nf, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    double h = 0;
    int has_h;
    char t;
    TL_TRY(tl_nmea_count("HDT", nf, 2, 2, msg, msg_len));
    TL_TRY(tl_nmea_number(f[1], "heading", 0, 0.0, 360.0, &h, &has_h, msg, msg_len));
    TL_TRY(tl_nmea_letter(f[2], "heading reference", "T", &t, msg, msg_len));
    tl_nmea_flag(fix, TL_NMEA_HEADING, has_h);
    fix->heading_deg = h;
    return TL_OK;
}

static int tl_nmea_vtg(char **f, int nf, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    double course = 0, cmag = 0, knots = 0, kmh = 0;
    int has_c, has_cm, has_kn, has_kmh;
    char u;
    TL_TRY(tl_nmea_count("VTG", nf, 8, 9, msg, msg_len));
    TL_TRY(tl_nmea_number(f[1], "course", 0, 0.0, 360.0, &course, &has_c, msg, msg_len));
    TL_TRY(tl_nmea_letter(f[2], "course reference", "T", &u, msg, msg_len));
    TL_TRY(tl_nmea_number(f[3], "magnetic course", 0, 0.0, 360.0, &cmag, &has_cm, msg,
                          msg_len));
    TL_TRY(tl_nmea_letter(f[4], "magnetic course reference", "M", &u, msg, msg_len));
    TL_TRY(tl_nmea_number(f[5], "speed (knots)", 0, 0.0, 100000.0, &knots, &has_kn, msg,
                          msg_len));
    TL_TRY(tl_nmea_letter(f[6], "speed unit", "N", &u, msg, msg_len));
    TL_TRY(tl_nmea_number(f[7], "speed (km/h)", 0, 0.0, 200000.0, &kmh, &has_kmh, msg,
                          msg_len));
    TL_TRY(tl_nmea_letter(f[8], "speed unit", "K", &u, msg, msg_len));
    if (nf >= 9) {
        TL_TRY(tl_nmea_letter(f[9], "mode", "ADEFMNPRS", &u, msg, msg_len));
    }
    tl_nmea_flag(fix, TL_NMEA_COURSE, has_c);
    tl_nmea_flag(fix, TL_NMEA_SPEED, has_kn || has_kmh);
    fix->course_deg = course;
    fix->speed_mps = has_kmh ? kmh * 1000.0 / 3600.0 : knots * 1852.0 / 3600.0;
    return TL_OK;
}

static int tl_nmea_hex(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

int tl_nmea_parse(const char *line, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    char buf[TL_NMEA_MAX_LEN + 1];
    char *field[TL_NMEA_MAX_FIELDS + 1];
    tl_nmea_fix_t next;
    size_t len = 0, star, i;
    unsigned sum = 0;
    int nf, hi, lo, rc;
    char *type;

    if (line == NULL || fix == NULL) {
        tl_msgf(msg, msg_len, "NMEA: NULL %s", line == NULL ? "sentence" : "fix");
        return TL_ERR_NULL;
    }
    /* Bounded scan: never past the NUL, never past MAX + 3 characters. */
    while (len < TL_NMEA_MAX_LEN + 3u && line[len] != '\0') {
        len++;
    }
    if (len == TL_NMEA_MAX_LEN + 3u) {
        tl_msgf(msg, msg_len, "NMEA: sentence longer than %d characters", TL_NMEA_MAX_LEN);
        return TL_ERR_FORMAT;
    }
    for (i = 0; i < 2 && len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'); i++) {
        len--;
    }
    if (len > TL_NMEA_MAX_LEN) {
        tl_msgf(msg, msg_len, "NMEA: sentence of %u characters, longer than %d",
                (unsigned)len, TL_NMEA_MAX_LEN);
        return TL_ERR_FORMAT;
    }
    if (len == 0 || line[0] != '$') {
        tl_msgf(msg, msg_len, "NMEA: sentence does not start with '$'");
        return TL_ERR_FORMAT;
    }
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)line[i];
        if (c < 0x20 || c > 0x7e) {
            tl_msgf(msg, msg_len, "NMEA: byte 0x%02X at column %u is not printable ASCII", c,
                    (unsigned)i + 1u);
            return TL_ERR_FORMAT;
        }
    }
    for (star = 1; star < len && line[star] != '*'; star++) {
        sum ^= (unsigned char)line[star];
    }
    if (star == len) {
        tl_msgf(msg, msg_len, "NMEA: checksum missing: expected '*%02X' at the end", sum);
        return TL_ERR_FORMAT;
    }
    if (len != star + 3u) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected '*%02X' at the end, found '%.*s'", sum,
                (int)(len - star), line + star);
        return TL_ERR_FORMAT;
    }
    hi = tl_nmea_hex(line[star + 1]);
    lo = tl_nmea_hex(line[star + 2]);
    if (hi < 0 || lo < 0) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected %02X, found '%c%c' (not hex)", sum,
                line[star + 1], line[star + 2]);
        return TL_ERR_FORMAT;
    }
    if ((unsigned)(hi * 16 + lo) != sum) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected %02X, found %02X", sum,
                (unsigned)(hi * 16 + lo));
        return TL_ERR_CORRUPT;
    }

    /* Split a copy of the text between '$' and '*' at the commas. */
    memcpy(buf, line + 1, star - 1);
    buf[star - 1] = '\0';
    nf = 0;
    field[0] = buf;
    for (i = 0; buf[i] != '\0'; i++) {
        if (buf[i] == ',') {
            if (nf == TL_NMEA_MAX_FIELDS) {
                tl_msgf(msg, msg_len, "NMEA: more than %d fields", TL_NMEA_MAX_FIELDS);
                return TL_ERR_FORMAT;
            }
            buf[i] = '\0';
            field[++nf] = buf + i + 1;
        }
    }
    if (field[0][0] == 'P') { /* proprietary: $P + maker + type */
        tl_msgf(msg, msg_len, "NMEA: proprietary sentence '%s' ignored", field[0]);
        return TL_NMEA_IGNORED;
    }
    if (strlen(field[0]) != 5) {
        tl_msgf(msg, msg_len, "NMEA: address '%s' is not a talker and a type (5 letters)",
                field[0]);
        return TL_ERR_FORMAT;
    }
    for (i = 0; i < 5; i++) {
        char c = field[0][i];
        if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) {
            tl_msgf(msg, msg_len, "NMEA: address '%s' has a character other than A-Z, 0-9",
                    field[0]);
            return TL_ERR_FORMAT;
        }
    }
    type = field[0] + 2;
    next = *fix;
    if (strcmp(type, "GGA") == 0) {
        rc = tl_nmea_gga(field, nf, &next, msg, msg_len);
    } else if (strcmp(type, "RMC") == 0) {
        rc = tl_nmea_rmc(field, nf, &next, msg, msg_len);
    } else if (strcmp(type, "HDT") == 0) {
        rc = tl_nmea_hdt(field, nf, &next, msg, msg_len);
    } else if (strcmp(type, "VTG") == 0) {
        rc = tl_nmea_vtg(field, nf, &next, msg, msg_len);
    } else {
        tl_msgf(msg, msg_len, "NMEA: sentence type '%s' ignored", type);
        return TL_NMEA_IGNORED;
    }
    if (rc != TL_OK) {
        return rc;
    }
    memcpy(next.talker, field[0], 2);
    next.talker[2] = '\0';
    memcpy(next.type, type, 4);
    *fix = next;
    return TL_OK;
}

/* ---- origin and pose ---------------------------------------------------- */

/* cos(x) for |x| <= pi/2 by its Taylor series to x^26: the first term left
 * out is below 1e-20 there. Only + - * /, so every machine gets the same bits. */
static double tl_nmea_cos(double x)
{
    const double y = x * x;
    double fact = 1.0, coef[14], r;
    int k;
    coef[0] = 1.0;
    for (k = 1; k < 14; k++) {
        fact *= (double)(2 * k - 1) * (double)(2 * k);
        coef[k] = ((k & 1) ? -1.0 : 1.0) / fact;
    }
    r = coef[13];
    for (k = 12; k >= 0; k--) {
        r = r * y + coef[k];
    }
    return r;
}

void tl_nmea_origin_clear(tl_nmea_origin_t *origin)
{
    if (origin != NULL) {
        memset(origin, 0, sizeof *origin);
    }
}

int tl_nmea_origin_set(tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                       double alt_m, int has_alt, char *msg, size_t msg_len)
{
    const double e2 = TL_WGS84_F * (2.0 - TL_WGS84_F);
    double c, s2, w, n_radius, m_radius;
    if (origin == NULL) {
        tl_msgf(msg, msg_len, "NMEA origin: NULL origin");
        return TL_ERR_NULL;
    }
    /* The negated tests also refuse NaN. */
    if (!(lat_deg >= -90.0 && lat_deg <= 90.0)) {
        tl_msgf(msg, msg_len, "NMEA origin: latitude %g is outside -90..90", lat_deg);
        return TL_ERR_INPUT;
    }
    if (!(lon_deg >= -180.0 && lon_deg <= 180.0)) {
        tl_msgf(msg, msg_len, "NMEA origin: longitude %g is outside -180..180", lon_deg);
        return TL_ERR_INPUT;
    }
    if (has_alt && !(alt_m >= -100000.0 && alt_m <= 1000000.0)) {
        tl_msgf(msg, msg_len, "NMEA origin: altitude %g m is outside -100 km..1000 km", alt_m);
        return TL_ERR_INPUT;
    }
    c = tl_nmea_cos(lat_deg * (TL_NMEA_PI / 180.0));
    if (c < 0.0) {
        c = 0.0; /* at the poles the series may dip a hair below zero */
    }
    s2 = 1.0 - c * c;
    w = 1.0 - e2 * s2;
    n_radius = TL_WGS84_A / sqrt(w);
    m_radius = TL_WGS84_A * (1.0 - e2) / (w * sqrt(w));
    origin->set = 1;
    origin->has_alt = has_alt ? 1 : 0;
    origin->lat0_deg = lat_deg;
    origin->lon0_deg = lon_deg;
    origin->alt0_m = has_alt ? alt_m : 0.0;
    origin->cos_lat0 = c;
    origin->m_per_deg_north = m_radius * (TL_NMEA_PI / 180.0);
    origin->m_per_deg_east = n_radius * c * (TL_NMEA_PI / 180.0);
    return TL_OK;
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

/* Metres to millimetres, rounded half away from zero; -1 if it does not fit. */
static int tl_nmea_mm(double m, int32_t *out)
{
    double v = m * 1000.0;
    if (!(v > -2147483647.0 && v < 2147483647.0)) {
        return -1;
    }
    *out = (int32_t)(v >= 0.0 ? v + 0.5 : v - 0.5);
    return 0;
}

int tl_nmea_to_pose(tl_nmea_origin_t *origin, const tl_nmea_fix_t *fix,
                    tl_nmea_heading_source_t heading_source, tl_pose_t *out,
                    char *msg, size_t msg_len)
{
    double heading, dlon, up = 0.0;
    int32_t x, y, z = 0;
    int rc;
    if (origin == NULL || fix == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "NMEA pose: NULL %s",
                origin == NULL ? "origin" : fix == NULL ? "fix" : "pose");
        return TL_ERR_NULL;
    }
    if (!(fix->valid & TL_NMEA_POS)) {
        tl_msgf(msg, msg_len, "NMEA pose: the fix has no valid position");
        return TL_ERR_INPUT;
    }
    switch (heading_source) {
    case TL_NMEA_HEADING_HDT:
        if (!(fix->valid & TL_NMEA_HEADING)) {
            tl_msgf(msg, msg_len, "NMEA pose: no true heading (HDT) in the fix");
            return TL_ERR_INPUT;
        }
        heading = fix->heading_deg;
        break;
    case TL_NMEA_HEADING_COURSE:
        if (!(fix->valid & TL_NMEA_COURSE)) {
            tl_msgf(msg, msg_len, "NMEA pose: no course over ground (RMC/VTG) in the fix");
            return TL_ERR_INPUT;
        }
        heading = fix->course_deg;
        break;
    case TL_NMEA_HEADING_BEST:
        if (fix->valid & TL_NMEA_HEADING) {
            heading = fix->heading_deg;
        } else if (fix->valid & TL_NMEA_COURSE) {
            heading = fix->course_deg;
        } else {
            tl_msgf(msg, msg_len, "NMEA pose: neither a true heading nor a course in the fix");
            return TL_ERR_INPUT;
        }
        break;
    default:
        tl_msgf(msg, msg_len, "NMEA pose: heading source %d is not one of 0..2",
                (int)heading_source);
        return TL_ERR_INPUT;
    }
    if (!origin->set) {
        rc = tl_nmea_origin_set(origin, fix->lat_deg, fix->lon_deg, fix->alt_m,
                                (fix->valid & TL_NMEA_ALT) != 0, msg, msg_len);
        if (rc != TL_OK) {
            return rc;
        }
    }
    dlon = fix->lon_deg - origin->lon0_deg;
    if (dlon > 180.0) {
        dlon -= 360.0;
    } else if (dlon < -180.0) {
        dlon += 360.0;
    }
    if (origin->has_alt && (fix->valid & TL_NMEA_ALT)) {
        up = fix->alt_m - origin->alt0_m;
    }
    if (tl_nmea_mm(dlon * origin->m_per_deg_east, &x) != 0 ||
        tl_nmea_mm((fix->lat_deg - origin->lat0_deg) * origin->m_per_deg_north, &y) != 0 ||
        tl_nmea_mm(up, &z) != 0) {
        tl_msgf(msg, msg_len, "NMEA pose: (%.6f, %.6f) is more than 2147 km from the origin",
                fix->lat_deg, fix->lon_deg);
        return TL_ERR_INPUT;
    }
    out->x_mm = x;
    out->y_mm = y;
    out->z_mm = z;
    out->heading = tl_nmea_heading_to_bam(heading);
    out->reserved = 0;
    return TL_OK;
}
