/*
 * MCAP reader: the tail, examined at open (footer, summary CRC), and the
 * summary it leads to: counts for tl_mcap_reader_summary, the records for
 * tl_mcap_reader_summary_next, and the anchors and chunk indexes that
 * next() and resynchronisation trust once the summary CRC verifies.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Anchors (from a verified summary)                                        */
/* ------------------------------------------------------------------------ */
static int anchor_cmp(const void *a, const void *b)
{
    const tl_mcap_anchor_t *x = (const tl_mcap_anchor_t *)a, *y = (const tl_mcap_anchor_t *)b;
    if (x->off != y->off)
        return x->off < y->off ? -1 : 1;
    /* Specific expectations first, so the dedup below keeps them. */
    if (x->op != y->op)
        return x->op > y->op ? -1 : 1;
    return x->len > y->len ? -1 : (x->len < y->len ? 1 : 0);
}

static int cidx_cmp(const void *a, const void *b)
{
    const tl_mcap_cidx_t *x = (const tl_mcap_cidx_t *)a, *y = (const tl_mcap_cidx_t *)b;
    return x->off < y->off ? -1 : (x->off > y->off ? 1 : 0);
}

/* The first anchor at or after off (n_anchors if none). */
size_t tl_mcap_rd_anchor_lower(const tl_mcap_reader_t *r, uint64_t off)
{
    size_t lo = 0, hi = r->n_anchors;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->anchors[mid].off < off)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

const tl_mcap_cidx_t *tl_mcap_rd_cidx_find(const tl_mcap_reader_t *r, uint64_t off)
{
    size_t lo = 0, hi = r->n_cidx;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->cidx[mid].off < off)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < r->n_cidx && r->cidx[lo].off == off ? &r->cidx[lo] : NULL;
}

static int add_anchor(tl_mcap_anchor_t *a, size_t *n, size_t cap, uint64_t off, uint64_t len,
                      uint8_t op)
{
    if (*n >= cap)
        return 0;
    a[*n].off = off;
    a[*n].len = len;
    a[*n].op = op;
    (*n)++;
    return 1;
}

/* An indexed record (attachment, metadata) at [off, off + len), when the
 * index is plausible within the data section ending at lim: an anchor at
 * the record and one where the next record must start. */
static void add_indexed_record(tl_mcap_anchor_t *a, size_t *n, size_t cap, uint64_t lim,
                               uint64_t off, uint64_t len, uint8_t op)
{
    if (off >= TL_MCAP_MAGIC_SIZE && off < lim && len <= lim - off &&
        len >= TL_MCAP_RECORD_PREFIX) {
        (void)add_anchor(a, n, cap, off, len, op);
        (void)add_anchor(a, n, cap, off + len, 0, 0);
    }
}

/* ------------------------------------------------------------------------ */
/* The tail and the summary, at open                                       */
/* ------------------------------------------------------------------------ */
static void summary_problem(tl_mcap_reader_t *r, const char *fmt, ...)
{
    va_list ap;
    r->summary_ok = 0;
    va_start(ap, fmt);
    vsnprintf(r->summary_msg, sizeof r->summary_msg, fmt, ap);
    va_end(ap);
}

/* Parse the loaded summary: counts, statistics, chunk indexes, anchors. */
static int load_summary_records(tl_mcap_reader_t *r)
{
    uint64_t i = 0, n = r->summary_len, lim = r->footer_off;
    size_t cap_a, n_a = 0, n_c = 0;
    const uint8_t *p = r->summary;
    tl_mcap_summary_t *s = &r->sum;

    /* Each summary record is at least 9 bytes and yields at most
     * (2 + 65535) anchors (a chunk index: chunk, MI run end and one per
     * message index); bound the allocation by the summary size. */
    cap_a = (size_t)(n / TL_MCAP_RECORD_PREFIX) * 4u + 4u;
    r->anchors = (tl_mcap_anchor_t *)calloc(cap_a, sizeof *r->anchors);
    r->cidx = (tl_mcap_cidx_t *)calloc((size_t)(n / TL_MCAP_RECORD_PREFIX) + 1u, sizeof *r->cidx);
    if (r->anchors == NULL || r->cidx == NULL)
        return tl_mcap_rd_fatal(r, TL_MCAP_ERR_NOMEM, 0, "%s: out of memory for the summary",
                                r->name);

    while (i < n) {
        tl_mcap_record_t rec;
        const char *bad = NULL;
        uint8_t op;
        uint64_t len;
        int pr;
        if (n - i < TL_MCAP_RECORD_PREFIX) {
            summary_problem(r, "summary record at byte %llu: incomplete",
                            (unsigned long long)r->tail_start + i);
            return TL_MCAP_OK;
        }
        op = p[i];
        len = le64(p + i + 1);
        if (len > n - i - TL_MCAP_RECORD_PREFIX) {
            summary_problem(r, "summary record at byte %llu: length runs past the footer",
                            (unsigned long long)r->tail_start + i);
            return TL_MCAP_OK;
        }
        pr = tl_mcap_parse_record(op, p + i + TL_MCAP_RECORD_PREFIX, len, &rec, &bad, NULL);
        if (pr < 0) {
            summary_problem(r, "summary %s at byte %llu: field %s runs past its end",
                            tl_mcap_opcode_name(op), (unsigned long long)r->tail_start + i,
                            bad);
            return TL_MCAP_OK;
        }
        if (pr > 0) {
            switch (op) {
            case TL_MCAP_OP_SCHEMA: s->n_schemas++; break;
            case TL_MCAP_OP_CHANNEL: s->n_channels++; break;
            case TL_MCAP_OP_STATISTICS:
                s->has_statistics = 1;
                s->statistics = rec.u.statistics;
                break;
            case TL_MCAP_OP_CHUNK_INDEX: {
                const tl_mcap_chunk_index_t *ci = &rec.u.chunk_index;
                uint32_t j;
                if (s->n_chunk_indexes == 0 || ci->message_start_time < s->chunks_start_time)
                    s->chunks_start_time = ci->message_start_time;
                if (s->n_chunk_indexes == 0 || ci->message_end_time > s->chunks_end_time)
                    s->chunks_end_time = ci->message_end_time;
                s->n_chunk_indexes++;
                /* Only plausible entries become anchors. */
                if (ci->chunk_start_offset < TL_MCAP_MAGIC_SIZE || ci->chunk_start_offset > lim ||
                    ci->chunk_length > lim - ci->chunk_start_offset ||
                    ci->chunk_length < TL_MCAP_RECORD_PREFIX)
                    break;
                r->cidx[n_c].off = ci->chunk_start_offset;
                r->cidx[n_c].len = ci->chunk_length;
                r->cidx[n_c].t0 = ci->message_start_time;
                r->cidx[n_c].t1 = ci->message_end_time;
                r->cidx[n_c].usize = ci->uncompressed_size;
                r->cidx[n_c].csize = ci->compressed_size;
                n_c++;
                (void)add_anchor(r->anchors, &n_a, cap_a, ci->chunk_start_offset,
                                 ci->chunk_length, TL_MCAP_OP_CHUNK);
                if (ci->message_index_length <= lim - ci->chunk_start_offset - ci->chunk_length)
                    (void)add_anchor(r->anchors, &n_a, cap_a,
                                     ci->chunk_start_offset + ci->chunk_length +
                                         ci->message_index_length, 0, 0);
                for (j = 0; j < ci->message_index_offsets.count; j++) {
                    uint64_t mo;
                    tl_mcap_idmap_get(&ci->message_index_offsets, j, NULL, &mo);
                    if (mo >= TL_MCAP_MAGIC_SIZE && mo < lim &&
                        !add_anchor(r->anchors, &n_a, cap_a, mo, 0, TL_MCAP_OP_MESSAGE_INDEX))
                        break;
                }
                break;
            }
            case TL_MCAP_OP_ATTACHMENT_INDEX: {
                s->n_attachment_indexes++;
                add_indexed_record(r->anchors, &n_a, cap_a, lim, rec.u.attachment_index.offset,
                                   rec.u.attachment_index.length, TL_MCAP_OP_ATTACHMENT);
                break;
            }
            case TL_MCAP_OP_METADATA_INDEX: {
                s->n_metadata_indexes++;
                add_indexed_record(r->anchors, &n_a, cap_a, lim, rec.u.metadata_index.offset,
                                   rec.u.metadata_index.length, TL_MCAP_OP_METADATA);
                break;
            }
            default:
                break;
            }
        }
        i += TL_MCAP_RECORD_PREFIX + len;
    }

    /* DataEnd sits right before the summary (if it is there: a writer
     * may pad it), the footer after it. A 4-byte record ending right at
     * the summary is taken as the DataEnd even with another opcode: no
     * other record of the spec is that small, and a damaged DataEnd opcode
     * would otherwise read as an unknown record, skipped silently. */
    if (r->tail_start >= TL_MCAP_MAGIC_SIZE + 13u) {
        uint8_t de[TL_MCAP_RECORD_PREFIX];
        int rc = tl_mcap_rd_read(r, r->tail_start - 13u, de, sizeof de);
        if (rc != TL_MCAP_OK)
            return rc;
        if (le64(de + 1) == 4u)
            (void)add_anchor(r->anchors, &n_a, cap_a, r->tail_start - 13u, 13u,
                             TL_MCAP_OP_DATA_END);
    }
    (void)add_anchor(r->anchors, &n_a, cap_a, r->tail_start, 0, 0);
    (void)add_anchor(r->anchors, &n_a, cap_a, r->footer_off, 0, TL_MCAP_OP_FOOTER);

    qsort(r->anchors, n_a, sizeof *r->anchors, anchor_cmp);
    {
        size_t a, b = 0;
        for (a = 0; a < n_a; a++)
            if (b == 0 || r->anchors[b - 1].off != r->anchors[a].off)
                r->anchors[b++] = r->anchors[a];
        n_a = b;
    }
    qsort(r->cidx, n_c, sizeof *r->cidx, cidx_cmp);
    r->n_anchors = n_a;
    r->n_cidx = n_c;
    return TL_MCAP_OK;
}

int tl_mcap_rd_examine_tail(tl_mcap_reader_t *r)
{
    uint8_t t[TL_MCAP_RECORD_PREFIX + 20 + TL_MCAP_MAGIC_SIZE];
    uint64_t fo, start, crc_end;
    int rc;
    tl_mcap_footer_t *f = &r->footer;

    r->sum.problem = r->summary_msg;
    snprintf(r->summary_msg, sizeof r->summary_msg, "no footer: the file is truncated");
    if (r->size < TL_MCAP_MAGIC_SIZE + sizeof t)
        return TL_MCAP_OK;
    fo = r->size - sizeof t;
    rc = tl_mcap_rd_read(r, fo, t, sizeof t);
    if (rc != TL_MCAP_OK)
        return rc;
    if (t[0] != TL_MCAP_OP_FOOTER || le64(t + 1) != 20u ||
        memcmp(t + 29, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE) != 0)
        return TL_MCAP_OK;
    r->has_footer = 1;
    r->footer_off = fo;
    f->summary_start = le64(t + 9);
    f->summary_offset_start = le64(t + 17);
    f->summary_crc = le32(t + 25);
    r->sum.has_footer = 1;
    r->sum.footer = *f;

    /* The summary CRC runs from the summary (or the summary offsets, or
     * the footer) through the footer's summary_offset_start. */
    start = f->summary_start ? f->summary_start
                             : (f->summary_offset_start ? f->summary_offset_start : fo);
    if (start < TL_MCAP_MAGIC_SIZE || start > fo ||
        (f->summary_offset_start != 0 &&
         (f->summary_offset_start < start || f->summary_offset_start > fo))) {
        summary_problem(r, "footer at byte %llu: summary_start %llu / summary_offset_start "
                        "%llu out of range", (unsigned long long)fo,
                        (unsigned long long)f->summary_start,
                        (unsigned long long)f->summary_offset_start);
        return TL_MCAP_OK;
    }
    r->tail_start = start;
    crc_end = fo + 25u;
    if (r->opt.verify_crcs && f->summary_crc != 0) {
        uint32_t crc = 0;
        rc = tl_mcap_rd_crc(r, start, crc_end - start, &crc);
        if (rc != TL_MCAP_OK)
            return rc;
        if (crc != f->summary_crc) {
            summary_problem(r, "footer at byte %llu: summary CRC mismatch (stored 0x%08lx, "
                            "computed 0x%08lx)", (unsigned long long)fo,
                            (unsigned long)f->summary_crc, (unsigned long)crc);
            return TL_MCAP_OK;
        }
    }
    r->summary_ok = 1;
    r->summary_msg[0] = '\0';
    r->summary_len = fo - start;
    if (r->summary_len > r->opt.max_record_bytes) {
        summary_problem(r, "summary of %llu bytes is larger than the limit",
                        (unsigned long long)r->summary_len);
        return TL_MCAP_OK;
    }
    rc = tl_mcap_rd_view(r, start, r->summary_len, &r->summary_buf, &r->summary);
    if (rc != TL_MCAP_OK)
        return rc;
    rc = load_summary_records(r);
    if (rc != TL_MCAP_OK)
        return rc;
    r->sum.summary_ok = r->summary_ok;
    if (!r->summary_ok) {
        free(r->anchors);
        free(r->cidx);
        r->anchors = NULL;
        r->cidx = NULL;
        r->n_anchors = r->n_cidx = 0;
    }
    return TL_MCAP_OK;
}

/* ------------------------------------------------------------------------ */
/* The summary API                                                          */
/* ------------------------------------------------------------------------ */
int tl_mcap_reader_summary(tl_mcap_reader_t *r, tl_mcap_summary_t *sum)
{
    if (r == NULL || sum == NULL)
        return TL_MCAP_ERR_NULL;
    *sum = r->sum;
    sum->problem = r->summary_msg;
    if (!r->has_footer)
        return TL_MCAP_ERR_TRUNCATED;
    return r->summary_ok ? TL_MCAP_OK : TL_MCAP_ERR_CORRUPT;
}

int tl_mcap_reader_summary_next(tl_mcap_reader_t *r, uint64_t *cursor, tl_mcap_record_t *rec)
{
    const uint8_t *p;
    uint64_t len;
    const char *bad = NULL;
    int pr;
    if (r == NULL || cursor == NULL || rec == NULL)
        return TL_MCAP_ERR_NULL;
    if (!r->has_footer)
        return TL_MCAP_ERR_TRUNCATED;
    if (!r->summary_ok || r->summary == NULL)
        return TL_MCAP_ERR_CORRUPT;
    for (;;) {
        if (*cursor >= r->summary_len)
            return TL_MCAP_END;
        if (r->summary_len - *cursor < TL_MCAP_RECORD_PREFIX)
            return TL_MCAP_ERR_CORRUPT;
        p = r->summary + *cursor;
        len = le64(p + 1);
        if (len > r->summary_len - *cursor - TL_MCAP_RECORD_PREFIX)
            return TL_MCAP_ERR_CORRUPT;
        pr = tl_mcap_parse_record(p[0], p + TL_MCAP_RECORD_PREFIX, len, rec, &bad, NULL);
        rec->offset = r->tail_start + *cursor;
        rec->in_chunk = 0;
        rec->chunk_offset = 0;
        rec->chunk_data_offset = 0;
        *cursor += TL_MCAP_RECORD_PREFIX + len;
        if (pr < 0)
            return TL_MCAP_ERR_CORRUPT;
        if (pr > 0)
            return TL_MCAP_OK;
    }
}
