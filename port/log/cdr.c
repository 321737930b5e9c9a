/* CDR (XCDR1, little endian) encoder and bounds-checked decoder. */
#include "travlearn/cdr.h"

#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

/* ---- writer ------------------------------------------------------------ */

static int grow(tl_cdr_writer_t *w, size_t extra)
{
    size_t need, cap;
    uint8_t *nb;
    if (w->err)
        return 0;
    if (extra > SIZE_MAX - w->len) {
        w->err = TL_ERR_NOMEM;
        return 0;
    }
    need = w->len + extra;
    if (need <= w->cap)
        return 1;
    cap = w->cap ? w->cap : 256u;
    while (cap < need)
        cap = cap > SIZE_MAX / 2 ? need : cap * 2;
    nb = (uint8_t *)realloc(w->buf, cap);
    if (!nb) {
        w->err = TL_ERR_NOMEM;
        return 0;
    }
    w->buf = nb;
    w->cap = cap;
    return 1;
}

/* Pad with zeros so the next field starts at a multiple of a, counted from
 * the byte after the encapsulation header. */
static void put_align(tl_cdr_writer_t *w, size_t a)
{
    size_t rel = w->len - TL_CDR_HEADER_SIZE;
    size_t pad = (a - rel % a) % a;
    if (pad && grow(w, pad)) {
        memset(w->buf + w->len, 0, pad);
        w->len += pad;
    }
}

static void put_le(tl_cdr_writer_t *w, uint64_t v, size_t n)
{
    size_t i;
    put_align(w, n);
    if (!grow(w, n))
        return;
    for (i = 0; i < n; i++)
        w->buf[w->len + i] = (uint8_t)(v >> (8u * i));
    w->len += n;
}

void tl_cdr_writer_begin(tl_cdr_writer_t *w)
{
    w->len = 0;
    w->err = 0;
    if (!grow(w, TL_CDR_HEADER_SIZE))
        return;
    w->buf[0] = 0x00; /* CDR_LE representation identifier */
    w->buf[1] = 0x01;
    w->buf[2] = 0x00; /* options */
    w->buf[3] = 0x00;
    w->len = TL_CDR_HEADER_SIZE;
}

void tl_cdr_writer_free(tl_cdr_writer_t *w)
{
    free(w->buf);
    w->buf = NULL;
    w->len = w->cap = 0;
    w->err = 0;
}

int tl_cdr_writer_status(const tl_cdr_writer_t *w) { return w->err; }

void tl_cdr_put_u8(tl_cdr_writer_t *w, uint8_t v) { put_le(w, v, 1); }
void tl_cdr_put_i8(tl_cdr_writer_t *w, int8_t v) { put_le(w, (uint8_t)v, 1); }
void tl_cdr_put_bool(tl_cdr_writer_t *w, int v) { put_le(w, v ? 1u : 0u, 1); }
void tl_cdr_put_u16(tl_cdr_writer_t *w, uint16_t v) { put_le(w, v, 2); }
void tl_cdr_put_i16(tl_cdr_writer_t *w, int16_t v) { put_le(w, (uint16_t)v, 2); }
void tl_cdr_put_u32(tl_cdr_writer_t *w, uint32_t v) { put_le(w, v, 4); }
void tl_cdr_put_i32(tl_cdr_writer_t *w, int32_t v) { put_le(w, (uint32_t)v, 4); }
void tl_cdr_put_u64(tl_cdr_writer_t *w, uint64_t v) { put_le(w, v, 8); }
void tl_cdr_put_i64(tl_cdr_writer_t *w, int64_t v) { put_le(w, (uint64_t)v, 8); }

void tl_cdr_put_f32(tl_cdr_writer_t *w, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits); /* IEEE-754 binary32 on every target we build for */
    put_le(w, bits, 4);
}

void tl_cdr_put_f64(tl_cdr_writer_t *w, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    put_le(w, bits, 8);
}

void tl_cdr_put_seq_len(tl_cdr_writer_t *w, size_t n)
{
    if (n > UINT32_MAX) {
        if (!w->err)
            w->err = TL_ERR_INPUT;
        return;
    }
    put_le(w, (uint32_t)n, 4);
}

void tl_cdr_put_raw(tl_cdr_writer_t *w, const void *p, size_t n)
{
    if (n == 0 || !grow(w, n))
        return;
    memcpy(w->buf + w->len, p, n);
    w->len += n;
}

void tl_cdr_put_string(tl_cdr_writer_t *w, const char *s)
{
    size_t n = s ? strlen(s) : 0;
    if (n >= UINT32_MAX) {
        if (!w->err)
            w->err = TL_ERR_INPUT;
        return;
    }
    tl_cdr_put_seq_len(w, n + 1);
    tl_cdr_put_raw(w, s, n);
    tl_cdr_put_u8(w, 0);
}

void tl_cdr_put_bytes(tl_cdr_writer_t *w, const void *p, size_t n)
{
    tl_cdr_put_seq_len(w, n);
    tl_cdr_put_raw(w, p, n);
}

uint8_t *tl_cdr_put_space(tl_cdr_writer_t *w, size_t n)
{
    uint8_t *p;
    if (!grow(w, n))
        return NULL;
    p = w->buf + w->len;
    w->len += n;
    return p;
}

/* ---- reader ------------------------------------------------------------ */

static void fail(tl_cdr_reader_t *r, int err)
{
    if (!r->err) {
        r->err = err;
        r->err_pos = r->pos;
    }
}

int tl_cdr_reader_init(tl_cdr_reader_t *r, const uint8_t *data, size_t len)
{
    r->data = data;
    r->len = data ? len : 0;
    r->pos = 0;
    r->err = 0;
    r->err_pos = 0;
    if (r->len < TL_CDR_HEADER_SIZE) {
        fail(r, TL_ERR_CORRUPT);
        return r->err;
    }
    /* 0x0001 = CDR_LE; 0x0000 (CDR_BE) and the XCDR2 identifiers are not
     * what ROS 2 writes by default and are refused rather than misread. */
    if (data[0] != 0x00 || data[1] != 0x01) {
        fail(r, TL_ERR_UNSUPPORTED);
        return r->err;
    }
    r->pos = TL_CDR_HEADER_SIZE;
    return 0;
}

int tl_cdr_reader_status(const tl_cdr_reader_t *r) { return r->err; }

size_t tl_cdr_remaining(const tl_cdr_reader_t *r) { return r->err ? 0 : r->len - r->pos; }

void tl_cdr_align(tl_cdr_reader_t *r, size_t a)
{
    size_t rel, pad;
    if (r->err || a <= 1)
        return;
    rel = r->pos - TL_CDR_HEADER_SIZE;
    pad = (a - rel % a) % a;
    if (pad > r->len - r->pos) {
        fail(r, TL_ERR_CORRUPT);
        return;
    }
    r->pos += pad;
}

static uint64_t get_le(tl_cdr_reader_t *r, size_t n)
{
    uint64_t v = 0;
    size_t i;
    tl_cdr_align(r, n);
    if (r->err)
        return 0;
    if (n > r->len - r->pos) {
        fail(r, TL_ERR_CORRUPT);
        return 0;
    }
    for (i = 0; i < n; i++)
        v |= (uint64_t)r->data[r->pos + i] << (8u * i);
    r->pos += n;
    return v;
}

uint8_t tl_cdr_get_u8(tl_cdr_reader_t *r) { return (uint8_t)get_le(r, 1); }
int8_t tl_cdr_get_i8(tl_cdr_reader_t *r)
{
    uint8_t u = (uint8_t)get_le(r, 1);
    return (int8_t)(u < 0x80u ? (int)u : (int)u - 256);
}

uint8_t tl_cdr_get_bool(tl_cdr_reader_t *r)
{
    uint8_t v = (uint8_t)get_le(r, 1);
    if (v > 1u) {
        r->pos--;
        fail(r, TL_ERR_CORRUPT);
        return 0;
    }
    return v;
}

uint16_t tl_cdr_get_u16(tl_cdr_reader_t *r) { return (uint16_t)get_le(r, 2); }
uint32_t tl_cdr_get_u32(tl_cdr_reader_t *r) { return (uint32_t)get_le(r, 4); }
uint64_t tl_cdr_get_u64(tl_cdr_reader_t *r) { return get_le(r, 8); }

/* Two's complement conversions written out so they are defined behaviour. */
int16_t tl_cdr_get_i16(tl_cdr_reader_t *r)
{
    uint16_t u = (uint16_t)get_le(r, 2);
    return (int16_t)(u < 0x8000u ? (int32_t)u : (int32_t)u - 65536);
}

int32_t tl_cdr_get_i32(tl_cdr_reader_t *r)
{
    uint32_t u = (uint32_t)get_le(r, 4);
    return u < 0x80000000u ? (int32_t)u : (int32_t)(u - 0x80000000u) - (int32_t)0x7FFFFFFF - 1;
}

int64_t tl_cdr_get_i64(tl_cdr_reader_t *r)
{
    uint64_t u = get_le(r, 8);
    return u < 0x8000000000000000u ? (int64_t)u
                                   : (int64_t)(u - 0x8000000000000000u) - INT64_MAX - 1;
}

float tl_cdr_get_f32(tl_cdr_reader_t *r)
{
    uint32_t bits = (uint32_t)get_le(r, 4);
    float v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

double tl_cdr_get_f64(tl_cdr_reader_t *r)
{
    uint64_t bits = get_le(r, 8);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

const uint8_t *tl_cdr_get_raw(tl_cdr_reader_t *r, size_t n)
{
    const uint8_t *p;
    if (r->err)
        return NULL;
    if (n > r->len - r->pos) {
        fail(r, TL_ERR_CORRUPT);
        return NULL;
    }
    p = r->data + r->pos;
    r->pos += n;
    return p;
}

uint32_t tl_cdr_get_seq_len(tl_cdr_reader_t *r, size_t min_elem_size)
{
    size_t start = r->pos;
    uint32_t n = (uint32_t)get_le(r, 4);
    if (min_elem_size == 0)
        min_elem_size = 1;
    if (r->err)
        return 0;
    if (n > (r->len - r->pos) / min_elem_size) {
        r->pos = start;
        fail(r, TL_ERR_CORRUPT);
        return 0;
    }
    return n;
}

const char *tl_cdr_get_string(tl_cdr_reader_t *r, uint32_t *len)
{
    size_t start;
    uint32_t n;
    const uint8_t *p;
    if (len)
        *len = 0;
    tl_cdr_align(r, 4);
    start = r->pos;
    n = tl_cdr_get_seq_len(r, 1);
    if (r->err)
        return NULL;
    if (n == 0) {
        r->pos = start;
        fail(r, TL_ERR_CORRUPT);
        return NULL;
    }
    p = tl_cdr_get_raw(r, n);
    if (!p)
        return NULL;
    if (p[n - 1] != 0 || memchr(p, 0, n - 1) != NULL) {
        r->pos = start;
        fail(r, TL_ERR_CORRUPT);
        return NULL;
    }
    if (len)
        *len = n - 1;
    return (const char *)p;
}

const uint8_t *tl_cdr_get_bytes(tl_cdr_reader_t *r, uint32_t *n)
{
    uint32_t count = tl_cdr_get_seq_len(r, 1);
    const uint8_t *p;
    if (n)
        *n = 0;
    if (r->err)
        return NULL;
    p = tl_cdr_get_raw(r, count);
    if (p && n)
        *n = count;
    return p;
}
