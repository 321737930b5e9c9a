/*
 * Internal interfaces of the ROS 2 bag importer (tl_import_bag). Not
 * installed. Calls go one way, from the top:
 *
 * import_bag.c  tl_import_bag: chooses the topics, pairs, fits the ground,
 *               runs the last pass into the log
 * bag_frames.c  the fit pass and the last pass: copies the images, writes
 *               each frame once its colour and depth images are held
 * bag_pair.c    each colour image with the depth image of the nearest
 *               stamp, each CAN frame with the first image at or after it
 * bag_topics.c  the read loop over the bag, the first pass that records
 *               every channel's stamps, camera info, poses and CAN frames,
 *               and the choice of a topic for each role
 * bag_cloud.c   PointCloud2 clouds into the camera's frame: the /tf_static
 *               tree of the bag, the transform from a cloud's frame to the
 *               camera's, the points of each cloud
 * bag_decode.c  CDR decoders of Image, CameraInfo, Odometry, PoseStamped,
 *               can_msgs Frame, PointCloud2 and TFMessage
 */
#ifndef TRAVLEARN_PORT_IMPORT_INTERNAL_H
#define TRAVLEARN_PORT_IMPORT_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "travlearn/cdr.h"
#include "travlearn/image.h"
#include "travlearn/import.h"
#include "travlearn/mcap.h"
#include "travlearn/vehicle.h"

#define TL_BAG_FIT_FRAMES 5u
#define TL_BAG_MAX_HELD_BYTES (2048ull * 1024u * 1024u)
#define TL_BAG_WARN_SHOWN 3u

/* A channel's message type (tl_bag_kind_of). */
enum {
    TL_BAG_KIND_OTHER = 0,
    TL_BAG_KIND_IMAGE,
    TL_BAG_KIND_INFO,
    TL_BAG_KIND_ODOM,
    TL_BAG_KIND_POSE_STAMPED,
    TL_BAG_KIND_CAN,
    TL_BAG_KIND_CLOUD,          /* sensor_msgs/msg/PointCloud2 */
    TL_BAG_KIND_TF              /* tf2_msgs/msg/TFMessage */
};
/* An image encoding's class (tl_bag_img_class_of). */
enum { TL_BAG_IMG_UNKNOWN = 0, TL_BAG_IMG_COLOR, TL_BAG_IMG_DEPTH, TL_BAG_IMG_OTHER };

/* ---- message decoding (bag_decode.c) -------------------------------------- */

/* A decoded sensor_msgs/msg/Image; data points into the message. */
typedef struct {
    uint64_t stamp;
    uint32_t width, height, step;
    char encoding[32];
    uint8_t big_endian;
    const uint8_t *data;
    uint32_t data_len;
} tl_bag_image_t;

/* TL_BAG_KIND_* of a schema name, TL_BAG_IMG_* of an image encoding. */
int tl_bag_kind_of(const char *type);
int tl_bag_img_class_of(const char *enc);
/* Each decoder returns TL_OK, or an error with why saying what is wrong.
 * Stamps are the header's (0 when unset); the pose and CAN decoders fall
 * back to log_time. */
int tl_bag_decode_image(const uint8_t *data, size_t len, tl_bag_image_t *im, char *why,
                        size_t why_len);
/* Check an image's layout for bpp bytes per pixel. */
int tl_bag_image_layout_ok(const tl_bag_image_t *im, uint32_t bpp, char *why, size_t why_len);
int tl_bag_decode_info(const uint8_t *data, size_t len, tl_camera_info_t *ci, char *why,
                       size_t why_len);
/* kind: TL_BAG_KIND_ODOM or TL_BAG_KIND_POSE_STAMPED. */
int tl_bag_decode_pose(const uint8_t *data, size_t len, int kind, uint64_t log_time,
                       tl_pose_sample_t *s, char *why, size_t why_len);
int tl_bag_decode_can(const uint8_t *data, size_t len, uint64_t log_time, tl_can_frame_t *f,
                      char *why, size_t why_len);
/* The header's frame_id of a stamped message (header first) into buf. */
int tl_bag_header_frame(const uint8_t *data, size_t len, char *buf, size_t cap);

/* A decoded sensor_msgs/msg/PointCloud2: where x, y and z are in each
 * point (FLOAT32 or FLOAT64); data points into the message. */
typedef struct {
    uint64_t stamp;
    uint32_t width, height, point_step, row_step;
    uint32_t offset[3];
    uint8_t datatype[3];        /* 7 FLOAT32, 8 FLOAT64 */
    uint8_t big_endian;
    const uint8_t *data;
    uint32_t data_len;
} tl_bag_cloud_t;
int tl_bag_decode_cloud(const uint8_t *data, size_t len, tl_bag_cloud_t *c, char *why,
                        size_t why_len);
/* Each transform of a tf2_msgs/msg/TFMessage: the pose of child in parent
 * (translation, quaternion x y z w). cb returns TL_OK to go on. */
typedef int (*tl_bag_tf_cb_t)(void *ctx, const char *parent, const char *child,
                              const double t[3], const double q[4]);
int tl_bag_decode_tf(const uint8_t *data, size_t len, tl_bag_tf_cb_t cb, void *ctx, char *why,
                     size_t why_len);

/* ---- the bag and its channels (bag_topics.c) ------------------------------ */

typedef struct {
    uint16_t id;
    char name[128];
} tl_bag_schema_t;

typedef struct {
    uint16_t id;
    char topic[256];
    char type[128];
    int kind;
    int cdr;
    uint64_t n_msgs;
    /* Image */
    int img_class;
    char encoding[32];
    uint64_t *stamps;           /* per message, file order */
    size_t n_stamps, cap_stamps;
    /* CameraInfo */
    int have_info, info_differs;
    tl_camera_info_t ci;
    /* poses and CAN */
    tl_pose_track_t track;
    tl_can_log_t can;
    /* CameraInfo, PointCloud2: the first message's header frame_id */
    char frame_id[128];
} tl_bag_chan_t;

/* A static transform of the bag: the pose of child in parent. */
typedef struct {
    char parent[128], child[128];
    tl_rigid_t pose;
} tl_bag_tf_t;

typedef struct {
    const tl_import_bag_opts_t *o;
    tl_import_result_t *res;
    FILE *info;
    tl_bag_schema_t *schemas;
    size_t n_schemas, cap_schemas;
    tl_bag_chan_t *chans;
    size_t n_chans, cap_chans;
    tl_bag_tf_t *tf;            /* /tf_static, the first pose of each child */
    size_t n_tf, cap_tf;
    char *msg;
    size_t msg_len;
} tl_bag_t;

typedef int (*tl_bag_msg_cb_t)(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m,
                               void *ctx);

/* Read the bag once, keeping schemas and channels (first_pass), calling cb
 * for every message on a cdr channel of a known kind. cb returns 0 to go
 * on, 1 to stop early, < 0 on error (with b->msg filled). */
int tl_bag_read(tl_bag_t *b, tl_bag_msg_cb_t cb, void *ctx, int first_pass);
/* The first pass (ctx unused): stamps of every image, camera info, poses,
 * CAN frames. */
int tl_bag_pass1_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx);
void tl_bag_free(tl_bag_t *b);
/* "topic (type), ..." of every channel, or "none". */
void tl_bag_list_topics(tl_bag_t *b, char *out, size_t cap);
/* The channel for one role. kinds: which kinds fit; cls: image class or
 * -1. Returns the channel or NULL with b->msg set (optional roles:
 * *missing = 1 and no message). */
tl_bag_chan_t *tl_bag_choose(tl_bag_t *b, const char *named, const int *kinds, int n_kinds,
                             int cls, const char *role, const char *option, int optional,
                             int *missing);
/* The camera info for the colour topic (NULL with b->msg set). */
tl_bag_chan_t *tl_bag_choose_info(tl_bag_t *b, const tl_bag_chan_t *color);

/* ---- the images and frames of the import (bag_pair.c, bag_frames.c) ------- */

typedef struct {
    uint64_t t_ns;
    int64_t depth;              /* index of its depth message, -1: skipped */
    size_t can_lo, can_hi;
} tl_bag_frame_t;

typedef struct {
    tl_img_t img;               /* colour (RGB8) or depth copy (a cloud's for the fit) */
    tl_depth_view_t view;       /* depth */
    double *xyz;                /* a cloud: its points in the camera's optical frame, m */
    uint32_t n_xyz;
    int held;
} tl_bag_held_t;

typedef struct {
    tl_bag_chan_t *color, *pose, *can;
    tl_bag_chan_t *depth;       /* depth images, or (cloud) PointCloud2 */
    int cloud;
    tl_rigid_t cloud_xf;        /* cloud: its frame to the camera's optical frame */
    tl_bag_frame_t *fr;         /* per colour message */
    size_t n_color;
    uint32_t *need;             /* per depth message: colour frames still to use it */
    tl_bag_held_t *cimg, *dimg;
    size_t ci_seen, di_seen;    /* messages seen so far in this pass */
    size_t next;                /* next colour index to emit */
    uint64_t held_bytes;
    tl_import_sink_t *sink;
    const tl_config_t *cfg;
    tl_bumper_layout_t layout;
    tl_bumper_state_t bstate;
    tl_bump_t *bumps;
    uint32_t can_ignored, pose_far;
    /* fit pass */
    tl_bag_held_t fit[TL_BAG_FIT_FRAMES];
    uint32_t n_fit;
    size_t fit_want[TL_BAG_FIT_FRAMES]; /* depth messages of the first frames */
    uint32_t n_fit_want;
} tl_bag_run_t;

/* bag_pair.c. Pair each colour image with the nearest depth stamp; skip
 * those without one within max_dt and those whose time does not increase.
 * Fills run->fr and run->need. */
int tl_bag_pair(tl_bag_t *b, tl_bag_run_t *run, uint64_t max_dt_ns);
/* Sort run->can's frames by time, give each paired frame those after the
 * previous one up to its own time, and allocate run->bumps for the most. */
int tl_bag_pair_can(tl_bag_t *b, tl_bag_run_t *run);

/* bag_frames.c. */
void tl_bag_held_free(tl_bag_held_t *h);
/* The fit pass (ctx: the run): the depth images of the first paired colour
 * frames into run->fit. */
int tl_bag_fit_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx);
/* The last pass (ctx: the run): holds the images the frames need and
 * writes every frame that is ready. */
int tl_bag_pass3_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx);
/* Write the frames, in order, whose colour and depth images are held. */
int tl_bag_emit_ready(tl_bag_t *b, tl_bag_run_t *run);

/* bag_cloud.c. The first pass keeps the transforms of /tf_static. */
int tl_bag_tf_take(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m);
/* The transform taking the points of frame source to frame target,
 * composed along /tf_static (each link either way). TL_ERR_INPUT with
 * b->msg naming both frames when they are not connected. */
int tl_bag_tf_lookup(tl_bag_t *b, const char *target, const char *source, tl_rigid_t *out);
/* Decode a cloud message and keep its finite points, moved by xf, in h
 * (h->xyz, h->n_xyz). */
int tl_bag_cloud_hold(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_mcap_message_t *m,
                      const tl_rigid_t *xf, size_t index, tl_bag_held_t *h);

#endif /* TRAVLEARN_PORT_IMPORT_INTERNAL_H */
