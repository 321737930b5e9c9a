/*
 * CDR encoders of the log's messages and decoders of the ones replay reads
 * back (FrameInput, the certification record, has its own file:
 * log_frame.c). Field order follows the definitions in log_schema.c
 * exactly.
 *
 * Floating point appears only in the standard messages for people and
 * other tools (metres, quaternions); it is computed with +, -, *, / and
 * sqrt on integers from the core, so the bytes are the same everywhere.
 */
#include "log_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- common parts -------------------------------------------------------- */

/* Seconds beyond int32 (year 2038 on a Unix clock) saturate: the exact
 * time stays in FrameInput. */
void tl_msg_put_stamp(tl_cdr_writer_t *w, uint64_t t_ns)
{
    uint64_t sec = t_ns / 1000000000u;
    tl_cdr_put_i32(w, sec > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)sec);
    tl_cdr_put_u32(w, (uint32_t)(t_ns % 1000000000u));
}

void tl_msg_put_header(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id)
{
    tl_msg_put_stamp(w, t_ns);
    tl_cdr_put_string(w, frame_id);
}

double tl_mm_to_m(int32_t mm) { return (double)mm / 1000.0; }

void tl_heading_quaternion(uint16_t heading, double q[4])
{
    /* Rotation by h about +z: (0, 0, sin(h/2), cos(h/2)). Half angles of a
     * binary angle lose the lowest bit, well below what a viewer shows. */
    uint16_t half = (uint16_t)(heading >> 1);
    double s = (double)tl_sin_q16(half) / 65536.0;
    double c = (double)tl_cos_q16(half) / 65536.0;
    double n = sqrt(s * s + c * c);
    q[0] = 0.0;
    q[1] = 0.0;
    q[2] = n > 0.0 ? s / n : 0.0;
    q[3] = n > 0.0 ? c / n : 1.0;
}

int tl_msg_image_args_ok(const tl_image_t *img)
{
    if (img->width == 0 || img->height == 0)
        return 1;
    return img->data != NULL && img->stride >= (uint32_t)img->width * 3u;
}

/* Rows repacked to width * 3 bytes. */
static void put_image_rows(tl_cdr_writer_t *w, const tl_image_t *img)
{
    size_t row = (size_t)img->width * 3u, y;
    size_t n = row * img->height;
    uint8_t *dst;
    tl_cdr_put_seq_len(w, n);
    if (n == 0)
        return;
    dst = tl_cdr_put_space(w, n);
    if (!dst)
        return;
    for (y = 0; y < img->height; y++)
        memcpy(dst + y * row, img->data + y * (size_t)img->stride, row);
}

/* ---- travlearn_msgs --------------------------------------------------------- */

int tl_msg_encode_step_digest(tl_cdr_writer_t *w, uint32_t frame, uint64_t t_ns,
                              const tl_step_digest_t *d)
{
    tl_cdr_writer_begin(w);
    tl_cdr_put_u32(w, frame);
    tl_cdr_put_u64(w, t_ns);
    tl_cdr_put_u64(w, d->output_digest);
    tl_cdr_put_u64(w, d->state_digest);
    tl_cdr_put_u16(w, d->n_models);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_step_stats(tl_cdr_writer_t *w, const tl_output_t *out)
{
    tl_cdr_writer_begin(w);
    tl_cdr_put_u32(w, out->frame);
    tl_cdr_put_u64(w, out->t_ns);
    tl_cdr_put_u16(w, out->n_models);
    tl_cdr_put_u16(w, out->models_created);
    tl_cdr_put_u16(w, out->models_merged);
    tl_cdr_put_u16(w, out->models_evicted);
    tl_cdr_put_u32(w, out->points_used);
    tl_cdr_put_u32(w, out->points_unlabelled);
    tl_cdr_put_u32(w, out->points_off_image);
    tl_cdr_put_u32(w, out->points_off_map);
    tl_cdr_put_u16(w, out->cells_traversed);
    tl_cdr_put_u16(w, out->bumps_applied);
    tl_cdr_put_bool(w, out->map_cleared != 0);
    return tl_cdr_writer_status(w);
}

/* ---- standard messages ------------------------------------------------------ */

int tl_msg_encode_image(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id,
                        const tl_image_t *img)
{
    if (!tl_msg_image_args_ok(img))
        return TL_ERR_NULL;
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, t_ns, frame_id);
    tl_cdr_put_u32(w, img->height);
    tl_cdr_put_u32(w, img->width);
    tl_cdr_put_string(w, "rgb8");
    tl_cdr_put_u8(w, 0);                        /* is_bigendian */
    tl_cdr_put_u32(w, (uint32_t)img->width * 3u); /* step */
    put_image_rows(w, img);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_image_packed(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id,
                               uint32_t width, uint32_t height, const char *encoding,
                               uint32_t bytes_per_pixel, const uint8_t *data)
{
    size_t n = (size_t)width * height * bytes_per_pixel;
    if (n && !data)
        return TL_ERR_NULL;
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, t_ns, frame_id);
    tl_cdr_put_u32(w, height);
    tl_cdr_put_u32(w, width);
    tl_cdr_put_string(w, encoding);
    tl_cdr_put_u8(w, 0);                        /* is_bigendian */
    tl_cdr_put_u32(w, width * bytes_per_pixel); /* step */
    tl_cdr_put_bytes(w, data, n);
    return tl_cdr_writer_status(w);
}

enum { PF_UINT8 = 2, PF_UINT16 = 4, PF_FLOAT32 = 7 };
#define POINT_STEP 20u

static void put_point_field(tl_cdr_writer_t *w, const char *name, uint32_t offset,
                            uint8_t datatype)
{
    tl_cdr_put_string(w, name);
    tl_cdr_put_u32(w, offset);
    tl_cdr_put_u8(w, datatype);
    tl_cdr_put_u32(w, 1);
}

void tl_msg_store_le(uint8_t *p, uint32_t v, unsigned n)
{
    unsigned i;
    for (i = 0; i < n; i++)
        p[i] = (uint8_t)(v >> (8u * i));
}

static void store_f32(uint8_t *p, double v)
{
    float f = (float)v;
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    tl_msg_store_le(p, bits, 4);
}

int tl_msg_encode_points(tl_cdr_writer_t *w, uint64_t t_ns, const tl_point_t *pts, uint32_t n)
{
    uint8_t *dst;
    uint32_t i;
    if (n && !pts)
        return TL_ERR_NULL;
    if (n > UINT32_MAX / POINT_STEP)
        return TL_ERR_INPUT;
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, t_ns, TL_FRAME_ID_WORLD);
    tl_cdr_put_u32(w, 1);           /* height: unordered cloud */
    tl_cdr_put_u32(w, n);           /* width */
    tl_cdr_put_seq_len(w, 6);
    put_point_field(w, "x", 0, PF_FLOAT32);
    put_point_field(w, "y", 4, PF_FLOAT32);
    put_point_field(w, "z", 8, PF_FLOAT32);
    put_point_field(w, "u", 12, PF_UINT16);
    put_point_field(w, "v", 14, PF_UINT16);
    put_point_field(w, "label", 16, PF_UINT8);
    tl_cdr_put_bool(w, 0);          /* is_bigendian */
    tl_cdr_put_u32(w, POINT_STEP);
    tl_cdr_put_u32(w, POINT_STEP * n);
    tl_cdr_put_seq_len(w, (size_t)POINT_STEP * n);
    dst = n ? tl_cdr_put_space(w, (size_t)POINT_STEP * n) : NULL;
    if (dst) {
        for (i = 0; i < n; i++) {
            uint8_t *p = dst + (size_t)i * POINT_STEP;
            store_f32(p + 0, tl_mm_to_m(pts[i].x_mm));
            store_f32(p + 4, tl_mm_to_m(pts[i].y_mm));
            store_f32(p + 8, tl_mm_to_m(pts[i].z_mm));
            tl_msg_store_le(p + 12, pts[i].u, 2);
            tl_msg_store_le(p + 14, pts[i].v, 2);
            p[16] = pts[i].label;
            p[17] = p[18] = p[19] = 0;
        }
    }
    tl_cdr_put_bool(w, 1);          /* is_dense: every point is valid */
    return tl_cdr_writer_status(w);
}

void tl_msg_put_pose(tl_cdr_writer_t *w, double x, double y, double z, const double q[4])
{
    tl_cdr_put_f64(w, x);
    tl_cdr_put_f64(w, y);
    tl_cdr_put_f64(w, z);
    tl_cdr_put_f64(w, q[0]);
    tl_cdr_put_f64(w, q[1]);
    tl_cdr_put_f64(w, q[2]);
    tl_cdr_put_f64(w, q[3]);
}

int tl_msg_encode_pose(tl_cdr_writer_t *w, uint64_t t_ns, const tl_pose_t *pose)
{
    double q[4];
    tl_heading_quaternion(pose->heading, q);
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, t_ns, TL_FRAME_ID_WORLD);
    tl_msg_put_pose(w, tl_mm_to_m(pose->x_mm), tl_mm_to_m(pose->y_mm), tl_mm_to_m(pose->z_mm), q);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_can(tl_cdr_writer_t *w, const tl_can_frame_t *can)
{
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, can->t_ns, TL_FRAME_ID_BASE);
    tl_cdr_put_u32(w, can->id);
    tl_cdr_put_bool(w, can->is_rtr);
    tl_cdr_put_bool(w, can->is_extended);
    tl_cdr_put_bool(w, can->is_error);
    tl_cdr_put_u8(w, can->dlc);
    tl_cdr_put_raw(w, can->data, sizeof can->data);
    return tl_cdr_writer_status(w);
}

/* ---- decoders ---------------------------------------------------------------- */

int tl_msg_cdr_fail(const tl_cdr_reader_t *r, const char *what, const char *field, char *msg,
                    size_t msg_len)
{
    if (r->err == TL_ERR_UNSUPPORTED)
        tl_msgf(msg, msg_len, "%s: not little-endian CDR (encapsulation %02x %02x)", what,
                    r->len > 0 ? r->data[0] : 0u, r->len > 1 ? r->data[1] : 0u);
    else
        tl_msgf(msg, msg_len, "%s: %s is cut short or malformed at message byte %lu of %lu",
                    what, field, (unsigned long)r->err_pos, (unsigned long)r->len);
    return r->err;
}

int tl_msg_decode_step_digest(const uint8_t *data, size_t len, uint32_t *frame, uint64_t *t_ns,
                              tl_step_digest_t *d, char *msg, size_t msg_len)
{
    tl_cdr_reader_t r;
    if (tl_cdr_reader_init(&r, data, len) != 0)
        return tl_msg_cdr_fail(&r, "StepDigest", "the encapsulation header", msg, msg_len);
    *frame = tl_cdr_get_u32(&r);
    *t_ns = tl_cdr_get_u64(&r);
    d->output_digest = tl_cdr_get_u64(&r);
    d->state_digest = tl_cdr_get_u64(&r);
    d->n_models = tl_cdr_get_u16(&r);
    if (r.err)
        return tl_msg_cdr_fail(&r, "StepDigest", "a field", msg, msg_len);
    return TL_OK;
}

int tl_msg_decode_can(const uint8_t *data, size_t len, tl_can_frame_t *can, char *msg,
                      size_t msg_len)
{
    tl_cdr_reader_t r;
    int32_t sec;
    uint32_t nsec;
    const uint8_t *payload;
    memset(can, 0, sizeof *can);
    if (tl_cdr_reader_init(&r, data, len) != 0)
        return tl_msg_cdr_fail(&r, "can_msgs/Frame", "the encapsulation header", msg, msg_len);
    sec = tl_cdr_get_i32(&r);
    nsec = tl_cdr_get_u32(&r);
    (void)tl_cdr_get_string(&r, NULL); /* frame_id */
    can->id = tl_cdr_get_u32(&r);
    can->is_rtr = tl_cdr_get_bool(&r);
    can->is_extended = tl_cdr_get_bool(&r);
    can->is_error = tl_cdr_get_bool(&r);
    can->dlc = tl_cdr_get_u8(&r);
    payload = tl_cdr_get_raw(&r, sizeof can->data);
    if (r.err || !payload)
        return tl_msg_cdr_fail(&r, "can_msgs/Frame", "a field", msg, msg_len);
    if (sec < 0 || nsec >= 1000000000u) {
        tl_msgf(msg, msg_len, "can_msgs/Frame: bad stamp %ld s %lu ns", (long)sec,
                    (unsigned long)nsec);
        return TL_ERR_CORRUPT;
    }
    memcpy(can->data, payload, sizeof can->data);
    can->t_ns = (uint64_t)sec * 1000000000u + nsec;
    return TL_OK;
}

/* ---- travlearn_msgs/VehicleAttitude ----------------------------------------- */

int tl_msg_encode_attitude(tl_cdr_writer_t *w, const tl_log_attitude_t *a)
{
    tl_cdr_writer_begin(w);
    tl_cdr_put_u64(w, a->t_ns);
    tl_cdr_put_u16(w, a->roll);
    tl_cdr_put_u16(w, a->pitch);
    return tl_cdr_writer_status(w);
}

int tl_msg_decode_attitude(const uint8_t *data, size_t len, tl_log_attitude_t *a, char *msg,
                           size_t msg_len)
{
    tl_cdr_reader_t r;
    memset(a, 0, sizeof *a);
    if (tl_cdr_reader_init(&r, data, len) != 0)
        return tl_msg_cdr_fail(&r, "VehicleAttitude", "the encapsulation header", msg, msg_len);
    a->t_ns = tl_cdr_get_u64(&r);
    a->roll = tl_cdr_get_u16(&r);
    a->pitch = tl_cdr_get_u16(&r);
    if (r.err)
        return tl_msg_cdr_fail(&r, "VehicleAttitude", "a field", msg, msg_len);
    return TL_OK;
}
