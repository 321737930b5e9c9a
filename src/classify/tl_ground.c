/*
 * The flat-ground assumption: a classified window is taken to lie on the
 * plane of the wheels, so the pinhole model and the camera mounting give
 * where it is. Each window's outline meets the ground at TL_PROJ_SAMPLES x
 * TL_PROJ_SAMPLES points spread evenly over it, its corners and edges
 * included (so neighbouring windows share their edges): the vehicle-frame
 * ground position of each (in cm), "none" for rays that miss the ground,
 * and for rays that land beyond max_range_mm the point where they cross it
 * (so a footprint stops at the range). It depends on the config only, so
 * tl_ground_init computes it once for the first TL_GROUND_CACHE_WINDOWS
 * windows of the grid (every window of the usual configs); windows beyond
 * that (very fine grids on large images) are computed per frame by the same
 * function, so the result is the same either way and the state stays small.
 *
 * Per frame, tl_ground_project writes each classified window into the map:
 *  - GROUND (and any class but OBSTACLE) lies flat: every quadrilateral
 *    between four neighbouring samples is filled at steps of at most half a
 *    cell, so every cell under the window is reached however far it is (no
 *    unknown bands between the windows of a far row);
 *  - OBSTACLE stands upright at its base, as in the paper: a window and the
 *    obstacle windows above it in its column (one upright thing in the
 *    image) all land on the line where the lowest of them meets the ground,
 *    its bottom edge, instead of being smeared over the ground behind it (a
 *    tree crown above the horizon lands at its trunk).
 *
 * Ray of pixel point (u, v) (pixel centres at u + 0.5), in Q16:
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

/* The point where ray r, followed from the camera down to the ground,
 * is max_range_mm from the vehicle's origin in the ground plane: the
 * ground point scaled back toward the camera's foot, by the ratio of the
 * ranges (measured from the camera's foot, within a cell of the exact
 * circle for any mounting offset the config allows). */
static void tl_ground_clip(const tl_config_t *cfg, tl_ray_t r, int64_t *fwd, int64_t *left)
{
    const int64_t hx = (r.x * 1000) / 65536, hy = (r.y * 1000) / 65536; /* per mille */
    const int64_t h = tl_isqrt64(hx * hx + hy * hy);
    if (h == 0) {
        return;
    }
    /* 1 cm short, so rounding never lands beyond the range */
    *fwd = cfg->cam_forward_mm + ((int64_t)cfg->max_range_mm - 10) * hx / h;
    *left = cfg->cam_left_mm + ((int64_t)cfg->max_range_mm - 10) * hy / h;
}

void tl_ground_samples(const tl_state_t *st, uint32_t i, int16_t fwd_cm[TL_PROJ_N2],
                       int16_t left_cm[TL_PROJ_N2])
{
    const tl_config_t *cfg = &st->cfg;
    const uint32_t w = st->win_edge, n = TL_PROJ_SAMPLES;
    const int64_t range2 = (int64_t)cfg->max_range_mm * cfg->max_range_mm;
    uint32_t x0, y0, si, sj;
    tl_grid_origin(st, i, &x0, &y0);
    for (sj = 0; sj < n; sj++) {
        for (si = 0; si < n; si++) {
            /* Samples at k / (n - 1) of the window: its edges included. */
            int64_t um = (int64_t)x0 * 1000 + (int64_t)si * w * 1000 / (n - 1u);
            int64_t vm = (int64_t)y0 * 1000 + (int64_t)sj * w * 1000 / (n - 1u);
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
                /* Beyond max_range: where its ray crosses max_range, so the
                 * window's footprint reaches the range and stops there. */
                tl_ground_clip(cfg, r, &fwd, &left);
            }
            fwd_cm[k] = tl_cm(fwd);
            left_cm[k] = tl_cm(left);
        }
    }
}

void tl_ground_init(tl_state_t *st)
{
    const tl_config_t *cfg = &st->cfg;
    const uint32_t w = tl_config_window(cfg);
    int32_t top = (int32_t)tl_horizon_row(cfg) - cfg->horizon_margin_px;
    uint32_t rows, i, n;
    if (top < 0) {
        top = 0;
    }
    if (top > (int32_t)cfg->image_height) {
        top = (int32_t)cfg->image_height;
    }
    /* Every pixel from the top margin down lies in a window: rows tile up
     * from the bottom and a last, overlapping one starts at the margin (or
     * ends at the bottom, when less than a window is left); columns tile
     * from the left and the last one ends at the right edge
     * (tl_grid_origin). */
    rows = (cfg->image_height - (uint32_t)top + w - 1u) / w;
    st->win_edge = (uint16_t)w;
    st->win_rows = (uint16_t)rows;
    st->win_cols = (uint16_t)((cfg->image_width + w - 1u) / w);
    st->win_top = (uint16_t)(rows == 0u ? cfg->image_height
                             : ((uint32_t)top < cfg->image_height - w ? (uint32_t)top
                                                                       : cfg->image_height - w));
    /* A window is above the horizon when neither end of its middle row
     * points down: the horizon is a straight line in the image, so then no
     * ray of its upper half meets the ground (the ground is at most the
     * smaller part of it), nor of any window above it. */
    for (i = 0; i < st->win_cols; i++) {
        uint32_t r = 0, x0, y0;
        while (r < st->win_rows) {
            tl_grid_origin(st, r * st->win_cols + i, &x0, &y0);
            if (tl_points_down(cfg, (int64_t)x0 * 1000, (int64_t)y0 * 1000 + (int64_t)w * 500) ||
                tl_points_down(cfg, (int64_t)(x0 + w) * 1000, (int64_t)y0 * 1000 + (int64_t)w * 500)) {
                break;
            }
            r++;
        }
        st->win_above[i] = (uint16_t)r;
    }
    n = (uint32_t)st->win_rows * st->win_cols;
    st->ground_cached = (uint16_t)(n < TL_GROUND_CACHE_WINDOWS ? n : TL_GROUND_CACHE_WINDOWS);
    for (i = 0; i < st->ground_cached; i++) {
        tl_ground_samples(st, i, st->ground_fwd_cm[i], st->ground_left_cm[i]);
    }
}

/* What one frame's projection needs at every point it writes. Points are
 * filled in map-local mm, east and north of the map's south-west corner
 * (the world point minus the corner, exactly: the fills interpolate
 * differences, which the corner does not change), so a point's cell is
 * its local mm over the cell size, and a point west or south of the map
 * lies beyond its extent as uint32 (tl_map_locator_t). */
typedef struct {
    tl_state_t *st;
    const tl_pose_t *pose;
    int64_t cos_h, sin_h;
    tl_map_locator_t loc;
    int32_t x0_mm, y0_mm;       /* the map's south-west corner, world mm */
    uint32_t stamp;
    int64_t range_cm2;          /* samples this far (squared, cm) were clipped to the range */
    uint32_t bx, by;            /* local mm corner of the cell the current window wrote last */
} tl_proj_t;

#define TL_PROJ_EXTENT ((uint32_t)TL_MAP_SIZE * (uint32_t)TL_CELL_MM)

/* No cell written yet by the current window: a corner no point inside the
 * map is within a cell of (points beyond the extent are outside anyway). */
static void tl_proj_begin(tl_proj_t *p)
{
    p->bx = TL_PROJ_EXTENT;
    p->by = TL_PROJ_EXTENT;
}

/* Write window win into the cell under local point (x, y) mm, a point not
 * in the cell the window wrote last: the cell fuses it with its earlier
 * frames (tl_fuse.c); a cell classified more than once in a frame takes
 * the worst (highest) ratio of the frame. */
static void tl_proj_cell(tl_proj_t *p, tl_window_t *win, uint32_t x, uint32_t y)
{
    tl_state_t *st = p->st;
    uint32_t cx, cy, idx;
    tl_cell_map_t *c;
    if (x >= TL_PROJ_EXTENT || y >= TL_PROJ_EXTENT) {
        return;
    }
    cx = x / (uint32_t)TL_CELL_MM;
    cy = y / (uint32_t)TL_CELL_MM;
    p->bx = cx * (uint32_t)TL_CELL_MM;
    p->by = cy * (uint32_t)TL_CELL_MM;
    idx = tl_map_locate_cell(&p->loc, cx, cy);
    win->flags |= TL_WIN_PROJECTED;
    c = &st->cell_map[idx];
    if (c->seen != p->stamp || win->obstacle_ratio > (c->flags & TL_CELL_RATIO_MASK)) {
        c->seen_model = win->model;
        c->seen_gen = win->model < TL_MAX_MODELS ? st->models[win->model].gen : 0;
        tl_cell_classify(st, idx, p->stamp, win->obstacle_ratio);
    }
}

/* A point in the cell the same window wrote last (the fills step at half a
 * cell, so about every other point is one) is skipped by its corner alone:
 * the window's ratio is already in the cell, so writing it again would
 * change nothing. */
static void tl_proj_point(tl_proj_t *p, tl_window_t *win, uint32_t x, uint32_t y)
{
    if (x - p->bx < (uint32_t)TL_CELL_MM && y - p->by < (uint32_t)TL_CELL_MM) {
        return;
    }
    tl_proj_cell(p, win, x, y);
}

static int32_t tl_abs32(int32_t v)
{
    return v < 0 ? -v : v;
}

/* Steps that keep consecutive points of the world segment a..b within half
 * a cell of each other along both map axes: then a quadrilateral filled at
 * such steps reaches every cell that lies in it. */
static int32_t tl_proj_steps(const int32_t a[2], const int32_t b[2])
{
    const int32_t half = TL_CELL_MM / 2 > 0 ? TL_CELL_MM / 2 : 1;
    const int32_t dx = tl_abs32(b[0] - a[0]), dy = tl_abs32(b[1] - a[1]);
    const int32_t d = dx > dy ? dx : dy;
    return d > 0 ? (d + half - 1) / half : 1;
}

/* The world quadrilateral q[0] q[1] (near edge), q[2] q[3] (far edge),
 * bilinear, filled at half-cell steps: ns along the edges, nt across.
 * Its columns a = a0..ns and, in each, the points b = 0..bmax: a0 = 1 or
 * bmax = nt - 1 leaves out the first column or the far edge when another
 * quad of the window wrote the same points (tl_proj_flat). */
static void tl_proj_quad(tl_proj_t *p, tl_window_t *win, const int32_t q[4][2], int32_t ns,
                         int32_t nt, int32_t a0, int32_t bmax)
{
    int32_t a, b;
    for (a = a0; a <= ns; a++) {
        const int32_t nx = q[0][0] + (q[1][0] - q[0][0]) * a / ns;
        const int32_t ny = q[0][1] + (q[1][1] - q[0][1]) * a / ns;
        const int32_t fx = q[2][0] + (q[3][0] - q[2][0]) * a / ns;
        const int32_t fy = q[2][1] + (q[3][1] - q[2][1]) * a / ns;
        const int32_t ex = fx - nx, ey = fy - ny;
        for (b = 0; b <= bmax; b++) {
            tl_proj_point(p, win, (uint32_t)(nx + ex * b / nt), (uint32_t)(ny + ey * b / nt));
        }
    }
}

/* The ground samples of window i in map-local mm (tl_proj_t), first..last
 * (row-major sample indices); ok[k] 0 for a sample without ground, 2 for
 * one clipped to the range. */
static void tl_window_world(tl_proj_t *p, uint32_t i, uint32_t first, uint32_t last,
                            int32_t xy[TL_PROJ_N2][2], uint8_t ok[TL_PROJ_N2])
{
    const tl_state_t *st = p->st;
    int16_t fb[TL_PROJ_N2], lb[TL_PROJ_N2];
    const int16_t *fwd = fb, *left = lb;
    int32_t x, y;
    uint32_t k;
    if (i < st->ground_cached) {
        fwd = st->ground_fwd_cm[i];
        left = st->ground_left_cm[i];
    } else {
        tl_ground_samples(st, i, fb, lb);
    }
    for (k = first; k <= last; k++) {
        const int32_t f = fwd[k], l = left[k];
        if (f == TL_GROUND_NONE) {
            ok[k] = 0;
            continue;
        }
        ok[k] = (int64_t)f * f + (int64_t)l * l >= p->range_cm2 ? 2u : 1u;
        tl_vehicle_to_world_cs(p->pose, p->cos_h, p->sin_h, f * 10, l * 10, &x, &y);
        xy[k][0] = x - p->x0_mm;
        xy[k][1] = y - p->y0_mm;
    }
}

/* A flat window: each quadrilateral of four neighbouring samples that all
 * meet the ground (unless all four were clipped to the range: a sliver of
 * its arc, nothing to write). Neighbouring quads share an edge, and a
 * shared edge filled with the same steps by both is the same points (its
 * ends are samples, and a / ns = 1 at the far end exactly): the quad right
 * of a filled one with the same nt leaves out its first column (the left
 * one's last), the quad below a filled one with the same ns its far edge
 * (the upper one's near edge). Every point left out was written by an
 * earlier quad of the window (a quad always writes its last column's near
 * end), so its cell already holds this window's ratio: leaving it out
 * changes nothing. */
static void tl_proj_flat(tl_proj_t *p, tl_window_t *win, uint32_t i)
{
    const uint32_t n = TL_PROJ_SAMPLES;
    int32_t xy[TL_PROJ_N2][2];
    uint8_t ok[TL_PROJ_N2];
    /* per quad column, ns of the filled quad above (0: none); nt of the
     * filled quad to the left (0: none); steps are at least 1 */
    int32_t above_ns[TL_PROJ_SAMPLES - 1u];
    uint32_t si, sj;
    tl_window_world(p, i, 0, TL_PROJ_N2 - 1u, xy, ok);
    for (si = 0; si + 1u < n; si++) {
        above_ns[si] = 0;
    }
    for (sj = 0; sj + 1u < n; sj++) {
        int32_t left_nt = 0;
        for (si = 0; si + 1u < n; si++) {
            /* near edge (the lower sample row) first */
            const uint32_t k[4] = {(sj + 1u) * n + si, (sj + 1u) * n + si + 1u, sj * n + si,
                                   sj * n + si + 1u};
            int32_t q[4][2];
            int32_t ns, nt, t;
            uint32_t c, clipped = 0;
            for (c = 0; c < 4u; c++) {
                if (ok[k[c]] == 0u) {
                    break;
                }
                clipped += ok[k[c]] == 2u;
                q[c][0] = xy[k[c]][0];
                q[c][1] = xy[k[c]][1];
            }
            if (c < 4u || clipped == 4u) {
                above_ns[si] = 0;
                left_nt = 0;
                continue;
            }
            ns = tl_proj_steps(q[0], q[1]);
            nt = tl_proj_steps(q[0], q[2]);
            t = tl_proj_steps(q[2], q[3]);
            ns = t > ns ? t : ns;
            t = tl_proj_steps(q[1], q[3]);
            nt = t > nt ? t : nt;
            tl_proj_quad(p, win, (const int32_t(*)[2])q, ns, nt, left_nt == nt ? 1 : 0,
                         above_ns[si] == ns ? nt - 1 : nt);
            above_ns[si] = ns;
            left_nt = nt;
        }
    }
}

/* An upright window: the bottom edge of its base window, point to point. */
static void tl_proj_upright(tl_proj_t *p, tl_window_t *win, uint32_t base)
{
    const uint32_t n = TL_PROJ_SAMPLES, row = (n - 1u) * n;
    int32_t xy[TL_PROJ_N2][2];
    uint8_t ok[TL_PROJ_N2];
    uint32_t si;
    tl_window_world(p, base, row, TL_PROJ_N2 - 1u, xy, ok);
    for (si = row; si + 1u < TL_PROJ_N2; si++) {
        int32_t s, ns;
        if (ok[si] == 0u || ok[si + 1u] == 0u) {
            continue;
        }
        ns = tl_proj_steps(xy[si], xy[si + 1u]);
        for (s = 0; s <= ns; s++) {
            tl_proj_point(p, win, (uint32_t)(xy[si][0] + (xy[si + 1u][0] - xy[si][0]) * s / ns),
                          (uint32_t)(xy[si][1] + (xy[si + 1u][1] - xy[si][1]) * s / ns));
        }
    }
}

void tl_ground_project(tl_state_t *st, const tl_pose_t *pose, tl_output_t *out)
{
    const uint32_t cols = st->win_cols;
    /* Per column, the row of the base (lowest window) of the obstacle run
     * the window row below belongs to, or UINT16_MAX (16 bits: the stack). */
    uint16_t base[TL_MAX_WIN_COLS];
    tl_proj_t p;
    uint32_t r, c;
    p.st = st;
    p.pose = pose;
    p.cos_h = tl_cos_q16(pose->heading);
    p.sin_h = tl_sin_q16(pose->heading);
    p.stamp = st->frame + 1u;
    {
        const int64_t rc = st->cfg.max_range_mm / 10 - 2;
        p.range_cm2 = rc * rc;
    }
    tl_map_locator(st, &p.loc);
    p.x0_mm = (st->vcell_x - (int32_t)(TL_MAP_SIZE / 2)) * TL_CELL_MM;
    p.y0_mm = (st->vcell_y - (int32_t)(TL_MAP_SIZE / 2)) * TL_CELL_MM;
    if (!p.loc.valid) {
        return; /* no cell to write (a map is laid out before every projection) */
    }
    for (c = 0; c < cols; c++) {
        base[c] = UINT16_MAX;
    }
    /* Bottom row first, so each obstacle window knows its run's base. */
    for (r = st->win_rows; r-- > 0u;) {
        for (c = 0; c < cols; c++) {
            const uint32_t i = r * cols + c;
            tl_window_t *win = &out->windows[i];
            tl_proj_begin(&p);
            if (win->cls != TL_CLASS_OBSTACLE) {
                base[c] = UINT16_MAX;
                if (win->cls != TL_CLASS_UNKNOWN) {
                    tl_proj_flat(&p, win, i);
                }
                continue;
            }
            if (base[c] == UINT16_MAX) {
                base[c] = (uint16_t)r;
            }
            tl_proj_upright(&p, win, (uint32_t)base[c] * cols + c);
        }
    }
}
