/*
 * The scenarios, after the tests in the paper (Shneier et al., NIST):
 *   fences   a path through woods with two orange plastic-mesh fences
 *            across it; the vehicle bumps each, backs off and goes round
 *            (both within the README's 300-frame runs);
 *   barrier  an open field, an artificial barrier with dense bushes on one
 *            side; the vehicle bumps the barrier and goes round the other;
 *   desert   dry ground whose vegetation has little colour contrast with
 *            it, a mowed path with side paths; one side path ends in a bush;
 *   posts    wooden posts and stakes near a slalom through a field, thin
 *            white and metal posts farther out; then one post hit.
 * Layouts are fixed per scenario (so the route makes sense); the seed
 * scatters trees, bushes and posts, changes the light, the GPS error and
 * every texture.
 *
 * May call: sim_noise.c, sim_model.c (obstacles), sim_route.c (the route).
 */
#include "sim_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *name;
    const char *summary;
} tl_sim_scenario_info_t;

static const tl_sim_scenario_info_t tl_sim_scenarios[] = {
    {"fences", "a path through woods with two orange plastic-mesh fences across it"},
    {"barrier", "an open field, an artificial barrier and dense bushes"},
    {"desert", "dry ground, vegetation of low colour contrast, a mowed path with side paths"},
    {"posts", "wooden posts and stakes, thin white and metal posts in a field"},
};
#define TL_SIM_N_SCENARIOS (sizeof(tl_sim_scenarios) / sizeof(tl_sim_scenarios[0]))

size_t tl_sim_scenario_count(void)
{
    return TL_SIM_N_SCENARIOS;
}

const char *tl_sim_scenario_name(size_t i)
{
    return i < TL_SIM_N_SCENARIOS ? tl_sim_scenarios[i].name : NULL;
}

const char *tl_sim_scenario_summary(size_t i)
{
    return i < TL_SIM_N_SCENARIOS ? tl_sim_scenarios[i].summary : NULL;
}

int tl_sim_scenario_find(const char *name)
{
    size_t i;
    for (i = 0; name != NULL && i < TL_SIM_N_SCENARIOS; i++) {
        if (strcmp(name, tl_sim_scenarios[i].name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

/* ---- building blocks ----------------------------------------------------- */

#define TL_SIM_SPEED 0.8            /* m/s cruising */
#define TL_SIM_BACK_SPEED 0.4       /* m/s reversing */
#define TL_SIM_CLEARANCE 0.9        /* m from the route's centre line to any obstacle */

/* Where the route goes, sampled, so scattered obstacles keep clear of it. */
typedef struct {
    double *x, *y;
    uint32_t n;
} tl_sim_trace_t;

static int tl_sim_trace(const tl_sim_world_t *w, tl_sim_trace_t *tr)
{
    double dur = tl_sim_route_duration(&w->route);
    uint32_t i, n = (uint32_t)tl_sim_floor(dur / 0.2) + 2u;
    tr->x = (double *)malloc(n * sizeof(double));
    tr->y = (double *)malloc(n * sizeof(double));
    tr->n = n;
    if (tr->x == NULL || tr->y == NULL) {
        free(tr->x);
        free(tr->y);
        return TL_ERR_NOMEM;
    }
    for (i = 0; i < n; i++) {
        tl_sim_vpose_t p;
        tl_sim_route_pose(&w->route, (double)i * 0.2, &p);
        tr->x[i] = p.x;
        tr->y[i] = p.y;
    }
    return TL_OK;
}

static void tl_sim_trace_free(tl_sim_trace_t *tr)
{
    free(tr->x);
    free(tr->y);
}

/* 1 when a footprint circle (x, y, r) keeps clear of the route and of the
 * bumpable obstacles already placed (spacing between footprints). */
static int tl_sim_free_spot(const tl_sim_world_t *w, const tl_sim_trace_t *tr, double x, double y,
                            double r, double spacing)
{
    uint32_t i;
    for (i = 0; i < tr->n; i++) {
        double dx = tr->x[i] - x, dy = tr->y[i] - y, c = r + TL_SIM_CLEARANCE;
        if (dx * dx + dy * dy < c * c) {
            return 0;
        }
    }
    for (i = 0; i < w->n_obs; i++) {
        const tl_sim_obstacle_t *ob = &w->obs[i];
        double d;
        if (!ob->bumpable) {
            continue;
        }
        if (ob->kind == TL_SIM_OB_ELLIPSOID || ob->kind == TL_SIM_OB_CYLINDER) {
            double dx = ob->x - x, dy = ob->y - y;
            d = sqrt(dx * dx + dy * dy) - ob->r;
        } else {
            d = tl_sim_footprint_distance(ob, x, y, x, y);
        }
        if (d < r + spacing) {
            return 0;
        }
    }
    return 1;
}

static void tl_sim_tint(tl_sim_rng_t *rng, tl_sim_obstacle_t *ob, double amount)
{
    double common = 1.0 + amount * tl_sim_rng_gauss(rng);
    int i;
    for (i = 0; i < 3; i++) {
        double t = common * (1.0 + 0.4 * amount * tl_sim_rng_gauss(rng));
        ob->tint[i] = t < 0.7 ? 0.7 : (t > 1.3 ? 1.3 : t);
    }
}

static int tl_sim_add(tl_sim_world_t *w, tl_sim_obstacle_t *ob, tl_sim_rng_t *rng, double tint,
                      char *msg, size_t msg_len)
{
    tl_sim_tint(rng, ob, tint);
    if (tl_sim_add_obstacle(w, ob) < 0) {
        (void)snprintf(msg, msg_len, "scenario needs more than %u obstacles",
                       (unsigned)TL_SIM_MAX_OBSTACLES);
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

/* A bush: a main blob and a few smaller ones around it. */
static int tl_sim_add_bush(tl_sim_world_t *w, tl_sim_rng_t *rng, double x, double y, double r,
                           double rz, uint8_t mat, char *msg, size_t msg_len)
{
    tl_sim_obstacle_t ob = tl_sim_make_bush(x, y, r, rz, mat);
    uint64_t tex = tl_sim_rng_u64(rng);
    int i, parts = 1 + (int)(tl_sim_rng_unit(rng) * 3.0), rc;
    ob.tex_seed = tex;
    rc = tl_sim_add(w, &ob, rng, 0.08, msg, msg_len);
    for (i = 0; rc == TL_OK && i < parts; i++) {
        double a = tl_sim_rng_unit(rng), d = r * tl_sim_rng_range(rng, 0.3, 0.6);
        double pr = r * tl_sim_rng_range(rng, 0.5, 0.75), pz = rz * tl_sim_rng_range(rng, 0.6, 0.9);
        tl_sim_obstacle_t part = tl_sim_make_bush(x + d * tl_sim_cos(a), y + d * tl_sim_sin(a), pr,
                                                  pz, mat);
        part.tex_seed = tex;
        part.tint[0] = ob.tint[0];
        part.tint[1] = ob.tint[1];
        part.tint[2] = ob.tint[2];
        if (tl_sim_add_obstacle(w, &part) < 0) {
            (void)snprintf(msg, msg_len, "scenario needs more than %u obstacles",
                           (unsigned)TL_SIM_MAX_OBSTACLES);
            rc = TL_ERR_NOMEM;
        }
    }
    return rc;
}

static int tl_sim_add_tree(tl_sim_world_t *w, tl_sim_rng_t *rng, double x, double y, double r,
                           char *msg, size_t msg_len)
{
    /* One draw per declaration: the order of evaluation of a call's
     * arguments is unspecified in C, and compilers do differ. */
    double h = tl_sim_rng_range(rng, 3.0, 5.0);
    double cr = tl_sim_rng_range(rng, 1.4, 2.6);
    double cz = tl_sim_rng_range(rng, 1.2, 2.0);
    double ox = tl_sim_rng_range(rng, -0.3, 0.3);
    double oy = tl_sim_rng_range(rng, -0.3, 0.3);
    tl_sim_obstacle_t trunk = tl_sim_make_cylinder(x, y, r, h + cz * 0.5, TL_SIM_MAT_TRUNK);
    tl_sim_obstacle_t crown = tl_sim_make_bush(x + ox, y + oy, cr, cz, TL_SIM_MAT_CANOPY);
    int rc = tl_sim_add(w, &trunk, rng, 0.1, msg, msg_len);
    crown.z = h + cz * 0.6;
    return rc == TL_OK ? tl_sim_add(w, &crown, rng, 0.08, msg, msg_len) : rc;
}

/* A mesh fence across a path: centre (x, y), the path heading, extents to
 * the left and right, with T-posts at the ends and every 2 m. */
static int tl_sim_add_fence(tl_sim_world_t *w, tl_sim_rng_t *rng, double x, double y,
                            double heading, double left, double right, char *msg, size_t msg_len)
{
    double lx = -tl_sim_sin(heading), ly = tl_sim_cos(heading);
    double x0 = x - right * lx, y0 = y - right * ly, x1 = x + left * lx, y1 = y + left * ly;
    double len = left + right, s = 0.0;
    uint32_t k, gaps = 1u + (uint32_t)(len / 2.0);
    tl_sim_obstacle_t f = tl_sim_make_fence(x0, y0, x1, y1, 1.2);
    int rc = tl_sim_add(w, &f, rng, 0.03, msg, msg_len);
    /* gaps + 1 posts; s is summed as it always was (the scenarios' digests). */
    for (k = 0; rc == TL_OK && k <= gaps; k++) {
        /* Posts stand just behind the mesh (on the far side). */
        tl_sim_obstacle_t p = tl_sim_make_cylinder(x0 + s * lx + 0.04 * tl_sim_cos(heading),
                                                   y0 + s * ly + 0.04 * tl_sim_sin(heading), 0.025,
                                                   1.3, TL_SIM_MAT_METAL);
        rc = tl_sim_add(w, &p, rng, 0.05, msg, msg_len);
        s += len / (double)gaps;
    }
    return rc;
}

static void tl_sim_add_path(tl_sim_world_t *w, const double *xy, uint32_t n, double half_width,
                            uint8_t mat, uint8_t verge, double verge_width)
{
    tl_sim_terrain_t *t = &w->terrain;
    tl_sim_path_t *p;
    uint32_t i;
    if (t->n_paths >= TL_SIM_MAX_PATHS) {
        return;
    }
    p = &t->paths[t->n_paths++];
    memset(p, 0, sizeof(*p));
    for (i = 0; i < n && i < TL_SIM_MAX_PATH_POINTS; i++) {
        p->x[i] = xy[2u * i];
        p->y[i] = xy[2u * i + 1u];
    }
    p->n = i;
    p->half_width = half_width;
    p->edge_noise = 0.25;
    p->material = mat;
    p->verge_material = verge;
    p->verge_width = verge_width;
}

static void tl_sim_add_patch(tl_sim_world_t *w, double x, double y, double rx, double ry,
                             uint8_t mat)
{
    tl_sim_terrain_t *t = &w->terrain;
    if (t->n_patches < TL_SIM_MAX_PATCHES) {
        tl_sim_patch_t *p = &t->patches[t->n_patches++];
        p->x = x;
        p->y = y;
        p->rx = rx;
        p->ry = ry;
        p->material = mat;
    }
}

/* Follow a polyline's vertices from index `from` to `to` (inclusive). */
static void tl_sim_follow(tl_sim_route_t *r, const double *xy, uint32_t from, uint32_t to)
{
    uint32_t i;
    for (i = from; i <= to; i++) {
        tl_sim_route_goto(r, xy[2u * i], xy[2u * i + 1u], TL_SIM_SPEED);
    }
}

/* Scatter up to `count` obstacles of a kind over a box, rejecting spots too
 * close to the route or to other obstacles. */
typedef enum { TL_SIM_SCATTER_TREE, TL_SIM_SCATTER_BUSH, TL_SIM_SCATTER_POST } tl_sim_scatter_kind_t;

typedef struct {
    double x0, x1, y0, y1;
    double r0, r1;          /* footprint radius range */
    double z0, z1;          /* bush height radius or post height range */
    double spacing;
    uint8_t mat;
    /* Keep out of the central band |y - band_y| < band (0 = none). */
    double band_y, band;
} tl_sim_scatter_t;

static int tl_sim_scatter(tl_sim_world_t *w, tl_sim_rng_t *rng, const tl_sim_trace_t *tr,
                          tl_sim_scatter_kind_t kind, const tl_sim_scatter_t *sp, uint32_t count,
                          char *msg, size_t msg_len)
{
    uint32_t placed = 0, tries;
    int rc = TL_OK;
    for (tries = 0; rc == TL_OK && placed < count && tries < count * 40u; tries++) {
        double x = tl_sim_rng_range(rng, sp->x0, sp->x1), y = tl_sim_rng_range(rng, sp->y0, sp->y1);
        double r = tl_sim_rng_range(rng, sp->r0, sp->r1), z = tl_sim_rng_range(rng, sp->z0, sp->z1);
        double dy = y - sp->band_y;
        if (sp->band > 0.0 && dy < sp->band && dy > -sp->band) {
            continue;
        }
        if (!tl_sim_free_spot(w, tr, x, y, r, sp->spacing)) {
            continue;
        }
        if (kind == TL_SIM_SCATTER_TREE) {
            rc = tl_sim_add_tree(w, rng, x, y, r, msg, msg_len);
        } else if (kind == TL_SIM_SCATTER_BUSH) {
            rc = tl_sim_add_bush(w, rng, x, y, r, z, sp->mat, msg, msg_len);
        } else {
            tl_sim_obstacle_t p = tl_sim_make_cylinder(x, y, r, z, sp->mat);
            rc = tl_sim_add(w, &p, rng, 0.06, msg, msg_len);
        }
        placed++;
    }
    return rc;
}

static double tl_sim_heading_of(double x0, double y0, double x1, double y1)
{
    return tl_sim_atan2_turns(y1 - y0, x1 - x0);
}

/* ---- fences -------------------------------------------------------------- */

static int tl_sim_build_fences(tl_sim_world_t *w, tl_sim_rng_t *rng, char *msg, size_t msg_len)
{
    /* The fences stand 5 m and 12.5 m along the path (at 0.8 m/s both are
     * reached within 300 frames: the README's runs), across the segments
     * (0, 0)-(8, 0.6) and (8, 0.6)-(20, 0.8). */
    static const double path[] = {-8, 0, 0, 0, 8, 0.6, 20, 0.8, 27, -0.4, 35, -1.0, 48, 0.0};
    const double bf = (double)w->cfg.bumper_forward_mm * 0.001;
    tl_sim_route_t *r = &w->route;
    tl_sim_trace_t tr;
    tl_sim_scatter_t sp;
    double h1 = tl_sim_heading_of(0, 0, 8, 0.6), h2 = tl_sim_heading_of(8, 0.6, 20, 0.8);
    double c1 = tl_sim_cos(h1), s1 = tl_sim_sin(h1), c2 = tl_sim_cos(h2), s2 = tl_sim_sin(h2);
    double f1x = 5.0 * c1, f1y = 5.0 * s1, f2x = 8.0 + 4.5 * c2, f2y = 0.6 + 4.5 * s2;
    int rc;

    w->terrain.base = TL_SIM_MAT_LITTER;
    w->terrain.alt = TL_SIM_MAT_GRASS;
    w->terrain.alt_scale = 6.0;
    w->terrain.alt_threshold = 0.15;
    tl_sim_add_path(w, path, 7, 1.0, TL_SIM_MAT_DIRT, TL_SIM_MAT_GRASS, 1.0);
    w->backdrop.dist = 55.0;
    w->backdrop.base = 9.0;
    w->backdrop.amp = 5.0;
    w->light.ambient = 0.5;

    /* Route: along the path into fence 1, bump, back off, round its left
     * end close by, back to the path, into fence 2, bump, back off, round
     * its right end, on along the path. */
    tl_sim_route_start(r, 0.0, 0.0, h1);
    tl_sim_route_move(r, 5.0 - bf, TL_SIM_SPEED);
    tl_sim_route_wait(r, 1.0);
    tl_sim_route_move(r, -1.0, TL_SIM_BACK_SPEED);
    tl_sim_route_goto(r, f1x - 0.8 * c1 - 2.1 * s1, f1y - 0.8 * s1 + 2.1 * c1, TL_SIM_SPEED);
    tl_sim_route_goto(r, f1x + 0.8 * c1 - 2.1 * s1, f1y + 0.8 * s1 + 2.1 * c1, TL_SIM_SPEED);
    tl_sim_route_goto(r, 8.0, 0.6, TL_SIM_SPEED);
    tl_sim_route_face(r, h2);
    tl_sim_route_move(r, 4.5 - bf, TL_SIM_SPEED);
    tl_sim_route_wait(r, 1.0);
    tl_sim_route_move(r, -1.0, TL_SIM_BACK_SPEED);
    tl_sim_route_goto(r, f2x - 0.8 * c2 + 2.1 * s2, f2y - 0.8 * s2 - 2.1 * c2, TL_SIM_SPEED);
    tl_sim_route_goto(r, f2x + 0.8 * c2 + 2.1 * s2, f2y + 0.8 * s2 - 2.1 * c2, TL_SIM_SPEED);
    tl_sim_route_goto(r, f2x + 3.0 * c2, f2y + 3.0 * s2, TL_SIM_SPEED);
    tl_sim_follow(r, path, 3, 5);

    rc = tl_sim_add_fence(w, rng, f1x, f1y, h1, 1.5, 3.5, msg, msg_len);
    if (rc == TL_OK) {
        rc = tl_sim_add_fence(w, rng, f2x, f2y, h2, 3.5, 1.5, msg, msg_len);
    }
    if (rc != TL_OK || (rc = tl_sim_trace(w, &tr)) != TL_OK) {
        return rc;
    }
    /* Woods on both sides of the path, bushes along its edges. */
    memset(&sp, 0, sizeof(sp));
    sp.x0 = -10.0;
    sp.x1 = 52.0;
    sp.y0 = -18.0;
    sp.y1 = 18.0;
    sp.band = 2.8;
    sp.r0 = 0.12;
    sp.r1 = 0.3;
    sp.spacing = 1.6;
    rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_TREE, &sp, 150, msg, msg_len);
    if (rc == TL_OK) {
        sp.y0 = -6.0;
        sp.y1 = 6.0;
        sp.band = 2.0;
        sp.r0 = 0.4;
        sp.r1 = 0.9;
        sp.z0 = 0.4;
        sp.z1 = 0.8;
        sp.spacing = 0.3;
        sp.mat = TL_SIM_MAT_BUSH;
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 30, msg, msg_len);
    }
    tl_sim_trace_free(&tr);
    return rc;
}

/* ---- barrier ------------------------------------------------------------- */

static int tl_sim_build_barrier(tl_sim_world_t *w, tl_sim_rng_t *rng, char *msg, size_t msg_len)
{
    static const double track[] = {-10, -12, 8, -3, 20, 1, 40, 8};
    const double bf = (double)w->cfg.bumper_forward_mm * 0.001;
    tl_sim_route_t *r = &w->route;
    tl_sim_trace_t tr;
    tl_sim_scatter_t sp;
    tl_sim_obstacle_t barrier = tl_sim_make_box(14.0, 0.0, 2.5, 0.15, 1.0, 0.25, TL_SIM_MAT_BARRIER);
    int rc, i;

    w->terrain.base = TL_SIM_MAT_GRASS;
    w->terrain.alt = TL_SIM_MAT_DRY_GRASS;
    w->terrain.alt_scale = 8.0;
    w->terrain.alt_threshold = 0.1;
    tl_sim_add_path(w, track, 4, 0.7, TL_SIM_MAT_DIRT, TL_SIM_MAT_COUNT, 0.0);
    tl_sim_add_patch(w, 4.0, 2.5, 2.5, 1.6, TL_SIM_MAT_GRAVEL);
    tl_sim_add_patch(w, 24.0, -3.0, 3.0, 2.0, TL_SIM_MAT_GRAVEL);
    w->backdrop.dist = 110.0;
    w->backdrop.base = 5.0;
    w->backdrop.amp = 5.0;
    w->backdrop.gap = 0.35;

    /* Route: straight into the barrier, back off, round its open (left)
     * end, back to the line and on to the goal. */
    tl_sim_route_start(r, 0.0, 0.0, 0.0);
    tl_sim_route_move(r, 14.0 - 0.15 - bf, TL_SIM_SPEED);
    tl_sim_route_wait(r, 1.0);
    tl_sim_route_move(r, -2.0, TL_SIM_BACK_SPEED);
    tl_sim_route_goto(r, 12.0, 3.8, TL_SIM_SPEED);
    tl_sim_route_goto(r, 16.5, 3.8, TL_SIM_SPEED);
    tl_sim_route_goto(r, 20.0, 0.0, TL_SIM_SPEED);
    tl_sim_route_goto(r, 32.0, 0.0, TL_SIM_SPEED);

    barrier.tint[0] = barrier.tint[1] = barrier.tint[2] = 1.0;
    if (tl_sim_add_obstacle(w, &barrier) < 0) {
        return TL_ERR_NOMEM;
    }
    if ((rc = tl_sim_trace(w, &tr)) != TL_OK) {
        return rc;
    }
    /* Dense bushes close the right end of the barrier, a clump stands off
     * its left end; more are scattered over the field, trees far out. */
    for (i = 0; rc == TL_OK && i < 16; i++) {
        double x = tl_sim_rng_range(rng, 12.0, 17.5), y = tl_sim_rng_range(rng, -7.5, -2.9);
        double rr = tl_sim_rng_range(rng, 0.6, 1.1);
        if (tl_sim_free_spot(w, &tr, x, y, rr, -0.5)) {
            rc = tl_sim_add_bush(w, rng, x, y, rr, tl_sim_rng_range(rng, 0.6, 1.0), TL_SIM_MAT_BUSH,
                                 msg, msg_len);
        }
    }
    memset(&sp, 0, sizeof(sp));
    sp.x0 = 11.0;
    sp.x1 = 17.0;
    sp.y0 = 5.5;
    sp.y1 = 9.0;
    sp.r0 = 0.5;
    sp.r1 = 0.9;
    sp.z0 = 0.5;
    sp.z1 = 0.9;
    sp.spacing = -0.2;
    sp.mat = TL_SIM_MAT_BUSH;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 6, msg, msg_len);
    }
    sp.x0 = -5.0;
    sp.x1 = 45.0;
    sp.y0 = -15.0;
    sp.y1 = 15.0;
    sp.r0 = 0.3;
    sp.r1 = 0.8;
    sp.z0 = 0.3;
    sp.z1 = 0.7;
    sp.spacing = 1.0;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 22, msg, msg_len);
    }
    sp.y0 = -30.0;
    sp.y1 = 30.0;
    sp.band = 14.0;
    sp.r0 = 0.15;
    sp.r1 = 0.35;
    sp.spacing = 2.0;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_TREE, &sp, 10, msg, msg_len);
    }
    tl_sim_trace_free(&tr);
    return rc;
}

/* ---- desert -------------------------------------------------------------- */

static int tl_sim_build_desert(tl_sim_world_t *w, tl_sim_rng_t *rng, char *msg, size_t msg_len)
{
    static const double main_path[] = {-8, 0, 0, 0, 12, 1, 22, -1, 34, 0, 46, 2};
    static const double side1[] = {12, 1, 18, 8, 24, 13};
    static const double side2[] = {22, -1, 28, -8, 31, -15};
    static const double side3[] = {34, 0, 36.5, 4.5};
    const double bf = (double)w->cfg.bumper_forward_mm * 0.001;
    tl_sim_route_t *r = &w->route;
    tl_sim_material_t *m = w->mat;
    tl_sim_trace_t tr;
    tl_sim_scatter_t sp;
    double hb, bx = 37.6, by = 6.3, br = 0.8, bz = 0.7, reff, q;
    int rc;

    /* Dry palette: ground and vegetation differ little in colour. */
    m[TL_SIM_MAT_DRY_GRASS].rgb[0] = 164;
    m[TL_SIM_MAT_DRY_GRASS].rgb[1] = 148;
    m[TL_SIM_MAT_DRY_GRASS].rgb[2] = 108;
    m[TL_SIM_MAT_DIRT].rgb[0] = 176;
    m[TL_SIM_MAT_DIRT].rgb[1] = 154;
    m[TL_SIM_MAT_DIRT].rgb[2] = 122;
    m[TL_SIM_MAT_MOWED].rgb[0] = 170;
    m[TL_SIM_MAT_MOWED].rgb[1] = 157;
    m[TL_SIM_MAT_MOWED].rgb[2] = 118;
    m[TL_SIM_MAT_MOWED].stripe_amp = 0.045;
    m[TL_SIM_MAT_MOWED].stripe_width = 0.5;
    /* Sage-like brush of the dry grass's own hue (the same R/G and G/B) and
     * nearly its brightness: colour alone cannot tell them apart, their
     * texture (leaf clusters and the gaps between them) and contrast can
     * (the paper's desert test; the ablation shows it). */
    m[TL_SIM_MAT_BUSH].rgb[0] = 158;
    m[TL_SIM_MAT_BUSH].rgb[1] = 143;
    m[TL_SIM_MAT_BUSH].rgb[2] = 104;
    m[TL_SIM_MAT_BUSH].hue_amp = 0.03;
    m[TL_SIM_MAT_BUSH].speckle_amp = 0.30;
    m[TL_SIM_MAT_BUSH].dark_frac = 0.22;
    w->light.sky_horizon[0] = 214;
    w->light.sky_horizon[1] = 214;
    w->light.sky_horizon[2] = 212;
    w->light.haze_rgb[0] = 200;
    w->light.haze_rgb[1] = 192;
    w->light.haze_rgb[2] = 180;
    w->light.cloud_cover = -0.1;
    w->light.ambient = 0.6;
    w->backdrop.dist = 150.0;
    w->backdrop.base = 8.0;
    w->backdrop.amp = 9.0;
    w->backdrop.scale = 60.0;
    w->backdrop.rgb[0] = 150;
    w->backdrop.rgb[1] = 136;
    w->backdrop.rgb[2] = 118;

    w->terrain.base = TL_SIM_MAT_DRY_GRASS;
    w->terrain.alt = TL_SIM_MAT_DIRT;
    w->terrain.alt_scale = 5.0;
    w->terrain.alt_threshold = 0.2;
    tl_sim_add_path(w, main_path, 6, 1.3, TL_SIM_MAT_MOWED, TL_SIM_MAT_COUNT, 0.0);
    tl_sim_add_path(w, side1, 3, 1.0, TL_SIM_MAT_MOWED, TL_SIM_MAT_COUNT, 0.0);
    tl_sim_add_path(w, side2, 3, 1.0, TL_SIM_MAT_MOWED, TL_SIM_MAT_COUNT, 0.0);
    tl_sim_add_path(w, side3, 2, 1.0, TL_SIM_MAT_MOWED, TL_SIM_MAT_COUNT, 0.0);

    /* Route: the mowed path to the third side path, up it into the bush at
     * its end, back out and on along the main path. */
    tl_sim_route_start(r, 0.0, 0.0, 0.0);
    tl_sim_follow(r, main_path, 2, 4);
    hb = tl_sim_heading_of(34.0, 0.0, bx, by);
    tl_sim_route_face(r, hb);
    /* Stop with the bumper on the bush's cross-section at bumper height. */
    q = (0.3 - bz * 0.8) / bz;
    reff = br * sqrt(1.0 - q * q);
    tl_sim_route_move(r, sqrt((bx - 34.0) * (bx - 34.0) + by * by) - reff - bf + 0.01, 0.5);
    tl_sim_route_wait(r, 1.0);
    tl_sim_route_move(r, -1.5, TL_SIM_BACK_SPEED);
    tl_sim_route_goto(r, 34.0, 0.0, TL_SIM_SPEED);
    tl_sim_route_goto(r, 42.0, 4.0 / 3.0, TL_SIM_SPEED);
    {
        tl_sim_obstacle_t bush = tl_sim_make_bush(bx, by, br, bz, TL_SIM_MAT_BUSH);
        if ((rc = tl_sim_add(w, &bush, rng, 0.05, msg, msg_len)) != TL_OK) {
            return rc;
        }
    }
    if ((rc = tl_sim_trace(w, &tr)) != TL_OK) {
        return rc;
    }
    memset(&sp, 0, sizeof(sp));
    sp.x0 = -8.0;
    sp.x1 = 50.0;
    sp.y0 = -16.0;
    sp.y1 = 16.0;
    sp.r0 = 0.3;
    sp.r1 = 0.9;
    sp.z0 = 0.3;
    sp.z1 = 0.75;
    sp.spacing = 0.6;
    sp.mat = TL_SIM_MAT_BUSH;
    rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 80, msg, msg_len);
    /* Brush lines the paths too, where the camera sees it near enough for
     * its texture to show. */
    sp.x0 = -2.0;
    sp.x1 = 46.0;
    sp.y0 = -5.0;
    sp.y1 = 7.0;
    sp.spacing = 0.4;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 40, msg, msg_len);
    }
    tl_sim_trace_free(&tr);
    return rc;
}

/* ---- posts --------------------------------------------------------------- */

static int tl_sim_build_posts(tl_sim_world_t *w, tl_sim_rng_t *rng, char *msg, size_t msg_len)
{
    const double bf = (double)w->cfg.bumper_forward_mm * 0.001;
    tl_sim_route_t *r = &w->route;
    tl_sim_trace_t tr;
    tl_sim_scatter_t sp;
    tl_sim_vpose_t end;
    double pr = 0.04;
    int rc;

    w->terrain.base = TL_SIM_MAT_GRASS;
    w->terrain.alt = TL_SIM_MAT_DRY_GRASS;
    w->terrain.alt_scale = 7.0;
    w->terrain.alt_threshold = 0.25;
    tl_sim_add_patch(w, 9.0, -3.0, 3.0, 2.0, TL_SIM_MAT_GRAVEL);
    tl_sim_add_patch(w, 20.0, 3.0, 4.0, 2.5, TL_SIM_MAT_DIRT);
    w->backdrop.dist = 100.0;
    w->backdrop.base = 6.0;
    w->backdrop.amp = 4.0;
    w->backdrop.gap = 0.5;

    /* Route: a slalom of arcs, then straight into one post. */
    tl_sim_route_start(r, 0.0, 0.0, 0.0);
    tl_sim_route_move(r, 3.0, TL_SIM_SPEED);
    tl_sim_route_arc(r, 0.06, 7.0, TL_SIM_SPEED);
    tl_sim_route_arc(r, -0.12, 7.0, TL_SIM_SPEED);
    tl_sim_route_arc(r, 0.12, 7.0, TL_SIM_SPEED);
    tl_sim_route_arc(r, -0.06, 7.0, TL_SIM_SPEED);
    tl_sim_route_move(r, 4.0, TL_SIM_SPEED);
    tl_sim_route_move(r, 2.0, 0.5);
    end.x = r->x;
    end.y = r->y;
    end.h = r->h;
    tl_sim_route_wait(r, 1.0);
    tl_sim_route_move(r, -1.0, TL_SIM_BACK_SPEED);
    tl_sim_route_turn(r, 0.25, 0.125);
    tl_sim_route_move(r, 3.0, TL_SIM_SPEED);
    {
        /* The post the bumper meets at the end of the straight. */
        double d = bf + pr - 0.01;
        tl_sim_obstacle_t post = tl_sim_make_cylinder(end.x + d * tl_sim_cos(end.h),
                                                      end.y + d * tl_sim_sin(end.h), pr, 1.2,
                                                      TL_SIM_MAT_PVC);
        if ((rc = tl_sim_add(w, &post, rng, 0.03, msg, msg_len)) != TL_OK) {
            return rc;
        }
    }
    if ((rc = tl_sim_trace(w, &tr)) != TL_OK) {
        return rc;
    }
    memset(&sp, 0, sizeof(sp));
    /* Wooden posts along the slalom, near enough for the stereo to see and
     * label them (so the learner can learn what a post looks like), and
     * waist-high stakes of the same wood. A found post of that height
     * spans two or more window rows (the window is 0.1 radian), so
     * singleton removal never touched one. Hence also knee-high stakes,
     * 0.4 to 0.5 m: their top lies below the horizon with ground behind
     * it, and at 3 to 6 m one stake is about one window, so a found stake
     * can be a single obstacle window among ground, which singleton
     * removal erases (the paper's Test 10: 123 of the 3679 windows found
     * on them in 300 frames at 320 x 240, seed 1). They stand 0.3 to 0.4 m
     * wide, so their inside is wider than the truth's boundary margin. */
    sp.x0 = 2.0;
    sp.x1 = 36.0;
    sp.y0 = -6.0;
    sp.y1 = 6.0;
    sp.spacing = 0.8;
    sp.r0 = 0.09;
    sp.r1 = 0.14;
    sp.z0 = 1.0;
    sp.z1 = 1.4;
    sp.mat = TL_SIM_MAT_WOOD;
    rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_POST, &sp, 24, msg, msg_len);
    sp.spacing = 0.6;
    sp.r0 = 0.12;
    sp.r1 = 0.18;
    sp.z0 = 0.7;
    sp.z1 = 0.9;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_POST, &sp, 50, msg, msg_len);
    }
    sp.r0 = 0.15;
    sp.r1 = 0.2;
    sp.z0 = 0.4;
    sp.z1 = 0.5;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_POST, &sp, 150, msg, msg_len);
    }
    /* Thin white and metal posts, farther out. */
    sp.x1 = 40.0;
    sp.y0 = -9.0;
    sp.y1 = 9.0;
    sp.spacing = 1.5;
    sp.r0 = 0.03;
    sp.r1 = 0.05;
    sp.z0 = 1.0;
    sp.z1 = 1.5;
    sp.mat = TL_SIM_MAT_PVC;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_POST, &sp, 10, msg, msg_len);
    }
    sp.r0 = 0.022;
    sp.r1 = 0.03;
    sp.z0 = 1.1;
    sp.z1 = 1.4;
    sp.mat = TL_SIM_MAT_METAL;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_POST, &sp, 8, msg, msg_len);
    }
    sp.y0 = -25.0;
    sp.y1 = 25.0;
    sp.band = 12.0;
    sp.r0 = 0.4;
    sp.r1 = 0.8;
    sp.z0 = 0.4;
    sp.z1 = 0.8;
    sp.spacing = 1.0;
    sp.mat = TL_SIM_MAT_BUSH;
    if (rc == TL_OK) {
        rc = tl_sim_scatter(w, rng, &tr, TL_SIM_SCATTER_BUSH, &sp, 10, msg, msg_len);
    }
    tl_sim_trace_free(&tr);
    return rc;
}

int tl_sim_scenario_build(tl_sim_world_t *w, char *msg, size_t msg_len)
{
    tl_sim_rng_t rng;
    int rc;
    tl_sim_rng_seed(&rng, w->wseed, 0x5CE4Eu);
    switch (w->scenario) {
    case 0: rc = tl_sim_build_fences(w, &rng, msg, msg_len); break;
    case 1: rc = tl_sim_build_barrier(w, &rng, msg, msg_len); break;
    case 2: rc = tl_sim_build_desert(w, &rng, msg, msg_len); break;
    default: rc = tl_sim_build_posts(w, &rng, msg, msg_len); break;
    }
    if (rc == TL_OK && w->route.overflow) {
        (void)snprintf(msg, msg_len, "scenario route needs more than %u legs",
                       (unsigned)TL_SIM_MAX_LEGS);
        rc = TL_ERR_CONFIG;
    }
    return rc;
}
