/*
 * MCAP record parsing: a bounds-checked cursor, the map and array views,
 * and one parser for every record type; plus the names of codes and
 * opcodes. Shared by the reader (mcap_read*.c) and its summary API.
 *
 * Every read checks what is left first ("n - i < k", which cannot
 * overflow), so no input makes it read outside [content, content + len).
 */
#include "travlearn/mcap.h"

#include <string.h>

#include "mcap_internal.h"

/* ------------------------------------------------------------------------ */
/* Names                                                                    */
/* ------------------------------------------------------------------------ */
const char *tl_mcap_strerror(int code)
{
    switch (code) {
    case TL_MCAP_OK: return "ok";
    case TL_MCAP_END: return "end of file";
    case TL_MCAP_TRUNCATED: return "file truncated";
    case TL_MCAP_SKIPPED: return "damaged data skipped";
    case TL_MCAP_ERR_NULL: return "a required pointer is NULL";
    case TL_MCAP_ERR_STATE: return "writer already finished";
    case TL_MCAP_ERR_ARG: return "argument out of range";
    case TL_MCAP_ERR_IO: return "I/O error";
    case TL_MCAP_ERR_FORMAT: return "not an MCAP file";
    case TL_MCAP_ERR_CORRUPT: return "corrupt data";
    case TL_MCAP_ERR_TRUNCATED: return "file truncated (no footer)";
    case TL_MCAP_ERR_NOMEM: return "out of memory";
    case TL_MCAP_ERR_UNSUPPORTED: return "unsupported feature (compressed chunk)";
    case TL_MCAP_ERR_LIMIT: return "size limit exceeded";
    default: return "unknown error";
    }
}

const char *tl_mcap_opcode_name(uint8_t op)
{
    switch (op) {
    case TL_MCAP_OP_HEADER: return "Header";
    case TL_MCAP_OP_FOOTER: return "Footer";
    case TL_MCAP_OP_SCHEMA: return "Schema";
    case TL_MCAP_OP_CHANNEL: return "Channel";
    case TL_MCAP_OP_MESSAGE: return "Message";
    case TL_MCAP_OP_CHUNK: return "Chunk";
    case TL_MCAP_OP_MESSAGE_INDEX: return "MessageIndex";
    case TL_MCAP_OP_CHUNK_INDEX: return "ChunkIndex";
    case TL_MCAP_OP_ATTACHMENT: return "Attachment";
    case TL_MCAP_OP_ATTACHMENT_INDEX: return "AttachmentIndex";
    case TL_MCAP_OP_STATISTICS: return "Statistics";
    case TL_MCAP_OP_METADATA: return "Metadata";
    case TL_MCAP_OP_METADATA_INDEX: return "MetadataIndex";
    case TL_MCAP_OP_SUMMARY_OFFSET: return "SummaryOffset";
    case TL_MCAP_OP_DATA_END: return "DataEnd";
    default: return "Unknown";
    }
}

/* ------------------------------------------------------------------------ */
/* A bounds-checked cursor                                                  */
/* ------------------------------------------------------------------------ */
typedef struct {
    const uint8_t *p;
    uint64_t n, i;
    const char *bad;             /* the first field that did not fit */
} cur_t;

static cur_t cur_make(const uint8_t *p, uint64_t n)
{
    cur_t c;
    c.p = p;
    c.n = n;
    c.i = 0;
    c.bad = NULL;
    return c;
}

static int c_need(cur_t *c, uint64_t k, const char *field)
{
    if (c->bad != NULL)
        return 0;
    if (c->n - c->i < k) {
        c->bad = field;
        return 0;
    }
    return 1;
}

static uint8_t c_u8(cur_t *c, const char *f)
{
    uint8_t v;
    if (!c_need(c, 1, f))
        return 0;
    v = c->p[c->i];
    c->i += 1;
    return v;
}

static uint16_t c_u16(cur_t *c, const char *f)
{
    uint16_t v;
    if (!c_need(c, 2, f))
        return 0;
    v = le16(c->p + c->i);
    c->i += 2;
    return v;
}

static uint32_t c_u32(cur_t *c, const char *f)
{
    uint32_t v;
    if (!c_need(c, 4, f))
        return 0;
    v = le32(c->p + c->i);
    c->i += 4;
    return v;
}

static uint64_t c_u64(cur_t *c, const char *f)
{
    uint64_t v;
    if (!c_need(c, 8, f))
        return 0;
    v = le64(c->p + c->i);
    c->i += 8;
    return v;
}

static tl_mcap_str_t c_str(cur_t *c, const char *f)
{
    tl_mcap_str_t s;
    uint32_t len = c_u32(c, f);
    s.data = "";
    s.len = 0;
    if (!c_need(c, len, f))
        return s;
    s.data = (const char *)(c->p + c->i);
    s.len = len;
    c->i += len;
    return s;
}

static tl_mcap_bytes_t c_bytes_n(cur_t *c, uint64_t len, const char *f)
{
    tl_mcap_bytes_t b;
    b.data = c->p + c->i;
    b.len = 0;
    if (!c_need(c, len, f))
        return b;
    b.data = c->p + c->i;
    b.len = len;
    c->i += len;
    return b;
}

static tl_mcap_bytes_t c_bytes32(cur_t *c, const char *f)
{
    uint32_t len = c_u32(c, f);
    return c_bytes_n(c, len, f);
}

static tl_mcap_bytes_t c_bytes64(cur_t *c, const char *f)
{
    uint64_t len = c_u64(c, f);
    return c_bytes_n(c, len, f);
}

static tl_mcap_bytes_t c_rest(cur_t *c)
{
    return c_bytes_n(c, c->n - c->i, "data");
}

/* Map<string, string>: every entry is validated here, so that the
 * iterators below need no checks. */
static tl_mcap_map_t c_strmap(cur_t *c, const char *f)
{
    tl_mcap_map_t m;
    cur_t in;
    uint32_t size = c_u32(c, f);
    m.data = c->p + c->i;
    m.size = 0;
    m.count = 0;
    if (!c_need(c, size, f))
        return m;
    in = cur_make(c->p + c->i, size);
    while (in.i < in.n && in.bad == NULL) {
        (void)c_str(&in, f);
        (void)c_str(&in, f);
        m.count++;
    }
    if (in.bad != NULL) {
        c->bad = f;
        m.count = 0;
        return m;
    }
    m.size = size;
    c->i += size;
    return m;
}

/* A map or array of fixed-size entries. */
static tl_mcap_map_t c_fixmap(cur_t *c, uint32_t entry, const char *f)
{
    tl_mcap_map_t m;
    uint32_t size = c_u32(c, f);
    m.data = c->p + c->i;
    m.size = 0;
    m.count = 0;
    if (!c_need(c, size, f))
        return m;
    if (size % entry != 0) {
        c->bad = f;
        return m;
    }
    m.size = size;
    m.count = size / entry;
    c->i += size;
    return m;
}

int tl_mcap_strmap_next(const tl_mcap_map_t *m, uint32_t *cursor, tl_mcap_str_t *key,
                        tl_mcap_str_t *value)
{
    cur_t c;
    tl_mcap_str_t k, v;
    if (m == NULL || cursor == NULL || *cursor >= m->size)
        return 0;
    c = cur_make(m->data, m->size);
    c.i = *cursor;
    k = c_str(&c, "key");
    v = c_str(&c, "value");
    if (c.bad != NULL)       /* only if the caller forged the map or cursor */
        return 0;
    *cursor = (uint32_t)c.i;
    if (key != NULL)
        *key = k;
    if (value != NULL)
        *value = v;
    return 1;
}

int tl_mcap_str_eq(tl_mcap_str_t a, const char *s)
{
    size_t n;
    if (s == NULL)
        return 0;
    n = strlen(s);
    return n == a.len && (n == 0 || memcmp(a.data, s, n) == 0);
}

int tl_mcap_strmap_find(const tl_mcap_map_t *m, const char *key, tl_mcap_str_t *value)
{
    uint32_t cursor = 0;
    tl_mcap_str_t k, v;
    while (tl_mcap_strmap_next(m, &cursor, &k, &v)) {
        if (tl_mcap_str_eq(k, key)) {
            if (value != NULL)
                *value = v;
            return 1;
        }
    }
    return 0;
}

void tl_mcap_idmap_get(const tl_mcap_map_t *m, uint32_t i, uint16_t *key, uint64_t *value)
{
    uint16_t k = 0;
    uint64_t v = 0;
    if (m != NULL && i < m->count && (uint64_t)i * 10u + 10u <= m->size) {
        k = le16(m->data + (size_t)i * 10u);
        v = le64(m->data + (size_t)i * 10u + 2u);
    }
    if (key != NULL)
        *key = k;
    if (value != NULL)
        *value = v;
}

void tl_mcap_msgidx_get(const tl_mcap_map_t *m, uint32_t i, uint64_t *log_time,
                        uint64_t *offset)
{
    uint64_t t = 0, o = 0;
    if (m != NULL && i < m->count && (uint64_t)i * 16u + 16u <= m->size) {
        t = le64(m->data + (size_t)i * 16u);
        o = le64(m->data + (size_t)i * 16u + 8u);
    }
    if (log_time != NULL)
        *log_time = t;
    if (offset != NULL)
        *offset = o;
}

/* ------------------------------------------------------------------------ */
/* Record parsing                                                           */
/* ------------------------------------------------------------------------ */

int tl_mcap_parse_record(uint8_t op, const uint8_t *content, uint64_t len,
                        tl_mcap_record_t *rec, const char **bad, uint64_t *used)
{
    cur_t c = cur_make(content, len);
    rec->opcode = op;
    rec->length = len;
    rec->content = content;
    switch (op) {
    case TL_MCAP_OP_HEADER: {
        tl_mcap_header_t *h = &rec->u.header;
        h->profile = c_str(&c, "profile");
        h->library = c_str(&c, "library");
        break;
    }
    case TL_MCAP_OP_FOOTER: {
        tl_mcap_footer_t *f = &rec->u.footer;
        f->summary_start = c_u64(&c, "summary_start");
        f->summary_offset_start = c_u64(&c, "summary_offset_start");
        f->summary_crc = c_u32(&c, "summary_crc");
        break;
    }
    case TL_MCAP_OP_SCHEMA: {
        tl_mcap_schema_t *s = &rec->u.schema;
        s->id = c_u16(&c, "id");
        s->name = c_str(&c, "name");
        s->encoding = c_str(&c, "encoding");
        s->data = c_bytes32(&c, "data");
        if (c.bad == NULL && s->id == 0)
            return 0;            /* "invalid and should be ignored" (spec) */
        break;
    }
    case TL_MCAP_OP_CHANNEL: {
        tl_mcap_channel_t *ch = &rec->u.channel;
        ch->id = c_u16(&c, "id");
        ch->schema_id = c_u16(&c, "schema_id");
        ch->topic = c_str(&c, "topic");
        ch->message_encoding = c_str(&c, "message_encoding");
        ch->metadata = c_strmap(&c, "metadata");
        break;
    }
    case TL_MCAP_OP_MESSAGE: {
        tl_mcap_message_t *m = &rec->u.message;
        m->channel_id = c_u16(&c, "channel_id");
        m->sequence = c_u32(&c, "sequence");
        m->log_time = c_u64(&c, "log_time");
        m->publish_time = c_u64(&c, "publish_time");
        m->data = c_rest(&c);
        break;
    }
    case TL_MCAP_OP_CHUNK: {
        tl_mcap_chunk_t *k = &rec->u.chunk;
        k->message_start_time = c_u64(&c, "message_start_time");
        k->message_end_time = c_u64(&c, "message_end_time");
        k->uncompressed_size = c_u64(&c, "uncompressed_size");
        k->uncompressed_crc = c_u32(&c, "uncompressed_crc");
        k->compression = c_str(&c, "compression");
        k->records = c_bytes64(&c, "records");
        break;
    }
    case TL_MCAP_OP_MESSAGE_INDEX: {
        tl_mcap_message_index_t *mi = &rec->u.message_index;
        mi->channel_id = c_u16(&c, "channel_id");
        mi->records = c_fixmap(&c, 16, "records");
        break;
    }
    case TL_MCAP_OP_CHUNK_INDEX: {
        tl_mcap_chunk_index_t *ci = &rec->u.chunk_index;
        ci->message_start_time = c_u64(&c, "message_start_time");
        ci->message_end_time = c_u64(&c, "message_end_time");
        ci->chunk_start_offset = c_u64(&c, "chunk_start_offset");
        ci->chunk_length = c_u64(&c, "chunk_length");
        ci->message_index_offsets = c_fixmap(&c, 10, "message_index_offsets");
        ci->message_index_length = c_u64(&c, "message_index_length");
        ci->compression = c_str(&c, "compression");
        ci->compressed_size = c_u64(&c, "compressed_size");
        ci->uncompressed_size = c_u64(&c, "uncompressed_size");
        break;
    }
    case TL_MCAP_OP_ATTACHMENT: {
        tl_mcap_attachment_t *a = &rec->u.attachment;
        a->log_time = c_u64(&c, "log_time");
        a->create_time = c_u64(&c, "create_time");
        a->name = c_str(&c, "name");
        a->media_type = c_str(&c, "media_type");
        a->data = c_bytes64(&c, "data");
        a->crc = c_u32(&c, "crc");
        break;
    }
    case TL_MCAP_OP_ATTACHMENT_INDEX: {
        tl_mcap_attachment_index_t *a = &rec->u.attachment_index;
        a->offset = c_u64(&c, "offset");
        a->length = c_u64(&c, "length");
        a->log_time = c_u64(&c, "log_time");
        a->create_time = c_u64(&c, "create_time");
        a->data_size = c_u64(&c, "data_size");
        a->name = c_str(&c, "name");
        a->media_type = c_str(&c, "media_type");
        break;
    }
    case TL_MCAP_OP_STATISTICS: {
        tl_mcap_statistics_t *s = &rec->u.statistics;
        s->message_count = c_u64(&c, "message_count");
        s->schema_count = c_u16(&c, "schema_count");
        s->channel_count = c_u32(&c, "channel_count");
        s->attachment_count = c_u32(&c, "attachment_count");
        s->metadata_count = c_u32(&c, "metadata_count");
        s->chunk_count = c_u32(&c, "chunk_count");
        s->message_start_time = c_u64(&c, "message_start_time");
        s->message_end_time = c_u64(&c, "message_end_time");
        s->channel_message_counts = c_fixmap(&c, 10, "channel_message_counts");
        break;
    }
    case TL_MCAP_OP_METADATA: {
        tl_mcap_metadata_t *m = &rec->u.metadata;
        m->name = c_str(&c, "name");
        m->metadata = c_strmap(&c, "metadata");
        break;
    }
    case TL_MCAP_OP_METADATA_INDEX: {
        tl_mcap_metadata_index_t *m = &rec->u.metadata_index;
        m->offset = c_u64(&c, "offset");
        m->length = c_u64(&c, "length");
        m->name = c_str(&c, "name");
        break;
    }
    case TL_MCAP_OP_SUMMARY_OFFSET: {
        tl_mcap_summary_offset_t *s = &rec->u.summary_offset;
        s->group_opcode = c_u8(&c, "group_opcode");
        s->group_start = c_u64(&c, "group_start");
        s->group_length = c_u64(&c, "group_length");
        break;
    }
    case TL_MCAP_OP_DATA_END:
        rec->u.data_end.data_section_crc = c_u32(&c, "data_section_crc");
        break;
    default:
        return 0;
    }
    if (c.bad != NULL) {
        *bad = c.bad;
        return -1;
    }
    if (used != NULL)
        *used = c.i;
    return 1;
}

