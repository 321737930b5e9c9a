/*
 * travlearn config files and the config field table.
 *
 * A config file is text, one setting per line, in the units people use:
 *
 *     # comment (also after a value)
 *     cam_height = 1.15 m
 *     cam_pitch = 10 deg
 *     match_distance = 2.0
 *     window = 16
 *
 * Keys are the config_file names of the fields (tl_config_fields[].key:
 * the field names of tl_config_t without their fixed-point suffix, e.g.
 * cam_height for cam_height_mm). Values:
 *  - lengths in m, cm or mm, and angles in deg: the unit is required, so
 *    that `cam_pitch = 10` (degrees? the binary angle 10?) is refused,
 *    naming the unit to use;
 *  - pixels as a number with an optional `px`;
 *  - ratios, distances and weights as plain numbers (match_distance = 1.0,
 *    purity = 0.95), counts as whole numbers, flags as 0/1 or false/true.
 * Each value is converted to the core's integer exactly, rounded to the
 * nearest integer with ties away from zero (docs/config.md gives every
 * field's conversion: raw = value x scale). A value out of range, or one
 * tl_config_check refuses, is an error naming the line and the key and
 * giving the allowed range in the key's units. Settings apply on top of
 * the config the caller passes in, so a file may hold just the fields it
 * changes. An unknown key, a key given twice, a raw field name
 * (cam_height_mm) or a bad value is an error naming the line and the key.
 *
 * Logs keep the integer fields (tl_config_fields[].name in log metadata),
 * so replay stays bit-exact; this table names both and converts between
 * them. Port code (stdio).
 */
#ifndef TRAVLEARN_CONFIG_FILE_H
#define TRAVLEARN_CONFIG_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "travlearn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a field is stored in tl_config_t. */
typedef enum {
    TL_CFG_U8 = 0,
    TL_CFG_U16,
    TL_CFG_I16,
    TL_CFG_U32,
    TL_CFG_I32,
    TL_CFG_ANGLE                /* uint16 binary angle, read as signed (int16) */
} tl_config_type_t;

/* What a field means, and so how config files write it. */
typedef enum {
    TL_UNIT_NONE = 0,           /* not in config files (reserved fields) */
    TL_UNIT_PX,                 /* whole pixels; "px" optional */
    TL_UNIT_PX_MILLI,           /* pixels, stored in thousandths; "px" optional */
    TL_UNIT_LENGTH_MM,          /* a length in m, cm or mm (required), stored in mm */
    TL_UNIT_ANGLE,              /* degrees ("deg" required), stored as a binary angle */
    TL_UNIT_COUNT,              /* a whole number */
    TL_UNIT_FLAG,               /* 0 or 1 (false or true) */
    TL_UNIT_Q20,                /* a plain number, stored x 2^20 */
    TL_UNIT_Q16,                /* a plain ratio, stored x 2^16 */
    TL_UNIT_PERMILLE,           /* a plain ratio, stored x 1000 */
    TL_UNIT_W256                /* a plain weight, stored x 256 */
} tl_config_unit_t;

typedef struct {
    const char *name;           /* as in tl_config_t; the key in log metadata */
    size_t offset;              /* offsetof(tl_config_t, name) */
    tl_config_type_t type;
    const char *key;            /* the key in config files; NULL for reserved fields */
    tl_config_unit_t unit;
    const char *doc;            /* what it does, one sentence */
} tl_config_field_t;

/* Every field of tl_config_t, in declaration order (reserved ones too, so
 * the table covers every byte the state digest sees): TL_CONFIG_FIELD_COUNT
 * entries. */
#define TL_CONFIG_FIELD_COUNT 37
extern const tl_config_field_t tl_config_fields[];
extern const size_t tl_config_field_count;

/* ---- raw integers (log metadata) ---------------------------------------- */

/* The field called name (tl_config_t's name), or NULL. */
const tl_config_field_t *tl_config_field_find(const char *name);
/* The field whose config-file key is key, or NULL. */
const tl_config_field_t *tl_config_field_find_key(const char *key);
/* The field's value (unsigned types zero-extended, signed sign-extended;
 * an ANGLE as its uint16). */
int64_t tl_config_field_get(const tl_config_t *cfg, const tl_config_field_t *f);
/* The values a type holds: its C type's range (an ANGLE: -32768..65535,
 * negatives wrapping to the binary angle). */
void tl_config_type_range(tl_config_type_t t, int64_t *lo, int64_t *hi);
/* Fields added after logs were first written (the labeller's ground
 * settings): 1 and *v the value that reproduces what a log without the
 * field did (a reader fills it in), else 0: every other field must be in a
 * log. */
int tl_config_field_absent(const tl_config_field_t *f, int64_t *v);
/* Set a field; TL_ERR_INPUT (cfg unchanged) when v does not fit its type
 * (an ANGLE takes -32768..65535, negatives wrapping). */
int tl_config_field_set(tl_config_t *cfg, const tl_config_field_t *f, int64_t v);
/* Parse a decimal integer (optional sign, nothing else around it) and set
 * the field: the raw form logs record. TL_ERR_INPUT when the text is not a
 * number or out of range. */
int tl_config_field_parse(tl_config_t *cfg, const tl_config_field_t *f, const char *text);

/* ---- units (port/common/config_units.c) ---------------------------------- */

/* The unit a field's values are written in ("m", "deg", "px", "" for plain
 * numbers) and its scale: raw = value x num / den, exactly (for lengths
 * the value is in metres). */
const char *tl_config_unit_name(tl_config_unit_t unit);
void tl_config_unit_scale(tl_config_unit_t unit, int64_t *num, int64_t *den);
/* The field's value as a config file writes it ("1.15 m", "10 deg",
 * "0.15"): the shortest decimal that reads back to the same integer.
 * Returns the length (snprintf's), buf always terminated. */
int tl_config_field_format(const tl_config_t *cfg, const tl_config_field_t *f, char *buf,
                           size_t len);
/* The same for a raw value of the field (in its signed reading for
 * angles and signed types). */
int tl_config_format_raw(const tl_config_field_t *f, int64_t raw, char *buf, size_t len);
/* Parse a value in the field's units ("1.15 m", "10 deg", "0.5") to its
 * raw integer (*raw, signed reading). TL_ERR_INPUT with why saying what is
 * wrong ("needs a unit: deg"); the range of the type is checked, not the
 * config's (tl_config_field_range). */
int tl_config_parse_value(const tl_config_field_t *f, const char *text, int64_t *raw, char *why,
                          size_t why_len);
/* The raw values (signed reading for angles and signed types) the field
 * may take with every other field as in cfg: tl_config_check's interval,
 * found by bisection around a value it accepts. 0 on success, -1 when no
 * accepted value was found (another field of cfg is invalid). */
int tl_config_field_range(const tl_config_t *cfg, const tl_config_field_t *f, int64_t *lo,
                          int64_t *hi);
/* "lo .. hi UNIT" in the field's units into buf (the range as above, or
 * the type's when none is found). */
int tl_config_field_range_text(const tl_config_t *cfg, const tl_config_field_t *f, char *buf,
                               size_t len);

/* ---- files (port/common/config_file.c) ------------------------------------ */

/* Parse config text (len bytes, need not be NUL-terminated) onto *cfg.
 * `origin` names the text in messages (e.g. the file path). On error *cfg
 * is unchanged and msg says "origin:LINE: key 'foo': ...". Returns TL_OK,
 * TL_ERR_INPUT (syntax, key or value) or TL_ERR_CONFIG (tl_config_check
 * refused the result; msg names the field, the line that set it and the
 * allowed range). */
int tl_config_parse(const char *text, size_t len, const char *origin, tl_config_t *cfg,
                    char *msg, size_t msg_len);
/* Read and parse a file (TL_ERR_IO when it cannot be read). */
int tl_config_file_read(const char *path, tl_config_t *cfg, char *msg, size_t msg_len);
/* Write every settable field as "key = value unit", one per line, readable
 * by tl_config_file_read to the same bits. */
int tl_config_file_write(const char *path, const tl_config_t *cfg, char *msg, size_t msg_len);
/* The same lines to a stream (e.g. `travlearn info`), each indented by
 * indent; with raw, each line also names the integer the log records. */
void tl_config_print(FILE *fp, const tl_config_t *cfg, const char *indent, int raw);

/* ---- the reference (port/common/config_ref.c) ------------------------------ */

/* docs/config.md: every field with its key, unit, default, range, raw
 * field and scale, and what it does, generated from this table and
 * tl_config_default / tl_config_check. Returns 0 or -1 on a write error. */
int tl_config_reference_write(FILE *fp);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_CONFIG_FILE_H */
