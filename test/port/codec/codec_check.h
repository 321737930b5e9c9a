/* What the codec suites (check_codec_*.c) share: a seeded, portable stream
 * of test data, and the hash golden stream bytes are checked with. */
#ifndef TL_CODEC_CHECK_H
#define TL_CODEC_CHECK_H

#include <stddef.h>
#include <stdint.h>

/* xorshift32 */
static inline uint32_t rng(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

/* FNV-1a 64 of a buffer. */
static inline uint64_t fnv(const uint8_t *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    size_t i;
    for (i = 0; i < n; i++)
        h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

#endif
