/*
 * MCAP writer: one chunk per flush (uncompressed unless the options ask
 * for "zstd" or "lz4"), records outside chunks written at once, summary
 * and footer at finish.
 *
 * Why raw POSIX write() and not stdio: an error (ENOSPC, EIO) must surface
 * at the call that caused it, not at some later fclose, so every write is
 * a write() loop whose result is checked, and a flushed chunk is in the
 * kernel when flush_chunk returns. The first failure is sticky.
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
#include <unistd.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Growable byte buffer with little-endian appenders                         */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint8_t *p;
    size_t len, cap;
    int oom;                     /* sticky: an append could not grow */
} tl_wbuf_t;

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

static void wb_bytes(tl_wbuf_t *b, const void *d, size_t n)
{
    if (n == 0 || !wb_reserve(b, n))
        return;
    memcpy(b->p + b->len, d, n);
    b->len += n;
}

static void wb_u8(tl_wbuf_t *b, uint8_t v) { wb_bytes(b, &v, 1); }

static void wb_u16(tl_wbuf_t *b, uint16_t v)
{
    uint8_t t[2];
    t[0] = (uint8_t)v;
    t[1] = (uint8_t)(v >> 8);
    wb_bytes(b, t, 2);
}

static void wb_u32(tl_wbuf_t *b, uint32_t v)
{
    uint8_t t[4];
    int i;
    for (i = 0; i < 4; i++)
        t[i] = (uint8_t)(v >> (8 * i));
    wb_bytes(b, t, 4);
}

static void wb_u64(tl_wbuf_t *b, uint64_t v)
{
    uint8_t t[8];
    int i;
    for (i = 0; i < 8; i++)
        t[i] = (uint8_t)(v >> (8 * i));
    wb_bytes(b, t, 8);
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

static void wb_set_u32(tl_wbuf_t *b, size_t at, uint32_t v)
{
    int i;
    if (b->oom || at + 4 > b->len)
        return;
    for (i = 0; i < 4; i++)
        b->p[at + (size_t)i] = (uint8_t)(v >> (8 * i));
}

/* A string: uint32 length + bytes. Lengths were checked by the caller. */
static void wb_str(tl_wbuf_t *b, const char *s)
{
    size_t n = s ? strlen(s) : 0;
    wb_u32(b, (uint32_t)n);
    wb_bytes(b, s, n);
}

/* Start a record: opcode + length placeholder. Returns the placeholder's
 * position for wb_end_record. */
static size_t wb_begin_record(tl_wbuf_t *b, uint8_t op)
{
    size_t at;
    wb_u8(b, op);
    at = b->len;
    wb_u64(b, 0);
    return at;
}

static void wb_end_record(tl_wbuf_t *b, size_t at)
{
    wb_set_u64(b, at, (uint64_t)(b->len - at - 8));
}

static void wb_free(tl_wbuf_t *b)
{
    free(b->p);
    b->p = NULL;
    b->len = b->cap = 0;
    b->oom = 0;
}

/* ------------------------------------------------------------------------ */
/* Writer state                                                             */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint16_t channel_id;
    uint32_t seq;                /* position in the chunk: a total order */
    uint64_t log_time;
    uint64_t offset;             /* within the chunk's records */
} tl_mi_entry_t;

struct tl_mcap_writer {
    int fd;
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

static int set_err(tl_mcap_writer_t *w, int code, const char *fmt, ...)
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

/* Arguments errors are not sticky: nothing was written. */
static int arg_err(tl_mcap_writer_t *w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->errmsg, sizeof w->errmsg, fmt, ap);
    va_end(ap);
    return TL_MCAP_ERR_ARG;
}

/* Ready for a call: not failed, not finished. */
static int check_usable(const tl_mcap_writer_t *w)
{
    if (w == NULL)
        return TL_MCAP_ERR_NULL;
    if (w->err)
        return w->err;
    if (w->finished)
        return TL_MCAP_ERR_STATE;
    return TL_MCAP_OK;
}

static int write_all(tl_mcap_writer_t *w, const void *data, size_t n)
{
    const uint8_t *p = (const uint8_t *)data;
    if (w->err)
        return w->err;
    w->crc = tl_crc32(w->crc, p, n);
    while (n > 0) {
        size_t part = n > ((size_t)1 << 30) ? ((size_t)1 << 30) : n;
        ssize_t k = write(w->fd, p, part);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            return set_err(w, TL_MCAP_ERR_IO, "%s: write at byte %llu failed: %s", w->path,
                           (unsigned long long)w->offset, strerror(errno));
        }
        if (k == 0)
            return set_err(w, TL_MCAP_ERR_IO, "%s: write at byte %llu wrote nothing",
                           w->path, (unsigned long long)w->offset);
        p += k;
        n -= (size_t)k;
        w->offset += (uint64_t)k;
    }
    return TL_MCAP_OK;
}

static int write_buf(tl_mcap_writer_t *w, tl_wbuf_t *b)
{
    if (b->oom)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory building a record", w->path);
    return write_all(w, b->p, b->len);
}

static int sync_file(tl_mcap_writer_t *w)
{
    while (fdatasync(w->fd) != 0) {
        if (errno == EINTR)
            continue;
        /* Not syncable (a pipe, /dev/full...): nothing more durable to get. */
        if (errno == EINVAL || errno == EROFS)
            return TL_MCAP_OK;
        return set_err(w, TL_MCAP_ERR_IO, "%s: fdatasync failed: %s", w->path, strerror(errno));
    }
    return TL_MCAP_OK;
}

/* Strings must fit a uint32 length. */
static int str_ok(const char *s)
{
    return s == NULL || strlen(s) <= UINT32_MAX;
}

static int map_ok(const tl_mcap_kv_t *kv, size_t n, uint64_t *size)
{
    size_t i;
    uint64_t total = 0;
    if (n > 0 && kv == NULL)
        return 0;
    for (i = 0; i < n; i++) {
        if (kv[i].key == NULL || kv[i].value == NULL || !str_ok(kv[i].key) ||
            !str_ok(kv[i].value))
            return 0;
        total += 8u + (uint64_t)strlen(kv[i].key) + (uint64_t)strlen(kv[i].value);
        if (total > UINT32_MAX)
            return 0;
    }
    *size = total;
    return 1;
}

static void wb_map(tl_wbuf_t *b, const tl_mcap_kv_t *kv, size_t n, uint64_t size)
{
    size_t i;
    wb_u32(b, (uint32_t)size);
    for (i = 0; i < n; i++) {
        wb_str(b, kv[i].key);
        wb_str(b, kv[i].value);
    }
}

/* ------------------------------------------------------------------------ */
/* Open                                                                     */
/* ------------------------------------------------------------------------ */
void tl_mcap_writer_options_default(tl_mcap_writer_options_t *opts)
{
    if (opts == NULL)
        return;
    opts->profile = "";
    opts->library = "";
    opts->fsync_each_chunk = 0;
    opts->compression = "";
}

int tl_mcap_writer_open(tl_mcap_writer_t **out, const char *path,
                        const tl_mcap_writer_options_t *opts, char *err, size_t errcap)
{
    tl_mcap_writer_options_t def;
    tl_mcap_writer_t *w;
    size_t at;
    int rc, codec;

    if (out != NULL)
        *out = NULL;
    if (out == NULL || path == NULL) {
        tl_msgf(err, errcap, "tl_mcap_writer_open: NULL argument");
        return TL_MCAP_ERR_NULL;
    }
    if (opts == NULL) {
        tl_mcap_writer_options_default(&def);
        opts = &def;
    }
    if (!str_ok(opts->profile) || !str_ok(opts->library)) {
        tl_msgf(err, errcap, "tl_mcap_writer_open: profile or library too long");
        return TL_MCAP_ERR_ARG;
    }
    codec = opts->compression == NULL
                ? TL_MCAP_CODEC_NONE
                : tl_mcap_codec_of(opts->compression, strlen(opts->compression));
    if (codec == TL_MCAP_CODEC_UNKNOWN) {
        tl_msgf(err, errcap, "tl_mcap_writer_open: unknown compression \"%.16s\" (use \"\", "
                "\"zstd\" or \"lz4\")", opts->compression);
        return TL_MCAP_ERR_ARG;
    }
    if (!tl_mcap_codec_available(codec)) {
        tl_msgf(err, errcap, "tl_mcap_writer_open: compression \"%s\" is not supported by this "
                "build (it reads %s)", opts->compression, tl_mcap_codec_list());
        return TL_MCAP_ERR_UNSUPPORTED;
    }
    w = (tl_mcap_writer_t *)calloc(1, sizeof *w);
    if (w == NULL) {
        tl_msgf(err, errcap, "%s: out of memory", path);
        return TL_MCAP_ERR_NOMEM;
    }
    w->channel_counts = (uint64_t *)calloc(1, sizeof(uint64_t));
    if (w->channel_counts == NULL) {
        free(w);
        tl_msgf(err, errcap, "%s: out of memory", path);
        return TL_MCAP_ERR_NOMEM;
    }
    snprintf(w->path, sizeof w->path, "%s", path);
    w->fsync_each_chunk = opts->fsync_each_chunk != 0;
    w->codec = codec;
    w->codec_name = codec == TL_MCAP_CODEC_ZSTD ? "zstd" : codec == TL_MCAP_CODEC_LZ4 ? "lz4" : "";
    w->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (w->fd < 0) {
        tl_msgf(err, errcap, "%s: cannot create: %s", path, strerror(errno));
        free(w->channel_counts);
        free(w);
        return TL_MCAP_ERR_IO;
    }

    wb_bytes(&w->rec, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE);
    at = wb_begin_record(&w->rec, TL_MCAP_OP_HEADER);
    wb_str(&w->rec, opts->profile);
    wb_str(&w->rec, opts->library);
    wb_end_record(&w->rec, at);
    rc = write_buf(w, &w->rec);
    w->rec.len = 0;
    if (rc != TL_MCAP_OK) {
        tl_msgf(err, errcap, "%s", w->errmsg);
        tl_mcap_writer_free(w);
        return rc;
    }
    *out = w;
    return TL_MCAP_OK;
}

/* ------------------------------------------------------------------------ */
/* Schemas, channels, metadata, attachments                                 */
/* ------------------------------------------------------------------------ */

/* Write the record in w->rec (outside chunks) and keep a copy in `keep`. */
static int emit_record(tl_mcap_writer_t *w, tl_wbuf_t *keep)
{
    int rc = write_buf(w, &w->rec);
    if (rc == TL_MCAP_OK && keep != NULL) {
        wb_bytes(keep, w->rec.p, w->rec.len);
        if (keep->oom)
            rc = set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory keeping the summary",
                         w->path);
    }
    w->rec.len = 0;
    return rc;
}

int tl_mcap_writer_add_schema(tl_mcap_writer_t *w, const char *name, const char *encoding,
                              const void *data, size_t len, uint16_t *id)
{
    size_t at;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (id == NULL || name == NULL || encoding == NULL || (data == NULL && len > 0))
        return arg_err(w, "add_schema: NULL argument");
    if (!str_ok(name) || !str_ok(encoding) || len > UINT32_MAX)
        return arg_err(w, "add_schema %s: name, encoding or data too long", name);
    if (w->n_schemas >= 0xFFFFu)
        return arg_err(w, "add_schema %s: more than 65535 schemas", name);
    *id = (uint16_t)(w->n_schemas + 1u);
    at = wb_begin_record(&w->rec, TL_MCAP_OP_SCHEMA);
    wb_u16(&w->rec, *id);
    wb_str(&w->rec, name);
    wb_str(&w->rec, encoding);
    wb_u32(&w->rec, (uint32_t)len);
    wb_bytes(&w->rec, data, len);
    wb_end_record(&w->rec, at);
    rc = emit_record(w, &w->schemas);
    if (rc == TL_MCAP_OK)
        w->n_schemas++;
    return rc;
}

int tl_mcap_writer_add_channel(tl_mcap_writer_t *w, uint16_t schema_id, const char *topic,
                               const char *message_encoding, const tl_mcap_kv_t *metadata,
                               size_t n_metadata, uint16_t *id)
{
    size_t at;
    uint64_t msize;
    uint64_t *nc;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (id == NULL || topic == NULL || message_encoding == NULL)
        return arg_err(w, "add_channel: NULL argument");
    if (schema_id > w->n_schemas)
        return arg_err(w, "add_channel %s: unknown schema id %u", topic, (unsigned)schema_id);
    if (!str_ok(topic) || !str_ok(message_encoding) || !map_ok(metadata, n_metadata, &msize))
        return arg_err(w, "add_channel %s: bad or too long topic, encoding or metadata", topic);
    if (w->n_channels >= 0xFFFFu)
        return arg_err(w, "add_channel %s: more than 65535 channels", topic);
    nc = (uint64_t *)realloc(w->channel_counts, ((size_t)w->n_channels + 2u) * sizeof *nc);
    if (nc == NULL)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
    w->channel_counts = nc;
    nc[w->n_channels + 1u] = 0;
    *id = (uint16_t)(w->n_channels + 1u);
    at = wb_begin_record(&w->rec, TL_MCAP_OP_CHANNEL);
    wb_u16(&w->rec, *id);
    wb_u16(&w->rec, schema_id);
    wb_str(&w->rec, topic);
    wb_str(&w->rec, message_encoding);
    wb_map(&w->rec, metadata, n_metadata, msize);
    wb_end_record(&w->rec, at);
    rc = emit_record(w, &w->channels);
    if (rc == TL_MCAP_OK)
        w->n_channels++;
    return rc;
}

int tl_mcap_writer_write_metadata(tl_mcap_writer_t *w, const char *name,
                                  const tl_mcap_kv_t *kv, size_t n_kv)
{
    size_t at;
    uint64_t msize, offset;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (name == NULL)
        return arg_err(w, "write_metadata: NULL name");
    if (!str_ok(name) || !map_ok(kv, n_kv, &msize))
        return arg_err(w, "write_metadata %s: bad or too long name or map", name);
    rc = tl_mcap_writer_flush_chunk(w);   /* keep call order in the file */
    if (rc != TL_MCAP_OK)
        return rc;
    offset = w->offset;
    at = wb_begin_record(&w->rec, TL_MCAP_OP_METADATA);
    wb_str(&w->rec, name);
    wb_map(&w->rec, kv, n_kv, msize);
    wb_end_record(&w->rec, at);
    {
        uint64_t length = (uint64_t)w->rec.len;
        rc = emit_record(w, NULL);
        if (rc != TL_MCAP_OK)
            return rc;
        at = wb_begin_record(&w->metadata_indexes, TL_MCAP_OP_METADATA_INDEX);
        wb_u64(&w->metadata_indexes, offset);
        wb_u64(&w->metadata_indexes, length);
        wb_str(&w->metadata_indexes, name);
        wb_end_record(&w->metadata_indexes, at);
    }
    if (w->metadata_indexes.oom)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
    w->n_metadata++;
    return TL_MCAP_OK;
}

int tl_mcap_writer_write_attachment(tl_mcap_writer_t *w, const char *name,
                                    const char *media_type, uint64_t log_time,
                                    uint64_t create_time, const void *data, size_t len)
{
    size_t at;
    uint64_t offset, length;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (name == NULL || media_type == NULL || (data == NULL && len > 0))
        return arg_err(w, "write_attachment: NULL argument");
    if (!str_ok(name) || !str_ok(media_type))
        return arg_err(w, "write_attachment %s: name or media type too long", name);
    rc = tl_mcap_writer_flush_chunk(w);
    if (rc != TL_MCAP_OK)
        return rc;
    offset = w->offset;
    at = wb_begin_record(&w->rec, TL_MCAP_OP_ATTACHMENT);
    wb_u64(&w->rec, log_time);
    wb_u64(&w->rec, create_time);
    wb_str(&w->rec, name);
    wb_str(&w->rec, media_type);
    wb_u64(&w->rec, (uint64_t)len);
    wb_bytes(&w->rec, data, len);
    /* The CRC covers every field before it (from log_time on). */
    if (!w->rec.oom)
        wb_u32(&w->rec, tl_crc32(0, w->rec.p + at + 8, w->rec.len - at - 8));
    wb_end_record(&w->rec, at);
    length = (uint64_t)w->rec.len;
    rc = emit_record(w, NULL);
    if (rc != TL_MCAP_OK)
        return rc;
    at = wb_begin_record(&w->attachment_indexes, TL_MCAP_OP_ATTACHMENT_INDEX);
    wb_u64(&w->attachment_indexes, offset);
    wb_u64(&w->attachment_indexes, length);
    wb_u64(&w->attachment_indexes, log_time);
    wb_u64(&w->attachment_indexes, create_time);
    wb_u64(&w->attachment_indexes, (uint64_t)len);
    wb_str(&w->attachment_indexes, name);
    wb_str(&w->attachment_indexes, media_type);
    wb_end_record(&w->attachment_indexes, at);
    if (w->attachment_indexes.oom)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
    w->n_attachments++;
    return TL_MCAP_OK;
}

/* ------------------------------------------------------------------------ */
/* Messages and chunks                                                      */
/* ------------------------------------------------------------------------ */
int tl_mcap_writer_write_message(tl_mcap_writer_t *w, uint16_t channel_id, uint32_t sequence,
                                 uint64_t log_time, uint64_t publish_time,
                                 const void *data, size_t len)
{
    size_t at;
    uint64_t offset;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (data == NULL && len > 0)
        return arg_err(w, "write_message: NULL data");
    if (channel_id == 0 || channel_id > w->n_channels)
        return arg_err(w, "write_message: unknown channel id %u", (unsigned)channel_id);
    if (w->n_mi == w->cap_mi) {
        size_t cap = w->cap_mi ? w->cap_mi * 2 : 16;
        tl_mi_entry_t *n;
        if (cap > SIZE_MAX / sizeof *n || w->n_mi >= UINT32_MAX)
            return set_err(w, TL_MCAP_ERR_NOMEM, "%s: too many messages in a chunk", w->path);
        n = (tl_mi_entry_t *)realloc(w->mi, cap * sizeof *n);
        if (n == NULL)
            return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
        w->mi = n;
        w->cap_mi = cap;
    }
    offset = (uint64_t)w->chunk.len;
    at = wb_begin_record(&w->chunk, TL_MCAP_OP_MESSAGE);
    wb_u16(&w->chunk, channel_id);
    wb_u32(&w->chunk, sequence);
    wb_u64(&w->chunk, log_time);
    wb_u64(&w->chunk, publish_time);
    wb_bytes(&w->chunk, data, len);
    wb_end_record(&w->chunk, at);
    if (w->chunk.oom)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the chunk", w->path);
    if (w->n_mi == 0 || log_time < w->chunk_t0)
        w->chunk_t0 = log_time;
    if (w->n_mi == 0 || log_time > w->chunk_t1)
        w->chunk_t1 = log_time;
    w->mi[w->n_mi].channel_id = channel_id;
    w->mi[w->n_mi].seq = (uint32_t)w->n_mi;
    w->mi[w->n_mi].log_time = log_time;
    w->mi[w->n_mi].offset = offset;
    w->n_mi++;
    return TL_MCAP_OK;
}

/* Message indexes by channel id, then by position in the chunk. */
static int mi_cmp(const void *a, const void *b)
{
    const tl_mi_entry_t *x = (const tl_mi_entry_t *)a, *y = (const tl_mi_entry_t *)b;
    if (x->channel_id != y->channel_id)
        return x->channel_id < y->channel_id ? -1 : 1;
    return x->seq < y->seq ? -1 : (x->seq > y->seq ? 1 : 0);
}

int tl_mcap_writer_flush_chunk(tl_mcap_writer_t *w)
{
    uint8_t hdr[TL_MCAP_RECORD_PREFIX + 8 + 8 + 8 + 4 + 4 + 4 + 8];
    tl_wbuf_t hb = {0, 0, 0, 0};
    uint64_t chunk_offset, records_len, stored_len, chunk_len, mi_start;
    uint32_t records_crc;
    const uint8_t *stored;
    uint8_t *packed = NULL;
    size_t i, at, packed_len = 0, name_len;
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    if (w->n_mi == 0)
        return TL_MCAP_OK;
    if (w->n_chunks == UINT32_MAX)
        return set_err(w, TL_MCAP_ERR_LIMIT, "%s: more than 2^32-1 chunks", w->path);

    records_len = (uint64_t)w->chunk.len;
    records_crc = tl_crc32(0, w->chunk.p, w->chunk.len);
    chunk_offset = w->offset;
    stored = w->chunk.p;
    stored_len = records_len;
    if (w->codec != TL_MCAP_CODEC_NONE) {
        rc = tl_mcap_compress(w->codec, w->chunk.p, w->chunk.len, &packed, &packed_len);
        if (rc != TL_MCAP_OK)
            return set_err(w, rc, "%s: %s compression of a chunk of %llu bytes failed",
                           w->path, w->codec_name, (unsigned long long)records_len);
        stored = packed;
        stored_len = (uint64_t)packed_len;
    }
    name_len = strlen(w->codec_name);

    /* Chunk header (compression is at most "zstd"), built in a stack buffer. */
    hb.p = hdr;
    hb.cap = sizeof hdr;
    wb_u8(&hb, TL_MCAP_OP_CHUNK);
    wb_u64(&hb, 8u + 8u + 8u + 4u + 4u + (uint64_t)name_len + 8u + stored_len);
    wb_u64(&hb, w->chunk_t0);
    wb_u64(&hb, w->chunk_t1);
    wb_u64(&hb, records_len);
    wb_u32(&hb, records_crc);
    wb_str(&hb, w->codec_name);
    wb_u64(&hb, stored_len);
    chunk_len = (uint64_t)hb.len + stored_len;

    /* Message indexes, one per channel, and the ChunkIndex map. */
    qsort(w->mi, w->n_mi, sizeof *w->mi, mi_cmp);
    w->mi_out.len = 0;
    w->mi_map.len = 0;
    mi_start = chunk_offset + chunk_len;
    for (i = 0; i < w->n_mi;) {
        size_t j = i, arr_at;
        uint16_t ch = w->mi[i].channel_id;
        wb_u16(&w->mi_map, ch);
        wb_u64(&w->mi_map, mi_start + (uint64_t)w->mi_out.len);
        at = wb_begin_record(&w->mi_out, TL_MCAP_OP_MESSAGE_INDEX);
        wb_u16(&w->mi_out, ch);
        arr_at = w->mi_out.len;
        wb_u32(&w->mi_out, 0);
        while (j < w->n_mi && w->mi[j].channel_id == ch) {
            wb_u64(&w->mi_out, w->mi[j].log_time);
            wb_u64(&w->mi_out, w->mi[j].offset);
            j++;
        }
        wb_set_u32(&w->mi_out, arr_at, (uint32_t)((j - i) * 16u));
        wb_end_record(&w->mi_out, at);
        w->channel_counts[ch] += (uint64_t)(j - i);
        i = j;
    }
    if (w->mi_out.oom || w->mi_map.oom) {
        free(packed);
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for message indexes", w->path);
    }

    rc = write_all(w, hdr, hb.len);
    if (rc == TL_MCAP_OK)
        rc = write_all(w, stored, (size_t)stored_len);
    free(packed);
    if (rc == TL_MCAP_OK)
        rc = write_all(w, w->mi_out.p, w->mi_out.len);
    if (rc == TL_MCAP_OK && w->fsync_each_chunk)
        rc = sync_file(w);
    if (rc != TL_MCAP_OK)
        return rc;

    /* The ChunkIndex for the summary. */
    at = wb_begin_record(&w->chunk_indexes, TL_MCAP_OP_CHUNK_INDEX);
    wb_u64(&w->chunk_indexes, w->chunk_t0);
    wb_u64(&w->chunk_indexes, w->chunk_t1);
    wb_u64(&w->chunk_indexes, chunk_offset);
    wb_u64(&w->chunk_indexes, chunk_len);
    wb_u32(&w->chunk_indexes, (uint32_t)w->mi_map.len);
    wb_bytes(&w->chunk_indexes, w->mi_map.p, w->mi_map.len);
    wb_u64(&w->chunk_indexes, (uint64_t)w->mi_out.len);
    wb_str(&w->chunk_indexes, w->codec_name);
    wb_u64(&w->chunk_indexes, stored_len);     /* compressed_size */
    wb_u64(&w->chunk_indexes, records_len);    /* uncompressed_size */
    wb_end_record(&w->chunk_indexes, at);
    if (w->chunk_indexes.oom)
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the chunk index", w->path);

    if (w->n_messages == 0 || w->chunk_t0 < w->t_first)
        w->t_first = w->chunk_t0;
    if (w->n_messages == 0 || w->chunk_t1 > w->t_last)
        w->t_last = w->chunk_t1;
    w->n_messages += (uint64_t)w->n_mi;
    w->n_chunks++;
    w->last_chunk_offset = chunk_offset;
    w->chunk.len = 0;
    w->n_mi = 0;
    return TL_MCAP_OK;
}

uint64_t tl_mcap_writer_offset(const tl_mcap_writer_t *w) { return w ? w->offset : 0; }
uint32_t tl_mcap_writer_chunk_count(const tl_mcap_writer_t *w) { return w ? w->n_chunks : 0; }
uint64_t tl_mcap_writer_last_chunk_offset(const tl_mcap_writer_t *w)
{
    return w ? w->last_chunk_offset : 0;
}

/* ------------------------------------------------------------------------ */
/* Finish                                                                   */
/* ------------------------------------------------------------------------ */

/* Append a SummaryOffset for a group of `len` bytes at `start`, if any. */
static void summary_offset(tl_wbuf_t *b, uint8_t op, uint64_t start, size_t len)
{
    size_t at;
    if (len == 0)
        return;
    at = wb_begin_record(b, TL_MCAP_OP_SUMMARY_OFFSET);
    wb_u8(b, op);
    wb_u64(b, start);
    wb_u64(b, (uint64_t)len);
    wb_end_record(b, at);
}

int tl_mcap_writer_finish(tl_mcap_writer_t *w)
{
    tl_wbuf_t s = {0, 0, 0, 0}, offs = {0, 0, 0, 0};
    uint64_t summary_start, pos, stat_start, ch_start, ci_start, ai_start, mdi_start;
    uint64_t offsets_start;
    uint32_t n_counts = 0;
    size_t at, map_at;
    uint32_t i;
    uint8_t footer[TL_MCAP_RECORD_PREFIX + 20 + TL_MCAP_MAGIC_SIZE];
    tl_wbuf_t fb = {0, 0, 0, 0};
    int rc = check_usable(w);
    if (rc != TL_MCAP_OK)
        return rc;
    rc = tl_mcap_writer_flush_chunk(w);
    if (rc != TL_MCAP_OK)
        return rc;

    /* DataEnd: the CRC of every byte before it. */
    at = wb_begin_record(&w->rec, TL_MCAP_OP_DATA_END);
    wb_u32(&w->rec, w->crc);
    wb_end_record(&w->rec, at);
    rc = emit_record(w, NULL);
    if (rc != TL_MCAP_OK)
        return rc;

    /* Summary: groups of one opcode each. */
    summary_start = w->offset;
    w->crc = 0;
    pos = summary_start;
    wb_bytes(&s, w->schemas.p, w->schemas.len);
    summary_offset(&offs, TL_MCAP_OP_SCHEMA, pos, w->schemas.len);
    ch_start = pos + (uint64_t)w->schemas.len;
    wb_bytes(&s, w->channels.p, w->channels.len);
    summary_offset(&offs, TL_MCAP_OP_CHANNEL, ch_start, w->channels.len);
    stat_start = ch_start + (uint64_t)w->channels.len;

    at = wb_begin_record(&s, TL_MCAP_OP_STATISTICS);
    wb_u64(&s, w->n_messages);
    wb_u16(&s, (uint16_t)w->n_schemas);
    wb_u32(&s, w->n_channels);
    wb_u32(&s, w->n_attachments);
    wb_u32(&s, w->n_metadata);
    wb_u32(&s, w->n_chunks);
    wb_u64(&s, w->n_messages ? w->t_first : 0);
    wb_u64(&s, w->n_messages ? w->t_last : 0);
    map_at = s.len;
    wb_u32(&s, 0);
    for (i = 1; i <= w->n_channels; i++) {
        if (w->channel_counts[i] == 0)
            continue;
        wb_u16(&s, (uint16_t)i);
        wb_u64(&s, w->channel_counts[i]);
        n_counts++;
    }
    wb_set_u32(&s, map_at, n_counts * 10u);
    wb_end_record(&s, at);
    ci_start = summary_start + (uint64_t)s.len;
    summary_offset(&offs, TL_MCAP_OP_STATISTICS, stat_start, (size_t)(ci_start - stat_start));

    wb_bytes(&s, w->chunk_indexes.p, w->chunk_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_CHUNK_INDEX, ci_start, w->chunk_indexes.len);
    ai_start = ci_start + (uint64_t)w->chunk_indexes.len;
    wb_bytes(&s, w->attachment_indexes.p, w->attachment_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_ATTACHMENT_INDEX, ai_start, w->attachment_indexes.len);
    mdi_start = ai_start + (uint64_t)w->attachment_indexes.len;
    wb_bytes(&s, w->metadata_indexes.p, w->metadata_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_METADATA_INDEX, mdi_start, w->metadata_indexes.len);
    offsets_start = summary_start + (uint64_t)s.len;

    if (s.oom || offs.oom) {
        wb_free(&s);
        wb_free(&offs);
        return set_err(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the summary", w->path);
    }
    rc = write_all(w, s.p, s.len);
    if (rc == TL_MCAP_OK)
        rc = write_all(w, offs.p, offs.len);
    wb_free(&s);
    wb_free(&offs);
    if (rc != TL_MCAP_OK)
        return rc;

    /* Footer: the summary CRC runs through summary_offset_start. */
    fb.p = footer;
    fb.cap = sizeof footer;
    wb_u8(&fb, TL_MCAP_OP_FOOTER);
    wb_u64(&fb, 20);
    wb_u64(&fb, summary_start);
    wb_u64(&fb, offsets_start);
    wb_u32(&fb, tl_crc32(w->crc, footer, fb.len));
    wb_bytes(&fb, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE);
    rc = write_all(w, footer, fb.len);
    if (rc == TL_MCAP_OK && w->fsync_each_chunk)
        rc = sync_file(w);
    if (rc != TL_MCAP_OK)
        return rc;
    w->finished = 1;
    if (close(w->fd) != 0) {
        w->fd = -1;
        return set_err(w, TL_MCAP_ERR_IO, "%s: close failed: %s", w->path, strerror(errno));
    }
    w->fd = -1;
    return TL_MCAP_OK;
}

void tl_mcap_writer_free(tl_mcap_writer_t *w)
{
    if (w == NULL)
        return;
    if (w->fd >= 0)
        (void)close(w->fd);
    wb_free(&w->rec);
    wb_free(&w->chunk);
    wb_free(&w->mi_out);
    wb_free(&w->mi_map);
    wb_free(&w->schemas);
    wb_free(&w->channels);
    wb_free(&w->chunk_indexes);
    wb_free(&w->attachment_indexes);
    wb_free(&w->metadata_indexes);
    free(w->mi);
    free(w->channel_counts);
    free(w);
}

int tl_mcap_writer_close(tl_mcap_writer_t *w)
{
    int rc;
    if (w == NULL)
        return TL_MCAP_ERR_NULL;
    rc = tl_mcap_writer_finish(w);
    tl_mcap_writer_free(w);
    return rc;
}

const char *tl_mcap_writer_errmsg(const tl_mcap_writer_t *w)
{
    return w ? w->errmsg : "NULL writer";
}
