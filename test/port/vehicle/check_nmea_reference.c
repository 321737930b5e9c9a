/*
 * The NMEA parser against gpsd on real receivers: seven captures from
 * gpsd's regression suite in ../shared/nmea (NAME.log, and NAME.log.chk,
 * gpsd's decoding of it: one JSON object a line, TPV records carrying time,
 * lat, lon, alt, speed, track and mode). Each capture's lines go through a
 * tl_nmea_stream_t; every epoch it closes is matched by time with the last
 * TPV gpsd reported for that time, and compared: validity of position,
 * altitude, speed and track, position to 1 mm, altitude, speed and track to
 * the digits gpsd prints. Our dated epochs with a position that gpsd never
 * reported are compared too. Differences that are gpsd's own choices are
 * listed below with the reason; any other difference fails, and so does a
 * listed one that no longer happens. Skips (77) without ../shared.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/nmea.h"
#include "tl_check.h"
#include "tl_check_shared.h"

static char g_dir[1024];

/* gpsd's choices: where its TPV differs from what the sentences say. */
typedef struct {
    const char *capture;
    const char *time;           /* gpsd's ISO time, or ours for "extra" */
    const char *what;           /* "extra", "speed", "track", "alt", "fix" */
    const char *why;
} tl_known_t;

static const tl_known_t known[] = {
    /* gpsd reports a TPV with a time only once its time is "valid", which
     * for these receivers is from the second epoch with a fix on. */
    {"beidou-bd", "2015-02-25T07:41:55.799Z", "extra",
     "gpsd sends no time until its second fix epoch; the GGA/RMC of the first one are good"},
    {"bt451", "2009-12-09T15:25:04.500Z", "extra",
     "a GLL-only epoch: gpsd reports it before the ZDA that dates it, so without time; the "
     "ZDA of the same second dates it here"},
    {"bt451", "2009-12-09T15:25:08.500Z", "extra",
     "the capture is spliced after this RMC/VTG/GGA: gpsd's cycle never ends, it reports no "
     "TPV"},
    {"bt451", "2009-12-09T14:33:08.500Z", "extra",
     "the capture ends after this epoch's RMC and VTG: gpsd reports when a cycle ends, which "
     "never comes"},
    {"haicom-305N", "2007-04-08T09:53:04.802Z", "extra",
     "the first fix epoch: gpsd sends no time until the second"},
    {NULL, NULL, NULL, NULL},
};

/* ---- gpsd's TPV records ------------------------------------------------ */

typedef struct {
    char time[32];
    int mode;
    int has_pos, has_alt, has_speed, has_track;
    double lat, lon, alt, speed, track;
} tl_tpv_t;

/* The number after "key": in a JSON line, or 0. */
static int json_num(const char *line, const char *key, double *v)
{
    char pat[48];
    const char *p;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    p = strstr(line, pat);
    if (p == NULL) {
        return 0;
    }
    *v = strtod(p + strlen(pat), NULL);
    return 1;
}

static int json_str(const char *line, const char *key, char *out, size_t len)
{
    char pat[48];
    const char *p, *e;
    snprintf(pat, sizeof pat, "\"%s\":\"", key);
    p = strstr(line, pat);
    if (p == NULL) {
        return 0;
    }
    p += strlen(pat);
    e = strchr(p, '"');
    if (e == NULL || (size_t)(e - p) >= len) {
        return 0;
    }
    memcpy(out, p, (size_t)(e - p));
    out[e - p] = '\0';
    return 1;
}

/* The last TPV of each time, in order of first appearance. */
static size_t read_tpv(const char *path, tl_tpv_t *tpv, size_t max)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t n = 0, i;
    ck_assert_msg(f != NULL, "cannot open %s", path);
    while (fgets(line, sizeof line, f) != NULL) {
        tl_tpv_t t;
        double v;
        if (strstr(line, "\"class\":\"TPV\"") == NULL) {
            continue;
        }
        memset(&t, 0, sizeof t);
        if (!json_str(line, "time", t.time, sizeof t.time)) {
            continue;
        }
        t.mode = json_num(line, "mode", &v) ? (int)v : 0;
        t.has_pos = json_num(line, "lat", &t.lat) && json_num(line, "lon", &t.lon);
        t.has_alt = json_num(line, "alt", &t.alt) || json_num(line, "altMSL", &t.alt);
        t.has_speed = json_num(line, "speed", &t.speed);
        t.has_track = json_num(line, "track", &t.track);
        for (i = 0; i < n && strcmp(tpv[i].time, t.time) != 0; i++) {
        }
        if (i == n) {
            ck_assert(n < max);
            n++;
        }
        tpv[i] = t;
    }
    fclose(f);
    return n;
}

/* ---- our epochs -------------------------------------------------------- */

typedef struct {
    char time[32];
    tl_nmea_fix_t fix;
} tl_epoch_t;

static void iso_time(const tl_nmea_fix_t *f, char *out, size_t len)
{
    unsigned ms = f->time_ms;
    snprintf(out, len, "%04u-%02u-%02uT%02u:%02u:%02u.%03uZ", (unsigned)f->year,
             (unsigned)f->month, (unsigned)f->day, ms / 3600000u, ms / 60000u % 60u,
             ms / 1000u % 60u, ms % 1000u);
}

static size_t read_epochs(const char *path, tl_epoch_t *ep, size_t max, tl_nmea_counts_t *c)
{
    FILE *f = fopen(path, "r");
    char line[1024];
    tl_nmea_stream_t s;
    tl_nmea_fix_t done;
    size_t n = 0;
    int more = 1;
    ck_assert_msg(f != NULL, "cannot open %s", path);
    tl_nmea_stream_init(&s);
    while (more) {
        int closed;
        if (fgets(line, sizeof line, f) != NULL) {
            closed = tl_nmea_stream_line(&s, line, &done, NULL, 0);
        } else {
            closed = tl_nmea_stream_end(&s, &done);
            more = 0;
        }
        if (closed && (done.valid & TL_NMEA_DATE)) {
            ck_assert(n < max);
            ep[n].fix = done;
            iso_time(&done, ep[n].time, sizeof ep[n].time);
            n++;
        }
    }
    fclose(f);
    *c = s.counts;
    return n;
}

/* ---- comparison -------------------------------------------------------- */

static int g_used[64];

/* 1 when the difference is listed (and marks the entry used). */
static int listed(const char *capture, const char *time, const char *what)
{
    int i;
    for (i = 0; known[i].capture != NULL; i++) {
        if (strcmp(known[i].capture, capture) == 0 && strcmp(known[i].time, time) == 0 &&
            strcmp(known[i].what, what) == 0) {
            g_used[i] = 1;
            return 1;
        }
    }
    return 0;
}

typedef struct {
    int matched, compared_pos, compared_alt, compared_speed, compared_track, listed;
    double max_pos_mm, max_alt, max_speed, max_track;
    int failures;
} tl_score_t;

static void differ(tl_score_t *sc, const char *capture, const char *time, const char *what,
                   const char *detail)
{
    if (listed(capture, time, what)) {
        sc->listed++;
        return;
    }
    printf("  %s %s: %s differs: %s\n", capture, time, what, detail);
    sc->failures++;
}

/* One field: present on both sides or neither, and then within half of
 * gpsd's last printed digit. */
static void field(tl_score_t *sc, const char *capture, const char *time, const char *what,
                  int ours, double ov, int theirs, double tv, double half_digit, int *compared,
                  double *max_err)
{
    char d[200];
    if (ours != theirs) {
        snprintf(d, sizeof d, "gpsd %s, ours %s", theirs ? "has one" : "none",
                 ours ? "has one" : "none");
        differ(sc, capture, time, what, d);
    } else if (ours) {
        double e = fabs(ov - tv);
        (*compared)++;
        *max_err = e > *max_err ? e : *max_err;
        if (e > half_digit + 1e-9) {
            snprintf(d, sizeof d, "%.6f vs gpsd %.6f", ov, tv);
            differ(sc, capture, time, what, d);
        }
    }
}

static void compare(const char *capture, const tl_tpv_t *t, const tl_nmea_fix_t *f,
                    tl_score_t *sc)
{
    char d[200];
    int ours = (f->valid & TL_NMEA_POS) != 0, theirs = t->mode >= 2 && t->has_pos;
    sc->matched++;
    if (ours != theirs) {
        snprintf(d, sizeof d, "gpsd mode %d%s, ours %s", t->mode, t->has_pos ? " with lat/lon" : "",
                 ours ? "a position" : "no position");
        differ(sc, capture, t->time, "fix", d);
    } else if (ours) {
        double dn = (f->lat_deg - t->lat) * 111320.0;
        double de = (f->lon_deg - t->lon) * 111320.0 * cos(t->lat * 3.14159265358979 / 180.0);
        double mm = 1000.0 * sqrt(dn * dn + de * de);
        sc->compared_pos++;
        sc->max_pos_mm = mm > sc->max_pos_mm ? mm : sc->max_pos_mm;
        if (mm > 1.0) {
            snprintf(d, sizeof d, "%.3f mm apart", mm);
            differ(sc, capture, t->time, "position", d);
        }
    }
    field(sc, capture, t->time, "alt", (f->valid & TL_NMEA_ALT) != 0, f->alt_m, t->has_alt,
          t->alt, 0.00005, &sc->compared_alt, &sc->max_alt);
    field(sc, capture, t->time, "speed", (f->valid & TL_NMEA_SPEED) != 0, f->speed_mps,
          t->has_speed, t->speed, 0.0005, &sc->compared_speed, &sc->max_speed);
    field(sc, capture, t->time, "track", (f->valid & TL_NMEA_COURSE) != 0, f->course_deg,
          t->has_track, t->track, 0.00005, &sc->compared_track, &sc->max_track);
}

#define TL_MAX_EPOCHS 2048

static int run_capture(const char *name)
{
    static tl_tpv_t tpv[TL_MAX_EPOCHS];
    static tl_epoch_t ep[TL_MAX_EPOCHS];
    char log[1200], chk[1300], counts[1024];
    tl_nmea_counts_t c;
    tl_score_t sc;
    size_t nt, ne, i, j;
    memset(&sc, 0, sizeof sc);
    snprintf(log, sizeof log, "%s/%s.log", g_dir, name);
    snprintf(chk, sizeof chk, "%s/%s.log.chk", g_dir, name);
    nt = read_tpv(chk, tpv, TL_MAX_EPOCHS);
    ne = read_epochs(log, ep, TL_MAX_EPOCHS, &c);
    for (i = 0; i < nt; i++) {
        for (j = 0; j < ne && strcmp(ep[j].time, tpv[i].time) != 0; j++) {
        }
        if (j == ne) {
            differ(&sc, name, tpv[i].time, "missing", "gpsd has this epoch, we have none");
            continue;
        }
        compare(name, &tpv[i], &ep[j].fix, &sc);
    }
    for (j = 0; j < ne; j++) {
        if (!(ep[j].fix.valid & TL_NMEA_POS)) {
            continue;
        }
        for (i = 0; i < nt && strcmp(ep[j].time, tpv[i].time) != 0; i++) {
        }
        if (i == nt) {
            differ(&sc, name, ep[j].time, "extra", "a dated fix gpsd did not report");
        }
    }
    printf("%-14s %3u gpsd epochs, %3u matched: position %u (max %.4f mm), alt %u (max %.5f m), "
           "speed %u (max %.5f m/s), track %u (max %.5f deg); %u listed, %u failures\n",
           name, (unsigned)nt, (unsigned)sc.matched, (unsigned)sc.compared_pos, sc.max_pos_mm,
           (unsigned)sc.compared_alt, sc.max_alt, (unsigned)sc.compared_speed, sc.max_speed,
           (unsigned)sc.compared_track, sc.max_track, (unsigned)sc.listed, (unsigned)sc.failures);
    printf("               NMEA %s\n", tl_nmea_counts_format(&c, counts, sizeof counts));
    /* Every capture has fixes, and every one is read. */
    ck_assert_msg(sc.compared_pos > 0, "%s: no position compared", name);
    ck_assert_uint_eq(tl_nmea_counts_rejected(&c), 0);
    return sc.failures;
}

START_TEST(test_captures)
{
    static const char *const names[] = {
        "nmea-rtk", "telit-pls83-w", "saab-r4", "beidou-bd", "bt451", "haicom-305N",
        "bu353-glonass",
    };
    int failures = 0, i;
    for (i = 0; i < (int)(sizeof names / sizeof names[0]); i++) {
        failures += run_capture(names[i]);
    }
    for (i = 0; known[i].capture != NULL; i++) {
        if (!g_used[i]) {
            printf("  listed difference no longer seen: %s %s %s\n", known[i].capture,
                   known[i].time, known[i].what);
            failures++;
        }
    }
    ck_assert_msg(failures == 0, "%d differences from gpsd (printed above)", failures);
}
END_TEST

TL_SUITE_NEEDING_SHARED("nmea_reference", "nmea", g_dir, test_captures)
