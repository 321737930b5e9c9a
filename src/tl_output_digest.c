/*
 * The output digest: FNV-1a (64-bit) over a canonical serialisation of
 * every field of a tl_output_t, in declaration order, each integer as its
 * little-endian bytes (windows and costs only as far as the grid goes).
 * Hashing fields rather than raw memory keeps padding and byte order out
 * of it. An output is about 50 kB, so the byte-serial hash costs little;
 * the state, a hundred times larger, has its own (tl_digest.c).
 */
#include "tl_internal.h"

#define TL_FNV_OFFSET 0xcbf29ce484222325ull
#define TL_FNV_PRIME 0x100000001b3ull

static uint64_t tl_fnv_u8(uint64_t h, uint8_t v)
{
    return (h ^ v) * TL_FNV_PRIME;
}

static uint64_t tl_fnv_u16(uint64_t h, uint16_t v)
{
    return tl_fnv_u8(tl_fnv_u8(h, (uint8_t)(v & 0xFFu)), (uint8_t)(v >> 8));
}

static uint64_t tl_fnv_u32(uint64_t h, uint32_t v)
{
    return tl_fnv_u16(tl_fnv_u16(h, (uint16_t)(v & 0xFFFFu)), (uint16_t)(v >> 16));
}

static uint64_t tl_fnv_u64(uint64_t h, uint64_t v)
{
    return tl_fnv_u32(tl_fnv_u32(h, (uint32_t)(v & 0xFFFFFFFFu)), (uint32_t)(v >> 32));
}

uint64_t tl_output_digest(const tl_output_t *out)
{
    uint64_t h = TL_FNV_OFFSET;
    uint32_t i, n;
    if (out == NULL) {
        return h;
    }
    h = tl_fnv_u32(h, out->frame);
    h = tl_fnv_u64(h, out->t_ns);
    h = tl_fnv_u16(h, out->window);
    h = tl_fnv_u16(h, out->win_cols);
    h = tl_fnv_u16(h, out->win_rows);
    h = tl_fnv_u16(h, out->win_top);
    h = tl_fnv_u16(h, out->image_width);
    h = tl_fnv_u16(h, out->image_height);
    n = (uint32_t)out->win_cols * out->win_rows;
    for (i = 0; i < n && i < TL_MAX_WINDOWS; i++) {
        const tl_window_t *w = &out->windows[i];
        h = tl_fnv_u8(h, w->cls);
        h = tl_fnv_u8(h, w->flags);
        h = tl_fnv_u16(h, w->model);
        h = tl_fnv_u32(h, w->obstacle_ratio);
        h = tl_fnv_u32(h, w->distance);
    }
    h = tl_fnv_u32(h, (uint32_t)out->origin_x_mm);
    h = tl_fnv_u32(h, (uint32_t)out->origin_y_mm);
    for (i = 0; i < TL_MAP_CELLS; i++) {
        h = tl_fnv_u8(h, out->cost[i]);
    }
    for (i = 0; i < TL_MAP_CELLS; i++) {
        h = tl_fnv_u8(h, out->confidence[i]);
    }
    h = tl_fnv_u32(h, out->points_used);
    h = tl_fnv_u32(h, out->points_unlabelled);
    h = tl_fnv_u32(h, out->points_off_image);
    h = tl_fnv_u32(h, out->points_off_map);
    h = tl_fnv_u16(h, out->n_models);
    h = tl_fnv_u16(h, out->models_created);
    h = tl_fnv_u16(h, out->models_merged);
    h = tl_fnv_u16(h, out->models_evicted);
    h = tl_fnv_u16(h, out->cells_traversed);
    h = tl_fnv_u16(h, out->bumps_applied);
    h = tl_fnv_u8(h, out->map_cleared);
    return h;
}
