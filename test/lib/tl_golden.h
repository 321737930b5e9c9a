/*
 * Golden digests of the determinism scenario (tl_scenario.c, TL_SCN_FRAMES
 * frames). Change them only in a commit that says why the output changed.
 */
#ifndef TL_GOLDEN_H
#define TL_GOLDEN_H
#define TL_GOLDEN_STATE_DIGEST 0x7f5598662836ab93ull
#define TL_GOLDEN_OUTPUTS_DIGEST 0xa0171883eaa89dedull
#endif
