/*
 * The state digest: XXH64 (seed 0) of a canonical serialisation of the
 * state, so that replays and other architectures can prove they hold the
 * same state bit for bit.
 *
 * The serialisation is a sequence of records, each the little-endian bytes
 * of its fields in the order listed below, zero-padded to a multiple of 32
 * bytes (one XXH64 stripe), so the hash always consumes whole stripes:
 *
 *  - the header: every config field in declaration order (the signed ones
 *    as their two's complement), then frame (u32), last_t_ns (u64), vcell_x,
 *    vcell_y (i32), map_valid (u8) and n_models (u16);
 *  - when map_valid: one 96-byte record per cell, in storage order (index
 *    (wy mod N) * N + (wx mod N), which depends on the cell's world
 *    position only, so equal states always list their cells alike): the 32
 *    histogram counts (u16, histogram by histogram), contrast_sum (u32),
 *    n_ground, n_obstacle (u16), touched (u32), model, model_gen (u16),
 *    seen (u32), seen_ratio + traversed * 2^17 + bumped * 2^18 + the
 *    evidence of earlier frames * 2^19 + their count * 2^27 (u32: a ratio
 *    is at most 65536; tl_cell_map_t.flags as it is), seen_model, seen_gen
 *    (u16);
 *  - one record per model slot: used (u8), gen (u16) and, for a used slot,
 *    its 32 counts, contrast_sum, n_points, n_ground, n_obstacle,
 *    obstacle_ratio, last_used (u32) and its 33 vector elements (u16).
 *
 * Why not FNV-1a over the same bytes, as before: FNV-1a is one multiply
 * per byte in a single dependency chain, and the map alone is 3.8 MB, so
 * the digest cost ten steps; XXH64 takes 8 bytes per multiply in four
 * independent lanes. It is the standard XXH64, so any xxhash library can
 * recompute a digest from the bytes described here.
 */
#include <stddef.h>
#include "tl_internal.h"

#define TL_XXH_P1 11400714785074694791ull
#define TL_XXH_P2 14029467366897019727ull
#define TL_XXH_P3 1609587929392839161ull
#define TL_XXH_P4 9650029242287828579ull
#define TL_XXH_P5 2870177450012600261ull

static uint64_t tl_rotl64(uint64_t x, unsigned r)
{
    return (x << r) | (x >> (64u - r));
}

static uint64_t tl_xxh_round(uint64_t acc, uint64_t input)
{
    acc += input * TL_XXH_P2;
    acc = tl_rotl64(acc, 31);
    return acc * TL_XXH_P1;
}

static uint64_t tl_xxh_merge(uint64_t acc, uint64_t v)
{
    acc ^= tl_xxh_round(0, v);
    return acc * TL_XXH_P1 + TL_XXH_P4;
}

void tl_xxh64_init(tl_xxh64_t *x)
{
    x->v[0] = TL_XXH_P1 + TL_XXH_P2;
    x->v[1] = TL_XXH_P2;
    x->v[2] = 0;
    x->v[3] = 0u - TL_XXH_P1;
    x->len = 0;
}

/* One 32-byte stripe given as its four little-endian words. */
static void tl_xxh64_stripe(tl_xxh64_t *x, uint64_t a, uint64_t b, uint64_t c, uint64_t d)
{
    x->v[0] = tl_xxh_round(x->v[0], a);
    x->v[1] = tl_xxh_round(x->v[1], b);
    x->v[2] = tl_xxh_round(x->v[2], c);
    x->v[3] = tl_xxh_round(x->v[3], d);
    x->len += 32u;
}

void tl_xxh64_stripes(tl_xxh64_t *x, const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i + 32u <= n; i += 32u) {
        tl_xxh64_stripe(x, tl_get_le64(p + i), tl_get_le64(p + i + 8u), tl_get_le64(p + i + 16u),
                        tl_get_le64(p + i + 24u));
    }
}

/* The XXH64 of what was fed: whole stripes only, so there is no tail. */
uint64_t tl_xxh64_final(const tl_xxh64_t *x)
{
    uint64_t h;
    if (x->len >= 32u) {
        h = tl_rotl64(x->v[0], 1) + tl_rotl64(x->v[1], 7) + tl_rotl64(x->v[2], 12) +
            tl_rotl64(x->v[3], 18);
        h = tl_xxh_merge(h, x->v[0]);
        h = tl_xxh_merge(h, x->v[1]);
        h = tl_xxh_merge(h, x->v[2]);
        h = tl_xxh_merge(h, x->v[3]);
    } else {
        h = TL_XXH_P5;
    }
    h += x->len;
    h ^= h >> 33;
    h *= TL_XXH_P2;
    h ^= h >> 29;
    h *= TL_XXH_P3;
    h ^= h >> 32;
    return h;
}

/* ---- records built byte by byte (the header and the models) ---- */

typedef struct {
    uint8_t b[256];
    uint32_t n;
} tl_record_t;

static void tl_rec_put(tl_record_t *r, uint64_t v, uint32_t bytes)
{
    uint32_t i;
    for (i = 0; i < bytes; i++) {
        r->b[r->n++] = (uint8_t)(v >> (8u * i));
    }
}

/* Pad to whole stripes and hash. */
static void tl_rec_flush(tl_xxh64_t *x, tl_record_t *r)
{
    while ((r->n & 31u) != 0u) {
        r->b[r->n++] = 0;
    }
    tl_xxh64_stripes(x, r->b, r->n);
    r->n = 0;
}

static void tl_rec_config(tl_record_t *r, const tl_config_t *c)
{
    tl_rec_put(r, c->image_width, 2);
    tl_rec_put(r, c->image_height, 2);
    tl_rec_put(r, (uint32_t)c->fx_milli, 4);
    tl_rec_put(r, (uint32_t)c->fy_milli, 4);
    tl_rec_put(r, (uint32_t)c->cx_milli, 4);
    tl_rec_put(r, (uint32_t)c->cy_milli, 4);
    tl_rec_put(r, (uint32_t)c->cam_forward_mm, 4);
    tl_rec_put(r, (uint32_t)c->cam_left_mm, 4);
    tl_rec_put(r, (uint32_t)c->cam_height_mm, 4);
    tl_rec_put(r, c->cam_pitch, 2);
    tl_rec_put(r, c->cam_roll, 2);
    tl_rec_put(r, c->min_points, 4);
    tl_rec_put(r, c->purity_permille, 2);
    tl_rec_put(r, c->merge_distance, 4);
    tl_rec_put(r, c->match_distance, 4);
    tl_rec_put(r, c->obstacle_ratio_q16, 4);
    tl_rec_put(r, c->window, 2);
    tl_rec_put(r, (uint16_t)c->horizon_margin_px, 2);
    tl_rec_put(r, c->remove_singletons, 1);
    tl_rec_put(r, c->reserved0, 1);
    tl_rec_put(r, c->w_color, 2);
    tl_rec_put(r, c->w_intensity, 2);
    tl_rec_put(r, c->w_texture, 2);
    tl_rec_put(r, c->w_contrast, 2);
    tl_rec_put(r, c->traverse_weight, 4);
    tl_rec_put(r, c->bump_weight, 4);
    tl_rec_put(r, (uint32_t)c->footprint_length_mm, 4);
    tl_rec_put(r, (uint32_t)c->footprint_width_mm, 4);
    tl_rec_put(r, (uint32_t)c->bumper_forward_mm, 4);
    tl_rec_put(r, (uint32_t)c->ir_forward_mm, 4);
    tl_rec_put(r, c->lethal_ratio_q16, 4);
    tl_rec_put(r, (uint32_t)c->max_range_mm, 4);
    tl_rec_put(r, (uint32_t)c->label_obstacle_height_mm, 4);
    tl_rec_put(r, (uint32_t)c->label_min_height_mm, 4);
    tl_rec_put(r, (uint32_t)c->label_cell_spread_mm, 4);
    /* label_ground_radius_mm and label_ground_slope_permille are not
     * hashed: the labeller runs before the core (its labels are in the
     * points), so they never reach the state, and logs written before they
     * existed keep their recorded digests. */
}

static void tl_rec_model(tl_record_t *r, const tl_model_t *m)
{
    uint32_t f, b;
    tl_rec_put(r, m->used, 1);
    tl_rec_put(r, m->gen, 2);
    if (!m->used) {
        return;
    }
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            tl_rec_put(r, m->hist[f][b], 4);
        }
    }
    tl_rec_put(r, m->contrast_sum, 4);
    tl_rec_put(r, m->n_points, 4);
    tl_rec_put(r, m->n_ground, 4);
    tl_rec_put(r, m->n_obstacle, 4);
    tl_rec_put(r, m->obstacle_ratio, 4);
    tl_rec_put(r, m->last_used, 4);
    for (b = 0; b < TL_VEC_LEN; b++) {
        tl_rec_put(r, m->vec[b], 2);
    }
}

/* ---- cells: twelve words each ---- */

/* On a little-endian host a cell's two parts, as laid out in core.h, are
 * already the serialisation's bytes (no padding, fields in order): the
 * words are loaded as they are. Elsewhere they are assembled from the
 * fields. Both give the same words (test/core/check_digest.c builds the
 * bytes a third way). */
TL_STATIC_ASSERT(sizeof(tl_cell_acc_t) == 80u && sizeof(tl_cell_map_t) == 12u, cell_sizes);
TL_STATIC_ASSERT(offsetof(tl_cell_acc_t, contrast_sum) == 64u &&
                     offsetof(tl_cell_acc_t, n_ground) == 68u &&
                     offsetof(tl_cell_acc_t, n_obstacle) == 70u &&
                     offsetof(tl_cell_acc_t, touched) == 72u && offsetof(tl_cell_acc_t, model) == 76u &&
                     offsetof(tl_cell_acc_t, model_gen) == 78u,
                 cell_acc_is_its_serialisation);
TL_STATIC_ASSERT(offsetof(tl_cell_map_t, flags) == 4u && offsetof(tl_cell_map_t, seen_model) == 8u &&
                     offsetof(tl_cell_map_t, seen_gen) == 10u,
                 cell_map_is_its_serialisation);

static int tl_host_little_endian(void)
{
    const uint32_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1u;
}

static uint64_t tl_w16x4(const uint16_t *h)
{
    /* in two halves: gcc then merges the loads more often */
    uint64_t lo = (uint32_t)h[0] | (uint32_t)h[1] << 16;
    uint64_t hi = (uint32_t)h[2] | (uint32_t)h[3] << 16;
    return lo | hi << 32;
}

static void tl_hash_cells_fields(tl_xxh64_t *x, const tl_state_t *st)
{
    uint32_t i;
    for (i = 0; i < TL_MAP_CELLS; i++) {
        const tl_cell_acc_t *a = &st->cell_acc[i];
        const tl_cell_map_t *m = &st->cell_map[i];
        tl_xxh64_stripe(x, tl_w16x4(&a->hist[0][0]), tl_w16x4(&a->hist[0][4]),
                        tl_w16x4(&a->hist[1][0]), tl_w16x4(&a->hist[1][4]));
        tl_xxh64_stripe(x, tl_w16x4(&a->hist[2][0]), tl_w16x4(&a->hist[2][4]),
                        tl_w16x4(&a->hist[3][0]), tl_w16x4(&a->hist[3][4]));
        tl_xxh64_stripe(x,
                        (uint64_t)a->contrast_sum | (uint64_t)a->n_ground << 32 |
                            (uint64_t)a->n_obstacle << 48,
                        (uint64_t)a->touched | (uint64_t)a->model << 32 |
                            (uint64_t)a->model_gen << 48,
                        (uint64_t)m->seen | (uint64_t)m->flags << 32,
                        (uint64_t)m->seen_model | (uint64_t)m->seen_gen << 16);
    }
}

/* The words loaded straight from the cells (tl_get_le64 compiles to one load
 * on a little-endian host; the core is built -ffreestanding, where memcpy
 * is a call), and the hash's lanes kept in locals: x is stored once, not
 * after every stripe (the cells are read through a character pointer,
 * which may alias it). */
static void tl_hash_cells_memory(tl_xxh64_t *x, const tl_state_t *st)
{
    uint64_t v0 = x->v[0], v1 = x->v[1], v2 = x->v[2], v3 = x->v[3];
    uint32_t i;
    for (i = 0; i < TL_MAP_CELLS; i++) {
        const uint8_t *a = (const uint8_t *)&st->cell_acc[i];
        const uint8_t *m = (const uint8_t *)&st->cell_map[i];
        v0 = tl_xxh_round(v0, tl_get_le64(a));
        v1 = tl_xxh_round(v1, tl_get_le64(a + 8));
        v2 = tl_xxh_round(v2, tl_get_le64(a + 16));
        v3 = tl_xxh_round(v3, tl_get_le64(a + 24));
        v0 = tl_xxh_round(v0, tl_get_le64(a + 32));
        v1 = tl_xxh_round(v1, tl_get_le64(a + 40));
        v2 = tl_xxh_round(v2, tl_get_le64(a + 48));
        v3 = tl_xxh_round(v3, tl_get_le64(a + 56));
        v0 = tl_xxh_round(v0, tl_get_le64(a + 64));
        v1 = tl_xxh_round(v1, tl_get_le64(a + 72));
        v2 = tl_xxh_round(v2, tl_get_le64(m));
        v3 = tl_xxh_round(v3, tl_get_le32(m + 8));
    }
    x->v[0] = v0;
    x->v[1] = v1;
    x->v[2] = v2;
    x->v[3] = v3;
    x->len += (uint64_t)TL_MAP_CELLS * 96u;
}

/* Either path; exposed so that the test can compare them. */
void tl_hash_cells(tl_xxh64_t *x, const tl_state_t *st, int by_fields)
{
    if (by_fields || !tl_host_little_endian()) {
        tl_hash_cells_fields(x, st);
    } else {
        tl_hash_cells_memory(x, st);
    }
}

uint64_t tl_state_digest(const tl_state_t *st)
{
    tl_xxh64_t x;
    tl_record_t r;
    uint32_t i;
    tl_xxh64_init(&x);
    r.n = 0;
    if (st == NULL) {
        return tl_xxh64_final(&x);
    }
    tl_rec_config(&r, &st->cfg);
    tl_rec_put(&r, st->frame, 4);
    tl_rec_put(&r, st->last_t_ns, 8);
    tl_rec_put(&r, (uint32_t)st->vcell_x, 4);
    tl_rec_put(&r, (uint32_t)st->vcell_y, 4);
    tl_rec_put(&r, st->map_valid, 1);
    tl_rec_put(&r, st->n_models, 2);
    tl_rec_flush(&x, &r);
    if (st->map_valid) {
        tl_hash_cells(&x, st, 0);
    }
    for (i = 0; i < TL_MAX_MODELS; i++) {
        tl_rec_model(&r, &st->models[i]);
        tl_rec_flush(&x, &r);
    }
    return tl_xxh64_final(&x);
}
