/*
 * Internal interfaces between the core's modules. Not installed.
 * Every function here works on a tl_state_t that tl_init has set up.
 */
#ifndef TL_INTERNAL_H
#define TL_INTERNAL_H

#include <string.h>
#include "travlearn/core.h"

#define TL_STATE_MAGIC 0x544C5354u /* "TLST" */

/* Compile-time checks (nanopb style: a negative array size on failure). */
#define TL_STATIC_ASSERT(cond, name) typedef char tl_static_assert_##name[(cond) ? 1 : -1]

/* The local ENU frame must stay within this many millimetres of its origin,
 * so that map corners and cell arithmetic never overflow int32. */
#define TL_POSE_LIMIT_MM 2000000000L

/* Feature vector layout: 4 histograms of 8 bins, then contrast. */
#define TL_HIST_RG 0
#define TL_HIST_GB 1
#define TL_HIST_INT 2
#define TL_HIST_LBP 3
#define TL_VEC_LEN 33
#define TL_VEC_CONTRAST 32

/* ---- map (tl_map.c) ---- */
int32_t tl_floor_div(int32_t a, int32_t b);
/* World cell coordinate to its physical row or column (w mod N). */
uint32_t tl_map_wrap(int32_t w);
/* Physical index of world cell (wx, wy), or -1 if outside the map. */
int32_t tl_map_index(const tl_state_t *st, int32_t wx, int32_t wy);
/* Physical index of the cell holding world point (x, y) in mm, or -1. */
int32_t tl_map_index_mm(const tl_state_t *st, int32_t x_mm, int32_t y_mm);
void tl_cell_clear(tl_cell_t *c);
/* Clear every cell (and its entry in st->cell_cost). */
void tl_map_clear_all(tl_state_t *st);
/* Move the map under the pose; returns 1 if the whole map was cleared. */
int tl_map_scroll(tl_state_t *st, const tl_pose_t *pose);
/* The world frame moved by (kx, ky) map extents (tl_frame_t.recentre_x/y):
 * the map's world cells follow; no cell moves. 0 if the vehicle's cell
 * stays within int32, else -1 (and nothing changes). */
int tl_map_recentre(tl_state_t *st, int32_t kx, int32_t ky);

/* ---- features (tl_features.c) ---- */
void tl_features_init(tl_state_t *st);
/* Per-pixel features at (u, v): four bins and the 3x3 contrast (0..255),
 * straight from the RGB image (for range points). */
typedef struct {
    uint8_t bin[4];
    uint8_t contrast;
} tl_pixel_features_t;
void tl_pixel_features(const tl_state_t *st, const tl_image_t *img, uint32_t u, uint32_t v,
                       tl_pixel_features_t *pf);
/* Row streaming for the classifier: the intensity of image row y into a
 * padded row buffer (buf[0] and buf[width + 1] repeat the edge pixels). */
void tl_luma_row(const tl_image_t *img, uint32_t y, uint8_t *buf);
/* LBP codes and contrast of one row from its padded intensity rows. */
void tl_row_texture(tl_state_t *st, const uint8_t *up, const uint8_t *mid, const uint8_t *down,
                    uint32_t width);
/* Add row y's pixels to the histograms of windows 0..cols-1 of edge w. */
void tl_row_accumulate(tl_state_t *st, const tl_image_t *img, uint32_t y, const uint8_t *mid,
                       uint32_t cols, uint32_t w);
/* The per-frame luma plane: reset at the start of a step, then rows are
 * computed on first use (padded as tl_luma_row). */
void tl_luma_plane_reset(tl_state_t *st, uint32_t height);
const uint8_t *tl_luma_plane_row(tl_state_t *st, const tl_image_t *img, uint32_t y);
/* tl_pixel_features through the luma plane (same result). */
void tl_pixel_features_plane(tl_state_t *st, const tl_image_t *img, uint32_t u, uint32_t v,
                             tl_pixel_features_t *pf);
/* Histograms of the w x h pixels at (x0, y0): hist[4][8] counts and the
 * contrast sum (reference implementation; the classifier streams rows). */
void tl_window_features(tl_state_t *st, const tl_image_t *img, uint32_t x0, uint32_t y0,
                        uint32_t w, uint32_t h, uint32_t hist[4][8], uint32_t *contrast_sum);

/* ---- models (tl_model.c) ---- */
/* Normalise 4 histograms (each by its own sum) and a contrast sum over n
 * pixels into a Q10 feature vector. */
void tl_vec_from_counts(const uint32_t hist[4][8], uint32_t contrast_sum, uint16_t vec[TL_VEC_LEN]);
/* Weighted squared distance (Q20) between two vectors under cfg's weights. */
uint32_t tl_vec_distance(const tl_config_t *cfg, const uint16_t *a, const uint16_t *b);
/* Nearest used model to vec; returns its id or TL_NO_MODEL, *dist gets
 * the distance (0xFFFFFFFF when there is none). Ties go to the lower id. */
uint16_t tl_model_nearest(const tl_state_t *st, const uint16_t vec[TL_VEC_LEN], uint32_t *dist);
/* Recompute a model's vector and obstacle ratio from its counts. */
void tl_model_refresh(tl_model_t *m);
/* Add counts to a model (halving first when they would overflow). */
void tl_model_add(tl_model_t *m, const uint32_t hist[4][8], uint32_t contrast_sum,
                  uint32_t n_ground, uint32_t n_obstacle);
/* A slot for a new model: a free one, else the least recently used
 * (ties: the lowest id). *evicted is set when a model was dropped. */
uint16_t tl_model_alloc(tl_state_t *st, int *evicted);
/* Is (id, gen) still the model it was when recorded? */
int tl_model_valid(const tl_state_t *st, uint16_t id, uint16_t gen);
uint32_t tl_ratio_q16(uint32_t n_ground, uint32_t n_obstacle);

/* ---- learning (tl_learn.c) ---- */
void tl_learn_points(tl_state_t *st, const tl_frame_t *f, tl_output_t *out);
void tl_learn_models(tl_state_t *st, tl_output_t *out);
/* The model a cell stands for: its content's match, else the model its
 * content went to, else the model the classifier saw there. */
uint16_t tl_cell_model(const tl_state_t *st, const tl_cell_t *c);

/* ---- experience (tl_experience.c) ---- */
void tl_experience(tl_state_t *st, const tl_frame_t *f, tl_output_t *out);
/* Vehicle-frame offset (forward, left) in mm to world mm under a pose. */
void tl_vehicle_to_world(const tl_pose_t *pose, int32_t fwd_mm, int32_t left_mm,
                         int32_t *x_mm, int32_t *y_mm);
/* The same with the heading's Q16 cosine and sine given, for callers that
 * transform many offsets under one pose. */
void tl_vehicle_to_world_cs(const tl_pose_t *pose, int64_t c, int64_t s, int32_t fwd_mm,
                            int32_t left_mm, int32_t *x_mm, int32_t *y_mm);

/* ---- classification (tl_classify.c, tl_smooth.c) ---- */
void tl_classify(tl_state_t *st, const tl_image_t *img, tl_output_t *out);
void tl_smooth_singletons(tl_output_t *out);

/* ---- flat ground (tl_ground.c) ---- */
/* Precompute the window grid and each window's ground samples. */
void tl_ground_init(tl_state_t *st);
void tl_ground_project(tl_state_t *st, const tl_pose_t *pose, tl_output_t *out);

/* ---- planner output (tl_costmap.c) ---- */
uint8_t tl_nav2_cost(const tl_config_t *cfg, uint32_t ratio_q16);
/* The planner cost of one cell; st->cell_cost holds it for every cell and
 * must be updated wherever bumped, seen or seen_ratio change. */
uint8_t tl_cell_cost(const tl_config_t *cfg, const tl_cell_t *c);
void tl_costmap_write(const tl_state_t *st, tl_output_t *out);

/* ---- digests (tl_digest.c) ---- */
/* Streaming XXH64 (seed 0) over whole 32-byte stripes: the state digest's
 * hash, exposed for its test against the reference implementation. */
typedef struct {
    uint64_t v[4];
    uint64_t len;
} tl_xxh64_t;
void tl_xxh64_init(tl_xxh64_t *x);
/* n must be a multiple of 32; bytes are read as little-endian words. */
void tl_xxh64_stripes(tl_xxh64_t *x, const uint8_t *p, size_t n);
uint64_t tl_xxh64_final(const tl_xxh64_t *x);

#endif
