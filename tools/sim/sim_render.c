/*
 * Rendering: one ray per pixel (sim_raycast.c) cast into the ground plane
 * z = 0, a distant backdrop ring, the sky, and the obstacles. Obstacles are
 * rasterised inside their projected bounding boxes into a depth buffer, so
 * a pixel only tests the few obstacles that can cover it. Mesh fences are a
 * translucent layer on top: their coverage of a pixel is the box-filtered
 * strand pattern, so a far fence turns into an orange haze over what lies
 * behind it, as a camera sees it. Then the scene truth per pixel.
 *
 * May call: sim_noise.c, sim_model.c (ground materials), sim_raycast.c.
 */
#include "sim_internal.h"

#include <string.h>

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
