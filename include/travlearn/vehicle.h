/*
 * travlearn port layer, vehicle part (port/vehicle/): the vehicle's own
 * inputs. CAN (candump logs, live SocketCAN, the mapping from bumper CAN
 * frames to the core's bump events) and pose tracks (pose CSV files,
 * interpolation to a frame's time). GPS/INS over NMEA 0183 has its own
 * header, nmea.h.
 *
 * Messages: functions that take (msg, msg_len) fill msg on error; a
 * positive return with msg filled is a warning.
 */
#ifndef TRAVLEARN_VEHICLE_H
#define TRAVLEARN_VEHICLE_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"
#include "travlearn/log.h"
#include "travlearn/port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- candump log files (candump.c) ------------------------------------- */

/* One line of `candump -l` / `candump -L` output:
 *   (1436509052.249713) can0 123#DEADBEEF
 *   (1436509052.249713) can0 12345678#DE.AD.BE.EF     extended id (8 digits)
 *   (1436509052.249713) can0 123#R  / 123#R4          remote request (dlc)
 *   (1436509052.249713) can0 20000080#0000000000000000 error frame
 * An optional trailing "R"/"T" (rx/tx) is accepted. CAN FD ("##") is not
 * supported (TL_ERR_UNSUPPORTED). iface (may be NULL) receives the
 * interface name. Returns TL_OK or TL_ERR_INPUT / TL_ERR_UNSUPPORTED with
 * err saying what is wrong ("bad CAN id 'XYZ'"). */
int tl_candump_parse_line(const char *line, size_t len, tl_can_frame_t *f, char *iface,
                          size_t iface_len, char *err, size_t err_len);

typedef struct {
    tl_can_frame_t *f;          /* malloc'd, in file order */
    uint32_t *line;             /* malloc'd: the line each frame came from */
    size_t n, cap;
} tl_can_log_t;

/* Parse a whole candump log (blank lines and '#' comments skipped). Errors
 * name the line: "bumper.log:12: bad CAN id 'XYZ'". Times must not go
 * backwards. */
int tl_candump_parse(const char *text, size_t len, const char *origin, tl_can_log_t *log,
                     char *msg, size_t msg_len);
int tl_candump_read(const char *path, tl_can_log_t *log, char *msg, size_t msg_len);
void tl_can_log_free(tl_can_log_t *log);

/* ---- bumper frames to bump events (bumper_can.c) ----------------------- */

/* Where each bumper input is in the bumper CAN frame: a byte and a bit. */
typedef struct {
    uint8_t used;               /* 0: this input does not exist */
    uint8_t byte;               /* 0..7 */
    uint8_t bit;                /* 0..7, 0 = least significant */
} tl_can_bit_t;

typedef struct {
    uint32_t id;                /* CAN id of the bumper status frame */
    uint8_t is_extended;
    uint8_t dlc;                /* the frame's data length; others are errors */
    uint8_t edge;               /* 1: bits are contact levels and a hit is a
                                   0 -> 1 change; 0: every set bit is a hit */
    uint8_t strict;             /* 1: data bits that are no input must be 0 */
    tl_can_bit_t bit[2][3];     /* [tl_bump_kind_t][tl_side_t] */
} tl_bumper_layout_t;

/* The documented default:
 *   standard id 0x0B0, dlc 1, contact levels (edge = 1), byte 0:
 *   bit 0 physical left, bit 1 physical centre, bit 2 physical right,
 *   bit 3 IR left,       bit 4 IR centre,       bit 5 IR right;
 *   bits 6 and 7 reserved: must be 0 (strict = 1). */
void tl_bumper_layout_default(tl_bumper_layout_t *l);
/* Changes to the default, comma-separated: "id=0x350", "ext=1", "dlc=2",
 * "edge=0", "strict=0", and for the inputs "phys_left=BYTE.BIT", phys_center,
 * phys_right, ir_left, ir_center, ir_right ("none" removes one). */
int tl_bumper_layout_parse(const char *spec, tl_bumper_layout_t *l, char *msg, size_t msg_len);

/* Zero it before the first frame. */
typedef struct {
    uint8_t level[2][3];        /* last contact levels seen (edge mode) */
    uint8_t seen;               /* a bumper frame has been seen */
} tl_bumper_state_t;

#define TL_BUMPS_PER_FRAME_MAX 6u

/* Map one CAN frame. Returns:
 *   TL_OK  the frame was the bumper frame; *n_bumps events were appended
 *          to bumps (room for TL_BUMPS_PER_FRAME_MAX needed);
 *   1      the frame is not a bumper frame (other id, RTR, error frame) and
 *          was ignored; msg says why (a warning);
 *   < 0    TL_ERR_INPUT: the bumper id with the wrong dlc, or (strict)
 *          bits set that are no input; msg names the frame. */
int tl_bumper_can_map(const tl_bumper_layout_t *l, tl_bumper_state_t *st,
                      const tl_can_frame_t *f, tl_bump_t *bumps, uint32_t *n_bumps, char *msg,
                      size_t msg_len);

/* ---- live SocketCAN (socketcan.c) -------------------------------------- */

typedef struct tl_socketcan tl_socketcan_t;

/* Open a CAN_RAW socket bound to interface `ifname` (e.g. "can0") with
 * kernel receive timestamps. On a kernel without CAN (EAFNOSUPPORT) or a
 * missing interface, a clear TL_ERR_UNSUPPORTED / TL_ERR_IO message. */
int tl_socketcan_open(tl_socketcan_t **s, const char *ifname, char *msg, size_t msg_len);
/* Wait up to timeout_ms (< 0: forever) for one frame. 1 = *f filled,
 * 0 = timeout, < 0 = error. */
int tl_socketcan_read(tl_socketcan_t *s, tl_can_frame_t *f, int timeout_ms, char *msg,
                      size_t msg_len);
void tl_socketcan_close(tl_socketcan_t *s);

/* A receive filter (CAN_RAW_FILTER): a frame passes when
 * (frame id & mask) == (id & mask); is_extended selects 29-bit ids. */
typedef struct {
    uint32_t id, mask;
    uint8_t is_extended;
} tl_can_filter_t;

typedef struct {
    const tl_can_filter_t *filters;     /* NULL / 0: every frame */
    uint32_t n_filters;
    int error_frames;                   /* 1: receive error frames (all classes) */
    int rcvbuf_bytes;                   /* > 0: SO_RCVBUF (tests: provoke overflows) */
} tl_socketcan_opts_t;

/* What the socket saw. drops is the kernel's count of frames lost because
 * the receive queue was full (SO_RXQ_OVFL), as of the last frame read. */
typedef struct {
    uint64_t frames, error_frames, drops;
} tl_socketcan_stats_t;

/* tl_socketcan_open with filters, error frames, overflow counting. */
int tl_socketcan_open_ex(tl_socketcan_t **s, const char *ifname, const tl_socketcan_opts_t *o,
                         char *msg, size_t msg_len);
void tl_socketcan_stats(const tl_socketcan_t *s, tl_socketcan_stats_t *st);
int tl_socketcan_fd(const tl_socketcan_t *s);   /* for poll(); -1 if none */

/* The parsing parts, exposed for tests. A classic struct can_frame as the
 * kernel lays it out (16 bytes: can_id u32 native endian, len, 3 pad/res
 * bytes, data[8]) to tl_can_frame_t. TL_ERR_INPUT if len > 8 or n < 16. */
int tl_socketcan_decode(const uint8_t *raw, size_t n, uint64_t t_ns, tl_can_frame_t *f);
/* The inverse, for tests and a future writer. */
void tl_socketcan_encode(const tl_can_frame_t *f, uint8_t raw[16]);

/* ---- pose tracks (pose_csv.c) ------------------------------------------ */

typedef struct {
    uint64_t t_ns;
    int32_t x_mm, y_mm, z_mm;
    uint16_t heading;
} tl_pose_sample_t;

typedef struct {
    tl_pose_sample_t *s;        /* malloc'd, sorted by t_ns */
    size_t n, cap;
} tl_pose_track_t;

typedef enum { TL_POSE_NEAREST = 0, TL_POSE_LINEAR = 1 } tl_pose_interp_t;

/* Append a sample (any order; call tl_pose_track_sort after). */
int tl_pose_track_add(tl_pose_track_t *trk, const tl_pose_sample_t *s);
/* Sort by time (stable) and drop samples whose time repeats (the first
 * stays). Returns how many were dropped. */
size_t tl_pose_track_sort(tl_pose_track_t *trk);
void tl_pose_track_free(tl_pose_track_t *trk);
/* The pose at t: the nearest sample, or linear interpolation between the
 * two around t (heading along the shorter arc); outside the track, the
 * first or last sample. *gap_ns (may be NULL) gets the distance to the
 * nearest sample. TL_ERR_INPUT on an empty track. */
int tl_pose_track_at(const tl_pose_track_t *trk, uint64_t t_ns, tl_pose_interp_t mode,
                     tl_pose_t *out, uint64_t *gap_ns);

/* A pose CSV: lines "t,x,y,z,yaw" (t seconds, x/y/z metres in a local ENU
 * frame, z the wheel plane, yaw radians, REP-103: 0 east, CCW), an optional
 * header line naming those columns, blank lines and '#' comments. Times
 * must increase. Errors name the line. */
int tl_pose_csv_parse(const char *text, size_t len, const char *origin, tl_pose_track_t *trk,
                      char *msg, size_t msg_len);
int tl_pose_csv_read(const char *path, tl_pose_track_t *trk, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_VEHICLE_H */
