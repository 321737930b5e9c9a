/*
 * Internal interfaces between the core's modules. Not installed.
 * Every function here works on a tl_state_t that tl_init has set up.
 */
#ifndef TL_INTERNAL_H
#define TL_INTERNAL_H

#include <string.h>
#include "travlearn/core.h"

#define TL_STATE_MAGIC 0x544C5354u /* "TLST" */

/* Loop hints for gcc, whose vectoriser needs them (explained where used);
 * other compilers do without. C99 _Pragma, so they are plain C. */
#if defined(__GNUC__) && !defined(__clang__)
#define TL_VECTORISE_LOOP _Pragma("GCC unroll 1")
#define TL_UNROLL8 _Pragma("GCC unroll 8")
#else
#define TL_VECTORISE_LOOP
#define TL_UNROLL8
#endif
/* A function kept out of its callers: a rare path inlined into a hot loop
 * costs that loop registers. */
#if defined(__GNUC__)
#define TL_NOINLINE __attribute__((noinline))
#else
#define TL_NOINLINE
#endif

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

/* Pixel samples per edge of a range point's patch (tl_point_t.patch): at
 * most 9 per point, so a sparse point costs a few dense ones. Fixed: the
 * learning result depends on it. */
#define TL_PATCH_SAMPLES 3u
/* The classifier's per-window counts: the 64 joint colour bins (R/G bin *
 * 8 + G/B bin), then the 64 joint (intensity, LBP) bins from TL_ACC_JOINT. */
#define TL_ACC_JOINT 64

/* ---- integer maths (tl_trig.c) ---- */
/* The integer square root (floor) of v >= 0. */
int64_t tl_isqrt64(int64_t v);

/* ---- map (tl_map.c) ---- */
int32_t tl_floor_div(int32_t a, int32_t b);
/* World cell coordinate to its physical row or column (w mod N). */
uint32_t tl_map_wrap(int32_t w);
/* Physical index of world cell (wx, wy), or -1 if outside the map. */
int32_t tl_map_index(const tl_state_t *st, int32_t wx, int32_t wy);
/* Physical index of the cell holding world point (x, y) in mm, or -1. */
int32_t tl_map_index_mm(const tl_state_t *st, int32_t x_mm, int32_t y_mm);
/* Reset cell idx (both parts and its cost) to empty. */
void tl_cell_clear(tl_state_t *st, uint32_t idx);
/* Cell idx as one tl_cell_t. */
void tl_cell_view(const tl_state_t *st, uint32_t idx, tl_cell_t *out);
/* Clear every cell (and its entry in st->cell_cost). */
void tl_map_clear_all(tl_state_t *st);
/* Move the map under the pose; returns 1 if the whole map was cleared. */
int tl_map_scroll(tl_state_t *st, const tl_pose_t *pose);
/* The world frame moved by (kx, ky) map extents (tl_frame_t.recentre_x/y):
 * the map's world cells follow; no cell moves. 0 if the vehicle's cell
 * stays within int32, else -1 (and nothing changes). */
int tl_map_recentre(tl_state_t *st, int32_t kx, int32_t ky);

/* tl_cell_map_t.flags: the ratio of frame `seen` (its worst window), the
 * experience bits, then the evidence of the frames before it (tl_fuse.c):
 * their fused obstacle ratio in 1/255 and how many there were (up to 7). */
#define TL_CELL_RATIO_MASK 0x1FFFFu
#define TL_CELL_TRAVERSED (1u << 17)
#define TL_CELL_BUMPED (1u << 18)
#define TL_CELL_EVIDENCE_SHIFT 19
#define TL_CELL_EVIDENCE_MASK (0xFFu << TL_CELL_EVIDENCE_SHIFT)
#define TL_CELL_FRAMES_SHIFT 27
#define TL_CELL_FRAMES_MAX 7u
#define TL_CELL_FRAMES_MASK (TL_CELL_FRAMES_MAX << TL_CELL_FRAMES_SHIFT)
/* Frames the fused ratio follows: the newest weighs at least 1 / this. */
#define TL_FUSE_FRAMES 4u

/* tl_map_index_mm for many points under one map position: the map's
 * south-west corner in mm and its physical column and row. Unsigned
 * differences from the corner put points west or south of the map beyond
 * the map's width (the pose limit keeps them from wrapping around), so one
 * comparison per axis tests both edges. */
typedef struct {
    uint32_t x0_mm, y0_mm;      /* the corner, as uint32 (two's complement) */
    uint32_t px0, py0;          /* physical column and row of the corner cell */
    uint32_t valid;
} tl_map_locator_t;
void tl_map_locator(const tl_state_t *st, tl_map_locator_t *loc);
/* The physical index of the cell cx columns east and cy rows north of the
 * corner cell (both below TL_MAP_SIZE). */
static inline uint32_t tl_map_locate_cell(const tl_map_locator_t *loc, uint32_t cx, uint32_t cy)
{
    uint32_t px = cx + loc->px0, py = cy + loc->py0;
    px = px >= (uint32_t)TL_MAP_SIZE ? px - (uint32_t)TL_MAP_SIZE : px;
    py = py >= (uint32_t)TL_MAP_SIZE ? py - (uint32_t)TL_MAP_SIZE : py;
    return py * (uint32_t)TL_MAP_SIZE + px;
}
static inline int32_t tl_map_locate(const tl_map_locator_t *loc, int32_t x_mm, int32_t y_mm)
{
    const uint32_t extent = (uint32_t)TL_MAP_SIZE * (uint32_t)TL_CELL_MM;
    uint32_t dx = (uint32_t)x_mm - loc->x0_mm, dy = (uint32_t)y_mm - loc->y0_mm;
    if (dx >= extent || dy >= extent || !loc->valid) {
        return -1;
    }
    return (int32_t)tl_map_locate_cell(loc, dx / (uint32_t)TL_CELL_MM, dy / (uint32_t)TL_CELL_MM);
}

/* A pixel's intensity from its RGB: (77 R + 150 G + 29 B) >> 8 (BT.601
 * luma, 0..255), the one definition learning and classification share. */
static inline uint32_t tl_luma_rgb(const uint8_t *p)
{
    return (77u * p[0] + 150u * p[1] + 29u * p[2]) >> 8;
}

/* Little-endian bytes, whatever the host: the canonical serialisations
 * (the state digest's input, saved model sets) read and write through
 * these. gcc and clang turn each into one load or store on a
 * little-endian host. */
static inline uint32_t tl_get_le16(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8;
}

static inline uint32_t tl_get_le32(const uint8_t *p)
{
    return tl_get_le16(p) | tl_get_le16(p + 2) << 16;
}

static inline uint64_t tl_get_le64(const uint8_t *p)
{
    return (uint64_t)tl_get_le32(p) | (uint64_t)tl_get_le32(p + 4) << 32;
}

static inline void tl_put_le16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}

static inline void tl_put_le32(uint8_t *p, uint32_t v)
{
    tl_put_le16(p, v & 0xFFFFu);
    tl_put_le16(p + 2, v >> 16);
}

/* ---- features (tl_features.c) ---- */
void tl_features_init(tl_state_t *st);
/* The exact colour-ratio bin of (a, b) (the definition; tables hold it). */
uint8_t tl_chroma_bin_ref(uint32_t a, uint32_t b);
/* Twice the same from st's table: the byte offset of the bin's uint16_t
 * count (tl_count_at). */
static inline uint32_t tl_chroma_offset(const tl_state_t *st, uint32_t a, uint32_t b)
{
    return st->chroma_bin[b << 8 | a];
}
/* The bin itself. */
static inline uint8_t tl_chroma_lookup(const tl_state_t *st, uint32_t a, uint32_t b)
{
    return (uint8_t)(tl_chroma_offset(st, a, b) >> 1);
}
/* One more in the count off bytes into counts (off even, 2 * the bin).
 * Tables that hold byte offsets spare aarch64 a shift an increment: given
 * the bin, gcc 12 shifts it once for the ldrh and strh to share rather
 * than folding the scale into both; x86 scales for free either way. */
static inline void tl_count_at(uint16_t *counts, uint32_t off)
{
    uint16_t *n = (uint16_t *)(void *)((unsigned char *)counts + off);
    (*n)++;
}
/* Per-pixel features at (u, v): four bins and the 3x3 contrast (0..255),
 * straight from the RGB image (for range points). */
typedef struct {
    uint8_t bin[4];
    uint8_t contrast;
} tl_pixel_features_t;
void tl_pixel_features(const tl_state_t *st, const tl_image_t *img, uint32_t u, uint32_t v,
                       tl_pixel_features_t *pf);
/* Histograms of the w x h pixels at (x0, y0): hist[4][8] counts and the
 * contrast sum (reference implementation; the classifier streams rows). */
void tl_window_features(const tl_state_t *st, const tl_image_t *img, uint32_t x0, uint32_t y0,
                        uint32_t w, uint32_t h, uint32_t hist[4][8], uint32_t *contrast_sum);

/* ---- window vectors (tl_classify.c) ---- */
/* Division by a divisor d of at most 65535, exactly, for numerators below
 * 2^27 (Granlund and Montgomery, Theorem 4.2: m = floor(2^(27+l) / d) + 1
 * with 2^l >= d gives floor(x / d) = (x * m) >> (27 + l); x * m < 2^55). */
typedef struct {
    uint64_t m;
    uint32_t shift, d;
} tl_recip_t;
void tl_recip_init(tl_recip_t *r, uint32_t d);
static inline uint32_t tl_recip_div(const tl_recip_t *r, uint32_t x)
{
    return (uint32_t)(((uint64_t)x * r->m) >> r->shift);
}
/* tl_vec_from_counts of a window's counts (h: the 32 counts as
 * st->win_hist holds them) with its pixel count n's reciprocal: each
 * histogram of a window sums to n, so its 32 divisions become multiplies
 * (the same values; a histogram with another sum takes the division). */
void tl_vec_from_window(const uint16_t h[32], uint32_t contrast_sum, const tl_recip_t *n,
                        uint16_t vec[TL_VEC_LEN]);

/* ---- window rows (tl_window_rows.c) ---- */
/* The intensity of image row y into a padded row buffer (buf[0] and
 * buf[width + 1] repeat the edge pixels). */
void tl_luma_row(const tl_image_t *img, uint32_t y, uint8_t *buf);
/* Zero the counts once (tl_init); every window row leaves them zero. */
void tl_window_rows_init(tl_state_t *st);
/* The keys of the first width pixels of a row (st->row_key: LBP code and
 * intensity bin, two bytes a pixel) from its padded intensity rows, and their contrast added to the column
 * sums (st->col_contrast). width is that of the window grid (cols * w): the
 * columns right of the last window are not needed. */
void tl_row_texture(tl_state_t *st, const uint8_t *up, const uint8_t *mid, const uint8_t *down,
                    uint32_t width);
/* Add row y's pixels to the counts of windows 0..cols-1 of edge w (after
 * tl_row_texture of the same row); window c starts at column c * w, or
 * img->width - w when that would pass the image's right edge. */
void tl_row_accumulate(tl_state_t *st, const tl_image_t *img, uint32_t y, uint32_t cols,
                       uint32_t w);
/* End a window row: each window's histograms (the two copies summed) and
 * its contrast sum (from the column sums of its w columns, the last ending
 * at width at most); the counts and the first width column sums are left
 * zero. */
void tl_window_row_end(tl_state_t *st, uint32_t cols, uint32_t w, uint32_t width);

/* ---- models (tl_model.c; tl_model_io.c saves and restores them) ---- */
/* Model counts are halved before they would pass this, so sums of a model
 * and a cell never overflow 32 bits (a restored set is held to it too). */
#define TL_MODEL_COUNT_LIMIT (1u << 30)
/* Normalise 4 histograms (each by its own sum) and a contrast sum over n
 * pixels into a Q10 feature vector. */
void tl_vec_from_counts(const uint32_t hist[4][8], uint32_t contrast_sum, uint16_t vec[TL_VEC_LEN]);
/* Weighted squared distance (Q20) between two vectors under cfg's weights
 * (the definition the search follows). */
uint32_t tl_vec_distance(const tl_config_t *cfg, const uint16_t *a, const uint16_t *b);
/* Add counts to model id (halving first when they would overflow), then
 * recompute its vector, its obstacle ratio and its search row. */
void tl_model_add(tl_state_t *st, uint16_t id, const uint32_t hist[4][8], uint32_t contrast_sum,
                  uint32_t n_ground, uint32_t n_obstacle);
/* Recompute model id's vector, obstacle ratio and search row from its
 * counts (after tl_model_add's sums, and after tl_models_load). */
void tl_model_refresh(tl_state_t *st, uint16_t id);
/* A slot for a new model: a free one (used slots are always a prefix, so
 * the first free one is n_models), else the least recently used (ties: the
 * lowest id). *evicted is set when a model was dropped. */
uint16_t tl_model_alloc(tl_state_t *st, int *evicted);
/* Is (id, gen) still the model it was when recorded? */
int tl_model_valid(const tl_state_t *st, uint16_t id, uint16_t gen);
uint32_t tl_ratio_q16(uint32_t n_ground, uint32_t n_obstacle);

/* ---- the nearest-model search (tl_search.c) ---- */
/* Copy model id's vector into its search row (after every change of it). */
void tl_search_put(tl_state_t *st, uint16_t id);
/* Nearest used model to vec; returns its id or TL_NO_MODEL, *dist gets
 * the distance (0xFFFFFFFF when there is none). Ties go to the lower id.
 * hint, any id or TL_NO_MODEL, is a model likely to be near (a neighbour's,
 * the cell's last): it only makes the search faster, never changes it. */
uint16_t tl_model_nearest(const tl_state_t *st, const uint16_t vec[TL_VEC_LEN], uint16_t hint,
                          uint32_t *dist);

/* ---- learning (tl_learn.c) ---- */
void tl_learn_points(tl_state_t *st, const tl_frame_t *f, tl_output_t *out);
void tl_learn_models(tl_state_t *st, tl_output_t *out);
/* The model a cell stands for: its content's match, else the model its
 * content went to, else the model the classifier saw there. */
uint16_t tl_cell_model(const tl_state_t *st, uint32_t idx);

/* ---- experience (tl_experience.c) ---- */
void tl_experience(tl_state_t *st, const tl_frame_t *f, tl_output_t *out);
/* Vehicle-frame offset (forward, left) in mm to world mm under a pose. */
void tl_vehicle_to_world(const tl_pose_t *pose, int32_t fwd_mm, int32_t left_mm,
                         int32_t *x_mm, int32_t *y_mm);
/* The same with the heading's Q16 cosine and sine given, for callers that
 * transform many offsets under one pose. Rounds to nearest, halves away
 * from zero, without relying on how >> treats negative numbers. */
static inline void tl_vehicle_to_world_cs(const tl_pose_t *pose, int64_t c, int64_t s,
                                          int32_t fwd_mm, int32_t left_mm, int32_t *x_mm,
                                          int32_t *y_mm)
{
    int64_t dx = c * fwd_mm - s * left_mm;
    int64_t dy = s * fwd_mm + c * left_mm;
    dx = dx >= 0 ? (dx + 32768) / 65536 : -((-dx + 32768) / 65536);
    dy = dy >= 0 ? (dy + 32768) / 65536 : -((-dy + 32768) / 65536);
    *x_mm = (int32_t)(pose->x_mm + dx);
    *y_mm = (int32_t)(pose->y_mm + dy);
}

/* ---- stages ---- */
/* Tell the stage hook (if any) that stage s starts. Inline: tl_step and
 * tl_classify (once per window row) both mark stages, and a function in
 * either file would make the two files call each other. */
static inline void tl_stage_mark(const tl_state_t *st, tl_stage_t s)
{
    if (st->hook != NULL) {
        st->hook(st->hook_ctx, s);
    }
}

/* ---- classification (tl_classify.c, tl_smooth.c) ---- */
/* The top-left pixel of window i of st's grid (tl_window_origin's rule). */
void tl_grid_origin(const tl_state_t *st, uint32_t i, uint32_t *x0, uint32_t *y0);
void tl_classify(tl_state_t *st, const tl_image_t *img, tl_output_t *out);
void tl_smooth_singletons(tl_output_t *out);

/* ---- flat ground (tl_ground.c) ---- */
/* Lay out the window grid and compute the cached windows' ground samples. */
void tl_ground_init(tl_state_t *st);
/* The ground samples of window i (row-major in the grid): vehicle-frame
 * forward and left in cm, forward INT16_MIN for none. */
void tl_ground_samples(const tl_state_t *st, uint32_t i,
                       int16_t fwd_cm[TL_PROJ_SAMPLES * TL_PROJ_SAMPLES],
                       int16_t left_cm[TL_PROJ_SAMPLES * TL_PROJ_SAMPLES]);
void tl_ground_project(tl_state_t *st, const tl_pose_t *pose, tl_output_t *out);

/* ---- planner output (tl_costmap.c) ---- */
/* A Q16 obstacle ratio in nav2 costmap values: 0 free .. 252 below
 * cfg->lethal_ratio_q16 (ratio * 253 / 65536), 254 lethal at or above it.
 * Inline: the projection's per-cell update uses it (tl_fuse.c). */
static inline uint8_t tl_nav2_cost(const tl_config_t *cfg, uint32_t ratio_q16)
{
    uint32_t v;
    if (ratio_q16 >= cfg->lethal_ratio_q16) {
        return TL_COST_LETHAL;
    }
    v = (uint32_t)(((uint64_t)ratio_q16 * 253u) >> 16);
    return (uint8_t)(v > TL_COST_MAX_NONLETHAL ? TL_COST_MAX_NONLETHAL : v);
}
void tl_costmap_write(const tl_state_t *st, tl_output_t *out);

/* ---- evidence over frames, and the kept layers (tl_fuse.c) ---- */
/* The cell's obstacle ratio fused over the frames that classified it (Q16):
 * the ratio of the frames before `seen` and that of frame `seen`. */
uint32_t tl_cell_fused_ratio(const tl_cell_map_t *c);
/* The cell's confidence, 0..100 (core.h, tl_output_t.confidence). */
uint8_t tl_cell_confidence(const tl_cell_map_t *c);
/* The planner cost of one cell; st->cell_cost holds it for every cell and
 * must be updated wherever bumped, seen or seen_ratio change. */
uint8_t tl_cell_cost(const tl_config_t *cfg, const tl_cell_map_t *c);
/* Both kept layers of cell idx, st->cell_cost and st->cell_conf, from its
 * fields (after any change of them). */
void tl_cell_refresh(tl_state_t *st, uint32_t idx);
/* Frame `stamp` classifies the cell with ratio (its worst window so far in
 * that frame wins): the first time in a frame, the frames before are fused
 * into the evidence. */
void tl_cell_observe(tl_cell_map_t *c, uint32_t stamp, uint32_t ratio);
/* tl_cell_observe of cell idx, then tl_cell_refresh: the projection's one
 * call for a cell a window raises. */
void tl_cell_classify(tl_state_t *st, uint32_t idx, uint32_t stamp, uint32_t ratio);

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
/* Hash the cells' records, from memory (little-endian hosts) or, when
 * by_fields is set or the host is big-endian, assembled field by field:
 * the same words either way. */
void tl_hash_cells(tl_xxh64_t *x, const tl_state_t *st, int by_fields);

#endif
