/*
 * Logs: CDR, schemas, config files, the writer and the reader (round trip,
 * truncation at every byte, byte flips, capacity and config refusals),
 * replay and its outputs.
 *
 * The same program also writes test artefacts on request (not under
 * ctest):
 *   check_log --write-golden DIR   the golden log and its digests
 *                                  (test/golden/README.md)
 *   check_log --write-interop DIR  input.mcap, output.mcap and expect.json
 *                                  for test/interop (test/interop.sh)
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "travlearn/cdr.h"
#include "log_internal.h"
#include "tl_scenario.h"
#include "travlearn/config_file.h"
#include "travlearn/core.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"

/* ------------------------------------------------------------------------ */
/* Helpers                                                                  */
/* ------------------------------------------------------------------------ */

static uint32_t rng_next(uint32_t *s)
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

static void make_tmp_dir(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tmp_dir, sizeof tmp_dir, "%s/tl_check_log_XXXXXX", base && *base ? base : "/tmp");
    ck_assert_ptr_nonnull(mkdtemp(tmp_dir));
}

static void remove_tmp_dir(void)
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
static const char *tmp_path(const char *name)
{
    static char path[4][512];
    static unsigned next;
    char *p = path[next++ % 4u];
    snprintf(p, sizeof path[0], "%s/%s", tmp_dir, name);
    return p;
}

static uint8_t *read_file(const char *path, size_t *len)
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
static void synth_frame(synth_t *s, uint32_t k, uint16_t w, uint16_t h, uint32_t max_points)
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

static void synth_free(synth_t *s)
{
    free(s->rgb);
    free(s->pts);
    memset(s, 0, sizeof *s);
}

static void small_config(tl_config_t *cfg, uint16_t w, uint16_t h)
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

static void seq_make(seq_t *q, uint32_t n, uint16_t w, uint16_t h, uint32_t max_points)
{
    uint32_t k;
    ck_assert_uint_le(n, SEQ_MAX);
    q->n = n;
    for (k = 0; k < n; k++)
        synth_frame(&q->s[k], k, w, h, max_points);
}

static void seq_free(seq_t *q)
{
    uint32_t k;
    for (k = 0; k < q->n; k++)
        synth_free(&q->s[k]);
    q->n = 0;
}

static void write_seq(const char *path, const seq_t *q, const tl_config_t *cfg, int standard)
{
    tl_log_writer_t *w = NULL;
    tl_log_writer_opts_t opts;
    tl_log_meta_t meta;
    uint32_t k;
    int rc;
    memset(&opts, 0, sizeof opts);
    opts.no_standard_messages = !standard;
    meta.source = "check_log synthetic";
    rc = tl_log_writer_open(&w, path, cfg, &meta, &opts);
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

/* Every byte the core would see, compared. */
static void assert_frame_equal(const synth_t *s, const tl_log_frame_t *lf)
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
/* CDR                                                                      */
/* ------------------------------------------------------------------------ */

START_TEST(test_cdr_round_trip)
{
    tl_cdr_writer_t w;
    tl_cdr_reader_t r;
    uint32_t n;
    const char *s;
    const uint8_t *b;
    memset(&w, 0, sizeof w);
    tl_cdr_writer_begin(&w);
    tl_cdr_put_u8(&w, 0xAB);
    tl_cdr_put_u32(&w, 0x11223344u);     /* aligned to 4: 3 pad bytes */
    tl_cdr_put_u8(&w, 1);
    tl_cdr_put_u64(&w, 0x0102030405060708ull); /* aligned to 8 */
    tl_cdr_put_i16(&w, -2);
    tl_cdr_put_string(&w, "rgb8");
    tl_cdr_put_bytes(&w, "xyz", 3);
    tl_cdr_put_f64(&w, -1.5);
    tl_cdr_put_i32(&w, INT32_MIN);
    tl_cdr_put_i64(&w, INT64_MIN);
    tl_cdr_put_bool(&w, 1);
    ck_assert_int_eq(tl_cdr_writer_status(&w), 0);
    /* header 00 01 00 00, u8 at 4, u32 at 8 (4 relative), u8 at 12, u64 at 20 */
    ck_assert_uint_eq(w.buf[0], 0);
    ck_assert_uint_eq(w.buf[1], 1);
    ck_assert_uint_eq(w.buf[4], 0xAB);
    ck_assert_uint_eq(w.buf[8], 0x44);
    ck_assert_uint_eq(w.buf[12], 1);
    ck_assert_uint_eq(w.buf[20], 0x08);
    ck_assert_int_eq(tl_cdr_reader_init(&r, w.buf, w.len), 0);
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 0xAB);
    ck_assert_uint_eq(tl_cdr_get_u32(&r), 0x11223344u);
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 1);
    ck_assert_uint_eq(tl_cdr_get_u64(&r), 0x0102030405060708ull);
    ck_assert_int_eq(tl_cdr_get_i16(&r), -2);
    s = tl_cdr_get_string(&r, &n);
    ck_assert_ptr_nonnull(s);
    ck_assert_uint_eq(n, 4);
    ck_assert_str_eq(s, "rgb8");
    b = tl_cdr_get_bytes(&r, &n);
    ck_assert_uint_eq(n, 3);
    ck_assert(memcmp(b, "xyz", 3) == 0);
    ck_assert(tl_cdr_get_f64(&r) == -1.5);
    ck_assert_int_eq(tl_cdr_get_i32(&r), INT32_MIN);
    ck_assert(tl_cdr_get_i64(&r) == INT64_MIN);
    ck_assert_uint_eq(tl_cdr_get_bool(&r), 1);
    ck_assert_int_eq(tl_cdr_reader_status(&r), 0);
    ck_assert_uint_eq(tl_cdr_remaining(&r), 0);
    /* Reading past the end is an error, and sticky. */
    ck_assert_uint_eq(tl_cdr_get_u8(&r), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
    ck_assert_uint_eq(tl_cdr_get_u32(&r), 0);
    tl_cdr_writer_free(&w);
}
END_TEST

START_TEST(test_cdr_bounds)
{
    static const uint8_t be[] = {0x00, 0x00, 0x00, 0x00, 1, 2, 3, 4};
    static const uint8_t huge_seq[] = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 1, 2};
    static const uint8_t no_nul[] = {0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'a', 'b', 'c'};
    static const uint8_t inner_nul[] = {0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'a', 0, 0};
    static const uint8_t bad_bool[] = {0x00, 0x01, 0x00, 0x00, 2};
    tl_cdr_reader_t r;
    uint32_t n;
    ck_assert_int_eq(tl_cdr_reader_init(&r, be, 3), TL_ERR_CORRUPT);
    ck_assert_int_eq(tl_cdr_reader_init(&r, be, sizeof be), TL_ERR_UNSUPPORTED);
    ck_assert_int_eq(tl_cdr_reader_init(&r, huge_seq, sizeof huge_seq), 0);
    ck_assert_uint_eq(tl_cdr_get_seq_len(&r, 1), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
    ck_assert_int_eq(tl_cdr_reader_init(&r, huge_seq, sizeof huge_seq), 0);
    ck_assert_ptr_null(tl_cdr_get_bytes(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, no_nul, sizeof no_nul), 0);
    ck_assert_ptr_null(tl_cdr_get_string(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, inner_nul, sizeof inner_nul), 0);
    ck_assert_ptr_null(tl_cdr_get_string(&r, &n));
    ck_assert_int_eq(tl_cdr_reader_init(&r, bad_bool, sizeof bad_bool), 0);
    ck_assert_uint_eq(tl_cdr_get_bool(&r), 0);
    ck_assert_int_eq(tl_cdr_reader_status(&r), TL_ERR_CORRUPT);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Schemas                                                                  */
/* ------------------------------------------------------------------------ */

START_TEST(test_schema_texts)
{
    static const char sep[] =
        "\n================================================================================\nMSG: ";
    int id;
    for (id = 0; id < TL_SCHEMA_COUNT; id++) {
        char *text;
        size_t len;
        const char *p;
        ck_assert_int_eq(tl_schema_text((tl_schema_id_t)id, &text, &len), TL_OK);
        ck_assert_uint_eq(strlen(text), len);
        /* The top-level definition comes first, without a delimiter. */
        ck_assert(strncmp(text, "====", 4) != 0);
        ck_assert(strncmp(text, "MSG:", 4) != 0);
        /* Every delimiter: 80 '=' on their own line, then "MSG: pkg/Type",
         * the type as fields name it (as rosbag2 writes it). */
        for (p = strstr(text, "\n="); p; p = strstr(p + 1, "\n=")) {
            const char *type, *nl, *slash;
            ck_assert_msg(strncmp(p, sep, sizeof sep - 1) == 0, "schema %s: bad delimiter",
                          tl_schema_name((tl_schema_id_t)id));
            type = p + sizeof sep - 1;
            nl = strchr(type, '\n');
            slash = strchr(type, '/');
            ck_assert_ptr_nonnull(nl);
            ck_assert_msg(slash && slash < nl && !memchr(slash + 1, '/', (size_t)(nl - slash - 1)),
                          "schema %s: MSG line is not pkg/Type", tl_schema_name((tl_schema_id_t)id));
        }
        free(text);
    }
    /* Dependencies are listed: the image carries Header and Time. */
    {
        char *text;
        size_t len;
        ck_assert_int_eq(tl_schema_text(TL_SCHEMA_IMAGE, &text, &len), TL_OK);
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: std_msgs/Header\n"));
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: builtin_interfaces/Time\n"));
        ck_assert_ptr_nonnull(strstr(text, "uint8[] data"));
        free(text);
        ck_assert_int_eq(tl_schema_text(TL_SCHEMA_FRAME_INPUT, &text, &len), TL_OK);
        ck_assert_ptr_nonnull(strstr(text, "\nMSG: travlearn_msgs/FramePoint\n"));
        ck_assert_ptr_null(strstr(text, "float"));  /* integers only */
        free(text);
    }
    ck_assert_str_eq(tl_schema_name(TL_SCHEMA_OCCUPANCY_GRID), "nav_msgs/msg/OccupancyGrid");
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Config table and config files                                            */
/* ------------------------------------------------------------------------ */

START_TEST(test_config_table_covers_struct)
{
    /* Every byte of tl_config_t is a field in the table or alignment
     * padding: a field missing from the table leaves a gap no padding rule
     * explains (its bytes would never reach logs or config files). */
    uint8_t covered[sizeof(tl_config_t)];
    size_t i, at;
    memset(covered, 0, sizeof covered);
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        size_t size = f->type == TL_CFG_U8 ? 1 : (f->type == TL_CFG_U32 || f->type == TL_CFG_I32) ? 4 : 2;
        size_t b;
        ck_assert_uint_le(f->offset + size, sizeof(tl_config_t));
        if (i > 0)
            ck_assert_msg(f->offset > tl_config_fields[i - 1].offset, "table order: %s", f->name);
        for (b = 0; b < size; b++) {
            ck_assert_msg(!covered[f->offset + b], "field %s overlaps another", f->name);
            covered[f->offset + b] = (uint8_t)(size);
        }
        ck_assert_ptr_eq(tl_config_field_find(f->name), f);
    }
    for (at = 0; at < sizeof covered;) {
        size_t gap = 0, next;
        while (at + gap < sizeof covered && !covered[at + gap])
            gap++;
        next = at + gap;
        if (gap) {
            /* padding is shorter than the next field and ends aligned to it */
            size_t align = next < sizeof covered ? covered[next] : 4;
            ck_assert_msg(gap < align && next % align == 0,
                          "bytes %zu..%zu of tl_config_t are in no table entry", at, next - 1);
        }
        at = next < sizeof covered ? next + covered[next] : next;
    }
    ck_assert_ptr_null(tl_config_field_find("nope"));
}
END_TEST

START_TEST(test_config_file_parse)
{
    static const char good[] =
        "# a study\n"
        "\n"
        "window = 32   # bigger windows\n"
        "  horizon_margin_px=-8\n"
        "cam_pitch = -1820\r\n"
        "min_points = 100";
    tl_config_t cfg, def;
    char msg[256];
    tl_config_default(&def);
    cfg = def;
    ck_assert_int_eq(tl_config_parse(good, strlen(good), "study.cfg", &cfg, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(cfg.window, 32);
    ck_assert_int_eq(cfg.horizon_margin_px, -8);
    ck_assert_uint_eq(cfg.cam_pitch, 65536u - 1820u);
    ck_assert_uint_eq(cfg.min_points, 100);
    ck_assert_uint_eq(cfg.image_width, def.image_width); /* untouched */
}
END_TEST

static void expect_bad_config(const char *text, int code, const char *want)
{
    tl_config_t cfg, before;
    char msg[256];
    tl_config_default(&cfg);
    before = cfg;
    ck_assert_int_eq(tl_config_parse(text, strlen(text), "bad.cfg", &cfg, msg, sizeof msg), code);
    ck_assert_msg(strstr(msg, want) != NULL, "message '%s' lacks '%s'", msg, want);
    ck_assert_msg(memcmp(&cfg, &before, sizeof cfg) == 0, "config changed on error");
}

START_TEST(test_config_file_errors)
{
    expect_bad_config("window = 16\nwindw = 16\n", TL_ERR_INPUT, "bad.cfg:2: unknown key 'windw'");
    expect_bad_config("# c\n\nwindow = big\n", TL_ERR_INPUT, "bad.cfg:3: key 'window': bad value 'big'");
    expect_bad_config("window = 70000\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': bad value '70000'");
    expect_bad_config("min_points = -1\n", TL_ERR_INPUT, "bad.cfg:1: key 'min_points'");
    expect_bad_config("window = 16 16\n", TL_ERR_INPUT, "bad.cfg:1: key 'window'");
    expect_bad_config("window 16\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': expected '='");
    expect_bad_config("window =\n", TL_ERR_INPUT, "bad.cfg:1: key 'window': missing value");
    expect_bad_config("= 3\n", TL_ERR_INPUT, "bad.cfg:1: expected 'key = value'");
    expect_bad_config("window = 16\nwindow = 8\n", TL_ERR_INPUT,
                      "bad.cfg:2: key 'window' is already set on line 1");
    /* Parses, but tl_config_check refuses: the field and its line. */
    expect_bad_config("\nwindow = 3\n", TL_ERR_CONFIG, "bad.cfg:2: key 'window'");
    expect_bad_config("\nwindow = 3\n", TL_ERR_CONFIG, "invalid in field 'window'");
    expect_bad_config("x = 1\0window = 3", TL_ERR_INPUT, "unknown key 'x'");
}
END_TEST

START_TEST(test_config_file_round_trip)
{
    tl_config_t a, b;
    char msg[256];
    size_t i;
    make_tmp_dir();
    tl_config_default(&a);
    a.cam_pitch = TL_DEG(-5);
    a.horizon_margin_px = -3;
    a.label_min_height_mm = 123;
    ck_assert_int_eq(tl_config_file_write(tmp_path("all.cfg"), &a, msg, sizeof msg), TL_OK);
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(tl_config_file_read(tmp_path("all.cfg"), &b, msg, sizeof msg), TL_OK);
    for (i = 0; i < tl_config_field_count; i++)
        ck_assert_int_eq(tl_config_field_get(&a, &tl_config_fields[i]),
                         tl_config_field_get(&b, &tl_config_fields[i]));
    ck_assert_int_eq(tl_config_file_read(tmp_path("missing.cfg"), &b, msg, sizeof msg), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "missing.cfg"));
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Writer and reader                                                        */
/* ------------------------------------------------------------------------ */

START_TEST(test_round_trip)
{
    seq_t q;
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    int standard;
    uint32_t k, i;
    char msg[256];
    make_tmp_dir();
    small_config(&cfg, 37, 21);
    seq_make(&q, 7, 37, 21, 300);
    for (standard = 0; standard <= 1; standard++) {
        write_seq(tmp_path("rt.mcap"), &q, &cfg, standard);
        ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("rt.mcap"), NULL), TL_OK);
        ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_OK);
        ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_OK);
        for (i = 0; i < tl_config_field_count; i++)
            ck_assert_int_eq(tl_config_field_get(tl_log_config(r), &tl_config_fields[i]),
                             tl_config_field_get(&cfg, &tl_config_fields[i]));
        ck_assert_str_eq(tl_log_meta_get(r, "library_version"), TL_VERSION_STRING);
        ck_assert_str_eq(tl_log_meta_get(r, "source"), "check_log synthetic");
        ck_assert_str_eq(tl_log_meta_get(r, "config.image_width"), "37");
        snprintf(msg, sizeof msg, "%d", TL_MAP_SIZE);
        ck_assert_str_eq(tl_log_meta_get(r, "TL_MAP_SIZE"), msg);
        for (k = 0; k < q.n; k++) {
            ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
            ck_assert_uint_eq(lf.index, k);
            assert_frame_equal(&q.s[k], &lf);
        }
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        tl_log_reader_status(r, &st);
        ck_assert_int_eq(st.complete, 1);
        ck_assert_int_eq(st.truncated, 0);
        ck_assert_uint_eq(st.frames_read, q.n);
        ck_assert_uint_eq(st.damage_reports, 0);
        ck_assert_uint_eq(st.first_t_ns, q.s[0].f.t_ns);
        ck_assert_uint_eq(st.last_t_ns, q.s[q.n - 1].f.t_ns);
        /* Channels and their message counts. */
        for (i = 0; i < tl_log_channel_count(r); i++) {
            tl_log_channel_info_t c;
            ck_assert_int_eq(tl_log_channel_get(r, i, &c), TL_OK);
            if (strcmp(c.topic, "/travlearn/frame_input") == 0)
                ck_assert_uint_eq(c.messages, q.n);
            if (strcmp(c.topic, "/camera/image") == 0)
                ck_assert_uint_eq(c.messages, q.n);
        }
        ck_assert_uint_eq(tl_log_channel_count(r), standard ? 6u : 3u);
        tl_log_reader_close(r);
    }
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_writer_refusals)
{
    tl_log_writer_t *w = NULL;
    tl_config_t cfg;
    synth_t s;
    tl_frame_t f;
    tl_can_frame_t can;
    small_config(&cfg, 16, 16);
    make_tmp_dir();
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("ref.mcap"), &cfg, NULL, NULL), TL_OK);
    synth_frame(&s, 0, 16, 16, 5);
    f = s.f;
    f.image.width = TL_MAX_IMAGE_W + 1;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "TL_MAX_IMAGE_W"));
    f = s.f;
    f.image.stride = 10;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_STRIDE);
    f = s.f;
    f.points = NULL;
    f.n_points = 3;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_NULL);
    memset(&can, 0, sizeof can);
    can.dlc = 16;
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, &can, 1, NULL), TL_ERR_INPUT);
    /* Refusals do not poison the writer. */
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, NULL, 0, NULL), TL_OK);
    ck_assert_int_eq(tl_log_writer_finish(w), TL_OK);
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, NULL, 0, NULL), TL_ERR_STATE);
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    /* A directory that does not exist: the error names the path. */
    w = NULL;
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("no/such/dir.mcap"), &cfg, NULL, NULL),
                     TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "no/such/dir.mcap"));
    ck_assert_int_eq(tl_log_writer_close(w), TL_ERR_IO);
    synth_free(&s);
    remove_tmp_dir();
}
END_TEST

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
     * so far is read back; the log is reported as truncated. */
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
    ck_assert_int_eq(tl_msg_encode_frame_input(&w, &s.f), TL_OK);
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
    ck_assert_ptr_nonnull(strstr(msg, "image_rgb8"));
    tl_frame_store_free(&store);
    tl_cdr_writer_free(&w);
    synth_free(&s);
}
END_TEST

/* Write one frame with hand-made metadata (for capacity refusals). */
static void write_with_meta(const char *path, const tl_config_t *cfg, const char *key,
                            const char *value, const char *key2, const char *value2)
{
    tl_mcap_writer_t *mw = NULL;
    tl_mcap_writer_options_t mo;
    tl_log_meta_kv_t kv;
    tl_cdr_writer_t cw;
    uint16_t ch;
    synth_t s;
    size_t i;
    char err[256];
    tl_mcap_writer_options_default(&mo);
    mo.profile = "ros2";
    ck_assert_int_eq(tl_mcap_writer_open(&mw, path, &mo, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_log_meta_build(&kv, cfg, "hand-made", NULL), TL_OK);
    for (i = 0; i < kv.n; i++) {
        if (key && strcmp(kv.kv[i].key, key) == 0)
            kv.kv[i].value = value;
        if (key2 && strcmp(kv.kv[i].key, key2) == 0)
            kv.kv[i].value = value2;
    }
    tl_log_meta_seal(&kv);
    ck_assert_int_eq(tl_mcap_writer_write_metadata(mw, "travlearn", kv.kv, kv.n), TL_MCAP_OK);
    tl_log_meta_free(&kv);
    ck_assert_int_eq(tl_log_add_channel(mw, TL_SCHEMA_FRAME_INPUT, TL_TOPIC_FRAME_INPUT, &ch),
                     TL_OK);
    memset(&cw, 0, sizeof cw);
    synth_frame(&s, 0, cfg->image_width, cfg->image_height, 4);
    ck_assert_int_eq(tl_msg_encode_frame_input(&cw, &s.f), TL_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(mw, ch, 0, s.f.t_ns, s.f.t_ns, cw.buf, cw.len),
                     TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_close(mw), TL_MCAP_OK);
    tl_cdr_writer_free(&cw);
    synth_free(&s);
}

START_TEST(test_capacity_mismatch_refused)
{
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_frame_t lf;
    char msg[1024];
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(out);
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    write_with_meta(tmp_path("cap.mcap"), &cfg, "TL_MAP_SIZE", "100", "TL_MAX_MODELS", "64");
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAP_SIZE is 100 in the log"));
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_MODELS is 64 in the log"));
    ck_assert_ptr_null(strstr(msg, "TL_CELL_MM"));
    ck_assert_ptr_null(strstr(msg, "TL_MAX_IMAGE_W"));
    /* The log is still readable for info. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    tl_log_reader_close(r);
    /* Replay refuses it with the same names. */
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, NULL, NULL, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAP_SIZE"));
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_MODELS"));
    tl_log_reader_close(r);
    /* A capacity missing from the log is named too. */
    write_with_meta(tmp_path("cap2.mcap"), &cfg, "TL_PROJ_SAMPLES", "x", NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap2.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_PROJ_SAMPLES"));
    tl_log_reader_close(r);
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_log_config_invalid_or_damaged)
{
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    char msg[1024];
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    cfg.window = 3; /* below TL_MIN_WINDOW */
    write_with_meta(tmp_path("badcfg.mcap"), &cfg, NULL, NULL, NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("badcfg.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'window'"));
    ck_assert_int_eq(tl_log_replay(r, st, out, NULL, NULL, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'window'"));
    tl_log_reader_close(r);

    small_config(&cfg, 16, 16);
    write_with_meta(tmp_path("badval.mcap"), &cfg, "config.min_points", "7x", NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("badval.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'min_points'"));
    tl_log_reader_close(r);

    /* Metadata changed after sealing (a flipped digit): damage, not a
     * silently different config. */
    {
        uint8_t *buf;
        size_t len, i;
        tl_log_reader_opts_t opts;
        memset(&opts, 0, sizeof opts);
        write_with_meta(tmp_path("ok.mcap"), &cfg, NULL, NULL, NULL, NULL);
        buf = read_file(tmp_path("ok.mcap"), &len);
        for (i = 0; i + 13 < len; i++)
            if (memcmp(buf + i, "config.window", 13) == 0)
                break;
        ck_assert_uint_lt(i + 13, len);
        /* the value follows as a uint32 length and the text "8" */
        ck_assert_uint_eq(buf[i + 13 + 4], '8');
        buf[i + 13 + 4] = '9';
        ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_ERR_CORRUPT);
        ck_assert_ptr_nonnull(strstr(tl_log_reader_error(r), "metadata is damaged"));
        tl_log_reader_close(r);
        opts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
        ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_OK);
        ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
        ck_assert_ptr_nonnull(strstr(msg, "damaged"));
        ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
        tl_log_reader_close(r);
        free(buf);
    }
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_not_a_log)
{
    static const char text[] = "hello, this is not an MCAP file at all";
    tl_log_reader_t *r = NULL;
    ck_assert_int_ne(tl_log_reader_open_mem(&r, text, sizeof text, NULL), TL_OK);
    ck_assert(strlen(tl_log_reader_error(r)) > 0);
    tl_log_reader_close(r);
    ck_assert_int_eq(tl_log_reader_open(&r, "/nonexistent/x.mcap", NULL), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tl_log_reader_error(r), "/nonexistent/x.mcap"));
    tl_log_reader_close(r);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Replay                                                                   */
/* ------------------------------------------------------------------------ */

/* A "live run": step the scenario and log each frame with its digests. */
static void write_scenario_log(const char *path, uint32_t frames, int corrupt_digest_at,
                               int standard)
{
    tl_scn_buffers_t *b = (tl_scn_buffers_t *)malloc(sizeof *b);
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_writer_t *w = NULL;
    tl_log_writer_opts_t opts;
    tl_log_meta_t meta;
    tl_config_t cfg;
    uint32_t k, i;
    ck_assert_ptr_nonnull(b);
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(out);
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(st, &cfg), TL_OK);
    memset(&opts, 0, sizeof opts);
    opts.no_standard_messages = !standard;
    meta.source = "check_log scenario (test/tl_scenario.c)";
    ck_assert_int_eq(tl_log_writer_open(&w, path, &cfg, &meta, &opts), TL_OK);
    for (k = 0; k < frames; k++) {
        tl_frame_t f;
        tl_step_digest_t d;
        tl_can_frame_t can[4];
        tl_scn_frame(k, b, &f);
        ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
        d.output_digest = tl_output_digest(out);
        d.state_digest = tl_state_digest(st);
        d.n_models = tl_model_count(st);
        if ((int)k == corrupt_digest_at)
            d.state_digest ^= 1u;
        /* The raw CAN frames the bumps came from (a made-up bumper ECU). */
        memset(can, 0, sizeof can);
        for (i = 0; i < f.n_bumps && i < 4; i++) {
            can[i].t_ns = f.t_ns - 5000000u;
            can[i].id = 0x300u + f.bumps[i].kind;
            can[i].dlc = 1;
            can[i].data[0] = (uint8_t)(1u << f.bumps[i].side);
        }
        ck_assert_int_eq(tl_log_write_frame(w, &f, can, f.n_bumps, &d), TL_OK);
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    free(b);
    free(st);
    free(out);
}

typedef struct {
    uint32_t calls;
    uint64_t out_digest[32];
} replay_seen_t;

static int count_steps(void *ctx, const tl_log_replay_step_t *s)
{
    replay_seen_t *seen = (replay_seen_t *)ctx;
    ck_assert_uint_eq(s->in->index, seen->calls);
    ck_assert_uint_eq(s->out->frame, seen->calls);
    if (seen->calls < 32)
        seen->out_digest[seen->calls] = s->digest.output_digest;
    seen->calls++;
    return 0;
}

START_TEST(test_replay_verify)
{
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t opts;
    tl_log_replay_result_t res;
    replay_seen_t seen;
    tl_config_t other;
    char msg[1024];
    make_tmp_dir();
    write_scenario_log(tmp_path("scn.mcap"), 10, -1, 1);
    memset(&opts, 0, sizeof opts);
    memset(&seen, 0, sizeof seen);
    opts.verify = 1;
    opts.on_step = count_steps;
    opts.ctx = &seen;
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(res.frames, 10);
    ck_assert_uint_eq(res.frames_verified, 10);
    ck_assert_int_eq(res.mismatch, 0);
    ck_assert_uint_eq(seen.calls, 10);
    ck_assert_uint_gt(res.last.n_models, 0); /* the scenario learns */
    tl_log_reader_close(r);

    /* A log whose frame 4 digest is wrong: stop there, naming it. */
    write_scenario_log(tmp_path("bad.mcap"), 10, 4, 0);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("bad.mcap"), NULL), TL_OK);
    seen.calls = 0;
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_ERR_MISMATCH);
    ck_assert_int_eq(res.mismatch, 1);
    ck_assert_uint_eq(res.mismatch_frame, 4);
    ck_assert_uint_eq(res.frames, 5);
    ck_assert_uint_eq(res.frames_verified, 4);
    ck_assert_ptr_nonnull(strstr(msg, "frame 4:"));
    tl_log_reader_close(r);

    /* Another config: the replay runs, and the digests differ. */
    tl_scn_config(&other);
    other.window = 8;
    opts.config = &other;
    seen.calls = 0;
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_ERR_MISMATCH);
    ck_assert_uint_eq(res.mismatch_frame, 0);
    tl_log_reader_close(r);
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Outputs                                                                  */
/* ------------------------------------------------------------------------ */

START_TEST(test_cost_to_occupancy)
{
    unsigned c;
    ck_assert_int_eq(tl_cost_to_occupancy(0), 0);
    ck_assert_int_eq(tl_cost_to_occupancy(1), 1);
    ck_assert_int_eq(tl_cost_to_occupancy(252), 98);
    ck_assert_int_eq(tl_cost_to_occupancy(253), 99);
    ck_assert_int_eq(tl_cost_to_occupancy(254), 100);
    ck_assert_int_eq(tl_cost_to_occupancy(255), -1);
    for (c = 1; c < 252; c++) {
        ck_assert_int_le(tl_cost_to_occupancy((uint8_t)c), tl_cost_to_occupancy((uint8_t)(c + 1)));
        ck_assert_int_ge(tl_cost_to_occupancy((uint8_t)c), 1);
    }
}
END_TEST

START_TEST(test_classified_image)
{
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    uint8_t src[40 * 20 * 3], dst[40 * 20 * 3];
    tl_image_t img;
    size_t i;
    ck_assert_ptr_nonnull(out);
    for (i = 0; i < sizeof src; i++)
        src[i] = (uint8_t)(i * 13u);
    img.width = 40;
    img.height = 20;
    img.stride = 120;
    img.data = src;
    out->window = 8;
    out->win_cols = 5;
    out->win_rows = 2;
    out->win_top = 4;
    out->windows[0].cls = TL_CLASS_GROUND;   /* x 0..7, y 4..11 */
    out->windows[6].cls = TL_CLASS_OBSTACLE; /* x 8..15, y 12..19 */
    tl_classified_image(&img, out, dst);
    /* above the grid: untouched */
    ck_assert(memcmp(dst, src, 4 * 120) == 0);
    /* ground: half yellow */
    i = (size_t)(5 * 40 + 3) * 3;
    ck_assert_uint_eq(dst[i], (src[i] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 1], (src[i + 1] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 2], (src[i + 2] + 0u + 1u) / 2u);
    /* obstacle: half magenta */
    i = (size_t)(19 * 40 + 15) * 3;
    ck_assert_uint_eq(dst[i], (src[i] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 1], (src[i + 1] + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 2], (src[i + 2] + 255u + 1u) / 2u);
    /* unknown window: untouched */
    i = (size_t)(5 * 40 + 20) * 3;
    ck_assert(memcmp(dst + i, src + i, 3) == 0);
    free(out);
}
END_TEST

/* Replay path -> output log, via the same calls the replay command makes. */
typedef struct {
    tl_log_outputs_t *o;
} outputs_ctx_t;

static int write_outputs(void *ctx, const tl_log_replay_step_t *s)
{
    outputs_ctx_t *c = (outputs_ctx_t *)ctx;
    return tl_log_outputs_write(c->o, &s->in->frame.image, s->out, &s->digest);
}

static void replay_to_outputs(const char *log, const char *outpath)
{
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t opts;
    tl_log_meta_t meta;
    outputs_ctx_t c;
    char msg[1024];
    ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
    meta.source = "check_log";
    ck_assert_int_eq(tl_log_outputs_open(&c.o, outpath, tl_log_config(r), &meta, msg, sizeof msg),
                     TL_OK);
    memset(&opts, 0, sizeof opts);
    opts.on_step = write_outputs;
    opts.ctx = &c;
    {
        int rc = tl_log_replay(r, st, out, &opts, NULL, msg, sizeof msg);
        ck_assert_msg(rc == TL_OK, "replay %s: %d %s", log, rc, msg);
    }
    ck_assert_int_eq(tl_log_outputs_close(c.o, msg, sizeof msg), TL_OK);
    tl_log_reader_close(r);
    free(st);
    free(out);
}

START_TEST(test_outputs_deterministic)
{
    uint8_t *a, *b;
    size_t la, lb;
    make_tmp_dir();
    write_scenario_log(tmp_path("scn.mcap"), 6, -1, 0);
    replay_to_outputs(tmp_path("scn.mcap"), tmp_path("a.mcap"));
    replay_to_outputs(tmp_path("scn.mcap"), tmp_path("b.mcap"));
    a = read_file(tmp_path("a.mcap"), &la);
    b = read_file(tmp_path("b.mcap"), &lb);
    ck_assert_uint_eq(la, lb);
    ck_assert(memcmp(a, b, la) == 0);
    /* An output log is an MCAP file our reader reads (no frames in it). */
    {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        tl_log_status_t s;
        ck_assert_int_eq(tl_log_reader_open_mem(&r, a, la, NULL), TL_OK);
        ck_assert_str_eq(tl_log_meta_get(r, "log_kind"), "replay_output");
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        tl_log_reader_status(r, &s);
        ck_assert(s.complete);
        ck_assert_uint_eq(tl_log_channel_count(r), 4);
        tl_log_reader_close(r);
    }
    free(a);
    free(b);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Artefacts: golden log, interop files                                     */
/* ------------------------------------------------------------------------ */

#define GOLDEN_FRAMES 8

/* test/golden/: the scenario's first frames as a live run would log them
 * (FrameInput, digests, CAN; no standard copies, to keep the file small),
 * and the digests replay prints for it. */
static int write_golden(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, "%s/scenario8.mcap", dir);
    write_scenario_log(path, GOLDEN_FRAMES, -1, 0);
    printf("wrote %s\n", path);
    return 0;
}

static void json_bytes(FILE *fp, const uint8_t *p, size_t n)
{
    size_t i;
    fputc('[', fp);
    for (i = 0; i < n; i++)
        fprintf(fp, "%s%u", i ? "," : "", (unsigned)p[i]);
    fputc(']', fp);
}

/* test/interop: a log with every channel, an output log from hand-made
 * outputs (every cost value, every window class), and what they hold. */
static int write_interop(const char *dir)
{
    char path[512];
    seq_t q;
    tl_config_t cfg;
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    tl_log_outputs_t *o = NULL;
    FILE *fp;
    uint32_t k, i;
    char msg[512];
    const uint16_t w = 48, h = 32;

    small_config(&cfg, w, h);
    seq_make(&q, 3, w, h, 12);
    snprintf(path, sizeof path, "%s/input.mcap", dir);
    write_seq(path, &q, &cfg, 1);
    snprintf(path, sizeof path, "%s/output.mcap", dir);
    ck_assert_int_eq(tl_log_outputs_open(&o, path, &cfg, NULL, msg, sizeof msg), TL_OK);
    snprintf(path, sizeof path, "%s/expect.json", dir);
    fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "{\"map_size\":%u,\"cell_mm\":%u,\"frames\":[", (unsigned)TL_MAP_SIZE,
            (unsigned)TL_CELL_MM);
    for (k = 0; k < q.n; k++) {
        const synth_t *s = &q.s[k];
        uint8_t *packed = (uint8_t *)malloc((size_t)w * h * 3u);
        tl_step_digest_t d = {0x1122334455667788ull + k, 0x99aabbccddeeff00ull - k, (uint16_t)(k + 1)};
        uint32_t y;
        for (y = 0; y < h; y++)
            memcpy(packed + (size_t)y * w * 3u, s->f.image.data + (size_t)y * s->f.image.stride,
                   (size_t)w * 3u);
        fprintf(fp, "%s{\"t_ns\":\"%" PRIu64 "\",\"width\":%u,\"height\":%u,\"rgb\":", k ? "," : "",
                s->f.t_ns, (unsigned)w, (unsigned)h);
        json_bytes(fp, packed, (size_t)w * h * 3u);
        fprintf(fp, ",\"pose\":[%ld,%ld,%ld,%u,%u]", (long)s->f.pose.x_mm, (long)s->f.pose.y_mm,
                (long)s->f.pose.z_mm, (unsigned)s->f.pose.heading, (unsigned)s->f.pose.reserved);
        fprintf(fp, ",\"points\":[");
        for (i = 0; i < s->f.n_points; i++) {
            const tl_point_t *p = &s->f.points[i];
            fprintf(fp, "%s[%ld,%ld,%ld,%u,%u,%u]", i ? "," : "", (long)p->x_mm, (long)p->y_mm,
                    (long)p->z_mm, (unsigned)p->u, (unsigned)p->v, (unsigned)p->label);
        }
        fprintf(fp, "],\"bumps\":[");
        for (i = 0; i < s->f.n_bumps; i++)
            fprintf(fp, "%s[%u,%u]", i ? "," : "", (unsigned)s->f.bumps[i].kind,
                    (unsigned)s->f.bumps[i].side);
        fprintf(fp, "],\"can\":[");
        for (i = 0; i < s->n_can; i++) {
            fprintf(fp, "%s{\"t_ns\":\"%" PRIu64 "\",\"id\":%lu,\"dlc\":%u,\"ext\":%u,\"data\":",
                    i ? "," : "", s->can[i].t_ns, (unsigned long)s->can[i].id,
                    (unsigned)s->can[i].dlc, (unsigned)s->can[i].is_extended);
            json_bytes(fp, s->can[i].data, 8);
            fputc('}', fp);
        }
        fprintf(fp, "]");
        if (s->has_digest)
            fprintf(fp, ",\"digest\":[\"%016" PRIx64 "\",\"%016" PRIx64 "\",%u]",
                    s->digest.output_digest, s->digest.state_digest,
                    (unsigned)s->digest.n_models);

        /* Outputs: every cost value, windows of every class. */
        memset(out, 0, sizeof *out);
        out->frame = k;
        out->t_ns = s->f.t_ns;
        out->origin_x_mm = -20000 + (int32_t)k * 200;
        out->origin_y_mm = -20000 - (int32_t)k * 400;
        for (i = 0; i < TL_MAP_CELLS; i++)
            out->cost[i] = (uint8_t)((i * 7u + k) % 256u);
        out->window = 8;
        out->win_cols = (uint16_t)(w / 8);
        out->win_rows = 3;
        out->win_top = 5;
        for (i = 0; i < (uint32_t)out->win_cols * out->win_rows; i++)
            out->windows[i].cls = (uint8_t)((i + k) % 3u);
        out->n_models = (uint16_t)(10 + k);
        out->models_created = (uint16_t)k;
        out->points_used = 100 + k;
        ck_assert_int_eq(tl_log_outputs_write(o, &s->f.image, out, &d), TL_OK);
        fprintf(fp, ",\"out\":{\"origin\":[%ld,%ld],\"window\":%u,\"win_cols\":%u,\"win_rows\":%u,"
                    "\"win_top\":%u,\"n_models\":%u,\"points_used\":%lu,\"digest\":[\"%016" PRIx64
                    "\",\"%016" PRIx64 "\",%u],\"classes\":",
                (long)out->origin_x_mm, (long)out->origin_y_mm, (unsigned)out->window,
                (unsigned)out->win_cols, (unsigned)out->win_rows, (unsigned)out->win_top,
                (unsigned)out->n_models, (unsigned long)out->points_used, d.output_digest,
                d.state_digest, (unsigned)d.n_models);
        {
            uint8_t cls[TL_MAX_WINDOWS];
            for (i = 0; i < (uint32_t)out->win_cols * out->win_rows; i++)
                cls[i] = out->windows[i].cls;
            json_bytes(fp, cls, (size_t)out->win_cols * out->win_rows);
        }
        fprintf(fp, ",\"cost\":");
        json_bytes(fp, out->cost, TL_MAP_CELLS);
        fprintf(fp, "}}");
        free(packed);
    }
    fprintf(fp, "]}\n");
    ck_assert_int_eq(fclose(fp), 0);
    ck_assert_int_eq(tl_log_outputs_close(o, msg, sizeof msg), TL_OK);
    seq_free(&q);
    free(out);
    printf("wrote %s/{input.mcap,output.mcap,expect.json}\n", dir);
    return 0;
}

START_TEST(test_interop_files)
{
    /* The artefact writers run in every test run too, so they never rot. */
    make_tmp_dir();
    ck_assert_int_eq(write_interop(tmp_dir), 0);
    remove_tmp_dir();
}
END_TEST

/* The artefact writers use ck_assert, so they run as a test of their own. */
static const char *artefact_dir;

START_TEST(test_write_golden) { ck_assert_int_eq(write_golden(artefact_dir), 0); }
END_TEST

START_TEST(test_write_interop) { ck_assert_int_eq(write_interop(artefact_dir), 0); }
END_TEST

static int run_one(const TTest *test)
{
    Suite *s = suite_create("log artefacts");
    TCase *tc = tcase_create("artefacts");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 300);
    _tcase_add_test(tc, test, 0, 0, 0, 1);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_SILENT);
    failed = srunner_ntests_failed(sr);
    if (failed) {
        TestResult **tr = srunner_failures(sr);
        fprintf(stderr, "check_log: %s:%d: %s\n", tr_lfile(tr[0]), tr_lno(tr[0]), tr_msg(tr[0]));
        free(tr);
    }
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

int main(int argc, char **argv)
{
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;

    if (argc == 3 && (strcmp(argv[1], "--write-golden") == 0 ||
                      strcmp(argv[1], "--write-interop") == 0)) {
        artefact_dir = argv[2];
        return run_one(strcmp(argv[1], "--write-golden") == 0 ? test_write_golden
                                                               : test_write_interop);
    }
    if (argc != 1) {
        fprintf(stderr, "usage: check_log [--write-golden DIR | --write-interop DIR]\n");
        return 2;
    }
    s = suite_create("log");
    tc = tcase_create("log");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_cdr_round_trip);
    tcase_add_test(tc, test_cdr_bounds);
    tcase_add_test(tc, test_schema_texts);
    tcase_add_test(tc, test_config_table_covers_struct);
    tcase_add_test(tc, test_config_file_parse);
    tcase_add_test(tc, test_config_file_errors);
    tcase_add_test(tc, test_config_file_round_trip);
    tcase_add_test(tc, test_round_trip);
    tcase_add_test(tc, test_writer_refusals);
    tcase_add_test(tc, test_truncation_every_byte);
    tcase_add_test(tc, test_byte_flips);
    tcase_add_test(tc, test_multi_flips_never_lie);
    tcase_add_test(tc, test_crash_leaves_readable_log);
    tcase_add_test(tc, test_corrupt_chunk_stop_and_skip);
    tcase_add_test(tc, test_arbitrary_bytes);
    tcase_add_test(tc, test_frame_input_decoder_bounds);
    tcase_add_test(tc, test_capacity_mismatch_refused);
    tcase_add_test(tc, test_log_config_invalid_or_damaged);
    tcase_add_test(tc, test_not_a_log);
    tcase_add_test(tc, test_replay_verify);
    tcase_add_test(tc, test_cost_to_occupancy);
    tcase_add_test(tc, test_classified_image);
    tcase_add_test(tc, test_outputs_deterministic);
    tcase_add_test(tc, test_interop_files);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
