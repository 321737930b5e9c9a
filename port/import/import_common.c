/*
 * What the folder and bag importers share: the defaults, the log they
 * write (points from depth, labelled by the core's geometric labeller, one
 * frame per chunk), and how they report.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

void tl_import_common_default(tl_import_common_t *c)
{
    memset(c, 0, sizeof *c);
    tl_depth_opts_default(&c->depth);
    c->pose_interp = TL_POSE_LINEAR;
    tl_ground_fit_opts_default(&c->fit);
}

void tl_import_warn(FILE *info, tl_import_result_t *res, const char *fmt, ...)
{
    va_list ap;
    if (res != NULL) {
        res->warnings++;
    }
    if (info == NULL) {
        return;
    }
    fputs("warning: ", info);
    va_start(ap, fmt);
    vfprintf(info, fmt, ap);
    va_end(ap);
    fputc('\n', info);
}

void tl_import_print_fit(FILE *info, const tl_ground_fit_t *fit, const tl_ground_fit_opts_t *o)
{
    if (info == NULL) {
        return;
    }
    fprintf(info,
            "ground fit: camera %.3f m above the ground, pitch %.2f deg (down), roll %.2f deg "
            "(right side down); %u of %u depth points within %.3f m of the plane, rms %.4f m "
            "(RANSAC, %u hypotheses, fixed seed)\n",
            (double)fit->mount.height_mm / 1000.0, tl_angle_to_deg(fit->mount.pitch),
            tl_angle_to_deg(fit->mount.roll), (unsigned)fit->n_inliers, (unsigned)fit->n_samples,
            o->inlier_m, fit->rms_m, (unsigned)o->iterations);
    fprintf(info, "ground fit: to reuse it: --mount height=%.3f,pitch=%.2f,roll=%.2f\n",
            (double)fit->mount.height_mm / 1000.0, tl_angle_to_deg(fit->mount.pitch),
            tl_angle_to_deg(fit->mount.roll));
}

int tl_import_check_out(const tl_import_common_t *c, const char *const *inputs,
                        const char *const *roles, size_t n, char *msg, size_t msg_len)
{
    tl_files_t f;
    size_t i;
    int rc = TL_OK;
    if (c->out_path == NULL) {
        return TL_OK; /* the sink reports it */
    }
    tl_files_init(&f);
    for (i = 0; i < n && rc == TL_OK; i++) {
        if (inputs[i] != NULL) {
            rc = tl_files_input(&f, inputs[i], roles != NULL ? roles[i] : "input", msg,
                                msg_len);
        }
    }
    if (rc == TL_OK) {
        rc = tl_files_output(&f, c->out_path, "--out", msg, msg_len);
    }
    tl_files_free(&f);
    return rc;
}

int tl_import_sink_open(tl_import_sink_t *s, const tl_import_common_t *c, const tl_config_t *cfg,
                        const char *source, tl_import_result_t *res, char *msg, size_t msg_len)
{
    const char *field = NULL;
    tl_log_meta_t meta;
    tl_log_writer_opts_t wo;
    int rc;
    memset(s, 0, sizeof *s);
    if (c->out_path == NULL) {
        tl_msgf(msg, msg_len, "no output log given (--out)");
        return TL_ERR_NULL;
    }
    rc = tl_config_check(cfg, &field);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "the config built from the input is invalid in field '%s'",
                      field != NULL ? field : "?");
        return rc;
    }
    s->cfg = *cfg;
    s->depth = c->depth;
    s->res = res;
    s->info = c->info;
    s->verbose = c->verbose;
    s->out_path = c->out_path;
    /* Step 0 (automatic) may keep every pixel of a sparse frame. */
    s->max_pts = tl_depth_max_points(cfg->image_width, cfg->image_height, s->depth.step);
    s->pts = (tl_point_t *)malloc((size_t)(s->max_pts ? s->max_pts : 1) * sizeof *s->pts);
    s->lab = (tl_labeler_t *)malloc(sizeof *s->lab);
    if (s->pts == NULL || s->lab == NULL) {
        free(s->pts);
        free(s->lab);
        s->pts = NULL;
        s->lab = NULL;
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    tl_labeler_init(s->lab);
    memset(&meta, 0, sizeof meta);
    meta.source = source;
    memset(&wo, 0, sizeof wo);
    rc = tl_log_writer_open(&s->w, c->out_path, cfg, &meta, &wo);
    if (rc != TL_OK) {
        const char *why = s->w != NULL ? tl_log_writer_error(s->w) : tl_log_strerror(rc);
        if (strstr(why, c->out_path) != NULL) {
            tl_msgf(msg, msg_len, "%s", why);
        } else {
            tl_msgf(msg, msg_len, "%s: %s", c->out_path, why);
        }
        tl_log_writer_close(s->w);
        s->w = NULL;
        free(s->pts);
        free(s->lab);
        s->pts = NULL;
        s->lab = NULL;
        return rc;
    }
    if (res != NULL) {
        res->cfg = *cfg;
    }
    return TL_OK;
}

/* Before the points: the log is open, the image the camera's size, the
 * time later than the last. */
static int sink_check(const tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img, char *msg,
                      size_t msg_len)
{
    if (s->w == NULL) {
        tl_msgf(msg, msg_len, "log not open");
        return TL_ERR_STATE;
    }
    if (img->width != s->cfg.image_width || img->height != s->cfg.image_height) {
        tl_msgf(msg, msg_len, "image is %ux%u, the camera's size is %ux%u",
                      (unsigned)img->width, (unsigned)img->height, (unsigned)s->cfg.image_width,
                      (unsigned)s->cfg.image_height);
        return TL_ERR_IMAGE_SIZE;
    }
    if (s->res != NULL && s->res->frames > 0 && t_ns <= s->last_t_ns) {
        tl_msgf(msg, msg_len, "frame time %llu ns does not increase (previous %llu ns)",
                      (unsigned long long)t_ns, (unsigned long long)s->last_t_ns);
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

/* Record the frame with the n points in s->pts. */
static int sink_write(tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img, uint32_t n,
                      const tl_pose_t *pose, const tl_bump_t *bumps, uint32_t n_bumps,
                      const tl_can_frame_t *can, uint32_t n_can, char *msg, size_t msg_len)
{
    tl_frame_t f;
    uint32_t i;
    int rc;
    memset(&f, 0, sizeof f);
    f.t_ns = t_ns;
    f.image = *img;
    f.points = s->pts;
    f.n_points = n;
    f.pose = *pose;
    f.recentre_x = s->recentre_x;
    f.recentre_y = s->recentre_y;
    f.bumps = bumps;
    f.n_bumps = n_bumps;
    rc = tl_log_write_frame(s->w, &f, can, n_can, NULL);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", s->out_path, tl_log_writer_error(s->w));
        return rc;
    }
    s->last_t_ns = t_ns;
    s->recentre_x = 0;
    s->recentre_y = 0;
    if (s->verbose && s->info != NULL) {
        uint32_t g = 0, o = 0;
        for (i = 0; i < n; i++) {
            g += s->pts[i].label == TL_LABEL_GROUND;
            o += s->pts[i].label == TL_LABEL_OBSTACLE;
        }
        fprintf(s->info, "import: frame %u at %llu.%09llu s: %u points (%u ground, %u obstacle), "
                "%u bumps, %u CAN frames\n",
                (unsigned)tl_log_writer_frames(s->w) - 1u, (unsigned long long)(t_ns / 1000000000u),
                (unsigned long long)(t_ns % 1000000000u), (unsigned)n, (unsigned)g, (unsigned)o,
                (unsigned)n_bumps, (unsigned)n_can);
    }
    if (s->res != NULL) {
        s->res->frames++;
        s->res->points += n;
        for (i = 0; i < n; i++) {
            if (s->pts[i].label == TL_LABEL_GROUND) {
                s->res->points_ground++;
            } else if (s->pts[i].label == TL_LABEL_OBSTACLE) {
                s->res->points_obstacle++;
            }
        }
        s->res->bumps += n_bumps;
        s->res->can_frames += n_can;
    }
    return TL_OK;
}

int tl_import_sink_frame(tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img,
                         const tl_depth_view_t *depth, const tl_pose_t *pose,
                         const tl_bump_t *bumps, uint32_t n_bumps, const tl_can_frame_t *can,
                         uint32_t n_can, char *msg, size_t msg_len)
{
    uint32_t n = 0;
    int rc = sink_check(s, t_ns, img, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_depth_to_points(depth, &s->cfg, pose, &s->depth, s->lab, s->pts, s->max_pts, &n, msg,
                            msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    return sink_write(s, t_ns, img, n, pose, bumps, n_bumps, can, n_can, msg, msg_len);
}

int tl_import_sink_cloud_frame(tl_import_sink_t *s, uint64_t t_ns, const tl_image_t *img,
                               const double *xyz, uint32_t n_xyz, const tl_pose_t *pose,
                               const tl_bump_t *bumps, uint32_t n_bumps,
                               const tl_can_frame_t *can, uint32_t n_can, char *msg,
                               size_t msg_len)
{
    uint32_t n = 0;
    int rc = sink_check(s, t_ns, img, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    /* Every point of a cloud is a measurement: room for all of them. */
    if (n_xyz > s->max_pts) {
        tl_point_t *np = (tl_point_t *)realloc(s->pts, (size_t)n_xyz * sizeof *np);
        if (np == NULL) {
            tl_msgf(msg, msg_len, "out of memory for %u points", (unsigned)n_xyz);
            return TL_ERR_NOMEM;
        }
        s->pts = np;
        s->max_pts = n_xyz;
    }
    rc = tl_cloud_to_points(xyz, n_xyz, &s->cfg, pose, &s->depth, s->lab, s->pts, s->max_pts, &n,
                            msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    return sink_write(s, t_ns, img, n, pose, bumps, n_bumps, can, n_can, msg, msg_len);
}

int tl_import_sink_close(tl_import_sink_t *s, int ok, char *msg, size_t msg_len)
{
    int rc = TL_OK;
    if (s->w != NULL) {
        if (ok) {
            rc = tl_log_writer_finish(s->w);
            if (rc != TL_OK) {
                tl_msgf(msg, msg_len, "%s: %s", s->out_path, tl_log_writer_error(s->w));
            }
            tl_log_writer_close(s->w);
        } else {
            tl_log_writer_abandon(s->w);
        }
        /* The log writer's output policy (port.h): a failed or abandoned
         * log leaves nothing behind and the old file whole; the target
         * was never opened, so it cannot be an input that is lost. */
        s->w = NULL;
    }
    free(s->pts);
    free(s->lab);
    s->pts = NULL;
    s->lab = NULL;
    return rc;
}
