/*
 * The flat-ground assumption: a classified window is taken to lie on the
 * plane of the wheels, so the pinhole model and the camera mounting give
 * where it is. Each window is projected at TL_PROJ_SAMPLES x TL_PROJ_SAMPLES
 * points spread over it: the vehicle-frame ground position of each (in cm),
 * or "none" for rays that miss the ground or land beyond max_range_mm. It
 * depends on the config only, so tl_ground_init computes it once for the
 * first TL_GROUND_CACHE_WINDOWS windows of the grid (every window of the
 * usual configs); windows beyond that (very fine grids on large images) are
 * computed per frame by the same function, so the result is the same either
 * way and the state stays small. Per frame only a rotation by the heading
 * remains.
 *
 * Ray of pixel centre (u + 0.5, v + 0.5), in Q16:
 *   camera frame (x right, y down, z forward): ((u - cx) / fx, (v - cy) / fy, 1)
 *   vehicle frame before mounting: (X, Y, Z) = (z, -x, -y)
 *   roll (right side down positive) about X, then pitch (down positive)
 *   about Y; the ray meets z = 0 when it points down.
 * All divisions truncate toward zero, which C99 defines exactly.
 */
#include "tl_internal.h"

#define TL_GROUND_NONE INT16_MIN
#define TL_PROJ_N2 (TL_PROJ_SAMPLES * TL_PROJ_SAMPLES)
/* Rays flatter than this (Q16 slope, about 0.06 degrees) never reach the
 * ground within any sane range. */
#define TL_MIN_DOWN 64

typedef struct {
    int64_t x, y, z;
} tl_ray_t;

static int64_t tl_mulq(int64_t a, int64_t b)
{
    return (a * b) / 65536;
}

static tl_ray_t tl_pixel_ray(const tl_config_t *cfg, int64_t u_milli, int64_t v_milli)
{
    int64_t dx = ((u_milli - cfg->cx_milli) * 65536) / cfg->fx_milli;
    int64_t dy = ((v_milli - cfg->cy_milli) * 65536) / cfg->fy_milli;
    int64_t x0 = 65536, y0 = -dx, z0 = -dy;
    int64_t cr = tl_cos_q16(cfg->cam_roll), sr = tl_sin_q16(cfg->cam_roll);
    int64_t cp = tl_cos_q16(cfg->cam_pitch), sp = tl_sin_q16(cfg->cam_pitch);
    int64_t y1 = tl_mulq(y0, cr) - tl_mulq(z0, sr);
    int64_t z1 = tl_mulq(y0, sr) + tl_mulq(z0, cr);
    tl_ray_t r;
    r.x = tl_mulq(x0, cp) + tl_mulq(z1, sp);
    r.y = y1;
    r.z = -tl_mulq(x0, sp) + tl_mulq(z1, cp);
    return r;
}

static int tl_points_down(const tl_config_t *cfg, int64_t u_milli, int64_t v_milli)
{
    return tl_pixel_ray(cfg, u_milli, v_milli).z < -TL_MIN_DOWN;
}

static int16_t tl_cm(int64_t mm)
{
    return (int16_t)(mm >= 0 ? (mm + 5) / 10 : -((-mm + 5) / 10));
}

/* The first image row whose rays point down at the left edge, the centre
 * and the right edge (the highest of the three, so that a rolled camera's
 * horizon is covered). */
static uint32_t tl_horizon_row(const tl_config_t *cfg)
{
    const int64_t us[3] = {500, (int64_t)cfg->image_width * 500, (int64_t)cfg->image_width * 1000 - 500};
    uint32_t best = cfg->image_height, k, v;
    for (k = 0; k < 3u; k++) {
        for (v = 0; v < cfg->image_height; v++) {
            if (tl_points_down(cfg, us[k], (int64_t)v * 1000 + 500)) {
                break;
            }
        }
        best = v < best ? v : best;
    }
    return best;
}

void tl_ground_samples(const tl_state_t *st, uint32_t i, int16_t fwd_cm[TL_PROJ_N2],
                       int16_t left_cm[TL_PROJ_N2])
{
    const tl_config_t *cfg = &st->cfg;
    const uint32_t w = cfg->window, n = TL_PROJ_SAMPLES;
    const int64_t range2 = (int64_t)cfg->max_range_mm * cfg->max_range_mm;
    const uint32_t x0 = (i % st->win_cols) * w, y0 = st->win_top + (i / st->win_cols) * w;
    uint32_t si, sj;
    for (sj = 0; sj < n; sj++) {
        for (si = 0; si < n; si++) {
            /* Sample centres at (2k + 1) / 2n of the window. */
            int64_t um = (int64_t)x0 * 1000 + (int64_t)(2u * si + 1u) * w * 1000 / (2u * n);
            int64_t vm = (int64_t)y0 * 1000 + (int64_t)(2u * sj + 1u) * w * 1000 / (2u * n);
            tl_ray_t r = tl_pixel_ray(cfg, um, vm);
            uint32_t k = sj * n + si;
            int64_t fwd, left;
            fwd_cm[k] = TL_GROUND_NONE;
            left_cm[k] = 0;
            if (r.z >= -TL_MIN_DOWN) {
                continue;
            }
            fwd = cfg->cam_forward_mm + (cfg->cam_height_mm * r.x) / (-r.z);
            left = cfg->cam_left_mm + (cfg->cam_height_mm * r.y) / (-r.z);
            if (fwd * fwd + left * left > range2) {
                continue;
            }
            fwd_cm[k] = tl_cm(fwd);
            left_cm[k] = tl_cm(left);
        }
    }
}

void tl_ground_init(tl_state_t *st)
{
    const tl_config_t *cfg = &st->cfg;
    const uint32_t w = cfg->window;
    int32_t top = (int32_t)tl_horizon_row(cfg) - cfg->horizon_margin_px;
    uint32_t rows, i, n;
    if (top < 0) {
        top = 0;
    }
    if (top > (int32_t)cfg->image_height) {
        top = (int32_t)cfg->image_height;
    }
    rows = (cfg->image_height - (uint32_t)top) / w;
    st->win_rows = (uint16_t)rows;
    st->win_cols = (uint16_t)(cfg->image_width / w);
    st->win_top = (uint16_t)(cfg->image_height - rows * w);
    n = (uint32_t)st->win_rows * st->win_cols;
    st->ground_cached = (uint16_t)(n < TL_GROUND_CACHE_WINDOWS ? n : TL_GROUND_CACHE_WINDOWS);
    for (i = 0; i < st->ground_cached; i++) {
        tl_ground_samples(st, i, st->ground_fwd_cm[i], st->ground_left_cm[i]);
    }
}

/* Write a window's class into the cells its samples land in. A cell
 * classified more than once in a frame keeps the worst (highest) ratio. */
void tl_ground_project(tl_state_t *st, const tl_pose_t *pose, tl_output_t *out)
{
    const uint32_t stamp = st->frame + 1u, n = (uint32_t)st->win_rows * st->win_cols;
    const int64_t cos_h = tl_cos_q16(pose->heading), sin_h = tl_sin_q16(pose->heading);
    tl_map_locator_t loc;
    uint32_t i, k;
    tl_map_locator(st, &loc);
    for (i = 0; i < n; i++) {
        tl_window_t *win = &out->windows[i];
        int16_t fwd_buf[TL_PROJ_N2], left_buf[TL_PROJ_N2];
        const int16_t *fwd, *left;
        if (win->cls == TL_CLASS_UNKNOWN) {
            continue;
        }
        if (i < st->ground_cached) {
            fwd = st->ground_fwd_cm[i];
            left = st->ground_left_cm[i];
        } else {
            tl_ground_samples(st, i, fwd_buf, left_buf);
            fwd = fwd_buf;
            left = left_buf;
        }
        for (k = 0; k < TL_PROJ_N2; k++) {
            int32_t x, y, idx;
            tl_cell_map_t *c;
            if (fwd[k] == TL_GROUND_NONE) {
                continue;
            }
            tl_vehicle_to_world_cs(pose, cos_h, sin_h, (int32_t)fwd[k] * 10, (int32_t)left[k] * 10,
                                   &x, &y);
            idx = tl_map_locate(&loc, x, y);
            if (idx < 0) {
                continue;
            }
            win->flags |= TL_WIN_PROJECTED;
            c = &st->cell_map[idx];
            if (c->seen != stamp || win->obstacle_ratio > (c->flags & TL_CELL_RATIO_MASK)) {
                c->seen = stamp;
                c->flags = (c->flags & ~TL_CELL_RATIO_MASK) | win->obstacle_ratio;
                c->seen_model = win->model;
                c->seen_gen = win->model < TL_MAX_MODELS ? st->models[win->model].gen : 0;
                st->cell_cost[idx] = tl_cell_cost(&st->cfg, c);
            }
        }
    }
}
