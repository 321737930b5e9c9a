/*
 * The vehicle loop (tl_run): per camera frame, gather the range, the pose
 * and the bumper events up to the frame's time, step the core, hand the
 * cost grid to the controller (callback and sink), record the frame.
 *
 * Order within a frame: the controller gets the grid before the frame is
 * written, so logging never delays a plan; the frame is then written as
 * one chunk and flushed to the OS before the next capture (a kill loses at
 * most the frame in flight; fdatasync as the config says).
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "travlearn/port.h"

#define MAX_CAN 64u
#define MAX_BUMPS 64u

typedef struct {
    const tl_run_config_t *cfg;
    const tl_run_hooks_t *hooks;
    tl_camera_t *cam;
    tl_capture_t *depth;
    tl_img_t depth_img;
    tl_range_rx_t *range;
    tl_gps_t *gps;
    tl_bumpers_t *bumpers;
    tl_sink_t *sink;
    tl_log_writer_t *log;
    int sync_fd;
    uint64_t last_sync_ns;
    tl_point_t *pts;
    uint32_t pts_cap;
    tl_can_frame_t can[MAX_CAN];
    tl_bump_t bumps[MAX_BUMPS];
    int have_pose, pose_ok;
    tl_gps_pose_t last_pose;
    int32_t stepped_rx, stepped_ry;
    uint64_t *lat, *pub, *step, *wait;
    size_t n_samples, cap_samples;
    double outside_sum;
    char msg[512];
} loop_t;

static void event(loop_t *L, const char *fmt, const char *a)
{
    char line[640];
    snprintf(line, sizeof line, fmt, a);
    if (L->hooks && L->hooks->on_event)
        L->hooks->on_event(L->hooks->ctx, line);
}

static int stop_requested(const loop_t *L)
{
    return L->hooks && L->hooks->stop && *L->hooks->stop;
}

static void poll_sources(loop_t *L, uint64_t now)
{
    char m[400];
    m[0] = '\0';
    if (L->gps && tl_gps_poll(L->gps, now, m, sizeof m) != 0 && m[0])
        event(L, "%s", m);
    if (L->bumpers && tl_bumpers_poll(L->bumpers, now, m, sizeof m) < 0)
        event(L, "bumpers: %s", m);
    if (L->range && tl_range_rx_poll(L->range, now, m, sizeof m) < 0)
        event(L, "range: %s", m);
}

/* Wait (poll on the GPS, bounded) for a fix at or after t, so that the pose
 * at t is interpolated rather than held. */
static uint64_t wait_for_fix(loop_t *L, uint64_t t)
{
    uint64_t start = tl_clock_ns(), until = t + (uint64_t)L->cfg->gps_wait_ms * 1000000u, now;
    if (!L->gps || L->cfg->gps.kind == TL_GPS_FILE)
        return 0;
    for (now = start; !tl_gps_has_after(L->gps, t) && now < until && !stop_requested(L);) {
        struct pollfd p;
        int64_t ms = (int64_t)((until - now) / 1000000u) + 1;
        p.fd = tl_gps_fd(L->gps);
        p.events = POLLIN;
        if (p.fd >= 0)
            (void)poll(&p, 1, (int)(ms > 20 ? 20 : ms));
        else
            tl_sleep_ns(5000000u);
        now = tl_clock_ns();
        poll_sources(L, now);
    }
    return tl_clock_ns() - start;
}

/* Vehicle-frame points into the world at the pose (flat: heading only). */
static uint32_t place_points(loop_t *L, const tl_vpoint_t *vp, uint32_t n, const tl_pose_t *pose)
{
    int64_t c = tl_cos_q16(pose->heading), s = tl_sin_q16(pose->heading);
    uint32_t i;
    if (n > L->pts_cap) {
        tl_point_t *p = (tl_point_t *)realloc(L->pts, n * sizeof *p);
        if (!p)
            return 0;
        L->pts = p;
        L->pts_cap = n;
    }
    for (i = 0; i < n; i++) {
        tl_point_t *q = &L->pts[i];
        int64_t x = vp[i].x_mm, y = vp[i].y_mm;
        memset(q, 0, sizeof *q);
        q->x_mm = (int32_t)(pose->x_mm + ((x * c - y * s) >> 16));
        q->y_mm = (int32_t)(pose->y_mm + ((x * s + y * c) >> 16));
        q->z_mm = pose->z_mm + vp[i].z_mm;
        q->u = vp[i].u;
        q->v = vp[i].v;
        q->label = vp[i].label;
    }
    return n;
}

static int open_all(loop_t *L, char *msg, size_t msg_len)
{
    const tl_run_config_t *c = L->cfg;
    int rc = tl_camera_open(&L->cam, &c->camera, msg, msg_len);
    if (rc == TL_OK && c->range == TL_RANGE_POINTS)
        rc = tl_range_rx_open(&L->range, c->points_addr, &c->core, msg, msg_len);
    if (rc == TL_OK && c->range == TL_RANGE_DEPTH) {
        tl_capture_opts_t co;
        if (!L->hooks || !L->hooks->depth_to_points) {
            tl_msgf(msg, msg_len, "range: depth needs a depth_to_points function");
            return TL_ERR_INPUT;
        }
        memset(&co, 0, sizeof co);
        co.kind = c->depth_kind;
        co.source = c->depth_source;
        co.width = c->core.image_width;
        co.height = c->core.image_height;
        co.channels = 1;
        co.depth_bytes = 2;
        rc = tl_capture_open(&L->depth, &co, msg, msg_len);
    }
    if (rc == TL_OK && c->have_gps)
        rc = tl_gps_open(&L->gps, &c->gps, msg, msg_len);
    if (rc == TL_OK && c->have_bumpers)
        rc = tl_bumpers_open(&L->bumpers, &c->bumpers, msg, msg_len);
    if (rc == TL_OK && c->sink_addr[0])
        rc = tl_sink_open(&L->sink, c->sink_addr, msg, msg_len);
    if (rc == TL_OK && c->log_path[0]) {
        tl_log_writer_opts_t wo;
        tl_log_meta_t meta;
        memset(&wo, 0, sizeof wo);
        memset(&meta, 0, sizeof meta);
        wo.fsync_each_frame = c->sync == TL_SYNC_FRAME;
        wo.in_place = 1;
        /* Log format 3 holds each input once, coded; the copies of image and
         * points for viewers would add them again uncoded. */
        wo.standard_copies = c->standard_messages;
        wo.raw_frames = c->raw_frames;
        wo.attitude = c->have_gps; /* roll and pitch, where the INS sends them */
        meta.source = "travlearn run";
        /* A live log is written in place: a half-written file is a
         * truncated log the reader recovers, which a temporary file that
         * never got renamed would not be. */
        rc = tl_log_writer_open(&L->log, c->log_path, &c->core, &meta, &wo);
        if (rc != TL_OK)
            tl_msgf(msg, msg_len, "%s", tl_log_writer_error(L->log));
        else if (c->sync == TL_SYNC_INTERVAL)
            L->sync_fd = open(c->log_path, O_RDONLY);
    }
    return rc;
}

static void close_all(loop_t *L, tl_run_stats_t *st)
{
    if (L->gps)
        st->gps = *tl_gps_stats(L->gps);
    tl_bumpers_stats(L->bumpers, &st->bumpers);
    tl_range_rx_stats(L->range, &st->points);
    tl_camera_close(L->cam);
    tl_capture_close(L->depth);
    tl_range_rx_close(L->range);
    tl_gps_close(L->gps);
    tl_bumpers_close(L->bumpers);
    tl_sink_close(L->sink);
    if (L->sync_fd > 0)
        close(L->sync_fd);
    free(L->pts);
}

static int grow(uint64_t **a, size_t cap)
{
    uint64_t *p = (uint64_t *)realloc(*a, cap * sizeof *p);
    if (!p)
        return 0;
    *a = p;
    return 1;
}

static int keep_sample(loop_t *L, uint64_t lat, uint64_t pub, uint64_t step, uint64_t wait)
{
    if (L->n_samples == L->cap_samples) {
        size_t cap = L->cap_samples ? 2 * L->cap_samples : 1024;
        if (!grow(&L->lat, cap) || !grow(&L->pub, cap) || !grow(&L->step, cap) ||
            !grow(&L->wait, cap))
            return TL_ERR_NOMEM;
        L->cap_samples = cap;
    }
    L->lat[L->n_samples] = lat;
    L->pub[L->n_samples] = pub;
    L->step[L->n_samples] = step;
    L->wait[L->n_samples] = wait;
    L->n_samples++;
    return TL_OK;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static void summarise(loop_t *L, tl_run_stats_t *st)
{
    size_t n = L->n_samples;
    if (n == 0)
        return;
    qsort(L->lat, n, sizeof *L->lat, cmp_u64);
    qsort(L->pub, n, sizeof *L->pub, cmp_u64);
    qsort(L->step, n, sizeof *L->step, cmp_u64);
    qsort(L->wait, n, sizeof *L->wait, cmp_u64);
    st->latency_median_ns = L->lat[n / 2];
    st->latency_max_ns = L->lat[n - 1];
    st->publish_median_ns = L->pub[n / 2];
    st->publish_max_ns = L->pub[n - 1];
    st->step_median_ns = L->step[n / 2];
    st->step_max_ns = L->step[n - 1];
    st->wait_median_ns = L->wait[n / 2];
    st->outside_step_share = L->outside_sum / (double)n;
}

/* One frame after its capture. */
static int one_frame(loop_t *L, tl_state_t *state, tl_output_t *out, const tl_image_t *img,
                     uint64_t t, tl_run_stats_t *st)
{
    const tl_run_config_t *c = L->cfg;
    tl_frame_t f;
    tl_gps_pose_t gp;
    tl_step_digest_t d;
    uint32_t flags = 0, n_can = 0, n_bumps = 0;
    uint64_t work0 = tl_clock_ns(), wait_ns, s0, s1, done, published, from;
    char why[300];
    int rc, have = 0;

    memset(&gp, 0, sizeof gp);
    poll_sources(L, work0);
    wait_ns = wait_for_fix(L, t);
    memset(&f, 0, sizeof f);
    f.t_ns = t;
    f.image = *img;
    why[0] = '\0';
    if (L->gps)
        have = tl_gps_pose_at(L->gps, t, &gp, why, sizeof why) == 1;
    if (have) {
        if (!L->pose_ok && L->have_pose)
            event(L, "gps: pose back: %s", "learning again");
        L->pose_ok = 1;
        L->have_pose = 1;
        L->last_pose = gp;
        f.pose = gp.pose;
        f.recentre_x = gp.recentres_x - L->stepped_rx;
        f.recentre_y = gp.recentres_y - L->stepped_ry;
        L->stepped_rx = gp.recentres_x;
        L->stepped_ry = gp.recentres_y;
        if (gp.interpolated)
            st->interpolated++;
        else
            st->held++;
    } else if (L->gps) {
        /* No pose: classify with the last pose held, learn nothing (no
         * points, no bumps: a hit could not be placed). */
        if (L->pose_ok || st->frames == 0)
            event(L, "gps: no pose (%s): classifying without learning", why);
        L->pose_ok = 0;
        flags |= TL_RUN_POSE_STALE;
        f.pose = L->last_pose.pose;
        st->no_pose++;
    }
    if (L->bumpers) {
        tl_bumpers_take(L->bumpers, t, L->can, MAX_CAN, &n_can, L->bumps, MAX_BUMPS, &n_bumps);
        st->can_frames += n_can;
        if (!(flags & TL_RUN_POSE_STALE)) {
            f.bumps = L->bumps;
            f.n_bumps = n_bumps;
            st->bumps += n_bumps;
        }
    }
    if (L->range && !(flags & TL_RUN_POSE_STALE)) {
        const tl_vpoint_t *vp;
        uint32_t n;
        uint64_t set_t;
        if (tl_range_rx_take(L->range, t, (uint64_t)c->points_lead_ms * 1000000u,
                             (uint64_t)c->points_max_age_ms * 1000000u, &vp, &n, &set_t) == 1) {
            f.n_points = place_points(L, vp, n, &f.pose); /* may move L->pts */
            f.points = L->pts;
            st->points_sets++;
        }
    }
    if (L->depth) {
        double pos;
        rc = tl_capture_read(L->depth, &L->depth_img, &pos, L->msg, sizeof L->msg);
        if (rc == 1 && !(flags & TL_RUN_POSE_STALE)) {
            uint32_t cap = (uint32_t)c->core.image_width * c->core.image_height, n = 0;
            if (cap > L->pts_cap) {
                tl_point_t *p = (tl_point_t *)realloc(L->pts, cap * sizeof *p);
                if (!p)
                    return TL_ERR_NOMEM;
                L->pts = p;
                L->pts_cap = cap;
            }
            rc = L->hooks->depth_to_points(L->hooks->depth_ctx, &L->depth_img, c->depth_scale,
                                           &c->core, &f.pose, L->pts, L->pts_cap, &n, L->msg,
                                           sizeof L->msg);
            if (rc == TL_OK) {
                f.points = L->pts;
                f.n_points = n;
                st->depth_frames++;
            } else {
                event(L, "range: depth: %s", L->msg);
            }
        } else if (rc <= 0) {
            event(L, "range: depth stopped: %s", rc == 0 ? "end of the stream" : L->msg);
            tl_capture_close(L->depth);
            L->depth = NULL;
        }
    }

    s0 = tl_clock_ns();
    rc = tl_step(state, &f, out);
    s1 = tl_clock_ns();
    if (rc != TL_OK) {
        snprintf(L->msg, sizeof L->msg, "frame %u: tl_step refused it: %s", (unsigned)st->frames,
                 tl_log_strerror(rc));
        return rc;
    }
    st->frames++;
    if (L->hooks && L->hooks->on_frame) {
        tl_run_frame_t rf;
        rf.frame = out->frame;
        rf.in = &f;
        rf.out = out;
        rf.state = state;
        rf.flags = flags;
        rf.pose = L->gps && have ? &gp : NULL;
        rf.latency_ns = tl_clock_ns() - t;
        if (L->hooks->on_frame(L->hooks->ctx, &rf) != 0 && L->hooks->stop)
            *L->hooks->stop = 1;
    }
    if (L->sink && tl_sink_send(L->sink, out, flags, why, sizeof why) != TL_OK)
        event(L, "%s", why);
    st->published++;
    published = tl_clock_ns();
    if (L->log) {
        tl_log_attitude_t att;
        d.output_digest = tl_output_digest(out);
        d.state_digest = tl_state_digest(state);
        d.n_models = tl_model_count(state);
        att.t_ns = t;
        att.roll = gp.roll;
        att.pitch = gp.pitch;
        rc = tl_log_write_frame_ex(L->log, &f, L->can, n_can, &d,
                                   have && gp.has_attitude ? &att : NULL);
        if (rc != TL_OK) {
            snprintf(L->msg, sizeof L->msg, "log: %s", tl_log_writer_error(L->log));
            return rc;
        }
        st->log_frames++;
        if (c->sync == TL_SYNC_INTERVAL && L->sync_fd > 0 &&
            s1 - L->last_sync_ns >= (uint64_t)c->sync_interval_ms * 1000000u) {
            (void)fdatasync(L->sync_fd); /* any descriptor of the file syncs it */
            L->last_sync_ns = s1;
        }
    }
    done = tl_clock_ns();
    /* From the capture time where it is the clock's (devices, paced files),
     * else from when the frame was read. */
    from = c->camera.realtime && t < work0 ? t : work0;
    L->outside_sum += (double)((done - from) - (s1 - s0) - wait_ns) /
                      (1e9 / (c->camera.fps > 0 ? c->camera.fps : 10.0));
    return keep_sample(L, done - from, published - from, s1 - s0, wait_ns);
}

int tl_run(const tl_run_config_t *cfg, const tl_run_hooks_t *hooks, tl_state_t *state,
           tl_output_t *out, tl_run_stats_t *st, char *msg, size_t msg_len)
{
    loop_t L;
    tl_run_stats_t local;
    uint64_t start;
    int rc, crc;
    if (!cfg || !state || !out)
        return TL_ERR_NULL;
    if (!st)
        st = &local;
    memset(st, 0, sizeof *st);
    memset(&L, 0, sizeof L);
    L.cfg = cfg;
    L.hooks = hooks;
    L.sync_fd = -1;
    rc = tl_init(state, &cfg->core);
    if (rc != TL_OK) {
        const char *field = "?";
        (void)tl_config_check(&cfg->core, &field);
        tl_msgf(msg, msg_len, "[core] config refused by the core: field '%s'", field);
        return rc;
    }
    rc = open_all(&L, msg, msg_len);
    st->frame_period_ms = 1000.0 / (cfg->camera.fps > 0 ? cfg->camera.fps : 10.0);
    start = tl_clock_ns();
    while (rc == TL_OK) {
        tl_image_t img;
        uint64_t t;
        uint32_t skipped = 0;
        int got;
        if (stop_requested(&L)) {
            st->stopped_by_signal = 1;
            break;
        }
        if ((cfg->max_frames && st->frames >= cfg->max_frames) ||
            (cfg->duration_s > 0 && (double)(tl_clock_ns() - start) / 1e9 >= cfg->duration_s))
            break;
        got = tl_camera_read(L.cam, &img, &t, &skipped, L.msg, sizeof L.msg);
        st->dropped += skipped;
        if (got <= 0) {
            /* No camera: nothing more to classify, so nothing is published;
             * the controller is told so. */
            snprintf(st->camera_end, sizeof st->camera_end, "%.255s",
                     got == 0 ? "end of the camera's stream" : L.msg);
            event(&L, "camera: %s: no camera, not publishing", st->camera_end);
            if (L.sink)
                (void)tl_sink_send_status(L.sink, st->frames, tl_clock_ns(), TL_RUN_NO_CAMERA,
                                          NULL, 0);
            if (got < 0)
                rc = TL_ERR_IO;
            if (got < 0)
                tl_msgf(msg, msg_len, "camera: %s", L.msg);
            break;
        }
        if (skipped) {
            char n[32];
            snprintf(n, sizeof n, "%u", (unsigned)skipped);
            event(&L, "camera: %s frame(s) dropped (the loop was late)", n);
        }
        rc = one_frame(&L, state, out, &img, t, st);
        if (rc != TL_OK)
            tl_msgf(msg, msg_len, "%s", L.msg);
    }
    if (stop_requested(&L))
        st->stopped_by_signal = 1;
    summarise(&L, st);
    close_all(&L, st);
    free(L.lat);
    free(L.pub);
    free(L.step);
    free(L.wait);
    crc = L.log ? tl_log_writer_finish(L.log) : TL_OK;
    if (rc == TL_OK && crc != TL_OK) {
        tl_msgf(msg, msg_len, "closing the log: %s", tl_log_writer_error(L.log));
        rc = crc;
    }
    tl_log_writer_close(L.log);
    return rc;
}
