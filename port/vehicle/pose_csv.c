/*
 * Pose tracks: a CSV of "t,x,y,z,yaw" (or poses from a bag), and the pose
 * at a frame's time.
 *
 * Samples are converted to the core's integers when they are read (mm,
 * binary angles), so interpolation is integer arithmetic plus one double
 * fraction (IEEE division: exact and portable). Times are parsed from their
 * decimal text straight to nanoseconds, never through a double, so a
 * timestamp like 1436509052.249713 keeps every digit.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"

#define TL_POSE_CSV_MAX_BYTES (1024u * 1024u * 1024u)

int tl_pose_track_add(tl_pose_track_t *trk, const tl_pose_sample_t *s)
{
    if (trk->n == trk->cap) {
        size_t ncap = trk->cap == 0 ? 256 : trk->cap * 2;
        tl_pose_sample_t *ns;
        if (ncap > ((size_t)-1) / sizeof *ns) {
            return TL_ERR_NOMEM;
        }
        ns = (tl_pose_sample_t *)realloc(trk->s, ncap * sizeof *ns);
        if (ns == NULL) {
            return TL_ERR_NOMEM;
        }
        trk->s = ns;
        trk->cap = ncap;
    }
    trk->s[trk->n++] = *s;
    return TL_OK;
}

void tl_pose_track_free(tl_pose_track_t *trk)
{
    if (trk == NULL) {
        return;
    }
    free(trk->s);
    memset(trk, 0, sizeof *trk);
}

size_t tl_pose_track_sort(tl_pose_track_t *trk)
{
    size_t i, j, kept;
    /* Insertion sort: stable, and pose streams arrive (nearly) in order,
     * where it is linear. */
    for (i = 1; i < trk->n; i++) {
        tl_pose_sample_t s = trk->s[i];
        j = i;
        while (j > 0 && trk->s[j - 1].t_ns > s.t_ns) {
            trk->s[j] = trk->s[j - 1];
            j--;
        }
        trk->s[j] = s;
    }
    kept = 0;
    for (i = 0; i < trk->n; i++) {
        if (kept > 0 && trk->s[kept - 1].t_ns == trk->s[i].t_ns) {
            continue;
        }
        trk->s[kept++] = trk->s[i];
    }
    i = trk->n - kept;
    trk->n = kept;
    return i;
}

static void tl_sample_to_pose(const tl_pose_sample_t *s, tl_pose_t *p)
{
    memset(p, 0, sizeof *p);
    p->x_mm = s->x_mm;
    p->y_mm = s->y_mm;
    p->z_mm = s->z_mm;
    p->heading = s->heading;
}

static int32_t tl_lerp_i32(int32_t a, int32_t b, double f)
{
    return tl_round_i32((double)a + ((double)b - (double)a) * f);
}

int tl_pose_track_at(const tl_pose_track_t *trk, uint64_t t_ns, tl_pose_interp_t mode,
                     tl_pose_t *out, uint64_t *gap_ns)
{
    size_t lo, hi;
    const tl_pose_sample_t *a, *b;
    uint64_t da, db;
    if (trk == NULL || out == NULL) {
        return TL_ERR_NULL;
    }
    if (trk->n == 0) {
        return TL_ERR_INPUT;
    }
    /* First sample with time >= t. */
    lo = 0;
    hi = trk->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (trk->s[mid].t_ns < t_ns) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    if (lo == 0 || lo == trk->n) {
        const tl_pose_sample_t *e = lo == 0 ? &trk->s[0] : &trk->s[trk->n - 1];
        tl_sample_to_pose(e, out);
        if (gap_ns != NULL) {
            *gap_ns = e->t_ns > t_ns ? e->t_ns - t_ns : t_ns - e->t_ns;
        }
        return TL_OK;
    }
    a = &trk->s[lo - 1];
    b = &trk->s[lo];
    da = t_ns - a->t_ns;
    db = b->t_ns - t_ns;
    if (gap_ns != NULL) {
        *gap_ns = da < db ? da : db;
    }
    if (mode == TL_POSE_NEAREST || db == 0) {
        /* Ties go to the earlier sample. */
        tl_sample_to_pose(db < da ? b : a, out);
        return TL_OK;
    }
    {
        double f = (double)da / (double)(b->t_ns - a->t_ns);
        int32_t dh = (int32_t)(int16_t)(uint16_t)(b->heading - a->heading); /* shorter arc */
        memset(out, 0, sizeof *out);
        out->x_mm = tl_lerp_i32(a->x_mm, b->x_mm, f);
        out->y_mm = tl_lerp_i32(a->y_mm, b->y_mm, f);
        out->z_mm = tl_lerp_i32(a->z_mm, b->z_mm, f);
        out->heading = (uint16_t)((uint32_t)a->heading + (uint32_t)tl_round_i32((double)dh * f));
    }
    return TL_OK;
}

/* ---- CSV --------------------------------------------------------------- */

/* Split a line into comma-separated fields (trimmed). Returns the count,
 * or -1 if there are more than max. */
static int tl_csv_fields(const char *p, size_t len, const char **f, size_t *fl, int max)
{
    int n = 0;
    size_t i = 0;
    for (;;) {
        size_t s = i, e;
        while (i < len && p[i] != ',') {
            i++;
        }
        e = i;
        while (s < e && (p[s] == ' ' || p[s] == '\t')) {
            s++;
        }
        while (e > s && (p[e - 1] == ' ' || p[e - 1] == '\t' || p[e - 1] == '\r')) {
            e--;
        }
        if (n == max) {
            return -1;
        }
        f[n] = p + s;
        fl[n] = e - s;
        n++;
        if (i >= len) {
            return n;
        }
        i++; /* the comma */
    }
}

static int tl_field_is(const char *f, size_t len, const char *name)
{
    return strlen(name) == len && memcmp(f, name, len) == 0;
}

int tl_pose_csv_parse(const char *text, size_t len, const char *origin, tl_pose_track_t *trk,
                      char *msg, size_t msg_len)
{
    static const char *const names[5] = {"t", "x", "y", "z", "yaw"};
    size_t pos = 0;
    int line = 0, first = 1;
    const char *org = origin != NULL ? origin : "poses";
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (text == NULL || trk == NULL) {
        return TL_ERR_NULL;
    }
    while (pos < len) {
        size_t eol = pos, l;
        const char *p = text + pos, *f[6];
        size_t fl[6];
        int nf, i, rc;
        double v[4];
        uint64_t t_ns;
        tl_pose_sample_t s;
        while (eol < len && text[eol] != '\n') {
            eol++;
        }
        l = eol - pos;
        line++;
        pos = eol + 1;
        while (l > 0 && (p[l - 1] == '\r' || p[l - 1] == ' ' || p[l - 1] == '\t')) {
            l--;
        }
        while (l > 0 && (p[0] == ' ' || p[0] == '\t')) {
            p++;
            l--;
        }
        if (l == 0 || p[0] == '#') {
            continue;
        }
        nf = tl_csv_fields(p, l, f, fl, 6);
        if (first && nf >= 1 && fl[0] > 0 && !(f[0][0] >= '0' && f[0][0] <= '9')) {
            /* A header: it must name the columns we read, in order. */
            first = 0;
            if (nf != 5) {
                tl_msgf(msg, msg_len, "%s:%d: header must be 't,x,y,z,yaw'", org, line);
                return TL_ERR_INPUT;
            }
            for (i = 0; i < 5; i++) {
                if (!tl_field_is(f[i], fl[i], names[i])) {
                    tl_msgf(msg, msg_len, "%s:%d: header column %d is '%.*s', expected '%s' "
                                  "(header must be 't,x,y,z,yaw')", org, line, i + 1,
                                  (int)(fl[i] > 32 ? 32 : fl[i]), f[i], names[i]);
                    return TL_ERR_INPUT;
                }
            }
            continue;
        }
        first = 0;
        if (nf != 5) {
            if (nf < 0) {
                tl_msgf(msg, msg_len, "%s:%d: expected 5 fields t,x,y,z,yaw, found more",
                              org, line);
            } else {
                tl_msgf(msg, msg_len, "%s:%d: expected 5 fields t,x,y,z,yaw, found %d", org,
                              line, nf);
            }
            return TL_ERR_INPUT;
        }
        if (tl_parse_seconds_ns(f[0], fl[0], &t_ns) != TL_OK) {
            tl_msgf(msg, msg_len, "%s:%d: t '%.*s' is not a time in seconds (digits, "
                          "optionally '.' and up to 9 decimals)", org, line,
                          (int)(fl[0] > 32 ? 32 : fl[0]), f[0]);
            return TL_ERR_INPUT;
        }
        for (i = 0; i < 4; i++) {
            if (tl_parse_double(f[i + 1], fl[i + 1], &v[i]) != TL_OK) {
                tl_msgf(msg, msg_len, "%s:%d: %s '%.*s' is not a number", org, line,
                              names[i + 1], (int)(fl[i + 1] > 32 ? 32 : fl[i + 1]), f[i + 1]);
                return TL_ERR_INPUT;
            }
        }
        for (i = 0; i < 3; i++) {
            if (v[i] > 2000000.0 || v[i] < -2000000.0) {
                tl_msgf(msg, msg_len, "%s:%d: %s = %g m is more than 2000 km from the local "
                              "origin (use a local ENU frame)", org, line, names[i + 1], v[i]);
                return TL_ERR_INPUT;
            }
        }
        if (v[3] > 1000.0 || v[3] < -1000.0) {
            tl_msgf(msg, msg_len, "%s:%d: yaw %g is not an angle in radians", org, line,
                          v[3]);
            return TL_ERR_INPUT;
        }
        if (trk->n > 0 && t_ns <= trk->s[trk->n - 1].t_ns) {
            tl_msgf(msg, msg_len, "%s:%d: time %.*s does not increase", org, line,
                          (int)(fl[0] > 32 ? 32 : fl[0]), f[0]);
            return TL_ERR_INPUT;
        }
        s.t_ns = t_ns;
        s.x_mm = tl_round_i32(v[0] * 1000.0);
        s.y_mm = tl_round_i32(v[1] * 1000.0);
        s.z_mm = tl_round_i32(v[2] * 1000.0);
        s.heading = tl_rad_to_angle(v[3]);
        rc = tl_pose_track_add(trk, &s);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "%s:%d: out of memory", org, line);
            return rc;
        }
    }
    if (trk->n == 0) {
        tl_msgf(msg, msg_len, "%s: no poses", org);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_pose_csv_read(const char *path, tl_pose_track_t *trk, char *msg, size_t msg_len)
{
    static const tl_read_opts_t opt = {
        .max_bytes = TL_POSE_CSV_MAX_BYTES, .allow_nul = 0, .what = "pose CSV file"};
    char *text = NULL;
    size_t len = 0;
    int rc = tl_read_file(path, &opt, &text, &len, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_pose_csv_parse(text, len, path, trk, msg, msg_len);
    free(text);
    return rc;
}
