/*
 * Ray casting: the camera of a frame through the core's pinhole model, the
 * ray of a pixel, where a ray meets each kind of obstacle (with the mesh
 * coverage of a fence over a pixel's footprint), the surface normal there,
 * and an obstacle's projected bounding box for culling. Geometry only: what
 * a hit looks like is sim_render.c's business.
 *
 * May call: sim_noise.c, sim_route.c (the vehicle's pose and wobble).
 */
#include "sim_internal.h"

#define TL_SIM_CULL_DIST 80.0       /* m: obstacles farther are not drawn */

/* Mesh of orange plastic safety fence: a diamond lattice of strands. */
#define TL_SIM_MESH_ALONG 0.09      /* m between strands along the fence */
#define TL_SIM_MESH_UP 0.045        /* m between strands vertically */
#define TL_SIM_MESH_DUTY 0.24       /* share of a period a strand covers */
#define TL_SIM_MESH_BAND 0.025      /* m: solid selvage along the top */

/* ---- the camera ---------------------------------------------------------- */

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
double tl_sim_hit_fence(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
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

double tl_sim_hit(const tl_sim_obstacle_t *ob, const double o[3], const double d[3])
{
    switch (ob->kind) {
    case TL_SIM_OB_ELLIPSOID: return tl_sim_hit_ellipsoid(ob, o, d);
    case TL_SIM_OB_CYLINDER: return tl_sim_hit_cylinder(ob, o, d);
    case TL_SIM_OB_BOX: return tl_sim_hit_box(ob, o, d, NULL);
    default: return -1.0;
    }
}

/* Outward normal at hit point q (for shading). */
void tl_sim_normal(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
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

/* ---- culling ------------------------------------------------------------- */

/* Projected bounding box of obstacle ob, or 0 when it cannot be seen. The
 * bounding prism (n footprint corners at two heights) is clipped against
 * the near plane, so an obstacle beside or partly behind the camera only
 * covers the image edge it really reaches. */
int tl_sim_bbox(const tl_sim_obstacle_t *ob, const tl_sim_camera_t *cam, int32_t box[4])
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

