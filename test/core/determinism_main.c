/*
 * The determinism scenario as a plain program (no Check), so it runs on
 * any compiler and under qemu for other architectures. Prints the digests
 * and exits 0 only when they equal the golden ones in tl_golden.h:
 *  - the scenario's final state and its chained output digests;
 *  - the model set saved from that state (a hash of its bytes: the set is
 *    the same bytes on every architecture);
 *  - the state restored from that set, and TL_SCN_RESTORED_FRAMES frames
 *    of the scenario run again from it (a second run that starts from what
 *    the first learned).
 */
#include <stdio.h>
#include <stdlib.h>

#include "tl_golden.h"
#include "tl_scenario.h"

#define TL_SCN_RESTORED_FRAMES 8u

static tl_state_t st, st2;
static tl_output_t out;
static tl_scn_buffers_t buf;
static uint8_t models[64 * 1024];

/* FNV-1a 64 of the set's bytes. */
static uint64_t bytes_hash(const uint8_t *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    size_t i;
    for (i = 0; i < n; i++) {
        h = (h ^ p[i]) * 0x100000001b3ull;
    }
    return h;
}

static int expect(const char *what, uint64_t got, uint64_t want)
{
    if (got == want) {
        return 0;
    }
    fprintf(stderr, "MISMATCH: %s %016llx, golden %016llx\n", what, (unsigned long long)got,
            (unsigned long long)want);
    return 1;
}

int main(void)
{
    uint64_t state_digest = 0, outputs_digest = 0, restored = 0, r_state = 0, r_outputs = 0;
    uint64_t set_hash;
    size_t len = 0;
    int err = tl_scn_run(&st, &out, &buf, TL_SCN_FRAMES, &state_digest, &outputs_digest), bad;
    if (err != TL_OK) {
        fprintf(stderr, "scenario failed: %s\n", tl_strerror(err));
        return 1;
    }
    printf("frames=%u models=%u state=%016llx outputs=%016llx\n", TL_SCN_FRAMES,
           (unsigned)tl_model_count(&st), (unsigned long long)state_digest,
           (unsigned long long)outputs_digest);
    err = tl_models_save(&st, models, sizeof(models), &len);
    if (err == TL_OK) {
        err = tl_scn_run_from(&st2, &out, &buf, 0, models, len, &restored, &r_outputs);
    }
    if (err == TL_OK) {
        err = tl_scn_run_from(&st2, &out, &buf, TL_SCN_RESTORED_FRAMES, models, len, &r_state,
                              &r_outputs);
    }
    if (err != TL_OK) {
        fprintf(stderr, "model set save/restore failed: %s\n", tl_strerror(err));
        return 1;
    }
    set_hash = bytes_hash(models, len);
    printf("model set: %lu bytes, hash=%016llx; restored state=%016llx; %u more frames: "
           "state=%016llx outputs=%016llx\n",
           (unsigned long)len, (unsigned long long)set_hash, (unsigned long long)restored,
           TL_SCN_RESTORED_FRAMES, (unsigned long long)r_state, (unsigned long long)r_outputs);
    bad = expect("state", state_digest, TL_GOLDEN_STATE_DIGEST) +
          expect("outputs", outputs_digest, TL_GOLDEN_OUTPUTS_DIGEST) +
          expect("model set hash", set_hash, TL_GOLDEN_MODELS_HASH) +
          expect("restored state", restored, TL_GOLDEN_RESTORED_DIGEST) +
          expect("restored run state", r_state, TL_GOLDEN_RESTORED_STATE_DIGEST) +
          expect("restored run outputs", r_outputs, TL_GOLDEN_RESTORED_OUTPUTS_DIGEST);
    if (bad) {
        return 1;
    }
    printf("determinism: digests equal the golden values\n");
    return 0;
}
