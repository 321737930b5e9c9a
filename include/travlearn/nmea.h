/*
 * travlearn port layer: NMEA 0183 GPS/INS sentences to tl_pose_t.
 *
 * Sentences (port/vehicle/nmea.c, nmea_fields.c). tl_nmea_parse reads one
 * sentence (GGA, RMC, GLL, GNS, VTG, HDT, ZDA from any talker: GP, GN, GL,
 * GA, BD, IN, ...) into a tl_nmea_fix_t that accumulates what the sentences
 * of one epoch say: each sentence overwrites the fields it carries and
 * marks them valid (or not valid when they are empty) and leaves the others
 * alone, so a GGA and an HDT together give a position and a heading.
 *  - Epochs: a sentence whose time differs from the fix's starts a new
 *    epoch, and the fields of the old one expire (position, altitude,
 *    quality, satellites, HDOP, status, speed, course). An untimed sentence
 *    (VTG, HDT) belongs to the epoch in progress; a heading (HDT) also
 *    survives one epoch change, as an INS may send it before the timed
 *    sentences of its epoch. The date stays and follows the time over
 *    midnight (a time of day earlier than the last one is the next day).
 *  - Validity: a position is valid when the receiver says it is (GGA
 *    quality > 0, RMC/GLL status 'A', a GNS mode other than 'N', no mode
 *    'N'); speed and course of an RMC with status 'V' or of a VTG with
 *    mode 'N' are not valid. VTG speed is read from the knots field (more
 *    digits), km/h only when knots are empty.
 *  - Robustness: any run of CR/LF at the end and blanks before the '$' are
 *    allowed; up to TL_NMEA_MAX_LEN characters; extra fields after the
 *    ones a type defines are ignored (NMEA 4.x appends fields). A field that
 *    is not a valid value (latitude 8960.0, date 2208-1) is dropped with a
 *    message naming it, the rest of the sentence is read (TL_NMEA_PARTIAL):
 *    no-fix output of several receivers has such junk beside a good time.
 *
 * Poses (port/vehicle/nmea_enu.c). tl_nmea_to_pose turns a fix into local
 * millimetres around an origin (the first fix converted, or one given):
 * geodetic (WGS-84) to ECEF to the tangent plane at the origin with the
 * exact rotation (x east, y north, z up at the origin). Checked in
 * test/port/vehicle/check_nmea_enu.c against Vincenty's ellipsoidal
 * distance and azimuth: within 1 cm up to 10 km from the origin (the plane
 * shortens a geodesic of length s by about s^3 / 6R^2: 4 mm at 10 km).
 *  - Re-centring: when a fix is farther than origin->recentre_m (10 km by
 *    default) from the origin, the origin moves to it. The new frame is the
 *    tangent plane there with the old frame's axes laid onto it, so a map
 *    built around the vehicle keeps its orientation, and its coordinates
 *    continue the old ones less a whole number of the core's map extents
 *    (TL_MAP_EXTENT_MM): tl_nmea_pose_info_t gives that number, which the
 *    caller passes to tl_step in tl_frame_t.recentre_x/y (recorded in the
 *    log's FrameInput). The core then moves its map by whole extents, so
 *    every cell keeps its torus slot and its content, and poses stay within
 *    recentre_m + TL_MAP_EXTENT_MM of zero forever.
 *  - Heading: HDT or the course over ground, turned from true north at the
 *    fix to the frame's y axis. When the chosen source has nothing (a
 *    stationary receiver leaves the course empty) the last good heading is
 *    held, and the info says so.
 *
 * Counting (port/vehicle/nmea_stream.c). Every line's outcome (accepted,
 * accepted with fields dropped, ignored by type, rejected by reason) is
 * counted in a tl_nmea_counts_t that the tools print; tl_nmea_stream_t
 * reads lines, counts them and hands back each epoch when it closes;
 * tl_nmea_track_read reads a whole file into a time-ordered list of fixes.
 *
 * Determinism: numbers are parsed from their digits (never strtod, never
 * the locale), and every conversion uses only + - * / and sqrt on doubles
 * (sin, cos and atan are fixed series here, not libm's), so the same
 * sentences give the same integers on every machine (the project builds
 * with -ffp-contract=off).
 */
#ifndef TRAVLEARN_NMEA_H
#define TRAVLEARN_NMEA_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest sentence read, from '$' to the checksum digits, after any
 * trailing CR/LF is removed. The standard's 82 is exceeded by real
 * receivers: high-precision RTK GGA/RMC run to 203 characters. A longer
 * sentence of a type this parser does not read is still ignored (by its
 * address), one of a type it reads is refused. */
#define TL_NMEA_MAX_LEN 255

/* Positive returns of tl_nmea_parse (not errors). */
#define TL_NMEA_IGNORED 1   /* well-formed, of a type not read (GSV, GSA, $P...): fix unchanged */
#define TL_NMEA_PARTIAL 2   /* read, but a field was dropped: msg names the first */

/* tl_nmea_fix_t.valid bits. */
#define TL_NMEA_TIME     0x001u  /* time_ms */
#define TL_NMEA_DATE     0x002u  /* year, month, day */
#define TL_NMEA_POS      0x004u  /* lat_deg, lon_deg: present and the receiver
                                    says the fix is valid */
#define TL_NMEA_ALT      0x008u  /* alt_m (GGA/GNS, with a fix) */
#define TL_NMEA_QUALITY  0x010u  /* quality */
#define TL_NMEA_SATS     0x020u  /* satellites */
#define TL_NMEA_HDOP     0x040u  /* hdop */
#define TL_NMEA_STATUS   0x080u  /* status */
#define TL_NMEA_SPEED    0x100u  /* speed_mps */
#define TL_NMEA_COURSE   0x200u  /* course_deg */
#define TL_NMEA_HEADING  0x400u  /* heading_deg */

/* The fields that expire when a new epoch starts. */
#define TL_NMEA_EPOCH_FIELDS (TL_NMEA_POS | TL_NMEA_ALT | TL_NMEA_QUALITY | TL_NMEA_SATS | \
                              TL_NMEA_HDOP | TL_NMEA_STATUS | TL_NMEA_SPEED | TL_NMEA_COURSE)

typedef struct {
    uint32_t valid;         /* TL_NMEA_* bits */
    char talker[3];         /* of the last sentence read, e.g. "GN" */
    char type[4];           /* of the last sentence read, e.g. "GGA" */
    uint32_t time_ms;       /* UTC milliseconds of the day (sub-ms digits dropped) */
    uint16_t year;          /* RMC ddmmyy: yy < 80 is 20yy, else 19yy; ZDA yyyy */
    uint8_t month, day;
    uint8_t quality;        /* GGA fix quality 0..9 (0 = no fix) */
    uint8_t satellites;     /* GGA/GNS satellites in use */
    char status;            /* RMC/GLL 'A' (valid) or 'V' (warning) */
    double lat_deg;         /* north positive */
    double lon_deg;         /* east positive */
    double alt_m;           /* GGA/GNS altitude above mean sea level */
    double hdop;
    double speed_mps;       /* over ground, from RMC or VTG knots (VTG km/h if no knots) */
    double course_deg;      /* over ground, true, clockwise from north */
    double heading_deg;     /* HDT true heading, clockwise from north */
    uint32_t epoch;         /* epochs started (sentences with a new time) */
    uint32_t heading_epoch; /* the epoch of the last HDT */
} tl_nmea_fix_t;

/* Clear a fix (nothing valid). */
void tl_nmea_fix_clear(tl_nmea_fix_t *fix);

/* What became of one line. */
typedef enum {
    TL_NMEA_ACCEPTED = 0,       /* read into the fix */
    TL_NMEA_ACCEPTED_PARTIAL,   /* read, some fields dropped (bad values) */
    TL_NMEA_UNREAD,             /* well-formed, a type not read: ignored */
    TL_NMEA_NOT_SENTENCE,       /* blank line or '#' comment (stream readers only) */
    TL_NMEA_REJ_START,          /* rejected: does not start with '$' */
    TL_NMEA_REJ_LENGTH,         /* rejected: longer than TL_NMEA_MAX_LEN */
    TL_NMEA_REJ_CHARACTER,      /* rejected: a byte that is not printable ASCII */
    TL_NMEA_REJ_NO_CHECKSUM,    /* rejected: no "*HH" at the end */
    TL_NMEA_REJ_CHECKSUM,       /* rejected: the checksum differs */
    TL_NMEA_REJ_ADDRESS,        /* rejected: the address is not talker + type */
    TL_NMEA_REJ_FIELDS,         /* rejected: fewer fields than the type has */
    TL_NMEA_OUTCOMES
} tl_nmea_outcome_t;

/* A short static name: "accepted", "fields dropped", "ignored", "not a
 * sentence", "no '$'", "too long", "bad character", "no checksum", "bad
 * checksum", "bad address", "too few fields" ("?" out of range). */
const char *tl_nmea_outcome_name(int outcome);

typedef struct {
    tl_nmea_outcome_t outcome;
    char address[8];            /* "GPGGA", "PSRF" (first 7 characters), "" if none */
    uint32_t fields_dropped;
} tl_nmea_result_t;

/* Parse one sentence ("$GPGGA,...*47", trailing CR/LF allowed). Returns
 * TL_OK (fix updated), TL_NMEA_PARTIAL (fix updated, msg names the first
 * field dropped), TL_NMEA_IGNORED (unknown type, msg says which) or a
 * negative code with msg naming what is wrong: TL_ERR_NULL, TL_ERR_CORRUPT
 * (checksum differs: expected and found), TL_ERR_FORMAT (no '$', no
 * checksum, too long, bad character, bad address, too few fields). On an
 * error the fix is unchanged. Reads no byte past the first NUL nor past
 * TL_NMEA_MAX_LEN + 64 characters (a longer line is "too long"). res, when
 * not NULL, gets the outcome and the address. */
int tl_nmea_parse_ex(const char *line, tl_nmea_fix_t *fix, tl_nmea_result_t *res, char *msg,
                     size_t msg_len);
int tl_nmea_parse(const char *line, tl_nmea_fix_t *fix, char *msg, size_t msg_len);

/* UTC time of a fix with TL_NMEA_TIME and TL_NMEA_DATE, in nanoseconds
 * since 1970-01-01 (the clock of frame file names); 0 without both. */
uint64_t tl_nmea_fix_unix_ns(const tl_nmea_fix_t *fix);

/* ---- counting (nmea_stream.c) ------------------------------------------ */

#define TL_NMEA_COUNT_TYPES 16

typedef struct {
    uint32_t lines;                         /* every line counted */
    uint32_t outcome[TL_NMEA_OUTCOMES];     /* by outcome */
    uint32_t fields_dropped;
    /* Ignored sentences by address ("GPGSV"; "P..." proprietary ones by the
     * first four characters), first seen first; the rest in other. */
    struct {
        char address[8];
        uint32_t n;
    } ignored[TL_NMEA_COUNT_TYPES];
    uint32_t n_ignored_types;
    uint32_t ignored_other;
    /* The first message of each outcome that has one, for the report. */
    char first_msg[TL_NMEA_OUTCOMES][96];
} tl_nmea_counts_t;

void tl_nmea_counts_clear(tl_nmea_counts_t *c);
/* Count one line's result; msg is what the parser said (may be NULL). */
void tl_nmea_counts_add(tl_nmea_counts_t *c, const tl_nmea_result_t *r, const char *msg);
/* Every rejected line (any TL_NMEA_REJ_* outcome). */
uint32_t tl_nmea_counts_rejected(const tl_nmea_counts_t *c);
/* One line of text: "N lines: A accepted (P with fields dropped), I ignored
 * (GPGSV 40, GPGSA 20, ...), R rejected (bad checksum 1, ...), B not
 * sentences"; outcomes with no line are left out. Returns buf. */
const char *tl_nmea_counts_format(const tl_nmea_counts_t *c, char *buf, size_t len);

/* ---- a stream of lines, epoch by epoch (nmea_stream.c) ----------------- */

typedef struct {
    tl_nmea_fix_t fix;          /* the epoch in progress */
    tl_nmea_counts_t counts;
} tl_nmea_stream_t;

void tl_nmea_stream_init(tl_nmea_stream_t *s);
/* One line (NUL-terminated; a blank line or '#' comment is counted as not
 * a sentence). Returns 1 when the line started a new epoch and the one
 * before it (which had a time) is complete: *done gets its final fix; 0
 * otherwise. msg gets the parser's message (warnings, rejections). */
int tl_nmea_stream_line(tl_nmea_stream_t *s, const char *line, tl_nmea_fix_t *done, char *msg,
                        size_t msg_len);
/* At the end of the input: 1 and the last epoch in *done if it has a time. */
int tl_nmea_stream_end(const tl_nmea_stream_t *s, tl_nmea_fix_t *done);

/* A file's epochs that have a position, time and date, in order of time
 * (the order of a file with a splice is not kept), with their UTC time. */
typedef struct {
    tl_nmea_fix_t *fix;         /* malloc'd */
    uint64_t *t_ns;             /* tl_nmea_fix_unix_ns of each */
    size_t n, cap;
    uint32_t epochs;            /* every epoch with a time */
    uint32_t undated;           /* epochs with a position but no date yet (left out) */
} tl_nmea_track_t;

/* Read path line by line into trk (cleared first) and c (cleared first; may
 * be NULL). TL_ERR_IO / TL_ERR_NOMEM with msg; bad lines are only counted. */
int tl_nmea_track_read(const char *path, tl_nmea_track_t *trk, tl_nmea_counts_t *c, char *msg,
                       size_t msg_len);
/* Fixes farther apart than this are not interpolated between (a gap or a
 * splice in the log): the nearer one is taken. */
#define TL_NMEA_INTERP_MAX_NS 5000000000ull
/* The fix at t_ns: position (and altitude, speed, heading and course where
 * both have them; a heading or course only one has comes from the nearer
 * fix) interpolated linearly between the fixes around t, headings along the
 * shorter arc; before the first or after the last fix, that fix. *gap_ns
 * (may be NULL) gets the time to the nearest fix. TL_ERR_INPUT if the track
 * is empty. */
int tl_nmea_track_at(const tl_nmea_track_t *trk, uint64_t t_ns, tl_nmea_fix_t *out,
                     uint64_t *gap_ns);
void tl_nmea_track_free(tl_nmea_track_t *trk);

/* ---- poses (nmea_enu.c) ------------------------------------------------ */

/* The default re-centring distance: the ENU conversion is within 1 cm of
 * the ellipsoidal distance out to it. */
#define TL_NMEA_RECENTRE_M 10000.0

/* The local frame: an origin, its axes and the offset that keeps poses
 * continuous over re-centres. Fields below "internal" are the converter's. */
typedef struct {
    double recentre_m;          /* re-centre beyond this distance (m); 0: never */
    /* ---- internal ---- */
    int set;                    /* 0 until defined */
    int has_alt;                /* 0: the origin's height is unknown (0 used) */
    double lat0_deg, lon0_deg, alt0_m;  /* the current origin */
    double ecef0[3];            /* its ECEF position, m */
    double axis[3][3];          /* frame x, y, z as ECEF unit vectors */
    int32_t offset_x_mm, offset_y_mm;   /* added to the frame coordinates */
    uint32_t recentres;         /* re-centres so far */
    int has_heading;            /* a heading was converted (for holding) */
    double last_heading_deg;    /* its true heading */
} tl_nmea_origin_t;

/* An undefined origin (the first fix tl_nmea_to_pose converts defines it)
 * with the default re-centring distance. */
void tl_nmea_origin_clear(tl_nmea_origin_t *origin);
/* Define the origin (latitude within +-90, longitude within +-180): the
 * frame is east-north-up there, with no offset. recentre_m is kept. */
int tl_nmea_origin_set(tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                       double alt_m, int has_alt, char *msg, size_t msg_len);

typedef enum {
    TL_NMEA_HEADING_HDT = 0,    /* true heading (HDT) only */
    TL_NMEA_HEADING_COURSE = 1, /* course over ground (RMC/VTG) only */
    TL_NMEA_HEADING_BEST = 2    /* HDT if valid, else course over ground */
} tl_nmea_heading_source_t;

/* Where a pose's heading came from. */
typedef enum {
    TL_NMEA_FROM_HDT = 0,
    TL_NMEA_FROM_COURSE = 1,
    TL_NMEA_FROM_HELD = 2       /* the source had none: the last good heading */
} tl_nmea_heading_from_t;

typedef struct {
    tl_nmea_heading_from_t heading_from;
    /* The re-centre this conversion did, in map extents (TL_MAP_EXTENT_MM):
     * pass them in the frame's tl_frame_t.recentre_x/y. 0 when none. */
    int32_t recentre_x, recentre_y;
    double dist_m;              /* horizontal distance from the origin before any re-centre */
} tl_nmea_pose_info_t;

/* A heading in degrees clockwise from north as a REP-103 binary angle
 * (0 = east, counter-clockwise, 65536 per turn), rounded to nearest. */
uint16_t tl_nmea_heading_to_bam(double deg_cw_from_north);

/* Convert a fix to a pose around origin (defined from this fix if not yet
 * set; re-centred on it when it is farther than recentre_m). Needs
 * TL_NMEA_POS, and the chosen heading or a held one; z is the height above
 * the origin's tangent plane (the fix is put at the origin's altitude when
 * it has none). Errors (TL_ERR_NULL, TL_ERR_INPUT) are named in msg; out
 * and origin are then unchanged. info may be NULL. */
int tl_nmea_to_pose(tl_nmea_origin_t *origin, const tl_nmea_fix_t *fix,
                    tl_nmea_heading_source_t heading_source, tl_pose_t *out,
                    tl_nmea_pose_info_t *info, char *msg, size_t msg_len);

/* The frame coordinates (m) of a latitude, longitude and height, without
 * offset, rounding or re-centring: for tests and tools. The origin must be
 * set. */
void tl_nmea_frame_coords(const tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                          double h_m, double xyz[3]);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_NMEA_H */
