/*
 * travlearn logs: recording and bit-exact replay of the core's input.
 *
 * A log is an MCAP file (profile "ros2", message encoding "cdr", schema
 * encoding "ros2msg") with one chunk per frame. Each frame carries:
 *  - /travlearn/frame_input  travlearn_msgs/msg/FrameInput: the exact
 *    tl_frame_t that tl_step consumed (integers only; image and points
 *    losslessly coded, see port/codec). This is the certification record:
 *    replay feeds it back bit for bit. Each input is stored once.
 *  - /vehicle/pose           geometry_msgs/msg/PoseStamped
 *  - with tl_log_writer_opts_t.standard_copies only, copies for viewers:
 *    /camera/image           sensor_msgs/msg/Image (rgb8)
 *    /stereo/points          sensor_msgs/msg/PointCloud2 (x, y, z float32 m,
 *                            u, v uint16, label uint8)
 *  - /vehicle/bumper_can     can_msgs/msg/Frame, one per raw CAN frame, when
 *                            the frame has any
 *  - /travlearn/digest       travlearn_msgs/msg/StepDigest: output and state
 *                            digests of the step, when the writer knows them
 * Headers name REP-103/105 frames: the image camera_optical, points and
 * pose map, CAN frames base_link (replay outputs add the /tf tree that
 * connects them, below).
 * At the start of the file a Metadata record "travlearn" holds the library
 * version ("library_version"), the log format version
 * ("log_format_version"), "log_kind" ("input", or "replay_output" for
 * replay --out files), "source", the compiled-in capacities (keys named
 * as the macros: "TL_MAP_SIZE"...) and every config field ("config.window"
 * ...), as decimal strings, and "metadata_crc": a CRC-32 over the other
 * pairs (MCAP gives metadata no CRC of its own).
 *
 * Schemas are ros2msg texts (the travlearn_msgs definitions are in
 * port/log/log_schema.c); messages are CDR little endian. Every record a frame
 * needs is inside its chunk except the Schema/Channel records, which are
 * written once before the first chunk and repeated in the summary.
 *
 * This layer is port code: it does file I/O and may allocate.
 */
#ifndef TRAVLEARN_LOG_H
#define TRAVLEARN_LOG_H

#include <stdint.h>
#include "travlearn/core.h"
#include "travlearn/port.h" /* error codes */

#ifdef __cplusplus
extern "C" {
#endif

/* 4: the image in FrameInput is coded with image stream format 2 (static
 * Huffman tables: a table lookup a sample, 2.7 times fewer instructions
 * to read than format 3's JPEG-LS, 2 to 10% larger); the rest as in 3.
 * 3: FrameInput holds the image and the points each with a codec (raw, or
 * the lossless codecs of port/codec: about a third of the raw size), and
 * the standard copies of image and points are optional (off by default).
 * 2: FrameInput ends with the frame's re-centre (recentre_x/y).
 * Version 1 to 3 logs are still read. */
#define TL_LOG_FORMAT_VERSION 4

/* Limits of one frame in a log, tied to the compiled capacities, so that a
 * log this build writes is always one it reads, and a crafted file cannot
 * make the reader allocate more than one legitimate frame needs:
 *  - TL_LOG_MAX_POINTS range points a frame: one per pixel of the largest
 *    image (what depth back-projection at step 1 gives);
 *  - TL_LOG_MAX_CAN raw CAN frames a frame;
 *  - TL_LOG_MAX_CHUNK_BYTES the largest record the reader accepts, and so
 *    the most a chunk may decompress to: room for eight RGB images of the
 *    largest size (the input's two copies and the outputs' images), four
 *    map grids, every point twice (FrameInput and PointCloud2, 20 bytes
 *    each), the CAN frames and 1 MiB for headers, metadata and schemas.
 *    With the default capacities that is about 61 MB. A larger record, or
 *    a chunk whose uncompressed_size says more, is damage of kind
 *    TL_ERR_LIMIT, reported before anything is allocated for it. The
 *    writer refuses a frame beyond TL_LOG_MAX_POINTS or TL_LOG_MAX_CAN
 *    (TL_ERR_INPUT), which keeps every frame it writes within the limit. */
#define TL_LOG_MAX_POINTS ((uint32_t)TL_MAX_IMAGE_W * (uint32_t)TL_MAX_IMAGE_H)
#define TL_LOG_MAX_CAN 4096u
#define TL_LOG_MAX_CHUNK_BYTES                                                          \
    (8ull * TL_MAX_IMAGE_W * TL_MAX_IMAGE_H * 3u + 4ull * TL_MAP_CELLS +                \
     40ull * TL_LOG_MAX_POINTS + 128ull * TL_LOG_MAX_CAN + 1048576ull)





/* A raw CAN frame (classic CAN), as received from SocketCAN. */
typedef struct {
    uint64_t t_ns;
    uint32_t id;                /* 11- or 29-bit identifier */
    uint8_t is_extended, is_rtr, is_error, dlc;
    uint8_t data[8];
} tl_can_frame_t;

/* Digests of one step, recorded so that replay --verify can compare. */
typedef struct {
    uint64_t output_digest;
    uint64_t state_digest;
    uint16_t n_models;
} tl_step_digest_t;

/* What a frame's vehicle reported that the core does not consume (yet):
 * the INS's roll and pitch (REP-103 binary angles: roll + right side down,
 * pitch + nose down), for the flat-ground projection to use later. Recorded
 * on /vehicle/attitude (travlearn_msgs/msg/VehicleAttitude) when the writer
 * is opened with `attitude`, and read back into tl_log_frame_t. */
typedef struct {
    uint64_t t_ns;              /* the time the attitude is for (the frame's) */
    uint16_t roll, pitch;
} tl_log_attitude_t;

/* Where a log came from. Zero-initialise it: fields added later are then
 * "not given". */
typedef struct {
    const char *source;         /* free text for people, e.g. "sim fences seed=1" */
    /* The model set the run started from (tl_models_save bytes; NULL: an
     * empty model table). The writer checks it (tl_models_check), records
     * its size, model count and CRC in the metadata (start_models.bytes,
     * .count, .crc) and the bytes as the Attachment "travlearn.start_models"
     * right after the metadata, so that replay starts from the same set. */
    const uint8_t *start_models;
    size_t start_models_len;
    const char *start_models_source; /* e.g. the file's name, for people; may be NULL */
} tl_log_meta_t;

/* ---- writer ---- */
typedef struct tl_log_writer tl_log_writer_t;

typedef struct {
    int fsync_each_frame;       /* fdatasync after each frame's chunk */
    /* Also write the image and the points as standard messages
     * (/camera/image sensor_msgs/Image, /stereo/points PointCloud2) for
     * viewers that cannot read FrameInput: they repeat what the FrameInput
     * holds, uncompressed (about 2.8 MB + 20 bytes a point for 1280 x 720).
     * Off by default: `replay --out` derives viewable outputs from a log.
     * /vehicle/pose (a few bytes) is always written. */
    int standard_copies;
    /* Store the FrameInput's image and points raw (codec 0) instead of
     * coded: faster to write and read, about three times larger. */
    int raw_frames;
    /* MCAP chunk compression: NULL or "" (the default: the FrameInput is
     * compressed already, and every build reads such logs), "zstd" or
     * "lz4" (worth it with standard_copies; a build without the library
     * cannot read the log). */
    const char *compression;
    /* Write path itself (truncated at open) instead of a temporary file
     * renamed over it at the end: for a live recording, whose frames must
     * survive a crash under the log's own name (port.h, TL_OUT_IN_PLACE). */
    int in_place;
    /* Add the /vehicle/attitude channel (tl_log_write_frame_ex). */
    int attitude;
} tl_log_writer_opts_t;

/* What the last frame written took in the file. */
typedef struct {
    uint64_t chunk_bytes;       /* its chunk and message indexes: the file grew by this */
    uint64_t image_bytes;       /* the FrameInput's image_data */
    uint64_t points_bytes;      /* the FrameInput's points_data */
    uint32_t image_codec, points_codec; /* 0 raw, 1 coded */
} tl_log_frame_size_t;

/* Start the log at path, by the output policy of port.h: the frames go to
 * a temporary file beside path, renamed over it by a successful finish or
 * close, removed by a failed one or by abandon (a device or FIFO, or
 * opts->in_place, is written in place). So a failed or abandoned log
 * leaves the old file whole; a crash leaves the frames written so far in
 * the temporary file ("<stem>.partial-<pid>-<n>.mcap"), readable as a
 * truncated log. On failure *w may still be set, in an error state, so
 * that tl_log_writer_error(*w) can say why: close it with
 * tl_log_writer_close (which returns the same error). Messages name path,
 * never the temporary file. */
int tl_log_writer_open(tl_log_writer_t **w, const char *path, const tl_config_t *cfg,
                       const tl_log_meta_t *meta, const tl_log_writer_opts_t *opts);
/* The same over an I/O port (travlearn/mcap.h: write, flush, sync and
 * close functions with a context that outlives the writer), e.g. a test
 * device that fails or stops after N writes, or a vehicle's own storage.
 * name says what the output is in messages. A frame is on the port, flushed
 * (and synced with fsync_each_frame) when tl_log_write_frame returns TL_OK. */
struct tl_mcap_io_s;
int tl_log_writer_open_io(tl_log_writer_t **w, const struct tl_mcap_io_s *io, const char *name,
                          const tl_config_t *cfg, const tl_log_meta_t *meta,
                          const tl_log_writer_opts_t *opts);
/* Append one frame as one chunk, flushed to the OS before returning.
 * can and digest may be NULL / 0. The frame is recorded as given (even
 * one tl_step would refuse, so that replay fails the same way), but an
 * image beyond TL_MAX_IMAGE_W x TL_MAX_IMAGE_H (TL_ERR_IMAGE_CAPACITY),
 * a stride below width * 3 (TL_ERR_STRIDE), missing arrays (TL_ERR_NULL),
 * more than TL_LOG_MAX_POINTS points or TL_LOG_MAX_CAN CAN frames, or a
 * CAN dlc above 15 (TL_ERR_INPUT) is refused. After a write error
 * every later call fails with the same code; what was flushed before stays
 * readable as a truncated log. */
int tl_log_write_frame(tl_log_writer_t *w, const tl_frame_t *frame, const tl_can_frame_t *can,
                       uint32_t n_can, const tl_step_digest_t *digest);
/* The same with the frame's roll and pitch (att may be NULL: none known);
 * the writer must have been opened with opts.attitude for att. */
int tl_log_write_frame_ex(tl_log_writer_t *w, const tl_frame_t *frame, const tl_can_frame_t *can,
                          uint32_t n_can, const tl_step_digest_t *digest,
                          const tl_log_attitude_t *att);
/* Write summary and footer, close, put the log in place and free. Safe on
 * NULL. Returns the writer's first error, if any (then nothing is left
 * behind). */
int tl_log_writer_close(tl_log_writer_t *w);
/* Write summary and footer and put the log in place, but keep the writer,
 * so that on failure tl_log_writer_error can say why;
 * tl_log_writer_close then frees it. */
int tl_log_writer_finish(tl_log_writer_t *w);
/* Close without summary and footer and free: the temporary file is
 * removed and the target left as it was. In place, the file is left as a
 * crash leaves it (readable as a truncated log). */
void tl_log_writer_abandon(tl_log_writer_t *w);
/* Frames written so far. */
uint32_t tl_log_writer_frames(const tl_log_writer_t *w);
/* The sizes of the last frame written (zeros before the first). */
void tl_log_writer_last_frame(const tl_log_writer_t *w, tl_log_frame_size_t *size);
/* The last error's description (never NULL). */
const char *tl_log_writer_error(const tl_log_writer_t *w);

/* ---- reader ---- */
typedef struct tl_log_reader tl_log_reader_t;

typedef enum { TL_LOG_ON_CORRUPT_STOP = 0, TL_LOG_ON_CORRUPT_SKIP = 1 } tl_log_on_corrupt_t;

/* Damage the reader found (a chunk whose CRC or structure is bad, a record
 * it had to skip, a bad data section or summary CRC). */
typedef struct {
    int code;                   /* TL_ERR_CORRUPT, _UNSUPPORTED, _LIMIT, _CAPACITY */
    uint64_t offset;            /* file offset of the damaged record or chunk */
    int is_frame;               /* 1: a frame's chunk is lost (or its FrameInput unreadable) */
    uint32_t frame;             /* is_frame: its index (the one after the last good frame) */
    int skipped;                /* 1: reading goes on (on_corrupt = SKIP) */
    const char *message;        /* says what and where; valid during the callback */
} tl_log_damage_t;
typedef void (*tl_log_damage_cb_t)(void *ctx, const tl_log_damage_t *damage);

typedef struct {
    tl_log_on_corrupt_t on_corrupt;
    tl_log_damage_cb_t on_damage;   /* optional: called for each damage report */
    void *on_damage_ctx;
} tl_log_reader_opts_t;

/* One frame read back. Pointers stay valid until the next read or close. */
typedef struct {
    uint32_t index;             /* 0-based frame number in the log */
    uint64_t file_offset;       /* byte offset of its chunk */
    tl_log_frame_size_t size;   /* what it takes in the file (chunk_bytes: the
                                   Chunk record only; codecs 0 before format 3) */
    tl_frame_t frame;
    const tl_can_frame_t *can;
    uint32_t n_can;
    int has_digest;
    tl_step_digest_t digest;
    /* Added fields: */
    int has_attitude;           /* the log has the frame's roll and pitch */
    tl_log_attitude_t attitude;
} tl_log_frame_t;

/* Open and read the header and metadata. Capacities are NOT checked here
 * (info must show any log); call tl_log_check_capacities before replay.
 * On failure *r is still set when it could be allocated, so that
 * tl_log_reader_error(*r) says why: close it with tl_log_reader_close. */
int tl_log_reader_open(tl_log_reader_t **r, const char *path, const tl_log_reader_opts_t *opts);
/* The same over a memory buffer that outlives the reader (tests, fuzzing). */
int tl_log_reader_open_mem(tl_log_reader_t **r, const void *data, size_t len,
                           const tl_log_reader_opts_t *opts);
/* 1 = a frame was read, 0 = end of log, < 0 = error (see tl_log_reader_error).
 * A truncated file ends with 0 and tl_log_reader_status() says so. Damage
 * is reported through opts.on_damage and counted in the status; with
 * on_corrupt = SKIP reading goes on after it, with STOP the call returns
 * the damage's code (TL_ERR_CORRUPT...). Frames are yielded only from
 * chunks whose CRC verified, so a frame read is the frame written. */
int tl_log_read_frame(tl_log_reader_t *r, tl_log_frame_t *out);
void tl_log_reader_close(tl_log_reader_t *r);
const char *tl_log_reader_error(const tl_log_reader_t *r);

/* The config recorded in the log. */
const tl_config_t *tl_log_config(const tl_log_reader_t *r);
/* The model set the recorded run started from: TL_OK with *data NULL and
 * *len 0 when it started from an empty table, or with the set's bytes
 * (valid until close; they passed tl_models_check and match the
 * metadata); TL_ERR_CORRUPT when the metadata announces a set that is
 * missing or damaged (msg says which). Known once the reader is open. */
int tl_log_start_models(const tl_log_reader_t *r, const uint8_t **data, size_t *len, char *msg,
                        size_t msg_len);
/* TL_OK, or TL_ERR_CAPACITY with a message naming each capacity that
 * differs between the log and this build. */
int tl_log_check_capacities(const tl_log_reader_t *r, char *msg, size_t msg_len);

typedef struct {
    int complete;               /* read to the footer: summary and footer present and
                                   valid, and no damage anywhere */
    int truncated;              /* file ended early */
    uint64_t stop_offset;       /* byte where reading stopped (truncation/corruption) */
    uint32_t frames_read;
    uint32_t frames_corrupt;    /* chunks reported corrupt (skipped or stopped at) */
    /* Added fields: */
    uint32_t damage_reports;    /* every damage report, frames or not */
    int at_end;                 /* the reader reached the end (or stopped) */
    uint64_t first_t_ns, last_t_ns; /* of the frames read (0 if none) */
    uint64_t file_size;
} tl_log_status_t;
void tl_log_reader_status(const tl_log_reader_t *r, tl_log_status_t *st);

/* Where reading is: bytes consumed and the file size (for progress bars). */
void tl_log_reader_progress(const tl_log_reader_t *r, uint64_t *pos, uint64_t *size);

/* The log's config checked with tl_config_check: TL_OK, or TL_ERR_CONFIG
 * with msg naming the field ("log config is invalid in field 'window'"). */
int tl_log_config_check(const tl_log_reader_t *r, char *msg, size_t msg_len);

/* Channels seen so far (from the summary when it is intact, and from the
 * data section), with the messages read on each. */
typedef struct {
    uint16_t id;
    const char *topic;
    const char *schema;         /* schema name, "" if none */
    uint64_t messages;          /* read so far by tl_log_read_frame */
    uint64_t first_t_ns, last_t_ns; /* smallest and largest log time of those (0 if none) */
} tl_log_channel_info_t;
uint32_t tl_log_channel_count(const tl_log_reader_t *r);
/* i < tl_log_channel_count; TL_OK or TL_ERR_INPUT. Pointers stay valid
 * until close. */
int tl_log_channel_get(const tl_log_reader_t *r, uint32_t i, tl_log_channel_info_t *out);

/* Metadata recorded in the log, as key/value strings (NULL if absent). */
const char *tl_log_meta_get(const tl_log_reader_t *r, const char *key);
/* The same, by position: i < tl_log_meta_count; TL_OK or TL_ERR_INPUT. */
uint32_t tl_log_meta_count(const tl_log_reader_t *r);
int tl_log_meta_at(const tl_log_reader_t *r, uint32_t i, const char **key, const char **value);

/* ---- replay (the one loop that steps a log through a core) ---- */

/* What one replayed frame gave. */
typedef struct {
    const tl_log_frame_t *in;   /* the frame as read from the log */
    const tl_output_t *out;     /* what tl_step produced for it */
    const tl_state_t *state;    /* the state after the step */
    tl_step_digest_t digest;    /* tl_output_digest, tl_state_digest, n_models
                                   (the digests 0 under opts.no_digests) */
    int verified;               /* 1 matched the log's digest, -1 differed,
                                   0 not compared (verify off, none in the log, or a
                                   frame before it was lost) */
} tl_log_replay_step_t;
/* Return 0 to go on; any other value stops the replay and is returned. */
typedef int (*tl_log_replay_cb_t)(void *ctx, const tl_log_replay_step_t *step);

typedef struct {
    const tl_config_t *config;  /* NULL: the config recorded in the log */
    /* A model set (tl_models_save bytes) to start from instead of the one
     * the log records (tl_log_start_models); NULL: the log's. */
    const uint8_t *models;
    size_t models_len;
    int verify;                 /* compare each step's digests with the log's */
    /* 1: do not compute the output and state digests (step.digest then holds
     * only n_models): for callers that never read them, since the state
     * digest reads the whole state every frame. Ignored when verify is set. */
    int no_digests;
    tl_log_replay_cb_t on_step; /* optional, called after every step */
    void *ctx;
} tl_log_replay_opts_t;

typedef struct {
    uint32_t frames;            /* frames stepped */
    uint32_t frames_verified;   /* whose digests equalled the log's */
    uint32_t frames_without_digest;
    int mismatch;               /* 1: stopped at a frame whose digests differ */
    uint32_t mismatch_frame;    /* its log index */
    tl_step_digest_t expected, actual; /* at the mismatch */
    tl_step_digest_t last;      /* digests of the last step */
    /* A frame lost to damage (a gap in the indices: the reader skipped a
     * damaged chunk). The core never saw it, so every later state differs
     * from the recording's: verification stops there, and the later frames
     * are stepped but not compared. */
    int lost;                   /* 1: a frame was lost before the last frame stepped */
    uint32_t first_lost;        /* the first lost frame's index */
    uint32_t frames_unverified; /* frames after it that had digests */
    /* Where the models the replay started from came from: 0 an empty
     * table, 1 the log's start set, 2 opts.models; and how many. */
    int models_from;
    uint32_t start_models;
} tl_log_replay_result_t;

/* Check the log's capacities against this build, initialise st with the
 * config (opts->config or the log's), load the start model set
 * (opts->models or the log's; refused sets are TL_ERR_MODELS_* with msg
 * saying why, a set the log announces but lost is TL_ERR_CORRUPT), then
 * read every frame from r, step
 * it into out and report it through opts->on_step. st and out are the
 * caller's (they are large: allocate them, or make them static).
 * Returns TL_OK when the log was read to its end (a truncated log too: see
 * tl_log_reader_status), TL_ERR_CAPACITY / TL_ERR_CONFIG (msg names the
 * capacities or the field), the code of a failing tl_step (msg names the
 * frame), TL_ERR_MISMATCH (verify: msg names the frame and both digests),
 * a reader error, or the callback's non-zero value. res and opts may be
 * NULL. */
int tl_log_replay(tl_log_reader_t *r, tl_state_t *st, tl_output_t *out,
                  const tl_log_replay_opts_t *opts, tl_log_replay_result_t *res, char *msg,
                  size_t msg_len);

/* ---- replay output logs ---- */
/* An MCAP file (profile ros2) that Foxglove shows in one layout
 * (docs/foxglove/travlearn-layout.json) and ROS 2 tools read, with per
 * frame, all stamped with the frame's time:
 *  - /tf_static (first frame) tf2_msgs/msg/TFMessage: base_link -> camera
 *    (the config's mount) and camera -> camera_optical (REP-103 optical)
 *  - /tf                     map -> base_link, from the frame's pose
 *  - /travlearn/camera_info  sensor_msgs/msg/CameraInfo of the config's
 *                            pinhole, in camera_optical
 *  - /travlearn/costmap      nav_msgs/msg/OccupancyGrid in map (nav2's
 *                            cost -> occupancy table, tl_cost_to_occupancy)
 *  - /travlearn/costmap_raw  nav2_msgs/msg/Costmap in map: the costs
 *                            themselves (0 free .. 252, 253 inscribed, 254
 *                            lethal, 255 unknown)
 *  - /travlearn/classified   sensor_msgs/msg/Image rgb8: the camera image
 *                            with the windows tinted (ground yellow,
 *                            obstacle magenta, unknown untouched)
 *  - /travlearn/class_ids    Image mono8: each pixel's class (0 unknown,
 *                            1 ground, 2 obstacle, 255 no window)
 *  - /travlearn/class_colors Image rgb8: those classes in colour (ground
 *                            yellow, obstacle magenta, unknown grey, no
 *                            window black)
 *  - /travlearn/stats, /travlearn/digest  the step's counters and digests
 * and with opts->with_inputs also the frame's inputs as the log writer's
 * standard messages: /camera/image (rgb8, camera_optical),
 * /camera/camera_info, /stereo/points (map), /vehicle/pose (map),
 * /vehicle/bumper_can. Images and CameraInfo are in camera_optical,
 * grids, points and poses in map. Deterministic: the same replay gives
 * the same bytes. */
typedef struct tl_log_outputs tl_log_outputs_t;
typedef struct {
    int with_inputs;            /* also the inputs' standard messages */
} tl_log_outputs_opts_t;
/* opts may be NULL (outputs only). */
int tl_log_outputs_open(tl_log_outputs_t **o, const char *path, const tl_config_t *cfg,
                        const tl_log_meta_t *meta, const tl_log_outputs_opts_t *opts, char *msg,
                        size_t msg_len);
/* One frame: in is the frame the step consumed (its image, pose and CAN
 * frames), out and digest what the step produced. */
int tl_log_outputs_write(tl_log_outputs_t *o, const tl_log_frame_t *in, const tl_output_t *out,
                         const tl_step_digest_t *digest);
/* Summary, footer, close, put the file in place (output policy of
 * port.h: written to a temporary file beside path, renamed over it here),
 * free (NULL ok); msg gets the first error, and after an error nothing is
 * left behind. */
int tl_log_outputs_close(tl_log_outputs_t *o, char *msg, size_t msg_len);
/* Give up (the job failed): free, the temporary file removed, the target
 * untouched (NULL ok). */
void tl_log_outputs_abandon(tl_log_outputs_t *o);
const char *tl_log_outputs_error(const tl_log_outputs_t *o);

/* ---- nav2 map_server maps ---- */
/* The cost grid of out as a map nav2_map_server loads: PREFIX.pgm (P5, 8
 * bits, TL_MAP_SIZE square, top row northernmost: each pixel the
 * OccupancyGrid value 0..100 of /travlearn/costmap, 255 for unknown) and
 * PREFIX.yaml (image, mode: raw, resolution, origin of the south-west
 * corner, negate, thresholds), so that map_server's OccupancyGrid equals
 * ours cell for cell. source is named in a YAML comment. TL_OK or
 * TL_ERR_IO / TL_ERR_NOMEM / TL_ERR_INPUT with msg naming the file. */
int tl_map_write(const char *prefix, const tl_output_t *out, const char *source, char *msg,
                 size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_LOG_H */
