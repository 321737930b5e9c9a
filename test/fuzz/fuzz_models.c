/*
 * Fuzz target for model sets (tl_models_check / tl_models_load): arbitrary
 * bytes are refused with a defined error and leave the state untouched, or
 * load; a set that loads saves back to the same bytes (the format is
 * canonical), and the restored table keeps the loader's limits.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/core.h"

static void tl_fz_fail(void)
{
    abort(); /* libFuzzer and the regression runner both report it */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static tl_state_t st;
    static uint8_t back[64 * 1024];
    tl_models_info_t info;
    tl_config_t cfg;
    uint64_t before;
    size_t len = 0;
    int rc;
    tl_config_default(&cfg);
    if (tl_init(&st, &cfg) != TL_OK)
        tl_fz_fail();
    before = tl_state_digest(&st);
    rc = tl_models_check(&st, data, size, &info);
    if (tl_models_load(&st, data, size, &info) != rc)
        tl_fz_fail(); /* load and check agree */
    if (rc != TL_OK) {
        if (rc > 0 || tl_state_digest(&st) != before)
            tl_fz_fail(); /* refused: nothing changed */
        return 0;
    }
    if (tl_models_save(&st, back, sizeof back, &len) != TL_OK || len != size ||
        memcmp(back, data, size) != 0)
        tl_fz_fail();
    if (tl_model_count(&st) != info.n_models)
        tl_fz_fail();
    return 0;
}
