/*
 * The world model: what a world is made of. Materials (the default
 * palette), obstacle shapes and their 2D footprints (for the bumpers and
 * for placing obstacles), and the terrain map (ground material at a point).
 * Plain data and geometry: nothing here knows about frames or cameras.
 *
 * May call: sim_noise.c only (the bottom of the simulator, above the noise).
 */
#include "sim_internal.h"

#include <string.h>

/* ---- materials ----------------------------------------------------------- */

static tl_sim_material_t tl_sim_mat(double r, double g, double b, double coarse, double coarse_s,
                                    double hue, double hue_s, double fine, double fine_s,
                                    double speck, double speck_s)
{
    tl_sim_material_t m;
    memset(&m, 0, sizeof(m));
    m.rgb[0] = r;
    m.rgb[1] = g;
    m.rgb[2] = b;
    m.coarse_amp = coarse;
    m.coarse_scale = coarse_s;
    m.hue_amp = hue;
    m.hue_scale = hue_s;
    m.fine_amp = fine;
    m.fine_scale = fine_s;
    m.speckle_amp = speck;
    m.speckle_scale = speck_s;
    m.stripe_width = 1.0;
    m.xy_stretch = 1.0;
    m.z_stretch = 1.0;
    return m;
}

/* Temperate palette. Ground colours overlap on purpose (dry grass and dirt,
 * grass and bushes, dirt and trunks): the features must combine colour with
 * texture and contrast to tell them apart. */
void tl_sim_default_materials(tl_sim_material_t m[TL_SIM_MAT_COUNT])
{
    m[TL_SIM_MAT_GRASS] = tl_sim_mat(72, 108, 44, 0.12, 3.0, 0.08, 5.0, 0.10, 0.15, 0.24, 0.02);
    m[TL_SIM_MAT_DRY_GRASS] = tl_sim_mat(150, 136, 88, 0.10, 4.0, 0.07, 6.0, 0.10, 0.2, 0.22, 0.025);
    m[TL_SIM_MAT_DIRT] = tl_sim_mat(128, 104, 80, 0.14, 1.5, 0.05, 3.0, 0.08, 0.3, 0.07, 0.01);
    m[TL_SIM_MAT_GRAVEL] = tl_sim_mat(132, 128, 120, 0.06, 2.0, 0.03, 2.0, 0.05, 0.3, 0.32, 0.035);
    m[TL_SIM_MAT_MOWED] = tl_sim_mat(98, 128, 62, 0.08, 3.0, 0.05, 5.0, 0.06, 0.2, 0.12, 0.012);
    m[TL_SIM_MAT_MOWED].stripe_amp = 0.08;
    m[TL_SIM_MAT_MOWED].stripe_width = 0.6;
    m[TL_SIM_MAT_LITTER] = tl_sim_mat(96, 84, 60, 0.15, 2.0, 0.12, 1.0, 0.12, 0.12, 0.26, 0.04);
    m[TL_SIM_MAT_BUSH] = tl_sim_mat(46, 82, 48, 0.12, 0.6, 0.10, 0.8, 0.20, 0.10, 0.26, 0.03);
    m[TL_SIM_MAT_BUSH].dark_frac = 0.28;
    m[TL_SIM_MAT_TRUNK] = tl_sim_mat(88, 74, 60, 0.10, 1.0, 0.05, 1.5, 0.20, 0.04, 0.10, 0.02);
    m[TL_SIM_MAT_TRUNK].z_stretch = 10.0;
    m[TL_SIM_MAT_CANOPY] = tl_sim_mat(40, 70, 40, 0.12, 1.0, 0.10, 1.0, 0.20, 0.15, 0.26, 0.05);
    m[TL_SIM_MAT_CANOPY].dark_frac = 0.32;
    m[TL_SIM_MAT_FENCE] = tl_sim_mat(236, 104, 30, 0.05, 2.0, 0.04, 2.0, 0.06, 0.3, 0.05, 0.01);
    m[TL_SIM_MAT_METAL] = tl_sim_mat(70, 80, 66, 0.05, 0.5, 0.02, 1.0, 0.05, 0.05, 0.04, 0.01);
    m[TL_SIM_MAT_WOOD] = tl_sim_mat(140, 112, 82, 0.08, 0.5, 0.04, 1.0, 0.14, 0.02, 0.08, 0.01);
    m[TL_SIM_MAT_WOOD].z_stretch = 12.0;
    m[TL_SIM_MAT_PVC] = tl_sim_mat(208, 206, 198, 0.03, 0.5, 0.01, 1.0, 0.03, 0.05, 0.02, 0.01);
    m[TL_SIM_MAT_BARRIER] = tl_sim_mat(176, 156, 118, 0.08, 0.5, 0.05, 1.0, 0.10, 0.02, 0.05, 0.01);
    m[TL_SIM_MAT_BARRIER].xy_stretch = 20.0;   /* plywood grain runs along the length */
}

/* ---- obstacles ----------------------------------------------------------- */

static tl_sim_obstacle_t tl_sim_ob_blank(uint8_t kind, uint8_t mat)
{
    tl_sim_obstacle_t ob;
    memset(&ob, 0, sizeof(ob));
    ob.kind = kind;
    ob.material = mat;
    ob.bumpable = 1;
    ob.tint[0] = ob.tint[1] = ob.tint[2] = 1.0;
    return ob;
}

tl_sim_obstacle_t tl_sim_make_bush(double x, double y, double r, double rz, uint8_t mat)
{
    tl_sim_obstacle_t ob = tl_sim_ob_blank(TL_SIM_OB_ELLIPSOID, mat);
    ob.x = x;
    ob.y = y;
    ob.z = rz * 0.8;    /* sits a little into the ground */
    ob.r = r;
    ob.rz = rz;
    return ob;
}

tl_sim_obstacle_t tl_sim_make_cylinder(double x, double y, double r, double h, uint8_t mat)
{
    tl_sim_obstacle_t ob = tl_sim_ob_blank(TL_SIM_OB_CYLINDER, mat);
    ob.x = x;
    ob.y = y;
    ob.r = r;
    ob.h = h;
    return ob;
}

tl_sim_obstacle_t tl_sim_make_fence(double x0, double y0, double x1, double y1, double h)
{
    tl_sim_obstacle_t ob = tl_sim_ob_blank(TL_SIM_OB_FENCE, TL_SIM_MAT_FENCE);
    double dx = x1 - x0, dy = y1 - y0;
    ob.x = x0;
    ob.y = y0;
    ob.x1 = x1;
    ob.y1 = y1;
    ob.h = h;
    ob.len = sqrt(dx * dx + dy * dy);
    ob.c = ob.len > 0.0 ? dx / ob.len : 1.0;
    ob.s = ob.len > 0.0 ? dy / ob.len : 0.0;
    return ob;
}

tl_sim_obstacle_t tl_sim_make_box(double x, double y, double hl, double hw, double h,
                                  double yaw_turns, uint8_t mat)
{
    tl_sim_obstacle_t ob = tl_sim_ob_blank(TL_SIM_OB_BOX, mat);
    ob.x = x;
    ob.y = y;
    ob.hl = hl;
    ob.hw = hw;
    ob.h = h;
    ob.c = tl_sim_cos(yaw_turns);
    ob.s = tl_sim_sin(yaw_turns);
    return ob;
}

int tl_sim_add_obstacle(tl_sim_world_t *w, const tl_sim_obstacle_t *in)
{
    tl_sim_obstacle_t *ob;
    if (w->n_obs >= TL_SIM_MAX_OBSTACLES) {
        return -1;
    }
    ob = &w->obs[w->n_obs];
    *ob = *in;
    switch (ob->kind) {
    case TL_SIM_OB_ELLIPSOID:
        ob->bx = ob->x;
        ob->by = ob->y;
        ob->br = ob->r;
        ob->bz0 = ob->z - ob->rz;
        ob->bz1 = ob->z + ob->rz;
        ob->bumpable = ob->bz0 < 0.4;
        break;
    case TL_SIM_OB_CYLINDER:
        ob->bx = ob->x;
        ob->by = ob->y;
        ob->br = ob->r;
        ob->bz0 = 0.0;
        ob->bz1 = ob->h;
        break;
    case TL_SIM_OB_FENCE:
        ob->bx = 0.5 * (ob->x + ob->x1);
        ob->by = 0.5 * (ob->y + ob->y1);
        ob->br = 0.5 * ob->len + 0.02;
        ob->bz0 = 0.0;
        ob->bz1 = ob->h;
        break;
    default:
        ob->bx = ob->x;
        ob->by = ob->y;
        ob->br = sqrt(ob->hl * ob->hl + ob->hw * ob->hw);
        ob->bz0 = 0.0;
        ob->bz1 = ob->h;
        break;
    }
    if (ob->tex_seed == 0u) {
        ob->tex_seed = tl_sim_hash(w->wseed, (int64_t)w->n_obs, 0x7E8, 0);
    }
    return (int)w->n_obs++;
}

/* ---- 2D geometry for footprints ------------------------------------------ */

static double tl_sim_point_seg(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0.0, ex, ey;
    if (l2 > 0.0) {
        t = ((px - ax) * dx + (py - ay) * dy) / l2;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    }
    ex = ax + t * dx - px;
    ey = ay + t * dy - py;
    return sqrt(ex * ex + ey * ey);
}

static double tl_sim_cross(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

static int tl_sim_segs_cross(double ax, double ay, double bx, double by, double cx, double cy,
                             double dx, double dy)
{
    double d1 = tl_sim_cross(cx, cy, dx, dy, ax, ay), d2 = tl_sim_cross(cx, cy, dx, dy, bx, by);
    double d3 = tl_sim_cross(ax, ay, bx, by, cx, cy), d4 = tl_sim_cross(ax, ay, bx, by, dx, dy);
    return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
           ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}

static double tl_sim_seg_seg(double ax, double ay, double bx, double by, double cx, double cy,
                             double dx, double dy)
{
    double d, m;
    if (tl_sim_segs_cross(ax, ay, bx, by, cx, cy, dx, dy)) {
        return 0.0;
    }
    m = tl_sim_point_seg(ax, ay, cx, cy, dx, dy);
    d = tl_sim_point_seg(bx, by, cx, cy, dx, dy);
    m = d < m ? d : m;
    d = tl_sim_point_seg(cx, cy, ax, ay, bx, by);
    m = d < m ? d : m;
    d = tl_sim_point_seg(dx, dy, ax, ay, bx, by);
    return d < m ? d : m;
}

double tl_sim_footprint_distance(const tl_sim_obstacle_t *ob, double ax, double ay, double bx,
                                 double by)
{
    switch (ob->kind) {
    case TL_SIM_OB_ELLIPSOID: {
        /* The bush's cross-section at bumper height (0.3 m). */
        double q = (0.3 - ob->z) / ob->rz, r;
        if (q <= -1.0 || q >= 1.0) {
            return 1e9;
        }
        r = ob->r * sqrt(1.0 - q * q);
        return tl_sim_point_seg(ob->x, ob->y, ax, ay, bx, by) - r;
    }
    case TL_SIM_OB_CYLINDER:
        return tl_sim_point_seg(ob->x, ob->y, ax, ay, bx, by) - ob->r;
    case TL_SIM_OB_FENCE:
        return tl_sim_seg_seg(ax, ay, bx, by, ob->x, ob->y, ob->x1, ob->y1) - 0.01;
    default: {
        /* Box: work in its frame. */
        double lax = (ax - ob->x) * ob->c + (ay - ob->y) * ob->s;
        double lay = -(ax - ob->x) * ob->s + (ay - ob->y) * ob->c;
        double lbx = (bx - ob->x) * ob->c + (by - ob->y) * ob->s;
        double lby = -(bx - ob->x) * ob->s + (by - ob->y) * ob->c;
        const double cx[4] = {-ob->hl, ob->hl, ob->hl, -ob->hl};
        const double cy[4] = {-ob->hw, -ob->hw, ob->hw, ob->hw};
        double m = 1e9;
        int i;
        if ((lax >= -ob->hl && lax <= ob->hl && lay >= -ob->hw && lay <= ob->hw) ||
            (lbx >= -ob->hl && lbx <= ob->hl && lby >= -ob->hw && lby <= ob->hw)) {
            return 0.0;
        }
        for (i = 0; i < 4; i++) {
            double d = tl_sim_seg_seg(lax, lay, lbx, lby, cx[i], cy[i], cx[(i + 1) % 4],
                                      cy[(i + 1) % 4]);
            m = d < m ? d : m;
        }
        return m;
    }
    }
}

/* ---- terrain ------------------------------------------------------------- */

/* Distance from (x, y) to a path's centre line, and the signed lateral
 * offset (left positive) from the nearest segment. */
static double tl_sim_path_distance(const tl_sim_path_t *p, double x, double y, double *lateral)
{
    double best = 1e9, lat = 0.0;
    uint32_t i;
    for (i = 0; i + 1u < p->n; i++) {
        double ax = p->x[i], ay = p->y[i], bx = p->x[i + 1u], by = p->y[i + 1u];
        double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0.0, ex, ey, d2;
        if (l2 > 0.0) {
            t = ((x - ax) * dx + (y - ay) * dy) / l2;
            t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        }
        ex = x - (ax + t * dx);
        ey = y - (ay + t * dy);
        d2 = ex * ex + ey * ey;
        if (d2 < best) {
            best = d2;
            lat = l2 > 0.0 ? (dx * ey - dy * ex) / sqrt(l2) : 0.0;
        }
    }
    *lateral = lat;
    return sqrt(best);
}

uint8_t tl_sim_ground_material(const tl_sim_world_t *w, double x, double y, double *lateral)
{
    const tl_sim_terrain_t *t = &w->terrain;
    uint8_t m = t->base;
    double ragged = 0.0;
    int have_ragged = 0;
    uint32_t i;
    /* Ragged edges of patches and paths: noise, evaluated only near one. */
#define TL_SIM_RAGGED()                                                               \
    do {                                                                              \
        if (!have_ragged) {                                                           \
            ragged = tl_sim_vnoise2(w->wseed ^ 0xED6Eu, x * 1.3, y * 1.3) * 0.7 +     \
                     tl_sim_vnoise2(w->wseed ^ 0xED6Fu, x * 4.1, y * 4.1) * 0.3;      \
            have_ragged = 1;                                                          \
        }                                                                             \
    } while (0)
    *lateral = 0.0;
    if (t->alt != t->base) {
        double s = 1.0 / t->alt_scale;
        double n = tl_sim_vnoise2(w->wseed ^ 0xA17u, x * s, y * s) * 0.7 +
                   tl_sim_vnoise2(w->wseed ^ 0xA18u, x * s * 3.1, y * s * 3.1) * 0.3;
        if (n > t->alt_threshold) {
            m = t->alt;
        }
    }
    for (i = 0; i < t->n_patches; i++) {
        const tl_sim_patch_t *p = &t->patches[i];
        double dx = (x - p->x) / p->rx, dy = (y - p->y) / p->ry, r2 = dx * dx + dy * dy;
        if (r2 > 1.4) {
            continue;
        }
        TL_SIM_RAGGED();
        if (r2 < 1.0 + 0.35 * ragged) {
            m = p->material;
        }
    }
    for (i = 0; i < t->n_paths; i++) {
        const tl_sim_path_t *p = &t->paths[i];
        double lat, d;
        /* Cheap reject: outside the path's bounding box. */
        if (x < p->bx0 || x > p->bx1 || y < p->by0 || y > p->by1) {
            continue;
        }
        TL_SIM_RAGGED();
        d = tl_sim_path_distance(p, x, y, &lat) + p->edge_noise * ragged;
        if (d < p->half_width) {
            m = p->material;
            *lateral = lat;
        } else if (p->verge_material < TL_SIM_MAT_COUNT && d < p->half_width + p->verge_width) {
            m = p->verge_material;
        }
    }
#undef TL_SIM_RAGGED
    return m;
}

void tl_sim_path_bounds(tl_sim_terrain_t *t)
{
    uint32_t i, j;
    for (i = 0; i < t->n_paths; i++) {
        tl_sim_path_t *p = &t->paths[i];
        double reach = p->half_width + p->verge_width + p->edge_noise;
        p->bx0 = p->by0 = 1e9;
        p->bx1 = p->by1 = -1e9;
        for (j = 0; j < p->n; j++) {
            p->bx0 = p->x[j] < p->bx0 ? p->x[j] : p->bx0;
            p->bx1 = p->x[j] > p->bx1 ? p->x[j] : p->bx1;
            p->by0 = p->y[j] < p->by0 ? p->y[j] : p->by0;
            p->by1 = p->y[j] > p->by1 ? p->y[j] : p->by1;
        }
        p->bx0 -= reach;
        p->by0 -= reach;
        p->bx1 += reach;
        p->by1 += reach;
    }
}
