/*
 * Learning from labelled range points.
 *
 * Every labelled point whose pixel is in the image and whose (x, y) is in
 * the map adds its pixel's four bins, its contrast and its label to the
 * cell it falls in, whatever its height. After the frame's points, each
 * cell they touched is tested: once it holds at least min_points points and
 * at least purity_permille per mille of one label, its content merges into
 * the nearest model (distance <= merge_distance) or becomes a new model,
 * the cell remembers that model, and its accumulator starts again, so no
 * point is ever counted into a model twice.
 */
#include "tl_internal.h"

/* Halve a cell's counts when one more point would overflow them; this
 * keeps the proportions and weights recent points a little more. */
static void tl_cell_make_room(tl_cell_t *c)
{
    uint32_t f, b;
    if ((uint32_t)c->n_ground + c->n_obstacle < 0xFFFFu && c->contrast_sum < 0xFFFFFF00u) {
        return;
    }
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            c->hist[f][b] = (uint16_t)(c->hist[f][b] >> 1);
        }
    }
    c->contrast_sum >>= 1;
    c->n_ground = (uint16_t)(c->n_ground >> 1);
    c->n_obstacle = (uint16_t)(c->n_obstacle >> 1);
}

void tl_learn_points(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    const tl_image_t *img = &f->image;
    const uint32_t stamp = st->frame + 1u;
    uint32_t i;
    st->n_touched = 0;
    for (i = 0; i < f->n_points; i++) {
        const tl_point_t *p = &f->points[i];
        tl_pixel_features_t pf;
        tl_cell_t *c;
        int32_t idx;
        uint32_t k;
        if (p->label != TL_LABEL_GROUND && p->label != TL_LABEL_OBSTACLE) {
            out->points_unlabelled++;
            continue;
        }
        if (p->u >= img->width || p->v >= img->height) {
            out->points_off_image++;
            continue;
        }
        idx = tl_map_index_mm(st, p->x_mm, p->y_mm);
        if (idx < 0) {
            out->points_off_map++;
            continue;
        }
        c = &st->cells[idx];
        if (c->touched != stamp) {
            c->touched = stamp;
            st->touched_list[st->n_touched++] = (uint32_t)idx;
        }
        tl_cell_make_room(c);
        tl_pixel_features_plane(st, img, p->u, p->v, &pf);
        for (k = 0; k < 4u; k++) {
            c->hist[k][pf.bin[k]]++;
        }
        c->contrast_sum += pf.contrast;
        if (p->label == TL_LABEL_GROUND) {
            c->n_ground++;
        } else {
            c->n_obstacle++;
        }
        out->points_used++;
    }
}

static void tl_cell_counts(const tl_cell_t *c, uint32_t hist[4][8])
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            hist[f][b] = c->hist[f][b];
        }
    }
}

static int tl_cell_qualifies(const tl_config_t *cfg, const tl_cell_t *c)
{
    uint32_t n = (uint32_t)c->n_ground + c->n_obstacle;
    uint32_t major = c->n_ground > c->n_obstacle ? c->n_ground : c->n_obstacle;
    return n >= cfg->min_points && major * 1000u >= (uint32_t)cfg->purity_permille * n;
}

void tl_learn_models(tl_state_t *st, tl_output_t *out)
{
    const uint32_t stamp = st->frame + 1u;
    uint32_t i;
    for (i = 0; i < st->n_touched; i++) {
        tl_cell_t *c = &st->cells[st->touched_list[i]];
        uint32_t hist[4][8];
        uint16_t vec[TL_VEC_LEN];
        uint32_t dist;
        uint16_t id;
        tl_model_t *m;
        if (!tl_cell_qualifies(&st->cfg, c)) {
            continue;
        }
        tl_cell_counts(c, hist);
        tl_vec_from_counts((const uint32_t(*)[8])hist, c->contrast_sum, vec);
        id = tl_model_nearest(st, vec, &dist);
        if (id != TL_NO_MODEL && dist <= st->cfg.merge_distance) {
            out->models_merged++;
        } else {
            int evicted;
            id = tl_model_alloc(st, &evicted);
            if (evicted) {
                out->models_evicted++;
            }
            out->models_created++;
        }
        m = &st->models[id];
        tl_model_add(m, (const uint32_t(*)[8])hist, c->contrast_sum, c->n_ground, c->n_obstacle);
        m->last_used = stamp;
        memset(c->hist, 0, sizeof(c->hist));
        c->contrast_sum = 0;
        c->n_ground = 0;
        c->n_obstacle = 0;
        c->model = id;
        c->model_gen = m->gen;
    }
}

uint16_t tl_cell_model(const tl_state_t *st, const tl_cell_t *c)
{
    /* Enough fresh content to judge by appearance: a quarter of what a new
     * model needs. */
    uint32_t n = (uint32_t)c->n_ground + c->n_obstacle;
    uint32_t need = st->cfg.min_points / 4u;
    if (need == 0u) {
        need = 1u;
    }
    if (n >= need) {
        uint32_t hist[4][8], dist;
        uint16_t vec[TL_VEC_LEN], id;
        tl_cell_counts(c, hist);
        tl_vec_from_counts((const uint32_t(*)[8])hist, c->contrast_sum, vec);
        id = tl_model_nearest(st, vec, &dist);
        if (id != TL_NO_MODEL && dist <= st->cfg.match_distance) {
            return id;
        }
    }
    if (tl_model_valid(st, c->model, c->model_gen)) {
        return c->model;
    }
    if (tl_model_valid(st, c->seen_model, c->seen_gen)) {
        return c->seen_model;
    }
    return TL_NO_MODEL;
}
