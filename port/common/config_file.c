/* The `key = value` config file parser and writer (units: config_units.c). */
#include "travlearn/config_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

/* No config is that long: a larger file is not one. */
#define TL_CONFIG_FILE_MAX_BYTES ((size_t)16u * 1024u * 1024u)

/* ---- text parser ---------------------------------------------------------- */

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

static int is_key_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

#define KEY_MAX 64
#define VALUE_MAX 64

int tl_config_parse(const char *text, size_t len, const char *origin, tl_config_t *cfg,
                    char *msg, size_t msg_len)
{
    tl_config_t work;
    unsigned set_line[TL_CONFIG_FIELD_COUNT];
    size_t pos = 0;
    unsigned line = 0;
    const char *bad_field = NULL;
    char dummy[1];
    size_t i;

    if (!msg || msg_len == 0) {
        msg = dummy;
        msg_len = sizeof dummy;
    }
    msg[0] = '\0';
    if (!origin)
        origin = "config";
    if (!cfg || (!text && len > 0)) {
        snprintf(msg, msg_len, "%s: no config or no text given", origin);
        return TL_ERR_NULL;
    }
    memcpy(&work, cfg, sizeof work);
    memset(set_line, 0, sizeof set_line);

    while (pos < len) {
        size_t start = pos, end, k, v0, v1, klen, vlen;
        char key[KEY_MAX + 1], value[VALUE_MAX + 1], why[96];
        const tl_config_field_t *f;
        int64_t raw;
        line++;
        while (pos < len && text[pos] != '\n')
            pos++;
        end = pos;
        if (pos < len)
            pos++; /* the newline */

        /* Strip a comment, then surrounding blanks. */
        for (k = start; k < end; k++)
            if (text[k] == '#')
                break;
        end = k;
        while (start < end && is_space(text[start]))
            start++;
        while (end > start && is_space(text[end - 1]))
            end--;
        if (start == end)
            continue;

        for (k = start; k < end; k++) {
            if (text[k] == '\0') {
                snprintf(msg, msg_len, "%s:%u: NUL byte in the line", origin, line);
                return TL_ERR_INPUT;
            }
        }
        for (k = start; k < end && is_key_char(text[k]); k++)
            ;
        klen = k - start;
        if (klen == 0) {
            snprintf(msg, msg_len, "%s:%u: expected 'key = value'", origin, line);
            return TL_ERR_INPUT;
        }
        if (klen > KEY_MAX) {
            snprintf(msg, msg_len, "%s:%u: key '%.*s...' is too long", origin, line, KEY_MAX,
                     text + start);
            return TL_ERR_INPUT;
        }
        memcpy(key, text + start, klen);
        key[klen] = '\0';
        while (k < end && is_space(text[k]))
            k++;
        if (k >= end || text[k] != '=') {
            snprintf(msg, msg_len, "%s:%u: key '%s': expected '=' after the key", origin, line,
                     key);
            return TL_ERR_INPUT;
        }
        k++;
        while (k < end && is_space(text[k]))
            k++;
        v0 = k;
        v1 = end;
        vlen = v1 - v0;
        f = tl_config_field_find_key(key);
        if (!f) {
            const tl_config_field_t *rawf = tl_config_field_find(key);
            if (rawf && rawf->key) {
                char example[48];
                tl_config_field_format(&work, rawf, example, sizeof example);
                snprintf(msg, msg_len,
                         "%s:%u: key '%s' is the integer field logs record; config files take "
                         "'%s' in %s units (e.g. %s = %s)",
                         origin, line, key, rawf->key,
                         tl_config_unit_name(rawf->unit)[0] ? tl_config_unit_name(rawf->unit)
                                                            : "plain",
                         rawf->key, example);
            } else if (rawf) {
                snprintf(msg, msg_len, "%s:%u: key '%s' is reserved and cannot be set", origin,
                         line, key);
            } else {
                snprintf(msg, msg_len, "%s:%u: unknown key '%s' (docs/config.md lists them)",
                         origin, line, key);
            }
            return TL_ERR_INPUT;
        }
        if (vlen == 0) {
            snprintf(msg, msg_len, "%s:%u: key '%s': missing value", origin, line, key);
            return TL_ERR_INPUT;
        }
        if (vlen > VALUE_MAX) {
            snprintf(msg, msg_len, "%s:%u: key '%s': value is too long", origin, line, key);
            return TL_ERR_INPUT;
        }
        memcpy(value, text + v0, vlen);
        value[vlen] = '\0';
        i = (size_t)(f - tl_config_fields);
        if (set_line[i]) {
            snprintf(msg, msg_len, "%s:%u: key '%s' is already set on line %u", origin, line, key,
                     set_line[i]);
            return TL_ERR_INPUT;
        }
        if (tl_config_parse_value(f, value, &raw, why, sizeof why) != TL_OK ||
            tl_config_field_set(&work, f, raw) != TL_OK) {
            char range[112];
            tl_config_field_range_text(&work, f, range, sizeof range);
            snprintf(msg, msg_len, "%s:%u: key '%s': bad value '%s': %s (allowed %s)", origin,
                     line, key, value, why[0] ? why : "out of range", range);
            return TL_ERR_INPUT;
        }
        set_line[i] = line;
    }

    if (tl_config_check(&work, &bad_field) != TL_OK) {
        const tl_config_field_t *f = tl_config_field_find(bad_field);
        unsigned at = f ? set_line[f - tl_config_fields] : 0u;
        char now[48], range[112];
        if (f && f->key) {
            tl_config_field_format(&work, f, now, sizeof now);
            tl_config_field_range_text(&work, f, range, sizeof range);
        }
        if (at && f->key)
            snprintf(msg, msg_len,
                     "%s:%u: key '%s': %s is out of range, allowed %s with the other settings "
                     "(the config is invalid in field '%s')",
                     origin, at, f->key, now, range, bad_field);
        else if (f && f->key)
            snprintf(msg, msg_len,
                     "%s: the config is invalid in field '%s': %s = %s, allowed %s with the "
                     "other settings",
                     origin, bad_field, f->key, now, range);
        else
            snprintf(msg, msg_len, "%s: the config is invalid in field '%s'", origin,
                     bad_field ? bad_field : "?");
        return TL_ERR_CONFIG;
    }
    memcpy(cfg, &work, sizeof work);
    return TL_OK;
}

int tl_config_file_read(const char *path, tl_config_t *cfg, char *msg, size_t msg_len)
{
    /* NUL bytes are left to tl_config_parse, which names their line. */
    static const tl_read_opts_t opt = {
        .max_bytes = TL_CONFIG_FILE_MAX_BYTES, .allow_nul = 1, .what = "config file"};
    char *buf = NULL;
    size_t len = 0;
    int rc;
    char dummy[1];
    if (!msg || msg_len == 0) {
        msg = dummy;
        msg_len = sizeof dummy;
    }
    if (!path || !cfg) {
        snprintf(msg, msg_len, "config file: no path or config given");
        return TL_ERR_NULL;
    }
    rc = tl_read_file(path, &opt, &buf, &len, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    rc = tl_config_parse(buf, len, path, cfg, msg, msg_len);
    free(buf);
    return rc;
}

int tl_config_file_write(const char *path, const tl_config_t *cfg, char *msg, size_t msg_len)
{
    tl_out_t out;
    FILE *fp;
    char dummy[1];
    if (!msg || msg_len == 0) {
        msg = dummy;
        msg_len = sizeof dummy;
    }
    msg[0] = '\0';
    if (!path || !cfg) {
        snprintf(msg, msg_len, "config file: no path or config given");
        return TL_ERR_NULL;
    }
    /* the output policy (port.h): the old file or the whole new one */
    fp = tl_out_fopen(&out, path, 0, msg, msg_len);
    if (!fp)
        return TL_ERR_IO;
    fprintf(fp, "# travlearn %s config: one key = value per line (docs/config.md)\n",
            TL_VERSION_STRING);
    tl_config_print(fp, cfg, "", 0);
    return tl_out_fclose(&out, fp, 1, msg, msg_len);
}

void tl_config_print(FILE *fp, const tl_config_t *cfg, const char *indent, int raw)
{
    size_t i;
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        char v[48];
        if (!f->key)
            continue;
        tl_config_field_format(cfg, f, v, sizeof v);
        if (raw)
            fprintf(fp, "%s%-21s = %-12s # %s = %lld\n", indent, f->key, v, f->name,
                    (long long)tl_config_field_get(cfg, f));
        else
            fprintf(fp, "%s%s = %s\n", indent, f->key, v);
    }
}
