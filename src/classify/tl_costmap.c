/*
 * Planner output in ROS nav2 costmap values: 0 free .. 252 for obstacle
 * ratios below lethal_ratio_q16 (ratio * 253 / 65536), 254 lethal at or
 * above it and in bumped cells, 255 unknown where nothing was classified.
 * The ratio is the cell's, fused over the frames that classified it
 * (tl_fuse.c), and beside each cost goes its confidence.
 * 253 (inscribed) is never produced: inflation is the planner's job.
 */
#include "tl_internal.h"

#define TL_HALF ((int32_t)(TL_MAP_SIZE / 2))

uint8_t tl_nav2_cost(const tl_config_t *cfg, uint32_t ratio_q16)
{
    uint32_t v;
    if (ratio_q16 >= cfg->lethal_ratio_q16) {
        return TL_COST_LETHAL;
    }
    v = (uint32_t)(((uint64_t)ratio_q16 * 253u) >> 16);
    return (uint8_t)(v > TL_COST_MAX_NONLETHAL ? TL_COST_MAX_NONLETHAL : v);
}

/* The cost of cell c whose fused ratio is f. */
static uint8_t tl_cell_cost_of(const tl_config_t *cfg, const tl_cell_map_t *c, uint32_t f)
{
    if (c->flags & TL_CELL_BUMPED) {
        return TL_COST_LETHAL;
    }
    return c->seen != 0u ? tl_nav2_cost(cfg, f) : (uint8_t)TL_COST_UNKNOWN;
}

uint8_t tl_cell_cost(const tl_config_t *cfg, const tl_cell_map_t *c)
{
    return tl_cell_cost_of(cfg, c, tl_cell_fused_ratio(c));
}

/* The fused ratio once for both layers: the projection refreshes a cell
 * at every window that raises its ratio. */
void tl_cell_refresh(tl_state_t *st, uint32_t idx)
{
    const tl_cell_map_t *c = &st->cell_map[idx];
    const uint32_t f = tl_cell_fused_ratio(c);
    st->cell_cost[idx] = tl_cell_cost_of(&st->cfg, c, f);
    st->cell_conf[idx] = tl_cell_confidence_of(c, f);
}

/* The costs are kept per physical cell (st->cell_cost), so the output is
 * the torus unrolled: each map row is two copies, split where the row
 * wraps. */
void tl_costmap_write(const tl_state_t *st, tl_output_t *out)
{
    int32_t iy;
    int32_t wx0 = st->vcell_x - TL_HALF, wy0 = st->vcell_y - TL_HALF;
    const uint32_t px0 = tl_map_wrap(wx0);
    out->origin_x_mm = wx0 * TL_CELL_MM;
    out->origin_y_mm = wy0 * TL_CELL_MM;
    for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
        const uint32_t src = tl_map_wrap(wy0 + iy) * TL_MAP_SIZE;
        const uint8_t *row = &st->cell_cost[src], *conf = &st->cell_conf[src];
        uint8_t *dst = &out->cost[(uint32_t)iy * TL_MAP_SIZE];
        uint8_t *cdst = &out->confidence[(uint32_t)iy * TL_MAP_SIZE];
        memcpy(dst, row + px0, TL_MAP_SIZE - px0);
        memcpy(dst + (TL_MAP_SIZE - px0), row, px0);
        memcpy(cdst, conf + px0, TL_MAP_SIZE - px0);
        memcpy(cdst + (TL_MAP_SIZE - px0), conf, px0);
    }
}
