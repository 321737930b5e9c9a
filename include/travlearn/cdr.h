/*
 * CDR (XCDR1, little endian) as ROS 2 writes it: a 4-byte encapsulation
 * header 00 01 00 00, then the fields in order, each primitive aligned to
 * its own size relative to the byte after the header. Strings are a uint32
 * length that counts the terminating NUL, then the bytes and the NUL;
 * sequences are a uint32 count then the elements; fixed arrays have no
 * count; bool is one byte.
 *
 * Both sides keep a sticky error: after the first failure every further
 * call is a no-op (writer) or returns zero/NULL (reader), so an encoder or
 * decoder checks the status once per message instead of after every field.
 * The reader never reads outside [data, data + len).
 *
 * Part of the log layer (port/log/cdr.c); the bag importer decodes ROS 2
 * messages with it too.
 */
#ifndef TRAVLEARN_CDR_H
#define TRAVLEARN_CDR_H

#include <stddef.h>
#include <stdint.h>

#define TL_CDR_HEADER_SIZE 4u

/* ---- writer ---- */
typedef struct {
    uint8_t *buf;               /* malloc'd, grows as needed */
    size_t len;                 /* bytes written, header included */
    size_t cap;
    int err;                    /* 0 or a negative TL_ERR_* (sticky) */
} tl_cdr_writer_t;

/* Start a message: the writer must be zeroed (or previously used with
 * tl_cdr_writer_reset/free). Writes the encapsulation header; keeps any
 * buffer it already owns. */
void tl_cdr_writer_begin(tl_cdr_writer_t *w);
void tl_cdr_writer_free(tl_cdr_writer_t *w);
/* 0, or the first error (TL_ERR_NOMEM when the buffer could not grow,
 * TL_ERR_INPUT when a length does not fit a uint32). */
int tl_cdr_writer_status(const tl_cdr_writer_t *w);

void tl_cdr_put_u8(tl_cdr_writer_t *w, uint8_t v);
void tl_cdr_put_i8(tl_cdr_writer_t *w, int8_t v);
void tl_cdr_put_bool(tl_cdr_writer_t *w, int v);
void tl_cdr_put_u16(tl_cdr_writer_t *w, uint16_t v);
void tl_cdr_put_i16(tl_cdr_writer_t *w, int16_t v);
void tl_cdr_put_u32(tl_cdr_writer_t *w, uint32_t v);
void tl_cdr_put_i32(tl_cdr_writer_t *w, int32_t v);
void tl_cdr_put_u64(tl_cdr_writer_t *w, uint64_t v);
void tl_cdr_put_i64(tl_cdr_writer_t *w, int64_t v);
void tl_cdr_put_f32(tl_cdr_writer_t *w, float v);
void tl_cdr_put_f64(tl_cdr_writer_t *w, double v);
/* A NUL-terminated string (NULL writes ""). */
void tl_cdr_put_string(tl_cdr_writer_t *w, const char *s);
/* A sequence count (uint32). */
void tl_cdr_put_seq_len(tl_cdr_writer_t *w, size_t n);
/* n raw bytes (a uint8[N] fixed array or the body of a uint8[]). */
void tl_cdr_put_raw(tl_cdr_writer_t *w, const void *p, size_t n);
/* A uint8[] sequence: count then bytes. */
void tl_cdr_put_bytes(tl_cdr_writer_t *w, const void *p, size_t n);
/* Reserve n bytes and return where to write them (NULL on error), for
 * bulk data produced in place. */
uint8_t *tl_cdr_put_space(tl_cdr_writer_t *w, size_t n);

/* ---- reader ---- */
typedef struct {
    const uint8_t *data;
    size_t len;
    size_t pos;                 /* next byte to read */
    int err;                    /* 0 or a negative TL_ERR_* (sticky) */
    size_t err_pos;             /* where the first error happened */
} tl_cdr_reader_t;

/* Check the encapsulation header (CDR little endian, 00 01 xx xx).
 * Returns 0, TL_ERR_CORRUPT (too short) or TL_ERR_UNSUPPORTED (another
 * representation, e.g. big endian). */
int tl_cdr_reader_init(tl_cdr_reader_t *r, const uint8_t *data, size_t len);
int tl_cdr_reader_status(const tl_cdr_reader_t *r);
/* Bytes not yet read (0 after an error). */
size_t tl_cdr_remaining(const tl_cdr_reader_t *r);

uint8_t tl_cdr_get_u8(tl_cdr_reader_t *r);
int8_t tl_cdr_get_i8(tl_cdr_reader_t *r);
/* 0 or 1; any other byte is an error (TL_ERR_CORRUPT). */
uint8_t tl_cdr_get_bool(tl_cdr_reader_t *r);
uint16_t tl_cdr_get_u16(tl_cdr_reader_t *r);
int16_t tl_cdr_get_i16(tl_cdr_reader_t *r);
uint32_t tl_cdr_get_u32(tl_cdr_reader_t *r);
int32_t tl_cdr_get_i32(tl_cdr_reader_t *r);
uint64_t tl_cdr_get_u64(tl_cdr_reader_t *r);
int64_t tl_cdr_get_i64(tl_cdr_reader_t *r);
float tl_cdr_get_f32(tl_cdr_reader_t *r);
double tl_cdr_get_f64(tl_cdr_reader_t *r);
/* A string: returns a pointer into the buffer to a NUL-terminated text of
 * *len bytes (NUL not counted), or NULL on error (length 0, length beyond
 * the buffer, missing terminator or an embedded NUL). */
const char *tl_cdr_get_string(tl_cdr_reader_t *r, uint32_t *len);
/* A sequence count whose elements take at least min_elem_size bytes each
 * (at least 1 is assumed): a count the remaining bytes cannot hold is an
 * error, so a corrupt count never makes the caller allocate or loop. */
uint32_t tl_cdr_get_seq_len(tl_cdr_reader_t *r, size_t min_elem_size);
/* n raw bytes in place (NULL on error; a valid pointer for n == 0). */
const uint8_t *tl_cdr_get_raw(tl_cdr_reader_t *r, size_t n);
/* A uint8[] sequence in place: *n receives the count. */
const uint8_t *tl_cdr_get_bytes(tl_cdr_reader_t *r, uint32_t *n);
/* Align to a 1, 2, 4 or 8 byte boundary (the padding must be present). */
void tl_cdr_align(tl_cdr_reader_t *r, size_t a);

#endif /* TRAVLEARN_CDR_H */
