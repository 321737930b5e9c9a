/*
 * MCAP records as JSON, in the format of the MCAP conformance suite:
 * {"type": "Message", "fields": [["channel_id", "1"], ["data", ["1", "2"]], ...]}
 * Fields are listed in order of their snake_case names, numbers are decimal
 * strings, bytes arrays of decimal strings, maps objects. The attachment's
 * crc is not listed (the suite does not list it either: it is checked).
 */
#include "travlearn/mcap.h"

#include <inttypes.h>
#include <string.h>

typedef struct {
    FILE *f;
    int err;
    int n_fields;                /* fields printed in the current record */
} jout_t;

static void j_raw(jout_t *o, const char *s)
{
    if (!o->err && fputs(s, o->f) == EOF)
        o->err = 1;
}

static void j_u64(jout_t *o, uint64_t v)
{
    if (!o->err && fprintf(o->f, "\"%" PRIu64 "\"", v) < 0)
        o->err = 1;
}

static void j_str(jout_t *o, const char *s, uint64_t n)
{
    uint64_t i;
    j_raw(o, "\"");
    for (i = 0; i < n && !o->err; i++) {
        unsigned char c = (unsigned char)s[i];
        int rc;
        if (c == '"' || c == '\\')
            rc = fprintf(o->f, "\\%c", c);
        else if (c < 0x20 || c == 0x7F)
            rc = fprintf(o->f, "\\u%04x", (unsigned)c);
        else
            rc = fputc(c, o->f) == EOF ? -1 : 1;
        if (rc < 0)
            o->err = 1;
    }
    j_raw(o, "\"");
}

static void j_field(jout_t *o, const char *name)
{
    j_raw(o, o->n_fields++ ? ", [" : "[");
    j_str(o, name, strlen(name));
    j_raw(o, ", ");
}

static void f_u64(jout_t *o, const char *name, uint64_t v)
{
    j_field(o, name);
    j_u64(o, v);
    j_raw(o, "]");
}

static void f_str(jout_t *o, const char *name, tl_mcap_str_t s)
{
    j_field(o, name);
    j_str(o, s.data, s.len);
    j_raw(o, "]");
}

static void f_bytes(jout_t *o, const char *name, tl_mcap_bytes_t b)
{
    uint64_t i;
    j_field(o, name);
    j_raw(o, "[");
    for (i = 0; i < b.len && !o->err; i++) {
        if (fprintf(o->f, i ? ", \"%u\"" : "\"%u\"", (unsigned)b.data[i]) < 0)
            o->err = 1;
    }
    j_raw(o, "]]");
}

static void f_strmap(jout_t *o, const char *name, const tl_mcap_map_t *m)
{
    uint32_t cursor = 0;
    int first = 1;
    tl_mcap_str_t k, v;
    j_field(o, name);
    j_raw(o, "{");
    while (tl_mcap_strmap_next(m, &cursor, &k, &v)) {
        j_raw(o, first ? "" : ", ");
        first = 0;
        j_str(o, k.data, k.len);
        j_raw(o, ": ");
        j_str(o, v.data, v.len);
    }
    j_raw(o, "}]");
}

static void f_idmap(jout_t *o, const char *name, const tl_mcap_map_t *m)
{
    uint32_t i;
    j_field(o, name);
    j_raw(o, "{");
    for (i = 0; i < m->count && !o->err; i++) {
        uint16_t k;
        uint64_t v;
        tl_mcap_idmap_get(m, i, &k, &v);
        if (fprintf(o->f, "%s\"%u\": \"%" PRIu64 "\"", i ? ", " : "", (unsigned)k, v) < 0)
            o->err = 1;
    }
    j_raw(o, "}]");
}

/* MessageIndex records: [["log_time", "offset"], ...]. */
static void f_msgidx(jout_t *o, const char *name, const tl_mcap_map_t *m)
{
    uint32_t i;
    j_field(o, name);
    j_raw(o, "[");
    for (i = 0; i < m->count && !o->err; i++) {
        uint64_t t, off;
        tl_mcap_msgidx_get(m, i, &t, &off);
        if (fprintf(o->f, "%s[\"%" PRIu64 "\", \"%" PRIu64 "\"]", i ? ", " : "", t, off) < 0)
            o->err = 1;
    }
    j_raw(o, "]]");
}

int tl_mcap_json_record(FILE *out, const tl_mcap_record_t *rec)
{
    jout_t o;
    if (out == NULL || rec == NULL)
        return TL_MCAP_ERR_NULL;
    o.f = out;
    o.err = 0;
    o.n_fields = 0;
    j_raw(&o, "{\"type\": ");
    {
        const char *t = tl_mcap_opcode_name(rec->opcode);
        j_str(&o, t, strlen(t));
    }
    j_raw(&o, ", \"fields\": [");
    switch (rec->opcode) {
    case TL_MCAP_OP_HEADER:
        f_str(&o, "library", rec->u.header.library);
        f_str(&o, "profile", rec->u.header.profile);
        break;
    case TL_MCAP_OP_FOOTER:
        f_u64(&o, "summary_crc", rec->u.footer.summary_crc);
        f_u64(&o, "summary_offset_start", rec->u.footer.summary_offset_start);
        f_u64(&o, "summary_start", rec->u.footer.summary_start);
        break;
    case TL_MCAP_OP_SCHEMA:
        f_bytes(&o, "data", rec->u.schema.data);
        f_str(&o, "encoding", rec->u.schema.encoding);
        f_u64(&o, "id", rec->u.schema.id);
        f_str(&o, "name", rec->u.schema.name);
        break;
    case TL_MCAP_OP_CHANNEL:
        f_u64(&o, "id", rec->u.channel.id);
        f_str(&o, "message_encoding", rec->u.channel.message_encoding);
        f_strmap(&o, "metadata", &rec->u.channel.metadata);
        f_u64(&o, "schema_id", rec->u.channel.schema_id);
        f_str(&o, "topic", rec->u.channel.topic);
        break;
    case TL_MCAP_OP_MESSAGE:
        f_u64(&o, "channel_id", rec->u.message.channel_id);
        f_bytes(&o, "data", rec->u.message.data);
        f_u64(&o, "log_time", rec->u.message.log_time);
        f_u64(&o, "publish_time", rec->u.message.publish_time);
        f_u64(&o, "sequence", rec->u.message.sequence);
        break;
    case TL_MCAP_OP_CHUNK:
        f_str(&o, "compression", rec->u.chunk.compression);
        f_u64(&o, "message_end_time", rec->u.chunk.message_end_time);
        f_u64(&o, "message_start_time", rec->u.chunk.message_start_time);
        f_bytes(&o, "records", rec->u.chunk.records);
        f_u64(&o, "uncompressed_crc", rec->u.chunk.uncompressed_crc);
        f_u64(&o, "uncompressed_size", rec->u.chunk.uncompressed_size);
        break;
    case TL_MCAP_OP_MESSAGE_INDEX:
        f_u64(&o, "channel_id", rec->u.message_index.channel_id);
        f_msgidx(&o, "records", &rec->u.message_index.records);
        break;
    case TL_MCAP_OP_CHUNK_INDEX: {
        const tl_mcap_chunk_index_t *c = &rec->u.chunk_index;
        f_u64(&o, "chunk_length", c->chunk_length);
        f_u64(&o, "chunk_start_offset", c->chunk_start_offset);
        f_u64(&o, "compressed_size", c->compressed_size);
        f_str(&o, "compression", c->compression);
        f_u64(&o, "message_end_time", c->message_end_time);
        f_u64(&o, "message_index_length", c->message_index_length);
        f_idmap(&o, "message_index_offsets", &c->message_index_offsets);
        f_u64(&o, "message_start_time", c->message_start_time);
        f_u64(&o, "uncompressed_size", c->uncompressed_size);
        break;
    }
    case TL_MCAP_OP_ATTACHMENT:
        f_u64(&o, "create_time", rec->u.attachment.create_time);
        f_bytes(&o, "data", rec->u.attachment.data);
        f_u64(&o, "log_time", rec->u.attachment.log_time);
        f_str(&o, "media_type", rec->u.attachment.media_type);
        f_str(&o, "name", rec->u.attachment.name);
        break;
    case TL_MCAP_OP_ATTACHMENT_INDEX: {
        const tl_mcap_attachment_index_t *a = &rec->u.attachment_index;
        f_u64(&o, "create_time", a->create_time);
        f_u64(&o, "data_size", a->data_size);
        f_u64(&o, "length", a->length);
        f_u64(&o, "log_time", a->log_time);
        f_str(&o, "media_type", a->media_type);
        f_str(&o, "name", a->name);
        f_u64(&o, "offset", a->offset);
        break;
    }
    case TL_MCAP_OP_STATISTICS: {
        const tl_mcap_statistics_t *s = &rec->u.statistics;
        f_u64(&o, "attachment_count", s->attachment_count);
        f_u64(&o, "channel_count", s->channel_count);
        f_idmap(&o, "channel_message_counts", &s->channel_message_counts);
        f_u64(&o, "chunk_count", s->chunk_count);
        f_u64(&o, "message_count", s->message_count);
        f_u64(&o, "message_end_time", s->message_end_time);
        f_u64(&o, "message_start_time", s->message_start_time);
        f_u64(&o, "metadata_count", s->metadata_count);
        f_u64(&o, "schema_count", s->schema_count);
        break;
    }
    case TL_MCAP_OP_METADATA:
        f_strmap(&o, "metadata", &rec->u.metadata.metadata);
        f_str(&o, "name", rec->u.metadata.name);
        break;
    case TL_MCAP_OP_METADATA_INDEX:
        f_u64(&o, "length", rec->u.metadata_index.length);
        f_str(&o, "name", rec->u.metadata_index.name);
        f_u64(&o, "offset", rec->u.metadata_index.offset);
        break;
    case TL_MCAP_OP_SUMMARY_OFFSET:
        f_u64(&o, "group_length", rec->u.summary_offset.group_length);
        f_u64(&o, "group_opcode", rec->u.summary_offset.group_opcode);
        f_u64(&o, "group_start", rec->u.summary_offset.group_start);
        break;
    case TL_MCAP_OP_DATA_END:
        f_u64(&o, "data_section_crc", rec->u.data_end.data_section_crc);
        break;
    default:
        break;
    }
    j_raw(&o, "]}");
    return o.err ? TL_MCAP_ERR_IO : TL_MCAP_OK;
}
