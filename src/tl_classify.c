/*
 * Classification from the colour image alone. Windows of cfg.window pixels
 * tile the image from the bottom row up to cfg.horizon_margin_px above the
 * horizon (tl_ground_init lays out the grid). Each window's feature vector
 * is matched to the nearest model; within match_distance it takes the
 * model's obstacle ratio and is OBSTACLE when that ratio is at least
 * obstacle_ratio_q16, else GROUND. Farther than that it stays UNKNOWN.
 */
#include "tl_internal.h"

void tl_classify(tl_state_t *st, const tl_image_t *img, tl_output_t *out)
{
    const uint32_t w = st->cfg.window;
    const uint32_t stamp = st->frame + 1u;
    uint32_t r, c;
    out->window = (uint16_t)w;
    out->win_cols = st->win_cols;
    out->win_rows = st->win_rows;
    out->win_top = st->win_top;
    for (r = 0; r < st->win_rows; r++) {
        for (c = 0; c < st->win_cols; c++) {
            tl_window_t *win = &out->windows[r * st->win_cols + c];
            uint32_t hist[4][8], csum, dist;
            uint16_t vec[TL_VEC_LEN], id;
            tl_window_features(st, img, c * w, st->win_top + r * w, w, w, hist, &csum);
            tl_vec_from_counts((const uint32_t(*)[8])hist, csum, vec);
            id = tl_model_nearest(st, vec, &dist);
            win->flags = 0;
            win->model = id;
            win->distance = dist;
            if (id != TL_NO_MODEL && dist <= st->cfg.match_distance) {
                tl_model_t *m = &st->models[id];
                m->last_used = stamp;
                win->obstacle_ratio = m->obstacle_ratio;
                win->cls = m->obstacle_ratio >= st->cfg.obstacle_ratio_q16 ? TL_CLASS_OBSTACLE
                                                                            : TL_CLASS_GROUND;
            } else {
                win->obstacle_ratio = 0;
                win->cls = TL_CLASS_UNKNOWN;
            }
        }
    }
}
