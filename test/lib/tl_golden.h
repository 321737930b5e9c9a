/*
 * Golden digests of the determinism scenario (tl_scenario.c, TL_SCN_FRAMES
 * frames), of the model set saved at its end (FNV-1a 64 of the bytes), of
 * the state restored from that set and of TL_SCN_RESTORED_FRAMES frames run
 * from it (test/core/determinism_main.c prints all of them). Change them
 * only in a commit that says why the output changed.
 */
#ifndef TL_GOLDEN_H
#define TL_GOLDEN_H
#define TL_GOLDEN_STATE_DIGEST 0x690fe8ddcb631f3aull
#define TL_GOLDEN_OUTPUTS_DIGEST 0xb5aafb76d7adddd5ull
#define TL_GOLDEN_MODELS_HASH 0x96e90693a0b584a5ull
#define TL_GOLDEN_RESTORED_DIGEST 0xcbbc1207e85e9f63ull
#define TL_GOLDEN_RESTORED_STATE_DIGEST 0x0c5ec3b5916f3692ull
#define TL_GOLDEN_RESTORED_OUTPUTS_DIGEST 0x77785b1e9b4e585full
#endif
