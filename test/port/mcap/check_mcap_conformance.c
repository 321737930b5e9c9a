/*
 * The official MCAP conformance suite (streamed reader): for every
 * ../shared/mcap/conformance/<group>/<name>.mcap our reader's records, as
 * JSON, must equal the expected <name>.json, compared as parsed JSON (the
 * "records" list; "meta" describes how the generator made the file).
 * Every file is read both from memory and from the file, in STOP mode, and
 * must end with TL_MCAP_END: the suite holds only valid files.
 *
 * The suite comes from $TL_SHARED_DIR/mcap/conformance, else from
 * ../shared next to the repository; without it the test is skipped.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "travlearn/mcap.h"

/* ------------------------------------------------------------------------ */
/* A small JSON parser: enough for the suite (strings, arrays, objects,     */
/* and for completeness numbers, true/false/null).                          */
/* ------------------------------------------------------------------------ */
typedef enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ } jtype_t;

typedef struct jval {
    jtype_t t;
    char *s;                     /* J_STR: value; J_NUM: literal text */
    size_t slen;
    int b;
    struct jval **items;         /* J_ARR elements, J_OBJ values */
    char **keys;                 /* J_OBJ keys (NUL-terminated) */
    size_t n, cap;
} jval_t;

typedef struct {
    const char *p, *end;
    const char *err;
} jparse_t;

static void jfree(jval_t *v)
{
    size_t i;
    if (v == NULL)
        return;
    for (i = 0; i < v->n; i++) {
        jfree(v->items[i]);
        if (v->keys)
            free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->s);
    free(v);
}

static void jws(jparse_t *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\n' || *j->p == '\r' || *j->p == '\t'))
        j->p++;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* Parses a string at j->p (after the quote check); UTF-8 output. */
static char *jstring(jparse_t *j, size_t *len)
{
    size_t cap = 16, n = 0;
    char *out = malloc(cap);
    if (out == NULL)
        return NULL;
    j->p++;                      /* opening quote */
    while (j->p < j->end && *j->p != '"') {
        unsigned long cp;
        char c = *j->p++;
        if (n + 8 > cap) {
            char *no = realloc(out, cap *= 2);
            if (no == NULL) {
                free(out);
                return NULL;
            }
            out = no;
        }
        if (c != '\\') {
            out[n++] = c;
            continue;
        }
        if (j->p >= j->end)
            break;
        c = *j->p++;
        switch (c) {
        case 'n': out[n++] = '\n'; break;
        case 't': out[n++] = '\t'; break;
        case 'r': out[n++] = '\r'; break;
        case 'b': out[n++] = '\b'; break;
        case 'f': out[n++] = '\f'; break;
        case 'u': {
            int k;
            cp = 0;
            for (k = 0; k < 4; k++) {
                int h = j->p < j->end ? hexval(*j->p++) : -1;
                if (h < 0) {
                    j->err = "bad \\u escape";
                    free(out);
                    return NULL;
                }
                cp = cp * 16u + (unsigned long)h;
            }
            if (cp < 0x80) {
                out[n++] = (char)cp;
            } else if (cp < 0x800) {
                out[n++] = (char)(0xC0 | (cp >> 6));
                out[n++] = (char)(0x80 | (cp & 0x3F));
            } else {
                out[n++] = (char)(0xE0 | (cp >> 12));
                out[n++] = (char)(0x80 | ((cp >> 6) & 0x3F));
                out[n++] = (char)(0x80 | (cp & 0x3F));
            }
            break;
        }
        default: out[n++] = c; break;   /* \" \\ \/ */
        }
    }
    if (j->p >= j->end) {
        j->err = "unterminated string";
        free(out);
        return NULL;
    }
    j->p++;
    out[n] = '\0';
    *len = n;
    return out;
}

static int jpush(jval_t *v, jval_t *item, char *key)
{
    if (v->n == v->cap) {
        size_t cap = v->cap ? v->cap * 2 : 4;
        jval_t **ni = realloc(v->items, cap * sizeof *ni);
        if (ni == NULL)
            return 0;
        v->items = ni;
        if (v->t == J_OBJ) {
            char **nk = realloc(v->keys, cap * sizeof *nk);
            if (nk == NULL)
                return 0;
            v->keys = nk;
        }
        v->cap = cap;
    }
    v->items[v->n] = item;
    if (v->t == J_OBJ)
        v->keys[v->n] = key;
    v->n++;
    return 1;
}

static jval_t *jvalue(jparse_t *j, int depth)
{
    jval_t *v;
    jws(j);
    if (j->p >= j->end || depth > 64) {
        j->err = "unexpected end or too deep";
        return NULL;
    }
    v = calloc(1, sizeof *v);
    if (v == NULL)
        return NULL;
    if (*j->p == '"') {
        v->t = J_STR;
        v->s = jstring(j, &v->slen);
        if (v->s == NULL) {
            free(v);
            return NULL;
        }
    } else if (*j->p == '[' || *j->p == '{') {
        char close = *j->p == '[' ? ']' : '}';
        v->t = *j->p == '[' ? J_ARR : J_OBJ;
        j->p++;
        jws(j);
        if (j->p < j->end && *j->p == close) {
            j->p++;
            return v;
        }
        for (;;) {
            char *key = NULL;
            jval_t *item;
            size_t klen;
            jws(j);
            if (v->t == J_OBJ) {
                if (j->p >= j->end || *j->p != '"') {
                    j->err = "expected a key";
                    jfree(v);
                    return NULL;
                }
                key = jstring(j, &klen);
                jws(j);
                if (key == NULL || j->p >= j->end || *j->p != ':') {
                    j->err = "expected ':'";
                    free(key);
                    jfree(v);
                    return NULL;
                }
                j->p++;
            }
            item = jvalue(j, depth + 1);
            if (item == NULL || !jpush(v, item, key)) {
                jfree(item);
                free(key);
                jfree(v);
                return NULL;
            }
            jws(j);
            if (j->p < j->end && *j->p == ',') {
                j->p++;
                continue;
            }
            if (j->p < j->end && *j->p == close) {
                j->p++;
                return v;
            }
            j->err = "expected ',' or a closing bracket";
            jfree(v);
            return NULL;
        }
    } else if (strncmp(j->p, "true", 4) == 0 || strncmp(j->p, "false", 5) == 0) {
        v->t = J_BOOL;
        v->b = *j->p == 't';
        j->p += v->b ? 4 : 5;
    } else if (strncmp(j->p, "null", 4) == 0) {
        v->t = J_NULL;
        j->p += 4;
    } else {
        const char *s = j->p;
        while (j->p < j->end && strchr("+-0123456789.eE", *j->p) != NULL)
            j->p++;
        if (j->p == s) {
            j->err = "unexpected character";
            free(v);
            return NULL;
        }
        v->t = J_NUM;
        v->slen = (size_t)(j->p - s);
        v->s = malloc(v->slen + 1);
        if (v->s == NULL) {
            free(v);
            return NULL;
        }
        memcpy(v->s, s, v->slen);
        v->s[v->slen] = '\0';
    }
    return v;
}

static jval_t *jparse(const char *text, size_t len, const char **err)
{
    jparse_t j;
    jval_t *v;
    j.p = text;
    j.end = text + len;
    j.err = NULL;
    v = jvalue(&j, 0);
    if (v != NULL) {
        jws(&j);
        if (j.p != j.end) {
            j.err = "trailing characters";
            jfree(v);
            v = NULL;
        }
    }
    *err = j.err ? j.err : (v ? NULL : "out of memory");
    return v;
}

static const jval_t *jget(const jval_t *obj, const char *key)
{
    size_t i;
    if (obj == NULL || obj->t != J_OBJ)
        return NULL;
    for (i = 0; i < obj->n; i++)
        if (strcmp(obj->keys[i], key) == 0)
            return obj->items[i];
    return NULL;
}

/* Deep equality; objects compare as unordered key sets. */
static int jequal(const jval_t *a, const jval_t *b)
{
    size_t i;
    if (a == NULL || b == NULL)
        return a == b;
    if (a->t != b->t)
        return 0;
    switch (a->t) {
    case J_NULL: return 1;
    case J_BOOL: return a->b == b->b;
    case J_NUM:
    case J_STR: return a->slen == b->slen && memcmp(a->s, b->s, a->slen) == 0;
    case J_ARR:
        if (a->n != b->n)
            return 0;
        for (i = 0; i < a->n; i++)
            if (!jequal(a->items[i], b->items[i]))
                return 0;
        return 1;
    case J_OBJ:
        if (a->n != b->n)
            return 0;
        for (i = 0; i < a->n; i++)
            if (!jequal(a->items[i], jget(b, a->keys[i])))
                return 0;
        return 1;
    }
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Files                                                                    */
/* ------------------------------------------------------------------------ */
static char g_suite[1024];

static int is_dir(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static int find_suite(void)
{
    const char *env = getenv("TL_SHARED_DIR");
    char here[900];
    char *slash;
    if (env != NULL && env[0] != '\0') {
        snprintf(g_suite, sizeof g_suite, "%.900s/mcap/conformance", env);
        if (is_dir(g_suite))
            return 1;
    }
    /* __FILE__ is <repo>/test/check_mcap_conformance.c in a CMake build. */
    snprintf(here, sizeof here, "%.880s", __FILE__);
    slash = strrchr(here, '/');
    if (slash != NULL) {
        *slash = '\0';
        snprintf(g_suite, sizeof g_suite, "%.900s/../../shared/mcap/conformance", here);
        if (is_dir(g_suite))
            return 1;
    }
    snprintf(g_suite, sizeof g_suite, "../shared/mcap/conformance");
    return is_dir(g_suite);
}

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (f == NULL)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc((size_t)n + 1);
        if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
            free(buf);
            buf = NULL;
        }
        if (buf != NULL) {
            buf[n] = '\0';
            *len = (size_t)n;
        }
    }
    fclose(f);
    return buf;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every <group>/<name>.mcap path under the suite, sorted. */
static char **list_mcaps(size_t *n_out)
{
    DIR *top = opendir(g_suite);
    struct dirent *g;
    char **list = NULL;
    size_t n = 0, cap = 0;
    if (top == NULL)
        return NULL;
    while ((g = readdir(top)) != NULL) {
        char gdir[2048];
        DIR *d;
        struct dirent *e;
        if (g->d_name[0] == '.')
            continue;
        snprintf(gdir, sizeof gdir, "%s/%s", g_suite, g->d_name);
        d = opendir(gdir);
        if (d == NULL)
            continue;
        while ((e = readdir(d)) != NULL) {
            size_t l = strlen(e->d_name);
            char path[4096];
            if (l < 6 || strcmp(e->d_name + l - 5, ".mcap") != 0)
                continue;
            if (n == cap) {
                char **nl = realloc(list, (cap = cap ? cap * 2 : 64) * sizeof *nl);
                ck_assert_ptr_nonnull(nl);
                list = nl;
            }
            snprintf(path, sizeof path, "%s/%s", gdir, e->d_name);
            list[n] = strdup(path);
            ck_assert_ptr_nonnull(list[n]);
            n++;
        }
        closedir(d);
    }
    closedir(top);
    if (n > 0)
        qsort(list, n, sizeof *list, cmp_str);
    *n_out = n;
    return list;
}

/* Our streamed reader's output for one file as JSON text; NULL and a
 * reason on failure. */
static char *our_json(const char *path, int from_memory, char *why, size_t whylen)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t opt;
    tl_mcap_record_t rec;
    char *text = NULL, err[256];
    size_t tlen = 0, flen = 0;
    char *file = NULL;
    FILE *out;
    int rc, n = 0;

    tl_mcap_reader_options_default(&opt);
    opt.on_damage = TL_MCAP_ON_DAMAGE_STOP;
    if (from_memory) {
        file = read_file(path, &flen);
        if (file == NULL) {
            snprintf(why, whylen, "cannot read %s", path);
            return NULL;
        }
        rc = tl_mcap_reader_open_mem(&r, file, flen, &opt, err, sizeof err);
    } else {
        rc = tl_mcap_reader_open(&r, path, &opt, err, sizeof err);
    }
    if (rc != TL_MCAP_OK) {
        snprintf(why, whylen, "open failed: %s", err);
        free(file);
        return NULL;
    }
    out = open_memstream(&text, &tlen);
    ck_assert_ptr_nonnull(out);
    fputs("{\"records\": [", out);
    while ((rc = tl_mcap_reader_next(r, &rec)) == TL_MCAP_OK) {
        if (rec.opcode == TL_MCAP_OP_CHUNK || rec.opcode == TL_MCAP_OP_MESSAGE_INDEX)
            continue;
        if (n++ > 0)
            fputs(", ", out);
        ck_assert_int_eq(tl_mcap_json_record(out, &rec), TL_MCAP_OK);
    }
    fputs("]}", out);
    fclose(out);
    if (rc != TL_MCAP_END) {
        snprintf(why, whylen, "next() returned %d (%s): %s", rc, tl_mcap_strerror(rc),
                 tl_mcap_reader_errmsg(r));
        free(text);
        text = NULL;
    } else {
        tl_mcap_summary_t sum;
        rc = tl_mcap_reader_summary(r, &sum);
        if (rc != TL_MCAP_OK || !sum.has_footer || !sum.summary_ok) {
            snprintf(why, whylen, "summary: %d (%s) %s", rc, tl_mcap_strerror(rc), sum.problem);
            free(text);
            text = NULL;
        }
    }
    tl_mcap_reader_close(r);
    free(file);
    return text;
}

/* 1 if our output for `mcap` equals the expected JSON. */
static int check_one(const char *mcap, int from_memory, char *why, size_t whylen)
{
    char jpath[4096];
    size_t elen = 0;
    char *expected, *ours;
    const char *perr = NULL;
    jval_t *e, *o;
    int ok;
    size_t l = strlen(mcap);
    snprintf(jpath, sizeof jpath, "%.*s.json", (int)(l - 5), mcap);
    expected = read_file(jpath, &elen);
    if (expected == NULL) {
        snprintf(why, whylen, "no expected file %.900s", jpath);
        return 0;
    }
    ours = our_json(mcap, from_memory, why, whylen);
    if (ours == NULL) {
        free(expected);
        return 0;
    }
    e = jparse(expected, elen, &perr);
    if (e == NULL) {
        snprintf(why, whylen, "expected JSON does not parse: %s", perr);
        free(expected);
        free(ours);
        return 0;
    }
    o = jparse(ours, strlen(ours), &perr);
    if (o == NULL) {
        snprintf(why, whylen, "our JSON does not parse: %s", perr);
        jfree(e);
        free(expected);
        free(ours);
        return 0;
    }
    ok = jget(e, "records") != NULL && jequal(jget(e, "records"), jget(o, "records"));
    if (!ok)
        snprintf(why, whylen, "records differ; ours: %.600s", ours);
    jfree(e);
    jfree(o);
    free(expected);
    free(ours);
    return ok;
}

static void run_suite(int from_memory)
{
    size_t n = 0, i, failed = 0;
    char **list = list_mcaps(&n);
    ck_assert_msg(n > 0, "no .mcap files in %s", g_suite);
    for (i = 0; i < n; i++) {
        char why[1024];
        if (!check_one(list[i], from_memory, why, sizeof why)) {
            if (failed < 5)
                fprintf(stderr, "FAIL %s: %s\n", list[i], why);
            failed++;
        }
        free(list[i]);
    }
    free(list);
    fprintf(stderr, "conformance (%s): %lu of %lu files pass\n", from_memory ? "memory" : "file",
            (unsigned long)(n - failed), (unsigned long)n);
    ck_assert_msg(failed == 0, "%lu of %lu conformance files differ (see stderr)",
                  (unsigned long)failed, (unsigned long)n);
}

START_TEST(test_conformance_memory) { run_suite(1); }
END_TEST

START_TEST(test_conformance_file) { run_suite(0); }
END_TEST

/* The printer itself on a hand-made record: escapes and formats. */
START_TEST(test_json_printer)
{
    tl_mcap_record_t rec;
    static const uint8_t data[3] = {0, 127, 255};
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    ck_assert_ptr_nonnull(out);
    memset(&rec, 0, sizeof rec);
    rec.opcode = TL_MCAP_OP_SCHEMA;
    rec.u.schema.id = 7;
    rec.u.schema.name.data = "a\"b\\c\n";
    rec.u.schema.name.len = 6;
    rec.u.schema.encoding.data = "";
    rec.u.schema.data.data = data;
    rec.u.schema.data.len = 3;
    ck_assert_int_eq(tl_mcap_json_record(out, &rec), TL_MCAP_OK);
    fclose(out);
    ck_assert_str_eq(text, "{\"type\": \"Schema\", \"fields\": [[\"data\", [\"0\", \"127\", "
                           "\"255\"]], [\"encoding\", \"\"], [\"id\", \"7\"], [\"name\", "
                           "\"a\\\"b\\\\c\\u000a\"]]}");
    free(text);
}
END_TEST

int main(void)
{
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (!find_suite()) {
        printf("TL_SKIP: MCAP conformance suite not found ($TL_SHARED_DIR/mcap/conformance "
               "or ../shared/mcap/conformance next to the repository)\n");
        return 77;
    }
    s = suite_create("mcap_conformance");
    tc = tcase_create("conformance");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_json_printer);
    tcase_add_test(tc, test_conformance_memory);
    tcase_add_test(tc, test_conformance_file);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
