/*
 * ROS camera_info YAML files (camera_calibration_parsers' format, and the
 * ROS 2 message layout that `ros2 topic echo` prints), read with a small
 * YAML subset parser.
 *
 * Why not a YAML library: Debian has libyaml, but these files use a tiny,
 * well-known subset, and a 300-line parser that reports "file:line: key:
 * what is wrong" is easier to keep honest than event callbacks. What the
 * subset covers: nested block mappings by indentation; scalars (plain or
 * quoted, no escapes); flow lists "[a, b, ...]" spanning lines; block lists
 * ("- a" lines); flow mappings "{rows: 3, data: [...]}" one level deep;
 * comments; directives (%YAML), document markers and tags (!!opencv-matrix)
 * are skipped. Anchors, aliases, multi-line scalars and nested block lists
 * are not: they are errors naming the line, never silent misreads.
 *
 * Distortion coefficients are read only to say that they are ignored: the
 * core's camera is a pinhole, so images must be rectified.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

#define TL_YAML_MAX_ENTRIES 256
#define TL_YAML_MAX_ITEMS 32
#define TL_YAML_MAX_DEPTH 8
#define TL_YAML_KEY_LEN 96
#define TL_CAMERA_INFO_MAX_BYTES (1024u * 1024u)

typedef struct {
    const char *p;
    size_t len;
} tl_span_t;

typedef struct {
    char key[TL_YAML_KEY_LEN];  /* dotted path, e.g. "camera_matrix.data" */
    int line;
    int is_list;
    tl_span_t val;              /* scalar */
    uint32_t n_items;           /* list items (may exceed TL_YAML_MAX_ITEMS) */
    tl_span_t items[TL_YAML_MAX_ITEMS];
    int open_indent;            /* >= 0: value was empty, block items may follow */
} tl_yaml_entry_t;

typedef struct {
    const char *origin;
    tl_yaml_entry_t *e;
    uint32_t n;
    char *msg;
    size_t msg_len;
} tl_yaml_t;

static int tl_is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

static tl_span_t tl_trim(const char *p, size_t len)
{
    tl_span_t s;
    while (len > 0 && tl_is_blank(p[0])) {
        p++;
        len--;
    }
    while (len > 0 && tl_is_blank(p[len - 1])) {
        len--;
    }
    s.p = p;
    s.len = len;
    return s;
}

/* Remove matching quotes around a scalar. */
static tl_span_t tl_unquote(tl_span_t s)
{
    if (s.len >= 2 && (s.p[0] == '"' || s.p[0] == '\'') && s.p[s.len - 1] == s.p[0]) {
        s.p++;
        s.len -= 2;
    }
    return s;
}

/* Skip a tag ("!!opencv-matrix ", "!foo") at the start of a value. */
static tl_span_t tl_skip_tag(tl_span_t s)
{
    if (s.len > 0 && s.p[0] == '!') {
        size_t i = 0;
        while (i < s.len && !tl_is_blank(s.p[i])) {
            i++;
        }
        return tl_trim(s.p + i, s.len - i);
    }
    return s;
}

/* Length of the line's content before a comment (a '#' at the start or
 * after a blank, outside quotes). */
static size_t tl_content_len(const char *p, size_t len)
{
    size_t i;
    char q = 0;
    for (i = 0; i < len; i++) {
        char c = p[i];
        if (q != 0) {
            if (c == q) {
                q = 0;
            }
        } else if (c == '"' || c == '\'') {
            q = c;
        } else if (c == '#' && (i == 0 || tl_is_blank(p[i - 1]))) {
            return i;
        }
    }
    return len;
}

static int tl_yaml_error(tl_yaml_t *y, int line, const char *key, const char *what)
{
    if (key != NULL && key[0] != '\0') {
        tl_msgf(y->msg, y->msg_len, "%s:%d: %s: %s", y->origin, line, key, what);
    } else {
        tl_msgf(y->msg, y->msg_len, "%s:%d: %s", y->origin, line, what);
    }
    return TL_ERR_INPUT;
}

static tl_yaml_entry_t *tl_yaml_find(tl_yaml_t *y, const char *key)
{
    uint32_t i;
    for (i = 0; i < y->n; i++) {
        if (strcmp(y->e[i].key, key) == 0) {
            return &y->e[i];
        }
    }
    return NULL;
}

/* A new entry for key, or NULL (the error reported: it is TL_ERR_INPUT). */
static tl_yaml_entry_t *tl_yaml_new(tl_yaml_t *y, const char *key, int line)
{
    tl_yaml_entry_t *e = tl_yaml_find(y, key);
    if (e != NULL) {
        char what[160];
        snprintf(what, sizeof what, "key repeated (first at line %d)", e->line);
        (void)tl_yaml_error(y, line, key, what);
        return NULL;
    }
    if (y->n >= TL_YAML_MAX_ENTRIES) {
        (void)tl_yaml_error(y, line, key, "too many keys for a camera_info file");
        return NULL;
    }
    e = &y->e[y->n++];
    memset(e, 0, sizeof *e);
    snprintf(e->key, sizeof e->key, "%s", key);
    e->line = line;
    e->open_indent = -1;
    return e;
}

static void tl_entry_add_item(tl_yaml_entry_t *e, tl_span_t item)
{
    if (e->n_items < TL_YAML_MAX_ITEMS) {
        e->items[e->n_items] = tl_unquote(item);
    }
    e->n_items++;
    e->is_list = 1;
}

/* Scan a flow collection starting at text[pos] == '[' or '{' to its
 * matching bracket, across lines. Calls back with each top-level item.
 * *pos ends after the closing bracket, *line is updated. */
typedef struct {
    tl_span_t items[TL_YAML_MAX_ITEMS];
    uint32_t n;                 /* may exceed TL_YAML_MAX_ITEMS */
} tl_flow_t;

static int tl_scan_flow(tl_yaml_t *y, const char *text, size_t len, size_t *pos, int *line,
                        const char *key, tl_flow_t *fl)
{
    const int start_line = *line;
    size_t i = *pos + 1;
    size_t item_start = i;
    int depth = 1;
    char q = 0;
    fl->n = 0;
    while (i < len) {
        char c = text[i];
        if (q != 0) {
            if (c == q) {
                q = 0;
            } else if (c == '\n') {
                return tl_yaml_error(y, *line, key, "quoted text runs past the end of the line");
            }
            i++;
            continue;
        }
        if (c == '\n') {
            (*line)++;
        } else if (c == '"' || c == '\'') {
            q = c;
        } else if (c == '#' && (tl_is_blank(text[i - 1]) || text[i - 1] == '\n')) {
            /* A comment inside a flow collection: it must not become part
             * of an item, so blank it out of the span by ending the item
             * here only if it is empty so far. Simplest honest rule: not
             * supported. */
            return tl_yaml_error(y, *line, key, "comments inside [..] or {..} are not supported");
        } else if (c == '[' || c == '{') {
            depth++;
        } else if (c == ']' || c == '}') {
            depth--;
            if (depth == 0) {
                tl_span_t it = tl_trim(text + item_start, i - item_start);
                /* Newlines inside an item are blanks too. */
                while (it.len > 0 && (it.p[0] == '\n' || tl_is_blank(it.p[0]))) {
                    it.p++;
                    it.len--;
                }
                while (it.len > 0 && (it.p[it.len - 1] == '\n' || tl_is_blank(it.p[it.len - 1]))) {
                    it.len--;
                }
                if (it.len > 0 || fl->n > 0) {
                    if (it.len == 0) {
                        return tl_yaml_error(y, *line, key,
                                             "empty item before the closing bracket");
                    }
                    if (fl->n < TL_YAML_MAX_ITEMS) {
                        fl->items[fl->n] = it;
                    }
                    fl->n++;
                }
                *pos = i + 1;
                return TL_OK;
            }
        } else if (c == ',' && depth == 1) {
            tl_span_t it = tl_trim(text + item_start, i - item_start);
            while (it.len > 0 && (it.p[0] == '\n' || tl_is_blank(it.p[0]))) {
                it.p++;
                it.len--;
            }
            while (it.len > 0 && (it.p[it.len - 1] == '\n' || tl_is_blank(it.p[it.len - 1]))) {
                it.len--;
            }
            if (it.len == 0) {
                return tl_yaml_error(y, *line, key, "empty item in a list");
            }
            if (fl->n < TL_YAML_MAX_ITEMS) {
                fl->items[fl->n] = it;
            }
            fl->n++;
            item_start = i + 1;
        }
        i++;
    }
    {
        char what[96];
        snprintf(what, sizeof what, "'%c' opened on line %d is never closed", text[*pos],
                 start_line);
        return tl_yaml_error(y, start_line, key, what);
    }
}

/* The key of "key: value" in s (which must hold ": " or end in ':'), and
 * the value after it. Returns 0 if s is not a mapping entry. */
static int tl_split_key(tl_span_t s, tl_span_t *key, tl_span_t *val)
{
    size_t i = 0;
    char q = 0;
    if (s.len > 0 && (s.p[0] == '"' || s.p[0] == '\'')) {
        q = s.p[0];
        for (i = 1; i < s.len && s.p[i] != q; i++) {
        }
        if (i >= s.len) {
            return 0;
        }
        i++;
    }
    for (; i < s.len; i++) {
        if (s.p[i] == ':' && (i + 1 == s.len || tl_is_blank(s.p[i + 1]))) {
            *key = tl_unquote(tl_trim(s.p, i));
            *val = tl_skip_tag(tl_trim(s.p + i + 1, s.len - i - 1));
            return key->len > 0;
        }
    }
    return 0;
}

static int tl_make_path(char *out, size_t cap, char stack[][TL_YAML_KEY_LEN], int depth,
                        tl_span_t key)
{
    size_t n = 0;
    int d;
    out[0] = '\0';
    for (d = 0; d < depth; d++) {
        size_t l = strlen(stack[d]);
        if (n + l + 1 >= cap) {
            return -1;
        }
        memcpy(out + n, stack[d], l);
        n += l;
        out[n++] = '.';
    }
    if (n + key.len + 1 > cap) {
        return -1;
    }
    memcpy(out + n, key.p, key.len);
    n += key.len;
    out[n] = '\0';
    return 0;
}

/* Store one "key: value" under path (value may open a flow collection
 * that continues on later lines: pos and line advance past it). */
static int tl_yaml_value(tl_yaml_t *y, const char *text, size_t len, const char *path,
                         tl_span_t val, size_t *pos, int *line, int indent, int flow_ok)
{
    tl_yaml_entry_t *e = tl_yaml_new(y, path, *line);
    int rc;
    if (e == NULL) {
        return TL_ERR_INPUT;
    }
    if (val.len == 0) {
        e->open_indent = indent;
        return TL_OK;
    }
    if (val.p[0] == '&' || val.p[0] == '*' || val.p[0] == '|' || val.p[0] == '>') {
        return tl_yaml_error(y, *line, path,
                             "anchors, aliases and block scalars are not supported");
    }
    if (val.p[0] == '[') {
        tl_flow_t fl;
        uint32_t i;
        size_t at = (size_t)(val.p - text);
        rc = tl_scan_flow(y, text, len, &at, line, path, &fl);
        if (rc != TL_OK) {
            return rc;
        }
        e->is_list = 1;
        for (i = 0; i < fl.n && i < TL_YAML_MAX_ITEMS; i++) {
            e->items[i] = tl_unquote(fl.items[i]);
        }
        e->n_items = fl.n;
        *pos = at;
        return TL_OK;
    }
    if (val.p[0] == '{') {
        tl_flow_t fl;
        uint32_t i;
        size_t at = (size_t)(val.p - text);
        int l0 = *line;
        if (!flow_ok) {
            return tl_yaml_error(y, *line, path, "nested {..} mappings are not supported");
        }
        rc = tl_scan_flow(y, text, len, &at, line, path, &fl);
        if (rc != TL_OK) {
            return rc;
        }
        if (fl.n > TL_YAML_MAX_ITEMS) {
            return tl_yaml_error(y, l0, path, "too many entries in a {..} mapping");
        }
        e->open_indent = -1;
        for (i = 0; i < fl.n; i++) {
            tl_span_t k, v;
            char sub[TL_YAML_KEY_LEN];
            size_t dummy = 0;
            int l = l0;
            if (!tl_split_key(fl.items[i], &k, &v)) {
                return tl_yaml_error(y, l0, path, "expected 'key: value' inside {..}");
            }
            if (snprintf(sub, sizeof sub, "%s.%.*s", path, (int)k.len, k.p) >= (int)sizeof sub) {
                return tl_yaml_error(y, l0, path, "key too long");
            }
            rc = tl_yaml_value(y, text, len, sub, v, &dummy, &l, indent, 0);
            if (rc != TL_OK) {
                return rc;
            }
        }
        *pos = at;
        return TL_OK;
    }
    if (val.p[0] == '"' || val.p[0] == '\'') {
        if (val.len < 2 || val.p[val.len - 1] != val.p[0]) {
            return tl_yaml_error(y, *line, path, "unterminated quoted value");
        }
    }
    e->val = tl_unquote(val);
    return TL_OK;
}

static int tl_yaml_parse(tl_yaml_t *y, const char *text, size_t len)
{
    char stack[TL_YAML_MAX_DEPTH][TL_YAML_KEY_LEN];
    int stack_indent[TL_YAML_MAX_DEPTH];
    int depth = 0;
    int line = 1;
    size_t pos = 0;
    tl_yaml_entry_t *last_open = NULL;

    while (pos < len) {
        size_t eol = pos, clen;
        int indent = 0;
        tl_span_t s, key, val;
        char path[TL_YAML_KEY_LEN];
        int rc;

        while (eol < len && text[eol] != '\n') {
            eol++;
        }
        while (pos + (size_t)indent < eol && text[pos + (size_t)indent] == ' ') {
            indent++;
        }
        clen = tl_content_len(text + pos, eol - pos);
        s = tl_trim(text + pos, clen);
        if (s.len == 0 || s.p[0] == '%' || (s.len >= 3 && (memcmp(s.p, "---", 3) == 0 ||
                                                           memcmp(s.p, "...", 3) == 0))) {
            goto next_line;
        }
        if (text[pos + (size_t)indent] == '\t') {
            return tl_yaml_error(y, line, NULL, "tab in indentation (YAML allows spaces only)");
        }
        if (s.p[0] == '-' && (s.len == 1 || tl_is_blank(s.p[1]))) {
            tl_span_t item = tl_trim(s.p + 1, s.len - 1);
            if (last_open == NULL || indent < last_open->open_indent) {
                return tl_yaml_error(y, line, NULL, "list item '-' without a key above it");
            }
            if (item.len == 0 || item.p[0] == '[' || item.p[0] == '{' || item.p[0] == '-') {
                return tl_yaml_error(y, line, last_open->key,
                                     "nested or empty list items are not supported");
            }
            {
                tl_span_t k2, v2;
                if (tl_split_key(item, &k2, &v2)) {
                    return tl_yaml_error(y, line, last_open->key,
                                         "lists of mappings are not supported");
                }
            }
            tl_entry_add_item(last_open, item);
            goto next_line;
        }
        if (!tl_split_key(s, &key, &val)) {
            return tl_yaml_error(y, line, NULL, "expected 'key: value'");
        }
        while (depth > 0 && stack_indent[depth - 1] >= indent) {
            depth--;
        }
        if (tl_make_path(path, sizeof path, stack, depth, key) != 0) {
            return tl_yaml_error(y, line, NULL, "key path too long");
        }
        {
            size_t after = eol;
            int l = line;
            rc = tl_yaml_value(y, text, len, path, val, &after, &l, indent, 1);
            if (rc != TL_OK) {
                return rc;
            }
            if (after != eol) {
                /* A flow collection ended at `after`: the rest of that line
                 * may only be blanks or a comment. */
                size_t e2 = after;
                tl_span_t rest;
                while (e2 < len && text[e2] != '\n') {
                    e2++;
                }
                rest = tl_trim(text + after, tl_content_len(text + after, e2 - after));
                if (rest.len != 0) {
                    return tl_yaml_error(y, l, path, "unexpected text after the closing bracket");
                }
                eol = e2;
                line = l;
            }
        }
        last_open = NULL;
        if (val.len == 0) {
            if (depth >= TL_YAML_MAX_DEPTH) {
                return tl_yaml_error(y, line, path, "nested too deeply");
            }
            snprintf(stack[depth], sizeof stack[depth], "%.*s", (int)key.len, key.p);
            stack_indent[depth] = indent;
            depth++;
            last_open = &y->e[y->n - 1];
        }
    next_line:
        pos = eol + 1;
        line++;
    }
    return TL_OK;
}

/* The first of several alternative keys that is present. */
static tl_yaml_entry_t *tl_yaml_any(tl_yaml_t *y, const char *const *keys)
{
    for (; *keys != NULL; keys++) {
        tl_yaml_entry_t *e = tl_yaml_find(y, *keys);
        if (e != NULL && (e->is_list || e->val.len > 0)) {
            return e;
        }
    }
    return NULL;
}

static int tl_yaml_uint(tl_yaml_t *y, tl_yaml_entry_t *e, uint32_t *out)
{
    uint64_t v = 0;
    size_t i;
    if (e->is_list || e->val.len == 0 || e->val.len > 9) {
        return tl_yaml_error(y, e->line, e->key, "expected a whole number of pixels");
    }
    for (i = 0; i < e->val.len; i++) {
        char c = e->val.p[i];
        if (c < '0' || c > '9') {
            char what[128];
            snprintf(what, sizeof what, "'%.*s' is not a whole number", (int)e->val.len,
                     e->val.p);
            return tl_yaml_error(y, e->line, e->key, what);
        }
        v = v * 10u + (uint64_t)(c - '0');
    }
    *out = (uint32_t)v;
    return TL_OK;
}

/* A list of exactly `want` numbers (want 0: any count up to max). */
static int tl_yaml_numbers(tl_yaml_t *y, tl_yaml_entry_t *e, uint32_t want, double *out,
                           uint32_t max, uint32_t *n_out)
{
    uint32_t i;
    char what[160];
    if (!e->is_list) {
        return tl_yaml_error(y, e->line, e->key, "expected a list of numbers [a, b, ...]");
    }
    if ((want != 0 && e->n_items != want) || e->n_items > max) {
        if (want != 0) {
            snprintf(what, sizeof what, "expected %u numbers, found %u", (unsigned)want,
                     (unsigned)e->n_items);
        } else {
            snprintf(what, sizeof what, "at most %u numbers expected, found %u", (unsigned)max,
                     (unsigned)e->n_items);
        }
        return tl_yaml_error(y, e->line, e->key, what);
    }
    for (i = 0; i < e->n_items; i++) {
        if (tl_parse_double(e->items[i].p, e->items[i].len, &out[i]) != TL_OK) {
            snprintf(what, sizeof what, "item %u '%.*s' is not a number", (unsigned)(i + 1),
                     (int)(e->items[i].len > 40 ? 40 : e->items[i].len), e->items[i].p);
            return tl_yaml_error(y, e->line, e->key, what);
        }
    }
    if (n_out != NULL) {
        *n_out = e->n_items;
    }
    return TL_OK;
}

static int tl_camera_info_interpret(tl_yaml_t *y, tl_camera_info_t *ci)
{
    static const char *const k_width[] = {"image_width", "width", NULL};
    static const char *const k_height[] = {"image_height", "height", NULL};
    static const char *const k_k[] = {"camera_matrix.data", "camera_matrix", "K", "k", NULL};
    static const char *const k_d[] = {"distortion_coefficients.data", "distortion_coefficients",
                                      "D", "d", NULL};
    static const char *const k_p[] = {"projection_matrix.data", "projection_matrix", "P", "p",
                                      NULL};
    static const char *const k_model[] = {"distortion_model", NULL};
    tl_yaml_entry_t *e;
    double k[9], d[TL_YAML_MAX_ITEMS], p[12];
    uint32_t nd = 0, i;
    int rc;
    char notes[768];
    size_t nl = 0;

    memset(ci, 0, sizeof *ci);
    notes[0] = '\0';
    if ((e = tl_yaml_any(y, k_width)) == NULL) {
        tl_msgf(y->msg, y->msg_len, "%s: no image_width (or width) key", y->origin);
        return TL_ERR_INPUT;
    }
    if ((rc = tl_yaml_uint(y, e, &ci->width)) != TL_OK) {
        return rc;
    }
    if ((e = tl_yaml_any(y, k_height)) == NULL) {
        tl_msgf(y->msg, y->msg_len, "%s: no image_height (or height) key", y->origin);
        return TL_ERR_INPUT;
    }
    if ((rc = tl_yaml_uint(y, e, &ci->height)) != TL_OK) {
        return rc;
    }
    if (ci->width == 0 || ci->height == 0) {
        tl_msgf(y->msg, y->msg_len, "%s:%d: image size %ux%u is empty", y->origin, e->line,
                      (unsigned)ci->width, (unsigned)ci->height);
        return TL_ERR_INPUT;
    }
    if ((e = tl_yaml_find(y, "camera_matrix.rows")) != NULL) {
        uint32_t r;
        if ((rc = tl_yaml_uint(y, e, &r)) != TL_OK) {
            return rc;
        }
        if (r != 3) {
            return tl_yaml_error(y, e->line, e->key, "the camera matrix must have 3 rows");
        }
    }
    if ((e = tl_yaml_find(y, "camera_matrix.cols")) != NULL) {
        uint32_t c;
        if ((rc = tl_yaml_uint(y, e, &c)) != TL_OK) {
            return rc;
        }
        if (c != 3) {
            return tl_yaml_error(y, e->line, e->key, "the camera matrix must have 3 columns");
        }
    }
    if ((e = tl_yaml_any(y, k_k)) == NULL) {
        tl_msgf(y->msg, y->msg_len, "%s: no camera_matrix.data (or K / k) key", y->origin);
        return TL_ERR_INPUT;
    }
    if ((rc = tl_yaml_numbers(y, e, 9, k, 9, NULL)) != TL_OK) {
        return rc;
    }
    if (!(k[0] > 0.0 && k[4] > 0.0) || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 ||
        k[8] != 1.0) {
        return tl_yaml_error(y, e->line, e->key,
                             "not a camera matrix [fx, s, cx, 0, fy, cy, 0, 0, 1] with fx, fy > 0");
    }
    ci->fx = k[0];
    ci->skew = k[1];
    ci->cx = k[2];
    ci->fy = k[4];
    ci->cy = k[5];

    if ((e = tl_yaml_any(y, k_model)) != NULL && !e->is_list) {
        snprintf(ci->distortion_model, sizeof ci->distortion_model, "%.*s", (int)e->val.len,
                 e->val.p);
    }
    if ((e = tl_yaml_any(y, k_d)) != NULL) {
        if ((rc = tl_yaml_numbers(y, e, 0, d, TL_YAML_MAX_ITEMS, &nd)) != TL_OK) {
            return rc;
        }
        ci->n_distortion = nd;
        for (i = 0; i < nd; i++) {
            if (d[i] != 0.0) {
                ci->distortion_nonzero = 1;
            }
        }
    }

    /* Notes for the caller to print (msg carries them on success). */
    if (ci->distortion_nonzero) {
        nl += (size_t)snprintf(notes + nl, sizeof notes - nl,
                               "%s: %u distortion coefficient(s)%s%s ignored: the images must "
                               "already be rectified (undistorted)",
                               y->origin, (unsigned)nd, ci->distortion_model[0] ? " of model " : "",
                               ci->distortion_model);
    }
    if (ci->skew != 0.0 && nl < sizeof notes) {
        nl += (size_t)snprintf(notes + nl, sizeof notes - nl,
                               "%s%s: camera matrix skew %g ignored (the core's pinhole has none)",
                               nl ? "; " : "", y->origin, ci->skew);
    }
    if ((e = tl_yaml_any(y, k_p)) != NULL) {
        if ((rc = tl_yaml_numbers(y, e, 12, p, 12, NULL)) != TL_OK) {
            return rc;
        }
        if ((p[0] != k[0] || p[2] != k[2] || p[5] != k[4] || p[6] != k[5]) && nl < sizeof notes) {
            (void)snprintf(notes + nl, sizeof notes - nl,
                                   "%s%s: the projection matrix differs from the camera matrix; "
                                   "using the camera matrix (K)", nl ? "; " : "", y->origin);
        }
    }
    tl_msgf(y->msg, y->msg_len, "%s", notes);
    return TL_OK;
}

int tl_camera_info_parse(const char *text, size_t len, const char *origin, tl_camera_info_t *ci,
                         char *msg, size_t msg_len)
{
    tl_yaml_t y;
    int rc;
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (text == NULL || ci == NULL) {
        tl_msgf(msg, msg_len, "camera_info: NULL argument");
        return TL_ERR_NULL;
    }
    memset(&y, 0, sizeof y);
    y.origin = origin != NULL ? origin : "camera_info";
    y.msg = msg;
    y.msg_len = msg_len;
    y.e = (tl_yaml_entry_t *)calloc(TL_YAML_MAX_ENTRIES, sizeof *y.e);
    if (y.e == NULL) {
        tl_msgf(msg, msg_len, "%s: out of memory", y.origin);
        return TL_ERR_NOMEM;
    }
    rc = tl_yaml_parse(&y, text, len);
    if (rc == TL_OK) {
        rc = tl_camera_info_interpret(&y, ci);
    }
    free(y.e);
    return rc;
}

int tl_camera_info_read(const char *path, tl_camera_info_t *ci, char *msg, size_t msg_len)
{
    static const tl_read_opts_t opt = {
        .max_bytes = TL_CAMERA_INFO_MAX_BYTES, .allow_nul = 0, .what = "camera info file"};
    char *text = NULL;
    size_t len = 0;
    int rc = tl_read_file(path, &opt, &text, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_camera_info_parse(text, len, path, ci, msg, msg_len);
    free(text);
    return rc;
}

int tl_camera_info_to_config(const tl_camera_info_t *ci, tl_config_t *cfg, char *msg,
                             size_t msg_len)
{
    const double lim = 100000.0; /* pixels: what the config's milli-pixel fields allow */
    if (ci->width > TL_MAX_IMAGE_W || ci->height > TL_MAX_IMAGE_H) {
        tl_msgf(msg, msg_len,
                      "camera image size %ux%u is larger than this build's capacity %ux%u "
                      "(TL_MAX_IMAGE_W x TL_MAX_IMAGE_H)",
                      (unsigned)ci->width, (unsigned)ci->height, (unsigned)TL_MAX_IMAGE_W,
                      (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    if (ci->width < 16 || ci->height < 16) {
        tl_msgf(msg, msg_len, "camera image size %ux%u is smaller than 16x16",
                      (unsigned)ci->width, (unsigned)ci->height);
        return TL_ERR_INPUT;
    }
    if (!(ci->fx >= 1.0 && ci->fx <= lim && ci->fy >= 1.0 && ci->fy <= lim &&
          ci->cx >= -lim && ci->cx <= lim && ci->cy >= -lim && ci->cy <= lim)) {
        tl_msgf(msg, msg_len,
                      "intrinsics fx=%g fy=%g cx=%g cy=%g are outside what the config holds "
                      "(focal lengths 1..100000 px)", ci->fx, ci->fy, ci->cx, ci->cy);
        return TL_ERR_INPUT;
    }
    cfg->image_width = (uint16_t)ci->width;
    cfg->image_height = (uint16_t)ci->height;
    cfg->fx_milli = tl_round_i32(ci->fx * 1000.0);
    cfg->fy_milli = tl_round_i32(ci->fy * 1000.0);
    /* ROS puts pixel centres at whole coordinates (pixel 0 spans -0.5..0.5);
     * the core puts them at u + 0.5 (pixel 0 spans 0..1, tl_ground.c). The
     * same ray therefore has the core's cx half a pixel larger. */
    cfg->cx_milli = tl_round_i32((ci->cx + 0.5) * 1000.0);
    cfg->cy_milli = tl_round_i32((ci->cy + 0.5) * 1000.0);
    return TL_OK;
}
