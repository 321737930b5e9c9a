/*
 * MCAP writer and reader (port/mcap/): CRC-32, the sample written and read
 * back whole, every field of every record type, the summary.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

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

/* Combining the CRCs of two parts equals the CRC of the whole, for every
 * split of a buffer (lengths 0..1000 across all bits of small lengths) and
 * a chained first part. */
START_TEST(test_crc32_combine)
{
    static uint8_t big[70000];
    size_t i, n;
    uint32_t s = 1;
    for (i = 0; i < sizeof big; i++) {
        s = s * 1103515245u + 12345u;
        big[i] = (uint8_t)(s >> 16);
    }
    for (n = 0; n <= 1000; n += 37) {
        for (i = 0; i <= n; i += 1 + n / 7) {
            uint32_t a = tl_crc32(0, big, i), b = tl_crc32(0, big + i, n - i);
            ck_assert_uint_eq(tl_crc32_combine(a, b, n - i), tl_crc32(0, big, n));
            a = tl_crc32(0xDEADBEEFu, big, i);
            ck_assert_uint_eq(tl_crc32_combine(a, b, n - i), tl_crc32(0xDEADBEEFu, big, n));
        }
    }
    /* a long tail, as a chunk's records */
    ck_assert_uint_eq(tl_crc32_combine(tl_crc32(0, big, 33), tl_crc32(0, big + 33, sizeof big - 33),
                                       sizeof big - 33),
                      tl_crc32(0, big, sizeof big));
    ck_assert_uint_eq(tl_crc32_combine(0x12345678u, 0, 0), 0x12345678u);
}
END_TEST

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


int main(void)
{
    Suite *s = suite_create("mcap_roundtrip");
    TCase *tc;
    tc = mcap_tcase(s, "basic");
    tcase_add_test(tc, test_crc32);
    tcase_add_test(tc, test_crc32_combine);
    tcase_add_test(tc, test_roundtrip_memory);
    tcase_add_test(tc, test_roundtrip_file);
    tcase_add_test(tc, test_record_fields);
    tcase_add_test(tc, test_summary);
    return mcap_run(s);
}
