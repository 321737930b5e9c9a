/*
 * MCAP writer: the growable buffer records are encoded in (little-endian
 * appenders), and the output path: every write goes through the writer's
 * I/O port (tl_mcap_io_t: the file port here is a checked write() loop),
 * the first failure is sticky (see mcap_write.c for why).
 */
#define _POSIX_C_SOURCE 200809L
#define _FILE_OFFSET_BITS 64

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mcap_internal.h"
#include "travlearn/port.h" /* tl_msgf */

/* ------------------------------------------------------------------------ */
/* Growable byte buffer with little-endian appenders                         */
/* ------------------------------------------------------------------------ */
static int wb_reserve(tl_wbuf_t *b, size_t extra)
{
    size_t need, cap;
    uint8_t *np;
    if (b->oom)
        return 0;
    if (extra > SIZE_MAX - b->len) {
        b->oom = 1;
        return 0;
    }
    need = b->len + extra;
    if (need <= b->cap)
        return 1;
    cap = b->cap ? b->cap : 256;
    while (cap < need)
        cap = cap > SIZE_MAX / 2 ? need : cap * 2;
    np = (uint8_t *)realloc(b->p, cap);
    if (np == NULL) {
        b->oom = 1;
        return 0;
    }
    b->p = np;
    b->cap = cap;
    return 1;
}

void tl_wb_bytes(tl_wbuf_t *b, const void *d, size_t n)
{
    if (n == 0 || !wb_reserve(b, n))
        return;
    memcpy(b->p + b->len, d, n);
    b->len += n;
}

void tl_wb_u8(tl_wbuf_t *b, uint8_t v) { tl_wb_bytes(b, &v, 1); }

void tl_wb_u16(tl_wbuf_t *b, uint16_t v)
{
    uint8_t t[2];
    t[0] = (uint8_t)v;
    t[1] = (uint8_t)(v >> 8);
    tl_wb_bytes(b, t, 2);
}

void tl_wb_u32(tl_wbuf_t *b, uint32_t v)
{
    uint8_t t[4];
    int i;
    for (i = 0; i < 4; i++)
        t[i] = (uint8_t)(v >> (8 * i));
    tl_wb_bytes(b, t, 4);
}

void tl_wb_u64(tl_wbuf_t *b, uint64_t v)
{
    uint8_t t[8];
    int i;
    for (i = 0; i < 8; i++)
        t[i] = (uint8_t)(v >> (8 * i));
    tl_wb_bytes(b, t, 8);
}

/* Overwrite a uint64 at `at` (a length placeholder). */
static void wb_set_u64(tl_wbuf_t *b, size_t at, uint64_t v)
{
    int i;
    if (b->oom || at + 8 > b->len)
        return;
    for (i = 0; i < 8; i++)
        b->p[at + (size_t)i] = (uint8_t)(v >> (8 * i));
}

void tl_wb_set_u32(tl_wbuf_t *b, size_t at, uint32_t v)
{
    int i;
    if (b->oom || at + 4 > b->len)
        return;
    for (i = 0; i < 4; i++)
        b->p[at + (size_t)i] = (uint8_t)(v >> (8 * i));
}

/* A string: uint32 length + bytes. Lengths were checked by the caller. */
void tl_wb_str(tl_wbuf_t *b, const char *s)
{
    size_t n = s ? strlen(s) : 0;
    tl_wb_u32(b, (uint32_t)n);
    tl_wb_bytes(b, s, n);
}

/* Start a record: opcode + length placeholder. Returns the placeholder's
 * position for tl_wb_end_record. */
size_t tl_wb_begin_record(tl_wbuf_t *b, uint8_t op)
{
    size_t at;
    tl_wb_u8(b, op);
    at = b->len;
    tl_wb_u64(b, 0);
    return at;
}

void tl_wb_end_record(tl_wbuf_t *b, size_t at)
{
    wb_set_u64(b, at, (uint64_t)(b->len - at - 8));
}

void tl_wb_free(tl_wbuf_t *b)
{
    free(b->p);
    b->p = NULL;
    b->len = b->cap = 0;
    b->oom = 0;
}

/* ------------------------------------------------------------------------ */
/* Output and errors                                                        */
/* ------------------------------------------------------------------------ */
int tl_mcap_wr_fail(tl_mcap_writer_t *w, int code, const char *fmt, ...)
{
    va_list ap;
    if (w->err == 0) {
        w->err = code;
        va_start(ap, fmt);
        vsnprintf(w->errmsg, sizeof w->errmsg, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* The file port: a checked write() loop over w->fd. */
static int file_write(void *ctx, const void *data, size_t n, char *msg, size_t msg_len)
{
    tl_mcap_writer_t *w = (tl_mcap_writer_t *)ctx;
    const uint8_t *p = (const uint8_t *)data;
    uint64_t at = w->offset;
    while (n > 0) {
        size_t part = n > ((size_t)1 << 30) ? ((size_t)1 << 30) : n;
        ssize_t k = write(w->fd, p, part);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            tl_msgf(msg, msg_len, "%s: write at byte %llu failed: %s", w->path,
                    (unsigned long long)at, strerror(errno));
            return TL_MCAP_ERR_IO;
        }
        if (k == 0) {
            tl_msgf(msg, msg_len, "%s: write at byte %llu wrote nothing", w->path,
                    (unsigned long long)at);
            return TL_MCAP_ERR_IO;
        }
        p += k;
        n -= (size_t)k;
        at += (uint64_t)k;
    }
    return TL_MCAP_OK;
}

static int file_sync(void *ctx, char *msg, size_t msg_len)
{
    tl_mcap_writer_t *w = (tl_mcap_writer_t *)ctx;
    while (fdatasync(w->fd) != 0) {
        if (errno == EINTR)
            continue;
        /* Not syncable (a pipe, /dev/full...): nothing more durable to get. */
        if (errno == EINVAL || errno == EROFS)
            return TL_MCAP_OK;
        tl_msgf(msg, msg_len, "%s: fdatasync failed: %s", w->path, strerror(errno));
        return TL_MCAP_ERR_IO;
    }
    return TL_MCAP_OK;
}

static int file_close(void *ctx, char *msg, size_t msg_len)
{
    tl_mcap_writer_t *w = (tl_mcap_writer_t *)ctx;
    int rc = w->fd >= 0 ? close(w->fd) : 0;
    w->fd = -1;
    if (rc != 0) {
        tl_msgf(msg, msg_len, "%s: close failed: %s", w->path, strerror(errno));
        return TL_MCAP_ERR_IO;
    }
    return TL_MCAP_OK;
}

void tl_mcap_file_io(tl_mcap_writer_t *w, tl_mcap_io_t *io)
{
    io->write = file_write;
    io->flush = NULL; /* write() hands every byte to the OS at once */
    io->sync = file_sync;
    io->close = file_close;
    io->ctx = w;
}

/* A port's error: its message (or a generic one) becomes the sticky error. */
static int io_fail(tl_mcap_writer_t *w, int rc, const char *msg, const char *what)
{
    if (rc >= 0)
        rc = TL_MCAP_ERR_IO;
    if (msg[0])
        return tl_mcap_wr_fail(w, rc, "%s", msg);
    return tl_mcap_wr_fail(w, rc, "%s: %s at byte %llu failed", w->path, what,
                           (unsigned long long)w->offset);
}

/* The write itself; the caller has added the bytes to w->crc. */
static int wr_write_raw(tl_mcap_writer_t *w, const void *data, size_t n)
{
    char msg[sizeof w->errmsg];
    int rc;
    if (n == 0)
        return TL_MCAP_OK;
    msg[0] = '\0';
    rc = w->io.write(w->io.ctx, data, n, msg, sizeof msg);
    if (rc != TL_MCAP_OK)
        return io_fail(w, rc, msg, "write");
    w->offset += (uint64_t)n;
    return TL_MCAP_OK;
}

int tl_mcap_wr_write(tl_mcap_writer_t *w, const void *data, size_t n)
{
    if (w->err)
        return w->err;
    w->crc = tl_crc32(w->crc, data, n);
    return wr_write_raw(w, data, n);
}

int tl_mcap_wr_write_crc(tl_mcap_writer_t *w, const void *data, size_t n, uint32_t crc)
{
    if (w->err)
        return w->err;
    w->crc = tl_crc32_combine(w->crc, crc, (uint64_t)n);
    return wr_write_raw(w, data, n);
}

int tl_mcap_wr_write_buf(tl_mcap_writer_t *w, tl_wbuf_t *b)
{
    if (b->oom)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory building a record",
                               w->path);
    return tl_mcap_wr_write(w, b->p, b->len);
}

int tl_mcap_wr_sync(tl_mcap_writer_t *w)
{
    char msg[sizeof w->errmsg];
    int rc;
    if (w->err)
        return w->err;
    if (w->io.sync == NULL)
        return TL_MCAP_OK;
    msg[0] = '\0';
    rc = w->io.sync(w->io.ctx, msg, sizeof msg);
    return rc == TL_MCAP_OK ? TL_MCAP_OK : io_fail(w, rc, msg, "sync");
}

int tl_mcap_wr_flush(tl_mcap_writer_t *w)
{
    char msg[sizeof w->errmsg];
    int rc;
    if (w->err)
        return w->err;
    if (w->io.flush != NULL) {
        msg[0] = '\0';
        rc = w->io.flush(w->io.ctx, msg, sizeof msg);
        if (rc != TL_MCAP_OK)
            return io_fail(w, rc, msg, "flush");
    }
    return w->fsync_each_chunk ? tl_mcap_wr_sync(w) : TL_MCAP_OK;
}

int tl_mcap_wr_close(tl_mcap_writer_t *w)
{
    char msg[sizeof w->errmsg];
    int rc;
    if (!w->io_open)
        return TL_MCAP_OK;
    w->io_open = 0;
    if (w->io.close == NULL)
        return TL_MCAP_OK;
    msg[0] = '\0';
    rc = w->io.close(w->io.ctx, msg, sizeof msg);
    return rc == TL_MCAP_OK ? TL_MCAP_OK : io_fail(w, rc, msg, "close");
}

/* Strings must fit a uint32 length. */
int tl_wb_str_ok(const char *s)
{
    return s == NULL || strlen(s) <= UINT32_MAX;
}

int tl_wb_map_ok(const tl_mcap_kv_t *kv, size_t n, uint64_t *size)
{
    size_t i;
    uint64_t total = 0;
    if (n > 0 && kv == NULL)
        return 0;
    for (i = 0; i < n; i++) {
        if (kv[i].key == NULL || kv[i].value == NULL || !tl_wb_str_ok(kv[i].key) ||
            !tl_wb_str_ok(kv[i].value))
            return 0;
        total += 8u + (uint64_t)strlen(kv[i].key) + (uint64_t)strlen(kv[i].value);
        if (total > UINT32_MAX)
            return 0;
    }
    *size = total;
    return 1;
}

void tl_wb_map(tl_wbuf_t *b, const tl_mcap_kv_t *kv, size_t n, uint64_t size)
{
    size_t i;
    tl_wb_u32(b, (uint32_t)size);
    for (i = 0; i < n; i++) {
        tl_wb_str(b, kv[i].key);
        tl_wb_str(b, kv[i].value);
    }
}
