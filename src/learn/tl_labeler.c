/*
 * The geometric obstacle labeller, for users without a stereo obstacle
 * detector. Heights are measured from the local ground, not from the wheel
 * plane, so that trunks, bushes and tree lines standing on ground that rises
 * or falls are found and the rising ground itself is not:
 *
 *  1. each cell of a grid centred on the vehicle records its lowest and
 *     highest point (relative to the wheel plane, in cm); a cell whose
 *     points span more than label_cell_spread_mm is tall;
 *  2. ground cells: the cells not tall whose lowest point is no higher than
 *     label_min_height_mm above the wheel plane (a low obstacle's height:
 *     anything higher might be the foot of one) are ground, and so is
 *     every cell not tall next to a ground cell whose lowest point
 *     rises above that one's by no more than the steepest slope
 *     (label_ground_slope_permille) over their distance, again and again: a
 *     ramp or a hill stays ground however high it climbs, a step stops it.
 *     A ground cell's ground is its lowest point;
 *  3. any other cell (a trunk, a bush, the side of a vehicle, a crown over
 *     ground points) stands on the mean ground of the ground cells within
 *     label_ground_radius_mm: the ground beside it, also where its own base
 *     is hidden. Where there is none, its ground is the wheel plane;
 *  4. each point is labelled by its height above its cell's ground and its
 *     cell's spread. Like a real detector it errs near obstacles: low points
 *     in a tall cell count as obstacle once above label_min_height_mm. The
 *     points no higher than that of a tall cell that is mostly obstacle
 *     and whose obstacle comes down to within label_obstacle_height_mm of
 *     the ground (a face, a trunk, a bush: not a crown over ground) are
 *     left unlabelled (NONE): the obstacle's foot and the ground beside it
 *     share the cell and the height, so neither label is known, and GROUND
 *     would mix the cell's labels (an obstacle's cell would never be pure
 *     enough to learn). Where most of a tall cell is low, its low points
 *     are ground with a few returns above it, and stay GROUND.
 *
 * label_ground_radius_mm = 0 turns steps 2 and 3 off: the ground is the
 * wheel plane everywhere (the labeller before they existed).
 */
#include "tl_internal.h"

#define TL_HALF ((int32_t)(TL_MAP_SIZE / 2))

void tl_labeler_init(tl_labeler_t *lab)
{
    if (lab != NULL) {
        memset(lab, 0, sizeof(*lab));
    }
}

static int32_t tl_lab_index(const tl_pose_t *pose, const tl_point_t *p)
{
    int64_t lx = (int64_t)tl_floor_div(p->x_mm, TL_CELL_MM) - tl_floor_div(pose->x_mm, TL_CELL_MM) + TL_HALF;
    int64_t ly = (int64_t)tl_floor_div(p->y_mm, TL_CELL_MM) - tl_floor_div(pose->y_mm, TL_CELL_MM) + TL_HALF;
    if (lx < 0 || ly < 0 || lx >= TL_MAP_SIZE || ly >= TL_MAP_SIZE) {
        return -1;
    }
    return (int32_t)(ly * TL_MAP_SIZE + lx);
}

static int16_t tl_height_cm(const tl_pose_t *pose, const tl_point_t *p)
{
    int64_t h = ((int64_t)p->z_mm - pose->z_mm) / 10;
    return (int16_t)(h > 32767 ? 32767 : (h < -32767 ? -32767 : h));
}

/* How far ground may rise (cm) over dx, dy cells at the steepest slope. */
static int32_t tl_lab_rise_cm(const tl_config_t *cfg, int32_t dx, int32_t dy)
{
    int64_t d_mm = tl_isqrt64(((int64_t)dx * dx + (int64_t)dy * dy) * TL_CELL_MM * TL_CELL_MM);
    return (int32_t)(d_mm * cfg->label_ground_slope_permille / 10000);
}

static int tl_lab_tall(const tl_labeler_t *lab, const tl_config_t *cfg, uint32_t idx)
{
    return ((int32_t)lab->zmax_cm[idx] - lab->zmin_cm[idx]) * 10 > cfg->label_cell_spread_mm;
}

/* Cell idx is ground (its lowest point is the ground there): queue it. */
static void tl_lab_accept(tl_labeler_t *lab, uint32_t idx)
{
    lab->astamp[idx] = lab->calls;
    lab->gstamp[idx] = lab->calls;
    lab->ground_cm[idx] = lab->zmin_cm[idx];
    lab->queue[lab->n_queued++] = idx;
}

/* Step 2: grow the ground from the seeds (cells not tall whose lowest
 * point is no higher than label_min_height_mm above the wheel plane,
 * queued by the caller) to each neighbouring cell (the eight around) that
 * is not tall and whose lowest point rises above the ground cell's by no
 * more than the steepest slope allows over their distance: ground that
 * climbs gently stays ground however high it climbs, a step stops it. The
 * set reached does not depend on the order: it is what the seeds reach. */
static void tl_lab_grow(tl_labeler_t *lab, const tl_config_t *cfg)
{
    const int32_t rise_side = tl_lab_rise_cm(cfg, 1, 0), rise_diag = tl_lab_rise_cm(cfg, 1, 1);
    uint32_t head = 0;
    int32_t dx, dy;
    while (head < lab->n_queued) {
        uint32_t idx = lab->queue[head++];
        int32_t cx = (int32_t)(idx % TL_MAP_SIZE), cy = (int32_t)(idx / TL_MAP_SIZE);
        for (dy = -1; dy <= 1; dy++) {
            for (dx = -1; dx <= 1; dx++) {
                int32_t x = cx + dx, y = cy + dy;
                uint32_t n;
                if (x < 0 || y < 0 || x >= TL_MAP_SIZE || y >= TL_MAP_SIZE) {
                    continue;
                }
                n = (uint32_t)(y * TL_MAP_SIZE + x);
                if (lab->stamp[n] == lab->calls && lab->astamp[n] != lab->calls &&
                    !tl_lab_tall(lab, cfg, n) &&
                    lab->zmin_cm[n] <= lab->zmin_cm[idx] + (dx != 0 && dy != 0 ? rise_diag : rise_side)) {
                    tl_lab_accept(lab, n);
                }
            }
        }
    }
}

/* Step 3, for a cell that is not ground itself: the mean lowest point of
 * the ground cells within the radius (on a slope, about the ground at the
 * cell's centre), or the wheel plane (0) where there is none. */
static int16_t tl_lab_ground_near(const tl_labeler_t *lab, const tl_config_t *cfg, uint32_t idx)
{
    int32_t k = cfg->label_ground_radius_mm / TL_CELL_MM, dx, dy;
    int32_t cx = (int32_t)(idx % TL_MAP_SIZE), cy = (int32_t)(idx / TL_MAP_SIZE);
    int64_t k2 = (int64_t)k * k, sum = 0, count = 0;
    for (dy = -k; dy <= k; dy++) {
        for (dx = -k; dx <= k; dx++) {
            int32_t x = cx + dx, y = cy + dy, n;
            if (x < 0 || y < 0 || x >= TL_MAP_SIZE || y >= TL_MAP_SIZE ||
                (int64_t)dx * dx + (int64_t)dy * dy > k2) {
                continue;
            }
            n = y * TL_MAP_SIZE + x;
            if (lab->astamp[n] == lab->calls) {
                sum += lab->zmin_cm[n];
                count++;
            }
        }
    }
    if (count == 0) {
        return 0;
    }
    /* floor, and within the int16 range as every term is */
    return (int16_t)(sum >= 0 ? sum / count : -((-sum + count - 1) / count));
}

int tl_label_points(tl_labeler_t *lab, const tl_config_t *cfg, const tl_pose_t *pose,
                    tl_point_t *points, uint32_t n_points)
{
    uint32_t i;
    if (lab == NULL || cfg == NULL || pose == NULL || (points == NULL && n_points > 0u)) {
        return TL_ERR_NULL;
    }
    if (tl_config_check(cfg, NULL) != TL_OK) {
        return TL_ERR_CONFIG;
    }
    lab->calls++;
    if (lab->calls == 0u) { /* stamps wrapped: start clean */
        memset(lab->stamp, 0, sizeof(lab->stamp));
        memset(lab->astamp, 0, sizeof(lab->astamp));
        memset(lab->gstamp, 0, sizeof(lab->gstamp));
        lab->calls = 1;
    }
    /* 1: each cell's lowest and highest point */
    for (i = 0; i < n_points; i++) {
        int32_t idx = tl_lab_index(pose, &points[i]);
        int16_t h = tl_height_cm(pose, &points[i]);
        if (idx < 0) {
            continue;
        }
        if (lab->stamp[idx] != lab->calls) {
            lab->stamp[idx] = lab->calls;
            lab->zmin_cm[idx] = h;
            lab->zmax_cm[idx] = h;
        } else {
            lab->zmin_cm[idx] = h < lab->zmin_cm[idx] ? h : lab->zmin_cm[idx];
            lab->zmax_cm[idx] = h > lab->zmax_cm[idx] ? h : lab->zmax_cm[idx];
        }
    }
    /* 2: the ground cells, from the seeds near the wheel plane */
    lab->n_queued = 0;
    if (cfg->label_ground_radius_mm > 0) {
        for (i = 0; i < n_points; i++) {
            int32_t idx = tl_lab_index(pose, &points[i]);
            if (idx >= 0 && lab->astamp[idx] != lab->calls &&
                !tl_lab_tall(lab, cfg, (uint32_t)idx) &&
                (int32_t)lab->zmin_cm[idx] * 10 <= cfg->label_min_height_mm) {
                tl_lab_accept(lab, (uint32_t)idx);
            }
        }
        tl_lab_grow(lab, cfg);
    }
    /* 3: each cell's ground, the lowest of its points more than
     * label_min_height_mm above it (what stands there) and how many points
     * are above that height and how many not */
    for (i = 0; i < n_points; i++) {
        int32_t idx = tl_lab_index(pose, &points[i]);
        int32_t h_cm;
        if (idx < 0) {
            continue;
        }
        if (lab->gstamp[idx] != lab->calls) {
            lab->gstamp[idx] = lab->calls;
            lab->ground_cm[idx] = tl_lab_ground_near(lab, cfg, (uint32_t)idx);
            lab->body_cm[idx] = INT16_MAX;
            lab->n_body[idx] = 0;
            lab->n_low[idx] = 0;
        }
        h_cm = tl_height_cm(pose, &points[i]) - lab->ground_cm[idx];
        if (h_cm * 10 > cfg->label_min_height_mm) {
            if (h_cm < lab->body_cm[idx]) {
                lab->body_cm[idx] = (int16_t)h_cm;
            }
            if (lab->n_body[idx] < UINT16_MAX) {
                lab->n_body[idx]++;
            }
        } else {
            if (lab->n_low[idx] < UINT16_MAX) {
                lab->n_low[idx]++;
            }
        }
    }
    /* 4: each point by its height above its cell's ground */
    for (i = 0; i < n_points; i++) {
        tl_point_t *p = &points[i];
        int32_t idx = tl_lab_index(pose, p);
        int64_t h = (int64_t)p->z_mm - pose->z_mm; /* outside the grid: the wheel plane */
        int tall = 0, foot = 0;
        if (idx >= 0) {
            h -= (int64_t)lab->ground_cm[idx] * 10;
            tall = tl_lab_tall(lab, cfg, (uint32_t)idx);
            foot = (int32_t)lab->body_cm[idx] * 10 <= cfg->label_obstacle_height_mm &&
                   lab->n_body[idx] > lab->n_low[idx];
        }
        if (h > cfg->label_obstacle_height_mm || (tall && h > cfg->label_min_height_mm)) {
            p->label = TL_LABEL_OBSTACLE;
        } else if (tall && foot) {
            /* The foot of what stands in the cell or the ground beside it:
             * one cell holds both at the same height. Labelled GROUND, they
             * kept an upright obstacle's cells short of purity_permille (a
             * 1 m barrier's held 85% obstacle samples: its foot and the
             * ground strip before it were the rest), so they never became
             * models at any resolution. */
            p->label = TL_LABEL_NONE;
        } else {
            p->label = TL_LABEL_GROUND;
        }
    }
    return TL_OK;
}
