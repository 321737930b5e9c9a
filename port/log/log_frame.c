/*
 * The certification record: the FrameInput message, the exact tl_frame_t a
 * step consumed. Written in log format 4; read in formats 1 to 4.
 *
 *   format 1, 2: the image as image_rgb8 (raw), the points as FramePoint
 *                records (20 bytes each); format 1 has no re-centre
 *   format 3:    the image and the points each with a codec byte: 0 raw
 *                (the same bytes as before), 1 the lossless codecs of
 *                port/codec (codec.h), which hold a 1280 x 720 frame in
 *                about a third of its raw size. The writer codes both and
 *                keeps raw where coding would not be smaller.
 *   format 4:    as 3, the coded image in image stream format 2 (static
 *                Huffman tables) instead of 1 (JPEG-LS): each log format
 *                holds only its own image stream, as its writer wrote.
 *
 * Field order follows the definition in log_schema.c exactly.
 */
#include "log_internal.h"

#include <stdlib.h>
#include <string.h>

#include "travlearn/codec.h"

#define POINT_RAW_SIZE 20u  /* 3 x int32, 2 x uint16, uint8, uint8[3]: no padding */
#define BUMP_CDR_SIZE 4u

enum { CODEC_RAW = 0, CODEC_TRAVLEARN = 1 };

void tl_frame_enc_free(tl_frame_enc_t *e)
{
    if (!e)
        return;
    tl_codec_buf_free(&e->image);
    tl_codec_buf_free(&e->points);
}

static uint32_t load_le(const uint8_t *p, unsigned n)
{
    uint32_t v = 0;
    unsigned i;
    for (i = 0; i < n; i++)
        v |= (uint32_t)p[i] << (8u * i);
    return v;
}

/* The image: coded when that is smaller, else its rows packed. */
static void put_image(tl_cdr_writer_t *w, const tl_image_t *img, tl_frame_enc_t *enc, int *rc)
{
    size_t row = (size_t)img->width * 3u, raw = row * img->height, y;
    uint8_t *dst;
    if (raw > 0 && !enc->raw) {
        *rc = tl_image_encode(img, &enc->image);
        if (*rc != TL_OK)
            return;
        if (enc->image.len < raw) {
            tl_cdr_put_u8(w, CODEC_TRAVLEARN);
            tl_cdr_put_bytes(w, enc->image.data, enc->image.len);
            enc->last_image_bytes = enc->image.len;
            enc->image_coded = 1;
            return;
        }
    }
    tl_cdr_put_u8(w, CODEC_RAW);
    tl_cdr_put_seq_len(w, raw);
    enc->last_image_bytes = raw;
    enc->image_coded = 0;
    if (raw == 0)
        return;
    dst = tl_cdr_put_space(w, raw);
    if (!dst)
        return;
    for (y = 0; y < img->height; y++)
        memcpy(dst + y * row, img->data + y * (size_t)img->stride, row);
}

/* Where the camera is in the world under the frame's pose: the points'
 * rays start there (only a hint for the coder: it need not be exact). */
static void camera_origin(const tl_frame_enc_t *enc, const tl_pose_t *pose, int32_t o[3])
{
    int64_t c = tl_cos_q16(pose->heading), s = tl_sin_q16(pose->heading);
    int64_t f = enc->cam_forward_mm, l = enc->cam_left_mm;
    o[0] = (int32_t)(pose->x_mm + (c * f - s * l) / 65536);
    o[1] = (int32_t)(pose->y_mm + (s * f + c * l) / 65536);
    o[2] = (int32_t)(pose->z_mm + enc->cam_height_mm);
}

static void put_points(tl_cdr_writer_t *w, const tl_frame_t *f, tl_frame_enc_t *enc, int *rc)
{
    const tl_point_t *pts = f->points;
    uint32_t n = f->n_points;
    size_t raw = (size_t)n * POINT_RAW_SIZE, i;
    uint8_t *dst;
    tl_cdr_put_u32(w, n);
    if (n > 0 && !enc->raw) {
        int32_t origin[3];
        if (enc->has_mount)
            camera_origin(enc, &f->pose, origin);
        *rc = tl_points_encode(pts, n, enc->has_mount ? origin : NULL, &enc->points);
        if (*rc != TL_OK)
            return;
        if (enc->points.len < raw) {
            tl_cdr_put_u8(w, CODEC_TRAVLEARN);
            tl_cdr_put_bytes(w, enc->points.data, enc->points.len);
            enc->last_points_bytes = enc->points.len;
            enc->points_coded = 1;
            return;
        }
    }
    tl_cdr_put_u8(w, CODEC_RAW);
    tl_cdr_put_seq_len(w, raw);
    enc->last_points_bytes = raw;
    enc->points_coded = 0;
    if (raw == 0)
        return;
    dst = tl_cdr_put_space(w, raw);
    if (!dst)
        return;
    for (i = 0; i < n; i++) {
        uint8_t *p = dst + i * POINT_RAW_SIZE;
        tl_msg_store_le(p, (uint32_t)pts[i].x_mm, 4);
        tl_msg_store_le(p + 4, (uint32_t)pts[i].y_mm, 4);
        tl_msg_store_le(p + 8, (uint32_t)pts[i].z_mm, 4);
        tl_msg_store_le(p + 12, pts[i].u, 2);
        tl_msg_store_le(p + 14, pts[i].v, 2);
        p[16] = pts[i].label;
        p[17] = pts[i].patch;
        memcpy(p + 18, pts[i].reserved, 2);
    }
}

int tl_msg_encode_frame_input(tl_cdr_writer_t *w, const tl_frame_t *f, tl_frame_enc_t *enc)
{
    tl_frame_enc_t local;
    uint32_t i;
    int rc = TL_OK;
    if (!tl_msg_image_args_ok(&f->image) || (f->n_points && !f->points) || (f->n_bumps && !f->bumps))
        return TL_ERR_NULL;
    if (f->n_points > TL_LOG_MAX_POINTS)
        return TL_ERR_CAPACITY;
    if (!enc) {
        memset(&local, 0, sizeof local);
        enc = &local;
    }
    tl_cdr_writer_begin(w);
    tl_cdr_put_u64(w, f->t_ns);
    tl_cdr_put_u16(w, f->image.width);
    tl_cdr_put_u16(w, f->image.height);
    put_image(w, &f->image, enc, &rc);
    if (rc == TL_OK)
        put_points(w, f, enc, &rc);
    if (rc == TL_OK) {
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
        tl_cdr_put_i32(w, f->recentre_x);
        tl_cdr_put_i32(w, f->recentre_y);
    }
    if (enc == &local)
        tl_frame_enc_free(&local);
    return rc != TL_OK ? rc : tl_cdr_writer_status(w);
}

/* ---- decoder ---------------------------------------------------------------- */

void tl_frame_store_free(tl_frame_store_t *s)
{
    free(s->image);
    free(s->points);
    free(s->bumps);
    memset(s, 0, sizeof *s);
}

static int reserve(void **buf, size_t *cap, size_t n, size_t elem)
{
    void *nb;
    size_t bytes;
    if (n <= *cap)
        return TL_OK;
    if (elem == 0 || n > SIZE_MAX / elem)
        return TL_ERR_NOMEM;
    bytes = n * elem; /* > 0: n > *cap >= 0 (the test says so to the analyzer) */
    nb = bytes ? realloc(*buf, bytes) : NULL;
    if (!nb)
        return TL_ERR_NOMEM;
    *buf = nb;
    *cap = n;
    return TL_OK;
}

static const char what[] = "FrameInput";

/* A codec byte and its data. */
static const uint8_t *get_coded(tl_cdr_reader_t *r, const char *field, uint8_t *codec,
                                uint32_t *n, char *msg, size_t msg_len, int *rc)
{
    const uint8_t *p;
    *codec = tl_cdr_get_u8(r);
    *n = tl_cdr_get_seq_len(r, 1);
    p = tl_cdr_get_raw(r, *n);
    if (r->err || (!p && *n)) {
        *rc = tl_msg_cdr_fail(r, what, field, msg, msg_len);
        return NULL;
    }
    if (*codec != CODEC_RAW && *codec != CODEC_TRAVLEARN) {
        tl_msgf(msg, msg_len, "%s: %s codec %u is unknown to this build (it reads 0 and 1)",
                what, field, (unsigned)*codec);
        *rc = TL_ERR_UNSUPPORTED;
        return NULL;
    }
    *rc = TL_OK;
    return p ? p : (const uint8_t *)"";
}

static void points_from_raw(const uint8_t *p, uint32_t n, tl_point_t *pts)
{
    uint32_t i;
    for (i = 0; i < n; i++, p += POINT_RAW_SIZE) {
        pts[i].x_mm = (int32_t)load_le(p, 4);
        pts[i].y_mm = (int32_t)load_le(p + 4, 4);
        pts[i].z_mm = (int32_t)load_le(p + 8, 4);
        pts[i].u = (uint16_t)load_le(p + 12, 2);
        pts[i].v = (uint16_t)load_le(p + 14, 2);
        pts[i].label = p[16];
        pts[i].patch = p[17];
        memcpy(pts[i].reserved, p + 18, 2);
    }
}

/* Formats 1 and 2: raw image and FramePoint records. */
static int decode_v12_image_points(tl_cdr_reader_t *r, tl_frame_store_t *store, tl_frame_t *out,
                                   char *msg, size_t msg_len)
{
    uint32_t n, expect = (uint32_t)out->image.width * out->image.height * 3u;
    const uint8_t *px;
    int rc;
    n = tl_cdr_get_seq_len(r, 1);
    if (r->err)
        return tl_msg_cdr_fail(r, what, "image_rgb8", msg, msg_len);
    if (n != expect) {
        tl_msgf(msg, msg_len, "%s: image_rgb8 holds %lu bytes, %ux%u RGB8 needs %lu", what,
                (unsigned long)n, (unsigned)out->image.width, (unsigned)out->image.height,
                (unsigned long)expect);
        return TL_ERR_CORRUPT;
    }
    px = tl_cdr_get_raw(r, n);
    if (!px && n)
        return tl_msg_cdr_fail(r, what, "image_rgb8", msg, msg_len);
    store->size.image_bytes = n;
    if (n)
        memcpy(store->image, px, n);
    n = tl_cdr_get_seq_len(r, POINT_RAW_SIZE);
    if (r->err)
        return tl_msg_cdr_fail(r, what, "the point count", msg, msg_len);
    if ((rc = reserve((void **)&store->points, &store->points_cap, n ? n : 1,
                      sizeof(tl_point_t))) != TL_OK) {
        tl_msgf(msg, msg_len, "%s: out of memory for %lu points", what, (unsigned long)n);
        return rc;
    }
    px = tl_cdr_get_raw(r, (size_t)n * POINT_RAW_SIZE);
    if (!px && n)
        return tl_msg_cdr_fail(r, what, "points", msg, msg_len);
    store->size.points_bytes = (uint64_t)n * POINT_RAW_SIZE;
    points_from_raw(px, n, store->points);
    out->n_points = n;
    return TL_OK;
}

/* Formats 3 and 4: each with its codec. */
static int decode_v3_image_points(tl_cdr_reader_t *r, tl_frame_store_t *store, tl_frame_t *out,
                                  int version, char *msg, size_t msg_len)
{
    uint32_t expect = (uint32_t)out->image.width * out->image.height * 3u, len, n;
    const uint8_t *p;
    uint8_t codec;
    int rc;
    p = get_coded(r, "image_data", &codec, &len, msg, msg_len, &rc);
    if (!p)
        return rc;
    store->size.image_bytes = len;
    store->size.image_codec = codec;
    if (codec == CODEC_RAW) {
        if (len != expect) {
            tl_msgf(msg, msg_len, "%s: raw image_data holds %lu bytes, %ux%u RGB8 needs %lu",
                    what, (unsigned long)len, (unsigned)out->image.width,
                    (unsigned)out->image.height, (unsigned long)expect);
            return TL_ERR_CORRUPT;
        }
        if (len)
            memcpy(store->image, p, len);
    } else {
        char why[300];
        const unsigned want = version >= 4 ? 2u : 1u;
        if (len > 0 && p[0] != want) {
            tl_msgf(msg, msg_len, "%s: image_data is image stream format %u, log format %d holds %u",
                    what, (unsigned)p[0], version, want);
            return TL_ERR_CORRUPT;
        }
        rc = tl_image_decode(p, len, out->image.width, out->image.height, store->image, why,
                             sizeof why);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "%s: %s", what, why);
            return rc;
        }
    }
    n = tl_cdr_get_u32(r);
    if (r->err)
        return tl_msg_cdr_fail(r, what, "n_points", msg, msg_len);
    if (n > TL_LOG_MAX_POINTS) {
        tl_msgf(msg, msg_len, "%s: %lu points, more than a log holds (TL_LOG_MAX_POINTS = %lu)",
                what, (unsigned long)n, (unsigned long)TL_LOG_MAX_POINTS);
        return TL_ERR_LIMIT;
    }
    p = get_coded(r, "points_data", &codec, &len, msg, msg_len, &rc);
    if (!p)
        return rc;
    store->size.points_bytes = len;
    store->size.points_codec = codec;
    if (codec == CODEC_RAW && (size_t)len != (size_t)n * POINT_RAW_SIZE) {
        tl_msgf(msg, msg_len, "%s: raw points_data holds %lu bytes, %lu points need %lu", what,
                (unsigned long)len, (unsigned long)n, (unsigned long)n * POINT_RAW_SIZE);
        return TL_ERR_CORRUPT;
    }
    if ((rc = reserve((void **)&store->points, &store->points_cap, n ? n : 1,
                      sizeof(tl_point_t))) != TL_OK) {
        tl_msgf(msg, msg_len, "%s: out of memory for %lu points", what, (unsigned long)n);
        return rc;
    }
    if (codec == CODEC_RAW) {
        points_from_raw(p, n, store->points);
    } else {
        char why[300];
        rc = tl_points_decode(p, len, n, store->points, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "%s: %s", what, why);
            return rc;
        }
    }
    out->n_points = n;
    return TL_OK;
}

int tl_msg_decode_frame_input(const uint8_t *data, size_t len, tl_frame_store_t *store,
                              tl_frame_t *out, char *msg, size_t msg_len)
{
    tl_cdr_reader_t r;
    uint32_t n, i;
    int rc, version = store->format_version ? store->format_version : TL_LOG_FORMAT_VERSION;

    memset(out, 0, sizeof *out);
    memset(&store->size, 0, sizeof store->size);
    if (tl_cdr_reader_init(&r, data, len) != 0)
        return tl_msg_cdr_fail(&r, what, "the encapsulation header", msg, msg_len);
    out->t_ns = tl_cdr_get_u64(&r);
    out->image.width = tl_cdr_get_u16(&r);
    out->image.height = tl_cdr_get_u16(&r);
    if (r.err)
        return tl_msg_cdr_fail(&r, what, "the image size", msg, msg_len);
    if (out->image.width > TL_MAX_IMAGE_W || out->image.height > TL_MAX_IMAGE_H) {
        tl_msgf(msg, msg_len,
                "%s: image %ux%u exceeds this build's capacity TL_MAX_IMAGE_W x "
                "TL_MAX_IMAGE_H = %ux%u",
                what, (unsigned)out->image.width, (unsigned)out->image.height,
                (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_CAPACITY;
    }
    n = (uint32_t)out->image.width * out->image.height * 3u;
    if ((rc = reserve((void **)&store->image, &store->image_cap, n ? n : 1, 1)) != TL_OK) {
        tl_msgf(msg, msg_len, "%s: out of memory for the image", what);
        return rc;
    }
    out->image.stride = (uint32_t)out->image.width * 3u;
    out->image.data = store->image;
    rc = version >= 3 ? decode_v3_image_points(&r, store, out, version, msg, msg_len)
                      : decode_v12_image_points(&r, store, out, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    out->points = store->points;

    out->pose.x_mm = tl_cdr_get_i32(&r);
    out->pose.y_mm = tl_cdr_get_i32(&r);
    out->pose.z_mm = tl_cdr_get_i32(&r);
    out->pose.heading = tl_cdr_get_u16(&r);
    out->pose.reserved = tl_cdr_get_u16(&r);
    if (r.err)
        return tl_msg_cdr_fail(&r, what, "pose", msg, msg_len);

    n = tl_cdr_get_seq_len(&r, BUMP_CDR_SIZE);
    if (r.err)
        return tl_msg_cdr_fail(&r, what, "the bump count", msg, msg_len);
    if ((rc = reserve((void **)&store->bumps, &store->bumps_cap, n ? n : 1,
                      sizeof(tl_bump_t))) != TL_OK) {
        tl_msgf(msg, msg_len, "%s: out of memory for %lu bumps", what, (unsigned long)n);
        return rc;
    }
    for (i = 0; i < n && !r.err; i++) {
        tl_bump_t *b = &store->bumps[i];
        const uint8_t *res;
        b->kind = tl_cdr_get_u8(&r);
        b->side = tl_cdr_get_u8(&r);
        res = tl_cdr_get_raw(&r, sizeof b->reserved);
        if (res)
            memcpy(b->reserved, res, sizeof b->reserved);
    }
    if (r.err)
        return tl_msg_cdr_fail(&r, what, "bumps", msg, msg_len);
    out->bumps = store->bumps;
    out->n_bumps = n;
    if (version != 1) { /* version 1 has no re-centre */
        out->recentre_x = tl_cdr_get_i32(&r);
        out->recentre_y = tl_cdr_get_i32(&r);
        if (r.err)
            return tl_msg_cdr_fail(&r, what, "recentre", msg, msg_len);
    }
    /* Trailing bytes (CDR padding, or fields a later format appends) are
     * ignored like MCAP ignores extra record bytes. */
    return TL_OK;
}
