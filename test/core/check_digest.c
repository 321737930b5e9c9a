/* The state digest is what src/tl_digest.c says it is: XXH64 (checked
 * against the reference library's values) of the documented bytes (built
 * here independently, field by field), and it sees every field. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"
#include "tl_scenario.h"

/* ---- XXH64 against the reference implementation ---- */

static void dg_lcg_bytes(uint8_t *buf, size_t n)
{
    uint32_t s = 12345u;
    size_t i;
    for (i = 0; i < n; i++) {
        s = s * 1103515245u + 12345u;
        buf[i] = (uint8_t)(s >> 16);
    }
}

START_TEST(test_xxh64_reference_values)
{
    /* XXH64(data, n, seed 0) of the first n bytes, from libxxhash 0.8.1 */
    static const struct {
        size_t n;
        uint64_t h;
    } ref[] = {{0, 0xef46db3751d8e999ull},
               {32, 0xcf01c3b2a77d9c5eull},
               {96, 0x5f524d0e7cd96997ull},
               {4096, 0x77d3f75be8fcf7c9ull}};
    static uint8_t buf[4096];
    size_t k;
    dg_lcg_bytes(buf, sizeof(buf));
    for (k = 0; k < sizeof(ref) / sizeof(ref[0]); k++) {
        tl_xxh64_t x;
        tl_xxh64_init(&x);
        tl_xxh64_stripes(&x, buf, ref[k].n);
        ck_assert_msg(tl_xxh64_final(&x) == ref[k].h, "n = %u", (unsigned)ref[k].n);
    }
}
END_TEST

/* ---- the serialisation, written from its description ---- */

typedef struct {
    uint8_t *p;
    size_t n;
} dg_buf_t;

static void dg_put(dg_buf_t *b, uint64_t v, unsigned bytes)
{
    unsigned i;
    for (i = 0; i < bytes; i++) {
        b->p[b->n++] = (uint8_t)(v >> (8u * i));
    }
}

static void dg_pad(dg_buf_t *b)
{
    while (b->n % 32u != 0u) {
        b->p[b->n++] = 0;
    }
}

static uint64_t dg_reference_digest(const tl_state_t *st)
{
    const tl_config_t *c = &st->cfg;
    dg_buf_t b;
    tl_xxh64_t x;
    uint32_t i, f, k;
    uint64_t h;
    b.p = malloc(TL_MAP_CELLS * 96u + TL_MAX_MODELS * 256u + 256u);
    b.n = 0;
    ck_assert_ptr_nonnull(b.p);
    dg_put(&b, c->image_width, 2);
    dg_put(&b, c->image_height, 2);
    dg_put(&b, (uint32_t)c->fx_milli, 4);
    dg_put(&b, (uint32_t)c->fy_milli, 4);
    dg_put(&b, (uint32_t)c->cx_milli, 4);
    dg_put(&b, (uint32_t)c->cy_milli, 4);
    dg_put(&b, (uint32_t)c->cam_forward_mm, 4);
    dg_put(&b, (uint32_t)c->cam_left_mm, 4);
    dg_put(&b, (uint32_t)c->cam_height_mm, 4);
    dg_put(&b, c->cam_pitch, 2);
    dg_put(&b, c->cam_roll, 2);
    dg_put(&b, c->min_points, 4);
    dg_put(&b, c->purity_permille, 2);
    dg_put(&b, c->merge_distance, 4);
    dg_put(&b, c->match_distance, 4);
    dg_put(&b, c->obstacle_ratio_q16, 4);
    dg_put(&b, c->window, 2);
    dg_put(&b, (uint16_t)c->horizon_margin_px, 2);
    dg_put(&b, c->remove_singletons, 1);
    dg_put(&b, c->reserved0, 1);
    dg_put(&b, c->w_color, 2);
    dg_put(&b, c->w_intensity, 2);
    dg_put(&b, c->w_texture, 2);
    dg_put(&b, c->w_contrast, 2);
    dg_put(&b, c->traverse_weight, 4);
    dg_put(&b, c->bump_weight, 4);
    dg_put(&b, (uint32_t)c->footprint_length_mm, 4);
    dg_put(&b, (uint32_t)c->footprint_width_mm, 4);
    dg_put(&b, (uint32_t)c->bumper_forward_mm, 4);
    dg_put(&b, (uint32_t)c->ir_forward_mm, 4);
    dg_put(&b, c->lethal_ratio_q16, 4);
    dg_put(&b, (uint32_t)c->max_range_mm, 4);
    dg_put(&b, (uint32_t)c->label_obstacle_height_mm, 4);
    dg_put(&b, (uint32_t)c->label_min_height_mm, 4);
    dg_put(&b, (uint32_t)c->label_cell_spread_mm, 4);
    dg_put(&b, st->frame, 4);
    dg_put(&b, st->last_t_ns, 8);
    dg_put(&b, (uint32_t)st->vcell_x, 4);
    dg_put(&b, (uint32_t)st->vcell_y, 4);
    dg_put(&b, st->map_valid, 1);
    dg_put(&b, st->n_models, 2);
    dg_pad(&b);
    for (i = 0; st->map_valid && i < TL_MAP_CELLS; i++) {
        tl_cell_t cell;
        tl_cell_view(st, i, &cell);
        for (f = 0; f < 4u; f++) {
            for (k = 0; k < 8u; k++) {
                dg_put(&b, cell.hist[f][k], 2);
            }
        }
        dg_put(&b, cell.contrast_sum, 4);
        dg_put(&b, cell.n_ground, 2);
        dg_put(&b, cell.n_obstacle, 2);
        dg_put(&b, cell.touched, 4);
        dg_put(&b, cell.model, 2);
        dg_put(&b, cell.model_gen, 2);
        dg_put(&b, cell.seen, 4);
        /* the evidence of earlier frames (tl_fuse.c) is in the same word */
        dg_put(&b, cell.seen_ratio + cell.traversed * 131072u + cell.bumped * 262144u +
                       (st->cell_map[i].flags & (TL_CELL_EVIDENCE_MASK | TL_CELL_FRAMES_MASK)),
               4);
        dg_put(&b, cell.seen_model, 2);
        dg_put(&b, cell.seen_gen, 2);
        dg_pad(&b);
    }
    for (i = 0; i < TL_MAX_MODELS; i++) {
        const tl_model_t *m = &st->models[i];
        dg_put(&b, m->used, 1);
        dg_put(&b, m->gen, 2);
        if (m->used) {
            for (f = 0; f < 4u; f++) {
                for (k = 0; k < 8u; k++) {
                    dg_put(&b, m->hist[f][k], 4);
                }
            }
            dg_put(&b, m->contrast_sum, 4);
            dg_put(&b, m->n_points, 4);
            dg_put(&b, m->n_ground, 4);
            dg_put(&b, m->n_obstacle, 4);
            dg_put(&b, m->obstacle_ratio, 4);
            dg_put(&b, m->last_used, 4);
            for (k = 0; k < TL_VEC_LEN; k++) {
                dg_put(&b, m->vec[k], 2);
            }
        }
        dg_pad(&b);
    }
    tl_xxh64_init(&x);
    tl_xxh64_stripes(&x, b.p, b.n);
    h = tl_xxh64_final(&x);
    free(b.p);
    return h;
}

/* Add delta to field k of cell idx (the fields the serialisation lists;
 * four histogram bins stand for the 32). */
#define DG_CELL_FIELDS 16u
static void dg_cell_poke(tl_state_t *st, uint32_t idx, uint32_t k, int delta)
{
    tl_cell_acc_t *a = &st->cell_acc[idx];
    tl_cell_map_t *m = &st->cell_map[idx];
    const uint32_t d = (uint32_t)(int64_t)delta;
    switch (k) {
    case 0: a->hist[0][0] = (uint16_t)(a->hist[0][0] + delta); break;
    case 1: a->hist[1][3] = (uint16_t)(a->hist[1][3] + delta); break;
    case 2: a->hist[2][5] = (uint16_t)(a->hist[2][5] + delta); break;
    case 3: a->hist[3][7] = (uint16_t)(a->hist[3][7] + delta); break;
    case 4: a->contrast_sum += d; break;
    case 5: a->n_ground = (uint16_t)(a->n_ground + delta); break;
    case 6: a->n_obstacle = (uint16_t)(a->n_obstacle + delta); break;
    case 7: a->touched += d; break;
    case 8: a->model = (uint16_t)(a->model + delta); break;
    case 9: a->model_gen = (uint16_t)(a->model_gen + delta); break;
    case 10: m->seen += d; break;
    case 11: m->flags += d; break; /* seen_ratio */
    case 12: m->seen_model = (uint16_t)(m->seen_model + delta); break;
    case 13: m->seen_gen = (uint16_t)(m->seen_gen + delta); break;
    case 14: m->flags ^= TL_CELL_TRAVERSED; break;
    default: m->flags ^= TL_CELL_BUMPED; break;
    }
}

static tl_output_t dg_out;
static tl_scn_buffers_t dg_bufs;

START_TEST(test_state_digest_is_the_documented_bytes)
{
    tl_state_t *st = malloc(sizeof(*st));
    tl_config_t cfg;
    uint64_t s, o;
    ck_assert_ptr_nonnull(st);
    /* before any step (map not valid: no cells), then after the scenario */
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(st, &cfg), TL_OK);
    ck_assert(tl_state_digest(st) == dg_reference_digest(st));
    ck_assert_int_eq(tl_scn_run(st, &dg_out, &dg_bufs, TL_SCN_FRAMES, &s, &o), TL_OK);
    ck_assert_uint_gt(tl_model_count(st), 0);
    ck_assert(s == tl_state_digest(st));
    ck_assert(s == dg_reference_digest(st));
    free(st);
}
END_TEST

/* Both ways of hashing the cells give the same words. */
START_TEST(test_cells_by_memory_equal_by_fields)
{
    tl_state_t *st = malloc(sizeof(*st));
    tl_xxh64_t a, b;
    uint64_t s, o;
    ck_assert_ptr_nonnull(st);
    ck_assert_int_eq(tl_scn_run(st, &dg_out, &dg_bufs, TL_SCN_FRAMES, &s, &o), TL_OK);
    tl_xxh64_init(&a);
    tl_xxh64_init(&b);
    tl_hash_cells(&a, st, 0);
    tl_hash_cells(&b, st, 1);
    ck_assert(tl_xxh64_final(&a) == tl_xxh64_final(&b));
    free(st);
}
END_TEST

START_TEST(test_state_digest_sees_every_cell_field)
{
    tl_state_t *st = malloc(sizeof(*st));
    uint64_t s, o, base;
    /* one cell somewhere in the middle of the storage, one per field */
    const uint32_t idx = TL_MAP_CELLS / 2u + 7u;
    uint32_t field;
    ck_assert_ptr_nonnull(st);
    ck_assert_int_eq(tl_scn_run(st, &dg_out, &dg_bufs, 6, &s, &o), TL_OK);
    base = tl_state_digest(st);
    for (field = 0; field < DG_CELL_FIELDS; field++) {
        dg_cell_poke(st, idx, field, 1);
        ck_assert_msg(tl_state_digest(st) != base, "cell field %u", field);
        dg_cell_poke(st, idx, field, -1);
        ck_assert_msg(tl_state_digest(st) == base, "cell field %u put back", field);
    }
    st->models[0].vec[TL_VEC_CONTRAST]++;
    ck_assert(tl_state_digest(st) != base);
    st->models[0].vec[TL_VEC_CONTRAST]--;
    st->models[1].gen++;
    ck_assert(tl_state_digest(st) != base);
    st->models[1].gen--;
    st->last_t_ns++;
    ck_assert(tl_state_digest(st) != base);
    free(st);
}
END_TEST

TL_SUITE("digest", test_xxh64_reference_values, test_state_digest_is_the_documented_bytes,
         test_cells_by_memory_equal_by_fields, test_state_digest_sees_every_cell_field)
