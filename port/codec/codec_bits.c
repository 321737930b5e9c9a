/*
 * Output buffers, the bit writer's reservations and end, the bit reader's
 * start and end (the bit functions are inline in codec_internal.h).
 */
#include <stdlib.h>
#include <string.h>

#include "codec_internal.h"

void tl_codec_buf_free(tl_codec_buf_t *b)
{
    if (b == NULL) {
        return;
    }
    free(b->data);
    memset(b, 0, sizeof(*b));
}

void tl_bw_init(tl_bw_t *w, tl_codec_buf_t *out, size_t keep)
{
    w->acc = 0;
    w->n = 0;
    w->out = out;
    out->len = keep;
}

int tl_bw_reserve(tl_bw_t *w, size_t bits)
{
    tl_codec_buf_t *b = w->out;
    size_t need = bits / 8u + 2u;
    size_t cap;
    uint8_t *n;
    if (b->cap >= b->len && b->cap - b->len >= need) {
        return TL_OK;
    }
    cap = b->cap ? b->cap : 4096u;
    while (cap - b->len < need) {
        if (cap > (size_t)-1 / 2u) {
            return TL_ERR_NOMEM;
        }
        cap *= 2u;
    }
    n = (uint8_t *)realloc(b->data, cap);
    if (n == NULL) {
        return TL_ERR_NOMEM;
    }
    b->data = n;
    b->cap = cap;
    return TL_OK;
}

void tl_bw_finish(tl_bw_t *w)
{
    if (w->n > 0u) {
        tl_bw_put(w, 0, 8u - w->n);
    }
}

void tl_br_init(tl_br_t *r, const uint8_t *data, size_t len)
{
    r->p = data;
    r->end = data + len;
    r->acc = 0;
    r->n = 0;
    r->overrun = 0;
}

int tl_br_finish(const tl_br_t *r)
{
    /* Bits still in the accumulator that came from the stream are the last
     * byte's padding: fewer than 8, and zero. */
    uint32_t from_stream = r->n >= 8u * r->overrun ? r->n - 8u * r->overrun : 0u;
    if (r->p != r->end || r->n < 8u * r->overrun) {
        return TL_ERR_CORRUPT;
    }
    if (from_stream >= 8u) {
        return TL_ERR_CORRUPT;
    }
    if (from_stream > 0u && (r->acc >> (64u - from_stream)) != 0u) {
        return TL_ERR_CORRUPT;
    }
    return TL_OK;
}
