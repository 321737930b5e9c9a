/*
 * Golden digests of the determinism scenario (tl_scenario.c, TL_SCN_FRAMES
 * frames). Change them only in a commit that says why the output changed.
 */
#ifndef TL_GOLDEN_H
#define TL_GOLDEN_H
#define TL_GOLDEN_STATE_DIGEST 0xd6618aede830d126ull
#define TL_GOLDEN_OUTPUTS_DIGEST 0xe64a956f79959770ull
#endif
