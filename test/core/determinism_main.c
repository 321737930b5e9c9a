/*
 * The determinism scenario as a plain program (no Check), so it runs on
 * any compiler and under qemu for other architectures. Prints the digests
 * and exits 0 only when they equal the golden ones in tl_golden.h.
 */
#include <stdio.h>
#include <stdlib.h>

#include "tl_golden.h"
#include "tl_scenario.h"

static tl_state_t st;
static tl_output_t out;
static tl_scn_buffers_t buf;

int main(void)
{
    uint64_t state_digest = 0, outputs_digest = 0;
    int err = tl_scn_run(&st, &out, &buf, TL_SCN_FRAMES, &state_digest, &outputs_digest);
    if (err != TL_OK) {
        fprintf(stderr, "scenario failed: %s\n", tl_strerror(err));
        return 1;
    }
    printf("frames=%u models=%u state=%016llx outputs=%016llx\n", TL_SCN_FRAMES,
           (unsigned)tl_model_count(&st), (unsigned long long)state_digest,
           (unsigned long long)outputs_digest);
    if (state_digest != TL_GOLDEN_STATE_DIGEST || outputs_digest != TL_GOLDEN_OUTPUTS_DIGEST) {
        fprintf(stderr, "MISMATCH: golden state=%016llx outputs=%016llx\n",
                (unsigned long long)TL_GOLDEN_STATE_DIGEST,
                (unsigned long long)TL_GOLDEN_OUTPUTS_DIGEST);
        return 1;
    }
    printf("determinism: digests equal the golden values\n");
    return 0;
}
