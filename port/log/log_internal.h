/*
 * Internal interfaces of the log layer (port/log/log_*.c). Not installed.
 *
 * log_schema.c     ros2msg schema texts of every channel
 * log_frame.c      the FrameInput (the certification record): encoder, and
 *                  decoders of log formats 1 to 3
 * log_msgs.c       CDR encoders of every other message we write, decoders of
 *                  the ones we read back (StepDigest, can Frame)
 * log_meta.c       the "travlearn" metadata record: build and parse
 * log_write.c      tl_log_writer_*
 * log_read.c       tl_log_reader_*: the frame reader and its recovery
 * log_read_meta.c  the reader's metadata: tl_log_meta_*, tl_log_config*,
 *                  tl_log_check_capacities
 * log_read_state.c the reader's error message, damage reports, schemas and
 *                  channels (tl_log_channel_*)
 * log_replay.c     tl_log_replay
 * log_outputs.c    tl_log_outputs_* (replay output logs)
 * log_tf.c         the frames of reference: the TF tree (map -> base_link ->
 *                  camera -> camera_optical), TFMessage and CameraInfo
 * log_classes.c    the class images (mono8 class ids, rgb8 colours)
 * log_nav2.c       nav2: the cost -> occupancy table, OccupancyGrid, Costmap
 *                  and the map_server PGM + YAML export
 * Calls go one way: log_outputs.c -> log_tf.c, log_classes.c, log_nav2.c
 * -> log_msgs.c.
 */
#ifndef TRAVLEARN_PORT_LOG_INTERNAL_H
#define TRAVLEARN_PORT_LOG_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "travlearn/cdr.h"
#include "travlearn/codec.h"
#include "travlearn/core.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"
#include "travlearn/port.h" /* tl_msgf */

/* ---- channels ------------------------------------------------------------ */
#define TL_TOPIC_FRAME_INPUT "/travlearn/frame_input"
#define TL_TOPIC_DIGEST "/travlearn/digest"
#define TL_TOPIC_IMAGE "/camera/image"
#define TL_TOPIC_POINTS "/stereo/points"
#define TL_TOPIC_POSE "/vehicle/pose"
#define TL_TOPIC_BUMPER_CAN "/vehicle/bumper_can"
#define TL_TOPIC_ATTITUDE "/vehicle/attitude"
#define TL_TOPIC_COSTMAP "/travlearn/costmap"
#define TL_TOPIC_CLASSIFIED "/travlearn/classified"
#define TL_TOPIC_STATS "/travlearn/stats"
#define TL_TOPIC_TF "/tf"
#define TL_TOPIC_TF_STATIC "/tf_static"
#define TL_TOPIC_CAMERA_INFO "/camera/camera_info"     /* beside /camera/image */
#define TL_TOPIC_OUT_CAMERA_INFO "/travlearn/camera_info" /* beside the output images */
#define TL_TOPIC_COSTMAP_RAW "/travlearn/costmap_raw"  /* nav2's name for the Costmap */
#define TL_TOPIC_CONFIDENCE "/travlearn/confidence"    /* OccupancyGrid, 0..100 */
#define TL_TOPIC_CONFIDENCE_RAW "/travlearn/confidence_raw" /* nav2_msgs Costmap, 0..100 */
#define TL_TOPIC_CLASS_IDS "/travlearn/class_ids"
#define TL_TOPIC_CLASS_COLORS "/travlearn/class_colors"

/* Frame ids (REP-103 axes, REP-105 names): every header names one of these
 * and the outputs' /tf and /tf_static connect them. */
#define TL_FRAME_ID_WORLD "map"         /* local ENU: points, pose, cost grids */
#define TL_FRAME_ID_BASE "base_link"    /* the vehicle: x forward, y left, z up, on the wheel plane */
#define TL_FRAME_ID_CAMERA "camera"     /* the camera body: x forward, y left, z up */
#define TL_FRAME_ID_OPTICAL "camera_optical" /* x right, y down, z forward: images, CameraInfo */

#define TL_LOG_PROFILE "ros2"
#define TL_LOG_LIBRARY "travlearn " TL_VERSION_STRING
#define TL_LOG_META_NAME "travlearn"

/* ros2 profile: every channel carries its offered QoS (registry.md). */
extern const char tl_log_qos_yaml[];

/* ---- schemas (log_schema.c) ---------------------------------------------- */
typedef enum {
    TL_SCHEMA_FRAME_INPUT = 0,
    TL_SCHEMA_STEP_DIGEST,
    TL_SCHEMA_STEP_STATS,
    TL_SCHEMA_IMAGE,
    TL_SCHEMA_POINT_CLOUD2,
    TL_SCHEMA_POSE_STAMPED,
    TL_SCHEMA_CAN_FRAME,
    TL_SCHEMA_OCCUPANCY_GRID,
    TL_SCHEMA_TF_MESSAGE,
    TL_SCHEMA_CAMERA_INFO,
    TL_SCHEMA_COSTMAP,
    TL_SCHEMA_VEHICLE_ATTITUDE,
    TL_SCHEMA_COUNT
} tl_schema_id_t;

/* "sensor_msgs/msg/Image" etc. ("" for an unknown id). */
const char *tl_schema_name(tl_schema_id_t id);
/* The ros2msg schema data (definition + dependencies), malloc'd,
 * NUL-terminated; *len excludes the NUL. */
int tl_schema_text(tl_schema_id_t id, char **text, size_t *len);
/* Add the schema and a cdr channel on `topic` to an MCAP writer. */
int tl_log_add_channel(tl_mcap_writer_t *w, tl_schema_id_t schema, const char *topic,
                       uint16_t *channel_id);

/* ---- the FrameInput (log_frame.c) ---------------------------------------- */
/* The encoder's reusable buffers (zero-initialise; free with
 * tl_frame_enc_free) and what it stored for the last frame. */
typedef struct {
    tl_codec_buf_t image, points;
    int raw;                    /* 1: store both raw (codec 0), never coded */
    /* The camera mounting (the config's cam_*), so the points coder knows
     * where their rays start; has_mount 0: no hint. */
    int has_mount;
    int32_t cam_forward_mm, cam_left_mm, cam_height_mm;
    /* the last frame's image_data and points_data: sizes, 1 if coded */
    size_t last_image_bytes, last_points_bytes;
    uint32_t image_coded, points_coded;
} tl_frame_enc_t;
void tl_frame_enc_free(tl_frame_enc_t *e);
/* Encode a FrameInput of the current format (3) into w; enc may be NULL
 * (temporary buffers). TL_OK, TL_ERR_NULL, TL_ERR_CAPACITY (more than
 * TL_LOG_MAX_POINTS points), TL_ERR_NOMEM or the writer's error. */
int tl_msg_encode_frame_input(tl_cdr_writer_t *w, const tl_frame_t *f, tl_frame_enc_t *enc);

/* ---- message codecs (log_msgs.c) ------------------------------------------ */
/* Parts of the standard messages: builtin_interfaces/Time from
 * nanoseconds, std_msgs/Header, geometry_msgs/Pose. */
void tl_msg_put_stamp(tl_cdr_writer_t *w, uint64_t t_ns);
void tl_msg_put_header(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id);
void tl_msg_put_pose(tl_cdr_writer_t *w, double x, double y, double z, const double q[4]);
double tl_mm_to_m(int32_t mm);

/* Every encoder starts a new message in w (tl_cdr_writer_begin) and returns
 * TL_OK or the writer's error. */
int tl_msg_encode_step_digest(tl_cdr_writer_t *w, uint32_t frame, uint64_t t_ns,
                              const tl_step_digest_t *d);
int tl_msg_encode_step_stats(tl_cdr_writer_t *w, const tl_output_t *out);
/* rgb8 image from a view (rows repacked to width * 3). */
int tl_msg_encode_image(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id,
                        const tl_image_t *img);
/* An image of packed rows (step = width * bytes_per_pixel), any encoding. */
int tl_msg_encode_image_packed(tl_cdr_writer_t *w, uint64_t t_ns, const char *frame_id,
                               uint32_t width, uint32_t height, const char *encoding,
                               uint32_t bytes_per_pixel, const uint8_t *data);
int tl_msg_encode_points(tl_cdr_writer_t *w, uint64_t t_ns, const tl_point_t *pts, uint32_t n);
int tl_msg_encode_pose(tl_cdr_writer_t *w, uint64_t t_ns, const tl_pose_t *pose);
int tl_msg_encode_can(tl_cdr_writer_t *w, const tl_can_frame_t *can);

/* Quaternion (x, y, z, w) of a heading about +z, from the core's integer
 * trigonometry so it is identical on every machine. */
void tl_heading_quaternion(uint16_t heading, double q[4]);

/* Shared by the codecs of log_msgs.c and log_frame.c: an image view the
 * encoders accept (empty, or data and a stride of at least width * 3);
 * n little-endian bytes of v; the message for a CDR reader's error. */
int tl_msg_image_args_ok(const tl_image_t *img);
void tl_msg_store_le(uint8_t *p, uint32_t v, unsigned n);
int tl_msg_cdr_fail(const tl_cdr_reader_t *r, const char *what, const char *field, char *msg,
                    size_t msg_len);

/* Reader-owned storage a decoded frame points into. */
typedef struct {
    uint8_t *image;
    size_t image_cap;
    tl_point_t *points;
    size_t points_cap;
    tl_bump_t *bumps;
    size_t bumps_cap;
    /* The log's format version, if older than TL_LOG_FORMAT_VERSION (0:
     * the current one): version 1 FrameInputs end after the bumps, 1 and
     * 2 hold the image and points raw. */
    int format_version;
    /* What the last decoded FrameInput held (chunk_bytes: not known here). */
    tl_log_frame_size_t size;
} tl_frame_store_t;
void tl_frame_store_free(tl_frame_store_t *s);

/* Decode a FrameInput (log_frame.c) of store->format_version: every count
 * is checked against the bytes present (coded points against
 * TL_LOG_MAX_POINTS) and the image against TL_MAX_IMAGE_W x TL_MAX_IMAGE_H
 * before anything is allocated. Returns TL_OK, TL_ERR_CORRUPT / TL_ERR_CAPACITY /
 * TL_ERR_UNSUPPORTED / TL_ERR_NOMEM with msg saying which field. */
int tl_msg_decode_frame_input(const uint8_t *data, size_t len, tl_frame_store_t *store,
                              tl_frame_t *out, char *msg, size_t msg_len);
int tl_msg_decode_step_digest(const uint8_t *data, size_t len, uint32_t *frame, uint64_t *t_ns,
                              tl_step_digest_t *d, char *msg, size_t msg_len);
int tl_msg_decode_can(const uint8_t *data, size_t len, tl_can_frame_t *can, char *msg,
                      size_t msg_len);
int tl_msg_encode_attitude(tl_cdr_writer_t *w, const tl_log_attitude_t *a);
int tl_msg_decode_attitude(const uint8_t *data, size_t len, tl_log_attitude_t *a, char *msg,
                           size_t msg_len);

/* ---- metadata (log_meta.c) ------------------------------------------------ */
/* Key/value strings of the "travlearn" metadata record. */
typedef struct {
    tl_mcap_kv_t *kv;           /* room for one more pair than n at build */
    size_t n;
    char *strings;              /* one block holding every key and value */
    char crc_text[12];
} tl_log_meta_kv_t;

/* Every pair, the last one being metadata_crc (tl_log_meta_seal); with
 * meta's start model set (checked first: TL_ERR_INPUT with msg if refused)
 * also the start_models.* pairs. meta may be NULL. */
int tl_log_meta_build(tl_log_meta_kv_t *m, const tl_config_t *cfg, const tl_log_meta_t *meta,
                      const char *kind, char *msg, size_t msg_len);
void tl_log_meta_free(tl_log_meta_kv_t *m);
/* Metadata records have no CRC of their own in MCAP (only the data section
 * CRC at the very end covers them), so ours carries one: metadata_crc is
 * the CRC-32, as 8 hex digits, of "key=value\n" over every other pair in
 * record order. Seal (re)computes it after the pairs changed. */
void tl_log_meta_seal(tl_log_meta_kv_t *m);
uint32_t tl_log_meta_crc(const char *const *keys, const char *const *values, size_t n);

/* Capacities recorded in every log. */
typedef struct {
    const char *name;           /* the macro's name, also the metadata key */
    int64_t value;              /* in this build */
} tl_log_capacity_t;
extern const tl_log_capacity_t tl_log_capacities[];
extern const size_t tl_log_capacity_count;

#define TL_META_KEY_LIBRARY_VERSION "library_version"
#define TL_META_KEY_FORMAT_VERSION "log_format_version"
#define TL_META_KEY_SOURCE "source"
#define TL_META_KEY_KIND "log_kind"
#define TL_META_KEY_CRC "metadata_crc"
#define TL_META_CONFIG_PREFIX "config."
#define TL_META_KIND_INPUT "input"
#define TL_META_KIND_REPLAY_OUTPUT "replay_output"
/* The start model set: metadata pairs, and the Attachment holding it. */
#define TL_META_KEY_START_BYTES "start_models.bytes"
#define TL_META_KEY_START_COUNT "start_models.count"
#define TL_META_KEY_START_CRC "start_models.crc"
#define TL_META_KEY_START_SOURCE "start_models.source"
#define TL_LOG_START_MODELS_NAME "travlearn.start_models"
#define TL_LOG_MODELS_MEDIA_TYPE "application/x-travlearn-models"

/* ---- the reader (log_read.c, log_read_meta.c, log_read_state.c) ----------- */
/* Calls go one way: log_read.c -> log_read_meta.c -> log_read_state.c (and
 * log_read.c -> log_read_state.c). */

/* What the reader does with a channel's messages. */
typedef enum {
    TL_READER_CHAN_OTHER = 0,
    TL_READER_CHAN_FRAME_INPUT,
    TL_READER_CHAN_DIGEST,
    TL_READER_CHAN_CAN,
    TL_READER_CHAN_ATTITUDE
} tl_reader_chan_kind_t;

typedef struct {
    uint16_t id;
    char *name;
} tl_reader_schema_t;

typedef struct {
    uint16_t id, schema_id;
    char *topic;
    tl_reader_chan_kind_t kind;
    int identified;             /* one of the channels our writer makes */
    uint64_t messages;
    uint64_t first_t_ns, last_t_ns; /* of the messages counted */
} tl_reader_chan_t;

struct tl_log_reader {
    tl_mcap_reader_t *mcap;
    tl_log_reader_opts_t opts;

    /* the "travlearn" metadata */
    int have_meta;
    int meta_damaged;           /* its metadata_crc does not match */
    int kind_input;             /* an input log: every chunk holds one frame */
    uint32_t n_meta;
    char **meta_key, **meta_value;
    tl_config_t cfg;
    int cfg_rc;                 /* TL_OK or the problem found parsing it */
    char cfg_msg[256];

    /* the model set the run started from (start_models.* and the attachment) */
    int start_expected;         /* the metadata announces one */
    int start_pending;          /* announced and not read yet: open reads on to it */
    uint64_t start_bytes;
    uint32_t start_crc, start_count;
    uint8_t *start_models;      /* its bytes, once read and sound */
    size_t start_len;
    char start_msg[300];        /* why it is missing or refused */

    tl_reader_schema_t *schemas;
    uint32_t n_schemas, cap_schemas;
    tl_reader_chan_t *chans;
    uint32_t n_chans, cap_chans;

    /* the chunk being assembled */
    int in_chunk;
    uint64_t chunk_offset, chunk_len;
    uint64_t chunk_bytes;       /* the Chunk record's size in the file */
    int have_input, have_digest, have_attitude, bad_frame;
    uint32_t input_seq;
    uint32_t unknown_channel_msgs;
    tl_log_frame_t cur;
    tl_frame_store_t store;
    tl_can_frame_t *can;
    uint32_t n_can, cap_can;

    /* a record read but not yet handled (it ended the pending chunk) */
    int have_stash, stash_rc, stash_chunk_damaged;
    tl_mcap_record_t stash;

    uint32_t next_index;        /* index expected for the next frame */
    uint32_t last_index;        /* the last frame returned (frames_read > 0) */
    int done;                   /* 0 reading, 1 end, <0 fatal code */
    tl_log_status_t status;
    char msg[1024];
    char frame_msg[400];          /* why the pending frame is bad */
    char damage_msg[768];
};

/* log_read_state.c. A malloc'd, NUL-terminated copy (NULL: out of memory). */
char *tl_reader_dup_str(tl_mcap_str_t s);
/* Set the reader's error message; returns code. */
int tl_reader_set_msg(tl_log_reader_t *r, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Count the damage in the status, say what and where in r->damage_msg and
 * tell the on_damage callback. is_frame: the frame r->next_index is lost
 * (and the next one is expected after it); skipped: reading goes on. */
void tl_reader_report_damage(tl_log_reader_t *r, int code, uint64_t offset, int is_frame,
                             int skipped, const char *what);
tl_reader_chan_t *tl_reader_find_chan(tl_log_reader_t *r, uint16_t id);
/* Record a Schema / Channel (the first of an id wins); TL_OK or
 * TL_ERR_NOMEM. A channel is identified as ours by its topic or schema. */
int tl_reader_add_schema(tl_log_reader_t *r, const tl_mcap_schema_t *s);
int tl_reader_add_chan(tl_log_reader_t *r, const tl_mcap_channel_t *c);
/* Channels and schemas from an intact summary, so that a damaged Channel
 * record in the data section does not lose its messages. */
int tl_reader_preload_summary(tl_log_reader_t *r);

/* log_read_meta.c. Take the "travlearn" metadata record at offset: its
 * pairs, CRC, kind, format version and config. TL_OK (a config problem is
 * kept for tl_log_config_check) or the error, with r->msg set. */
int tl_reader_take_meta(tl_log_reader_t *r, const tl_mcap_metadata_t *m, uint64_t offset);
/* An Attachment: the start model set if it is the one the metadata
 * announces (checked against it; damage reported if not). TL_OK or
 * TL_ERR_NOMEM. */
int tl_reader_take_attachment(tl_log_reader_t *r, const tl_mcap_attachment_t *a, uint64_t offset);
/* The first chunk arrived while the announced set was still pending. */
void tl_reader_start_models_lost(tl_log_reader_t *r, uint64_t offset);

/* ---- nav2 (log_nav2.c) ----------------------------------------------------- */
/* nav2_costmap_2d's cost -> occupancy translation: 0 -> 0, 1..252 ->
 * 1..98 (1 + 97 (c - 1) / 251), 253 (inscribed) -> 99, 254 (lethal) ->
 * 100, 255 (unknown) -> -1. */
int8_t tl_cost_to_occupancy(uint8_t cost);
/* The cost grid of out as an OccupancyGrid (nav2 cost translation) and as
 * a nav2_msgs Costmap (the costs themselves, 0..255), both in map. */
int tl_msg_encode_costmap(tl_cdr_writer_t *w, const tl_output_t *out);
int tl_msg_encode_costmap_raw(tl_cdr_writer_t *w, const tl_output_t *out);
/* Each cell's confidence (tl_output_t.confidence, 0..100) where its cost is
 * known; unknown cells are -1 (occupancy) or 255. dst: TL_MAP_CELLS. */
void tl_confidence_values(const tl_output_t *out, int occupancy, uint8_t *dst);
/* The confidence as an OccupancyGrid (its 0..100 are occupancy's range: a
 * map viewer shows it as is) and as a nav2_msgs Costmap (layer
 * "travlearn_confidence"), both beside the cost grids; scratch holds
 * TL_MAP_CELLS bytes. */
int tl_msg_encode_confidence(tl_cdr_writer_t *w, const tl_output_t *out, uint8_t *scratch);
int tl_msg_encode_confidence_raw(tl_cdr_writer_t *w, const tl_output_t *out, uint8_t *scratch);

/* ---- frames of reference (log_tf.c) ----------------------------------------- */
/* The camera mount as the rotation of the camera body in base_link: pitch
 * (down positive) about y after roll (right side down positive) about x,
 * R = Ry(pitch) Rx(roll) as the core's ground projection applies them
 * (src/classify/tl_ground.c); quaternion (x, y, z, w) from the core's
 * integer trigonometry. */
void tl_mount_quaternion(uint16_t pitch, uint16_t roll, double q[4]);
/* /tf_static: base_link -> camera (the mount) and camera -> camera_optical
 * (REP-103: x right, y down, z forward). */
int tl_msg_encode_tf_static(tl_cdr_writer_t *w, uint64_t t_ns, const tl_config_t *cfg);
/* /tf: map -> base_link from the pose. */
int tl_msg_encode_tf(tl_cdr_writer_t *w, uint64_t t_ns, const tl_pose_t *pose);
/* sensor_msgs/CameraInfo of the config's pinhole, in camera_optical (ROS
 * pixel centres: cx = cx_milli / 1000 - 0.5). */
int tl_msg_encode_camera_info(tl_cdr_writer_t *w, uint64_t t_ns, const tl_config_t *cfg);

/* ---- class images (log_classes.c) --------------------------------------------- */
/* Per pixel of an image width x height: the class of the window holding
 * it (TL_CLASS_UNKNOWN 0, GROUND 1, OBSTACLE 2), TL_CLASS_IMAGE_NONE where
 * no window is (above the grid, the right and bottom remainders). */
#define TL_CLASS_IMAGE_NONE 255u
void tl_class_ids_image(const tl_output_t *out, uint32_t width, uint32_t height, uint8_t *ids);
/* rgb8 colours of a class-id image: ground yellow, obstacle magenta,
 * unknown grey, no window black. */
void tl_class_colors_image(const uint8_t *ids, size_t n, uint8_t *rgb);

/* ---- outputs (log_outputs.c) ---------------------------------------------- */
/* Classified image: the camera image with windows classified ground tinted
 * yellow and obstacle tinted magenta (half and half), unknown untouched.
 * dst holds img->width * img->height * 3 bytes. */
void tl_classified_image(const tl_image_t *img, const tl_output_t *out, uint8_t *dst);

#endif /* TRAVLEARN_PORT_LOG_INTERNAL_H */
