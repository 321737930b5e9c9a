/*
 * Replay output logs: what the core produced per frame, in standard
 * messages a viewer (Foxglove) shows directly: the cost grid, the
 * classified image, the step's counters and digests.
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The paper's colours: traversable yellow, not traversable magenta. */
static const uint8_t tint_ground[3] = {255, 255, 0};
static const uint8_t tint_obstacle[3] = {255, 0, 255};

void tl_classified_image(const tl_image_t *img, const tl_output_t *out, uint8_t *dst)
{
    size_t row = (size_t)img->width * 3u;
    uint32_t y, cols, rows, win, r, c;

    for (y = 0; y < img->height; y++)
        memcpy(dst + y * row, img->data + y * (size_t)img->stride, row);
    win = out->window;
    cols = out->win_cols;
    rows = out->win_rows;
    if (win == 0 || (uint64_t)cols * rows > TL_MAX_WINDOWS)
        return;
    for (r = 0; r < rows; r++) {
        uint32_t y0 = (uint32_t)out->win_top + r * win;
        for (c = 0; c < cols; c++) {
            const tl_window_t *wd = &out->windows[r * cols + c];
            const uint8_t *tint;
            uint32_t x0 = c * win, yy, xx;
            if (wd->cls == TL_CLASS_GROUND)
                tint = tint_ground;
            else if (wd->cls == TL_CLASS_OBSTACLE)
                tint = tint_obstacle;
            else
                continue; /* unknown: the camera image as it was */
            for (yy = y0; yy < y0 + win && yy < img->height; yy++) {
                uint8_t *p = dst + yy * row + (size_t)x0 * 3u;
                for (xx = x0; xx < x0 + win && xx < img->width; xx++, p += 3) {
                    /* Half camera, half colour: the terrain stays visible. */
                    p[0] = (uint8_t)((p[0] + tint[0] + 1u) / 2u);
                    p[1] = (uint8_t)((p[1] + tint[1] + 1u) / 2u);
                    p[2] = (uint8_t)((p[2] + tint[2] + 1u) / 2u);
                }
            }
        }
    }
}

enum { OC_COSTMAP, OC_CLASSIFIED, OC_STATS, OC_DIGEST, OC_COUNT };

struct tl_log_outputs {
    tl_mcap_writer_t *mcap;
    tl_out_t out;               /* the output policy: temporary file + rename */
    tl_cdr_writer_t cdr;
    uint16_t ch[OC_COUNT];
    uint8_t *rgb;
    size_t rgb_cap;
    uint32_t frames;
    int err;
    char msg[512];
};

static int out_fail(tl_log_outputs_t *o, int code, const char *what)
{
    if (!o->err) {
        o->err = code;
        snprintf(o->msg, sizeof o->msg, "%s", what);
        tl_out_msg_target(&o->out, o->msg, sizeof o->msg);
    }
    return o->err;
}

int tl_log_outputs_open(tl_log_outputs_t **out, const char *path, const tl_config_t *cfg,
                        const tl_log_meta_t *meta, char *msg, size_t msg_len)
{
    static const struct {
        tl_schema_id_t schema;
        const char *topic;
    } channels[OC_COUNT] = {
        {TL_SCHEMA_OCCUPANCY_GRID, TL_TOPIC_COSTMAP},
        {TL_SCHEMA_IMAGE, TL_TOPIC_CLASSIFIED},
        {TL_SCHEMA_STEP_STATS, TL_TOPIC_STATS},
        {TL_SCHEMA_STEP_DIGEST, TL_TOPIC_DIGEST},
    };
    tl_mcap_writer_options_t mo;
    tl_log_meta_kv_t kv;
    tl_log_outputs_t *o;
    int rc, i;

    if (!out)
        return TL_ERR_NULL;
    *out = NULL;
    if (!path || !cfg) {
        tl_msgf(msg, msg_len, "tl_log_outputs_open: no path or config");
        return TL_ERR_NULL;
    }
    o = (tl_log_outputs_t *)calloc(1, sizeof *o);
    if (!o) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
        return TL_ERR_NOMEM;
    }
    tl_mcap_writer_options_default(&mo);
    mo.profile = TL_LOG_PROFILE;
    mo.library = TL_LOG_LIBRARY;
    rc = tl_out_begin(&o->out, path, 0, o->msg, sizeof o->msg);
    if (rc == TL_OK)
        rc = tl_mcap_writer_open(&o->mcap, o->out.path, &mo, o->msg, sizeof o->msg);
    if (rc != TL_MCAP_OK) {
        tl_out_msg_target(&o->out, o->msg, sizeof o->msg);
        tl_msgf(msg, msg_len, "%s", o->msg);
        tl_out_abort(&o->out);
        free(o);
        return rc;
    }
    rc = tl_log_meta_build(&kv, cfg, meta ? meta->source : NULL, TL_META_KIND_REPLAY_OUTPUT);
    if (rc == TL_OK) {
        rc = tl_mcap_writer_write_metadata(o->mcap, TL_LOG_META_NAME, kv.kv, kv.n);
        tl_log_meta_free(&kv);
    }
    for (i = 0; i < OC_COUNT && rc == TL_OK; i++)
        rc = tl_log_add_channel(o->mcap, channels[i].schema, channels[i].topic, &o->ch[i]);
    if (rc != TL_OK) {
        const char *m = tl_mcap_writer_errmsg(o->mcap);
        tl_msgf(msg, msg_len, "%s: %s", path, m[0] ? m : tl_log_strerror(rc));
        tl_out_msg_target(&o->out, msg, msg_len);
        tl_mcap_writer_free(o->mcap);
        tl_out_abort(&o->out);
        free(o);
        return rc;
    }
    *out = o;
    return TL_OK;
}

int tl_log_outputs_write(tl_log_outputs_t *o, const tl_image_t *image, const tl_output_t *out,
                         const tl_step_digest_t *digest)
{
    tl_image_t view;
    size_t n;
    uint64_t t;
    uint32_t seq;
    int rc;

    if (!o || !image || !out || !digest)
        return TL_ERR_NULL;
    if (o->err)
        return o->err;
    if (image->width && image->height &&
        (!image->data || image->stride < (uint32_t)image->width * 3u)) {
        snprintf(o->msg, sizeof o->msg, "frame %lu: bad image view", (unsigned long)out->frame);
        return TL_ERR_STRIDE;
    }
    t = out->t_ns;
    seq = out->frame;

    rc = tl_msg_encode_costmap(&o->cdr, out);
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(o->mcap, o->ch[OC_COSTMAP], seq, t, t, o->cdr.buf,
                                          o->cdr.len);

    n = (size_t)image->width * image->height * 3u;
    if (rc == TL_OK && n > o->rgb_cap) {
        uint8_t *nb = (uint8_t *)realloc(o->rgb, n);
        if (!nb)
            rc = TL_ERR_NOMEM;
        else {
            o->rgb = nb;
            o->rgb_cap = n;
        }
    }
    if (rc == TL_OK) {
        view.width = image->width;
        view.height = image->height;
        view.stride = (uint32_t)image->width * 3u;
        view.data = o->rgb;
        if (n)
            tl_classified_image(image, out, o->rgb);
        rc = tl_msg_encode_image(&o->cdr, t, TL_FRAME_ID_CAMERA, &view);
    }
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(o->mcap, o->ch[OC_CLASSIFIED], seq, t, t, o->cdr.buf,
                                          o->cdr.len);
    if (rc == TL_OK)
        rc = tl_msg_encode_step_stats(&o->cdr, out);
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(o->mcap, o->ch[OC_STATS], seq, t, t, o->cdr.buf,
                                          o->cdr.len);
    if (rc == TL_OK)
        rc = tl_msg_encode_step_digest(&o->cdr, seq, t, digest);
    if (rc == TL_OK)
        rc = tl_mcap_writer_write_message(o->mcap, o->ch[OC_DIGEST], seq, t, t, o->cdr.buf,
                                          o->cdr.len);
    if (rc == TL_OK)
        rc = tl_mcap_writer_flush_chunk(o->mcap);
    if (rc != TL_OK) {
        const char *m = tl_mcap_writer_errmsg(o->mcap);
        return out_fail(o, rc, m[0] ? m : tl_log_strerror(rc));
    }
    o->frames++;
    return TL_OK;
}

int tl_log_outputs_close(tl_log_outputs_t *o, char *msg, size_t msg_len)
{
    int rc;
    tl_msgf(msg, msg_len, "%s", "");
    if (!o)
        return TL_OK;
    rc = o->err;
    if (rc)
        tl_msgf(msg, msg_len, "%s", o->msg);
    if (o->mcap && !rc) {
        rc = tl_mcap_writer_finish(o->mcap);
        if (rc != TL_MCAP_OK) {
            tl_msgf(msg, msg_len, "%s", tl_mcap_writer_errmsg(o->mcap));
            tl_out_msg_target(&o->out, msg, msg_len);
        } else {
            rc = tl_out_commit(&o->out, msg, msg_len);
        }
    }
    /* after a failure nothing is left behind */
    tl_log_outputs_abandon(o);
    return rc;
}

void tl_log_outputs_abandon(tl_log_outputs_t *o)
{
    if (!o)
        return;
    tl_mcap_writer_free(o->mcap);
    tl_out_abort(&o->out);
    tl_cdr_writer_free(&o->cdr);
    free(o->rgb);
    free(o);
}

const char *tl_log_outputs_error(const tl_log_outputs_t *o)
{
    return o ? o->msg : "no output log";
}
