/*
 * The scrolling map. World cell (wx, wy) is stored at physical index
 * (wy mod N) * N + (wx mod N): the map is a torus, so moving the vehicle
 * only clears the rows and columns that enter, never copies cells. The
 * vehicle's cell is at logical position (N/2, N/2), so the map covers world
 * cells vcell - N/2 .. vcell + N/2 - 1 on each axis.
 */
#include "tl_internal.h"

#define TL_HALF ((int32_t)(TL_MAP_SIZE / 2))

/* Floor division (toward minus infinity) for b > 0: cells of negative
 * coordinates must not fold onto cell 0. */
int32_t tl_floor_div(int32_t a, int32_t b)
{
    int32_t q = a / b;
    if ((a % b) != 0 && a < 0) {
        q -= 1;
    }
    return q;
}

uint32_t tl_map_wrap(int32_t w)
{
    int32_t m = w % (int32_t)TL_MAP_SIZE;
    if (m < 0) {
        m += (int32_t)TL_MAP_SIZE;
    }
    return (uint32_t)m;
}

int32_t tl_map_index(const tl_state_t *st, int32_t wx, int32_t wy)
{
    int64_t lx = (int64_t)wx - (int64_t)st->vcell_x + TL_HALF;
    int64_t ly = (int64_t)wy - (int64_t)st->vcell_y + TL_HALF;
    if (!st->map_valid || lx < 0 || ly < 0 || lx >= TL_MAP_SIZE || ly >= TL_MAP_SIZE) {
        return -1;
    }
    return (int32_t)(tl_map_wrap(wy) * TL_MAP_SIZE + tl_map_wrap(wx));
}

int32_t tl_map_index_mm(const tl_state_t *st, int32_t x_mm, int32_t y_mm)
{
    return tl_map_index(st, tl_floor_div(x_mm, TL_CELL_MM), tl_floor_div(y_mm, TL_CELL_MM));
}

void tl_map_locator(const tl_state_t *st, tl_map_locator_t *loc)
{
    int32_t wx0 = st->vcell_x - TL_HALF, wy0 = st->vcell_y - TL_HALF;
    loc->x0_mm = (uint32_t)(wx0 * TL_CELL_MM);
    loc->y0_mm = (uint32_t)(wy0 * TL_CELL_MM);
    loc->px0 = tl_map_wrap(wx0);
    loc->py0 = tl_map_wrap(wy0);
    loc->valid = st->map_valid;
}

void tl_cell_clear(tl_state_t *st, uint32_t idx)
{
    tl_cell_acc_t *a = &st->cell_acc[idx];
    tl_cell_map_t *m = &st->cell_map[idx];
    memset(a, 0, sizeof(*a));
    a->model = TL_NO_MODEL;
    m->seen = 0;
    m->flags = 0;
    m->seen_model = TL_NO_MODEL;
    m->seen_gen = 0;
    st->cell_cost[idx] = TL_COST_UNKNOWN;
    st->cell_conf[idx] = 0;
}

void tl_cell_view(const tl_state_t *st, uint32_t idx, tl_cell_t *out)
{
    const tl_cell_acc_t *a = &st->cell_acc[idx];
    const tl_cell_map_t *m = &st->cell_map[idx];
    memcpy(out->hist, a->hist, sizeof(out->hist));
    out->contrast_sum = a->contrast_sum;
    out->n_ground = a->n_ground;
    out->n_obstacle = a->n_obstacle;
    out->model = a->model;
    out->model_gen = a->model_gen;
    out->seen_model = m->seen_model;
    out->seen_gen = m->seen_gen;
    out->touched = a->touched;
    out->seen = m->seen;
    out->seen_ratio = m->flags & TL_CELL_RATIO_MASK;
    out->fused_ratio = m->seen != 0u ? tl_cell_fused_ratio(m) : 0u;
    out->traversed = (uint8_t)((m->flags & TL_CELL_TRAVERSED) != 0u);
    out->bumped = (uint8_t)((m->flags & TL_CELL_BUMPED) != 0u);
    out->frames = (uint8_t)(m->seen == 0u ? 0u
                            : ((m->flags & TL_CELL_FRAMES_MASK) >> TL_CELL_FRAMES_SHIFT) + 1u);
    out->confidence = tl_cell_confidence(m);
}

void tl_map_clear_all(tl_state_t *st)
{
    uint32_t i;
    for (i = 0; i < TL_MAP_CELLS; i++) {
        tl_cell_clear(st, i);
    }
}

static void tl_map_clear_column(tl_state_t *st, int32_t wx)
{
    uint32_t px = tl_map_wrap(wx), y;
    for (y = 0; y < TL_MAP_SIZE; y++) {
        tl_cell_clear(st, y * TL_MAP_SIZE + px);
    }
}

static void tl_map_clear_row(tl_state_t *st, int32_t wy)
{
    uint32_t py = tl_map_wrap(wy), x;
    for (x = 0; x < TL_MAP_SIZE; x++) {
        tl_cell_clear(st, py * TL_MAP_SIZE + x);
    }
}

int tl_map_scroll(tl_state_t *st, const tl_pose_t *pose)
{
    int32_t nx = tl_floor_div(pose->x_mm, TL_CELL_MM);
    int32_t ny = tl_floor_div(pose->y_mm, TL_CELL_MM);
    int32_t dx, dy, k;
    if (!st->map_valid) {
        tl_map_clear_all(st);
        st->vcell_x = nx;
        st->vcell_y = ny;
        st->map_valid = 1;
        return 0;
    }
    /* The pose limit keeps these differences within int32. */
    dx = nx - st->vcell_x;
    dy = ny - st->vcell_y;
    if (dx >= (int32_t)TL_MAP_SIZE || dx <= -(int32_t)TL_MAP_SIZE ||
        dy >= (int32_t)TL_MAP_SIZE || dy <= -(int32_t)TL_MAP_SIZE) {
        tl_map_clear_all(st);
        st->vcell_x = nx;
        st->vcell_y = ny;
        return 1;
    }
    /* Columns that enter on the side we move to replace the ones that leave
     * on the other side (same physical slots). */
    if (dx > 0) {
        for (k = 0; k < dx; k++) {
            tl_map_clear_column(st, st->vcell_x + TL_HALF + k);
        }
    } else {
        for (k = 0; k < -dx; k++) {
            tl_map_clear_column(st, st->vcell_x - TL_HALF - 1 - k);
        }
    }
    st->vcell_x = nx;
    if (dy > 0) {
        for (k = 0; k < dy; k++) {
            tl_map_clear_row(st, st->vcell_y + TL_HALF + k);
        }
    } else {
        for (k = 0; k < -dy; k++) {
            tl_map_clear_row(st, st->vcell_y - TL_HALF - 1 - k);
        }
    }
    st->vcell_y = ny;
    return 0;
}

int tl_map_recentre(tl_state_t *st, int32_t kx, int32_t ky)
{
    /* World cell w becomes w - k * N, and (w - k * N) mod N = w mod N: the
     * torus index of every cell is unchanged, so only the vehicle's world
     * cell is rewritten. */
    int64_t nx = (int64_t)st->vcell_x - (int64_t)kx * TL_MAP_SIZE;
    int64_t ny = (int64_t)st->vcell_y - (int64_t)ky * TL_MAP_SIZE;
    if (nx > INT32_MAX || nx < -INT32_MAX || ny > INT32_MAX || ny < -INT32_MAX) {
        return -1;
    }
    st->vcell_x = (int32_t)nx;
    st->vcell_y = (int32_t)ny;
    return 0;
}
