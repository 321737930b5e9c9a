/*
 * Log formats: format 4 (this build's) stores each input once, coded
 * losslessly where that is smaller; logs of formats 1 and 2 (raw image and
 * FramePoint records) and 3 (the image in JPEG-LS) are still read, and
 * each format holds only its own image stream; a later format is refused
 * by name;
 * the writer's options (raw frames, standard copies, zstd chunks) all read
 * back the same frames; the sizes the writer and reader report agree.
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"

/* A smooth image and a depth-image grid of points, as a camera and a range
 * sensor give them (random test frames do not compress). */
static void camera_like(synth_t *s, uint32_t k, uint16_t w, uint16_t h)
{
    uint32_t x, y, i = 0, seed = 77u + k;
    synth_frame(s, k, w, h, 0);
    s->f.image.stride = (uint32_t)w * 3u;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            uint8_t *p = s->rgb + (size_t)y * w * 3u + (size_t)x * 3u;
            p[0] = (uint8_t)(60u + x / 3u + (rng_next(&seed) & 3u));
            p[1] = (uint8_t)(90u + y / 2u + (rng_next(&seed) & 3u));
            p[2] = (uint8_t)(40u + (x + y) / 4u);
        }
    free(s->pts);
    s->pts = (tl_point_t *)calloc((size_t)w * h, sizeof(tl_point_t));
    ck_assert_ptr_nonnull(s->pts);
    for (y = h / 2u; y < h; y += 2u)
        for (x = 0; x < w; x += 2u, i++) {
            tl_point_t *p = &s->pts[i];
            p->u = (uint16_t)x;
            p->v = (uint16_t)y;
            p->x_mm = 20000 - (int32_t)y * 50 + (int32_t)k * 100;
            p->y_mm = ((int32_t)x - w / 2) * 30;
            p->z_mm = (int32_t)(rng_next(&seed) % 3u);
            p->label = (uint8_t)(x > w * 3u / 4u ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND);
        }
    s->f.points = s->pts;
    s->f.n_points = i;
}

static uint64_t file_size(const char *path)
{
    size_t len;
    uint8_t *b = read_file(path, &len);
    free(b);
    return len;
}

static void read_back(const char *path, const seq_t *q, uint64_t *sum_chunks)
{
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    uint32_t k;
    ck_assert_int_eq(tl_log_reader_open(&r, path, NULL), TL_OK);
    *sum_chunks = 0;
    for (k = 0; k < q->n; k++) {
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
        assert_frame_equal(&q->s[k], &lf);
        *sum_chunks += lf.size.chunk_bytes;
    }
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
    tl_log_reader_close(r);
}

/* The writer's options: every one reads back the same frames. Coded is
 * much smaller than raw; standard copies add the raw size again. */
START_TEST(test_writer_options)
{
    const uint16_t w = 96, h = 64;
    tl_log_writer_opts_t o;
    tl_config_t cfg;
    seq_t q;
    uint64_t coded, raw, copies, zstd, sum;
    uint32_t k;
    make_tmp_dir();
    small_config(&cfg, w, h);
    q.n = 4;
    for (k = 0; k < q.n; k++)
        camera_like(&q.s[k], k, w, h);
    memset(&o, 0, sizeof o);
    write_seq_opts(tmp_path("coded.mcap"), &q, &cfg, &o);
    read_back(tmp_path("coded.mcap"), &q, &sum);
    coded = file_size(tmp_path("coded.mcap"));
    ck_assert_uint_lt(sum, coded);
    o.raw_frames = 1;
    write_seq_opts(tmp_path("raw.mcap"), &q, &cfg, &o);
    read_back(tmp_path("raw.mcap"), &q, &sum);
    raw = file_size(tmp_path("raw.mcap"));
    o.raw_frames = 0;
    o.standard_copies = 1;
    write_seq_opts(tmp_path("copies.mcap"), &q, &cfg, &o);
    read_back(tmp_path("copies.mcap"), &q, &sum);
    copies = file_size(tmp_path("copies.mcap"));
    ck_assert_msg(coded * 2u < raw, "coded %llu, raw %llu", (unsigned long long)coded,
                  (unsigned long long)raw);
    ck_assert_uint_gt(copies, coded + (uint64_t)q.n * w * h * 3u);
    if (tl_mcap_compression_supported("zstd")) {
        o.standard_copies = 0;
        o.compression = "zstd";
        write_seq_opts(tmp_path("zstd.mcap"), &q, &cfg, &o);
        read_back(tmp_path("zstd.mcap"), &q, &sum);
        zstd = file_size(tmp_path("zstd.mcap"));
        ck_assert_uint_gt(zstd, 0);
    }
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

/* The writer's size report is what the reader finds. */
START_TEST(test_sizes_reported)
{
    const uint16_t w = 64, h = 48;
    tl_log_writer_t *lw = NULL;
    tl_log_reader_t *r = NULL;
    tl_log_frame_size_t sz;
    tl_log_frame_t lf;
    tl_config_t cfg;
    synth_t s;
    make_tmp_dir();
    small_config(&cfg, w, h);
    camera_like(&s, 0, w, h);
    ck_assert_int_eq(tl_log_writer_open(&lw, tmp_path("one.mcap"), &cfg, NULL, NULL), TL_OK);
    tl_log_writer_last_frame(lw, &sz);
    ck_assert_uint_eq(sz.chunk_bytes, 0);
    ck_assert_int_eq(tl_log_write_frame(lw, &s.f, NULL, 0, NULL), TL_OK);
    tl_log_writer_last_frame(lw, &sz);
    ck_assert_int_eq(tl_log_writer_close(lw), TL_OK);
    ck_assert_uint_eq(sz.image_codec, 1);
    ck_assert_uint_eq(sz.points_codec, 1);
    ck_assert_uint_lt(sz.image_bytes, (uint64_t)w * h * 3u);
    ck_assert_uint_lt(sz.points_bytes, (uint64_t)s.f.n_points * 20u);
    ck_assert_uint_gt(sz.chunk_bytes, sz.image_bytes + sz.points_bytes);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("one.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    ck_assert_uint_eq(lf.size.image_bytes, sz.image_bytes);
    ck_assert_uint_eq(lf.size.points_bytes, sz.points_bytes);
    ck_assert_uint_eq(lf.size.image_codec, 1);
    /* the Chunk record; the writer's count also has the message indexes */
    ck_assert_uint_le(lf.size.chunk_bytes, sz.chunk_bytes);
    ck_assert_uint_gt(lf.size.chunk_bytes, sz.image_bytes + sz.points_bytes);
    tl_log_reader_close(r);
    synth_free(&s);
    remove_tmp_dir();
}
END_TEST

/* A log as formats 1 to 3 wrote it: metadata with that version, the
 * FrameInput channel, legacy FrameInputs. */
static void write_legacy(const char *path, const seq_t *q, const tl_config_t *cfg, int version)
{
    tl_mcap_writer_t *mw;
    tl_cdr_writer_t cw;
    char ver[12];
    uint16_t ch;
    uint32_t k;
    snprintf(ver, sizeof ver, "%d", version);
    mw = open_hand_made(path, cfg, "log_format_version", ver, NULL, NULL, &ch);
    memset(&cw, 0, sizeof cw);
    for (k = 0; k < q->n; k++) {
        encode_frame_input_legacy(&cw, &q->s[k].f, version);
        ck_assert_int_eq(tl_mcap_writer_write_message(mw, ch, k, q->s[k].f.t_ns, q->s[k].f.t_ns,
                                                      cw.buf, cw.len),
                         TL_MCAP_OK);
        ck_assert_int_eq(tl_mcap_writer_flush_chunk(mw), TL_MCAP_OK);
    }
    ck_assert_int_eq(tl_mcap_writer_close(mw), TL_MCAP_OK);
    tl_cdr_writer_free(&cw);
}

START_TEST(test_reads_formats_1_to_3)
{
    const uint16_t w = 40, h = 30;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_config_t cfg;
    seq_t q;
    uint32_t k;
    int version;
    make_tmp_dir();
    small_config(&cfg, w, h);
    seq_make(&q, 5, w, h, 25);
    for (version = 1; version <= 3; version++) {
        write_legacy(tmp_path("old.mcap"), &q, &cfg, version);
        ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("old.mcap"), NULL), TL_OK);
        for (k = 0; k < q.n; k++) {
            synth_t expect = q.s[k];
            ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
            if (version == 1) {
                /* format 1 has no re-centre: the frame reads as none */
                expect.f.recentre_x = 0;
                expect.f.recentre_y = 0;
            }
            expect.n_can = 0;
            expect.has_digest = 0;
            assert_frame_equal(&expect, &lf);
            ck_assert_int_eq(lf.frame.recentre_x, version == 1 ? 0 : q.s[k].f.recentre_x);
            ck_assert_uint_eq(lf.size.image_codec, version == 3);
            if (version < 3)
                ck_assert_uint_eq(lf.size.image_bytes, (uint64_t)w * h * 3u);
        }
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        tl_log_reader_close(r);
    }
    /* a later format is refused by name */
    write_legacy(tmp_path("new.mcap"), &q, &cfg, TL_LOG_FORMAT_VERSION + 1);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("new.mcap"), NULL), TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(tl_log_reader_error(r), "reads versions 1 to 4"));
    tl_log_reader_close(r);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

/* A damaged coded image inside a sound chunk (as a writer bug would make
 * it) is a damaged frame, named as such, not a crash or a wrong frame. */
START_TEST(test_bad_coded_image)
{
    const uint16_t w = 48, h = 32;
    tl_cdr_writer_t cw;
    tl_frame_store_t store;
    tl_frame_t f;
    synth_t s;
    char msg[512];
    size_t i, found = 0;
    memset(&cw, 0, sizeof cw);
    memset(&store, 0, sizeof store);
    camera_like(&s, 0, w, h);
    ck_assert_int_eq(tl_msg_encode_frame_input(&cw, &s.f, NULL), TL_OK);
    /* after t_ns (8), the size (4) and the image codec (1): the data's
     * length and the codec's own format byte, 2 */
    ck_assert_uint_eq(cw.buf[4 + 12], 1);
    ck_assert_uint_eq(cw.buf[4 + 13 + 3 + 4], 2);
    for (i = 4 + 13 + 3 + 4 + 40; i < 4 + 13 + 3 + 4 + 60; i++) {
        cw.buf[i] ^= 0x5Au;
        if (tl_msg_decode_frame_input(cw.buf, cw.len, &store, &f, msg, sizeof msg) != TL_OK) {
            ck_assert_ptr_nonnull(strstr(msg, "FrameInput: image: "));
            ck_assert_ptr_nonnull(strstr(msg, "damaged"));
            found++;
        }
        cw.buf[i] ^= 0x5Au;
    }
    ck_assert_uint_gt(found, 0);
    /* a format 3 image stream in a format 4 log: not what its writer wrote */
    cw.buf[4 + 13 + 3 + 4] = 1;
    ck_assert_int_eq(tl_msg_decode_frame_input(cw.buf, cw.len, &store, &f, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "image stream format 1, log format 4 holds 2"));
    cw.buf[4 + 13 + 3 + 4] = 2;
    cw.buf[4 + 12] = 7;
    ck_assert_int_eq(tl_msg_decode_frame_input(cw.buf, cw.len, &store, &f, msg, sizeof msg),
                     TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "image_data codec 7"));
    tl_frame_store_free(&store);
    tl_cdr_writer_free(&cw);
    synth_free(&s);
}
END_TEST

LOG_SUITE("log formats", test_writer_options, test_sizes_reported, test_reads_formats_1_to_3,
          test_bad_coded_image)
