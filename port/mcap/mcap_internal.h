/*
 * Port-internal MCAP declarations shared by the files of port/mcap/ (not
 * installed). The reader, top down: each file calls only files below it
 * (chunk and summary do not call each other).
 *
 *   mcap_read.c          tl_mcap_reader_*: open, close, next() over the
 *                        top-level records
 *   mcap_read_resync.c   damage reports, where to go on after damage
 *   mcap_read_chunk.c    chunk checks and decompression, the current chunk
 *   mcap_read_summary.c  the tail at open, anchors, the summary API
 *   mcap_read_src.c      file or memory access, errors, data section CRC
 *
 * The writer: mcap_write.c (tl_mcap_writer_*: records, chunks, summary,
 * footer) over mcap_write_out.c (the record buffer, checked write(),
 * sticky errors). Both use mcap_codec.c (chunk compression) and crc32.c.
 * mcap_parse.c parses record fields for the reader and names opcodes;
 * mcap_json.c prints records.
 */
#ifndef TRAVLEARN_PORT_MCAP_INTERNAL_H
#define TRAVLEARN_PORT_MCAP_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "travlearn/mcap.h"

/* Little-endian loads, byte by byte: no alignment or byte-order needs. */
static inline uint16_t le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (unsigned)p[1] << 8);
}

static inline uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline uint64_t le64(const uint8_t *p)
{
    return (uint64_t)le32(p) | (uint64_t)le32(p + 4) << 32;
}

/* Parse the content of a record with opcode `op`. Fields are read in spec
 * order; bytes after the last field are padding (fields of a later
 * version) and ignored. Fills rec->opcode, length, content and the union
 * member. Returns 1 parsed (*used = bytes the fields took, if used is not
 * NULL), 0 a record to skip (unknown opcode, or a Schema with id 0, which
 * the spec says to ignore), -1 malformed (*bad = the first field that does
 * not fit). Maps are validated entirely, so their iterators need no checks. */
int tl_mcap_parse_record(uint8_t op, const uint8_t *content, uint64_t len,
                         tl_mcap_record_t *rec, const char **bad, uint64_t *used);

/* ------------------------------------------------------------------------ */
/* Chunk compression (mcap_codec.c)                                         */
/* ------------------------------------------------------------------------ */
enum {
    TL_MCAP_CODEC_UNKNOWN = -1,
    TL_MCAP_CODEC_NONE = 0,      /* "" */
    TL_MCAP_CODEC_ZSTD = 1,      /* "zstd": a zstd frame */
    TL_MCAP_CODEC_LZ4 = 2        /* "lz4": an LZ4 frame (LZ4F) */
};

/* Decompression contexts, created on first use, kept for reuse. */
typedef struct tl_mcap_codec tl_mcap_codec_t;

/* The codec named by a Chunk's compression string (len bytes). */
int tl_mcap_codec_of(const char *name, size_t len);
/* 1 if this build has the codec (NONE always; ZSTD/LZ4 with the library). */
int tl_mcap_codec_available(int codec);
/* The compression names this build reads, quoted, for messages. */
const char *tl_mcap_codec_list(void);
/* The most srclen compressed bytes can decompress to (see mcap_codec.c):
 * a larger uncompressed_size is a lie. */
uint64_t tl_mcap_codec_max_output(int codec, uint64_t srclen);
/* Decompress src into dst, which has room for dstlen + 1 bytes; the data
 * must decompress to exactly dstlen bytes. *ctx is created if NULL (free it
 * with tl_mcap_codec_free). Returns TL_MCAP_OK, TL_MCAP_ERR_CORRUPT (bad
 * stream, or another size), _UNSUPPORTED, _NOMEM or _LIMIT, with the reason
 * in why[0..whylen). */
int tl_mcap_decompress(tl_mcap_codec_t **ctx, int codec, const uint8_t *src, uint64_t srclen,
                       uint8_t *dst, uint64_t dstlen, char *why, size_t whylen);
void tl_mcap_codec_free(tl_mcap_codec_t *c);
/* Compress for the writer: *out (malloc'd, the caller frees) gets *outlen
 * bytes. Deterministic for a given library version. Returns TL_MCAP_OK,
 * _UNSUPPORTED (not in this build), _NOMEM or _LIMIT. */
int tl_mcap_compress(int codec, const uint8_t *src, size_t srclen, uint8_t **out,
                     size_t *outlen);

/* ------------------------------------------------------------------------ */
/* Reader state (mcap_read*.c)                                              */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint8_t *p;
    size_t cap;
} tl_mcap_rbuf_t;

/* A record start known from a verified summary. */
typedef struct {
    uint64_t off;
    uint64_t len;                /* whole record incl. prefix, 0 if unknown */
    uint8_t op;                  /* expected opcode, 0 if any */
} tl_mcap_anchor_t;

/* A ChunkIndex, reduced to what is checked against the chunk. */
typedef struct {
    uint64_t off, len, t0, t1, usize, csize;
} tl_mcap_cidx_t;

enum {
    TL_MCAP_PH_START = 0,
    TL_MCAP_PH_RECORDS,
    TL_MCAP_PH_CHUNK,
    TL_MCAP_PH_AFTER_FOOTER,
    TL_MCAP_PH_DONE
};

#define TL_MCAP_SCAN_BLOCK ((size_t)1 << 16)
#define TL_MCAP_SUMMARY_MSG 160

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
    tl_mcap_rbuf_t summary_buf;
    tl_mcap_anchor_t *anchors;
    size_t n_anchors;
    tl_mcap_cidx_t *cidx;
    size_t n_cidx;
    tl_mcap_summary_t sum;
    char summary_msg[TL_MCAP_SUMMARY_MSG];

    /* streaming */
    int phase;
    int sticky;                  /* returned forever in TL_MCAP_PH_DONE */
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
    tl_mcap_rbuf_t rbuf, cbuf, scan;
    /* Decompressed records: dbuf for the chunk being yielded, pdbuf for
     * probes (resync scans, damaged-opcode checks), so that a probe while
     * a chunk is current never overwrites its records. */
    tl_mcap_rbuf_t dbuf, pdbuf;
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

/* Where records before the footer must end. */
static inline uint64_t tl_mcap_rd_data_limit(const tl_mcap_reader_t *r)
{
    return r->has_footer ? r->footer_off : r->size;
}

/* Why a chunk was rejected (mcap_read_chunk.c). */
typedef struct {
    int kind;                    /* TL_MCAP_ERR_CORRUPT, _UNSUPPORTED, _LIMIT
                                    or _NOMEM */
    int framing_ok;              /* the record's length can be trusted */
    char msg[200];
} tl_mcap_chunk_err_t;

/* ---- source access (mcap_read_src.c) ------------------------------------ */
/* Set the last problem (code, offset, message) without ending the read. */
void tl_mcap_rd_set_msg(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...);
/* Set the last problem and end the read: next() returns `code` forever.
 * Returns code. */
int tl_mcap_rd_fatal(tl_mcap_reader_t *r, int code, uint64_t off, const char *fmt, ...);
/* Grow b to at least n bytes. 1 done, 0 out of memory. */
int tl_mcap_rd_reserve(tl_mcap_rbuf_t *b, uint64_t n);
/* Copy n bytes at off (off + n <= size, checked by the caller). Returns
 * TL_MCAP_OK or a fatal error (I/O). */
int tl_mcap_rd_read(tl_mcap_reader_t *r, uint64_t off, void *dst, size_t n);
/* *out = a view of n bytes at off: into the memory buffer, or read into b. */
int tl_mcap_rd_view(tl_mcap_reader_t *r, uint64_t off, uint64_t n, tl_mcap_rbuf_t *b,
                    const uint8_t **out);
/* *crc updated over [off, off + n), read through the scan buffer. */
int tl_mcap_rd_crc(tl_mcap_reader_t *r, uint64_t off, uint64_t n, uint32_t *crc);
/* The data section CRC: bring it up to off (reading the bytes not fed),
 * or feed the record at off (prefix and content) as it is consumed. */
int tl_mcap_rd_dcrc_to(tl_mcap_reader_t *r, uint64_t off);
int tl_mcap_rd_dcrc_feed(tl_mcap_reader_t *r, uint64_t off, const uint8_t *prefix,
                         const uint8_t *content, uint64_t len);
/* The same, with the CRC (from zero) of content's last tail_len bytes
 * given, so that they are not read again. */
int tl_mcap_rd_dcrc_feed_tail(tl_mcap_reader_t *r, uint64_t off, const uint8_t *prefix,
                              const uint8_t *content, uint64_t len, uint64_t tail_len,
                              uint32_t tail_crc);

/* ---- chunks (mcap_read_chunk.c) ----------------------------------------- */
/* Check the chunk whose content is [content, content + len) entirely and
 * parse it into *rec; 0 and *recs (its uncompressed records, in dbuf if
 * compressed), or -1 with *e. require_crc: only a non-zero CRC that
 * verifies passes (a resume point). */
int tl_mcap_rd_check_chunk(tl_mcap_reader_t *r, const uint8_t *content, uint64_t len,
                           tl_mcap_record_t *rec, int require_crc, tl_mcap_rbuf_t *dbuf,
                           const uint8_t **recs, tl_mcap_chunk_err_t *e);
/* Cheap checks of a chunk header h[0..hlen) of a len-byte content:
 * 1 plausible, 0 not. */
int tl_mcap_rd_chunk_plausible(const tl_mcap_reader_t *r, const uint8_t *h, uint64_t hlen,
                               uint64_t len, int require_crc);
/* Is a sound chunk of content length len at p? 1 yes, 0 no, -1 fatal
 * error. Uses cbuf and pdbuf. */
int tl_mcap_rd_probe_chunk(tl_mcap_reader_t *r, uint64_t p, uint64_t len, int require_crc);
/* The next inner record of the current chunk into *rec: 1, or 0 at its end. */
int tl_mcap_rd_next_in_chunk(tl_mcap_reader_t *r, tl_mcap_record_t *rec);
/* 1 if the MessageIndex agrees with the current chunk, else 0 and why. */
int tl_mcap_rd_check_mi(const tl_mcap_reader_t *r, const tl_mcap_message_index_t *mi,
                        char *why, size_t whylen);

/* ---- the tail and the summary (mcap_read_summary.c) --------------------- */
/* At open: find the footer, verify and load the summary, build the
 * anchors and chunk indexes. TL_MCAP_OK (a bad summary is recorded in
 * summary_msg, not an error) or a fatal error. */
int tl_mcap_rd_examine_tail(tl_mcap_reader_t *r);
/* The first anchor at or after off (n_anchors if none). */
size_t tl_mcap_rd_anchor_lower(const tl_mcap_reader_t *r, uint64_t off);
/* The ChunkIndex of the chunk at off, or NULL. */
const tl_mcap_cidx_t *tl_mcap_rd_cidx_find(const tl_mcap_reader_t *r, uint64_t off);

/* ---- damage and resynchronisation (mcap_read_resync.c) ------------------ */
/* The first sound chunk (CRC verified) in [from, upto): 1 and *found, 0
 * none, -1 fatal. */
int tl_mcap_rd_scan_strong(tl_mcap_reader_t *r, uint64_t from, uint64_t upto, uint64_t *found);
/* Where a scan for a resume point after damage at x starts. */
uint64_t tl_mcap_rd_scan_start(const tl_mcap_reader_t *r, uint64_t x);
/* A sound chunk in [from, end), the bytes past a record's parsed fields
 * (without a verified summary): 1 and *found, 0, or -1 fatal. */
int tl_mcap_rd_swallowed_chunk(tl_mcap_reader_t *r, uint64_t from, uint64_t end,
                               uint64_t *found);
/* Report damage at x going on at `to`: SKIPPED, or the error in STOP mode. */
int tl_mcap_rd_damage_to(tl_mcap_reader_t *r, uint64_t x, uint64_t to, const char *fmt, ...);
/* Report damage of `kind` at x (the record ends at `end` by its length, 0
 * if unknown; framing_ok: that length is trusted): in SKIP mode choose
 * where to go on and return SKIPPED, in STOP mode return kind for good. */
int tl_mcap_rd_damage(tl_mcap_reader_t *r, int kind, uint64_t x, uint64_t end, int framing_ok,
                      int is_chunk, const char *fmt, ...);

/* ------------------------------------------------------------------------ */
/* Writer state (mcap_write*.c)                                             */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint8_t *p;
    size_t len, cap;
    int oom;                     /* sticky: an append could not grow */
} tl_wbuf_t;

typedef struct {
    uint16_t channel_id;
    uint32_t seq;                /* position in the chunk: a total order */
    uint64_t log_time;
    uint64_t offset;             /* within the chunk's records */
} tl_mi_entry_t;

struct tl_mcap_writer {
    tl_mcap_io_t io;             /* where bytes go (the file port: ctx = this writer) */
    int io_open;                 /* io.close not yet called */
    int fd;                      /* the file port's descriptor (-1: none) */
    int err;                     /* first error (sticky), 0 if none */
    int finished;
    int fsync_each_chunk;
    char errmsg[256];
    char path[200];              /* for messages (truncated if long) */

    uint64_t offset;             /* bytes written to the file */
    uint32_t crc;                /* running CRC of the current section */

    tl_wbuf_t rec;               /* scratch for one record outside chunks */

    /* pending chunk */
    tl_wbuf_t chunk;             /* inner records */
    uint64_t chunk_t0, chunk_t1;
    tl_mi_entry_t *mi;
    size_t n_mi, cap_mi;
    tl_wbuf_t mi_out;            /* MessageIndex records being built */
    tl_wbuf_t mi_map;            /* ChunkIndex.message_index_offsets */

    /* kept for the summary */
    tl_wbuf_t schemas, channels, chunk_indexes, attachment_indexes, metadata_indexes;
    uint32_t n_schemas, n_channels, n_chunks, n_attachments, n_metadata;
    uint64_t *channel_counts;    /* [n_channels + 1], by channel id */
    uint64_t n_messages, t_first, t_last;
    uint64_t last_chunk_offset;
    int codec;                   /* TL_MCAP_CODEC_*: how chunks are compressed */
    const char *codec_name;      /* its static name ("" for none) */
};

/* ---- the record buffer (mcap_write_out.c) ------------------------------- */
/* Appenders set b->oom (sticky) instead of failing: check it once. */
void tl_wb_bytes(tl_wbuf_t *b, const void *d, size_t n);
void tl_wb_u8(tl_wbuf_t *b, uint8_t v);
void tl_wb_u16(tl_wbuf_t *b, uint16_t v);
void tl_wb_u32(tl_wbuf_t *b, uint32_t v);
void tl_wb_u64(tl_wbuf_t *b, uint64_t v);
/* Overwrite a uint32 at `at` (a placeholder). */
void tl_wb_set_u32(tl_wbuf_t *b, size_t at, uint32_t v);
/* A string: uint32 length + bytes (tl_wb_str_ok(s) checked). */
void tl_wb_str(tl_wbuf_t *b, const char *s);
/* Start a record (opcode + length placeholder); returns the placeholder's
 * position, which tl_wb_end_record fills in. */
size_t tl_wb_begin_record(tl_wbuf_t *b, uint8_t op);
void tl_wb_end_record(tl_wbuf_t *b, size_t at);
void tl_wb_free(tl_wbuf_t *b);
/* 1 if s (NULL is "") fits a uint32 length. */
int tl_wb_str_ok(const char *s);
/* 1 if the map's keys and values are set and it fits a uint32 length
 * (*size = its encoded size), else 0. */
int tl_wb_map_ok(const tl_mcap_kv_t *kv, size_t n, uint64_t *size);
/* A map of `size` bytes (from tl_wb_map_ok). */
void tl_wb_map(tl_wbuf_t *b, const tl_mcap_kv_t *kv, size_t n, uint64_t size);

/* ---- output (mcap_write_out.c) ------------------------------------------ */
/* Record the first failure (sticky; later ones keep its message). Returns
 * code. */
int tl_mcap_wr_fail(tl_mcap_writer_t *w, int code, const char *fmt, ...);
/* Write all n bytes (a checked write() loop), adding them to w->crc.
 * Returns TL_MCAP_OK or the writer's (sticky) error. */
int tl_mcap_wr_write(tl_mcap_writer_t *w, const void *data, size_t n);
/* The same for bytes whose CRC-32 the caller already has (a chunk's
 * uncompressed records): w->crc gets it by tl_crc32_combine instead of a
 * second pass over the bytes. */
int tl_mcap_wr_write_crc(tl_mcap_writer_t *w, const void *data, size_t n, uint32_t crc);
/* Write b, or fail with TL_MCAP_ERR_NOMEM if building it ran out. */
int tl_mcap_wr_write_buf(tl_mcap_writer_t *w, tl_wbuf_t *b);
/* fdatasync (files that cannot be synced pass). */
int tl_mcap_wr_sync(tl_mcap_writer_t *w);
/* The end of a chunk (or of the file): the port's flush, then its sync when
 * asked (fsync_each_chunk). */
int tl_mcap_wr_flush(tl_mcap_writer_t *w);
/* The port's close, once (also for a writer that failed). */
int tl_mcap_wr_close(tl_mcap_writer_t *w);
/* The file port over w->fd (tl_mcap_writer_open). */
void tl_mcap_file_io(tl_mcap_writer_t *w, tl_mcap_io_t *io);

#endif /* TRAVLEARN_PORT_MCAP_INTERNAL_H */
