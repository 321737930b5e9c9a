/*
 * Simulator internals shared by tools/sim/sim_*.c. Not an API: the world's
 * layout may change at any time; tools use sim_world.h.
 *
 * The files form layers: each may call only those below it (listed in its
 * header comment), never one above, so the file-level call graph has no
 * cycle (nm on the objects shows it):
 *   sim_world.c      creating a world, frames, tl_sim_render    calls all below
 *   sim_render.c     the image and the truth per pixel          noise, model, raycast
 *   sim_stereo.c     stereo range points                        noise
 *   sim_raycast.c    camera, pixel rays, hits, normals, culling noise, route
 *   sim_scenarios.c  scenes: layout and route of a world        noise, model, route
 *   sim_route.c      the vehicle: route, poses, wobble, bumpers noise, model
 *   sim_model.c      materials, obstacles, footprints, terrain  noise
 *   sim_noise.c      hashes, random numbers, noise, trig        nothing
 * (sim_args.c parses the command line and calls none of them.)
 *
 * Units: metres and seconds as IEEE doubles inside, headings in turns
 * (1.0 = one full turn, REP-103: 0 = east, counter-clockwise). Only
 * + - * / and sqrt are used on doubles; angles become binary angles for the
 * core's integer trigonometry.
 */
#ifndef TRAVLEARN_SIM_INTERNAL_H
#define TRAVLEARN_SIM_INTERNAL_H

#include <math.h>   /* sqrt only: exact under IEEE */

#include "sim_world.h"

/* Small vector helpers every layer may use (inline, so no file owns them). */
static inline double tl_sim_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double tl_sim_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* ---- noise and random numbers (sim_noise.c) ------------------------------ */
uint64_t tl_sim_mix64(uint64_t x);
uint64_t tl_sim_hash(uint64_t seed, int64_t a, int64_t b, int64_t c);
double tl_sim_unit(uint64_t h);             /* [0, 1) from the top 53 bits */
double tl_sim_signed(uint64_t h);           /* [-1, 1) */
int64_t tl_sim_floor(double x);

typedef struct {
    uint64_t state;
} tl_sim_rng_t;
void tl_sim_rng_seed(tl_sim_rng_t *r, uint64_t seed, uint64_t stream);
uint64_t tl_sim_rng_u64(tl_sim_rng_t *r);
double tl_sim_rng_unit(tl_sim_rng_t *r);
double tl_sim_rng_range(tl_sim_rng_t *r, double lo, double hi);
double tl_sim_rng_gauss(tl_sim_rng_t *r);
/* An approximately standard normal number from one hash (Irwin-Hall of 4). */
double tl_sim_hash_gauss(uint64_t h);

/* Smooth value noise on a unit lattice, in [-1, 1]. */
double tl_sim_vnoise2(uint64_t seed, double x, double y);
double tl_sim_vnoise3(uint64_t seed, double x, double y, double z);
/* White noise, constant over each unit cell, in [-1, 1). */
double tl_sim_cell2(uint64_t seed, double x, double y);
double tl_sim_cell3(uint64_t seed, double x, double y, double z);

/* Trigonometry on turns through the core's tables. */
uint16_t tl_sim_bangle(double turns);
double tl_sim_sin(double turns);
double tl_sim_cos(double turns);
/* Heading (turns in [0, 1)) of the vector (x, y). */
double tl_sim_atan2_turns(double y, double x);
/* Wrap to [-0.5, 0.5). */
double tl_sim_wrap_half(double turns);

/* ---- materials ----------------------------------------------------------- */
typedef enum {
    TL_SIM_MAT_GRASS = 0,
    TL_SIM_MAT_DRY_GRASS,
    TL_SIM_MAT_DIRT,
    TL_SIM_MAT_GRAVEL,
    TL_SIM_MAT_MOWED,
    TL_SIM_MAT_LITTER,      /* forest floor */
    TL_SIM_MAT_BUSH,
    TL_SIM_MAT_TRUNK,
    TL_SIM_MAT_CANOPY,
    TL_SIM_MAT_FENCE,
    TL_SIM_MAT_METAL,       /* fence T-posts, metal posts */
    TL_SIM_MAT_WOOD,        /* wooden posts */
    TL_SIM_MAT_PVC,         /* white posts */
    TL_SIM_MAT_BARRIER,
    TL_SIM_MAT_COUNT
} tl_sim_mat_t;

/* Appearance of a material: a mean colour modulated by noise at several
 * scales. Fine scales fade out with distance (a pixel averages them), so
 * texture statistics change with range as they do in a camera. */
typedef struct {
    double rgb[3];          /* mean colour, 0..255 */
    double coarse_amp, coarse_scale;    /* brightness blotches (fraction, m) */
    double hue_amp, hue_scale;          /* chroma drift toward red or green */
    double fine_amp, fine_scale;        /* smooth fine texture */
    double speckle_amp, speckle_scale;  /* per-cell texture (blades, stones, leaves) */
    double stripe_amp, stripe_width;    /* mowing stripes (ground only) */
    double dark_frac;                   /* share of deep gaps (leaves), 0..1 */
    double xy_stretch, z_stretch;       /* texture scale multipliers: streaky bark, grain */
} tl_sim_material_t;

/* ---- terrain ------------------------------------------------------------- */
#define TL_SIM_MAX_PATH_POINTS 16
#define TL_SIM_MAX_PATHS 8
#define TL_SIM_MAX_PATCHES 16

typedef struct {
    double x[TL_SIM_MAX_PATH_POINTS], y[TL_SIM_MAX_PATH_POINTS];
    uint32_t n;
    double half_width;      /* m */
    double edge_noise;      /* m of ragged edge */
    uint8_t material;
    uint8_t verge_material; /* a band outside the edge, or TL_SIM_MAT_COUNT for none */
    double verge_width;
    double bx0, by0, bx1, by1;  /* bounding box with the reach (derived) */
} tl_sim_path_t;

typedef struct {
    double x, y, rx, ry;    /* ellipse (axis-aligned) */
    uint8_t material;
} tl_sim_patch_t;

typedef struct {
    uint8_t base, alt;      /* background material and patches of another */
    double alt_scale;       /* m, size of alt patches */
    double alt_threshold;   /* -1..1: higher means fewer alt patches */
    tl_sim_path_t paths[TL_SIM_MAX_PATHS];
    uint32_t n_paths;
    tl_sim_patch_t patches[TL_SIM_MAX_PATCHES];
    uint32_t n_patches;
} tl_sim_terrain_t;

/* ---- obstacles ----------------------------------------------------------- */
typedef enum {
    TL_SIM_OB_ELLIPSOID = 0,    /* bushes, canopies: centre, radii (r, r, rz) */
    TL_SIM_OB_CYLINDER,         /* trunks, posts: base centre, radius, height */
    TL_SIM_OB_FENCE,            /* mesh plane from (x, y) to (x1, y1), height */
    TL_SIM_OB_BOX               /* barrier: base centre, half length/width, height, yaw */
} tl_sim_ob_kind_t;

typedef struct {
    uint8_t kind;
    uint8_t material;
    uint8_t bumpable;       /* reaches bumper height (not a canopy) */
    uint8_t reserved;
    double x, y, z;         /* ellipsoid centre; cylinder/box base centre; fence start */
    double r, rz;           /* ellipsoid radii; cylinder radius (r) */
    double h;               /* cylinder, fence, box height */
    double x1, y1;          /* fence end */
    double hl, hw;          /* box half length (along yaw) and half width */
    double c, s;            /* box yaw cos/sin; fence unit direction */
    double len;             /* fence length */
    double tint[3];         /* per-instance colour factors */
    uint64_t tex_seed;
    /* Bounding vertical cylinder for culling and the footprint circle. */
    double bx, by, br, bz0, bz1;
} tl_sim_obstacle_t;

/* ---- route --------------------------------------------------------------- */
typedef enum {
    TL_SIM_LEG_MOVE = 0,    /* straight, value = signed distance (m, < 0 reverses) */
    TL_SIM_LEG_TURN,        /* in place, value = signed angle (turns, > 0 left) */
    TL_SIM_LEG_ARC,         /* value = signed angle (turns), radius m */
    TL_SIM_LEG_WAIT         /* value = seconds */
} tl_sim_leg_kind_t;

#define TL_SIM_MAX_LEGS 96

typedef struct {
    uint8_t kind;
    double value, radius, speed;    /* speed m/s (MOVE, ARC) or turns/s (TURN) */
    double t0, dur;                 /* derived */
    double x0, y0, h0;              /* start pose (m, m, turns) */
} tl_sim_leg_t;

typedef struct {
    tl_sim_leg_t legs[TL_SIM_MAX_LEGS];
    uint32_t n;
    double x, y, h, t;              /* end pose and time while building */
    int overflow;
} tl_sim_route_t;

typedef struct {
    double x, y, h;                 /* m, m, turns */
    int moving;
} tl_sim_vpose_t;

void tl_sim_route_start(tl_sim_route_t *r, double x, double y, double h);
void tl_sim_route_move(tl_sim_route_t *r, double dist, double speed);
void tl_sim_route_turn(tl_sim_route_t *r, double turns, double rate);
void tl_sim_route_arc(tl_sim_route_t *r, double turns, double radius, double speed);
void tl_sim_route_wait(tl_sim_route_t *r, double seconds);
/* Turn toward (x, y) (skipped when already facing it) then drive there. */
void tl_sim_route_goto(tl_sim_route_t *r, double x, double y, double speed);
/* Turn in place to an absolute heading. */
void tl_sim_route_face(tl_sim_route_t *r, double heading);
void tl_sim_route_pose(const tl_sim_route_t *r, double t, tl_sim_vpose_t *out);
double tl_sim_route_duration(const tl_sim_route_t *r);

/* ---- light, sky, backdrop ------------------------------------------------ */
typedef struct {
    double sun[3];          /* unit vector toward the sun */
    double ambient, diffuse;
    double gain_amp, gain_period, gain_phase;   /* brightness drift */
    double tint_amp, tint_period, tint_phase;   /* colour temperature drift */
    double cloud_shadow, cloud_scale, wind_x, wind_y;
    double sky_horizon[3], sky_zenith[3], cloud_rgb[3], haze_rgb[3];
    double cloud_cover;     /* -1..1: more clouds as it rises */
    double haze_dist;       /* m */
} tl_sim_light_t;

typedef struct {
    double dist;            /* m from the camera */
    double base, amp;       /* height (m): base + amp * noise */
    double scale;           /* m of noise along the ring */
    double rgb[3];
    double gap;             /* noise below -gap leaves a gap, 1 = none */
} tl_sim_backdrop_t;

/* ---- the world ----------------------------------------------------------- */
#define TL_SIM_MAX_OBSTACLES 1024

struct tl_sim_world {
    uint32_t scenario;
    uint64_t seed;
    uint64_t wseed;         /* seed mixed with the scenario */
    tl_config_t cfg;
    uint32_t point_step, truth_margin;
    tl_sim_material_t mat[TL_SIM_MAT_COUNT];
    tl_sim_terrain_t terrain;
    tl_sim_obstacle_t *obs;
    uint32_t n_obs;
    tl_sim_route_t route;
    uint32_t route_frames;
    tl_sim_light_t light;
    tl_sim_backdrop_t backdrop;
    /* GPS/INS error model: drift = sum of three sines per axis. */
    double gps_amp[3][3], gps_period[3][3], gps_phase[3][3];   /* x, y (m), heading (turns) */
    double gps_white, heading_white;
    /* Unmodelled body wobble (rough ground), amplitude in turns. */
    double wobble_amp, wobble_period[2], wobble_phase[2];
    /* Stereo model. */
    double baseline, disp_sigma, outlier_rate, dropout_rate, flat_dropout_rate, flat_contrast;
};

/* ---- the world model (sim_model.c) --------------------------------------- */
/* The default palette of every material. */
void tl_sim_default_materials(tl_sim_material_t mat[TL_SIM_MAT_COUNT]);

/* Add an obstacle (computes its bounds); returns its index or -1 when full. */
int tl_sim_add_obstacle(tl_sim_world_t *w, const tl_sim_obstacle_t *ob);
tl_sim_obstacle_t tl_sim_make_bush(double x, double y, double r, double rz, uint8_t mat);
tl_sim_obstacle_t tl_sim_make_cylinder(double x, double y, double r, double h, uint8_t mat);
tl_sim_obstacle_t tl_sim_make_fence(double x0, double y0, double x1, double y1, double h);
tl_sim_obstacle_t tl_sim_make_box(double x, double y, double hl, double hw, double h,
                                  double yaw_turns, uint8_t mat);

/* 2D distance from segment (ax, ay)-(bx, by) to obstacle ob's footprint
 * (negative inside). */
double tl_sim_footprint_distance(const tl_sim_obstacle_t *ob, double ax, double ay, double bx,
                                 double by);
/* Derive the paths' bounding boxes (bx0..by1) once the paths are laid. */
void tl_sim_path_bounds(tl_sim_terrain_t *t);
/* Terrain query: ground material at (x, y), with the lateral offset from
 * the winning path's centre line (for mowing stripes). */
uint8_t tl_sim_ground_material(const tl_sim_world_t *w, double x, double y, double *lateral);

/* ---- scenes (sim_scenarios.c) -------------------------------------------- */
int tl_sim_scenario_find(const char *name);
/* Lay out scenario w->scenario (terrain, obstacles, route) on w's defaults. */
int tl_sim_scenario_build(tl_sim_world_t *w, char *msg, size_t msg_len);

/* Vehicle state at frame k (sim_route.c): true pose, recorded pose, body
 * wobble, bumps. */
void tl_sim_true_pose(const tl_sim_world_t *w, uint32_t k, tl_sim_vpose_t *out);
void tl_sim_recorded_pose(const tl_sim_world_t *w, uint32_t k, const tl_sim_vpose_t *truth,
                          tl_pose_t *out);
void tl_sim_wobble(const tl_sim_world_t *w, uint32_t k, double *pitch_turns, double *roll_turns);
uint8_t tl_sim_bumper_levels(const tl_sim_world_t *w, uint32_t k);
uint32_t tl_sim_bumps(const tl_sim_world_t *w, uint32_t k, tl_bump_t *out, uint32_t max);
tl_pose_t tl_sim_pose_to_core(const tl_sim_vpose_t *p);

/* ---- ray casting (sim_raycast.c), rendering (sim_render.c, sim_stereo.c) - */
/* Camera of one frame: position and world-frame axes, plus intrinsics. */
typedef struct {
    double pos[3];
    double right[3], down[3], fwd[3];
    double fx, fy, cx, cy;      /* pixels */
    uint32_t w, h;
} tl_sim_camera_t;

/* Surface ids in the depth buffer. */
#define TL_SIM_SURF_SKY 0u
#define TL_SIM_SURF_GROUND 1u
#define TL_SIM_SURF_BACKDROP 2u
#define TL_SIM_SURF_OBSTACLE 3u     /* + obstacle index */
#define TL_SIM_NO_FENCE 0xFFFFFFFFu

struct tl_sim_scratch {
    double *depth;          /* camera z of the opaque surface (m), 0 for sky */
    uint32_t *surf;         /* TL_SIM_SURF_* */
    double *fence_depth;    /* camera z of the nearest fence in front of it */
    double *fence_cover;    /* share of the pixel the mesh covers, 0..1 */
    uint32_t *fence_id;     /* obstacle index or TL_SIM_NO_FENCE */
    uint8_t *gray;          /* intensity of the final image */
    uint8_t *edge;          /* boundary mask for the truth margin */
    uint32_t *visible;      /* obstacle indices in view */
    int32_t *bbox;          /* 4 per visible obstacle: u0, v0, u1, v1 (inclusive) */
    tl_labeler_t *labeler;
    uint32_t max_obs;
};

#define TL_SIM_NEAR 0.05            /* m: nothing closer than this to the lens */
#define TL_SIM_FAR 1e30             /* "no hit" depth */

/* Build the camera of frame k (true pose and wobble). */
void tl_sim_frame_camera(const tl_sim_world_t *w, uint32_t k, tl_sim_camera_t *cam);
/* The camera at a vehicle pose, with extra pitch and roll (turns) on top of
 * the mounting. */
void tl_sim_camera_at(const tl_sim_world_t *w, const tl_sim_vpose_t *pose, double dpitch,
                      double droll, tl_sim_camera_t *cam);
/* Unnormalised ray of pixel (u, v) (camera z component 1). */
void tl_sim_pixel_ray(const tl_sim_camera_t *cam, double u, double v, double d[3]);
/* Ray o + t d against an opaque obstacle (not a fence): the ray parameter
 * t (camera depth for a pixel ray) of the first hit beyond TL_SIM_NEAR, or
 * -1 for none. */
double tl_sim_hit(const tl_sim_obstacle_t *ob, const double o[3], const double d[3]);
/* The same for a fence's plane within its rectangle; *cover gets the share
 * of a pixel of footprint foot_per_t * t that the mesh covers. */
double tl_sim_hit_fence(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
                        double foot_per_t, double *cover);
/* Unit outward normal of ob at q, the hit of ray o + t d (for shading). */
void tl_sim_normal(const tl_sim_obstacle_t *ob, const double o[3], const double d[3],
                   const double q[3], double n[3]);
/* Projected bounding box of ob (inclusive pixels, clipped to the image) in
 * box[4] = {u0, v0, u1, v1}; 0 when it cannot be seen. */
int tl_sim_bbox(const tl_sim_obstacle_t *ob, const tl_sim_camera_t *cam, int32_t box[4]);
void tl_sim_render_image(const tl_sim_world_t *w, uint32_t k, const tl_sim_camera_t *cam,
                         tl_sim_frame_t *f);
void tl_sim_render_truth(const tl_sim_world_t *w, tl_sim_frame_t *f);
int tl_sim_render_points(const tl_sim_world_t *w, uint32_t k, const tl_sim_camera_t *cam,
                         tl_sim_frame_t *f);

#endif /* TRAVLEARN_SIM_INTERNAL_H */
