/*
 * travlearn port layer, common part (port/common/): what every subsystem of
 * the port layer and every tool shares.
 *
 *  - the port layer's error codes (below the core's) and their names;
 *  - tl_msgf, the one formatter of error messages into a caller's buffer;
 *  - the one whole-file reader;
 *  - numbers, angles and times converted deterministically between the
 *    outside world's doubles and text and the core's integers.
 *
 * Everything in the port layer may do I/O and allocate; nothing here is
 * needed to run the core on a vehicle computer. The other subsystems have
 * their own headers: mcap.h, log.h and cdr.h, vehicle.h and nmea.h,
 * import.h, image.h (OpenCV), config_file.h.
 */
#ifndef TRAVLEARN_PORT_H
#define TRAVLEARN_PORT_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes of the port layer, below the core's. */
enum {
    TL_ERR_IO = -20,            /* open/read/write/sync failed (errno in the message) */
    TL_ERR_FORMAT = -21,        /* not an MCAP file, or not a travlearn log */
    TL_ERR_CORRUPT = -22,       /* a CRC or structure check failed */
    TL_ERR_TRUNCATED = -23,     /* the file ends early (no summary/footer) */
    TL_ERR_CAPACITY = -24,      /* log capacities differ from this build */
    TL_ERR_NOMEM = -25,
    TL_ERR_UNSUPPORTED = -26,
    TL_ERR_LIMIT = -27,         /* a record beyond the reader's size limit (= TL_MCAP_ERR_LIMIT) */
    TL_ERR_MISMATCH = -28       /* replay verify: a digest differs from the log's */
};

/* A static name for any core or port error code (never NULL). */
const char *tl_log_strerror(int err);

/* printf into msg (msg_len bytes, always terminated); does nothing when msg
 * is NULL or msg_len is 0. Every function here that takes (msg, msg_len)
 * reports its errors through it. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void tl_msgf(char *msg, size_t msg_len, const char *fmt, ...);

/* ---- files (port/common/file_read.c) ---------------------------------- */

/* What a caller of tl_read_file accepts. */
typedef struct {
    /* Larger files are refused (TL_ERR_INPUT) after reading at most 4 KiB
     * past the cap: size it for the largest file the parser should see. */
    size_t max_bytes;
    /* 0: a NUL byte anywhere refuses the file (TL_ERR_FORMAT), for text
     * that is then handled as C strings. 1: NUL bytes are kept, for binary
     * files and for parsers that report them with a line number. */
    int allow_nul;
    /* What the file should be, for messages ("config file": "x.cfg:
     * larger than 16777216 bytes, not the config file expected"). NULL
     * means "file". */
    const char *what;
} tl_read_opts_t;

/* Read the whole file at path into a malloc'd buffer (*data, free() it)
 * of *len bytes plus a terminating NUL. Errors (msg starts with the path):
 * TL_ERR_NULL, TL_ERR_IO (cannot open or read: errno's text), TL_ERR_INPUT
 * (larger than opt->max_bytes), TL_ERR_FORMAT (a NUL byte, unless
 * allowed), TL_ERR_NOMEM; *data is then NULL and *len 0. */
int tl_read_file(const char *path, const tl_read_opts_t *opt, char **data, size_t *len,
                 char *msg, size_t msg_len);

/* ---- numbers, angles, text (port/common/numbers.c) ------------------- */


/* Round half away from zero, saturating to the int32/int64 range. */
int32_t tl_round_i32(double x);
int64_t tl_round_i64(double x);
/* Degrees / radians to a binary angle (65536 = one turn), rounded, wrapped.
 * Plain multiplications: no libm. */
uint16_t tl_deg_to_angle(double deg);
uint16_t tl_rad_to_angle(double rad);
/* A binary angle as signed degrees in (-180, 180], for printing. */
double tl_angle_to_deg(uint16_t a);
/* Binary angle of the vector (x, y) given as doubles: scaled to Q30
 * integers and passed to tl_atan2, so the result is bit-stable. */
uint16_t tl_atan2_d(double y, double x);

/* Roll, pitch and yaw (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll), the tf / REP-103
 * convention) of a rotation given as a unit quaternion or a 3x3 row-major
 * matrix. The quaternion is normalised first; TL_ERR_INPUT if it is (near)
 * zero or not finite. */
int tl_quat_to_rpy(double qx, double qy, double qz, double qw, uint16_t *roll,
                   uint16_t *pitch, uint16_t *yaw);
int tl_matrix_to_rpy(const double r[9], uint16_t *roll, uint16_t *pitch, uint16_t *yaw,
                     char *msg, size_t msg_len);

/* Parse "1436509052.249713" (digits, optionally a point and up to 9
 * fraction digits; no sign, no exponent) to nanoseconds, exactly.
 * TL_ERR_INPUT if the text is not of that form or overflows. */
int tl_parse_seconds_ns(const char *s, size_t len, uint64_t *ns);
/* Parse a whole string as a finite double (strtod, C locale). 0 or
 * TL_ERR_INPUT. */
int tl_parse_double(const char *s, size_t len, double *out);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_PORT_H */
