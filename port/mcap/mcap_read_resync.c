/*
 * MCAP reader: damage reports, and where reading goes on after damage
 * (SKIP mode): after the damaged record when its length can be trusted, at
 * the next anchor of a verified summary, else at the next chunk whose CRC
 * verifies (see mcap_read.c for the whole approach).
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Resume points                                                            */
/* ------------------------------------------------------------------------ */
/* A weak check of a resume point: the record at p parses, and the one
 * after it starts plausibly. Returns 1 yes, 0 no, -1 fatal I/O. */
static int probe_weak(tl_mcap_reader_t *r, uint64_t p)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t lim = tl_mcap_rd_data_limit(r), len, next;
    const uint8_t *content;
    tl_mcap_record_t rec;
    const char *bad = NULL;
    uint8_t op;
    if (p == lim)
        return 1;                /* the footer, or the end of a cut file */
    if (p > lim || lim - p < TL_MCAP_RECORD_PREFIX)
        return 0;
    if (tl_mcap_rd_read(r, p, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    op = pre[0];
    len = le64(pre + 1);
    if (op == 0 || op > TL_MCAP_OP_DATA_END || len > lim - p - TL_MCAP_RECORD_PREFIX ||
        len > r->opt.max_record_bytes)
        return 0;
    if (op == TL_MCAP_OP_CHUNK)
        return tl_mcap_rd_probe_chunk(r, p, len, 0);
    if (tl_mcap_rd_view(r, p + TL_MCAP_RECORD_PREFIX, len, &r->cbuf, &content) != TL_MCAP_OK)
        return -1;
    if (tl_mcap_parse_record(op, content, len, &rec, &bad, NULL) < 0)
        return 0;
    next = p + TL_MCAP_RECORD_PREFIX + len;
    if (next == lim)
        return 1;
    if (lim - next < TL_MCAP_RECORD_PREFIX)
        return 0;
    if (tl_mcap_rd_read(r, next, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    len = le64(pre + 1);
    return pre[0] != 0 && len <= lim - next - TL_MCAP_RECORD_PREFIX;
}

/* The first offset in [from, upto) where a chunk whose CRC verifies
 * starts (or the expected DataEnd of a complete file). Returns 1 and
 * *found, 0 if none, -1 on a fatal error. */
int tl_mcap_rd_scan_strong(tl_mcap_reader_t *r, uint64_t from, uint64_t upto, uint64_t *found)
{
    uint64_t lim = tl_mcap_rd_data_limit(r), p = from, dend = UINT64_MAX;
    if (upto > lim)
        upto = lim;
    if (r->has_footer && r->tail_start >= TL_MCAP_MAGIC_SIZE + 13u)
        dend = r->tail_start - 13u;
    else if (r->has_footer && r->footer_off >= TL_MCAP_MAGIC_SIZE + 13u)
        dend = r->footer_off - 13u;
    if (!tl_mcap_rd_reserve(&r->scan, TL_MCAP_SCAN_BLOCK + TL_MCAP_RECORD_PREFIX))
        return tl_mcap_rd_fatal(r, TL_MCAP_ERR_NOMEM, from, "%s: out of memory", r->name);
    while (p < upto) {
        size_t blk = upto - p > TL_MCAP_SCAN_BLOCK ? TL_MCAP_SCAN_BLOCK : (size_t)(upto - p);
        size_t avail = lim - p > TL_MCAP_SCAN_BLOCK + TL_MCAP_RECORD_PREFIX
                           ? TL_MCAP_SCAN_BLOCK + TL_MCAP_RECORD_PREFIX
                           : (size_t)(lim - p);
        size_t j;
        const uint8_t *b;
        if (r->fd < 0) {
            b = r->mem + p;
        } else {
            if (tl_mcap_rd_read(r, p, r->scan.p, avail) != TL_MCAP_OK)
                return -1;
            b = r->scan.p;
        }
        for (j = 0; j < blk; j++) {
            uint64_t q = p + j, len;
            int pc;
            if (b[j] != TL_MCAP_OP_CHUNK && b[j] != TL_MCAP_OP_DATA_END)
                continue;
            if (lim - q < TL_MCAP_RECORD_PREFIX)
                continue;
            if (avail - j >= TL_MCAP_RECORD_PREFIX) {
                len = le64(b + j + 1);
            } else {
                uint8_t pre[TL_MCAP_RECORD_PREFIX];
                if (tl_mcap_rd_read(r, q, pre, sizeof pre) != TL_MCAP_OK)
                    return -1;
                len = le64(pre + 1);
            }
            if (len > lim - q - TL_MCAP_RECORD_PREFIX)
                continue;
            if (b[j] == TL_MCAP_OP_DATA_END) {
                if (q == dend && len == 4) {
                    *found = q;
                    return 1;
                }
                continue;
            }
            /* the probe reads into cbuf, never into the scan buffer */
            pc = tl_mcap_rd_probe_chunk(r, q, len, 1);
            if (pc < 0)
                return -1;
            if (pc > 0) {
                *found = q;
                return 1;
            }
        }
        p += blk;
    }
    return 0;
}

/* Does a chunk (by opcode and a length that fits) start at p? Then it is
 * worth visiting even if damaged: its damage is reported at its offset. */
static int chunk_prefix_at(tl_mcap_reader_t *r, uint64_t p)
{
    uint8_t pre[TL_MCAP_RECORD_PREFIX];
    uint64_t lim = tl_mcap_rd_data_limit(r), len;
    if (p >= lim || lim - p < TL_MCAP_RECORD_PREFIX + 40u)
        return 0;
    if (tl_mcap_rd_read(r, p, pre, sizeof pre) != TL_MCAP_OK)
        return -1;
    len = le64(pre + 1);
    return pre[0] == TL_MCAP_OP_CHUNK && len >= 40u && len <= lim - p - TL_MCAP_RECORD_PREFIX;
}

/* Where a scan for a resume point starts after damage at x. If x was
 * reached through the previous record's length, that length may be the
 * damaged part (a chunk that grew hides the next one): scan from the end
 * of its parsed fields. Found positions only increase, so no loop. */
uint64_t tl_mcap_rd_scan_start(const tl_mcap_reader_t *r, uint64_t x)
{
    uint64_t from = x + 1;
    if (r->prev_end == x && r->prev_used_end < x)
        from = r->prev_used_end;
    if (from <= r->low_water)
        from = r->low_water + 1;
    return from;
}

/* Choose where to go on after damage at x. `end` is where the damaged
 * record ends by its own length (0 if unknown); framing_ok says the length
 * is trusted. Sets r->pos; returns TL_MCAP_OK or a fatal error. */
static int resync(tl_mcap_reader_t *r, uint64_t x, uint64_t end, int framing_ok)
{
    uint64_t lim = tl_mcap_rd_data_limit(r), next_anchor = UINT64_MAX, found = 0, from;
    size_t ai = tl_mcap_rd_anchor_lower(r, x + 1);
    int pr, end_ok;
    if (ai < r->n_anchors)
        next_anchor = r->anchors[ai].off;
    end_ok = end > x && end <= lim && end <= next_anchor;
    if (end_ok && (framing_ok || end == next_anchor)) {
        r->pos = end;
        return TL_MCAP_OK;
    }
    if (r->n_anchors > 0) {
        /* A verified summary: the record after this one if it is sound
         * (e.g. a channel after a damaged schema), else the next anchor. */
        if (end_ok) {
            pr = probe_weak(r, end);
            if (pr < 0)
                return r->sticky;
            if (pr > 0) {
                r->pos = end;
                return TL_MCAP_OK;
            }
        }
        if (next_anchor <= lim) {
            r->pos = next_anchor;
            return TL_MCAP_OK;
        }
    }
    /* No summary to go by. A sound chunk inside the damaged record's
     * extent beats trusting its (possibly damaged) length; then the record
     * after it, if it is a chunk (to report it) or looks sound; then any
     * sound chunk further on. */
    from = tl_mcap_rd_scan_start(r, x);
    if (end_ok) {
        pr = tl_mcap_rd_scan_strong(r, from, end, &found);
        if (pr < 0)
            return r->sticky;
        if (pr > 0) {
            r->pos = found;
            r->low_water = found;
            return TL_MCAP_OK;
        }
        pr = chunk_prefix_at(r, end);
        if (pr == 0)
            pr = probe_weak(r, end);
        if (pr < 0)
            return r->sticky;
        if (pr > 0) {
            r->pos = end;
            return TL_MCAP_OK;
        }
        if (end > from)
            from = end;
    }
    pr = tl_mcap_rd_scan_strong(r, from, lim, &found);
    if (pr < 0)
        return r->sticky;
    if (pr > 0) {
        r->pos = found;
        r->low_water = found;
        return TL_MCAP_OK;
    }
    if (r->has_footer) {
        r->pos = r->footer_off;
        return TL_MCAP_OK;
    }
    /* Nothing readable after x: the file is effectively cut there. */
    r->gave_up = 1;
    r->give_up_at = x;
    r->pos = r->size;
    return TL_MCAP_OK;
}

/* Without a verified summary, a record whose length was damaged upwards
 * can swallow the records after it (an unknown record is skipped whole).
 * So the bytes past a record's parsed fields - padding, or an unknown
 * record's content - are checked for a sound chunk. Normally they are
 * empty (our writer never pads), so this costs nothing. Returns 1 and
 * *found, 0, or -1 (fatal). */
int tl_mcap_rd_swallowed_chunk(tl_mcap_reader_t *r, uint64_t from, uint64_t end, uint64_t *found)
{
    if (r->n_anchors > 0 || from >= end)
        return 0;
    if (from <= r->low_water)
        from = r->low_water + 1;
    return from < end ? tl_mcap_rd_scan_strong(r, from, end, found) : 0;
}

/* ------------------------------------------------------------------------ */
/* Damage reports                                                           */
/* ------------------------------------------------------------------------ */
/* Report damage at x, going on at `to` (SKIP) or stopping (STOP). */
int tl_mcap_rd_damage_to(tl_mcap_reader_t *r, uint64_t x, uint64_t to, const char *fmt, ...)
{
    va_list ap;
    r->ecode = TL_MCAP_ERR_CORRUPT;
    r->eoff = x;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->st.damaged++;
    r->last_chunk_ok = 0;
    if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
        r->phase = TL_MCAP_PH_DONE;
        r->sticky = TL_MCAP_ERR_CORRUPT;
        return TL_MCAP_ERR_CORRUPT;
    }
    r->phase = TL_MCAP_PH_RECORDS;
    r->pos = to;
    r->low_water = to;
    r->resume = to;
    return TL_MCAP_SKIPPED;
}

/* Report damage at x. STOP: fatal. SKIP: resync and return SKIPPED. */
int tl_mcap_rd_damage(tl_mcap_reader_t *r, int kind, uint64_t x, uint64_t end, int framing_ok,
                      int is_chunk, const char *fmt, ...)
{
    va_list ap;
    int rc;
    r->ecode = kind;
    r->eoff = x;
    va_start(ap, fmt);
    vsnprintf(r->emsg, sizeof r->emsg, fmt, ap);
    va_end(ap);
    r->st.damaged++;
    if (is_chunk)
        r->st.damaged_chunks++;
    if (r->n_anchors == 0 && r->unknown_to == x && r->unknown_from < x) {
        /* Without a summary, unknown records right before damage may be a
         * chunk whose opcode and length were damaged: the damage starts
         * there (a verified summary would have named it at its offset). */
        size_t l = strlen(r->emsg);
        r->eoff = r->unknown_from;
        snprintf(r->emsg + l, sizeof r->emsg - l, " (after unknown record(s) from byte %llu, "
                 "taken as part of the damage)", (unsigned long long)r->unknown_from);
    }
    r->last_chunk_ok = 0;
    r->phase = TL_MCAP_PH_RECORDS;
    if (r->opt.on_damage != TL_MCAP_ON_DAMAGE_SKIP) {
        r->phase = TL_MCAP_PH_DONE;
        r->sticky = kind;
        return kind;
    }
    rc = resync(r, x, end, framing_ok);
    if (rc != TL_MCAP_OK)
        return rc;
    r->resume = r->gave_up ? r->size : r->pos;
    {
        size_t l = strlen(r->emsg);
        if (r->gave_up)
            snprintf(r->emsg + l, sizeof r->emsg - l, "; nothing readable follows");
        else
            snprintf(r->emsg + l, sizeof r->emsg - l, "; going on at byte %llu",
                     (unsigned long long)r->pos);
    }
    return TL_MCAP_SKIPPED;
}
