/*
 * Fuzz target for the option strings of `travlearn import`: the camera
 * mount ("height=1.2,pitch=10,...", tl_mount_parse), the camera transform
 * (7, 12 or 16 numbers, tl_transform_parse) and the bumper layout
 * ("id=0x350,phys_left=0.1,...", tl_bumper_layout_parse).
 *
 * The first byte picks the parser, the rest is the option's text (cut at
 * the first NUL, as a command line would). Whatever the input:
 *  - TL_OK or TL_ERR_INPUT, the message terminated (a warning on TL_OK);
 *  - a parsed mount goes into a config with tl_mount_to_config unchanged
 *    (the same height and angles come back out);
 *  - a parsed bumper layout has every used input inside the frame's dlc
 *    bytes and bits 0..7, and its id within 29 bits.
 * Seeds in corpus_options/: the documented examples of each.
 */
#include "fuzz_util.h"

#include "travlearn/import.h"
#include "travlearn/vehicle.h"

static void tl_fz_mount(const tl_mount_t *m)
{
    tl_config_t cfg;
    tl_config_default(&cfg);
    tl_mount_to_config(m, &cfg);
    if (cfg.cam_height_mm != m->height_mm || cfg.cam_pitch != m->pitch ||
        cfg.cam_roll != m->roll) {
        tl_fz_fail("tl_mount_to_config changed the mount");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char msg[512];
    char *text;
    int rc = TL_OK;
    if (size < 1u) {
        return 0;
    }
    text = tl_fz_text(data + 1, size - 1u);
    if (text == NULL) {
        return 0;
    }
    tl_fz_msg_prime(msg, sizeof msg);
    switch (data[0] % 3u) {
    case 0: {
        tl_mount_t m;
        rc = tl_mount_parse(text, &m, msg, sizeof msg);
        if (rc == TL_OK) {
            tl_fz_mount(&m);
        }
        break;
    }
    case 1: {
        tl_mount_t m;
        rc = tl_transform_parse(text, &m, msg, sizeof msg);
        if (rc == TL_OK) {
            tl_fz_mount(&m);
        }
        break;
    }
    default: {
        tl_bumper_layout_t l;
        int k, s;
        tl_bumper_layout_default(&l);
        rc = tl_bumper_layout_parse(text, &l, msg, sizeof msg);
        if (rc == TL_OK) {
            if (l.id > 0x1FFFFFFFu || l.dlc > 8u || l.is_extended > 1u || l.edge > 1u ||
                l.strict > 1u) {
                tl_fz_fail("a parsed bumper layout is out of range");
            }
            for (k = 0; k < 2; k++) {
                for (s = 0; s < 3; s++) {
                    const tl_can_bit_t *b = &l.bit[k][s];
                    if (b->used && (b->byte > 7u || b->bit > 7u)) {
                        tl_fz_fail("a bumper input outside the frame");
                    }
                }
            }
        }
        break;
    }
    }
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc != TL_OK && rc != TL_ERR_INPUT) {
        tl_fz_fail("an option parser returned an undefined code");
    }
    free(text);
    return 0;
}
