/*
 * Log reader: streams the MCAP records (tl_mcap_reader does CRCs, damage
 * detection and resynchronisation) and assembles one frame per chunk from
 * its FrameInput, StepDigest and CAN messages.
 *
 * A chunk's inner records are yielded only after the whole chunk verified,
 * so a frame is complete when the last inner record of its chunk arrives;
 * we know which one that is from the chunk's records length, and never
 * need to look ahead.
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/config_file.h"

typedef enum { K_OTHER = 0, K_FRAME_INPUT, K_DIGEST, K_CAN } chan_kind_t;

typedef struct {
    uint16_t id;
    char *name;
} schema_t;

typedef struct {
    uint16_t id, schema_id;
    char *topic;
    chan_kind_t kind;
    int identified;             /* one of the channels our writer makes */
    uint64_t messages;
} chan_t;

struct tl_log_reader {
    tl_mcap_reader_t *mcap;
    tl_log_reader_opts_t opts;

    /* the "travlearn" metadata */
    int have_meta;
    int meta_damaged;           /* its metadata_crc does not match */
    int kind_input;             /* an input log: every chunk holds one frame */
    uint32_t n_meta;
    char **meta_key, **meta_value;
    tl_config_t cfg;
    int cfg_rc;                 /* TL_OK or the problem found parsing it */
    char cfg_msg[256];

    schema_t *schemas;
    uint32_t n_schemas, cap_schemas;
    chan_t *chans;
    uint32_t n_chans, cap_chans;

    /* the chunk being assembled */
    int in_chunk;
    uint64_t chunk_offset, chunk_len;
    int have_input, have_digest, bad_frame;
    uint32_t input_seq;
    uint32_t unknown_channel_msgs;
    tl_log_frame_t cur;
    tl_frame_store_t store;
    tl_can_frame_t *can;
    uint32_t n_can, cap_can;

    /* a record read but not yet handled (it ended the pending chunk) */
    int have_stash, stash_rc, stash_chunk_damaged;
    tl_mcap_record_t stash;

    uint32_t next_index;        /* index expected for the next frame */
    int done;                   /* 0 reading, 1 end, <0 fatal code */
    tl_log_status_t status;
    char msg[1024];
    char frame_msg[400];          /* why the pending frame is bad */
    char damage_msg[768];
};

/* ---- small helpers ---------------------------------------------------------- */

static char *dup_str(tl_mcap_str_t s)
{
    char *p = (char *)malloc((size_t)s.len + 1);
    if (!p)
        return NULL;
    if (s.len)
        memcpy(p, s.data, s.len);
    p[s.len] = '\0';
    return p;
}

static int set_msg(tl_log_reader_t *r, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#include <stdarg.h>
static int set_msg(tl_log_reader_t *r, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->msg, sizeof r->msg, fmt, ap);
    va_end(ap);
    return code;
}

static const schema_t *find_schema(const tl_log_reader_t *r, uint16_t id)
{
    uint32_t i;
    for (i = 0; i < r->n_schemas; i++)
        if (r->schemas[i].id == id)
            return &r->schemas[i];
    return NULL;
}

static chan_t *find_chan(tl_log_reader_t *r, uint16_t id)
{
    uint32_t i;
    for (i = 0; i < r->n_chans; i++)
        if (r->chans[i].id == id)
            return &r->chans[i];
    return NULL;
}

static int add_schema(tl_log_reader_t *r, const tl_mcap_schema_t *s)
{
    schema_t *n;
    if (s->id == 0 || find_schema(r, s->id))
        return TL_OK; /* id 0 is invalid; duplicates must be identical */
    if (r->n_schemas == r->cap_schemas) {
        uint32_t cap = r->cap_schemas ? r->cap_schemas * 2 : 16;
        n = (schema_t *)realloc(r->schemas, cap * sizeof *n);
        if (!n)
            return TL_ERR_NOMEM;
        r->schemas = n;
        r->cap_schemas = cap;
    }
    n = &r->schemas[r->n_schemas];
    n->id = s->id;
    n->name = dup_str(s->name);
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
    chan_kind_t kind;
} known_channels[] = {
    {TL_TOPIC_FRAME_INPUT, TL_SCHEMA_FRAME_INPUT, K_FRAME_INPUT},
    {TL_TOPIC_DIGEST, TL_SCHEMA_STEP_DIGEST, K_DIGEST},
    {TL_TOPIC_BUMPER_CAN, TL_SCHEMA_CAN_FRAME, K_CAN},
    {TL_TOPIC_IMAGE, TL_SCHEMA_IMAGE, K_OTHER},
    {TL_TOPIC_POINTS, TL_SCHEMA_POINT_CLOUD2, K_OTHER},
    {TL_TOPIC_POSE, TL_SCHEMA_POSE_STAMPED, K_OTHER},
};
#define N_KNOWN (sizeof known_channels / sizeof known_channels[0])

/* A channel is ours when its topic is one of ours, or failing that its
 * schema is one of ours that only our channels use: Channel and Schema
 * records carry no CRC of their own, so either may be damaged in a file
 * whose summary is gone, and one intact name still identifies the channel. */
static void identify(chan_t *n, const schema_t *s)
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
        if (known_channels[i].kind != K_OTHER &&
            strcmp(s->name, tl_schema_name(known_channels[i].schema)) == 0) {
            n->kind = known_channels[i].kind;
            n->identified = 1;
            return;
        }
    }
    n->kind = K_OTHER;
    n->identified = 0;
}

static int add_chan(tl_log_reader_t *r, const tl_mcap_channel_t *c)
{
    chan_t *n;
    if (find_chan(r, c->id))
        return TL_OK;
    if (r->n_chans == r->cap_chans) {
        uint32_t cap = r->cap_chans ? r->cap_chans * 2 : 16;
        n = (chan_t *)realloc(r->chans, cap * sizeof *n);
        if (!n)
            return TL_ERR_NOMEM;
        r->chans = n;
        r->cap_chans = cap;
    }
    n = &r->chans[r->n_chans];
    memset(n, 0, sizeof *n);
    n->id = c->id;
    n->schema_id = c->schema_id;
    n->topic = dup_str(c->topic);
    if (!n->topic)
        return TL_ERR_NOMEM;
    identify(n, find_schema(r, c->schema_id));
    r->n_chans++;
    return TL_OK;
}

/* ---- metadata ----------------------------------------------------------------- */

static int parse_i64(const char *s, int64_t *v)
{
    int neg = 0;
    int64_t x = 0;
    if (*s == '-')
        neg = 1, s++;
    if (*s < '0' || *s > '9')
        return -1;
    for (; *s >= '0' && *s <= '9'; s++) {
        if (x > (INT64_MAX - 9) / 10)
            return -1;
        x = x * 10 + (*s - '0');
    }
    if (*s)
        return -1;
    *v = neg ? -x : x;
    return 0;
}

static void report_damage(tl_log_reader_t *r, int code, uint64_t offset, int is_frame,
                          int skipped, const char *what);

static int take_meta(tl_log_reader_t *r, const tl_mcap_metadata_t *m, uint64_t offset)
{
    tl_mcap_str_t k, v;
    uint32_t cur = 0, n = 0, i;
    size_t plen = strlen(TL_META_CONFIG_PREFIX);
    const char *ver;
    int64_t x;

    while (tl_mcap_strmap_next(&m->metadata, &cur, &k, &v))
        n++;
    r->meta_key = (char **)calloc(n ? n : 1, sizeof(char *));
    r->meta_value = (char **)calloc(n ? n : 1, sizeof(char *));
    if (!r->meta_key || !r->meta_value)
        return set_msg(r, TL_ERR_NOMEM, "out of memory for the log metadata");
    cur = 0;
    while (r->n_meta < n && tl_mcap_strmap_next(&m->metadata, &cur, &k, &v)) {
        r->meta_key[r->n_meta] = dup_str(k);
        r->meta_value[r->n_meta] = dup_str(v);
        if (!r->meta_key[r->n_meta] || !r->meta_value[r->n_meta]) {
            free(r->meta_key[r->n_meta]);
            free(r->meta_value[r->n_meta]);
            return set_msg(r, TL_ERR_NOMEM, "out of memory for the log metadata");
        }
        r->n_meta++;
    }
    r->have_meta = 1;

    {
        const char *stored = tl_log_meta_get(r, TL_META_KEY_CRC);
        char want[12];
        snprintf(want, sizeof want, "%08lx",
                 (unsigned long)tl_log_meta_crc((const char *const *)r->meta_key,
                                                (const char *const *)r->meta_value, r->n_meta));
        if (!stored || strcmp(stored, want) != 0) {
            char what[200];
            int skip = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP;
            r->meta_damaged = 1;
            snprintf(what, sizeof what, "the '%s' metadata is damaged (%s %.12s, computed %s)",
                     TL_LOG_META_NAME, TL_META_KEY_CRC, stored ? stored : "missing", want);
            report_damage(r, TL_ERR_CORRUPT, offset, 0, skip, what);
            if (!skip)
                return set_msg(r, TL_ERR_CORRUPT, "%s", r->damage_msg);
        }
    }
    {
        const char *kind = tl_log_meta_get(r, TL_META_KEY_KIND);
        r->kind_input = !kind || strcmp(kind, TL_META_KIND_INPUT) == 0;
    }

    ver = tl_log_meta_get(r, TL_META_KEY_FORMAT_VERSION);
    if (!ver || parse_i64(ver, &x) != 0)
        return set_msg(r, TL_ERR_FORMAT, "the log metadata has no valid '%s'",
                       TL_META_KEY_FORMAT_VERSION);
    if (x < 1 || x > TL_LOG_FORMAT_VERSION)
        return set_msg(r, TL_ERR_UNSUPPORTED,
                       "log format version %s, this build reads versions 1 to %d", ver,
                       TL_LOG_FORMAT_VERSION);
    r->store.format_version = x < TL_LOG_FORMAT_VERSION ? (int)x : 0;

    /* The config: every field must be there, nothing else may be. */
    memset(&r->cfg, 0, sizeof r->cfg);
    r->cfg_rc = TL_OK;
    for (i = 0; i < tl_config_field_count && r->cfg_rc == TL_OK; i++) {
        char key[96];
        const char *val;
        snprintf(key, sizeof key, "%s%s", TL_META_CONFIG_PREFIX, tl_config_fields[i].name);
        val = tl_log_meta_get(r, key);
        if (!val) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg, "the log's config lacks field '%s'",
                     tl_config_fields[i].name);
        } else if (tl_config_field_parse(&r->cfg, &tl_config_fields[i], val) != TL_OK) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg,
                     "the log's config field '%s' has a bad value '%.40s'",
                     tl_config_fields[i].name, val);
        }
    }
    for (i = 0; i < r->n_meta && r->cfg_rc == TL_OK; i++) {
        if (strncmp(r->meta_key[i], TL_META_CONFIG_PREFIX, plen) == 0 &&
            !tl_config_field_find(r->meta_key[i] + plen)) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg,
                     "the log's config has field '%.60s', unknown to this build",
                     r->meta_key[i] + plen);
        }
    }
    if (r->meta_damaged) {
        r->cfg_rc = TL_ERR_CORRUPT;
        snprintf(r->cfg_msg, sizeof r->cfg_msg,
                 "the log's metadata is damaged (CRC mismatch): its config cannot be trusted");
    }
    if (r->cfg_rc == TL_OK) {
        const char *field = NULL;
        if (tl_config_check(&r->cfg, &field) != TL_OK) {
            r->cfg_rc = TL_ERR_CONFIG;
            snprintf(r->cfg_msg, sizeof r->cfg_msg, "the log's config is invalid in field '%s'",
                     field ? field : "?");
        }
    }
    return TL_OK;
}

const char *tl_log_meta_get(const tl_log_reader_t *r, const char *key)
{
    uint32_t i;
    if (!r || !key)
        return NULL;
    for (i = 0; i < r->n_meta; i++)
        if (strcmp(r->meta_key[i], key) == 0)
            return r->meta_value[i];
    return NULL;
}

uint32_t tl_log_meta_count(const tl_log_reader_t *r) { return r ? r->n_meta : 0; }

int tl_log_meta_at(const tl_log_reader_t *r, uint32_t i, const char **key, const char **value)
{
    if (!r || i >= r->n_meta)
        return TL_ERR_INPUT;
    if (key)
        *key = r->meta_key[i];
    if (value)
        *value = r->meta_value[i];
    return TL_OK;
}

const tl_config_t *tl_log_config(const tl_log_reader_t *r) { return r ? &r->cfg : NULL; }

int tl_log_config_check(const tl_log_reader_t *r, char *msg, size_t msg_len)
{
    if (!r)
        return TL_ERR_NULL;
    if (r->cfg_rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s", r->cfg_msg);
        return TL_ERR_CONFIG;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}

int tl_log_check_capacities(const tl_log_reader_t *r, char *msg, size_t msg_len)
{
    char buf[1024];
    size_t at = 0, i;
    int differ = 0;
    if (!r)
        return TL_ERR_NULL;
    if (r->meta_damaged) {
        tl_msgf(msg, msg_len,
                    "the log's metadata is damaged (CRC mismatch): its capacities are unknown");
        return TL_ERR_CAPACITY;
    }
    buf[0] = '\0';
    for (i = 0; i < tl_log_capacity_count; i++) {
        const tl_log_capacity_t *c = &tl_log_capacities[i];
        const char *v = tl_log_meta_get(r, c->name);
        int64_t x;
        int n;
        if (v && parse_i64(v, &x) == 0 && x == c->value)
            continue;
        if (v)
            n = snprintf(buf + at, sizeof buf - at, "%s%s is %.24s in the log, %lld in this build",
                         differ ? "; " : "", c->name, v, (long long)c->value);
        else
            n = snprintf(buf + at, sizeof buf - at, "%s%s is missing from the log (%lld in this build)",
                         differ ? "; " : "", c->name, (long long)c->value);
        differ++;
        if (n > 0)
            at += (size_t)n < sizeof buf - at ? (size_t)n : sizeof buf - at - 1;
    }
    if (differ) {
        tl_msgf(msg, msg_len, "log capacities differ from this build: %s", buf);
        return TL_ERR_CAPACITY;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}

/* ---- damage ------------------------------------------------------------------ */

static void report_damage(tl_log_reader_t *r, int code, uint64_t offset, int is_frame,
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

/* ---- records -------------------------------------------------------------------- */

static void reset_chunk(tl_log_reader_t *r)
{
    r->in_chunk = 0;
    r->have_input = r->have_digest = r->bad_frame = 0;
    r->n_can = 0;
    r->unknown_channel_msgs = 0;
    memset(&r->cur, 0, sizeof r->cur);
}

static int take_message(tl_log_reader_t *r, const tl_mcap_record_t *rec)
{
    const tl_mcap_message_t *m = &rec->u.message;
    chan_t *c = find_chan(r, m->channel_id);
    char why[sizeof r->frame_msg];
    int rc;

    if (!c) {
        if (rec->in_chunk)
            r->unknown_channel_msgs++;
        return TL_OK;
    }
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
    case K_FRAME_INPUT:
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
        return TL_OK;
    case K_DIGEST: {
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
    case K_CAN:
        if (r->n_can == r->cap_can) {
            uint32_t cap = r->cap_can ? r->cap_can * 2 : 8;
            tl_can_frame_t *n = (tl_can_frame_t *)realloc(r->can, cap * sizeof *n);
            if (!n)
                return set_msg(r, TL_ERR_NOMEM, "out of memory for CAN frames");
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
    case K_OTHER:
        return TL_OK;
    }
    return TL_OK;
}

/* The chunk's last record arrived: 1 if it made a frame, 0 if not, < 0 on
 * a fatal error (STOP mode). */
static int end_chunk(tl_log_reader_t *r)
{
    uint64_t off = r->chunk_offset;
    if (!r->bad_frame && r->have_input && r->unknown_channel_msgs) {
        r->bad_frame = TL_ERR_CORRUPT;
        snprintf(r->frame_msg, sizeof r->frame_msg,
                 "%lu messages on channels that are not a travlearn log's (their Channel or "
                 "Schema record is damaged?)",
                 (unsigned long)r->unknown_channel_msgs);
    }
    if (r->bad_frame) {
        int code = r->bad_frame;
        int skip = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP;
        char what[sizeof r->frame_msg];
        memcpy(what, r->frame_msg, sizeof what);
        reset_chunk(r);
        report_damage(r, code, off, 1, skip, what);
        if (!skip) {
            snprintf(r->msg, sizeof r->msg, "%s", r->damage_msg);
            r->done = code;
            return code;
        }
        return 0;
    }
    if (!r->have_input) {
        /* In an input log every chunk holds a frame: one without means its
         * FrameInput's Channel or Schema record was lost to damage. */
        if (r->kind_input || r->unknown_channel_msgs) {
            char what[200];
            int skip = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP;
            if (r->unknown_channel_msgs)
                snprintf(what, sizeof what,
                         "no FrameInput, and %lu messages on channels whose Channel record is "
                         "missing",
                         (unsigned long)r->unknown_channel_msgs);
            else
                snprintf(what, sizeof what,
                         "no FrameInput on %s (its Channel or Schema record is damaged?)",
                         TL_TOPIC_FRAME_INPUT);
            reset_chunk(r);
            report_damage(r, TL_ERR_CORRUPT, off, 1, skip, what);
            if (!skip) {
                snprintf(r->msg, sizeof r->msg, "%s", r->damage_msg);
                r->done = TL_ERR_CORRUPT;
                return TL_ERR_CORRUPT;
            }
        }
        reset_chunk(r);
        return 0;
    }
    r->cur.index = r->input_seq;
    r->cur.file_offset = off;
    r->cur.can = r->n_can ? r->can : NULL;
    r->cur.n_can = r->n_can;
    r->cur.has_digest = r->have_digest;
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
        rc = add_schema(r, &rec->u.schema);
        break;
    case TL_MCAP_OP_CHANNEL:
        rc = add_chan(r, &rec->u.channel);
        break;
    case TL_MCAP_OP_METADATA:
        if (!r->have_meta && tl_mcap_str_eq(rec->u.metadata.name, TL_LOG_META_NAME))
            rc = take_meta(r, &rec->u.metadata, rec->offset);
        break;
    case TL_MCAP_OP_CHUNK:
        if (!r->have_meta)
            return set_msg(r, TL_ERR_FORMAT,
                           "not a travlearn log: no '%s' metadata before the first chunk "
                           "(at byte %llu)",
                           TL_LOG_META_NAME, (unsigned long long)rec->offset);
        reset_chunk(r);
        r->in_chunk = 1;
        r->chunk_offset = rec->offset;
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
        set_msg(r, rc, "out of memory");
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
        if (until_meta && r->have_meta)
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
            report_damage(r, tl_mcap_reader_error_code(r->mcap),
                          tl_mcap_reader_error_offset(r->mcap), chunk_damaged && r->have_meta, 1,
                          tl_mcap_reader_errmsg(r->mcap));
            continue;
        }
        /* Fatal: damage in STOP mode, or I/O, or not MCAP at all. */
        r->status.at_end = 1;
        if (rc == TL_MCAP_ERR_CORRUPT || rc == TL_MCAP_ERR_UNSUPPORTED ||
            rc == TL_MCAP_ERR_LIMIT) {
            report_damage(r, rc, tl_mcap_reader_error_offset(r->mcap),
                          chunk_damaged && r->have_meta, 0, tl_mcap_reader_errmsg(r->mcap));
            set_msg(r, rc, "%s", r->damage_msg);
        } else {
            r->status.stop_offset = tl_mcap_reader_error_offset(r->mcap);
            set_msg(r, rc, "%s", tl_mcap_reader_errmsg(r->mcap));
        }
        r->done = rc;
        return rc;
    }
}

/* Channels and schemas from an intact summary, so that a damaged Channel
 * record in the data section does not lose its messages. */
static int preload_summary(tl_log_reader_t *r)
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
            rc = add_schema(r, &rec.u.schema);
        else if (rec.opcode == TL_MCAP_OP_CHANNEL)
            rc = add_chan(r, &rec.u.channel);
        if (rc != TL_OK)
            return rc;
    }
    return TL_OK; /* a bad summary record just ends the preload */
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
    err[0] = '\0';
    if (path)
        rc = tl_mcap_reader_open(&r->mcap, path, &mo, err, sizeof err);
    else
        rc = tl_mcap_reader_open_mem(&r->mcap, data, len, &mo, err, sizeof err);
    if (rc != TL_MCAP_OK) {
        r->done = rc;
        return set_msg(r, rc, "%s", err[0] ? err : tl_mcap_strerror(rc));
    }
    tl_mcap_reader_stats(r->mcap, &st);
    r->status.file_size = st.file_size;
    rc = preload_summary(r);
    if (rc != TL_OK) {
        r->done = rc;
        return set_msg(r, rc, "%s: out of memory", name);
    }
    rc = pump(r, 1);
    if (rc < 0) {
        if (!r->have_meta && rc != TL_ERR_NOMEM && rc != TL_ERR_IO) {
            char why[sizeof r->msg];
            memcpy(why, r->msg, sizeof why);
            if (strstr(why, "not a travlearn log"))
                return TL_ERR_FORMAT;
            return set_msg(r, TL_ERR_FORMAT, "not a travlearn log: %s", why);
        }
        return rc;
    }
    if (!r->have_meta) {
        r->done = TL_ERR_FORMAT;
        if (r->status.truncated)
            return set_msg(r, TL_ERR_FORMAT,
                           "%s: not a travlearn log, or cut before its metadata (the file "
                           "ends at byte %llu)",
                           name, (unsigned long long)r->status.stop_offset);
        return set_msg(r, TL_ERR_FORMAT, "%s: not a travlearn log: no '%s' metadata", name,
                       TL_LOG_META_NAME);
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

uint32_t tl_log_channel_count(const tl_log_reader_t *r) { return r ? r->n_chans : 0; }

int tl_log_channel_get(const tl_log_reader_t *r, uint32_t i, tl_log_channel_info_t *out)
{
    const schema_t *s;
    if (!r || !out || i >= r->n_chans)
        return TL_ERR_INPUT;
    out->id = r->chans[i].id;
    out->topic = r->chans[i].topic;
    s = find_schema(r, r->chans[i].schema_id);
    out->schema = s ? s->name : "";
    out->messages = r->chans[i].messages;
    return TL_OK;
}
