/*
 * Optional singleton removal. A window of a known class whose every
 * neighbour (8-neighbourhood; at least 3 must exist) has the other known
 * class is a singleton: it takes its surroundings' class and the mean
 * obstacle ratio of its neighbours that are not singletons themselves (its
 * own ratio when all are). Decisions use the classes as classified, so the
 * result does not depend on scan order. Windows next to an UNKNOWN one are
 * never changed.
 */
#include "tl_internal.h"

static int tl_is_singleton(const tl_output_t *out, int32_t r, int32_t c)
{
    const tl_window_t *w = &out->windows[r * out->win_cols + c];
    uint8_t other;
    int32_t dr, dc, n = 0;
    if (w->cls == TL_CLASS_UNKNOWN) {
        return 0;
    }
    other = w->cls == TL_CLASS_GROUND ? TL_CLASS_OBSTACLE : TL_CLASS_GROUND;
    for (dr = -1; dr <= 1; dr++) {
        for (dc = -1; dc <= 1; dc++) {
            int32_t rr = r + dr, cc = c + dc;
            if ((dr == 0 && dc == 0) || rr < 0 || cc < 0 || rr >= out->win_rows ||
                cc >= out->win_cols) {
                continue;
            }
            if (out->windows[rr * out->win_cols + cc].cls != other) {
                return 0;
            }
            n++;
        }
    }
    return n >= 3;
}

void tl_smooth_singletons(tl_output_t *out)
{
    int32_t r, c, dr, dc;
    for (r = 0; r < out->win_rows; r++) {
        for (c = 0; c < out->win_cols; c++) {
            if (tl_is_singleton(out, r, c)) {
                out->windows[r * out->win_cols + c].flags |= TL_WIN_SMOOTHED;
            }
        }
    }
    for (r = 0; r < out->win_rows; r++) {
        for (c = 0; c < out->win_cols; c++) {
            tl_window_t *w = &out->windows[r * out->win_cols + c];
            uint64_t sum = 0;
            uint32_t n = 0;
            if (!(w->flags & TL_WIN_SMOOTHED)) {
                continue;
            }
            for (dr = -1; dr <= 1; dr++) {
                for (dc = -1; dc <= 1; dc++) {
                    int32_t rr = r + dr, cc = c + dc;
                    const tl_window_t *nb;
                    if ((dr == 0 && dc == 0) || rr < 0 || cc < 0 || rr >= out->win_rows ||
                        cc >= out->win_cols) {
                        continue;
                    }
                    nb = &out->windows[rr * out->win_cols + cc];
                    if (!(nb->flags & TL_WIN_SMOOTHED)) {
                        sum += nb->obstacle_ratio;
                        n++;
                    }
                }
            }
            w->cls = w->cls == TL_CLASS_GROUND ? TL_CLASS_OBSTACLE : TL_CLASS_GROUND;
            if (n > 0u) {
                w->obstacle_ratio = (uint32_t)(sum / n);
            }
        }
    }
}
