/*
 * MCAP reader (port/mcap/mcap_read*.c) on files made by hand, byte by
 * byte: padding, private records, other compressions and zstd frames of
 * other writers, chunks whose inside is bad under a sound CRC; and odd
 * inputs (empty, not MCAP, records over the limit).
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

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


int main(void)
{
    Suite *s = suite_create("mcap_handmade");
    TCase *tc;
    tc = mcap_tcase(s, "basic");
    tcase_add_test(tc, test_hand_made);
    tcase_add_test(tc, test_bad_chunk_inside);
    tcase_add_test(tc, test_odd_inputs);
    return mcap_run(s);
}
