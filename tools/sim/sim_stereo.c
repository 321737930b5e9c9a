/*
 * Stereo range points. For each pixel of a subsampled grid (about 80
 * columns at any width) a block matcher compares a window of a fixed angle
 * (TL_SIM_MATCH_CELL_RAD cells, 3 x 3 of them) between the two views. The
 * true depth of what the window matches (from the renderer's depth buffer)
 * becomes a disparity d = f B / Z, which gets Gaussian noise of disp_sigma
 * cells, so depth error grows with Z^2 as in a real stereo pair, plus
 * occasional mismatches. Points go missing where the window is flat (no
 * texture to match), at random, beyond the maximum range, and on sky. A
 * window straddling a depth edge takes the nearer depth (foreground
 * fattening).
 *
 * A mesh fence is the dominant texture of every window it covers: its
 * high-contrast strands are what the matcher locks onto, and the ground
 * seen through its holes shifts between the two views, so it cannot be
 * matched through the mesh. A window the mesh covers enough returns the
 * mesh's depth; one it barely touches is ambiguous (two disparities in one
 * window) and gives no match; only a window wholly inside a hole sees the
 * surface behind. Everything is measured over angles, not pixels, so a
 * scene gives the same points at every resolution.
 *
 * The measured point is placed in ENU through the nominal mounting and the
 * recorded pose, so pose error and the body wobble the pose does not report
 * move it, as on a vehicle. The core's geometric labeller then labels the
 * points.
 *
 * May call: sim_noise.c (and the core).
 */
#include "sim_internal.h"

#define TL_SIM_FATTEN_RATE 0.5      /* share of grid points that see a depth edge's near side */
/* One cell of the matching window: a pixel of a 90 degree, 320 pixel wide
 * camera (the resolution the stereo model was first made for). */
#define TL_SIM_MATCH_CELL_RAD (1.0 / 160.0)
/* Mean mesh coverage of a window from which the mesh dominates the match. */
#define TL_SIM_MESH_MATCH 0.2

static uint8_t tl_sim_surf_class(uint32_t surf)
{
    if (surf == TL_SIM_SURF_SKY) {
        return TL_SIM_CLASS_SKY;
    }
    return surf == TL_SIM_SURF_GROUND ? TL_SIM_CLASS_GROUND : TL_SIM_CLASS_OBSTACLE;
}

/* The matching window around (u, v): 3 x 3 cells of b x b pixels, clipped
 * to the image. */
typedef struct {
    int32_t u0[3], v0[3];   /* first pixel column / row of each cell */
    int32_t b;
    uint32_t W, H;
} tl_sim_window_t;

static void tl_sim_window_at(tl_sim_window_t *win, uint32_t W, uint32_t H, int32_t b, int32_t u,
                             int32_t v)
{
    int32_t i;
    win->b = b;
    win->W = W;
    win->H = H;
    for (i = 0; i < 3; i++) {
        win->u0[i] = u + (i - 1) * b - b / 2;
        win->v0[i] = v + (i - 1) * b - b / 2;
    }
}

/* Pixels [*lo, *hi) of the cell starting at first, clipped to [0, size). */
static void tl_sim_cell_range(const tl_sim_window_t *win, int32_t first, uint32_t size,
                              uint32_t *lo, uint32_t *hi)
{
    int32_t a = first < 0 ? 0 : first, z = first + win->b;
    z = z > (int32_t)size ? (int32_t)size : z;
    *lo = (uint32_t)a;
    *hi = z > a ? (uint32_t)z : (uint32_t)a;
}

/* Texture: max - min of the window's cell mean intensities (a 3 x 3 pixel
 * neighbourhood at 320 pixels wide). */
static uint32_t tl_sim_contrast(const uint8_t *gray, const tl_sim_window_t *win)
{
    uint32_t lo = 255u * 64u, hi = 0, i, j, x, y;
    for (j = 0; j < 3u; j++) {
        uint32_t y0, y1;
        tl_sim_cell_range(win, win->v0[j], win->H, &y0, &y1);
        for (i = 0; i < 3u; i++) {
            uint32_t x0, x1, sum = 0, n = 0, m;
            tl_sim_cell_range(win, win->u0[i], win->W, &x0, &x1);
            for (y = y0; y < y1; y++) {
                for (x = x0; x < x1; x++) {
                    sum += gray[(size_t)y * win->W + x];
                    n++;
                }
            }
            if (n == 0u) {
                continue;
            }
            m = (sum * 64u + n / 2u) / n;   /* 1/64 intensity steps */
            lo = m < lo ? m : lo;
            hi = m > hi ? m : hi;
        }
    }
    return hi >= lo ? (hi - lo + 32u) / 64u : 0u;
}

/* The window's whole pixel span, clipped: columns [x[0], x[1]), rows
 * [y[0], y[1]). */
static void tl_sim_window_span(const tl_sim_window_t *win, uint32_t x[2], uint32_t y[2])
{
    uint32_t a;
    tl_sim_cell_range(win, win->u0[0], win->W, &x[0], &a);
    tl_sim_cell_range(win, win->u0[2], win->W, &a, &x[1]);
    tl_sim_cell_range(win, win->v0[0], win->H, &y[0], &a);
    tl_sim_cell_range(win, win->v0[2], win->H, &a, &y[1]);
}

/* Mean mesh coverage over the window (0 where no fence is in front). */
static double tl_sim_window_cover(const tl_sim_scratch_t *s, const tl_sim_window_t *win)
{
    uint32_t x[2], y[2], i, j, n = 0;
    double sum = 0.0;
    tl_sim_window_span(win, x, y);
    for (j = y[0]; j < y[1]; j++) {
        for (i = x[0]; i < x[1]; i++) {
            size_t idx = (size_t)j * win->W + i;
            if (s->fence_id[idx] != TL_SIM_NO_FENCE) {
                sum += s->fence_cover[idx];
            }
            n++;
        }
    }
    return n > 0u ? sum / (double)n : 0.0;
}

/* Nearest fence depth in the window (TL_SIM_FAR for none). */
static double tl_sim_window_fence_depth(const tl_sim_scratch_t *s, const tl_sim_window_t *win)
{
    uint32_t x[2], y[2], i, j;
    double z = TL_SIM_FAR;
    tl_sim_window_span(win, x, y);
    for (j = y[0]; j < y[1]; j++) {
        for (i = x[0]; i < x[1]; i++) {
            double d = s->fence_depth[(size_t)j * win->W + i];
            z = d < z ? d : z;
        }
    }
    return z;
}

/* The surface the window centred on (u, v) matches: the mesh where it
 * dominates, nothing where it is mixed, else the opaque surface at the
 * centre. */
static int tl_sim_matched(const tl_sim_scratch_t *s, uint32_t W, uint32_t H, int32_t b, int32_t u,
                          int32_t v, double *z, uint8_t *cls)
{
    tl_sim_window_t win;
    size_t idx = (size_t)v * W + (size_t)u;
    double cover;
    tl_sim_window_at(&win, W, H, b, u, v);
    cover = tl_sim_window_cover(s, &win);
    if (cover >= TL_SIM_MESH_MATCH) {
        /* The fence at the centre, or, at the mesh's edge, the nearest one
         * the window reaches. */
        *z = s->fence_id[idx] != TL_SIM_NO_FENCE ? s->fence_depth[idx]
                                                 : tl_sim_window_fence_depth(s, &win);
        *cls = TL_SIM_CLASS_OBSTACLE;
        return 1;
    }
    if (cover > 0.0 || s->surf[idx] == TL_SIM_SURF_SKY) {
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
    /* A cell in pixels: 1 at 320 wide, 4 at 1280 (at least 1). disp_sigma
     * is in cells, so the range noise is the stereo rig's, whatever the
     * image's resolution. */
    const double px_per_cell = cam->fx * TL_SIM_MATCH_CELL_RAD;
    const int64_t cell_px = tl_sim_floor(px_per_cell + 0.5);
    const int32_t cell = cell_px > 0 ? (int32_t)cell_px : 1;
    uint32_t u, v, n = 0;
    for (v = step / 2u; v < H; v += step) {
        for (u = step / 2u; u < W; u += step) {
            tl_sim_window_t win;
            uint64_t h = tl_sim_hash(w->wseed ^ 0x57E4E0u, (int64_t)k, (int64_t)u, (int64_t)v);
            uint64_t h2 = tl_sim_mix64(h), h3 = tl_sim_mix64(h2), h4 = tl_sim_mix64(h3);
            double z, disp, a, b, pc[3], pv[3], range, dl;
            uint8_t cls;
            tl_point_t *p;
            int i;
            if (!tl_sim_matched(s, W, H, cell, (int32_t)u, (int32_t)v, &z, &cls)) {
                continue;
            }
            if (tl_sim_unit(h2) < TL_SIM_FATTEN_RATE) {
                /* The matching window reaches a neighbour cell: keep the
                 * nearer. */
                int32_t su = (int32_t)((h2 >> 8) % 3u) - 1, sv = (int32_t)((h2 >> 16) % 3u) - 1;
                int32_t nu = (int32_t)u + su * cell, nv = (int32_t)v + sv * cell;
                double z2;
                uint8_t c2;
                if (nu >= 0 && nv >= 0 && nu < (int32_t)W && nv < (int32_t)H &&
                    tl_sim_matched(s, W, H, cell, nu, nv, &z2, &c2) && z2 < z) {
                    z = z2;
                    cls = c2;
                }
            }
            if (tl_sim_unit(h3) < w->dropout_rate) {
                continue;
            }
            tl_sim_window_at(&win, W, H, cell, (int32_t)u, (int32_t)v);
            if (tl_sim_contrast(s->gray, &win) < (uint32_t)w->flat_contrast &&
                tl_sim_unit(tl_sim_mix64(h4)) < w->flat_dropout_rate) {
                continue;
            }
            disp = fb / z;
            if (tl_sim_unit(tl_sim_mix64(h4 + 1u)) < w->outlier_rate) {
                disp *= 0.6 + 0.8 * tl_sim_unit(tl_sim_mix64(h4 + 2u));
            } else {
                disp += w->disp_sigma * px_per_cell * tl_sim_hash_gauss(tl_sim_mix64(h4 + 3u));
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
