/*
 * Chunk compression for MCAP: the registry's well-known formats "zstd"
 * (a zstd frame) and "lz4" (an LZ4 frame, LZ4F - not a raw LZ4 block).
 *
 * Each codec is compiled in only when CMake found its library for the
 * target (TL_HAVE_ZSTD, TL_HAVE_LZ4); without it a chunk in that format
 * reads as damage of kind TL_MCAP_ERR_UNSUPPORTED, as an unknown name does.
 *
 * Why the expansion bounds: a chunk states its uncompressed_size, but that
 * number comes from the file. Before anything is allocated the reader
 * checks it against max_record_bytes and against the most the format can
 * expand the stored bytes to, so a few hostile bytes cannot make it
 * allocate gigabytes. A zstd block decodes to at most 128 KiB and an RLE
 * block takes 4 bytes (3 header + 1), so zstd expands at most 32768 times;
 * an LZ4 sequence needs a byte per 255 bytes of match length, so LZ4 at
 * most 255 times. The slack covers frame headers of tiny inputs.
 */
#include "travlearn/mcap.h"
#include "travlearn/port.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcap_internal.h"

#ifdef TL_HAVE_ZSTD
#include <zstd.h>
#include <zstd_errors.h>
#endif
#ifdef TL_HAVE_LZ4
#include <lz4frame.h>
#endif

#define TL_ZSTD_MAX_RATIO 32768u
#define TL_LZ4_MAX_RATIO 256u
#define TL_CODEC_SLACK 1024u
#define TL_ZSTD_LEVEL 3          /* zstd's default level: fixed, for reproducible files */

struct tl_mcap_codec {
#ifdef TL_HAVE_ZSTD
    ZSTD_DCtx *zstd;
#endif
#ifdef TL_HAVE_LZ4
    LZ4F_dctx *lz4;
#endif
    int unused;                  /* keeps the struct non-empty (C99) */
};

static int name_is(const char *name, size_t len, const char *s)
{
    return len == strlen(s) && (len == 0 || memcmp(name, s, len) == 0);
}

int tl_mcap_codec_of(const char *name, size_t len)
{
    if (len == 0)
        return TL_MCAP_CODEC_NONE;
    if (name_is(name, len, "zstd"))
        return TL_MCAP_CODEC_ZSTD;
    if (name_is(name, len, "lz4"))
        return TL_MCAP_CODEC_LZ4;
    return TL_MCAP_CODEC_UNKNOWN;
}

int tl_mcap_codec_available(int codec)
{
    switch (codec) {
    case TL_MCAP_CODEC_NONE:
#ifdef TL_HAVE_ZSTD
    case TL_MCAP_CODEC_ZSTD:
#endif
#ifdef TL_HAVE_LZ4
    case TL_MCAP_CODEC_LZ4:
#endif
        return 1;
    default:
        return 0;
    }
}

const char *tl_mcap_codec_list(void)
{
#if defined(TL_HAVE_ZSTD) && defined(TL_HAVE_LZ4)
    return "\"\", \"zstd\", \"lz4\"";
#elif defined(TL_HAVE_ZSTD)
    return "\"\", \"zstd\"";
#elif defined(TL_HAVE_LZ4)
    return "\"\", \"lz4\"";
#else
    return "\"\"";
#endif
}

int tl_mcap_compression_supported(const char *name)
{
    if (name == NULL)
        return 1;
    return tl_mcap_codec_available(tl_mcap_codec_of(name, strlen(name)));
}

uint64_t tl_mcap_codec_max_output(int codec, uint64_t srclen)
{
    uint64_t ratio = codec == TL_MCAP_CODEC_ZSTD ? TL_ZSTD_MAX_RATIO
                     : codec == TL_MCAP_CODEC_LZ4 ? TL_LZ4_MAX_RATIO
                                                  : 1u;
    if (srclen > (UINT64_MAX - TL_CODEC_SLACK) / ratio)
        return UINT64_MAX;
    return srclen * ratio + (codec == TL_MCAP_CODEC_NONE ? 0u : TL_CODEC_SLACK);
}

void tl_mcap_codec_free(tl_mcap_codec_t *c)
{
    if (c == NULL)
        return;
#ifdef TL_HAVE_ZSTD
    ZSTD_freeDCtx(c->zstd);
#endif
#ifdef TL_HAVE_LZ4
    (void)LZ4F_freeDecompressionContext(c->lz4);
#endif
    free(c);
}

#ifdef TL_HAVE_ZSTD
static int unzstd(tl_mcap_codec_t *c, const uint8_t *src, size_t srclen, uint8_t *dst,
                  size_t dstlen, char *why, size_t whylen)
{
    size_t got;
    if (c->zstd == NULL) {
        c->zstd = ZSTD_createDCtx();
        if (c->zstd == NULL) {
            tl_msgf(why, whylen, "out of memory for a zstd context");
            return TL_MCAP_ERR_NOMEM;
        }
    }
    /* dstlen is the chunk's uncompressed_size: a stream that holds more
     * fails with "Destination buffer is too small". */
    got = ZSTD_decompressDCtx(c->zstd, dst, dstlen, src, srclen);
    if (ZSTD_isError(got)) {
        if (ZSTD_getErrorCode(got) == ZSTD_error_memory_allocation) {
            tl_msgf(why, whylen, "out of memory decompressing zstd");
            return TL_MCAP_ERR_NOMEM;
        }
        if (ZSTD_getErrorCode(got) == ZSTD_error_dstSize_tooSmall)
            tl_msgf(why, whylen, "zstd data decompresses to more than uncompressed_size %llu",
                    (unsigned long long)dstlen);
        else
            tl_msgf(why, whylen, "zstd data is corrupt (%s)", ZSTD_getErrorName(got));
        return TL_MCAP_ERR_CORRUPT;
    }
    if (got != dstlen) {
        tl_msgf(why, whylen, "zstd data decompresses to %llu bytes, not uncompressed_size %llu",
                (unsigned long long)got, (unsigned long long)dstlen);
        return TL_MCAP_ERR_CORRUPT;
    }
    return TL_MCAP_OK;
}
#endif

#ifdef TL_HAVE_LZ4
/* dst has room for dstlen + 1 bytes: the extra byte catches a stream that
 * holds more than uncompressed_size says. */
static int unlz4(tl_mcap_codec_t *c, const uint8_t *src, size_t srclen, uint8_t *dst,
                 size_t dstlen, char *why, size_t whylen)
{
    size_t spos = 0, dpos = 0, hint = 1;
    if (c->lz4 == NULL) {
        LZ4F_errorCode_t e = LZ4F_createDecompressionContext(&c->lz4, LZ4F_VERSION);
        if (LZ4F_isError(e)) {
            c->lz4 = NULL;
            tl_msgf(why, whylen, "out of memory for an lz4 context");
            return TL_MCAP_ERR_NOMEM;
        }
    }
    LZ4F_resetDecompressionContext(c->lz4);
    while (spos < srclen || hint != 0) {
        size_t sn = srclen - spos, dn = dstlen + 1u - dpos;
        hint = LZ4F_decompress(c->lz4, dst + dpos, &dn, src + spos, &sn, NULL);
        if (LZ4F_isError(hint)) {
            LZ4F_resetDecompressionContext(c->lz4);
            tl_msgf(why, whylen, "lz4 data is corrupt (%s)", LZ4F_getErrorName(hint));
            return TL_MCAP_ERR_CORRUPT;
        }
        spos += sn;
        dpos += dn;
        if (dpos > dstlen) {
            LZ4F_resetDecompressionContext(c->lz4);
            tl_msgf(why, whylen, "lz4 data decompresses to more than uncompressed_size %llu",
                    (unsigned long long)dstlen);
            return TL_MCAP_ERR_CORRUPT;
        }
        if (sn == 0 && dn == 0) {
            /* no progress: the input ended inside a frame */
            LZ4F_resetDecompressionContext(c->lz4);
            tl_msgf(why, whylen, "lz4 data ends inside a frame (%llu of %llu bytes decoded)",
                    (unsigned long long)dpos, (unsigned long long)dstlen);
            return TL_MCAP_ERR_CORRUPT;
        }
        /* hint 0 with input left: another frame follows (concatenated) */
    }
    if (dpos != dstlen) {
        tl_msgf(why, whylen, "lz4 data decompresses to %llu bytes, not uncompressed_size %llu",
                (unsigned long long)dpos, (unsigned long long)dstlen);
        return TL_MCAP_ERR_CORRUPT;
    }
    return TL_MCAP_OK;
}
#endif

int tl_mcap_decompress(tl_mcap_codec_t **ctx, int codec, const uint8_t *src, uint64_t srclen,
                       uint8_t *dst, uint64_t dstlen, char *why, size_t whylen)
{
    if (!tl_mcap_codec_available(codec) || codec == TL_MCAP_CODEC_NONE) {
        tl_msgf(why, whylen, "compression not supported by this build");
        return TL_MCAP_ERR_UNSUPPORTED;
    }
    if (srclen > SIZE_MAX || dstlen >= SIZE_MAX) {
        tl_msgf(why, whylen, "too large for this machine");
        return TL_MCAP_ERR_LIMIT;
    }
    if (*ctx == NULL) {
        *ctx = (tl_mcap_codec_t *)calloc(1, sizeof **ctx);
        if (*ctx == NULL) {
            tl_msgf(why, whylen, "out of memory for a decompression context");
            return TL_MCAP_ERR_NOMEM;
        }
    }
#ifdef TL_HAVE_ZSTD
    if (codec == TL_MCAP_CODEC_ZSTD)
        return unzstd(*ctx, src, (size_t)srclen, dst, (size_t)dstlen, why, whylen);
#endif
#ifdef TL_HAVE_LZ4
    if (codec == TL_MCAP_CODEC_LZ4)
        return unlz4(*ctx, src, (size_t)srclen, dst, (size_t)dstlen, why, whylen);
#endif
    (void)src;
    (void)dst;
    tl_msgf(why, whylen, "compression not supported by this build");
    return TL_MCAP_ERR_UNSUPPORTED;
}

int tl_mcap_compress(int codec, const uint8_t *src, size_t srclen, uint8_t **out,
                     size_t *outlen)
{
    *out = NULL;
    *outlen = 0;
#ifdef TL_HAVE_ZSTD
    if (codec == TL_MCAP_CODEC_ZSTD) {
        size_t cap = ZSTD_compressBound(srclen), n;
        uint8_t *d;
        if (ZSTD_isError(cap))
            return TL_MCAP_ERR_LIMIT;
        d = (uint8_t *)malloc(cap ? cap : 1);
        if (d == NULL)
            return TL_MCAP_ERR_NOMEM;
        n = ZSTD_compress(d, cap, src, srclen, TL_ZSTD_LEVEL);
        if (ZSTD_isError(n)) {
            free(d);
            return ZSTD_getErrorCode(n) == ZSTD_error_memory_allocation ? TL_MCAP_ERR_NOMEM
                                                                        : TL_MCAP_ERR_LIMIT;
        }
        *out = d;
        *outlen = n;
        return TL_MCAP_OK;
    }
#endif
#ifdef TL_HAVE_LZ4
    if (codec == TL_MCAP_CODEC_LZ4) {
        LZ4F_preferences_t pref;
        size_t cap, n;
        uint8_t *d;
        memset(&pref, 0, sizeof pref);
        pref.frameInfo.contentSize = (unsigned long long)srclen;
        pref.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
        cap = LZ4F_compressFrameBound(srclen, &pref);
        d = (uint8_t *)malloc(cap ? cap : 1);
        if (d == NULL)
            return TL_MCAP_ERR_NOMEM;
        n = LZ4F_compressFrame(d, cap, src, srclen, &pref);
        if (LZ4F_isError(n)) {
            free(d);
            return TL_MCAP_ERR_LIMIT;
        }
        *out = d;
        *outlen = n;
        return TL_MCAP_OK;
    }
#endif
    (void)src;
    (void)srclen;
    return codec == TL_MCAP_CODEC_NONE ? TL_MCAP_ERR_ARG : TL_MCAP_ERR_UNSUPPORTED;
}
