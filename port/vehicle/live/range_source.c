/*
 * Labelled range points from an external stereo obstacle detector (the
 * LAGR split: the detector labels, the learner learns), as datagrams on a
 * Unix or UDP socket, or from a file of the same datagrams (the twin for
 * tests). The wire format is in run.h and docs/vehicle.md.
 *
 * Sets are assembled from their parts as they arrive; a few sets are kept
 * so that the loop can take the one that belongs to a camera frame.
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "travlearn/port.h"

#define SLOTS 4
#define MAX_DGRAM (TL_VPOINT_HEADER_BYTES + TL_VPOINT_BYTES * 3276u)

typedef struct {
    int used, complete, taken;
    uint64_t t_ns;
    uint32_t set, total, got;
    uint16_t parts;
    uint8_t seen[256];          /* parts received (at most 256 parts a set) */
    tl_vpoint_t *pts;
} slot_t;

struct tl_range_rx {
    int fd;
    char path[108];             /* unix socket to remove at close */
    uint8_t *file;              /* the file twin */
    size_t file_len, file_pos;
    int64_t file_shift;         /* added to the file's times */
    int file_started;
    slot_t slot[SLOTS];
    uint8_t buf[MAX_DGRAM];
    tl_vpoint_t *pattern;       /* "pattern": the same set at every frame */
    uint32_t n_pattern;
    tl_range_stats_t st;
};

size_t tl_vpoint_encode(uint8_t *buf, size_t cap, uint64_t t_ns, uint32_t set, uint16_t part,
                        uint16_t parts, uint32_t total, const tl_vpoint_t *pts, uint32_t n)
{
    size_t len = TL_VPOINT_HEADER_BYTES + (size_t)n * TL_VPOINT_BYTES, i;
    uint8_t *p;
    if (!buf || len > cap || (n && !pts))
        return 0;
    memcpy(buf, "TLPT", 4);
    tl_put_le(buf + 4, 1, 2);
    tl_put_le(buf + 6, 0, 2);
    tl_put_le(buf + 8, t_ns, 8);
    tl_put_le(buf + 16, set, 4);
    tl_put_le(buf + 20, part, 2);
    tl_put_le(buf + 22, parts, 2);
    tl_put_le(buf + 24, n, 4);
    tl_put_le(buf + 28, total, 4);
    for (i = 0, p = buf + TL_VPOINT_HEADER_BYTES; i < n; i++, p += TL_VPOINT_BYTES) {
        tl_put_le(p, (uint32_t)pts[i].x_mm, 4);
        tl_put_le(p + 4, (uint32_t)pts[i].y_mm, 4);
        tl_put_le(p + 8, (uint32_t)pts[i].z_mm, 4);
        tl_put_le(p + 12, pts[i].u, 2);
        tl_put_le(p + 14, pts[i].v, 2);
        p[16] = pts[i].label;
        p[17] = p[18] = p[19] = 0;
    }
    return len;
}

int tl_vpoint_send(const char *addr, uint64_t t_ns, uint32_t set, const tl_vpoint_t *pts,
                   uint32_t n, char *msg, size_t msg_len)
{
    tl_dgram_addr_t a;
    uint32_t parts = n == 0 ? 1u : (n + TL_VPOINT_PER_DATAGRAM - 1u) / TL_VPOINT_PER_DATAGRAM, i;
    size_t cap = TL_VPOINT_HEADER_BYTES + TL_VPOINT_PER_DATAGRAM * TL_VPOINT_BYTES;
    uint8_t *buf;
    int fd, rc = TL_OK;
    if (parts > 256u) {
        tl_msgf(msg, msg_len, "a set of %u points needs more than 256 datagrams", (unsigned)n);
        return TL_ERR_INPUT;
    }
    rc = tl_dgram_parse(addr, 0, &a, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    fd = tl_dgram_connect(&a, msg, msg_len);
    if (fd < 0)
        return TL_ERR_IO;
    buf = (uint8_t *)malloc(cap);
    if (!buf) {
        close(fd);
        return TL_ERR_NOMEM;
    }
    for (i = 0; i < parts && rc == TL_OK; i++) {
        uint32_t first = i * TL_VPOINT_PER_DATAGRAM;
        uint32_t k = n - first < TL_VPOINT_PER_DATAGRAM ? n - first : TL_VPOINT_PER_DATAGRAM;
        size_t len = tl_vpoint_encode(buf, cap, t_ns, set, (uint16_t)i, (uint16_t)parts, n,
                                      pts + first, k);
        if (send(fd, buf, len, 0) != (ssize_t)len) {
            tl_msgf(msg, msg_len, "%s: send failed: %s", addr, strerror(errno));
            rc = TL_ERR_IO;
        }
    }
    free(buf);
    close(fd);
    return rc;
}

uint32_t tl_vpoint_pattern(const tl_config_t *cfg, uint32_t step, tl_vpoint_t *pts, uint32_t cap)
{
    double fx = cfg->fx_milli / 1000.0, fy = cfg->fy_milli / 1000.0;
    double cx = cfg->cx_milli / 1000.0, cy = cfg->cy_milli / 1000.0;
    double sp = tl_sin_q16(cfg->cam_pitch) / 65536.0, cp = tl_cos_q16(cfg->cam_pitch) / 65536.0;
    uint32_t u, v, n = 0;
    if (step == 0)
        step = 1;
    for (v = 0; v < cfg->image_height; v += step) {
        for (u = 0; u < cfg->image_width && n < cap; u += step) {
            double xr = ((double)u - cx) / fx, yd = ((double)v - cy) / fy;
            double down = sp + yd * cp, t;
            int obstacle = u >= cfg->image_width - cfg->image_width / 4u;
            if (down <= 0.02)
                continue;
            t = cfg->cam_height_mm / down;
            if (t * (cp - yd * sp) > 30000.0)
                continue;
            pts[n].x_mm = cfg->cam_forward_mm + (int32_t)(t * (cp - yd * sp));
            pts[n].y_mm = cfg->cam_left_mm - (int32_t)(t * xr);
            pts[n].z_mm = obstacle ? 400 : 0;
            pts[n].u = (uint16_t)u;
            pts[n].v = (uint16_t)v;
            pts[n].label = (uint8_t)(obstacle ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND);
            n++;
        }
    }
    return n;
}

int tl_range_rx_open(tl_range_rx_t **out, const char *addr, const tl_config_t *cfg, char *msg,
                     size_t msg_len)
{
    tl_range_rx_t *r;
    if (!out || !addr)
        return TL_ERR_NULL;
    *out = NULL;
    r = (tl_range_rx_t *)calloc(1, sizeof *r);
    if (!r)
        return TL_ERR_NOMEM;
    r->fd = -1;
    if (strncmp(addr, "pattern", 7) == 0 && (addr[7] == '\0' || addr[7] == ':')) {
        uint32_t step = addr[7] == ':' ? (uint32_t)strtoul(addr + 8, NULL, 10) : 2u;
        uint32_t cap;
        if (!cfg) {
            free(r);
            tl_msgf(msg, msg_len, "range: a point pattern needs the camera's config");
            return TL_ERR_NULL;
        }
        cap = (uint32_t)cfg->image_width * cfg->image_height;
        r->pattern = (tl_vpoint_t *)malloc((cap ? cap : 1u) * sizeof *r->pattern);
        if (!r->pattern) {
            free(r);
            return TL_ERR_NOMEM;
        }
        r->n_pattern = tl_vpoint_pattern(cfg, step, r->pattern, cap);
        *out = r;
        return TL_OK;
    }
    if (strncmp(addr, "file:", 5) == 0) {
        tl_read_opts_t ro;
        char *data = NULL;
        int rc;
        ro.max_bytes = (size_t)1 << 30;
        ro.allow_nul = 1;
        ro.what = "point datagram file";
        rc = tl_read_file(addr + 5, &ro, &data, &r->file_len, msg, msg_len);
        if (rc != TL_OK) {
            free(r);
            return rc;
        }
        r->file = (uint8_t *)data;
    } else {
        tl_dgram_addr_t a;
        int rc = tl_dgram_parse(addr, 1, &a, msg, msg_len);
        if (rc != TL_OK) {
            free(r);
            return rc;
        }
        r->fd = tl_dgram_bind(&a, msg, msg_len);
        if (r->fd < 0) {
            free(r);
            return TL_ERR_IO;
        }
        if (a.is_unix)
            memcpy(r->path, a.path, sizeof r->path);
    }
    *out = r;
    return TL_OK;
}

static void bad(tl_range_rx_t *r, const char *why)
{
    if (r->st.bad++ == 0)
        snprintf(r->st.first_bad, sizeof r->st.first_bad, "%s", why);
}

static slot_t *slot_for(tl_range_rx_t *r, uint32_t set, uint64_t t_ns)
{
    slot_t *s, *oldest = &r->slot[0];
    int i;
    for (i = 0; i < SLOTS; i++) {
        s = &r->slot[i];
        if (s->used && s->set == set && s->t_ns == t_ns)
            return s;
    }
    for (i = 0; i < SLOTS; i++) {
        s = &r->slot[i];
        if (!s->used)
            return s;
        if (s->t_ns < oldest->t_ns)
            oldest = s;
    }
    if (!oldest->complete)
        r->st.incomplete++;
    else if (!oldest->taken)
        r->st.stale++;
    return oldest;
}

/* One datagram into its set. */
static void take_dgram(tl_range_rx_t *r, const uint8_t *b, size_t len)
{
    uint64_t t_ns;
    uint32_t set, n, total, i;
    uint16_t part, parts;
    slot_t *s;
    r->st.datagrams++;
    if (len < TL_VPOINT_HEADER_BYTES || memcmp(b, "TLPT", 4) != 0) {
        bad(r, "not a point datagram (no \"TLPT\" header)");
        return;
    }
    if (tl_get_le(b + 4, 2) != 1) {
        bad(r, "point datagram version is not 1");
        return;
    }
    t_ns = tl_get_le(b + 8, 8);
    set = (uint32_t)tl_get_le(b + 16, 4);
    part = (uint16_t)tl_get_le(b + 20, 2);
    parts = (uint16_t)tl_get_le(b + 22, 2);
    n = (uint32_t)tl_get_le(b + 24, 4);
    total = (uint32_t)tl_get_le(b + 28, 4);
    if (len != TL_VPOINT_HEADER_BYTES + (size_t)n * TL_VPOINT_BYTES || parts == 0 ||
        parts > 256 || part >= parts || total > TL_VPOINT_SET_MAX) {
        bad(r, "point datagram: its length, parts or count do not agree");
        return;
    }
    t_ns = (uint64_t)((int64_t)t_ns + r->file_shift);
    s = slot_for(r, set, t_ns);
    if (!s->used || s->set != set || s->t_ns != t_ns) {
        tl_vpoint_t *keep = s->pts;
        memset(s, 0, sizeof *s);
        s->pts = (tl_vpoint_t *)realloc(keep, (total ? total : 1u) * sizeof *s->pts);
        if (!s->pts) {
            bad(r, "out of memory for a point set");
            return;
        }
        s->used = 1;
        s->set = set;
        s->t_ns = t_ns;
        s->total = total;
        s->parts = parts;
    }
    if (s->parts != parts || s->total != total || s->seen[part] ||
        (uint64_t)part * TL_VPOINT_PER_DATAGRAM + n > total) {
        bad(r, "point datagram: a part repeats or does not fit its set");
        return;
    }
    for (i = 0; i < n; i++) {
        const uint8_t *p = b + TL_VPOINT_HEADER_BYTES + (size_t)i * TL_VPOINT_BYTES;
        tl_vpoint_t *q = &s->pts[(size_t)part * TL_VPOINT_PER_DATAGRAM + i];
        memset(q, 0, sizeof *q); /* padding too: sets compare whole */
        q->x_mm = (int32_t)(uint32_t)tl_get_le(p, 4);
        q->y_mm = (int32_t)(uint32_t)tl_get_le(p + 4, 4);
        q->z_mm = (int32_t)(uint32_t)tl_get_le(p + 8, 4);
        q->u = (uint16_t)tl_get_le(p + 12, 2);
        q->v = (uint16_t)tl_get_le(p + 14, 2);
        q->label = p[16];
    }
    s->seen[part] = 1;
    s->got += n;
    if (s->got == s->total) {
        uint16_t k;
        int all = 1;
        for (k = 0; k < s->parts; k++)
            all &= s->seen[k];
        if (all && !s->complete) {
            s->complete = 1;
            r->st.sets++;
        }
    }
}

int tl_range_rx_poll(tl_range_rx_t *r, uint64_t now_ns, char *msg, size_t msg_len)
{
    if (!r)
        return TL_ERR_NULL;
    if (r->pattern)
        return TL_OK;
    if (r->file) {
        /* The twin: every datagram whose (shifted) time has come. */
        while (r->file_pos + TL_VPOINT_HEADER_BYTES <= r->file_len) {
            const uint8_t *b = r->file + r->file_pos;
            uint64_t t = tl_get_le(b + 8, 8);
            size_t len = TL_VPOINT_HEADER_BYTES + (size_t)tl_get_le(b + 24, 4) * TL_VPOINT_BYTES;
            if (!r->file_started) {
                r->file_shift = (int64_t)(now_ns - t);
                r->file_started = 1;
            }
            if ((int64_t)t + r->file_shift > (int64_t)now_ns)
                break;
            if (memcmp(b, "TLPT", 4) != 0 || len > r->file_len - r->file_pos) {
                bad(r, "point file: a damaged datagram; the rest of the file is skipped");
                r->file_pos = r->file_len;
                break;
            }
            take_dgram(r, b, len);
            r->file_pos += len;
        }
        return TL_OK;
    }
    for (;;) {
        ssize_t got = recv(r->fd, r->buf, sizeof r->buf, MSG_TRUNC);
        if (got < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK)
                return TL_OK;
            if (errno == EINTR)
                continue;
            tl_msgf(msg, msg_len, "point socket: %s", strerror(errno));
            return TL_ERR_IO;
        }
        if ((size_t)got > sizeof r->buf) {
            r->st.datagrams++;
            bad(r, "point datagram larger than 3276 points");
            continue;
        }
        take_dgram(r, r->buf, (size_t)got);
    }
}

int tl_range_rx_take(tl_range_rx_t *r, uint64_t t_ns, uint64_t lead_ns, uint64_t max_age_ns,
                     const tl_vpoint_t **pts, uint32_t *n, uint64_t *set_t_ns)
{
    slot_t *best = NULL;
    int i;
    if (r->pattern) {
        r->st.sets++;
        r->st.used++;
        *pts = r->pattern;
        *n = r->n_pattern;
        *set_t_ns = t_ns;
        return 1;
    }
    for (i = 0; i < SLOTS; i++) {
        slot_t *s = &r->slot[i];
        if (!s->used || !s->complete || s->taken || s->t_ns > t_ns + lead_ns)
            continue;
        if (!best || s->t_ns > best->t_ns)
            best = s;
    }
    /* Sets older than the one taken can never be taken now. */
    for (i = 0; i < SLOTS; i++) {
        slot_t *s = &r->slot[i];
        if (best && s != best && s->used && s->complete && !s->taken && s->t_ns < best->t_ns) {
            s->taken = 1;
            r->st.stale++;
        }
    }
    if (!best || (t_ns > best->t_ns && t_ns - best->t_ns > max_age_ns)) {
        if (best) {
            best->taken = 1;
            r->st.stale++;
        }
        return 0;
    }
    best->taken = 1;
    r->st.used++;
    *pts = best->pts;
    *n = best->total;
    *set_t_ns = best->t_ns;
    return 1;
}

int tl_range_rx_fd(const tl_range_rx_t *r) { return r ? r->fd : -1; }

void tl_range_rx_stats(const tl_range_rx_t *r, tl_range_stats_t *st)
{
    if (st)
        memset(st, 0, sizeof *st);
    if (r && st)
        *st = r->st;
}

void tl_range_rx_close(tl_range_rx_t *r)
{
    int i;
    if (!r)
        return;
    if (r->fd >= 0)
        close(r->fd);
    if (r->path[0])
        (void)unlink(r->path);
    for (i = 0; i < SLOTS; i++)
        free(r->slot[i].pts);
    free(r->file);
    free(r->pattern);
    free(r);
}
