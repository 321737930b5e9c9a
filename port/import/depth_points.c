/*
 * Depth images to labelled range points, and the camera mounting they need.
 *
 * Geometry (all in doubles, no libm: see import.h):
 *   optical frame (x right, y down, z forward), pinhole in the core's
 *   convention (tl_ground.c): the centre of pixel u is at u + 0.5, so
 *       X = (u + 0.5 - cx) * Z / fx,  Y = (v + 0.5 - cy) * Z / fy
 *   with cx, cy the config's (tl_camera_info_to_config adds the 0.5 that
 *   separates ROS's convention, pixel centres at whole numbers)
 *   camera body frame (x forward, y left, z up):  (Z, -X, -Y)
 *   vehicle frame: R = Ry(pitch) Rx(roll) applied to the body vector, plus
 *       the camera position (forward, left, height above the wheel plane)
 *   world (ENU): rotate by the pose heading, add the pose.
 * The sines and cosines are the core's tl_sin_q16 / tl_cos_q16 of the
 * binary angles the config and pose hold, so the points agree with the
 * angles the core itself uses, and the bits do not depend on libm.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

static int tl_is_sep(char c)
{
    return c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/* ---- mounting ---------------------------------------------------------- */

static int tl_mount_check(const tl_mount_t *m, const char *what, char *msg, size_t msg_len)
{
    int16_t p = (int16_t)m->pitch, r = (int16_t)m->roll;
    if (m->height_mm < 1 || m->height_mm > 10000) {
        tl_msgf(msg, msg_len, "%s: camera height %d mm is outside 1..10000 mm", what,
                      (int)m->height_mm);
        return TL_ERR_INPUT;
    }
    if (m->forward_mm < -10000 || m->forward_mm > 10000 || m->left_mm < -10000 ||
        m->left_mm > 10000) {
        tl_msgf(msg, msg_len, "%s: camera position is more than 10 m from the vehicle origin",
                      what);
        return TL_ERR_INPUT;
    }
    /* The same limits as tl_config_check (cam_pitch, cam_roll). */
    if (p < -14563 || p > 14563) {
        tl_msgf(msg, msg_len, "%s: pitch %.2f degrees is outside +-80", what,
                      tl_angle_to_deg(m->pitch));
        return TL_ERR_INPUT;
    }
    if (r < -8192 || r > 8192) {
        tl_msgf(msg, msg_len, "%s: roll %.2f degrees is outside +-45", what,
                      tl_angle_to_deg(m->roll));
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_mount_parse(const char *spec, tl_mount_t *m, char *msg, size_t msg_len)
{
    static const char *const keys[5] = {"height", "pitch", "roll", "forward", "left"};
    double val[5] = {0, 0, 0, 0, 0};
    int seen[5] = {0, 0, 0, 0, 0};
    const char *p = spec;
    if (spec == NULL || m == NULL) {
        return TL_ERR_NULL;
    }
    memset(m, 0, sizeof *m);
    while (*p != '\0') {
        const char *eq, *end;
        size_t klen;
        int k;
        while (*p == ',' || *p == ' ') {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        end = p;
        while (*end != '\0' && *end != ',') {
            end++;
        }
        eq = memchr(p, '=', (size_t)(end - p));
        if (eq == NULL) {
            tl_msgf(msg, msg_len, "--mount: '%.*s' is not key=value (keys: height, pitch, "
                          "roll, forward, left)", (int)(end - p), p);
            return TL_ERR_INPUT;
        }
        klen = (size_t)(eq - p);
        for (k = 0; k < 5; k++) {
            if (strlen(keys[k]) == klen && memcmp(keys[k], p, klen) == 0) {
                break;
            }
        }
        if (k == 5) {
            tl_msgf(msg, msg_len, "--mount: unknown key '%.*s' (keys: height, pitch, roll, "
                          "forward, left)", (int)klen, p);
            return TL_ERR_INPUT;
        }
        if (seen[k]) {
            tl_msgf(msg, msg_len, "--mount: %s given twice", keys[k]);
            return TL_ERR_INPUT;
        }
        if (tl_parse_double(eq + 1, (size_t)(end - eq - 1), &val[k]) != TL_OK) {
            tl_msgf(msg, msg_len, "--mount: %s: '%.*s' is not a number", keys[k],
                          (int)(end - eq - 1), eq + 1);
            return TL_ERR_INPUT;
        }
        seen[k] = 1;
        p = end;
    }
    if (!seen[0]) {
        tl_msgf(msg, msg_len, "--mount: height=METRES is required");
        return TL_ERR_INPUT;
    }
    m->height_mm = tl_round_i32(val[0] * 1000.0);
    m->pitch = tl_deg_to_angle(val[1]);
    m->roll = tl_deg_to_angle(val[2]);
    m->forward_mm = tl_round_i32(val[3] * 1000.0);
    m->left_mm = tl_round_i32(val[4] * 1000.0);
    if (val[1] > 80.0 || val[1] < -80.0) {
        tl_msgf(msg, msg_len, "--mount: pitch %g degrees is outside +-80", val[1]);
        return TL_ERR_INPUT;
    }
    if (val[2] > 45.0 || val[2] < -45.0) {
        tl_msgf(msg, msg_len, "--mount: roll %g degrees is outside +-45", val[2]);
        return TL_ERR_INPUT;
    }
    return tl_mount_check(m, "--mount", msg, msg_len);
}

int tl_transform_numbers(const char *spec, const char *what, double v[16], int *count,
                         char *msg, size_t msg_len)
{
    const char *p = spec;
    int n = 0;
    for (;;) {
        const char *end;
        while (*p != '\0' && tl_is_sep(*p)) {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        end = p;
        while (*end != '\0' && !tl_is_sep(*end)) {
            end++;
        }
        if (n == 16) {
            tl_msgf(msg, msg_len, "%s: more than 16 numbers", what);
            return TL_ERR_INPUT;
        }
        if (tl_parse_double(p, (size_t)(end - p), &v[n]) != TL_OK) {
            tl_msgf(msg, msg_len, "%s: number %d '%.*s' is not a number", what, n + 1,
                          (int)(end - p), p);
            return TL_ERR_INPUT;
        }
        n++;
        p = end;
    }
    if (n != 7 && n != 12 && n != 16) {
        tl_msgf(msg, msg_len, "%s: expected 7 numbers (x y z qx qy qz qw), 12 (3x4) "
                      "or 16 (4x4 row-major), got %d", what, n);
        return TL_ERR_INPUT;
    }
    if (n == 16 && !(v[12] == 0.0 && v[13] == 0.0 && v[14] == 0.0 && v[15] == 1.0)) {
        tl_msgf(msg, msg_len, "%s: the last row of a 4x4 matrix must be 0 0 0 1", what);
        return TL_ERR_INPUT;
    }
    *count = n;
    return TL_OK;
}

int tl_transform_parse(const char *spec, tl_mount_t *m, char *msg, size_t msg_len)
{
    double v[16];
    int n = 0, rc;
    uint16_t roll = 0, pitch = 0, yaw = 0;
    double tx, ty, tz;
    int16_t syaw;
    char why[160];
    if (spec == NULL || m == NULL) {
        return TL_ERR_NULL;
    }
    memset(m, 0, sizeof *m);
    rc = tl_transform_numbers(spec, "--transform", v, &n, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    why[0] = '\0';
    if (n == 7) {
        tx = v[0];
        ty = v[1];
        tz = v[2];
        rc = tl_quat_to_rpy(v[3], v[4], v[5], v[6], &roll, &pitch, &yaw);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "--transform: the quaternion (%g, %g, %g, %g) is zero",
                          v[3], v[4], v[5], v[6]);
            return rc;
        }
    } else {
        double r[9];
        int i;
        for (i = 0; i < 3; i++) {
            r[i * 3 + 0] = v[i * 4 + 0];
            r[i * 3 + 1] = v[i * 4 + 1];
            r[i * 3 + 2] = v[i * 4 + 2];
        }
        tx = v[3];
        ty = v[7];
        tz = v[11];
        rc = tl_matrix_to_rpy(r, &roll, &pitch, &yaw, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "--transform: %s", why);
            return rc;
        }
    }
    m->forward_mm = tl_round_i32(tx * 1000.0);
    m->left_mm = tl_round_i32(ty * 1000.0);
    m->height_mm = tl_round_i32(tz * 1000.0);
    m->pitch = pitch;
    m->roll = roll;
    syaw = (int16_t)yaw;
    if (syaw > 910 || syaw < -910) { /* 5 degrees */
        tl_msgf(msg, msg_len, "--transform: camera yaw %.2f degrees: the core models a "
                      "forward-looking camera (yaw 0); is this the optical frame (z forward)? "
                      "give the camera body frame (x forward, y left, z up)",
                      tl_angle_to_deg(yaw));
        return TL_ERR_INPUT;
    }
    rc = tl_mount_check(m, "--transform", msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    if (syaw > 91 || syaw < -91) {
        tl_msgf(msg, msg_len, "--transform: camera yaw %.2f degrees ignored (the core "
                      "models a forward-looking camera)", tl_angle_to_deg(yaw));
    } else if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    return TL_OK;
}

void tl_mount_to_config(const tl_mount_t *m, tl_config_t *cfg)
{
    cfg->cam_forward_mm = m->forward_mm;
    cfg->cam_left_mm = m->left_mm;
    cfg->cam_height_mm = m->height_mm;
    cfg->cam_pitch = m->pitch;
    cfg->cam_roll = m->roll;
}

/* ---- depth images ------------------------------------------------------ */

uint32_t tl_depth_auto_step(const tl_depth_view_t *d, const tl_depth_opts_t *o)
{
    double min_m = o->min_depth_m > 0.0 ? o->min_depth_m : 0.0;
    double max_m = o->max_depth_m > 0.0 ? o->max_depth_m : TL_DEPTH_HARD_MAX_M;
    uint64_t valid = 0;
    uint32_t u, v, s = 1;
    for (v = 0; v < d->height; v++) {
        for (u = 0; u < d->width; u++) {
            double z = tl_depth_at(d, u, v);
            valid += z > 0.0 && z >= min_m && z <= max_m;
        }
    }
    /* The smallest step whose share of the returns fits the budget. */
    while ((uint64_t)s * s * TL_DEPTH_AUTO_BUDGET < valid) {
        s++;
    }
    return s;
}

void tl_depth_opts_default(tl_depth_opts_t *o)
{
    o->step = 0; /* automatic */
    o->min_depth_m = 0.0;
    o->max_depth_m = 0.0;
}

double tl_depth_at(const tl_depth_view_t *d, uint32_t u, uint32_t v)
{
    const uint8_t *p;
    if (u >= d->width || v >= d->height) {
        return 0.0;
    }
    if (d->kind == TL_DEPTH_U16) {
        uint16_t raw;
        p = d->data + (size_t)v * d->stride + (size_t)u * 2u;
        raw = (uint16_t)(d->big_endian ? ((uint32_t)p[0] << 8) | p[1]
                                       : ((uint32_t)p[1] << 8) | p[0]);
        if (raw == 0 || !(d->units_per_metre > 0.0)) {
            return 0.0;
        }
        return (double)raw / d->units_per_metre;
    } else {
        uint8_t b[4];
        uint32_t bits;
        float f;
        p = d->data + (size_t)v * d->stride + (size_t)u * 4u;
        if (d->big_endian) {
            bits = ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
        } else {
            bits = ((uint32_t)p[3] << 24) | ((uint32_t)p[2] << 16) | ((uint32_t)p[1] << 8) | p[0];
        }
        memcpy(b, &bits, 4);
        memcpy(&f, b, 4);
        /* NaN fails every comparison: it lands here as "no depth". */
        if (!(f > 0.0f) || !(f <= (float)TL_DEPTH_HARD_MAX_M)) {
            return 0.0;
        }
        return (double)f;
    }
}

uint32_t tl_depth_max_points(uint32_t w, uint32_t h, uint32_t step)
{
    uint32_t s = step == 0 ? 1u : step;
    uint32_t off = s / 2u;
    uint32_t nu = w > off ? (w - off + s - 1u) / s : 0u;
    uint32_t nv = h > off ? (h - off + s - 1u) / s : 0u;
    return nu * nv;
}

void tl_cam_world_init(tl_cam_world_t *xf, const tl_config_t *cfg, const tl_pose_t *pose)
{
    xf->sp = (double)tl_sin_q16(cfg->cam_pitch) / 65536.0;
    xf->cp = (double)tl_cos_q16(cfg->cam_pitch) / 65536.0;
    xf->sr = (double)tl_sin_q16(cfg->cam_roll) / 65536.0;
    xf->cr = (double)tl_cos_q16(cfg->cam_roll) / 65536.0;
    xf->sh = (double)tl_sin_q16(pose->heading) / 65536.0;
    xf->ch = (double)tl_cos_q16(pose->heading) / 65536.0;
    xf->fwd = cfg->cam_forward_mm;
    xf->left = cfg->cam_left_mm;
    xf->height = cfg->cam_height_mm;
    xf->pose = *pose;
}

void tl_cam_world_point(const tl_cam_world_t *xf, double ox, double oy, double zmm,
                        tl_point_t *pt)
{
    double bx, by, bz, rx, ry, rz, px, py, pz;
    bx = zmm;
    by = -ox;
    bz = -oy;
    /* Roll about x, then pitch about y. */
    rx = bx;
    ry = xf->cr * by - xf->sr * bz;
    rz = xf->sr * by + xf->cr * bz;
    px = xf->cp * rx + xf->sp * rz;
    py = ry;
    pz = -xf->sp * rx + xf->cp * rz;
    px += (double)xf->fwd;
    py += (double)xf->left;
    pz += (double)xf->height;
    memset(pt, 0, sizeof *pt);
    pt->x_mm = tl_round_i32((double)xf->pose.x_mm + (xf->ch * px - xf->sh * py));
    pt->y_mm = tl_round_i32((double)xf->pose.y_mm + (xf->sh * px + xf->ch * py));
    pt->z_mm = tl_round_i32((double)xf->pose.z_mm + pz);
    pt->label = TL_LABEL_NONE;
}

int tl_depth_to_points(const tl_depth_view_t *d, const tl_config_t *cfg, const tl_pose_t *pose,
                       const tl_depth_opts_t *opts, tl_labeler_t *lab, tl_point_t *pts,
                       uint32_t max_pts, uint32_t *n, char *msg, size_t msg_len)
{
    double fx, fy, cx, cy;
    double min_m, max_m;
    uint32_t step, off, u, v, count = 0;
    tl_cam_world_t xf;
    if (d == NULL || cfg == NULL || pose == NULL || opts == NULL || pts == NULL || n == NULL ||
        d->data == NULL) {
        tl_msgf(msg, msg_len, "depth_to_points: NULL argument");
        return TL_ERR_NULL;
    }
    *n = 0;
    if (d->width != cfg->image_width || d->height != cfg->image_height) {
        tl_msgf(msg, msg_len, "depth image is %ux%u, the camera's images are %ux%u",
                      (unsigned)d->width, (unsigned)d->height, (unsigned)cfg->image_width,
                      (unsigned)cfg->image_height);
        return TL_ERR_IMAGE_SIZE;
    }
    if (d->kind > TL_DEPTH_F32 || d->stride < d->width * (d->kind == TL_DEPTH_U16 ? 2u : 4u)) {
        tl_msgf(msg, msg_len, "depth image layout is invalid (kind %u, stride %u)",
                      (unsigned)d->kind, (unsigned)d->stride);
        return TL_ERR_STRIDE;
    }
    step = opts->step == 0 ? tl_depth_auto_step(d, opts) : opts->step;
    off = step / 2u;
    if (tl_depth_max_points(d->width, d->height, step) > max_pts) {
        tl_msgf(msg, msg_len, "point buffer too small");
        return TL_ERR_INPUT;
    }
    fx = (double)cfg->fx_milli / 1000.0;
    fy = (double)cfg->fy_milli / 1000.0;
    cx = (double)cfg->cx_milli / 1000.0;
    cy = (double)cfg->cy_milli / 1000.0;
    tl_cam_world_init(&xf, cfg, pose);
    min_m = opts->min_depth_m > 0.0 ? opts->min_depth_m : 0.0;
    max_m = opts->max_depth_m > 0.0 ? opts->max_depth_m : TL_DEPTH_HARD_MAX_M;

    for (v = off; v < d->height; v += step) {
        for (u = off; u < d->width; u += step) {
            double z = tl_depth_at(d, u, v);
            double zmm, ox, oy;
            tl_point_t *pt;
            if (z <= 0.0 || z < min_m || z > max_m) {
                continue;
            }
            zmm = z * 1000.0;
            /* Multiply before dividing: exact whenever the result is a
             * whole number of millimetres. */
            ox = ((double)u + 0.5 - cx) * zmm / fx;
            oy = ((double)v + 0.5 - cy) * zmm / fy;
            pt = &pts[count++];
            tl_cam_world_point(&xf, ox, oy, zmm, pt);
            pt->u = (uint16_t)u;
            pt->v = (uint16_t)v;
        }
    }
    *n = count;
    return tl_import_label(lab, cfg, pose, pts, count, msg, msg_len);
}

uint32_t tl_import_patch(uint32_t width, tl_point_t *pts, uint32_t count)
{
    uint32_t vmin = UINT32_MAX, vmax = 0, i, k = 1;
    uint64_t area;
    if (count == 0 || pts == NULL) {
        return 0;
    }
    for (i = 0; i < count; i++) {
        vmin = pts[i].v < vmin ? pts[i].v : vmin;
        vmax = pts[i].v > vmax ? pts[i].v : vmax;
    }
    /* The smallest k with k^2 >= area / count - k, i.e. sqrt rounded. */
    area = (uint64_t)width * (vmax - vmin + 1u);
    while (k < 255u && ((uint64_t)k * k + k) * count < area) {
        k++;
    }
    for (i = 0; i < count; i++) {
        pts[i].patch = (uint8_t)k;
    }
    return k;
}

int tl_import_label(tl_labeler_t *lab, const tl_config_t *cfg, const tl_pose_t *pose,
                    tl_point_t *pts, uint32_t count, char *msg, size_t msg_len)
{
    (void)tl_import_patch(cfg->image_width, pts, count);
    if (lab != NULL && count > 0) {
        int rc = tl_label_points(lab, cfg, pose, pts, count);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "tl_label_points failed: %s", tl_strerror(rc));
            return rc;
        }
    }
    return TL_OK;
}
