/* Model sets: round trip, digests of restored states, and refusal of
 * corrupt, truncated, wrong-version and wrong-capacity sets. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"
#include "tl_scenario.h"

static tl_output_t out;
static tl_scn_buffers_t buf;
static uint8_t set_a[64 * 1024], set_b[64 * 1024];

/* A state that has learned: the determinism scenario's 24 frames. */
static tl_state_t *learned(void)
{
    tl_state_t *st = malloc(sizeof(*st));
    uint64_t s, o;
    ck_assert_ptr_nonnull(st);
    ck_assert_int_eq(tl_scn_run(st, &out, &buf, TL_SCN_FRAMES, &s, &o), TL_OK);
    ck_assert_uint_gt(tl_model_count(st), 1);
    return st;
}

static tl_state_t *fresh(void)
{
    tl_config_t cfg;
    tl_scn_config(&cfg);
    return tl_check_state(&cfg);
}

static void assert_models_equal(const tl_state_t *a, const tl_state_t *b)
{
    uint32_t i;
    ck_assert_uint_eq(a->n_models, b->n_models);
    for (i = 0; i < TL_MAX_MODELS; i++) {
        const tl_model_t *x = &a->models[i], *y = &b->models[i];
        ck_assert_uint_eq(x->used, y->used);
        ck_assert_uint_eq(x->gen, y->gen);
        if (!x->used) {
            continue;
        }
        ck_assert(memcmp(x->hist, y->hist, sizeof(x->hist)) == 0);
        ck_assert(memcmp(x->vec, y->vec, sizeof(x->vec)) == 0);
        /* the search row the nearest-model search reads */
        ck_assert(memcmp(a->search_vec[i], b->search_vec[i], sizeof(a->search_vec[i])) == 0);
        ck_assert_uint_eq(x->contrast_sum, y->contrast_sum);
        ck_assert_uint_eq(x->n_points, y->n_points);
        ck_assert_uint_eq(x->n_ground, y->n_ground);
        ck_assert_uint_eq(x->n_obstacle, y->n_obstacle);
        ck_assert_uint_eq(x->obstacle_ratio, y->obstacle_ratio);
        ck_assert_uint_eq(x->last_used, y->last_used);
    }
}

/* Save, restore into a fresh state, save again: the same bytes, the same
 * models field by field (the derived vectors and ratios included). */
START_TEST(test_round_trip)
{
    tl_state_t *a = learned(), *b = fresh();
    size_t la = 0, lb = 0;
    tl_models_info_t info;
    ck_assert_uint_eq(tl_models_size(a), 44u + TL_MAX_MODELS * 3u + a->n_models * 148u);
    ck_assert_int_eq(tl_models_save(a, set_a, sizeof(set_a), &la), TL_OK);
    ck_assert_uint_eq(la, tl_models_size(a));
    ck_assert_int_eq(tl_models_load(b, set_a, la, &info), TL_OK);
    ck_assert_uint_eq(info.n_models, a->n_models);
    ck_assert_uint_eq(info.version, TL_MODELS_FORMAT_VERSION);
    assert_models_equal(a, b);
    ck_assert_int_eq(tl_models_save(b, set_b, sizeof(set_b), &lb), TL_OK);
    ck_assert_uint_eq(la, lb);
    ck_assert(memcmp(set_a, set_b, la) == 0);
    free(a);
    free(b);
}
END_TEST

/* The digest of a restored state equals that of the state it was saved
 * from, in everything a set holds: a state with the learned models and a
 * fresh map and clock. And a restored state learns on exactly like one
 * that got its models by other means. */
START_TEST(test_restored_digest)
{
    tl_state_t *a = learned(), *b = fresh(), *c = fresh(), *empty = fresh();
    size_t la = 0;
    uint32_t k;
    ck_assert_int_eq(tl_models_save(a, set_a, sizeof(set_a), &la), TL_OK);
    ck_assert_int_eq(tl_models_load(b, set_a, la, NULL), TL_OK);
    /* c: the same models put in place directly (with the search table
     * derived from them) */
    memcpy(c->models, a->models, sizeof(c->models));
    memcpy(c->search_vec, a->search_vec, sizeof(c->search_vec));
    c->n_models = a->n_models;
    ck_assert(tl_state_digest(b) == tl_state_digest(c));
    ck_assert(tl_state_digest(b) != tl_state_digest(empty));
    free(empty);
    for (k = 0; k < 6; k++) {
        tl_frame_t f;
        uint64_t ob;
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(b, &f, &out), TL_OK);
        ob = tl_output_digest(&out);
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(c, &f, &out), TL_OK);
        ck_assert(ob == tl_output_digest(&out));
        ck_assert(tl_state_digest(b) == tl_state_digest(c));
    }
    free(a);
    free(b);
    free(c);
}
END_TEST

/* An empty table is a valid set too; a buffer too small says how big. */
START_TEST(test_empty_and_buffer)
{
    tl_state_t *a = fresh(), *b = fresh();
    size_t len = 0;
    ck_assert_int_eq(tl_models_save(a, set_a, 10, &len), TL_ERR_BUFFER);
    ck_assert_uint_eq(len, 44u + TL_MAX_MODELS * 3u);
    ck_assert_int_eq(tl_models_save(a, set_a, sizeof(set_a), &len), TL_OK);
    ck_assert_int_eq(tl_models_load(b, set_a, len, NULL), TL_OK);
    ck_assert_uint_eq(tl_model_count(b), 0);
    ck_assert(tl_state_digest(a) == tl_state_digest(b));
    ck_assert_int_eq(tl_models_save(NULL, set_a, sizeof(set_a), &len), TL_ERR_NULL);
    ck_assert_int_eq(tl_models_load(b, NULL, 0, NULL), TL_ERR_NULL);
    free(a);
    free(b);
}
END_TEST

/* Recompute the trailing CRC after an edit, so a test reaches the check
 * behind it. */
static void reseal(uint8_t *p, size_t len)
{
    uint32_t crc = 0xFFFFFFFFu, k;
    size_t i;
    for (i = 0; i + 4u < len; i++) {
        crc ^= p[i];
        for (k = 0; k < 8u; k++) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    crc = ~crc;
    p[len - 4] = (uint8_t)crc;
    p[len - 3] = (uint8_t)(crc >> 8);
    p[len - 2] = (uint8_t)(crc >> 16);
    p[len - 1] = (uint8_t)(crc >> 24);
}

/* A refused set leaves the state as it was. */
static void assert_refused(tl_state_t *b, const uint8_t *p, size_t len, int code,
                           tl_models_info_t *info)
{
    uint64_t before = tl_state_digest(b);
    ck_assert_int_eq(tl_models_check(b, p, len, info), code);
    ck_assert_int_eq(tl_models_load(b, p, len, info), code);
    ck_assert(tl_state_digest(b) == before);
}

START_TEST(test_refusals)
{
    tl_state_t *a = learned(), *b = fresh();
    tl_models_info_t info;
    size_t len = 0, i;
    ck_assert_int_eq(tl_models_save(a, set_a, sizeof(set_a), &len), TL_OK);

    /* every cut is truncated, never accepted or read past its end */
    for (i = 0; i < len; i += (i < 64u ? 1u : 97u)) {
        memcpy(set_b, set_a, i);
        assert_refused(b, set_b, i, TL_ERR_MODELS_TRUNCATED, &info);
    }
    /* a flipped bit anywhere: the CRC */
    for (i = 16; i < len; i += 131u) {
        memcpy(set_b, set_a, len);
        set_b[i] ^= 0x10u;
        assert_refused(b, set_b, len, TL_ERR_MODELS_CORRUPT, &info);
        ck_assert_uint_ne(info.crc_stored, info.crc_computed);
    }
    /* not a set; trailing bytes */
    memcpy(set_b, set_a, len);
    set_b[0] = 'X';
    assert_refused(b, set_b, len, TL_ERR_MODELS_FORMAT, &info);
    memcpy(set_b, set_a, len);
    set_b[len] = 0;
    assert_refused(b, set_b, len + 1u, TL_ERR_MODELS_CORRUPT, &info);
    /* another version, even resealed */
    memcpy(set_b, set_a, len);
    set_b[8] = 2;
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_VERSION, &info);
    ck_assert_uint_eq(info.version, 2);
    /* another capacity */
    memcpy(set_b, set_a, len);
    set_b[16] = (uint8_t)(set_b[16] + 1u);
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_COMPAT, &info);
    ck_assert_uint_eq(info.slots, TL_MAX_MODELS + 1u);
    /* another feature fingerprint */
    memcpy(set_b, set_a, len);
    set_b[24] ^= 1u;
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_COMPAT, &info);
    ck_assert_uint_ne(info.fingerprint, info.fingerprint_here);
    /* a model count that is not the slots in use */
    memcpy(set_b, set_a, len);
    set_b[28] = (uint8_t)(set_b[28] + 1u);
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_CORRUPT, &info);
    /* slot 0 (in use) with a count beyond the limit */
    ck_assert_uint_eq(set_a[40], 1u);
    memcpy(set_b, set_a, len);
    set_b[40 + 3 + 4 + 3] = 0x40; /* n_points = 2^30 and more */
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_CORRUPT, &info);
    ck_assert_uint_eq(info.bad_slot, 0);
    /* bad flags */
    memcpy(set_b, set_a, len);
    set_b[40] = 3;
    reseal(set_b, len);
    assert_refused(b, set_b, len, TL_ERR_MODELS_CORRUPT, &info);
    /* a state that has stepped cannot take a set */
    ck_assert_int_eq(tl_models_load(a, set_a, len, NULL), TL_ERR_STATE);
    free(a);
    free(b);
}
END_TEST

/* The little-endian unsigned integer of n bytes at p. */
static uint32_t le(const uint8_t *p, unsigned n)
{
    uint32_t v = 0;
    while (n-- > 0u) {
        v = v << 8 | p[n];
    }
    return v;
}

/* The bytes are fixed by the format, not by this machine: the header of
 * the scenario's set, field by field. */
START_TEST(test_header_bytes)
{
    tl_state_t *a = learned();
    size_t len = 0;
    ck_assert_int_eq(tl_models_save(a, set_a, sizeof(set_a), &len), TL_OK);
    ck_assert(memcmp(set_a, "TLMODELS\x01\0\0\0\x28\0\0\0", 16) == 0);
    ck_assert_uint_eq(le(set_a + 16, 2), TL_MAX_MODELS);
    ck_assert_uint_eq(set_a[20], 4);
    ck_assert_uint_eq(set_a[22], 8);
    ck_assert_uint_eq(le(set_a + 28, 2), a->n_models);
    ck_assert_uint_eq(le(set_a + 32, 4), len);
    ck_assert_uint_eq(tl_models_fingerprint(a), le(set_a + 24, 4));
    free(a);
}
END_TEST

TL_SUITE("model_io", test_round_trip, test_restored_digest, test_empty_and_buffer, test_refusals,
         test_header_bytes)
