/*
 * The vehicle config of `travlearn run` (docs/vehicle.md): an INI-like file
 * of sections, `key = value` lines and '#' comments. The [core] section is
 * handed to the core's config parser (config_file.h) as it is, with its
 * line numbers, so it takes exactly what a config file takes.
 */
#include "live_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/config_file.h"
#include "travlearn/port.h"

void tl_run_config_default(tl_run_config_t *c)
{
    memset(c, 0, sizeof *c);
    tl_config_default(&c->core);
    c->camera.kind = TL_CAMERA_CAPTURE;
    c->camera.capture_kind = TL_CAPTURE_DEVICE;
    snprintf(c->camera.source, sizeof c->camera.source, "/dev/video0");
    c->camera.realtime = 1;
    c->points_max_age_ms = 200;
    c->points_lead_ms = 20;
    c->depth_scale = 1000.0;
    tl_gps_opts_default(&c->gps);
    c->gps_wait_ms = 150;
    tl_bumper_layout_default(&c->bumpers.layout);
    c->sync = TL_SYNC_NONE;
    c->standard_messages = 0; /* the log holds each input once */
    c->raw_frames = 0;        /* coded losslessly: a third of the bytes */
}

typedef struct {
    const char *origin;
    char dir[1024];             /* the file's folder, for relative paths */
    unsigned line;
    char *msg;
    size_t msg_len;
} ctx_t;

static int bad(ctx_t *x, const char *sec, const char *key, const char *why, const char *val)
{
    tl_msgf(x->msg, x->msg_len, "%s:%u: [%s] %s: %s%s%s%s", x->origin, x->line, sec, key, why,
            val ? " ('" : "", val ? val : "", val ? "')" : "");
    return TL_ERR_INPUT;
}

/* A path from the file, relative ones taken from the file's folder. */
static int path(ctx_t *x, const char *sec, const char *key, const char *v, char *out, size_t cap)
{
    int n;
    if (v[0] == '\0')
        return bad(x, sec, key, "an empty path", NULL);
    if (v[0] == '/' || x->dir[0] == '\0')
        n = snprintf(out, cap, "%s", v);
    else
        n = snprintf(out, cap, "%s/%s", x->dir, v);
    if (n < 0 || (size_t)n >= cap)
        return bad(x, sec, key, "the path is too long", v);
    return TL_OK;
}

static int number(ctx_t *x, const char *sec, const char *key, const char *v, double lo, double hi,
                  double *out)
{
    if (tl_parse_double(v, strlen(v), out) != TL_OK)
        return bad(x, sec, key, "not a number", v);
    if (*out < lo || *out > hi) {
        char why[96];
        snprintf(why, sizeof why, "out of range %g .. %g", lo, hi);
        return bad(x, sec, key, why, v);
    }
    return TL_OK;
}

static int u32v(ctx_t *x, const char *sec, const char *key, const char *v, uint32_t hi,
                uint32_t *out)
{
    double d;
    int rc = number(x, sec, key, v, 0, hi, &d);
    if (rc == TL_OK && d != (double)(uint32_t)d)
        return bad(x, sec, key, "not a whole number", v);
    if (rc == TL_OK)
        *out = (uint32_t)d;
    return rc;
}

static int yesno(ctx_t *x, const char *sec, const char *key, const char *v, int *out)
{
    if (strcmp(v, "yes") == 0 || strcmp(v, "true") == 0 || strcmp(v, "1") == 0)
        *out = 1;
    else if (strcmp(v, "no") == 0 || strcmp(v, "false") == 0 || strcmp(v, "0") == 0)
        *out = 0;
    else
        return bad(x, sec, key, "yes or no", v);
    return TL_OK;
}

/* One of two words: 0 for the first, 1 for the second. */
static int either(ctx_t *x, const char *sec, const char *key, const char *v, const char *first,
                  const char *second, int *out)
{
    char why[64];
    if (strcmp(v, first) == 0 || strcmp(v, second) == 0) {
        *out = strcmp(v, second) == 0;
        return TL_OK;
    }
    snprintf(why, sizeof why, "%s or %s", first, second);
    return bad(x, sec, key, why, v);
}

/* KIND:REST for an OpenCV capture. */
static int capture_source(ctx_t *x, const char *sec, const char *key, const char *v,
                          tl_capture_kind_t *kind, char *out, size_t cap)
{
    static const struct {
        const char *prefix;
        tl_capture_kind_t kind;
        int is_path;
    } k[] = {{"device:", TL_CAPTURE_DEVICE, 0},
             {"file:", TL_CAPTURE_FILE, 1},
             {"gstreamer:", TL_CAPTURE_GSTREAMER, 0},
             {"sequence:", TL_CAPTURE_SEQUENCE, 1}};
    size_t i;
    for (i = 0; i < sizeof k / sizeof k[0]; i++) {
        size_t n = strlen(k[i].prefix);
        if (strncmp(v, k[i].prefix, n) == 0) {
            *kind = k[i].kind;
            if (k[i].is_path)
                return path(x, sec, key, v + n, out, cap);
            if ((size_t)snprintf(out, cap, "%s", v + n) >= cap)
                return bad(x, sec, key, "too long", NULL);
            return TL_OK;
        }
    }
    return bad(x, sec, key, "device:DEV, file:VIDEO, gstreamer:PIPELINE or sequence:PATTERN", v);
}

/* unix:/path (relative to the file) or udp:..., or file:PATH for points. */
static int dgram_source(ctx_t *x, const char *sec, const char *key, const char *v, int files,
                        char *out, size_t cap)
{
    char p[1024];
    tl_dgram_addr_t a;
    if (files && strncmp(v, "file:", 5) == 0) {
        if (path(x, sec, key, v + 5, p, sizeof p) != TL_OK)
            return TL_ERR_INPUT;
        if ((size_t)snprintf(out, cap, "file:%s", p) >= cap)
            return bad(x, sec, key, "too long", NULL);
        return TL_OK;
    }
    if (strncmp(v, "unix:", 5) == 0) {
        if (path(x, sec, key, v + 5, p, sizeof p) != TL_OK)
            return TL_ERR_INPUT;
        if ((size_t)snprintf(out, cap, "unix:%s", p) >= cap)
            return bad(x, sec, key, "too long", NULL);
    } else if ((size_t)snprintf(out, cap, "%s", v) >= cap) {
        return bad(x, sec, key, "too long", NULL);
    }
    if (tl_dgram_parse(out, 0, &a, NULL, 0) != TL_OK)
        return bad(x, sec, key,
                   files ? "unix:PATH, udp:[HOST:]PORT or file:PATH" : "unix:PATH or udp:HOST:PORT",
                   v);
    return TL_OK;
}

static int can_filters(ctx_t *x, const char *v, tl_bumpers_opts_t *b)
{
    const char *p = v;
    b->n_filters = 0;
    while (*p) {
        char *end;
        tl_can_filter_t *f;
        if (b->n_filters == TL_CAN_FILTERS_MAX)
            return bad(x, "bumpers", "filters", "at most 16 filters", v);
        f = &b->filters[b->n_filters];
        memset(f, 0, sizeof *f);
        f->id = (uint32_t)strtoul(p, &end, 0);
        if (end == p)
            return bad(x, "bumpers", "filters", "ID/MASK[x], comma-separated", v);
        p = end;
        f->mask = 0x7FFu;
        if (*p == '/') {
            f->mask = (uint32_t)strtoul(p + 1, &end, 0);
            if (end == p + 1)
                return bad(x, "bumpers", "filters", "a mask after '/'", v);
            p = end;
        }
        if (*p == 'x') {
            f->is_extended = 1;
            if (f->mask == 0x7FFu)
                f->mask = 0x1FFFFFFFu;
            p++;
        }
        if (f->id > (f->is_extended ? 0x1FFFFFFFu : 0x7FFu))
            return bad(x, "bumpers", "filters", "an id beyond its 11 or 29 bits", v);
        b->n_filters++;
        while (*p == ' ' || *p == ',')
            p++;
    }
    return TL_OK;
}

static int set_key(ctx_t *x, tl_run_config_t *c, const char *sec, const char *key, const char *v)
{
    double d;
    int rc = TL_OK;
#define IS(s, k) (strcmp(sec, s) == 0 && strcmp(key, k) == 0)
    if (IS("camera", "source")) {
        if (strncmp(v, "pattern", 7) == 0 && (v[7] == '\0' || v[7] == ':')) {
            c->camera.kind = TL_CAMERA_PATTERN;
            c->camera.frames = 0;
            if (v[7] == ':')
                rc = u32v(x, sec, key, v + 8, 100000000u, &c->camera.frames);
            return rc;
        }
        c->camera.kind = TL_CAMERA_CAPTURE;
        return capture_source(x, sec, key, v, &c->camera.capture_kind, c->camera.source,
                              sizeof c->camera.source);
    }
    if (IS("camera", "fps")) {
        rc = number(x, sec, key, v, 0.1, 1000, &d);
        c->camera.fps = d;
        return rc;
    }
    if (IS("camera", "realtime"))
        return yesno(x, sec, key, v, &c->camera.realtime);
    if (IS("range", "points")) {
        c->range = TL_RANGE_POINTS;
        if (strncmp(v, "pattern", 7) == 0 && (v[7] == '\0' || v[7] == ':')) {
            snprintf(c->points_addr, sizeof c->points_addr, "%s", v);
            return TL_OK;
        }
        return dgram_source(x, sec, key, v, 1, c->points_addr, sizeof c->points_addr);
    }
    if (IS("range", "max_age_ms"))
        return u32v(x, sec, key, v, 60000u, &c->points_max_age_ms);
    if (IS("range", "lead_ms"))
        return u32v(x, sec, key, v, 60000u, &c->points_lead_ms);
    if (IS("range", "depth")) {
        c->range = TL_RANGE_DEPTH;
        return capture_source(x, sec, key, v, &c->depth_kind, c->depth_source,
                              sizeof c->depth_source);
    }
    if (IS("range", "depth_scale"))
        return number(x, sec, key, v, 1e-3, 1e6, &c->depth_scale);
    if (IS("gps", "source")) {
        c->have_gps = 1;
        if (strncmp(v, "serial:", 7) == 0) {
            c->gps.kind = TL_GPS_SERIAL;
            return path(x, sec, key, v + 7, c->gps.source, sizeof c->gps.source);
        }
        if (strncmp(v, "file:", 5) == 0) {
            c->gps.kind = TL_GPS_FILE;
            return path(x, sec, key, v + 5, c->gps.source, sizeof c->gps.source);
        }
        if (strncmp(v, "udp:", 4) == 0) {
            c->gps.kind = TL_GPS_UDP;
            snprintf(c->gps.source, sizeof c->gps.source, "%s", v + 4);
            return TL_OK;
        }
        return bad(x, sec, key, "serial:DEVICE, udp:[HOST:]PORT or file:PATH", v);
    }
    if (IS("gps", "baud"))
        return u32v(x, sec, key, v, 4000000u, &c->gps.baud);
    if (IS("gps", "clock"))
        return either(x, sec, key, v, "receive", "utc", &c->gps.utc_clock);
    if (IS("gps", "latency_ms")) {
        rc = number(x, sec, key, v, -10000, 10000, &d);
        c->gps.latency_ms = (int32_t)d;
        return rc;
    }
    if (IS("gps", "min_quality") || IS("gps", "min_satellites")) {
        uint32_t u = 0;
        rc = u32v(x, sec, key, v, IS("gps", "min_quality") ? 9u : 255u, &u);
        if (IS("gps", "min_quality"))
            c->gps.min_quality = (uint8_t)u;
        else
            c->gps.min_satellites = (uint8_t)u;
        return rc;
    }
    if (IS("gps", "max_hdop"))
        return number(x, sec, key, v, 0, 100, &c->gps.max_hdop);
    if (IS("gps", "heading")) {
        if (strcmp(v, "best") == 0)
            c->gps.heading = TL_NMEA_HEADING_BEST;
        else if (strcmp(v, "hdt") == 0)
            c->gps.heading = TL_NMEA_HEADING_HDT;
        else if (strcmp(v, "course") == 0)
            c->gps.heading = TL_NMEA_HEADING_COURSE;
        else
            return bad(x, sec, key, "best, hdt or course", v);
        return TL_OK;
    }
    if (IS("gps", "timeout_ms"))
        return u32v(x, sec, key, v, 600000u, &c->gps.timeout_ms);
    if (IS("gps", "reopen_ms"))
        return u32v(x, sec, key, v, 600000u, &c->gps.reopen_ms);
    if (IS("gps", "wait_ms"))
        return u32v(x, sec, key, v, 10000u, &c->gps_wait_ms);
    if (IS("gps", "recentre_m"))
        return number(x, sec, key, v, 0, 1e6, &c->gps.recentre_m);
    if (IS("gps", "origin")) {
        double ll[3] = {0, 0, 0};
        int n = 0;
        const char *p = v;
        while (n < 3) {
            const char *e = strchr(p, ',');
            size_t len = e ? (size_t)(e - p) : strlen(p);
            if (tl_parse_double(p, len, &ll[n]) != TL_OK)
                return bad(x, sec, key, "LAT,LON[,ALT] in degrees and metres", v);
            n++;
            if (!e)
                break;
            p = e + 1;
        }
        if (n < 2 || ll[0] < -90 || ll[0] > 90 || ll[1] < -180 || ll[1] > 180)
            return bad(x, sec, key, "LAT,LON[,ALT] in degrees and metres", v);
        c->gps.have_origin = 1;
        c->gps.origin_lat = ll[0];
        c->gps.origin_lon = ll[1];
        c->gps.origin_alt = ll[2];
        return TL_OK;
    }
    if (IS("bumpers", "source")) {
        c->have_bumpers = 1;
        if (strncmp(v, "socketcan:", 10) == 0) {
            c->bumpers.kind = TL_BUMPERS_SOCKETCAN;
            if (v[10] == '\0' || strlen(v + 10) >= 16)
                return bad(x, sec, key, "an interface name (can0)", v);
            snprintf(c->bumpers.source, sizeof c->bumpers.source, "%s", v + 10);
            return TL_OK;
        }
        if (strncmp(v, "candump:", 8) == 0) {
            c->bumpers.kind = TL_BUMPERS_CANDUMP;
            return path(x, sec, key, v + 8, c->bumpers.source, sizeof c->bumpers.source);
        }
        return bad(x, sec, key, "socketcan:IFACE or candump:PATH", v);
    }
    if (IS("bumpers", "layout")) {
        char why[200];
        tl_bumper_layout_default(&c->bumpers.layout);
        if (tl_bumper_layout_parse(v, &c->bumpers.layout, why, sizeof why) != TL_OK)
            return bad(x, sec, key, why, NULL);
        return TL_OK;
    }
    if (IS("bumpers", "filters"))
        return can_filters(x, v, &c->bumpers);
    if (IS("bumpers", "candump_time"))
        return either(x, sec, key, v, "shift", "as_is", &c->bumpers.candump_as_is);
    if (IS("sink", "costmap"))
        return dgram_source(x, sec, key, v, 0, c->sink_addr, sizeof c->sink_addr);
    if (IS("log", "path"))
        return path(x, sec, key, v, c->log_path, sizeof c->log_path);
    if (IS("log", "sync")) {
        size_t n = strlen(v);
        if (strcmp(v, "none") == 0) {
            c->sync = TL_SYNC_NONE;
        } else if (strcmp(v, "frame") == 0) {
            c->sync = TL_SYNC_FRAME;
        } else if (n > 3 && strcmp(v + n - 3, " ms") == 0) {
            char num[32];
            if (n - 3 >= sizeof num)
                return bad(x, sec, key, "none, frame or N ms", v);
            memcpy(num, v, n - 3);
            num[n - 3] = '\0';
            c->sync = TL_SYNC_INTERVAL;
            rc = u32v(x, sec, key, num, 3600000u, &c->sync_interval_ms);
            if (rc == TL_OK && c->sync_interval_ms == 0)
                return bad(x, sec, key, "an interval above 0 ms", v);
            return rc;
        } else {
            return bad(x, sec, key, "none, frame or N ms", v);
        }
        return TL_OK;
    }
    if (IS("log", "standard_messages"))
        return yesno(x, sec, key, v, &c->standard_messages);
    /* Coding a 1280 x 720 frame costs tens of ms of CPU: a vehicle
     * computer that cannot spare it at its frame rate records raw. */
    if (IS("log", "coding"))
        return either(x, sec, key, v, "lossless", "raw", &c->raw_frames);
    if (IS("run", "frames"))
        return u32v(x, sec, key, v, 4000000000u, &c->max_frames);
    if (IS("run", "duration_s"))
        return number(x, sec, key, v, 0, 1e7, &c->duration_s);
#undef IS
    return bad(x, sec, key, "no such key in this section", NULL);
}

static void trim(char **s, char **e)
{
    while (*s < *e && (**s == ' ' || **s == '\t'))
        (*s)++;
    while (*e > *s && ((*e)[-1] == ' ' || (*e)[-1] == '\t' || (*e)[-1] == '\r'))
        (*e)--;
}

int tl_run_config_parse(const char *text, size_t len, const char *origin, tl_run_config_t *c,
                        char *msg, size_t msg_len)
{
    static const char *const sections[] = {"camera", "range", "gps",  "bumpers",
                                           "sink",   "log",   "run",  "core"};
    tl_run_config_t work = *c;
    ctx_t x;
    char *copy, *core, *p, *end, sec[16] = "";
    size_t core_len = 0;
    const char *slash;
    int rc = TL_OK;
    if (!text || !c)
        return TL_ERR_NULL;
    memset(&x, 0, sizeof x);
    x.origin = origin ? origin : "vehicle config";
    x.msg = msg;
    x.msg_len = msg_len;
    slash = strrchr(x.origin, '/');
    if (slash && (size_t)(slash - x.origin) < sizeof x.dir)
        memcpy(x.dir, x.origin, (size_t)(slash - x.origin));
    copy = (char *)malloc(len + 1);
    core = (char *)malloc(len + 1);
    if (!copy || !core) {
        free(copy);
        free(core);
        return TL_ERR_NOMEM;
    }
    memcpy(copy, text, len);
    copy[len] = '\0';
    for (p = copy; rc == TL_OK && p <= copy + len; p = end + 1) {
        char *s, *e, *hash, *eq;
        end = strchr(p, '\n');
        if (!end)
            end = copy + len;
        x.line++;
        s = p;
        e = end;
        if (strcmp(sec, "core") == 0 && !(s < e && *s == '[')) {
            memcpy(core + core_len, s, (size_t)(e - s)); /* the core's parser reads it */
            core_len += (size_t)(e - s);
            core[core_len++] = '\n';
            continue;
        }
        core[core_len++] = '\n'; /* keeps the core's line numbers */
        hash = memchr(s, '#', (size_t)(e - s));
        if (hash)
            e = hash;
        trim(&s, &e);
        if (s == e)
            continue;
        if (*s == '[') {
            size_t i, n;
            if (e[-1] != ']' || (n = (size_t)(e - s - 2)) == 0 || n >= sizeof sec) {
                tl_msgf(msg, msg_len, "%s:%u: a section is [name]", x.origin, x.line);
                rc = TL_ERR_INPUT;
                break;
            }
            memcpy(sec, s + 1, n);
            sec[n] = '\0';
            for (i = 0; i < sizeof sections / sizeof sections[0]; i++)
                if (strcmp(sec, sections[i]) == 0)
                    break;
            if (i == sizeof sections / sizeof sections[0]) {
                tl_msgf(msg, msg_len, "%s:%u: unknown section [%s] (camera, range, gps, "
                        "bumpers, sink, log, run, core)", x.origin, x.line, sec);
                rc = TL_ERR_INPUT;
            }
            continue;
        }
        eq = memchr(s, '=', (size_t)(e - s));
        if (!eq || sec[0] == '\0') {
            tl_msgf(msg, msg_len, "%s:%u: %s", x.origin, x.line,
                    sec[0] ? "expected key = value" : "a setting before any [section]");
            rc = TL_ERR_INPUT;
            break;
        }
        {
            char *ks = s, *ke = eq, *vs = eq + 1, *ve = e;
            trim(&ks, &ke);
            trim(&vs, &ve);
            *ke = '\0';
            *ve = '\0';
            rc = set_key(&x, &work, sec, ks, vs);
        }
    }
    if (rc == TL_OK)
        rc = tl_config_parse(core, core_len, x.origin, &work.core, msg, msg_len);
    if (rc == TL_OK) {
        work.camera.width = work.core.image_width;
        work.camera.height = work.core.image_height;
        *c = work;
    }
    free(copy);
    free(core);
    return rc;
}

int tl_run_config_read(const char *path_, tl_run_config_t *c, char *msg, size_t msg_len)
{
    tl_read_opts_t ro;
    char *data = NULL;
    size_t len = 0;
    int rc;
    ro.max_bytes = 1u << 20;
    ro.allow_nul = 0;
    ro.what = "vehicle config";
    rc = tl_read_file(path_, &ro, &data, &len, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    rc = tl_run_config_parse(data, len, path_, c, msg, msg_len);
    free(data);
    return rc;
}
