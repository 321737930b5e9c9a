/*
 * The log reader's bookkeeping, below its metadata part (log_read_meta.c)
 * and its frame reader (log_read.c), which both use it: the reader's error
 * message, its damage reports, and the schemas and channels it has seen
 * (with tl_log_channel_*).
 */
#include "log_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- small helpers ---------------------------------------------------------- */

char *tl_reader_dup_str(tl_mcap_str_t s)
{
    char *p = (char *)malloc((size_t)s.len + 1);
    if (!p)
        return NULL;
    if (s.len)
        memcpy(p, s.data, s.len);
    p[s.len] = '\0';
    return p;
}

int tl_reader_set_msg(tl_log_reader_t *r, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->msg, sizeof r->msg, fmt, ap);
    va_end(ap);
    return code;
}

/* ---- damage ------------------------------------------------------------------ */

void tl_reader_report_damage(tl_log_reader_t *r, int code, uint64_t offset, int is_frame,
                             int skipped, const char *what)
{
    tl_log_damage_t d;
    if (is_frame)
        snprintf(r->damage_msg, sizeof r->damage_msg, "frame %lu (chunk at byte %llu): %s",
                 (unsigned long)r->next_index, (unsigned long long)offset, what);
    else
        snprintf(r->damage_msg, sizeof r->damage_msg, "at byte %llu: %s",
                 (unsigned long long)offset, what);
    d.code = code;
    d.offset = offset;
    d.is_frame = is_frame;
    d.frame = r->next_index;
    d.skipped = skipped;
    d.message = r->damage_msg;
    r->status.damage_reports++;
    if (is_frame) {
        r->status.frames_corrupt++;
        r->next_index++;
    }
    if (!skipped)
        r->status.stop_offset = offset;
    if (r->opts.on_damage)
        r->opts.on_damage(r->opts.on_damage_ctx, &d);
}

/* ---- schemas and channels ---------------------------------------------------- */

static const tl_reader_schema_t *find_schema(const tl_log_reader_t *r, uint16_t id)
{
    uint32_t i;
    for (i = 0; i < r->n_schemas; i++)
        if (r->schemas[i].id == id)
            return &r->schemas[i];
    return NULL;
}

tl_reader_chan_t *tl_reader_find_chan(tl_log_reader_t *r, uint16_t id)
{
    uint32_t i;
    for (i = 0; i < r->n_chans; i++)
        if (r->chans[i].id == id)
            return &r->chans[i];
    return NULL;
}

int tl_reader_add_schema(tl_log_reader_t *r, const tl_mcap_schema_t *s)
{
    tl_reader_schema_t *n;
    if (s->id == 0 || find_schema(r, s->id))
        return TL_OK; /* id 0 is invalid; duplicates must be identical */
    if (r->n_schemas == r->cap_schemas) {
        uint32_t cap = r->cap_schemas ? r->cap_schemas * 2 : 16;
        n = (tl_reader_schema_t *)realloc(r->schemas, cap * sizeof *n);
        if (!n)
            return TL_ERR_NOMEM;
        r->schemas = n;
        r->cap_schemas = cap;
    }
    n = &r->schemas[r->n_schemas];
    n->id = s->id;
    n->name = tl_reader_dup_str(s->name);
    if (!n->name)
        return TL_ERR_NOMEM;
    r->n_schemas++;
    return TL_OK;
}

/* The channels a travlearn input log holds: topic, schema, and what the
 * reader does with their messages. */
static const struct {
    const char *topic;
    tl_schema_id_t schema;
    tl_reader_chan_kind_t kind;
} known_channels[] = {
    {TL_TOPIC_FRAME_INPUT, TL_SCHEMA_FRAME_INPUT, TL_READER_CHAN_FRAME_INPUT},
    {TL_TOPIC_DIGEST, TL_SCHEMA_STEP_DIGEST, TL_READER_CHAN_DIGEST},
    {TL_TOPIC_BUMPER_CAN, TL_SCHEMA_CAN_FRAME, TL_READER_CHAN_CAN},
    {TL_TOPIC_ATTITUDE, TL_SCHEMA_VEHICLE_ATTITUDE, TL_READER_CHAN_ATTITUDE},
    {TL_TOPIC_IMAGE, TL_SCHEMA_IMAGE, TL_READER_CHAN_OTHER},
    {TL_TOPIC_POINTS, TL_SCHEMA_POINT_CLOUD2, TL_READER_CHAN_OTHER},
    {TL_TOPIC_POSE, TL_SCHEMA_POSE_STAMPED, TL_READER_CHAN_OTHER},
};
#define N_KNOWN (sizeof known_channels / sizeof known_channels[0])

/* A channel is ours when its topic is one of ours, or failing that its
 * schema is one of ours that only our channels use: Channel and Schema
 * records carry no CRC of their own, so either may be damaged in a file
 * whose summary is gone, and one intact name still identifies the channel. */
static void identify(tl_reader_chan_t *n, const tl_reader_schema_t *s)
{
    size_t i;
    for (i = 0; i < N_KNOWN; i++) {
        if (strcmp(n->topic, known_channels[i].topic) == 0) {
            n->kind = known_channels[i].kind;
            n->identified = 1;
            return;
        }
    }
    for (i = 0; s && i < N_KNOWN; i++) {
        if (known_channels[i].kind != TL_READER_CHAN_OTHER &&
            strcmp(s->name, tl_schema_name(known_channels[i].schema)) == 0) {
            n->kind = known_channels[i].kind;
            n->identified = 1;
            return;
        }
    }
    n->kind = TL_READER_CHAN_OTHER;
    n->identified = 0;
}

int tl_reader_add_chan(tl_log_reader_t *r, const tl_mcap_channel_t *c)
{
    tl_reader_chan_t *n;
    if (tl_reader_find_chan(r, c->id))
        return TL_OK;
    if (r->n_chans == r->cap_chans) {
        uint32_t cap = r->cap_chans ? r->cap_chans * 2 : 16;
        n = (tl_reader_chan_t *)realloc(r->chans, cap * sizeof *n);
        if (!n)
            return TL_ERR_NOMEM;
        r->chans = n;
        r->cap_chans = cap;
    }
    n = &r->chans[r->n_chans];
    memset(n, 0, sizeof *n);
    n->id = c->id;
    n->schema_id = c->schema_id;
    n->topic = tl_reader_dup_str(c->topic);
    if (!n->topic)
        return TL_ERR_NOMEM;
    identify(n, find_schema(r, c->schema_id));
    r->n_chans++;
    return TL_OK;
}

int tl_reader_preload_summary(tl_log_reader_t *r)
{
    tl_mcap_summary_t sum;
    tl_mcap_record_t rec;
    uint64_t cursor = 0;
    int rc;
    if (tl_mcap_reader_summary(r->mcap, &sum) != TL_MCAP_OK || !sum.has_footer ||
        !sum.summary_ok)
        return TL_OK;
    while ((rc = tl_mcap_reader_summary_next(r->mcap, &cursor, &rec)) == TL_MCAP_OK) {
        if (rec.opcode == TL_MCAP_OP_SCHEMA)
            rc = tl_reader_add_schema(r, &rec.u.schema);
        else if (rec.opcode == TL_MCAP_OP_CHANNEL)
            rc = tl_reader_add_chan(r, &rec.u.channel);
        if (rc != TL_OK)
            return rc;
    }
    return TL_OK; /* a bad summary record just ends the preload */
}

uint32_t tl_log_channel_count(const tl_log_reader_t *r) { return r ? r->n_chans : 0; }

int tl_log_channel_get(const tl_log_reader_t *r, uint32_t i, tl_log_channel_info_t *out)
{
    const tl_reader_schema_t *s;
    if (!r || !out || i >= r->n_chans)
        return TL_ERR_INPUT;
    out->id = r->chans[i].id;
    out->topic = r->chans[i].topic;
    s = find_schema(r, r->chans[i].schema_id);
    out->schema = s ? s->name : "";
    out->messages = r->chans[i].messages;
    out->first_t_ns = r->chans[i].first_t_ns;
    out->last_t_ns = r->chans[i].last_t_ns;
    return TL_OK;
}
