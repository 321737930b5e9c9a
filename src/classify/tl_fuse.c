/*
 * Evidence over frames: each map cell fuses the classifications of every
 * frame that projected a window onto it, instead of keeping only the
 * latest. It needs no memory beyond the cell's flags word
 * (tl_cell_map_t.flags, tl_internal.h):
 *  - the ratio of frame `seen`, the frame that classified it last (its
 *    worst window there, as before: a cell seen by several windows of one
 *    frame takes the highest obstacle ratio);
 *  - the evidence of the frames before it: their fused obstacle ratio E
 *    (8 bits, 255 = 1.0) and their number n (0..7, saturating).
 * The fused ratio is a moving average over about TL_FUSE_FRAMES frames:
 *   F = (E * w + R) / (w + 1), w = min(n, TL_FUSE_FRAMES - 1),
 * so the newest frame weighs at least a quarter and one contrary frame
 * cannot undo three that agree (three obstacle frames at 1.0 and one ground
 * frame at 0 give 0.75, still lethal by default). The first classification
 * of a cell in a new frame folds F into E (n + 1) before the frame's ratio
 * replaces R; later windows of the same frame only raise R. So the result
 * does not depend on the order windows are projected in, and cells fuse
 * whole frames.
 *
 * Confidence (0..100, tl_output_t.confidence) is how much the fused
 * evidence agrees, times how many frames it comes from:
 *   100 * |2F - 1| * min(n + 1, TL_FUSE_FRAMES) / TL_FUSE_FRAMES,
 * rounded down: 0 for a cell nothing classified or one whose frames
 * disagree evenly, 25 for one frame of a pure model, 100 for four or more
 * frames that agree; a bumped cell (lethal by experience) is 100.
 *
 * The map keeps both layers per cell (st->cell_cost, st->cell_conf), so
 * they are computed here from the fused ratio, once for both, whenever a
 * cell's fields change: the projection classifies and refreshes a cell in
 * one call (tl_cell_classify), the fused ratio computed once, at every
 * window that raises the cell's ratio.
 */
#include "tl_internal.h"

TL_STATIC_ASSERT(TL_FUSE_FRAMES >= 1u && TL_FUSE_FRAMES - 1u <= TL_CELL_FRAMES_MAX,
                 fuse_frames_fit_the_count);

static uint32_t tl_frames_of(uint32_t flags)
{
    return (flags & TL_CELL_FRAMES_MASK) >> TL_CELL_FRAMES_SHIFT;
}

/* The helpers below take a cell's fields as values (its flags word and
 * `seen`), so one update computes from registers: the kept layers are
 * bytes, whose stores would otherwise make the compiler read the cell
 * again. */

/* The fused ratio of a cell whose flags word is flags. */
static uint32_t tl_fused_of(uint32_t flags)
{
    const uint32_t n = tl_frames_of(flags), r = flags & TL_CELL_RATIO_MASK;
    const uint32_t e8 = (flags & TL_CELL_EVIDENCE_MASK) >> TL_CELL_EVIDENCE_SHIFT;
    const uint32_t e = (e8 * TL_Q16_ONE + 127u) / 255u;
    const uint32_t w = n < TL_FUSE_FRAMES - 1u ? n : TL_FUSE_FRAMES - 1u;
    return (e * w + r) / (w + 1u);
}

/* The confidence of a cell whose fused ratio is f. */
static uint8_t tl_confidence_of(uint32_t flags, uint32_t seen, uint32_t f)
{
    uint32_t agree, frames;
    if (flags & TL_CELL_BUMPED) {
        return 100u;
    }
    if (seen == 0u) {
        return 0u;
    }
    agree = f * 2u >= TL_Q16_ONE ? f * 2u - TL_Q16_ONE : TL_Q16_ONE - f * 2u;
    frames = tl_frames_of(flags) + 1u;
    frames = frames < TL_FUSE_FRAMES ? frames : TL_FUSE_FRAMES;
    return (uint8_t)((agree * frames * 100u) / (TL_Q16_ONE * TL_FUSE_FRAMES));
}

/* The planner cost of a cell whose fused ratio is f. */
static uint8_t tl_cost_of(const tl_config_t *cfg, uint32_t flags, uint32_t seen, uint32_t f)
{
    if (flags & TL_CELL_BUMPED) {
        return TL_COST_LETHAL;
    }
    return seen != 0u ? tl_nav2_cost(cfg, f) : (uint8_t)TL_COST_UNKNOWN;
}

/* The flags word after frame `stamp` classifies a cell with ratio. */
static uint32_t tl_observed(uint32_t flags, uint32_t seen, uint32_t stamp, uint32_t ratio)
{
    if (seen == stamp) {
        return ratio > (flags & TL_CELL_RATIO_MASK) ? (flags & ~TL_CELL_RATIO_MASK) | ratio : flags;
    }
    if (seen != 0u) {
        /* a new frame: the frames so far become the evidence */
        const uint32_t e8 = (tl_fused_of(flags) * 255u + TL_Q16_ONE / 2u) / TL_Q16_ONE;
        uint32_t n = tl_frames_of(flags);
        n = n < TL_CELL_FRAMES_MAX ? n + 1u : n;
        flags = (flags & ~(TL_CELL_EVIDENCE_MASK | TL_CELL_FRAMES_MASK)) |
                e8 << TL_CELL_EVIDENCE_SHIFT | n << TL_CELL_FRAMES_SHIFT;
    }
    return (flags & ~TL_CELL_RATIO_MASK) | ratio;
}

uint32_t tl_cell_fused_ratio(const tl_cell_map_t *c)
{
    return tl_fused_of(c->flags);
}

uint8_t tl_cell_confidence(const tl_cell_map_t *c)
{
    return tl_confidence_of(c->flags, c->seen, tl_fused_of(c->flags));
}

uint8_t tl_cell_cost(const tl_config_t *cfg, const tl_cell_map_t *c)
{
    return tl_cost_of(cfg, c->flags, c->seen, tl_fused_of(c->flags));
}

/* Both kept layers of cell idx, whose fields are flags and seen. */
static void tl_refresh(tl_state_t *st, uint32_t idx, uint32_t flags, uint32_t seen)
{
    const uint32_t f = tl_fused_of(flags);
    st->cell_cost[idx] = tl_cost_of(&st->cfg, flags, seen, f);
    st->cell_conf[idx] = tl_confidence_of(flags, seen, f);
}

void tl_cell_refresh(tl_state_t *st, uint32_t idx)
{
    const tl_cell_map_t *c = &st->cell_map[idx];
    tl_refresh(st, idx, c->flags, c->seen);
}

void tl_cell_observe(tl_cell_map_t *c, uint32_t stamp, uint32_t ratio)
{
    c->flags = tl_observed(c->flags, c->seen, stamp, ratio);
    c->seen = stamp;
}

void tl_cell_classify(tl_state_t *st, uint32_t idx, uint32_t stamp, uint32_t ratio)
{
    tl_cell_map_t *c = &st->cell_map[idx];
    const uint32_t flags = tl_observed(c->flags, c->seen, stamp, ratio);
    c->flags = flags;
    c->seen = stamp;
    tl_refresh(st, idx, flags, stamp);
}
