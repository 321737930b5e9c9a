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
 */
#define _POSIX_C_SOURCE 200809L
#define _FILE_OFFSET_BITS 64

#include "travlearn/mcap.h"
#include "travlearn/port.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Reader state                                                             */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint8_t *p;
    size_t cap;
} rbuf_t;

/* A record start known from a verified summary. */
typedef struct {
    uint64_t off;
    uint64_t len;                /* whole record incl. prefix, 0 if unknown */
    uint8_t op;                  /* expected opcode, 0 if any */
} anchor_t;

/* A ChunkIndex, reduced to what is checked against the chunk. */
typedef struct {
    uint64_t off, len, t0, t1, usize, csize;
} cidx_t;

enum { PH_START = 0, PH_RECORDS, PH_CHUNK, PH_AFTER_FOOTER, PH_DONE };

/* next_top: nothing to return yet, loop (distinct from every status). */
#define NEXT_AGAIN 100

#define SCAN_BLOCK ((size_t)1 << 16)
#define SUMMARY_MSG 160

struct tl_mcap_reader {
    tl_mcap_reader_options_t opt;
    int fd;                      /* -1 in memory mode */
    const uint8_t *mem;
    uint64_t size;
    char name[160];

    /* the tail, examined at open */
    int has_footer, summary_ok;
    tl_mcap_footer_t footer;
    uint64_t footer_off;         /* valid if has_footer */
    uint64_t tail_start;         /* first byte of summary/offsets/footer region */
    const uint8_t *summary;      /* [tail_start, footer_off) when loaded */
    uint64_t summary_len;
    rbuf_t summary_buf;
    anchor_t *anchors;
    size_t n_anchors;
    cidx_t *cidx;
    size_t n_cidx;
    tl_mcap_summary_t sum;
    char summary_msg[SUMMARY_MSG];

    /* streaming */
    int phase;
    int sticky;                  /* the code returned forever in PH_DONE */
    uint64_t pos;                /* next top-level record */
    uint64_t give_up_at;         /* resync found nothing: truncation here */
    int gave_up;
    int seen_data_end;
    uint64_t prev_end;           /* end (by its length) of the last record read */
    uint64_t prev_used_end;      /* end of its parsed fields (before padding) */
    uint64_t low_water;          /* scans only find positions after this */
    uint64_t pending_from;       /* a chunk's length ran over a sound chunk: */
    uint64_t pending_to;         /* reported after its contents (0: none) */
    uint64_t unknown_from;       /* the run of unknown (skipped) records */
    uint64_t unknown_to;         /* just read: [from, to), 0 if none */
    rbuf_t rbuf, cbuf, scan;
    /* Decompressed records: dbuf for the chunk being yielded, pdbuf for
     * probes (resync scans, damaged-opcode checks), so that a probe while
     * a chunk is current never overwrites its records. */
    rbuf_t dbuf, pdbuf;
    tl_mcap_codec_t *codec;

    /* current chunk */
    const uint8_t *crec;         /* its (uncompressed) records */
    uint64_t crec_len, crec_pos, chunk_off, crec_file_off;
    int crec_compressed;         /* inner records have no file offset */
    /* the previous chunk, to check the MessageIndex records after it */
    int last_chunk_ok;
    uint64_t mi_expect;          /* offset where the next MessageIndex of it may be */

    /* data section CRC */
    uint32_t dcrc;
    uint64_t dcrc_pos;

    /* last problem */
    int ecode;
    uint64_t eoff;
    uint64_t resume;             /* after SKIPPED: where reading goes on */
    char emsg[320];

    tl_mcap_reader_stats_t st;
};

/* ------------------------------------------------------------------------ */
/* Source access                                                            */
/* ------------------------------------------------------------------------ */
static void set_msg(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...)
{
    va_list ap;
    r->ecode = code;
    r->eoff = off;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
}

static int fatal(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...)
{
    va_list ap;
    r->ecode = code;
    r->eoff = off;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->phase = PH_DONE;
    r->sticky = code;
    return code;
}

static int buf_reserve(rbuf_t *b, uint64_t n)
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
static int src_read(tl_mcap_reader_t *r, uint64_t off, void *dst, size_t n)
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
            return fatal(r, TL_MCAP_ERR_IO, off, "%s: read at byte %llu failed: %s", r->name,
                         (unsigned long long)off, strerror(errno));
        }
        if (k == 0)
            return fatal(r, TL_MCAP_ERR_IO, off, "%s: file shrank while reading (byte %llu)",
                         r->name, (unsigned long long)off);
        d += k;
        off += (uint64_t)k;
        n -= (size_t)k;
    }
    return TL_MCAP_OK;
}

/* A view of n bytes at off: into the memory buffer, or read into b. */
static int src_view(tl_mcap_reader_t *r, uint64_t off, uint64_t n, rbuf_t *b,
                    const uint8_t **out)
{
    if (r->fd < 0) {
        *out = r->mem + off;
        return TL_MCAP_OK;
    }
    if (!buf_reserve(b, n ? n : 1))
        return fatal(r, TL_MCAP_ERR_NOMEM, off, "%s: out of memory for %llu bytes at byte %llu",
                     r->name, (unsigned long long)n, (unsigned long long)off);
    *out = b->p;
    return src_read(r, off, b->p, (size_t)n);
}

/* CRC of [off, off + n) read through the scan buffer. */
static int src_crc(tl_mcap_reader_t *r, uint64_t off, uint64_t n, uint32_t *crc)
{
    if (r->fd < 0) {
        *crc = tl_crc32(*crc, r->mem + off, (size_t)n);
        return TL_MCAP_OK;
    }
    if (!buf_reserve(&r->scan, SCAN_BLOCK))
        return fatal(r, TL_MCAP_ERR_NOMEM, off, "%s: out of memory", r->name);
    while (n > 0) {
        size_t part = n > SCAN_BLOCK ? SCAN_BLOCK : (size_t)n;
        int rc = src_read(r, off, r->scan.p, part);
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
static int dcrc_to(tl_mcap_reader_t *r, uint64_t off)
{
    int rc;
    if (!r->opt.verify_crcs || r->seen_data_end || off <= r->dcrc_pos)
        return TL_MCAP_OK;
    rc = src_crc(r, r->dcrc_pos, off - r->dcrc_pos, &r->dcrc);
    if (rc == TL_MCAP_OK)
        r->dcrc_pos = off;
    return rc;
}

static int dcrc_feed(tl_mcap_reader_t *r, uint64_t off, const uint8_t *prefix,
                     const uint8_t *content, uint64_t len)
{
    int rc;
    if (!r->opt.verify_crcs || r->seen_data_end)
        return TL_MCAP_OK;
    rc = dcrc_to(r, off);
    if (rc != TL_MCAP_OK)
        return rc;
    if (r->dcrc_pos != off)      /* already covered (cannot happen) */
        return TL_MCAP_OK;
    r->dcrc = tl_crc32(r->dcrc, prefix, TL_MCAP_RECORD_PREFIX);
    r->dcrc = tl_crc32(r->dcrc, content, (size_t)len);
    r->dcrc_pos = off + TL_MCAP_RECORD_PREFIX + len;
    return TL_MCAP_OK;
}

/* ------------------------------------------------------------------------ */
/* Chunk validation                                                         */
/* ------------------------------------------------------------------------ */
typedef struct {
    int kind;                    /* TL_MCAP_ERR_CORRUPT, _UNSUPPORTED, _LIMIT
                                    or _NOMEM */
    int framing_ok;              /* the record's length can be trusted */
    char msg[200];
} chunk_err_t;

static int chunk_fail(chunk_err_t *e, int kind, int framing_ok, const char *fmt, ...)
{
    va_list ap;
    e->kind = kind;
    e->framing_ok = framing_ok;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return -1;
}

/* Decompress a chunk's records into dbuf. The stored uncompressed_size is
 * checked against max_record_bytes and against what the stored bytes can
 * expand to before anything is allocated. Returns 0 or -1 with *e. */
static int inflate_chunk(tl_mcap_reader_t *r, const tl_mcap_chunk_t *k, int codec,
                         rbuf_t *dbuf, chunk_err_t *e)
{
    char why[160];
    uint64_t most = tl_mcap_codec_max_output(codec, k->records.len);
    int rc;
    if (k->uncompressed_size > r->opt.max_record_bytes)
        return chunk_fail(e, TL_MCAP_ERR_LIMIT, 1,
                          "uncompressed_size %llu exceeds the limit of %llu bytes",
                          (unsigned long long)k->uncompressed_size,
                          (unsigned long long)r->opt.max_record_bytes);
    if (k->uncompressed_size > most)
        return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                          "uncompressed_size %llu is impossible for %llu bytes of %.*s data "
                          "(at most %llu)", (unsigned long long)k->uncompressed_size,
                          (unsigned long long)k->records.len, (int)k->compression.len,
                          k->compression.data, (unsigned long long)most);
    if (!buf_reserve(dbuf, k->uncompressed_size + 1u))
        return chunk_fail(e, TL_MCAP_ERR_NOMEM, 1, "out of memory for %llu decompressed bytes",
                          (unsigned long long)k->uncompressed_size);
    why[0] = '\0';
    rc = tl_mcap_decompress(&r->codec, codec, k->records.data, k->records.len, dbuf->p,
                            k->uncompressed_size, why, sizeof why);
    if (rc != TL_MCAP_OK)
        return chunk_fail(e, rc, 1, "%s", why);
    return 0;
}

/* Check a chunk entirely: fields, decompression, CRC, every inner record,
 * message times. require_crc: only accept a chunk whose non-zero CRC
 * verifies (scanning for a resume point). A compressed chunk is
 * decompressed into dbuf. Returns 0 and *recs (the uncompressed records,
 * rec->u.chunk.uncompressed_size bytes), or -1 with *e filled. */
static int check_chunk(tl_mcap_reader_t *r, const uint8_t *content, uint64_t len,
                       tl_mcap_record_t *rec, int require_crc, rbuf_t *dbuf,
                       const uint8_t **recs, chunk_err_t *e)
{
    const char *bad = NULL;
    const tl_mcap_chunk_t *k = &rec->u.chunk;
    uint64_t i, tmin = 0, tmax = 0, nmsg = 0;
    const uint8_t *p;
    uint64_t n;
    int codec;

    if (tl_mcap_parse_record(TL_MCAP_OP_CHUNK, content, len, rec, &bad, NULL) != 1)
        return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 0, "field %s runs past the record end", bad);
    codec = tl_mcap_codec_of(k->compression.data, k->compression.len);
    if (!tl_mcap_codec_available(codec))
        return chunk_fail(e, TL_MCAP_ERR_UNSUPPORTED, 1,
                          "compression \"%.*s\" is not supported (this build reads %s)",
                          (int)(k->compression.len > 16 ? 16 : k->compression.len),
                          k->compression.data, tl_mcap_codec_list());
    if (codec == TL_MCAP_CODEC_NONE && k->uncompressed_size != k->records.len)
        return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 0,
                          "uncompressed_size %llu differs from the records length %llu",
                          (unsigned long long)k->uncompressed_size,
                          (unsigned long long)k->records.len);
    if (require_crc && k->uncompressed_crc == 0)
        return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 0, "no CRC");
    if (codec == TL_MCAP_CODEC_NONE) {
        p = k->records.data;
        n = k->records.len;
    } else {
        if (inflate_chunk(r, k, codec, dbuf, e) != 0)
            return -1;
        p = dbuf->p;
        n = k->uncompressed_size;
    }
    if ((r->opt.verify_crcs || require_crc) && k->uncompressed_crc != 0) {
        uint32_t crc = tl_crc32(0, p, (size_t)n);
        if (crc != k->uncompressed_crc)
            return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                              "CRC mismatch (stored 0x%08lx, computed 0x%08lx)",
                              (unsigned long)k->uncompressed_crc, (unsigned long)crc);
    }
    *recs = p;
    for (i = 0; i < n;) {
        tl_mcap_record_t in;
        uint8_t op;
        uint64_t ilen;
        int pr;
        if (n - i < TL_MCAP_RECORD_PREFIX)
            return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                              "inner record at chunk offset %llu: incomplete prefix",
                              (unsigned long long)i);
        op = p[i];
        ilen = le64(p + i + 1);
        if (ilen > n - i - TL_MCAP_RECORD_PREFIX)
            return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                              "inner record at chunk offset %llu: length %llu runs past the "
                              "chunk", (unsigned long long)i, (unsigned long long)ilen);
        if (op == TL_MCAP_OP_SCHEMA || op == TL_MCAP_OP_CHANNEL || op == TL_MCAP_OP_MESSAGE) {
            pr = tl_mcap_parse_record(op, p + i + TL_MCAP_RECORD_PREFIX, ilen, &in, &bad, NULL);
            if (pr < 0)
                return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                                  "inner %s at chunk offset %llu: field %s runs past its end",
                                  tl_mcap_opcode_name(op), (unsigned long long)i, bad);
            if (pr > 0 && op == TL_MCAP_OP_MESSAGE) {
                uint64_t t = in.u.message.log_time;
                if (nmsg == 0 || t < tmin)
                    tmin = t;
                if (nmsg == 0 || t > tmax)
                    tmax = t;
                nmsg++;
            }
        } else if (op < 0x10) {
            /* Headers, footers, nested chunks, indexes... never in a chunk. */
            return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                              "inner record at chunk offset %llu: opcode 0x%02x (%s) is not "
                              "allowed in a chunk", (unsigned long long)i, (unsigned)op,
                              tl_mcap_opcode_name(op));
        }
        i += TL_MCAP_RECORD_PREFIX + ilen;
    }
    if (nmsg > 0 && (tmin != k->message_start_time || tmax != k->message_end_time))
        return chunk_fail(e, TL_MCAP_ERR_CORRUPT, 1,
                          "message times %llu..%llu differ from the chunk's "
                          "message_start_time..message_end_time %llu..%llu",
                          (unsigned long long)tmin, (unsigned long long)tmax,
                          (unsigned long long)k->message_start_time,
                          (unsigned long long)k->message_end_time);
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Anchors (from a verified summary)                                        */
/* ------------------------------------------------------------------------ */
static int anchor_cmp(const void *a, const void *b)
{
    const anchor_t *x = (const anchor_t *)a, *y = (const anchor_t *)b;
    if (x->off != y->off)
        return x->off < y->off ? -1 : 1;
    /* Specific expectations first, so the dedup below keeps them. */
    if (x->op != y->op)
        return x->op > y->op ? -1 : 1;
    return x->len > y->len ? -1 : (x->len < y->len ? 1 : 0);
}

static int cidx_cmp(const void *a, const void *b)
{
    const cidx_t *x = (const cidx_t *)a, *y = (const cidx_t *)b;
    return x->off < y->off ? -1 : (x->off > y->off ? 1 : 0);
}

/* The first anchor at or after off (n_anchors if none). */
static size_t anchor_lower(const tl_mcap_reader_t *r, uint64_t off)
{
    size_t lo = 0, hi = r->n_anchors;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->anchors[mid].off < off)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static const cidx_t *cidx_find(const tl_mcap_reader_t *r, uint64_t off)
{
    size_t lo = 0, hi = r->n_cidx;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->cidx[mid].off < off)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < r->n_cidx && r->cidx[lo].off == off ? &r->cidx[lo] : NULL;
}

static int add_anchor(anchor_t *a, size_t *n, size_t cap, uint64_t off, uint64_t len, uint8_t op)
{
    if (*n >= cap)
        return 0;
    a[*n].off = off;
    a[*n].len = len;
    a[*n].op = op;
    (*n)++;
    return 1;
}

/* An indexed record (attachment, metadata) at [off, off + len), when the
 * index is plausible within the data section ending at lim: an anchor at
 * the record and one where the next record must start. */
static void add_indexed_record(anchor_t *a, size_t *n, size_t cap, uint64_t lim, uint64_t off,
                               uint64_t len, uint8_t op)
{
    if (off >= TL_MCAP_MAGIC_SIZE && off < lim && len <= lim - off &&
        len >= TL_MCAP_RECORD_PREFIX) {
        (void)add_anchor(a, n, cap, off, len, op);
        (void)add_anchor(a, n, cap, off + len, 0, 0);
    }
}

/* ------------------------------------------------------------------------ */
/* Open: the tail and the summary                                           */
/* ------------------------------------------------------------------------ */
static void summary_problem(tl_mcap_reader_t *r, const char *fmt, ...)
{
    va_list ap;
    r->summary_ok = 0;
    va_start(ap, fmt);
    vsnprintf(r->summary_msg, sizeof r->summary_msg, fmt, ap);
    va_end(ap);
}

/* Parse the loaded summary: counts, statistics, chunk indexes, anchors. */
static int load_summary_records(tl_mcap_reader_t *r)
{
    uint64_t i = 0, n = r->summary_len, lim = r->footer_off;
    size_t cap_a, n_a = 0, n_c = 0;
    const uint8_t *p = r->summary;
    tl_mcap_summary_t *s = &r->sum;

    /* Each summary record is at least 9 bytes and yields at most
     * (2 + 65535) anchors (a chunk index: chunk, MI run end and one per
     * message index); bound the allocation by the summary size. */
    cap_a = (size_t)(n / TL_MCAP_RECORD_PREFIX) * 4u + 4u;
    r->anchors = (anchor_t *)calloc(cap_a, sizeof *r->anchors);
    r->cidx = (cidx_t *)calloc((size_t)(n / TL_MCAP_RECORD_PREFIX) + 1u, sizeof *r->cidx);
    if (r->anchors == NULL || r->cidx == NULL)
        return fatal(r, TL_MCAP_ERR_NOMEM, 0, "%s: out of memory for the summary", r->name);

    while (i < n) {
        tl_mcap_record_t rec;
        const char *bad = NULL;
        uint8_t op;
        uint64_t len;
        int pr;
        if (n - i < TL_MCAP_RECORD_PREFIX) {
            summary_problem(r, "summary record at byte %llu: incomplete",
                            (unsigned long long)(r->tail_start + i));
            return TL_MCAP_OK;
        }
        op = p[i];
        len = le64(p + i + 1);
        if (len > n - i - TL_MCAP_RECORD_PREFIX) {
            summary_problem(r, "summary record at byte %llu: length runs past the footer",
                            (unsigned long long)(r->tail_start + i));
            return TL_MCAP_OK;
        }
        pr = tl_mcap_parse_record(op, p + i + TL_MCAP_RECORD_PREFIX, len, &rec, &bad, NULL);
        if (pr < 0) {
            summary_problem(r, "summary %s at byte %llu: field %s runs past its end",
                            tl_mcap_opcode_name(op), (unsigned long long)(r->tail_start + i),
                            bad);
            return TL_MCAP_OK;
        }
        if (pr > 0) {
            switch (op) {
            case TL_MCAP_OP_SCHEMA: s->n_schemas++; break;
            case TL_MCAP_OP_CHANNEL: s->n_channels++; break;
            case TL_MCAP_OP_STATISTICS:
                s->has_statistics = 1;
                s->statistics = rec.u.statistics;
                break;
            case TL_MCAP_OP_CHUNK_INDEX: {
                const tl_mcap_chunk_index_t *ci = &rec.u.chunk_index;
                uint32_t j;
                if (s->n_chunk_indexes == 0 || ci->message_start_time < s->chunks_start_time)
                    s->chunks_start_time = ci->message_start_time;
                if (s->n_chunk_indexes == 0 || ci->message_end_time > s->chunks_end_time)
                    s->chunks_end_time = ci->message_end_time;
                s->n_chunk_indexes++;
                /* Only plausible entries become anchors. */
                if (ci->chunk_start_offset < TL_MCAP_MAGIC_SIZE || ci->chunk_start_offset > lim ||
                    ci->chunk_length > lim - ci->chunk_start_offset ||
                    ci->chunk_length < TL_MCAP_RECORD_PREFIX)
                    break;
                r->cidx[n_c].off = ci->chunk_start_offset;
                r->cidx[n_c].len = ci->chunk_length;
                r->cidx[n_c].t0 = ci->message_start_time;
                r->cidx[n_c].t1 = ci->message_end_time;
                r->cidx[n_c].usize = ci->uncompressed_size;
                r->cidx[n_c].csize = ci->compressed_size;
                n_c++;
                (void)add_anchor(r->anchors, &n_a, cap_a, ci->chunk_start_offset,
                                 ci->chunk_length, TL_MCAP_OP_CHUNK);
                if (ci->message_index_length <= lim - ci->chunk_start_offset - ci->chunk_length)
                    (void)add_anchor(r->anchors, &n_a, cap_a,
                                     ci->chunk_start_offset + ci->chunk_length +
                                         ci->message_index_length, 0, 0);
                for (j = 0; j < ci->message_index_offsets.count; j++) {
                    uint64_t mo;
                    tl_mcap_idmap_get(&ci->message_index_offsets, j, NULL, &mo);
                    if (mo >= TL_MCAP_MAGIC_SIZE && mo < lim &&
                        !add_anchor(r->anchors, &n_a, cap_a, mo, 0, TL_MCAP_OP_MESSAGE_INDEX))
                        break;
                }
                break;
            }
            case TL_MCAP_OP_ATTACHMENT_INDEX: {
                s->n_attachment_indexes++;
                add_indexed_record(r->anchors, &n_a, cap_a, lim, rec.u.attachment_index.offset,
                                   rec.u.attachment_index.length, TL_MCAP_OP_ATTACHMENT);
                break;
            }
            case TL_MCAP_OP_METADATA_INDEX: {
                s->n_metadata_indexes++;
                add_indexed_record(r->anchors, &n_a, cap_a, lim, rec.u.metadata_index.offset,
                                   rec.u.metadata_index.length, TL_MCAP_OP_METADATA);
                break;
            }
            default:
                break;
            }
        }
        i += TL_MCAP_RECORD_PREFIX + len;
    }

    /* DataEnd sits right before the summary (if it is there: a writer
     * may pad it), the footer after it. A 4-byte record ending right at
     * the summary is taken as the DataEnd even with another opcode: no
     * other record of the spec is that small, and a damaged DataEnd opcode
     * would otherwise read as an unknown record, skipped silently. */
    if (r->tail_start >= TL_MCAP_MAGIC_SIZE + 13u) {
        uint8_t de[TL_MCAP_RECORD_PREFIX];
        int rc = src_read(r, r->tail_start - 13u, de, sizeof de);
        if (rc != TL_MCAP_OK)
            return rc;
        if (le64(de + 1) == 4u)
            (void)add_anchor(r->anchors, &n_a, cap_a, r->tail_start - 13u, 13u,
                             TL_MCAP_OP_DATA_END);
    }
    (void)add_anchor(r->anchors, &n_a, cap_a, r->tail_start, 0, 0);
    (void)add_anchor(r->anchors, &n_a, cap_a, r->footer_off, 0, TL_MCAP_OP_FOOTER);

    qsort(r->anchors, n_a, sizeof *r->anchors, anchor_cmp);
    {
        size_t a, b = 0;
        for (a = 0; a < n_a; a++)
            if (b == 0 || r->anchors[b - 1].off != r->anchors[a].off)
                r->anchors[b++] = r->anchors[a];
        n_a = b;
    }
    qsort(r->cidx, n_c, sizeof *r->cidx, cidx_cmp);
    r->n_anchors = n_a;
    r->n_cidx = n_c;
    return TL_MCAP_OK;
}

static int examine_tail(tl_mcap_reader_t *r)
{
    uint8_t t[TL_MCAP_RECORD_PREFIX + 20 + TL_MCAP_MAGIC_SIZE];
    uint64_t fo, start, crc_end;
    int rc;
    tl_mcap_footer_t *f = &r->footer;

    r->sum.problem = r->summary_msg;
    snprintf(r->summary_msg, sizeof r->summary_msg, "no footer: the file is truncated");
    if (r->size < TL_MCAP_MAGIC_SIZE + sizeof t)
        return TL_MCAP_OK;
    fo = r->size - sizeof t;
    rc = src_read(r, fo, t, sizeof t);
    if (rc != TL_MCAP_OK)
        return rc;
    if (t[0] != TL_MCAP_OP_FOOTER || le64(t + 1) != 20u ||
        memcmp(t + 29, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE) != 0)
        return TL_MCAP_OK;
    r->has_footer = 1;
    r->footer_off = fo;
    f->summary_start = le64(t + 9);
    f->summary_offset_start = le64(t + 17);
    f->summary_crc = le32(t + 25);
    r->sum.has_footer = 1;
    r->sum.footer = *f;

    /* The summary CRC runs from the summary (or the summary offsets, or
     * the footer) through the footer's summary_offset_start. */
    start = f->summary_start ? f->summary_start
                             : (f->summary_offset_start ? f->summary_offset_start : fo);
    if (start < TL_MCAP_MAGIC_SIZE || start > fo ||
        (f->summary_offset_start != 0 &&
         (f->summary_offset_start < start || f->summary_offset_start > fo))) {
        summary_problem(r, "footer at byte %llu: summary_start %llu / summary_offset_start "
                        "%llu out of range", (unsigned long long)fo,
                        (unsigned long long)f->summary_start,
                        (unsigned long long)f->summary_offset_start);
        return TL_MCAP_OK;
    }
    r->tail_start = start;
    crc_end = fo + 25u;
    if (r->opt.verify_crcs && f->summary_crc != 0) {
        uint32_t crc = 0;
        rc = src_crc(r, start, crc_end - start, &crc);
        if (rc != TL_MCAP_OK)
            return rc;
        if (crc != f->summary_crc) {
            summary_problem(r, "footer at byte %llu: summary CRC mismatch (stored 0x%08lx, "
                            "computed 0x%08lx)", (unsigned long long)fo,
                            (unsigned long)f->summary_crc, (unsigned long)crc);
            return TL_MCAP_OK;
        }
    }
    r->summary_ok = 1;
    r->summary_msg[0] = '\0';
    r->summary_len = fo - start;
    if (r->summary_len > r->opt.max_record_bytes) {
        summary_problem(r, "summary of %llu bytes is larger than the limit",
                        (unsigned long long)r->summary_len);
        return TL_MCAP_OK;
    }
    rc = src_view(r, start, r->summary_len, &r->summary_buf, &r->summary);
    if (rc != TL_MCAP_OK)
        return rc;
    rc = load_summary_records(r);
    if (rc != TL_MCAP_OK)
        return rc;
    r->sum.summary_ok = r->summary_ok;
    if (!r->summary_ok) {
        free(r->anchors);
        free(r->cidx);
        r->anchors = NULL;
        r->cidx = NULL;
        r->n_anchors = r->n_cidx = 0;
    }
    return TL_MCAP_OK;
}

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
    r->phase = PH_START;
    snprintf(r->name, sizeof r->name, "%s", name);
    r->emsg[0] = '\0';
    if (!buf_reserve(&r->rbuf, 4096)) {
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
    rc = examine_tail(r);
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
/* Resynchronisation                                                        */
/* ------------------------------------------------------------------------ */

/* Where records before the footer must end. */
static uint64_t data_limit(const tl_mcap_reader_t *r)
{
    return r->has_footer ? r->footer_off : r->size;
}

/* Longest compression name a probe considers ("zstd", "lz4" and room). */
#define PROBE_NAME_MAX 16u

/* Cheap header checks of a chunk candidate whose content starts with h
 * (hlen bytes, at least 32 + 4 + PROBE_NAME_MAX + 8 or the whole content):
 * no padding after the records, a compression this build reads, a
 * plausible uncompressed_size. 1 plausible, 0 not. */
static int chunk_header_plausible(const tl_mcap_reader_t *r, const uint8_t *h, uint64_t hlen,
                                  uint64_t len, int require_crc)
{
    uint32_t nlen;
    uint64_t rlen, usize;
    int codec;
    if (len < 40u || hlen < 32u || (require_crc && le32(h + 24) == 0))
        return 0;
    nlen = le32(h + 28);
    usize = le64(h + 16);
    if (nlen > PROBE_NAME_MAX || len - 40u < nlen || hlen < 40u + (uint64_t)nlen)
        return 0;
    rlen = le64(h + 32 + nlen);
    if (rlen != len - 40u - nlen)
        return 0;
    codec = tl_mcap_codec_of((const char *)h + 32, nlen);
    if (!tl_mcap_codec_available(codec))
        return 0;
    if (codec == TL_MCAP_CODEC_NONE)
        return usize == rlen;
    return usize <= r->opt.max_record_bytes && usize <= tl_mcap_codec_max_output(codec, rlen);
}

/* Is there a sound chunk at p (whose CRC verifies)? Uses cbuf and pdbuf. */
static int probe_chunk(tl_mcap_reader_t *r, uint64_t p, uint64_t len, int require_crc)
{
    uint8_t h[8 + 8 + 8 + 4 + 4 + PROBE_NAME_MAX + 8];
    size_t hn = sizeof h;
    const uint8_t *content, *recs;
    tl_mcap_record_t rec;
    chunk_err_t e;
    if (len < 40u || len > r->opt.max_record_bytes)
        return 0;
    if (hn > len)
        hn = (size_t)len;
    /* Cheap header checks before reading the whole candidate. */
    if (src_read(r, p + TL_MCAP_RECORD_PREFIX, h, hn) != TL_MCAP_OK)
        return -1;
    if (!chunk_header_plausible(r, h, hn, len, require_crc))
        return 0;
    if (src_view(r, p + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content) != TL_MCAP_OK)
        return -1;
    return check_chunk(r, content, len, &rec, require_crc, &r->pdbuf, &recs, &e) == 0;
}

/* A weak check of a resume point: the record at p parses, and the one
 * after it starts plausibly. Returns 1 yes, 0 no, -1 fatal I/O. */
static int probe_weak(tl_mcap_reader_t *r, uint64_t p)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t lim = data_limit(r), len, next;
    const uint8_t *content;
    tl_mcap_record_t rec;
    const char *bad = NULL;
    uint8_t op;
    if (p == lim)
        return 1;                /* the footer, or the end of a cut file */
    if (p > lim || lim - p < TL_MCAP_RECORD_PREFIX)
        return 0;
    if (src_read(r, p, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    op = pre[0];
    len = le64(pre + 1);
    if (op == 0 || op > TL_MCAP_OP_DATA_END || len > lim - p - TL_MCAP_RECORD_PREFIX ||
        len > r->opt.max_record_bytes)
        return 0;
    if (op == TL_MCAP_OP_CHUNK)
        return probe_chunk(r, p, len, 0);
    if (src_view(r, p + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content) != TL_MCAP_OK)
        return -1;
    if (tl_mcap_parse_record(op, content, len, &rec, &bad, NULL) < 0)
        return 0;
    next = p + TL_MCAP_RECORD_PREFIX + len;
    if (next == lim)
        return 1;
    if (lim - next < TL_MCAP_RECORD_PREFIX)
        return 0;
    if (src_read(r, next, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    len = le64(pre + 1);
    return pre[0] != 0 && len <= lim - next - TL_MCAP_RECORD_PREFIX;
}

/* The first offset in [from, upto) where a chunk whose CRC verifies
 * starts (or the expected DataEnd of a complete file). Returns 1 and
 * *found, 0 if none, -1 on a fatal error. */
static int scan_strong(tl_mcap_reader_t *r, uint64_t from, uint64_t upto, uint64_t *found)
{
    uint64_t lim = data_limit(r), p = from, dend = UINT64_MAX;
    if (upto > lim)
        upto = lim;
    if (r->has_footer && r->tail_start >= TL_MCAP_MAGIC_SIZE + 13u)
        dend = r->tail_start - 13u;
    else if (r->has_footer && r->footer_off >= TL_MCAP_MAGIC_SIZE + 13u)
        dend = r->footer_off - 13u;
    if (!buf_reserve(&r->scan, SCAN_BLOCK + TL_MCAP_RECORD_PREFIX))
        return fatal(r, TL_MCAP_ERR_NOMEM, from, "%s: out of memory", r->name);
    while (p < upto) {
        size_t blk = upto - p > SCAN_BLOCK ? SCAN_BLOCK : (size_t)(upto - p);
        size_t avail = lim - p > SCAN_BLOCK + TL_MCAP_RECORD_PREFIX
                           ? SCAN_BLOCK + TL_MCAP_RECORD_PREFIX
                           : (size_t)(lim - p);
        size_t j;
        const uint8_t *b;
        if (r->fd < 0) {
            b = r->mem + p;
        } else {
            if (src_read(r, p, r->scan.p, avail) != TL_MCAP_OK)
                return -1;
            b = r->scan.p;
        }
        for (j = 0; j < blk; j++) {
            uint64_t q = p + j, len;
            int pc;
            if (b[j] != TL_MCAP_OP_CHUNK && b[j] != TL_MCAP_OP_DATA_END)
                continue;
            if (lim - q < TL_MCAP_RECORD_PREFIX)
                continue;
            if (avail - j >= TL_MCAP_RECORD_PREFIX) {
                len = le64(b + j + 1);
            } else {
                uint8_t pre[TL_MCAP_RECORD_PREFIX];
                if (src_read(r, q, pre, sizeof pre) != TL_MCAP_OK)
                    return -1;
                len = le64(pre + 1);
            }
            if (len > lim - q - TL_MCAP_RECORD_PREFIX)
                continue;
            if (b[j] == TL_MCAP_OP_DATA_END) {
                if (q == dend && len == 4) {
                    *found = q;
                    return 1;
                }
                continue;
            }
            /* probe_chunk reads into cbuf, never into the scan buffer */
            pc = probe_chunk(r, q, len, 1);
            if (pc < 0)
                return -1;
            if (pc > 0) {
                *found = q;
                return 1;
            }
        }
        p += blk;
    }
    return 0;
}

/* Does a chunk (by opcode and a length that fits) start at p? Then it is
 * worth visiting even if damaged: its damage is reported at its offset. */
static int chunk_prefix_at(tl_mcap_reader_t *r, uint64_t p)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t lim = data_limit(r), len;
    if (p >= lim || lim - p < TL_MCAP_RECORD_PREFIX + 40u)
        return 0;
    if (src_read(r, p, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    len = le64(pre + 1);
    return pre[0] == TL_MCAP_OP_CHUNK && len >= 40u && len <= lim - p - TL_MCAP_RECORD_PREFIX;
}

/* Where a scan for a resume point starts after damage at x. If x was
 * reached through the previous record's length, that length may be the
 * damaged part (a chunk that grew hides the next one): scan from the end
 * of its parsed fields. Found positions only increase, so no loop. */
static uint64_t scan_start(const tl_mcap_reader_t *r, uint64_t x)
{
    uint64_t from = x + 1;
    if (r->prev_end == x && r->prev_used_end < x)
        from = r->prev_used_end;
    if (from <= r->low_water)
        from = r->low_water + 1;
    return from;
}

/* Choose where to go on after damage at x. `end` is where the damaged
 * record ends by its own length (0 if unknown); framing_ok says the length
 * is trusted. Sets r->pos; returns TL_MCAP_OK or a fatal error. */
static int resync(tl_mcap_reader_t *r, uint64_t x, uint64_t end, int framing_ok)
{
    uint64_t lim = data_limit(r), next_anchor = UINT64_MAX, found = 0, from;
    size_t ai = anchor_lower(r, x + 1);
    int pr, end_ok;
    if (ai < r->n_anchors)
        next_anchor = r->anchors[ai].off;
    end_ok = end > x && end <= lim && end <= next_anchor;
    if (end_ok && (framing_ok || end == next_anchor)) {
        r->pos = end;
        return TL_MCAP_OK;
    }
    if (r->n_anchors > 0) {
        /* A verified summary: the record after this one if it is sound
         * (e.g. a channel after a damaged schema), else the next anchor. */
        if (end_ok) {
            pr = probe_weak(r, end);
            if (pr < 0)
                return r->sticky;
            if (pr > 0) {
                r->pos = end;
                return TL_MCAP_OK;
            }
        }
        if (next_anchor <= lim) {
            r->pos = next_anchor;
            return TL_MCAP_OK;
        }
    }
    /* No summary to go by. A sound chunk inside the damaged record's
     * extent beats trusting its (possibly damaged) length; then the record
     * after it, if it is a chunk (to report it) or looks sound; then any
     * sound chunk further on. */
    from = scan_start(r, x);
    if (end_ok) {
        pr = scan_strong(r, from, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0) {
            r->pos = found;
            r->low_water = found;
            return TL_MCAP_OK;
        }
        pr = chunk_prefix_at(r, end);
        if (pr == 0)
            pr = probe_weak(r, end);
        if (pr < 0)
            return r->sticky;
        if (pr > 0) {
            r->pos = end;
            return TL_MCAP_OK;
        }
        if (end > from)
            from = end;
    }
    pr = scan_strong(r, from, lim, &found);
    if (pr < 0)
        return r->sticky;
    if (pr > 0) {
        r->pos = found;
        r->low_water = found;
        return TL_MCAP_OK;
    }
    if (r->has_footer) {
        r->pos = r->footer_off;
        return TL_MCAP_OK;
    }
    /* Nothing readable after x: the file is effectively cut there. */
    r->gave_up = 1;
    r->give_up_at = x;
    r->pos = r->size;
    return TL_MCAP_OK;
}

/* Without a verified summary, a record whose length was damaged upwards
 * can swallow the records after it (an unknown record is skipped whole).
 * So the bytes past a record's parsed fields - padding, or an unknown
 * record's content - are checked for a sound chunk. Normally they are
 * empty (our writer never pads), so this costs nothing. Returns 1 and
 * *found, 0, or -1 (fatal). */
static int swallowed_chunk(tl_mcap_reader_t *r, uint64_t from, uint64_t end, uint64_t *found)
{
    if (r->n_anchors > 0 || from >= end)
        return 0;
    if (from <= r->low_water)
        from = r->low_water + 1;
    return from < end ? scan_strong(r, from, end, found) : 0;
}

/* Report damage at x, going on at `to` (SKIP) or stopping (STOP). */
static int damage_to(tl_mcap_reader_t *r, uint64_t x, uint64_t to, const char *fmt, ...)
{
    va_list ap;
    r->ecode = TL_MCAP_ERR_CORRUPT;
    r->eoff = x;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->st.damaged++;
    r->last_chunk_ok = 0;
    if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
        r->phase = PH_DONE;
        r->sticky = TL_MCAP_ERR_CORRUPT;
        return TL_MCAP_ERR_CORRUPT;
    }
    r->phase = PH_RECORDS;
    r->pos = to;
    r->low_water = to;
    r->resume = to;
    return TL_MCAP_SKIPPED;
}

/* Report damage at x. STOP: fatal. SKIP: resync and return SKIPPED. */
static int damage(tl_mcap_reader_t *r, int kind, uint64_t x, uint64_t end, int framing_ok,
                  int is_chunk, const char *fmt, ...)
{
    va_list ap;
    int rc;
    r->ecode = kind;
    r->eoff = x;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->st.damaged++;
    if (is_chunk)
        r->st.damaged_chunks++;
    if (r->n_anchors == 0 && r->unknown_to == x && r->unknown_from < x) {
        /* Without a summary, unknown records right before damage may be a
         * chunk whose opcode and length were damaged: the damage starts
         * there (a verified summary would have named it at its offset). */
        size_t l = strlen(r->emsg);
        r->eoff = r->unknown_from;
        snprintf(r->emsg + l, sizeof r->emsg - l, " (after unknown record(s) from byte %llu, "
                 "taken as part of the damage)", (unsigned long long)r->unknown_from);
    }
    r->last_chunk_ok = 0;
    r->phase = PH_RECORDS;
    if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
        r->phase = PH_DONE;
        r->sticky = kind;
        return kind;
    }
    rc = resync(r, x, end, framing_ok);
    if (rc != TL_MCAP_OK)
        return rc;
    r->resume = r->gave_up ? r->size : r->pos;
    {
        size_t l = strlen(r->emsg);
        if (r->gave_up)
            snprintf(r->emsg + l, sizeof r->emsg - l, "; nothing readable follows");
        else
            snprintf(r->emsg + l, sizeof r->emsg - l, "; going on at byte %llu",
                     (unsigned long long)r->pos);
    }
    return TL_MCAP_SKIPPED;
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
    r->phase = PH_DONE;
    r->sticky = TL_MCAP_TRUNCATED;
    return TL_MCAP_TRUNCATED;
}

static int start(tl_mcap_reader_t *r)
{
    uint8_t m[TL_MCAP_MAGIC_SIZE];
    size_t n = r->size < TL_MCAP_MAGIC_SIZE ? (size_t)r->size : TL_MCAP_MAGIC_SIZE;
    int rc = src_read(r, 0, m, n);
    if (rc != TL_MCAP_OK)
        return rc;
    if (memcmp(m, TL_MCAP_MAGIC, n) != 0)
        return fatal(r, TL_MCAP_ERR_FORMAT, 0, "%s: not an MCAP file (bad magic at byte 0)",
                     r->name);
    if (n < TL_MCAP_MAGIC_SIZE)
        return truncated(r, 0, "%s: file of %llu bytes ends inside the magic: truncated, "
                         "nothing to read", r->name, (unsigned long long)r->size);
    r->pos = TL_MCAP_MAGIC_SIZE;
    r->phase = PH_RECORDS;
    return TL_MCAP_OK;
}

/* The next inner record of the current (already verified) chunk. */
static int next_in_chunk(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
{
    while (r->crec_pos < r->crec_len) {
        const uint8_t *p = r->crec + r->crec_pos;
        uint8_t op = p[0];
        uint64_t len = le64(p + 1), at = r->crec_pos;
        const char *bad = NULL;
        r->crec_pos += TL_MCAP_RECORD_PREFIX + len;
        if (op != TL_MCAP_OP_SCHEMA && op != TL_MCAP_OP_CHANNEL && op != TL_MCAP_OP_MESSAGE)
            continue;
        if (tl_mcap_parse_record(op, p + TL_MCAP_RECORD_PREFIX, len, rec, &bad, NULL) != 1)
            continue;            /* ignored (schema id 0); errors were ruled out */
        /* Records of a compressed chunk exist only decompressed: they are
         * placed at the chunk's offset. */
        rec->offset = r->crec_compressed ? r->chunk_off : r->crec_file_off + at;
        rec->in_chunk = 1;
        rec->chunk_offset = r->chunk_off;
        rec->chunk_data_offset = at;
        r->st.records++;
        if (op == TL_MCAP_OP_MESSAGE)
            r->st.messages++;
        return 1;
    }
    return 0;
}

/* Does a MessageIndex agree with the chunk just read? */
static int check_message_index(const tl_mcap_reader_t *r, const tl_mcap_message_index_t *mi,
                               char *why, size_t whylen)
{
    uint32_t i;
    for (i = 0; i < mi->records.count; i++) {
        uint64_t t, o;
        const uint8_t *p;
        tl_mcap_msgidx_get(&mi->records, i, &t, &o);
        if (o > r->crec_len || r->crec_len - o < TL_MCAP_RECORD_PREFIX + 22u) {
            snprintf(why, whylen, "entry %lu: offset %llu is outside the chunk", (unsigned long)i,
                     (unsigned long long)o);
            return 0;
        }
        p = r->crec + o;
        if (p[0] != TL_MCAP_OP_MESSAGE || le16(p + 9) != mi->channel_id || le64(p + 15) != t) {
            snprintf(why, whylen, "entry %lu: no message of channel %u at time %llu at chunk "
                     "offset %llu", (unsigned long)i, (unsigned)mi->channel_id,
                     (unsigned long long)t, (unsigned long long)o);
            return 0;
        }
    }
    return 1;
}

static int next_top(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t x = r->pos, lim = data_limit(r), len, end;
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
    rc = src_read(r, x, pre, sizeof pre);
    if (rc != TL_MCAP_OK)
        return rc;
    op = pre[0];
    len = le64(pre + 1);

    /* Bounds: past the footer of a complete file is damage; past the end
     * of a cut file is the truncation, unless sound data follows. */
    if (r->has_footer && x == r->footer_off) {
        lim = r->size - TL_MCAP_MAGIC_SIZE;
    } else if (r->has_footer && x > r->footer_off) {
        return damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, 0,
                      "%s: record at byte %llu lies past the footer at byte %llu", r->name,
                      (unsigned long long)x, (unsigned long long)r->footer_off);
    }
    if (lim - x < TL_MCAP_RECORD_PREFIX || len > lim - x - TL_MCAP_RECORD_PREFIX) {
        uint64_t found;
        if (r->has_footer)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, op == TL_MCAP_OP_CHUNK,
                          "%s: %s record at byte %llu: length %llu runs past the footer at "
                          "byte %llu", r->name, tl_mcap_opcode_name(op),
                          (unsigned long long)x, (unsigned long long)len,
                          (unsigned long long)r->footer_off);
        pr = scan_strong(r, scan_start(r, x), r->size, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, 0, 0, op == TL_MCAP_OP_CHUNK,
                          "%s: %s record at byte %llu: length %llu runs past the end of the "
                          "file, but a sound chunk follows at byte %llu", r->name,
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
        size_t ai = anchor_lower(r, x);
        if (ai < r->n_anchors && r->anchors[ai].off == x) {
            const anchor_t *a = &r->anchors[ai];
            if (a->op != 0 && a->op != op)
                return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, a->op == TL_MCAP_OP_CHUNK,
                              "%s: record at byte %llu has opcode 0x%02x (%s) but the summary "
                              "lists a %s there", r->name, (unsigned long long)x, (unsigned)op,
                              tl_mcap_opcode_name(op), tl_mcap_opcode_name(a->op));
            if (a->len != 0 && a->len != TL_MCAP_RECORD_PREFIX + len)
                return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, op == TL_MCAP_OP_CHUNK,
                              "%s: %s at byte %llu has length %llu but the summary says %llu",
                              r->name, tl_mcap_opcode_name(op), (unsigned long long)x,
                              (unsigned long long)(TL_MCAP_RECORD_PREFIX + len),
                              (unsigned long long)a->len);
            ai++;
        }
        if (ai < r->n_anchors && r->anchors[ai].off < end)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, op == TL_MCAP_OP_CHUNK,
                          "%s: %s record at byte %llu (length %llu) overlaps the %s that the "
                          "summary lists at byte %llu", r->name, tl_mcap_opcode_name(op),
                          (unsigned long long)x, (unsigned long long)len,
                          r->anchors[ai].op ? tl_mcap_opcode_name(r->anchors[ai].op)
                                            : "record",
                          (unsigned long long)r->anchors[ai].off);
    }

    if (len > r->opt.max_record_bytes)
        return damage(r, TL_MCAP_ERR_LIMIT, x, end, 1, op == TL_MCAP_OP_CHUNK,
                      "%s: %s record at byte %llu: length %llu exceeds the limit of %llu bytes",
                      r->name, tl_mcap_opcode_name(op), (unsigned long long)x,
                      (unsigned long long)len, (unsigned long long)r->opt.max_record_bytes);

    if (op == TL_MCAP_OP_CHUNK) {
        chunk_err_t e;
        const cidx_t *ci;
        const uint8_t *recs = NULL;
        rc = src_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content);
        if (rc != TL_MCAP_OK)
            return rc;
        if (check_chunk(r, content, len, rec, 0, &r->dbuf, &recs, &e) != 0)
            return damage(r, e.kind, x, end, e.framing_ok, 1, "%s: chunk at byte %llu: %s",
                          r->name, (unsigned long long)x, e.msg);
        ci = cidx_find(r, x);
        if (ci != NULL && (ci->t0 != rec->u.chunk.message_start_time ||
                           ci->t1 != rec->u.chunk.message_end_time ||
                           ci->usize != rec->u.chunk.uncompressed_size ||
                           ci->csize != rec->u.chunk.records.len))
            return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 1,
                          "%s: chunk at byte %llu differs from its ChunkIndex in the summary "
                          "(times or sizes)", r->name, (unsigned long long)x);
        rc = dcrc_feed(r, x, pre, content, len);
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
            pr = swallowed_chunk(r, r->prev_used_end, end, &found);
            if (pr < 0)
                return r->sticky;
            if (pr > 0) {
                /* Check_chunk/probe used cbuf: read this chunk again. */
                rc = src_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content);
                if (rc != TL_MCAP_OK)
                    return rc;
                if (tl_mcap_parse_record(TL_MCAP_OP_CHUNK, content, len, rec, &bad, NULL) != 1)
                    return fatal(r, TL_MCAP_ERR_IO, x, "%s: chunk at byte %llu changed while "
                                 "reading", r->name, (unsigned long long)x);
                /* (decompressed records are in dbuf, which probes leave) */
                if (!r->crec_compressed)
                    r->crec = rec->u.chunk.records.data;
                r->pending_from = r->prev_used_end;
                r->pending_to = found;
            }
        }
        r->phase = PH_CHUNK;
        r->st.chunks++;
        r->st.records++;
        return TL_MCAP_OK;
    }

    rc = src_view(r, x + TL_MCAP_RECORD_PREFIX, len, &r->rbuf, &content);
    if (rc != TL_MCAP_OK)
        return rc;

    /* A record that holds a sound chunk (CRC verified) is a
     * chunk whose opcode byte was damaged: without this, 0x06 -> 0x05
     * would read as a bogus Message and the frame would vanish silently. */
    if (chunk_header_plausible(r, content, len, len, 1)) {
        tl_mcap_record_t tmp;
        chunk_err_t e;
        const uint8_t *recs;
        if (check_chunk(r, content, len, &tmp, 1, &r->pdbuf, &recs, &e) == 0)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 1,
                          "%s: chunk at byte %llu: opcode 0x%02x (%s) instead of 0x06 (the "
                          "content is a sound chunk)", r->name, (unsigned long long)x,
                          (unsigned)op, tl_mcap_opcode_name(op));
    }

    if (op == 0 || op > TL_MCAP_OP_DATA_END) {
        /* Unknown (reserved or private): skipped. */
        uint64_t found;
        if (op == 0)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, 0,
                          "%s: record at byte %llu has the invalid opcode 0x00", r->name,
                          (unsigned long long)x);
        pr = swallowed_chunk(r, x + TL_MCAP_RECORD_PREFIX, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return damage_to(r, x, found, "%s: unknown record (opcode 0x%02x) at byte %llu: "
                             "its length %llu runs over a sound chunk at byte %llu (damaged "
                             "record); going on there", r->name, (unsigned)op,
                             (unsigned long long)x, (unsigned long long)len,
                             (unsigned long long)found);
        rc = dcrc_feed(r, x, pre, content, len);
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
        return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 0, 0,
                      "%s: %s record at byte %llu: field %s runs past the record's end "
                      "(length %llu)", r->name, tl_mcap_opcode_name(op), (unsigned long long)x,
                      bad, (unsigned long long)len);
    if (pr == 0) {               /* ignored (a Schema with id 0) */
        rc = dcrc_feed(r, x, pre, content, len);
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
        pr = swallowed_chunk(r, x + TL_MCAP_RECORD_PREFIX + used, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0)
            return damage_to(r, x, found, "%s: %s record at byte %llu: its length %llu runs "
                             "over a sound chunk at byte %llu (damaged length); going on there",
                             r->name, tl_mcap_opcode_name(op), (unsigned long long)x,
                             (unsigned long long)len, (unsigned long long)found);
    }

    switch (op) {
    case TL_MCAP_OP_MESSAGE_INDEX:
        if (r->last_chunk_ok && r->mi_expect == x) {
            char why[160];
            if (!check_message_index(r, &rec->u.message_index, why, sizeof why))
                return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                              "%s: message index at byte %llu (after the chunk at byte %llu): "
                              "%s", r->name, (unsigned long long)x,
                              (unsigned long long)r->chunk_off, why);
            r->mi_expect = end;
        }
        break;
    case TL_MCAP_OP_ATTACHMENT:
        if (r->opt.verify_crcs && rec->u.attachment.crc != 0) {
            uint32_t crc = tl_crc32(0, content, (size_t)(rec->u.attachment.data.data +
                                                         rec->u.attachment.data.len - content));
            if (crc != rec->u.attachment.crc)
                return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                              "%s: attachment at byte %llu: CRC mismatch (stored 0x%08lx, "
                              "computed 0x%08lx)", r->name, (unsigned long long)x,
                              (unsigned long)rec->u.attachment.crc, (unsigned long)crc);
        }
        break;
    case TL_MCAP_OP_DATA_END:
        if (r->opt.verify_crcs && !r->seen_data_end &&
            rec->u.data_end.data_section_crc != 0) {
            rc = dcrc_to(r, x);
            if (rc != TL_MCAP_OK)
                return rc;
            r->seen_data_end = 1;
            if (r->dcrc != rec->u.data_end.data_section_crc)
                return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                              "%s: data end at byte %llu: data section CRC mismatch (stored "
                              "0x%08lx, computed 0x%08lx): a record outside the chunks is "
                              "damaged", r->name, (unsigned long long)x,
                              (unsigned long)rec->u.data_end.data_section_crc,
                              (unsigned long)r->dcrc);
        }
        r->seen_data_end = 1;
        break;
    case TL_MCAP_OP_FOOTER:
        if (r->has_footer && x != r->footer_off)
            return damage(r, TL_MCAP_ERR_CORRUPT, x, end, 1, 0,
                          "%s: Footer record at byte %llu, but the file's footer is at byte "
                          "%llu", r->name, (unsigned long long)x,
                          (unsigned long long)r->footer_off);
        r->pos = end;
        r->phase = PH_AFTER_FOOTER;
        if (r->has_footer && !r->summary_ok) {
            /* Reported here, in file order; then the magic is checked. */
            set_msg(r, TL_MCAP_ERR_CORRUPT, x, "%s: %s", r->name, r->summary_msg);
            r->st.damaged++;
            if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
                r->phase = PH_DONE;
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
        rc = dcrc_feed(r, x, pre, content, len);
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
    rc = src_read(r, x, m, sizeof m);
    if (rc != TL_MCAP_OK)
        return rc;
    r->phase = PH_DONE;
    r->sticky = TL_MCAP_END;
    r->pos = r->size;
    bad_magic = memcmp(m, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE) != 0;
    if (bad_magic || r->size - x != TL_MCAP_MAGIC_SIZE) {
        /* Nothing can follow a footer: report, then end. */
        set_msg(r, TL_MCAP_ERR_CORRUPT, x, "%s: %s at byte %llu", r->name,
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
    set_msg(r, TL_MCAP_END, r->size, "%s: complete", r->name);
    return TL_MCAP_END;
}

int tl_mcap_reader_next(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
{
    int rc;
    if (r == NULL || rec == NULL)
        return TL_MCAP_ERR_NULL;
    for (;;) {
        switch (r->phase) {
        case PH_START:
            rc = start(r);
            if (rc != TL_MCAP_OK)
                return rc;
            break;
        case PH_CHUNK:
            if (next_in_chunk(r, rec))
                return TL_MCAP_OK;
            r->phase = PH_RECORDS;
            if (r->pending_to != 0) {
                uint64_t from = r->pending_from, to = r->pending_to;
                r->pending_to = 0;
                return damage_to(r, from, to, "%s: chunk at byte %llu: its length runs over "
                                 "a sound chunk at byte %llu (damaged length; the chunk itself "
                                 "is intact); bytes %llu..%llu skipped", r->name,
                                 (unsigned long long)r->chunk_off, (unsigned long long)to,
                                 (unsigned long long)from, (unsigned long long)to);
            }
            break;
        case PH_RECORDS:
            rc = next_top(r, rec);
            if (rc != NEXT_AGAIN) {
                r->st.position = r->pos;
                return rc;
            }
            break;
        case PH_AFTER_FOOTER:
            rc = after_footer(r);
            r->st.position = r->pos;
            return rc;
        default:
            if (r->sticky == TL_MCAP_END && r->ecode != TL_MCAP_END)
                set_msg(r, TL_MCAP_END, r->size, "%s: end (after the damage reported)",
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

int tl_mcap_reader_summary(tl_mcap_reader_t *r, tl_mcap_summary_t *sum)
{
    if (r == NULL || sum == NULL)
        return TL_MCAP_ERR_NULL;
    *sum = r->sum;
    sum->problem = r->summary_msg;
    if (!r->has_footer)
        return TL_MCAP_ERR_TRUNCATED;
    return r->summary_ok ? TL_MCAP_OK : TL_MCAP_ERR_CORRUPT;
}

int tl_mcap_reader_summary_next(tl_mcap_reader_t *r, uint64_t *cursor, tl_mcap_record_t *rec)
{
    const uint8_t *p;
    uint64_t len;
    const char *bad = NULL;
    int pr;
    if (r == NULL || cursor == NULL || rec == NULL)
        return TL_MCAP_ERR_NULL;
    if (!r->has_footer)
        return TL_MCAP_ERR_TRUNCATED;
    if (!r->summary_ok || r->summary == NULL)
        return TL_MCAP_ERR_CORRUPT;
    for (;;) {
        if (*cursor >= r->summary_len)
            return TL_MCAP_END;
        if (r->summary_len - *cursor < TL_MCAP_RECORD_PREFIX)
            return TL_MCAP_ERR_CORRUPT;
        p = r->summary + *cursor;
        len = le64(p + 1);
        if (len > r->summary_len - *cursor - TL_MCAP_RECORD_PREFIX)
            return TL_MCAP_ERR_CORRUPT;
        pr = tl_mcap_parse_record(p[0], p + TL_MCAP_RECORD_PREFIX, len, rec, &bad, NULL);
        rec->offset = r->tail_start + *cursor;
        rec->in_chunk = 0;
        rec->chunk_offset = 0;
        rec->chunk_data_offset = 0;
        *cursor += TL_MCAP_RECORD_PREFIX + len;
        if (pr < 0)
            return TL_MCAP_ERR_CORRUPT;
        if (pr > 0)
            return TL_MCAP_OK;
    }
}
