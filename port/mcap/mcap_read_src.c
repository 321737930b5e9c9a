/*
 * MCAP reader: access to the source (a file read with pread, or a memory
 * buffer), the reader's error state, and the data section CRC. The layer
 * under every other mcap_read*.c file (see mcap_internal.h).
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

void tl_mcap_rd_set_msg(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...)
{
    va_list ap;
    r->ecode = code;
    r->eoff = off;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
}

int tl_mcap_rd_fatal(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...)
{
    va_list ap;
    r->ecode = code;
    r->eoff = off;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->phase = TL_MCAP_PH_DONE;
    r->sticky = code;
    return code;
}

int tl_mcap_rd_reserve(tl_mcap_rbuf_t *b, uint64_t n)
{
    uint8_t *np;
    size_t cap;
    if (n <= b->cap && b->p != NULL)
        return 1;
    if (n > (uint64_t)(SIZE_MAX / 2))
        return 0;
    cap = b->cap ? b->cap : 4096;
    while (cap < n)
        cap *= 2;
    np = (uint8_t *)realloc(b->p, cap);
    if (np == NULL)
        return 0;
    b->p = np;
    b->cap = cap;
    return 1;
}

/* Copy n bytes at off (off + n <= size, checked by the caller). */
int tl_mcap_rd_read(tl_mcap_reader_t *r, uint64_t off, void *dst, size_t n)
{
    uint8_t *d = (uint8_t *)dst;
    if (n == 0)
        return TL_MCAP_OK;
    if (r->fd < 0) {
        memcpy(d, r->mem + off, n);
        return TL_MCAP_OK;
    }
    while (n > 0) {
        size_t part = n > ((size_t)1 << 30) ? ((size_t)1 << 30) : n;
        ssize_t k = pread(r->fd, d, part, (off_t)off);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            return tl_mcap_rd_fatal(r, TL_MCAP_ERR_IO, off, "%s: read at byte %llu failed: %s",
                                    r->name, (unsigned long long)off, strerror(errno));
        }
        if (k == 0)
            return tl_mcap_rd_fatal(r, TL_MCAP_ERR_IO, off,
                                    "%s: file shrank while reading (byte %llu)", r->name,
                                    (unsigned long long)off);
        d += k;
        off += (uint64_t)k;
        n -= (size_t)k;
    }
    return TL_MCAP_OK;
}

/* A view of n bytes at off: into the memory buffer, or read into b. */
int tl_mcap_rd_view(tl_mcap_reader_t *r, uint64_t off, uint64_t n, tl_mcap_rbuf_t *b,
                    const uint8_t **out)
{
    if (r->fd < 0) {
        *out = r->mem + off;
        return TL_MCAP_OK;
    }
    if (!tl_mcap_rd_reserve(b, n ? n : 1))
        return tl_mcap_rd_fatal(r, TL_MCAP_ERR_NOMEM, off,
                                "%s: out of memory for %llu bytes at byte %llu", r->name,
                                (unsigned long long)n, (unsigned long long)off);
    *out = b->p;
    return tl_mcap_rd_read(r, off, b->p, (size_t)n);
}

/* CRC of [off, off + n) read through the scan buffer. */
int tl_mcap_rd_crc(tl_mcap_reader_t *r, uint64_t off, uint64_t n, uint32_t *crc)
{
    if (r->fd < 0) {
        *crc = tl_crc32(*crc, r->mem + off, (size_t)n);
        return TL_MCAP_OK;
    }
    if (!tl_mcap_rd_reserve(&r->scan, TL_MCAP_SCAN_BLOCK))
        return tl_mcap_rd_fatal(r, TL_MCAP_ERR_NOMEM, off, "%s: out of memory", r->name);
    while (n > 0) {
        size_t part = n > TL_MCAP_SCAN_BLOCK ? TL_MCAP_SCAN_BLOCK : (size_t)n;
        int rc = tl_mcap_rd_read(r, off, r->scan.p, part);
        if (rc != TL_MCAP_OK)
            return rc;
        *crc = tl_crc32(*crc, r->scan.p, part);
        off += part;
        n -= part;
    }
    return TL_MCAP_OK;
}

/* The data section CRC covers every byte before DataEnd. Records are fed
 * as they are consumed; gaps (skipped damage) are read again. */
int tl_mcap_rd_dcrc_to(tl_mcap_reader_t *r, uint64_t off)
{
    int rc;
    if (!r->opt.verify_crcs || r->seen_data_end || off <= r->dcrc_pos)
        return TL_MCAP_OK;
    rc = tl_mcap_rd_crc(r, r->dcrc_pos, off - r->dcrc_pos, &r->dcrc);
    if (rc == TL_MCAP_OK)
        r->dcrc_pos = off;
    return rc;
}

int tl_mcap_rd_dcrc_feed(tl_mcap_reader_t *r, uint64_t off, const uint8_t *prefix,
                         const uint8_t *content, uint64_t len)
{
    return tl_mcap_rd_dcrc_feed_tail(r, off, prefix, content, len, 0, 0);
}

/* The last tail_len bytes of content are not read: their CRC (tail_crc,
 * from zero) is combined in, so a chunk's records, verified against the
 * chunk's own CRC, cost one pass instead of two. */
int tl_mcap_rd_dcrc_feed_tail(tl_mcap_reader_t *r, uint64_t off, const uint8_t *prefix,
                              const uint8_t *content, uint64_t len, uint64_t tail_len,
                              uint32_t tail_crc)
{
    int rc;
    if (!r->opt.verify_crcs || r->seen_data_end)
        return TL_MCAP_OK;
    rc = tl_mcap_rd_dcrc_to(r, off);
    if (rc != TL_MCAP_OK)
        return rc;
    if (r->dcrc_pos != off)      /* already covered (cannot happen) */
        return TL_MCAP_OK;
    r->dcrc = tl_crc32(r->dcrc, prefix, TL_MCAP_RECORD_PREFIX);
    r->dcrc = tl_crc32(r->dcrc, content, (size_t)(len - tail_len));
    if (tail_len != 0)
        r->dcrc = tl_crc32_combine(r->dcrc, tail_crc, tail_len);
    r->dcrc_pos = off + TL_MCAP_RECORD_PREFIX + len;
    return TL_MCAP_OK;
}
