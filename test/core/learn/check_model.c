/* Models: normalisation, the weighted distance, the full-table policy. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

START_TEST(test_vec_normalised)
{
    uint32_t hist[4][8];
    uint16_t vec[TL_VEC_LEN];
    memset(hist, 0, sizeof(hist));
    hist[0][1] = 3; hist[0][2] = 1;     /* 0.75, 0.25 */
    hist[1][0] = 4;
    hist[2][7] = 4;
    hist[3][3] = 2; hist[3][4] = 2;
    tl_vec_from_counts((const uint32_t(*)[8])hist, 4u * 255u / 2u, vec); /* mean contrast 0.5 */
    ck_assert_uint_eq(vec[1], 768);
    ck_assert_uint_eq(vec[2], 256);
    ck_assert_uint_eq(vec[8], 1024);
    ck_assert_uint_eq(vec[16 + 7], 1024);
    ck_assert_uint_eq(vec[24 + 3], 512);
    ck_assert_uint_eq(vec[TL_VEC_CONTRAST], 512); /* 510 / (4 * 255) = 0.5 */
}
END_TEST

START_TEST(test_distance)
{
    tl_config_t cfg;
    uint16_t a[TL_VEC_LEN], b[TL_VEC_LEN];
    tl_config_default(&cfg);
    memset(a, 0, sizeof(a));
    memset(b, 0, sizeof(b));
    a[0] = 1024; b[1] = 1024;               /* R/G differs completely: SSD 2.0 */
    a[16] = 1024; b[16] = 1024;             /* intensity equal */
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, a), 0);
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), 2u * TL_DIST_ONE);
    cfg.w_color = 128;                      /* half weight */
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), TL_DIST_ONE);
    cfg.w_color = 0;                        /* colour switched off */
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), 0);
    a[TL_VEC_CONTRAST] = 1024;              /* contrast 1.0 apart */
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), TL_DIST_ONE);
    cfg.w_contrast = 0;
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), 0);
    cfg.w_texture = 256;
    a[24] = 1024;
    ck_assert_uint_eq(tl_vec_distance(&cfg, a, b), TL_DIST_ONE);
    ck_assert_uint_eq(tl_vec_distance(&cfg, b, a), TL_DIST_ONE); /* symmetric */
}
END_TEST

START_TEST(test_ratio)
{
    ck_assert_uint_eq(tl_ratio_q16(0, 0), 0);
    ck_assert_uint_eq(tl_ratio_q16(1, 0), 0);
    ck_assert_uint_eq(tl_ratio_q16(0, 5), TL_Q16_ONE);
    ck_assert_uint_eq(tl_ratio_q16(3, 1), TL_Q16_ONE / 4u);
}
END_TEST

START_TEST(test_nearest_ties_lowest_id)
{
    tl_state_t *st = tl_check_state(NULL);
    uint16_t v[TL_VEC_LEN];
    uint32_t d;
    int ev;
    uint16_t a = tl_model_alloc(st, &ev), b = tl_model_alloc(st, &ev);
    memset(v, 0, sizeof(v));
    ck_assert_uint_eq(tl_model_nearest(st, v, TL_NO_MODEL, &d), a);
    ck_assert_uint_eq(d, 0);
    /* a hint on the higher id of a tie does not win it */
    ck_assert_uint_eq(tl_model_nearest(st, v, b, &d), a);
    ck_assert_uint_eq(d, 0);
    st->models[a].vec[0] = 100;
    tl_search_put(st, a);
    ck_assert_uint_eq(tl_model_nearest(st, v, TL_NO_MODEL, &d), b);
    ck_assert_uint_eq(tl_model_nearest(st, v, a, &d), b);
    free(st);
}
END_TEST

START_TEST(test_full_table_evicts_lru)
{
    tl_state_t *st = tl_check_state(NULL);
    uint32_t i;
    int ev;
    uint16_t id, gen;
    for (i = 0; i < TL_MAX_MODELS; i++) {
        ck_assert_uint_eq(tl_model_alloc(st, &ev), i);
        ck_assert_int_eq(ev, 0);
        st->models[i].last_used = 1000u + i;
    }
    ck_assert_uint_eq(st->n_models, TL_MAX_MODELS);
    /* oldest: set two to the same smallest value; the lower id goes */
    st->models[TL_MAX_MODELS - 1].last_used = 5;
    if (TL_MAX_MODELS > 2) {
        st->models[2].last_used = 5;
    }
    gen = st->models[TL_MAX_MODELS > 2 ? 2 : TL_MAX_MODELS - 1].gen;
    id = tl_model_alloc(st, &ev);
    ck_assert_int_eq(ev, 1);
    ck_assert_uint_eq(id, TL_MAX_MODELS > 2 ? 2 : TL_MAX_MODELS - 1);
    ck_assert_uint_eq(st->n_models, TL_MAX_MODELS);
    ck_assert_uint_eq(st->models[id].last_used, 0);
    /* a cell that pointed at the old model sees that it is gone */
    ck_assert(!tl_model_valid(st, id, gen));
    ck_assert(tl_model_valid(st, id, (uint16_t)(gen + 1u)));
    ck_assert(!tl_model_valid(st, TL_NO_MODEL, 0));
    free(st);
}
END_TEST

START_TEST(test_model_counts_saturate)
{
    tl_state_t *st = tl_check_state(NULL);
    tl_model_t *m;
    uint32_t hist[4][8];
    int ev;
    uint16_t id = tl_model_alloc(st, &ev);
    m = &st->models[id];
    memset(hist, 0, sizeof(hist));
    hist[0][0] = hist[1][0] = hist[2][0] = hist[3][0] = 1000;
    m->n_ground = (1u << 30) - 10u;
    m->n_points = 4000;
    m->hist[0][0] = m->hist[1][0] = m->hist[2][0] = m->hist[3][0] = 4000;
    tl_model_add(st, id, (const uint32_t(*)[8])hist, 0, 1000, 0);
    ck_assert_uint_lt(m->n_ground, 1u << 30);
    ck_assert_uint_eq(m->n_points, 2000u + 1000u);
    ck_assert_uint_eq(m->obstacle_ratio, 0);
    free(st);
}
END_TEST

/* The search gives what a scan of the definition gives (nearest, ties to
 * the lowest id, the exact distance), for random tables and queries, with
 * the default weights and with each group switched off or reweighted. */
static void tm_random_vec(uint32_t *seed, uint16_t v[TL_VEC_LEN], uint32_t levels)
{
    uint32_t hist[4][8], f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            *seed = *seed * 1103515245u + 12345u;
            hist[f][b] = (*seed >> 16) % levels;
        }
    }
    *seed = *seed * 1103515245u + 12345u;
    tl_vec_from_counts((const uint32_t(*)[8])hist, (*seed >> 12) % 4096u, v);
}

START_TEST(test_search_equals_scan)
{
    static const uint16_t weights[][4] = {{256, 256, 256, 256}, {0, 256, 256, 256},
                                          {256, 0, 0, 256}, {17, 256, 3, 0}, {256, 128, 64, 32}};
    tl_config_t cfg;
    uint32_t seed = 4242u, w, t, n_models[3] = {1, 7, TL_MAX_MODELS}, k;
    for (w = 0; w < sizeof(weights) / sizeof(weights[0]); w++) {
        for (t = 0; t < 3u; t++) {
            tl_state_t *st;
            uint32_t i;
            tl_config_default(&cfg);
            cfg.w_color = weights[w][0];
            cfg.w_texture = weights[w][1];
            cfg.w_intensity = weights[w][2];
            cfg.w_contrast = weights[w][3];
            st = tl_check_state(&cfg);
            for (i = 0; i < n_models[t] && i < TL_MAX_MODELS; i++) {
                int ev;
                uint16_t id = tl_model_alloc(st, &ev);
                /* few levels, and copies of earlier models: equal
                 * vectors, so ties are tested */
                if (i % 4u == 3u) {
                    memcpy(st->models[id].vec, st->models[i / 2u].vec, sizeof(st->models[id].vec));
                } else {
                    tm_random_vec(&seed, st->models[id].vec, i % 3u == 0u ? 2u : 40u);
                }
                tl_search_put(st, id);
            }
            for (k = 0; k < 300u; k++) {
                uint16_t q[TL_VEC_LEN], got, want = TL_NO_MODEL;
                uint32_t d, want_d = 0xFFFFFFFFu;
                if (k % 5u == 0u) {
                    memcpy(q, st->models[k % st->n_models].vec, sizeof(q)); /* distance 0 */
                } else {
                    tm_random_vec(&seed, q, k % 2u == 0u ? 2u : 40u);
                }
                for (i = 0; i < st->n_models; i++) {
                    uint32_t di = tl_vec_distance(&st->cfg, q, st->models[i].vec);
                    if (want == TL_NO_MODEL || di < want_d) {
                        want = (uint16_t)i;
                        want_d = di;
                    }
                }
                {
                    /* any hint (none, the answer, others, one past the
                     * used models, one out of range) gives the same */
                    const uint16_t hints[7] = {TL_NO_MODEL, want, 0, (uint16_t)(st->n_models - 1u),
                                               (uint16_t)(k % st->n_models), (uint16_t)st->n_models,
                                               (uint16_t)TL_MAX_MODELS};
                    uint32_t h;
                    for (h = 0; h < 7u; h++) {
                        got = tl_model_nearest(st, q, hints[h], &d);
                        ck_assert_uint_eq(got, want);
                        ck_assert_uint_eq(d, want_d);
                    }
                }
            }
            free(st);
        }
    }
}
END_TEST

TL_SUITE("model", test_vec_normalised, test_distance, test_ratio, test_nearest_ties_lowest_id,
         test_full_table_evicts_lru, test_model_counts_saturate, test_search_equals_scan)
