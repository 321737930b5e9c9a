/*
 * The geometric obstacle labeller, for users without a stereo obstacle
 * detector. Two passes over the frame's points: the first records each
 * cell's lowest and highest point (relative to the wheel plane, in cm) in a
 * grid centred on the vehicle, the second labels each point by its height
 * and its cell's spread. Like a real detector it errs near obstacles: low
 * points in a tall cell count as obstacle once above label_min_height_mm.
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
        lab->calls = 1;
    }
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
    for (i = 0; i < n_points; i++) {
        tl_point_t *p = &points[i];
        int32_t idx = tl_lab_index(pose, p);
        int64_t h = (int64_t)p->z_mm - pose->z_mm;
        int tall = idx >= 0 &&
                   ((int32_t)lab->zmax_cm[idx] - lab->zmin_cm[idx]) * 10 > cfg->label_cell_spread_mm;
        if (h > cfg->label_obstacle_height_mm || (tall && h > cfg->label_min_height_mm)) {
            p->label = TL_LABEL_OBSTACLE;
        } else {
            p->label = TL_LABEL_GROUND;
        }
    }
    return TL_OK;
}
