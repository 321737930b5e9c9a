/*
 * Config values in the units people use, converted exactly to and from the
 * core's integers.
 *
 * Every conversion is raw = value x num / den with small integers (degrees
 * to a binary angle: x 8192 / 45), done on the decimal digits as integers
 * and rounded to the nearest integer, ties away from zero: no floating
 * point, so a file means the same bits on every machine. Writing picks the
 * shortest decimal that converts back to the same integer, so a config
 * written and read back is the same config, bit for bit.
 *
 * Ranges come from tl_config_check itself (bisection around an accepted
 * value), so the limits live in one place, the core.
 */
#include "travlearn/config_file.h"

#include <stdio.h>
#include <string.h>

#include "travlearn/port.h"

/* A value's decimals beyond this are refused rather than rounded away
 * unseen; 9 also keeps every product below within 64 bits. */
#define MAX_DECIMALS 9u
#define MAX_DIGITS 18u

static const uint64_t pow10_table[MAX_DECIMALS + 1] = {
    1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u, 1000000000u};

const char *tl_config_unit_name(tl_config_unit_t unit)
{
    switch (unit) {
    case TL_UNIT_PX:
    case TL_UNIT_PX_MILLI:
        return "px";
    case TL_UNIT_LENGTH_MM:
        return "m";
    case TL_UNIT_ANGLE:
        return "deg";
    default:
        return "";
    }
}

void tl_config_unit_scale(tl_config_unit_t unit, int64_t *num, int64_t *den)
{
    *den = 1;
    switch (unit) {
    case TL_UNIT_PX_MILLI:
    case TL_UNIT_LENGTH_MM:
    case TL_UNIT_PERMILLE:
        *num = 1000;
        return;
    case TL_UNIT_ANGLE:
        *num = 8192; /* 65536 / 360 */
        *den = 45;
        return;
    case TL_UNIT_Q20:
        *num = 1048576;
        return;
    case TL_UNIT_Q16:
        *num = 65536;
        return;
    case TL_UNIT_W256:
        *num = 256;
        return;
    default:
        *num = 1;
        return;
    }
}

/* Whole numbers only: a fraction of a pixel or a point means nothing. */
static int whole_only(tl_config_unit_t unit)
{
    return unit == TL_UNIT_PX || unit == TL_UNIT_COUNT || unit == TL_UNIT_FLAG;
}

/* round(a * mul / div), ties up (a >= 0), exactly: a * mul / div =
 * q * mul + r * mul / div with q, r = a / div, a % div. 0, or -1 when the
 * result (or r * mul) does not fit. */
static int mul_div_round(uint64_t a, uint64_t mul, uint64_t div, uint64_t *out)
{
    uint64_t q = a / div, r = a % div, hi, t, frac;
    if (mul && q > UINT64_MAX / mul)
        return -1;
    if (mul && div > UINT64_MAX / mul)
        return -1;
    hi = q * mul;
    t = r * mul;
    frac = t / div;
    if ((t % div) * 2u >= div)
        frac++;
    if (hi > UINT64_MAX - frac)
        return -1;
    *out = hi + frac;
    return 0;
}

/* The values a field's config-file form covers: its type's range, angles
 * read as signed (-180 .. 180 deg). */
static void value_domain(const tl_config_field_t *f, int64_t *lo, int64_t *hi)
{
    if (f->type == TL_CFG_ANGLE) {
        *lo = INT16_MIN;
        *hi = INT16_MAX;
        return;
    }
    tl_config_type_range(f->type, lo, hi);
}

static int64_t signed_value(const tl_config_t *cfg, const tl_config_field_t *f)
{
    int64_t v = tl_config_field_get(cfg, f);
    if (f->type == TL_CFG_ANGLE && v > INT16_MAX)
        v -= 65536;
    return v;
}

/* ---- parsing ---------------------------------------------------------------- */

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* The unit's own multiplier: a length may be in m (x 1000 to mm), cm
 * (x 10) or mm (x 1); other units have one spelling. 0 if text is not a
 * unit of this kind. */
static uint64_t unit_multiplier(tl_config_unit_t unit, const char *u, uint64_t *den_out)
{
    *den_out = 1;
    switch (unit) {
    case TL_UNIT_LENGTH_MM:
        if (strcmp(u, "m") == 0)
            return 1000u;
        if (strcmp(u, "cm") == 0)
            return 10u;
        if (strcmp(u, "mm") == 0)
            return 1u;
        return 0;
    case TL_UNIT_ANGLE:
        if (strcmp(u, "deg") == 0) {
            *den_out = 45u;
            return 8192u;
        }
        return 0;
    case TL_UNIT_PX:
        return strcmp(u, "px") == 0 ? 1u : 0u;
    case TL_UNIT_PX_MILLI:
        return strcmp(u, "px") == 0 ? 1000u : 0u;
    default:
        return 0;
    }
}

static void missing_unit(const tl_config_field_t *f, char *why, size_t why_len)
{
    if (f->unit == TL_UNIT_LENGTH_MM)
        tl_msgf(why, why_len, "needs a unit: m, cm or mm (e.g. %s = 1.2 m)", f->key);
    else
        tl_msgf(why, why_len, "needs a unit: deg (e.g. %s = 10 deg)", f->key);
}

static void wrong_unit(const tl_config_field_t *f, const char *u, char *why, size_t why_len)
{
    switch (f->unit) {
    case TL_UNIT_LENGTH_MM:
        tl_msgf(why, why_len, "unit '%s' is not a length: use m, cm or mm", u);
        return;
    case TL_UNIT_ANGLE:
        if (strcmp(u, "rad") == 0)
            tl_msgf(why, why_len, "give degrees: use deg (1 rad = 57.29578 deg)");
        else
            tl_msgf(why, why_len, "unit '%s' is not an angle: use deg", u);
        return;
    case TL_UNIT_PX:
    case TL_UNIT_PX_MILLI:
        tl_msgf(why, why_len, "unit '%s': pixels take px or no unit", u);
        return;
    default:
        tl_msgf(why, why_len, "takes a plain number, without a unit ('%s' given)", u);
        return;
    }
}

int tl_config_parse_value(const tl_config_field_t *f, const char *text, int64_t *raw, char *why,
                          size_t why_len)
{
    const char *s = text;
    uint64_t mant = 0, mul, uden, v;
    unsigned digits = 0, decimals = 0;
    int neg = 0, point = 0, seen_digit = 0;
    int64_t num, den, lo, hi, sv;
    char unit[16];
    size_t n;

    tl_msgf(why, why_len, "%s", "");
    if (!f || !f->key || !text || !raw) {
        tl_msgf(why, why_len, "not a config-file field");
        return TL_ERR_INPUT;
    }
    if (f->unit == TL_UNIT_FLAG) {
        if (strcmp(text, "true") == 0 || strcmp(text, "1") == 0)
            *raw = 1;
        else if (strcmp(text, "false") == 0 || strcmp(text, "0") == 0)
            *raw = 0;
        else {
            tl_msgf(why, why_len, "takes 0 or 1 (false or true)");
            return TL_ERR_INPUT;
        }
        return TL_OK;
    }
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    for (;; s++) {
        if (*s >= '0' && *s <= '9') {
            seen_digit = 1;
            if (digits == 0 && *s == '0' && !point) /* leading zeros carry nothing */
                continue;
            if (++digits > MAX_DIGITS) {
                tl_msgf(why, why_len, "too many digits");
                return TL_ERR_INPUT;
            }
            if (point && ++decimals > MAX_DECIMALS) {
                tl_msgf(why, why_len, "at most %u decimals", MAX_DECIMALS);
                return TL_ERR_INPUT;
            }
            mant = mant * 10u + (uint64_t)(*s - '0');
        } else if (*s == '.' && !point) {
            point = 1;
        } else {
            break;
        }
    }
    if (!seen_digit) {
        tl_msgf(why, why_len, "not a number");
        return TL_ERR_INPUT;
    }
    while (is_blank(*s))
        s++;
    n = strlen(s);
    if (n >= sizeof unit) {
        tl_msgf(why, why_len, "unit '%s' is unknown", s);
        return TL_ERR_INPUT;
    }
    memcpy(unit, s, n + 1);

    tl_config_unit_scale(f->unit, &num, &den);
    mul = (uint64_t)num;
    uden = (uint64_t)den;
    if (unit[0]) {
        mul = unit_multiplier(f->unit, unit, &uden);
        if (mul == 0) {
            wrong_unit(f, unit, why, why_len);
            return TL_ERR_INPUT;
        }
    } else if (f->unit == TL_UNIT_LENGTH_MM || f->unit == TL_UNIT_ANGLE) {
        missing_unit(f, why, why_len);
        return TL_ERR_INPUT;
    }
    if (whole_only(f->unit) && decimals > 0) {
        uint64_t frac = mant % pow10_table[decimals];
        if (frac != 0) {
            tl_msgf(why, why_len, "needs a whole number");
            return TL_ERR_INPUT;
        }
    }
    if (mul_div_round(mant, mul, uden * pow10_table[decimals], &v) != 0 || v > (uint64_t)INT64_MAX) {
        tl_msgf(why, why_len, "out of range");
        return TL_ERR_INPUT;
    }
    sv = neg ? -(int64_t)v : (int64_t)v;
    value_domain(f, &lo, &hi);
    if (sv < lo || sv > hi) {
        tl_msgf(why, why_len, "out of range");
        return TL_ERR_INPUT;
    }
    *raw = sv;
    return TL_OK;
}

/* ---- formatting ------------------------------------------------------------- */

int tl_config_format_raw(const tl_config_field_t *f, int64_t raw, char *buf, size_t len)
{
    const char *u = tl_config_unit_name(f->unit);
    const char *sep = u[0] ? " " : "";
    uint64_t a, m = 0, back;
    int64_t num, den;
    unsigned k;

    if (!buf || len == 0)
        return 0;
    tl_config_unit_scale(f->unit, &num, &den);
    a = raw < 0 ? (uint64_t)(-(raw + 1)) + 1u : (uint64_t)raw;
    if (num == 1 && den == 1)
        return snprintf(buf, len, "%s%llu%s%s", raw < 0 ? "-" : "", (unsigned long long)a, sep,
                        u);
    /* The shortest k-decimal m / 10^k that converts back to raw: the one
     * nearest the exact value raw * den / num at each k. */
    for (k = 0; k <= MAX_DECIMALS; k++) {
        if (mul_div_round(a * (uint64_t)den, pow10_table[k], (uint64_t)num, &m) != 0)
            continue;
        if (mul_div_round(m, (uint64_t)num, (uint64_t)den * pow10_table[k], &back) == 0 &&
            back == a)
            break;
    }
    if (k > MAX_DECIMALS) /* cannot happen for the scales above; say it rather than lie */
        return snprintf(buf, len, "?");
    if (k == 0)
        return snprintf(buf, len, "%s%llu%s%s", raw < 0 ? "-" : "", (unsigned long long)m, sep, u);
    return snprintf(buf, len, "%s%llu.%0*llu%s%s", raw < 0 ? "-" : "",
                    (unsigned long long)(m / pow10_table[k]), (int)k,
                    (unsigned long long)(m % pow10_table[k]), sep, u);
}

int tl_config_field_format(const tl_config_t *cfg, const tl_config_field_t *f, char *buf,
                           size_t len)
{
    return tl_config_format_raw(f, signed_value(cfg, f), buf, len);
}

/* ---- ranges ------------------------------------------------------------------- */

static int accepted(tl_config_t *work, const tl_config_field_t *f, int64_t v)
{
    const char *bad = NULL;
    if (tl_config_field_set(work, f, v) != TL_OK)
        return 0;
    return tl_config_check(work, &bad) == TL_OK;
}

int tl_config_field_range(const tl_config_t *cfg, const tl_config_field_t *f, int64_t *lo,
                          int64_t *hi)
{
    tl_config_t work, def;
    int64_t dlo, dhi, seeds[6], seed = 0, a, b;
    size_t i;
    int found = 0;

    memcpy(&work, cfg, sizeof work);
    tl_config_default(&def);
    value_domain(f, &dlo, &dhi);
    seeds[0] = signed_value(cfg, f);
    seeds[1] = signed_value(&def, f);
    seeds[2] = 0;
    seeds[3] = 1;
    seeds[4] = dlo;
    seeds[5] = dhi;
    for (i = 0; i < sizeof seeds / sizeof seeds[0] && !found; i++) {
        if (accepted(&work, f, seeds[i])) {
            seed = seeds[i];
            found = 1;
        }
    }
    if (!found)
        return -1;
    /* tl_config_check's limits are intervals in the signed reading: find
     * each end by bisection between an accepted and a refused value. */
    if (accepted(&work, f, dhi)) {
        *hi = dhi;
    } else {
        a = seed;
        b = dhi;
        while (b - a > 1) {
            int64_t mid = a + (b - a) / 2;
            if (accepted(&work, f, mid))
                a = mid;
            else
                b = mid;
        }
        *hi = a;
    }
    if (accepted(&work, f, dlo)) {
        *lo = dlo;
    } else {
        a = dlo;
        b = seed;
        while (b - a > 1) {
            int64_t mid = a + (b - a) / 2;
            if (accepted(&work, f, mid))
                b = mid;
            else
                a = mid;
        }
        *lo = b;
    }
    return 0;
}

int tl_config_field_range_text(const tl_config_t *cfg, const tl_config_field_t *f, char *buf,
                               size_t len)
{
    int64_t lo, hi, next = 0, v;
    char a[48], b[48], z[48];
    tl_config_t work;
    if (tl_config_field_range(cfg, f, &lo, &hi) != 0)
        value_domain(f, &lo, &hi);
    if (f->unit == TL_UNIT_FLAG)
        return snprintf(buf, len, "0 or 1");
    /* A special value below a gap (window: 0 automatic, then 8 .. 64):
     * "0 or 8 .. 64". */
    memcpy(&work, cfg, sizeof work);
    if (hi > lo + 1 && accepted(&work, f, lo) && !accepted(&work, f, lo + 1)) {
        for (v = lo + 2; v <= hi && v <= lo + 256; v++) {
            if (accepted(&work, f, v)) {
                next = v;
                break;
            }
        }
    }
    tl_config_format_raw(f, lo, z, sizeof z);
    tl_config_format_raw(f, next != 0 ? next : lo, a, sizeof a);
    tl_config_format_raw(f, hi, b, sizeof b);
    /* "0.001 m .. 10 m" reads worse than "0.001 .. 10 m". */
    {
        const char *u = tl_config_unit_name(f->unit);
        size_t n = strlen(a), ul = strlen(u);
        if (ul && n > ul + 1 && strcmp(a + n - ul, u) == 0)
            a[n - ul - 1] = '\0';
        n = strlen(z);
        if (next != 0 && ul && n > ul + 1 && strcmp(z + n - ul, u) == 0)
            z[n - ul - 1] = '\0';
    }
    if (next != 0)
        return snprintf(buf, len, "%s or %s .. %s", z, a, b);
    return snprintf(buf, len, "%s .. %s", a, b);
}
