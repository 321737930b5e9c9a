/*
 * Internal interfaces of the codecs (port/codec/codec_*.c). Not installed.
 *
 * codec_bits.c    output buffers, the bit writer's end, the bit reader's start
 * codec_image.c   tl_image_encode / tl_image_decode
 * codec_image_huff.c  image stream format 2 (tl_image_encode's, Huffman)
 * codec_huff.c    static canonical Huffman codes (lengths, tables, headers)
 * codec_points.c  tl_points_encode / tl_points_decode
 *
 * Both codecs write bits most significant first and code their values
 * with adaptive Golomb-Rice codes as JPEG-LS does (ISO 14495-1): a
 * context keeps the sum A of the magnitudes it coded and their count N
 * (both halved when N reaches 64), and codes a value m >= 0 with
 * k = the least k with N * 2^k >= A as: m >> k zero bits, a one bit, then
 * the k low bits of m. A quotient of TL_GOLOMB_ESCAPE or more is sent as
 * TL_GOLOMB_ESCAPE zeros, a one, then m - 1 in the value's full width.
 * The bit functions are here, inline: they run millions of times per
 * frame.
 */
#ifndef TRAVLEARN_CODEC_INTERNAL_H
#define TRAVLEARN_CODEC_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "travlearn/codec.h"

#define TL_GOLOMB_RESET 64
/* Unary quotients longer than this are escaped (JPEG-LS's LIMIT - qbpp - 1
 * for 8-bit samples). */
#define TL_GOLOMB_ESCAPE 23u

/* ---- bit writer --------------------------------------------------------- */
typedef struct {
    uint64_t acc;               /* the last `n` bits written, lowest bits */
    uint32_t n;                 /* 0..7 between calls */
    tl_codec_buf_t *out;
} tl_bw_t;

/* Start writing into out, after its first `keep` bytes. */
void tl_bw_init(tl_bw_t *w, tl_codec_buf_t *out, size_t keep);
/* Room for `bits` more bits. TL_OK or TL_ERR_NOMEM. Every put must be
 * covered by a reserve. */
int tl_bw_reserve(tl_bw_t *w, size_t bits);
/* Pad the last byte with zero bits. */
void tl_bw_finish(tl_bw_t *w);

/* The low `nbits` (0..32) bits of v. */
static inline void tl_bw_put(tl_bw_t *w, uint32_t v, uint32_t nbits)
{
    if (nbits == 0u) {
        return;
    }
    w->acc = (w->acc << nbits) | (v & (0xFFFFFFFFu >> (32u - nbits)));
    w->n += nbits;
    while (w->n >= 8u) {
        w->n -= 8u;
        w->out->data[w->out->len++] = (uint8_t)(w->acc >> w->n);
    }
}

/* ---- bit reader ---------------------------------------------------------- */
typedef struct {
    const uint8_t *p, *end;
    uint64_t acc;               /* next bits, left-aligned */
    uint32_t n;                 /* valid bits in acc */
    uint32_t overrun;           /* bytes wanted past the end (read as 0) */
} tl_br_t;

void tl_br_init(tl_br_t *r, const uint8_t *data, size_t len);
/* After the last value: TL_OK if what was read ends in the last byte and
 * its padding is zero, else TL_ERR_CORRUPT. */
int tl_br_finish(const tl_br_t *r);

/* Fill acc to 57..64 valid bits (called with n <= 56). Away from the end
 * the next 8 bytes are loaded at once and the whole bytes that fit are
 * taken; the bits of the next byte that land below n are that byte's own
 * bits, so OR-ing it in again later changes nothing (tl_br_refill_far, for
 * callers that keep the reader's state in locals and know they are at
 * least 8 bytes from the end). Near the end, a byte at a time, counting
 * the bytes past the end (read as zero). */
static inline void tl_br_refill_far(const uint8_t **pp, uint64_t *acc, uint32_t *n)
{
    const uint8_t *p = *pp;
    uint64_t w = (uint64_t)p[0] << 56 | (uint64_t)p[1] << 48 | (uint64_t)p[2] << 40 |
                 (uint64_t)p[3] << 32 | (uint64_t)p[4] << 24 | (uint64_t)p[5] << 16 |
                 (uint64_t)p[6] << 8 | (uint64_t)p[7];
    uint32_t bytes = (64u - *n) >> 3;
    *acc |= w >> *n;
    *pp = p + bytes;
    *n += bytes * 8u;
}

static inline void tl_br_refill(tl_br_t *r)
{
    if (r->end - r->p >= 8) {
        tl_br_refill_far(&r->p, &r->acc, &r->n);
        return;
    }
    while (r->n <= 56u) {
        uint64_t byte = 0;
        if (r->p < r->end) {
            byte = *r->p++;
        } else {
            r->overrun++;
        }
        r->acc |= byte << (56u - r->n);
        r->n += 8u;
    }
}

static inline uint32_t tl_br_get(tl_br_t *r, uint32_t nbits)
{
    uint32_t v;
    if (nbits == 0u) {
        return 0;
    }
    if (r->n < nbits) {
        tl_br_refill(r);
    }
    v = (uint32_t)(r->acc >> (64u - nbits));
    r->acc <<= nbits;
    r->n -= nbits;
    return v;
}

/* Leading zero bits of v != 0. */
static inline uint32_t tl_clz64(uint64_t v)
{
#if defined(__GNUC__)
    return (uint32_t)__builtin_clzll(v);
#else
    uint32_t z;
    for (z = 0; !(v >> 63); z++) {
        v <<= 1;
    }
    return z;
#endif
}

/* Zero bits before the next one bit, reading at most max + 1 bits: max + 1
 * means there were more zeros than any encoder writes. max < 56. */
static inline uint32_t tl_br_zeros(tl_br_t *r, uint32_t max)
{
    uint32_t z;
    if (r->n <= max) {
        tl_br_refill(r);
    }
    /* The refill leaves at least 57 bits, so the first max + 1 are real. */
    z = r->acc != 0u ? tl_clz64(r->acc) : 64u;
    if (z > max) {
        z = max + 1u;
        r->acc <<= z;
        r->n -= z;
        return z;
    }
    r->acc <<= z + 1u;
    r->n -= z + 1u;
    return z;
}

/* ---- adaptive Golomb-Rice codes ------------------------------------------- */
typedef struct {
    uint32_t a, n;
} tl_golomb_t;

static inline void tl_golomb_init(tl_golomb_t *g, uint32_t a0)
{
    g->a = a0;
    g->n = 1;
}

/* The smallest k <= 24 with n << k >= a, from the leading zeros instead of
 * a loop over k (depths and runs have k of 10 and more, so the loop was
 * most of a point's decoding). With d = clz(n) - clz(a), n << d has a's
 * top bit: every k < d is too small, d is enough when n << d >= a, else
 * d + 1 is. n is 1..TL_GOLOMB_RESET, so n << 24 does not overflow;
 * check_codec_points compares this with the loop. */
static inline uint32_t tl_golomb_k(const tl_golomb_t *g)
{
    uint32_t k;
    if (g->a <= g->n) {
        return 0;
    }
    if (g->n == 0u) {
        return 24; /* not reached: n starts at 1 and never falls below it */
    }
    k = tl_clz64(g->n) - tl_clz64(g->a);
    k += (g->n << k) < g->a;
    return k < 24u ? k : 24u;
}

static inline void tl_golomb_update(tl_golomb_t *g, uint32_t m)
{
    g->a += m;
    if (g->n == (uint32_t)TL_GOLOMB_RESET) {
        g->a >>= 1;
        g->n >>= 1;
    }
    g->n++;
}

/* m >= 0 of at most `width` bits (<= 32) with parameter k. Worst case:
 * TL_GOLOMB_ESCAPE + 1 + 32 bits. */
static inline void tl_golomb_put(tl_bw_t *w, uint32_t m, uint32_t k, uint32_t width)
{
    uint32_t q = m >> k;
    if (q < TL_GOLOMB_ESCAPE) {
        tl_bw_put(w, 1u, q + 1u);
        tl_bw_put(w, m, k);
    } else {
        tl_bw_put(w, 1u, TL_GOLOMB_ESCAPE + 1u);
        tl_bw_put(w, m - 1u, width);
    }
}

/* The inverse; *bad is set when the bits cannot be a code, or are not the
 * code the encoder writes for the value (an escape of a value that has a
 * short code): every value has one code, so a stream that decodes is the
 * stream its content encodes to. */
static inline uint32_t tl_golomb_get(tl_br_t *r, uint32_t k, uint32_t width, int *bad)
{
    uint32_t q = tl_br_zeros(r, TL_GOLOMB_ESCAPE), m;
    if (q < TL_GOLOMB_ESCAPE) {
        return (q << k) | tl_br_get(r, k);
    }
    if (q > TL_GOLOMB_ESCAPE) {
        *bad = 1;
        return 0;
    }
    m = tl_br_get(r, width) + 1u;
    if (m == 0u || (m >> k) < TL_GOLOMB_ESCAPE) {
        *bad = 1;
    }
    return m;
}

/* Signed to unsigned (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...), on the 32-bit
 * two's complement difference of a value and its prediction. */
static inline uint32_t tl_zigzag(uint32_t v)
{
    return (v << 1) ^ (0u - (v >> 31));
}

static inline uint32_t tl_unzigzag(uint32_t m)
{
    return (m >> 1) ^ (0u - (m & 1u));
}

/* Adaptive code of a 32-bit signed difference in context g. */
static inline void tl_golomb_put_signed(tl_bw_t *w, tl_golomb_t *g, uint32_t diff)
{
    uint32_t m = tl_zigzag(diff);
    tl_golomb_put(w, m, tl_golomb_k(g), 32u);
    tl_golomb_update(g, m > 0x00FFFFFFu ? 0x00FFFFFFu : m);
}

static inline uint32_t tl_golomb_get_signed(tl_br_t *r, tl_golomb_t *g, int *bad)
{
    uint32_t m = tl_golomb_get(r, tl_golomb_k(g), 32u, bad);
    tl_golomb_update(g, m > 0x00FFFFFFu ? 0x00FFFFFFu : m);
    return tl_unzigzag(m);
}

/* ---- static canonical Huffman codes (codec_huff.c) ------------------------ */
#define TL_HUFF_SYMBOLS 256u
/* The longest code: a decoder looks a code up in 2^12 entries. */
#define TL_HUFF_MAX_LEN 12u
/* A lookup entry: the caller's base + (symbol << 4 | code length) (length
 * 0 for a table of one symbol, which codes it in no bits); the caller's
 * `invalid` where no code starts. */

/* The code lengths (0: absent) of symbols with these counts: Huffman's,
 * flattened until none is longer than TL_HUFF_MAX_LEN; one symbol alone
 * gets length 1 (and is coded in no bits). A function of the counts only:
 * the decoder re-derives them to check the stream. */
void tl_huff_lengths(const uint32_t *count, uint8_t *len);
/* How many symbols have a code. */
uint32_t tl_huff_used(const uint8_t *len);
/* Canonical codes (by length, then by symbol) of valid lengths. */
void tl_huff_codes(const uint8_t *len, uint16_t *code);
/* The lookups of lengths with at least one code (base + (symbol << 4 |
 * length) must fit in 16 bits): `first`, 2^first_bits entries (first_bits
 * <= TL_HUFF_MAX_LEN) indexed by the next first_bits bits, small enough
 * to stay in the L1 cache, and `full`, 2^TL_HUFF_MAX_LEN entries indexed
 * by the next TL_HUFF_MAX_LEN bits, for codes longer than first_bits,
 * where `first` has `longer` (a value no entry has). Only those entries of
 * `full` are written: a decoder reads `full` only where `first` says
 * longer. TL_ERR_CORRUPT when the lengths over-fill the code space. */
int tl_huff_table(const uint8_t *len, uint16_t base, uint16_t invalid, uint32_t first_bits,
                  uint16_t longer, uint16_t *first, uint16_t *full);
/* The 256 lengths in the stream (codec_huff.c says how), at most 8 + 6 x
 * 256 bits; the inverse gives TL_ERR_CORRUPT for bits the encoder never
 * writes. */
void tl_huff_put_lengths(tl_bw_t *w, const uint8_t *len);
int tl_huff_get_lengths(tl_br_t *r, uint8_t *len);

/* ---- the images' shared parts ----------------------------------------------- */
#define TL_IMAGE_FORMAT_LOCO 1u
#define TL_IMAGE_FORMAT_HUFF 2u

/* The median edge detector of LOCO-I: a left, b above, c above-left
 * (min(a, b) if c >= max(a, b), max(a, b) if c <= min(a, b), else
 * a + b - c: a + b less c clamped to [min, max], which compiles to
 * conditional moves). */
static inline int32_t tl_img_med(int32_t a, int32_t b, int32_t c)
{
    const int32_t mx = a > b ? a : b, mn = a < b ? a : b;
    const int32_t lo = c > mn ? c : mn;
    return a + b - (lo < mx ? lo : mx);
}

/* Stream format 1 (codec_image.c) and 2 (codec_image_huff.c). */
int tl_image_encode_loco(const tl_image_t *img, tl_codec_buf_t *out);
int tl_image_decode_loco(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                         uint8_t *rgb, char *msg, size_t msg_len);
int tl_image_encode_huff(const tl_image_t *img, tl_codec_buf_t *out);
int tl_image_decode_huff(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                         uint8_t *rgb, char *msg, size_t msg_len);

#endif /* TRAVLEARN_CODEC_INTERNAL_H */
