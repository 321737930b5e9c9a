/*
 * Digests: FNV-1a (64-bit) over a canonical serialisation: every field in
 * declaration order, each integer as its little-endian bytes. Hashing
 * fields rather than raw memory keeps padding and byte order out of it, so
 * the same state gives the same digest on every architecture.
 */
#include "tl_internal.h"

#define TL_FNV_OFFSET 0xcbf29ce484222325ull
#define TL_FNV_PRIME 0x100000001b3ull
#define TL_HALF ((int32_t)(TL_MAP_SIZE / 2))

void tl_hash_init(tl_hash_t *h)
{
    h->h = TL_FNV_OFFSET;
}

void tl_hash_u8(tl_hash_t *h, uint8_t v)
{
    h->h = (h->h ^ v) * TL_FNV_PRIME;
}

void tl_hash_u16(tl_hash_t *h, uint16_t v)
{
    tl_hash_u8(h, (uint8_t)(v & 0xFFu));
    tl_hash_u8(h, (uint8_t)(v >> 8));
}

void tl_hash_u32(tl_hash_t *h, uint32_t v)
{
    tl_hash_u16(h, (uint16_t)(v & 0xFFFFu));
    tl_hash_u16(h, (uint16_t)(v >> 16));
}

void tl_hash_u64(tl_hash_t *h, uint64_t v)
{
    tl_hash_u32(h, (uint32_t)(v & 0xFFFFFFFFu));
    tl_hash_u32(h, (uint32_t)(v >> 32));
}

static void tl_hash_i32(tl_hash_t *h, int32_t v)
{
    tl_hash_u32(h, (uint32_t)v);
}

void tl_hash_config(tl_hash_t *h, const tl_config_t *c)
{
    tl_hash_u16(h, c->image_width);
    tl_hash_u16(h, c->image_height);
    tl_hash_i32(h, c->fx_milli);
    tl_hash_i32(h, c->fy_milli);
    tl_hash_i32(h, c->cx_milli);
    tl_hash_i32(h, c->cy_milli);
    tl_hash_i32(h, c->cam_forward_mm);
    tl_hash_i32(h, c->cam_left_mm);
    tl_hash_i32(h, c->cam_height_mm);
    tl_hash_u16(h, c->cam_pitch);
    tl_hash_u16(h, c->cam_roll);
    tl_hash_u32(h, c->min_points);
    tl_hash_u16(h, c->purity_permille);
    tl_hash_u32(h, c->merge_distance);
    tl_hash_u32(h, c->match_distance);
    tl_hash_u32(h, c->obstacle_ratio_q16);
    tl_hash_u16(h, c->window);
    tl_hash_u16(h, (uint16_t)c->horizon_margin_px);
    tl_hash_u8(h, c->remove_singletons);
    tl_hash_u8(h, c->reserved0);
    tl_hash_u16(h, c->w_color);
    tl_hash_u16(h, c->w_intensity);
    tl_hash_u16(h, c->w_texture);
    tl_hash_u16(h, c->w_contrast);
    tl_hash_u32(h, c->traverse_weight);
    tl_hash_u32(h, c->bump_weight);
    tl_hash_i32(h, c->footprint_length_mm);
    tl_hash_i32(h, c->footprint_width_mm);
    tl_hash_i32(h, c->bumper_forward_mm);
    tl_hash_i32(h, c->ir_forward_mm);
    tl_hash_u32(h, c->lethal_ratio_q16);
    tl_hash_i32(h, c->max_range_mm);
    tl_hash_i32(h, c->label_obstacle_height_mm);
    tl_hash_i32(h, c->label_min_height_mm);
    tl_hash_i32(h, c->label_cell_spread_mm);
}

static void tl_hash_cell(tl_hash_t *h, const tl_cell_t *c)
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            tl_hash_u16(h, c->hist[f][b]);
        }
    }
    tl_hash_u32(h, c->contrast_sum);
    tl_hash_u16(h, c->n_ground);
    tl_hash_u16(h, c->n_obstacle);
    tl_hash_u16(h, c->model);
    tl_hash_u16(h, c->model_gen);
    tl_hash_u16(h, c->seen_model);
    tl_hash_u16(h, c->seen_gen);
    tl_hash_u32(h, c->touched);
    tl_hash_u32(h, c->seen);
    tl_hash_u32(h, c->seen_ratio);
    tl_hash_u8(h, c->traversed);
    tl_hash_u8(h, c->bumped);
}

static void tl_hash_model(tl_hash_t *h, const tl_model_t *m)
{
    uint32_t f, b;
    tl_hash_u8(h, m->used);
    tl_hash_u16(h, m->gen);
    if (!m->used) {
        return;
    }
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            tl_hash_u32(h, m->hist[f][b]);
        }
    }
    tl_hash_u32(h, m->contrast_sum);
    tl_hash_u32(h, m->n_points);
    tl_hash_u32(h, m->n_ground);
    tl_hash_u32(h, m->n_obstacle);
    tl_hash_u32(h, m->obstacle_ratio);
    tl_hash_u32(h, m->last_used);
    for (b = 0; b < TL_VEC_LEN; b++) {
        tl_hash_u16(h, m->vec[b]);
    }
}

uint64_t tl_state_digest(const tl_state_t *st)
{
    tl_hash_t h;
    uint32_t i;
    int32_t ix, iy;
    tl_hash_init(&h);
    if (st == NULL) {
        return h.h;
    }
    tl_hash_config(&h, &st->cfg);
    tl_hash_u32(&h, st->frame);
    tl_hash_u64(&h, st->last_t_ns);
    tl_hash_i32(&h, st->vcell_x);
    tl_hash_i32(&h, st->vcell_y);
    tl_hash_u8(&h, st->map_valid);
    /* Cells in logical order (south-west first), so the digest does not
     * depend on where the torus happens to start. */
    if (st->map_valid) {
        for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
            for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
                int32_t idx = tl_map_index(st, st->vcell_x - TL_HALF + ix, st->vcell_y - TL_HALF + iy);
                tl_hash_cell(&h, &st->cells[idx]);
            }
        }
    }
    tl_hash_u16(&h, st->n_models);
    for (i = 0; i < TL_MAX_MODELS; i++) {
        tl_hash_model(&h, &st->models[i]);
    }
    return h.h;
}

uint64_t tl_output_digest(const tl_output_t *out)
{
    tl_hash_t h;
    uint32_t i, n;
    tl_hash_init(&h);
    if (out == NULL) {
        return h.h;
    }
    tl_hash_u32(&h, out->frame);
    tl_hash_u64(&h, out->t_ns);
    tl_hash_u16(&h, out->window);
    tl_hash_u16(&h, out->win_cols);
    tl_hash_u16(&h, out->win_rows);
    tl_hash_u16(&h, out->win_top);
    n = (uint32_t)out->win_cols * out->win_rows;
    for (i = 0; i < n && i < TL_MAX_WINDOWS; i++) {
        const tl_window_t *w = &out->windows[i];
        tl_hash_u8(&h, w->cls);
        tl_hash_u8(&h, w->flags);
        tl_hash_u16(&h, w->model);
        tl_hash_u32(&h, w->obstacle_ratio);
        tl_hash_u32(&h, w->distance);
    }
    tl_hash_i32(&h, out->origin_x_mm);
    tl_hash_i32(&h, out->origin_y_mm);
    for (i = 0; i < TL_MAP_CELLS; i++) {
        tl_hash_u8(&h, out->cost[i]);
    }
    tl_hash_u32(&h, out->points_used);
    tl_hash_u32(&h, out->points_unlabelled);
    tl_hash_u32(&h, out->points_off_image);
    tl_hash_u32(&h, out->points_off_map);
    tl_hash_u16(&h, out->n_models);
    tl_hash_u16(&h, out->models_created);
    tl_hash_u16(&h, out->models_merged);
    tl_hash_u16(&h, out->models_evicted);
    tl_hash_u16(&h, out->cells_traversed);
    tl_hash_u16(&h, out->bumps_applied);
    tl_hash_u8(&h, out->map_cleared);
    return h.h;
}
