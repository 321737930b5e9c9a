/*
 * The bag importer's image passes: the fit pass holds the first paired
 * depth images (or clouds, as sparse depth images) for the ground fit; the
 * last pass holds a colour image until its depth image (or cloud) has been
 * read and a depth image until its last colour image has, and writes each
 * frame (pose, bumps, CAN frames) as soon as both are held.
 */
#include "import_internal.h"

#include <stdlib.h>
#include <string.h>

static int tl_copy_color(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_bag_image_t *im,
                         tl_bag_held_t *h, size_t index)
{
    char why[256];
    uint32_t y, x, row;
    int bgr;
    if (tl_bag_img_class_of(im->encoding) != TL_BAG_IMG_COLOR) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: encoding %s is not rgb8 or bgr8",
                      b->o->bag, ch->topic, (unsigned long)index + 1, im->encoding);
        return TL_ERR_UNSUPPORTED;
    }
    if (tl_bag_image_layout_ok(im, 3, why, sizeof why) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)index + 1, why);
        return TL_ERR_INPUT;
    }
    if (im->width > TL_MAX_IMAGE_W || im->height > TL_MAX_IMAGE_H) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: image is %ux%u, larger than "
                      "TL_MAX_IMAGE_W x TL_MAX_IMAGE_H = %ux%u of this build", b->o->bag,
                      ch->topic, (unsigned long)index + 1, (unsigned)im->width,
                      (unsigned)im->height, (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    row = im->width * 3u;
    memset(&h->img, 0, sizeof h->img);
    h->img.data = (uint8_t *)malloc((size_t)row * im->height);
    if (h->img.data == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    h->img.width = im->width;
    h->img.height = im->height;
    h->img.channels = 3;
    h->img.depth_bytes = 1;
    h->img.stride = row;
    bgr = strcmp(im->encoding, "bgr8") == 0;
    for (y = 0; y < im->height; y++) {
        const uint8_t *src = im->data + (size_t)y * im->step;
        uint8_t *dst = h->img.data + (size_t)y * row;
        if (!bgr) {
            memcpy(dst, src, row);
        } else {
            for (x = 0; x < im->width; x++) {
                dst[3 * x + 0] = src[3 * x + 2];
                dst[3 * x + 1] = src[3 * x + 1];
                dst[3 * x + 2] = src[3 * x + 0];
            }
        }
    }
    h->held = 1;
    return TL_OK;
}

static int tl_copy_depth(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_bag_image_t *im,
                         tl_bag_held_t *h, size_t index)
{
    char why[256];
    uint32_t y, bpp, row;
    int is_f32 = strcmp(im->encoding, "32FC1") == 0;
    if (tl_bag_img_class_of(im->encoding) != TL_BAG_IMG_DEPTH) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: encoding %s is not 16UC1, mono16 "
                      "or 32FC1", b->o->bag, ch->topic, (unsigned long)index + 1, im->encoding);
        return TL_ERR_UNSUPPORTED;
    }
    bpp = is_f32 ? 4u : 2u;
    if (tl_bag_image_layout_ok(im, bpp, why, sizeof why) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)index + 1, why);
        return TL_ERR_INPUT;
    }
    if (im->width > TL_MAX_IMAGE_W || im->height > TL_MAX_IMAGE_H) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: depth image is %ux%u, larger than "
                      "TL_MAX_IMAGE_W x TL_MAX_IMAGE_H = %ux%u", b->o->bag, ch->topic,
                      (unsigned long)index + 1, (unsigned)im->width, (unsigned)im->height,
                      (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    row = im->width * bpp;
    memset(&h->img, 0, sizeof h->img);
    h->img.data = (uint8_t *)malloc((size_t)row * im->height);
    if (h->img.data == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    for (y = 0; y < im->height; y++) {
        memcpy(h->img.data + (size_t)y * row, im->data + (size_t)y * im->step, row);
    }
    h->img.width = im->width;
    h->img.height = im->height;
    h->img.channels = 1;
    h->img.depth_bytes = (uint32_t)(is_f32 ? 4u : 2u);
    h->img.stride = row;
    memset(&h->view, 0, sizeof h->view);
    h->view.width = im->width;
    h->view.height = im->height;
    h->view.stride = row;
    h->view.kind = (uint8_t)(is_f32 ? TL_DEPTH_F32 : TL_DEPTH_U16);
    h->view.big_endian = im->big_endian ? 1u : 0u;
    h->view.data = h->img.data;
    h->view.units_per_metre = 1000.0; /* 16UC1 / mono16: millimetres (REP-118) */
    h->held = 1;
    return TL_OK;
}

void tl_bag_held_free(tl_bag_held_t *h)
{
    free(h->img.data);
    free(h->xyz);
    memset(h, 0, sizeof *h);
}

static uint64_t held_bytes(const tl_bag_held_t *h)
{
    return (uint64_t)h->img.stride * h->img.height + (uint64_t)h->n_xyz * 3u * sizeof(double);
}

/* A cloud for the ground fit: its points as a sparse depth image (each
 * pixel the nearest point's z), which tl_ground_fit reads like any other. */
static int cloud_fit_view(tl_bag_t *b, tl_bag_run_t *run, tl_bag_held_t *h)
{
    const tl_config_t *cfg = run->cfg;
    size_t n = (size_t)cfg->image_width * cfg->image_height;
    float *depth = (float *)malloc((n ? n : 1) * sizeof *depth);
    if (depth == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    tl_cloud_depth_image(h->xyz, h->n_xyz, cfg, depth);
    free(h->xyz);
    h->xyz = NULL;
    h->n_xyz = 0;
    h->img.data = (uint8_t *)depth;
    h->img.width = cfg->image_width;
    h->img.height = cfg->image_height;
    h->img.channels = 1;
    h->img.depth_bytes = 4;
    h->img.stride = cfg->image_width * 4u;
    memset(&h->view, 0, sizeof h->view);
    h->view.width = cfg->image_width;
    h->view.height = cfg->image_height;
    h->view.stride = h->img.stride;
    h->view.kind = TL_DEPTH_F32;
    h->view.data = h->img.data;
    return TL_OK;
}

/* The fit pass: the depth images of the first paired colour frames. */
int tl_bag_fit_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    tl_bag_run_t *run = (tl_bag_run_t *)ctx;
    size_t j, k;
    int wanted = 0, rc;
    tl_bag_image_t im;
    char why[256];
    if (ch != run->depth) {
        return 0;
    }
    j = run->di_seen++;
    for (k = 0; k < run->n_fit_want; k++) {
        if (run->fit_want[k] == j) {
            wanted = 1;
        }
    }
    if (!wanted) {
        return 0;
    }
    if (run->cloud) {
        rc = tl_bag_cloud_hold(b, ch, m, &run->cloud_xf, j, &run->fit[run->n_fit]);
        if (rc == TL_OK) {
            rc = cloud_fit_view(b, run, &run->fit[run->n_fit]);
        }
        if (rc != TL_OK) {
            return rc;
        }
        run->n_fit++;
        return run->n_fit == run->n_fit_want ? 1 : 0;
    }
    rc = tl_bag_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)j + 1, why);
        return rc;
    }
    rc = tl_copy_depth(b, ch, &im, &run->fit[run->n_fit], j);
    if (rc != TL_OK) {
        return rc;
    }
    if (im.width != run->cfg->image_width || im.height != run->cfg->image_height) {
        tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u, the camera "
                      "info gives %ux%u", ch->topic, (unsigned long)j + 1, (unsigned)im.width,
                      (unsigned)im.height, (unsigned)run->cfg->image_width,
                      (unsigned)run->cfg->image_height);
        return TL_ERR_IMAGE_SIZE;
    }
    run->n_fit++;
    return run->n_fit == run->n_fit_want ? 1 : 0;
}

int tl_bag_emit_ready(tl_bag_t *b, tl_bag_run_t *run)
{
    while (run->next < run->n_color) {
        tl_bag_frame_t *f = &run->fr[run->next];
        tl_bag_held_t *c, *d;
        tl_image_t img;
        tl_pose_t pose;
        uint32_t nb = 0;
        size_t k;
        int rc = TL_OK;
        char why[512];
        if (f->depth < 0) {
            run->next++;
            continue;
        }
        c = &run->cimg[run->next];
        d = &run->dimg[f->depth];
        if (!c->held || !d->held) {
            return TL_OK;
        }
        if (!run->cloud && (d->view.width != c->img.width || d->view.height != c->img.height)) {
            tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u but its "
                          "depth image (%s message %lld) is %ux%u", run->color->topic,
                          (unsigned long)run->next + 1, (unsigned)c->img.width,
                          (unsigned)c->img.height, run->depth->topic, (long long)f->depth + 1,
                          (unsigned)d->view.width, (unsigned)d->view.height);
            return TL_ERR_IMAGE_SIZE;
        }
        if (c->img.width != run->cfg->image_width || c->img.height != run->cfg->image_height) {
            tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u, the camera "
                          "info gives %ux%u", run->color->topic, (unsigned long)run->next + 1,
                          (unsigned)c->img.width, (unsigned)c->img.height,
                          (unsigned)run->cfg->image_width, (unsigned)run->cfg->image_height);
            return TL_ERR_IMAGE_SIZE;
        }
        memset(&pose, 0, sizeof pose);
        if (run->pose != NULL) {
            uint64_t gap = 0;
            tl_pose_track_at(&run->pose->track, f->t_ns, b->o->c.pose_interp, &pose, &gap);
            if (gap > 1000000000ull) {
                if (run->pose_far == 0) {
                    tl_import_warn(b->info, b->res, "%s message %lu: the nearest pose on %s is "
                                   "%.3f s away", run->color->topic, (unsigned long)run->next + 1,
                                   run->pose->topic, (double)gap / 1e9);
                } else {
                    b->res->warnings++;
                }
                run->pose_far++;
            }
        }
        /* run->can is set whenever a frame has CAN frames (can_lo < can_hi). */
        for (k = f->can_lo; run->can != NULL && k < f->can_hi && rc == TL_OK; k++) {
            uint32_t got = 0;
            int mr = tl_bumper_can_map(&run->layout, &run->bstate, &run->can->can.f[k],
                                       run->bumps + nb, &got, why, sizeof why);
            if (mr < 0) {
                tl_msgf(b->msg, b->msg_len, "%s message %u: %s", run->can->topic,
                              (unsigned)run->can->can.line[k], why);
                return mr;
            }
            if (mr > 0) {
                if (run->can_ignored < TL_BAG_WARN_SHOWN) {
                    tl_import_warn(b->info, b->res, "%s message %u: %s", run->can->topic,
                                   (unsigned)run->can->can.line[k], why);
                } else {
                    b->res->warnings++;
                }
                run->can_ignored++;
            }
            nb += got;
        }
        memset(&img, 0, sizeof img);
        img.width = (uint16_t)c->img.width;
        img.height = (uint16_t)c->img.height;
        img.stride = c->img.stride;
        img.data = c->img.data;
        if (run->cloud) {
            rc = tl_import_sink_cloud_frame(run->sink, f->t_ns, &img, d->xyz, d->n_xyz, &pose,
                                            run->bumps, nb,
                                            run->can != NULL ? run->can->can.f + f->can_lo : NULL,
                                            (uint32_t)(f->can_hi - f->can_lo), why, sizeof why);
        } else {
            rc = tl_import_sink_frame(run->sink, f->t_ns, &img, &d->view, &pose, run->bumps, nb,
                                      run->can != NULL ? run->can->can.f + f->can_lo : NULL,
                                      (uint32_t)(f->can_hi - f->can_lo), why, sizeof why);
        }
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s message %lu: %s", run->color->topic,
                          (unsigned long)run->next + 1, why);
            return rc;
        }
        run->held_bytes -= held_bytes(c);
        tl_bag_held_free(c);
        if (--run->need[f->depth] == 0) {
            run->held_bytes -= held_bytes(d);
            tl_bag_held_free(d);
        }
        run->next++;
    }
    return TL_OK;
}

int tl_bag_pass3_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    tl_bag_run_t *run = (tl_bag_run_t *)ctx;
    tl_bag_image_t im;
    char why[256];
    int rc;
    size_t idx;
    if (ch != run->color && ch != run->depth) {
        return 0;
    }
    if (ch == run->color) {
        idx = run->ci_seen++;
        if (idx >= run->n_color || run->fr[idx].depth < 0) {
            return 0;
        }
    } else {
        idx = run->di_seen++;
        if (idx >= run->depth->n_stamps || run->need[idx] == 0) {
            return 0;
        }
    }
    if (ch == run->depth && run->cloud) {
        rc = tl_bag_cloud_hold(b, ch, m, &run->cloud_xf, idx, &run->dimg[idx]);
        if (rc == TL_OK) {
            run->held_bytes += held_bytes(&run->dimg[idx]);
        }
    } else {
        rc = tl_bag_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                          (unsigned long)idx + 1, why);
            return rc;
        }
        if (ch == run->color) {
            rc = tl_copy_color(b, ch, &im, &run->cimg[idx], idx);
            if (rc == TL_OK) {
                run->held_bytes += held_bytes(&run->cimg[idx]);
            }
        } else {
            rc = tl_copy_depth(b, ch, &im, &run->dimg[idx], idx);
            if (rc == TL_OK) {
                run->held_bytes += held_bytes(&run->dimg[idx]);
            }
        }
    }
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_bag_emit_ready(b, run);
    if (rc != TL_OK) {
        return rc;
    }
    if (run->held_bytes > TL_BAG_MAX_HELD_BYTES) {
        tl_msgf(b->msg, b->msg_len, "%s: more than %llu MiB of images wait for their "
                      "colour/depth partner: the bag is too far out of time order", b->o->bag,
                      (unsigned long long)(TL_BAG_MAX_HELD_BYTES >> 20));
        return TL_ERR_NOMEM;
    }
    return 0;
}
