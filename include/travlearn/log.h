/*
 * travlearn logs: recording and bit-exact replay of the core's input.
 *
 * A log is an MCAP file (profile "ros2", message encoding "cdr", schema
 * encoding "ros2msg") with one chunk per frame. Each frame carries:
 *  - /travlearn/frame_input  travlearn_msgs/msg/FrameInput: the exact
 *    tl_frame_t that tl_step consumed (integers only). This is the
 *    certification record: replay feeds it back bit for bit.
 *  - /camera/image           sensor_msgs/msg/Image (rgb8)
 *  - /stereo/points          sensor_msgs/msg/PointCloud2 (x, y, z float32 m,
 *                            u, v uint16, label uint8)
 *  - /vehicle/pose           geometry_msgs/msg/PoseStamped
 *  - /vehicle/bumper_can     can_msgs/msg/Frame, one per raw CAN frame, when
 *                            the frame has any
 *  - /travlearn/digest       travlearn_msgs/msg/StepDigest: output and state
 *                            digests of the step, when the writer knows them
 * At the start of the file a Metadata record "travlearn" holds the library
 * version, the log format version, the compiled-in capacities and every
 * config field, as decimal strings.
 *
 * This layer is port code: it does file I/O and may allocate.
 */
#ifndef TRAVLEARN_LOG_H
#define TRAVLEARN_LOG_H

#include <stdint.h>
#include "travlearn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TL_LOG_FORMAT_VERSION 1

/* Error codes of the port layer, below the core's. */
enum {
    TL_ERR_IO = -20,            /* open/read/write/sync failed (errno in the message) */
    TL_ERR_FORMAT = -21,        /* not an MCAP file, or not a travlearn log */
    TL_ERR_CORRUPT = -22,       /* a CRC or structure check failed */
    TL_ERR_TRUNCATED = -23,     /* the file ends early (no summary/footer) */
    TL_ERR_CAPACITY = -24,      /* log capacities differ from this build */
    TL_ERR_NOMEM = -25,
    TL_ERR_UNSUPPORTED = -26
};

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

/* Where a log came from (free text for people, e.g. "sim fences seed=1"). */
typedef struct {
    const char *source;
} tl_log_meta_t;

/* ---- writer ---- */
typedef struct tl_log_writer tl_log_writer_t;

typedef struct {
    int fsync_each_frame;       /* fdatasync after each frame's chunk */
} tl_log_writer_opts_t;

/* Create (truncate) path and write the header and metadata. */
int tl_log_writer_open(tl_log_writer_t **w, const char *path, const tl_config_t *cfg,
                       const tl_log_meta_t *meta, const tl_log_writer_opts_t *opts);
/* Append one frame as one chunk, flushed to the OS before returning.
 * can and digest may be NULL / 0. */
int tl_log_write_frame(tl_log_writer_t *w, const tl_frame_t *frame, const tl_can_frame_t *can,
                       uint32_t n_can, const tl_step_digest_t *digest);
/* Write summary and footer, close and free. Safe on NULL. */
int tl_log_writer_close(tl_log_writer_t *w);
/* The last error's description (never NULL). */
const char *tl_log_writer_error(const tl_log_writer_t *w);

/* ---- reader ---- */
typedef struct tl_log_reader tl_log_reader_t;

typedef enum { TL_LOG_ON_CORRUPT_STOP = 0, TL_LOG_ON_CORRUPT_SKIP = 1 } tl_log_on_corrupt_t;

typedef struct {
    tl_log_on_corrupt_t on_corrupt;
} tl_log_reader_opts_t;

/* One frame read back. Pointers stay valid until the next read or close. */
typedef struct {
    uint32_t index;             /* 0-based frame number in the log */
    uint64_t file_offset;       /* byte offset of its chunk */
    tl_frame_t frame;
    const tl_can_frame_t *can;
    uint32_t n_can;
    int has_digest;
    tl_step_digest_t digest;
} tl_log_frame_t;

/* Open and read the header and metadata. Capacities are NOT checked here
 * (info must show any log); call tl_log_check_capacities before replay. */
int tl_log_reader_open(tl_log_reader_t **r, const char *path, const tl_log_reader_opts_t *opts);
/* 1 = a frame was read, 0 = end of log, < 0 = error (see tl_log_reader_error).
 * A truncated file ends with 0 and tl_log_reader_status() says so. */
int tl_log_read_frame(tl_log_reader_t *r, tl_log_frame_t *out);
void tl_log_reader_close(tl_log_reader_t *r);
const char *tl_log_reader_error(const tl_log_reader_t *r);

/* The config recorded in the log. */
const tl_config_t *tl_log_config(const tl_log_reader_t *r);
/* TL_OK, or TL_ERR_CAPACITY with a message naming each capacity that
 * differs between the log and this build. */
int tl_log_check_capacities(const tl_log_reader_t *r, char *msg, size_t msg_len);

typedef struct {
    int complete;               /* summary and footer were present and valid */
    int truncated;              /* file ended early */
    uint64_t stop_offset;       /* byte where reading stopped (truncation/corruption) */
    uint32_t frames_read;
    uint32_t frames_corrupt;    /* chunks reported corrupt (skipped or stopped at) */
} tl_log_status_t;
void tl_log_reader_status(const tl_log_reader_t *r, tl_log_status_t *st);

/* Metadata recorded in the log, as key/value strings (NULL if absent). */
const char *tl_log_meta_get(const tl_log_reader_t *r, const char *key);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_LOG_H */
