/*
 * Streamed MCAP reader that survives truncation and damage.
 *
 * How it stays in bounds: every length is checked against what is left
 * (of the file, the record or the chunk) before anything is read or
 * allocated, in unsigned 64-bit arithmetic written so it cannot overflow
 * ("n - i < k", never "i + k > n"). Allocations never exceed the file size
 * or max_record_bytes.
 *
 * How it tells truncation from damage: at open the tail is examined. A
 * file that ends with a Footer and the magic is complete, so a record
 * that runs past the footer is damage. A file without that tail was cut:
 * a record that runs past its end is the truncation point, unless a chunk
 * whose CRC verifies can still be found after it (then it was damage).
 *
 * How it resynchronises after damage (SKIP mode): the summary of a complete
 * file, once its CRC verifies, lists where chunks, message indexes,
 * attachments, metadata, DataEnd and the footer start ("anchors"). Those
 * are trusted resume points and also catch damage no CRC covers (a changed
 * opcode or length). Without a summary the damaged record's own length is
 * used when the record there looks sound, else the reader scans forward
 * for the next chunk whose CRC verifies.
 *
 * This file opens and closes the reader and walks the top-level records
 * (next()); the chunks, the summary, the damage reports and the source
 * access are in mcap_read_*.c (see mcap_internal.h for who calls whom).
 */
#define _POSIX_C_SOURCE 200809L
#define _FILE_OFFSET_BITS 64

#include "travlearn/mcap.h"
#include "travlearn/port.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mcap_internal.h"

/* next_top: nothing to return yet, loop (distinct from every status). */
#define NEXT_AGAIN 100

/* ------------------------------------------------------------------------ */
/* Open and close                                                           */
/* ------------------------------------------------------------------------ */
void tl_mcap_reader_options_default(tl_mcap_reader_options_t *opts)
{
    if (opts == NULL)
        return;
    opts->on_damage = TL_MCAP_ON_DAMAGE_STOP;
    opts->verify_crcs = 1;
    opts->max_record_bytes = TL_MCAP_DEFAULT_MAX_RECORD;
}

static int reader_new(tl_mcap_reader_t **out, const tl_mcap_reader_options_t *opts,
                      const char *name, char *err, size_t errcap)
{
    tl_mcap_reader_t *r = (tl_mcap_reader_t *)calloc(1, sizeof *r);
    if (r == NULL) {
        tl_msgf(err, errcap, "%s: out of memory", name);
        return TL_MCAP_ERR_NOMEM;
    }
    if (opts != NULL)
        r->opt = *opts;
    else
        tl_mcap_reader_options_default(&r->opt);
    if (r->opt.max_record_bytes == 0)
        r->opt.max_record_bytes = TL_MCAP_DEFAULT_MAX_RECORD;
    if (r->opt.max_record_bytes > (uint64_t)(SIZE_MAX / 4))
        r->opt.max_record_bytes = (uint64_t)(SIZE_MAX / 4);
    r->fd = -1;
    r->phase = TL_MCAP_PH_START;
    snprintf(r->name, sizeof r->name, "%s", name);
    r->emsg[0] = '\0';
    if (!tl_mcap_rd_reserve(&r->rbuf, 4096)) {
        free(r);
        tl_msgf(err, errcap, "%s: out of memory", name);
        return TL_MCAP_ERR_NOMEM;
    }
    *out = r;
    return TL_MCAP_OK;
}

static int reader_start(tl_mcap_reader_t **out, tl_mcap_reader_t *r, char *err, size_t errcap)
{
    int rc;
    r->st.file_size = r->size;
    rc = tl_mcap_rd_examine_tail(r);
    if (rc != TL_MCAP_OK) {
        tl_msgf(err, errcap, "%s", r->emsg);
        tl_mcap_reader_close(r);
        return rc;
    }
    *out = r;
    return TL_MCAP_OK;
}

int tl_mcap_reader_open(tl_mcap_reader_t **out, const char *path,
                        const tl_mcap_reader_options_t *opts, char *err, size_t errcap)
{
    tl_mcap_reader_t *r = NULL;
    struct stat sb;
    int rc;
    if (out != NULL)
        *out = NULL;
    if (out == NULL || path == NULL) {
        tl_msgf(err, errcap, "tl_mcap_reader_open: NULL argument");
        return TL_MCAP_ERR_NULL;
    }
    rc = reader_new(&r, opts, path, err, errcap);
    if (rc != TL_MCAP_OK)
        return rc;
    r->fd = open(path, O_RDONLY | O_CLOEXEC);
    if (r->fd < 0) {
        tl_msgf(err, errcap, "%s: cannot open: %s", path, strerror(errno));
        tl_mcap_reader_close(r);
        return TL_MCAP_ERR_IO;
    }
    if (fstat(r->fd, &sb) != 0 || sb.st_size < 0) {
        tl_msgf(err, errcap, "%s: cannot stat: %s", path, strerror(errno));
        tl_mcap_reader_close(r);
        return TL_MCAP_ERR_IO;
    }
    if (!S_ISREG(sb.st_mode)) {
        tl_msgf(err, errcap, "%s: not a regular file", path);
        tl_mcap_reader_close(r);
        return TL_MCAP_ERR_IO;
    }
    r->size = (uint64_t)sb.st_size;
    return reader_start(out, r, err, errcap);
}

int tl_mcap_reader_open_mem(tl_mcap_reader_t **out, const void *data, size_t len,
                            const tl_mcap_reader_options_t *opts, char *err, size_t errcap)
{
    tl_mcap_reader_t *r = NULL;
    static const uint8_t empty[1] = {0};
    int rc;
    if (out != NULL)
        *out = NULL;
    if (out == NULL || (data == NULL && len > 0)) {
        tl_msgf(err, errcap, "tl_mcap_reader_open_mem: NULL argument");
        return TL_MCAP_ERR_NULL;
    }
    rc = reader_new(&r, opts, "memory", err, errcap);
    if (rc != TL_MCAP_OK)
        return rc;
    r->mem = data ? (const uint8_t *)data : empty;
    r->size = (uint64_t)len;
    return reader_start(out, r, err, errcap);
}

void tl_mcap_reader_close(tl_mcap_reader_t *r)
{
    if (r == NULL)
        return;
    if (r->fd >= 0)
        (void)close(r->fd);
    free(r->rbuf.p);
    free(r->cbuf.p);
    free(r->scan.p);
    free(r->summary_buf.p);
    free(r->dbuf.p);
    free(r->pdbuf.p);
    tl_mcap_codec_free(r->codec);
    free(r->anchors);
    free(r->cidx);
    free(r);
}

/* ------------------------------------------------------------------------ */
/* next()                                                                   */
/* ------------------------------------------------------------------------ */
static int truncated(tl_mcap_reader_t *r, uint64_t at, const char *fmt, ...)
{
    va_list ap;
    r->ecode = TL_MCAP_TRUNCATED;
    r->eoff = at;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->phase = TL_MCAP_PH_DONE;
    r->sticky = TL_MCAP_TRUNCATED;
    return TL_MCAP_TRUNCATED;
}

static int start(tl_mcap_reader_t *r)
{
    uint8_t m[TL_MCAP_MAGIC_SIZE];
    size_t n = r->size < TL_MCAP_MAGIC_SIZE ? (size_t)r->size : TL_MCAP_MAGIC_SIZE;
    int rc = tl_mcap_rd_read(r, 0, m, n);
    if (rc != TL_MCAP_OK)
        return rc;
    if (memcmp(m, TL_MCAP_MAGIC, n) != 0)
        return tl_mcap_rd_fatal(r, TL_MCAP_ERR_FORMAT, 0,
                                "%s: not an MCAP file (bad magic at byte 0)", r->name);
    if (n < TL_MCAP_MAGIC_SIZE)
        return truncated(r, 0, "%s: file of %llu bytes ends inside the magic: truncated, "
                         "nothing to read", r->name, (unsigned long long)r->size);
    r->pos = TL_MCAP_MAGIC_SIZE;
    r->phase = TL_MCAP_PH_RECORDS;
    return TL_MCAP_OK;
}


/* The data-section CRC of a chunk record. An uncompressed chunk's records
 * are the record's last bytes and tl_mcap_rd_check_chunk has just verified
 * their CRC against the stored one (verify_crcs), so that CRC is combined
 * in rather than the records read a second time. */
static int feed_chunk_dcrc(tl_mcap_reader_t *r, uint64_t x, const uint8_t *pre,
                           const uint8_t *content, uint64_t len, const tl_mcap_chunk_t *k)
{
    if (r->opt.verify_crcs && k->uncompressed_crc != 0 &&
        tl_mcap_codec_of(k->compression.data, k->compression.len) == TL_MCAP_CODEC_NONE &&
        k->records.len <= len && k->records.data == content + (len - k->records.len))
        return tl_mcap_rd_dcrc_feed_tail(r, x, pre, content, len, k->records.len,
                                         k->uncompressed_crc);
    return tl_mcap_rd_dcrc_feed(r, x, pre, content, len);
}

static int next_top(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t x = r->pos, lim = tl_mcap_rd_data_limit(r), len, end;
    const uint8_t *content;
    const char *bad = NULL;
    uint8_t op;
    uint64_t used = 0;
    int rc, pr;

    if (r->gave_up)
        return truncated(r, r->give_up_at, "%s: no readable record after the damage at byte "
                         "%llu", r->name, (unsigned long long)r->give_up_at);
    if (x >= r->size)
        return truncated(r, x, "%s: file ends at byte %llu without a footer (truncated)",
                         r->name, (unsigned long long)x);
    if (r->size - x < TL_MCAP_RECORD_PREFIX)
        return truncated(r, x, "%s: record at byte %llu is cut short by the end of the file "
                         "(truncated)", r->name, (unsigned long long)x);
    rc = tl_mcap_rd_read(r, x, pre, sizeof pre);
    if (rc != TL_MCAP_OK)
        return rc;
    op = pre[0];
    len = le64(pre + 1);

    /* Bounds: past the footer of a complete file is damage; past the end
     * of a cut file is the truncation, unless sound data follows. */
    if (r->has_footer && x == r->footer_off) {
        lim = r->size - TL_MCAP_MAGIC_SIZE;
    } else if (r->has_footer && x > r->footer_off) {
        return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, 0,
                                 "%s: record at byte %llu lies past the footer at byte %llu",
                                 r->name, (unsigned long long)x, (unsigned long long)r->footer_off);
    }
    if (lim - x < TL_MCAP_RECORD_PREFIX || len > lim - x - TL_MCAP_RECORD_PREFIX) {
        uint64_t found;
        if (r->has_footer)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, op == TL_MCAP_OP_CHUNK,
                                     "%s: %s record at byte %llu: length %llu runs past the footer "
                                     "at byte %llu", r->name, tl_mcap_opcode_name(op),
                                     (unsigned long long)x, (unsigned long long)len,
                                     (unsigned long long)r->footer_off);
        pr = tl_mcap_rd_scan_strong(r, tl_mcap_rd_scan_start(r, x), r->size, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, op == TL_MCAP_OP_CHUNK,
                                     "%s: %s record at byte %llu: length %llu runs past the end of "
                                     "the file, but a sound chunk follows at byte %llu", r->name,
                                     tl_mcap_opcode_name(op), (unsigned long long)x,
                                     (unsigned long long)len, (unsigned long long)found);
        /* Unknown records right before it may be a chunk whose opcode and
         * length were damaged (nothing tells): the truncation point is
         * before them, so such a chunk is not lost silently. They would
         * have been skipped anyway. */
        if (r->unknown_to == x && r->unknown_from < x)
            return truncated(r, r->unknown_from, "%s: %s record at byte %llu (length %llu) runs "
                             "past the end of the file at byte %llu (truncated; the unknown "
                             "record(s) from byte %llu before it may be damage)", r->name,
                             tl_mcap_opcode_name(op), (unsigned long long)x,
                             (unsigned long long)len, (unsigned long long)r->size,
                             (unsigned long long)r->unknown_from);
        return truncated(r, x, "%s: %s record at byte %llu (length %llu) runs past the end of "
                         "the file at byte %llu (truncated)", r->name, tl_mcap_opcode_name(op),
                         (unsigned long long)x, (unsigned long long)len,
                         (unsigned long long)r->size);
    }
    end = x + TL_MCAP_RECORD_PREFIX + len;

    /* A verified summary says what starts where. */
    if (r->n_anchors > 0) {
        size_t ai = tl_mcap_rd_anchor_lower(r, x);
        if (ai < r->n_anchors && r->anchors[ai].off == x) {
            const tl_mcap_anchor_t *a = &r->anchors[ai];
            if (a->op != 0 && a->op != op)
                return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0,
                                         a->op == TL_MCAP_OP_CHUNK,
                                         "%s: record at byte %llu has opcode 0x%02x (%s) but the "
                                         "summary lists a %s there", r->name, (unsigned long long)x,
                                         (unsigned)op, tl_mcap_opcode_name(op),
                                         tl_mcap_opcode_name(a->op));
            if (a->len != 0 && a->len != TL_MCAP_RECORD_PREFIX + len)
                return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, op == TL_MCAP_OP_CHUNK,
                                         "%s: %s at byte %llu has length %llu but the summary "
                                         "says %llu", r->name, tl_mcap_opcode_name(op),
                                         (unsigned long long)x,
                                         (unsigned long long)(TL_MCAP_RECORD_PREFIX + len),
                                         (unsigned long long)a->len);
            ai++;
        }
        if (ai < r->n_anchors && r->anchors[ai].off < end)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, op == TL_MCAP_OP_CHUNK,
                                     "%s: %s record at byte %llu (length %llu) overlaps the %s "
                                     "that the summary lists at byte %llu", r->name,
                                     tl_mcap_opcode_name(op), (unsigned long long)x,
                                     (unsigned long long)len,
                                     r->anchors[ai].op ? tl_mcap_opcode_name(r->anchors[ai].op)
                                                       : "record",
                                     (unsigned long long)r->anchors[ai].off);
    }

    if (len > r->opt.max_record_bytes)
        return tl_mcap_rd_damage(r, TL_MCAP_ERR_LIMIT, x, end, 1, op == TL_MCAP_OP_CHUNK,
                                 "%s: %s record at byte %llu: length %llu exceeds the limit of "
                                 "%llu bytes", r->name, tl_mcap_opcode_name(op),
                                 (unsigned long long)x, (unsigned long long)len,
                                 (unsigned long long)r->opt.max_record_bytes);

    if (op == TL_MCAP_OP_CHUNK) {
        tl_mcap_chunk_err_t e;
        const tl_mcap_cidx_t *ci;
        const uint8_t *recs = NULL;
        rc = tl_mcap_rd_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content);
        if (rc != TL_MCAP_OK)
            return rc;
        if (tl_mcap_rd_check_chunk(r, content, len, rec, 0, &r->dbuf, &recs, &e) != 0)
            return tl_mcap_rd_damage(r, e.kind, x, end, e.framing_ok, 1,
                                     "%s: chunk at byte %llu: %s", r->name, (unsigned long long)x,
                                     e.msg);
        ci = tl_mcap_rd_cidx_find(r, x);
        if (ci != NULL && (ci->t0 != rec->u.chunk.message_start_time ||
                           ci->t1 != rec->u.chunk.message_end_time ||
                           ci->usize != rec->u.chunk.uncompressed_size ||
                           ci->csize != rec->u.chunk.records.len))
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 1,
                                     "%s: chunk at byte %llu differs from its ChunkIndex in the "
                                     "summary (times or sizes)", r->name, (unsigned long long)x);
        rc = feed_chunk_dcrc(r, x, pre, content, len, &rec->u.chunk);
        if (rc != TL_MCAP_OK)
            return rc;
        rec->offset = x;
        rec->in_chunk = 0;
        rec->chunk_offset = 0;
        rec->chunk_data_offset = 0;
        r->crec = recs;
        r->crec_len = rec->u.chunk.uncompressed_size;
        r->crec_compressed = rec->u.chunk.compression.len != 0;
        r->crec_pos = 0;
        r->chunk_off = x;
        r->crec_file_off = x + TL_MCAP_RECORD_PREFIX + 8u + 8u + 8u + 4u + 4u +
                           rec->u.chunk.compression.len + 8u;
        r->last_chunk_ok = 1;
        r->mi_expect = end;
        r->prev_end = end;
        r->prev_used_end = r->crec_file_off + rec->u.chunk.records.len;
        r->pos = end;
        {
            uint64_t found;
            pr = tl_mcap_rd_swallowed_chunk(r, r->prev_used_end, end, &found);
            if (pr < 0)
                return r->sticky;
            if (pr > 0) {
                /* The probe reused cbuf: read this chunk again. */
                rc = tl_mcap_rd_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content);
                if (rc != TL_MCAP_OK)
                    return rc;
                if (tl_mcap_parse_record(TL_MCAP_OP_CHUNK, content, len, rec, &bad, NULL) != 1)
                    return tl_mcap_rd_fatal(r, TL_MCAP_ERR_IO, x,
                                            "%s: chunk at byte %llu changed while reading", r->name,
                                            (unsigned long long)x);
                /* (decompressed records are in dbuf, which probes leave) */
                if (!r->crec_compressed)
                    r->crec = rec->u.chunk.records.data;
                r->pending_from = r->prev_used_end;
                r->pending_to = found;
            }
        }
        r->phase = TL_MCAP_PH_CHUNK;
        r->st.chunks++;
        r->st.records++;
        return TL_MCAP_OK;
    }

    rc = tl_mcap_rd_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->rbuf, &content);
    if (rc != TL_MCAP_OK)
        return rc;

    /* A record that holds a sound chunk (CRC verified) is a
     * chunk whose opcode byte was damaged: without this, 0x06 -> 0x05
     * would read as a bogus Message and the frame would vanish silently. */
    if (tl_mcap_rd_chunk_plausible(r, content, len, len, 1)) {
        tl_mcap_record_t tmp;
        tl_mcap_chunk_err_t e;
        const uint8_t *recs;
        if (tl_mcap_rd_check_chunk(r, content, len, &tmp, 1, &r->pdbuf, &recs, &e) == 0)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 1,
                                     "%s: chunk at byte %llu: opcode 0x%02x (%s) instead of 0x06 "
                                     "(the content is a sound chunk)", r->name,
                                     (unsigned long long)x, (unsigned)op, tl_mcap_opcode_name(op));
    }

    if (op == 0 || op > TL_MCAP_OP_DATA_END) {
        /* Unknown (reserved or private): skipped. */
        uint64_t found;
        if (op == 0)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, 0,
                                     "%s: record at byte %llu has the invalid opcode 0x00", r->name,
                                     (unsigned long long)x);
        pr = tl_mcap_rd_swallowed_chunk(r, x + TL_MCAP_RECORD_PREFIX, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return tl_mcap_rd_damage_to(r, x, found, "%s: unknown record (opcode 0x%02x) at byte "
                                        "%llu: its length %llu runs over a sound chunk at byte "
                                        "%llu (damaged record); going on there", r->name,
                                        (unsigned)op, (unsigned long long)x,
                                        (unsigned long long)len, (unsigned long long)found);
        rc = tl_mcap_rd_dcrc_feed(r, x, pre, content, len);
        if (rc != TL_MCAP_OK)
            return rc;
        r->last_chunk_ok = 0;
        r->prev_end = r->prev_used_end = end;
        r->pos = end;
        if (r->unknown_to != x)
            r->unknown_from = x;
        r->unknown_to = end;
        return NEXT_AGAIN;
    }

    pr = tl_mcap_parse_record(op, content, len, rec, &bad, &used);
    if (pr < 0)
        return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, 0,
                                 "%s: %s record at byte %llu: field %s runs past the record's end "
                                 "(length %llu)", r->name, tl_mcap_opcode_name(op),
                                 (unsigned long long)x, bad, (unsigned long long)len);
    if (pr == 0) {               /* ignored (a Schema with id 0) */
        rc = tl_mcap_rd_dcrc_feed(r, x, pre, content, len);
        if (rc != TL_MCAP_OK)
            return rc;
        r->prev_end = r->prev_used_end = end;
        r->pos = end;
        return NEXT_AGAIN;
    }
    rec->offset = x;
    rec->in_chunk = 0;
    rec->chunk_offset = 0;
    rec->chunk_data_offset = 0;

    if (op != TL_MCAP_OP_FOOTER) {
        uint64_t found;
        pr = tl_mcap_rd_swallowed_chunk(r, x + TL_MCAP_RECORD_PREFIX + used, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return tl_mcap_rd_damage_to(r, x, found, "%s: %s record at byte %llu: its length %llu "
                                        "runs over a sound chunk at byte %llu (damaged length); "
                                        "going on there", r->name, tl_mcap_opcode_name(op),
                                        (unsigned long long)x, (unsigned long long)len,
                                        (unsigned long long)found);
    }

    switch (op) {
    case TL_MCAP_OP_MESSAGE_INDEX:
        if (r->last_chunk_ok && r->mi_expect == x) {
            char why[160];
            if (!tl_mcap_rd_check_mi(r, &rec->u.message_index, why, sizeof why))
                return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                                         "%s: message index at byte %llu (after the chunk at byte "
                                         "%llu): %s", r->name, (unsigned long long)x,
                                         (unsigned long long)r->chunk_off, why);
            r->mi_expect = end;
        }
        break;
    case TL_MCAP_OP_ATTACHMENT:
        if (r->opt.verify_crcs && rec->u.attachment.crc != 0) {
            uint32_t crc = tl_crc32(0, content, (size_t)(rec->u.attachment.data.data +
                                                         rec->u.attachment.data.len - content));
            if (crc != rec->u.attachment.crc)
                return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                                         "%s: attachment at byte %llu: CRC mismatch (stored "
                                         "0x%08lx, computed 0x%08lx)", r->name,
                                         (unsigned long long)x,
                                         (unsigned long)rec->u.attachment.crc, (unsigned long)crc);
        }
        break;
    case TL_MCAP_OP_DATA_END:
        if (r->opt.verify_crcs && !r->seen_data_end &&
            rec->u.data_end.data_section_crc != 0) {
            rc = tl_mcap_rd_dcrc_to(r, x);
            if (rc != TL_MCAP_OK)
                return rc;
            r->seen_data_end = 1;
            if (r->dcrc != rec->u.data_end.data_section_crc)
                return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                                         "%s: data end at byte %llu: data section CRC mismatch "
                                         "(stored 0x%08lx, computed 0x%08lx): a record outside the "
                                         "chunks is damaged", r->name, (unsigned long long)x,
                                         (unsigned long)rec->u.data_end.data_section_crc,
                                         (unsigned long)r->dcrc);
        }
        r->seen_data_end = 1;
        break;
    case TL_MCAP_OP_FOOTER:
        if (r->has_footer && x != r->footer_off)
            return tl_mcap_rd_damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                                     "%s: Footer record at byte %llu, but the file's footer is at "
                                     "byte %llu", r->name, (unsigned long long)x,
                                     (unsigned long long)r->footer_off);
        r->pos = end;
        r->phase = TL_MCAP_PH_AFTER_FOOTER;
        if (r->has_footer && !r->summary_ok) {
            /* Reported here, in file order; then the magic is checked. */
            tl_mcap_rd_set_msg(r, TL_MCAP_ERR_CORRUPT, x, "%s: %s", r->name, r->summary_msg);
            r->st.damaged++;
            if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
                r->phase = TL_MCAP_PH_DONE;
                r->sticky = TL_MCAP_ERR_CORRUPT;
                return TL_MCAP_ERR_CORRUPT;
            }
            return TL_MCAP_SKIPPED;
        }
        r->st.records++;
        return TL_MCAP_OK;
    default:
        break;
    }
    if (op != TL_MCAP_OP_MESSAGE_INDEX)
        r->last_chunk_ok = 0;
    if (op != TL_MCAP_OP_DATA_END) {
        rc = tl_mcap_rd_dcrc_feed(r, x, pre, content, len);
        if (rc != TL_MCAP_OK)
            return rc;
    }
    r->prev_end = end;
    r->prev_used_end = x + TL_MCAP_RECORD_PREFIX + used;
    r->pos = end;
    r->st.records++;
    if (op == TL_MCAP_OP_MESSAGE)
        r->st.messages++;
    return TL_MCAP_OK;
}

static int after_footer(tl_mcap_reader_t *r)
{
    uint8_t m[TL_MCAP_MAGIC_SIZE];
    uint64_t x = r->pos;
    int rc, bad_magic;
    if (r->size - x < TL_MCAP_MAGIC_SIZE)
        return truncated(r, x, "%s: file ends at byte %llu inside the trailing magic "
                         "(truncated)", r->name, (unsigned long long)r->size);
    rc = tl_mcap_rd_read(r, x, m, sizeof m);
    if (rc != TL_MCAP_OK)
        return rc;
    r->phase = TL_MCAP_PH_DONE;
    r->sticky = TL_MCAP_END;
    r->pos = r->size;
    bad_magic = memcmp(m, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE) != 0;
    if (bad_magic || r->size - x != TL_MCAP_MAGIC_SIZE) {
        /* Nothing can follow a footer: report, then end. */
        tl_mcap_rd_set_msg(r, TL_MCAP_ERR_CORRUPT, x, "%s: %s at byte %llu", r->name,
                           bad_magic ? "bad trailing magic after the footer"
                                     : "extra bytes after the trailing magic",
                           (unsigned long long)x);
        r->st.damaged++;
        if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
            r->sticky = TL_MCAP_ERR_CORRUPT;
            return TL_MCAP_ERR_CORRUPT;
        }
        return TL_MCAP_SKIPPED;
    }
    tl_mcap_rd_set_msg(r, TL_MCAP_END, r->size, "%s: complete", r->name);
    return TL_MCAP_END;
}

int tl_mcap_reader_next(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
{
    int rc;
    if (r == NULL || rec == NULL)
        return TL_MCAP_ERR_NULL;
    for (;;) {
        switch (r->phase) {
        case TL_MCAP_PH_START:
            rc = start(r);
            if (rc != TL_MCAP_OK)
                return rc;
            break;
        case TL_MCAP_PH_CHUNK:
            if (tl_mcap_rd_next_in_chunk(r, rec))
                return TL_MCAP_OK;
            r->phase = TL_MCAP_PH_RECORDS;
            if (r->pending_to != 0) {
                uint64_t from = r->pending_from, to = r->pending_to;
                r->pending_to = 0;
                return tl_mcap_rd_damage_to(r, from, to, "%s: chunk at byte %llu: its length runs "
                                            "over a sound chunk at byte %llu (damaged length; the "
                                            "chunk itself is intact); bytes %llu..%llu skipped",
                                            r->name, (unsigned long long)r->chunk_off,
                                            (unsigned long long)to, (unsigned long long)from,
                                            (unsigned long long)to);
            }
            break;
        case TL_MCAP_PH_RECORDS:
            rc = next_top(r, rec);
            if (rc != NEXT_AGAIN) {
                r->st.position = r->pos;
                return rc;
            }
            break;
        case TL_MCAP_PH_AFTER_FOOTER:
            rc = after_footer(r);
            r->st.position = r->pos;
            return rc;
        default:
            if (r->sticky == TL_MCAP_END && r->ecode != TL_MCAP_END)
                tl_mcap_rd_set_msg(r, TL_MCAP_END, r->size, "%s: end (after the damage reported)",
                                   r->name);
            return r->sticky;
        }
    }
}

int tl_mcap_reader_error_code(const tl_mcap_reader_t *r) { return r ? r->ecode : TL_MCAP_ERR_NULL; }
uint64_t tl_mcap_reader_error_offset(const tl_mcap_reader_t *r) { return r ? r->eoff : 0; }
uint64_t tl_mcap_reader_resume_offset(const tl_mcap_reader_t *r) { return r ? r->resume : 0; }
const char *tl_mcap_reader_errmsg(const tl_mcap_reader_t *r) { return r ? r->emsg : "NULL reader"; }

void tl_mcap_reader_stats(const tl_mcap_reader_t *r, tl_mcap_reader_stats_t *st)
{
    if (r == NULL || st == NULL)
        return;
    *st = r->st;
    st->position = r->pos;
}
