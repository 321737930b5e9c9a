/*
 * The nearest-model search: for a feature vector, the used model at the
 * smallest weighted distance (tl_model.c defines it), ties to the lowest id.
 * Classification asks this for every window, learning for every qualified
 * cell, so it is the core's innermost loop.
 *
 * What makes it fast, and still exact:
 *  - Used models are always a prefix of the table (a slot, once used, is
 *    only ever reused), so the scan stops at n_models.
 *  - Each model's vector is kept a second time in st->search_vec, in the
 *    order the distance is summed (colour, texture, intensity, contrast,
 *    zero padding to 40), contiguous, 80 bytes a model: the whole table is
 *    20 kB and streams through L1.
 *  - The distance is summed group by group, and a model is given up as soon
 *    as the partial sum exceeds the best distance so far. Partial sums only
 *    grow, so a model given up could never have been nearer, nor tied: the
 *    result is the one a full scan gives. Colour alone rules out 85% of the
 *    window-model pairs of `travlearn bench` and 84% of a simulator log's
 *    (fences, 320 x 240), 92% and 95% once the best is known.
 *  - The caller's hint (the left neighbour's model, the cell's last) is
 *    measured first, so the bound is tight from the first model on: the
 *    later groups run for fewer models (11% fewer search instructions on
 *    the simulator log, none on the bench's random blocks).
 *  - Sums of squared differences of 8 elements per instruction (tl_ssd).
 */
#include "tl_internal.h"

/* Search-row layout. */
#define TL_S_COLOR 0
#define TL_S_TEXTURE 16
#define TL_S_INTENSITY 24
#define TL_S_CONTRAST 32

void tl_search_put(tl_state_t *st, uint16_t id)
{
    const uint16_t *v = st->models[id].vec;
    uint16_t *s = st->search_vec[id];
    memcpy(s + TL_S_COLOR, v, 16u * sizeof(uint16_t));
    memcpy(s + TL_S_TEXTURE, v + 24, 8u * sizeof(uint16_t));
    memcpy(s + TL_S_INTENSITY, v + 16, 8u * sizeof(uint16_t));
    s[TL_S_CONTRAST] = v[TL_VEC_CONTRAST];
    memset(s + TL_S_CONTRAST + 1, 0, (TL_SEARCH_LEN - TL_S_CONTRAST - 1u) * sizeof(uint16_t));
}

/* The sum of squared differences of n elements (n a constant at every
 * call). Elements are at most 1024, so differences fit int16 and a pair of
 * squares fits int32: compilers turn the loop into multiply-adds of eight
 * elements (pmaddwd, smlal). b - a, not a - b: b is the model's row, loaded
 * anyway, so the difference needs no copy of the query's register (with
 * SSE2, 18 instructions a colour sum instead of 20). gcc unrolls a short
 * constant loop into scalar code before it would vectorise it;
 * TL_VECTORISE_LOOP (tl_internal.h) asks it not to (clang vectorises it
 * unasked, and unrolls it better without the hint). */
static uint32_t tl_ssd(const uint16_t *a, const uint16_t *b, uint32_t n)
{
    int32_t s = 0;
    uint32_t i;
    TL_VECTORISE_LOOP
    for (i = 0; i < n; i++) {
        int16_t d = (int16_t)(b[i] - a[i]);
        s += d * d;
    }
    return (uint32_t)s;
}

/* One search's query, weights, best so far and bounds. The bound: a model
 * is given up when its weighted partial sum passes lim = (best distance <<
 * 8) | 0xFF; for the colour sum alone that is when the unweighted sum
 * passes lim / wc, which saves a multiply. */
typedef struct {
    uint16_t q[TL_SEARCH_LEN];
    uint64_t wc, wt, wi, wk, lim, lim_c;
    uint32_t best, best_d;
} tl_search_t;

/* Model id (row m) against the best so far: its distance group by group,
 * given up once past the bound; taken when nearer, or as near with a lower
 * id (the hint may be any id; without one, best is TL_NO_MODEL, above every
 * id). */
static inline void tl_search_try(tl_search_t *s, const uint16_t *m, uint32_t id)
{
    uint64_t acc, col;
    int32_t dc;
    col = tl_ssd(s->q + TL_S_COLOR, m + TL_S_COLOR, 16);
    if (col > s->lim_c) {
        return;
    }
    acc = s->wc * col + s->wt * tl_ssd(s->q + TL_S_TEXTURE, m + TL_S_TEXTURE, 8);
    if (acc > s->lim) {
        return;
    }
    dc = (int32_t)s->q[TL_S_CONTRAST] - (int32_t)m[TL_S_CONTRAST];
    acc += s->wi * tl_ssd(s->q + TL_S_INTENSITY, m + TL_S_INTENSITY, 8) + s->wk * (uint32_t)(dc * dc);
    if (acc > s->lim || ((uint32_t)(acc >> 8) == s->best_d && id >= s->best)) {
        return;
    }
    s->best = id;
    s->best_d = (uint32_t)(acc >> 8);
    s->lim = (uint64_t)s->best_d << 8 | 0xFFu;
    s->lim_c = s->wc != 0u ? s->lim / s->wc : 0xFFFFFFFFFFull;
}

uint16_t tl_model_nearest(const tl_state_t *st, const uint16_t vec[TL_VEC_LEN], uint16_t hint,
                          uint32_t *dist)
{
    const uint16_t (*row)[TL_SEARCH_LEN] = st->search_vec, (*const end)[TL_SEARCH_LEN] = row + st->n_models;
    tl_search_t s;
    s.wc = st->cfg.w_color;
    s.wt = st->cfg.w_texture;
    s.wi = st->cfg.w_intensity;
    s.wk = st->cfg.w_contrast;
    s.lim = 0xFFFFFFFFull << 8 | 0xFFu;
    s.lim_c = s.wc != 0u ? s.lim / s.wc : 0xFFFFFFFFFFull;
    s.best = TL_NO_MODEL;
    s.best_d = 0xFFFFFFFFu;
    memcpy(s.q + TL_S_COLOR, vec, 16u * sizeof(uint16_t));
    memcpy(s.q + TL_S_TEXTURE, vec + 24, 8u * sizeof(uint16_t));
    memcpy(s.q + TL_S_INTENSITY, vec + 16, 8u * sizeof(uint16_t));
    s.q[TL_S_CONTRAST] = vec[TL_VEC_CONTRAST];
    /* The hint first, as the bound the scan starts from: a near hint lets
     * the colour sums rule out more models early. The scan still visits
     * every model, the hint again too (a tie, so kept), and keeps the
     * lowest id of the smallest distance, so the result is the one without
     * a hint. */
    if (hint < st->n_models) {
        tl_search_try(&s, st->search_vec[hint], hint);
    }
    for (; row < end; row++) {
        tl_search_try(&s, *row, (uint32_t)(row - st->search_vec));
    }
    *dist = s.best_d;
    return (uint16_t)s.best;
}
