/*
 * travlearn config files and the config field table.
 *
 * A config file is text, one setting per line:
 *
 *     # comment (also after a value)
 *     window = 16
 *     cam_pitch = 1820
 *
 * Keys are the field names of tl_config_t (travlearn/core.h); values are
 * decimal integers within the field's type (binary-angle fields, cam_pitch
 * and cam_roll, also take -32768..-1 for angles below zero). Settings
 * apply on top of the config the caller passes in, so a file may hold just
 * the fields it changes. An unknown key, a bad or out-of-range value or a
 * key given twice is an error naming the line and the key; a resulting
 * config that tl_config_check refuses is an error naming the field.
 *
 * The same table names every field in log metadata, so the two stay
 * complete together. Port code (stdio).
 */
#ifndef TRAVLEARN_CONFIG_FILE_H
#define TRAVLEARN_CONFIG_FILE_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    TL_CFG_U8 = 0,
    TL_CFG_U16,
    TL_CFG_I16,
    TL_CFG_U32,
    TL_CFG_I32,
    TL_CFG_ANGLE                /* uint16 binary angle; files may write it signed */
} tl_config_type_t;

typedef struct {
    const char *name;           /* as in tl_config_t */
    size_t offset;              /* offsetof(tl_config_t, name) */
    tl_config_type_t type;
} tl_config_field_t;

/* Every field of tl_config_t, in declaration order (reserved ones too, so
 * the table covers every byte the state digest sees). */
extern const tl_config_field_t tl_config_fields[];
extern const size_t tl_config_field_count;

/* The field called name, or NULL. */
const tl_config_field_t *tl_config_field_find(const char *name);
/* The field's value (unsigned types zero-extended, signed sign-extended). */
int64_t tl_config_field_get(const tl_config_t *cfg, const tl_config_field_t *f);
/* Set a field; TL_ERR_INPUT (cfg unchanged) when v does not fit its type. */
int tl_config_field_set(tl_config_t *cfg, const tl_config_field_t *f, int64_t v);
/* Parse a decimal integer (optional sign, nothing else around it) and set
 * the field. TL_ERR_INPUT when the text is not a number or out of range. */
int tl_config_field_parse(tl_config_t *cfg, const tl_config_field_t *f, const char *text);

/* Parse config text (len bytes, need not be NUL-terminated) onto *cfg.
 * `origin` names the text in messages (e.g. the file path). On error *cfg
 * is unchanged and msg says "origin:LINE: key 'foo': ...". Returns TL_OK,
 * TL_ERR_INPUT (syntax, key or value) or TL_ERR_CONFIG (tl_config_check
 * refused the result; msg names the field and the line that set it). */
int tl_config_parse(const char *text, size_t len, const char *origin, tl_config_t *cfg,
                    char *msg, size_t msg_len);
/* Read and parse a file (TL_ERR_IO when it cannot be read). */
int tl_config_file_read(const char *path, tl_config_t *cfg, char *msg, size_t msg_len);
/* Write every field as "name = value", one per line, readable by
 * tl_config_file_read. */
int tl_config_file_write(const char *path, const tl_config_t *cfg, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_CONFIG_FILE_H */
