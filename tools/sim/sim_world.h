/*
 * travlearn simulator: a deterministic, LAGR-like outdoor world.
 *
 * A world is built from (scenario, seed, image size): terrain (grass, dry
 * grass, dirt path, gravel, mowed path), obstacles with 3D extent (bushes,
 * tree trunks and canopies, orange plastic-mesh fences, a barrier, thin
 * posts), a sky, slowly drifting light, and a scripted route that a
 * differential-drive vehicle follows at 10 Hz. Frame k of a world is a pure
 * function of the world and k: rendering never depends on which frames were
 * rendered before, so tests, the demo and the evaluation can ask for any
 * frame in any order.
 *
 * Determinism: same (scenario, seed, size) and k give the same bytes on
 * every machine. The code uses integer hashing and IEEE double + - * / and
 * sqrt only (no libm transcendental functions; angles go through the core's
 * tl_sin_q16 / tl_cos_q16 / tl_atan2), and the build uses -ffp-contract=off.
 *
 * Camera: tl_sim_world_config() gives a tl_config_t (tl_config_default()
 * with the image size, a 90 degree horizontal field of view and the
 * mounting set) under exactly the core's pinhole convention: the ray of
 * pixel (u, v) passes through (u + 0.5, v + 0.5), camera axes x right,
 * y down, z forward, roll about the optical axis then pitch (down
 * positive). The core's flat-ground projection therefore agrees with the
 * renderer on the wheel plane z = 0.
 *
 * What a frame carries:
 *  - the RGB8 image the camera saw (true pose, with a small unmodelled
 *    body pitch/roll wobble, as on rough ground);
 *  - stereo range points on a subsampled pixel grid (every
 *    tl_sim_world_point_step() pixels): depth noise grows with range
 *    squared (disparity noise), outliers, holes where the image has no
 *    texture plus random dropouts, foreground fattening at depth edges,
 *    a mesh fence's depth wherever the mesh dominates the matching window
 *    (none where it is mixed with what lies behind), all measured over
 *    angles so that every resolution sees the same points, and
 *    nothing beyond TL_SIM_STEREO_MAX_RANGE_MM. Points are placed in ENU
 *    through the nominal mounting and the *recorded* pose (as a vehicle
 *    would), then labelled by the core's tl_label_points;
 *  - the recorded GPS/INS pose (true pose plus slow drift and jitter) and
 *    the true pose;
 *  - bumper events (edges) where the route meets an obstacle: physical when
 *    a third (left, centre, right) of the bumper line touches it, IR when
 *    it enters that third of the IR zone ahead (bumper_forward_mm to
 *    ir_forward_mm), and the contact levels behind them, as the bumper
 *    status CAN frame would carry them;
 *  - the scene truth per pixel: what the camera ray hits first (sky,
 *    ground, obstacle; a mesh fence counts as obstacle where its plane is,
 *    holes included) and the human-style truth label (sky is U, pixels
 *    within tl_sim_world_truth_margin() of an obstacle/ground boundary are
 *    U, else G or O).
 *
 * Memory: tools code, so the world and frames are heap-allocated; all
 * functions return negative codes on error and fill msg when given.
 */
#ifndef TRAVLEARN_SIM_WORLD_H
#define TRAVLEARN_SIM_WORLD_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"
#include "travlearn/log.h"   /* tl_can_frame_t */
#include "common/gt_csv.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TL_SIM_FRAME_PERIOD_NS 100000000ull   /* 10 Hz */
/* Time of frame 0 (2008-06-01T00:00:00Z, the LAGR era): fixed so that logs
 * are byte-identical. */
#define TL_SIM_T0_NS 1212278400000000000ull
#define TL_SIM_DEFAULT_WIDTH 320u
#define TL_SIM_DEFAULT_HEIGHT 240u
#define TL_SIM_MIN_WIDTH 32u
#define TL_SIM_MIN_HEIGHT 24u
#define TL_SIM_STEREO_MAX_RANGE_MM 10000
#define TL_SIM_MAX_BUMPS 6u
#define TL_SIM_DEFAULT_GT_POINTS 4u

/* Per-pixel scene class (what the camera ray hits first). */
typedef enum {
    TL_SIM_CLASS_SKY = 0,
    TL_SIM_CLASS_GROUND = 1,
    TL_SIM_CLASS_OBSTACLE = 2
} tl_sim_class_t;

/* Per-pixel truth label, as a careful human would give it. */
typedef enum {
    TL_SIM_TRUTH_UNKNOWN = 0,
    TL_SIM_TRUTH_GROUND = 1,
    TL_SIM_TRUTH_OBSTACLE = 2
} tl_sim_truth_t;

typedef struct tl_sim_world tl_sim_world_t;
typedef struct tl_sim_scratch tl_sim_scratch_t;

/* One rendered frame. Allocate with tl_sim_frame_alloc for a given world;
 * tl_sim_render fills every field. */
typedef struct {
    uint32_t index;             /* frame number k */
    uint64_t t_ns;              /* TL_SIM_T0_NS + k * TL_SIM_FRAME_PERIOD_NS */
    uint16_t width, height;
    uint8_t *rgb;               /* width * height * 3, rows packed */
    uint8_t *scene;             /* width * height tl_sim_class_t */
    uint8_t *truth;             /* width * height tl_sim_truth_t */
    tl_point_t *points;         /* n_points labelled stereo points */
    uint8_t *point_source;      /* n_points tl_sim_class_t: the surface each came from */
    uint32_t n_points, max_points;
    tl_pose_t pose;             /* recorded (GPS/INS) pose */
    tl_pose_t true_pose;
    tl_bump_t bumps[TL_SIM_MAX_BUMPS];
    uint32_t n_bumps;
    /* Bumper contact levels now: bit kind * 3 + side (tl_bump_kind_t,
     * tl_side_t), the byte of the default bumper status CAN frame. bumps
     * are its rising edges since frame index - 1. */
    uint8_t bumper_levels;
    tl_sim_scratch_t *scratch;  /* internal */
} tl_sim_frame_t;

/* Pixel counts of a frame's scene and truth. */
typedef struct {
    uint32_t total;
    uint32_t sky, ground, obstacle;             /* scene classes */
    uint32_t truth_ground, truth_obstacle;      /* truth labels */
    uint32_t truth_unknown;                     /* sky plus boundary margins */
} tl_sim_census_t;

/* ---- scenarios ---------------------------------------------------------- */
size_t tl_sim_scenario_count(void);
/* Name and one-line description of scenario i, NULL when i is out of range. */
const char *tl_sim_scenario_name(size_t i);
const char *tl_sim_scenario_summary(size_t i);

/* ---- worlds -------------------------------------------------------------- */
/* Build a world. Errors: TL_ERR_NULL, TL_ERR_INPUT (unknown scenario),
 * TL_ERR_IMAGE_CAPACITY (larger than TL_MAX_IMAGE_W x TL_MAX_IMAGE_H),
 * TL_ERR_IMAGE_SIZE (smaller than TL_SIM_MIN_WIDTH x TL_SIM_MIN_HEIGHT),
 * TL_ERR_CONFIG, TL_ERR_NOMEM; msg names the problem. */
int tl_sim_world_create(tl_sim_world_t **out, const char *scenario, uint64_t seed,
                        uint32_t width, uint32_t height, char *msg, size_t msg_len);
void tl_sim_world_free(tl_sim_world_t *w);

/* The camera (and labeller) config frames of this world must be run with. */
const tl_config_t *tl_sim_world_config(const tl_sim_world_t *w);
const char *tl_sim_world_scenario(const tl_sim_world_t *w);
uint64_t tl_sim_world_seed(const tl_sim_world_t *w);
/* Frames it takes to drive the whole route (the default run length). Frames
 * past the end show the vehicle parked at the goal. */
uint32_t tl_sim_world_route_frames(const tl_sim_world_t *w);
/* Pixel pitch of the stereo grid and the truth boundary margin in pixels. */
uint32_t tl_sim_world_point_step(const tl_sim_world_t *w);
uint32_t tl_sim_world_truth_margin(const tl_sim_world_t *w);

/* ---- frames -------------------------------------------------------------- */
int tl_sim_frame_alloc(const tl_sim_world_t *w, tl_sim_frame_t *f, char *msg, size_t msg_len);
void tl_sim_frame_free(tl_sim_frame_t *f);   /* safe on a zeroed or freed frame */

/* Render frame k of w into f (allocated for w). Pure in (w, k). */
int tl_sim_render(const tl_sim_world_t *w, uint32_t k, tl_sim_frame_t *f);

/* A core input view of f: image, points, recorded pose, bumps. Valid while
 * f is. */
void tl_sim_frame_input(const tl_sim_frame_t *f, tl_frame_t *out);

/* The bumper status CAN frame of f in the port layer's documented default
 * layout (standard id 0x0B0, dlc 1, byte 0 = bumper_levels, contact
 * levels): sent every frame, it decodes to exactly f's bumps. */
#define TL_SIM_BUMPER_CAN_ID 0x0B0u
void tl_sim_bumper_can(const tl_sim_frame_t *f, tl_can_frame_t *out);

/* Truth at pixel (u, v) of a rendered frame: a tl_sim_truth_t, or
 * TL_ERR_INPUT when (u, v) lies outside the image. */
int tl_sim_truth_at(const tl_sim_frame_t *f, uint32_t u, uint32_t v);
/* 'G', 'O' or 'U' for a tl_sim_truth_t ('U' for anything else). */
char tl_sim_truth_char(int truth);
void tl_sim_census(const tl_sim_frame_t *f, tl_sim_census_t *out);

/* The paper's ground-truth protocol for one rendered frame: n pixels drawn
 * uniformly (deterministic from the world's seed and f->index), each
 * labelled from the truth, and with probability noise_ppm / 1e6 replaced by
 * one of the two other labels (human disagreement). Labeler "sim". */
int tl_sim_gt_points(const tl_sim_world_t *w, const tl_sim_frame_t *f, uint32_t n,
                     uint32_t noise_ppm, tl_gt_point_t *out);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_SIM_WORLD_H */
