/*
 * Pairing for the bag importer: each colour image with the depth image of
 * the nearest stamp, and each CAN frame with the first paired image at or
 * after it.
 */
#include "import_internal.h"

#include <stdlib.h>
#include <string.h>

/* ---- colour and depth -------------------------------------------------- */

/* Pair each colour image with the nearest depth stamp; skip those without
 * one within max_dt and those whose time does not increase. */
int tl_bag_pair(tl_bag_t *b, tl_bag_run_t *run, uint64_t max_dt_ns)
{
    size_t n_d = run->depth->n_stamps, k, i;
    size_t *order = NULL;
    uint32_t far = 0, back = 0;
    uint64_t last = 0;
    int have_last = 0;
    run->n_color = run->color->n_stamps;
    run->fr = (tl_bag_frame_t *)calloc(run->n_color ? run->n_color : 1, sizeof *run->fr);
    run->need = (uint32_t *)calloc(n_d ? n_d : 1, sizeof *run->need);
    order = (size_t *)malloc((n_d ? n_d : 1) * sizeof *order);
    if (run->fr == NULL || run->need == NULL || order == NULL) {
        free(order);
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    /* Depth indices by stamp (insertion sort: stable, linear for bags in
     * order). */
    for (i = 0; i < n_d; i++) {
        size_t j = i;
        while (j > 0 && run->depth->stamps[order[j - 1]] > run->depth->stamps[i]) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
    for (k = 0; k < run->n_color; k++) {
        uint64_t t = run->color->stamps[k], best_dt = UINT64_MAX;
        size_t lo = 0, hi = n_d, best = 0;
        run->fr[k].t_ns = t;
        run->fr[k].depth = -1;
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (run->depth->stamps[order[mid]] < t) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        /* Candidates: order[lo - 1] (before t) and order[lo] (at or after);
         * ties go to the earlier. */
        if (lo > 0) {
            best = order[lo - 1];
            best_dt = t - run->depth->stamps[best];
        }
        if (lo < n_d && run->depth->stamps[order[lo]] - t < best_dt) {
            best = order[lo];
            best_dt = run->depth->stamps[best] - t;
        }
        if (n_d == 0 || best_dt > max_dt_ns) {
            if (far < TL_BAG_WARN_SHOWN) {
                tl_import_warn(b->info, b->res, "%s message %lu skipped: no depth image within "
                               "%.3f s", run->color->topic, (unsigned long)k + 1,
                               (double)max_dt_ns / 1e9);
            } else {
                b->res->warnings++;
            }
            far++;
            continue;
        }
        if (have_last && t <= last) {
            if (back < TL_BAG_WARN_SHOWN) {
                tl_import_warn(b->info, b->res, "%s message %lu skipped: its stamp does not "
                               "increase", run->color->topic, (unsigned long)k + 1);
            } else {
                b->res->warnings++;
            }
            back++;
            continue;
        }
        run->fr[k].depth = (int64_t)best;
        run->need[best]++;
        last = t;
        have_last = 1;
    }
    free(order);
    if (far > TL_BAG_WARN_SHOWN && b->info != NULL) {
        fprintf(b->info, "warning: ... %u colour images without a depth image in all\n",
                (unsigned)far);
    }
    if (back > TL_BAG_WARN_SHOWN && b->info != NULL) {
        fprintf(b->info, "warning: ... %u colour images out of time order in all\n",
                (unsigned)back);
    }
    return TL_OK;
}

/* ---- CAN frames -------------------------------------------------------- */

/* Bumper CAN frames, assigned to the first frame at or after them. */
int tl_bag_pair_can(tl_bag_t *b, tl_bag_run_t *run)
{
    size_t i, k = 0, most = 0;
    tl_can_log_t *cl = &run->can->can;
    /* Stable sort by time (bags are nearly in order). */
    for (i = 1; i < cl->n; i++) {
        tl_can_frame_t f = cl->f[i];
        uint32_t ln = cl->line[i];
        size_t j = i;
        while (j > 0 && cl->f[j - 1].t_ns > f.t_ns) {
            cl->f[j] = cl->f[j - 1];
            cl->line[j] = cl->line[j - 1];
            j--;
        }
        cl->f[j] = f;
        cl->line[j] = ln;
    }
    for (i = 0; i < run->n_color; i++) {
        if (run->fr[i].depth < 0) {
            continue;
        }
        run->fr[i].can_lo = k;
        while (k < cl->n && cl->f[k].t_ns <= run->fr[i].t_ns) {
            k++;
        }
        run->fr[i].can_hi = k;
        most = run->fr[i].can_hi - run->fr[i].can_lo > most
                   ? run->fr[i].can_hi - run->fr[i].can_lo
                   : most;
    }
    if (cl->n > k) {
        tl_import_warn(b->info, b->res, "%s: %lu CAN frame(s) after the last image are dropped",
                       run->can->topic, (unsigned long)(cl->n - k));
    }
    run->bumps = (tl_bump_t *)malloc((most ? most : 1) * TL_BUMPS_PER_FRAME_MAX *
                                     sizeof *run->bumps);
    if (run->bumps == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}
