/*
 * Fuzz target for config files (port/common/config_file.c).
 *
 * Arbitrary bytes are parsed as config text onto the default config
 * (tl_config_parse; NUL bytes stay: the file reader passes them on and the
 * parser must name their line). Whatever the input:
 *  - TL_OK, TL_ERR_INPUT or TL_ERR_CONFIG, the message terminated;
 *  - on an error the config is unchanged, byte for byte;
 *  - on TL_OK tl_config_check accepts the result, and writing every field
 *    back as "key = value" text in its units (tl_config_field_format) and parsing that onto the default gives
 *    the same config (the field table covers every byte).
 * Seeds in corpus_config/: the default config written out, comments,
 * signed angles, duplicates and bad values.
 */
#include "fuzz_util.h"

#include "travlearn/config_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char text2[64 * 1024];
    tl_config_t cfg, before, again;
    const char *field = NULL;
    char msg[512];
    size_t i, n = 0;
    int rc;
    tl_config_default(&cfg);
    before = cfg;
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_config_parse((const char *)data, size, "fuzz", &cfg, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc != TL_OK) {
        if (rc != TL_ERR_INPUT && rc != TL_ERR_CONFIG) {
            tl_fz_fail("tl_config_parse returned an undefined code");
        }
        if (memcmp(&cfg, &before, sizeof cfg) != 0) {
            tl_fz_fail("a refused config text changed the config");
        }
        return 0;
    }
    if (tl_config_check(&cfg, &field) != TL_OK) {
        tl_fz_fail("tl_config_parse accepted a config tl_config_check refuses");
    }
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        char value[64];
        int k;
        if (!f->key)
            continue; /* reserved: not in config files */
        tl_config_field_format(&cfg, f, value, sizeof value);
        k = snprintf(text2 + n, sizeof text2 - n, "%s = %s\n", f->key, value);
        if (k < 0 || (size_t)k >= sizeof text2 - n) {
            tl_fz_fail("the config does not fit the round-trip buffer");
        }
        n += (size_t)k;
    }
    tl_config_default(&again);
    rc = tl_config_parse(text2, n, "round trip", &again, msg, sizeof msg);
    if (rc != TL_OK) {
        fprintf(stderr, "%s\n", msg);
        tl_fz_fail("the config written back does not parse");
    }
    if (memcmp(&cfg, &again, sizeof cfg) != 0) {
        tl_fz_fail("the config written back parses to another config");
    }
    return 0;
}
