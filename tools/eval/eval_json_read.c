/*
 * Reading evaluation results back (eval_json_write.c writes them) for
 * --merge: the whole file through tl_read_file, a small JSON parser into a
 * tree with line numbers, and from the tree into a run. Only the integer
 * counts are read; percentages, intervals and kappa are recomputed from
 * them, so a merge computes exactly what one run over all the logs would
 * have.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eval.h"
#include "travlearn/port.h"

/* ------------------------------------------------------------------------ */
/* A small JSON reader: the whole file into a tree, with line numbers.       */
/* ------------------------------------------------------------------------ */

typedef enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ } jtype_t;

typedef struct jnode {
    jtype_t type;
    double num;
    char *str;                  /* J_STR value */
    char *key;                  /* member name inside an object */
    struct jnode *kid, *next;   /* first child; next sibling */
    struct jnode *all;          /* every node, for freeing */
    unsigned line;
} jnode_t;

typedef struct {
    const char *s, *end;
    unsigned line;
    jnode_t *all;
    char err[160];
} jparser_t;

#define J_MAX_DEPTH 32

static jnode_t *jnew(jparser_t *p, jtype_t t)
{
    jnode_t *n = calloc(1, sizeof *n);
    if (!n) {
        snprintf(p->err, sizeof p->err, "line %u: out of memory", p->line);
        return NULL;
    }
    n->type = t;
    n->line = p->line;
    n->all = p->all;
    p->all = n;
    return n;
}

static void jfree(jnode_t *all)
{
    while (all) {
        jnode_t *nx = all->all;
        free(all->str);
        free(all->key);
        free(all);
        all = nx;
    }
}

static void jskip(jparser_t *p)
{
    while (p->s < p->end && (*p->s == ' ' || *p->s == '\t' || *p->s == '\r' || *p->s == '\n')) {
        if (*p->s == '\n')
            p->line++;
        p->s++;
    }
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* Parse a string at p->s (on the opening quote) into a malloc'd buffer. */
static char *jstring(jparser_t *p)
{
    size_t cap = 32, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        snprintf(p->err, sizeof p->err, "line %u: out of memory", p->line);
        return NULL;
    }
    p->s++;
    for (;;) {
        unsigned long cp;
        char c;
        int from_u = 0;
        if (p->s >= p->end) {
            snprintf(p->err, sizeof p->err, "line %u: unterminated string", p->line);
            free(buf);
            return NULL;
        }
        c = *p->s++;
        if (c == '"')
            break;
        if ((unsigned char)c < 0x20) {
            snprintf(p->err, sizeof p->err, "line %u: control character in a string", p->line);
            free(buf);
            return NULL;
        }
        cp = (unsigned char)c;
        if (c == '\\') {
            if (p->s >= p->end) {
                snprintf(p->err, sizeof p->err, "line %u: unterminated string", p->line);
                free(buf);
                return NULL;
            }
            c = *p->s++;
            switch (c) {
            case '"': cp = '"'; break;
            case '\\': cp = '\\'; break;
            case '/': cp = '/'; break;
            case 'b': cp = '\b'; break;
            case 'f': cp = '\f'; break;
            case 'n': cp = '\n'; break;
            case 'r': cp = '\r'; break;
            case 't': cp = '\t'; break;
            case 'u': {
                int i;
                cp = 0;
                from_u = 1;
                for (i = 0; i < 4; i++) {
                    int h = p->s < p->end ? hexval(*p->s) : -1;
                    if (h < 0) {
                        snprintf(p->err, sizeof p->err, "line %u: bad \\u escape", p->line);
                        free(buf);
                        return NULL;
                    }
                    cp = cp * 16u + (unsigned long)h;
                    p->s++;
                }
                /* Names here are ASCII in practice; a lone or paired
                 * surrogate becomes '?', which is enough for a label. */
                if (cp >= 0xD800 && cp <= 0xDFFF)
                    cp = '?';
                break;
            }
            default:
                snprintf(p->err, sizeof p->err, "line %u: bad escape \\%c", p->line, c);
                free(buf);
                return NULL;
            }
        }
        if (n + 4 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                snprintf(p->err, sizeof p->err, "line %u: out of memory", p->line);
                return NULL;
            }
            buf = nb;
            cap *= 2;
        }
        if (cp < 0x80 || !from_u) {
            buf[n++] = (char)cp; /* raw bytes (already UTF-8) pass through */
        } else if (cp < 0x800) {
            buf[n++] = (char)(0xC0 | (cp >> 6));
            buf[n++] = (char)(0x80 | (cp & 0x3F));
        } else {
            buf[n++] = (char)(0xE0 | (cp >> 12));
            buf[n++] = (char)(0x80 | ((cp >> 6) & 0x3F));
            buf[n++] = (char)(0x80 | (cp & 0x3F));
        }
    }
    buf[n] = '\0';
    return buf;
}

static jnode_t *jvalue(jparser_t *p, int depth);

static jnode_t *jcontainer(jparser_t *p, int depth, int is_obj)
{
    jnode_t *n = jnew(p, is_obj ? J_OBJ : J_ARR), *last = NULL;
    char close = is_obj ? '}' : ']';
    if (!n)
        return NULL;
    p->s++;
    jskip(p);
    if (p->s < p->end && *p->s == close) {
        p->s++;
        return n;
    }
    for (;;) {
        char *key = NULL;
        jnode_t *v;
        jskip(p);
        if (is_obj) {
            if (p->s >= p->end || *p->s != '"') {
                snprintf(p->err, sizeof p->err, "line %u: expected a member name", p->line);
                return NULL;
            }
            key = jstring(p);
            if (!key)
                return NULL;
            jskip(p);
            if (p->s >= p->end || *p->s != ':') {
                snprintf(p->err, sizeof p->err, "line %u: expected ':' after \"%.40s\"", p->line,
                         key);
                free(key);
                return NULL;
            }
            p->s++;
        }
        v = jvalue(p, depth + 1);
        if (!v) {
            free(key);
            return NULL;
        }
        v->key = key;
        if (last)
            last->next = v;
        else
            n->kid = v;
        last = v;
        jskip(p);
        if (p->s < p->end && *p->s == ',') {
            p->s++;
            continue;
        }
        if (p->s < p->end && *p->s == close) {
            p->s++;
            return n;
        }
        snprintf(p->err, sizeof p->err, "line %u: expected ',' or '%c'", p->line, close);
        return NULL;
    }
}

static jnode_t *jvalue(jparser_t *p, int depth)
{
    jnode_t *n;
    if (depth > J_MAX_DEPTH) {
        snprintf(p->err, sizeof p->err, "line %u: nested deeper than %d", p->line, J_MAX_DEPTH);
        return NULL;
    }
    jskip(p);
    if (p->s >= p->end) {
        snprintf(p->err, sizeof p->err, "line %u: unexpected end of file", p->line);
        return NULL;
    }
    switch (*p->s) {
    case '{': return jcontainer(p, depth, 1);
    case '[': return jcontainer(p, depth, 0);
    case '"': {
        char *s = jstring(p);
        if (!s)
            return NULL;
        n = jnew(p, J_STR);
        if (!n) {
            free(s);
            return NULL;
        }
        n->str = s;
        return n;
    }
    default: break;
    }
    if ((size_t)(p->end - p->s) >= 4 && memcmp(p->s, "null", 4) == 0) {
        p->s += 4;
        return jnew(p, J_NULL);
    }
    if ((size_t)(p->end - p->s) >= 4 && memcmp(p->s, "true", 4) == 0) {
        p->s += 4;
        n = jnew(p, J_BOOL);
        if (n)
            n->num = 1;
        return n;
    }
    if ((size_t)(p->end - p->s) >= 5 && memcmp(p->s, "false", 5) == 0) {
        p->s += 5;
        return jnew(p, J_BOOL);
    }
    if (*p->s == '-' || (*p->s >= '0' && *p->s <= '9')) {
        char tmp[64];
        size_t len = 0;
        char *endp;
        while (p->s + len < p->end && len < sizeof tmp - 1 &&
               strchr("+-0123456789.eE", p->s[len]) != NULL) {
            tmp[len] = p->s[len];
            len++;
        }
        tmp[len] = '\0';
        n = jnew(p, J_NUM);
        if (!n)
            return NULL;
        n->num = strtod(tmp, &endp);
        if (endp != tmp + len || len == 0) {
            snprintf(p->err, sizeof p->err, "line %u: bad number \"%s\"", p->line, tmp);
            return NULL;
        }
        p->s += len;
        return n;
    }
    snprintf(p->err, sizeof p->err, "line %u: unexpected character '%c'", p->line, *p->s);
    return NULL;
}

/* ------------------------------------------------------------------------ */
/* From the tree into a run                                                 */
/* ------------------------------------------------------------------------ */

typedef struct {
    const char *path;
    char *msg;
    size_t msg_len;
} jctx_t;

static const jnode_t *jget(const jnode_t *obj, const char *key)
{
    const jnode_t *k;
    if (!obj || obj->type != J_OBJ)
        return NULL;
    for (k = obj->kid; k; k = k->next)
        if (k->key && strcmp(k->key, key) == 0)
            return k;
    return NULL;
}

static int jfail(jctx_t *c, const jnode_t *at, const char *what, const char *key)
{
    snprintf(c->msg, c->msg_len, "%s:%u: %s \"%s\"", c->path, at ? at->line : 0u, what, key);
    return -1;
}

/* A count: a non-negative integer that a double holds exactly. */
static int jcount(jctx_t *c, const jnode_t *v, const char *key, uint64_t *out)
{
    if (!v || v->type != J_NUM || v->num < 0.0 || v->num > 9007199254740992.0 ||
        floor(v->num) != v->num)
        return jfail(c, v, "expected a non-negative integer for", key);
    *out = (uint64_t)v->num;
    return 0;
}

static int jcount_member(jctx_t *c, const jnode_t *obj, const char *key, uint64_t *out)
{
    const jnode_t *v = jget(obj, key);
    if (!v)
        return jfail(c, obj, "missing", key);
    return jcount(c, v, key, out);
}

static int jcount32(jctx_t *c, const jnode_t *obj, const char *key, uint32_t *out)
{
    uint64_t v;
    if (jcount_member(c, obj, key, &v) != 0)
        return -1;
    if (v > UINT32_MAX)
        return jfail(c, jget(obj, key), "value too large for", key);
    *out = (uint32_t)v;
    return 0;
}

static int jmatrix(jctx_t *c, const jnode_t *obj, const char *key, uint64_t m[3][3])
{
    const jnode_t *v = jget(obj, key), *row;
    unsigned i = 0;
    if (!v)
        return jfail(c, obj, "missing", key);
    if (v->type != J_ARR)
        return jfail(c, v, "expected a 3 x 3 array for", key);
    for (row = v->kid; row; row = row->next, i++) {
        const jnode_t *e;
        unsigned j = 0;
        if (i >= 3 || row->type != J_ARR)
            return jfail(c, row, "expected a 3 x 3 array for", key);
        for (e = row->kid; e; e = e->next, j++) {
            if (j >= 3)
                return jfail(c, e, "expected a 3 x 3 array for", key);
            if (jcount(c, e, key, &m[i][j]) != 0)
                return -1;
        }
        if (j != 3)
            return jfail(c, row, "expected a 3 x 3 array for", key);
    }
    if (i != 3)
        return jfail(c, v, "expected a 3 x 3 array for", key);
    return 0;
}

static int jname(jctx_t *c, const jnode_t *obj, const char *key, char *out, size_t len)
{
    const jnode_t *v = jget(obj, key);
    if (!v)
        return jfail(c, obj, "missing", key);
    if (v->type != J_STR)
        return jfail(c, v, "expected a string for", key);
    if (strlen(v->str) >= len)
        return jfail(c, v, "string too long for", key);
    memcpy(out, v->str, strlen(v->str) + 1);
    return 0;
}

static int jcounts(jctx_t *c, const jnode_t *obj, tl_eval_counts_t *out)
{
    memset(out, 0, sizeof *out);
    if (jmatrix(c, obj, "confusion", out->m) != 0)
        return -1;
    return jcount_member(c, obj, "outside", &out->outside);
}

static int jseries(jctx_t *c, const jnode_t *series, const char *key, uint32_t frames,
                   uint32_t *out32, uint16_t *out16)
{
    const jnode_t *a = jget(series, key), *e;
    uint32_t i = 0;
    if (!a || a->type != J_ARR)
        return jfail(c, a ? a : series, "expected an array for series", key);
    for (e = a->kid; e; e = e->next, i++) {
        uint64_t v;
        if (i >= frames)
            return jfail(c, e, "more entries than frames in series", key);
        if (jcount(c, e, key, &v) != 0)
            return -1;
        if (out16) {
            if (v > UINT16_MAX)
                return jfail(c, e, "value too large in series", key);
            out16[i] = (uint16_t)v;
        } else {
            if (v > UINT32_MAX)
                return jfail(c, e, "value too large in series", key);
            out32[i] = (uint32_t)v;
        }
    }
    if (i != frames)
        return jfail(c, a, "fewer entries than frames in series", key);
    return 0;
}

static int jlog(jctx_t *c, const jnode_t *o, tl_eval_run_t *run)
{
    const jnode_t *b, *arr, *e, *series;
    tl_eval_log_t *lg;
    uint32_t frames;
    unsigned i;
    if (o->type != J_OBJ)
        return jfail(c, o, "expected an object in", "logs");
    if (jcount32(c, o, "frames", &frames) != 0)
        return -1;
    lg = tl_eval_run_add_log(run, frames);
    if (!lg) {
        snprintf(c->msg, c->msg_len, "%s: out of memory", c->path);
        return -1;
    }
    if (jname(c, o, "log", lg->log_path, sizeof lg->log_path) != 0 ||
        jname(c, o, "gt", lg->gt_path, sizeof lg->gt_path) != 0 ||
        jcount32(c, o, "gt_frames", &lg->gt_frames) != 0 ||
        jcount32(c, o, "window", &lg->window) != 0 ||
        jcount_member(c, o, "gt_rows", &lg->gt_rows) != 0 ||
        jcount_member(c, o, "extra_rows", &lg->extra_rows) != 0 ||
        jcounts(c, o, &lg->counts) != 0 || jmatrix(c, o, "stereo", lg->stereo) != 0)
        return -1;
    b = jget(o, "boundary");
    if (!b || b->type != J_OBJ)
        return jfail(c, b ? b : o, "expected an object for", "boundary");
    if (jcount_member(c, b, "err_boundary", &lg->boundary.err_boundary) != 0 ||
        jcount_member(c, b, "err_interior", &lg->boundary.err_interior) != 0 ||
        jcount_member(c, b, "err_outside", &lg->boundary.err_outside) != 0 ||
        jcount_member(c, b, "all_boundary", &lg->boundary.all_boundary) != 0 ||
        jcount_member(c, b, "all_interior", &lg->boundary.all_interior) != 0 ||
        jcount_member(c, b, "all_outside", &lg->boundary.all_outside) != 0)
        return -1;
    arr = jget(b, "err_hist");
    if (!arr || arr->type != J_ARR)
        return jfail(c, arr ? arr : b, "expected an array for", "err_hist");
    for (e = arr->kid, i = 0; e; e = e->next, i++) {
        if (i >= TL_BD_BINS)
            return jfail(c, e, "too many bins in", "err_hist");
        if (jcount(c, e, "err_hist", &lg->boundary.err_hist[i]) != 0)
            return -1;
    }
    if (i != TL_BD_BINS)
        return jfail(c, arr, "too few bins in", "err_hist");

    arr = jget(o, "labeler_pairs");
    if (arr) {
        if (arr->type != J_ARR)
            return jfail(c, arr, "expected an array for", "labeler_pairs");
        for (e = arr->kid; e; e = e->next) {
            tl_eval_pair_t *pr;
            if (lg->n_pairs >= TL_EVAL_MAX_PAIRS)
                return jfail(c, e, "too many entries in", "labeler_pairs");
            pr = &lg->pairs[lg->n_pairs];
            memset(pr, 0, sizeof *pr);
            if (jname(c, e, "a", pr->a, sizeof pr->a) != 0 ||
                jname(c, e, "b", pr->b, sizeof pr->b) != 0 ||
                jmatrix(c, e, "matrix", pr->m) != 0)
                return -1;
            lg->n_pairs++;
        }
    }
    arr = jget(o, "variants");
    if (arr) {
        if (arr->type != J_ARR)
            return jfail(c, arr, "expected an array for", "variants");
        for (e = arr->kid; e; e = e->next) {
            tl_eval_variant_t *v;
            if (lg->n_variants >= TL_EVAL_MAX_VARIANTS)
                return jfail(c, e, "too many entries in", "variants");
            v = &lg->variants[lg->n_variants];
            memset(v, 0, sizeof *v);
            if (jname(c, e, "name", v->name, sizeof v->name) != 0 ||
                jcounts(c, e, &v->counts) != 0)
                return -1;
            lg->n_variants++;
        }
        if (lg->n_variants)
            run->ablation = 1;
    }
    series = jget(o, "series");
    if (series) {
        if (series->type != J_OBJ)
            return jfail(c, series, "expected an object for", "series");
        if (jseries(c, series, "models", frames, NULL, lg->series_models) != 0 ||
            jseries(c, series, "usable", frames, lg->series_usable, NULL) != 0 ||
            jseries(c, series, "correct", frames, lg->series_correct, NULL) != 0)
            return -1;
    }
    return 0;
}

int tl_eval_read_json(const char *path, tl_eval_run_t *run, char *msg, size_t msg_len)
{
    /* JSON never holds a raw NUL byte: refusing them says "binary file"
     * rather than "unexpected character" somewhere in it. */
    static const tl_read_opts_t opt = {
        .max_bytes = TL_EVAL_JSON_MAX_BYTES, .allow_nul = 0, .what = "eval results file"};
    char *text = NULL;
    size_t len = 0;
    jparser_t p;
    jnode_t *root;
    const jnode_t *fmt, *logs, *e;
    jctx_t c;
    int rc = -1;
    uint32_t first = run->n_logs;

    if (tl_read_file(path, &opt, &text, &len, msg, msg_len) != TL_OK)
        return -1;

    memset(&p, 0, sizeof p);
    p.s = text;
    p.end = text + len;
    p.line = 1;
    root = jvalue(&p, 0);
    if (root) {
        jskip(&p);
        if (p.s != p.end) {
            snprintf(p.err, sizeof p.err, "line %u: text after the end of the JSON value", p.line);
            root = NULL;
        }
    }
    c.path = path;
    c.msg = msg;
    c.msg_len = msg_len;
    if (!root) {
        snprintf(msg, msg_len, "%s: not valid JSON: %s", path, p.err);
        goto out;
    }
    fmt = jget(root, "travlearn_eval");
    if (!fmt || fmt->type != J_NUM) {
        snprintf(msg, msg_len, "%s: not a travlearn eval results file (no \"travlearn_eval\")",
                 path);
        goto out;
    }
    if (fmt->num != TL_EVAL_JSON_FORMAT) {
        snprintf(msg, msg_len, "%s:%u: results format %g, this build reads %d", path, fmt->line,
                 fmt->num, TL_EVAL_JSON_FORMAT);
        goto out;
    }
    logs = jget(root, "logs");
    if (!logs || logs->type != J_ARR) {
        jfail(&c, logs ? logs : root, "expected an array for", "logs");
        goto out;
    }
    for (e = logs->kid; e; e = e->next)
        if (jlog(&c, e, run) != 0)
            goto out;
    run->merged = 1;
    rc = 0;
out:
    if (rc != 0) {
        /* leave the run as it was before this file */
        while (run->n_logs > first) {
            tl_eval_log_t *lg = &run->logs[--run->n_logs];
            free(lg->series_models);
            free(lg->series_usable);
            free(lg->series_correct);
        }
    }
    jfree(p.all);
    free(text);
    return rc;
}
