/*
 * Stereo range points. For each pixel of a subsampled grid the true depth
 * (from the renderer's depth buffer) becomes a disparity d = f B / Z, which
 * gets Gaussian noise of disp_sigma pixels, so depth error grows with Z^2
 * as in a real stereo pair, plus occasional mismatches. Points go missing
 * where the image is flat (no texture to match), at random, beyond the
 * maximum range, and on sky. A window straddling a depth edge takes the
 * nearer depth (foreground fattening), and a mesh fence returns itself with
 * the probability of its coverage. The measured point is placed in ENU
 * through the nominal mounting and the recorded pose, so pose error and
 * the body wobble the pose does not report move it, as on a vehicle. The
 * core's geometric labeller then labels the points.
 *
 * May call: sim_noise.c (and the core).
 */
#include "sim_internal.h"

#define TL_SIM_FATTEN_RATE 0.5      /* share of grid points that see a depth edge's near side */

static uint8_t tl_sim_surf_class(uint32_t surf)
{
    if (surf == TL_SIM_SURF_SKY) {
        return TL_SIM_CLASS_SKY;
    }
    return surf == TL_SIM_SURF_GROUND ? TL_SIM_CLASS_GROUND : TL_SIM_CLASS_OBSTACLE;
}

/* Local contrast: max - min intensity over the 3 x 3 neighbourhood. */
static uint32_t tl_sim_contrast(const uint8_t *gray, uint32_t W, uint32_t H, uint32_t u, uint32_t v)
{
    uint32_t lo = 255, hi = 0, x, y;
    uint32_t x0 = u > 0u ? u - 1u : 0u, x1 = u + 1u < W ? u + 1u : W - 1u;
    uint32_t y0 = v > 0u ? v - 1u : 0u, y1 = v + 1u < H ? v + 1u : H - 1u;
    for (y = y0; y <= y1; y++) {
        for (x = x0; x <= x1; x++) {
            uint32_t g = gray[(size_t)y * W + x];
            lo = g < lo ? g : lo;
            hi = g > hi ? g : hi;
        }
    }
    return hi - lo;
}

/* The surface stereo matches at pixel idx: a fence in front (with the
 * probability of its coverage) or the opaque surface. */
static int tl_sim_matched(const tl_sim_scratch_t *s, size_t idx, double pick, double *z,
                          uint8_t *cls)
{
    if (s->fence_id[idx] != TL_SIM_NO_FENCE && pick < s->fence_cover[idx]) {
        *z = s->fence_depth[idx];
        *cls = TL_SIM_CLASS_OBSTACLE;
        return 1;
    }
    if (s->surf[idx] == TL_SIM_SURF_SKY) {
        return 0;
    }
    *z = s->depth[idx];
    *cls = tl_sim_surf_class(s->surf[idx]);
    return 1;
}

static int32_t tl_sim_round_mm(double m)
{
    return (int32_t)tl_sim_floor(m * 1000.0 + 0.5);
}

int tl_sim_render_points(const tl_sim_world_t *w, uint32_t k, const tl_sim_camera_t *cam,
                         tl_sim_frame_t *f)
{
    const tl_config_t *cfg = &w->cfg;
    const tl_sim_scratch_t *s = f->scratch;
    const uint32_t W = f->width, H = f->height, step = w->point_step;
    const double fb = cam->fx * w->baseline;
    const double max_r = (double)TL_SIM_STEREO_MAX_RANGE_MM * 0.001;
    /* Nominal mounting (no wobble) and the recorded pose. */
    const double cp = (double)tl_cos_q16(cfg->cam_pitch) / 65536.0;
    const double sp = (double)tl_sin_q16(cfg->cam_pitch) / 65536.0;
    const double cr = (double)tl_cos_q16(cfg->cam_roll) / 65536.0;
    const double sr = (double)tl_sin_q16(cfg->cam_roll) / 65536.0;
    const double ch = (double)tl_cos_q16(f->pose.heading) / 65536.0;
    const double sh = (double)tl_sin_q16(f->pose.heading) / 65536.0;
    const double rv[3] = {-sr * sp, -cr, -sr * cp};
    const double dv[3] = {-cr * sp, sr, -cr * cp};
    const double fv[3] = {cp, 0.0, -sp};
    const double off[3] = {(double)cfg->cam_forward_mm * 0.001, (double)cfg->cam_left_mm * 0.001,
                           (double)cfg->cam_height_mm * 0.001};
    uint32_t u, v, n = 0;
    for (v = step / 2u; v < H; v += step) {
        for (u = step / 2u; u < W; u += step) {
            size_t idx = (size_t)v * W + u;
            uint64_t h = tl_sim_hash(w->wseed ^ 0x57E4E0u, (int64_t)k, (int64_t)u, (int64_t)v);
            uint64_t h2 = tl_sim_mix64(h), h3 = tl_sim_mix64(h2), h4 = tl_sim_mix64(h3);
            double z, disp, a, b, pc[3], pv[3], range, dl;
            uint8_t cls;
            tl_point_t *p;
            int i;
            if (!tl_sim_matched(s, idx, tl_sim_unit(h), &z, &cls)) {
                continue;
            }
            if (tl_sim_unit(h2) < TL_SIM_FATTEN_RATE) {
                /* The matching window reaches a neighbour: keep the nearer. */
                int32_t su = (int32_t)((h2 >> 8) % 3u) - 1, sv = (int32_t)((h2 >> 16) % 3u) - 1;
                int32_t nu = (int32_t)u + su, nv = (int32_t)v + sv;
                double z2;
                uint8_t c2;
                if (nu >= 0 && nv >= 0 && nu < (int32_t)W && nv < (int32_t)H &&
                    tl_sim_matched(s, (size_t)nv * W + (size_t)nu, tl_sim_unit(h4), &z2, &c2) &&
                    z2 < z) {
                    z = z2;
                    cls = c2;
                }
            }
            if (tl_sim_unit(h3) < w->dropout_rate) {
                continue;
            }
            if (tl_sim_contrast(s->gray, W, H, u, v) < (uint32_t)w->flat_contrast &&
                tl_sim_unit(tl_sim_mix64(h4)) < w->flat_dropout_rate) {
                continue;
            }
            disp = fb / z;
            if (tl_sim_unit(tl_sim_mix64(h4 + 1u)) < w->outlier_rate) {
                disp *= 0.6 + 0.8 * tl_sim_unit(tl_sim_mix64(h4 + 2u));
            } else {
                disp += w->disp_sigma * tl_sim_hash_gauss(tl_sim_mix64(h4 + 3u));
            }
            if (disp <= 0.0) {
                continue;
            }
            z = fb / disp;
            a = ((double)u + 0.5 - cam->cx) / cam->fx;
            b = ((double)v + 0.5 - cam->cy) / cam->fy;
            dl = sqrt(1.0 + a * a + b * b);
            range = z * dl;
            if (range > max_r) {
                continue;
            }
            pc[0] = a * z;
            pc[1] = b * z;
            pc[2] = z;
            for (i = 0; i < 3; i++) {
                pv[i] = off[i] + rv[i] * pc[0] + dv[i] * pc[1] + fv[i] * pc[2];
            }
            p = &f->points[n];
            p->x_mm = f->pose.x_mm + tl_sim_round_mm(pv[0] * ch - pv[1] * sh);
            p->y_mm = f->pose.y_mm + tl_sim_round_mm(pv[0] * sh + pv[1] * ch);
            p->z_mm = f->pose.z_mm + tl_sim_round_mm(pv[2]);
            p->u = (uint16_t)u;
            p->v = (uint16_t)v;
            p->label = TL_LABEL_NONE;
            p->patch = (uint8_t)step; /* the pixels between the matched ones */
            p->reserved[0] = p->reserved[1] = 0;
            f->point_source[n] = cls;
            n++;
        }
    }
    f->n_points = n;
    tl_labeler_init(s->labeler);
    return tl_label_points(s->labeler, cfg, &f->pose, f->points, n);
}
