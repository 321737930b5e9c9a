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
 */
#include "tl_internal.h"

TL_STATIC_ASSERT(TL_FUSE_FRAMES >= 1u && TL_FUSE_FRAMES - 1u <= TL_CELL_FRAMES_MAX,
                 fuse_frames_fit_the_count);

static uint32_t tl_cell_frames(const tl_cell_map_t *c)
{
    return (c->flags & TL_CELL_FRAMES_MASK) >> TL_CELL_FRAMES_SHIFT;
}

uint32_t tl_cell_fused_ratio(const tl_cell_map_t *c)
{
    const uint32_t n = tl_cell_frames(c), r = c->flags & TL_CELL_RATIO_MASK;
    const uint32_t e8 = (c->flags & TL_CELL_EVIDENCE_MASK) >> TL_CELL_EVIDENCE_SHIFT;
    const uint32_t e = (e8 * TL_Q16_ONE + 127u) / 255u;
    const uint32_t w = n < TL_FUSE_FRAMES - 1u ? n : TL_FUSE_FRAMES - 1u;
    return (e * w + r) / (w + 1u);
}

uint8_t tl_cell_confidence(const tl_cell_map_t *c)
{
    return tl_cell_confidence_of(c, tl_cell_fused_ratio(c));
}

uint8_t tl_cell_confidence_of(const tl_cell_map_t *c, uint32_t f)
{
    uint32_t agree, frames;
    if (c->flags & TL_CELL_BUMPED) {
        return 100u;
    }
    if (c->seen == 0u) {
        return 0u;
    }
    agree = f * 2u >= TL_Q16_ONE ? f * 2u - TL_Q16_ONE : TL_Q16_ONE - f * 2u;
    frames = tl_cell_frames(c) + 1u;
    frames = frames < TL_FUSE_FRAMES ? frames : TL_FUSE_FRAMES;
    return (uint8_t)((agree * frames * 100u) / (TL_Q16_ONE * TL_FUSE_FRAMES));
}

void tl_cell_observe(tl_cell_map_t *c, uint32_t stamp, uint32_t ratio)
{
    if (c->seen == stamp) {
        if (ratio > (c->flags & TL_CELL_RATIO_MASK)) {
            c->flags = (c->flags & ~TL_CELL_RATIO_MASK) | ratio;
        }
        return;
    }
    if (c->seen != 0u) {
        /* a new frame: the frames so far become the evidence */
        const uint32_t e8 = (tl_cell_fused_ratio(c) * 255u + TL_Q16_ONE / 2u) / TL_Q16_ONE;
        uint32_t n = tl_cell_frames(c);
        n = n < TL_CELL_FRAMES_MAX ? n + 1u : n;
        c->flags = (c->flags & ~(TL_CELL_EVIDENCE_MASK | TL_CELL_FRAMES_MASK)) |
                   e8 << TL_CELL_EVIDENCE_SHIFT | n << TL_CELL_FRAMES_SHIFT;
    }
    c->seen = stamp;
    c->flags = (c->flags & ~TL_CELL_RATIO_MASK) | ratio;
}
