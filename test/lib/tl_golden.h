/*
 * Golden digests of the determinism scenario (tl_scenario.c, TL_SCN_FRAMES
 * frames), of the model set saved at its end (FNV-1a 64 of the bytes), of
 * the state restored from that set and of TL_SCN_RESTORED_FRAMES frames run
 * from it (test/core/determinism_main.c prints all of them). Change them
 * only in a commit that says why the output changed.
 */
#ifndef TL_GOLDEN_H
#define TL_GOLDEN_H
#define TL_GOLDEN_STATE_DIGEST 0xfc696ab35964b9ceull
#define TL_GOLDEN_OUTPUTS_DIGEST 0x1ba481afe339e6fdull
#define TL_GOLDEN_MODELS_HASH 0xb2b28f06b21a8188ull
#define TL_GOLDEN_RESTORED_DIGEST 0xd71d8406fb1285e8ull
#define TL_GOLDEN_RESTORED_STATE_DIGEST 0x9d15a2849d39e98eull
#define TL_GOLDEN_RESTORED_OUTPUTS_DIGEST 0x89782a3b76d7ae01ull
#endif
