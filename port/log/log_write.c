/*
 * Log writer: a travlearn log is an MCAP file with the "travlearn" metadata
 * first, then the start model set (an Attachment, when the run started
 * from one), then every schema and channel (written outside chunks, so even
 * a file cut after its first chunk is readable), then one chunk per frame.
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CH_FRAME_INPUT, CH_DIGEST, CH_IMAGE, CH_POINTS, CH_POSE, CH_CAN, CH_ATTITUDE, CH_COUNT };

struct tl_log_writer {
    tl_mcap_writer_t *mcap;
    tl_out_t out;               /* the output policy: temporary file + rename */
    int on_port;                /* opened over the caller's I/O port (no file) */
    tl_cdr_writer_t cdr;
    tl_frame_enc_t enc;
    uint16_t ch[CH_COUNT];
    int standard;               /* write the standard copies of image and points too */
    int attitude;               /* the /vehicle/attitude channel exists */
    tl_log_frame_size_t last;
    uint32_t frames;
    int finished;
    int err;                    /* sticky */
    char msg[512];
};

static int fail(tl_log_writer_t *w, int code, const char *fmt, const char *detail)
{
    if (!w->err) {
        w->err = code;
        snprintf(w->msg, sizeof w->msg, fmt, detail);
        tl_out_msg_target(&w->out, w->msg, sizeof w->msg);
    }
    return w->err;
}

/* An MCAP writer error: keep its message. */
static int mcap_fail(tl_log_writer_t *w, int code)
{
    return fail(w, code, "%s", tl_mcap_writer_errmsg(w->mcap));
}

int tl_log_add_channel(tl_mcap_writer_t *w, tl_schema_id_t schema, const char *topic,
                       uint16_t *channel_id)
{
    tl_mcap_kv_t qos;
    char *text;
    size_t len;
    uint16_t sid;
    int rc = tl_schema_text(schema, &text, &len);
    if (rc != TL_OK)
        return rc;
    rc = tl_mcap_writer_add_schema(w, tl_schema_name(schema), "ros2msg", text, len, &sid);
    free(text);
    if (rc != TL_MCAP_OK)
        return rc;
    qos.key = "offered_qos_profiles";
    qos.value = tl_log_qos_yaml;
    return tl_mcap_writer_add_channel(w, sid, topic, "cdr", &qos, 1, channel_id);
}

/* Open over io, or (io NULL) the file at path. */
static int writer_open(tl_log_writer_t **out, const tl_mcap_io_t *io, const char *path,
                       const tl_config_t *cfg, const tl_log_meta_t *meta,
                       const tl_log_writer_opts_t *opts)
{
    static const struct {
        tl_schema_id_t schema;
        const char *topic;
        int standard;
    } channels[CH_COUNT] = {
        {TL_SCHEMA_FRAME_INPUT, TL_TOPIC_FRAME_INPUT, 0},
        {TL_SCHEMA_STEP_DIGEST, TL_TOPIC_DIGEST, 0},
        {TL_SCHEMA_IMAGE, TL_TOPIC_IMAGE, 1},
        {TL_SCHEMA_POINT_CLOUD2, TL_TOPIC_POINTS, 1},
        {TL_SCHEMA_POSE_STAMPED, TL_TOPIC_POSE, 0},
        {TL_SCHEMA_CAN_FRAME, TL_TOPIC_BUMPER_CAN, 0},
        {TL_SCHEMA_VEHICLE_ATTITUDE, TL_TOPIC_ATTITUDE, 2},
    };
    tl_mcap_writer_options_t mo;
    tl_log_meta_kv_t kv;
    tl_log_writer_t *w;
    char err[512];
    int rc, i;

    if (!out)
        return TL_ERR_NULL;
    *out = NULL;
    if (!path || !cfg)
        return TL_ERR_NULL;
    w = (tl_log_writer_t *)calloc(1, sizeof *w);
    if (!w)
        return TL_ERR_NOMEM;
    w->standard = opts && opts->standard_copies;
    w->attitude = opts && opts->attitude;
    w->enc.raw = opts && opts->raw_frames;
    w->enc.has_mount = 1;
    w->enc.cam_forward_mm = cfg->cam_forward_mm;
    w->enc.cam_left_mm = cfg->cam_left_mm;
    w->enc.cam_height_mm = cfg->cam_height_mm;

    tl_mcap_writer_options_default(&mo);
    mo.profile = TL_LOG_PROFILE;
    mo.library = TL_LOG_LIBRARY;
    mo.fsync_each_chunk = opts ? opts->fsync_each_frame != 0 : 0;
    mo.compression = opts ? opts->compression : NULL;
    err[0] = '\0';
    if (io != NULL) {
        /* The caller's port: no file, so no output policy to apply. */
        w->on_port = 1;
        rc = tl_mcap_writer_open_io(&w->mcap, io, path, &mo, err, sizeof err);
    } else {
        rc = tl_out_begin(&w->out, path, opts && opts->in_place ? TL_OUT_IN_PLACE : 0, err,
                          sizeof err);
        if (rc == TL_OK)
            rc = tl_mcap_writer_open(&w->mcap, w->out.path, &mo, err, sizeof err);
    }
    if (rc != TL_MCAP_OK) {
        /* Keep the object so tl_log_writer_error can say why. */
        fail(w, rc, "%s", err);
        *out = w;
        return rc;
    }

    rc = tl_log_meta_build(&kv, cfg, meta, TL_META_KIND_INPUT, err, sizeof err);
    if (rc != TL_OK) {
        fail(w, rc, "%s", rc == TL_ERR_NOMEM ? "out of memory for the log metadata" : err);
    } else {
        rc = tl_mcap_writer_write_metadata(w->mcap, TL_LOG_META_NAME, kv.kv, kv.n);
        tl_log_meta_free(&kv);
        if (rc != TL_MCAP_OK)
            mcap_fail(w, rc);
    }
    /* The start model set right after the metadata that announces it, so a
     * reader has both before the first frame. Times 0: the bytes of a log
     * depend on nothing but what is recorded. */
    if (!w->err && meta && meta->start_models) {
        rc = tl_mcap_writer_write_attachment(w->mcap, TL_LOG_START_MODELS_NAME,
                                             TL_LOG_MODELS_MEDIA_TYPE, 0, 0, meta->start_models,
                                             meta->start_models_len);
        if (rc != TL_MCAP_OK)
            mcap_fail(w, rc);
    }
    for (i = 0; i < CH_COUNT && !w->err; i++) {
        if ((channels[i].standard == 1 && !w->standard) ||
            (channels[i].standard == 2 && !w->attitude))
            continue;
        rc = tl_log_add_channel(w->mcap, channels[i].schema, channels[i].topic, &w->ch[i]);
        if (rc != TL_OK)
            mcap_fail(w, rc);
    }
    *out = w;
    return w->err;
}

int tl_log_writer_open(tl_log_writer_t **out, const char *path, const tl_config_t *cfg,
                       const tl_log_meta_t *meta, const tl_log_writer_opts_t *opts)
{
    return writer_open(out, NULL, path, cfg, meta, opts);
}

int tl_log_writer_open_io(tl_log_writer_t **out, const tl_mcap_io_t *io, const char *name,
                          const tl_config_t *cfg, const tl_log_meta_t *meta,
                          const tl_log_writer_opts_t *opts)
{
    if (out != NULL)
        *out = NULL;
    if (io == NULL)
        return TL_ERR_NULL;
    return writer_open(out, io, name != NULL ? name : "log output", cfg, meta, opts);
}

int tl_log_write_frame(tl_log_writer_t *w, const tl_frame_t *frame, const tl_can_frame_t *can,
                       uint32_t n_can, const tl_step_digest_t *digest)
{
    return tl_log_write_frame_ex(w, frame, can, n_can, digest, NULL);
}

int tl_log_write_frame_ex(tl_log_writer_t *w, const tl_frame_t *frame, const tl_can_frame_t *can,
                          uint32_t n_can, const tl_step_digest_t *digest,
                          const tl_log_attitude_t *att)
{
    const tl_image_t *img;
    uint32_t seq, i;
    uint64_t t, offset;
    int rc;

    if (!w)
        return TL_ERR_NULL;
    if (w->err)
        return w->err;
    if (w->finished) {
        snprintf(w->msg, sizeof w->msg, "tl_log_write_frame: the log is already finished");
        return TL_ERR_STATE;
    }
    /* Refusals of bad arguments are not sticky: the log stays usable. */
    if (!frame || (n_can && !can)) {
        snprintf(w->msg, sizeof w->msg, "tl_log_write_frame: NULL frame or CAN frames");
        return TL_ERR_NULL;
    }
    if (att && !w->attitude) {
        snprintf(w->msg, sizeof w->msg,
                 "tl_log_write_frame_ex: an attitude, but the log was opened without one");
        return TL_ERR_INPUT;
    }
    img = &frame->image;
    if (img->width > TL_MAX_IMAGE_W || img->height > TL_MAX_IMAGE_H) {
        snprintf(w->msg, sizeof w->msg,
                 "frame %lu: image %ux%u exceeds TL_MAX_IMAGE_W x TL_MAX_IMAGE_H = %ux%u",
                 (unsigned long)w->frames, (unsigned)img->width, (unsigned)img->height,
                 (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    if (img->width && img->height && img->stride < (uint32_t)img->width * 3u) {
        snprintf(w->msg, sizeof w->msg, "frame %lu: stride %lu < width * 3",
                 (unsigned long)w->frames, (unsigned long)img->stride);
        return TL_ERR_STRIDE;
    }
    if ((img->width && img->height && !img->data) || (frame->n_points && !frame->points) ||
        (frame->n_bumps && !frame->bumps)) {
        snprintf(w->msg, sizeof w->msg, "frame %lu: NULL image data, points or bumps",
                 (unsigned long)w->frames);
        return TL_ERR_NULL;
    }
    if (frame->n_points > TL_LOG_MAX_POINTS || n_can > TL_LOG_MAX_CAN) {
        snprintf(w->msg, sizeof w->msg,
                 "frame %lu: %lu points and %lu CAN frames, a log frame holds at most %lu "
                 "(TL_LOG_MAX_POINTS) and %lu (TL_LOG_MAX_CAN)",
                 (unsigned long)w->frames, (unsigned long)frame->n_points, (unsigned long)n_can,
                 (unsigned long)TL_LOG_MAX_POINTS, (unsigned long)TL_LOG_MAX_CAN);
        return TL_ERR_INPUT;
    }
    for (i = 0; i < n_can; i++) {
        if (can[i].dlc > 15) {
            snprintf(w->msg, sizeof w->msg, "frame %lu: CAN frame %lu has dlc %u > 15",
                     (unsigned long)w->frames, (unsigned long)i, (unsigned)can[i].dlc);
            return TL_ERR_INPUT;
        }
    }

    seq = w->frames;
    t = frame->t_ns;
    offset = tl_mcap_writer_offset(w->mcap);
    /* The certification record first: a reader finds it at the chunk start. */
    rc = tl_msg_encode_frame_input(&w->cdr, frame, &w->enc);
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_FRAME_INPUT], seq, t, t, w->cdr.buf,
                                          w->cdr.len);
    if (rc == TL_OK && digest) {
        rc = tl_msg_encode_step_digest(&w->cdr, seq, t, digest);
        if (rc == TL_OK)
            rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_DIGEST], seq, t, t, w->cdr.buf,
                                              w->cdr.len);
    }
    if (rc == TL_OK && w->standard) {
        rc = tl_msg_encode_image(&w->cdr, t, TL_FRAME_ID_OPTICAL, img);
        if (rc == TL_OK)
            rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_IMAGE], seq, t, t, w->cdr.buf,
                                              w->cdr.len);
        if (rc == TL_OK)
            rc = tl_msg_encode_points(&w->cdr, t, frame->points, frame->n_points);
        if (rc == TL_OK)
            rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_POINTS], seq, t, t, w->cdr.buf,
                                              w->cdr.len);
    }
    if (rc == TL_OK)
        rc = tl_msg_encode_pose(&w->cdr, t, &frame->pose);
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_POSE], seq, t, t, w->cdr.buf,
                                          w->cdr.len);
    for (i = 0; rc == TL_OK && i < n_can; i++) {
        rc = tl_msg_encode_can(&w->cdr, &can[i]);
        /* log_time is the frame's, so the chunk's time range stays the frame's;
         * the CAN frame's own time is in its header stamp. */
        if (rc == TL_OK)
            rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_CAN], seq, t, can[i].t_ns,
                                              w->cdr.buf, w->cdr.len);
    }
    if (rc == TL_OK && att) {
        rc = tl_msg_encode_attitude(&w->cdr, att);
        if (rc == TL_OK)
            rc = tl_mcap_writer_write_message(w->mcap, w->ch[CH_ATTITUDE], seq, t, att->t_ns,
                                              w->cdr.buf, w->cdr.len);
    }
    if (rc == TL_OK)
        rc = tl_mcap_writer_flush_chunk(w->mcap);
    if (rc != TL_OK) {
        if (tl_mcap_writer_errmsg(w->mcap)[0])
            return mcap_fail(w, rc);
        return fail(w, rc, "encoding a frame: %s", tl_log_strerror(rc));
    }
    w->last.chunk_bytes = tl_mcap_writer_offset(w->mcap) - offset;
    w->last.image_bytes = w->enc.last_image_bytes;
    w->last.points_bytes = w->enc.last_points_bytes;
    w->last.image_codec = w->enc.image_coded;
    w->last.points_codec = w->enc.points_coded;
    w->frames++;
    return TL_OK;
}

int tl_log_writer_finish(tl_log_writer_t *w)
{
    int rc;
    if (!w)
        return TL_ERR_NULL;
    if (w->finished)
        return w->err;
    w->finished = 1;
    if (!w->err) {
        rc = tl_mcap_writer_finish(w->mcap);
        if (rc != TL_MCAP_OK) {
            mcap_fail(w, rc);
        } else if (!w->on_port) {
            char why[512];
            rc = tl_out_commit(&w->out, why, sizeof why);
            if (rc != TL_OK)
                fail(w, rc, "%s", why);
        }
    }
    /* A failed log leaves nothing behind (in place: what a crash leaves). */
    tl_out_abort(&w->out);
    return w->err;
}

int tl_log_writer_close(tl_log_writer_t *w)
{
    int rc;
    if (!w)
        return TL_OK;
    rc = tl_log_writer_finish(w);
    tl_mcap_writer_free(w->mcap);
    tl_out_abort(&w->out);
    tl_cdr_writer_free(&w->cdr);
    tl_frame_enc_free(&w->enc);
    free(w);
    return rc;
}

void tl_log_writer_abandon(tl_log_writer_t *w)
{
    if (!w)
        return;
    tl_mcap_writer_free(w->mcap);
    tl_out_abort(&w->out);
    tl_cdr_writer_free(&w->cdr);
    tl_frame_enc_free(&w->enc);
    free(w);
}

uint32_t tl_log_writer_frames(const tl_log_writer_t *w) { return w ? w->frames : 0; }

void tl_log_writer_last_frame(const tl_log_writer_t *w, tl_log_frame_size_t *size)
{
    if (!size)
        return;
    if (!w) {
        memset(size, 0, sizeof *size);
        return;
    }
    *size = w->last;
}

const char *tl_log_writer_error(const tl_log_writer_t *w)
{
    if (!w)
        return "no log writer (tl_log_writer_open failed: see its return code)";
    return w->msg;
}
