/* tl_init and tl_step: the order of the stages of one frame. */
#include "tl_internal.h"

TL_STATIC_ASSERT(sizeof(tl_state_t) <= TL_STATE_BUDGET_BYTES, state_within_budget);
TL_STATIC_ASSERT(sizeof(int32_t) == 4 && sizeof(uint64_t) == 8, integer_widths);
/* Cell counters are uint16: a cell must be able to qualify. */
TL_STATIC_ASSERT(TL_MAP_SIZE * TL_CELL_MM / 2 < 30000000L, map_fits_int32);
/* Re-centres of up to twice the pose range, in extents: the vehicle's cell
 * stays within int32 (|vcell| <= limit / cell, plus limit * 2 / cell). */
#define TL_RECENTRE_LIMIT ((int32_t)(2 * (int64_t)TL_POSE_LIMIT_MM / TL_MAP_EXTENT_MM))
TL_STATIC_ASSERT(3 * (TL_POSE_LIMIT_MM / TL_CELL_MM) < 2147483647L, recentre_fits_int32);

int tl_init(tl_state_t *st, const tl_config_t *cfg)
{
    int err;
    if (st == NULL || cfg == NULL) {
        return TL_ERR_NULL;
    }
    err = tl_config_check(cfg, NULL);
    if (err != TL_OK) {
        return err;
    }
    /* Only the parts that matter are reset: the scratch buffers are written
     * before they are read, and clearing megabytes of them would only cost.
     * Those filled up to a count that grows over a run (the search rows, the
     * touched cells) are zeroed here all the same, so that their pages are
     * mapped now and not by a later step (a step stays bounded, and the
     * process's memory does not grow after the start). */
    st->magic = 0;
    st->cfg = *cfg;
    st->frame = 0;
    st->last_t_ns = 0;
    st->vcell_x = 0;
    st->vcell_y = 0;
    st->map_valid = 0;
    memset(st->reserved, 0, sizeof(st->reserved));
    tl_map_clear_all(st);
    memset(st->models, 0, sizeof(st->models));
    memset(st->search_vec, 0, sizeof(st->search_vec));
    st->n_models = 0;
    memset(st->touched_list, 0, sizeof(st->touched_list));
    st->n_touched = 0;
    st->hook = NULL;
    st->hook_ctx = NULL;
    tl_features_init(st);
    tl_ground_init(st);
    tl_window_rows_init(st);
    st->magic = TL_STATE_MAGIC;
    return TL_OK;
}

void tl_set_stage_hook(tl_state_t *st, tl_stage_hook_t hook, void *ctx)
{
    if (st != NULL) {
        st->hook = hook;
        st->hook_ctx = ctx;
    }
}

static int tl_frame_check(const tl_state_t *st, const tl_frame_t *f)
{
    uint32_t i;
    const tl_image_t *img = &f->image;
    if (img->data == NULL || (f->n_points > 0u && f->points == NULL) ||
        (f->n_bumps > 0u && f->bumps == NULL)) {
        return TL_ERR_NULL;
    }
    if (img->width > TL_MAX_IMAGE_W || img->height > TL_MAX_IMAGE_H) {
        return TL_ERR_IMAGE_CAPACITY;
    }
    if (img->width != st->cfg.image_width || img->height != st->cfg.image_height) {
        return TL_ERR_IMAGE_SIZE;
    }
    if (img->stride < (uint32_t)img->width * 3u) {
        return TL_ERR_STRIDE;
    }
    if (f->pose.x_mm > TL_POSE_LIMIT_MM || f->pose.x_mm < -TL_POSE_LIMIT_MM ||
        f->pose.y_mm > TL_POSE_LIMIT_MM || f->pose.y_mm < -TL_POSE_LIMIT_MM) {
        return TL_ERR_INPUT;
    }
    for (i = 0; i < f->n_bumps; i++) {
        if (f->bumps[i].kind > TL_BUMP_IR || f->bumps[i].side > TL_SIDE_RIGHT) {
            return TL_ERR_INPUT;
        }
    }
    /* A re-centre moves the map by at most the pose range each way. */
    if (f->recentre_x > TL_RECENTRE_LIMIT || f->recentre_x < -TL_RECENTRE_LIMIT ||
        f->recentre_y > TL_RECENTRE_LIMIT || f->recentre_y < -TL_RECENTRE_LIMIT) {
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

int tl_step(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    int err;
    if (st == NULL || f == NULL || out == NULL) {
        return TL_ERR_NULL;
    }
    if (st->magic != TL_STATE_MAGIC) {
        return TL_ERR_STATE;
    }
    err = tl_frame_check(st, f);
    if (err != TL_OK) {
        return err;
    }
    /* Counters and the header; the window array and cost grid are written
     * in full below, so they need no clearing. */
    out->frame = st->frame;
    out->t_ns = f->t_ns;
    out->points_used = 0;
    out->points_unlabelled = 0;
    out->points_off_image = 0;
    out->points_off_map = 0;
    out->models_created = 0;
    out->models_merged = 0;
    out->models_evicted = 0;
    out->cells_traversed = 0;
    out->bumps_applied = 0;
    memset(out->reserved, 0, sizeof(out->reserved));

    tl_stage_mark(st, TL_STAGE_SCROLL);
    if ((f->recentre_x != 0 || f->recentre_y != 0) && st->map_valid) {
        (void)tl_map_recentre(st, f->recentre_x, f->recentre_y); /* fits: TL_RECENTRE_LIMIT */
    }
    out->map_cleared = (uint8_t)tl_map_scroll(st, &f->pose);
    tl_stage_mark(st, TL_STAGE_LEARN);
    tl_learn_points(st, f, out);
    tl_learn_models(st, out);
    tl_stage_mark(st, TL_STAGE_EXPERIENCE);
    tl_experience(st, f, out);
    tl_classify(st, &f->image, out); /* marks FEATURES and MATCH */
    tl_stage_mark(st, TL_STAGE_SMOOTH);
    if (st->cfg.remove_singletons) {
        tl_smooth_singletons(out);
    }
    tl_stage_mark(st, TL_STAGE_PROJECT);
    tl_ground_project(st, &f->pose, out);
    tl_stage_mark(st, TL_STAGE_OUTPUT);
    tl_costmap_write(st, out);
    out->n_models = st->n_models;
    st->last_t_ns = f->t_ns;
    st->frame++;
    tl_stage_mark(st, TL_STAGE_DONE);
    return TL_OK;
}

uint16_t tl_model_count(const tl_state_t *st)
{
    return st == NULL ? 0 : st->n_models;
}

const tl_model_t *tl_model_get(const tl_state_t *st, uint16_t id)
{
    if (st == NULL || id >= TL_MAX_MODELS || !st->models[id].used) {
        return NULL;
    }
    return &st->models[id];
}

int tl_cell_at(const tl_state_t *st, int32_t x_mm, int32_t y_mm, tl_cell_t *out)
{
    int32_t idx;
    if (st == NULL || out == NULL) {
        return 0;
    }
    idx = tl_map_index_mm(st, x_mm, y_mm);
    if (idx < 0) {
        return 0;
    }
    tl_cell_view(st, (uint32_t)idx, out);
    return 1;
}
