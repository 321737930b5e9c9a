/*
 * travlearn port layer, import part (port/import/): the dataset importer's
 * building blocks (camera_info YAML, camera mounting, depth back-projection,
 * the ground-plane fit) and the two importers (a folder, a ROS 2 bag) that
 * `travlearn import` drives. Pose tracks and CAN input come from vehicle.h.
 *
 * All floating point lives here, in the port layer; what leaves it for the
 * core and the log is integers (mm, milli-pixels, binary angles). Anything
 * that ends up in a log avoids libm's transcendental functions: angles come
 * from tl_atan2 (core.h) on scaled integers and rotations use tl_sin_q16 /
 * tl_cos_q16, so the output bits are the same on every machine. Only +, -,
 * *, / and sqrt on doubles are used, which IEEE 754 makes exact (the build
 * has -ffp-contract=off).
 *
 * Messages: functions that take (msg, msg_len) fill msg with a description
 * on error. On TL_OK, a non-empty msg is a warning the caller should print.
 */
#ifndef TRAVLEARN_IMPORT_H
#define TRAVLEARN_IMPORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "travlearn/core.h"
#include "travlearn/image.h"
#include "travlearn/log.h"
#include "travlearn/port.h"
#include "travlearn/nmea.h"    /* GPS/INS poses */
#include "travlearn/vehicle.h" /* pose tracks, CAN */

#ifdef __cplusplus
extern "C" {
#endif

/* ---- camera_info YAML (camera_info.c) ---------------------------------- */

/* What a ROS camera_info file gives. Accepted keys (others are ignored):
 * image_width / width, image_height / height, camera_matrix.data / K / k
 * (3x3 row-major), distortion_model, distortion_coefficients.data / D / d,
 * projection_matrix.data / P / p. */
typedef struct {
    uint32_t width, height;
    double fx, fy, cx, cy;      /* pixels, from K */
    double skew;                /* K[1]: the core's pinhole has none */
    char distortion_model[32];
    uint32_t n_distortion;      /* coefficients given */
    int distortion_nonzero;     /* any of them non-zero (they are ignored) */
} tl_camera_info_t;

/* Parse YAML text (a tolerant subset: block mappings by indentation, flow
 * [..] lists over several lines, block "- x" lists, {..} flow mappings one
 * level deep, comments, quoted scalars, %/---/!! lines and tags ignored).
 * `origin` names the text in messages ("cam.yaml:7: camera_matrix.data:
 * expected 9 numbers, found 6"). On TL_OK, msg holds notes (distortion or
 * skew ignored) or is empty. */
int tl_camera_info_parse(const char *text, size_t len, const char *origin, tl_camera_info_t *ci,
                         char *msg, size_t msg_len);
int tl_camera_info_read(const char *path, tl_camera_info_t *ci, char *msg, size_t msg_len);
/* Put intrinsics and image size into a config (milli-pixels, rounded).
 * cx and cy gain half a pixel: ROS puts pixel centres at whole numbers, the
 * core at u + 0.5 (see tl_ground.c), so this keeps every pixel's ray.
 * TL_ERR_IMAGE_CAPACITY beyond TL_MAX_IMAGE_*, TL_ERR_INPUT when the
 * values do not fit the config. */
int tl_camera_info_to_config(const tl_camera_info_t *ci, tl_config_t *cfg, char *msg,
                             size_t msg_len);

/* ---- camera mounting (depth_points.c) ---------------------------------- */

/* The camera in the vehicle frame (x forward, y left, z up, origin on the
 * wheel plane), as tl_config_t holds it. Pitch positive looking down, roll
 * positive with the right side down. */
typedef struct {
    int32_t forward_mm, left_mm, height_mm;
    uint16_t pitch, roll;
} tl_mount_t;

/* "height=1.2,pitch=10,roll=0[,forward=0.3,left=0]": metres and degrees;
 * height is required, the rest default to 0. */
int tl_mount_parse(const char *spec, tl_mount_t *m, char *msg, size_t msg_len);
/* A camera-to-vehicle transform (the pose of the camera body frame,
 * x forward / y left / z up, in the vehicle frame; metres):
 *   7 numbers "x,y,z,qx,qy,qz,qw"  (tf2 static_transform_publisher order)
 *  12 numbers  3x4 row-major [R | t]
 *  16 numbers  4x4 row-major homogeneous (last row 0,0,0,1)
 * The core models a forward-looking camera: a yaw above 5 degrees is an
 * error, above 0.5 a warning (in msg). */
int tl_transform_parse(const char *spec, tl_mount_t *m, char *msg, size_t msg_len);
void tl_mount_to_config(const tl_mount_t *m, tl_config_t *cfg);

/* ---- depth back-projection (depth_points.c) ---------------------------- */

typedef enum { TL_DEPTH_U16 = 0, TL_DEPTH_F32 = 1 } tl_depth_kind_t;

/* A depth image registered to the colour image: z-depth along the optical
 * axis (not the ray length). U16: raw / units_per_metre metres (256 KITTI,
 * 1000 millimetres), 0 = no depth. F32: metres; 0, negative, NaN and
 * infinity = no depth. */
typedef struct {
    uint32_t width, height;
    uint32_t stride;            /* bytes between rows */
    uint8_t kind;               /* tl_depth_kind_t */
    uint8_t big_endian;         /* samples stored big endian (ROS is_bigendian) */
    const uint8_t *data;
    double units_per_metre;     /* U16 only */
} tl_depth_view_t;

/* Which pixels become points. */
typedef struct {
    uint32_t step;              /* every step-th column and row; 0: each
                                   frame's tl_depth_auto_step */
    double min_depth_m;         /* closer is ignored (0: keep all) */
    double max_depth_m;         /* farther is ignored (0: no limit) */
} tl_depth_opts_t;

/* The default step follows the density of the range data, frame by frame:
 * the smallest step that keeps at most TL_DEPTH_AUTO_BUDGET of the frame's
 * valid depth pixels (within opts' depth range). Dense stereo keeps about
 * as many points as every pixel of a 320 x 240 image (step 1 at 320x240, 2
 * at 640x480, 4 at 1280x720), which the learner's cells need out to a few
 * metres without making high-resolution logs huge; sparse lidar (a few per
 * cent of the pixels) keeps every return, since each one is a measurement
 * a fixed step would throw away. */
#define TL_DEPTH_AUTO_BUDGET 76800u
uint32_t tl_depth_auto_step(const tl_depth_view_t *d, const tl_depth_opts_t *o);
/* Depth beyond this is treated as invalid whatever the options say: it
 * keeps every coordinate far inside int32 millimetres. */
#define TL_DEPTH_HARD_MAX_M 1000.0
/* The largest depth scale (units per metre) the folder importer accepts:
 * micrometres. */
#define TL_DEPTH_SCALE_MAX 1e6

void tl_depth_opts_default(tl_depth_opts_t *o);
/* Depth in metres at (u, v), or 0 if there is none. */
double tl_depth_at(const tl_depth_view_t *d, uint32_t u, uint32_t v);
/* The most points tl_depth_to_points can make from a w x h image. */
uint32_t tl_depth_max_points(uint32_t w, uint32_t h, uint32_t step);
/* Back-project the sampled pixels with the config's intrinsics (fx_milli...)
 * and mounting (cam_*) and place them in the world under pose (ENU mm).
 * Points are in row-major pixel order, unlabelled (TL_LABEL_NONE). Then,
 * when lab is not NULL, labels them with tl_label_points. *n gets the
 * count. TL_ERR_IMAGE_SIZE if the depth size differs from the config's. */
int tl_depth_to_points(const tl_depth_view_t *d, const tl_config_t *cfg, const tl_pose_t *pose,
                       const tl_depth_opts_t *opts, tl_labeler_t *lab, tl_point_t *pts,
                       uint32_t max_pts, uint32_t *n, char *msg, size_t msg_len);

/* Label count points with lab (tl_label_points; nothing when lab is NULL),
 * msg naming a failure, and give each the patch it stands for
 * (tl_import_patch): the last step of both importers' points. */
int tl_import_label(tl_labeler_t *lab, const tl_config_t *cfg, const tl_pose_t *pose,
                    tl_point_t *pts, uint32_t count, char *msg, size_t msg_len);
/* The image each point stands for (tl_point_t.patch): the mean spacing of
 * the points over the image rows they span, sqrt(width x rows / count)
 * rounded, within 1..255 (a depth image read every s-th pixel, all valid:
 * s; sparse lidar: the spacing of its returns). Returns the patch set. */
uint32_t tl_import_patch(uint32_t width, tl_point_t *pts, uint32_t count);
/* A point of the camera's optical frame (millimetres) in the world: through
 * the config's mount and the pose, as tl_depth_to_points places each pixel
 * (the sines and cosines set up once per frame). */
typedef struct {
    double sp, cp, sr, cr, sh, ch;
    int32_t fwd, left, height;
    tl_pose_t pose;
} tl_cam_world_t;
void tl_cam_world_init(tl_cam_world_t *xf, const tl_config_t *cfg, const tl_pose_t *pose);
/* (ox, oy, zmm): x right, y down, z forward. pt gets the world position,
 * label TL_LABEL_NONE, u = v = 0 (the caller sets the pixel). */
void tl_cam_world_point(const tl_cam_world_t *xf, double ox, double oy, double zmm,
                        tl_point_t *pt);

/* ---- point clouds (cloud_points.c) ------------------------------------- */

/* A rigid transform: p' = R p + t (R row-major, t in metres). As the pose
 * of a source frame in a target frame, it takes the source's points to the
 * target's (tf2's lookupTransform(target, source)). */
typedef struct {
    double r[9];
    double t[3];
} tl_rigid_t;

void tl_rigid_identity(tl_rigid_t *x);
/* From a translation and a quaternion (x, y, z, w), normalised first;
 * TL_ERR_INPUT when the quaternion is zero or not finite. */
int tl_rigid_from_quat(tl_rigid_t *x, const double t[3], const double q[4]);
/* out = a after b (p' = a(b(p))); out may be a or b. */
void tl_rigid_compose(const tl_rigid_t *a, const tl_rigid_t *b, tl_rigid_t *out);
void tl_rigid_invert(const tl_rigid_t *a, tl_rigid_t *out);
/* "x y z qx qy qz qw" (tf2 static_transform_publisher order), or a 3x4 /
 * 4x4 row-major matrix, as --transform takes; what names the option in
 * messages. The rotation must be a rotation (orthonormal, det +1). */
int tl_rigid_parse(const char *spec, const char *what, tl_rigid_t *x, char *msg, size_t msg_len);
/* The numbers of such a spec (7, 12 or 16 of them; a 4x4 must end 0 0 0 1):
 * shared by tl_rigid_parse and tl_transform_parse (depth_points.c). */
int tl_transform_numbers(const char *spec, const char *what, double v[16], int *count,
                         char *msg, size_t msg_len);

/* Points in the camera's optical frame (x right, y down, z forward; metres;
 * n triples in xyz), e.g. a lidar or stereo cloud moved into it: each one
 * in front of the camera (z within opts' min and max depth) whose pinhole
 * projection (the config's intrinsics, the core's pixel convention) falls
 * in the image becomes a point with that pixel and its own position in the
 * world (tl_cam_world_point), in the cloud's order; the others are
 * dropped. Then, when lab is not NULL, labelled with tl_label_points.
 * TL_ERR_INPUT when more than max_pts points remain. */
int tl_cloud_to_points(const double *xyz, uint32_t n, const tl_config_t *cfg,
                       const tl_pose_t *pose, const tl_depth_opts_t *opts, tl_labeler_t *lab,
                       tl_point_t *pts, uint32_t max_pts, uint32_t *n_out, char *msg,
                       size_t msg_len);
/* The same points as a sparse depth image for tl_ground_fit: each pixel
 * the z (metres) of its nearest point, 0 where none; depth holds
 * image_width x image_height floats. */
void tl_cloud_depth_image(const double *xyz, uint32_t n, const tl_config_t *cfg, float *depth);

/* ---- ground-plane fit (ground_fit.c) ----------------------------------- */

typedef struct {
    uint32_t iterations;        /* RANSAC hypotheses (default 400) */
    double inlier_m;            /* distance to count as on the plane (0.04) */
    uint32_t max_samples;       /* points drawn from the images (20000) */
    uint64_t seed;              /* fixed PRNG seed: same input, same fit */
} tl_ground_fit_opts_t;

typedef struct {
    tl_mount_t mount;           /* height, pitch, roll (forward/left 0) */
    double height_m;            /* as fitted, before rounding */
    uint32_t n_samples, n_inliers;
    double rms_m;               /* inlier distance to the final plane */
} tl_ground_fit_t;

void tl_ground_fit_opts_default(tl_ground_fit_opts_t *o);
/* Fit the ground plane to the lower half of one or more depth images (the
 * same camera, so the same mounting) with the config's intrinsics: RANSAC
 * over 3-point hypotheses with a fixed-seed PRNG, then least-squares
 * refinement on the inliers. TL_ERR_INPUT with a message when no plausible
 * ground is found (too few points, too few inliers, a height or tilt a
 * ground vehicle's camera cannot have). Deterministic. */
int tl_ground_fit(const tl_depth_view_t *views, uint32_t n_views, const tl_config_t *cfg,
                  const tl_ground_fit_opts_t *opts, tl_ground_fit_t *out, char *msg,
                  size_t msg_len);

/* ---- resizing frames (resize.c, folder_read.c) ------------------------- */

/* Frames larger than the build's capacity (or larger than the user wants)
 * are made smaller before anything else sees them: the log, the ground fit
 * and the core only ever see the resized frame. All of it is integer
 * arithmetic, or + - * / on doubles, so the bits are the same everywhere.
 *
 * - Colour: area averaging. Output pixel x covers source columns
 *   [x W / w, (x + 1) W / w) (likewise rows); every source pixel adds its
 *   value weighted by its overlap, in exact integers, rounded to nearest.
 * - Depth: each source pixel goes to the output pixel that holds its centre
 *   (see tl_resize_pixel), and an output pixel keeps the nearest valid
 *   return among its source pixels. Depth is never interpolated across an
 *   edge and a sparse return is never lost.
 * - Intrinsics: fx' = fx w / W, and with ROS's whole-number pixel centres
 *   cx' = (cx + 0.5) w / W - 0.5 (likewise fy, cy with h / H).
 * - Pixel coordinates (ground truth labelled on the native images): pixel
 *   (x, y) becomes (floor((x + 0.5) w / W), floor((y + 0.5) h / H)), the
 *   output pixel holding its centre, the same mapping as the depth. */
typedef struct {
    uint32_t src_w, src_h;      /* native frames */
    uint32_t dst_w, dst_h;      /* what the log holds; 0 x 0 or the same size: no resize */
} tl_resize_t;

/* "WIDTHxHEIGHT" (each 16..65535). */
int tl_resize_parse(const char *spec, uint32_t *w, uint32_t *h, char *msg, size_t msg_len);
/* Plan a resize of src_w x src_h frames to want_w x want_h, or, when
 * want_w or want_h is 0, to the largest size within TL_MAX_IMAGE_W x
 * TL_MAX_IMAGE_H with the same aspect ratio (the frames' own size when they
 * fit: no resize). Errors: a size larger than the frames (frames are only
 * made smaller), below 16 x 16, or beyond the capacity. */
int tl_resize_plan(uint32_t src_w, uint32_t src_h, uint32_t want_w, uint32_t want_h,
                   tl_resize_t *r, char *msg, size_t msg_len);
/* Does r change the size? */
int tl_resize_active(const tl_resize_t *r);
/* Scale intrinsics and size (no change when r is not active). */
void tl_resize_camera_info(const tl_resize_t *r, tl_camera_info_t *ci);
/* A native pixel's coordinates in the resized frame. */
void tl_resize_pixel(const tl_resize_t *r, uint32_t x, uint32_t y, uint32_t *ox, uint32_t *oy);
/* RGB8 src (src_w x src_h) into dst (dst_w x dst_h). TL_OK, TL_ERR_NOMEM, or
 * TL_ERR_INPUT for an r tl_resize_plan would not make (a zero size, or
 * larger than the frames). tl_resize_depth refuses such an r too. */
int tl_resize_rgb(const tl_resize_t *r, const uint8_t *src, uint32_t src_stride, uint8_t *dst,
                  uint32_t dst_stride);
/* U16 depth src into dst (dst_w * dst_h native-endian samples); *out views
 * dst with src's scale. */
int tl_resize_depth(const tl_resize_t *r, const tl_depth_view_t *src, uint16_t *dst,
                    tl_depth_view_t *out, char *msg, size_t msg_len);

/* A frame's image files as the folder importer reads them (folder_read.c):
 * decoded at their native size, which must be r->src_w x r->src_h
 * (errors name the file and both sizes), then resized by r (r may be NULL
 * or inactive: the native size must then fit the build's capacity). The
 * result is owned by img (tl_img_free). Depth: U16 with units_per_metre
 * `scale`, *view describing img. */
int tl_import_read_color(const char *path, const tl_resize_t *r, tl_img_t *img, char *msg,
                         size_t msg_len);
int tl_import_read_depth(const char *path, double scale, const tl_resize_t *r, tl_img_t *img,
                         tl_depth_view_t *view, char *msg, size_t msg_len);

/* ---- the importers (import_folder.c, import_bag.c) --------------------- */

typedef struct {
    const char *out_path;       /* the log to write */
    tl_depth_opts_t depth;
    tl_pose_interp_t pose_interp;
    const tl_mount_t *mount;    /* NULL: fit the ground plane */
    tl_ground_fit_opts_t fit;
    const char *bumper_layout;  /* NULL: the default (see can.h) */
    FILE *info;                 /* progress and warnings; NULL = silent */
    int verbose;                /* also a line per frame written, on info */
} tl_import_common_t;

typedef struct {
    tl_import_common_t c;
    const char *dir;            /* DIR/color/, DIR/depth/ */
    const char *camera_info;    /* YAML path */
    double depth_scale;         /* units per metre, (0, TL_DEPTH_SCALE_MAX] */
    const char *poses_csv;      /* NULL: stationary (warning) */
    const char *nmea;           /* NMEA 0183 log for the poses instead of poses_csv: the
                                   fixes' UTC times on the frames' clock (see docs/import.md) */
    const char *candump;        /* NULL: no bumper events */
    double fps;                 /* frame rate when names are not times (0: 10) */
    double t0;                  /* time of the first frame then, seconds */
    /* Frame size in the log: 0 x 0 (the default) keeps the native size when
     * it fits the build's capacity and otherwise fits it (the same aspect
     * ratio, printed); else frames are resized to resize_w x resize_h (see
     * tl_resize_t). */
    uint32_t resize_w, resize_h;
} tl_import_folder_opts_t;

typedef struct {
    tl_import_common_t c;
    const char *bag;            /* the ROS 2 bag's .mcap file */
    const char *color_topic, *depth_topic, *info_topic, *pose_topic; /* NULL: by type */
    const char *can_topic;      /* can_msgs/msg/Frame bumper frames; NULL: by type */
    /* sensor_msgs/msg/PointCloud2 instead of depth images (lidar, stereo):
     * NULL: by type, when the bag has no depth image topic. */
    const char *cloud_topic;
    /* The pose of the cloud's frame in the camera's (the frame of its
     * CameraInfo, optical): NULL: from the bag's /tf_static. */
    const tl_rigid_t *cloud_transform;
    double max_dt;              /* depth/colour stamp difference allowed, s (0: 0.05) */
} tl_import_bag_opts_t;

typedef struct {
    uint32_t frames;
    uint64_t points, points_ground, points_obstacle;
    uint32_t warnings;
    uint32_t can_frames, bumps;
    int fitted;                 /* the mounting came from tl_ground_fit */
    int has_nmea;               /* poses came from an NMEA log: */
    tl_nmea_counts_t nmea;      /*   what became of its lines */
    uint32_t nmea_fixes;        /*   dated fixes with a position */
    uint32_t nmea_held;         /*   frames whose heading was held (none in the fix) */
    uint32_t nmea_recentres;    /*   re-centres of the ENU origin (in the frames' FrameInput) */
    uint32_t nmea_far;          /*   frames more than 1 s from the nearest fix */
    tl_ground_fit_t fit;
    tl_resize_t resize;         /* folder import: native and logged frame size */
    tl_config_t cfg;            /* as written to the log */
} tl_import_result_t;

void tl_import_common_default(tl_import_common_t *c);

/* ---- shared by the two importers (import_common.c) --------------------- */

/* The log being written: back-projects, labels and records each frame. */
typedef struct {
    tl_log_writer_t *w;
    const char *out_path;
    tl_labeler_t *lab;
    tl_point_t *pts;
    uint32_t max_pts;
    tl_config_t cfg;
    tl_depth_opts_t depth;
    tl_import_result_t *res;
    FILE *info;
    int verbose;                /* a line per frame on info */
    uint64_t last_t_ns;
    int32_t recentre_x, recentre_y; /* the next frame's re-centre (then cleared) */
} tl_import_sink_t;

/* The output policy's same-file check (port.h): c->out_path must not be
 * one of the n inputs (NULL entries skipped; roles name them in the
 * message, NULL: "input"). TL_ERR_INPUT with the message otherwise. */
int tl_import_check_out(const tl_import_common_t *c, const char *const *inputs,
                        const char *const *roles, size_t n, char *msg, size_t msg_len);
/* Check cfg (error naming the field), open the log at c->out_path (the
 * log writer's output policy: written beside it and renamed at the end). */
int tl_import_sink_open(tl_import_sink_t *s, const tl_import_common_t *c, const tl_config_t *cfg,
                        const char *source, tl_import_result_t *res, char *msg, size_t msg_len);
/* One frame: the image must have the config's size; depth is registered
 * to it. Times must increase. */
int tl_import_sink_frame(tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img,
                         const tl_depth_view_t *depth, const tl_pose_t *pose,
                         const tl_bump_t *bumps, uint32_t n_bumps, const tl_can_frame_t *can,
                         uint32_t n_can, char *msg, size_t msg_len);
/* The same with a cloud instead of depth: n points of the camera's optical
 * frame (metres) through tl_cloud_to_points. */
int tl_import_sink_cloud_frame(tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img,
                               const double *xyz, uint32_t n, const tl_pose_t *pose,
                               const tl_bump_t *bumps, uint32_t n_bumps,
                               const tl_can_frame_t *can, uint32_t n_can, char *msg,
                               size_t msg_len);
/* ok: finish the log and put it in place; !ok: abandon it (nothing is
 * left behind, the old file stays whole). */
int tl_import_sink_close(tl_import_sink_t *s, int ok, char *msg, size_t msg_len);
/* Print "warning: ..." to info (if any) and count it. */
void tl_import_warn(FILE *info, tl_import_result_t *res, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Print the ground fit the way both importers report it. */
void tl_import_print_fit(FILE *info, const tl_ground_fit_t *fit, const tl_ground_fit_opts_t *o);
int tl_import_folder(const tl_import_folder_opts_t *o, tl_import_result_t *res, char *msg,
                     size_t msg_len);
int tl_import_bag(const tl_import_bag_opts_t *o, tl_import_result_t *res, char *msg,
                  size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_IMPORT_H */
