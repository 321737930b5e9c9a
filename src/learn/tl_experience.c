/*
 * Learning by experience.
 *
 * Driving over terrain proves it traversable: each cell under the vehicle's
 * footprint (a length x width rectangle centred on the pose, sampled every
 * half cell) counts once per stay in the map; the first time, the model the
 * cell stands for (tl_cell_model) gains traverse_weight ground points.
 *
 * A bumper hit proves the terrain ahead is not: the hit is placed
 * bumper_forward_mm ahead of the pose (ir_forward_mm for an IR bumper), on
 * the left or right corner of the footprint for a side hit; that cell
 * becomes lethal in the cost map and its model gains bump_weight obstacle
 * points. Every event counts once.
 */
#include "tl_internal.h"

void tl_vehicle_to_world(const tl_pose_t *pose, int32_t fwd_mm, int32_t left_mm,
                         int32_t *x_mm, int32_t *y_mm)
{
    tl_vehicle_to_world_cs(pose, tl_cos_q16(pose->heading), tl_sin_q16(pose->heading), fwd_mm,
                           left_mm, x_mm, y_mm);
}

static void tl_model_experience(tl_state_t *st, uint16_t id, uint32_t n_ground, uint32_t n_obstacle)
{
    static const uint32_t none[4][8];
    if (id == TL_NO_MODEL) {
        return;
    }
    tl_model_add(st, id, none, 0, n_ground, n_obstacle);
    st->models[id].last_used = st->frame + 1u;
}

static void tl_traverse(tl_state_t *st, const tl_pose_t *pose, tl_output_t *out)
{
    const int32_t step = TL_CELL_MM / 2;
    const int32_t half_l = st->cfg.footprint_length_mm / 2;
    const int32_t half_w = st->cfg.footprint_width_mm / 2;
    int32_t f, l;
    for (f = -half_l; f <= half_l; f += step) {
        for (l = -half_w; l <= half_w; l += step) {
            int32_t x, y, idx;
            tl_cell_map_t *c;
            tl_vehicle_to_world(pose, f, l, &x, &y);
            idx = tl_map_index_mm(st, x, y);
            if (idx < 0) {
                continue;
            }
            c = &st->cell_map[idx];
            if (c->flags & TL_CELL_TRAVERSED) {
                continue;
            }
            c->flags |= TL_CELL_TRAVERSED;
            out->cells_traversed++;
            tl_model_experience(st, tl_cell_model(st, (uint32_t)idx), st->cfg.traverse_weight, 0);
        }
    }
}

static void tl_bump(tl_state_t *st, const tl_pose_t *pose, const tl_bump_t *b, tl_output_t *out)
{
    int32_t fwd = b->kind == TL_BUMP_IR ? st->cfg.ir_forward_mm : st->cfg.bumper_forward_mm;
    int32_t left = 0, x, y, idx;
    if (b->side == TL_SIDE_LEFT) {
        left = st->cfg.footprint_width_mm / 2;
    } else if (b->side == TL_SIDE_RIGHT) {
        left = -(st->cfg.footprint_width_mm / 2);
    }
    tl_vehicle_to_world(pose, fwd, left, &x, &y);
    idx = tl_map_index_mm(st, x, y);
    if (idx < 0) {
        return;
    }
    st->cell_map[idx].flags |= TL_CELL_BUMPED;
    tl_cell_refresh(st, (uint32_t)idx); /* lethal, confidence 100 */
    out->bumps_applied++;
    tl_model_experience(st, tl_cell_model(st, (uint32_t)idx), 0, st->cfg.bump_weight);
}

void tl_experience(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    uint32_t i;
    tl_traverse(st, &f->pose, out);
    for (i = 0; i < f->n_bumps; i++) {
        tl_bump(st, &f->pose, &f->bumps[i], out);
    }
}
