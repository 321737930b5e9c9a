/*
 * CDR decoders of the ROS 2 messages the bag importer reads
 * (sensor_msgs/msg/Image, CameraInfo and PointCloud2, nav_msgs/msg/Odometry,
 * geometry_msgs/msg/PoseStamped, can_msgs/msg/Frame, tf2_msgs/msg/TFMessage),
 * and the kinds of
 * schema and image encoding it knows. They only decode and check: what to
 * do with a message is bag_topics.c's and bag_frames.c's.
 */
#include "import_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- kinds ------------------------------------------------------------- */

int tl_bag_kind_of(const char *type)
{
    if (strcmp(type, "sensor_msgs/msg/Image") == 0) {
        return TL_BAG_KIND_IMAGE;
    }
    if (strcmp(type, "sensor_msgs/msg/CameraInfo") == 0) {
        return TL_BAG_KIND_INFO;
    }
    if (strcmp(type, "nav_msgs/msg/Odometry") == 0) {
        return TL_BAG_KIND_ODOM;
    }
    if (strcmp(type, "geometry_msgs/msg/PoseStamped") == 0) {
        return TL_BAG_KIND_POSE_STAMPED;
    }
    if (strcmp(type, "can_msgs/msg/Frame") == 0) {
        return TL_BAG_KIND_CAN;
    }
    if (strcmp(type, "sensor_msgs/msg/PointCloud2") == 0) {
        return TL_BAG_KIND_CLOUD;
    }
    if (strcmp(type, "tf2_msgs/msg/TFMessage") == 0) {
        return TL_BAG_KIND_TF;
    }
    return TL_BAG_KIND_OTHER;
}

int tl_bag_img_class_of(const char *enc)
{
    if (strcmp(enc, "rgb8") == 0 || strcmp(enc, "bgr8") == 0) {
        return TL_BAG_IMG_COLOR;
    }
    if (strcmp(enc, "16UC1") == 0 || strcmp(enc, "mono16") == 0 || strcmp(enc, "32FC1") == 0) {
        return TL_BAG_IMG_DEPTH;
    }
    return TL_BAG_IMG_OTHER;
}

/* ---- message decoding -------------------------------------------------- */

/* std_msgs/Header: the stamp in ns (0 when unset or negative). */
static uint64_t tl_get_header(tl_cdr_reader_t *r)
{
    int32_t sec = tl_cdr_get_i32(r);
    uint32_t nsec = tl_cdr_get_u32(r);
    uint32_t flen;
    (void)tl_cdr_get_string(r, &flen);
    if (sec < 0 || nsec >= 1000000000u) {
        return 0;
    }
    return (uint64_t)sec * 1000000000u + nsec;
}

int tl_bag_decode_image(const uint8_t *data, size_t len, tl_bag_image_t *im, char *why,
                        size_t why_len)
{
    tl_cdr_reader_t r;
    const char *enc;
    uint32_t elen;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(im, 0, sizeof *im);
    im->stamp = tl_get_header(&r);
    im->height = tl_cdr_get_u32(&r);
    im->width = tl_cdr_get_u32(&r);
    enc = tl_cdr_get_string(&r, &elen);
    im->big_endian = tl_cdr_get_u8(&r);
    im->step = tl_cdr_get_u32(&r);
    im->data = tl_cdr_get_bytes(&r, &im->data_len);
    if (tl_cdr_reader_status(&r) != TL_OK || enc == NULL || im->data == NULL) {
        tl_msgf(why, why_len, "malformed sensor_msgs/msg/Image (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    snprintf(im->encoding, sizeof im->encoding, "%.*s", (int)(elen < 31 ? elen : 31), enc);
    return TL_OK;
}

/* Check an image's layout for bpp bytes per pixel. */
int tl_bag_image_layout_ok(const tl_bag_image_t *im, uint32_t bpp, char *why, size_t why_len)
{
    uint64_t row = (uint64_t)im->width * bpp;
    if (im->width == 0 || im->height == 0) {
        tl_msgf(why, why_len, "empty image (%ux%u)", (unsigned)im->width,
                      (unsigned)im->height);
        return TL_ERR_INPUT;
    }
    if (im->step < row) {
        tl_msgf(why, why_len, "step %u is less than width %u x %u bytes", (unsigned)im->step,
                      (unsigned)im->width, (unsigned)bpp);
        return TL_ERR_INPUT;
    }
    if ((uint64_t)im->data_len < (uint64_t)im->step * (im->height - 1u) + row) {
        tl_msgf(why, why_len, "%u data bytes, %ux%u with step %u needs %llu",
                      (unsigned)im->data_len, (unsigned)im->width, (unsigned)im->height,
                      (unsigned)im->step,
                      (unsigned long long)im->step * im->height);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_bag_decode_info(const uint8_t *data, size_t len, tl_camera_info_t *ci, char *why,
                       size_t why_len)
{
    tl_cdr_reader_t r;
    double k[9], d;
    uint32_t nd, i, bx, by, rx, ry, rh, rw;
    const char *model;
    uint32_t mlen;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(ci, 0, sizeof *ci);
    (void)tl_get_header(&r);
    ci->height = tl_cdr_get_u32(&r);
    ci->width = tl_cdr_get_u32(&r);
    model = tl_cdr_get_string(&r, &mlen);
    nd = tl_cdr_get_seq_len(&r, 8);
    for (i = 0; i < nd; i++) {
        d = tl_cdr_get_f64(&r);
        if (d != 0.0) {
            ci->distortion_nonzero = 1;
        }
    }
    ci->n_distortion = nd;
    for (i = 0; i < 9; i++) {
        k[i] = tl_cdr_get_f64(&r);
    }
    for (i = 0; i < 9 + 12; i++) { /* r, p */
        (void)tl_cdr_get_f64(&r);
    }
    bx = tl_cdr_get_u32(&r);
    by = tl_cdr_get_u32(&r);
    rx = tl_cdr_get_u32(&r);
    ry = tl_cdr_get_u32(&r);
    rh = tl_cdr_get_u32(&r);
    rw = tl_cdr_get_u32(&r);
    (void)tl_cdr_get_bool(&r);
    if (tl_cdr_reader_status(&r) != TL_OK || model == NULL) {
        tl_msgf(why, why_len, "malformed sensor_msgs/msg/CameraInfo (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    snprintf(ci->distortion_model, sizeof ci->distortion_model, "%.*s",
             (int)(mlen < 31 ? mlen : 31), model);
    if (bx > 1 || by > 1 || rx != 0 || ry != 0 || (rw != 0 && rw != ci->width) ||
        (rh != 0 && rh != ci->height)) {
        tl_msgf(why, why_len, "binning (%u, %u) or a region of interest is not supported",
                      (unsigned)bx, (unsigned)by);
        return TL_ERR_UNSUPPORTED;
    }
    if (!(k[0] > 0.0 && k[4] > 0.0) || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
        tl_msgf(why, why_len, "k is not a camera matrix [fx, s, cx, 0, fy, cy, 0, 0, 1]");
        return TL_ERR_INPUT;
    }
    if (!isfinite(k[0]) || !isfinite(k[1]) || !isfinite(k[2]) || !isfinite(k[4]) ||
        !isfinite(k[5])) {
        tl_msgf(why, why_len, "k holds a value that is not a finite number (NaN or infinity)");
        return TL_ERR_INPUT;
    }
    ci->fx = k[0];
    ci->skew = k[1];
    ci->cx = k[2];
    ci->fy = k[4];
    ci->cy = k[5];
    return TL_OK;
}

/* geometry_msgs/Pose after the header (and child_frame_id for Odometry). */
int tl_bag_decode_pose(const uint8_t *data, size_t len, int kind, uint64_t log_time,
                       tl_pose_sample_t *s, char *why, size_t why_len)
{
    tl_cdr_reader_t r;
    double p[3], q[4];
    uint16_t yaw = 0;
    int i, rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(s, 0, sizeof *s);
    s->t_ns = tl_get_header(&r);
    if (kind == TL_BAG_KIND_ODOM) {
        uint32_t cl;
        (void)tl_cdr_get_string(&r, &cl);
    }
    for (i = 0; i < 3; i++) {
        p[i] = tl_cdr_get_f64(&r);
    }
    for (i = 0; i < 4; i++) {
        q[i] = tl_cdr_get_f64(&r);
    }
    if (tl_cdr_reader_status(&r) != TL_OK) {
        tl_msgf(why, why_len, "malformed pose message (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    if (s->t_ns == 0) {
        s->t_ns = log_time;
    }
    for (i = 0; i < 3; i++) {
        if (!(p[i] <= 2000000.0 && p[i] >= -2000000.0)) {
            tl_msgf(why, why_len, "position %g m is not within 2000 km of the origin", p[i]);
            return TL_ERR_INPUT;
        }
    }
    if (tl_quat_to_rpy(q[0], q[1], q[2], q[3], NULL, NULL, &yaw) != TL_OK) {
        tl_msgf(why, why_len, "orientation quaternion is zero or not finite");
        return TL_ERR_INPUT;
    }
    s->x_mm = tl_round_i32(p[0] * 1000.0);
    s->y_mm = tl_round_i32(p[1] * 1000.0);
    s->z_mm = tl_round_i32(p[2] * 1000.0);
    s->heading = yaw;
    return TL_OK;
}

int tl_bag_decode_can(const uint8_t *data, size_t len, uint64_t log_time, tl_can_frame_t *f,
                      char *why, size_t why_len)
{
    tl_cdr_reader_t r;
    const uint8_t *d;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(f, 0, sizeof *f);
    f->t_ns = tl_get_header(&r);
    f->id = tl_cdr_get_u32(&r);
    f->is_rtr = tl_cdr_get_bool(&r);
    f->is_extended = tl_cdr_get_bool(&r);
    f->is_error = tl_cdr_get_bool(&r);
    f->dlc = tl_cdr_get_u8(&r);
    d = tl_cdr_get_raw(&r, 8);
    if (tl_cdr_reader_status(&r) != TL_OK || d == NULL) {
        tl_msgf(why, why_len, "malformed can_msgs/msg/Frame (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    memcpy(f->data, d, 8);
    if (f->dlc > 8) {
        tl_msgf(why, why_len, "CAN dlc %u is above 8", (unsigned)f->dlc);
        return TL_ERR_INPUT;
    }
    /* 29 bits for an extended id (or an error frame's classes), 11 for a
     * standard one: anything above is not a CAN frame */
    if (f->id > ((f->is_extended || f->is_error) ? 0x1FFFFFFFu : 0x7FFu)) {
        tl_msgf(why, why_len, "CAN id 0x%X is above the %s id's range", (unsigned)f->id,
                (f->is_extended || f->is_error) ? "extended (29-bit)" : "standard (11-bit)");
        return TL_ERR_INPUT;
    }
    if (f->t_ns == 0) {
        f->t_ns = log_time;
    }
    return TL_OK;
}

int tl_bag_header_frame(const uint8_t *data, size_t len, char *buf, size_t cap)
{
    tl_cdr_reader_t r;
    const char *f;
    uint32_t flen;
    buf[0] = '\0';
    if (tl_cdr_reader_init(&r, data, len) != TL_OK) {
        return TL_ERR_CORRUPT;
    }
    (void)tl_cdr_get_i32(&r);
    (void)tl_cdr_get_u32(&r);
    f = tl_cdr_get_string(&r, &flen);
    if (tl_cdr_reader_status(&r) != TL_OK || f == NULL) {
        return TL_ERR_CORRUPT;
    }
    snprintf(buf, cap, "%.*s", (int)(flen < cap ? flen : cap - 1), f);
    return TL_OK;
}

/* PointField datatypes */
enum { TL_PF_FLOAT32 = 7, TL_PF_FLOAT64 = 8 };

int tl_bag_decode_cloud(const uint8_t *data, size_t len, tl_bag_cloud_t *c, char *why,
                        size_t why_len)
{
    static const char names[3] = {'x', 'y', 'z'};
    tl_cdr_reader_t r;
    uint32_t nf, i, k;
    int found[3] = {0, 0, 0};
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(c, 0, sizeof *c);
    c->stamp = tl_get_header(&r);
    c->height = tl_cdr_get_u32(&r);
    c->width = tl_cdr_get_u32(&r);
    nf = tl_cdr_get_seq_len(&r, 4 + 4 + 1 + 4);
    for (i = 0; i < nf && tl_cdr_reader_status(&r) == TL_OK; i++) {
        uint32_t nlen, offset, count;
        const char *name = tl_cdr_get_string(&r, &nlen);
        uint8_t type;
        offset = tl_cdr_get_u32(&r);
        type = tl_cdr_get_u8(&r);
        count = tl_cdr_get_u32(&r);
        /* (nlen counts the string's bytes without its NUL) */
        if (name == NULL || nlen != 1) {
            continue;
        }
        for (k = 0; k < 3; k++) {
            if (name[0] == names[k] && !found[k]) {
                found[k] = 1;
                c->offset[k] = offset;
                c->datatype[k] = type;
                if (count != 1 || (type != TL_PF_FLOAT32 && type != TL_PF_FLOAT64)) {
                    tl_msgf(why, why_len, "field %c is %u x datatype %u: FLOAT32 (7) or "
                            "FLOAT64 (8), count 1, expected", names[k], (unsigned)count,
                            (unsigned)type);
                    return TL_ERR_UNSUPPORTED;
                }
            }
        }
    }
    c->big_endian = tl_cdr_get_bool(&r);
    c->point_step = tl_cdr_get_u32(&r);
    c->row_step = tl_cdr_get_u32(&r);
    c->data = tl_cdr_get_bytes(&r, &c->data_len);
    (void)tl_cdr_get_bool(&r); /* is_dense: we check every point anyway */
    if (tl_cdr_reader_status(&r) != TL_OK || c->data == NULL) {
        tl_msgf(why, why_len, "malformed sensor_msgs/msg/PointCloud2 (CDR error at byte %lu)",
                (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    if (!found[0] || !found[1] || !found[2]) {
        tl_msgf(why, why_len, "the cloud has no %s field (x, y and z are needed)",
                !found[0] ? "x" : !found[1] ? "y" : "z");
        return TL_ERR_INPUT;
    }
    for (k = 0; k < 3; k++) {
        uint32_t size = c->datatype[k] == TL_PF_FLOAT64 ? 8u : 4u;
        if ((uint64_t)c->offset[k] + size > c->point_step) {
            tl_msgf(why, why_len, "field %c at offset %u does not fit point_step %u", names[k],
                    (unsigned)c->offset[k], (unsigned)c->point_step);
            return TL_ERR_INPUT;
        }
    }
    if ((uint64_t)c->row_step < (uint64_t)c->width * c->point_step ||
        (uint64_t)c->data_len < (uint64_t)c->row_step * c->height) {
        tl_msgf(why, why_len, "%u data bytes for %u x %u points of %u bytes (row_step %u)",
                (unsigned)c->data_len, (unsigned)c->width, (unsigned)c->height,
                (unsigned)c->point_step, (unsigned)c->row_step);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_bag_decode_tf(const uint8_t *data, size_t len, tl_bag_tf_cb_t cb, void *ctx, char *why,
                     size_t why_len)
{
    tl_cdr_reader_t r;
    uint32_t n, i;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    n = tl_cdr_get_seq_len(&r, 4 + 4 + 4 + 4 + 7 * 8);
    for (i = 0; i < n; i++) {
        char parent[128], child[128];
        const char *p, *c;
        uint32_t plen, clen;
        double t[3], q[4];
        int k;
        (void)tl_cdr_get_i32(&r);
        (void)tl_cdr_get_u32(&r);
        p = tl_cdr_get_string(&r, &plen);
        c = tl_cdr_get_string(&r, &clen);
        for (k = 0; k < 3; k++) {
            t[k] = tl_cdr_get_f64(&r);
        }
        for (k = 0; k < 4; k++) {
            q[k] = tl_cdr_get_f64(&r);
        }
        if (tl_cdr_reader_status(&r) != TL_OK || p == NULL || c == NULL) {
            tl_msgf(why, why_len, "malformed tf2_msgs/msg/TFMessage (CDR error at byte %lu)",
                    (unsigned long)r.err_pos);
            return TL_ERR_CORRUPT;
        }
        snprintf(parent, sizeof parent, "%.*s", (int)(plen < 127 ? plen : 127), p);
        snprintf(child, sizeof child, "%.*s", (int)(clen < 127 ? clen : 127), c);
        rc = cb(ctx, parent, child, t, q);
        if (rc != TL_OK) {
            return rc;
        }
    }
    if (tl_cdr_reader_status(&r) != TL_OK) {
        tl_msgf(why, why_len, "malformed tf2_msgs/msg/TFMessage (CDR error at byte %lu)",
                (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    return TL_OK;
}
