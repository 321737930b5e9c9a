/*
 * The labelling session behind `travlearn label` (tools/cmd_label.c draws
 * the window and reads the keys): which pixels a person labels
 * (label_points.c) and the ground-truth file the labels go to
 * (label_file.c). No window here, so all of it is tested without a display.
 *
 * Tools code: it allocates and does I/O.
 */
#ifndef TRAVLEARN_TOOLS_LABEL_H
#define TRAVLEARN_TOOLS_LABEL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "common/gt_csv.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TL_LABEL_MAX_POINTS 64u     /* --points-per-frame */

/* ------------------------------------------------------------------------ */
/* The points of each frame                                                 */
/* ------------------------------------------------------------------------ */

/* Either the paper's protocol, a few random pixels per frame that are a
 * pure function of (seed, frame, index) so a resumed session and a second
 * labeller with the same seed name the same pixels; or a given list (e.g.
 * the simulator's ground truth), so that a person labels exactly those
 * pixels and eval can compare the two (Cohen's kappa). */
typedef struct {
    uint32_t frames, width, height; /* the log's */
    /* seeded */
    uint64_t seed;
    uint32_t per_frame;
    /* a list (when list != NULL): distinct pixels in frame order, and in
     * file order within a frame */
    struct tl_label_px {
        uint32_t frame, x, y;
    } *list;
    size_t n_list;
    size_t *first;                  /* frames + 1 entries: list index of each frame's first */
} tl_label_points_t;

/* per_frame pixels of every frame from seed (1 <= per_frame <=
 * TL_LABEL_MAX_POINTS; distinct while the image has that many pixels). */
void tl_label_points_seeded(tl_label_points_t *pts, uint64_t seed, uint32_t per_frame,
                            uint32_t frames, uint32_t width, uint32_t height);
/* The distinct pixels of a ground-truth CSV (its labels and labellers are
 * not used, so nothing of another labeller's answer shows). The file is
 * checked against the log as eval checks it (frame < frames, pixel inside
 * width x height) and errors name the file and line. A file with no rows
 * is an error: there would be nothing to label. TL_OK or a negative code
 * with msg filled. */
int tl_label_points_read(tl_label_points_t *pts, const char *path, uint32_t frames,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len);
void tl_label_points_free(tl_label_points_t *pts);

/* How many points frame k has (0 beyond the last frame). */
uint32_t tl_label_points_count(const tl_label_points_t *pts, uint32_t k);
/* Point i of frame k (i < count). */
void tl_label_points_get(const tl_label_points_t *pts, uint32_t k, uint32_t i, uint32_t *x,
                         uint32_t *y);
/* The index of pixel (x, y) among frame k's points, or -1. */
int tl_label_points_index(const tl_label_points_t *pts, uint32_t k, uint32_t x, uint32_t y);
/* The first frame >= k with points (frames when none); the last frame <= k
 * with points (-1 when none). */
uint32_t tl_label_points_next_frame(const tl_label_points_t *pts, uint32_t k);
int64_t tl_label_points_prev_frame(const tl_label_points_t *pts, uint32_t k);
/* Points in all frames. */
uint64_t tl_label_points_total(const tl_label_points_t *pts);

/* ------------------------------------------------------------------------ */
/* The ground-truth file                                                    */
/* ------------------------------------------------------------------------ */

/* The file labels are written to, resumed if it exists. Every record is
 * appended, flushed and fsync'ed as it is made. Nothing is created before
 * the first record, so a session that fails to start or ends without a
 * label leaves no empty or header-only file. Undo, and a new label for a
 * pixel this labeller has labelled already, rewrite the file under a
 * temporary name and rename it over the old one (the file is always the old
 * or the new content); rows of other labellers are kept as they are. */
typedef struct {
    const char *path;
    const char *labeler;
    tl_gt_set_t rows;               /* the whole file, in file order */
    FILE *fp;                       /* appending; NULL until the first record */
} tl_label_file_t;

/* Read path if it exists (and is not empty) as ground truth within lim.
 * TL_OK or a negative code with msg filled. */
int tl_label_file_open(tl_label_file_t *f, const char *path, const char *labeler,
                       const tl_gt_limits_t *lim, char *msg, size_t msg_len);
/* This labeller's rows: how many, the last in file order (NULL: none), and
 * the one at a pixel (NULL: none). */
size_t tl_label_file_mine(const tl_label_file_t *f);
const tl_gt_point_t *tl_label_file_last_mine(const tl_label_file_t *f);
const tl_gt_point_t *tl_label_file_find_mine(const tl_label_file_t *f, uint32_t frame,
                                             uint32_t x, uint32_t y);
/* Record p (its labeler is the file's): appended, or, when this labeller
 * has a row at that pixel already, that row removed and p appended (so the
 * last row is always the last label made). A file whose last line has no
 * newline gets one first. TL_OK or a negative code with msg filled. */
int tl_label_file_record(tl_label_file_t *f, const tl_gt_point_t *p, char *msg, size_t msg_len);
/* Remove this labeller's last row; *gone gets it. Returns TL_OK, 1 when
 * there is nothing to undo, or a negative code with msg filled. */
int tl_label_file_undo(tl_label_file_t *f, tl_gt_point_t *gone, char *msg, size_t msg_len);
/* Sync and close (every record is on disk already: this is the last
 * check), and free. TL_OK or TL_ERR_IO with msg filled. */
int tl_label_file_close(tl_label_file_t *f, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_LABEL_H */
