/*
 * The simulated world: creation, camera config, materials, the terrain map,
 * obstacle shapes and footprints, and the per-frame entry points. Rendering
 * lives in sim_render.c, stereo in sim_stereo.c, scenes in sim_scenarios.c.
 */
#include "sim_internal.h"
#include "travlearn/port.h"

#include <stdio.h>
#include <stdlib.h>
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
static void tl_sim_default_materials(tl_sim_world_t *w)
{
    tl_sim_material_t *m = w->mat;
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

static void tl_sim_path_bounds(tl_sim_terrain_t *t)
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

/* ---- world --------------------------------------------------------------- */

static void tl_sim_world_defaults(tl_sim_world_t *w)
{
    tl_sim_rng_t rng;
    int a, i;
    tl_sim_rng_seed(&rng, w->wseed, 0x6F5u);
    tl_sim_default_materials(w);
    /* Light: sun 35-60 degrees up from a seed-given azimuth. */
    {
        double el = tl_sim_rng_range(&rng, 35.0, 60.0) / 360.0;
        double az = tl_sim_rng_unit(&rng);
        double ce = tl_sim_cos(el);
        w->light.sun[0] = ce * tl_sim_cos(az);
        w->light.sun[1] = ce * tl_sim_sin(az);
        w->light.sun[2] = tl_sim_sin(el);
    }
    w->light.ambient = 0.55;
    w->light.diffuse = 0.55;
    w->light.gain_amp = 0.10;
    w->light.gain_period = tl_sim_rng_range(&rng, 25.0, 45.0);
    w->light.gain_phase = tl_sim_rng_unit(&rng);
    w->light.tint_amp = 0.05;
    w->light.tint_period = tl_sim_rng_range(&rng, 40.0, 70.0);
    w->light.tint_phase = tl_sim_rng_unit(&rng);
    w->light.cloud_shadow = 0.22;
    w->light.cloud_scale = 25.0;
    w->light.wind_x = tl_sim_rng_range(&rng, -2.0, 2.0);
    w->light.wind_y = tl_sim_rng_range(&rng, -2.0, 2.0);
    w->light.cloud_cover = 0.15;
    w->light.haze_dist = 350.0;
    {
        static const double hor[3] = {196, 208, 222}, zen[3] = {96, 138, 204};
        static const double cloud[3] = {236, 238, 242}, haze[3] = {180, 190, 200};
        for (i = 0; i < 3; i++) {
            w->light.sky_horizon[i] = hor[i];
            w->light.sky_zenith[i] = zen[i];
            w->light.cloud_rgb[i] = cloud[i];
            w->light.haze_rgb[i] = haze[i];
        }
    }
    w->backdrop.dist = 90.0;
    w->backdrop.base = 6.0;
    w->backdrop.amp = 5.0;
    w->backdrop.scale = 18.0;
    w->backdrop.rgb[0] = 48;
    w->backdrop.rgb[1] = 70;
    w->backdrop.rgb[2] = 40;
    w->backdrop.gap = 1.0;
    /* GPS/INS: up to about 0.15 m of absolute error and 0.3 degree of
     * heading error that drift slowly (periods of 2 to 7 minutes: an INS
     * keeps the pose locally consistent, about 1 cm per second at most),
     * 1 cm of position jitter and 0.05 degree of heading jitter. */
    for (a = 0; a < 3; a++) {
        double total = a < 2 ? 0.15 : 0.3 / 360.0;
        for (i = 0; i < 3; i++) {
            w->gps_amp[a][i] = total * (i == 0 ? 0.55 : (i == 1 ? 0.3 : 0.15));
            w->gps_period[a][i] = tl_sim_rng_range(&rng, 120.0, 420.0) / (double)(i + 1);
            w->gps_phase[a][i] = tl_sim_rng_unit(&rng);
        }
    }
    w->gps_white = 0.01;
    w->heading_white = 0.05 / 360.0;
    w->wobble_amp = 0.35 / 360.0;
    w->wobble_period[0] = tl_sim_rng_range(&rng, 1.5, 3.0);
    w->wobble_period[1] = tl_sim_rng_range(&rng, 2.0, 4.0);
    w->wobble_phase[0] = tl_sim_rng_unit(&rng);
    w->wobble_phase[1] = tl_sim_rng_unit(&rng);
    /* Stereo: 12 cm baseline, 0.15 px disparity noise (0.8 m at 10 m with
     * a 160 px focal length), 1% mismatches, 6% dropouts, 70% dropouts
     * where the image is flat. */
    w->baseline = 0.12;
    w->disp_sigma = 0.15;
    w->outlier_rate = 0.01;
    w->dropout_rate = 0.06;
    w->flat_dropout_rate = 0.7;
    w->flat_contrast = 6.0;
}

static void tl_sim_fill_config(tl_sim_world_t *w, uint32_t width, uint32_t height)
{
    tl_config_t *c = &w->cfg;
    tl_config_default(c);
    c->image_width = (uint16_t)width;
    c->image_height = (uint16_t)height;
    /* 90 degree horizontal field of view, square pixels, centred. */
    c->fx_milli = (int32_t)(width * 500u);
    c->fy_milli = (int32_t)(width * 500u);
    c->cx_milli = (int32_t)(width * 500u);
    c->cy_milli = (int32_t)(height * 500u);
    c->cam_forward_mm = 0;
    c->cam_left_mm = 0;
    c->cam_height_mm = 1000;
    c->cam_pitch = TL_DEG(10);
    c->cam_roll = 0;
    /* The paper's evaluation labels points anywhere in the image, tree
     * canopies above the horizon included: classify half the image height
     * above the horizon (the planner only gets what lies on the ground). */
    c->horizon_margin_px = (int16_t)(height / 2u);
}

int tl_sim_world_create(tl_sim_world_t **out, const char *scenario, uint64_t seed,
                        uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    tl_sim_world_t *w;
    const char *field = NULL;
    int sc, rc;
    tl_msgf(msg, msg_len, "ok");
    if (out == NULL || scenario == NULL) {
        tl_msgf(msg, msg_len, "tl_sim_world_create: NULL %s", out == NULL ? "out" : "scenario");
        return TL_ERR_NULL;
    }
    *out = NULL;
    sc = tl_sim_scenario_find(scenario);
    if (sc < 0) {
        char names[160] = "";
        size_t i;
        for (i = 0; i < tl_sim_scenario_count(); i++) {
            size_t l = strlen(names);
            (void)snprintf(names + l, sizeof(names) - l, "%s%s", i ? ", " : "",
                           tl_sim_scenario_name(i));
        }
        tl_msgf(msg, msg_len, "unknown scenario '%s' (known: %s)", scenario, names);
        return TL_ERR_INPUT;
    }
    if (width > TL_MAX_IMAGE_W || height > TL_MAX_IMAGE_H) {
        tl_msgf(msg, msg_len, "image size %lux%lu exceeds the core's capacity %ux%u",
                   (unsigned long)width, (unsigned long)height, TL_MAX_IMAGE_W, TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    if (width < TL_SIM_MIN_WIDTH || height < TL_SIM_MIN_HEIGHT) {
        tl_msgf(msg, msg_len, "image size %lux%lu is below the simulator's minimum %ux%u",
                   (unsigned long)width, (unsigned long)height, TL_SIM_MIN_WIDTH,
                   TL_SIM_MIN_HEIGHT);
        return TL_ERR_IMAGE_SIZE;
    }
    w = (tl_sim_world_t *)calloc(1, sizeof(*w));
    if (w == NULL) {
        tl_msgf(msg, msg_len, "out of memory for the world");
        return TL_ERR_NOMEM;
    }
    w->obs = (tl_sim_obstacle_t *)calloc(TL_SIM_MAX_OBSTACLES, sizeof(*w->obs));
    if (w->obs == NULL) {
        free(w);
        tl_msgf(msg, msg_len, "out of memory for the obstacles");
        return TL_ERR_NOMEM;
    }
    w->scenario = (uint32_t)sc;
    w->seed = seed;
    w->wseed = tl_sim_mix64(seed ^ tl_sim_mix64((uint64_t)0x5CE7A810u + w->scenario));
    tl_sim_fill_config(w, width, height);
    if (tl_config_check(&w->cfg, &field) != TL_OK) {
        tl_msgf(msg, msg_len, "image size %lux%lu gives an invalid camera config (%s)",
                   (unsigned long)width, (unsigned long)height, field ? field : "?");
        tl_sim_world_free(w);
        return TL_ERR_CONFIG;
    }
    /* About 80 stereo columns at any width; a truth margin of 3 px at 320. */
    w->point_step = width >= 160u ? width / 80u : 2u;
    w->truth_margin = (3u * width + 160u) / 320u;
    if (w->truth_margin < 2u) {
        w->truth_margin = 2u;
    }
    tl_sim_world_defaults(w);
    rc = tl_sim_scenario_build(w, msg, msg_len);
    if (rc != TL_OK) {
        tl_sim_world_free(w);
        return rc;
    }
    tl_sim_path_bounds(&w->terrain);
    {
        double d = tl_sim_route_duration(&w->route);
        w->route_frames = (uint32_t)tl_sim_floor(d / ((double)TL_SIM_FRAME_PERIOD_NS * 1e-9)) + 2u;
    }
    *out = w;
    return TL_OK;
}

void tl_sim_world_free(tl_sim_world_t *w)
{
    if (w == NULL) {
        return;
    }
    free(w->obs);
    free(w);
}

const tl_config_t *tl_sim_world_config(const tl_sim_world_t *w)
{
    return w != NULL ? &w->cfg : NULL;
}

const char *tl_sim_world_scenario(const tl_sim_world_t *w)
{
    return w != NULL ? tl_sim_scenario_name(w->scenario) : NULL;
}

uint64_t tl_sim_world_seed(const tl_sim_world_t *w)
{
    return w != NULL ? w->seed : 0u;
}

uint32_t tl_sim_world_route_frames(const tl_sim_world_t *w)
{
    return w != NULL ? w->route_frames : 0u;
}

uint32_t tl_sim_world_point_step(const tl_sim_world_t *w)
{
    return w != NULL ? w->point_step : 0u;
}

uint32_t tl_sim_world_truth_margin(const tl_sim_world_t *w)
{
    return w != NULL ? w->truth_margin : 0u;
}

/* ---- frames -------------------------------------------------------------- */

void tl_sim_frame_free(tl_sim_frame_t *f)
{
    if (f == NULL) {
        return;
    }
    free(f->rgb);
    free(f->scene);
    free(f->truth);
    free(f->points);
    free(f->point_source);
    if (f->scratch != NULL) {
        tl_sim_scratch_t *s = f->scratch;
        free(s->depth);
        free(s->surf);
        free(s->fence_depth);
        free(s->fence_cover);
        free(s->fence_id);
        free(s->gray);
        free(s->edge);
        free(s->visible);
        free(s->bbox);
        free(s->labeler);
        free(s);
    }
    memset(f, 0, sizeof(*f));
}

int tl_sim_frame_alloc(const tl_sim_world_t *w, tl_sim_frame_t *f, char *msg, size_t msg_len)
{
    size_t n, cols, rows;
    tl_sim_scratch_t *s;
    if (w == NULL || f == NULL) {
        tl_msgf(msg, msg_len, "tl_sim_frame_alloc: NULL %s", w == NULL ? "world" : "frame");
        return TL_ERR_NULL;
    }
    memset(f, 0, sizeof(*f));
    f->width = w->cfg.image_width;
    f->height = w->cfg.image_height;
    n = (size_t)f->width * f->height;
    cols = (f->width + w->point_step - 1u) / w->point_step;
    rows = (f->height + w->point_step - 1u) / w->point_step;
    f->max_points = (uint32_t)(cols * rows);
    f->rgb = (uint8_t *)malloc(n * 3u);
    f->scene = (uint8_t *)malloc(n);
    f->truth = (uint8_t *)malloc(n);
    f->points = (tl_point_t *)calloc(f->max_points, sizeof(tl_point_t));
    f->point_source = (uint8_t *)calloc(f->max_points, 1u);
    s = (tl_sim_scratch_t *)calloc(1, sizeof(*s));
    f->scratch = s;
    if (s != NULL) {
        s->depth = (double *)malloc(n * sizeof(double));
        s->surf = (uint32_t *)malloc(n * sizeof(uint32_t));
        s->fence_depth = (double *)malloc(n * sizeof(double));
        s->fence_cover = (double *)malloc(n * sizeof(double));
        s->fence_id = (uint32_t *)malloc(n * sizeof(uint32_t));
        s->gray = (uint8_t *)malloc(n);
        s->edge = (uint8_t *)malloc(n);
        s->max_obs = w->n_obs > 0u ? w->n_obs : 1u;
        s->visible = (uint32_t *)malloc(s->max_obs * sizeof(uint32_t));
        s->bbox = (int32_t *)malloc(s->max_obs * 4u * sizeof(int32_t));
        s->labeler = (tl_labeler_t *)malloc(sizeof(tl_labeler_t));
    }
    if (f->rgb == NULL || f->scene == NULL || f->truth == NULL || f->points == NULL ||
        f->point_source == NULL || s == NULL || s->depth == NULL || s->surf == NULL ||
        s->fence_depth == NULL || s->fence_cover == NULL || s->fence_id == NULL ||
        s->gray == NULL || s->edge == NULL || s->visible == NULL || s->bbox == NULL ||
        s->labeler == NULL) {
        tl_sim_frame_free(f);
        tl_msgf(msg, msg_len, "out of memory for a %ux%u frame", w->cfg.image_width,
                   w->cfg.image_height);
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

int tl_sim_render(const tl_sim_world_t *w, uint32_t k, tl_sim_frame_t *f)
{
    tl_sim_camera_t cam;
    tl_sim_vpose_t truth;
    if (w == NULL || f == NULL || f->scratch == NULL || f->rgb == NULL) {
        return TL_ERR_NULL;
    }
    if (f->width != w->cfg.image_width || f->height != w->cfg.image_height ||
        f->scratch->max_obs < w->n_obs) {
        return TL_ERR_IMAGE_SIZE;
    }
    f->index = k;
    f->t_ns = TL_SIM_T0_NS + (uint64_t)k * TL_SIM_FRAME_PERIOD_NS;
    tl_sim_true_pose(w, k, &truth);
    f->true_pose = tl_sim_pose_to_core(&truth);
    tl_sim_recorded_pose(w, k, &truth, &f->pose);
    tl_sim_frame_camera(w, k, &cam);
    tl_sim_render_image(w, k, &cam, f);
    tl_sim_render_truth(w, f);
    f->n_bumps = tl_sim_bumps(w, k, f->bumps, TL_SIM_MAX_BUMPS);
    f->bumper_levels = tl_sim_bumper_levels(w, k);
    return tl_sim_render_points(w, k, &cam, f);
}

void tl_sim_frame_input(const tl_sim_frame_t *f, tl_frame_t *out)
{
    memset(out, 0, sizeof(*out));
    out->t_ns = f->t_ns;
    out->image.width = f->width;
    out->image.height = f->height;
    out->image.stride = (uint32_t)f->width * 3u;
    out->image.data = f->rgb;
    out->points = f->points;
    out->n_points = f->n_points;
    out->pose = f->pose;
    out->bumps = f->n_bumps > 0u ? f->bumps : NULL;
    out->n_bumps = f->n_bumps;
}

void tl_sim_bumper_can(const tl_sim_frame_t *f, tl_can_frame_t *out)
{
    memset(out, 0, sizeof(*out));
    out->t_ns = f->t_ns;
    out->id = TL_SIM_BUMPER_CAN_ID;
    out->dlc = 1;
    out->data[0] = f->bumper_levels;
}

int tl_sim_truth_at(const tl_sim_frame_t *f, uint32_t u, uint32_t v)
{
    if (f == NULL || f->truth == NULL) {
        return TL_ERR_NULL;
    }
    if (u >= f->width || v >= f->height) {
        return TL_ERR_INPUT;
    }
    return f->truth[(size_t)v * f->width + u];
}

char tl_sim_truth_char(int truth)
{
    return truth == TL_SIM_TRUTH_GROUND ? 'G' : (truth == TL_SIM_TRUTH_OBSTACLE ? 'O' : 'U');
}

void tl_sim_census(const tl_sim_frame_t *f, tl_sim_census_t *out)
{
    size_t i, n;
    memset(out, 0, sizeof(*out));
    if (f == NULL || f->scene == NULL) {
        return;
    }
    n = (size_t)f->width * f->height;
    out->total = (uint32_t)n;
    for (i = 0; i < n; i++) {
        switch (f->scene[i]) {
        case TL_SIM_CLASS_SKY: out->sky++; break;
        case TL_SIM_CLASS_GROUND: out->ground++; break;
        default: out->obstacle++; break;
        }
        switch (f->truth[i]) {
        case TL_SIM_TRUTH_GROUND: out->truth_ground++; break;
        case TL_SIM_TRUTH_OBSTACLE: out->truth_obstacle++; break;
        default: out->truth_unknown++; break;
        }
    }
}

int tl_sim_gt_points(const tl_sim_world_t *w, const tl_sim_frame_t *f, uint32_t n,
                     uint32_t noise_ppm, tl_gt_point_t *out)
{
    static const char labels[3] = {'G', 'O', 'U'};
    uint32_t i;
    if (w == NULL || f == NULL || (out == NULL && n > 0u)) {
        return TL_ERR_NULL;
    }
    if (noise_ppm > 1000000u) {
        return TL_ERR_INPUT;
    }
    for (i = 0; i < n; i++) {
        uint64_t h = tl_sim_hash(w->wseed, (int64_t)f->index, (int64_t)i, 0x67u);
        uint64_t h2 = tl_sim_mix64(h ^ 0xD15A9EEull);
        uint32_t u = (uint32_t)((h >> 32) % f->width), v = (uint32_t)((h & 0xFFFFFFFFu) % f->height);
        char lab = tl_sim_truth_char(tl_sim_truth_at(f, u, v));
        if ((uint32_t)(h2 % 1000000u) < noise_ppm) {
            /* Human disagreement: one of the two other labels. */
            int cur = lab == 'G' ? 0 : (lab == 'O' ? 1 : 2);
            lab = labels[(cur + 1 + (int)((h2 >> 40) & 1u)) % 3];
        }
        memset(&out[i], 0, sizeof(out[i]));
        out[i].frame = f->index;
        out[i].x = u;
        out[i].y = v;
        out[i].label = lab;
        memcpy(out[i].labeler, "sim", 4u);
    }
    return TL_OK;
}
