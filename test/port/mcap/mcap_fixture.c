/*
 * The shared fixture of the check_mcap_*.c suites: see mcap_fixture.h.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

/* ------------------------------------------------------------------------ */
/* Helpers                                                                  */
/* ------------------------------------------------------------------------ */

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
    if (mkdtemp(g_tmpdir) == NULL) {   /* called outside a test too: no ck_assert */
        fprintf(stderr, "cannot create %s: %s\n", g_tmpdir, strerror(errno));
        exit(1);
    }
}

void tmp_path(char *out, size_t cap, const char *name)
{
    make_tmpdir();
    snprintf(out, cap, "%s/%s", g_tmpdir, name);
}

uint8_t *read_whole(const char *path, size_t *size)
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
const char SCHEMA_A[] = "int32 x\nint32 y\n";
const char SCHEMA_B[] = "uint8[] data\n";
const char SCHEMA_C[] = "string note\n";
const uint8_t ATTACHMENT[5] = {1, 2, 3, 4, 250};

void sample_free(sample_t *s) { free(s->buf); }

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
void make_sample_c(sample_t *s, int finish, const char *name, const char *compression)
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

void make_sample(sample_t *s, int finish, const char *name)
{
    make_sample_c(s, finish, name, "");
}

/* Is `compression` in this build? If not, the writer refuses it (and the
 * compressed tests have nothing more to check). */
int have_codec(const char *compression)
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
static uint64_t st_size_of(const tl_mcap_reader_t *r)
{
    tl_mcap_reader_stats_t st;
    tl_mcap_reader_stats(r, &st);
    return st.file_size;
}

void read_all_r(tl_mcap_reader_t *r, readout_t *o)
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

void read_all_mem(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode,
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

void read_all_file(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode,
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
void expect_chunks(const sample_t *s, const readout_t *o, const int *keep,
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

int has_event_at(const readout_t *o, uint64_t off)
{
    size_t i;
    for (i = 0; i < o->n_events && i < MAX_EVENTS; i++)
        if (o->ev_off[i] == off)
            return 1;
    return 0;
}

/* Is off inside a range reported as damaged and skipped? */
int in_skipped_range(const readout_t *o, uint64_t off)
{
    size_t i;
    for (i = 0; i < o->n_events && i < MAX_EVENTS; i++)
        if (o->ev_off[i] <= off && off < o->ev_resume[i])
            return 1;
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Sweeps                                                                   */
/* ------------------------------------------------------------------------ */
void check_roundtrip_c(int from_file, const char *compression)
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

/* Cut the file at every byte: every chunk complete before the cut is read
 * with all its messages, nothing else, and the stop offset is the end of
 * the last complete record. */
void check_truncations(const sample_t *s, int file_mode_every)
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
void check_damage(const sample_t *s, uint64_t seed, int trials, int max_burst)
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

/* ------------------------------------------------------------------------ */
/* The runner                                                               */
/* ------------------------------------------------------------------------ */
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

TCase *mcap_tcase(Suite *s, const char *name)
{
    TCase *tc = tcase_create(name);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    return tc;
}


int mcap_run(Suite *s)
{
    SRunner *sr;
    int failed;
    make_tmpdir();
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
