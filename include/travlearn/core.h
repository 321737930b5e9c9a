/*
 * travlearn core: a fixed-memory, deterministic terrain traversability learner.
 *
 * This header is the contract of the core. The algorithm follows Shneier,
 * Shackleford, Hong and Chang, "Performance Evaluation of a Terrain
 * Traversability Learning Algorithm in the DARPA LAGR Program" (NIST).
 *
 * Properties the core guarantees:
 *  - Freestanding C99. No malloc/free, no recursion, no floating point, no
 *    stdio, no clock, no global or static mutable data. The only library
 *    functions used are memset/memcpy from <string.h>.
 *  - All state lives in one caller-owned tl_state_t. It may be a static.
 *    Two states never interact, so a live and a shadow learner can run side
 *    by side.
 *  - Deterministic: the same config and the same sequence of frames give the
 *    same output bits and the same tl_state_digest() on every compiler,
 *    optimisation level and architecture.
 *
 * Units and conventions:
 *  - World frame: local ENU (x east, y north, z up), integer millimetres.
 *  - Angles: binary angles, uint16_t, 65536 = one turn (so wrap-around is
 *    free). Heading follows REP-103: 0 = facing east, counter-clockwise
 *    positive (16384 = facing north).
 *  - Vehicle frame: x forward, y left, z up, origin on the wheel plane under
 *    the vehicle reference point given by the pose.
 *  - Fixed point: TL_Q16_ONE (65536) is 1.0 for ratios; normalised histogram
 *    elements and contrast are Q10 (1024 = 1.0); match distances are Q20
 *    (TL_DIST_ONE = 1048576 = 1.0).
 */
#ifndef TRAVLEARN_CORE_H
#define TRAVLEARN_CORE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Version                                                                  */
/* ------------------------------------------------------------------------ */
#define TL_VERSION_MAJOR 0
#define TL_VERSION_MINOR 1
#define TL_VERSION_PATCH 0
#define TL_VERSION_STRING "0.1.0"

/* ------------------------------------------------------------------------ */
/* Compile-time capacities. Override with -D at build time; every log        */
/* records them and a replay in a build with other values is refused.        */
/* ------------------------------------------------------------------------ */
#ifndef TL_MAP_SIZE
#define TL_MAP_SIZE 200            /* cells per side of the square map */
#endif
#ifndef TL_CELL_MM
#define TL_CELL_MM 200             /* cell edge in millimetres */
#endif
#ifndef TL_MAX_MODELS
#define TL_MAX_MODELS 256
#endif
#ifndef TL_MAX_IMAGE_W
#define TL_MAX_IMAGE_W 1280
#endif
#ifndef TL_MAX_IMAGE_H
#define TL_MAX_IMAGE_H 720
#endif
#ifndef TL_MIN_WINDOW
#define TL_MIN_WINDOW 8            /* smallest classification window edge */
#endif
#ifndef TL_MAX_WINDOW
#define TL_MAX_WINDOW 64           /* largest classification window edge */
#endif
/* Flat-ground samples per window edge: each window's outline meets the
 * ground at TL_PROJ_SAMPLES x TL_PROJ_SAMPLES points, corners and edges
 * included; the projection fills the ground between them, so the number
 * only sets how closely a window's footprint follows the perspective. */
#ifndef TL_PROJ_SAMPLES
#define TL_PROJ_SAMPLES 4
#endif

#define TL_MAP_CELLS ((uint32_t)TL_MAP_SIZE * (uint32_t)TL_MAP_SIZE)
/* The map's edge in millimetres: re-centres move the world by whole ones. */
#define TL_MAP_EXTENT_MM ((int32_t)TL_MAP_SIZE * (int32_t)TL_CELL_MM)
#define TL_SEARCH_LEN 40           /* a model's search row: 33 elements, zero padded */
/* Rounded up: where the image is not a whole number of windows, one more
 * column (row) is placed against its right (top) edge (tl_window_origin). */
#define TL_MAX_WIN_COLS ((TL_MAX_IMAGE_W + TL_MIN_WINDOW - 1) / TL_MIN_WINDOW)
#define TL_MAX_WIN_ROWS ((TL_MAX_IMAGE_H + TL_MIN_WINDOW - 1) / TL_MIN_WINDOW)
#define TL_MAX_WINDOWS (TL_MAX_WIN_COLS * TL_MAX_WIN_ROWS)

/* The documented memory budget for tl_state_t; a static assert in the core
 * keeps sizeof(tl_state_t) within it (with the default capacities it is
 * about 4.15 MB: the map is 3.7 MB of it). `travlearn bench` prints the
 * size. Raise it with larger capacities. */
#ifndef TL_STATE_BUDGET_BYTES
#define TL_STATE_BUDGET_BYTES (4u * 1024u * 1024u)
#endif

#if TL_MAP_SIZE < 8 || TL_MAP_SIZE > 4096 || (TL_MAP_SIZE % 2) != 0
#error "TL_MAP_SIZE must be even and within 8..4096"
#endif
#if TL_CELL_MM < 10 || TL_CELL_MM > 10000
#error "TL_CELL_MM must be within 10..10000"
#endif
#if TL_MAX_MODELS < 1 || TL_MAX_MODELS > 65534
#error "TL_MAX_MODELS must be within 1..65534"
#endif
#if TL_MAX_IMAGE_W < 16 || TL_MAX_IMAGE_W > 8192 || TL_MAX_IMAGE_H < 16 || TL_MAX_IMAGE_H > 8192
#error "TL_MAX_IMAGE_W and TL_MAX_IMAGE_H must be within 16..8192"
#endif
#if TL_MIN_WINDOW < 4 || TL_MIN_WINDOW > TL_MAX_WINDOW || TL_MAX_WINDOW > 256
#error "need 4 <= TL_MIN_WINDOW <= TL_MAX_WINDOW <= 256"
#endif
#if TL_PROJ_SAMPLES < 2 || TL_PROJ_SAMPLES > 8
#error "TL_PROJ_SAMPLES must be within 2..8"
#endif
/* Windows whose ground samples are computed once, at tl_init (64 bytes
 * each); the rest are computed every frame, with the same result. Memory
 * against time only: not a capacity logs record. 1536 covers every grid of
 * the default 0.1 radian window up to 1280 x 720 (240 windows) and 16 px
 * windows at 640 x 480 (1200); it was 2048 until the map's confidence layer
 * (40 kB) needed the room within TL_STATE_BUDGET_BYTES. */
#ifndef TL_GROUND_CACHE_WINDOWS
#define TL_GROUND_CACHE_WINDOWS 1536
#endif
#if TL_GROUND_CACHE_WINDOWS < 1 || TL_GROUND_CACHE_WINDOWS > 65535
#error "TL_GROUND_CACHE_WINDOWS must be within 1..65535"
#endif

/* ------------------------------------------------------------------------ */
/* Fixed point                                                              */
/* ------------------------------------------------------------------------ */
#define TL_Q16_ONE 65536u          /* 1.0 for ratios */
#define TL_Q10_ONE 1024u           /* 1.0 for normalised bins and contrast */
#define TL_DIST_ONE 1048576u       /* 1.0 for match distances (Q20) */
#define TL_TURN 65536u             /* one full turn in binary angle units */
#define TL_DEG(d) ((uint16_t)(((d) * 65536L / 360L) & 0xFFFF))

/* ------------------------------------------------------------------------ */
/* Errors: negative codes; 0 is success.                                    */
/* ------------------------------------------------------------------------ */
typedef enum {
    TL_OK = 0,
    TL_ERR_NULL = -1,           /* a required pointer is NULL */
    TL_ERR_CONFIG = -2,         /* the config is invalid (tl_config_check names the field) */
    TL_ERR_IMAGE_SIZE = -3,     /* image size differs from the config */
    TL_ERR_IMAGE_CAPACITY = -4, /* image larger than TL_MAX_IMAGE_W x TL_MAX_IMAGE_H */
    TL_ERR_STRIDE = -5,         /* stride smaller than width * 3 */
    TL_ERR_STATE = -6,          /* state not initialised by tl_init */
    TL_ERR_INPUT = -7,          /* a frame field is out of its range (e.g. bump kind) */
    /* Model sets (tl_models_*): tl_models_info_t holds the details. */
    TL_ERR_MODELS_FORMAT = -8,  /* not a model set (no "TLMODELS" magic) */
    TL_ERR_MODELS_VERSION = -9, /* a model set format this build does not read */
    TL_ERR_MODELS_TRUNCATED = -10, /* shorter than its header says */
    TL_ERR_MODELS_CORRUPT = -11, /* CRC mismatch, or a field out of its range */
    TL_ERR_MODELS_COMPAT = -12, /* saved with other capacities or feature definitions */
    TL_ERR_BUFFER = -13         /* the output buffer is too small */
} tl_err_t;

/* A static, human-readable name for an error code (never NULL). */
const char *tl_strerror(int err);

/* ------------------------------------------------------------------------ */
/* Frame input                                                              */
/* ------------------------------------------------------------------------ */

/* A view of an RGB8 image: rows of `width` pixels, 3 bytes each (R, G, B),
 * `stride` bytes apart. The core never writes to or keeps the pointer. */
typedef struct {
    uint16_t width;
    uint16_t height;
    uint32_t stride;
    const uint8_t *data;
} tl_image_t;

/* Range point labels as given by an obstacle detector. */
typedef enum {
    TL_LABEL_NONE = 0,      /* no label: ignored for learning */
    TL_LABEL_GROUND = 1,
    TL_LABEL_OBSTACLE = 2
} tl_label_t;

/* One range point: where it is in the image and in the world. Points whose
 * pixel lies outside the image, whose (x, y) falls outside the map, or whose
 * label is NONE are not learned from; tl_output_t counts them.
 *
 * patch: the edge in pixels of the square of image the point stands for,
 * centred on (u, v): the range sensor's spacing there (a depth image read
 * every 4th pixel: 4; sparse lidar: the spacing of its returns). Learning
 * takes the appearance of up to 3 x 3 pixels spread
 * over the patch (clipped to the image and to cfg.window), each a
 * sample with the point's label, so that sparse range data teaches as much
 * of the image as it covers. 0 and 1: the point's own pixel only. */
typedef struct {
    int32_t x_mm, y_mm, z_mm;   /* local ENU */
    uint16_t u, v;              /* pixel column and row */
    uint8_t label;              /* tl_label_t */
    uint8_t patch;              /* pixels per edge the point stands for (0, 1: one) */
    uint8_t reserved[2];        /* zero */
} tl_point_t;

/* Vehicle pose. z is the height of the wheel plane. */
typedef struct {
    int32_t x_mm, y_mm, z_mm;
    uint16_t heading;           /* binary angle, 0 = east, CCW */
    uint16_t reserved;          /* zero */
} tl_pose_t;

typedef enum { TL_BUMP_PHYSICAL = 0, TL_BUMP_IR = 1 } tl_bump_kind_t;
typedef enum { TL_SIDE_LEFT = 0, TL_SIDE_CENTER = 1, TL_SIDE_RIGHT = 2 } tl_side_t;

/* One bumper event (an edge, not a level): a hit that happened in this frame. */
typedef struct {
    uint8_t kind;               /* tl_bump_kind_t */
    uint8_t side;               /* tl_side_t */
    uint8_t reserved[2];        /* zero */
} tl_bump_t;

/* Everything tl_step consumes for one frame. Arrays are read in place.
 * Zero-initialise frames: a field added later is then "nothing new". */
typedef struct {
    uint64_t t_ns;
    tl_image_t image;
    const tl_point_t *points;
    uint32_t n_points;
    tl_pose_t pose;
    const tl_bump_t *bumps;
    uint32_t n_bumps;
    /* Re-centre: before this frame the local ENU origin moved by
     * (recentre_x, recentre_y) whole map extents (TL_MAP_EXTENT_MM) east and
     * north, so every world coordinate of earlier frames is that much less
     * now (this frame's pose and points are already in the new frame). The
     * map moves with it: each cell keeps its torus slot and its content.
     * 0, 0 (the usual case) for none. A GPS port layer re-centres to keep
     * its conversion accurate (see nmea.h). */
    int32_t recentre_x, recentre_y;
} tl_frame_t;

/* ------------------------------------------------------------------------ */
/* Configuration                                                            */
/* ------------------------------------------------------------------------ */

typedef struct {
    /* Camera: pinhole intrinsics in thousandths of a pixel, the image size
     * frames must have, and the mounting in the vehicle frame. Pitch is
     * positive looking down; roll is positive with the right side down. */
    uint16_t image_width, image_height;
    int32_t fx_milli, fy_milli, cx_milli, cy_milli;
    int32_t cam_forward_mm, cam_left_mm, cam_height_mm;
    uint16_t cam_pitch, cam_roll;               /* binary angles */

    /* Learning: a cell becomes (or merges into) a model once it holds at
     * least min_points labelled pixel samples (a point gives one per pixel
     * of its patch that learning samples, tl_point_t.patch) of which at
     * least purity_permille per mille carry one label. The default min_points is 73: the sample
     * size n = ceil(z^2 p (1 - p) / E^2) that estimates a label share of
     * p = 0.95 to within E = +-0.05 with 95% confidence (z = 1.96). */
    uint32_t min_points;
    uint16_t purity_permille;
    /* A qualified cell merges into the nearest model when their distance is
     * at most merge_distance (Q20), else it becomes a new model. */
    uint32_t merge_distance;

    /* Classification: a window takes the nearest model when the distance is
     * at most match_distance (Q20), else it is UNKNOWN. The model's obstacle
     * ratio decides OBSTACLE (>= obstacle_ratio_q16) or GROUND. */
    uint32_t match_distance;
    uint32_t obstacle_ratio_q16;
    /* Window edge in pixels, TL_MIN_WINDOW..TL_MAX_WINDOW; 0 (the default):
     * the edge that spans 0.1 radian (about 5.7 degrees) at the image
     * centre, fx / 10 rounded (16 px for a 320-wide 90 degree camera, 64 at
     * 1280), so a window covers the same angle at every resolution
     * (tl_config_window). */
    uint16_t window;
    int16_t horizon_margin_px;      /* rows classified above the horizon (default: all) */
    uint8_t remove_singletons;      /* 0 or 1 */
    uint8_t reserved0;

    /* Feature weights, 0..256 where 256 = 1.0 and 0 switches the feature
     * off (for ablation). Colour weighs both R/G and G/B. */
    uint16_t w_color, w_intensity, w_texture, w_contrast;

    /* Learning by experience, in points added to a model's counts. */
    uint32_t traverse_weight;       /* added to N_ground when a cell is driven over */
    uint32_t bump_weight;           /* added to N_obstacle on a bumper hit */
    int32_t footprint_length_mm, footprint_width_mm; /* centred on the pose */
    int32_t bumper_forward_mm;      /* bumper line ahead of the pose */
    int32_t ir_forward_mm;          /* where an IR bumper detects, ahead of the pose */

    /* Planner output: a cell whose obstacle ratio is at least
     * lethal_ratio_q16 is lethal (254). */
    uint32_t lethal_ratio_q16;
    int32_t max_range_mm;           /* windows project no farther than this */

    /* Geometric labeller (tl_label_points). Heights are above the local
     * ground: see the labeller's section at the end of this header. */
    int32_t label_obstacle_height_mm;   /* above the local ground: obstacle */
    int32_t label_min_height_mm;        /* above this in a tall cell: obstacle; below: no label */
    int32_t label_cell_spread_mm;       /* a cell this tall (max z - min z) is an obstacle cell */
    int32_t label_ground_radius_mm;     /* ground cells this near carry a cell that is not one (0: off) */
    int32_t label_ground_slope_permille; /* the steepest ground, mm of rise per m */
} tl_config_t;

/* Fill a config with the documented defaults (a 320 x 240 camera, 90 degree
 * horizontal field of view, 1.0 m high, pitched 10 degrees down). */
void tl_config_default(tl_config_t *cfg);

/* The classification window edge cfg means in pixels: cfg->window, or for 0
 * the automatic edge (round(fx / 10), within TL_MIN_WINDOW..TL_MAX_WINDOW
 * and the image). 0 for a NULL cfg. */
uint16_t tl_config_window(const tl_config_t *cfg);

/* Check a config. Returns TL_OK or TL_ERR_CONFIG; on error *field (when
 * field is not NULL) names the offending field, e.g. "window". */
int tl_config_check(const tl_config_t *cfg, const char **field);

/* ------------------------------------------------------------------------ */
/* Frame output                                                             */
/* ------------------------------------------------------------------------ */

typedef enum {
    TL_CLASS_UNKNOWN = 0,
    TL_CLASS_GROUND = 1,
    TL_CLASS_OBSTACLE = 2
} tl_class_t;

#define TL_NO_MODEL 0xFFFFu
#define TL_WIN_SMOOTHED 0x01u   /* class changed by singleton removal */
#define TL_WIN_PROJECTED 0x02u  /* the window reached the map through the ground plane */
/* At least half of the window lies above the horizon (no ray of its upper
 * half meets the ground plane) and it matched a ground model: it is
 * OBSTACLE, since under the flat-ground model most of what is seen there
 * stands higher than the camera (or is sky), and a window's class is that
 * of most of its pixels; obstacle_ratio stays the model's. */
#define TL_WIN_ABOVE_HORIZON 0x04u

typedef struct {
    uint8_t cls;                /* tl_class_t */
    uint8_t flags;              /* TL_WIN_* */
    uint16_t model;             /* nearest model, TL_NO_MODEL if none */
    uint32_t obstacle_ratio;    /* Q16 of the model (cost direction: 0 good) */
    uint32_t distance;          /* Q20 distance to the nearest model */
} tl_window_t;

/* nav2 costmap values. */
#define TL_COST_FREE 0u
#define TL_COST_MAX_NONLETHAL 252u
#define TL_COST_LETHAL 254u
#define TL_COST_UNKNOWN 255u

typedef struct {
    uint32_t frame;             /* 0-based index of this step */
    uint64_t t_ns;

    /* Classification: a grid of win_cols x win_rows windows of `window`
     * pixels over the image_width x image_height frame; row 0 is the top
     * row, whose top pixel row is win_top. Columns tile the image from the
     * left and rows from the bottom; where the width (or the height from
     * win_top down) is not a whole number of windows, the last column is
     * placed against the right edge and the top row at win_top, each
     * overlapping its neighbour, so that every pixel from win_top down lies
     * in a window (tl_window_origin, tl_window_at). */
    uint16_t window, win_cols, win_rows, win_top;
    uint16_t image_width, image_height;
    tl_window_t windows[TL_MAX_WINDOWS];

    /* Planner cost grid: TL_MAP_SIZE x TL_MAP_SIZE nav2 values, row-major,
     * row 0 the southernmost, column 0 the westernmost (as nav_msgs/
     * OccupancyGrid). origin is the world position of the south-west corner
     * of cell (0, 0). */
    int32_t origin_x_mm, origin_y_mm;
    uint8_t cost[TL_MAP_CELLS];
    /* How sure each cell of the cost grid is, 0..100, in the same layout.
     * A cell fuses every frame that classified it (the cost is from its
     * obstacle ratio averaged over about the last 4 such frames, so one
     * contrary frame does not undo three that agree); confidence is
     * 100 * |2 F - 1| * min(frames, 4) / 4 for the fused ratio F over the
     * frames it comes from: 0 where nothing was classified or the frames
     * disagree evenly, 25 for one frame of a pure model, 100 for four or
     * more that agree, and for bumped cells. */
    uint8_t confidence[TL_MAP_CELLS];

    /* What happened in this step. */
    uint32_t points_used;
    uint32_t points_unlabelled;
    uint32_t points_off_image;
    uint32_t points_off_map;
    uint16_t n_models;
    uint16_t models_created;
    uint16_t models_merged;
    uint16_t models_evicted;
    uint16_t cells_traversed;
    uint16_t bumps_applied;
    uint8_t map_cleared;        /* 1 when the pose jumped farther than the map */
    uint8_t reserved[3];
} tl_output_t;

/* The top-left pixel of window i (row-major) of out's grid: column
 * min(c * window, image_width - window), row max(win_top, image_height -
 * (win_rows - r) * window). Both 0 for a NULL out or a window outside it. */
void tl_window_origin(const tl_output_t *out, uint32_t i, uint32_t *x0, uint32_t *y0);
/* The window pixel (x, y) is scored by: the grid's tiling (x / window from
 * the left, rows counted up from the bottom), the overlapping last column
 * and top row taking what lies beyond the others. Its index, or -1 when
 * the pixel lies above win_top, outside the image or there is no grid. */
int32_t tl_window_at(const tl_output_t *out, uint32_t x, uint32_t y);

/* ------------------------------------------------------------------------ */
/* State (internal: fields may change between versions; use the functions)  */
/* ------------------------------------------------------------------------ */

/* A physical cell index (the smallest type that holds one). */
#if TL_MAP_SIZE <= 256
typedef uint16_t tl_cell_index_t;
#else
typedef uint32_t tl_cell_index_t;
#endif

/* One map cell, as tl_cell_at returns it (the state keeps these fields in
 * two arrays, tl_cell_acc_t and tl_cell_map_t, by who uses them). */
typedef struct {
    uint16_t hist[4][8];        /* R/G, G/B, intensity, LBP counts */
    uint32_t contrast_sum;      /* sum of per-pixel contrast (0..255 each) */
    uint16_t n_ground, n_obstacle;
    uint16_t model, model_gen;  /* model the cell's content last went to */
    uint16_t seen_model, seen_gen; /* model the classifier last saw here */
    uint32_t touched;           /* frame+1 of the last point (0 = never) */
    uint32_t seen;              /* frame+1 of the last classification */
    uint32_t seen_ratio;        /* Q16 obstacle ratio of the last frame that classified it */
    uint32_t fused_ratio;       /* Q16 obstacle ratio fused over those frames (the cost's) */
    uint8_t traversed;          /* driven over since it entered the map */
    uint8_t bumped;             /* a bumper hit here: lethal */
    uint8_t frames;             /* frames that classified it (saturates at 8) */
    uint8_t confidence;         /* 0..100, as tl_output_t.confidence */
} tl_cell_t;

/* The part of a cell that learning from points reads and writes (80 bytes,
 * so a point touches at most two cache lines of it). */
typedef struct {
    uint16_t hist[4][8];
    uint32_t contrast_sum;
    uint16_t n_ground, n_obstacle;
    uint32_t touched;
    uint16_t model, model_gen;
} tl_cell_acc_t;

/* The part that classification, experience and the cost map use (12 bytes:
 * the whole map's worth is 480 kB, so projecting windows stays in cache).
 * flags holds seen_ratio (bits 0..16: a Q16 ratio is at most 65536), then
 * traversed (bit 17) and bumped (bit 18), then the evidence of the frames
 * before `seen`: their fused ratio in 1/255 (bits 19..26) and their number,
 * up to 7 (bits 27..29) (src/classify/tl_fuse.c). */
typedef struct {
    uint32_t seen;
    uint32_t flags;
    uint16_t seen_model, seen_gen;
} tl_cell_map_t;

/* A learned appearance model. */
typedef struct {
    uint32_t hist[4][8];
    uint32_t contrast_sum;
    uint32_t n_points;          /* points in hist (each point counts once per histogram) */
    uint32_t n_ground, n_obstacle;
    uint32_t obstacle_ratio;    /* Q16: N_obstacle / (N_ground + N_obstacle) */
    uint32_t last_used;         /* frame+1 it was last created, merged, matched or updated */
    uint16_t gen;               /* bumped each time the slot is reused */
    uint8_t used;
    uint8_t reserved;
    uint16_t vec[33];           /* normalised features (Q10): 32 bins then contrast */
    uint16_t reserved2;
} tl_model_t;

/* Stage hook for profiling: called with the stage that is about to start
 * and with TL_STAGE_DONE at the end. The core never reads a clock; a tool
 * that wants timings installs one of these. Not part of the digest. */
typedef enum {
    TL_STAGE_SCROLL = 0,
    TL_STAGE_LEARN,
    TL_STAGE_EXPERIENCE,
    TL_STAGE_FEATURES,          /* window histograms (once per window row) */
    TL_STAGE_MATCH,             /* nearest-model search of a window row */
    TL_STAGE_SMOOTH,
    TL_STAGE_PROJECT,
    TL_STAGE_OUTPUT,
    TL_STAGE_DONE,
    TL_STAGE_COUNT
} tl_stage_t;
typedef void (*tl_stage_hook_t)(void *ctx, tl_stage_t stage);

typedef struct {
    /* ---- internal ---- */
    uint32_t magic;
    tl_config_t cfg;            /* a copy: the digest and replay need its bits */
    uint32_t frame;             /* frames stepped */
    uint64_t last_t_ns;

    /* The map is a torus: world cell (cx, cy) lives at index
     * (cx mod N, cy mod N), so scrolling never moves memory. */
    int32_t vcell_x, vcell_y;   /* world cell of the vehicle */
    uint8_t map_valid;
    uint8_t reserved[3];
    tl_cell_acc_t cell_acc[TL_MAP_CELLS];
    tl_cell_map_t cell_map[TL_MAP_CELLS];

    tl_model_t models[TL_MAX_MODELS];
    uint16_t n_models;
    /* Each used model's vector again, in the order the nearest-model search
     * sums it (src/learn/tl_search.c); derived, not digested. */
    uint16_t search_vec[TL_MAX_MODELS][TL_SEARCH_LEN];

    /* Derived from the config at tl_init (not digested): the window edge
     * (tl_config_window) and the window grid. */
    uint16_t win_edge;
    uint16_t win_cols, win_rows, win_top;
    /* Per window column, how many window rows from the top lie at least
     * half above the horizon (tl_ground_init): no ray of their upper half
     * meets the ground plane. */
    uint16_t win_above[TL_MAX_WIN_COLS];
    /* Bins doubled in chroma_bin and int_lbp_bin: byte offsets of uint16_t
     * counts (tl_count_at in src/tl_internal.h). */
    uint8_t chroma_bin[256 * 256];  /* a | b << 8 -> 2 * bin of a/b */
    uint8_t lbp_bin[256];
    uint8_t int_lbp_bin[8 * 256];   /* ibin << 8 | code -> 2 * (ibin * 8 + lbp_bin[code]) */
    /* Where the samples of each window meet the ground (src/classify/
     * tl_ground.c), for the first ground_cached windows; any others are
     * computed per frame. */
    uint16_t ground_cached;
    int16_t ground_fwd_cm[TL_GROUND_CACHE_WINDOWS][TL_PROJ_SAMPLES * TL_PROJ_SAMPLES];
    int16_t ground_left_cm[TL_GROUND_CACHE_WINDOWS][TL_PROJ_SAMPLES * TL_PROJ_SAMPLES];

    /* Per-frame scratch of the classifier (not digested): the intensity of
     * three image rows (padded: each end repeats the edge pixel), one row of
     * keys (each pixel's LBP code and intensity bin), the 3 x 3 contrast of
     * each column summed over the window row, and the
     * histograms of the window row being filled. */
    uint8_t luma_ring[3][TL_MAX_IMAGE_W + 2];
    uint8_t row_key[2 * TL_MAX_IMAGE_W]; /* per pixel: LBP code, intensity >> 5 */
    uint16_t col_contrast[TL_MAX_IMAGE_W];
    /* Counts of the window row being filled, two copies (even and odd
     * columns): 64 joint (R/G, G/B) bins, then 64 joint (intensity, LBP). */
    uint16_t win_acc[2][TL_MAX_WIN_COLS][128];
    uint16_t win_hist[TL_MAX_WIN_COLS][32];
    uint32_t win_contrast[TL_MAX_WIN_COLS];
    /* Planner cost of each physical cell, kept up to date wherever a cell's
     * bumped, seen or seen_ratio changes, so the output is a copy. */
    uint8_t cell_cost[TL_MAP_CELLS];
    uint8_t cell_conf[TL_MAP_CELLS];    /* and its confidence, the same way */
    /* The cells this frame's points went to, in the order of their first
     * point (the order cells become models in). */
    tl_cell_index_t touched_list[TL_MAP_CELLS];
    uint32_t n_touched;

    tl_stage_hook_t hook;
    void *hook_ctx;
} tl_state_t;

/* ------------------------------------------------------------------------ */
/* API                                                                      */
/* ------------------------------------------------------------------------ */

/* Validate cfg, copy it into st and reset st to an empty map with no
 * models. Returns TL_OK, TL_ERR_NULL or TL_ERR_CONFIG. */
int tl_init(tl_state_t *st, const tl_config_t *cfg);

/* Process one frame: scroll the map to the pose, learn from the labelled
 * points, apply driving and bumper experience, classify the image, remove
 * singletons (if configured), project to the map and write the planner
 * output. The frame is validated before anything changes: on an error the
 * state is untouched and out is unspecified. */
int tl_step(tl_state_t *st, const tl_frame_t *frame, tl_output_t *out);

/* Install (or clear, with NULL) a stage hook. */
void tl_set_stage_hook(tl_state_t *st, tl_stage_hook_t hook, void *ctx);

/* 64-bit digests over a canonical little-endian serialisation of every
 * field, so padding, layout and byte order never matter. The state digest
 * (XXH64, src/tl_digest.c documents the bytes) covers the config, the map
 * and the models, not derived tables or scratch; it reads the whole state
 * (a few MB), so call it only when a digest is wanted. The output digest
 * (FNV-1a, src/tl_output_digest.c) covers every field of the output. */
uint64_t tl_state_digest(const tl_state_t *st);
uint64_t tl_output_digest(const tl_output_t *out);

/* Integer trigonometry on binary angles, Q16 (65536 = 1.0), exact to
 * within 1 unit and identical on every platform. Tools that need
 * deterministic geometry (the simulator) use these instead of libm. */
int32_t tl_sin_q16(uint16_t angle);
int32_t tl_cos_q16(uint16_t angle);
/* Binary angle of the vector (x, y), 0 along +x, CCW, within 2 units; 0 for
 * (0, 0). */
uint16_t tl_atan2(int32_t y, int32_t x);

/* Read-only views for tools. */
uint16_t tl_model_count(const tl_state_t *st);
const tl_model_t *tl_model_get(const tl_state_t *st, uint16_t id); /* NULL if unused */
/* The cell holding world point (x, y): copied to *out, returning 1, or 0
 * (and *out untouched) if the point lies outside the map. */
int tl_cell_at(const tl_state_t *st, int32_t x_mm, int32_t y_mm, tl_cell_t *out);

/* ------------------------------------------------------------------------ */
/* Model sets: saving and restoring what was learned (src/learn/tl_model_io.c) */
/* ------------------------------------------------------------------------ */

/* A model set is a versioned, documented little-endian byte format (see
 * tl_model_io.c) of every model slot's counts, with a CRC-32: the same
 * bytes on every architecture, independent of the in-memory layout. It
 * holds the models only, not the map or the frame count. */
#define TL_MODELS_FORMAT_VERSION 1u

/* What tl_models_check / tl_models_load found (also on failure, as far as
 * it got), so a caller can say exactly why a set was refused. */
typedef struct {
    uint32_t version;           /* format version in the set */
    uint32_t slots;             /* TL_MAX_MODELS of the build that saved it */
    uint32_t hists, bins;       /* feature layout (4 x 8 here) */
    uint32_t fingerprint;       /* feature fingerprint of the saving build */
    uint32_t fingerprint_here;  /* this build's (when a state was given) */
    uint32_t n_models;          /* models in use */
    size_t bytes;               /* size the set says it has */
    uint32_t crc_stored, crc_computed;
    uint32_t bad_slot;          /* first slot found bad, 0xFFFFFFFF if none */
} tl_models_info_t;

/* Bytes tl_models_save needs for st's models (at most
 * 44 + TL_MAX_MODELS * 151). 0 for NULL. */
size_t tl_models_size(const tl_state_t *st);
/* Serialise st's model table into buf. TL_OK with *len the size written;
 * TL_ERR_BUFFER (with *len the size needed) when cap is too small;
 * TL_ERR_NULL, TL_ERR_STATE. */
int tl_models_save(const tl_state_t *st, uint8_t *buf, size_t cap, size_t *len);
/* Validate a set without changing anything: magic, version, size, CRC,
 * capacity, feature layout, every slot; with st (initialised) also the
 * feature fingerprint. TL_OK or a TL_ERR_MODELS_* code (TL_ERR_NULL,
 * TL_ERR_STATE); info (may be NULL) says what was found. */
int tl_models_check(const tl_state_t *st, const uint8_t *buf, size_t len,
                    tl_models_info_t *info);
/* Replace st's model table with the set: every slot as saved (counts,
 * generation, last use; vectors and ratios recomputed), so the restored
 * table is the saved one bit for bit. st must be initialised and not have
 * stepped a frame yet (TL_ERR_STATE): a set is where a run starts. On any
 * error st is unchanged. */
int tl_models_load(tl_state_t *st, const uint8_t *buf, size_t len, tl_models_info_t *info);
/* This build's feature fingerprint (a CRC-32 of the features of a fixed
 * probe image; st initialised): sets with another one are refused. */
uint32_t tl_models_fingerprint(const tl_state_t *st);

/* ------------------------------------------------------------------------ */
/* Geometric obstacle labeller                                              */
/* ------------------------------------------------------------------------ */

/* For users without a stereo obstacle detector. The frame's points are
 * binned into cells (TL_CELL_MM, a grid of TL_MAP_SIZE centred on the pose);
 * a cell whose points span more than label_cell_spread_mm in height is tall.
 * Heights are measured from the local ground:
 *  - a cell that is not tall and whose lowest point is at most
 *    label_min_height_mm above the wheel plane (the pose's z) is a ground
 *    cell, and so, repeatedly, is a cell that is not tall next to a
 *    ground cell (one of the eight around it) whose lowest point is no more
 *    than label_ground_slope_permille times their distance above that
 *    cell's: ground that rises gently stays ground however high it climbs,
 *    a step stops it. A ground cell's ground is its lowest point;
 *  - any other cell stands on the mean lowest point of the ground cells
 *    within label_ground_radius_mm (a trunk, bush or tree line on a slope,
 *    the side of a vehicle whose base is hidden), or on the wheel plane where
 *    there is none (no points near). label_ground_radius_mm = 0: the wheel
 *    plane everywhere.
 * A point is OBSTACLE when it is more than label_obstacle_height_mm above
 * its cell's ground, or more than label_min_height_mm above it in a tall
 * cell (crowns and overhangs above ground points are obstacles, the ground
 * points below them stay GROUND). In a tall cell that is mostly obstacle
 * (more of its points above label_min_height_mm than not) and whose lowest
 * point above label_min_height_mm is at most label_obstacle_height_mm above
 * the ground (an obstacle standing there, not one overhanging), the points
 * no higher than label_min_height_mm are NONE (no label): the obstacle's
 * foot and the ground beside it share the cell and the height, and a GROUND
 * label there kept the cells of an upright obstacle short of
 * purity_permille, so they never became models. Every other point is
 * GROUND. A point
 * outside the grid is labelled by its height above the wheel plane alone.
 * Integer only, deterministic; the per-cell scratch is the caller-owned
 * tl_labeler_t (tl_labeler_init once). */
typedef struct {
    int16_t zmin_cm[TL_MAP_CELLS];
    int16_t zmax_cm[TL_MAP_CELLS];
    int16_t ground_cm[TL_MAP_CELLS];    /* local ground, once per cell and call */
    int16_t body_cm[TL_MAP_CELLS];      /* lowest point above label_min_height_mm over it */
    uint16_t n_body[TL_MAP_CELLS];      /* points above label_min_height_mm (saturating) */
    uint16_t n_low[TL_MAP_CELLS];       /* points not above it (saturating) */
    uint32_t stamp[TL_MAP_CELLS];       /* == calls: the cell has points this call */
    uint32_t astamp[TL_MAP_CELLS];      /* == calls: a ground cell this call */
    uint32_t gstamp[TL_MAP_CELLS];      /* == calls: ground_cm is this call's */
    uint32_t queue[TL_MAP_CELLS];       /* ground cells still to grow from */
    uint32_t n_queued;
    uint32_t calls;
} tl_labeler_t;

void tl_labeler_init(tl_labeler_t *lab);
int tl_label_points(tl_labeler_t *lab, const tl_config_t *cfg, const tl_pose_t *pose,
                    tl_point_t *points, uint32_t n_points);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_CORE_H */
