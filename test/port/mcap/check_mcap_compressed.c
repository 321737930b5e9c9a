/*
 * MCAP chunks compressed with zstd and lz4 (port/mcap/mcap_codec.c and the
 * reader's chunk checks): round trip, the compression option, truncation
 * and damage of compressed samples, chunks whose sizes or names lie, and a
 * rosbag2-like zstd file read message by message.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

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
            check_damage(&s, 0x9E3779B97F4A7C15ull + (uint64_t)(2u * (unsigned)c + (unsigned)fin),
                         1500, 1);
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


int main(void)
{
    Suite *s = suite_create("mcap_compressed");
    TCase *tc;
    tc = mcap_tcase(s, "compressed");
    tcase_add_test(tc, test_compression_option);
    tcase_add_test(tc, test_compressed_roundtrip);
    tcase_add_test(tc, test_compressed_lies);
    tcase_add_test(tc, test_rosbag2_like);
    tcase_add_test(tc, test_compressed_truncate_every_offset);
    tcase_add_test(tc, test_compressed_damage);
    return mcap_run(s);
}
