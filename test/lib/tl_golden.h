/*
 * Golden digests of the determinism scenario (tl_scenario.c, TL_SCN_FRAMES
 * frames). Change them only in a commit that says why the output changed.
 */
#ifndef TL_GOLDEN_H
#define TL_GOLDEN_H
#define TL_GOLDEN_STATE_DIGEST 0xfc696ab35964b9ceull
#define TL_GOLDEN_OUTPUTS_DIGEST 0x1ba481afe339e6fdull
#endif
