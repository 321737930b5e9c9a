/*
 * NMEA 0183 sentences: framing, checksum and dispatch (the fields are read
 * in nmea_fields.c, epochs kept there too).
 *
 * A sentence is checked whole before any field is read: '$', length,
 * printable ASCII, the "*HH" checksum, the address. It is then copied (it
 * is at most TL_NMEA_MAX_LEN bytes) and split at the commas. Encapsulated
 * sentences ('!', AIS) are checked the same way and ignored. Receivers are
 * looser than the standard, so any run of CR/LF at the end and blanks
 * before the '$' are allowed (Telit ends lines in CR CR LF; a SiRF capture
 * has a space before one sentence).
 */
#include <string.h>

#include "nmea_internal.h"

/* How far the length scan goes: a line longer than this is "too long"
 * whatever its trailing CR/LF. */
#define TL_NMEA_SCAN_MAX (TL_NMEA_MAX_LEN + 64u)

void tl_nmea_fix_clear(tl_nmea_fix_t *fix)
{
    if (fix != NULL) {
        memset(fix, 0, sizeof *fix);
    }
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

static int tl_nmea_reject(tl_nmea_result_t *res, tl_nmea_outcome_t why, int rc)
{
    res->outcome = why;
    return rc;
}

/* The address (up to the first ',' or '*', at most 7 characters) into res,
 * for counting: 1 a type this parser reads, 0 another well-formed one (a
 * talker and a type, or $P...), -1 not an address. */
static int tl_nmea_address(const char *s, size_t len, tl_nmea_result_t *res)
{
    size_t i;
    for (i = 0; i < len && i < sizeof res->address - 1 && s[i] != ',' && s[i] != '*'; i++) {
        char c = s[i];
        if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) {
            return -1;
        }
        res->address[i] = c;
    }
    res->address[i] = '\0';
    if (res->address[0] == 'P' && i >= 2) {
        return 0;
    }
    if (i != 5 || (i < len && s[i] != ',' && s[i] != '*')) {
        return -1;
    }
    return tl_nmea_decoder(res->address + 2) != NULL;
}

int tl_nmea_parse_ex(const char *line, tl_nmea_fix_t *fix, tl_nmea_result_t *res, char *msg,
                     size_t msg_len)
{
    char buf[TL_NMEA_MAX_LEN + 1];
    char *field[TL_NMEA_MAX_FIELDS + 1];
    tl_nmea_result_t local;
    tl_nmea_fix_t next;
    tl_nmea_ctx_t ctx;
    tl_nmea_decoder_t decode;
    size_t len = 0, star, i;
    unsigned sum = 0;
    int nf, hi, lo, rc, known;

    if (res == NULL) {
        res = &local;
    }
    memset(res, 0, sizeof *res);
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (line == NULL || fix == NULL) {
        tl_msgf(msg, msg_len, "NMEA: NULL %s", line == NULL ? "sentence" : "fix");
        return tl_nmea_reject(res, TL_NMEA_REJ_START, TL_ERR_NULL);
    }
    while (*line == ' ' || *line == '\t') {
        line++;
    }
    /* Bounded scan: never past the NUL, never past TL_NMEA_SCAN_MAX. */
    while (len < TL_NMEA_SCAN_MAX && line[len] != '\0') {
        len++;
    }
    if (len == 0 || (line[0] != '$' && line[0] != '!')) {
        tl_msgf(msg, msg_len, "NMEA: sentence does not start with '$'");
        return tl_nmea_reject(res, TL_NMEA_REJ_START, TL_ERR_FORMAT);
    }
    known = tl_nmea_address(line + 1, len - 1, res);
    if (line[0] == '!' && known == 1) {
        known = 0; /* '!' starts encapsulated data, never a type read here */
    }
    if (len < TL_NMEA_SCAN_MAX) {
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) {
            len--;
        }
    }
    if (len > TL_NMEA_MAX_LEN) {
        /* An unknown type is ignored whatever its length; a known one
         * that long is not a sentence this parser trusts. */
        if (known == 0) {
            tl_msgf(msg, msg_len, "NMEA: sentence type '%s' ignored (%s%u characters)",
                    res->address, len == TL_NMEA_SCAN_MAX ? "over " : "", (unsigned)len);
            res->outcome = TL_NMEA_UNREAD;
            return TL_NMEA_IGNORED;
        }
        tl_msgf(msg, msg_len, "NMEA: %s sentence of %s%u characters, longer than %d",
                res->address, len == TL_NMEA_SCAN_MAX ? "over " : "", (unsigned)len,
                TL_NMEA_MAX_LEN);
        return tl_nmea_reject(res, TL_NMEA_REJ_LENGTH, TL_ERR_FORMAT);
    }
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)line[i];
        if (c < 0x20 || c > 0x7e) {
            tl_msgf(msg, msg_len, "NMEA: byte 0x%02X at column %u is not printable ASCII", c,
                    (unsigned)i + 1u);
            return tl_nmea_reject(res, TL_NMEA_REJ_CHARACTER, TL_ERR_FORMAT);
        }
    }
    for (star = 1; star < len && line[star] != '*'; star++) {
        sum ^= (unsigned char)line[star];
    }
    if (star == len) {
        tl_msgf(msg, msg_len, "NMEA: checksum missing: expected '*%02X' at the end", sum);
        return tl_nmea_reject(res, TL_NMEA_REJ_NO_CHECKSUM, TL_ERR_FORMAT);
    }
    if (len != star + 3u) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected '*%02X' at the end, found '%.*s'", sum,
                (int)(len - star), line + star);
        return tl_nmea_reject(res, TL_NMEA_REJ_NO_CHECKSUM, TL_ERR_FORMAT);
    }
    hi = tl_nmea_hex(line[star + 1]);
    lo = tl_nmea_hex(line[star + 2]);
    if (hi < 0 || lo < 0) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected %02X, found '%c%c' (not hex)", sum,
                line[star + 1], line[star + 2]);
        return tl_nmea_reject(res, TL_NMEA_REJ_NO_CHECKSUM, TL_ERR_FORMAT);
    }
    if ((unsigned)(hi * 16 + lo) != sum) {
        tl_msgf(msg, msg_len, "NMEA: checksum: expected %02X, found %02X", sum,
                (unsigned)(hi * 16 + lo));
        return tl_nmea_reject(res, TL_NMEA_REJ_CHECKSUM, TL_ERR_CORRUPT);
    }

    /* Split a copy of the text between '$' and '*' at the commas. */
    memcpy(buf, line + 1, star - 1);
    buf[star - 1] = '\0';
    nf = 0;
    field[0] = buf;
    for (i = 0; buf[i] != '\0'; i++) {
        if (buf[i] == ',') {
            buf[i] = '\0';
            if (nf < TL_NMEA_MAX_FIELDS) { /* fields past the last one read are ignored */
                field[++nf] = buf + i + 1;
            }
        }
    }
    if (line[0] == '!') { /* encapsulation (AIS !AIVDM): none is read */
        tl_msgf(msg, msg_len, "NMEA: encapsulated sentence '%s' ignored", field[0]);
        res->outcome = TL_NMEA_UNREAD;
        return TL_NMEA_IGNORED;
    }
    if (field[0][0] == 'P') { /* proprietary: $P + maker + type */
        tl_msgf(msg, msg_len, "NMEA: proprietary sentence '%s' ignored", field[0]);
        res->outcome = TL_NMEA_UNREAD;
        return TL_NMEA_IGNORED;
    }
    if (strlen(field[0]) != 5) {
        tl_msgf(msg, msg_len, "NMEA: address '%s' is not a talker and a type (5 letters)",
                field[0]);
        return tl_nmea_reject(res, TL_NMEA_REJ_ADDRESS, TL_ERR_FORMAT);
    }
    for (i = 0; i < 5; i++) {
        char c = field[0][i];
        if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) {
            tl_msgf(msg, msg_len, "NMEA: address '%s' has a character other than A-Z, 0-9",
                    field[0]);
            return tl_nmea_reject(res, TL_NMEA_REJ_ADDRESS, TL_ERR_FORMAT);
        }
    }
    decode = tl_nmea_decoder(field[0] + 2);
    if (decode == NULL) {
        tl_msgf(msg, msg_len, "NMEA: sentence type '%s' ignored", field[0] + 2);
        res->outcome = TL_NMEA_UNREAD;
        return TL_NMEA_IGNORED;
    }
    next = *fix;
    ctx.msg = msg;
    ctx.msg_len = msg_len;
    ctx.dropped = 0;
    rc = decode(field, nf, &next, &ctx);
    if (rc != TL_OK) {
        return tl_nmea_reject(res, TL_NMEA_REJ_FIELDS, rc);
    }
    memcpy(next.talker, field[0], 2);
    next.talker[2] = '\0';
    memcpy(next.type, field[0] + 2, 4);
    *fix = next;
    res->fields_dropped = ctx.dropped;
    res->outcome = ctx.dropped > 0 ? TL_NMEA_ACCEPTED_PARTIAL : TL_NMEA_ACCEPTED;
    return ctx.dropped > 0 ? TL_NMEA_PARTIAL : TL_OK;
}

int tl_nmea_parse(const char *line, tl_nmea_fix_t *fix, char *msg, size_t msg_len)
{
    return tl_nmea_parse_ex(line, fix, NULL, msg, msg_len);
}

/* Days from 1970-01-01 to y-m-d (proleptic Gregorian; Howard Hinnant's
 * days_from_civil, in integers). */
static int64_t tl_nmea_days_from_civil(int64_t y, unsigned m, unsigned d)
{
    int64_t era;
    unsigned yoe, doy, doe;
    y -= m <= 2;
    era = (y >= 0 ? y : y - 399) / 400;
    yoe = (unsigned)(y - era * 400);
    doy = (153u * (m > 2 ? m - 3 : m + 9) + 2u) / 5u + d - 1u;
    doe = yoe * 365u + yoe / 4u - yoe / 100u + doy;
    return era * 146097 + (int64_t)doe - 719468;
}

uint64_t tl_nmea_fix_unix_ns(const tl_nmea_fix_t *fix)
{
    int64_t days;
    if (fix == NULL || (fix->valid & (TL_NMEA_TIME | TL_NMEA_DATE)) !=
                           (TL_NMEA_TIME | TL_NMEA_DATE)) {
        return 0;
    }
    days = tl_nmea_days_from_civil(fix->year, fix->month, fix->day);
    return (uint64_t)days * 86400000000000ull + (uint64_t)fix->time_ms * 1000000ull;
}
