/*
 * The cost-grid sink: each frame's nav2 cost grid as datagrams for a
 * controller that does not link the library (format in run.h and
 * docs/vehicle.md), and the decoder of one datagram for controllers and
 * tests. A controller that is not there (ECONNREFUSED on a Unix socket or
 * a UDP port nobody listens on) is not an error: the grid is dropped.
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "travlearn/port.h"

struct tl_sink {
    tl_dgram_addr_t a;
    int fd;
    uint8_t buf[TL_COSTGRID_HEADER_BYTES + TL_COSTGRID_PART_BYTES];
};

int tl_sink_open(tl_sink_t **out, const char *addr, char *msg, size_t msg_len)
{
    tl_sink_t *s;
    int rc;
    if (!out || !addr)
        return TL_ERR_NULL;
    *out = NULL;
    s = (tl_sink_t *)calloc(1, sizeof *s);
    if (!s)
        return TL_ERR_NOMEM;
    rc = tl_dgram_parse(addr, 0, &s->a, msg, msg_len);
    s->fd = -1;
    if (rc == TL_OK && s->a.is_unix) {
        /* Unconnected: a controller may bind its socket after we start. */
        s->fd = socket(AF_UNIX, SOCK_DGRAM, 0);
        if (s->fd < 0) {
            tl_msgf(msg, msg_len, "sink %s: %s", addr, strerror(errno));
            rc = TL_ERR_IO;
        }
    } else if (rc == TL_OK && (s->fd = tl_dgram_connect(&s->a, msg, msg_len)) < 0) {
        rc = TL_ERR_IO;
    }
    if (rc != TL_OK) {
        free(s);
        return rc;
    }
    *out = s;
    return TL_OK;
}

static void header(uint8_t *b, uint16_t flags, uint32_t frame, uint64_t t_ns, int32_t ox,
                   int32_t oy, uint16_t part, uint16_t parts, uint32_t offset, uint32_t n)
{
    memcpy(b, "TLCG", 4);
    tl_put_le(b + 4, 1, 2);
    tl_put_le(b + 6, flags, 2);
    tl_put_le(b + 8, frame, 4);
    tl_put_le(b + 12, t_ns, 8);
    tl_put_le(b + 20, (uint32_t)ox, 4);
    tl_put_le(b + 24, (uint32_t)oy, 4);
    tl_put_le(b + 28, TL_CELL_MM, 2);
    tl_put_le(b + 30, TL_MAP_SIZE, 2);
    tl_put_le(b + 32, part, 2);
    tl_put_le(b + 34, parts, 2);
    tl_put_le(b + 36, offset, 4);
    tl_put_le(b + 40, n, 4);
    tl_put_le(b + 44, 0, 4);
}

/* One datagram. A receiver that is not there (yet) loses it, nothing more. */
static int send_buf(tl_sink_t *s, size_t len, char *msg, size_t msg_len)
{
    ssize_t rc;
    if (s->a.is_unix) {
        struct sockaddr_un un;
        memset(&un, 0, sizeof un);
        un.sun_family = AF_UNIX;
        memcpy(un.sun_path, s->a.path, strlen(s->a.path) + 1);
        rc = sendto(s->fd, s->buf, len, 0, (struct sockaddr *)&un, (socklen_t)sizeof un);
    } else {
        rc = send(s->fd, s->buf, len, 0);
    }
    if (rc < 0 && errno != ECONNREFUSED && errno != ENOENT && errno != EAGAIN &&
        errno != ENOBUFS) {
        tl_msgf(msg, msg_len, "cost-grid sink: %s", strerror(errno));
        return TL_ERR_IO;
    }
    return TL_OK;
}

int tl_sink_send(tl_sink_t *s, const tl_output_t *out, uint32_t flags, char *msg, size_t msg_len)
{
    uint32_t parts = (TL_MAP_CELLS + TL_COSTGRID_PART_BYTES - 1u) / TL_COSTGRID_PART_BYTES, i;
    if (!s || !out)
        return TL_ERR_NULL;
    for (i = 0; i < parts; i++) {
        uint32_t off = i * TL_COSTGRID_PART_BYTES;
        uint32_t n = TL_MAP_CELLS - off < TL_COSTGRID_PART_BYTES ? TL_MAP_CELLS - off
                                                                : TL_COSTGRID_PART_BYTES;
        int rc;
        header(s->buf, (uint16_t)flags, out->frame, out->t_ns, out->origin_x_mm, out->origin_y_mm,
               (uint16_t)i, (uint16_t)parts, off, n);
        memcpy(s->buf + TL_COSTGRID_HEADER_BYTES, out->cost + off, n);
        rc = send_buf(s, TL_COSTGRID_HEADER_BYTES + n, msg, msg_len);
        if (rc != TL_OK)
            return rc;
    }
    return TL_OK;
}

int tl_sink_send_status(tl_sink_t *s, uint32_t frame, uint64_t t_ns, uint32_t flags, char *msg,
                        size_t msg_len)
{
    if (!s)
        return TL_ERR_NULL;
    header(s->buf, (uint16_t)flags, frame, t_ns, 0, 0, 0, 1, 0, 0);
    return send_buf(s, TL_COSTGRID_HEADER_BYTES, msg, msg_len);
}

void tl_sink_close(tl_sink_t *s)
{
    if (!s)
        return;
    if (s->fd >= 0)
        close(s->fd);
    free(s);
}

int tl_costgrid_decode(const uint8_t *b, size_t len, tl_costgrid_part_t *p, char *msg,
                       size_t msg_len)
{
    if (!b || !p)
        return TL_ERR_NULL;
    if (len < TL_COSTGRID_HEADER_BYTES || memcmp(b, "TLCG", 4) != 0) {
        tl_msgf(msg, msg_len, "not a cost-grid datagram (%lu bytes)", (unsigned long)len);
        return TL_ERR_FORMAT;
    }
    p->version = (uint16_t)tl_get_le(b + 4, 2);
    p->flags = (uint16_t)tl_get_le(b + 6, 2);
    p->frame = (uint32_t)tl_get_le(b + 8, 4);
    p->t_ns = tl_get_le(b + 12, 8);
    p->origin_x_mm = (int32_t)(uint32_t)tl_get_le(b + 20, 4);
    p->origin_y_mm = (int32_t)(uint32_t)tl_get_le(b + 24, 4);
    p->cell_mm = (uint16_t)tl_get_le(b + 28, 2);
    p->size = (uint16_t)tl_get_le(b + 30, 2);
    p->part = (uint16_t)tl_get_le(b + 32, 2);
    p->parts = (uint16_t)tl_get_le(b + 34, 2);
    p->offset = (uint32_t)tl_get_le(b + 36, 4);
    p->n = (uint32_t)tl_get_le(b + 40, 4);
    p->cost = b + TL_COSTGRID_HEADER_BYTES;
    if (p->version != 1 || len != TL_COSTGRID_HEADER_BYTES + (size_t)p->n ||
        (uint64_t)p->offset + p->n > (uint64_t)p->size * p->size || p->part >= p->parts) {
        tl_msgf(msg, msg_len, "cost-grid datagram: version %u, %lu bytes, part %u of %u, cells "
                "%lu + %lu of %ux%u do not agree", (unsigned)p->version, (unsigned long)len,
                (unsigned)p->part, (unsigned)p->parts, (unsigned long)p->offset,
                (unsigned long)p->n, (unsigned)p->size, (unsigned)p->size);
        return TL_ERR_FORMAT;
    }
    return TL_OK;
}
