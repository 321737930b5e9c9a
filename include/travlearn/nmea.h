/*
 * travlearn port layer: NMEA 0183 GPS/INS sentences to tl_pose_t.
 *
 * tl_nmea_parse reads one sentence (GGA, RMC, HDT or VTG from any talker:
 * GP, GN, GL, GA, IN, ...) into a tl_nmea_fix_t that accumulates what the
 * sentences say: each sentence overwrites the fields it carries and marks
 * them valid (or not valid when they are empty) and leaves the others alone,
 * so a GGA and an HDT together give a position and a heading. On error the
 * fix is left unchanged.
 *
 * tl_nmea_to_pose turns a fix into local ENU millimetres around an origin
 * (the first fix converted, or one given) with a local tangent-plane
 * approximation using the WGS-84 radii of curvature at the origin's
 * latitude:
 *     north = dlat * M(lat0),  east = dlon * N(lat0) * cos(lat0),  up = alt - alt0
 * with M the meridian and N the prime-vertical radius. It is good to a few
 * centimetres within a few kilometres of the origin.
 *
 * Determinism: numbers are parsed from their digits (never strtod, never
 * the locale), and every conversion uses only + - * / and sqrt on doubles
 * (cos(lat0) is a fixed polynomial), so the same sentences give the same
 * integers on every machine (the project builds with -ffp-contract=off).
 */
#ifndef TRAVLEARN_NMEA_H
#define TRAVLEARN_NMEA_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest sentence accepted, from '$' to the checksum digits, after any
 * trailing CR/LF is removed. The standard's 82 includes the CR LF; this
 * tolerates receivers that go two characters over. */
#define TL_NMEA_MAX_LEN 82

/* tl_nmea_parse's return value for a well-formed sentence of a type it does
 * not read (GSV, GSA, proprietary $P...): not an error, the fix is unchanged. */
#define TL_NMEA_IGNORED 1

/* tl_nmea_fix_t.valid bits. */
#define TL_NMEA_TIME     0x001u  /* time_ms */
#define TL_NMEA_DATE     0x002u  /* year, month, day */
#define TL_NMEA_POS      0x004u  /* lat_deg, lon_deg: present and the receiver
                                    says the fix is valid (GGA quality > 0,
                                    RMC status 'A') */
#define TL_NMEA_ALT      0x008u  /* alt_m (GGA, with a fix) */
#define TL_NMEA_QUALITY  0x010u  /* quality */
#define TL_NMEA_SATS     0x020u  /* satellites */
#define TL_NMEA_HDOP     0x040u  /* hdop */
#define TL_NMEA_STATUS   0x080u  /* status */
#define TL_NMEA_SPEED    0x100u  /* speed_mps */
#define TL_NMEA_COURSE   0x200u  /* course_deg */
#define TL_NMEA_HEADING  0x400u  /* heading_deg */

typedef struct {
    uint32_t valid;         /* TL_NMEA_* bits */
    char talker[3];         /* of the last sentence read, e.g. "GN" */
    char type[4];           /* of the last sentence read, e.g. "GGA" */
    uint32_t time_ms;       /* UTC milliseconds of the day (sub-ms digits dropped) */
    uint16_t year;          /* RMC ddmmyy: yy < 80 is 20yy, else 19yy */
    uint8_t month, day;
    uint8_t quality;        /* GGA fix quality 0..8 (0 = no fix) */
    uint8_t satellites;     /* GGA satellites in use */
    char status;            /* RMC 'A' (valid) or 'V' (warning) */
    double lat_deg;         /* north positive */
    double lon_deg;         /* east positive */
    double alt_m;           /* GGA altitude above mean sea level */
    double hdop;
    double speed_mps;       /* over ground, from RMC knots or VTG km/h */
    double course_deg;      /* over ground, true, clockwise from north */
    double heading_deg;     /* HDT true heading, clockwise from north */
} tl_nmea_fix_t;

/* Clear a fix (nothing valid). */
void tl_nmea_fix_clear(tl_nmea_fix_t *fix);

/* Parse one sentence ("$GPGGA,...*47", trailing CR/LF allowed). Returns
 * TL_OK (fix updated), TL_NMEA_IGNORED (unknown type, msg says which) or a
 * negative code with msg naming what is wrong: TL_ERR_NULL, TL_ERR_CORRUPT
 * (checksum differs: expected and found), TL_ERR_FORMAT (no checksum, too
 * long, bad character, wrong field count, a field that is not a number or
 * out of its range: the field is named). Reads no byte past the first NUL
 * nor past TL_NMEA_MAX_LEN + 3 characters. */
int tl_nmea_parse(const char *line, tl_nmea_fix_t *fix, char *msg, size_t msg_len);

/* The local ENU origin and the radii of curvature at it. */
typedef struct {
    int set;                /* 0 until defined */
    int has_alt;            /* 0: up is reported as 0 */
    double lat0_deg, lon0_deg, alt0_m;
    double cos_lat0;
    double m_per_deg_north; /* M(lat0) * pi / 180 */
    double m_per_deg_east;  /* N(lat0) * cos(lat0) * pi / 180 */
} tl_nmea_origin_t;

/* An undefined origin: the first fix tl_nmea_to_pose converts defines it. */
void tl_nmea_origin_clear(tl_nmea_origin_t *origin);
/* Define the origin (latitude within +-90, longitude within +-180). */
int tl_nmea_origin_set(tl_nmea_origin_t *origin, double lat_deg, double lon_deg,
                       double alt_m, int has_alt, char *msg, size_t msg_len);

typedef enum {
    TL_NMEA_HEADING_HDT = 0,    /* true heading (HDT) only */
    TL_NMEA_HEADING_COURSE = 1, /* course over ground (RMC/VTG) only */
    TL_NMEA_HEADING_BEST = 2    /* HDT if valid, else course over ground */
} tl_nmea_heading_source_t;

/* A heading in degrees clockwise from north as a REP-103 binary angle
 * (0 = east, counter-clockwise, 65536 per turn), rounded to nearest. */
uint16_t tl_nmea_heading_to_bam(double deg_cw_from_north);

/* Convert a fix to a pose around origin (defined from this fix if not yet
 * set). Needs TL_NMEA_POS and the chosen heading; z is alt - alt0 when both
 * the fix and the origin have an altitude, else 0. Errors (TL_ERR_NULL,
 * TL_ERR_INPUT) are named in msg; out is then unchanged. */
int tl_nmea_to_pose(tl_nmea_origin_t *origin, const tl_nmea_fix_t *fix,
                    tl_nmea_heading_source_t heading_source, tl_pose_t *out,
                    char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_NMEA_H */
