/*
 * Static canonical Huffman codes of 256 symbols (codec_internal.h), for the
 * image stream of format 2 (codec_image_huff.c).
 *
 * The code lengths are a function of the symbol counts alone
 * (tl_huff_lengths): the encoder derives them from what it codes, and the
 * decoder derives them again from what it decoded and refuses a stream
 * whose transmitted lengths differ. So every image has exactly one stream,
 * and a damaged table is an error, not another picture.
 *
 * Lengths in the stream (tl_huff_put_lengths), symbols in zigzag order of
 * their residual (0, -1, 1, -2, ...: lengths mostly grow along it): 8 bits,
 * the position in that order of the last symbol with a code (those after
 * it are absent), then the lengths up to it, each relative to the previous
 * one (the first to 0):
 *     0         the same length
 *     100, 101  one longer, one shorter
 *     11 vvvv   the length v (0..TL_HUFF_MAX_LEN, and not one of the three
 *               above: one code per length)
 * Length 0 is a symbol that does not occur.
 */
#include <string.h>

#include "codec_internal.h"

/* Ascending by weight, then by symbol: a total order, so the tree (and
 * every length) depends on the counts only. The keys are weight << 8 |
 * symbol, all different, and come in symbol order, so a stable sort by
 * weight alone gives that order: least significant digit radix, 8 bits of
 * the weight a pass, over the bytes the largest weight has (a pass whose
 * digit is the same in every key is skipped). A decoder sorts every
 * table's counts again for its check, 24 a frame. */
static void tl_huff_sort(uint64_t *k, uint64_t *tmp, uint32_t n)
{
    uint64_t *src = k, *dst = tmp, max = 0;
    uint32_t shift, i;
    for (i = 0; i < n; i++) {
        max |= k[i];
    }
    for (shift = 8; shift < 64u && (max >> shift) != 0u; shift += 8u) {
        uint32_t at[256] = {0}, sum = 0, d;
        for (i = 0; i < n; i++) {
            at[(src[i] >> shift) & 255u]++;
        }
        if (at[(src[0] >> shift) & 255u] == n) {
            continue; /* one digit: already in order */
        }
        for (d = 0; d < 256u; d++) {
            const uint32_t c = at[d];
            at[d] = sum;
            sum += c;
        }
        for (i = 0; i < n; i++) {
            dst[at[(src[i] >> shift) & 255u]++] = src[i];
        }
        {
            uint64_t *t = src;
            src = dst;
            dst = t;
        }
    }
    if (src != k) {
        memcpy(k, src, (size_t)n * sizeof(*k));
    }
}

/* Huffman depths of n >= 2 sorted weights (two queues: leaves in order,
 * internal nodes as they are made; a leaf wins a tie). The deepest. */
static uint32_t tl_huff_depths(const uint64_t *w, uint32_t n, uint8_t *depth)
{
    /* zeroed for the analyzers: every entry read was written before */
    uint64_t node[2u * TL_HUFF_SYMBOLS] = {0};
    uint16_t parent[2u * TL_HUFF_SYMBOLS] = {0};
    uint8_t d[2u * TL_HUFF_SYMBOLS];
    uint32_t leaf = 0, in = n, made = n, i, max = 0;
    for (; made < 2u * n - 1u; made++) {
        uint32_t pick[2], j;
        for (j = 0; j < 2u; j++) {
            if (leaf < n && (in == made || w[leaf] <= node[in])) {
                pick[j] = leaf++;
            } else {
                pick[j] = in++;
            }
        }
        node[made] = (pick[0] < n ? w[pick[0]] : node[pick[0]]) +
                     (pick[1] < n ? w[pick[1]] : node[pick[1]]);
        parent[pick[0]] = (uint16_t)made;
        parent[pick[1]] = (uint16_t)made;
    }
    d[2u * n - 2u] = 0;
    for (i = 2u * n - 2u; i-- > 0u;) {
        d[i] = (uint8_t)(d[parent[i]] + 1u);
    }
    for (i = 0; i < n; i++) {
        depth[i] = d[i];
        max = d[i] > max ? d[i] : max;
    }
    return max;
}

void tl_huff_lengths(const uint32_t *count, uint8_t *len)
{
    uint64_t key[TL_HUFF_SYMBOLS], tmp[TL_HUFF_SYMBOLS], w[TL_HUFF_SYMBOLS];
    uint32_t weight[TL_HUFF_SYMBOLS];
    uint8_t depth[TL_HUFF_SYMBOLS];
    uint32_t n = 0, i;
    memset(len, 0, TL_HUFF_SYMBOLS);
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        weight[i] = count[i];
        n += count[i] != 0u;
    }
    if (n <= 1u) {
        for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
            len[i] = count[i] != 0u; /* one symbol: length 1, coded in no bits */
        }
        return;
    }
    for (;;) {
        uint32_t j = 0;
        for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
            if (weight[i] != 0u) {
                key[j++] = (uint64_t)weight[i] << 8 | i;
            }
        }
        tl_huff_sort(key, tmp, n);
        for (i = 0; i < n; i++) {
            w[i] = key[i] >> 8;
        }
        if (tl_huff_depths(w, n, depth) <= TL_HUFF_MAX_LEN) {
            break;
        }
        /* Too deep for the lookup: flatten the weights (never to 0) and
         * build again; all 1s give depth 8 at most. */
        for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
            weight[i] = weight[i] != 0u ? (weight[i] + 1u) / 2u : 0u;
        }
    }
    for (i = 0; i < n; i++) {
        len[key[i] & 255u] = depth[i];
    }
}

uint32_t tl_huff_used(const uint8_t *len)
{
    uint32_t i, n = 0;
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        n += len[i] != 0u;
    }
    return n;
}

void tl_huff_codes(const uint8_t *len, uint16_t *code)
{
    uint32_t count[TL_HUFF_MAX_LEN + 1u] = {0}, next[TL_HUFF_MAX_LEN + 1u], c = 0, l, i;
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        count[len[i]]++;
    }
    count[0] = 0;
    for (l = 1; l <= TL_HUFF_MAX_LEN; l++) {
        c = (c + count[l - 1u]) << 1;
        next[l] = c;
    }
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        code[i] = len[i] ? (uint16_t)next[len[i]]++ : 0u;
    }
}

int tl_huff_table(const uint8_t *len, uint16_t base, uint16_t invalid, uint32_t first_bits,
                  uint16_t longer, uint16_t *first, uint16_t *full)
{
    uint16_t code[TL_HUFF_SYMBOLS];
    uint32_t i, kraft = 0, used = tl_huff_used(len);
    const uint32_t size = 1u << TL_HUFF_MAX_LEN, nfirst = 1u << first_bits;
    const uint32_t drop = TL_HUFF_MAX_LEN - first_bits; /* full entries per first entry: 2^drop */
    if (used == 1u) {
        for (i = 0; len[i] == 0u; i++) {
        }
        for (kraft = 0; kraft < nfirst; kraft++) {
            first[kraft] = (uint16_t)(base + (i << 4)); /* no bits */
        }
        return TL_OK;
    }
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        kraft += len[i] ? size >> len[i] : 0u;
    }
    if (kraft > size) {
        return TL_ERR_CORRUPT; /* more codes than fit */
    }
    tl_huff_codes(len, code);
    /* Canonical codes fill the space from 0, the longest last: from kraft
     * on no code starts. A first entry that kraft cuts holds the end of
     * the longest codes (a code of at most first_bits covers whole first
     * entries), so it says longer and the full lookup has the rest. */
    for (i = (kraft + (1u << drop) - 1u) >> drop; i < nfirst; i++) {
        first[i] = invalid;
    }
    for (i = kraft; i < size && (i & ((1u << drop) - 1u)) != 0u; i++) {
        full[i] = invalid;
    }
    for (i = 0; i < TL_HUFF_SYMBOLS; i++) {
        if (len[i]) {
            const uint16_t e = (uint16_t)(base + (i << 4 | len[i]));
            uint32_t shift, j, end;
            if (len[i] <= first_bits) {
                shift = first_bits - len[i];
                j = (uint32_t)code[i] << shift;
                for (end = j + (1u << shift); j < end; j++) {
                    first[j] = e;
                }
            } else {
                shift = TL_HUFF_MAX_LEN - len[i];
                j = (uint32_t)code[i] << shift;
                first[j >> drop] = longer;
                for (end = j + (1u << shift); j < end; j++) {
                    full[j] = e;
                }
            }
        }
    }
    return TL_OK;
}

/* Symbol k of the zigzag order: the residual 0, -1, 1, -2, ... mod 256. */
static uint32_t tl_huff_zz(uint32_t k)
{
    return (uint32_t)((k & 1u) ? 255u - (k >> 1) : k >> 1);
}

void tl_huff_put_lengths(tl_bw_t *w, const uint8_t *len)
{
    uint32_t prev = 0, k, last = TL_HUFF_SYMBOLS - 1u;
    while (last > 0u && len[tl_huff_zz(last)] == 0u) {
        last--;
    }
    tl_bw_put(w, last, 8u);
    for (k = 0; k <= last; k++) {
        const uint32_t l = len[tl_huff_zz(k)];
        if (l == prev) {
            tl_bw_put(w, 0u, 1u);
        } else if (l == prev + 1u) {
            tl_bw_put(w, 4u, 3u);
        } else if (l + 1u == prev) {
            tl_bw_put(w, 5u, 3u);
        } else {
            tl_bw_put(w, 48u | l, 6u);
        }
        prev = l;
    }
}

int tl_huff_get_lengths(tl_br_t *r, uint8_t *len)
{
    uint32_t prev = 0, k, last = tl_br_get(r, 8u);
    memset(len, 0, TL_HUFF_SYMBOLS);
    for (k = 0; k <= last; k++) {
        uint32_t l = prev;
        if (tl_br_get(r, 1u)) {
            const uint32_t two = tl_br_get(r, 2u);
            if (two == 0u) {
                l = prev + 1u;
            } else if (two == 1u) {
                if (prev == 0u) {
                    return TL_ERR_CORRUPT;
                }
                l = prev - 1u;
            } else {
                l = ((two & 1u) << 3) | tl_br_get(r, 3u);
                if (l == prev || l == prev + 1u || l + 1u == prev) {
                    return TL_ERR_CORRUPT; /* one code per length */
                }
            }
            if (l > TL_HUFF_MAX_LEN) {
                return TL_ERR_CORRUPT;
            }
        }
        len[tl_huff_zz(k)] = (uint8_t)l;
        prev = l;
    }
    /* the last one has a code, else the encoder would have stopped earlier */
    return r->overrun > 8u || prev == 0u ? TL_ERR_CORRUPT : TL_OK;
}
