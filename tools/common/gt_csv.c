/* Ground-truth CSV: writer and line-numbered, bounds-checking reader. */
#include "gt_csv.h"
#include "travlearn/port.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

int tl_gt_label_valid(char c)
{
    return c == 'G' || c == 'O' || c == 'U';
}

static int tl_gt_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '_' || c == '-' || c == '+' || c == '@';
}

int tl_gt_labeler_valid(const char *s)
{
    size_t i;
    if (s == NULL || s[0] == '\0') {
        return 0;
    }
    for (i = 0; s[i] != '\0'; i++) {
        if (i >= TL_GT_LABELER_MAX || !tl_gt_name_char(s[i])) {
            return 0;
        }
    }
    return 1;
}

void tl_gt_set_free(tl_gt_set_t *s)
{
    if (s == NULL) {
        return;
    }
    free(s->points);
    s->points = NULL;
    s->n = 0;
    s->cap = 0;
}

static int tl_gt_push(tl_gt_set_t *s, const tl_gt_point_t *p)
{
    if (s->n == s->cap) {
        size_t cap = s->cap == 0u ? 256u : s->cap * 2u;
        tl_gt_point_t *np;
        if (cap > ((size_t)-1) / sizeof(*np)) {
            return TL_ERR_NOMEM;
        }
        np = (tl_gt_point_t *)realloc(s->points, cap * sizeof(*np));
        if (np == NULL) {
            return TL_ERR_NOMEM;
        }
        s->points = np;
        s->cap = cap;
    }
    s->points[s->n++] = *p;
    return TL_OK;
}

/* A field as [b, e) with surrounding blanks removed. */
typedef struct {
    const char *b, *e;
} tl_gt_span_t;

static tl_gt_span_t tl_gt_trim(const char *b, const char *e)
{
    tl_gt_span_t s;
    while (b < e && (*b == ' ' || *b == '\t')) {
        b++;
    }
    while (e > b && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) {
        e--;
    }
    s.b = b;
    s.e = e;
    return s;
}

/* Copy a span for a message: at most 40 characters, non-printables as '?'. */
static void tl_gt_show(const tl_gt_span_t *s, char *buf, size_t len)
{
    size_t n = (size_t)(s->e - s->b), i;
    int cut = 0;
    if (n > 40u) {
        n = 40u;
        cut = 1;
    }
    if (n + 4u > len) {
        n = len > 4u ? len - 4u : 0u;
    }
    for (i = 0; i < n; i++) {
        char c = s->b[i];
        buf[i] = (c >= 32 && c < 127) ? c : '?';
    }
    if (cut) {
        buf[i++] = '.';
        buf[i++] = '.';
        buf[i++] = '.';
    }
    buf[i] = '\0';
}

static int tl_gt_uint(const tl_gt_span_t *s, uint32_t *out)
{
    const char *p;
    uint64_t v = 0;
    if (s->b == s->e) {
        return 0;
    }
    for (p = s->b; p < s->e; p++) {
        if (*p < '0' || *p > '9') {
            return 0;
        }
        v = v * 10u + (uint64_t)(*p - '0');
        if (v > 0xFFFFFFFFu) {
            return 0;
        }
    }
    *out = (uint32_t)v;
    return 1;
}

/* Parse one data line [b, e) (without the newline). */
static int tl_gt_line(const char *b, const char *e, const char *src, unsigned long line,
                      const tl_gt_limits_t *lim, tl_gt_point_t *pt, char *msg, size_t msg_len)
{
    static const char *const names[5] = {"frame", "x", "y", "label", "labeler"};
    tl_gt_span_t f[5];
    char shown[48];
    const char *p = b, *fb = b;
    size_t nf = 0, k;
    uint32_t vals[3];
    for (;; p++) {
        if (p == e || *p == ',') {
            if (nf < 5u) {
                f[nf] = tl_gt_trim(fb, p);
            }
            nf++;
            fb = p + 1;
            if (p == e) {
                break;
            }
        }
    }
    if (nf != 5u) {
        tl_msgf(msg, msg_len, "%s:%lu: expected 5 fields (%s), found %lu", src, line, TL_GT_HEADER,
                  (unsigned long)nf);
        return TL_ERR_FORMAT;
    }
    for (k = 0; k < 3u; k++) {
        if (!tl_gt_uint(&f[k], &vals[k])) {
            tl_gt_show(&f[k], shown, sizeof(shown));
            tl_msgf(msg, msg_len, "%s:%lu: %s '%s' is not a non-negative integer", src, line,
                      names[k], shown);
            return TL_ERR_FORMAT;
        }
    }
    if (f[3].e - f[3].b != 1 || !tl_gt_label_valid(f[3].b[0])) {
        tl_gt_show(&f[3], shown, sizeof(shown));
        tl_msgf(msg, msg_len, "%s:%lu: unknown label '%s' (expected G, O or U)", src, line, shown);
        return TL_ERR_FORMAT;
    }
    if (f[4].b == f[4].e || (size_t)(f[4].e - f[4].b) > TL_GT_LABELER_MAX) {
        tl_gt_show(&f[4], shown, sizeof(shown));
        tl_msgf(msg, msg_len, "%s:%lu: labeler '%s' must have 1 to %u characters", src, line,
                  shown, TL_GT_LABELER_MAX);
        return TL_ERR_FORMAT;
    }
    for (p = f[4].b; p < f[4].e; p++) {
        if (!tl_gt_name_char(*p)) {
            tl_gt_show(&f[4], shown, sizeof(shown));
            tl_msgf(msg, msg_len,
                      "%s:%lu: labeler '%s' may only hold letters, digits and . _ - + @", src,
                      line, shown);
            return TL_ERR_FORMAT;
        }
    }
    if (lim != NULL && lim->n_frames > 0u && vals[0] >= lim->n_frames) {
        tl_msgf(msg, msg_len, "%s:%lu: frame %lu is out of range (the log has %lu frames, 0..%lu)",
                  src, line, (unsigned long)vals[0], (unsigned long)lim->n_frames,
                  (unsigned long)(lim->n_frames - 1u));
        return TL_ERR_FORMAT;
    }
    if (lim != NULL && ((lim->width > 0u && vals[1] >= lim->width) ||
                        (lim->height > 0u && vals[2] >= lim->height))) {
        tl_msgf(msg, msg_len, "%s:%lu: point (%lu, %lu) is outside the %lux%lu image", src, line,
                  (unsigned long)vals[1], (unsigned long)vals[2], (unsigned long)lim->width,
                  (unsigned long)lim->height);
        return TL_ERR_FORMAT;
    }
    pt->frame = vals[0];
    pt->x = vals[1];
    pt->y = vals[2];
    pt->label = f[3].b[0];
    memset(pt->labeler, 0, sizeof(pt->labeler));
    memcpy(pt->labeler, f[4].b, (size_t)(f[4].e - f[4].b));
    return TL_OK;
}

int tl_gt_parse(const char *text, size_t len, const char *source, const tl_gt_limits_t *lim,
                tl_gt_set_t *out, char *msg, size_t msg_len)
{
    const char *p, *end, *nul;
    unsigned long line = 0;
    const char *src = source != NULL ? source : "ground truth";
    tl_msgf(msg, msg_len, "ok");
    if (out == NULL || (text == NULL && len > 0u)) {
        tl_msgf(msg, msg_len, "tl_gt_parse: NULL %s", out == NULL ? "output" : "text");
        return TL_ERR_NULL;
    }
    out->n = 0;
    if (len == 0u) {
        tl_msgf(msg, msg_len, "%s: empty file (expected the header '%s')", src, TL_GT_HEADER);
        return TL_ERR_FORMAT;
    }
    nul = (const char *)memchr(text, 0, len);
    p = text;
    end = text + len;
    if (len >= 3u && (unsigned char)p[0] == 0xEFu && (unsigned char)p[1] == 0xBBu &&
        (unsigned char)p[2] == 0xBFu) {
        p += 3;
    }
    while (p < end) {
        const char *eol = (const char *)memchr(p, '\n', (size_t)(end - p));
        const char *le = eol != NULL ? eol : end;
        tl_gt_span_t all = tl_gt_trim(p, le);
        line++;
        if (nul != NULL && nul >= p && nul < le) {
            tl_msgf(msg, msg_len, "%s:%lu: holds a NUL byte (not a text file?)", src, line);
            out->n = 0;
            return TL_ERR_FORMAT;
        }
        if (line == 1u) {
            if ((size_t)(all.e - all.b) != strlen(TL_GT_HEADER) ||
                memcmp(all.b, TL_GT_HEADER, strlen(TL_GT_HEADER)) != 0) {
                char shown[48];
                tl_gt_show(&all, shown, sizeof(shown));
                tl_msgf(msg, msg_len, "%s:1: expected the header '%s', found '%s'", src,
                          TL_GT_HEADER, shown);
                return TL_ERR_FORMAT;
            }
        } else if (all.b != all.e) {
            tl_gt_point_t pt;
            int rc = tl_gt_line(p, le, src, line, lim, &pt, msg, msg_len);
            if (rc == TL_OK) {
                rc = tl_gt_push(out, &pt);
                if (rc != TL_OK) {
                    tl_msgf(msg, msg_len, "%s:%lu: out of memory", src, line);
                }
            }
            if (rc != TL_OK) {
                out->n = 0;
                return rc;
            }
        }
        if (eol == NULL) {
            break;
        }
        p = eol + 1;
    }
    return TL_OK;
}

int tl_gt_read_file(const char *path, const tl_gt_limits_t *lim, tl_gt_set_t *out, char *msg,
                    size_t msg_len)
{
    /* NUL bytes are left to tl_gt_parse, which names their line. */
    static const tl_read_opts_t opt = {
        .max_bytes = TL_GT_MAX_FILE_BYTES, .allow_nul = 1, .what = "ground-truth file"};
    char *buf = NULL;
    size_t len = 0;
    int rc;
    if (path == NULL || out == NULL) {
        tl_msgf(msg, msg_len, "tl_gt_read_file: NULL %s", path == NULL ? "path" : "output");
        return TL_ERR_NULL;
    }
    out->n = 0;
    rc = tl_read_file(path, &opt, &buf, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_gt_parse(buf, len, path, lim, out, msg, msg_len);
    free(buf);
    return rc;
}

int tl_gt_write_header(FILE *f)
{
    if (f == NULL) {
        return TL_ERR_NULL;
    }
    return fprintf(f, "%s\n", TL_GT_HEADER) < 0 ? TL_ERR_IO : TL_OK;
}

int tl_gt_write_point(FILE *f, const tl_gt_point_t *p)
{
    if (f == NULL || p == NULL) {
        return TL_ERR_NULL;
    }
    if (!tl_gt_label_valid(p->label) || memchr(p->labeler, 0, sizeof(p->labeler)) == NULL ||
        !tl_gt_labeler_valid(p->labeler)) {
        return TL_ERR_FORMAT;
    }
    if (fprintf(f, "%lu,%lu,%lu,%c,%s\n", (unsigned long)p->frame, (unsigned long)p->x,
                (unsigned long)p->y, p->label, p->labeler) < 0) {
        return TL_ERR_IO;
    }
    return TL_OK;
}

int tl_gt_write_file(const char *path, const tl_gt_point_t *pts, size_t n, char *msg,
                     size_t msg_len)
{
    tl_out_t out;
    FILE *f;
    size_t i;
    int rc;
    if (path == NULL || (pts == NULL && n > 0u)) {
        tl_msgf(msg, msg_len, "tl_gt_write_file: NULL %s", path == NULL ? "path" : "points");
        return TL_ERR_NULL;
    }
    for (i = 0; i < n; i++) {
        if (!tl_gt_label_valid(pts[i].label) ||
            memchr(pts[i].labeler, 0, sizeof(pts[i].labeler)) == NULL ||
            !tl_gt_labeler_valid(pts[i].labeler)) {
            tl_msgf(msg, msg_len, "%s: point %lu has an invalid label or labeler", path,
                      (unsigned long)i);
            return TL_ERR_FORMAT;
        }
    }
    f = tl_out_fopen(&out, path, 0, msg, msg_len);
    if (f == NULL) {
        return TL_ERR_IO;
    }
    rc = tl_gt_write_header(f);
    for (i = 0; rc == TL_OK && i < n; i++) {
        rc = tl_gt_write_point(f, &pts[i]);
    }
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: write failed: %s", path, strerror(errno));
    }
    /* temporary file + rename (port.h): the old file or the new, never half */
    if (tl_out_fclose(&out, f, rc == TL_OK, msg, msg_len) != TL_OK && rc == TL_OK) {
        rc = TL_ERR_IO;
    }
    return rc;
}
