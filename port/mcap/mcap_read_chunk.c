/*
 * MCAP reader: chunks. A chunk is checked entirely (fields, decompression,
 * CRC, every inner record, message times) before its first record is
 * yielded; the records of the current chunk, and the MessageIndex records
 * after it, are then walked here. Also the cheap probes that tell whether
 * a sound chunk starts somewhere (used by resynchronisation).
 */
#include <stdarg.h>
#include <stdio.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Chunk validation                                                         */
/* ------------------------------------------------------------------------ */
static int chunk_fail(tl_mcap_chunk_err_t *e, int kind, int framing_ok, const char *fmt, ...)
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
                         tl_mcap_rbuf_t *dbuf, tl_mcap_chunk_err_t *e)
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
    if (!tl_mcap_rd_reserve(dbuf, k->uncompressed_size + 1u))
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
int tl_mcap_rd_check_chunk(tl_mcap_reader_t *r, const uint8_t *content, uint64_t len,
                           tl_mcap_record_t *rec, int require_crc, tl_mcap_rbuf_t *dbuf,
                           const uint8_t **recs, tl_mcap_chunk_err_t *e)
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
/* Probes (for resynchronisation)                                           */
/* ------------------------------------------------------------------------ */
/* Longest compression name a probe considers ("zstd", "lz4" and room). */
#define PROBE_NAME_MAX 16u

/* Cheap header checks of a chunk candidate whose content starts with h
 * (hlen bytes, at least 32 + 4 + PROBE_NAME_MAX + 8 or the whole content):
 * no padding after the records, a compression this build reads, a
 * plausible uncompressed_size. 1 plausible, 0 not. */
int tl_mcap_rd_chunk_plausible(const tl_mcap_reader_t *r, const uint8_t *h, uint64_t hlen,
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
int tl_mcap_rd_probe_chunk(tl_mcap_reader_t *r, uint64_t p, uint64_t len, int require_crc)
{
    uint8_t h[8 + 8 + 8 + 4 + 4 + PROBE_NAME_MAX + 8];
    size_t hn = sizeof h;
    const uint8_t *content, *recs;
    tl_mcap_record_t rec;
    tl_mcap_chunk_err_t e;
    if (len < 40u || len > r->opt.max_record_bytes)
        return 0;
    if (hn > len)
        hn = (size_t)len;
    /* Cheap header checks before reading the whole candidate. */
    if (tl_mcap_rd_read(r, p + TL_MCAP_RECORD_PREFIX, h, hn) != TL_MCAP_OK)
        return -1;
    if (!tl_mcap_rd_chunk_plausible(r, h, hn, len, require_crc))
        return 0;
    if (tl_mcap_rd_view(r, p + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content) != TL_MCAP_OK)
        return -1;
    return tl_mcap_rd_check_chunk(r, content, len, &rec, require_crc, &r->pdbuf, &recs, &e) == 0;
}

/* ------------------------------------------------------------------------ */
/* The current chunk                                                        */
/* ------------------------------------------------------------------------ */
/* The next inner record of the current (already verified) chunk. */
int tl_mcap_rd_next_in_chunk(tl_mcap_reader_t *r, tl_mcap_record_t *rec)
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
int tl_mcap_rd_check_mi(const tl_mcap_reader_t *r, const tl_mcap_message_index_t *mi,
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
