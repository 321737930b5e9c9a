/*
 * Fuzz target for the MCAP reader (port/mcap/mcap_read*.c, mcap_json.c).
 *
 * Arbitrary bytes are read as an MCAP file from memory, in SKIP and in STOP
 * mode, once as given and once behind the magic (so that random inputs get
 * past the first check). Whatever the input:
 *  - every call returns a defined status, and the reader ends (a bounded
 *    number of next() calls) with a sticky final status;
 *  - every pointer in every record points inside the input buffer (the
 *    memory reader is zero-copy), every map iterates to its count; records
 *    from a compressed chunk (zstd, lz4) point into the reader's
 *    decompression buffer instead: every byte of them is read, so ASan
 *    reports a pointer or length that runs outside it;
 *  - the summary API agrees with itself.
 * The sanitizers (ASan, UBSan) report any out-of-bounds read.
 *
 * In CI, test/fuzz/fuzz_main.c runs this over test/fuzz/corpus_mcap_read/
 * (seeds written by our writer: a complete log, the same without summary,
 * a cut one, damaged ones, hand-made files with padding, private records,
 * messages outside chunks and a compressed chunk; zstd and lz4 files,
 * complete, cut and damaged) plus random inputs. By hand, configure with
 * clang and -DTL_FUZZ=ON, which builds fuzz_mcap_read_libfuzzer against
 * the same libraries:
 *   CC=clang cmake -S . -B build-fuzz -DTL_FUZZ=ON && cmake --build build-fuzz
 *   build-fuzz/test/fuzz_mcap_read_libfuzzer test/fuzz/corpus_mcap_read
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/mcap.h"

typedef struct {
    const uint8_t *lo, *hi;
    int decompressed;            /* records of a compressed chunk: no span */
    unsigned sum;                /* bytes read in that case (kept live) */
} tl_fz_span_t;

static void tl_fz_fail(const char *what)
{
    fprintf(stderr, "fuzz_mcap_read: %s\n", what);
    abort(); /* libFuzzer and the regression runner both report it */
}

static void tl_fz_in(const tl_fz_span_t *s, const void *p, uint64_t len, const char *what)
{
    const uint8_t *q = (const uint8_t *)p;
    if (len == 0)
        return;
    if (s->decompressed) {
        /* Outside the input by design: touch every byte instead. */
        volatile const uint8_t *v = q;
        uint64_t i;
        unsigned acc = 0;
        if (q == NULL)
            tl_fz_fail(what);
        for (i = 0; i < len; i++)
            acc += v[i];
        ((tl_fz_span_t *)(uintptr_t)s)->sum += acc;
        return;
    }
    if (q < s->lo || q > s->hi || len > (uint64_t)(s->hi - q))
        tl_fz_fail(what);
}

static void tl_fz_str(const tl_fz_span_t *s, tl_mcap_str_t v, const char *what)
{
    tl_fz_in(s, v.data, v.len, what);
}

static void tl_fz_strmap(const tl_fz_span_t *s, const tl_mcap_map_t *m)
{
    uint32_t cursor = 0, n = 0;
    tl_mcap_str_t k, v;
    tl_fz_in(s, m->data, m->size, "map outside the input");
    while (tl_mcap_strmap_next(m, &cursor, &k, &v)) {
        tl_fz_str(s, k, "map key outside the input");
        tl_fz_str(s, v, "map value outside the input");
        n++;
    }
    if (n != m->count)
        tl_fz_fail("map entries differ from its count");
    (void)tl_mcap_strmap_find(m, "offered_qos_profiles", &v);
}

static void tl_fz_fixmap(const tl_fz_span_t *s, const tl_mcap_map_t *m, int msgidx)
{
    uint32_t i;
    tl_fz_in(s, m->data, m->size, "map outside the input");
    for (i = 0; i < m->count; i++) {
        uint16_t k;
        uint64_t a, b;
        if (msgidx)
            tl_mcap_msgidx_get(m, i, &a, &b);
        else
            tl_mcap_idmap_get(m, i, &k, &a);
    }
}

static void tl_fz_record(const tl_fz_span_t *s, const tl_mcap_record_t *r, FILE *sink)
{
    tl_fz_in(s, r->content, r->length, "record content outside the input");
    switch (r->opcode) {
    case TL_MCAP_OP_HEADER:
        tl_fz_str(s, r->u.header.profile, "profile");
        tl_fz_str(s, r->u.header.library, "library");
        break;
    case TL_MCAP_OP_SCHEMA:
        tl_fz_str(s, r->u.schema.name, "schema name");
        tl_fz_str(s, r->u.schema.encoding, "schema encoding");
        tl_fz_in(s, r->u.schema.data.data, r->u.schema.data.len, "schema data");
        if (r->u.schema.id == 0)
            tl_fz_fail("a schema with id 0 was yielded");
        break;
    case TL_MCAP_OP_CHANNEL:
        tl_fz_str(s, r->u.channel.topic, "topic");
        tl_fz_str(s, r->u.channel.message_encoding, "message encoding");
        tl_fz_strmap(s, &r->u.channel.metadata);
        break;
    case TL_MCAP_OP_MESSAGE:
        tl_fz_in(s, r->u.message.data.data, r->u.message.data.len, "message data");
        break;
    case TL_MCAP_OP_CHUNK:
        tl_fz_str(s, r->u.chunk.compression, "compression");
        tl_fz_in(s, r->u.chunk.records.data, r->u.chunk.records.len, "chunk records");
        break;
    case TL_MCAP_OP_MESSAGE_INDEX:
        tl_fz_fixmap(s, &r->u.message_index.records, 1);
        break;
    case TL_MCAP_OP_CHUNK_INDEX:
        tl_fz_fixmap(s, &r->u.chunk_index.message_index_offsets, 0);
        tl_fz_str(s, r->u.chunk_index.compression, "compression");
        break;
    case TL_MCAP_OP_ATTACHMENT:
        tl_fz_str(s, r->u.attachment.name, "attachment name");
        tl_fz_str(s, r->u.attachment.media_type, "media type");
        tl_fz_in(s, r->u.attachment.data.data, r->u.attachment.data.len, "attachment data");
        break;
    case TL_MCAP_OP_ATTACHMENT_INDEX:
        tl_fz_str(s, r->u.attachment_index.name, "attachment index name");
        tl_fz_str(s, r->u.attachment_index.media_type, "attachment index media type");
        break;
    case TL_MCAP_OP_STATISTICS:
        tl_fz_fixmap(s, &r->u.statistics.channel_message_counts, 0);
        break;
    case TL_MCAP_OP_METADATA:
        tl_fz_str(s, r->u.metadata.name, "metadata name");
        tl_fz_strmap(s, &r->u.metadata.metadata);
        break;
    case TL_MCAP_OP_METADATA_INDEX:
        tl_fz_str(s, r->u.metadata_index.name, "metadata index name");
        break;
    default:
        break;
    }
    if (sink != NULL && tl_mcap_json_record(sink, r) != TL_MCAP_OK)
        tl_fz_fail("JSON printing failed");
}

static void tl_fz_read(const uint8_t *data, size_t size, tl_mcap_on_damage_t mode, FILE *sink)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t opt;
    tl_mcap_record_t rec;
    tl_mcap_summary_t sum;
    tl_fz_span_t span;
    uint64_t cursor = 0, calls = 0, limit = 64u * (uint64_t)size + 64u;
    int rc, srx, in_compressed = 0;
    uint64_t inner_left = 0;     /* records a compressed chunk may still yield */

    memset(&span, 0, sizeof span);
    span.lo = data;
    span.hi = data + size;
    tl_mcap_reader_options_default(&opt);
    opt.on_damage = mode;
    opt.max_record_bytes = 1u << 20;
    if (tl_mcap_reader_open_mem(&r, data, size, &opt, NULL, 0) != TL_MCAP_OK)
        tl_fz_fail("open_mem failed on a valid buffer");

    rc = tl_mcap_reader_summary(r, &sum);
    if (rc != TL_MCAP_OK && rc != TL_MCAP_ERR_TRUNCATED && rc != TL_MCAP_ERR_CORRUPT)
        tl_fz_fail("summary returned an undefined code");
    if (sum.problem == NULL || (rc == TL_MCAP_OK) != (sum.has_footer && sum.summary_ok))
        tl_fz_fail("summary status disagrees with its flags");
    while ((srx = tl_mcap_reader_summary_next(r, &cursor, &rec)) == TL_MCAP_OK) {
        tl_fz_record(&span, &rec, NULL);
        if (++calls > limit)
            tl_fz_fail("summary iteration does not end");
    }
    if (srx != TL_MCAP_END && srx != TL_MCAP_ERR_CORRUPT && srx != TL_MCAP_ERR_TRUNCATED)
        tl_fz_fail("summary_next returned an undefined code");

    calls = 0;
    for (;;) {
        rc = tl_mcap_reader_next(r, &rec);
        if (rc == TL_MCAP_OK && rec.in_chunk && in_compressed) {
            /* A compressed chunk yields up to uncompressed_size / 9
             * records, more than the input's size allows for. */
            if (inner_left == 0)
                tl_fz_fail("a compressed chunk yields more records than fit in it");
            inner_left--;
        } else if (++calls > limit) {
            tl_fz_fail("next() does not end");
        }
        if (rc == TL_MCAP_OK) {
            if (rec.offset >= size)
                tl_fz_fail("record offset past the end");
            if (rec.opcode == TL_MCAP_OP_CHUNK && !rec.in_chunk) {
                in_compressed = rec.u.chunk.compression.len != 0;
                inner_left = rec.u.chunk.uncompressed_size / TL_MCAP_RECORD_PREFIX;
            } else if (!rec.in_chunk) {
                in_compressed = 0;
            }
            if (rec.in_chunk && in_compressed) {
                tl_fz_span_t dspan = span;
                dspan.decompressed = 1;
                if (rec.offset != rec.chunk_offset)
                    tl_fz_fail("a record of a compressed chunk not at the chunk's offset");
                tl_fz_record(&dspan, &rec, sink);
            } else {
                tl_fz_record(&span, &rec, sink);
            }
            continue;
        }
        if (rc == TL_MCAP_SKIPPED) {
            if (mode != TL_MCAP_ON_DAMAGE_SKIP)
                tl_fz_fail("SKIPPED in STOP mode");
            if (tl_mcap_reader_error_code(r) >= 0 || tl_mcap_reader_errmsg(r)[0] == '\0' ||
                tl_mcap_reader_resume_offset(r) > size)
                tl_fz_fail("a damage report without kind, message or sane resume offset");
            continue;
        }
        if (rc != TL_MCAP_END && rc != TL_MCAP_TRUNCATED && rc != TL_MCAP_ERR_FORMAT &&
            rc != TL_MCAP_ERR_CORRUPT && rc != TL_MCAP_ERR_UNSUPPORTED && rc != TL_MCAP_ERR_LIMIT)
            tl_fz_fail("next() returned an undefined code");
        if (rc == TL_MCAP_TRUNCATED && tl_mcap_reader_error_offset(r) > size)
            tl_fz_fail("truncation offset past the end");
        if (tl_mcap_reader_next(r, &rec) != rc)
            tl_fz_fail("final status is not sticky");
        break;
    }
    tl_mcap_reader_close(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static FILE *sink;           /* JSON goes nowhere; printing is exercised */
    uint8_t *with_magic;
    if (sink == NULL)
        sink = fopen("/dev/null", "w");
    tl_fz_read(data, size, TL_MCAP_ON_DAMAGE_SKIP, sink);
    tl_fz_read(data, size, TL_MCAP_ON_DAMAGE_STOP, NULL);
    if (size >= TL_MCAP_MAGIC_SIZE && memcmp(data, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE) == 0)
        return 0;
    with_magic = (uint8_t *)malloc(size + TL_MCAP_MAGIC_SIZE);
    if (with_magic == NULL)
        return 0;
    memcpy(with_magic, TL_MCAP_MAGIC, TL_MCAP_MAGIC_SIZE);
    if (size > 0)
        memcpy(with_magic + TL_MCAP_MAGIC_SIZE, data, size);
    tl_fz_read(with_magic, size + TL_MCAP_MAGIC_SIZE, TL_MCAP_ON_DAMAGE_SKIP, NULL);
    free(with_magic);
    return 0;
}
