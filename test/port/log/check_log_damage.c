/*
 * The log reader on damaged input: truncation at every byte, single and
 * multiple byte flips, a crash mid-write, corrupt chunks in stop and skip
 * mode, a repeated frame, arbitrary bytes and the FrameInput decoder's bounds. Nothing it
 * returns may be wrong, and every good frame before the damage is kept.
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"

static uint64_t le64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; i--)
        v = (v << 8) | p[i];
    return v;
}

typedef struct {
    uint32_t n;
    uint64_t chunk_start[SEQ_MAX]; /* offset of each frame's Chunk record */
    uint64_t chunk_end[SEQ_MAX];  /* offset just after it */
    uint64_t meta_end;            /* just after the metadata record */
} layout_t;

/* Where the records of a log our writer made are, from its bytes. */
static void log_layout(const uint8_t *buf, size_t len, const seq_t *q, layout_t *lay)
{
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    uint64_t off = 8;
    memset(lay, 0, sizeof *lay);
    /* Header, then the metadata record. */
    ck_assert_uint_eq(buf[off], TL_MCAP_OP_HEADER);
    off += 9 + le64(buf + off + 1);
    ck_assert_uint_eq(buf[off], TL_MCAP_OP_METADATA);
    lay->meta_end = off + 9 + le64(buf + off + 1);
    ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, NULL), TL_OK);
    while (tl_log_read_frame(r, &lf) == 1) {
        ck_assert_uint_lt(lay->n, q->n);
        ck_assert_uint_eq(buf[lf.file_offset], TL_MCAP_OP_CHUNK);
        lay->chunk_start[lay->n] = lf.file_offset;
        lay->chunk_end[lay->n++] = lf.file_offset + 9 + le64(buf + lf.file_offset + 1);
    }
    tl_log_reader_close(r);
    ck_assert_uint_eq(lay->n, q->n);
}

/* ------------------------------------------------------------------------ */
/* Damage                                                                   */
/* ------------------------------------------------------------------------ */

START_TEST(test_truncation_every_byte)
{
    seq_t q;
    tl_config_t cfg;
    layout_t lay;
    uint8_t *buf;
    size_t len, cut;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 4, 16, 16, 6);
    write_seq(tmp_path("small.mcap"), &q, &cfg, 1);
    buf = read_file(tmp_path("small.mcap"), &len);
    log_layout(buf, len, &q, &lay);
    ck_assert_uint_lt(len, 40000); /* keeps this test quick */
    for (cut = 0; cut <= len; cut++) {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        tl_log_status_t st;
        uint32_t want = 0, got = 0, k;
        int rc;
        /* A prefix in its own allocation, so ASan sees any read past the cut. */
        uint8_t *part = (uint8_t *)malloc(cut ? cut : 1);
        ck_assert_ptr_nonnull(part);
        memcpy(part, buf, cut);
        for (k = 0; k < q.n; k++)
            want += lay.chunk_end[k] <= cut;
        rc = tl_log_reader_open_mem(&r, part, cut, NULL);
        if (cut < lay.meta_end) {
            ck_assert_msg(rc == TL_ERR_FORMAT, "cut %zu: open gave %d", cut, rc);
            ck_assert(strlen(tl_log_reader_error(r)) > 0);
            tl_log_reader_close(r);
            free(part);
            continue;
        }
        ck_assert_msg(rc == TL_OK, "cut %zu: open gave %d (%s)", cut, rc, tl_log_reader_error(r));
        while ((rc = tl_log_read_frame(r, &lf)) == 1) {
            ck_assert_uint_eq(lf.index, got);
            assert_frame_equal(&q.s[got], &lf);
            got++;
        }
        ck_assert_msg(rc == 0, "cut %zu: read gave %d (%s)", cut, rc, tl_log_reader_error(r));
        ck_assert_msg(got == want, "cut %zu: %u frames recovered, %u complete", cut, got, want);
        tl_log_reader_status(r, &st);
        ck_assert_uint_eq(st.frames_read, got);
        if (cut < len) {
            ck_assert_msg(st.truncated && !st.complete, "cut %zu: not reported truncated", cut);
            ck_assert_uint_le(st.stop_offset, cut);
            ck_assert_uint_ge(st.stop_offset, want ? lay.chunk_end[want - 1] : 0);
        } else {
            ck_assert(st.complete && !st.truncated);
        }
        tl_log_reader_close(r);
        free(part);
    }
    free(buf);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

typedef struct {
    uint32_t reports, frame_reports;
    uint64_t last_offset;
    char last[512];
} damage_log_t;

static void collect_damage(void *ctx, const tl_log_damage_t *d)
{
    damage_log_t *l = (damage_log_t *)ctx;
    l->reports++;
    l->frame_reports += d->is_frame ? 1u : 0u;
    l->last_offset = d->offset;
    snprintf(l->last, sizeof l->last, "%s", d->message);
}

START_TEST(test_byte_flips)
{
    seq_t q;
    tl_config_t cfg;
    layout_t lay;
    uint8_t *buf, *bad;
    size_t len;
    uint32_t seed = 12345, trial;
    make_tmp_dir();
    small_config(&cfg, 24, 16);
    seq_make(&q, 6, 24, 16, 20);
    write_seq(tmp_path("flip.mcap"), &q, &cfg, 1);
    buf = read_file(tmp_path("flip.mcap"), &len);
    log_layout(buf, len, &q, &lay);
    bad = (uint8_t *)malloc(len);
    ck_assert_ptr_nonnull(bad);
    for (trial = 0; trial < 600; trial++) {
        tl_log_reader_opts_t opts;
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        tl_log_status_t st;
        damage_log_t dl;
        size_t at;
        uint8_t x;
        uint32_t got = 0, last_index = 0;
        int rc;
        memcpy(bad, buf, len);
        /* Half the flips land in the frames' chunks, half anywhere. */
        if (trial % 2u == 0u)
            at = (size_t)(lay.meta_end + rng_next(&seed) % (lay.chunk_end[q.n - 1] - lay.meta_end));
        else
            at = rng_next(&seed) % len;
        x = (uint8_t)(1u + rng_next(&seed) % 255u);
        bad[at] ^= x;
        memset(&opts, 0, sizeof opts);
        memset(&dl, 0, sizeof dl);
        opts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
        opts.on_damage = collect_damage;
        opts.on_damage_ctx = &dl;
        rc = tl_log_reader_open_mem(&r, bad, len, &opts);
        if (rc != TL_OK) {
            /* Only damage to the magic, header or metadata can make a log
             * unreadable as a whole, and then it says why. */
            ck_assert_msg(at < lay.meta_end, "flip at %zu: open gave %d (%s)", at, rc,
                          tl_log_reader_error(r));
            ck_assert(strlen(tl_log_reader_error(r)) > 0);
            tl_log_reader_close(r);
            continue;
        }
        while ((rc = tl_log_read_frame(r, &lf)) == 1) {
            /* A frame that comes back is the frame that was written. */
            ck_assert_uint_lt(lf.index, q.n);
            ck_assert_msg(got == 0 || lf.index > last_index, "flip at %zu: frame order", at);
            assert_frame_equal(&q.s[lf.index], &lf);
            last_index = lf.index;
            got++;
        }
        ck_assert_msg(rc == 0, "flip at %zu: read gave %d in skip mode", at, rc);
        tl_log_reader_status(r, &st);
        /* The damage is reported (or, in the footer/magic, seen as a
         * truncation), and all but at most the damaged frame are read. */
        ck_assert_msg(!st.complete, "flip at %zu (^0x%02x) not noticed", at, (unsigned)x);
        ck_assert_msg(st.damage_reports > 0 || st.truncated, "flip at %zu: no report", at);
        ck_assert_uint_eq(st.damage_reports, dl.reports);
        ck_assert_msg(got + 1u >= q.n, "flip at %zu: only %u of %u frames read (%s)", at, got,
                      q.n, dl.last);
        if (dl.frame_reports) {
            ck_assert_ptr_nonnull(strstr(dl.last, "byte"));
        }
        tl_log_reader_close(r);
    }
    free(bad);
    free(buf);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_multi_flips_never_lie)
{
    /* Several bytes changed at once, lengths and counts included: reading
     * never crashes, and whatever frame comes back is the one written. */
    seq_t q;
    tl_config_t cfg;
    uint8_t *buf, *bad;
    size_t len;
    uint32_t seed = 4242, trial;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 5, 16, 16, 8);
    write_seq(tmp_path("m.mcap"), &q, &cfg, 1);
    buf = read_file(tmp_path("m.mcap"), &len);
    bad = (uint8_t *)malloc(len);
    ck_assert_ptr_nonnull(bad);
    for (trial = 0; trial < 300; trial++) {
        tl_log_reader_opts_t opts;
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        uint32_t flips = 1u + rng_next(&seed) % 8u, i;
        memcpy(bad, buf, len);
        for (i = 0; i < flips; i++) {
            size_t at = rng_next(&seed) % len;
            /* Sometimes a large value, to hit lengths and counts. */
            bad[at] = (uint8_t)(trial % 3u == 0u ? 0xff : bad[at] ^ (1u + rng_next(&seed) % 255u));
        }
        memset(&opts, 0, sizeof opts);
        opts.on_corrupt = trial % 2u ? TL_LOG_ON_CORRUPT_SKIP : TL_LOG_ON_CORRUPT_STOP;
        if (tl_log_reader_open_mem(&r, bad, len, &opts) == TL_OK) {
            while (tl_log_read_frame(r, &lf) == 1) {
                ck_assert_uint_lt(lf.index, q.n);
                assert_frame_equal(&q.s[lf.index], &lf);
            }
        }
        tl_log_reader_close(r);
    }
    free(bad);
    free(buf);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_crash_leaves_readable_log)
{
    /* A writer that never closes (power cut, kill -9): every frame written
     * so far is read back; the log is reported as truncated. In place, as
     * a live recording writes (abandon leaves what a crash leaves). */
    seq_t q;
    tl_config_t cfg;
    tl_log_writer_t *w = NULL;
    tl_log_writer_opts_t opts;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    uint32_t k, got = 0;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 3, 16, 16, 8);
    memset(&opts, 0, sizeof opts);
    opts.fsync_each_frame = 1;
    opts.in_place = 1;
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("crash.mcap"), &cfg, NULL, &opts), TL_OK);
    for (k = 0; k < q.n; k++)
        ck_assert_int_eq(tl_log_write_frame(w, &q.s[k].f, q.s[k].can, q.s[k].n_can, NULL), TL_OK);
    tl_log_writer_abandon(w);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("crash.mcap"), NULL), TL_OK);
    while (tl_log_read_frame(r, &lf) == 1) {
        ck_assert_uint_eq(lf.index, got);
        ck_assert_int_eq(lf.has_digest, 0);
        ck_assert_uint_eq(lf.frame.n_points, q.s[got].f.n_points);
        got++;
    }
    ck_assert_uint_eq(got, q.n);
    tl_log_reader_status(r, &st);
    ck_assert(st.truncated && !st.complete);
    tl_log_reader_close(r);

    /* And a log with no frames at all is complete and empty. */
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("empty.mcap"), &cfg, NULL, NULL), TL_OK);
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("empty.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
    tl_log_reader_status(r, &st);
    ck_assert(st.complete);
    ck_assert_uint_eq(st.frames_read, 0);
    tl_log_reader_close(r);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_corrupt_chunk_stop_and_skip)
{
    seq_t q;
    tl_config_t cfg;
    layout_t lay;
    uint8_t *buf;
    size_t len;
    tl_log_reader_opts_t opts;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    damage_log_t dl;
    char want[64];
    uint32_t got = 0;
    int rc;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 5, 16, 16, 10);
    write_seq(tmp_path("c.mcap"), &q, &cfg, 1);
    buf = read_file(tmp_path("c.mcap"), &len);
    log_layout(buf, len, &q, &lay);
    /* A byte in the middle of frame 2's chunk (its records, under the CRC). */
    buf[(lay.chunk_end[1] + lay.chunk_end[2]) / 2] ^= 0x40;

    memset(&opts, 0, sizeof opts);
    memset(&dl, 0, sizeof dl);
    opts.on_corrupt = TL_LOG_ON_CORRUPT_STOP;
    opts.on_damage = collect_damage;
    opts.on_damage_ctx = &dl;
    ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_OK);
    while ((rc = tl_log_read_frame(r, &lf)) == 1)
        assert_frame_equal(&q.s[got++], &lf);
    ck_assert_int_eq(rc, TL_ERR_CORRUPT);
    ck_assert_uint_eq(got, 2);
    snprintf(want, sizeof want, "frame 2 (chunk at byte ");
    ck_assert_msg(strstr(tl_log_reader_error(r), want) != NULL, "'%s'", tl_log_reader_error(r));
    tl_log_reader_status(r, &st);
    ck_assert_uint_eq(st.frames_corrupt, 1);
    ck_assert_uint_eq(st.stop_offset, lay.chunk_start[2]);
    tl_log_reader_close(r);

    memset(&dl, 0, sizeof dl);
    opts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
    got = 0;
    ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_OK);
    while ((rc = tl_log_read_frame(r, &lf)) == 1) {
        ck_assert_uint_ne(lf.index, 2);
        assert_frame_equal(&q.s[lf.index], &lf);
        got++;
    }
    ck_assert_int_eq(rc, 0);
    ck_assert_uint_eq(got, 4);
    ck_assert_uint_ge(dl.reports, 1);
    ck_assert_uint_eq(dl.frame_reports, 1);
    tl_log_reader_status(r, &st);
    ck_assert_uint_eq(st.frames_corrupt, 1);
    ck_assert(!st.complete);
    tl_log_reader_close(r);
    free(buf);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_repeated_frame_refused)
{
    /* A chunk copied behind itself (a FrameInput whose number repeats) is
     * damage, not a second step of the same frame: stop mode ends there
     * naming it; skip mode drops the copy and keeps every frame once. */
    seq_t q;
    tl_config_t cfg;
    layout_t lay;
    uint8_t *buf, *dup;
    size_t len, dup_len, head, copy;
    tl_log_reader_opts_t opts;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    uint32_t got = 0, last = 0;
    int rc;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 5, 16, 16, 10);
    write_seq(tmp_path("r.mcap"), &q, &cfg, 1);
    buf = read_file(tmp_path("r.mcap"), &len);
    log_layout(buf, len, &q, &lay);
    head = (size_t)lay.chunk_end[1];
    copy = (size_t)(lay.chunk_end[1] - lay.chunk_start[1]);
    dup_len = len + copy;
    dup = (uint8_t *)malloc(dup_len);
    ck_assert_ptr_nonnull(dup);
    memcpy(dup, buf, head);
    memcpy(dup + head, buf + lay.chunk_start[1], copy);
    memcpy(dup + head + copy, buf + head, len - head);

    memset(&opts, 0, sizeof opts);
    opts.on_corrupt = TL_LOG_ON_CORRUPT_STOP;
    ck_assert_int_eq(tl_log_reader_open_mem(&r, dup, dup_len, &opts), TL_OK);
    while ((rc = tl_log_read_frame(r, &lf)) == 1)
        assert_frame_equal(&q.s[got++], &lf);
    ck_assert_int_eq(rc, TL_ERR_CORRUPT);
    ck_assert_uint_eq(got, 2);
    ck_assert_msg(strstr(tl_log_reader_error(r), "numbered 1 after frame 1") != NULL, "'%s'",
                  tl_log_reader_error(r));
    tl_log_reader_close(r);

    opts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
    got = 0;
    ck_assert_int_eq(tl_log_reader_open_mem(&r, dup, dup_len, &opts), TL_OK);
    while ((rc = tl_log_read_frame(r, &lf)) == 1) {
        if (got > 0)
            ck_assert_uint_gt(lf.index, last);
        last = lf.index;
        assert_frame_equal(&q.s[lf.index], &lf);
        got++;
    }
    ck_assert_int_eq(rc, 0);
    ck_assert_uint_eq(got, 5);
    tl_log_reader_status(r, &st);
    ck_assert_uint_ge(st.damage_reports, 1);
    ck_assert_uint_eq(st.frames_corrupt, 0);
    ck_assert(!st.complete);
    tl_log_reader_close(r);
    free(dup);
    free(buf);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_arbitrary_bytes)
{
    /* Random buffers, and random buffers behind a valid magic, never crash
     * the reader or the FrameInput decoder (ASan checks the bounds). */
    uint32_t seed = 777, trial;
    for (trial = 0; trial < 400; trial++) {
        size_t len = rng_next(&seed) % 4096u, i;
        uint8_t *b = (uint8_t *)malloc(len ? len : 1);
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        tl_frame_store_t store;
        tl_frame_t f;
        char msg[256];
        ck_assert_ptr_nonnull(b);
        for (i = 0; i < len; i++)
            b[i] = (uint8_t)rng_next(&seed);
        if (len >= 8 && trial % 2u)
            memcpy(b, TL_MCAP_MAGIC, 8);
        if (tl_log_reader_open_mem(&r, b, len, NULL) == TL_OK)
            while (tl_log_read_frame(r, &lf) == 1)
                ;
        tl_log_reader_close(r);
        memset(&store, 0, sizeof store);
        if (len >= 4) {
            b[0] = 0;
            b[1] = 1;
        }
        (void)tl_msg_decode_frame_input(b, len, &store, &f, msg, sizeof msg);
        tl_frame_store_free(&store);
        free(b);
    }
}
END_TEST

START_TEST(test_frame_input_decoder_bounds)
{
    tl_cdr_writer_t w;
    tl_frame_store_t store;
    tl_frame_t f;
    synth_t s;
    char msg[256];
    size_t cut;
    memset(&w, 0, sizeof w);
    memset(&store, 0, sizeof store);
    synth_frame(&s, 1, 20, 10, 30);
    ck_assert_int_eq(tl_msg_encode_frame_input(&w, &s.f, NULL), TL_OK);
    ck_assert_int_eq(tl_msg_decode_frame_input(w.buf, w.len, &store, &f, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(f.n_points, s.f.n_points);
    /* Every shorter message is refused, naming what is cut. */
    for (cut = 0; cut < w.len; cut++) {
        uint8_t *part = (uint8_t *)malloc(cut ? cut : 1);
        int rc;
        memcpy(part, w.buf, cut);
        rc = tl_msg_decode_frame_input(part, cut, &store, &f, msg, sizeof msg);
        ck_assert_msg(rc == TL_ERR_CORRUPT, "cut %zu gave %d", cut, rc);
        ck_assert_ptr_nonnull(strstr(msg, "FrameInput"));
        free(part);
    }
    /* Image beyond this build's capacity: refused before any allocation. */
    w.buf[4 + 8] = 0xff;
    w.buf[4 + 9] = 0xff;
    ck_assert_int_eq(tl_msg_decode_frame_input(w.buf, w.len, &store, &f, msg, sizeof msg),
                     TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_IMAGE_W"));
    /* Image size that disagrees with the bytes present. */
    w.buf[4 + 8] = 21;
    w.buf[4 + 9] = 0;
    ck_assert_int_eq(tl_msg_decode_frame_input(w.buf, w.len, &store, &f, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "image_data"));
    tl_frame_store_free(&store);
    tl_cdr_writer_free(&w);
    synth_free(&s);
}
END_TEST

LOG_SUITE("log damage", test_truncation_every_byte, test_byte_flips, test_multi_flips_never_lie,
          test_crash_leaves_readable_log, test_corrupt_chunk_stop_and_skip,
          test_repeated_frame_refused, test_arbitrary_bytes,
          test_frame_input_decoder_bounds)
