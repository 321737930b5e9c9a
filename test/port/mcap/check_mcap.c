/*
 * MCAP writer and reader (port/mcap_*.c): round trip, summary, truncation
 * at every byte, damaged bytes, full disk, odd inputs.
 *
 * The sample file: 3 schemas, 3 channels (one added between chunks), one
 * metadata record, one attachment and 6 chunks ("frames") of 1 to 4
 * messages each, written by our writer; also the same frames without
 * finish() (what a power cut after the last flush leaves). The same sample
 * with zstd and lz4 chunks checks the compressed paths (round trip,
 * truncation, damage); a rosbag2-like zstd file is read message by message.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "travlearn/mcap.h"

/* ------------------------------------------------------------------------ */
/* Helpers                                                                  */
/* ------------------------------------------------------------------------ */

/* ck_assert records its location through a pipe at every call, a system
 * call each: the loops below check millions of things, so they test
 * first and only call Check on failure. */
#define REQUIRE(cond, ...)                                                   \
    do {                                                                     \
        if (!(cond))                                                         \
            ck_abort_msg(__VA_ARGS__);                                       \
    } while (0)
static uint64_t rng_next(uint64_t *s)
{
    /* xorshift64*: deterministic on every platform */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ull;
}

static char g_tmpdir[512];

static void make_tmpdir(void)
{
    const char *base = getenv("TMPDIR");
    if (g_tmpdir[0] != '\0')
        return;
    snprintf(g_tmpdir, sizeof g_tmpdir, "%.400s/tl_mcap_XXXXXX",
             base && base[0] ? base : "/tmp");
    if (mkdtemp(g_tmpdir) == NULL) {   /* called from main too: no ck_assert */
        fprintf(stderr, "cannot create %s: %s\n", g_tmpdir, strerror(errno));
        exit(1);
    }
}

static void tmp_path(char *out, size_t cap, const char *name)
{
    make_tmpdir();
    snprintf(out, cap, "%s/%s", g_tmpdir, name);
}

static uint8_t *read_whole(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long n;
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    ck_assert_int_ge(n, 0);
    ck_assert_int_eq(fseek(f, 0, SEEK_SET), 0);
    buf = malloc((size_t)n + 1);
    ck_assert_ptr_nonnull(buf);
    ck_assert_uint_eq(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *size = (size_t)n;
    return buf;
}

static void write_whole(const char *path, const uint8_t *buf, size_t size)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(buf, 1, size, f), size);
    ck_assert_int_eq(fclose(f), 0);
}

/* ------------------------------------------------------------------------ */
/* The sample                                                               */
/* ------------------------------------------------------------------------ */
#define MAX_MSGS 64
#define MAX_CHUNKS 16
#define MAX_PAYLOAD 48

typedef struct {
    uint16_t ch;
    uint32_t seq;
    uint64_t log_time, publish_time;
    size_t len;
    uint8_t data[MAX_PAYLOAD];
} msg_t;

typedef struct {
    uint8_t *buf;
    size_t size;
    int finished;
    size_t n_chunks;
    uint64_t chunk_off[MAX_CHUNKS];   /* file offset of each chunk */
    uint64_t chunk_end[MAX_CHUNKS];   /* end of the chunk record */
    size_t first_msg[MAX_CHUNKS], n_msg[MAX_CHUNKS];
    msg_t msgs[MAX_MSGS];
    size_t n_msgs;
    uint64_t bounds[256];             /* ends of top-level records */
    size_t n_bounds;
    uint64_t t_first, t_last;
    uint64_t ch_count[4];
} sample_t;

static const char SCHEMA_A[] = "int32 x\nint32 y\n";
static const char SCHEMA_B[] = "uint8[] data\n";
static const char SCHEMA_C[] = "string note\n";
static const uint8_t ATTACHMENT[5] = {1, 2, 3, 4, 250};

static void sample_free(sample_t *s) { free(s->buf); }

/* Record boundaries by walking the file's top-level records. */
static void sample_bounds(sample_t *s)
{
    uint64_t pos = 8;
    s->n_bounds = 0;
    while (pos + 9 <= s->size) {
        uint64_t len = 0;
        int i;
        for (i = 0; i < 8; i++)
            len |= (uint64_t)s->buf[pos + 1 + (uint64_t)i] << (8 * i);
        if (len > s->size - pos - 9)
            break;
        pos += 9 + len;
        ck_assert_uint_lt(s->n_bounds, 256);
        s->bounds[s->n_bounds++] = pos;
    }
}

/* The sample with chunks compressed by `compression` ("", "zstd", "lz4"). */
static void make_sample_c(sample_t *s, int finish, const char *name, const char *compression)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    char path[1024], err[256];
    uint16_t sa, sb, sc = 0, c1, c2, c3 = 0;
    uint64_t seed = 12345;
    size_t f, k;
    tl_mcap_kv_t qos[1] = {{"offered_qos_profiles", "- history: keep_last\n  depth: 1\n"}};
    tl_mcap_kv_t meta[2] = {{"version", "1"}, {"capacity_map_size", "200"}};

    memset(s, 0, sizeof *s);
    tmp_path(path, sizeof path, name);
    tl_mcap_writer_options_default(&opt);
    opt.profile = "ros2";
    opt.library = "travlearn-test";
    opt.compression = compression;
    ck_assert_msg(tl_mcap_writer_open(&w, path, &opt, err, sizeof err) == TL_MCAP_OK, "%s", err);
    ck_assert_int_eq(tl_mcap_writer_add_schema(w, "test_msgs/msg/A", "ros2msg", SCHEMA_A,
                                               strlen(SCHEMA_A), &sa), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_schema(w, "test_msgs/msg/B", "ros2msg", SCHEMA_B,
                                               strlen(SCHEMA_B), &sb), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, sa, "/a", "cdr", qos, 1, &c1), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, sb, "/b", "cdr", NULL, 0, &c2), TL_MCAP_OK);
    ck_assert_uint_eq(sa, 1);
    ck_assert_uint_eq(sb, 2);
    ck_assert_uint_eq(c1, 1);
    ck_assert_uint_eq(c2, 2);
    ck_assert_int_eq(tl_mcap_writer_write_metadata(w, "travlearn", meta, 2), TL_MCAP_OK);

    for (f = 0; f < 6; f++) {
        size_t n = 1 + (size_t)(rng_next(&seed) % 3u) + (f >= 3 ? 1u : 0u);
        if (f == 3) {
            ck_assert_int_eq(tl_mcap_writer_add_schema(w, "test_msgs/msg/C", "ros2msg",
                                                       SCHEMA_C, strlen(SCHEMA_C), &sc),
                             TL_MCAP_OK);
            ck_assert_int_eq(tl_mcap_writer_add_channel(w, sc, "/c", "cdr", qos, 1, &c3),
                             TL_MCAP_OK);
            ck_assert_int_eq(tl_mcap_writer_write_attachment(w, "calib.bin",
                                                             "application/octet-stream", 7, 3,
                                                             ATTACHMENT, sizeof ATTACHMENT),
                             TL_MCAP_OK);
        }
        s->first_msg[f] = s->n_msgs;
        for (k = 0; k < n; k++) {
            msg_t *m = &s->msgs[s->n_msgs++];
            size_t b;
            uint16_t chs[3];
            chs[0] = c1;
            chs[1] = c2;
            chs[2] = f >= 3 ? c3 : c1;
            m->ch = chs[k % 3];
            m->seq = (uint32_t)(100 * f + k);
            /* log times not monotonic inside a chunk, on purpose */
            m->log_time = 1000000u * (f + 1) + 10u * (uint64_t)((k * 7) % n);
            m->publish_time = m->log_time - 5;
            m->len = 1 + (size_t)(rng_next(&seed) % (MAX_PAYLOAD - 1));
            for (b = 0; b < m->len; b++)
                m->data[b] = (uint8_t)rng_next(&seed);
            ck_assert_int_eq(tl_mcap_writer_write_message(w, m->ch, m->seq, m->log_time,
                                                          m->publish_time, m->data, m->len),
                             TL_MCAP_OK);
            if (s->n_msgs == 1 || m->log_time < s->t_first)
                s->t_first = m->log_time;
            if (m->log_time > s->t_last)
                s->t_last = m->log_time;
            s->ch_count[m->ch]++;
        }
        s->n_msg[f] = n;
        s->chunk_off[f] = tl_mcap_writer_offset(w);
        ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
        ck_assert_uint_eq(tl_mcap_writer_last_chunk_offset(w), s->chunk_off[f]);
        ck_assert_uint_eq(tl_mcap_writer_chunk_count(w), f + 1);
        /* a second flush with nothing pending is a no-op */
        ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
        ck_assert_uint_eq(tl_mcap_writer_chunk_count(w), f + 1);
    }
    s->n_chunks = 6;
    if (finish)
        ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_OK);
    else
        tl_mcap_writer_free(w);  /* a power cut after the last flush */
    s->finished = finish;
    s->buf = read_whole(path, &s->size);
    sample_bounds(s);
    for (f = 0; f < s->n_chunks; f++) {
        uint64_t len = 0;
        int i;
        ck_assert_uint_eq(s->buf[s->chunk_off[f]], TL_MCAP_OP_CHUNK);
        for (i = 0; i < 8; i++)
            len |= (uint64_t)s->buf[s->chunk_off[f] + 1 + (uint64_t)i] << (8 * i);
        s->chunk_end[f] = s->chunk_off[f] + 9 + len;
    }
}

static void make_sample(sample_t *s, int finish, const char *name)
{
    make_sample_c(s, finish, name, "");
}

/* Is `compression` in this build? If not, the writer refuses it (and the
 * compressed tests have nothing more to check). */
static int have_codec(const char *compression)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    char path[1024], err[256];
    if (tl_mcap_compression_supported(compression))
        return 1;
    tmp_path(path, sizeof path, "nocodec.mcap");
    tl_mcap_writer_options_default(&opt);
    opt.compression = compression;
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, &opt, err, sizeof err),
                     TL_MCAP_ERR_UNSUPPORTED);
    ck_assert_ptr_null(w);
    ck_assert_msg(strstr(err, compression) != NULL, "%s", err);
    printf("TL_SKIP: built without %s\n", compression);
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Reading everything                                                       */
/* ------------------------------------------------------------------------ */
#define MAX_EVENTS 64

typedef struct {
    int final_rc;
    uint64_t final_off;
    char final_msg[400];
    size_t n_events;
    int ev_code[MAX_EVENTS];
    uint64_t ev_off[MAX_EVENTS];
    uint64_t ev_resume[MAX_EVENTS];
    char ev_msg[4][400];
    size_t n_got;
    msg_t got[MAX_MSGS * 2];
    int got_in_chunk[MAX_MSGS * 2];
    uint64_t got_chunk[MAX_MSGS * 2];
    size_t n_records, n_chunks, n_mi, n_schemas, n_channels, n_metadata, n_attach;
    tl_mcap_reader_stats_t stats;
} readout_t;

static uint64_t st_size_of(const tl_mcap_reader_t *r)
{
    tl_mcap_reader_stats_t st;
    tl_mcap_reader_stats(r, &st);
    return st.file_size;
}

static void read_all_r(tl_mcap_reader_t *r, readout_t *o)
{
    tl_mcap_record_t rec;
    size_t calls = 0;
    memset(o, 0, sizeof *o);
    for (;;) {
        int rc = tl_mcap_reader_next(r, &rec);
        REQUIRE(++calls < 100000, "reader does not terminate");
        if (rc == TL_MCAP_OK) {
            o->n_records++;
            switch (rec.opcode) {
            case TL_MCAP_OP_MESSAGE:
                if (o->n_got < MAX_MSGS * 2) {
                    msg_t *m = &o->got[o->n_got];
                    m->ch = rec.u.message.channel_id;
                    m->seq = rec.u.message.sequence;
                    m->log_time = rec.u.message.log_time;
                    m->publish_time = rec.u.message.publish_time;
                    m->len = (size_t)rec.u.message.data.len;
                    if (m->len > MAX_PAYLOAD)
                        m->len = MAX_PAYLOAD + 1;   /* never equal to a sample's */
                    else if (m->len > 0)
                        memcpy(m->data, rec.u.message.data.data, m->len);
                    o->got_in_chunk[o->n_got] = rec.in_chunk;
                    o->got_chunk[o->n_got] = rec.chunk_offset;
                }
                o->n_got++;
                break;
            case TL_MCAP_OP_CHUNK: o->n_chunks++; break;
            case TL_MCAP_OP_MESSAGE_INDEX: o->n_mi++; break;
            case TL_MCAP_OP_SCHEMA: o->n_schemas++; break;
            case TL_MCAP_OP_CHANNEL: o->n_channels++; break;
            case TL_MCAP_OP_METADATA: o->n_metadata++; break;
            case TL_MCAP_OP_ATTACHMENT: o->n_attach++; break;
            default: break;
            }
            continue;
        }
        if (rc == TL_MCAP_SKIPPED) {
            if (o->n_events < MAX_EVENTS) {
                o->ev_code[o->n_events] = tl_mcap_reader_error_code(r);
                o->ev_off[o->n_events] = tl_mcap_reader_error_offset(r);
                o->ev_resume[o->n_events] = tl_mcap_reader_resume_offset(r);
                REQUIRE(o->ev_resume[o->n_events] <= st_size_of(r), "resume offset past the end");
                if (o->n_events < 4)
                    snprintf(o->ev_msg[o->n_events], sizeof o->ev_msg[0], "%s",
                             tl_mcap_reader_errmsg(r));
            }
            o->n_events++;
            continue;
        }
        o->final_rc = rc;
        o->final_off = tl_mcap_reader_error_offset(r);
        snprintf(o->final_msg, sizeof o->final_msg, "%s", tl_mcap_reader_errmsg(r));
        /* sticky */
        REQUIRE(tl_mcap_reader_next(r, &rec) == rc, "final status %d is not sticky", rc);
        break;
    }
    tl_mcap_reader_stats(r, &o->stats);
}

static void read_all_mem(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode,
                         readout_t *o)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t opt;
    char err[256];
    tl_mcap_reader_options_default(&opt);
    opt.on_damage = mode;
    REQUIRE(tl_mcap_reader_open_mem(&r, buf, size, &opt, err, sizeof err) == TL_MCAP_OK,
            "open_mem: %s", err);
    read_all_r(r, o);
    tl_mcap_reader_close(r);
}

static void read_all_file(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode,
                          readout_t *o)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t opt;
    char err[256], path[1024];
    tmp_path(path, sizeof path, "damaged.mcap");
    write_whole(path, buf, size);
    tl_mcap_reader_options_default(&opt);
    opt.on_damage = mode;
    REQUIRE(tl_mcap_reader_open(&r, path, &opt, err, sizeof err) == TL_MCAP_OK, "open: %s", err);
    read_all_r(r, o);
    tl_mcap_reader_close(r);
}

static int msg_eq(const msg_t *a, const msg_t *b)
{
    return a->ch == b->ch && a->seq == b->seq && a->log_time == b->log_time &&
           a->publish_time == b->publish_time && a->len == b->len &&
           memcmp(a->data, b->data, a->len) == 0;
}

/* The messages read are exactly those of the chunks with keep[f] set, in
 * order, each from inside its chunk. */
static void expect_chunks(const sample_t *s, const readout_t *o, const int *keep,
                          const char *what)
{
    size_t f, k, i = 0;
    for (f = 0; f < s->n_chunks; f++) {
        if (!keep[f])
            continue;
        for (k = 0; k < s->n_msg[f]; k++, i++) {
            REQUIRE(i < o->n_got, "%s: message %lu of chunk %lu missing", what,
                          (unsigned long)k, (unsigned long)f);
            REQUIRE(msg_eq(&s->msgs[s->first_msg[f] + k], &o->got[i]),
                          "%s: message %lu of chunk %lu differs", what, (unsigned long)k,
                          (unsigned long)f);
            REQUIRE(o->got_in_chunk[i] && o->got_chunk[i] == s->chunk_off[f],
                          "%s: message %lu of chunk %lu not flagged as from the chunk at %llu",
                          what, (unsigned long)k, (unsigned long)f,
                          (unsigned long long)s->chunk_off[f]);
        }
    }
    REQUIRE(o->n_got == i, "%s: %lu messages read, %lu expected", what,
                  (unsigned long)o->n_got, (unsigned long)i);
}

static int has_event_at(const readout_t *o, uint64_t off)
{
    size_t i;
    for (i = 0; i < o->n_events && i < MAX_EVENTS; i++)
        if (o->ev_off[i] == off)
            return 1;
    return 0;
}

/* Is off inside a range reported as damaged and skipped? */
static int in_skipped_range(const readout_t *o, uint64_t off)
{
    size_t i;
    for (i = 0; i < o->n_events && i < MAX_EVENTS; i++)
        if (o->ev_off[i] <= off && off < o->ev_resume[i])
            return 1;
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Tests                                                                    */
/* ------------------------------------------------------------------------ */
START_TEST(test_crc32)
{
    static const char v[] = "123456789";
    uint32_t c;
    size_t i;
    ck_assert_uint_eq(tl_crc32(0, v, 9), 0xCBF43926u);
    ck_assert_uint_eq(tl_crc32(0, "", 0), 0);
    /* chained in every split gives the same */
    for (i = 0; i <= 9; i++) {
        c = tl_crc32(0, v, i);
        c = tl_crc32(c, v + i, 9 - i);
        ck_assert_uint_eq(c, 0xCBF43926u);
    }
    {
        uint8_t big[1000];
        uint32_t slow = 0xFFFFFFFFu;
        for (i = 0; i < sizeof big; i++)
            big[i] = (uint8_t)(i * 31u + 7u);
        /* bit-by-bit reference */
        for (i = 0; i < sizeof big; i++) {
            int b;
            slow ^= big[i];
            for (b = 0; b < 8; b++)
                slow = (slow & 1u) ? (slow >> 1) ^ 0xEDB88320u : slow >> 1;
        }
        ck_assert_uint_eq(tl_crc32(0, big, sizeof big), ~slow);
    }
}
END_TEST

static void check_roundtrip_c(int from_file, const char *compression)
{
    sample_t s;
    readout_t o;
    int keep[MAX_CHUNKS];
    size_t f;
    char name[64];
    snprintf(name, sizeof name, "roundtrip%s.mcap", compression);
    make_sample_c(&s, 1, name, compression);
    if (from_file)
        read_all_file(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    else
        read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_msg(o.final_rc == TL_MCAP_END, "final %d: %s", o.final_rc, o.final_msg);
    ck_assert_uint_eq(o.final_off, s.size);
    ck_assert_uint_eq(o.n_events, 0);
    for (f = 0; f < MAX_CHUNKS; f++)
        keep[f] = 1;
    expect_chunks(&s, &o, keep, "round trip");
    ck_assert_uint_eq(o.n_chunks, 6);
    ck_assert_uint_eq(o.stats.chunks, 6);
    ck_assert_uint_eq(o.stats.messages, s.n_msgs);
    ck_assert_uint_eq(o.stats.damaged, 0);
    /* 3 schemas and 3 channels in the data section, again in the summary */
    ck_assert_uint_eq(o.n_schemas, 6);
    ck_assert_uint_eq(o.n_channels, 6);
    ck_assert_uint_eq(o.n_metadata, 1);
    ck_assert_uint_eq(o.n_attach, 1);
    ck_assert_uint_ge(o.n_mi, 6);
    sample_free(&s);
}

static void check_roundtrip(int from_file) { check_roundtrip_c(from_file, ""); }

START_TEST(test_roundtrip_memory) { check_roundtrip(0); }
END_TEST

START_TEST(test_roundtrip_file) { check_roundtrip(1); }
END_TEST

/* Fields of every record type as written. */
START_TEST(test_record_fields)
{
    sample_t s;
    tl_mcap_reader_t *r = NULL;
    tl_mcap_record_t rec;
    char err[256];
    int rc, n_schema = 0, n_channel = 0, seen_header = 0, seen_meta = 0, seen_att = 0;
    int n_ci = 0, n_stat = 0, n_mdi = 0, n_ai = 0, n_so = 0, seen_de = 0, seen_footer = 0;
    size_t msg_i = 0;
    make_sample(&s, 1, "fields.mcap");
    ck_assert_int_eq(tl_mcap_reader_open_mem(&r, s.buf, s.size, NULL, err, sizeof err),
                     TL_MCAP_OK);
    while ((rc = tl_mcap_reader_next(r, &rec)) == TL_MCAP_OK) {
        ck_assert_uint_lt(rec.offset, s.size);
        ck_assert_uint_eq(s.buf[rec.offset], rec.opcode);
        switch (rec.opcode) {
        case TL_MCAP_OP_HEADER:
            seen_header = 1;
            ck_assert(tl_mcap_str_eq(rec.u.header.profile, "ros2"));
            ck_assert(tl_mcap_str_eq(rec.u.header.library, "travlearn-test"));
            ck_assert_uint_eq(rec.offset, 8);
            break;
        case TL_MCAP_OP_SCHEMA: {
            static const char *const names[3] = {"test_msgs/msg/A", "test_msgs/msg/B",
                                                 "test_msgs/msg/C"};
            static const char *const texts[3] = {SCHEMA_A, SCHEMA_B, SCHEMA_C};
            int i = n_schema++ % 3;
            ck_assert_uint_eq(rec.u.schema.id, (unsigned)i + 1);
            ck_assert(tl_mcap_str_eq(rec.u.schema.name, names[i]));
            ck_assert(tl_mcap_str_eq(rec.u.schema.encoding, "ros2msg"));
            ck_assert_uint_eq(rec.u.schema.data.len, strlen(texts[i]));
            ck_assert(memcmp(rec.u.schema.data.data, texts[i], strlen(texts[i])) == 0);
            ck_assert(!rec.in_chunk);
            break;
        }
        case TL_MCAP_OP_CHANNEL: {
            static const char *const topics[3] = {"/a", "/b", "/c"};
            int i = n_channel++ % 3;
            tl_mcap_str_t v;
            uint32_t cursor = 0;
            tl_mcap_str_t k;
            ck_assert_uint_eq(rec.u.channel.id, (unsigned)i + 1);
            ck_assert_uint_eq(rec.u.channel.schema_id, (unsigned)i + 1);
            ck_assert(tl_mcap_str_eq(rec.u.channel.topic, topics[i]));
            ck_assert(tl_mcap_str_eq(rec.u.channel.message_encoding, "cdr"));
            if (i == 1) {
                ck_assert_uint_eq(rec.u.channel.metadata.count, 0);
                ck_assert(!tl_mcap_strmap_next(&rec.u.channel.metadata, &cursor, &k, &v));
            } else {
                ck_assert_uint_eq(rec.u.channel.metadata.count, 1);
                ck_assert(tl_mcap_strmap_find(&rec.u.channel.metadata,
                                              "offered_qos_profiles", &v));
                ck_assert(tl_mcap_str_eq(v, "- history: keep_last\n  depth: 1\n"));
                ck_assert(!tl_mcap_strmap_find(&rec.u.channel.metadata, "nope", &v));
            }
            break;
        }
        case TL_MCAP_OP_METADATA: {
            tl_mcap_str_t k, v;
            uint32_t cursor = 0;
            seen_meta = 1;
            ck_assert(tl_mcap_str_eq(rec.u.metadata.name, "travlearn"));
            ck_assert_uint_eq(rec.u.metadata.metadata.count, 2);
            ck_assert(tl_mcap_strmap_next(&rec.u.metadata.metadata, &cursor, &k, &v));
            ck_assert(tl_mcap_str_eq(k, "version") && tl_mcap_str_eq(v, "1"));
            ck_assert(tl_mcap_strmap_next(&rec.u.metadata.metadata, &cursor, &k, &v));
            ck_assert(tl_mcap_str_eq(k, "capacity_map_size") && tl_mcap_str_eq(v, "200"));
            ck_assert(!tl_mcap_strmap_next(&rec.u.metadata.metadata, &cursor, &k, &v));
            break;
        }
        case TL_MCAP_OP_ATTACHMENT:
            seen_att = 1;
            ck_assert(tl_mcap_str_eq(rec.u.attachment.name, "calib.bin"));
            ck_assert(tl_mcap_str_eq(rec.u.attachment.media_type, "application/octet-stream"));
            ck_assert_uint_eq(rec.u.attachment.log_time, 7);
            ck_assert_uint_eq(rec.u.attachment.create_time, 3);
            ck_assert_uint_eq(rec.u.attachment.data.len, sizeof ATTACHMENT);
            ck_assert(memcmp(rec.u.attachment.data.data, ATTACHMENT, sizeof ATTACHMENT) == 0);
            ck_assert_uint_ne(rec.u.attachment.crc, 0);
            break;
        case TL_MCAP_OP_CHUNK:
            ck_assert(tl_mcap_str_eq(rec.u.chunk.compression, ""));
            ck_assert_uint_ne(rec.u.chunk.uncompressed_crc, 0);
            ck_assert_uint_eq(rec.u.chunk.uncompressed_size, rec.u.chunk.records.len);
            break;
        case TL_MCAP_OP_MESSAGE:
            ck_assert(rec.in_chunk);
            ck_assert(msg_i < s.n_msgs);
            ck_assert_uint_eq(rec.u.message.sequence, s.msgs[msg_i].seq);
            /* offset is a real file offset; chunk_data_offset within the chunk */
            ck_assert_uint_eq(rec.offset, rec.chunk_offset + 9 + 40 + rec.chunk_data_offset);
            msg_i++;
            break;
        case TL_MCAP_OP_MESSAGE_INDEX: {
            uint32_t i;
            ck_assert_uint_gt(rec.u.message_index.records.count, 0);
            for (i = 0; i < rec.u.message_index.records.count; i++) {
                uint64_t t, off;
                tl_mcap_msgidx_get(&rec.u.message_index.records, i, &t, &off);
                ck_assert_uint_ge(t, s.t_first);
                ck_assert_uint_le(t, s.t_last);
            }
            break;
        }
        case TL_MCAP_OP_DATA_END:
            seen_de = 1;
            ck_assert_uint_ne(rec.u.data_end.data_section_crc, 0);
            break;
        case TL_MCAP_OP_CHUNK_INDEX:
            ck_assert_uint_eq(rec.u.chunk_index.chunk_start_offset, s.chunk_off[n_ci]);
            ck_assert_uint_eq(rec.u.chunk_index.chunk_length,
                              s.chunk_end[n_ci] - s.chunk_off[n_ci]);
            ck_assert_uint_gt(rec.u.chunk_index.message_index_offsets.count, 0);
            n_ci++;
            break;
        case TL_MCAP_OP_STATISTICS: {
            const tl_mcap_statistics_t *st = &rec.u.statistics;
            uint32_t i;
            n_stat++;
            ck_assert_uint_eq(st->message_count, s.n_msgs);
            ck_assert_uint_eq(st->chunk_count, 6);
            ck_assert_uint_eq(st->schema_count, 3);
            ck_assert_uint_eq(st->channel_count, 3);
            ck_assert_uint_eq(st->metadata_count, 1);
            ck_assert_uint_eq(st->attachment_count, 1);
            ck_assert_uint_eq(st->message_start_time, s.t_first);
            ck_assert_uint_eq(st->message_end_time, s.t_last);
            ck_assert_uint_eq(st->channel_message_counts.count, 3);
            for (i = 0; i < 3; i++) {
                uint16_t ch;
                uint64_t cnt;
                tl_mcap_idmap_get(&st->channel_message_counts, i, &ch, &cnt);
                ck_assert_uint_eq(ch, i + 1);
                ck_assert_uint_eq(cnt, s.ch_count[i + 1]);
            }
            break;
        }
        case TL_MCAP_OP_METADATA_INDEX:
            n_mdi++;
            ck_assert(tl_mcap_str_eq(rec.u.metadata_index.name, "travlearn"));
            ck_assert_uint_eq(s.buf[rec.u.metadata_index.offset], TL_MCAP_OP_METADATA);
            break;
        case TL_MCAP_OP_ATTACHMENT_INDEX:
            n_ai++;
            ck_assert_uint_eq(s.buf[rec.u.attachment_index.offset], TL_MCAP_OP_ATTACHMENT);
            ck_assert_uint_eq(rec.u.attachment_index.data_size, sizeof ATTACHMENT);
            break;
        case TL_MCAP_OP_SUMMARY_OFFSET:
            n_so++;
            ck_assert_uint_eq(s.buf[rec.u.summary_offset.group_start],
                              rec.u.summary_offset.group_opcode);
            break;
        case TL_MCAP_OP_FOOTER:
            seen_footer = 1;
            ck_assert_uint_ne(rec.u.footer.summary_start, 0);
            ck_assert_uint_ne(rec.u.footer.summary_offset_start, 0);
            ck_assert_uint_ne(rec.u.footer.summary_crc, 0);
            break;
        default:
            ck_abort_msg("unexpected opcode %u", (unsigned)rec.opcode);
        }
    }
    ck_assert_int_eq(rc, TL_MCAP_END);
    ck_assert(seen_header && seen_meta && seen_att && seen_de && seen_footer);
    ck_assert_uint_eq(msg_i, s.n_msgs);
    ck_assert_int_eq(n_ci, 6);
    ck_assert_int_eq(n_stat, 1);
    ck_assert_int_eq(n_mdi, 1);
    ck_assert_int_eq(n_ai, 1);
    ck_assert_int_eq(n_so, 6);
    tl_mcap_reader_close(r);
    sample_free(&s);
}
END_TEST

START_TEST(test_summary)
{
    sample_t s;
    tl_mcap_reader_t *r = NULL;
    tl_mcap_summary_t sum;
    tl_mcap_record_t rec;
    uint64_t cursor = 0;
    char err[256];
    int rc, n_schema = 0, n_channel = 0, n_ci = 0;

    make_sample(&s, 1, "summary.mcap");
    ck_assert_int_eq(tl_mcap_reader_open_mem(&r, s.buf, s.size, NULL, err, sizeof err),
                     TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_reader_summary(r, &sum), TL_MCAP_OK);
    ck_assert(sum.has_footer && sum.summary_ok);
    ck_assert_str_eq(sum.problem, "");
    ck_assert(sum.has_statistics);
    ck_assert_uint_eq(sum.statistics.message_count, s.n_msgs);
    ck_assert_uint_eq(sum.statistics.chunk_count, 6);
    ck_assert_uint_eq(sum.statistics.message_start_time, s.t_first);
    ck_assert_uint_eq(sum.statistics.message_end_time, s.t_last);
    ck_assert_uint_eq(sum.n_schemas, 3);
    ck_assert_uint_eq(sum.n_channels, 3);
    ck_assert_uint_eq(sum.n_chunk_indexes, 6);
    ck_assert_uint_eq(sum.n_attachment_indexes, 1);
    ck_assert_uint_eq(sum.n_metadata_indexes, 1);
    ck_assert_uint_eq(sum.chunks_start_time, s.t_first);
    ck_assert_uint_eq(sum.chunks_end_time, s.t_last);
    while ((rc = tl_mcap_reader_summary_next(r, &cursor, &rec)) == TL_MCAP_OK) {
        if (rec.opcode == TL_MCAP_OP_SCHEMA)
            n_schema++;
        if (rec.opcode == TL_MCAP_OP_CHANNEL) {
            n_channel++;
            ck_assert_uint_eq(rec.u.channel.id, (unsigned)n_channel);
        }
        if (rec.opcode == TL_MCAP_OP_CHUNK_INDEX) {
            ck_assert_uint_eq(rec.u.chunk_index.chunk_start_offset, s.chunk_off[n_ci]);
            n_ci++;
        }
    }
    ck_assert_int_eq(rc, TL_MCAP_END);
    ck_assert_int_eq(n_schema, 3);
    ck_assert_int_eq(n_channel, 3);
    ck_assert_int_eq(n_ci, 6);
    tl_mcap_reader_close(r);
    sample_free(&s);

    /* without finish: no footer, and it says so */
    make_sample(&s, 0, "nosummary.mcap");
    ck_assert_int_eq(tl_mcap_reader_open_mem(&r, s.buf, s.size, NULL, err, sizeof err),
                     TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_reader_summary(r, &sum), TL_MCAP_ERR_TRUNCATED);
    ck_assert(!sum.has_footer && !sum.summary_ok);
    ck_assert(strstr(sum.problem, "truncated") != NULL);
    cursor = 0;
    ck_assert_int_eq(tl_mcap_reader_summary_next(r, &cursor, &rec), TL_MCAP_ERR_TRUNCATED);
    tl_mcap_reader_close(r);

    /* a damaged summary is not trusted, and says why */
    {
        sample_t c;
        make_sample(&c, 1, "badsummary.mcap");
        c.buf[c.size - 8 - 29 - 20] ^= 0x40;   /* inside the summary offsets */
        ck_assert_int_eq(tl_mcap_reader_open_mem(&r, c.buf, c.size, NULL, err, sizeof err),
                         TL_MCAP_OK);
        ck_assert_int_eq(tl_mcap_reader_summary(r, &sum), TL_MCAP_ERR_CORRUPT);
        ck_assert(sum.has_footer && !sum.summary_ok);
        ck_assert_msg(strstr(sum.problem, "summary CRC mismatch") != NULL, "%s", sum.problem);
        tl_mcap_reader_close(r);
        sample_free(&c);
    }
    sample_free(&s);
}
END_TEST

/* Cut the file at every byte: every chunk complete before the cut is read
 * with all its messages, nothing else, and the stop offset is the end of
 * the last complete record. */
static void check_truncations(const sample_t *s, int file_mode_every)
{
    size_t t, f;
    for (t = 0; t <= s->size; t++) {
        readout_t o;
        int keep[MAX_CHUNKS];
        uint64_t stop = 0;
        size_t b;
        int mode;
        char what[64];
        for (f = 0; f < s->n_chunks; f++)
            keep[f] = s->chunk_end[f] <= t;
        if (t >= 8)
            stop = 8;
        for (b = 0; b < s->n_bounds; b++)
            if (s->bounds[b] <= t)
                stop = s->bounds[b];
        for (mode = 0; mode < 2; mode++) {
            tl_mcap_on_damage_t dm = mode ? TL_MCAP_ON_DAMAGE_SKIP : TL_MCAP_ON_DAMAGE_STOP;
            snprintf(what, sizeof what, "cut at %lu (%s)", (unsigned long)t,
                     mode ? "skip" : "stop");
            if (file_mode_every > 0 && t % (size_t)file_mode_every == 0)
                read_all_file(s->buf, t, dm, &o);
            else
                read_all_mem(s->buf, t, dm, &o);
            REQUIRE(o.n_events == 0, "%s: damage reported: %s", what, o.ev_msg[0]);
            if (t == s->size && s->finished) {
                REQUIRE(o.final_rc == TL_MCAP_END, "%s: %d %s", what, o.final_rc,
                              o.final_msg);
            } else {
                REQUIRE(o.final_rc == TL_MCAP_TRUNCATED, "%s: final %d: %s", what,
                              o.final_rc, o.final_msg);
                REQUIRE(o.final_off == stop, "%s: stopped at %llu, expected %llu (%s)",
                              what, (unsigned long long)o.final_off, (unsigned long long)stop,
                              o.final_msg);
            }
            expect_chunks(s, &o, keep, what);
        }
    }
}

START_TEST(test_truncate_every_offset)
{
    sample_t s;
    make_sample(&s, 1, "cut.mcap");
    check_truncations(&s, 17);
    sample_free(&s);
}
END_TEST

START_TEST(test_truncate_unfinished_every_offset)
{
    sample_t s;
    make_sample(&s, 0, "cut0.mcap");
    check_truncations(&s, 0);
    sample_free(&s);
}
END_TEST

/* Which chunk holds byte p (-1: none). */
static int chunk_at(const sample_t *s, uint64_t p)
{
    size_t f;
    for (f = 0; f < s->n_chunks; f++)
        if (p >= s->chunk_off[f] && p < s->chunk_end[f])
            return (int)f;
    return -1;
}

/* Damage bytes [p, p + n) at random; check what the reader reports. */
static void check_damage(const sample_t *s, uint64_t seed, int trials, int max_burst)
{
    uint8_t *buf = malloc(s->size);
    int trial;
    ck_assert_ptr_nonnull(buf);
    for (trial = 0; trial < trials; trial++) {
        readout_t o;
        int keep[MAX_CHUNKS], damaged[MAX_CHUNKS];
        uint64_t p = rng_next(&seed) % s->size;
        uint64_t n = 1 + (max_burst > 1 ? rng_next(&seed) % (uint64_t)max_burst : 0);
        uint64_t i;
        size_t f;
        char what[128];
        unsigned x0;
        int from_file = trial % 16 == 0;
        if (n > s->size - p)
            n = s->size - p;
        memcpy(buf, s->buf, s->size);
        for (i = 0; i < n; i++)
            buf[p + i] ^= (uint8_t)(1 + rng_next(&seed) % 255u);
        x0 = buf[p] ^ s->buf[p];
        for (f = 0; f < s->n_chunks; f++) {
            damaged[f] = memcmp(buf + s->chunk_off[f], s->buf + s->chunk_off[f],
                                (size_t)(s->chunk_end[f] - s->chunk_off[f])) != 0;
        }
        snprintf(what, sizeof what, "trial %d: %llu byte(s) at %llu (xor 0x%02x, chunk %d)%s",
                 trial, (unsigned long long)n, (unsigned long long)p, (unsigned)x0,
                 chunk_at(s, p), s->finished ? "" : " unfinished");
        if (getenv("TL_MCAP_DUMP_TRIAL") != NULL && atoi(getenv("TL_MCAP_DUMP_TRIAL")) == trial) {
            char dump[1024];
            tmp_path(dump, sizeof dump, "trial.mcap");
            write_whole(dump, buf, s->size);   /* to look at with a debugger */
        }
        if (from_file)
            read_all_file(buf, s->size, TL_MCAP_ON_DAMAGE_SKIP, &o);
        else
            read_all_mem(buf, s->size, TL_MCAP_ON_DAMAGE_SKIP, &o);

        if (p < 8) {
            REQUIRE(o.final_rc == TL_MCAP_ERR_FORMAT, "%s: final %d", what, o.final_rc);
            REQUIRE(o.n_records == 0, "%s: records read from a file with a bad magic", what);
            continue;
        }
        REQUIRE(o.final_rc == TL_MCAP_END || o.final_rc == TL_MCAP_TRUNCATED,
                      "%s: final %d: %s", what, o.final_rc, o.final_msg);

        if (s->finished) {
            /* Complete file: every damaged byte is noticed; a damaged
             * chunk is reported at its offset and none of it is read;
             * every other chunk is read entirely. */
            REQUIRE(o.n_events > 0 || o.final_rc == TL_MCAP_TRUNCATED,
                          "%s: damage not reported", what);
            for (f = 0; f < s->n_chunks; f++) {
                keep[f] = !damaged[f];
                if (damaged[f])
                    REQUIRE(has_event_at(&o, s->chunk_off[f]),
                                  "%s: damaged chunk %lu at %llu not reported (first: %s)",
                                  what, (unsigned long)f, (unsigned long long)s->chunk_off[f],
                                  o.ev_msg[0]);
            }
            expect_chunks(s, &o, keep, what);
        } else {
            /* No summary to tell what should be where: every undamaged
             * chunk is still read entirely; a damaged one is either read
             * entirely (only its length grew: its records are intact) or
             * not at all and reported: at its offset, or inside a skipped
             * range (its opcode was destroyed), or as the truncation point
             * (the last one). */
            for (f = 0; f < s->n_chunks; f++)
                keep[f] = 1;
            for (f = 0; f < s->n_chunks; f++) {
                size_t k, found = 0;
                if (!damaged[f])
                    continue;
                for (k = 0; k < o.n_got && k < MAX_MSGS * 2; k++)
                    found += o.got_in_chunk[k] && o.got_chunk[k] == s->chunk_off[f];
                if (found == 0) {
                    keep[f] = 0;
                    REQUIRE(has_event_at(&o, s->chunk_off[f]) ||
                                      (max_burst > 1 && in_skipped_range(&o, s->chunk_off[f])) ||
                                      (o.final_rc == TL_MCAP_TRUNCATED &&
                                       o.final_off <= s->chunk_off[f]),
                                  "%s: lost chunk %lu at %llu not reported (%s / %s)", what,
                                  (unsigned long)f, (unsigned long long)s->chunk_off[f],
                                  o.ev_msg[0], o.final_msg);
                }
            }
            expect_chunks(s, &o, keep, what);
        }
    }
    free(buf);
}

START_TEST(test_flip_bytes_complete)
{
    sample_t s;
    make_sample(&s, 1, "flip.mcap");
    check_damage(&s, 0x9E3779B97F4A7C15ull, 3000, 1);
    sample_free(&s);
}
END_TEST

START_TEST(test_flip_bytes_unfinished)
{
    sample_t s;
    make_sample(&s, 0, "flip0.mcap");
    check_damage(&s, 0xD1B54A32D192ED03ull, 3000, 1);
    sample_free(&s);
}
END_TEST

START_TEST(test_damage_bursts)
{
    sample_t s;
    make_sample(&s, 1, "burst.mcap");
    check_damage(&s, 0x243F6A8885A308D3ull, 1000, 64);
    sample_free(&s);
    make_sample(&s, 0, "burst0.mcap");
    check_damage(&s, 0x13198A2E03707344ull, 1000, 64);
    sample_free(&s);
}
END_TEST

/* STOP: the first damaged chunk is a fatal error naming it. */
START_TEST(test_stop_on_damage)
{
    sample_t s;
    readout_t o;
    int keep[MAX_CHUNKS] = {1, 1, 0, 0, 0, 0};
    char expect[64];
    make_sample(&s, 1, "stop.mcap");
    s.buf[s.chunk_end[2] - 3] ^= 0x01;    /* a payload byte of chunk 2 */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.final_off, s.chunk_off[2]);
    snprintf(expect, sizeof expect, "chunk at byte %llu: CRC mismatch",
             (unsigned long long)s.chunk_off[2]);
    ck_assert_msg(strstr(o.final_msg, expect) != NULL, "%s", o.final_msg);
    expect_chunks(&s, &o, keep, "stop");
    ck_assert_uint_eq(o.stats.damaged_chunks, 1);

    /* SKIP: reported, then the rest */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_ge(o.n_events, 1);
    ck_assert_int_eq(o.ev_code[0], TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.ev_off[0], s.chunk_off[2]);
    ck_assert(strstr(o.ev_msg[0], expect) != NULL);
    keep[3] = keep[4] = keep[5] = 1;
    expect_chunks(&s, &o, keep, "skip");
    sample_free(&s);
}
END_TEST

START_TEST(test_dev_full)
{
    tl_mcap_writer_t *w = NULL;
    char err[256] = "";
    int rc;
    if (access("/dev/full", W_OK) != 0) {
        printf("TL_SKIP: no /dev/full\n");
        return;
    }
    rc = tl_mcap_writer_open(&w, "/dev/full", NULL, err, sizeof err);
    ck_assert_int_eq(rc, TL_MCAP_ERR_IO);
    ck_assert_ptr_null(w);
    ck_assert_msg(strstr(err, "/dev/full") != NULL && strstr(err, strerror(ENOSPC)) != NULL,
                  "%s", err);
}
END_TEST

/* A disk that fills up mid-log (file size limit): the write fails with an
 * error, the error is sticky, and every chunk flushed before is read back. */
START_TEST(test_disk_full_midway)
{
    tl_mcap_writer_t *w = NULL;
    char path[1024], err[256];
    struct rlimit old, lim;
    void (*old_handler)(int);
    uint16_t sc, ch;
    uint8_t payload[100];
    int f, rc = TL_MCAP_OK, ok_chunks = 0, k;
    size_t size;
    uint8_t *buf;
    readout_t o;

    memset(payload, 0xAB, sizeof payload);
    tmp_path(path, sizeof path, "full.mcap");
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, NULL, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_schema(w, "s", "ros2msg", "x", 1, &sc), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, sc, "/t", "cdr", NULL, 0, &ch), TL_MCAP_OK);

    ck_assert_int_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 2000;
    old_handler = signal(SIGXFSZ, SIG_IGN);
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    for (f = 0; f < 100 && rc == TL_MCAP_OK; f++) {
        for (k = 0; k < 2 && rc == TL_MCAP_OK; k++)
            rc = tl_mcap_writer_write_message(w, ch, (uint32_t)f, (uint64_t)f * 10u + (uint64_t)k,
                                              (uint64_t)f * 10u, payload, sizeof payload);
        if (rc == TL_MCAP_OK)
            rc = tl_mcap_writer_flush_chunk(w);
        if (rc == TL_MCAP_OK)
            ok_chunks++;
    }
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, old_handler);

    ck_assert_int_eq(rc, TL_MCAP_ERR_IO);
    ck_assert_msg(strstr(tl_mcap_writer_errmsg(w), "write at byte") != NULL, "%s",
                  tl_mcap_writer_errmsg(w));
    ck_assert_int_gt(ok_chunks, 2);
    /* sticky: nothing more is written, the same error comes back */
    ck_assert_int_eq(tl_mcap_writer_write_message(w, ch, 0, 0, 0, payload, 1), TL_MCAP_ERR_IO);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_ERR_IO);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_ERR_IO);

    buf = read_whole(path, &size);
    ck_assert_uint_le(size, 2000);
    read_all_mem(buf, size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_TRUNCATED);
    ck_assert_uint_eq(o.stats.chunks, (unsigned)ok_chunks);
    ck_assert_uint_eq(o.n_got, (size_t)ok_chunks * 2u);
    free(buf);
}
END_TEST

START_TEST(test_writer_errors)
{
    tl_mcap_writer_t *w = NULL;
    char path[1024], err[256];
    uint16_t id;
    tl_mcap_kv_t bad[1] = {{"k", NULL}};
    tmp_path(path, sizeof path, "errors.mcap");
    ck_assert_int_eq(tl_mcap_writer_open(NULL, path, NULL, err, sizeof err), TL_MCAP_ERR_NULL);
    ck_assert_int_eq(tl_mcap_writer_open(&w, "/nonexistent-dir/x.mcap", NULL, err, sizeof err),
                     TL_MCAP_ERR_IO);
    ck_assert(strstr(err, "/nonexistent-dir/x.mcap") != NULL);
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, NULL, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 1, "/t", "cdr", NULL, 0, &id),
                     TL_MCAP_ERR_ARG);                 /* no schema 1 yet */
    ck_assert(strstr(tl_mcap_writer_errmsg(w), "unknown schema") != NULL);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", bad, 1, &id),
                     TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", NULL, 0, &id), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, 2, 0, 0, 0, "x", 1), TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, 0, 0, 0, 0, "x", 1), TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 0, 0, NULL, 1), TL_MCAP_ERR_ARG);
    /* argument errors are not sticky */
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 5, 5, "{}", 2), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_finish(w), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 0, 0, "x", 1), TL_MCAP_ERR_STATE);
    ck_assert_int_eq(tl_mcap_writer_finish(w), TL_MCAP_ERR_STATE);
    tl_mcap_writer_free(w);
    tl_mcap_writer_free(NULL);
    ck_assert_int_eq(tl_mcap_writer_close(NULL), TL_MCAP_ERR_NULL);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(NULL), TL_MCAP_ERR_NULL);
}
END_TEST

START_TEST(test_fsync_option)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    char path[1024], err[256];
    uint16_t id;
    uint8_t *buf;
    size_t size;
    readout_t o;
    tmp_path(path, sizeof path, "fsync.mcap");
    tl_mcap_writer_options_default(&opt);
    opt.fsync_each_chunk = 1;
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, &opt, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", NULL, 0, &id), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 1, 5, 5, "{}", 2), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_OK);
    buf = read_whole(path, &size);
    read_all_mem(buf, size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_eq(o.n_got, 1);
    free(buf);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Hand-made files                                                          */
/* ------------------------------------------------------------------------ */
typedef struct {
    uint8_t b[4096];
    size_t n;
} hb_t;

static void hb_bytes(hb_t *h, const void *p, size_t n)
{
    ck_assert_uint_le(h->n + n, sizeof h->b);
    memcpy(h->b + h->n, p, n);
    h->n += n;
}

static void hb_le(hb_t *h, uint64_t v, int bytes)
{
    int i;
    for (i = 0; i < bytes; i++) {
        uint8_t c = (uint8_t)(v >> (8 * i));
        hb_bytes(h, &c, 1);
    }
}

static void hb_str(hb_t *h, const char *s)
{
    hb_le(h, strlen(s), 4);
    hb_bytes(h, s, strlen(s));
}

static size_t hb_begin(hb_t *h, uint8_t op)
{
    size_t at;
    hb_bytes(h, &op, 1);
    at = h->n;
    hb_le(h, 0, 8);
    return at;
}

static void hb_end(hb_t *h, size_t at)
{
    uint64_t len = h->n - at - 8;
    int i;
    for (i = 0; i < 8; i++)
        h->b[at + (size_t)i] = (uint8_t)(len >> (8 * i));
}

/* magic, Header (padded), a private record, Channel (padded), a chunk
 * with the given compression holding one message, DataEnd, Footer, magic.
 * zstd_raw: the records are wrapped in a zstd frame made by hand (one raw
 * block, no content size in the frame header, as streaming writers do). */
static void hand_file_z(hb_t *h, const char *compression, int zstd_raw, uint64_t *chunk_at)
{
    size_t at, rec_at, c_at;
    hb_t in;
    memset(h, 0, sizeof *h);
    memset(&in, 0, sizeof in);
    hb_bytes(h, TL_MCAP_MAGIC, 8);
    at = hb_begin(h, TL_MCAP_OP_HEADER);
    hb_str(h, "");
    hb_str(h, "hand");
    hb_le(h, 0xFFFF, 2);                     /* padding: a future field */
    hb_end(h, at);
    at = hb_begin(h, 0x80);                  /* private record: skipped */
    hb_le(h, 42, 4);
    hb_end(h, at);
    at = hb_begin(h, TL_MCAP_OP_CHANNEL);
    hb_le(h, 1, 2);
    hb_le(h, 0, 2);
    hb_str(h, "/t");
    hb_str(h, "json");
    hb_le(h, 0, 4);
    hb_le(h, 7, 1);                          /* padding */
    hb_end(h, at);
    /* the chunk's records: one message */
    rec_at = hb_begin(&in, TL_MCAP_OP_MESSAGE);
    hb_le(&in, 1, 2);
    hb_le(&in, 9, 4);
    hb_le(&in, 100, 8);
    hb_le(&in, 100, 8);
    hb_bytes(&in, "{}", 2);
    hb_end(&in, rec_at);
    *chunk_at = h->n;
    c_at = hb_begin(h, TL_MCAP_OP_CHUNK);
    hb_le(h, 100, 8);
    hb_le(h, 100, 8);
    hb_le(h, in.n, 8);
    hb_le(h, tl_crc32(0, in.b, in.n), 4);
    hb_str(h, compression);
    if (zstd_raw) {
        hb_le(h, 4u + 1u + 1u + 3u + in.n, 8);
        hb_le(h, 0xFD2FB528u, 4);            /* zstd frame magic */
        hb_le(h, 0x00, 1);                   /* no content size, no checksum */
        hb_le(h, 0x00, 1);                   /* window 1 KiB */
        hb_le(h, 1u | (uint64_t)in.n << 3, 3); /* last block, raw, in.n bytes */
    } else {
        hb_le(h, in.n, 8);
    }
    hb_bytes(h, in.b, in.n);
    hb_end(h, c_at);
    at = hb_begin(h, TL_MCAP_OP_DATA_END);
    hb_le(h, 0, 4);                          /* no CRC */
    hb_end(h, at);
    at = hb_begin(h, TL_MCAP_OP_FOOTER);
    hb_le(h, 0, 8);
    hb_le(h, 0, 8);
    hb_le(h, 0, 4);
    hb_end(h, at);
    hb_bytes(h, TL_MCAP_MAGIC, 8);
}

static void hand_file(hb_t *h, const char *compression, uint64_t *chunk_at)
{
    hand_file_z(h, compression, 0, chunk_at);
}

START_TEST(test_hand_made)
{
    hb_t h;
    readout_t o;
    uint64_t chunk_at;

    hand_file(&h, "", &chunk_at);
    read_all_mem(h.b, h.n, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_msg(o.final_rc == TL_MCAP_END, "%d %s", o.final_rc, o.final_msg);
    ck_assert_uint_eq(o.n_got, 1);
    ck_assert_uint_eq(o.got[0].seq, 9);
    ck_assert_uint_eq(o.n_channels, 1);

    /* An unknown compression is UNSUPPORTED damage naming it; so is zstd
     * in a build without libzstd. With libzstd, records that are not a
     * zstd frame are a corrupt chunk. */
    {
        static const char *const names[2] = {"bz2", "zstd"};
        int i;
        for (i = 0; i < 2; i++) {
            int code = i == 1 && tl_mcap_compression_supported("zstd") ? TL_MCAP_ERR_CORRUPT
                                                                        : TL_MCAP_ERR_UNSUPPORTED;
            char expect[96];
            hand_file(&h, names[i], &chunk_at);
            snprintf(expect, sizeof expect, "chunk at byte %llu: %s", (unsigned long long)chunk_at,
                     code == TL_MCAP_ERR_CORRUPT ? "zstd data is corrupt" : "compression \"");
            read_all_mem(h.b, h.n, TL_MCAP_ON_DAMAGE_STOP, &o);
            ck_assert_int_eq(o.final_rc, code);
            ck_assert_uint_eq(o.final_off, chunk_at);
            ck_assert_msg(strstr(o.final_msg, names[i]) != NULL, "%s", o.final_msg);
            ck_assert_msg(strstr(o.final_msg, expect) != NULL, "%s", o.final_msg);
            if (code == TL_MCAP_ERR_UNSUPPORTED)
                ck_assert_msg(strstr(o.final_msg, "is not supported") != NULL, "%s",
                              o.final_msg);
            read_all_mem(h.b, h.n, TL_MCAP_ON_DAMAGE_SKIP, &o);
            ck_assert_int_eq(o.final_rc, TL_MCAP_END);
            ck_assert_uint_eq(o.n_events, 1);
            ck_assert_int_eq(o.ev_code[0], code);
            ck_assert_uint_eq(o.ev_off[0], chunk_at);
            ck_assert_uint_eq(o.n_got, 0);
        }
    }

    /* A zstd frame from another writer (raw block, no content size). */
    hand_file_z(&h, "zstd", 1, &chunk_at);
    read_all_mem(h.b, h.n, TL_MCAP_ON_DAMAGE_STOP, &o);
    if (tl_mcap_compression_supported("zstd")) {
        ck_assert_msg(o.final_rc == TL_MCAP_END, "%d %s", o.final_rc, o.final_msg);
        ck_assert_uint_eq(o.n_got, 1);
        ck_assert_uint_eq(o.got[0].seq, 9);
        ck_assert_uint_eq(o.got[0].len, 2);
        ck_assert(memcmp(o.got[0].data, "{}", 2) == 0);
    } else {
        ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_UNSUPPORTED);
    }
}
END_TEST

/* magic, Header, a chunk with the given records and times (CRC valid,
 * or 0 = not available), a sound chunk after it, DataEnd, Footer, magic.
 * *bad_at is the first chunk's offset, *good_at the second's. */
static void hand_chunks(hb_t *h, const hb_t *in, uint64_t t0, uint64_t t1, int zero_crc,
                        uint64_t *bad_at, uint64_t *good_at)
{
    size_t at, c_at, m_at;
    hb_t good;
    memset(h, 0, sizeof *h);
    memset(&good, 0, sizeof good);
    hb_bytes(h, TL_MCAP_MAGIC, 8);
    at = hb_begin(h, TL_MCAP_OP_HEADER);
    hb_str(h, "");
    hb_str(h, "");
    hb_end(h, at);
    at = hb_begin(h, TL_MCAP_OP_CHANNEL);
    hb_le(h, 1, 2);
    hb_le(h, 0, 2);
    hb_str(h, "/t");
    hb_str(h, "json");
    hb_le(h, 0, 4);
    hb_end(h, at);
    *bad_at = h->n;
    c_at = hb_begin(h, TL_MCAP_OP_CHUNK);
    hb_le(h, t0, 8);
    hb_le(h, t1, 8);
    hb_le(h, in->n, 8);
    hb_le(h, zero_crc ? 0 : tl_crc32(0, in->b, in->n), 4);
    hb_str(h, "");
    hb_le(h, in->n, 8);
    hb_bytes(h, in->b, in->n);
    hb_end(h, c_at);
    m_at = hb_begin(&good, TL_MCAP_OP_MESSAGE);
    hb_le(&good, 1, 2);
    hb_le(&good, 77, 4);
    hb_le(&good, 500, 8);
    hb_le(&good, 500, 8);
    hb_bytes(&good, "[]", 2);
    hb_end(&good, m_at);
    *good_at = h->n;
    c_at = hb_begin(h, TL_MCAP_OP_CHUNK);
    hb_le(h, 500, 8);
    hb_le(h, 500, 8);
    hb_le(h, good.n, 8);
    hb_le(h, tl_crc32(0, good.b, good.n), 4);
    hb_str(h, "");
    hb_le(h, good.n, 8);
    hb_bytes(h, good.b, good.n);
    hb_end(h, c_at);
    at = hb_begin(h, TL_MCAP_OP_DATA_END);
    hb_le(h, 0, 4);
    hb_end(h, at);
    at = hb_begin(h, TL_MCAP_OP_FOOTER);
    hb_le(h, 0, 8);
    hb_le(h, 0, 8);
    hb_le(h, 0, 4);
    hb_end(h, at);
    hb_bytes(h, TL_MCAP_MAGIC, 8);
}

static void hb_message(hb_t *in, uint64_t t, size_t data_len)
{
    size_t at = hb_begin(in, TL_MCAP_OP_MESSAGE);
    hb_le(in, 1, 2);
    hb_le(in, 1, 4);
    hb_le(in, t, 8);
    hb_le(in, t, 8);
    while (data_len-- > 0)
        hb_bytes(in, "x", 1);
    hb_end(in, at);
}

/* A chunk whose CRC is fine (or absent) but whose inside is not: the
 * whole chunk is damage, none of it is yielded, the next one is read. */
START_TEST(test_bad_chunk_inside)
{
    int kase, zero;
    for (kase = 0; kase < 6; kase++) {
        for (zero = 0; zero < 2; zero++) {
            hb_t h, in;
            readout_t o;
            uint64_t bad_at, good_at, t0 = 100, t1 = 200;
            const char *expect = NULL;
            memset(&in, 0, sizeof in);
            hb_message(&in, 100, 3);   /* a sound first message: must not be yielded */
            switch (kase) {
            case 0:                    /* an inner record runs past the chunk */
                hb_message(&in, 200, 3);
                in.b[in.n - 3 - 22 - 8] = 0x40;   /* length of the 2nd message */
                expect = "runs past the chunk";
                break;
            case 1: {                  /* a Footer inside a chunk */
                size_t at = hb_begin(&in, TL_MCAP_OP_FOOTER);
                hb_le(&in, 0, 8);
                hb_le(&in, 0, 8);
                hb_le(&in, 0, 4);
                hb_end(&in, at);
                t1 = 100;
                expect = "not allowed in a chunk";
                break;
            }
            case 2:                    /* times differ from the header */
                hb_message(&in, 150, 0);
                expect = "message times";
                break;
            case 3: {                  /* a message too short for its fields */
                size_t at = hb_begin(&in, TL_MCAP_OP_MESSAGE);
                hb_le(&in, 1, 2);
                hb_le(&in, 1, 4);
                hb_end(&in, at);
                t1 = 100;
                expect = "field log_time runs past";
                break;
            }
            case 4:                    /* a prefix cut by the chunk's end */
                hb_bytes(&in, "\x05\x01\x00", 3);
                t1 = 100;
                expect = "incomplete prefix";
                break;
            default: {                 /* unknown records inside are fine */
                size_t at = hb_begin(&in, 0x81);
                hb_le(&in, 5, 3);
                hb_end(&in, at);
                hb_message(&in, 200, 1);
                break;
            }
            }
            hand_chunks(&h, &in, t0, t1, zero, &bad_at, &good_at);
            read_all_mem(h.b, h.n, TL_MCAP_ON_DAMAGE_SKIP, &o);
            ck_assert_msg(o.final_rc == TL_MCAP_END, "case %d: %d %s", kase, o.final_rc,
                          o.final_msg);
            if (expect == NULL) {
                ck_assert_uint_eq(o.n_events, 0);
                ck_assert_uint_eq(o.n_got, 3);
                continue;
            }
            ck_assert_msg(o.n_events == 1, "case %d zero %d: %lu events (%s)", kase, zero,
                          (unsigned long)o.n_events, o.ev_msg[0]);
            ck_assert_uint_eq(o.ev_off[0], bad_at);
            ck_assert_int_eq(o.ev_code[0], TL_MCAP_ERR_CORRUPT);
            ck_assert_msg(strstr(o.ev_msg[0], expect) != NULL, "case %d: %s", kase, o.ev_msg[0]);
            ck_assert_uint_eq(o.n_got, 1);              /* only the next chunk's */
            ck_assert_uint_eq(o.got[0].seq, 77);
            ck_assert_uint_eq(o.got_chunk[0], good_at);
        }
    }
}
END_TEST

/* STOP also stops at a damaged summary and at a damaged trailing magic. */
START_TEST(test_stop_at_tail)
{
    sample_t s;
    readout_t o;
    int keep[MAX_CHUNKS] = {1, 1, 1, 1, 1, 1};
    make_sample(&s, 1, "tail.mcap");
    s.buf[s.size - 8 - 29 - 5] ^= 0x40;    /* a summary offset's group_length */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.final_off, s.size - 8 - 29);
    ck_assert_msg(strstr(o.final_msg, "summary CRC mismatch") != NULL, "%s", o.final_msg);
    expect_chunks(&s, &o, keep, "summary damaged");
    s.buf[s.size - 8 - 29 - 5] ^= 0x40;
    s.buf[s.size - 1] ^= 0x01;              /* the trailing magic */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_msg(strstr(o.final_msg, "bad trailing magic") != NULL, "%s", o.final_msg);
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_eq(o.n_events, 1);
    expect_chunks(&s, &o, keep, "magic damaged");
    sample_free(&s);
}
END_TEST

START_TEST(test_odd_inputs)
{
    readout_t o;
    static const uint8_t junk[] = "this is not an MCAP file at all";
    sample_t s;
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t opt;
    char err[256];

    read_all_mem(NULL, 0, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_TRUNCATED);
    ck_assert_uint_eq(o.final_off, 0);
    read_all_mem(junk, sizeof junk, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_FORMAT);
    ck_assert(strstr(o.final_msg, "not an MCAP file") != NULL);
    read_all_mem((const uint8_t *)TL_MCAP_MAGIC, 8, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_TRUNCATED);
    ck_assert_uint_eq(o.final_off, 8);
    ck_assert_int_eq(tl_mcap_reader_open(&r, "/nonexistent/x.mcap", NULL, err, sizeof err),
                     TL_MCAP_ERR_IO);
    ck_assert_ptr_null(r);
    ck_assert(strstr(err, "/nonexistent/x.mcap") != NULL);
    ck_assert_int_eq(tl_mcap_reader_next(NULL, NULL), TL_MCAP_ERR_NULL);
    tl_mcap_reader_close(NULL);

    /* a record larger than the limit is damage of kind LIMIT */
    make_sample(&s, 1, "limit.mcap");
    tl_mcap_reader_options_default(&opt);
    opt.max_record_bytes = 100;
    opt.on_damage = TL_MCAP_ON_DAMAGE_SKIP;
    ck_assert_int_eq(tl_mcap_reader_open_mem(&r, s.buf, s.size, &opt, err, sizeof err),
                     TL_MCAP_OK);
    read_all_r(r, &o);
    tl_mcap_reader_close(r);
    ck_assert_uint_gt(o.n_events, 0);
    ck_assert_int_eq(o.ev_code[0], TL_MCAP_ERR_LIMIT);
    ck_assert(strstr(o.ev_msg[0], "exceeds the limit") != NULL);
    sample_free(&s);

    ck_assert_str_eq(tl_mcap_opcode_name(TL_MCAP_OP_MESSAGE_INDEX), "MessageIndex");
    ck_assert_str_eq(tl_mcap_opcode_name(0x99), "Unknown");
    ck_assert_str_ne(tl_mcap_strerror(TL_MCAP_ERR_CORRUPT), "unknown error");
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Compressed chunks                                                        */
/* ------------------------------------------------------------------------ */
static const char *const CODECS[2] = {"zstd", "lz4"};

static uint64_t get_le(const uint8_t *p, int bytes)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < bytes; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

static void put_le(uint8_t *p, uint64_t v, int bytes)
{
    int i;
    for (i = 0; i < bytes; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

START_TEST(test_compressed_roundtrip)
{
    int c;
    for (c = 0; c < 2; c++) {
        const char *codec = CODECS[c];
        sample_t s;
        tl_mcap_reader_t *r = NULL;
        tl_mcap_record_t rec;
        char err[256];
        int rc, n_chunk = 0, n_ci = 0;
        uint64_t usize = 0, csize = 0, chunk_usize[MAX_CHUNKS], chunk_csize[MAX_CHUNKS];
        size_t msg_i = 0;
        if (!have_codec(codec))
            continue;
        check_roundtrip_c(0, codec);
        check_roundtrip_c(1, codec);
        /* the records as stored: compressed, with the sizes in the index */
        make_sample_c(&s, 1, "fields_c.mcap", codec);
        ck_assert_int_eq(tl_mcap_reader_open_mem(&r, s.buf, s.size, NULL, err, sizeof err),
                         TL_MCAP_OK);
        while ((rc = tl_mcap_reader_next(r, &rec)) == TL_MCAP_OK) {
            switch (rec.opcode) {
            case TL_MCAP_OP_CHUNK:
                ck_assert(tl_mcap_str_eq(rec.u.chunk.compression, codec));
                ck_assert_uint_ne(rec.u.chunk.uncompressed_crc, 0);
                ck_assert_uint_eq(rec.offset, s.chunk_off[n_chunk]);
                /* the stored records end the chunk record */
                ck_assert(rec.u.chunk.records.data + rec.u.chunk.records.len ==
                          s.buf + s.chunk_end[n_chunk]);
                usize = rec.u.chunk.uncompressed_size;
                csize = rec.u.chunk.records.len;
                chunk_usize[n_chunk] = usize;
                chunk_csize[n_chunk] = csize;
                n_chunk++;
                break;
            case TL_MCAP_OP_MESSAGE:
                ck_assert(rec.in_chunk);
                ck_assert_uint_lt(msg_i, s.n_msgs);
                ck_assert_uint_eq(rec.u.message.sequence, s.msgs[msg_i].seq);
                /* no file offset of its own: the chunk's */
                ck_assert_uint_eq(rec.offset, rec.chunk_offset);
                ck_assert_uint_le(rec.chunk_data_offset + 9 + rec.length, usize);
                msg_i++;
                break;
            case TL_MCAP_OP_CHUNK_INDEX:
                ck_assert_int_lt(n_ci, n_chunk);
                ck_assert(tl_mcap_str_eq(rec.u.chunk_index.compression, codec));
                ck_assert_uint_eq(rec.u.chunk_index.chunk_start_offset, s.chunk_off[n_ci]);
                ck_assert_uint_eq(rec.u.chunk_index.compressed_size, chunk_csize[n_ci]);
                ck_assert_uint_eq(rec.u.chunk_index.uncompressed_size, chunk_usize[n_ci]);
                n_ci++;
                break;
            default:
                break;
            }
        }
        ck_assert_msg(rc == TL_MCAP_END, "%d %s", rc, tl_mcap_reader_errmsg(r));
        ck_assert_uint_eq(msg_i, s.n_msgs);
        ck_assert_int_eq(n_chunk, 6);
        ck_assert_int_eq(n_ci, 6);
        tl_mcap_reader_close(r);
        (void)csize;
        sample_free(&s);
    }
}
END_TEST

/* A writer asked for an unknown compression refuses to open. */
START_TEST(test_compression_option)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    char path[1024], err[256];
    tmp_path(path, sizeof path, "badcodec.mcap");
    tl_mcap_writer_options_default(&opt);
    ck_assert_str_eq(opt.compression, "");
    ck_assert(tl_mcap_compression_supported(""));
    ck_assert(tl_mcap_compression_supported(NULL));
    ck_assert(!tl_mcap_compression_supported("bz2"));
    opt.compression = "bz2";
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, &opt, err, sizeof err), TL_MCAP_ERR_ARG);
    ck_assert_ptr_null(w);
    ck_assert_msg(strstr(err, "bz2") != NULL, "%s", err);
    /* NULL is "" */
    opt.compression = NULL;
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, &opt, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_OK);
}
END_TEST

START_TEST(test_compressed_truncate_every_offset)
{
    int c, fin;
    for (c = 0; c < 2; c++) {
        if (!have_codec(CODECS[c]))
            continue;
        for (fin = 0; fin < 2; fin++) {
            sample_t s;
            make_sample_c(&s, fin, "cut_c.mcap", CODECS[c]);
            check_truncations(&s, fin ? 17 : 0);
            sample_free(&s);
        }
    }
}
END_TEST

START_TEST(test_compressed_damage)
{
    int c, fin;
    for (c = 0; c < 2; c++) {
        if (!have_codec(CODECS[c]))
            continue;
        for (fin = 0; fin < 2; fin++) {
            sample_t s;
            make_sample_c(&s, fin, "flip_c.mcap", CODECS[c]);
            check_damage(&s, 0x9E3779B97F4A7C15ull + (uint64_t)(2u * (unsigned)c + (unsigned)fin), 1500, 1);
            /* Bursts only where a summary tells what was where: in a cut
             * file a burst can turn records into other valid ones (a
             * MessageIndex into a Message outside the chunks) whatever the
             * compression, which this check cannot tell from loss. */
            if (fin)
                check_damage(&s, 0x243F6A8885A308D3ull + (uint64_t)(unsigned)c, 500, 64);
            sample_free(&s);
        }
    }
}
END_TEST

/* One damaged chunk (2) of a compressed sample: STOP stops there with
 * `code` and a message holding `expect`; SKIP reports it at its offset and
 * reads every other chunk. */
static void expect_bad_chunk2(const sample_t *s, const uint8_t *buf, int code,
                              const char *expect, const char *what)
{
    readout_t o;
    int keep[MAX_CHUNKS] = {1, 1, 0, 0, 0, 0};
    char at[64];
    snprintf(at, sizeof at, "chunk at byte %llu: ", (unsigned long long)s->chunk_off[2]);
    read_all_mem(buf, s->size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_msg(o.final_rc == code, "%s: final %d: %s", what, o.final_rc, o.final_msg);
    ck_assert_uint_eq(o.final_off, s->chunk_off[2]);
    ck_assert_msg(strstr(o.final_msg, at) != NULL && strstr(o.final_msg, expect) != NULL,
                  "%s: %s", what, o.final_msg);
    expect_chunks(s, &o, keep, what);
    ck_assert_uint_eq(o.stats.damaged_chunks, 1);
    read_all_mem(buf, s->size, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_msg(o.final_rc == (s->finished ? TL_MCAP_END : TL_MCAP_TRUNCATED),
                  "%s: skip final %d: %s", what, o.final_rc, o.final_msg);
    /* in a complete file the data section CRC tells too, at DataEnd */
    ck_assert_msg(o.n_events == 1 || (s->finished && o.n_events == 2 &&
                                      s->buf[o.ev_off[1]] == TL_MCAP_OP_DATA_END),
                  "%s: %lu events (%s / %s)", what, (unsigned long)o.n_events, o.ev_msg[0],
                  o.ev_msg[1]);
    ck_assert_int_eq(o.ev_code[0], code);
    ck_assert_uint_eq(o.ev_off[0], s->chunk_off[2]);
    ck_assert_uint_eq(o.ev_resume[0], s->chunk_end[2]);
    ck_assert_msg(strstr(o.ev_msg[0], expect) != NULL, "%s: %s", what, o.ev_msg[0]);
    keep[3] = keep[4] = keep[5] = 1;
    expect_chunks(s, &o, keep, what);
}

START_TEST(test_compressed_lies)
{
    int c, fin;
    for (c = 0; c < 2; c++) {
        const char *codec = CODECS[c];
        if (!have_codec(codec))
            continue;
        for (fin = 0; fin < 2; fin++) {
            sample_t s;
            uint8_t *buf;
            uint64_t usz_at, usize, rlen, name_len;
            char what[96], corrupt[32];
            make_sample_c(&s, fin, "lies.mcap", codec);
            buf = malloc(s.size);
            ck_assert_ptr_nonnull(buf);
            usz_at = s.chunk_off[2] + 9 + 16;
            usize = get_le(s.buf + usz_at, 8);
            name_len = get_le(s.buf + s.chunk_off[2] + 9 + 28, 4);
            ck_assert_uint_eq(name_len, strlen(codec));
            rlen = get_le(s.buf + s.chunk_off[2] + 9 + 32 + name_len, 8);
            ck_assert_uint_eq(s.chunk_off[2] + 9 + 40 + name_len + rlen, s.chunk_end[2]);
            snprintf(corrupt, sizeof corrupt, "%s data", codec);

            /* a byte of the compressed stream: the stream or the CRC fails */
            memcpy(buf, s.buf, s.size);
            buf[s.chunk_end[2] - rlen / 2] ^= 0x5A;
            snprintf(what, sizeof what, "%s%s: stream byte", codec, fin ? "" : " unfinished");
            {
                readout_t o;
                read_all_mem(buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
                ck_assert_msg(strstr(o.final_msg, corrupt) != NULL ||
                                  strstr(o.final_msg, "CRC mismatch") != NULL,
                              "%s: %s", what, o.final_msg);
            }
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_CORRUPT, "chunk at byte", what);

            /* uncompressed_size one more, one less than the stream holds */
            memcpy(buf, s.buf, s.size);
            put_le(buf + usz_at, usize + 1, 8);
            snprintf(what, sizeof what, "%s%s: size + 1", codec, fin ? "" : " unfinished");
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_CORRUPT, "uncompressed_size", what);
            put_le(buf + usz_at, usize - 1, 8);
            snprintf(what, sizeof what, "%s%s: size - 1", codec, fin ? "" : " unfinished");
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_CORRUPT, "uncompressed_size", what);
            /* more than the stored bytes can expand to: refused unallocated */
            put_le(buf + usz_at, rlen * 40000u, 8);
            snprintf(what, sizeof what, "%s%s: size x 40000", codec, fin ? "" : " unfinished");
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_CORRUPT, "is impossible", what);
            /* over the reader's limit */
            put_le(buf + usz_at, (uint64_t)1 << 40, 8);
            snprintf(what, sizeof what, "%s%s: size 2^40", codec, fin ? "" : " unfinished");
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_LIMIT, "exceeds the limit", what);

            /* an unknown name of the same length */
            memcpy(buf, s.buf, s.size);
            buf[s.chunk_off[2] + 9 + 32 + name_len - 1] = 'x';
            snprintf(what, sizeof what, "%s%s: name", codec, fin ? "" : " unfinished");
            expect_bad_chunk2(&s, buf, TL_MCAP_ERR_UNSUPPORTED, "is not supported", what);
            free(buf);
            sample_free(&s);
        }
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* A rosbag2-like file: ros2 profile, ros2msg schemas, cdr channels with    */
/* QoS metadata, messages of 4 topics interleaved in time, zstd chunks      */
/* flushed by size. Read message by message, from a file and from memory.   */
/* ------------------------------------------------------------------------ */
#define BAG_MSGS 240
#define BAG_TOPICS 4

typedef struct {
    const char *topic, *type;
    size_t size;                 /* payload bytes */
    uint64_t period;             /* ns between messages */
} bag_topic_t;

static const bag_topic_t BAG[BAG_TOPICS] = {
    {"/camera/color/image_raw", "sensor_msgs/msg/Image", 6000, 100000000u},
    {"/camera/depth/image_rect_raw", "sensor_msgs/msg/Image", 4000, 100000000u},
    {"/camera/color/camera_info", "sensor_msgs/msg/CameraInfo", 350, 100000000u},
    {"/odom", "nav_msgs/msg/Odometry", 720, 20000000u},
};

/* Payload of message `seq` of topic t: CDR header, then image-like bytes
 * (smooth rows, so zstd has something to compress). */
static void bag_payload(int t, uint32_t seq, uint8_t *p, size_t n)
{
    size_t i;
    p[0] = 0;
    p[1] = 1;
    p[2] = 0;
    p[3] = 0;
    for (i = 4; i < n; i++)
        p[i] = (uint8_t)((i / 7u) + seq * 3u + (unsigned)t * 50u + ((i % 640u) >> 4));
}

/* Write the bag; the expected messages in file order go to
 * ch/seq/t (arrays of BAG_MSGS). Returns the number of messages. */
static size_t write_bag(const char *path, const char *compression, uint16_t *ch,
                        uint32_t *seq, uint64_t *t, uint32_t *n_chunks)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    tl_mcap_kv_t qos[1] = {{"offered_qos_profiles",
                            "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n"}};
    uint16_t chan[BAG_TOPICS];
    uint64_t next_t[BAG_TOPICS], pending = 0;
    uint32_t next_seq[BAG_TOPICS];
    uint8_t *payload = malloc(8192);
    char err[256];
    size_t n = 0;
    int i;
    ck_assert_ptr_nonnull(payload);
    tl_mcap_writer_options_default(&opt);
    opt.profile = "ros2";
    opt.library = "libmcap 0.8.0";   /* what rosbag2 records with */
    opt.compression = compression;
    ck_assert_msg(tl_mcap_writer_open(&w, path, &opt, err, sizeof err) == TL_MCAP_OK, "%s", err);
    for (i = 0; i < BAG_TOPICS; i++) {
        uint16_t sid;
        ck_assert_int_eq(tl_mcap_writer_add_schema(w, BAG[i].type, "ros2msg", "# msg text\n", 11,
                                                   &sid), TL_MCAP_OK);
        ck_assert_int_eq(tl_mcap_writer_add_channel(w, sid, BAG[i].topic, "cdr", qos, 1,
                                                    &chan[i]), TL_MCAP_OK);
        next_t[i] = 1700000000000000000ull + (uint64_t)i * 1000u;
        next_seq[i] = 0;
    }
    while (n < BAG_MSGS) {
        int best = 0;
        for (i = 1; i < BAG_TOPICS; i++)
            if (next_t[i] < next_t[best])
                best = i;
        bag_payload(best, next_seq[best], payload, BAG[best].size);
        ck_assert_int_eq(tl_mcap_writer_write_message(w, chan[best], next_seq[best],
                                                      next_t[best], next_t[best] - 1000u,
                                                      payload, BAG[best].size), TL_MCAP_OK);
        ch[n] = chan[best];
        seq[n] = next_seq[best];
        t[n] = next_t[best];
        n++;
        next_seq[best]++;
        next_t[best] += BAG[best].period;
        pending += BAG[best].size;
        if (pending >= 64u * 1024u) {   /* rosbag2 flushes by chunk size too */
            ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
            pending = 0;
        }
    }
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
    *n_chunks = tl_mcap_writer_chunk_count(w);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_OK);
    free(payload);
    return n;
}

static void read_bag(const char *path, const uint8_t *mem, size_t mem_len, const char *codec,
                     const uint16_t *ch, const uint32_t *seq, const uint64_t *t, size_t n,
                     uint32_t n_chunks)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_record_t rec;
    tl_mcap_summary_t sum;
    char err[256];
    uint8_t *expect = malloc(8192);
    size_t i = 0;
    uint32_t chunks = 0, channels = 0;
    int rc;
    ck_assert_ptr_nonnull(expect);
    if (path != NULL)
        rc = tl_mcap_reader_open(&r, path, NULL, err, sizeof err);
    else
        rc = tl_mcap_reader_open_mem(&r, mem, mem_len, NULL, err, sizeof err);
    ck_assert_msg(rc == TL_MCAP_OK, "%s", err);
    ck_assert_int_eq(tl_mcap_reader_summary(r, &sum), TL_MCAP_OK);
    ck_assert(sum.has_statistics);
    ck_assert_uint_eq(sum.statistics.message_count, n);
    ck_assert_uint_eq(sum.n_chunk_indexes, n_chunks);
    while ((rc = tl_mcap_reader_next(r, &rec)) == TL_MCAP_OK) {
        if (rec.opcode == TL_MCAP_OP_CHUNK) {
            ck_assert(tl_mcap_str_eq(rec.u.chunk.compression, codec));
            chunks++;
        } else if (rec.opcode == TL_MCAP_OP_CHANNEL && !rec.in_chunk) {
            channels++;
        } else if (rec.opcode == TL_MCAP_OP_MESSAGE) {
            int k = rec.u.message.channel_id - 1;
            ck_assert_uint_lt(i, n);
            ck_assert(rec.in_chunk);
            ck_assert_uint_eq(rec.u.message.channel_id, ch[i]);
            ck_assert_uint_eq(rec.u.message.sequence, seq[i]);
            ck_assert_uint_eq(rec.u.message.log_time, t[i]);
            ck_assert_uint_eq(rec.u.message.publish_time, t[i] - 1000u);
            ck_assert(k >= 0 && k < BAG_TOPICS);
            ck_assert_uint_eq(rec.u.message.data.len, BAG[k].size);
            bag_payload(k, seq[i], expect, BAG[k].size);
            ck_assert_msg(memcmp(rec.u.message.data.data, expect, BAG[k].size) == 0,
                          "message %lu differs", (unsigned long)i);
            i++;
        }
    }
    ck_assert_msg(rc == TL_MCAP_END, "%d %s", rc, tl_mcap_reader_errmsg(r));
    ck_assert_uint_eq(i, n);
    ck_assert_uint_eq(chunks, n_chunks);
    ck_assert_uint_eq(channels, 2 * BAG_TOPICS);   /* data section + summary */
    tl_mcap_reader_close(r);
    free(expect);
}

START_TEST(test_rosbag2_like)
{
    static uint16_t ch[BAG_MSGS], ch0[BAG_MSGS];
    static uint32_t seq[BAG_MSGS], seq0[BAG_MSGS];
    static uint64_t t[BAG_MSGS], t0[BAG_MSGS];
    char path[1024], path0[1024];
    uint32_t n_chunks, n_chunks0;
    size_t n, n0, size, size0;
    uint8_t *buf, *buf0;
    if (!have_codec("zstd"))
        return;
    tmp_path(path, sizeof path, "bag_zstd.mcap");
    tmp_path(path0, sizeof path0, "bag_plain.mcap");
    n = write_bag(path, "zstd", ch, seq, t, &n_chunks);
    n0 = write_bag(path0, "", ch0, seq0, t0, &n_chunks0);
    ck_assert_uint_eq(n, BAG_MSGS);
    ck_assert_uint_eq(n, n0);
    ck_assert_uint_eq(n_chunks, n_chunks0);
    ck_assert_uint_ge(n_chunks, 6);
    ck_assert(memcmp(ch, ch0, sizeof ch) == 0);
    ck_assert(memcmp(seq, seq0, sizeof seq) == 0);
    ck_assert(memcmp(t, t0, sizeof t) == 0);
    buf = read_whole(path, &size);
    buf0 = read_whole(path0, &size0);
    ck_assert_msg(size * 2 < size0, "zstd bag %lu bytes, plain %lu", (unsigned long)size,
                  (unsigned long)size0);
    read_bag(path, NULL, 0, "zstd", ch, seq, t, n, n_chunks);
    read_bag(NULL, buf, size, "zstd", ch, seq, t, n, n_chunks);
    read_bag(NULL, buf0, size0, "", ch, seq, t, n, n_chunks);
    free(buf);
    free(buf0);
}
END_TEST

/* The forked tests share one directory, made before they run. */
static void remove_tmpdir(void)
{
    DIR *d = opendir(g_tmpdir);
    struct dirent *e;
    if (d == NULL)
        return;
    while ((e = readdir(d)) != NULL) {
        char p[1024];
        if (e->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%.500s/%.400s", g_tmpdir, e->d_name);
        (void)unlink(p);
    }
    closedir(d);
    (void)rmdir(g_tmpdir);
}

static TCase *tcase(Suite *s, const char *name)
{
    TCase *tc = tcase_create(name);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    return tc;
}

int main(void)
{
    Suite *s = suite_create("mcap");
    TCase *tc;
    SRunner *sr;
    int failed;
    make_tmpdir();
    tc = tcase(s, "basic");
    tcase_add_test(tc, test_crc32);
    tcase_add_test(tc, test_roundtrip_memory);
    tcase_add_test(tc, test_roundtrip_file);
    tcase_add_test(tc, test_record_fields);
    tcase_add_test(tc, test_summary);
    tcase_add_test(tc, test_writer_errors);
    tcase_add_test(tc, test_fsync_option);
    tcase_add_test(tc, test_hand_made);
    tcase_add_test(tc, test_bad_chunk_inside);
    tcase_add_test(tc, test_stop_at_tail);
    tcase_add_test(tc, test_odd_inputs);
    tc = tcase(s, "truncate");
    tcase_add_test(tc, test_truncate_every_offset);
    tcase_add_test(tc, test_truncate_unfinished_every_offset);
    tc = tcase(s, "damage");
    tcase_add_test(tc, test_stop_on_damage);
    tcase_add_test(tc, test_flip_bytes_complete);
    tcase_add_test(tc, test_flip_bytes_unfinished);
    tcase_add_test(tc, test_damage_bursts);
    tc = tcase(s, "compressed");
    tcase_add_test(tc, test_compression_option);
    tcase_add_test(tc, test_compressed_roundtrip);
    tcase_add_test(tc, test_compressed_lies);
    tcase_add_test(tc, test_rosbag2_like);
    tcase_add_test(tc, test_compressed_truncate_every_offset);
    tcase_add_test(tc, test_compressed_damage);
    tc = tcase(s, "full_disk");
    tcase_add_test(tc, test_dev_full);
    tcase_add_test(tc, test_disk_full_midway);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    if (getenv("TL_MCAP_KEEP_TMP") == NULL)   /* set it to look at the files */
        remove_tmpdir();
    else
        fprintf(stderr, "test files kept in %s\n", g_tmpdir);
    return failed == 0 ? 0 : 1;
}
