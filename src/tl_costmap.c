/*
 * Planner output in ROS nav2 costmap values: 0 free .. 252 for obstacle
 * ratios below lethal_ratio_q16 (ratio * 253 / 65536), 254 lethal at or
 * above it and in bumped cells, 255 unknown where nothing was classified.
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

void tl_costmap_write(const tl_state_t *st, tl_output_t *out)
{
    int32_t ix, iy;
    int32_t wx0 = st->vcell_x - TL_HALF, wy0 = st->vcell_y - TL_HALF;
    out->origin_x_mm = wx0 * TL_CELL_MM;
    out->origin_y_mm = wy0 * TL_CELL_MM;
    const uint32_t px0 = tl_map_wrap(wx0);
    for (iy = 0; iy < (int32_t)TL_MAP_SIZE; iy++) {
        const tl_cell_t *row = &st->cells[tl_map_wrap(wy0 + iy) * TL_MAP_SIZE];
        uint32_t px = px0;
        for (ix = 0; ix < (int32_t)TL_MAP_SIZE; ix++) {
            const tl_cell_t *c = &row[px];
            uint8_t v = TL_COST_UNKNOWN;
            px = px + 1u == TL_MAP_SIZE ? 0u : px + 1u;
            if (c->bumped) {
                v = TL_COST_LETHAL;
            } else if (c->seen != 0u) {
                v = tl_nav2_cost(&st->cfg, c->seen_ratio);
            }
            out->cost[iy * (int32_t)TL_MAP_SIZE + ix] = v;
        }
    }
}
