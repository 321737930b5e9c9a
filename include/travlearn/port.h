/*
 * travlearn port layer, common part (port/common/): what every subsystem of
 * the port layer and every tool shares.
 *
 *  - the port layer's error codes (below the core's) and their names;
 *  - tl_msgf, the one formatter of error messages into a caller's buffer;
 *  - the one whole-file reader;
 *  - the output policy: no output over an input, temporary file + rename;
 *  - model set files (the core's tl_models_* bytes on disk) and the words
 *    for a refused set;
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
#include <stdio.h> /* FILE, for the stdio form of the output policy */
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

/* A static name for any error code of either layer (never NULL): the port
 * layer's above, the core's (tl_err_t, named as tl_strerror does) and "unknown
 * error" for anything else. This is the one function to name a code a
 * travlearn function returned; the MCAP layer's codes (mcap.h) share these
 * values. */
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
    /* Larger files are refused (TL_ERR_INPUT): a regular file by its size,
     * before reading; a pipe or device after reading at most 4 KiB past
     * the cap. Size it for the largest file the parser should see: it
     * bounds the reader's memory (at most 1.5 x the cap while the buffer
     * grows) and so, with the parser's own bound, the caller's. */
    size_t max_bytes;
    /* 0: a NUL byte anywhere refuses the file (TL_ERR_FORMAT), for text
     * that is then handled as C strings; reading stops at the first block
     * that holds one (/dev/zero is refused after 8 KiB). 1: NUL bytes are kept, for binary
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

/* ---- outputs (port/common/output.c) ----------------------------------- */
/*
 * The output policy of every writer of the port layer and every tool:
 *  - an output is never one of the inputs, and two outputs are never the
 *    same file (tl_files_*: same device and inode, so also through links;
 *    an output that does not exist yet is the same as another with the
 *    same name in the same folder; character devices such as /dev/null
 *    are exempt);
 *  - an output is written to a temporary file beside the target
 *    ("<stem>.partial-<pid>-<n><ext>", same folder, so the rename cannot
 *    cross file systems) and renamed over it when complete (tl_out_*), so
 *    a failed run leaves the old file whole and nothing else behind; the
 *    replacement keeps the old file's permissions;
 *  - a character device or a FIFO (/dev/null, /dev/stdout, a pipe) is
 *    written in place, never replaced; a symbolic link is kept and the
 *    file it points at replaced; a dangling link, a folder, a block device
 *    or a socket is refused;
 *  - TL_OUT_IN_PLACE writes a regular file in place instead (truncated at
 *    the start), for a live recording whose frames must survive a crash
 *    under the file's own name.
 */

/* Inputs and outputs of one job, for the same-file check. */
typedef struct {
    struct tl_file_entry *e;
    size_t n, cap;
} tl_files_t;

void tl_files_init(tl_files_t *f);
void tl_files_free(tl_files_t *f);
/* Record an input (a missing one is skipped: its reader reports it) or an
 * output. TL_ERR_INPUT, with a message naming both roles and paths ("--out
 * x.mcap is the same file as LOG run.mcap: refusing to write over an
 * input"), when it is the same file as an output recorded before (for an
 * input) or as anything recorded before (for an output). role names the
 * argument for messages ("--out", "LOG"). */
int tl_files_input(tl_files_t *f, const char *path, const char *role, char *msg,
                   size_t msg_len);
int tl_files_output(tl_files_t *f, const char *path, const char *role, char *msg,
                    size_t msg_len);
int tl_files_add(tl_files_t *f, const char *path, const char *role, int output, char *msg,
                 size_t msg_len);

#define TL_OUT_IN_PLACE 1u

/* One output being written. */
typedef struct {
    char *target;       /* as given */
    char *dest;         /* what the rename replaces (the link's file for a link) */
    char *path;         /* where to write now: the temporary file, or the target in place */
    int in_place;       /* 1: path is the target itself */
    int created;        /* 1: path is a temporary file of ours (removed by abort) */
} tl_out_t;

/* All zero: nothing begun (tl_out_abort is then a no-op). */
void tl_out_init(tl_out_t *o);
/* Decide where to write target (see above) and create the temporary file
 * (empty); the writer then opens o->path. Errors: TL_ERR_INPUT (a folder,
 * a dangling link...), TL_ERR_IO (cannot create, errno's text). */
int tl_out_begin(tl_out_t *o, const char *target, unsigned flags, char *msg, size_t msg_len);
/* The writer has closed o->path: sync it, rename it over the target and
 * sync the folder (nothing to do in place). Ends o either way. */
int tl_out_commit(tl_out_t *o, char *msg, size_t msg_len);
/* Give up: the temporary file is removed, the target untouched. Ends o. */
void tl_out_abort(tl_out_t *o);
/* A writer's message names o->path (the temporary file): name the target
 * instead, for people. */
void tl_out_msg_target(const tl_out_t *o, char *msg, size_t msg_len);
/* stdio: tl_out_begin + fopen(o->path, "wb") (NULL with msg on failure),
 * and fflush + fclose + (ok ? tl_out_commit : tl_out_abort), which
 * reports a write error, e.g. ENOSPC, with the target's name. */
FILE *tl_out_fopen(tl_out_t *o, const char *target, unsigned flags, char *msg, size_t msg_len);
int tl_out_fclose(tl_out_t *o, FILE *fp, int ok, char *msg, size_t msg_len);

/* ---- model set files (port/common/models_file.c) --------------------- */

/* The words for a refusal of tl_models_check / tl_models_load (or TL_OK),
 * naming `what` (a path, "the log's start model set"): which check failed
 * and with which values, e.g. "m.tlm: saved by a build with TL_MAX_MODELS
 * = 512; this build has 256". */
void tl_models_explain(int err, const tl_models_info_t *info, const char *what, char *msg,
                       size_t msg_len);
/* Read a model set file into a malloc'd buffer and check it
 * (tl_models_check without a state: everything but the feature
 * fingerprint, which tl_models_load checks); tl_read_file's errors, or a
 * TL_ERR_MODELS_* code with tl_models_explain's words (nothing returned). */
int tl_models_file_read(const char *path, uint8_t **data, size_t *len, char *msg,
                        size_t msg_len);
/* Read path and tl_models_load it into st (initialised, no frame stepped).
 * TL_OK, or the error with msg naming the file and the reason. */
int tl_models_file_load(const char *path, tl_state_t *st, char *msg, size_t msg_len);
/* Save st's models to path, by the output policy (tl_out_*: an existing
 * file is replaced whole or not at all). TL_OK, TL_ERR_IO... */
int tl_models_file_save(const char *path, const tl_state_t *st, char *msg, size_t msg_len);
/* The same in two steps, for a command that puts several outputs in place
 * together: the set written to o's temporary file, which
 * tl_out_fclose(o, fp, ok, ...) then commits or removes. NULL with msg on
 * failure (nothing left behind). */
FILE *tl_models_file_open(tl_out_t *o, const char *path, const tl_state_t *st, char *msg,
                          size_t msg_len);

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
