/*
 * Planner output in ROS nav2 costmap values: 0 free .. 252 for obstacle
 * ratios below lethal_ratio_q16 (ratio * 253 / 65536), 254 lethal at or
 * above it and in bumped cells, 255 unknown where nothing was classified.
 * The ratio is the cell's, fused over the frames that classified it
 * (tl_fuse.c, which keeps each cell's cost and confidence; the mapping
 * from ratio to cost is tl_nav2_cost, tl_internal.h), and beside each
 * cost goes its confidence.
 * 253 (inscribed) is never produced: inflation is the planner's job.
 */
#include "tl_internal.h"

#define TL_HALF ((int32_t)(TL_MAP_SIZE / 2))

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
