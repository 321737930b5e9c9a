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
static void tl_cell_make_room(tl_cell_acc_t *c)
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            c->hist[f][b] = (uint16_t)(c->hist[f][b] >> 1);
        }
    }
    c->contrast_sum >>= 1;
    c->n_ground = (uint16_t)(c->n_ground >> 1);
    c->n_obstacle = (uint16_t)(c->n_obstacle >> 1);
}

/* The per-point loop does only what each point needs: the map position
 * comes from a locator computed once (no divisions but by the constant
 * cell size), the pixel's features from its 3 x 3 neighbourhood, and the
 * counters are kept in locals until the end. */
void tl_learn_points(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    const tl_image_t *img = &f->image;
    const uint32_t stamp = st->frame + 1u, width = img->width, height = img->height;
    const tl_point_t *pts = f->points;
    tl_map_locator_t loc;
    uint32_t i, n_touched = 0, used = 0, unlabelled = 0, off_image = 0, off_map = 0;
    tl_map_locator(st, &loc);
    for (i = 0; i < f->n_points; i++) {
        const tl_point_t *p = &pts[i];
        tl_pixel_features_t pf;
        tl_cell_acc_t *c;
        int32_t idx;
        if (p->label != TL_LABEL_GROUND && p->label != TL_LABEL_OBSTACLE) {
            unlabelled++;
            continue;
        }
        if (p->u >= width || p->v >= height) {
            off_image++;
            continue;
        }
        idx = tl_map_locate(&loc, p->x_mm, p->y_mm);
        if (idx < 0) {
            off_map++;
            continue;
        }
        c = &st->cell_acc[idx];
        if (c->touched != stamp) {
            c->touched = stamp;
            st->touched_list[n_touched++] = (tl_cell_index_t)idx;
        }
        if ((uint32_t)c->n_ground + c->n_obstacle >= 0xFFFFu || c->contrast_sum >= 0xFFFFFF00u) {
            tl_cell_make_room(c);
        }
        tl_pixel_features(st, img, p->u, p->v, &pf);
        c->hist[TL_HIST_RG][pf.bin[TL_HIST_RG]]++;
        c->hist[TL_HIST_GB][pf.bin[TL_HIST_GB]]++;
        c->hist[TL_HIST_INT][pf.bin[TL_HIST_INT]]++;
        c->hist[TL_HIST_LBP][pf.bin[TL_HIST_LBP]]++;
        c->contrast_sum += pf.contrast;
        if (p->label == TL_LABEL_GROUND) {
            c->n_ground++;
        } else {
            c->n_obstacle++;
        }
        used++;
    }
    st->n_touched = n_touched;
    out->points_used += used;
    out->points_unlabelled += unlabelled;
    out->points_off_image += off_image;
    out->points_off_map += off_map;
}

static void tl_cell_counts(const tl_cell_acc_t *c, uint32_t hist[4][8])
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            hist[f][b] = c->hist[f][b];
        }
    }
}

static int tl_cell_qualifies(const tl_config_t *cfg, const tl_cell_acc_t *c)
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
        tl_cell_acc_t *c = &st->cell_acc[st->touched_list[i]];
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
        tl_model_add(st, id, (const uint32_t(*)[8])hist, c->contrast_sum, c->n_ground,
                     c->n_obstacle);
        m = &st->models[id];
        m->last_used = stamp;
        memset(c->hist, 0, sizeof(c->hist));
        c->contrast_sum = 0;
        c->n_ground = 0;
        c->n_obstacle = 0;
        c->model = id;
        c->model_gen = m->gen;
    }
}

uint16_t tl_cell_model(const tl_state_t *st, uint32_t idx)
{
    const tl_cell_acc_t *c = &st->cell_acc[idx];
    const tl_cell_map_t *m = &st->cell_map[idx];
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
    if (tl_model_valid(st, m->seen_model, m->seen_gen)) {
        return m->seen_model;
    }
    return TL_NO_MODEL;
}
