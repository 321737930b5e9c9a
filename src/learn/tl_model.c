/*
 * Appearance models: normalised feature vectors, the weighted distance
 * between them, and the model table.
 *
 * Distance (Q20, 1.0 = 1048576): with p the Q10 normalised bins,
 *   D = ( w_color     * (SSD(R/G) + SSD(G/B))
 *       + w_intensity * SSD(intensity)
 *       + w_texture   * SSD(LBP)
 *       + w_contrast  * (contrast_a - contrast_b)^2 ) / 256
 * where SSD is the sum over the 8 bins of the squared differences. Two
 * distributions are at most 2.0 apart per histogram.
 *
 * Full table: a new model takes a free slot, else the slot of the least
 * recently used model (created, merged into, matched or updated longest
 * ago; ties go to the lowest id). The slot's generation counter changes so
 * that cells still pointing at the old model see it is gone.
 */
#include "tl_internal.h"

void tl_vec_from_counts(const uint32_t hist[4][8], uint32_t contrast_sum, uint16_t vec[TL_VEC_LEN])
{
    uint32_t f, b;
    uint64_t n = 0;
    for (f = 0; f < 4u; f++) {
        uint64_t s = 0;
        for (b = 0; b < 8u; b++) {
            s += hist[f][b];
        }
        if (f == 0u) {
            n = s;
        }
        for (b = 0; b < 8u; b++) {
            vec[f * 8u + b] = (uint16_t)(s == 0u ? 0u
                : ((uint64_t)hist[f][b] * TL_Q10_ONE + s / 2u) / s);
        }
    }
    vec[TL_VEC_CONTRAST] = (uint16_t)(n == 0u ? 0u
        : ((uint64_t)contrast_sum * TL_Q10_ONE + (255u * n) / 2u) / (255u * n));
}

/* Sum of squared differences of n elements (at most 1024 each). */
static uint32_t tl_ssd(const uint16_t *a, const uint16_t *b, uint32_t n)
{
    int32_t s = 0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        int32_t d = (int32_t)a[i] - (int32_t)b[i];
        s += d * d;
    }
    return (uint32_t)s;
}

/* The definition; the search (tl_search.c) sums the same terms group by
 * group. Sums stay below 2^32 before the shift for vectors of normalised
 * bins: each histogram's SSD is at most 2 * 1028^2. */
uint32_t tl_vec_distance(const tl_config_t *cfg, const uint16_t *a, const uint16_t *b)
{
    int32_t dc = (int32_t)a[TL_VEC_CONTRAST] - (int32_t)b[TL_VEC_CONTRAST];
    uint64_t acc = (uint64_t)cfg->w_color * tl_ssd(a, b, 16) +
                   (uint64_t)cfg->w_texture * tl_ssd(a + 24, b + 24, 8) +
                   (uint64_t)cfg->w_intensity * tl_ssd(a + 16, b + 16, 8) +
                   (uint64_t)cfg->w_contrast * (uint32_t)(dc * dc);
    acc >>= 8;
    return acc > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)acc;
}

uint32_t tl_ratio_q16(uint32_t n_ground, uint32_t n_obstacle)
{
    uint64_t total = (uint64_t)n_ground + n_obstacle;
    if (total == 0u) {
        return 0;
    }
    return (uint32_t)(((uint64_t)n_obstacle * TL_Q16_ONE + total / 2u) / total);
}

void tl_model_refresh(tl_state_t *st, uint16_t id)
{
    tl_model_t *m = &st->models[id];
    tl_vec_from_counts((const uint32_t(*)[8])m->hist, m->contrast_sum, m->vec);
    m->obstacle_ratio = tl_ratio_q16(m->n_ground, m->n_obstacle);
    tl_search_put(st, id);
}

static void tl_model_halve(tl_model_t *m)
{
    uint32_t f, b, n = 0;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            m->hist[f][b] >>= 1;
        }
    }
    for (b = 0; b < 8u; b++) {
        n += m->hist[0][b];
    }
    m->n_points = n;
    m->contrast_sum >>= 1;
    m->n_ground >>= 1;
    m->n_obstacle >>= 1;
}

void tl_model_add(tl_state_t *st, uint16_t id, const uint32_t hist[4][8], uint32_t contrast_sum,
                  uint32_t n_ground, uint32_t n_obstacle)
{
    tl_model_t *m = &st->models[id];
    uint32_t f, b, n = 0;
    for (b = 0; b < 8u; b++) {
        n += hist[0][b];
    }
    while (m->n_points + n >= TL_MODEL_COUNT_LIMIT ||
           m->n_ground + n_ground >= TL_MODEL_COUNT_LIMIT ||
           m->n_obstacle + n_obstacle >= TL_MODEL_COUNT_LIMIT ||
           m->contrast_sum >= 0xFFFFFFFFu - contrast_sum) {
        if (m->n_points == 0u && m->n_ground == 0u && m->n_obstacle == 0u && m->contrast_sum == 0u) {
            break;
        }
        tl_model_halve(m);
    }
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            m->hist[f][b] += hist[f][b];
        }
    }
    m->n_points += n;
    m->contrast_sum += contrast_sum;
    m->n_ground += n_ground;
    m->n_obstacle += n_obstacle;
    tl_model_refresh(st, id);
}

uint16_t tl_model_alloc(tl_state_t *st, int *evicted)
{
    uint32_t i = TL_MAX_MODELS;
    uint16_t gen;
    *evicted = 0;
    if (st->n_models < TL_MAX_MODELS) {
        /* the first free slot (n_models itself: used slots are a prefix) */
        for (i = 0; i < TL_MAX_MODELS && st->models[i].used; i++) {
        }
    }
    if (i == TL_MAX_MODELS) {
        /* every slot is used (n_models counts them; tl_models_load checks
         * the count): the least recently used, found without testing
         * `used` (the scan runs for every new model of a full table) */
        uint32_t oldest = st->models[0].last_used, j;
        i = 0;
        for (j = 1; j < TL_MAX_MODELS; j++) {
            if (st->models[j].last_used < oldest) {
                oldest = st->models[j].last_used;
                i = j;
            }
        }
        *evicted = 1;
        st->n_models--;
    }
    gen = (uint16_t)(st->models[i].gen + 1u);
    memset(&st->models[i], 0, sizeof(st->models[i]));
    st->models[i].gen = gen;
    st->models[i].used = 1;
    st->n_models++;
    tl_search_put(st, (uint16_t)i);
    return (uint16_t)i;
}

int tl_model_valid(const tl_state_t *st, uint16_t id, uint16_t gen)
{
    return id < TL_MAX_MODELS && st->models[id].used && st->models[id].gen == gen;
}
