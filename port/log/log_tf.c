/*
 * The frames of reference, for viewers and ROS tools (REP-103 axes, REP-105
 * names):
 *
 *   map            local ENU (x east, y north, z up): points, poses, grids
 *    -> base_link  the vehicle, from each frame's pose (/tf): x forward,
 *                  y left, z up, origin on the wheel plane
 *    -> camera     the camera body, from the config's mount (/tf_static)
 *    -> camera_optical  x right, y down, z forward (/tf_static): images and
 *                  CameraInfo
 *
 * There is no odom frame: the core's poses are already the global ENU
 * track. Values come from the core's integers through its integer
 * trigonometry, so the bytes are the same on every machine.
 */
#include "log_internal.h"

#include <math.h>

static void put_transform(tl_cdr_writer_t *w, uint64_t t_ns, const char *parent,
                          const char *child, double x, double y, double z, const double q[4])
{
    tl_msg_put_header(w, t_ns, parent);
    tl_cdr_put_string(w, child);
    tl_cdr_put_f64(w, x); /* translation */
    tl_cdr_put_f64(w, y);
    tl_cdr_put_f64(w, z);
    tl_cdr_put_f64(w, q[0]); /* rotation */
    tl_cdr_put_f64(w, q[1]);
    tl_cdr_put_f64(w, q[2]);
    tl_cdr_put_f64(w, q[3]);
}

/* cos and sin of half a signed binary angle, so that small angles give
 * w > 0 (a negative pitch stays a small rotation, not 360 deg minus one). */
static void half_angle(uint16_t a, double *c, double *s)
{
    int32_t half = (int16_t)a / 2;
    uint16_t h = (uint16_t)(half < 0 ? half + 65536 : half);
    *c = (double)tl_cos_q16(h) / 65536.0;
    *s = (double)tl_sin_q16(h) / 65536.0;
}

void tl_mount_quaternion(uint16_t pitch, uint16_t roll, double q[4])
{
    double cp, sp, cr, sr, n;
    half_angle(pitch, &cp, &sp);
    half_angle(roll, &cr, &sr);
    /* q_y(pitch) * q_x(roll) */
    q[0] = cp * sr;
    q[1] = sp * cr;
    q[2] = -sp * sr;
    q[3] = cp * cr;
    n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0) {
        q[0] /= n;
        q[1] /= n;
        q[2] /= n;
        q[3] /= n;
    }
}

int tl_msg_encode_tf_static(tl_cdr_writer_t *w, uint64_t t_ns, const tl_config_t *cfg)
{
    /* Columns of camera_optical in camera: x = -y, y = -z, z = x. */
    static const double optical[4] = {-0.5, 0.5, -0.5, 0.5};
    double mount[4];
    tl_mount_quaternion(cfg->cam_pitch, cfg->cam_roll, mount);
    tl_cdr_writer_begin(w);
    tl_cdr_put_seq_len(w, 2);
    put_transform(w, t_ns, TL_FRAME_ID_BASE, TL_FRAME_ID_CAMERA, tl_mm_to_m(cfg->cam_forward_mm),
                  tl_mm_to_m(cfg->cam_left_mm), tl_mm_to_m(cfg->cam_height_mm), mount);
    put_transform(w, t_ns, TL_FRAME_ID_CAMERA, TL_FRAME_ID_OPTICAL, 0.0, 0.0, 0.0, optical);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_tf(tl_cdr_writer_t *w, uint64_t t_ns, const tl_pose_t *pose)
{
    double q[4];
    tl_heading_quaternion(pose->heading, q);
    tl_cdr_writer_begin(w);
    tl_cdr_put_seq_len(w, 1);
    put_transform(w, t_ns, TL_FRAME_ID_WORLD, TL_FRAME_ID_BASE, tl_mm_to_m(pose->x_mm),
                  tl_mm_to_m(pose->y_mm), tl_mm_to_m(pose->z_mm), q);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_camera_info(tl_cdr_writer_t *w, uint64_t t_ns, const tl_config_t *cfg)
{
    /* The core puts the centre of pixel u at u + 0.5, ROS at u. */
    double fx = (double)cfg->fx_milli / 1000.0, fy = (double)cfg->fy_milli / 1000.0;
    double cx = (double)cfg->cx_milli / 1000.0 - 0.5, cy = (double)cfg->cy_milli / 1000.0 - 0.5;
    const double k[9] = {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0};
    const double r[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    const double p[12] = {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0};
    int i;
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, t_ns, TL_FRAME_ID_OPTICAL);
    tl_cdr_put_u32(w, cfg->image_height);
    tl_cdr_put_u32(w, cfg->image_width);
    /* A pinhole: the core models no distortion (images are rectified). */
    tl_cdr_put_string(w, "plumb_bob");
    tl_cdr_put_seq_len(w, 5);
    for (i = 0; i < 5; i++)
        tl_cdr_put_f64(w, 0.0);
    for (i = 0; i < 9; i++)
        tl_cdr_put_f64(w, k[i]);
    for (i = 0; i < 9; i++)
        tl_cdr_put_f64(w, r[i]);
    for (i = 0; i < 12; i++)
        tl_cdr_put_f64(w, p[i]);
    tl_cdr_put_u32(w, 0); /* binning_x */
    tl_cdr_put_u32(w, 0); /* binning_y */
    tl_cdr_put_u32(w, 0); /* roi: x_offset, y_offset, height, width: the full image */
    tl_cdr_put_u32(w, 0);
    tl_cdr_put_u32(w, 0);
    tl_cdr_put_u32(w, 0);
    tl_cdr_put_bool(w, 0); /* do_rectify */
    return tl_cdr_writer_status(w);
}
