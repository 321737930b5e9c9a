/*
 * Replay output logs: what the core produced per frame, in standard
 * messages a viewer (Foxglove) shows directly and nav2 reads: the TF tree,
 * the camera model, the cost grid (OccupancyGrid and nav2 Costmap), the
 * classified image (tinted, class ids, class colours), the step's counters
 * and digests; and, on request, the inputs' standard messages, so that one
 * file holds the whole run.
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
    uint32_t y;

    for (y = 0; y < img->height; y++)
        memcpy(dst + y * row, img->data + y * (size_t)img->stride, row);
    /* each pixel tinted by the window that scores it (tl_window_at) */
    for (y = 0; y < img->height; y++) {
        uint8_t *p = dst + y * row;
        uint32_t x;
        for (x = 0; x < img->width; x++, p += 3) {
            int32_t i = tl_window_at(out, x, y);
            const uint8_t *tint;
            if (i < 0)
                continue;
            if (out->windows[i].cls == TL_CLASS_GROUND)
                tint = tint_ground;
            else if (out->windows[i].cls == TL_CLASS_OBSTACLE)
                tint = tint_obstacle;
            else
                continue; /* unknown: the camera image as it was */
            /* Half camera, half colour: the terrain stays visible. */
            p[0] = (uint8_t)((p[0] + tint[0] + 1u) / 2u);
            p[1] = (uint8_t)((p[1] + tint[1] + 1u) / 2u);
            p[2] = (uint8_t)((p[2] + tint[2] + 1u) / 2u);
        }
    }
}

/* The channels of an output log, in the order each frame writes them. The
 * last ones (OC_IN_*) only with inputs. */
enum {
    OC_TF_STATIC, OC_TF, OC_CAMERA_INFO, OC_COSTMAP, OC_COSTMAP_RAW, OC_CONFIDENCE,
    OC_CONFIDENCE_RAW, OC_CLASSIFIED,
    OC_CLASS_IDS, OC_CLASS_COLORS, OC_STATS, OC_DIGEST,
    OC_IN_IMAGE, OC_IN_CAMERA_INFO, OC_IN_POINTS, OC_IN_POSE, OC_IN_CAN,
    OC_COUNT
};
#define OC_FIRST_INPUT OC_IN_IMAGE

static const struct {
    tl_schema_id_t schema;
    const char *topic;
} oc_channels[OC_COUNT] = {
    {TL_SCHEMA_TF_MESSAGE, TL_TOPIC_TF_STATIC},
    {TL_SCHEMA_TF_MESSAGE, TL_TOPIC_TF},
    {TL_SCHEMA_CAMERA_INFO, TL_TOPIC_OUT_CAMERA_INFO},
    {TL_SCHEMA_OCCUPANCY_GRID, TL_TOPIC_COSTMAP},
    {TL_SCHEMA_COSTMAP, TL_TOPIC_COSTMAP_RAW},
    {TL_SCHEMA_OCCUPANCY_GRID, TL_TOPIC_CONFIDENCE},
    {TL_SCHEMA_COSTMAP, TL_TOPIC_CONFIDENCE_RAW},
    {TL_SCHEMA_IMAGE, TL_TOPIC_CLASSIFIED},
    {TL_SCHEMA_IMAGE, TL_TOPIC_CLASS_IDS},
    {TL_SCHEMA_IMAGE, TL_TOPIC_CLASS_COLORS},
    {TL_SCHEMA_STEP_STATS, TL_TOPIC_STATS},
    {TL_SCHEMA_STEP_DIGEST, TL_TOPIC_DIGEST},
    {TL_SCHEMA_IMAGE, TL_TOPIC_IMAGE},
    {TL_SCHEMA_CAMERA_INFO, TL_TOPIC_CAMERA_INFO},
    {TL_SCHEMA_POINT_CLOUD2, TL_TOPIC_POINTS},
    {TL_SCHEMA_POSE_STAMPED, TL_TOPIC_POSE},
    {TL_SCHEMA_CAN_FRAME, TL_TOPIC_BUMPER_CAN},
};

struct tl_log_outputs {
    tl_mcap_writer_t *mcap;
    tl_out_t out;               /* the output policy: temporary file + rename */
    tl_cdr_writer_t cdr;
    uint16_t ch[OC_COUNT];
    int n_channels;             /* OC_FIRST_INPUT, or OC_COUNT with inputs */
    tl_config_t cfg;            /* for the mount (/tf_static) and CameraInfo */
    uint8_t *rgb, *ids, *grid;
    size_t rgb_cap, ids_cap, grid_cap;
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
                        const tl_log_meta_t *meta, const tl_log_outputs_opts_t *opts, char *msg,
                        size_t msg_len)
{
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
    o->cfg = *cfg;
    o->n_channels = opts && opts->with_inputs ? OC_COUNT : OC_FIRST_INPUT;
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
    rc = tl_log_meta_build(&kv, cfg, meta, TL_META_KIND_REPLAY_OUTPUT, o->msg, sizeof o->msg);
    if (rc == TL_OK) {
        rc = tl_mcap_writer_write_metadata(o->mcap, TL_LOG_META_NAME, kv.kv, kv.n);
        tl_log_meta_free(&kv);
    }
    for (i = 0; i < o->n_channels && rc == TL_OK; i++)
        rc = tl_log_add_channel(o->mcap, oc_channels[i].schema, oc_channels[i].topic, &o->ch[i]);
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

static int grow(uint8_t **buf, size_t *cap, size_t n)
{
    uint8_t *nb;
    if (n <= *cap)
        return TL_OK;
    nb = (uint8_t *)realloc(*buf, n);
    if (!nb)
        return TL_ERR_NOMEM;
    *buf = nb;
    *cap = n;
    return TL_OK;
}

/* Write the message just encoded (when rc is TL_OK) on channel c. */
static int put(tl_log_outputs_t *o, int rc, int c, uint32_t seq, uint64_t log_t, uint64_t pub_t)
{
    if (rc != TL_OK)
        return rc;
    return tl_mcap_writer_write_message(o->mcap, o->ch[c], seq, log_t, pub_t, o->cdr.buf,
                                        o->cdr.len);
}

/* The inputs as the log writer's standard messages (log_write.c). */
static int write_inputs(tl_log_outputs_t *o, const tl_log_frame_t *in, uint32_t seq, uint64_t t)
{
    const tl_frame_t *f = &in->frame;
    uint32_t i;
    int rc;
    rc = put(o, tl_msg_encode_image(&o->cdr, t, TL_FRAME_ID_OPTICAL, &f->image), OC_IN_IMAGE, seq,
             t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_camera_info(&o->cdr, t, &o->cfg), OC_IN_CAMERA_INFO, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_points(&o->cdr, t, f->points, f->n_points), OC_IN_POINTS, seq,
                 t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_pose(&o->cdr, t, &f->pose), OC_IN_POSE, seq, t, t);
    for (i = 0; rc == TL_OK && i < in->n_can; i++)
        rc = put(o, tl_msg_encode_can(&o->cdr, &in->can[i]), OC_IN_CAN, seq, t, in->can[i].t_ns);
    return rc;
}

int tl_log_outputs_write(tl_log_outputs_t *o, const tl_log_frame_t *in, const tl_output_t *out,
                         const tl_step_digest_t *digest)
{
    const tl_image_t *image;
    tl_image_t view;
    size_t npx;
    uint64_t t;
    uint32_t seq;
    int rc;

    if (!o || !in || !out || !digest)
        return TL_ERR_NULL;
    if (o->err)
        return o->err;
    image = &in->frame.image;
    if (image->width && image->height &&
        (!image->data || image->stride < (uint32_t)image->width * 3u)) {
        snprintf(o->msg, sizeof o->msg, "frame %lu: bad image view", (unsigned long)out->frame);
        return TL_ERR_STRIDE;
    }
    if (in->n_can && !in->can) {
        snprintf(o->msg, sizeof o->msg, "frame %lu: NULL CAN frames", (unsigned long)out->frame);
        return TL_ERR_NULL;
    }
    t = out->t_ns;
    seq = out->frame;

    /* The static transforms once, before anything that needs them. */
    rc = TL_OK;
    if (o->frames == 0)
        rc = put(o, tl_msg_encode_tf_static(&o->cdr, t, &o->cfg), OC_TF_STATIC, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_tf(&o->cdr, t, &in->frame.pose), OC_TF, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_camera_info(&o->cdr, t, &o->cfg), OC_CAMERA_INFO, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_costmap(&o->cdr, out), OC_COSTMAP, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_costmap_raw(&o->cdr, out), OC_COSTMAP_RAW, seq, t, t);
    if (rc == TL_OK && grow(&o->grid, &o->grid_cap, TL_MAP_CELLS) != TL_OK)
        rc = TL_ERR_NOMEM;
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_confidence(&o->cdr, out, o->grid), OC_CONFIDENCE, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_confidence_raw(&o->cdr, out, o->grid), OC_CONFIDENCE_RAW, seq,
                 t, t);

    npx = (size_t)image->width * image->height;
    if (rc == TL_OK && (grow(&o->rgb, &o->rgb_cap, npx * 3u) != TL_OK ||
                        grow(&o->ids, &o->ids_cap, npx) != TL_OK))
        rc = TL_ERR_NOMEM;
    if (rc == TL_OK) {
        view.width = image->width;
        view.height = image->height;
        view.stride = (uint32_t)image->width * 3u;
        view.data = o->rgb;
        if (npx)
            tl_classified_image(image, out, o->rgb);
        rc = put(o, tl_msg_encode_image(&o->cdr, t, TL_FRAME_ID_OPTICAL, &view), OC_CLASSIFIED,
                 seq, t, t);
    }
    if (rc == TL_OK) {
        if (npx)
            tl_class_ids_image(out, image->width, image->height, o->ids);
        rc = put(o,
                 tl_msg_encode_image_packed(&o->cdr, t, TL_FRAME_ID_OPTICAL, image->width,
                                            image->height, "mono8", 1, o->ids),
                 OC_CLASS_IDS, seq, t, t);
    }
    if (rc == TL_OK) {
        if (npx)
            tl_class_colors_image(o->ids, npx, o->rgb);
        rc = put(o,
                 tl_msg_encode_image_packed(&o->cdr, t, TL_FRAME_ID_OPTICAL, image->width,
                                            image->height, "rgb8", 3, o->rgb),
                 OC_CLASS_COLORS, seq, t, t);
    }
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_step_stats(&o->cdr, out), OC_STATS, seq, t, t);
    if (rc == TL_OK)
        rc = put(o, tl_msg_encode_step_digest(&o->cdr, seq, t, digest), OC_DIGEST, seq, t, t);
    if (rc == TL_OK && o->n_channels == OC_COUNT)
        rc = write_inputs(o, in, seq, t);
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
    free(o->ids);
    free(o->grid);
    free(o);
}

const char *tl_log_outputs_error(const tl_log_outputs_t *o)
{
    return o ? o->msg : "no output log";
}
