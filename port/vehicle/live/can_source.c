/*
 * Bumpers: CAN frames from SocketCAN (socketcan.c: kernel timestamps, ID
 * filters, error frames, overflow drops) or a candump log (the twin for
 * tests: its frames are delivered when their time comes, shifted so that
 * the first is at the first poll unless kept as they are), mapped to bump
 * events through the bumper CAN layout (bumper_can.c) as they arrive, and
 * queued until the loop takes the ones up to a frame's time.
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

#define QUEUE 256

typedef struct {
    tl_can_frame_t f;
    tl_bump_t bump[TL_BUMPS_PER_FRAME_MAX];
    uint32_t n_bumps;
} queued_t;

struct tl_bumpers {
    tl_bumpers_opts_t o;
    tl_socketcan_t *can;
    tl_can_log_t log;
    size_t log_pos;
    int64_t shift;
    int started;
    tl_bumper_state_t bst;
    queued_t q[QUEUE];
    uint32_t head, n;
    tl_bumpers_stats_t st;
};

int tl_bumpers_open(tl_bumpers_t **out, const tl_bumpers_opts_t *o, char *msg, size_t msg_len)
{
    tl_bumpers_t *b;
    int rc;
    if (!out || !o)
        return TL_ERR_NULL;
    *out = NULL;
    b = (tl_bumpers_t *)calloc(1, sizeof *b);
    if (!b)
        return TL_ERR_NOMEM;
    b->o = *o;
    if (o->kind == TL_BUMPERS_SOCKETCAN) {
        tl_socketcan_opts_t so;
        tl_can_filter_t own;
        memset(&so, 0, sizeof so);
        if (o->n_filters) {
            so.filters = b->o.filters;
            so.n_filters = o->n_filters;
        } else {
            /* Only the bumper frame reaches us: the kernel drops the rest. */
            own.id = o->layout.id;
            own.mask = o->layout.is_extended ? 0x1FFFFFFFu : 0x7FFu;
            own.is_extended = o->layout.is_extended;
            so.filters = &own;
            so.n_filters = 1;
        }
        so.error_frames = 1;
        rc = tl_socketcan_open_ex(&b->can, o->source, &so, msg, msg_len);
    } else {
        rc = tl_candump_read(o->source, &b->log, msg, msg_len);
    }
    if (rc != TL_OK) {
        tl_bumpers_close(b);
        return rc;
    }
    *out = b;
    return TL_OK;
}

static void enqueue(tl_bumpers_t *b, const tl_can_frame_t *f)
{
    queued_t *q;
    char why[160];
    int rc;
    b->st.frames++;
    if (f->is_error && !b->can)
        b->st.can.error_frames++; /* SocketCAN counts its own */
    if (b->n == QUEUE) {           /* the loop is not taking them: drop the oldest */
        b->head = (b->head + 1u) % QUEUE;
        b->n--;
    }
    q = &b->q[(b->head + b->n) % QUEUE];
    q->f = *f;
    q->n_bumps = 0;
    rc = tl_bumper_can_map(&b->o.layout, &b->bst, f, q->bump, &q->n_bumps, why, sizeof why);
    if (rc == TL_OK) {
        b->st.bumper_frames++;
        b->st.bumps += q->n_bumps;
    } else if (rc > 0) {
        b->st.ignored++;
    } else {
        if (b->st.bad++ == 0)
            snprintf(b->st.first_bad, sizeof b->st.first_bad, "%.127s", why);
        q->n_bumps = 0;
    }
    b->n++;
}

int tl_bumpers_poll(tl_bumpers_t *b, uint64_t now_ns, char *msg, size_t msg_len)
{
    if (!b)
        return TL_ERR_NULL;
    if (b->can) {
        for (;;) {
            tl_can_frame_t f;
            int rc = tl_socketcan_read(b->can, &f, 0, msg, msg_len);
            if (rc == 0)
                return TL_OK;
            if (rc == TL_ERR_INPUT)
                continue;          /* a CAN FD frame: said once is enough */
            if (rc < 0)
                return rc;
            enqueue(b, &f);
        }
    }
    if (!b->started && b->log.n) {
        b->shift = b->o.candump_as_is ? 0 : (int64_t)(now_ns - b->log.f[0].t_ns);
        b->started = 1;
    }
    while (b->log_pos < b->log.n &&
           (int64_t)b->log.f[b->log_pos].t_ns + b->shift <= (int64_t)now_ns) {
        tl_can_frame_t f = b->log.f[b->log_pos++];
        f.t_ns = (uint64_t)((int64_t)f.t_ns + b->shift);
        enqueue(b, &f);
    }
    return TL_OK;
}

void tl_bumpers_take(tl_bumpers_t *b, uint64_t t_ns, tl_can_frame_t *can, uint32_t can_cap,
                     uint32_t *n_can, tl_bump_t *bumps, uint32_t bump_cap, uint32_t *n_bumps)
{
    uint32_t nc = 0, nb = 0, i;
    while (b && b->n && nc < can_cap) {
        queued_t *q = &b->q[b->head];
        if (q->f.t_ns > t_ns || nb + q->n_bumps > bump_cap)
            break;
        can[nc++] = q->f;
        for (i = 0; i < q->n_bumps; i++)
            bumps[nb++] = q->bump[i];
        b->head = (b->head + 1u) % QUEUE;
        b->n--;
    }
    *n_can = nc;
    *n_bumps = nb;
}

int tl_bumpers_fd(const tl_bumpers_t *b) { return b ? tl_socketcan_fd(b->can) : -1; }

void tl_bumpers_stats(const tl_bumpers_t *b, tl_bumpers_stats_t *st)
{
    memset(st, 0, sizeof *st);
    if (!b)
        return;
    *st = b->st;
    if (b->can)
        tl_socketcan_stats(b->can, &st->can);
    else
        st->can.frames = b->st.frames;
}

void tl_bumpers_close(tl_bumpers_t *b)
{
    if (!b)
        return;
    tl_socketcan_close(b->can);
    tl_can_log_free(&b->log);
    free(b);
}
