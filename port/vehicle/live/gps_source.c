/*
 * GPS/INS poses from NMEA 0183 (nmea.h does the sentences, epochs and ENU
 * conversion; this file only feeds it): from a serial device (termios, raw,
 * the configured baud, reopened after an unplug: a USB receiver comes back
 * under the same /dev/serial/by-id name), from a UDP port, or from a file.
 *
 * Each epoch with a position is gated on fix quality, satellites and HDOP
 * and kept as a pose sample; the epoch in progress is kept too as soon as it
 * has a position (and replaced when it closes), so a frame need not wait for
 * the next epoch's first sentence. Samples are in one frame: a re-centre
 * shifts the older ones by the whole map extents it moved. Roll and pitch
 * come from $PASHR sentences (which the parser counts as ignored).
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include "travlearn/port.h"

#define KEEP 64                 /* pose samples kept */
#define ATT_KEEP 16

struct tl_gps {
    tl_gps_opts_t o;
    int fd;
    int unplugged;
    uint64_t next_open_ns;
    char line[TL_NMEA_MAX_LEN + 80];
    size_t line_len;
    int line_overflow;
    tl_nmea_stream_t stream;
    tl_nmea_origin_t origin;
    uint64_t arrival, prev_arrival;     /* of the last line, and the one before it */
    tl_pose_track_t track;
    uint32_t last_epoch;
    int last_provisional;
    int32_t rx, ry;                     /* re-centres so far */
    uint64_t att_t[ATT_KEEP];
    uint16_t att_roll[ATT_KEEP], att_pitch[ATT_KEEP];
    uint32_t n_att;
    tl_gps_stats_t st;
};

void tl_gps_opts_default(tl_gps_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->kind = TL_GPS_SERIAL;
    o->baud = 115200;
    o->min_quality = 1;
    o->max_hdop = 0;
    o->heading = TL_NMEA_HEADING_BEST;
    o->timeout_ms = 1000;
    o->reopen_ms = 500;
    o->recentre_m = TL_NMEA_RECENTRE_M;
}

static int baud_speed(uint32_t baud, speed_t *sp)
{
    static const struct {
        uint32_t baud;
        speed_t sp;
    } t[] = {{4800, B4800},     {9600, B9600},     {19200, B19200},   {38400, B38400},
             {57600, B57600},   {115200, B115200}, {230400, B230400}, {460800, B460800},
             {921600, B921600}};
    size_t i;
    for (i = 0; i < sizeof t / sizeof t[0]; i++) {
        if (t[i].baud == baud) {
            *sp = t[i].sp;
            return 1;
        }
    }
    return 0;
}

/* Open the serial device raw at the baud: no echo, no line editing, no
 * CR/LF translation (the framing is NMEA's), reads never block. */
static int serial_open(tl_gps_t *g, char *msg, size_t msg_len)
{
    struct termios tio;
    speed_t sp = B115200;
    int fd = open(g->o.source, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        tl_msgf(msg, msg_len, "gps: cannot open %s: %s", g->o.source, strerror(errno));
        return TL_ERR_IO;
    }
    if (tcgetattr(fd, &tio) != 0) {
        tl_msgf(msg, msg_len, "gps: %s is not a serial device: %s", g->o.source,
                strerror(errno));
        close(fd);
        return TL_ERR_IO;
    }
    cfmakeraw(&tio);
    tio.c_cflag |= (tcflag_t)(CLOCAL | CREAD);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    (void)baud_speed(g->o.baud, &sp);
    if (cfsetispeed(&tio, sp) != 0 || cfsetospeed(&tio, sp) != 0 ||
        tcsetattr(fd, TCSANOW, &tio) != 0) {
        tl_msgf(msg, msg_len, "gps: cannot set %s to %u baud raw: %s", g->o.source,
                (unsigned)g->o.baud, strerror(errno));
        close(fd);
        return TL_ERR_IO;
    }
    (void)tcflush(fd, TCIFLUSH); /* a half sentence from before is no use */
    g->fd = fd;
    g->line_len = 0;
    return TL_OK;
}

/* ---- pose samples ------------------------------------------------------- */

static int gate(tl_gps_t *g, const tl_nmea_fix_t *f, int count)
{
    if (!(f->valid & TL_NMEA_POS)) {
        if (count)
            g->st.no_position++;
        return 0;
    }
    if ((f->valid & TL_NMEA_QUALITY) && f->quality < g->o.min_quality) {
        if (count)
            g->st.gated_quality++;
        return 0;
    }
    if (g->o.min_satellites && (f->valid & TL_NMEA_SATS) && f->satellites < g->o.min_satellites) {
        if (count)
            g->st.gated_satellites++;
        return 0;
    }
    if (g->o.max_hdop > 0 && (f->valid & TL_NMEA_HDOP) && f->hdop > g->o.max_hdop) {
        if (count)
            g->st.gated_hdop++;
        return 0;
    }
    return 1;
}

static void add_sample(tl_gps_t *g, const tl_nmea_fix_t *f, uint64_t t_ns, int provisional)
{
    tl_nmea_pose_info_t info;
    tl_pose_t pose;
    tl_pose_sample_t s;
    size_t i;
    char err[160];
    if (!gate(g, f, !provisional))
        return;
    if (tl_nmea_to_pose(&g->origin, f, g->o.heading, &pose, &info, err, sizeof err) != TL_OK) {
        if (!provisional)
            g->st.conversion_errors++;
        return;
    }
    if (info.recentre_x || info.recentre_y) {
        /* Keep the samples in one frame: the new one's. */
        int64_t dx = (int64_t)info.recentre_x * TL_MAP_EXTENT_MM;
        int64_t dy = (int64_t)info.recentre_y * TL_MAP_EXTENT_MM;
        for (i = 0; i < g->track.n; i++) {
            g->track.s[i].x_mm = (int32_t)(g->track.s[i].x_mm - dx);
            g->track.s[i].y_mm = (int32_t)(g->track.s[i].y_mm - dy);
        }
        g->rx += info.recentre_x;
        g->ry += info.recentre_y;
    }
    s.t_ns = t_ns;
    s.x_mm = pose.x_mm;
    s.y_mm = pose.y_mm;
    s.z_mm = pose.z_mm;
    s.heading = pose.heading;
    if (g->track.n && g->last_epoch == f->epoch && g->last_provisional) {
        g->track.s[g->track.n - 1] = s;   /* the epoch, now complete */
    } else if (g->track.n && t_ns <= g->track.s[g->track.n - 1].t_ns) {
        return;                            /* times must increase */
    } else {
        if (g->track.n == KEEP) {
            memmove(g->track.s, g->track.s + 1, (KEEP - 1) * sizeof *g->track.s);
            g->track.n--;
        }
        if (tl_pose_track_add(&g->track, &s) != TL_OK)
            return;
    }
    g->last_epoch = f->epoch;
    g->last_provisional = provisional;
    if (!provisional)
        g->st.fixes++;
}

static uint64_t epoch_time(const tl_gps_t *g, const tl_nmea_fix_t *f, uint64_t arrival)
{
    if (g->o.utc_clock)
        return tl_nmea_fix_unix_ns(f);
    return arrival - (uint64_t)((int64_t)g->o.latency_ms * 1000000);
}

static void take_attitude(tl_gps_t *g, const char *line)
{
    tl_nmea_fix_t scratch;
    tl_nmea_result_t res;
    uint16_t roll, pitch;
    tl_nmea_fix_clear(&scratch);
    if (tl_nmea_parse_ex(line, &scratch, &res, NULL, 0) != TL_NMEA_IGNORED ||
        strcmp(res.address, "PASHR") != 0 || tl_nmea_pashr_attitude(line, &roll, &pitch) != 0)
        return;
    if (g->n_att == ATT_KEEP) {
        memmove(g->att_t, g->att_t + 1, (ATT_KEEP - 1) * sizeof g->att_t[0]);
        memmove(g->att_roll, g->att_roll + 1, (ATT_KEEP - 1) * sizeof g->att_roll[0]);
        memmove(g->att_pitch, g->att_pitch + 1, (ATT_KEEP - 1) * sizeof g->att_pitch[0]);
        g->n_att--;
    }
    g->att_t[g->n_att] = g->arrival;
    g->att_roll[g->n_att] = roll;
    g->att_pitch[g->n_att] = pitch;
    g->n_att++;
    g->st.attitudes++;
}

static void take_line(tl_gps_t *g, const char *line)
{
    tl_nmea_fix_t done;
    g->prev_arrival = g->arrival;
    g->arrival = tl_clock_ns();
    if (strncmp(line, "$PASHR", 6) == 0)
        take_attitude(g, line);
    if (tl_nmea_stream_line(&g->stream, line, &done, NULL, 0) == 1) {
        g->st.epochs++;
        add_sample(g, &done, epoch_time(g, &done, g->prev_arrival), 0);
    }
}

static void take_bytes(tl_gps_t *g, const char *b, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        char c = b[i];
        if (c == '\n' || c == '\r') {
            if (g->line_len && !g->line_overflow) {
                g->line[g->line_len] = '\0';
                take_line(g, g->line);
            } else if (g->line_overflow) {
                take_line(g, "$TOO-LONG"); /* counted as rejected */
            }
            g->line_len = 0;
            g->line_overflow = 0;
        } else if (g->line_len + 1 < sizeof g->line) {
            g->line[g->line_len++] = c;
        } else {
            g->line_overflow = 1;
        }
    }
}

/* The epoch in progress, once it has a position. */
static void take_provisional(tl_gps_t *g)
{
    const tl_nmea_fix_t *f = &g->stream.fix;
    if ((f->valid & TL_NMEA_POS) && (f->valid & TL_NMEA_TIME) &&
        !(g->track.n && g->last_epoch == f->epoch && !g->last_provisional))
        add_sample(g, f, epoch_time(g, f, g->arrival), 1);
}

static int load_file(tl_gps_t *g, char *msg, size_t msg_len)
{
    tl_nmea_track_t trk;
    int64_t shift = 0;
    size_t i;
    int rc;
    memset(&trk, 0, sizeof trk);
    rc = tl_nmea_track_read(g->o.source, &trk, &g->st.counts, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    if (trk.n == 0) {
        tl_msgf(msg, msg_len, "gps: %s has no dated fix with a position", g->o.source);
        tl_nmea_track_free(&trk);
        return TL_ERR_INPUT;
    }
    if (!g->o.utc_clock)
        shift = (int64_t)(tl_clock_ns() - trk.t_ns[0]);
    g->st.epochs = trk.epochs;
    for (i = 0; i < trk.n; i++) {
        trk.fix[i].epoch = (uint32_t)i + 1u;
        add_sample(g, &trk.fix[i], (uint64_t)((int64_t)trk.t_ns[i] + shift), 0);
    }
    tl_nmea_track_free(&trk);
    return TL_OK;
}

int tl_gps_open(tl_gps_t **out, const tl_gps_opts_t *o, char *msg, size_t msg_len)
{
    tl_gps_t *g;
    speed_t sp;
    int rc = TL_OK;
    if (!out || !o)
        return TL_ERR_NULL;
    *out = NULL;
    if (o->kind == TL_GPS_SERIAL && !baud_speed(o->baud, &sp)) {
        tl_msgf(msg, msg_len, "gps: %u is not a serial rate (4800, 9600, ... 115200 ... 921600)",
                (unsigned)o->baud);
        return TL_ERR_INPUT;
    }
    g = (tl_gps_t *)calloc(1, sizeof *g);
    if (!g)
        return TL_ERR_NOMEM;
    g->o = *o;
    g->fd = -1;
    tl_nmea_stream_init(&g->stream);
    tl_nmea_origin_clear(&g->origin);
    if (o->recentre_m > 0)
        g->origin.recentre_m = o->recentre_m;
    if (o->have_origin)
        rc = tl_nmea_origin_set(&g->origin, o->origin_lat, o->origin_lon, o->origin_alt, 1, msg,
                                msg_len);
    if (rc == TL_OK) {
        if (o->kind == TL_GPS_SERIAL) {
            rc = serial_open(g, msg, msg_len);
        } else if (o->kind == TL_GPS_UDP) {
            tl_dgram_addr_t a;
            char addr[300];
            snprintf(addr, sizeof addr, "udp:%s", o->source);
            rc = tl_dgram_parse(addr, 1, &a, msg, msg_len);
            if (rc == TL_OK && (g->fd = tl_dgram_bind(&a, msg, msg_len)) < 0)
                rc = TL_ERR_IO;
        } else {
            rc = load_file(g, msg, msg_len);
        }
    }
    if (rc != TL_OK) {
        tl_gps_close(g);
        return rc;
    }
    *out = g;
    return TL_OK;
}

int tl_gps_poll(tl_gps_t *g, uint64_t now_ns, char *msg, size_t msg_len)
{
    char buf[4096];
    int changed = 0;
    if (!g)
        return TL_ERR_NULL;
    if (g->o.kind == TL_GPS_FILE)
        return 0;
    if (g->o.kind == TL_GPS_SERIAL && g->fd < 0) {
        char why[200];
        if (now_ns < g->next_open_ns)
            return 0;
        if (serial_open(g, why, sizeof why) != TL_OK) {
            g->next_open_ns = now_ns + (uint64_t)g->o.reopen_ms * 1000000u;
            return 0;
        }
        g->unplugged = 0;
        g->st.reconnects++;
        tl_msgf(msg, msg_len, "gps: %s is back", g->o.source);
        changed = 1;
    }
    for (;;) {
        ssize_t n;
        if (g->o.kind == TL_GPS_SERIAL) {
            struct pollfd p;
            p.fd = g->fd;
            p.events = POLLIN;
            p.revents = 0;
            int hup = poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL));
            n = read(g->fd, buf, sizeof buf);
            /* A hang-up reads as end of file (a pty) or EIO (USB serial). */
            if (hup && n <= 0)
                goto unplug;
        } else {
            n = recv(g->fd, buf, sizeof buf, 0);
        }
        if (n > 0) {
            take_bytes(g, buf, (size_t)n);
            if (g->o.kind == TL_GPS_UDP)
                take_bytes(g, "\n", 1); /* a datagram ends its last line */
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK)
            break;
        if (g->o.kind != TL_GPS_SERIAL) {
            tl_msgf(msg, msg_len, "gps: udp %s: %s", g->o.source, strerror(errno));
            return TL_ERR_IO;
        }
        goto unplug;
    }
    take_provisional(g);
    return changed;
unplug:
    close(g->fd);
    g->fd = -1;
    g->unplugged = 1;
    g->line_len = 0;
    g->st.unplugs++;
    g->next_open_ns = now_ns + (uint64_t)g->o.reopen_ms * 1000000u;
    tl_msgf(msg, msg_len, "gps: %s unplugged (hang-up); reopening every %u ms", g->o.source,
            (unsigned)g->o.reopen_ms);
    return 1;
}

int tl_gps_has_after(const tl_gps_t *g, uint64_t t_ns)
{
    return g && g->track.n && g->track.s[g->track.n - 1].t_ns >= t_ns;
}

int tl_gps_pose_at(tl_gps_t *g, uint64_t t_ns, tl_gps_pose_t *out, char *msg, size_t msg_len)
{
    uint64_t gap = 0, last;
    uint32_t i, best = 0;
    if (!g || !out)
        return TL_ERR_NULL;
    memset(out, 0, sizeof *out);
    if (g->track.n == 0) {
        tl_msgf(msg, msg_len, "no good fix yet from %s", g->o.source);
        return 0;
    }
    last = g->track.s[g->track.n - 1].t_ns;
    if (t_ns > last && t_ns - last > (uint64_t)g->o.timeout_ms * 1000000u) {
        tl_msgf(msg, msg_len, "no good fix from %s for %.1f s", g->o.source,
                (double)(t_ns - last) / 1e9);
        return 0;
    }
    if (tl_pose_track_at(&g->track, t_ns, TL_POSE_LINEAR, &out->pose, &gap) != TL_OK)
        return 0;
    out->t_ns = t_ns;
    out->recentres_x = g->rx;
    out->recentres_y = g->ry;
    out->interpolated = g->track.n > 1 && t_ns >= g->track.s[0].t_ns && t_ns <= last;
    for (i = 0; i < g->n_att; i++) {
        uint64_t d = g->att_t[i] > t_ns ? g->att_t[i] - t_ns : t_ns - g->att_t[i];
        uint64_t db = g->att_t[best] > t_ns ? g->att_t[best] - t_ns : t_ns - g->att_t[best];
        if (d < db)
            best = i;
    }
    if (g->n_att) {
        uint64_t d = g->att_t[best] > t_ns ? g->att_t[best] - t_ns : t_ns - g->att_t[best];
        if (d <= (uint64_t)g->o.timeout_ms * 1000000u) {
            out->has_attitude = 1;
            out->roll = g->att_roll[best];
            out->pitch = g->att_pitch[best];
        }
    }
    return 1;
}

int tl_gps_fd(const tl_gps_t *g) { return g ? g->fd : -1; }

const tl_gps_stats_t *tl_gps_stats(const tl_gps_t *g)
{
    tl_gps_t *m = (tl_gps_t *)(uintptr_t)g;
    if (!g)
        return NULL;
    if (g->o.kind != TL_GPS_FILE)
        m->st.counts = g->stream.counts;
    return &g->st;
}

void tl_gps_close(tl_gps_t *g)
{
    if (!g)
        return;
    if (g->fd >= 0)
        close(g->fd);
    tl_pose_track_free(&g->track);
    free(g);
}

/* $PASHR,hhmmss.ss,HHH.HH,T,RRR.RR,PPP.PP,...: roll (positive: port side
 * up, so right side down as REP-103) and pitch (positive: bow up, so the
 * opposite of REP-103's pitch). */
int tl_nmea_pashr_attitude(const char *line, uint16_t *roll, uint16_t *pitch)
{
    const char *f[6];
    size_t len[6];
    const char *p = line;
    double r, pt;
    int i;
    for (i = 0; i < 6; i++) {
        const char *c = strchr(p, ',');
        if (!c)
            return TL_ERR_FORMAT;
        f[i] = c + 1;
        p = c + 1;
    }
    for (i = 0; i < 6; i++) {
        const char *e = f[i];
        while (*e && *e != ',' && *e != '*')
            e++;
        len[i] = (size_t)(e - f[i]);
    }
    /* f[0] time, f[1] heading, f[2] 'T', f[3] roll, f[4] pitch */
    if (tl_parse_double(f[3], len[3], &r) != TL_OK || tl_parse_double(f[4], len[4], &pt) != TL_OK)
        return TL_ERR_FORMAT;
    *roll = tl_deg_to_angle(r);
    *pitch = tl_deg_to_angle(-pt);
    return 0;
}
