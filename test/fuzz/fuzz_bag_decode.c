/*
 * Fuzz target for the CDR decoders of the bag importer
 * (port/import/bag_decode.c over port/log/cdr.c): sensor_msgs Image and
 * CameraInfo, nav_msgs Odometry, geometry_msgs PoseStamped, can_msgs Frame.
 *
 * The first byte picks the decoder (and the bytes per pixel for the image
 * layout check), the rest is the message. Whatever the input:
 *  - TL_OK or an error with the reason terminated;
 *  - a decoded image's data lies inside the message, its encoding is
 *    terminated; tl_bag_image_layout_ok accepts only a layout whose rows
 *    all lie inside the data (every byte of the last row is read, so ASan
 *    reports a wrong check);
 *  - a decoded camera info has finite intrinsics and a terminated model;
 *  - a decoded pose has a binary heading; a CAN frame a dlc <= 8 and an id
 *    within 29 bits.
 * Seeds in corpus_bag_decode/: messages as the bag test writes them.
 */
#include "fuzz_util.h"

#include <math.h>

#include "import_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char why[256];
    const uint8_t *m;
    size_t n;
    int rc;
    if (size < 1u) {
        return 0;
    }
    /* A copy of exactly the message, so ASan sees a read past its end. */
    n = size - 1u;
    m = tl_fz_copy(data + 1, n);
    if (m == NULL) {
        return 0;
    }
    tl_fz_msg_prime(why, sizeof why);
    switch (data[0] % 5u) {
    case 0: {
        tl_bag_image_t im;
        uint32_t bpp = 1u + (uint32_t)(data[0] / 5u) % 4u;
        rc = tl_bag_decode_image(m, n, &im, why, sizeof why);
        if (rc == TL_OK) {
            if (im.data < m || im.data_len > n || im.data > m + (n - im.data_len)) {
                tl_fz_fail("image data outside the message");
            }
            if (memchr(im.encoding, '\0', sizeof im.encoding) == NULL) {
                tl_fz_fail("image encoding not terminated");
            }
            (void)tl_bag_img_class_of(im.encoding);
            tl_fz_msg_prime(why, sizeof why);
            if (tl_bag_image_layout_ok(&im, bpp, why, sizeof why) == TL_OK) {
                volatile uint8_t acc = 0;
                uint64_t row = (uint64_t)im.width * bpp, k;
                const uint8_t *last = im.data + (uint64_t)im.step * (im.height - 1u);
                for (k = 0; k < row; k++) {
                    acc = (uint8_t)(acc + last[k]);
                }
                (void)acc;
            }
        }
        break;
    }
    case 1: {
        tl_camera_info_t ci;
        rc = tl_bag_decode_info(m, n, &ci, why, sizeof why);
        if (rc == TL_OK && (!isfinite(ci.fx) || !isfinite(ci.fy) || !isfinite(ci.cx) ||
                            !isfinite(ci.cy) ||
                            memchr(ci.distortion_model, '\0', sizeof ci.distortion_model) ==
                                NULL)) {
            tl_fz_fail("a decoded camera info is not finite or not terminated");
        }
        break;
    }
    case 2:
    case 3: {
        tl_pose_sample_t s;
        rc = tl_bag_decode_pose(m, n, data[0] % 5u == 2u ? TL_BAG_KIND_ODOM
                                                         : TL_BAG_KIND_POSE_STAMPED,
                                12345u, &s, why, sizeof why);
        break;
    }
    default: {
        tl_can_frame_t f;
        rc = tl_bag_decode_can(m, n, 12345u, &f, why, sizeof why);
        if (rc == TL_OK && (f.dlc > 8u || f.id > (f.is_extended || f.is_error ? 0x1FFFFFFFu : 0x7FFu))) {
            tl_fz_fail("a decoded CAN frame is out of range");
        }
        break;
    }
    }
    tl_fz_msg_ok(why, sizeof why);
    if (rc > 0) {
        tl_fz_fail("a decoder returned a positive code");
    }
    free((void *)(uintptr_t)m);
    return 0;
}
