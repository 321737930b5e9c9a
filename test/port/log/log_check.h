/*
 * What the log suites (check_log_*.c) share: a scratch directory, reading
 * a file whole, synthetic frames and sequences of them (every field
 * exercised), writing them as a log, comparing a frame read back, and the
 * runner. The includer defines _POSIX_C_SOURCE 200809L (mkdtemp) before
 * any system header.
 */
#ifndef TL_LOG_CHECK_H
#define TL_LOG_CHECK_H

#include <check.h>
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "log_internal.h"
#include "tl_check.h"
#include "travlearn/cdr.h"
#include "travlearn/codec.h"
#include "travlearn/config_file.h"
#include "travlearn/core.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"

static inline uint32_t rng_next(uint32_t *s)
{
    /* xorshift32: a seeded, portable stream of test data */
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

static char tmp_dir[256];

static inline void make_tmp_dir(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tmp_dir, sizeof tmp_dir, "%s/tl_check_log_XXXXXX", base && *base ? base : "/tmp");
    ck_assert_ptr_nonnull(mkdtemp(tmp_dir));
}

static inline void remove_tmp_dir(void)
{
    char cmd[320];
    if (!tmp_dir[0])
        return;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp_dir);
    if (system(cmd) != 0)
        fprintf(stderr, "check_log: could not remove %s\n", tmp_dir);
    tmp_dir[0] = '\0';
}

/* A few rotating buffers, so two paths can be arguments of one call. */
static inline const char *tmp_path(const char *name)
{
    static char path[4][512];
    static unsigned next;
    char *p = path[next++ % 4u];
    snprintf(p, sizeof path[0], "%s/%s", tmp_dir, name);
    return p;
}

static inline uint8_t *read_file(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    uint8_t *buf;
    long n;
    ck_assert_msg(fp != NULL, "cannot open %s: %s", path, strerror(errno));
    ck_assert_int_eq(fseek(fp, 0, SEEK_END), 0);
    n = ftell(fp);
    ck_assert_int_ge(n, 0);
    ck_assert_int_eq(fseek(fp, 0, SEEK_SET), 0);
    buf = (uint8_t *)malloc((size_t)n + 1);
    ck_assert_ptr_nonnull(buf);
    ck_assert_uint_eq(fread(buf, 1, (size_t)n, fp), (size_t)n);
    fclose(fp);
    *len = (size_t)n;
    return buf;
}

/* A frame with its own storage. */
typedef struct {
    tl_frame_t f;
    uint8_t *rgb;
    tl_point_t *pts;
    tl_bump_t bumps[4];
    tl_can_frame_t can[3];
    uint32_t n_can;
    tl_step_digest_t digest;
    int has_digest;
} synth_t;

/* Frame k of a random but seeded sequence: odd sizes, padded strides,
 * negative coordinates, reserved bytes set, bumps and CAN frames now and
 * then, every field exercised. */
static inline void synth_frame(synth_t *s, uint32_t k, uint16_t w, uint16_t h,
                               uint32_t max_points)
{
    uint32_t seed = 0x9e3779b9u ^ (k * 2654435761u), i, stride = (uint32_t)w * 3u + (k % 3u);
    memset(s, 0, sizeof *s);
    s->rgb = (uint8_t *)malloc((size_t)stride * h + 1);
    s->pts = (tl_point_t *)malloc((max_points + 1) * sizeof(tl_point_t));
    ck_assert_ptr_nonnull(s->rgb);
    ck_assert_ptr_nonnull(s->pts);
    for (i = 0; i < stride * h; i++)
        s->rgb[i] = (uint8_t)rng_next(&seed);
    s->f.t_ns = 1700000000000000000ull + (uint64_t)k * 100000007ull;
    s->f.image.width = w;
    s->f.image.height = h;
    s->f.image.stride = stride;
    s->f.image.data = s->rgb;
    s->f.n_points = max_points ? rng_next(&seed) % (max_points + 1) : 0;
    for (i = 0; i < s->f.n_points; i++) {
        tl_point_t *p = &s->pts[i];
        p->x_mm = (int32_t)(rng_next(&seed) % 200001u) - 100000;
        p->y_mm = (int32_t)(rng_next(&seed) % 200001u) - 100000;
        p->z_mm = (int32_t)(rng_next(&seed) % 4001u) - 2000;
        p->u = (uint16_t)(rng_next(&seed) % (w + 10u));
        p->v = (uint16_t)(rng_next(&seed) % (h + 10u));
        p->label = (uint8_t)(rng_next(&seed) % 3u);
        p->patch = (uint8_t)(rng_next(&seed) % 9u);
        p->reserved[0] = (uint8_t)(k == 1 ? 7 : 0);
    }
    s->f.points = s->pts;
    s->f.pose.x_mm = (int32_t)(rng_next(&seed) % 2000001u) - 1000000;
    s->f.pose.y_mm = -(int32_t)(rng_next(&seed) % 1000u);
    s->f.pose.z_mm = (int32_t)(rng_next(&seed) % 100u);
    s->f.pose.heading = (uint16_t)rng_next(&seed);
    s->f.pose.reserved = (uint16_t)(k == 2 ? 0xBEEF : 0);
    if (k % 3u == 1u) {
        s->bumps[0].kind = TL_BUMP_PHYSICAL;
        s->bumps[0].side = (uint8_t)(k % 3u);
        s->bumps[1].kind = TL_BUMP_IR;
        s->bumps[1].side = TL_SIDE_RIGHT;
        s->bumps[1].reserved[1] = 9;
        s->f.bumps = s->bumps;
        s->f.n_bumps = 2;
        s->n_can = 2;
        for (i = 0; i < s->n_can; i++) {
            s->can[i].t_ns = s->f.t_ns - 1000u * (i + 1u);
            s->can[i].id = 0x18FF0000u + i;
            s->can[i].is_extended = 1;
            s->can[i].dlc = (uint8_t)(8 - i);
            s->can[i].data[0] = (uint8_t)k;
            s->can[i].data[7] = (uint8_t)(0xA0 + i);
        }
    }
    s->has_digest = k % 4u != 3u;
    s->digest.output_digest = 0x0123456789abcdefull ^ k;
    s->digest.state_digest = 0xfedcba9876543210ull + k;
    s->digest.n_models = (uint16_t)(k * 3u);
}

static inline void synth_free(synth_t *s)
{
    free(s->rgb);
    free(s->pts);
    memset(s, 0, sizeof *s);
}

static inline void small_config(tl_config_t *cfg, uint16_t w, uint16_t h)
{
    tl_config_default(cfg);
    cfg->image_width = w;
    cfg->image_height = h;
    cfg->window = 8;
    cfg->cx_milli = w * 500;
    cfg->cy_milli = h * 500;
}

#define SEQ_MAX 16

typedef struct {
    synth_t s[SEQ_MAX];
    uint32_t n;
} seq_t;

static inline void seq_make(seq_t *q, uint32_t n, uint16_t w, uint16_t h,
                            uint32_t max_points)
{
    uint32_t k;
    ck_assert_uint_le(n, SEQ_MAX);
    q->n = n;
    for (k = 0; k < n; k++)
        synth_frame(&q->s[k], k, w, h, max_points);
}

static inline void seq_free(seq_t *q)
{
    uint32_t k;
    for (k = 0; k < q->n; k++)
        synth_free(&q->s[k]);
    q->n = 0;
}

static inline void write_seq_opts(const char *path, const seq_t *q, const tl_config_t *cfg,
                                  const tl_log_writer_opts_t *opts)
{
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    uint32_t k;
    int rc;
    memset(&meta, 0, sizeof meta);
    meta.source = "check_log synthetic";
    rc = tl_log_writer_open(&w, path, cfg, &meta, opts);
    ck_assert_msg(rc == TL_OK, "open %s: %d %s", path, rc, tl_log_writer_error(w));
    for (k = 0; k < q->n; k++) {
        const synth_t *s = &q->s[k];
        rc = tl_log_write_frame(w, &s->f, s->n_can ? s->can : NULL, s->n_can,
                                s->has_digest ? &s->digest : NULL);
        ck_assert_msg(rc == TL_OK, "frame %u: %d %s", k, rc, tl_log_writer_error(w));
    }
    ck_assert_uint_eq(tl_log_writer_frames(w), q->n);
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
}

static inline void write_seq(const char *path, const seq_t *q, const tl_config_t *cfg,
                             int standard)
{
    tl_log_writer_opts_t opts;
    memset(&opts, 0, sizeof opts);
    opts.standard_copies = standard;
    write_seq_opts(path, q, cfg, &opts);
}

/* Format 3's coded image and points (image stream format 1, JPEG-LS). */
static inline void encode_coded_v3(tl_cdr_writer_t *w, const tl_frame_t *f)
{
    tl_codec_buf_t b;
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_image_encode_format(&f->image, 1u, &b), TL_OK);
    tl_cdr_put_u8(w, 1);
    tl_cdr_put_bytes(w, b.data, b.len);
    tl_cdr_put_u32(w, f->n_points);
    ck_assert_int_eq(tl_points_encode(f->points, f->n_points, NULL, &b), TL_OK);
    tl_cdr_put_u8(w, 1);
    tl_cdr_put_bytes(w, b.data, b.len);
    tl_codec_buf_free(&b);
}

/* A FrameInput as log formats 1 to 3 wrote it (1, 2: image_rgb8,
 * FramePoint records; format 2 ends with the re-centre; 3: both coded, the
 * image in stream format 1): the reader must keep reading them. */
static inline void encode_frame_input_legacy(tl_cdr_writer_t *w, const tl_frame_t *f,
                                             int version)
{
    uint32_t i, y;
    tl_cdr_writer_begin(w);
    tl_cdr_put_u64(w, f->t_ns);
    tl_cdr_put_u16(w, f->image.width);
    tl_cdr_put_u16(w, f->image.height);
    if (version == 3)
        encode_coded_v3(w, f);
    else
        tl_cdr_put_seq_len(w, (size_t)f->image.width * f->image.height * 3u);
    for (y = 0; y < f->image.height && version < 3; y++)
        tl_cdr_put_raw(w, f->image.data + (size_t)y * f->image.stride,
                       (size_t)f->image.width * 3u);
    if (version < 3)
        tl_cdr_put_seq_len(w, f->n_points);
    for (i = 0; i < f->n_points && version < 3; i++) {
        const tl_point_t *p = &f->points[i];
        tl_cdr_put_i32(w, p->x_mm);
        tl_cdr_put_i32(w, p->y_mm);
        tl_cdr_put_i32(w, p->z_mm);
        tl_cdr_put_u16(w, p->u);
        tl_cdr_put_u16(w, p->v);
        tl_cdr_put_u8(w, p->label);
        tl_cdr_put_u8(w, p->patch);
        tl_cdr_put_raw(w, p->reserved, sizeof p->reserved);
    }
    tl_cdr_put_i32(w, f->pose.x_mm);
    tl_cdr_put_i32(w, f->pose.y_mm);
    tl_cdr_put_i32(w, f->pose.z_mm);
    tl_cdr_put_u16(w, f->pose.heading);
    tl_cdr_put_u16(w, f->pose.reserved);
    tl_cdr_put_seq_len(w, f->n_bumps);
    for (i = 0; i < f->n_bumps; i++) {
        tl_cdr_put_u8(w, f->bumps[i].kind);
        tl_cdr_put_u8(w, f->bumps[i].side);
        tl_cdr_put_raw(w, f->bumps[i].reserved, sizeof f->bumps[i].reserved);
    }
    if (version >= 2) {
        tl_cdr_put_i32(w, f->recentre_x);
        tl_cdr_put_i32(w, f->recentre_y);
    }
    ck_assert_int_eq(tl_cdr_writer_status(w), TL_OK);
}

/* A hand-made log up to its frames: cfg's metadata with up to two values
 * replaced (key NULL: none), then the FrameInput channel (*ch). The caller
 * writes the frames and closes the writer. */
static inline tl_mcap_writer_t *open_hand_made(const char *path, const tl_config_t *cfg,
                                               const char *key, const char *value,
                                               const char *key2, const char *value2,
                                               uint16_t *ch)
{
    tl_mcap_writer_t *mw = NULL;
    tl_mcap_writer_options_t mo;
    tl_log_meta_kv_t kv;
    tl_log_meta_t meta;
    size_t i;
    char err[256];
    tl_mcap_writer_options_default(&mo);
    mo.profile = "ros2";
    ck_assert_int_eq(tl_mcap_writer_open(&mw, path, &mo, err, sizeof err), TL_MCAP_OK);
    memset(&meta, 0, sizeof meta);
    meta.source = "hand-made";
    ck_assert_int_eq(tl_log_meta_build(&kv, cfg, &meta, NULL, NULL, 0), TL_OK);
    for (i = 0; i < kv.n; i++) {
        if (key && strcmp(kv.kv[i].key, key) == 0)
            kv.kv[i].value = value;
        if (key2 && strcmp(kv.kv[i].key, key2) == 0)
            kv.kv[i].value = value2;
    }
    tl_log_meta_seal(&kv);
    ck_assert_int_eq(tl_mcap_writer_write_metadata(mw, "travlearn", kv.kv, kv.n), TL_MCAP_OK);
    tl_log_meta_free(&kv);
    ck_assert_int_eq(tl_log_add_channel(mw, TL_SCHEMA_FRAME_INPUT, TL_TOPIC_FRAME_INPUT, ch),
                     TL_OK);
    return mw;
}

/* Every byte the core would see, compared. */
static inline void assert_frame_equal(const synth_t *s, const tl_log_frame_t *lf)
{
    const tl_frame_t *a = &s->f, *b = &lf->frame;
    uint32_t y, i;
    ck_assert_uint_eq(a->t_ns, b->t_ns);
    ck_assert_uint_eq(a->image.width, b->image.width);
    ck_assert_uint_eq(a->image.height, b->image.height);
    ck_assert_uint_eq(b->image.stride, (uint32_t)b->image.width * 3u);
    for (y = 0; y < a->image.height; y++)
        ck_assert_msg(memcmp(a->image.data + (size_t)y * a->image.stride,
                             b->image.data + (size_t)y * b->image.stride,
                             (size_t)a->image.width * 3u) == 0,
                      "frame %u: image row %u differs", lf->index, y);
    ck_assert_uint_eq(a->n_points, b->n_points);
    for (i = 0; i < a->n_points; i++)
        ck_assert_msg(memcmp(&a->points[i], &b->points[i], sizeof(tl_point_t)) == 0,
                      "frame %u: point %u differs", lf->index, i);
    ck_assert_msg(memcmp(&a->pose, &b->pose, sizeof a->pose) == 0, "pose differs");
    ck_assert_uint_eq(a->n_bumps, b->n_bumps);
    for (i = 0; i < a->n_bumps; i++)
        ck_assert(memcmp(&a->bumps[i], &b->bumps[i], sizeof(tl_bump_t)) == 0);
    ck_assert_uint_eq(s->n_can, lf->n_can);
    for (i = 0; i < s->n_can; i++)
        ck_assert_msg(memcmp(&s->can[i], &lf->can[i], sizeof(tl_can_frame_t)) == 0,
                      "frame %u: CAN frame %u differs", lf->index, i);
    ck_assert_int_eq(s->has_digest, lf->has_digest);
    if (s->has_digest) {
        ck_assert_uint_eq(s->digest.output_digest, lf->digest.output_digest);
        ck_assert_uint_eq(s->digest.state_digest, lf->digest.state_digest);
        ck_assert_uint_eq(s->digest.n_models, lf->digest.n_models);
    }
}


/* main() of a suite: the tests in one test case, 300 s each (the damage
 * tests walk every byte of a log, slowly under sanitizers). */
static inline int log_check_run(const char *name, const TTest *const *tests, size_t n)
{
    Suite *s = suite_create(name);
    TCase *tc = tcase_create(name);
    size_t i;
    tcase_set_timeout(tc, 300);
    for (i = 0; i < n; i++)
        _tcase_add_test(tc, tests[i], 0, 0, 0, 1);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}

#define LOG_SUITE(name, ...)                                                   \
    int main(void)                                                             \
    {                                                                          \
        const TTest *tests[] = {__VA_ARGS__};                                  \
        return log_check_run(name, tests, sizeof tests / sizeof tests[0]);     \
    }

#endif /* TL_LOG_CHECK_H */
