/* Config field table and the `key = value` config file parser. */
#include "travlearn/config_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

/* No config is that long: a larger file is not one. */
#define TL_CONFIG_FILE_MAX_BYTES ((size_t)16u * 1024u * 1024u)

#define F(name, type) {#name, offsetof(tl_config_t, name), type}

/* Declaration order of tl_config_t. check_log tests that the table covers
 * every byte of the struct that is not padding. */
const tl_config_field_t tl_config_fields[] = {
    F(image_width, TL_CFG_U16),
    F(image_height, TL_CFG_U16),
    F(fx_milli, TL_CFG_I32),
    F(fy_milli, TL_CFG_I32),
    F(cx_milli, TL_CFG_I32),
    F(cy_milli, TL_CFG_I32),
    F(cam_forward_mm, TL_CFG_I32),
    F(cam_left_mm, TL_CFG_I32),
    F(cam_height_mm, TL_CFG_I32),
    F(cam_pitch, TL_CFG_ANGLE),
    F(cam_roll, TL_CFG_ANGLE),
    F(min_points, TL_CFG_U32),
    F(purity_permille, TL_CFG_U16),
    F(merge_distance, TL_CFG_U32),
    F(match_distance, TL_CFG_U32),
    F(obstacle_ratio_q16, TL_CFG_U32),
    F(window, TL_CFG_U16),
    F(horizon_margin_px, TL_CFG_I16),
    F(remove_singletons, TL_CFG_U8),
    F(reserved0, TL_CFG_U8),
    F(w_color, TL_CFG_U16),
    F(w_intensity, TL_CFG_U16),
    F(w_texture, TL_CFG_U16),
    F(w_contrast, TL_CFG_U16),
    F(traverse_weight, TL_CFG_U32),
    F(bump_weight, TL_CFG_U32),
    F(footprint_length_mm, TL_CFG_I32),
    F(footprint_width_mm, TL_CFG_I32),
    F(bumper_forward_mm, TL_CFG_I32),
    F(ir_forward_mm, TL_CFG_I32),
    F(lethal_ratio_q16, TL_CFG_U32),
    F(max_range_mm, TL_CFG_I32),
    F(label_obstacle_height_mm, TL_CFG_I32),
    F(label_min_height_mm, TL_CFG_I32),
    F(label_cell_spread_mm, TL_CFG_I32),
};
const size_t tl_config_field_count = sizeof tl_config_fields / sizeof tl_config_fields[0];

#undef F

const tl_config_field_t *tl_config_field_find(const char *name)
{
    size_t i;
    if (!name)
        return NULL;
    for (i = 0; i < tl_config_field_count; i++)
        if (strcmp(tl_config_fields[i].name, name) == 0)
            return &tl_config_fields[i];
    return NULL;
}

/* Fields are read and written through memcpy so the table works on any
 * alignment and never type-puns through a cast pointer. */
int64_t tl_config_field_get(const tl_config_t *cfg, const tl_config_field_t *f)
{
    const unsigned char *p = (const unsigned char *)cfg + f->offset;
    switch (f->type) {
    case TL_CFG_U8: {
        uint8_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_U16:
    case TL_CFG_ANGLE: {
        uint16_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_I16: {
        int16_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_U32: {
        uint32_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_I32: {
        int32_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    }
    return 0;
}

static void field_range(tl_config_type_t t, int64_t *lo, int64_t *hi)
{
    switch (t) {
    case TL_CFG_U8: *lo = 0; *hi = UINT8_MAX; return;
    case TL_CFG_U16: *lo = 0; *hi = UINT16_MAX; return;
    case TL_CFG_ANGLE: *lo = INT16_MIN; *hi = UINT16_MAX; return;
    case TL_CFG_I16: *lo = INT16_MIN; *hi = INT16_MAX; return;
    case TL_CFG_U32: *lo = 0; *hi = UINT32_MAX; return;
    case TL_CFG_I32: *lo = INT32_MIN; *hi = INT32_MAX; return;
    }
    *lo = 0;
    *hi = -1;
}

int tl_config_field_set(tl_config_t *cfg, const tl_config_field_t *f, int64_t v)
{
    unsigned char *p = (unsigned char *)cfg + f->offset;
    int64_t lo, hi;
    field_range(f->type, &lo, &hi);
    if (v < lo || v > hi)
        return TL_ERR_INPUT;
    switch (f->type) {
    case TL_CFG_U8: {
        uint8_t x = (uint8_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_U16:
    case TL_CFG_ANGLE: {
        /* A negative angle wraps to its binary-angle value (-1 -> 65535). */
        uint16_t x = (uint16_t)(v < 0 ? v + 65536 : v);
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_I16: {
        int16_t x = (int16_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_U32: {
        uint32_t x = (uint32_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_I32: {
        int32_t x = (int32_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    }
    return TL_OK;
}

int tl_config_field_parse(tl_config_t *cfg, const tl_config_field_t *f, const char *text)
{
    const char *s = text;
    int neg = 0;
    int64_t v = 0;
    if (!s || !*s)
        return TL_ERR_INPUT;
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    if (*s < '0' || *s > '9')
        return TL_ERR_INPUT;
    for (; *s >= '0' && *s <= '9'; s++) {
        v = v * 10 + (*s - '0');
        if (v > (int64_t)UINT32_MAX + 1) /* beyond every field type: stop before overflow */
            return TL_ERR_INPUT;
    }
    if (*s)
        return TL_ERR_INPUT;
    return tl_config_field_set(cfg, f, neg ? -v : v);
}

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
    unsigned set_line[sizeof tl_config_fields / sizeof tl_config_fields[0]];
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
        char key[KEY_MAX + 1], value[VALUE_MAX + 1];
        const tl_config_field_t *f;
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
        f = tl_config_field_find(key);
        if (!f) {
            snprintf(msg, msg_len, "%s:%u: unknown key '%s'", origin, line, key);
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
        if (tl_config_field_parse(&work, f, value) != TL_OK) {
            int64_t lo, hi;
            field_range(f->type, &lo, &hi);
            snprintf(msg, msg_len,
                     "%s:%u: key '%s': bad value '%s' (need a decimal integer in %lld..%lld)",
                     origin, line, key, value, (long long)lo, (long long)hi);
            return TL_ERR_INPUT;
        }
        set_line[i] = line;
    }

    if (tl_config_check(&work, &bad_field) != TL_OK) {
        const tl_config_field_t *f = tl_config_field_find(bad_field);
        unsigned at = f ? set_line[f - tl_config_fields] : 0u;
        if (at)
            snprintf(msg, msg_len, "%s:%u: key '%s': the config is invalid in field '%s'",
                     origin, at, bad_field, bad_field);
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
    size_t i;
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
    fprintf(fp, "# travlearn %s config (fields of tl_config_t, see travlearn/core.h)\n",
            TL_VERSION_STRING);
    for (i = 0; i < tl_config_field_count; i++)
        fprintf(fp, "%s = %lld\n", tl_config_fields[i].name,
                (long long)tl_config_field_get(cfg, &tl_config_fields[i]));
    return tl_out_fclose(&out, fp, 1, msg, msg_len);
}
