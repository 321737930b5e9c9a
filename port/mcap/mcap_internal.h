/*
 * Port-internal MCAP helpers shared by mcap_parse.c, mcap_read.c,
 * mcap_write.c and mcap_codec.c (not installed).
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
/* Chunk compression (port/mcap_codec.c)                                    */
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

#endif /* TRAVLEARN_PORT_MCAP_INTERNAL_H */
