/*
 * NMEA lines as a stream: what became of each line (counted, so a tool can
 * say how much of a receiver's output it used and why the rest was not),
 * epochs handed back as they close, and whole files read into a track of
 * fixes ordered by time.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nmea_internal.h"

const char *tl_nmea_outcome_name(int outcome)
{
    static const char *const names[TL_NMEA_OUTCOMES] = {
        "accepted", "fields dropped", "ignored", "not a sentence", "no '$'", "too long",
        "bad character", "no checksum", "bad checksum", "bad address", "too few fields",
    };
    return outcome >= 0 && outcome < TL_NMEA_OUTCOMES ? names[outcome] : "?";
}

void tl_nmea_counts_clear(tl_nmea_counts_t *c)
{
    if (c != NULL) {
        memset(c, 0, sizeof *c);
    }
}

void tl_nmea_counts_add(tl_nmea_counts_t *c, const tl_nmea_result_t *r, const char *msg)
{
    uint32_t i;
    char key[8];
    if (c == NULL || r == NULL || (int)r->outcome < 0 || r->outcome >= TL_NMEA_OUTCOMES) {
        return;
    }
    c->lines++;
    c->outcome[r->outcome]++;
    c->fields_dropped += r->fields_dropped;
    if (msg != NULL && msg[0] != '\0' && c->first_msg[r->outcome][0] == '\0') {
        snprintf(c->first_msg[r->outcome], sizeof c->first_msg[r->outcome], "%s", msg);
    }
    if (r->outcome != TL_NMEA_UNREAD) {
        return;
    }
    /* Proprietary sentences by maker ("PSRF", "PUBX"), others whole. */
    snprintf(key, sizeof key, "%.*s", r->address[0] == 'P' ? 4 : 7, r->address);
    for (i = 0; i < c->n_ignored_types; i++) {
        if (strcmp(c->ignored[i].address, key) == 0) {
            c->ignored[i].n++;
            return;
        }
    }
    if (c->n_ignored_types < TL_NMEA_COUNT_TYPES) {
        memcpy(c->ignored[i].address, key, sizeof key);
        c->ignored[i].n = 1;
        c->n_ignored_types++;
    } else {
        c->ignored_other++;
    }
}

uint32_t tl_nmea_counts_rejected(const tl_nmea_counts_t *c)
{
    uint32_t n = 0;
    int o;
    for (o = TL_NMEA_REJ_START; c != NULL && o < TL_NMEA_OUTCOMES; o++) {
        n += c->outcome[o];
    }
    return n;
}

/* Append to buf at *at, never past len. */
static void tl_nmea_cat(char *buf, size_t len, size_t *at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void tl_nmea_cat(char *buf, size_t len, size_t *at, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (*at >= len) {
        return;
    }
    va_start(ap, fmt);
    n = vsnprintf(buf + *at, len - *at, fmt, ap);
    va_end(ap);
    if (n > 0) {
        *at += (size_t)n < len - *at ? (size_t)n : len - *at - 1;
    }
}

const char *tl_nmea_counts_format(const tl_nmea_counts_t *c, char *buf, size_t len)
{
    size_t at = 0;
    uint32_t i, rej;
    int o, first;
    if (buf == NULL || len == 0) {
        return buf;
    }
    buf[0] = '\0';
    if (c == NULL) {
        return buf;
    }
    tl_nmea_cat(buf, len, &at, "%u lines: %u accepted", (unsigned)c->lines,
                (unsigned)(c->outcome[TL_NMEA_ACCEPTED] + c->outcome[TL_NMEA_ACCEPTED_PARTIAL]));
    if (c->outcome[TL_NMEA_ACCEPTED_PARTIAL] > 0) {
        tl_nmea_cat(buf, len, &at, " (%u with %u fields dropped)",
                    (unsigned)c->outcome[TL_NMEA_ACCEPTED_PARTIAL], (unsigned)c->fields_dropped);
    }
    tl_nmea_cat(buf, len, &at, ", %u ignored", (unsigned)c->outcome[TL_NMEA_UNREAD]);
    for (i = 0; i < c->n_ignored_types; i++) {
        tl_nmea_cat(buf, len, &at, "%s%s %u", i == 0 ? " (" : ", ", c->ignored[i].address,
                    (unsigned)c->ignored[i].n);
    }
    if (c->ignored_other > 0) {
        tl_nmea_cat(buf, len, &at, ", other %u", (unsigned)c->ignored_other);
    }
    if (c->n_ignored_types > 0) {
        tl_nmea_cat(buf, len, &at, ")");
    }
    rej = tl_nmea_counts_rejected(c);
    tl_nmea_cat(buf, len, &at, ", %u rejected", (unsigned)rej);
    for (o = TL_NMEA_REJ_START, first = 1; o < TL_NMEA_OUTCOMES; o++) {
        if (c->outcome[o] > 0) {
            tl_nmea_cat(buf, len, &at, "%s%s %u", first ? " (" : ", ", tl_nmea_outcome_name(o),
                        (unsigned)c->outcome[o]);
            first = 0;
        }
    }
    if (rej > 0) {
        tl_nmea_cat(buf, len, &at, ")");
    }
    if (c->outcome[TL_NMEA_NOT_SENTENCE] > 0) {
        tl_nmea_cat(buf, len, &at, ", %u not sentences (blank or #)",
                    (unsigned)c->outcome[TL_NMEA_NOT_SENTENCE]);
    }
    return buf;
}

void tl_nmea_stream_init(tl_nmea_stream_t *s)
{
    if (s != NULL) {
        tl_nmea_fix_clear(&s->fix);
        tl_nmea_counts_clear(&s->counts);
    }
}

int tl_nmea_stream_line(tl_nmea_stream_t *s, const char *line, tl_nmea_fix_t *done, char *msg,
                        size_t msg_len)
{
    tl_nmea_result_t res;
    tl_nmea_fix_t before;
    const char *p = line;
    char local[160];
    if (msg == NULL || msg_len == 0) {
        msg = local;
        msg_len = sizeof local;
    }
    msg[0] = '\0';
    if (s == NULL || line == NULL) {
        return 0;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
        p++;
    }
    if (*p == '\0' || *p == '#') {
        memset(&res, 0, sizeof res);
        res.outcome = TL_NMEA_NOT_SENTENCE;
        tl_nmea_counts_add(&s->counts, &res, NULL);
        return 0;
    }
    before = s->fix;
    (void)tl_nmea_parse_ex(line, &s->fix, &res, msg, msg_len);
    tl_nmea_counts_add(&s->counts, &res, msg);
    if (s->fix.epoch != before.epoch && (before.valid & TL_NMEA_TIME)) {
        if (done != NULL) {
            *done = before;
        }
        return 1;
    }
    return 0;
}

int tl_nmea_stream_end(const tl_nmea_stream_t *s, tl_nmea_fix_t *done)
{
    if (s == NULL || !(s->fix.valid & TL_NMEA_TIME)) {
        return 0;
    }
    if (done != NULL) {
        *done = s->fix;
    }
    return 1;
}

void tl_nmea_track_free(tl_nmea_track_t *trk)
{
    if (trk != NULL) {
        free(trk->fix);
        free(trk->t_ns);
        memset(trk, 0, sizeof *trk);
    }
}

static int tl_nmea_track_add(tl_nmea_track_t *trk, const tl_nmea_fix_t *fix)
{
    uint64_t t;
    size_t at;
    trk->epochs++;
    if (!(fix->valid & TL_NMEA_POS)) {
        return TL_OK;
    }
    t = tl_nmea_fix_unix_ns(fix);
    if (t == 0) {
        trk->undated++;
        return TL_OK;
    }
    if (trk->n == trk->cap) {
        size_t ncap = trk->cap ? trk->cap * 2 : 256;
        tl_nmea_fix_t *nf = (tl_nmea_fix_t *)realloc(trk->fix, ncap * sizeof *nf);
        uint64_t *nt;
        if (nf == NULL) {
            return TL_ERR_NOMEM;
        }
        trk->fix = nf;
        nt = (uint64_t *)realloc(trk->t_ns, ncap * sizeof *nt);
        if (nt == NULL) {
            return TL_ERR_NOMEM;
        }
        trk->t_ns = nt;
        trk->cap = ncap;
    }
    /* Insertion keeps the order of time (files are nearly sorted); a second
     * fix of the same time replaces the first. */
    at = trk->n;
    while (at > 0 && trk->t_ns[at - 1] > t) {
        at--;
    }
    if (at > 0 && trk->t_ns[at - 1] == t) {
        trk->fix[at - 1] = *fix;
        return TL_OK;
    }
    memmove(trk->fix + at + 1, trk->fix + at, (trk->n - at) * sizeof *trk->fix);
    memmove(trk->t_ns + at + 1, trk->t_ns + at, (trk->n - at) * sizeof *trk->t_ns);
    trk->fix[at] = *fix;
    trk->t_ns[at] = t;
    trk->n++;
    return TL_OK;
}

int tl_nmea_track_read(const char *path, tl_nmea_track_t *trk, tl_nmea_counts_t *c, char *msg,
                       size_t msg_len)
{
    tl_nmea_stream_t *s;
    tl_nmea_fix_t done;
    char line[TL_NMEA_MAX_LEN + 256];
    FILE *f;
    int rc = TL_OK;
    if (path == NULL || trk == NULL) {
        tl_msgf(msg, msg_len, "NMEA: NULL %s", path == NULL ? "path" : "track");
        return TL_ERR_NULL;
    }
    memset(trk, 0, sizeof *trk);
    if (c != NULL) {
        tl_nmea_counts_clear(c);
    }
    s = (tl_nmea_stream_t *)malloc(sizeof *s);
    if (s == NULL) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    }
    tl_nmea_stream_init(s);
    f = fopen(path, "rb");
    if (f == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot open: %s", path, strerror(errno));
        free(s);
        return TL_ERR_IO;
    }
    while (rc == TL_OK && fgets(line, sizeof line, f) != NULL) {
        size_t n = strlen(line);
        if (n == sizeof line - 1 && line[n - 1] != '\n') {
            int ch; /* a line longer than the buffer: one too-long line */
            while ((ch = fgetc(f)) != EOF && ch != '\n') {
            }
        }
        if (tl_nmea_stream_line(s, line, &done, NULL, 0)) {
            rc = tl_nmea_track_add(trk, &done);
        }
    }
    if (ferror(f)) {
        tl_msgf(msg, msg_len, "%s: read error: %s", path, strerror(errno));
        rc = TL_ERR_IO;
    }
    fclose(f);
    if (rc == TL_OK && tl_nmea_stream_end(s, &done)) {
        rc = tl_nmea_track_add(trk, &done);
    }
    if (rc == TL_ERR_NOMEM) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
    }
    if (c != NULL) {
        *c = s->counts;
    }
    free(s);
    if (rc != TL_OK) {
        tl_nmea_track_free(trk);
    }
    return rc;
}

/* a + w (b - a) for angles in degrees [0, 360), along the shorter arc. */
static double tl_nmea_lerp_deg(double a, double b, double w)
{
    double d = b - a, r;
    if (d > 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    r = a + w * d;
    if (r < 0.0) {
        r += 360.0;
    } else if (r >= 360.0) {
        r -= 360.0;
    }
    return r;
}

int tl_nmea_track_at(const tl_nmea_track_t *trk, uint64_t t_ns, tl_nmea_fix_t *out,
                     uint64_t *gap_ns)
{
    const tl_nmea_fix_t *a, *b, *near;
    size_t lo = 0, hi;
    uint64_t ta, tb, gap;
    double w, d;
    if (trk == NULL || out == NULL || trk->n == 0) {
        return TL_ERR_INPUT;
    }
    hi = trk->n;
    while (lo < hi) { /* the first fix after t */
        size_t mid = lo + (hi - lo) / 2;
        if (trk->t_ns[mid] <= t_ns) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    if (lo == 0 || lo == trk->n) {
        size_t i = lo == 0 ? 0 : trk->n - 1;
        *out = trk->fix[i];
        gap = trk->t_ns[i] > t_ns ? trk->t_ns[i] - t_ns : t_ns - trk->t_ns[i];
        if (gap_ns != NULL) {
            *gap_ns = gap;
        }
        return TL_OK;
    }
    a = &trk->fix[lo - 1];
    b = &trk->fix[lo];
    ta = trk->t_ns[lo - 1];
    tb = trk->t_ns[lo];
    near = t_ns - ta <= tb - t_ns ? a : b;
    gap = t_ns - ta <= tb - t_ns ? t_ns - ta : tb - t_ns;
    if (gap_ns != NULL) {
        *gap_ns = gap;
    }
    *out = *near;
    if (tb - ta > TL_NMEA_INTERP_MAX_NS) {
        return TL_OK;
    }
    w = (double)(t_ns - ta) / (double)(tb - ta);
    out->lat_deg = a->lat_deg + w * (b->lat_deg - a->lat_deg);
    d = b->lon_deg - a->lon_deg; /* across the antimeridian the short way */
    if (d > 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    out->lon_deg = a->lon_deg + w * d;
    if (out->lon_deg > 180.0) {
        out->lon_deg -= 360.0;
    } else if (out->lon_deg < -180.0) {
        out->lon_deg += 360.0;
    }
    if ((a->valid & b->valid & TL_NMEA_ALT) != 0) {
        out->alt_m = a->alt_m + w * (b->alt_m - a->alt_m);
    }
    if ((a->valid & b->valid & TL_NMEA_SPEED) != 0) {
        out->speed_mps = a->speed_mps + w * (b->speed_mps - a->speed_mps);
    }
    if ((a->valid & b->valid & TL_NMEA_HEADING) != 0) {
        out->heading_deg = tl_nmea_lerp_deg(a->heading_deg, b->heading_deg, w);
    }
    if ((a->valid & b->valid & TL_NMEA_COURSE) != 0) {
        out->course_deg = tl_nmea_lerp_deg(a->course_deg, b->course_deg, w);
    }
    return TL_OK;
}
