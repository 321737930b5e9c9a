/*
 * travlearn port layer: the vehicle loop (`travlearn run`) and its live
 * sources (port/vehicle/live/). Each source is a small C interface with a
 * file-backed twin for tests; the loop, tl_run, ties them to the core.
 *
 *   camera   OpenCV capture (image.h): a V4L2 device, a video file, a
 *            GStreamer pipeline, an image sequence; or a test pattern (no
 *            OpenCV). Frames come out at the core's image size as RGB8 with
 *            their capture time.
 *   range    labelled points from an external stereo obstacle detector over
 *            a datagram socket (Unix or UDP; wire format below), or a file
 *            of the same datagrams; or registered 16-bit depth from a second
 *            capture, turned into labelled points by a caller's function
 *            (port/import's tl_depth_to_points in `travlearn run`).
 *   gps      NMEA 0183 (nmea.h) from a serial device (termios: baud, raw,
 *            reconnect on unplug), a UDP port, or a file; fix-quality
 *            gating; poses interpolated to each camera time; roll and pitch
 *            from $PASHR where the INS sends it.
 *   bumpers  SocketCAN (kernel timestamps, ID filters, error frames and
 *            overflow drops counted) or a candump log, mapped to bump
 *            events through the bumper CAN layout (vehicle.h).
 *
 * The file formats (vehicle.cfg, the point datagrams, the cost-grid
 * datagrams) are documented in docs/vehicle.md. Times are nanoseconds of
 * CLOCK_REALTIME (the clock of SocketCAN's kernel timestamps).
 *
 * Messages: functions that take (msg, msg_len) fill msg on error.
 */
#ifndef TRAVLEARN_RUN_H
#define TRAVLEARN_RUN_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"
#include "travlearn/image.h"
#include "travlearn/log.h"
#include "travlearn/nmea.h"
#include "travlearn/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CLOCK_REALTIME in nanoseconds. */
uint64_t tl_clock_ns(void);

/* ---- camera (live/cam_source.c) ---------------------------------------- */

typedef enum {
    TL_CAMERA_CAPTURE = 0,      /* an OpenCV capture (kind in capture_kind) */
    TL_CAMERA_PATTERN = 1       /* a moving test pattern, no OpenCV needed */
} tl_camera_kind_t;

typedef struct {
    tl_camera_kind_t kind;
    tl_capture_kind_t capture_kind;
    char source[256];           /* device, file, pipeline or sequence pattern */
    uint16_t width, height;     /* frames are converted to this (the core's) */
    double fps;                 /* files, sequences, patterns: the rate to play at;
                                   devices: requested (0: the device's) */
    int realtime;               /* files, sequences, patterns: 1 paces them at fps
                                   on the clock, dropping frames the loop is too
                                   late for (as a camera would), stamped with the
                                   clock; 0 as fast as read, stamped t0 + i / fps */
    uint32_t frames;            /* patterns: how many (0: endless) */
} tl_camera_opts_t;

typedef struct tl_camera tl_camera_t;

int tl_camera_open(tl_camera_t **c, const tl_camera_opts_t *o, char *msg, size_t msg_len);
/* The next frame: 1 and *img (valid until the next read) with *t_ns its
 * capture time; 0 at the end of a file, sequence or pattern; < 0 when the
 * camera fails (a device unplugged), msg says why. *skipped gets the frames
 * passed over since the last one (pacing or gaps in a device's times). */
int tl_camera_read(tl_camera_t *c, tl_image_t *img, uint64_t *t_ns, uint32_t *skipped,
                   char *msg, size_t msg_len);
void tl_camera_close(tl_camera_t *c);

/* ---- range points over datagrams (live/range_source.c) ----------------- */

/* A labelled range point in the vehicle frame (x forward, y left, z up, mm,
 * origin on the wheel plane under the pose's reference point) with its pixel
 * in the learner's camera image. The loop puts it into the world with the
 * pose at the set's time (flat: heading only). */
typedef struct {
    int32_t x_mm, y_mm, z_mm;
    uint16_t u, v;
    uint8_t label;              /* tl_label_t */
} tl_vpoint_t;

/* Datagram wire format, little endian (docs/vehicle.md):
 *   header, 32 bytes: "TLPT" | u16 version (1) | u16 flags (0) | u64 t_ns |
 *                     u32 set | u16 part | u16 parts | u32 n | u32 total
 *   n points, 20 bytes each: i32 x_mm | i32 y_mm | i32 z_mm | u16 u | u16 v |
 *                     u8 label | 3 bytes zero
 * A set (one detector frame, `total` points) is `parts` datagrams with the
 * same set number and t_ns; it counts when every part has arrived. */
#define TL_VPOINT_HEADER_BYTES 32u
#define TL_VPOINT_BYTES 20u
/* Points per datagram the sender helper puts (fits a UDP datagram). */
#define TL_VPOINT_PER_DATAGRAM 3000u
#define TL_VPOINT_SET_MAX 200000u

/* Encode part `part` of `parts` of a set into buf (cap bytes): returns the
 * datagram's length, 0 if it does not fit. */
size_t tl_vpoint_encode(uint8_t *buf, size_t cap, uint64_t t_ns, uint32_t set, uint16_t part,
                        uint16_t parts, uint32_t total, const tl_vpoint_t *pts, uint32_t n);

typedef struct tl_range_rx tl_range_rx_t;

/* addr: "unix:/path" (a SOCK_DGRAM socket bound there; an old socket file
 * is replaced), "udp:[HOST:]PORT" (bound), "file:/path" (the datagrams
 * concatenated: the twin for tests, each set's t_ns shifted so that the
 * first set is at the time of the first tl_range_rx_poll), or
 * "pattern[:STEP]" (tl_vpoint_pattern's points for cfg, a set at every
 * frame's time: for benchmarks and builds without a detector). cfg is
 * needed for "pattern" only. */
int tl_range_rx_open(tl_range_rx_t **r, const char *addr, const tl_config_t *cfg, char *msg,
                     size_t msg_len);
/* Flat ground under every step-th pixel (both ways) below the horizon of
 * cfg's camera (intrinsics, height, pitch), in the vehicle frame, labelled
 * GROUND, the right quarter of the image OBSTACLE 0.4 m up: a detector's
 * output for tests and benchmarks. Returns the count (at most cap). */
uint32_t tl_vpoint_pattern(const tl_config_t *cfg, uint32_t step, tl_vpoint_t *pts, uint32_t cap);
/* Read every datagram waiting (never blocks). Bad datagrams are counted and
 * the first one's problem kept for tl_range_rx_stats. */
int tl_range_rx_poll(tl_range_rx_t *r, uint64_t now_ns, char *msg, size_t msg_len);
/* The newest complete set not yet taken with t_ns <= t + lead and
 * t - t_ns <= max_age: 1 with *pts (valid until the next poll or take),
 * *n and *set_t_ns; 0 if none. Older sets are dropped (counted stale). */
int tl_range_rx_take(tl_range_rx_t *r, uint64_t t_ns, uint64_t lead_ns, uint64_t max_age_ns,
                     const tl_vpoint_t **pts, uint32_t *n, uint64_t *set_t_ns);
int tl_range_rx_fd(const tl_range_rx_t *r);
typedef struct {
    uint32_t datagrams, bad, sets, used, stale, incomplete;
    char first_bad[128];
} tl_range_stats_t;
void tl_range_rx_stats(const tl_range_rx_t *r, tl_range_stats_t *st);
void tl_range_rx_close(tl_range_rx_t *r);

/* Send one set to addr ("unix:/path" or "udp:HOST:PORT") in as many
 * datagrams as it takes: for detectors and tests. */
int tl_vpoint_send(const char *addr, uint64_t t_ns, uint32_t set, const tl_vpoint_t *pts,
                   uint32_t n, char *msg, size_t msg_len);

/* ---- GPS/INS (live/gps_source.c) ---------------------------------------- */

typedef enum { TL_GPS_SERIAL = 0, TL_GPS_UDP = 1, TL_GPS_FILE = 2 } tl_gps_kind_t;

typedef struct {
    tl_gps_kind_t kind;
    char source[256];           /* device path, [HOST:]PORT, or file (a file's fixes
                                   keep their UTC times with utc_clock, else they
                                   are shifted so that the first is at open) */
    uint32_t baud;              /* serial: 4800 ... 921600 */
    int utc_clock;              /* 1: an epoch's time is its NMEA UTC time (needs a
                                   date: RMC or ZDA; files always); 0: the time its
                                   last sentence arrived, less latency_ms */
    int32_t latency_ms;
    uint8_t min_quality;        /* GGA quality at least this (1 = GPS fix, 4 = RTK) */
    uint8_t min_satellites;     /* when the receiver says (0: any) */
    double max_hdop;            /* when the receiver says (0: any) */
    tl_nmea_heading_source_t heading;
    uint32_t timeout_ms;        /* a frame this long after the last good fix has
                                   no pose (until then the last one is held) */
    uint32_t reopen_ms;         /* serial: retry an unplugged device this often */
    int have_origin;            /* 1: the ENU origin below, else the first fix */
    double origin_lat, origin_lon, origin_alt;
    double recentre_m;          /* 0: TL_NMEA_RECENTRE_M */
} tl_gps_opts_t;

void tl_gps_opts_default(tl_gps_opts_t *o);

/* A pose at one time, with what came with it. recentres_x/y count every
 * re-centre so far (tl_nmea_pose_info_t): a frame passes the change since
 * the frame before it in tl_frame_t.recentre_x/y. */
typedef struct {
    uint64_t t_ns;
    tl_pose_t pose;
    int32_t recentres_x, recentres_y;
    uint8_t has_attitude;       /* roll and pitch below are the INS's */
    uint16_t roll, pitch;       /* REP-103 binary angles: roll + right side down,
                                   pitch + nose down */
    uint8_t interpolated;       /* 1: between two fixes; 0: held (nearest) */
} tl_gps_pose_t;

typedef struct tl_gps tl_gps_t;

int tl_gps_open(tl_gps_t **g, const tl_gps_opts_t *o, char *msg, size_t msg_len);
/* Read what is waiting (never blocks); reopen an unplugged serial device
 * every reopen_ms. Returns 0, or 1 with msg saying what changed (an unplug,
 * a reconnect): the loop reports it. */
int tl_gps_poll(tl_gps_t *g, uint64_t now_ns, char *msg, size_t msg_len);
/* 1 when a good fix at or after t_ns has arrived (the pose at t can be
 * interpolated), else 0. */
int tl_gps_has_after(const tl_gps_t *g, uint64_t t_ns);
/* The pose at t_ns: interpolated between the good fixes around it, or the
 * nearest one held (for up to timeout_ms after the last). 1 = *out filled; 0 = no pose (no fix
 * yet, or none for timeout_ms: msg says which). */
int tl_gps_pose_at(tl_gps_t *g, uint64_t t_ns, tl_gps_pose_t *out, char *msg, size_t msg_len);
int tl_gps_fd(const tl_gps_t *g);      /* -1 when none is open */
typedef struct {
    tl_nmea_counts_t counts;    /* every line's outcome */
    uint32_t epochs, fixes;     /* epochs closed, fixes kept as poses */
    uint32_t gated_quality, gated_satellites, gated_hdop, no_position, conversion_errors;
    uint32_t attitudes, unplugs, reconnects;
} tl_gps_stats_t;
const tl_gps_stats_t *tl_gps_stats(const tl_gps_t *g);
void tl_gps_close(tl_gps_t *g);
/* Roll and pitch from a $PASHR sentence (checksum already checked): 0, or
 * TL_ERR_FORMAT if its fields are not numbers. */
int tl_nmea_pashr_attitude(const char *line, uint16_t *roll, uint16_t *pitch);

/* ---- bumpers (live/can_source.c) ---------------------------------------- */

typedef enum { TL_BUMPERS_SOCKETCAN = 0, TL_BUMPERS_CANDUMP = 1 } tl_bumpers_kind_t;

#define TL_CAN_FILTERS_MAX 16u

typedef struct {
    tl_bumpers_kind_t kind;
    char source[256];           /* interface (can0) or candump file */
    tl_bumper_layout_t layout;
    tl_can_filter_t filters[TL_CAN_FILTERS_MAX];
    uint32_t n_filters;         /* 0: only the layout's id */
    int candump_as_is;          /* candump: 0 shifts the file's first frame to the
                                   time of the first poll; 1 keeps its times */
} tl_bumpers_opts_t;

typedef struct tl_bumpers tl_bumpers_t;

int tl_bumpers_open(tl_bumpers_t **b, const tl_bumpers_opts_t *o, char *msg, size_t msg_len);
/* Read every frame waiting (never blocks). */
int tl_bumpers_poll(tl_bumpers_t *b, uint64_t now_ns, char *msg, size_t msg_len);
/* Take the frames received at or before t_ns (raw, for the log) and their
 * bump events. Up to can_cap frames and bump_cap events; the rest wait for
 * the next frame. */
void tl_bumpers_take(tl_bumpers_t *b, uint64_t t_ns, tl_can_frame_t *can, uint32_t can_cap,
                     uint32_t *n_can, tl_bump_t *bumps, uint32_t bump_cap, uint32_t *n_bumps);
int tl_bumpers_fd(const tl_bumpers_t *b);
typedef struct {
    uint32_t frames, bumper_frames, ignored, bad, bumps;
    tl_socketcan_stats_t can;   /* SocketCAN: error frames, overflow drops */
    char first_bad[128];
} tl_bumpers_stats_t;
void tl_bumpers_stats(const tl_bumpers_t *b, tl_bumpers_stats_t *st);
void tl_bumpers_close(tl_bumpers_t *b);

/* ---- the cost-grid sink (live/run_sink.c) ------------------------------- */

/* Datagrams to a controller that does not link the library, little endian
 * (docs/vehicle.md):
 *   header, 48 bytes: "TLCG" | u16 version (1) | u16 flags | u32 frame |
 *                     u64 t_ns | i32 origin_x_mm | i32 origin_y_mm |
 *                     u16 cell_mm | u16 size (cells per side) | u16 part |
 *                     u16 parts | u32 offset | u32 n | u32 reserved (0)
 *   n cost bytes (nav2 values), cells offset .. offset + n - 1 of the
 *   size x size grid, row-major, row 0 south, column 0 west.
 * A frame's grid is `parts` datagrams. flags: TL_RUN_POSE_STALE (the grid
 * is placed with a held pose: classification is current, its place is
 * not), TL_RUN_NO_CAMERA (a status datagram with no cells: the camera
 * stopped, nothing is published until it is back). */
#define TL_COSTGRID_HEADER_BYTES 48u
#define TL_COSTGRID_PART_BYTES 60000u

#define TL_RUN_POSE_STALE 0x1u
#define TL_RUN_NO_CAMERA 0x2u

typedef struct tl_sink tl_sink_t;
/* addr: "udp:HOST:PORT" or "unix:/path" (a SOCK_DGRAM socket). */
int tl_sink_open(tl_sink_t **s, const char *addr, char *msg, size_t msg_len);
int tl_sink_send(tl_sink_t *s, const tl_output_t *out, uint32_t flags, char *msg, size_t msg_len);
int tl_sink_send_status(tl_sink_t *s, uint32_t frame, uint64_t t_ns, uint32_t flags, char *msg,
                        size_t msg_len);
void tl_sink_close(tl_sink_t *s);

typedef struct {
    uint16_t version, flags;
    uint32_t frame;
    uint64_t t_ns;
    int32_t origin_x_mm, origin_y_mm;
    uint16_t cell_mm, size, part, parts;
    uint32_t offset, n;
    const uint8_t *cost;        /* n bytes inside the datagram */
} tl_costgrid_part_t;
/* Decode one datagram: TL_OK or TL_ERR_FORMAT (msg says what). */
int tl_costgrid_decode(const uint8_t *buf, size_t len, tl_costgrid_part_t *p, char *msg,
                       size_t msg_len);

/* ---- the vehicle config (live/run_config.c) ----------------------------- */

typedef enum { TL_RANGE_NONE = 0, TL_RANGE_POINTS = 1, TL_RANGE_DEPTH = 2 } tl_range_kind_t;
typedef enum { TL_SYNC_NONE = 0, TL_SYNC_FRAME = 1, TL_SYNC_INTERVAL = 2 } tl_sync_policy_t;

typedef struct {
    tl_config_t core;           /* [core]: config_file.h keys */
    tl_camera_opts_t camera;    /* [camera] */
    tl_range_kind_t range;      /* [range] */
    char points_addr[256];
    uint32_t points_max_age_ms, points_lead_ms;
    tl_capture_kind_t depth_kind;
    char depth_source[256];
    double depth_scale;         /* depth units per metre */
    int have_gps;               /* [gps] */
    tl_gps_opts_t gps;
    uint32_t gps_wait_ms;       /* wait this long past a frame for a fix after it */
    int have_bumpers;           /* [bumpers] */
    tl_bumpers_opts_t bumpers;
    char sink_addr[256];        /* [sink] costmap = */
    char log_path[1024];        /* [log] */
    tl_sync_policy_t sync;
    uint32_t sync_interval_ms;
    int standard_messages;      /* [log] copies of image and points for viewers (0) */
    int raw_frames;             /* [log] coding = raw: image and points uncoded (0) */
    uint32_t max_frames;        /* [run] 0: no limit */
    double duration_s;          /* 0: no limit */
} tl_run_config_t;

void tl_run_config_default(tl_run_config_t *c);
/* Parse a vehicle config (docs/vehicle.md) onto *c: sections [camera],
 * [range], [gps], [bumpers], [sink], [log], [run] and [core]; errors name
 * the line and key ("vehicle.cfg:12: [gps] baud: 1234 is not a standard
 * rate"). A relative path in the file is taken from the file's folder. */
int tl_run_config_parse(const char *text, size_t len, const char *origin, tl_run_config_t *c,
                        char *msg, size_t msg_len);
int tl_run_config_read(const char *path, tl_run_config_t *c, char *msg, size_t msg_len);

/* ---- the loop (live/run_loop.c) ----------------------------------------- */

/* One frame, as the loop hands it to the controller. */
typedef struct {
    uint32_t frame;
    const tl_frame_t *in;       /* what tl_step consumed (and the log recorded) */
    const tl_output_t *out;     /* cost grid: out->cost, out->origin_x/y_mm */
    const tl_state_t *state;
    uint32_t flags;             /* TL_RUN_POSE_STALE */
    const tl_gps_pose_t *pose;  /* NULL without GPS: roll, pitch, interpolation */
    uint64_t latency_ns;        /* capture to here */
} tl_run_frame_t;

/* Return 0 to go on; anything else stops the loop after this frame. */
typedef int (*tl_run_frame_cb_t)(void *ctx, const tl_run_frame_t *f);
/* A sensor stopped or came back, a frame dropped...: one line of text. */
typedef void (*tl_run_event_cb_t)(void *ctx, const char *text);
/* Registered depth (a 1-channel 16-bit image of the core's size, depth
 * units per metre `scale`) to labelled world points at the pose. */
typedef int (*tl_run_depth_fn_t)(void *ctx, const tl_img_t *depth, double scale,
                                 const tl_config_t *cfg, const tl_pose_t *pose, tl_point_t *pts,
                                 uint32_t cap, uint32_t *n, char *msg, size_t msg_len);

typedef struct {
    tl_run_frame_cb_t on_frame;
    tl_run_event_cb_t on_event;
    void *ctx;
    tl_run_depth_fn_t depth_to_points;  /* needed for [range] depth */
    void *depth_ctx;
    /* Set (from a signal handler) to end the loop after the frame in flight:
     * the log is closed with its summary. */
    volatile sig_atomic_t *stop;
} tl_run_hooks_t;

typedef struct {
    uint32_t frames;            /* stepped */
    uint32_t published;         /* handed to the controller */
    uint32_t dropped;           /* camera frames never stepped (late loop, gaps) */
    uint32_t no_pose;           /* stepped without a pose: classified, not learned */
    uint32_t interpolated, held;
    uint32_t points_sets, depth_frames, can_frames, bumps;
    uint32_t log_frames;
    /* Per-frame loop times, ns: capture to published and logged (latency),
     * capture to published (the controller has the grid), tl_step alone, and
     * waiting for a fix after the frame. */
    uint64_t latency_median_ns, latency_max_ns;
    uint64_t publish_median_ns, publish_max_ns;
    uint64_t step_median_ns, step_max_ns;
    uint64_t wait_median_ns;
    double frame_period_ms;     /* from the camera's fps */
    double outside_step_share;  /* mean (latency - tl_step - fix wait) / frame period */
    int stopped_by_signal;
    char camera_end[256];       /* why the camera stopped */
    tl_gps_stats_t gps;
    tl_bumpers_stats_t bumpers;
    tl_range_stats_t points;
} tl_run_stats_t;

/* Run the vehicle loop with cfg until the camera ends, max_frames or
 * duration_s, hooks->on_frame returns non-zero, or *hooks->stop is set.
 * Per frame: capture, gather the range, pose and bumper events up to the
 * frame's time, tl_step, hand the cost grid to on_frame and the sink, and
 * record the frame to the log (cfg->log_path, if set). A stopped sensor is
 * named through on_event and handled: no pose -> the frame is classified
 * but not learned from (no points, no bumps, the last pose held:
 * TL_RUN_POSE_STALE); no camera -> nothing more is published (a status
 * datagram says so) and the loop ends. The log is closed with its summary
 * on every way out; a kill loses at most the frame in flight (each frame is
 * flushed to the OS when written). st and out (large) are the caller's.
 * Returns TL_OK or the first error (msg). */
int tl_run(const tl_run_config_t *cfg, const tl_run_hooks_t *hooks, tl_state_t *st,
           tl_output_t *out, tl_run_stats_t *stats, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_RUN_H */
