/*
 * Internal interfaces of the NMEA parser (nmea.c frames sentences,
 * nmea_fields.c reads their fields) and of the geodesy (nmea_enu.c). Not
 * installed.
 */
#ifndef TL_NMEA_INTERNAL_H
#define TL_NMEA_INTERNAL_H

#include "travlearn/nmea.h"

#define TL_NMEA_MAX_FIELDS 40

/* What the field readers report into: a field whose value is bad is
 * dropped (read as empty), counted, and the first one named in msg. */
typedef struct {
    char *msg;
    size_t msg_len;
    uint32_t dropped;
} tl_nmea_ctx_t;

/* Decode the fields of one sentence type into fix (a copy the caller
 * commits). f[0] is the address, f[1..nf] the fields. TL_OK, or
 * TL_ERR_FORMAT with msg when there are too few fields. */
typedef int (*tl_nmea_decoder_t)(char **f, int nf, tl_nmea_fix_t *fix, tl_nmea_ctx_t *ctx);
/* The decoder of a type ("GGA"), or NULL if the type is not read. */
tl_nmea_decoder_t tl_nmea_decoder(const char *type);
/* A sentence time in time_ms: starts a new epoch when it differs from the
 * fix's (the old epoch's fields expire; the date follows midnight). */
void tl_nmea_set_time(tl_nmea_fix_t *fix, uint32_t time_ms);

/* Deterministic trigonometry on doubles (+ - * / sqrt only). */
void tl_nmea_sincos_deg(double deg, double *s, double *c);
/* atan2(y, x) in degrees, (-180, 180]; 0 for (0, 0). */
double tl_nmea_atan2_deg(double y, double x);

#endif
