/*
 * Log reader: streams the MCAP records (tl_mcap_reader does CRCs, damage
 * detection and resynchronisation) and assembles one frame per chunk from
 * its FrameInput, StepDigest and CAN messages.
 *
 * A chunk's inner records are yielded only after the whole chunk verified,
 * so a frame is complete when the last inner record of its chunk arrives;
 * we know which one that is from the chunk's records length, and never
 * need to look ahead.
 *
 * The metadata record goes to log_read_meta.c; the error message, damage
 * reports, schemas and channels are kept by log_read_state.c.
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- records -------------------------------------------------------------------- */

static void reset_chunk(tl_log_reader_t *r)
{
    r->in_chunk = 0;
    r->have_input = r->have_digest = r->have_attitude = r->bad_frame = 0;
    r->n_can = 0;
    r->unknown_channel_msgs = 0;
    memset(&r->cur, 0, sizeof r->cur);
}

static int take_message(tl_log_reader_t *r, const tl_mcap_record_t *rec)
{
    const tl_mcap_message_t *m = &rec->u.message;
    tl_reader_chan_t *c = tl_reader_find_chan(r, m->channel_id);
    char why[sizeof r->frame_msg];
    int rc;

    if (!c) {
        if (rec->in_chunk)
            r->unknown_channel_msgs++;
        return TL_OK;
    }
    if (c->messages == 0 || m->log_time < c->first_t_ns)
        c->first_t_ns = m->log_time;
    if (c->messages == 0 || m->log_time > c->last_t_ns)
        c->last_t_ns = m->log_time;
    c->messages++;
    /* In an input log every channel is ours: a message on another one means
     * its Channel record (and Schema record) is damaged, and the frame may
     * be missing a part, e.g. its CAN frames. */
    if (r->kind_input && !c->identified && rec->in_chunk)
        r->unknown_channel_msgs++;
    if (!rec->in_chunk || r->bad_frame)
        return TL_OK; /* frames live in chunks; a bad one is already reported */
    why[0] = '\0';
    switch (c->kind) {
    case TL_READER_CHAN_FRAME_INPUT:
        if (r->have_input) {
            snprintf(why, sizeof why, "two FrameInput messages in one chunk");
            rc = TL_ERR_CORRUPT;
        } else {
            rc = tl_msg_decode_frame_input(m->data.data, (size_t)m->data.len, &r->store,
                                           &r->cur.frame, why, sizeof why);
        }
        if (rc != TL_OK) {
            r->bad_frame = rc;
            snprintf(r->frame_msg, sizeof r->frame_msg, "%s", why);
            return TL_OK;
        }
        r->have_input = 1;
        r->input_seq = m->sequence;
        r->cur.size = r->store.size;
        return TL_OK;
    case TL_READER_CHAN_DIGEST: {
        uint32_t frame;
        uint64_t t;
        if (r->have_digest) {
            r->bad_frame = TL_ERR_CORRUPT;
            snprintf(r->frame_msg, sizeof r->frame_msg, "two StepDigest messages in one chunk");
            return TL_OK;
        }
        rc = tl_msg_decode_step_digest(m->data.data, (size_t)m->data.len, &frame, &t,
                                       &r->cur.digest, why, sizeof why);
        if (rc != TL_OK) {
            r->bad_frame = rc;
            snprintf(r->frame_msg, sizeof r->frame_msg, "%s", why);
            return TL_OK;
        }
        r->have_digest = 1;
        return TL_OK;
    }
    case TL_READER_CHAN_CAN:
        if (r->n_can == r->cap_can) {
            uint32_t cap = r->cap_can ? r->cap_can * 2 : 8;
            tl_can_frame_t *n = (tl_can_frame_t *)realloc(r->can, cap * sizeof *n);
            if (!n)
                return tl_reader_set_msg(r, TL_ERR_NOMEM, "out of memory for CAN frames");
            r->can = n;
            r->cap_can = cap;
        }
        rc = tl_msg_decode_can(m->data.data, (size_t)m->data.len, &r->can[r->n_can], why,
                               sizeof why);
        if (rc != TL_OK) {
            r->bad_frame = rc;
            snprintf(r->frame_msg, sizeof r->frame_msg, "%s", why);
            return TL_OK;
        }
        r->n_can++;
        return TL_OK;
    case TL_READER_CHAN_ATTITUDE:
        rc = r->have_attitude ? TL_ERR_CORRUPT
                              : tl_msg_decode_attitude(m->data.data, (size_t)m->data.len,
                                                       &r->cur.attitude, why, sizeof why);
        if (rc != TL_OK) {
            r->bad_frame = rc;
            snprintf(r->frame_msg, sizeof r->frame_msg, "%s",
                     r->have_attitude ? "two VehicleAttitude messages in one chunk" : why);
            return TL_OK;
        }
        r->have_attitude = 1;
        return TL_OK;
    case TL_READER_CHAN_OTHER:
        return TL_OK;
    }
    return TL_OK;
}

/* The pending chunk is damaged: drop it and report what (is_frame: a frame
 * is lost with it). 0 to go on (SKIP mode), else the code (STOP mode). */
static int drop_chunk(tl_log_reader_t *r, int code, int is_frame, const char *what)
{
    uint64_t off = r->chunk_offset;
    int skip = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP;
    reset_chunk(r);
    tl_reader_report_damage(r, code, off, is_frame, skip, what);
    if (skip)
        return 0;
    snprintf(r->msg, sizeof r->msg, "%s", r->damage_msg);
    r->done = code;
    return code;
}

/* The chunk's last record arrived: 1 if it made a frame, 0 if not, < 0 on
 * a fatal error (STOP mode). */
static int end_chunk(tl_log_reader_t *r)
{
    char what[sizeof r->frame_msg];
    if (!r->bad_frame && r->have_input && r->unknown_channel_msgs) {
        r->bad_frame = TL_ERR_CORRUPT;
        snprintf(r->frame_msg, sizeof r->frame_msg,
                 "%lu messages on channels that are not a travlearn log's (their Channel or "
                 "Schema record is damaged?)",
                 (unsigned long)r->unknown_channel_msgs);
    }
    if (r->bad_frame) {
        memcpy(what, r->frame_msg, sizeof what);
        return drop_chunk(r, r->bad_frame, 1, what);
    }
    if (!r->have_input) {
        /* In an input log every chunk holds a frame: one without means its
         * FrameInput's Channel or Schema record was lost to damage. */
        if (!r->kind_input && !r->unknown_channel_msgs) {
            reset_chunk(r);
            return 0;
        }
        if (r->unknown_channel_msgs)
            snprintf(what, sizeof what,
                     "no FrameInput, and %lu messages on channels whose Channel record is "
                     "missing",
                     (unsigned long)r->unknown_channel_msgs);
        else
            snprintf(what, sizeof what,
                     "no FrameInput on %s (its Channel or Schema record is damaged?)",
                     TL_TOPIC_FRAME_INPUT);
        return drop_chunk(r, TL_ERR_CORRUPT, 1, what);
    }
    if (r->status.frames_read > 0 && r->input_seq <= r->last_index) {
        /* Frames are numbered in the order they were stepped: a FrameInput
         * that repeats or goes back was not written by a recorder (a copy
         * of a chunk, or a damaged sequence field). Replaying it would step
         * the core twice on one frame. No frame is lost: it was read. */
        snprintf(what, sizeof what,
                 "FrameInput numbered %lu after frame %lu (frame numbers must increase)",
                 (unsigned long)r->input_seq, (unsigned long)r->last_index);
        return drop_chunk(r, TL_ERR_CORRUPT, 0, what);
    }
    r->last_index = r->input_seq;
    r->cur.index = r->input_seq;
    r->cur.file_offset = r->chunk_offset;
    r->cur.size.chunk_bytes = r->chunk_bytes;
    r->cur.can = r->n_can ? r->can : NULL;
    r->cur.n_can = r->n_can;
    r->cur.has_digest = r->have_digest;
    r->cur.has_attitude = r->have_attitude;
    if (!r->have_digest)
        memset(&r->cur.digest, 0, sizeof r->cur.digest);
    r->in_chunk = 0;
    r->next_index = r->input_seq + 1u;
    if (r->status.frames_read == 0)
        r->status.first_t_ns = r->cur.frame.t_ns;
    r->status.last_t_ns = r->cur.frame.t_ns;
    r->status.frames_read++;
    return 1;
}

/* Handle one record from the MCAP reader: 1 = a frame is complete,
 * 0 = go on, < 0 = fatal. */
static int take_record(tl_log_reader_t *r, const tl_mcap_record_t *rec)
{
    int rc = TL_OK;
    switch (rec->opcode) {
    case TL_MCAP_OP_SCHEMA:
        rc = tl_reader_add_schema(r, &rec->u.schema);
        break;
    case TL_MCAP_OP_CHANNEL:
        rc = tl_reader_add_chan(r, &rec->u.channel);
        break;
    case TL_MCAP_OP_METADATA:
        if (!r->have_meta && tl_mcap_str_eq(rec->u.metadata.name, TL_LOG_META_NAME))
            rc = tl_reader_take_meta(r, &rec->u.metadata, rec->offset);
        break;
    case TL_MCAP_OP_ATTACHMENT:
        if (r->have_meta)
            rc = tl_reader_take_attachment(r, &rec->u.attachment, rec->offset);
        break;
    case TL_MCAP_OP_CHUNK:
        if (!r->have_meta)
            return tl_reader_set_msg(r, TL_ERR_FORMAT,
                                     "not a travlearn log: no '%s' metadata before the first "
                                     "chunk (at byte %llu)",
                                     TL_LOG_META_NAME, (unsigned long long)rec->offset);
        reset_chunk(r);
        r->in_chunk = 1;
        r->chunk_offset = rec->offset;
        r->chunk_bytes = TL_MCAP_RECORD_PREFIX + rec->length;
        /* what the inner records span: uncompressed_size (records.len is
         * the stored, possibly compressed, size) */
        r->chunk_len = rec->u.chunk.uncompressed_size;
        if (r->chunk_len == 0)
            return end_chunk(r);
        return 0;
    case TL_MCAP_OP_MESSAGE:
        rc = take_message(r, rec);
        break;
    default:
        break;
    }
    if (rc == TL_ERR_NOMEM && !r->msg[0])
        tl_reader_set_msg(r, rc, "out of memory");
    if (rc != TL_OK)
        return rc;
    if (rec->in_chunk && r->in_chunk && rec->chunk_offset == r->chunk_offset &&
        rec->chunk_data_offset + TL_MCAP_RECORD_PREFIX + rec->length >= r->chunk_len)
        return end_chunk(r);
    return 0;
}

/* Read records until a frame is complete (1), the log ends (0) or a fatal
 * error (< 0). */
static int pump(tl_log_reader_t *r, int until_meta)
{
    for (;;) {
        tl_mcap_record_t rec;
        int rc, chunk_damaged;
        /* Open reads the metadata and, when it announces one, the start
         * model set after it. */
        if (until_meta && r->have_meta && !r->start_pending)
            return 0;
        if (r->done)
            return r->done < 0 ? r->done : 0;
        if (r->have_stash) {
            rec = r->stash;
            rc = r->stash_rc;
            chunk_damaged = r->stash_chunk_damaged;
            r->have_stash = 0;
        } else {
            tl_mcap_reader_stats_t before, after;
            tl_mcap_reader_stats(r->mcap, &before);
            rc = tl_mcap_reader_next(r->mcap, &rec);
            tl_mcap_reader_stats(r->mcap, &after);
            chunk_damaged = after.damaged_chunks > before.damaged_chunks;
        }
        /* Anything but the next record of the pending chunk ends it (the
         * usual end is its last record, in take_record; this catches chunks
         * that end in records the MCAP reader skips, e.g. private ones). */
        if (r->in_chunk && !(rc == TL_MCAP_OK && rec.in_chunk && rec.chunk_offset == r->chunk_offset)) {
            int e;
            r->stash = rec; /* its pointers stay valid until the next next() */
            r->stash_rc = rc;
            r->stash_chunk_damaged = chunk_damaged;
            r->have_stash = 1;
            e = end_chunk(r);
            if (e != 0)
                return e;
            continue;
        }
        if (rc == TL_MCAP_OK && r->start_pending && rec.opcode == TL_MCAP_OP_CHUNK) {
            /* The frames begin and the announced set never came: say so,
             * and leave the chunk for the next read. */
            tl_reader_start_models_lost(r, rec.offset);
            r->stash = rec;
            r->stash_rc = rc;
            r->stash_chunk_damaged = chunk_damaged;
            r->have_stash = 1;
            continue;
        }
        if (rc == TL_MCAP_OK) {
            uint32_t reports = r->status.damage_reports;
            rc = take_record(r, &rec);
            if (rc < 0) {
                r->done = rc;
                r->status.at_end = 1;
                if (r->status.damage_reports == reports)
                    r->status.stop_offset = rec.offset;
                return rc;
            }
            if (rc == 1)
                return 1;
            continue;
        }
        if (rc == TL_MCAP_END) {
            tl_mcap_summary_t sum;
            r->done = 1;
            r->status.at_end = 1;
            r->status.complete = tl_mcap_reader_summary(r->mcap, &sum) == TL_MCAP_OK &&
                                 sum.has_footer && sum.summary_ok &&
                                 r->status.damage_reports == 0;
            return 0;
        }
        if (rc == TL_MCAP_TRUNCATED) {
            /* A chunk cut in the middle never reaches us (chunks arrive
             * whole), so there is no partial frame to drop here. */
            r->done = 1;
            r->status.at_end = 1;
            r->status.truncated = 1;
            r->status.stop_offset = tl_mcap_reader_error_offset(r->mcap);
            return 0;
        }
        if (rc == TL_MCAP_SKIPPED) {
            tl_reader_report_damage(r, tl_mcap_reader_error_code(r->mcap),
                                    tl_mcap_reader_error_offset(r->mcap),
                                    chunk_damaged && r->have_meta, 1,
                                    tl_mcap_reader_errmsg(r->mcap));
            continue;
        }
        /* Fatal: damage in STOP mode, or I/O, or not MCAP at all. */
        r->status.at_end = 1;
        if (rc == TL_MCAP_ERR_CORRUPT || rc == TL_MCAP_ERR_UNSUPPORTED ||
            rc == TL_MCAP_ERR_LIMIT) {
            tl_reader_report_damage(r, rc, tl_mcap_reader_error_offset(r->mcap),
                                    chunk_damaged && r->have_meta, 0,
                                    tl_mcap_reader_errmsg(r->mcap));
            tl_reader_set_msg(r, rc, "%s", r->damage_msg);
        } else {
            r->status.stop_offset = tl_mcap_reader_error_offset(r->mcap);
            tl_reader_set_msg(r, rc, "%s", tl_mcap_reader_errmsg(r->mcap));
        }
        r->done = rc;
        return rc;
    }
}

static int open_common(tl_log_reader_t **out, const char *path, const void *data, size_t len,
                       const tl_log_reader_opts_t *opts)
{
    tl_mcap_reader_options_t mo;
    tl_mcap_reader_stats_t st;
    tl_log_reader_t *r;
    const char *name = path ? path : "(memory)";
    char err[512];
    int rc;

    if (!out)
        return TL_ERR_NULL;
    *out = NULL;
    if (!path && !data)
        return TL_ERR_NULL;
    r = (tl_log_reader_t *)calloc(1, sizeof *r);
    if (!r)
        return TL_ERR_NOMEM;
    *out = r;
    if (opts)
        r->opts = *opts;
    tl_mcap_reader_options_default(&mo);
    mo.on_damage = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP ? TL_MCAP_ON_DAMAGE_SKIP
                                                                 : TL_MCAP_ON_DAMAGE_STOP;
    /* No record of a log, and so no chunk decompressed, beyond what one
     * frame of this build can need (log.h). */
    mo.max_record_bytes = TL_LOG_MAX_CHUNK_BYTES;
    err[0] = '\0';
    if (path)
        rc = tl_mcap_reader_open(&r->mcap, path, &mo, err, sizeof err);
    else
        rc = tl_mcap_reader_open_mem(&r->mcap, data, len, &mo, err, sizeof err);
    if (rc != TL_MCAP_OK) {
        r->done = rc;
        return tl_reader_set_msg(r, rc, "%s", err[0] ? err : tl_mcap_strerror(rc));
    }
    tl_mcap_reader_stats(r->mcap, &st);
    r->status.file_size = st.file_size;
    rc = tl_reader_preload_summary(r);
    if (rc != TL_OK) {
        r->done = rc;
        return tl_reader_set_msg(r, rc, "%s: out of memory", name);
    }
    rc = pump(r, 1);
    if (rc < 0) {
        if (!r->have_meta && rc != TL_ERR_NOMEM && rc != TL_ERR_IO) {
            char why[sizeof r->msg];
            memcpy(why, r->msg, sizeof why);
            if (strstr(why, "not a travlearn log"))
                return TL_ERR_FORMAT;
            return tl_reader_set_msg(r, TL_ERR_FORMAT, "not a travlearn log: %s", why);
        }
        return rc;
    }
    if (!r->have_meta) {
        r->done = TL_ERR_FORMAT;
        if (r->status.truncated)
            return tl_reader_set_msg(r, TL_ERR_FORMAT,
                                     "%s: not a travlearn log, or cut before its metadata (the "
                                     "file ends at byte %llu)",
                                     name, (unsigned long long)r->status.stop_offset);
        return tl_reader_set_msg(r, TL_ERR_FORMAT, "%s: not a travlearn log: no '%s' metadata",
                                 name, TL_LOG_META_NAME);
    }
    return TL_OK;
}

int tl_log_reader_open(tl_log_reader_t **out, const char *path, const tl_log_reader_opts_t *opts)
{
    if (!path) {
        if (out)
            *out = NULL;
        return TL_ERR_NULL;
    }
    return open_common(out, path, NULL, 0, opts);
}

int tl_log_reader_open_mem(tl_log_reader_t **out, const void *data, size_t len,
                           const tl_log_reader_opts_t *opts)
{
    static const uint8_t empty[1] = {0};
    return open_common(out, NULL, data ? data : (const void *)empty, data ? len : 0, opts);
}

int tl_log_read_frame(tl_log_reader_t *r, tl_log_frame_t *out)
{
    int rc;
    if (!r || !out)
        return TL_ERR_NULL;
    rc = pump(r, 0);
    if (rc == 1)
        *out = r->cur;
    return rc;
}

void tl_log_reader_close(tl_log_reader_t *r)
{
    uint32_t i;
    if (!r)
        return;
    tl_mcap_reader_close(r->mcap);
    for (i = 0; i < r->n_meta; i++) {
        free(r->meta_key[i]);
        free(r->meta_value[i]);
    }
    free(r->meta_key);
    free(r->meta_value);
    for (i = 0; i < r->n_schemas; i++)
        free(r->schemas[i].name);
    free(r->schemas);
    for (i = 0; i < r->n_chans; i++)
        free(r->chans[i].topic);
    free(r->chans);
    tl_frame_store_free(&r->store);
    free(r->can);
    free(r->start_models);
    free(r);
}

const char *tl_log_reader_error(const tl_log_reader_t *r)
{
    if (!r)
        return "no log reader";
    return r->msg;
}

void tl_log_reader_status(const tl_log_reader_t *r, tl_log_status_t *st)
{
    if (!st)
        return;
    if (!r) {
        memset(st, 0, sizeof *st);
        return;
    }
    *st = r->status;
}

void tl_log_reader_progress(const tl_log_reader_t *r, uint64_t *pos, uint64_t *size)
{
    tl_mcap_reader_stats_t st;
    if (!r || !r->mcap) {
        if (pos)
            *pos = 0;
        if (size)
            *size = 0;
        return;
    }
    tl_mcap_reader_stats(r->mcap, &st);
    if (pos)
        *pos = st.position;
    if (size)
        *size = st.file_size;
}
