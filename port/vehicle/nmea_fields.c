/*
 * The fields of the NMEA sentences read (GGA, RMC, GLL, GNS, VTG, HDT, ZDA).
 *
 * Numbers are read from their digits into an integer mantissa of at most
 * 15 digits, so the one division by a power of ten that makes the double is
 * exact-rounded and the same everywhere; strtod would depend on the locale.
 * A field whose text is not a valid value is dropped (read as empty) and
 * named in the message: receivers put junk into fields of no-fix output
 * (latitude 8960.000000, date 2208-1) beside a good time, which would be
 * lost with the whole sentence. Only a sentence with too few fields is
 * refused; fields after the ones a type defines are ignored.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "nmea_internal.h"

#define TL_NMEA_MAX_DIGITS 15

static const double tl_pow10[TL_NMEA_MAX_DIGITS + 1] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15
};

/* An unsigned decimal "123.45": digits with at most one '.', at least one
 * digit, at most TL_NMEA_MAX_DIGITS digits. */
typedef struct {
    uint64_t mant;      /* all the digits */
    int int_digits;     /* before the '.' */
    int frac_digits;    /* after it */
    int dot;
} tl_nmea_num_t;

static int tl_nmea_digits(const char *s, tl_nmea_num_t *n)
{
    n->mant = 0;
    n->int_digits = 0;
    n->frac_digits = 0;
    n->dot = 0;
    for (; *s != '\0'; s++) {
        if (*s == '.') {
            if (n->dot) {
                return -1;
            }
            n->dot = 1;
        } else if (*s >= '0' && *s <= '9') {
            if (n->int_digits + n->frac_digits == TL_NMEA_MAX_DIGITS) {
                return -1;
            }
            n->mant = n->mant * 10u + (uint64_t)(*s - '0');
            if (n->dot) {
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

/* Drop a field: count it and keep the first message. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void tl_nmea_drop(tl_nmea_ctx_t *ctx, const char *fmt, ...);

static void tl_nmea_drop(tl_nmea_ctx_t *ctx, const char *fmt, ...)
{
    if (ctx->dropped == 0 && ctx->msg != NULL && ctx->msg_len > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(ctx->msg, ctx->msg_len, fmt, ap);
        va_end(ap);
    }
    ctx->dropped++;
}

/* A decimal field within [lo, hi]: 1 present, 0 empty or dropped. */
static int tl_nmea_number(const char *s, const char *name, int allow_negative, double lo,
                          double hi, double *out, tl_nmea_ctx_t *ctx)
{
    tl_nmea_num_t n;
    int neg = allow_negative && *s == '-';
    double v;
    if (*s == '\0') {
        return 0;
    }
    if (tl_nmea_digits(s + neg, &n) != 0) {
        tl_nmea_drop(ctx, "%s: '%s' is not a decimal number of at most %d digits (dropped)",
                     name, s, TL_NMEA_MAX_DIGITS);
        return 0;
    }
    v = (double)n.mant / tl_pow10[n.frac_digits];
    if (neg) {
        v = -v;
    }
    if (v < lo || v > hi) {
        tl_nmea_drop(ctx, "%s: %s is outside %g..%g (dropped)", name, s, lo, hi);
        return 0;
    }
    *out = v;
    return 1;
}

/* A non-negative integer field within [0, hi]. */
static int tl_nmea_uint(const char *s, const char *name, uint32_t hi, uint32_t *out,
                        tl_nmea_ctx_t *ctx)
{
    tl_nmea_num_t n;
    if (*s == '\0') {
        return 0;
    }
    if (tl_nmea_digits(s, &n) != 0 || n.dot) {
        tl_nmea_drop(ctx, "%s: '%s' is not an integer (dropped)", name, s);
        return 0;
    }
    if (n.mant > hi) {
        tl_nmea_drop(ctx, "%s: %s is above %u (dropped)", name, s, (unsigned)hi);
        return 0;
    }
    *out = (uint32_t)n.mant;
    return 1;
}

/* A one-letter field, empty or one of `allowed`: the letter or '\0'. */
static char tl_nmea_letter(const char *s, const char *name, const char *allowed,
                           tl_nmea_ctx_t *ctx)
{
    if (*s == '\0') {
        return '\0';
    }
    if (s[1] != '\0' || strchr(allowed, s[0]) == NULL) {
        tl_nmea_drop(ctx, "%s: '%s' is not one of %s (dropped)", name, s, allowed);
        return '\0';
    }
    return s[0];
}

/* hhmmss[.sss...] to milliseconds of the day (digits past the ms dropped). */
static int tl_nmea_time(const char *s, uint32_t *ms, tl_nmea_ctx_t *ctx)
{
    tl_nmea_num_t n;
    uint64_t scale, whole, frac_ms;
    uint32_t hh, mm, ss;
    if (*s == '\0') {
        return 0;
    }
    if (tl_nmea_digits(s, &n) != 0 || n.int_digits != 6) {
        tl_nmea_drop(ctx, "time: '%s' is not hhmmss[.sss] (dropped)", s);
        return 0;
    }
    scale = (uint64_t)tl_pow10[n.frac_digits];
    whole = n.mant / scale;
    frac_ms = n.mant % scale;
    if (n.frac_digits > 3) {
        frac_ms /= (uint64_t)tl_pow10[n.frac_digits - 3];
    } else {
        frac_ms *= (uint64_t)tl_pow10[3 - n.frac_digits];
    }
    hh = (uint32_t)(whole / 10000u);
    mm = (uint32_t)(whole / 100u % 100u);
    ss = (uint32_t)(whole % 100u);
    if (hh > 23 || mm > 59 || ss > 60) { /* 60: a leap second */
        tl_nmea_drop(ctx, "time: '%s' is not a time of day (dropped)", s);
        return 0;
    }
    *ms = ((hh * 60u + mm) * 60u + ss) * 1000u + (uint32_t)frac_ms;
    return 1;
}

static int tl_nmea_days_in_month(uint32_t year, uint32_t month)
{
    static const uint8_t days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    int leap = (year % 4u == 0 && year % 100u != 0) || year % 400u == 0;
    return month == 2 && leap ? 29 : days[month - 1];
}

/* A calendar date into the fix, if it exists. */
static int tl_nmea_put_date(tl_nmea_fix_t *fix, uint32_t yyyy, uint32_t mo, uint32_t dd,
                            const char *text, tl_nmea_ctx_t *ctx)
{
    if (mo < 1 || mo > 12 || dd < 1 || (int)dd > tl_nmea_days_in_month(yyyy, mo)) {
        tl_nmea_drop(ctx, "date: '%s' has no such day or month (dropped)", text);
        return 0;
    }
    fix->year = (uint16_t)yyyy;
    fix->month = (uint8_t)mo;
    fix->day = (uint8_t)dd;
    fix->valid |= TL_NMEA_DATE;
    return 1;
}

/* RMC ddmmyy. */
static void tl_nmea_date(const char *s, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    tl_nmea_num_t n;
    uint32_t yy;
    if (*s == '\0') {
        return; /* the date carried from before stays */
    }
    if (tl_nmea_digits(s, &n) != 0 || n.int_digits != 6 || n.dot) {
        tl_nmea_drop(ctx, "date: '%s' is not ddmmyy (dropped)", s);
        return;
    }
    yy = (uint32_t)(n.mant % 100u);
    (void)tl_nmea_put_date(fix, yy < 80u ? 2000u + yy : 1900u + yy, /* GPS began in 1980 */
                           (uint32_t)(n.mant / 100u % 100u), (uint32_t)(n.mant / 10000u), s,
                           ctx);
}

/* Latitude "ddmm.mmmm" + "N"/"S" or longitude "dddmm.mmmm" + "E"/"W" to
 * signed degrees. 1 present; 0 both empty or dropped. */
static int tl_nmea_angle(const char *val, const char *hemi, int is_lat, double *out,
                         tl_nmea_ctx_t *ctx)
{
    const char *name = is_lat ? "latitude" : "longitude";
    const char *letters = is_lat ? "NS" : "EW";
    const double limit = is_lat ? 90.0 : 180.0;
    tl_nmea_num_t n;
    uint64_t scale, whole, frac, whole_deg;
    double minutes, deg;
    if (*val == '\0' && *hemi == '\0') {
        return 0;
    }
    if (*val == '\0' || *hemi == '\0') {
        tl_nmea_drop(ctx, "%s: value '%s' and hemisphere '%s' must both be given or both be "
                     "empty (dropped)", name, val, hemi);
        return 0;
    }
    if (hemi[1] != '\0' || strchr(letters, hemi[0]) == NULL) {
        tl_nmea_drop(ctx, "%s: hemisphere '%s' is not one of %s (dropped)", name, hemi, letters);
        return 0;
    }
    if (tl_nmea_digits(val, &n) != 0 || n.int_digits < 3) {
        tl_nmea_drop(ctx, "%s: '%s' is not %s (dropped)", name, val,
                     is_lat ? "ddmm.mmmm" : "dddmm.mmmm");
        return 0;
    }
    scale = (uint64_t)tl_pow10[n.frac_digits];
    whole = n.mant / scale;
    frac = n.mant % scale;
    minutes = (double)((whole % 100u) * scale + frac) / (double)scale;
    if (minutes >= 60.0) {
        tl_nmea_drop(ctx, "%s: '%s' has %g minutes (must be below 60; dropped)", name, val,
                     minutes);
        return 0;
    }
    whole_deg = whole / 100u; /* (d)ddmm: the degrees are above the two minute digits */
    deg = (double)whole_deg + minutes / 60.0;
    if (deg > limit) {
        tl_nmea_drop(ctx, "%s: '%s' is %.6f degrees, beyond %g (dropped)", name, val, deg,
                     limit);
        return 0;
    }
    *out = (hemi[0] == 'S' || hemi[0] == 'W') ? -deg : deg;
    return 1;
}

/* Latitude and longitude fields f[0..3]: both or neither. */
static int tl_nmea_latlon(char **f, const char *type, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    double lat = 0, lon = 0;
    uint32_t before = ctx->dropped;
    int has_lat = tl_nmea_angle(f[0], f[1], 1, &lat, ctx);
    int has_lon = tl_nmea_angle(f[2], f[3], 0, &lon, ctx);
    if (has_lat != has_lon && ctx->dropped == before) { /* one was dropped: said so */
        tl_nmea_drop(ctx, "%s: %s is given without %s (position dropped)", type,
                     has_lat ? "latitude" : "longitude", has_lat ? "longitude" : "latitude");
        return 0;
    }
    if (has_lat && has_lon) {
        fix->lat_deg = lat;
        fix->lon_deg = lon;
    }
    return has_lat && has_lon;
}

static void tl_nmea_flag(tl_nmea_fix_t *fix, uint32_t bit, int present)
{
    if (present) {
        fix->valid |= bit;
    } else {
        fix->valid &= ~bit;
    }
}

static int tl_nmea_count(const char *type, int nf, int lo, tl_nmea_ctx_t *ctx)
{
    if (nf < lo) {
        if (ctx->msg != NULL && ctx->msg_len > 0) {
            snprintf(ctx->msg, ctx->msg_len, "%s: %d fields after the address, expected at "
                     "least %d", type, nf, lo);
        }
        return TL_ERR_FORMAT;
    }
    return TL_OK;
}

/* The time field of a timed sentence: a new time starts a new epoch; an
 * empty (or dropped) time is an untimed epoch of its own. */
static void tl_nmea_sentence_time(const char *s, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    uint32_t ms = 0;
    if (tl_nmea_time(s, &ms, ctx)) {
        tl_nmea_set_time(fix, ms);
    } else if (fix->valid & TL_NMEA_TIME) {
        fix->valid &= ~(TL_NMEA_TIME | TL_NMEA_EPOCH_FIELDS);
        fix->time_ms = 0;
        fix->epoch++;
    }
}

/* Altitude and its unit. */
static int tl_nmea_alt(const char *val, const char *unit, double *alt, tl_nmea_ctx_t *ctx)
{
    int has = tl_nmea_number(val, "altitude", 1, -100000.0, 1000000.0, alt, ctx);
    if (has && unit != NULL && *unit != '\0' && strcmp(unit, "M") != 0) {
        tl_nmea_drop(ctx, "altitude unit: '%s' is not M (altitude dropped)", unit);
        return 0;
    }
    return has;
}

/* Positioning mode letters (NMEA 2.3+): A autonomous, D differential, E
 * estimated, F float RTK, M manual, N no fix, P precise, R RTK, S simulator. */
#define TL_NMEA_MODES "ADEFMNPRS"

static int tl_nmea_gga(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    uint32_t q = 0, sats = 0;
    double hdop = 0, alt = 0;
    int has_q, has_pos, has_a, with_fix;
    if (tl_nmea_count("GGA", nf, 9, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    tl_nmea_sentence_time(f[1], fix, ctx);
    has_pos = tl_nmea_latlon(f + 2, "GGA", fix, ctx);
    has_q = tl_nmea_uint(f[6], "fix quality", 9, &q, ctx);
    tl_nmea_flag(fix, TL_NMEA_SATS, tl_nmea_uint(f[7], "satellites", 255, &sats, ctx));
    tl_nmea_flag(fix, TL_NMEA_HDOP, tl_nmea_number(f[8], "hdop", 0, 0.0, 100.0, &hdop, ctx));
    has_a = tl_nmea_alt(f[9], nf >= 10 ? f[10] : NULL, &alt, ctx);
    with_fix = has_q && q > 0;
    tl_nmea_flag(fix, TL_NMEA_POS, has_pos && with_fix);
    tl_nmea_flag(fix, TL_NMEA_ALT, has_a && with_fix);
    tl_nmea_flag(fix, TL_NMEA_QUALITY, has_q);
    fix->quality = (uint8_t)q;
    fix->satellites = (uint8_t)sats;
    fix->hdop = hdop;
    fix->alt_m = alt;
    return TL_OK;
}

/* Speed in knots and course (RMC), valid only with a fix. */
static void tl_nmea_motion(const char *knots_s, const char *course_s, int with_fix,
                           tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    double knots = 0, course = 0;
    int has_sp = tl_nmea_number(knots_s, "speed", 0, 0.0, 100000.0, &knots, ctx);
    int has_c = tl_nmea_number(course_s, "course", 0, 0.0, 360.0, &course, ctx);
    tl_nmea_flag(fix, TL_NMEA_SPEED, has_sp && with_fix);
    tl_nmea_flag(fix, TL_NMEA_COURSE, has_c && with_fix);
    fix->speed_mps = knots * 1852.0 / 3600.0;
    fix->course_deg = course;
}

static int tl_nmea_rmc(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    double magvar = 0;
    char status, mode = '\0';
    int has_pos, with_fix;
    if (tl_nmea_count("RMC", nf, 9, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    tl_nmea_sentence_time(f[1], fix, ctx);
    status = tl_nmea_letter(f[2], "status", "AV", ctx);
    has_pos = tl_nmea_latlon(f + 3, "RMC", fix, ctx);
    tl_nmea_date(f[9], fix, ctx);
    if (nf >= 10) {
        (void)tl_nmea_number(f[10], "magnetic variation", 0, 0.0, 180.0, &magvar, ctx);
    }
    if (nf == 11) {
        /* NMEA 2.2 ends with the variation's direction, some 2.3 receivers
         * (Saab R4) leave it out and end with the mode letter. 'E' reads
         * as the direction, as in 2.2. */
        if (strcmp(f[11], "E") != 0 && strcmp(f[11], "W") != 0) {
            mode = tl_nmea_letter(f[11], "mode", TL_NMEA_MODES, ctx);
        }
    } else if (nf >= 12) {
        (void)tl_nmea_letter(f[11], "magnetic variation direction", "EW", ctx);
        mode = tl_nmea_letter(f[12], "mode", TL_NMEA_MODES, ctx);
    }
    with_fix = status == 'A' && mode != 'N';
    tl_nmea_flag(fix, TL_NMEA_STATUS, status != '\0');
    tl_nmea_flag(fix, TL_NMEA_POS, has_pos && with_fix);
    tl_nmea_motion(f[7], f[8], with_fix, fix, ctx);
    fix->status = status;
    return TL_OK;
}

static int tl_nmea_gll(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    char status, mode = '\0';
    int has_pos;
    if (tl_nmea_count("GLL", nf, 6, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    tl_nmea_sentence_time(f[5], fix, ctx);
    has_pos = tl_nmea_latlon(f + 1, "GLL", fix, ctx);
    status = tl_nmea_letter(f[6], "status", "AV", ctx);
    if (nf >= 7) {
        mode = tl_nmea_letter(f[7], "mode", TL_NMEA_MODES, ctx);
    }
    tl_nmea_flag(fix, TL_NMEA_STATUS, status != '\0');
    tl_nmea_flag(fix, TL_NMEA_POS, has_pos && status == 'A' && mode != 'N');
    fix->status = status;
    return TL_OK;
}

/* GNS: one mode letter per constellation ("AAAAN"); a fix when any is
 * not 'N'. */
static int tl_nmea_gns(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    uint32_t sats = 0;
    double hdop = 0, alt = 0;
    int has_pos, has_a, with_fix = 0;
    const char *m;
    if (tl_nmea_count("GNS", nf, 9, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    tl_nmea_sentence_time(f[1], fix, ctx);
    has_pos = tl_nmea_latlon(f + 2, "GNS", fix, ctx);
    for (m = f[6]; *m != '\0'; m++) {
        if (strchr(TL_NMEA_MODES, *m) == NULL) {
            tl_nmea_drop(ctx, "mode: '%s' has a letter other than %s (dropped)", f[6],
                         TL_NMEA_MODES);
            with_fix = 0;
            break;
        }
        with_fix |= *m != 'N';
    }
    tl_nmea_flag(fix, TL_NMEA_SATS, tl_nmea_uint(f[7], "satellites", 255, &sats, ctx));
    tl_nmea_flag(fix, TL_NMEA_HDOP, tl_nmea_number(f[8], "hdop", 0, 0.0, 100.0, &hdop, ctx));
    has_a = tl_nmea_alt(f[9], NULL, &alt, ctx);
    tl_nmea_flag(fix, TL_NMEA_POS, has_pos && with_fix);
    tl_nmea_flag(fix, TL_NMEA_ALT, has_a && with_fix);
    fix->satellites = (uint8_t)sats;
    fix->hdop = hdop;
    fix->alt_m = alt;
    return TL_OK;
}

static int tl_nmea_hdt(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    double h = 0;
    int has_h;
    if (tl_nmea_count("HDT", nf, 2, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    has_h = tl_nmea_number(f[1], "heading", 0, 0.0, 360.0, &h, ctx);
    if (has_h && strcmp(f[2], "T") != 0) {
        tl_nmea_drop(ctx, "heading reference: '%s' is not T (heading dropped)", f[2]);
        has_h = 0;
    }
    tl_nmea_flag(fix, TL_NMEA_HEADING, has_h);
    fix->heading_deg = h;
    fix->heading_epoch = fix->epoch;
    return TL_OK;
}

static int tl_nmea_vtg(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    double course = 0, cmag = 0, knots = 0, kmh = 0;
    int has_c, has_kn, has_kmh;
    char mode = '\0';
    if (tl_nmea_count("VTG", nf, 8, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    has_c = tl_nmea_number(f[1], "course", 0, 0.0, 360.0, &course, ctx);
    (void)tl_nmea_letter(f[2], "course reference", "T", ctx);
    (void)tl_nmea_number(f[3], "magnetic course", 0, 0.0, 360.0, &cmag, ctx);
    (void)tl_nmea_letter(f[4], "magnetic course reference", "M", ctx);
    has_kn = tl_nmea_number(f[5], "speed (knots)", 0, 0.0, 100000.0, &knots, ctx);
    if (has_kn && tl_nmea_letter(f[6], "speed unit", "N", ctx) != 'N' && f[6][0] != '\0') {
        has_kn = 0;
    }
    has_kmh = tl_nmea_number(f[7], "speed (km/h)", 0, 0.0, 200000.0, &kmh, ctx);
    if (has_kmh && tl_nmea_letter(f[8], "speed unit", "K", ctx) != 'K' && f[8][0] != '\0') {
        has_kmh = 0;
    }
    if (nf >= 9) {
        mode = tl_nmea_letter(f[9], "mode", TL_NMEA_MODES, ctx);
    }
    tl_nmea_flag(fix, TL_NMEA_COURSE, has_c && mode != 'N');
    tl_nmea_flag(fix, TL_NMEA_SPEED, (has_kn || has_kmh) && mode != 'N');
    fix->course_deg = course;
    /* Knots first: receivers give them with more digits. */
    fix->speed_mps = has_kn ? knots * 1852.0 / 3600.0 : kmh / 3.6;
    return TL_OK;
}

/* ZDA: time and the date with a four-digit year. */
static int tl_nmea_zda(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx)
{
    uint32_t dd = 0, mo = 0, yyyy = 0;
    int has_d, has_m, has_y;
    if (tl_nmea_count("ZDA", nf, 4, ctx) != TL_OK) {
        return TL_ERR_FORMAT;
    }
    tl_nmea_sentence_time(f[1], fix, ctx);
    has_d = tl_nmea_uint(f[2], "day", 31, &dd, ctx);
    has_m = tl_nmea_uint(f[3], "month", 12, &mo, ctx);
    has_y = tl_nmea_uint(f[4], "year", 9999, &yyyy, ctx);
    if (has_d && has_m && has_y) {
        if (yyyy < 1980u) {
            tl_nmea_drop(ctx, "year: %u is before GPS time began (dropped)", (unsigned)yyyy);
        } else {
            (void)tl_nmea_put_date(fix, yyyy, mo, dd, f[2], ctx);
        }
    }
    return TL_OK;
}

static void tl_nmea_next_day(tl_nmea_fix_t *fix)
{
    if (fix->day < tl_nmea_days_in_month(fix->year, fix->month)) {
        fix->day++;
    } else if (fix->month < 12) {
        fix->day = 1;
        fix->month++;
    } else {
        fix->day = 1;
        fix->month = 1;
        fix->year++;
    }
}

void tl_nmea_set_time(tl_nmea_fix_t *fix, uint32_t time_ms)
{
    const uint32_t half_day = 12u * 3600u * 1000u;
    if ((fix->valid & TL_NMEA_TIME) && fix->time_ms == time_ms) {
        return; /* the epoch in progress */
    }
    /* A time of day far below the last one is after midnight (a splice
     * back in time by less than half a day stays on the same day). */
    if ((fix->valid & TL_NMEA_TIME) && (fix->valid & TL_NMEA_DATE) &&
        time_ms + half_day < fix->time_ms) {
        tl_nmea_next_day(fix);
    }
    fix->valid &= ~TL_NMEA_EPOCH_FIELDS;
    /* A heading lives one epoch longer: an INS may send HDT first. */
    if ((fix->valid & TL_NMEA_HEADING) && fix->epoch != fix->heading_epoch) {
        fix->valid &= ~TL_NMEA_HEADING;
    }
    fix->valid |= TL_NMEA_TIME;
    fix->time_ms = time_ms;
    fix->epoch++;
}

tl_nmea_decoder_t tl_nmea_decoder(const char *type)
{
    static const struct {
        const char *type;
        tl_nmea_decoder_t fn;
    } table[] = {
        {"GGA", tl_nmea_gga}, {"RMC", tl_nmea_rmc}, {"GLL", tl_nmea_gll}, {"GNS", tl_nmea_gns},
        {"VTG", tl_nmea_vtg}, {"HDT", tl_nmea_hdt}, {"ZDA", tl_nmea_zda},
    };
    size_t i;
    for (i = 0; i < sizeof table / sizeof table[0]; i++) {
        if (strcmp(type, table[i].type) == 0) {
            return table[i].fn;
        }
    }
    return NULL;
}
