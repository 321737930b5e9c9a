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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Call checks                                                              */
/* ------------------------------------------------------------------------ */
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

/* Open over io (NULL: the file at path, created or truncated). */
static int writer_open(tl_mcap_writer_t **out, const tl_mcap_io_t *io, const char *path,
                       const tl_mcap_writer_options_t *opts, char *err, size_t errcap)
{
    tl_mcap_writer_options_t def;
    tl_mcap_writer_t *w;
    size_t at;
    int rc, codec;

    if (out != NULL)
        *out = NULL;
    if (out == NULL || path == NULL || (io != NULL && io->write == NULL)) {
        tl_msgf(err, errcap, "tl_mcap_writer_open: NULL argument");
        return TL_MCAP_ERR_NULL;
    }
    if (opts == NULL) {
        tl_mcap_writer_options_default(&def);
        opts = &def;
    }
    if (!tl_wb_str_ok(opts->profile) || !tl_wb_str_ok(opts->library)) {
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
    if (io != NULL) {
        w->io = *io;
        w->fd = -1;
    } else {
        w->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (w->fd < 0) {
            tl_msgf(err, errcap, "%s: cannot create: %s", path, strerror(errno));
            free(w->channel_counts);
            free(w);
            return TL_MCAP_ERR_IO;
        }
        tl_mcap_file_io(w, &w->io);
    }
    w->io_open = 1;

    tl_wb_bytes(&w->rec, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE);
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_HEADER);
    tl_wb_str(&w->rec, opts->profile);
    tl_wb_str(&w->rec, opts->library);
    tl_wb_end_record(&w->rec, at);
    rc = tl_mcap_wr_write_buf(w, &w->rec);
    w->rec.len = 0;
    if (rc != TL_MCAP_OK) {
        tl_msgf(err, errcap, "%s", w->errmsg);
        tl_mcap_writer_free(w);
        return rc;
    }
    *out = w;
    return TL_MCAP_OK;
}

int tl_mcap_writer_open(tl_mcap_writer_t **out, const char *path,
                        const tl_mcap_writer_options_t *opts, char *err, size_t errcap)
{
    return writer_open(out, NULL, path, opts, err, errcap);
}

int tl_mcap_writer_open_io(tl_mcap_writer_t **out, const tl_mcap_io_t *io, const char *name,
                           const tl_mcap_writer_options_t *opts, char *err, size_t errcap)
{
    if (io == NULL) {
        tl_msgf(err, errcap, "tl_mcap_writer_open_io: NULL I/O port");
        if (out != NULL)
            *out = NULL;
        return TL_MCAP_ERR_NULL;
    }
    return writer_open(out, io, name != NULL ? name : "MCAP output", opts, err, errcap);
}

/* ------------------------------------------------------------------------ */
/* Schemas, channels, metadata, attachments                                 */
/* ------------------------------------------------------------------------ */

/* Write the record in w->rec (outside chunks) and keep a copy in `keep`. */
static int emit_record(tl_mcap_writer_t *w, tl_wbuf_t *keep)
{
    int rc = tl_mcap_wr_write_buf(w, &w->rec);
    if (rc == TL_MCAP_OK && keep != NULL) {
        tl_wb_bytes(keep, w->rec.p, w->rec.len);
        if (keep->oom)
            rc = tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory keeping the summary",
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
    if (!tl_wb_str_ok(name) || !tl_wb_str_ok(encoding) || len > UINT32_MAX)
        return arg_err(w, "add_schema %s: name, encoding or data too long", name);
    if (w->n_schemas >= 0xFFFFu)
        return arg_err(w, "add_schema %s: more than 65535 schemas", name);
    *id = (uint16_t)(w->n_schemas + 1u);
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_SCHEMA);
    tl_wb_u16(&w->rec, *id);
    tl_wb_str(&w->rec, name);
    tl_wb_str(&w->rec, encoding);
    tl_wb_u32(&w->rec, (uint32_t)len);
    tl_wb_bytes(&w->rec, data, len);
    tl_wb_end_record(&w->rec, at);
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
    if (!tl_wb_str_ok(topic) || !tl_wb_str_ok(message_encoding) ||
        !tl_wb_map_ok(metadata, n_metadata, &msize))
        return arg_err(w, "add_channel %s: bad or too long topic, encoding or metadata", topic);
    if (w->n_channels >= 0xFFFFu)
        return arg_err(w, "add_channel %s: more than 65535 channels", topic);
    nc = (uint64_t *)realloc(w->channel_counts, ((size_t)w->n_channels + 2u) * sizeof *nc);
    if (nc == NULL)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
    w->channel_counts = nc;
    nc[w->n_channels + 1u] = 0;
    *id = (uint16_t)(w->n_channels + 1u);
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_CHANNEL);
    tl_wb_u16(&w->rec, *id);
    tl_wb_u16(&w->rec, schema_id);
    tl_wb_str(&w->rec, topic);
    tl_wb_str(&w->rec, message_encoding);
    tl_wb_map(&w->rec, metadata, n_metadata, msize);
    tl_wb_end_record(&w->rec, at);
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
    if (!tl_wb_str_ok(name) || !tl_wb_map_ok(kv, n_kv, &msize))
        return arg_err(w, "write_metadata %s: bad or too long name or map", name);
    rc = tl_mcap_writer_flush_chunk(w);   /* keep call order in the file */
    if (rc != TL_MCAP_OK)
        return rc;
    offset = w->offset;
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_METADATA);
    tl_wb_str(&w->rec, name);
    tl_wb_map(&w->rec, kv, n_kv, msize);
    tl_wb_end_record(&w->rec, at);
    {
        uint64_t length = (uint64_t)w->rec.len;
        rc = emit_record(w, NULL);
        if (rc != TL_MCAP_OK)
            return rc;
        at = tl_wb_begin_record(&w->metadata_indexes, TL_MCAP_OP_METADATA_INDEX);
        tl_wb_u64(&w->metadata_indexes, offset);
        tl_wb_u64(&w->metadata_indexes, length);
        tl_wb_str(&w->metadata_indexes, name);
        tl_wb_end_record(&w->metadata_indexes, at);
    }
    if (w->metadata_indexes.oom)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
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
    if (!tl_wb_str_ok(name) || !tl_wb_str_ok(media_type))
        return arg_err(w, "write_attachment %s: name or media type too long", name);
    rc = tl_mcap_writer_flush_chunk(w);
    if (rc != TL_MCAP_OK)
        return rc;
    offset = w->offset;
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_ATTACHMENT);
    tl_wb_u64(&w->rec, log_time);
    tl_wb_u64(&w->rec, create_time);
    tl_wb_str(&w->rec, name);
    tl_wb_str(&w->rec, media_type);
    tl_wb_u64(&w->rec, (uint64_t)len);
    tl_wb_bytes(&w->rec, data, len);
    /* The CRC covers every field before it (from log_time on). */
    if (!w->rec.oom)
        tl_wb_u32(&w->rec, tl_crc32(0, w->rec.p + at + 8, w->rec.len - at - 8));
    tl_wb_end_record(&w->rec, at);
    length = (uint64_t)w->rec.len;
    rc = emit_record(w, NULL);
    if (rc != TL_MCAP_OK)
        return rc;
    at = tl_wb_begin_record(&w->attachment_indexes, TL_MCAP_OP_ATTACHMENT_INDEX);
    tl_wb_u64(&w->attachment_indexes, offset);
    tl_wb_u64(&w->attachment_indexes, length);
    tl_wb_u64(&w->attachment_indexes, log_time);
    tl_wb_u64(&w->attachment_indexes, create_time);
    tl_wb_u64(&w->attachment_indexes, (uint64_t)len);
    tl_wb_str(&w->attachment_indexes, name);
    tl_wb_str(&w->attachment_indexes, media_type);
    tl_wb_end_record(&w->attachment_indexes, at);
    if (w->attachment_indexes.oom)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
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
            return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: too many messages in a chunk",
                                   w->path);
        n = (tl_mi_entry_t *)realloc(w->mi, cap * sizeof *n);
        if (n == NULL)
            return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory", w->path);
        w->mi = n;
        w->cap_mi = cap;
    }
    offset = (uint64_t)w->chunk.len;
    at = tl_wb_begin_record(&w->chunk, TL_MCAP_OP_MESSAGE);
    tl_wb_u16(&w->chunk, channel_id);
    tl_wb_u32(&w->chunk, sequence);
    tl_wb_u64(&w->chunk, log_time);
    tl_wb_u64(&w->chunk, publish_time);
    tl_wb_bytes(&w->chunk, data, len);
    tl_wb_end_record(&w->chunk, at);
    if (w->chunk.oom)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the chunk", w->path);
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
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_LIMIT, "%s: more than 2^32-1 chunks", w->path);

    records_len = (uint64_t)w->chunk.len;
    records_crc = tl_crc32(0, w->chunk.p, w->chunk.len);
    chunk_offset = w->offset;
    stored = w->chunk.p;
    stored_len = records_len;
    if (w->codec != TL_MCAP_CODEC_NONE) {
        rc = tl_mcap_compress(w->codec, w->chunk.p, w->chunk.len, &packed, &packed_len);
        if (rc != TL_MCAP_OK)
            return tl_mcap_wr_fail(w, rc, "%s: %s compression of a chunk of %llu bytes failed",
                                   w->path, w->codec_name, (unsigned long long)records_len);
        stored = packed;
        stored_len = (uint64_t)packed_len;
    }
    name_len = strlen(w->codec_name);

    /* Chunk header (compression is at most "zstd"), built in a stack buffer. */
    hb.p = hdr;
    hb.cap = sizeof hdr;
    tl_wb_u8(&hb, TL_MCAP_OP_CHUNK);
    tl_wb_u64(&hb, 8u + 8u + 8u + 4u + 4u + (uint64_t)name_len + 8u + stored_len);
    tl_wb_u64(&hb, w->chunk_t0);
    tl_wb_u64(&hb, w->chunk_t1);
    tl_wb_u64(&hb, records_len);
    tl_wb_u32(&hb, records_crc);
    tl_wb_str(&hb, w->codec_name);
    tl_wb_u64(&hb, stored_len);
    chunk_len = (uint64_t)hb.len + stored_len;

    /* Message indexes, one per channel, and the ChunkIndex map. */
    qsort(w->mi, w->n_mi, sizeof *w->mi, mi_cmp);
    w->mi_out.len = 0;
    w->mi_map.len = 0;
    mi_start = chunk_offset + chunk_len;
    for (i = 0; i < w->n_mi;) {
        size_t j = i, arr_at;
        uint16_t ch = w->mi[i].channel_id;
        tl_wb_u16(&w->mi_map, ch);
        tl_wb_u64(&w->mi_map, mi_start + (uint64_t)w->mi_out.len);
        at = tl_wb_begin_record(&w->mi_out, TL_MCAP_OP_MESSAGE_INDEX);
        tl_wb_u16(&w->mi_out, ch);
        arr_at = w->mi_out.len;
        tl_wb_u32(&w->mi_out, 0);
        while (j < w->n_mi && w->mi[j].channel_id == ch) {
            tl_wb_u64(&w->mi_out, w->mi[j].log_time);
            tl_wb_u64(&w->mi_out, w->mi[j].offset);
            j++;
        }
        tl_wb_set_u32(&w->mi_out, arr_at, (uint32_t)((j - i) * 16u));
        tl_wb_end_record(&w->mi_out, at);
        w->channel_counts[ch] += (uint64_t)(j - i);
        i = j;
    }
    if (w->mi_out.oom || w->mi_map.oom) {
        free(packed);
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for message indexes",
                               w->path);
    }

    rc = tl_mcap_wr_write(w, hdr, hb.len);
    /* Uncompressed, the stored bytes are the records: their CRC is known. */
    if (rc == TL_MCAP_OK && stored == w->chunk.p)
        rc = tl_mcap_wr_write_crc(w, stored, (size_t)stored_len, records_crc);
    else if (rc == TL_MCAP_OK)
        rc = tl_mcap_wr_write(w, stored, (size_t)stored_len);
    free(packed);
    if (rc == TL_MCAP_OK)
        rc = tl_mcap_wr_write(w, w->mi_out.p, w->mi_out.len);
    if (rc == TL_MCAP_OK)
        rc = tl_mcap_wr_flush(w);
    if (rc != TL_MCAP_OK)
        return rc;

    /* The ChunkIndex for the summary. */
    at = tl_wb_begin_record(&w->chunk_indexes, TL_MCAP_OP_CHUNK_INDEX);
    tl_wb_u64(&w->chunk_indexes, w->chunk_t0);
    tl_wb_u64(&w->chunk_indexes, w->chunk_t1);
    tl_wb_u64(&w->chunk_indexes, chunk_offset);
    tl_wb_u64(&w->chunk_indexes, chunk_len);
    tl_wb_u32(&w->chunk_indexes, (uint32_t)w->mi_map.len);
    tl_wb_bytes(&w->chunk_indexes, w->mi_map.p, w->mi_map.len);
    tl_wb_u64(&w->chunk_indexes, (uint64_t)w->mi_out.len);
    tl_wb_str(&w->chunk_indexes, w->codec_name);
    tl_wb_u64(&w->chunk_indexes, stored_len);     /* compressed_size */
    tl_wb_u64(&w->chunk_indexes, records_len);    /* uncompressed_size */
    tl_wb_end_record(&w->chunk_indexes, at);
    if (w->chunk_indexes.oom)
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the chunk index",
                               w->path);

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
    at = tl_wb_begin_record(b, TL_MCAP_OP_SUMMARY_OFFSET);
    tl_wb_u8(b, op);
    tl_wb_u64(b, start);
    tl_wb_u64(b, (uint64_t)len);
    tl_wb_end_record(b, at);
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
    at = tl_wb_begin_record(&w->rec, TL_MCAP_OP_DATA_END);
    tl_wb_u32(&w->rec, w->crc);
    tl_wb_end_record(&w->rec, at);
    rc = emit_record(w, NULL);
    if (rc != TL_MCAP_OK)
        return rc;

    /* Summary: groups of one opcode each. */
    summary_start = w->offset;
    w->crc = 0;
    pos = summary_start;
    tl_wb_bytes(&s, w->schemas.p, w->schemas.len);
    summary_offset(&offs, TL_MCAP_OP_SCHEMA, pos, w->schemas.len);
    ch_start = pos + (uint64_t)w->schemas.len;
    tl_wb_bytes(&s, w->channels.p, w->channels.len);
    summary_offset(&offs, TL_MCAP_OP_CHANNEL, ch_start, w->channels.len);
    stat_start = ch_start + (uint64_t)w->channels.len;

    at = tl_wb_begin_record(&s, TL_MCAP_OP_STATISTICS);
    tl_wb_u64(&s, w->n_messages);
    tl_wb_u16(&s, (uint16_t)w->n_schemas);
    tl_wb_u32(&s, w->n_channels);
    tl_wb_u32(&s, w->n_attachments);
    tl_wb_u32(&s, w->n_metadata);
    tl_wb_u32(&s, w->n_chunks);
    tl_wb_u64(&s, w->n_messages ? w->t_first : 0);
    tl_wb_u64(&s, w->n_messages ? w->t_last : 0);
    map_at = s.len;
    tl_wb_u32(&s, 0);
    for (i = 1; i <= w->n_channels; i++) {
        if (w->channel_counts[i] == 0)
            continue;
        tl_wb_u16(&s, (uint16_t)i);
        tl_wb_u64(&s, w->channel_counts[i]);
        n_counts++;
    }
    tl_wb_set_u32(&s, map_at, n_counts * 10u);
    tl_wb_end_record(&s, at);
    ci_start = summary_start + (uint64_t)s.len;
    summary_offset(&offs, TL_MCAP_OP_STATISTICS, stat_start, (size_t)(ci_start - stat_start));

    tl_wb_bytes(&s, w->chunk_indexes.p, w->chunk_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_CHUNK_INDEX, ci_start, w->chunk_indexes.len);
    ai_start = ci_start + (uint64_t)w->chunk_indexes.len;
    tl_wb_bytes(&s, w->attachment_indexes.p, w->attachment_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_ATTACHMENT_INDEX, ai_start, w->attachment_indexes.len);
    mdi_start = ai_start + (uint64_t)w->attachment_indexes.len;
    tl_wb_bytes(&s, w->metadata_indexes.p, w->metadata_indexes.len);
    summary_offset(&offs, TL_MCAP_OP_METADATA_INDEX, mdi_start, w->metadata_indexes.len);
    offsets_start = summary_start + (uint64_t)s.len;

    if (s.oom || offs.oom) {
        tl_wb_free(&s);
        tl_wb_free(&offs);
        return tl_mcap_wr_fail(w, TL_MCAP_ERR_NOMEM, "%s: out of memory for the summary", w->path);
    }
    rc = tl_mcap_wr_write(w, s.p, s.len);
    if (rc == TL_MCAP_OK)
        rc = tl_mcap_wr_write(w, offs.p, offs.len);
    tl_wb_free(&s);
    tl_wb_free(&offs);
    if (rc != TL_MCAP_OK)
        return rc;

    /* Footer: the summary CRC runs through summary_offset_start. */
    fb.p = footer;
    fb.cap = sizeof footer;
    tl_wb_u8(&fb, TL_MCAP_OP_FOOTER);
    tl_wb_u64(&fb, 20);
    tl_wb_u64(&fb, summary_start);
    tl_wb_u64(&fb, offsets_start);
    tl_wb_u32(&fb, tl_crc32(w->crc, footer, fb.len));
    tl_wb_bytes(&fb, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE);
    rc = tl_mcap_wr_write(w, footer, fb.len);
    if (rc == TL_MCAP_OK)
        rc = tl_mcap_wr_flush(w);
    if (rc != TL_MCAP_OK)
        return rc;
    w->finished = 1;
    return tl_mcap_wr_close(w);
}

void tl_mcap_writer_free(tl_mcap_writer_t *w)
{
    if (w == NULL)
        return;
    (void)tl_mcap_wr_close(w);
    tl_wb_free(&w->rec);
    tl_wb_free(&w->chunk);
    tl_wb_free(&w->mi_out);
    tl_wb_free(&w->mi_map);
    tl_wb_free(&w->schemas);
    tl_wb_free(&w->channels);
    tl_wb_free(&w->chunk_indexes);
    tl_wb_free(&w->attachment_indexes);
    tl_wb_free(&w->metadata_indexes);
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
