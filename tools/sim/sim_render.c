/*
 * Rendering: one ray per pixel through the core's pinhole model, cast into
 * the ground plane z = 0, a distant backdrop ring, the sky, and the
 * obstacles. Obstacles are rasterised inside their projected bounding boxes
 * into a depth buffer, so a pixel only tests the few obstacles that can
 * cover it. Mesh fences are a translucent layer on top: their coverage of a
 * pixel is the box-filtered strand pattern, so a far fence turns into an
 * orange haze over what lies behind it, as a camera sees it.
 */
#include "sim_internal.h"

#include <string.h>

#define TL_SIM_NEAR 0.05            /* m: nothing closer than this to the lens */
#define TL_SIM_CULL_DIST 80.0       /* m: obstacles farther are not drawn */
#define TL_SIM_FAR 1e30

/* Mesh of orange plastic safety fence: a diamond lattice of strands. */
#define TL_SIM_MESH_ALONG 0.09      /* m between strands along the fence */
#define TL_SIM_MESH_UP 0.045        /* m between strands vertically */
#define TL_SIM_MESH_DUTY 0.24       /* share of a period a strand covers */
#define TL_SIM_MESH_BAND 0.025      /* m: solid selvage along the top */

static double tl_sim_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double tl_sim_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

void tl_sim_frame_camera(const tl_sim_world_t *w, uint32_t k, tl_sim_camera_t *cam)
{
    tl_sim_vpose_t p;
    double dp, dr;
    tl_sim_true_pose(w, k, &p);
    tl_sim_wobble(w, k, &dp, &dr);
    tl_sim_camera_at(w, &p, dp, dr, cam);
}

void tl_sim_camera_at(const tl_sim_world_t *w, const tl_sim_vpose_t *pose, double dpitch,
                      double droll, tl_sim_camera_t *cam)
{
    const tl_config_t *cfg = &w->cfg;
    tl_sim_vpose_t p = *pose;
    double pitch, roll, cp, sp, cr, sr, ch, sh;
    double rv[3], dv[3], fv[3];
    double fwd = (double)cfg->cam_forward_mm * 0.001, left = (double)cfg->cam_left_mm * 0.001;
    pitch = (double)(int16_t)cfg->cam_pitch * (1.0 / 65536.0) + dpitch;
    roll = (double)(int16_t)cfg->cam_roll * (1.0 / 65536.0) + droll;
    cp = tl_sim_cos(pitch);
    sp = tl_sim_sin(pitch);
    cr = tl_sim_cos(roll);
    sr = tl_sim_sin(roll);
    /* Camera axes in the vehicle frame, as in the core's tl_ground.c: roll
     * about the forward axis, then pitch (down positive). */
    rv[0] = -sr * sp; rv[1] = -cr; rv[2] = -sr * cp;
    dv[0] = -cr * sp; dv[1] = sr;  dv[2] = -cr * cp;
    fv[0] = cp;       fv[1] = 0.0; fv[2] = -sp;
    ch = tl_sim_cos(p.h);
    sh = tl_sim_sin(p.h);
    cam->right[0] = rv[0] * ch - rv[1] * sh;
    cam->right[1] = rv[0] * sh + rv[1] * ch;
    cam->right[2] = rv[2];
    cam->down[0] = dv[0] * ch - dv[1] * sh;
    cam->down[1] = dv[0] * sh + dv[1] * ch;
    cam->down[2] = dv[2];
    cam->fwd[0] = fv[0] * ch - fv[1] * sh;
    cam->fwd[1] = fv[0] * sh + fv[1] * ch;
    cam->fwd[2] = fv[2];
    cam->pos[0] = p.x + fwd * ch - left * sh;
    cam->pos[1] = p.y + fwd * sh + left * ch;
    cam->pos[2] = (double)cfg->cam_height_mm * 0.001;
    cam->fx = (double)cfg->fx_milli * 0.001;
    cam->fy = (double)cfg->fy_milli * 0.001;
    cam->cx = (double)cfg->cx_milli * 0.001;
    cam->cy = (double)cfg->cy_milli * 0.001;
    cam->w = cfg->image_width;
    cam->h = cfg->image_height;
}

void tl_sim_pixel_ray(const tl_sim_camera_t *cam, double u, double v, double d[3])
{
    double a = (u + 0.5 - cam->cx) / cam->fx, b = (v + 0.5 - cam->cy) / cam->fy;
    int i;
    for (i = 0; i < 3; i++) {
        d[i] = cam->fwd[i] + cam->right[i] * a + cam->down[i] * b;
    }
}

/* ---- intersections (t is the ray parameter: camera depth) ---------------- */

static double tl_sim_hit_ellipsoid(const tl_sim_obstacle_t *ob, const double o[3], const double d[3])
{
    double ir = 1.0 / ob->r, iz = 1.0 / ob->rz;
    double ox = (o[0] - ob->x) * ir, oy = (o[1] - ob->y) * ir, oz = (o[2] - ob->z) * iz;
    double dx = d[0] * ir, dy = d[1] * ir, dz = d[2] * iz;
    double a = dx * dx + dy * dy + dz * dz, b = ox * dx + oy * dy + oz * dz;
    double c = ox * ox + oy * oy + oz * oz - 1.0, disc = b * b - a * c, sq, t;
    if (disc < 0.0) {
        return -1.0;
    }
    sq = sqrt(disc);
    t = (-b - sq) / a;
    if (t <= TL_SIM_NEAR) {
        t = (-b + sq) / a;
        return t > TL_SIM_NEAR ? t : -1.0;
    }
    if (ob->material == TL_SIM_MAT_BUSH || ob->material == TL_SIM_MAT_CANOPY) {
        /* Foliage has no smooth outline: where the view grazes the blob,
         * leaf clusters (noise) leave gaps the ray passes through. */
        double px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
        double cosv = -(px * dx + py * dy + pz * dz) / sqrt(a);
        if (cosv < 0.5) {
            double n = tl_sim_vnoise3(ob->tex_seed ^ 0x99u, (o[0] + t * d[0]) / 0.09,
                                      (o[1] + t * d[1]) / 0.09, (o[2] + t * d[2]) / 0.09);
            if (0.5 + 0.5 * n > 2.0 * cosv) {
                return -1.0;
            }
        }
    }
    return t;
}

static double tl_sim_hit_cylinder(const tl_sim_obstacle_t *ob, const double o[3], const double d[3])
{
    double ox = o[0] - ob->x, oy = o[1] - ob->y;
    double a = d[0] * d[0] + d[1] * d[1], b = ox * d[0] + oy * d[1];
    double c = ox * ox + oy * oy - ob->r * ob->r, disc = b * b - a * c;
    if (a > 0.0 && disc >= 0.0) {
        double t = (-b - sqrt(disc)) / a, z = o[2] + t * d[2];
        if (t > TL_SIM_NEAR && z >= 0.0 && z <= ob->h) {
            return t;
        }
    }
    /* The top, seen from above. */
    if (d[2] < 0.0 && o[2] > ob->h) {
        double t = (ob->h - o[2]) / d[2];
        double x = ox + t * d[0], y = oy + t * d[1];
        if (t > TL_SIM_NEAR && x * x + y * y <= ob->r * ob->r) {
            return t;
        }
    }
    return -1.0;
}

static double tl_sim_hit_box(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
                             int *axis)
{
    double rx = o[0] - ob->x, ry = o[1] - ob->y;
    double lo[3], ld[3], lim_lo[3], lim_hi[3], tn = -TL_SIM_FAR, tf = TL_SIM_FAR;
    int i, ax = 0;
    lo[0] = rx * ob->c + ry * ob->s;
    lo[1] = -rx * ob->s + ry * ob->c;
    lo[2] = o[2];
    ld[0] = d[0] * ob->c + d[1] * ob->s;
    ld[1] = -d[0] * ob->s + d[1] * ob->c;
    ld[2] = d[2];
    lim_lo[0] = -ob->hl; lim_hi[0] = ob->hl;
    lim_lo[1] = -ob->hw; lim_hi[1] = ob->hw;
    lim_lo[2] = 0.0;     lim_hi[2] = ob->h;
    for (i = 0; i < 3; i++) {
        if (ld[i] == 0.0) {
            if (lo[i] < lim_lo[i] || lo[i] > lim_hi[i]) {
                return -1.0;
            }
        } else {
            double t1 = (lim_lo[i] - lo[i]) / ld[i], t2 = (lim_hi[i] - lo[i]) / ld[i];
            if (t1 > t2) {
                double tmp = t1;
                t1 = t2;
                t2 = tmp;
            }
            if (t1 > tn) {
                tn = t1;
                ax = i;
            }
            tf = t2 < tf ? t2 : tf;
        }
    }
    if (tn > tf || tn <= TL_SIM_NEAR) {
        return -1.0;
    }
    if (axis != NULL) {
        *axis = ax;
    }
    return tn;
}

/* Box filter of a square wave of period 1 and duty TL_SIM_MESH_DUTY over
 * [x - fw/2, x + fw/2]: the share of a pixel footprint a strand family
 * covers. */
static double tl_sim_strand_integral(double x)
{
    double fl = (double)tl_sim_floor(x), fr = x - fl;
    return fl * TL_SIM_MESH_DUTY + (fr < TL_SIM_MESH_DUTY ? fr : TL_SIM_MESH_DUTY);
}

static double tl_sim_strand_cover(double x, double fw)
{
    if (fw < 1e-6) {
        double fr = x - (double)tl_sim_floor(x);
        return fr < TL_SIM_MESH_DUTY ? 1.0 : 0.0;
    }
    return (tl_sim_strand_integral(x + 0.5 * fw) - tl_sim_strand_integral(x - 0.5 * fw)) / fw;
}

/* Fence plane hit within its rectangle; *cover gets the mesh coverage of a
 * pixel of footprint foot_per_t * t. */
static double tl_sim_hit_fence(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
                               double foot_per_t, double *cover)
{
    double nx = -ob->s, ny = ob->c, den = d[0] * nx + d[1] * ny, t, qx, qy, z, along, dl, foot;
    double ua, uz, fa, fz, c1, c2, cosi;
    if (den > -1e-12 && den < 1e-12) {
        return -1.0;
    }
    t = ((ob->x - o[0]) * nx + (ob->y - o[1]) * ny) / den;
    if (t <= TL_SIM_NEAR) {
        return -1.0;
    }
    qx = o[0] + t * d[0];
    qy = o[1] + t * d[1];
    z = o[2] + t * d[2];
    along = (qx - ob->x) * ob->c + (qy - ob->y) * ob->s;
    if (along < 0.0 || along > ob->len || z < 0.0 || z > ob->h) {
        return -1.0;
    }
    dl = sqrt(tl_sim_dot(d, d));
    foot = foot_per_t * t;
    cosi = (den < 0.0 ? -den : den) / dl;
    cosi = cosi < 0.15 ? 0.15 : cosi;
    if (z > ob->h - TL_SIM_MESH_BAND) {
        *cover = 1.0;
        return t;
    }
    /* Diamond lattice: two strand families along (along/A +- z/U). */
    ua = along / TL_SIM_MESH_ALONG;
    uz = z / TL_SIM_MESH_UP;
    fa = foot / cosi / TL_SIM_MESH_ALONG;
    fz = foot / TL_SIM_MESH_UP;
    c1 = tl_sim_strand_cover(ua + uz, fa + fz);
    c2 = tl_sim_strand_cover(ua - uz, fa + fz);
    *cover = 1.0 - (1.0 - c1) * (1.0 - c2);
    return t;
}

static double tl_sim_hit(const tl_sim_obstacle_t *ob, const double o[3], const double d[3])
{
    switch (ob->kind) {
    case TL_SIM_OB_ELLIPSOID: return tl_sim_hit_ellipsoid(ob, o, d);
    case TL_SIM_OB_CYLINDER: return tl_sim_hit_cylinder(ob, o, d);
    case TL_SIM_OB_BOX: return tl_sim_hit_box(ob, o, d, NULL);
    default: return -1.0;
    }
}

/* Outward normal at hit point q (for shading). */
static void tl_sim_normal(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
                          const double q[3], double n[3])
{
    double l;
    n[0] = 0.0;
    n[1] = 0.0;
    n[2] = 1.0;
    switch (ob->kind) {
    case TL_SIM_OB_ELLIPSOID:
        n[0] = (q[0] - ob->x) / (ob->r * ob->r);
        n[1] = (q[1] - ob->y) / (ob->r * ob->r);
        n[2] = (q[2] - ob->z) / (ob->rz * ob->rz);
        break;
    case TL_SIM_OB_CYLINDER:
        if (q[2] < ob->h - 1e-6) {
            n[0] = q[0] - ob->x;
            n[1] = q[1] - ob->y;
            n[2] = 0.0;
        }
        break;
    case TL_SIM_OB_BOX: {
        int ax = 2;
        (void)tl_sim_hit_box(ob, o, d, &ax);
        if (ax < 2) {
            double lx = (q[0] - ob->x) * ob->c + (q[1] - ob->y) * ob->s;
            double ly = -(q[0] - ob->x) * ob->s + (q[1] - ob->y) * ob->c;
            double sx = ax == 0 ? (lx < 0.0 ? -1.0 : 1.0) : 0.0;
            double sy = ax == 1 ? (ly < 0.0 ? -1.0 : 1.0) : 0.0;
            n[0] = sx * ob->c - sy * ob->s;
            n[1] = sx * ob->s + sy * ob->c;
            n[2] = 0.0;
        }
        break;
    }
    default:
        n[0] = -ob->s;
        n[1] = ob->c;
        n[2] = 0.0;
        break;
    }
    l = sqrt(tl_sim_dot(n, n));
    if (l > 0.0) {
        n[0] /= l;
        n[1] /= l;
        n[2] /= l;
    }
}

/* ---- appearance ---------------------------------------------------------- */

static double tl_sim_lod(double scale, double foot)
{
    return scale / (scale + foot);
}

/* Colour of material m at (x, y, z) (texture coordinates; solid selects 3D
 * noise) seen with a pixel footprint of foot metres. */
static void tl_sim_texture(const tl_sim_material_t *m, uint64_t seed, double x, double y, double z,
                           int solid, double foot, double lateral, double out[3])
{
    double xs = 1.0 / m->xy_stretch, zs = 1.0 / m->z_stretch, b = 1.0, s, hv, n;
#define TL_SIM_N(sd, sc, sxy, sz)                                                              \
    (solid ? tl_sim_vnoise3((sd), x * (sxy) / (sc), y * (sxy) / (sc), z * (sz) / (sc))       \
           : tl_sim_vnoise2((sd), x * (sxy) / (sc), y * (sxy) / (sc)))
    b += m->coarse_amp * TL_SIM_N(seed ^ 0x11u, m->coarse_scale, 1.0, 1.0);
    b += m->fine_amp * tl_sim_lod(m->fine_scale, foot) *
         TL_SIM_N(seed ^ 0x22u, m->fine_scale, xs, zs);
    s = m->speckle_scale;
    if (solid) {
        n = tl_sim_cell3(seed ^ 0x33u, x * xs / s, y * xs / s, z * zs / s);
    } else {
        n = tl_sim_cell2(seed ^ 0x33u, x / s, y / s);
    }
    b += m->speckle_amp * tl_sim_lod(s, foot) * n;
    if (m->stripe_amp > 0.0) {
        double st = tl_sim_clamp(4.0 * tl_sim_sin(lateral / (2.0 * m->stripe_width)), -1.0, 1.0);
        b += m->stripe_amp * st * tl_sim_lod(m->stripe_width, foot);
    }
    if (m->dark_frac > 0.0) {
        /* Gaps between leaf clusters; far away they average to a darker
         * mean rather than vanishing. */
        double gs = 3.0 * s, lg = tl_sim_lod(gs, foot);
        double g = TL_SIM_N(seed ^ 0x44u, gs, 1.0, 1.0);
        double gap = tl_sim_clamp((-1.0 + 1.4 * m->dark_frac - g) * 5.0 + 0.5, 0.0, 1.0);
        b *= 1.0 - 0.65 * (lg * gap + (1.0 - lg) * 0.5 * m->dark_frac);
    }
    hv = m->hue_amp * TL_SIM_N(seed ^ 0x55u, m->hue_scale, 1.0, 1.0);
#undef TL_SIM_N
    out[0] = m->rgb[0] * b * (1.0 + hv);
    out[1] = m->rgb[1] * b * (1.0 + 0.2 * hv);
    out[2] = m->rgb[2] * b * (1.0 - hv);
}

static double tl_sim_cloud_shade(const tl_sim_world_t *w, double x, double y, double t)
{
    const tl_sim_light_t *L = &w->light;
    double s = 1.0 / L->cloud_scale;
    double n = tl_sim_vnoise2(w->wseed ^ 0xC10Du, (x - L->wind_x * t) * s, (y - L->wind_y * t) * s);
    double shadow = tl_sim_clamp((n - (0.35 - L->cloud_cover)) * 3.0, 0.0, 1.0);
    return 1.0 - L->cloud_shadow * shadow;
}

static void tl_sim_sky(const tl_sim_world_t *w, const tl_sim_camera_t *cam, const double d[3],
                       double t, double rgb[3])
{
    const tl_sim_light_t *L = &w->light;
    double len = sqrt(tl_sim_dot(d, d)), e = d[2] / len, g, c = 0.0, n = 0.0;
    int i;
    e = e < 0.0 ? 0.0 : e;
    g = sqrt(e);
    if (d[2] > 1e-4) {
        /* Clouds on a layer 1 km up, drifting with the wind. */
        double k = 1000.0 / d[2];
        double cx = cam->pos[0] + d[0] * k - L->wind_x * 8.0 * t;
        double cy = cam->pos[1] + d[1] * k - L->wind_y * 8.0 * t;
        n = 0.6 * tl_sim_vnoise2(w->wseed ^ 0xC1u, cx / 900.0, cy / 900.0) +
            0.3 * tl_sim_vnoise2(w->wseed ^ 0xC2u, cx / 300.0, cy / 300.0) +
            0.1 * tl_sim_vnoise2(w->wseed ^ 0xC3u, cx / 90.0, cy / 90.0);
        c = tl_sim_clamp((n - (0.3 - L->cloud_cover)) * 2.5, 0.0, 1.0) * tl_sim_clamp(e * 6.0, 0.0, 1.0);
    }
    for (i = 0; i < 3; i++) {
        double s = L->sky_horizon[i] + (L->sky_zenith[i] - L->sky_horizon[i]) * g;
        double cl = L->cloud_rgb[i] * (0.88 + 0.12 * n);
        rgb[i] = s + (cl - s) * c;
    }
}

static double tl_sim_backdrop_height(const tl_sim_world_t *w, double ux, double uy)
{
    const tl_sim_backdrop_t *b = &w->backdrop;
    double qx = ux * b->dist / b->scale, qy = uy * b->dist / b->scale;
    double n = 0.65 * tl_sim_vnoise2(w->wseed ^ 0xBDu, qx, qy) +
               0.35 * tl_sim_vnoise2(w->wseed ^ 0xBEu, qx * 4.0, qy * 4.0);
    double h;
    if (n < -b->gap) {
        return 0.0;
    }
    h = b->base + b->amp * n;
    return h > 0.0 ? h : 0.0;
}

static void tl_sim_haze(const tl_sim_world_t *w, double range, double rgb[3])
{
    double f = range / (range + w->light.haze_dist);
    int i;
    for (i = 0; i < 3; i++) {
        rgb[i] += (w->light.haze_rgb[i] - rgb[i]) * f;
    }
}

/* ---- culling ------------------------------------------------------------- */

/* Projected bounding box of obstacle ob, or 0 when it cannot be seen. The
 * bounding prism (n footprint corners at two heights) is clipped against
 * the near plane, so an obstacle beside or partly behind the camera only
 * covers the image edge it really reaches. */
static int tl_sim_bbox(const tl_sim_obstacle_t *ob, const tl_sim_camera_t *cam, int32_t box[4])
{
    double px[4], py[4], cz[8][3], u0 = TL_SIM_FAR, v0 = TL_SIM_FAR, u1 = -TL_SIM_FAR;
    double v1 = -TL_SIM_FAR, lim = 1e6;
    double dx = ob->bx - cam->pos[0], dy = ob->by - cam->pos[1];
    int n, i, e, seen = 0;
    if (sqrt(dx * dx + dy * dy) - ob->br > TL_SIM_CULL_DIST) {
        return 0;
    }
    if (ob->kind == TL_SIM_OB_FENCE) {
        px[0] = ob->x;  py[0] = ob->y;
        px[1] = ob->x1; py[1] = ob->y1;
        n = 2;
    } else if (ob->kind == TL_SIM_OB_BOX) {
        for (i = 0; i < 4; i++) {
            /* Corners in ring order. */
            double a = (i == 1 || i == 2) ? ob->hl : -ob->hl, b = (i >= 2) ? ob->hw : -ob->hw;
            px[i] = ob->x + a * ob->c - b * ob->s;
            py[i] = ob->y + a * ob->s + b * ob->c;
        }
        n = 4;
    } else {
        for (i = 0; i < 4; i++) {
            px[i] = ob->bx + ((i == 1 || i == 2) ? ob->br : -ob->br);
            py[i] = ob->by + ((i >= 2) ? ob->br : -ob->br);
        }
        n = 4;
    }
    /* Camera coordinates (X right, Y down, Z forward) of the corners. */
    for (i = 0; i < 2 * n; i++) {
        double p[3];
        p[0] = px[i % n] - cam->pos[0];
        p[1] = py[i % n] - cam->pos[1];
        p[2] = (i < n ? ob->bz0 : ob->bz1) - cam->pos[2];
        cz[i][0] = tl_sim_dot(p, cam->right);
        cz[i][1] = tl_sim_dot(p, cam->down);
        cz[i][2] = tl_sim_dot(p, cam->fwd);
    }
    /* Points to project: corners in front, and where edges cross the near
     * plane. Edges: the footprint ring at both heights, and the uprights. */
    for (e = -(2 * n); e < 3 * n; e++) {
        double X, Y, Z;
        if (e < 0) {
            i = e + 2 * n;
            if (cz[i][2] < TL_SIM_NEAR) {
                continue;
            }
            X = cz[i][0];
            Y = cz[i][1];
            Z = cz[i][2];
        } else {
            int a, b;
            double t;
            if (e < 2 * n) {
                int lvl = e / n, j = e % n;
                if (n == 2 && j == 1) {
                    continue;   /* a 2-corner ring has one edge */
                }
                a = lvl * n + j;
                b = lvl * n + (j + 1) % n;
            } else {
                a = e - 2 * n;
                b = a + n;
            }
            if ((cz[a][2] < TL_SIM_NEAR) == (cz[b][2] < TL_SIM_NEAR)) {
                continue;
            }
            t = (TL_SIM_NEAR - cz[a][2]) / (cz[b][2] - cz[a][2]);
            X = cz[a][0] + t * (cz[b][0] - cz[a][0]);
            Y = cz[a][1] + t * (cz[b][1] - cz[a][1]);
            Z = TL_SIM_NEAR;
        }
        {
            double u = cam->cx + cam->fx * X / Z - 0.5, v = cam->cy + cam->fy * Y / Z - 0.5;
            u0 = u < u0 ? u : u0;
            u1 = u > u1 ? u : u1;
            v0 = v < v0 ? v : v0;
            v1 = v > v1 ? v : v1;
            seen = 1;
        }
    }
    if (!seen) {
        return 0;
    }
    u0 = tl_sim_clamp(u0, -lim, lim);
    u1 = tl_sim_clamp(u1, -lim, lim);
    v0 = tl_sim_clamp(v0, -lim, lim);
    v1 = tl_sim_clamp(v1, -lim, lim);
    box[0] = (int32_t)tl_sim_floor(u0) - 1;
    box[1] = (int32_t)tl_sim_floor(v0) - 1;
    box[2] = (int32_t)tl_sim_floor(u1) + 2;
    box[3] = (int32_t)tl_sim_floor(v1) + 2;
    box[0] = box[0] < 0 ? 0 : box[0];
    box[1] = box[1] < 0 ? 0 : box[1];
    box[2] = box[2] >= (int32_t)cam->w ? (int32_t)cam->w - 1 : box[2];
    box[3] = box[3] >= (int32_t)cam->h ? (int32_t)cam->h - 1 : box[3];
    return box[0] <= box[2] && box[1] <= box[3];
}

/* ---- the image ----------------------------------------------------------- */

static uint8_t tl_sim_u8(double v)
{
    v = tl_sim_clamp(v, 0.0, 255.0);
    return (uint8_t)(int32_t)(v + 0.5);
}

static void tl_sim_shade_obstacle(const tl_sim_world_t *w, const tl_sim_obstacle_t *ob,
                                  const double o[3], const double d[3], const double q[3],
                                  double foot, double t, double rgb[3])
{
    const tl_sim_light_t *L = &w->light;
    double n[3], ndl, lit, lg = L->ambient + L->diffuse * L->sun[2], tx, ty, tz;
    int i;
    tl_sim_normal(ob, o, d, q, n);
    ndl = tl_sim_dot(n, L->sun);
    if (ob->kind == TL_SIM_OB_FENCE) {
        ndl = ndl < 0.0 ? -ndl : ndl;
    } else if (ob->material == TL_SIM_MAT_BUSH || ob->material == TL_SIM_MAT_CANOPY) {
        ndl = (ndl + 0.5) / 1.5;    /* light scatters through foliage */
    }
    ndl = ndl < 0.0 ? 0.0 : ndl;
    lit = (L->ambient + L->diffuse * ndl) / lg;
    /* Texture coordinates in the obstacle's own frame (a box's along its
     * length, so plywood grain follows the panel). */
    tx = q[0] - ob->x;
    ty = q[1] - ob->y;
    tz = q[2];
    if (ob->kind == TL_SIM_OB_BOX) {
        double a = tx * ob->c + ty * ob->s, b = -tx * ob->s + ty * ob->c;
        tx = a;
        ty = b;
    }
    tl_sim_texture(&w->mat[ob->material], ob->tex_seed, tx, ty, tz, 1, foot, 0.0, rgb);
    lit *= tl_sim_cloud_shade(w, q[0], q[1], t);
    for (i = 0; i < 3; i++) {
        rgb[i] *= ob->tint[i] * lit;
    }
}

void tl_sim_render_image(const tl_sim_world_t *w, uint32_t k, const tl_sim_camera_t *cam,
                         tl_sim_frame_t *f)
{
    tl_sim_scratch_t *s = f->scratch;
    const uint32_t W = cam->w, H = cam->h;
    const double t = (double)k * ((double)TL_SIM_FRAME_PERIOD_NS * 1e-9);
    const double *o = cam->pos;
    const tl_sim_light_t *L = &w->light;
    double gain, tint, vig_norm;
    uint32_t u, v, i, nvis = 0;

    /* Pass 1: ground, backdrop or sky. */
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            size_t idx = (size_t)v * W + u;
            double d[3], hxy;
            tl_sim_pixel_ray(cam, (double)u, (double)v, d);
            s->fence_id[idx] = TL_SIM_NO_FENCE;
            s->fence_depth[idx] = TL_SIM_FAR;
            s->fence_cover[idx] = 0.0;
            s->surf[idx] = TL_SIM_SURF_SKY;
            s->depth[idx] = 0.0;
            hxy = sqrt(d[0] * d[0] + d[1] * d[1]);
            if (d[2] < -1e-9) {
                double tg = -o[2] / d[2];
                s->surf[idx] = TL_SIM_SURF_GROUND;
                s->depth[idx] = tg;
                if (tg * hxy <= w->backdrop.dist) {
                    continue;
                }
            }
            if (hxy > 1e-9 && w->backdrop.base + w->backdrop.amp > 0.0) {
                double tb = w->backdrop.dist / hxy, zb = o[2] + d[2] * tb;
                if (zb >= 0.0 && zb <= tl_sim_backdrop_height(w, d[0] / hxy, d[1] / hxy)) {
                    s->surf[idx] = TL_SIM_SURF_BACKDROP;
                    s->depth[idx] = tb;
                }
            }
        }
    }

    /* Pass 2: opaque obstacles into the depth buffer, then fences. */
    for (i = 0; i < w->n_obs; i++) {
        if (tl_sim_bbox(&w->obs[i], cam, &s->bbox[4u * nvis])) {
            s->visible[nvis++] = i;
        }
    }
    for (i = 0; i < nvis; i++) {
        const tl_sim_obstacle_t *ob = &w->obs[s->visible[i]];
        const int32_t *b = &s->bbox[4u * i];
        int32_t uu, vv;
        if (ob->kind == TL_SIM_OB_FENCE) {
            continue;
        }
        for (vv = b[1]; vv <= b[3]; vv++) {
            for (uu = b[0]; uu <= b[2]; uu++) {
                size_t idx = (size_t)vv * W + (size_t)uu;
                double d[3], th;
                tl_sim_pixel_ray(cam, (double)uu, (double)vv, d);
                th = tl_sim_hit(ob, o, d);
                if (th > 0.0 && (s->surf[idx] == TL_SIM_SURF_SKY || th < s->depth[idx])) {
                    s->depth[idx] = th;
                    s->surf[idx] = TL_SIM_SURF_OBSTACLE + s->visible[i];
                }
            }
        }
    }
    for (i = 0; i < nvis; i++) {
        const tl_sim_obstacle_t *ob = &w->obs[s->visible[i]];
        const int32_t *b = &s->bbox[4u * i];
        int32_t uu, vv;
        if (ob->kind != TL_SIM_OB_FENCE) {
            continue;
        }
        for (vv = b[1]; vv <= b[3]; vv++) {
            for (uu = b[0]; uu <= b[2]; uu++) {
                size_t idx = (size_t)vv * W + (size_t)uu;
                double d[3], th, cover = 0.0, foot_per_t;
                tl_sim_pixel_ray(cam, (double)uu, (double)vv, d);
                foot_per_t = sqrt(tl_sim_dot(d, d)) / cam->fx;
                th = tl_sim_hit_fence(ob, o, d, foot_per_t, &cover);
                if (th > 0.0 && th < s->fence_depth[idx] &&
                    (s->surf[idx] == TL_SIM_SURF_SKY || th < s->depth[idx])) {
                    s->fence_depth[idx] = th;
                    s->fence_cover[idx] = cover;
                    s->fence_id[idx] = s->visible[i];
                }
            }
        }
    }

    /* Pass 3: shade, light, sensor. */
    gain = 1.0 + L->gain_amp * tl_sim_sin(t / L->gain_period + L->gain_phase);
    tint = L->tint_amp * tl_sim_sin(t / L->tint_period + L->tint_phase);
    vig_norm = 1.0 / (cam->cx * cam->cx + cam->cy * cam->cy);
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            size_t idx = (size_t)v * W + u;
            uint32_t sf = s->surf[idx];
            double d[3], q[3], rgb[3], dl, range, foot, du, dv, vig;
            uint64_t hn;
            uint8_t cls;
            int c;
            tl_sim_pixel_ray(cam, (double)u, (double)v, d);
            dl = sqrt(tl_sim_dot(d, d));
            range = s->depth[idx] * dl;
            foot = range / cam->fx;
            for (c = 0; c < 3; c++) {
                q[c] = o[c] + d[c] * s->depth[idx];
            }
            if (sf == TL_SIM_SURF_SKY) {
                tl_sim_sky(w, cam, d, t, rgb);
                cls = TL_SIM_CLASS_SKY;
            } else if (sf == TL_SIM_SURF_GROUND) {
                double lat, lg = 1.0;
                uint8_t m = tl_sim_ground_material(w, q[0], q[1], &lat);
                /* The ground footprint stretches with the grazing angle. */
                double gfoot = foot * sqrt(range / o[2]);
                tl_sim_texture(&w->mat[m], w->wseed ^ ((uint64_t)m << 40), q[0], q[1], 0.0, 0,
                               gfoot, lat, rgb);
                lg = tl_sim_cloud_shade(w, q[0], q[1], t);
                for (c = 0; c < 3; c++) {
                    rgb[c] *= lg;
                }
                tl_sim_haze(w, range, rgb);
                cls = TL_SIM_CLASS_GROUND;
            } else if (sf == TL_SIM_SURF_BACKDROP) {
                double hxy = sqrt(d[0] * d[0] + d[1] * d[1]);
                double ux = d[0] / hxy * w->backdrop.dist, uy = d[1] / hxy * w->backdrop.dist;
                double n = tl_sim_vnoise3(w->wseed ^ 0xBFu, ux / 1.5, uy / 1.5, q[2] / 1.5);
                double b = (0.85 + 0.2 * n) * (0.8 + 0.2 * q[2] / (w->backdrop.base + w->backdrop.amp));
                for (c = 0; c < 3; c++) {
                    rgb[c] = w->backdrop.rgb[c] * b;
                }
                tl_sim_haze(w, range, rgb);
                cls = TL_SIM_CLASS_OBSTACLE;
            } else {
                tl_sim_shade_obstacle(w, &w->obs[sf - TL_SIM_SURF_OBSTACLE], o, d, q, foot, t, rgb);
                if (range > 25.0) {
                    tl_sim_haze(w, range, rgb);
                }
                cls = TL_SIM_CLASS_OBSTACLE;
            }
            if (s->fence_id[idx] != TL_SIM_NO_FENCE) {
                const tl_sim_obstacle_t *fo = &w->obs[s->fence_id[idx]];
                double fq[3], frgb[3], cov = s->fence_cover[idx];
                for (c = 0; c < 3; c++) {
                    fq[c] = o[c] + d[c] * s->fence_depth[idx];
                }
                tl_sim_shade_obstacle(w, fo, o, d, fq, s->fence_depth[idx] * dl / cam->fx, t, frgb);
                for (c = 0; c < 3; c++) {
                    rgb[c] += (frgb[c] - rgb[c]) * cov;
                }
                cls = TL_SIM_CLASS_OBSTACLE;
            }
            /* Light drift (brightness and colour temperature), vignetting,
             * then sensor noise. */
            du = (double)u + 0.5 - cam->cx;
            dv = (double)v + 0.5 - cam->cy;
            vig = 1.0 - 0.18 * (du * du + dv * dv) * vig_norm;
            rgb[0] *= gain * (1.0 + tint) * vig;
            rgb[1] *= gain * vig;
            rgb[2] *= gain * (1.0 - tint) * vig;
            hn = tl_sim_hash(w->wseed, (int64_t)k, (int64_t)u, (int64_t)v);
            for (c = 0; c < 3; c++) {
                rgb[c] += 3.0 * ((double)((hn >> (20 * c)) & 0xFFFFFu) * (2.0 / 1048576.0) - 1.0);
            }
            f->rgb[3u * idx] = tl_sim_u8(rgb[0]);
            f->rgb[3u * idx + 1u] = tl_sim_u8(rgb[1]);
            f->rgb[3u * idx + 2u] = tl_sim_u8(rgb[2]);
            f->scene[idx] = cls;
            s->gray[idx] = (uint8_t)(((uint32_t)f->rgb[3u * idx] * 77u +
                                      (uint32_t)f->rgb[3u * idx + 1u] * 150u +
                                      (uint32_t)f->rgb[3u * idx + 2u] * 29u) >> 8);
        }
    }
}

/* ---- truth --------------------------------------------------------------- */

/* Truth: sky is U; a ground or obstacle pixel within truth_margin pixels
 * (Chebyshev) of an obstacle/ground boundary is U; the rest are G or O. */
void tl_sim_render_truth(const tl_sim_world_t *w, tl_sim_frame_t *f)
{
    const uint32_t W = f->width, H = f->height, m = w->truth_margin;
    uint8_t *edge = f->scratch->edge;
    uint8_t *tmp = f->truth;    /* reused as scratch before the final pass */
    uint32_t u, v;
    memset(edge, 0, (size_t)W * H);
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            size_t idx = (size_t)v * W + u;
            uint8_t c = f->scene[idx];
            if (c == TL_SIM_CLASS_SKY) {
                continue;
            }
            if (u + 1u < W && f->scene[idx + 1u] != TL_SIM_CLASS_SKY && f->scene[idx + 1u] != c) {
                edge[idx] = 1;
                edge[idx + 1u] = 1;
            }
            if (v + 1u < H && f->scene[idx + W] != TL_SIM_CLASS_SKY && f->scene[idx + W] != c) {
                edge[idx] = 1;
                edge[idx + W] = 1;
            }
        }
    }
    /* Separable dilation by m: rows into tmp, then columns back into edge. */
    for (v = 0; v < H; v++) {
        int32_t last = -1000000;
        const uint8_t *er = edge + (size_t)v * W;
        uint8_t *tr = tmp + (size_t)v * W;
        for (u = 0; u < W; u++) {
            tr[u] = 0;
        }
        for (u = 0; u < W; u++) {
            if (er[u]) {
                last = (int32_t)u;
            }
            if ((int32_t)u - last <= (int32_t)m) {
                tr[u] = 1;
            }
        }
        last = 1000000;
        for (u = W; u-- > 0u;) {
            if (er[u]) {
                last = (int32_t)u;
            }
            if (last - (int32_t)u <= (int32_t)m) {
                tr[u] = 1;
            }
        }
    }
    for (u = 0; u < W; u++) {
        int32_t last = -1000000;
        for (v = 0; v < H; v++) {
            edge[(size_t)v * W + u] = 0;
        }
        for (v = 0; v < H; v++) {
            if (tmp[(size_t)v * W + u]) {
                last = (int32_t)v;
            }
            if ((int32_t)v - last <= (int32_t)m) {
                edge[(size_t)v * W + u] = 1;
            }
        }
        last = 1000000;
        for (v = H; v-- > 0u;) {
            if (tmp[(size_t)v * W + u]) {
                last = (int32_t)v;
            }
            if (last - (int32_t)v <= (int32_t)m) {
                edge[(size_t)v * W + u] = 1;
            }
        }
    }
    for (v = 0; v < H; v++) {
        for (u = 0; u < W; u++) {
            size_t idx = (size_t)v * W + u;
            uint8_t c = f->scene[idx];
            if (c == TL_SIM_CLASS_SKY || edge[idx]) {
                f->truth[idx] = TL_SIM_TRUTH_UNKNOWN;
            } else {
                f->truth[idx] = c == TL_SIM_CLASS_GROUND ? TL_SIM_TRUTH_GROUND : TL_SIM_TRUTH_OBSTACLE;
            }
        }
    }
}
