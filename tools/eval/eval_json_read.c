/*
 * Reading evaluation results back (eval_json_write.c writes them) for
 * --merge: the whole file through tl_read_file, a small JSON parser into a
 * tree with line numbers, and from the tree into a run. Only the integer
 * counts are read; percentages, intervals and kappa are recomputed from
 * them, so a merge computes exactly what one run over all the logs would
 * have.
 *
 * Memory is bounded by the input, whatever it holds: an array of numbers
 * (the per-frame series, the bulk of a results file) is stored packed, 8
 * bytes a number, not as a node each; everything the tree allocates is
 * charged against a budget of TL_EVAL_JSON_TREE_FACTOR x the text plus
 * 1 MiB (at most TL_EVAL_JSON_MAX_TREE_BYTES), and a file that needs more
 * is refused saying so; sizes in the file ("frames") are checked against
 * what the file holds before anything is allocated for them.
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
    double *nums;               /* J_ARR of numbers only: the values, packed */
    size_t n_nums;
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
    size_t used, budget;        /* bytes the tree holds, and may hold */
    char err[160];
} jparser_t;

#define J_MAX_DEPTH 32
/* What malloc keeps per block besides the bytes asked for, roughly: charged
 * too, so that the budget bounds what the process really uses. */
#define J_MALLOC_OVERHEAD 16u

/* Charge bytes about to be allocated against the budget: 0, or -1 with
 * p->err saying the file needs more memory than its size allows. */
static int jcharge(jparser_t *p, size_t bytes)
{
    if (bytes > p->budget - p->used) {
        snprintf(p->err, sizeof p->err,
                 "line %u: needs more than %lu bytes of memory to read (%u x its size + 1 MiB, "
                 "at most %lu), not a results file",
                 p->line, (unsigned long)p->budget, (unsigned)TL_EVAL_JSON_TREE_FACTOR,
                 (unsigned long)TL_EVAL_JSON_MAX_TREE_BYTES);
        return -1;
    }
    p->used += bytes;
    return 0;
}

static jnode_t *jnew(jparser_t *p, jtype_t t)
{
    jnode_t *n;
    if (jcharge(p, sizeof *n + J_MALLOC_OVERHEAD) != 0)
        return NULL;
    n = calloc(1, sizeof *n);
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
        free(all->nums);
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
    char *buf;
    if (jcharge(p, cap + J_MALLOC_OVERHEAD) != 0)
        return NULL;
    buf = malloc(cap);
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
            char *nb;
            if (jcharge(p, cap) != 0) {
                free(buf);
                return NULL;
            }
            nb = realloc(buf, cap * 2);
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

static int jis_number(const jparser_t *p)
{
    return p->s < p->end && (*p->s == '-' || (*p->s >= '0' && *p->s <= '9'));
}

/* A number at p->s (jis_number): 0, or -1 with p->err set. */
static int jnumber(jparser_t *p, double *out)
{
    char tmp[64];
    size_t len = 0;
    char *endp;
    while (p->s + len < p->end && len < sizeof tmp - 1 &&
           strchr("+-0123456789.eE", p->s[len]) != NULL) {
        tmp[len] = p->s[len];
        len++;
    }
    tmp[len] = '\0';
    *out = strtod(tmp, &endp);
    if (endp != tmp + len || len == 0) {
        snprintf(p->err, sizeof p->err, "line %u: bad number \"%s\"", p->line, tmp);
        return -1;
    }
    p->s += len;
    return 0;
}

/* Append the number at p->s to an array of numbers (n->nums, packed). */
static int jpush_number(jparser_t *p, jnode_t *n, size_t *cap)
{
    double v;
    if (jnumber(p, &v) != 0)
        return -1;
    if (n->n_nums == *cap) {
        size_t ncap = *cap * 2;
        if (*cap == 0) {
            /* First number: size the array exactly, from the commas up to
             * the closing bracket (numbers hold neither; a nested value
             * ends the count, the array is then refused as mixed). */
            const char *q = p->s;
            ncap = 1;
            while (q < p->end && *q != ']' && *q != '[' && *q != '{' && *q != '"') {
                ncap += *q == ',';
                q++;
            }
        }
        double *nn;
        if (jcharge(p, (ncap - *cap) * sizeof *nn + (*cap ? 0u : J_MALLOC_OVERHEAD)) != 0)
            return -1;
        nn = realloc(n->nums, ncap * sizeof *nn);
        if (!nn) {
            snprintf(p->err, sizeof p->err, "line %u: out of memory", p->line);
            return -1;
        }
        n->nums = nn;
        *cap = ncap;
    }
    n->nums[n->n_nums++] = v;
    return 0;
}

static jnode_t *jcontainer(jparser_t *p, int depth, int is_obj)
{
    jnode_t *n = jnew(p, is_obj ? J_OBJ : J_ARR), *last = NULL;
    char close = is_obj ? '}' : ']';
    size_t nums_cap = 0;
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
        if (!is_obj && (jis_number(p) ? n->kid != NULL : n->n_nums > 0)) {
            snprintf(p->err, sizeof p->err, "line %u: an array mixes numbers and other values",
                     p->line);
            return NULL;
        }
        if (!is_obj && jis_number(p)) {
            /* Numbers in an array are stored packed, not as nodes. */
            if (jpush_number(p, n, &nums_cap) != 0)
                return NULL;
        } else {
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
        }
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
    if (jis_number(p)) {
        n = jnew(p, J_NUM);
        if (!n || jnumber(p, &n->num) != 0)
            return NULL;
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

/* A count: a non-negative integer that a double holds exactly. at names
 * the line (the array, for an element of a packed one). */
static int jcount_num(jctx_t *c, const jnode_t *at, double num, const char *key, uint64_t *out)
{
    if (num < 0.0 || num > 9007199254740992.0 || floor(num) != num)
        return jfail(c, at, "expected a non-negative integer for", key);
    *out = (uint64_t)num;
    return 0;
}

static int jcount(jctx_t *c, const jnode_t *v, const char *key, uint64_t *out)
{
    if (!v || v->type != J_NUM)
        return jfail(c, v, "expected a non-negative integer for", key);
    return jcount_num(c, v, v->num, key, out);
}

/* An array of n counts (packed numbers; an empty array has none). */
static int jcount_array(jctx_t *c, const jnode_t *a, const char *key, uint64_t *out, size_t n)
{
    size_t i;
    if (!a || a->type != J_ARR || a->kid != NULL || a->n_nums != n)
        return -1;
    for (i = 0; i < n; i++)
        if (jcount_num(c, a, a->nums[i], key, &out[i]) != 0)
            return -2;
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
    uint64_t v = 0;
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
    if (v->type != J_ARR || v->n_nums > 0)
        return jfail(c, v, "expected a 3 x 3 array for", key);
    for (row = v->kid; row; row = row->next, i++) {
        int rc;
        if (i >= 3)
            return jfail(c, row, "expected a 3 x 3 array for", key);
        rc = jcount_array(c, row, key, m[i], 3);
        if (rc == -2)
            return -1;
        if (rc != 0)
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

/* A series array of `frames` numbers: checked (jseries_check) before the
 * log's arrays are allocated, then copied. */
static int jseries_check(jctx_t *c, const jnode_t *series, const char *key, uint32_t frames)
{
    const jnode_t *a = jget(series, key);
    if (!a || a->type != J_ARR || a->kid != NULL)
        return jfail(c, a ? a : series, "expected an array of numbers for series", key);
    if (a->n_nums > frames)
        return jfail(c, a, "more entries than frames in series", key);
    if (a->n_nums < frames)
        return jfail(c, a, "fewer entries than frames in series", key);
    return 0;
}

static int jseries(jctx_t *c, const jnode_t *series, const char *key, uint32_t frames,
                   uint32_t *out32, uint16_t *out16)
{
    const jnode_t *a = jget(series, key);
    uint32_t i;
    for (i = 0; i < frames; i++) {
        uint64_t v;
        if (jcount_num(c, a, a->nums[i], key, &v) != 0)
            return -1;
        if (out16) {
            if (v > UINT16_MAX)
                return jfail(c, a, "value too large in series", key);
            out16[i] = (uint16_t)v;
        } else if (out32) {
            if (v > UINT32_MAX)
                return jfail(c, a, "value too large in series", key);
            out32[i] = (uint32_t)v;
        }
    }
    return 0;
}

static int jlog(jctx_t *c, const jnode_t *o, tl_eval_run_t *run)
{
    const jnode_t *b, *arr, *e, *series;
    tl_eval_log_t *lg;
    uint32_t frames;
    if (o->type != J_OBJ)
        return jfail(c, o, "expected an object in", "logs");
    if (jcount32(c, o, "frames", &frames) != 0)
        return -1;
    /* No series yet: they are sized once checked against the file (below). */
    lg = tl_eval_run_add_log(run, 0);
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
    if (!arr || arr->type != J_ARR || arr->kid != NULL)
        return jfail(c, arr ? arr : b, "expected an array of numbers for", "err_hist");
    if (arr->n_nums > TL_BD_BINS)
        return jfail(c, arr, "too many bins in", "err_hist");
    if (arr->n_nums < TL_BD_BINS)
        return jfail(c, arr, "too few bins in", "err_hist");
    if (jcount_array(c, arr, "err_hist", lg->boundary.err_hist, TL_BD_BINS) != 0)
        return -1;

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
    /* The series hold one entry per frame: check them before allocating
     * anything of `frames` entries, so the count cannot be larger than the
     * file. */
    series = jget(o, "series");
    if (!series || series->type != J_OBJ)
        return jfail(c, series ? series : o, "expected an object for", "series");
    if (jseries_check(c, series, "models", frames) != 0 ||
        jseries_check(c, series, "usable", frames) != 0 ||
        jseries_check(c, series, "correct", frames) != 0)
        return -1;
    if (tl_eval_log_resize_series(lg, frames) != 0) {
        snprintf(c->msg, c->msg_len, "%s: out of memory", c->path);
        return -1;
    }
    if (jseries(c, series, "models", frames, NULL, lg->series_models) != 0 ||
        jseries(c, series, "usable", frames, lg->series_usable, NULL) != 0 ||
        jseries(c, series, "correct", frames, lg->series_correct, NULL) != 0)
        return -1;
    return 0;
}

int tl_eval_parse_json(const char *text, size_t len, const char *origin, tl_eval_run_t *run,
                       char *msg, size_t msg_len)
{
    const char *path = origin ? origin : "eval results";
    jparser_t p;
    jnode_t *root;
    const jnode_t *fmt, *logs, *e;
    jctx_t c;
    int rc = -1;
    uint32_t first = run->n_logs;

    memset(&p, 0, sizeof p);
    p.s = text;
    p.end = text + len;
    p.line = 1;
    p.budget = TL_EVAL_JSON_MAX_TREE_BYTES;
    if (len < (p.budget - (1u << 20)) / TL_EVAL_JSON_TREE_FACTOR)
        p.budget = len * TL_EVAL_JSON_TREE_FACTOR + (1u << 20);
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
    if (!logs || logs->type != J_ARR || logs->n_nums > 0) {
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
        while (run->n_logs > first)
            tl_eval_log_free(&run->logs[--run->n_logs]);
    }
    jfree(p.all);
    return rc;
}

int tl_eval_read_json(const char *path, tl_eval_run_t *run, char *msg, size_t msg_len)
{
    /* JSON never holds a raw NUL byte: refusing them says "binary file"
     * rather than "unexpected character" somewhere in it. */
    static const tl_read_opts_t opt = {
        .max_bytes = TL_EVAL_JSON_MAX_BYTES, .allow_nul = 0, .what = "eval results file"};
    char *text = NULL;
    size_t len = 0;
    int rc;
    if (tl_read_file(path, &opt, &text, &len, msg, msg_len) != TL_OK)
        return -1;
    rc = tl_eval_parse_json(text, len, path, run, msg, msg_len);
    free(text);
    return rc;
}
