/*
 * Point clouds (sensor_msgs/msg/PointCloud2 from a lidar or a stereo
 * camera) as the core's range points: each point, moved into the camera's
 * optical frame, is projected through the pinhole to find its pixel (the
 * image the learner reads there) and placed in the world from its own 3D
 * position, not from the pixel's ray, so no precision is lost to the
 * pixel grid. Rigid transforms for moving clouds between frames.
 *
 * Doubles with +, -, *, / and sqrt only, as everywhere in the importer.
 */
#include <math.h>
#include <string.h>

#include "travlearn/import.h"

void tl_rigid_identity(tl_rigid_t *x)
{
    memset(x, 0, sizeof *x);
    x->r[0] = x->r[4] = x->r[8] = 1.0;
}

static int finite_all(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        if (!(v[i] == v[i] && v[i] - v[i] == 0.0)) {
            return 0;
        }
    }
    return 1;
}

int tl_rigid_from_quat(tl_rigid_t *x, const double t[3], const double q[4])
{
    double n, qx, qy, qz, qw;
    if (!finite_all(q, 4) || !finite_all(t, 3)) {
        return TL_ERR_INPUT;
    }
    n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 1e-9)) {
        return TL_ERR_INPUT;
    }
    qx = q[0] / n;
    qy = q[1] / n;
    qz = q[2] / n;
    qw = q[3] / n;
    x->r[0] = 1.0 - 2.0 * (qy * qy + qz * qz);
    x->r[1] = 2.0 * (qx * qy - qz * qw);
    x->r[2] = 2.0 * (qx * qz + qy * qw);
    x->r[3] = 2.0 * (qx * qy + qz * qw);
    x->r[4] = 1.0 - 2.0 * (qx * qx + qz * qz);
    x->r[5] = 2.0 * (qy * qz - qx * qw);
    x->r[6] = 2.0 * (qx * qz - qy * qw);
    x->r[7] = 2.0 * (qy * qz + qx * qw);
    x->r[8] = 1.0 - 2.0 * (qx * qx + qy * qy);
    x->t[0] = t[0];
    x->t[1] = t[1];
    x->t[2] = t[2];
    return TL_OK;
}

void tl_rigid_compose(const tl_rigid_t *a, const tl_rigid_t *b, tl_rigid_t *out)
{
    tl_rigid_t c;
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            c.r[i * 3 + j] = a->r[i * 3 + 0] * b->r[0 * 3 + j] + a->r[i * 3 + 1] * b->r[1 * 3 + j] +
                             a->r[i * 3 + 2] * b->r[2 * 3 + j];
        }
        c.t[i] = a->r[i * 3 + 0] * b->t[0] + a->r[i * 3 + 1] * b->t[1] +
                 a->r[i * 3 + 2] * b->t[2] + a->t[i];
    }
    *out = c;
}

void tl_rigid_invert(const tl_rigid_t *a, tl_rigid_t *out)
{
    tl_rigid_t c;
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            c.r[i * 3 + j] = a->r[j * 3 + i];
        }
    }
    for (i = 0; i < 3; i++) {
        c.t[i] = -(c.r[i * 3 + 0] * a->t[0] + c.r[i * 3 + 1] * a->t[1] + c.r[i * 3 + 2] * a->t[2]);
    }
    *out = c;
}

int tl_rigid_parse(const char *spec, const char *what, tl_rigid_t *x, char *msg, size_t msg_len)
{
    double v[16], e = 0.0, det;
    int n = 0, rc, i, j, k;
    if (spec == NULL || x == NULL) {
        return TL_ERR_NULL;
    }
    rc = tl_transform_numbers(spec, what, v, &n, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    if (n == 7) {
        if (tl_rigid_from_quat(x, v, v + 3) != TL_OK) {
            tl_msgf(msg, msg_len, "%s: the quaternion (%g, %g, %g, %g) is zero or not finite",
                    what, v[3], v[4], v[5], v[6]);
            return TL_ERR_INPUT;
        }
        tl_msgf(msg, msg_len, "%s", "");
        return TL_OK;
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            x->r[i * 3 + j] = v[i * 4 + j];
        }
        x->t[i] = v[i * 4 + 3];
    }
    /* R R^T = I and det R = +1, to a precision printed matrices have. */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double d = 0.0;
            for (k = 0; k < 3; k++) {
                d += x->r[i * 3 + k] * x->r[j * 3 + k];
            }
            d -= i == j ? 1.0 : 0.0;
            e = d > e ? d : (-d > e ? -d : e);
        }
    }
    det = x->r[0] * (x->r[4] * x->r[8] - x->r[5] * x->r[7]) -
          x->r[1] * (x->r[3] * x->r[8] - x->r[5] * x->r[6]) +
          x->r[2] * (x->r[3] * x->r[7] - x->r[4] * x->r[6]);
    if (!(e < 1e-4) || !(det > 0.0) || !finite_all(x->t, 3)) {
        tl_msgf(msg, msg_len, "%s: the 3x3 part is not a rotation (orthonormal, determinant +1)",
                what);
        return TL_ERR_INPUT;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}

/* The pixel of an optical-frame point, in the core's convention (pixel u
 * covers [u, u + 1) of X fx / Z + cx); 0 when it is outside the image. */
static int project(const tl_config_t *cfg, double x, double y, double z, uint32_t *u,
                   uint32_t *v)
{
    double fu = x * ((double)cfg->fx_milli / 1000.0) / z + (double)cfg->cx_milli / 1000.0;
    double fv = y * ((double)cfg->fy_milli / 1000.0) / z + (double)cfg->cy_milli / 1000.0;
    if (!(fu >= 0.0 && fu < (double)cfg->image_width && fv >= 0.0 &&
          fv < (double)cfg->image_height)) {
        return 0;
    }
    *u = (uint32_t)fu; /* non-negative: truncation is floor */
    *v = (uint32_t)fv;
    return 1;
}

int tl_cloud_to_points(const double *xyz, uint32_t n, const tl_config_t *cfg,
                       const tl_pose_t *pose, const tl_depth_opts_t *opts, tl_labeler_t *lab,
                       tl_point_t *pts, uint32_t max_pts, uint32_t *n_out, char *msg,
                       size_t msg_len)
{
    double min_m, max_m;
    tl_cam_world_t xf;
    uint32_t i, count = 0;
    if ((n > 0 && xyz == NULL) || cfg == NULL || pose == NULL || opts == NULL || n_out == NULL ||
        (pts == NULL && max_pts > 0)) {
        tl_msgf(msg, msg_len, "cloud_to_points: NULL argument");
        return TL_ERR_NULL;
    }
    *n_out = 0;
    min_m = opts->min_depth_m > 0.0 ? opts->min_depth_m : 0.0;
    max_m = opts->max_depth_m > 0.0 ? opts->max_depth_m : TL_DEPTH_HARD_MAX_M;
    tl_cam_world_init(&xf, cfg, pose);
    for (i = 0; i < n; i++) {
        const double *q = xyz + (size_t)i * 3u;
        double x = q[0], y = q[1], z = q[2];
        uint32_t u, v;
        /* (NaN fails every comparison: dropped here.) */
        if (!(z > 0.0 && z >= min_m && z <= max_m) || !(x - x == 0.0 && y - y == 0.0)) {
            continue;
        }
        if (!project(cfg, x, y, z, &u, &v)) {
            continue;
        }
        if (count == max_pts) {
            tl_msgf(msg, msg_len, "more than %u points in the image", (unsigned)max_pts);
            return TL_ERR_INPUT;
        }
        tl_cam_world_point(&xf, x * 1000.0, y * 1000.0, z * 1000.0, &pts[count]);
        pts[count].u = (uint16_t)u;
        pts[count].v = (uint16_t)v;
        count++;
    }
    *n_out = count;
    return tl_import_label(lab, cfg, pose, pts, count, msg, msg_len);
}

void tl_cloud_depth_image(const double *xyz, uint32_t n, const tl_config_t *cfg, float *depth)
{
    uint32_t i;
    memset(depth, 0, (size_t)cfg->image_width * cfg->image_height * sizeof *depth);
    for (i = 0; i < n; i++) {
        const double *q = xyz + (size_t)i * 3u;
        double x = q[0], y = q[1], z = q[2];
        uint32_t u, v;
        float *d;
        if (!(z > 0.0 && z <= TL_DEPTH_HARD_MAX_M) || !(x - x == 0.0 && y - y == 0.0) ||
            !project(cfg, x, y, z, &u, &v)) {
            continue;
        }
        d = &depth[(size_t)v * cfg->image_width + u];
        if (*d == 0.0f || (float)z < *d) {
            *d = (float)z;
        }
    }
}
