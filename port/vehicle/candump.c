/*
 * candump log files (can-utils `candump -l`, or `candump -L` on a console):
 *   (1436509052.249713) can0 123#DEADBEEF
 * The frame text follows can-utils' lib.c conventions: 3 hex digits for a
 * standard id, 8 for an extended one (with CAN_ERR_FLAG 0x20000000 set for
 * error frames), '#', then up to 8 data bytes as hex pairs (optionally
 * '.'-separated), or 'R' and an optional dlc digit for a remote request.
 * "##" marks CAN FD, which the bumper interface does not use.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"
#include "travlearn/port.h"

#define TL_CANDUMP_MAX_BYTES (1024u * 1024u * 1024u)
#define TL_CAN_ERR_FLAG 0x20000000u
#define TL_CAN_EFF_MASK 0x1FFFFFFFu
#define TL_CAN_SFF_MASK 0x7FFu

static int tl_hex(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

static int tl_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

#define TL_SHOW(n) ((int)((n) > 40 ? 40 : (n)))

int tl_candump_parse_line(const char *line, size_t len, tl_can_frame_t *f, char *iface,
                          size_t iface_len, char *err, size_t err_len)
{
    size_t i = 0, s, e, id_len;
    uint32_t id = 0;
    uint8_t n = 0;
    if (line == NULL || f == NULL) {
        return TL_ERR_NULL;
    }
    memset(f, 0, sizeof *f);
    while (i < len && tl_blank(line[i])) {
        i++;
    }
    while (len > i && tl_blank(line[len - 1])) {
        len--;
    }
    /* "(seconds)" */
    if (i >= len || line[i] != '(') {
        tl_msgf(err, err_len, "expected '(timestamp) interface id#data', got '%.*s'",
                      TL_SHOW(len - i), line + i);
        return TL_ERR_INPUT;
    }
    s = ++i;
    while (i < len && line[i] != ')') {
        i++;
    }
    if (i >= len) {
        tl_msgf(err, err_len, "timestamp has no closing ')'");
        return TL_ERR_INPUT;
    }
    if (tl_parse_seconds_ns(line + s, i - s, &f->t_ns) != TL_OK) {
        tl_msgf(err, err_len,
                      "bad timestamp '%.*s' (expected seconds like 1436509052.249713)",
                      TL_SHOW(i - s), line + s);
        return TL_ERR_INPUT;
    }
    i++;
    /* interface */
    while (i < len && tl_blank(line[i])) {
        i++;
    }
    s = i;
    while (i < len && !tl_blank(line[i])) {
        i++;
    }
    if (i == s || i >= len) {
        tl_msgf(err, err_len, "expected an interface name and a frame after the timestamp");
        return TL_ERR_INPUT;
    }
    if (iface != NULL && iface_len > 0) {
        tl_msgf(iface, iface_len, "%.*s", (int)(i - s), line + s);
    }
    while (i < len && tl_blank(line[i])) {
        i++;
    }
    /* the frame: id#data */
    s = i;
    while (i < len && line[i] != '#' && !tl_blank(line[i])) {
        i++;
    }
    id_len = i - s;
    if (i >= len || line[i] != '#') {
        tl_msgf(err, err_len, "frame '%.*s' has no '#' between id and data",
                      TL_SHOW(i - s), line + s);
        return TL_ERR_INPUT;
    }
    {
        size_t k;
        for (k = s; k < i; k++) {
            int h = tl_hex(line[k]);
            if (h < 0) {
                id_len = 0;
                break;
            }
            id = (id << 4) | (uint32_t)h;
        }
    }
    if (id_len != 3 && id_len != 8) {
        tl_msgf(err, err_len, "bad CAN id '%.*s' (3 hex digits for a standard id, 8 for an "
                      "extended one)", TL_SHOW(i - s), line + s);
        return TL_ERR_INPUT;
    }
    if (id_len == 3) {
        if (id > TL_CAN_SFF_MASK) {
            tl_msgf(err, err_len, "standard CAN id %03X is above 7FF", (unsigned)id);
            return TL_ERR_INPUT;
        }
        f->id = id;
    } else {
        if ((id & ~(TL_CAN_EFF_MASK | TL_CAN_ERR_FLAG)) != 0) {
            tl_msgf(err, err_len, "CAN id %08X has reserved flag bits set", (unsigned)id);
            return TL_ERR_INPUT;
        }
        if (id & TL_CAN_ERR_FLAG) {
            f->is_error = 1;
            f->id = id & TL_CAN_EFF_MASK;
        } else {
            f->is_extended = 1;
            f->id = id;
        }
    }
    i++; /* '#' */
    if (i < len && line[i] == '#') {
        tl_msgf(err, err_len, "CAN FD frames ('##') are not supported");
        return TL_ERR_UNSUPPORTED;
    }
    if (i < len && (line[i] == 'R' || line[i] == 'r')) {
        f->is_rtr = 1;
        i++;
        if (i < len && line[i] >= '0' && line[i] <= '8') {
            f->dlc = (uint8_t)(line[i] - '0');
            i++;
        }
    } else {
        while (i < len && !tl_blank(line[i])) {
            int hi, lo;
            if (line[i] == '.') {
                i++;
                continue;
            }
            if (line[i] == '_' && n == 8 && i + 1 < len && tl_hex(line[i + 1]) >= 9) {
                i += 2; /* len8_dlc: a raw DLC of 9..15 on an 8-byte frame */
                continue;
            }
            hi = tl_hex(line[i]);
            lo = i + 1 < len ? tl_hex(line[i + 1]) : -1;
            if (hi < 0 || lo < 0) {
                e = i;
                while (e < len && !tl_blank(line[e])) {
                    e++;
                }
                tl_msgf(err, err_len, "bad data '%.*s' (hex byte pairs expected)",
                              TL_SHOW(e - i), line + i);
                return TL_ERR_INPUT;
            }
            if (n == 8) {
                tl_msgf(err, err_len, "more than 8 data bytes");
                return TL_ERR_INPUT;
            }
            f->data[n++] = (uint8_t)((hi << 4) | lo);
            i += 2;
        }
        f->dlc = n;
    }
    if (i < len && !tl_blank(line[i])) {
        tl_msgf(err, err_len, "unexpected '%c' after the frame", line[i]);
        return TL_ERR_INPUT;
    }
    while (i < len && tl_blank(line[i])) {
        i++;
    }
    /* An optional direction flag of newer candump versions. */
    if (i < len && (line[i] == 'R' || line[i] == 'T') && i + 1 == len) {
        i++;
    }
    if (i != len) {
        tl_msgf(err, err_len, "unexpected text '%.*s' after the frame", TL_SHOW(len - i),
                      line + i);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

void tl_can_log_free(tl_can_log_t *log)
{
    if (log == NULL) {
        return;
    }
    free(log->f);
    free(log->line);
    memset(log, 0, sizeof *log);
}

int tl_candump_parse(const char *text, size_t len, const char *origin, tl_can_log_t *log,
                     char *msg, size_t msg_len)
{
    size_t pos = 0;
    int line = 0;
    const char *org = origin != NULL ? origin : "candump";
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (text == NULL || log == NULL) {
        return TL_ERR_NULL;
    }
    while (pos < len) {
        size_t eol = pos, s;
        tl_can_frame_t f;
        char err[200];
        int rc;
        while (eol < len && text[eol] != '\n') {
            eol++;
        }
        line++;
        s = pos;
        pos = eol + 1;
        while (s < eol && tl_blank(text[s])) {
            s++;
        }
        if (s == eol || text[s] == '#' || (eol - s == 1 && text[s] == '\r')) {
            continue;
        }
        rc = tl_candump_parse_line(text + s, eol - s, &f, NULL, 0, err, sizeof err);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "%s:%d: %s", org, line, err);
            return rc;
        }
        if (log->n > 0 && f.t_ns < log->f[log->n - 1].t_ns) {
            tl_msgf(msg, msg_len, "%s:%d: timestamp goes backwards", org, line);
            return TL_ERR_INPUT;
        }
        if (log->n == log->cap) {
            size_t ncap = log->cap == 0 ? 256 : log->cap * 2;
            tl_can_frame_t *nf = (tl_can_frame_t *)realloc(log->f, ncap * sizeof *nf);
            uint32_t *nl;
            if (nf != NULL) {
                log->f = nf;
            }
            nl = (uint32_t *)realloc(log->line, ncap * sizeof *nl);
            if (nl != NULL) {
                log->line = nl;
            }
            if (nf == NULL || nl == NULL) {
                tl_msgf(msg, msg_len, "%s:%d: out of memory", org, line);
                return TL_ERR_NOMEM;
            }
            log->cap = ncap;
        }
        log->line[log->n] = (uint32_t)line;
        log->f[log->n++] = f;
    }
    return TL_OK;
}

int tl_candump_read(const char *path, tl_can_log_t *log, char *msg, size_t msg_len)
{
    static const tl_read_opts_t opt = {
        .max_bytes = TL_CANDUMP_MAX_BYTES, .allow_nul = 0, .what = "candump log"};
    char *text = NULL;
    size_t len = 0;
    int rc = tl_read_file(path, &opt, &text, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_candump_parse(text, len, path, log, msg, msg_len);
    free(text);
    return rc;
}
