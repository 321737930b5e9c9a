/*
 * Fuzz target for camera_info YAML (port/import/camera_info.c).
 *
 * Arbitrary bytes are parsed as a camera_info file (tl_camera_info_parse;
 * NUL bytes become spaces: the file reader refuses them first), and an
 * accepted one is put into a config (tl_camera_info_to_config). Whatever
 * the input:
 *  - TL_OK or a defined error, the message terminated (notes on TL_OK too);
 *  - on TL_OK the distortion model is a terminated string and the
 *    intrinsics are finite;
 *  - tl_camera_info_to_config either fills a config within the core's
 *    image capacity or returns an error and leaves it as it was.
 * Seeds in corpus_camera_info/: ROS camera_info files in block and flow
 * style, with K/D/P spellings, comments, tags and broken lists.
 */
#include "fuzz_util.h"

#include <math.h>

#include "travlearn/import.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_camera_info_t ci;
    tl_config_t cfg, before;
    char msg[512];
    int rc;
    char *text = tl_fz_text_nonul(data, size);
    if (text == NULL) {
        return 0;
    }
    memset(&ci, 0xA5, sizeof ci);
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_camera_info_parse(text, size, "fuzz", &ci, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    free(text);
    if (rc != TL_OK) {
        if (rc >= 0) {
            tl_fz_fail("tl_camera_info_parse returned a positive code");
        }
        return 0;
    }
    if (memchr(ci.distortion_model, '\0', sizeof ci.distortion_model) == NULL) {
        tl_fz_fail("distortion_model is not terminated");
    }
    if (!isfinite(ci.fx) || !isfinite(ci.fy) || !isfinite(ci.cx) || !isfinite(ci.cy) ||
        !isfinite(ci.skew)) {
        tl_fz_fail("an accepted camera_info holds a non-finite intrinsic");
    }
    tl_config_default(&cfg);
    before = cfg;
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_camera_info_to_config(&ci, &cfg, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc == TL_OK) {
        if (cfg.image_width > TL_MAX_IMAGE_W || cfg.image_height > TL_MAX_IMAGE_H) {
            tl_fz_fail("a config beyond the image capacity");
        }
    } else if (memcmp(&cfg, &before, sizeof cfg) != 0) {
        tl_fz_fail("a refused camera_info changed the config");
    }
    return 0;
}
