/*
 * The simulated world from the outside (sim_world.h): creating a world
 * (defaults for the light, GPS/INS and stereo models, the camera config, the
 * scenario), frames, and the per-frame run loop tl_sim_render. The model it
 * is made of lives in sim_model.c, scenes in sim_scenarios.c, the vehicle in
 * sim_route.c, pictures in sim_raycast.c / sim_render.c, stereo in
 * sim_stereo.c.
 *
 * May call: every other sim_*.c (the top of the simulator; nothing calls it).
 */
#include "sim_internal.h"
#include "travlearn/port.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- world --------------------------------------------------------------- */

static void tl_sim_world_defaults(tl_sim_world_t *w)
{
    tl_sim_rng_t rng;
    int a, i;
    tl_sim_rng_seed(&rng, w->wseed, 0x6F5u);
    tl_sim_default_materials(w->mat);
    /* Light: sun 35-60 degrees up from a seed-given azimuth. */
    {
        double el = tl_sim_rng_range(&rng, 35.0, 60.0) / 360.0;
        double az = tl_sim_rng_unit(&rng);
        double ce = tl_sim_cos(el);
        w->light.sun[0] = ce * tl_sim_cos(az);
        w->light.sun[1] = ce * tl_sim_sin(az);
        w->light.sun[2] = tl_sim_sin(el);
    }
    w->light.ambient = 0.55;
    w->light.diffuse = 0.55;
    w->light.gain_amp = 0.10;
    w->light.gain_period = tl_sim_rng_range(&rng, 25.0, 45.0);
    w->light.gain_phase = tl_sim_rng_unit(&rng);
    w->light.tint_amp = 0.05;
    w->light.tint_period = tl_sim_rng_range(&rng, 40.0, 70.0);
    w->light.tint_phase = tl_sim_rng_unit(&rng);
    w->light.cloud_shadow = 0.22;
    w->light.cloud_scale = 25.0;
    w->light.wind_x = tl_sim_rng_range(&rng, -2.0, 2.0);
    w->light.wind_y = tl_sim_rng_range(&rng, -2.0, 2.0);
    w->light.cloud_cover = 0.15;
    w->light.haze_dist = 350.0;
    {
        static const double hor[3] = {196, 208, 222}, zen[3] = {96, 138, 204};
        static const double cloud[3] = {236, 238, 242}, haze[3] = {180, 190, 200};
        for (i = 0; i < 3; i++) {
            w->light.sky_horizon[i] = hor[i];
            w->light.sky_zenith[i] = zen[i];
            w->light.cloud_rgb[i] = cloud[i];
            w->light.haze_rgb[i] = haze[i];
        }
    }
    w->backdrop.dist = 90.0;
    w->backdrop.base = 6.0;
    w->backdrop.amp = 5.0;
    w->backdrop.scale = 18.0;
    w->backdrop.rgb[0] = 48;
    w->backdrop.rgb[1] = 70;
    w->backdrop.rgb[2] = 40;
    w->backdrop.gap = 1.0;
    /* GPS/INS: up to about 0.15 m of absolute error and 0.3 degree of
     * heading error that drift slowly (periods of 2 to 7 minutes: an INS
     * keeps the pose locally consistent, about 1 cm per second at most),
     * 1 cm of position jitter and 0.05 degree of heading jitter. */
    for (a = 0; a < 3; a++) {
        double total = a < 2 ? 0.15 : 0.3 / 360.0;
        for (i = 0; i < 3; i++) {
            w->gps_amp[a][i] = total * (i == 0 ? 0.55 : (i == 1 ? 0.3 : 0.15));
            w->gps_period[a][i] = tl_sim_rng_range(&rng, 120.0, 420.0) / (double)(i + 1);
            w->gps_phase[a][i] = tl_sim_rng_unit(&rng);
        }
    }
    w->gps_white = 0.01;
    w->heading_white = 0.05 / 360.0;
    w->wobble_amp = 0.35 / 360.0;
    w->wobble_period[0] = tl_sim_rng_range(&rng, 1.5, 3.0);
    w->wobble_period[1] = tl_sim_rng_range(&rng, 2.0, 4.0);
    w->wobble_phase[0] = tl_sim_rng_unit(&rng);
    w->wobble_phase[1] = tl_sim_rng_unit(&rng);
    /* Stereo: 12 cm baseline, 0.15 cells of disparity noise (a cell is a
     * pixel of a 320 px wide image, 1/160 radian: 0.8 m at 10 m), 1%
     * mismatches, 6% dropouts, 70% dropouts where the image is flat. */
    w->baseline = 0.12;
    w->disp_sigma = 0.15;
    w->outlier_rate = 0.01;
    w->dropout_rate = 0.06;
    w->flat_dropout_rate = 0.7;
    w->flat_contrast = 6.0;
}

static void tl_sim_fill_config(tl_sim_world_t *w, uint32_t width, uint32_t height)
{
    tl_config_t *c = &w->cfg;
    tl_config_default(c);
    c->image_width = (uint16_t)width;
    c->image_height = (uint16_t)height;
    /* 90 degree horizontal field of view, square pixels, centred. */
    c->fx_milli = (int32_t)(width * 500u);
    c->fy_milli = (int32_t)(width * 500u);
    c->cx_milli = (int32_t)(width * 500u);
    c->cy_milli = (int32_t)(height * 500u);
    c->cam_forward_mm = 0;
    c->cam_left_mm = 0;
    c->cam_height_mm = 1000;
    c->cam_pitch = TL_DEG(10);
    c->cam_roll = 0;
    /* Everything else (the horizon margin too) is the library's default,
     * so that the README's figures are what a user gets. */
}

int tl_sim_world_create(tl_sim_world_t **out, const char *scenario, uint64_t seed,
                        uint32_t width, uint32_t height, char *msg, size_t msg_len)
{
    tl_sim_world_t *w;
    const char *field = NULL;
    int sc, rc;
    tl_msgf(msg, msg_len, "ok");
    if (out == NULL || scenario == NULL) {
        tl_msgf(msg, msg_len, "tl_sim_world_create: NULL %s", out == NULL ? "out" : "scenario");
        return TL_ERR_NULL;
    }
    *out = NULL;
    sc = tl_sim_scenario_find(scenario);
    if (sc < 0) {
        char names[160] = "";
        size_t i;
        for (i = 0; i < tl_sim_scenario_count(); i++) {
            size_t l = strlen(names);
            (void)snprintf(names + l, sizeof(names) - l, "%s%s", i ? ", " : "",
                           tl_sim_scenario_name(i));
        }
        tl_msgf(msg, msg_len, "unknown scenario '%s' (known: %s)", scenario, names);
        return TL_ERR_INPUT;
    }
    if (width > TL_MAX_IMAGE_W || height > TL_MAX_IMAGE_H) {
        tl_msgf(msg, msg_len, "image size %lux%lu exceeds the core's capacity %ux%u",
                   (unsigned long)width, (unsigned long)height, TL_MAX_IMAGE_W, TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    if (width < TL_SIM_MIN_WIDTH || height < TL_SIM_MIN_HEIGHT) {
        tl_msgf(msg, msg_len, "image size %lux%lu is below the simulator's minimum %ux%u",
                   (unsigned long)width, (unsigned long)height, TL_SIM_MIN_WIDTH,
                   TL_SIM_MIN_HEIGHT);
        return TL_ERR_IMAGE_SIZE;
    }
    w = (tl_sim_world_t *)calloc(1, sizeof(*w));
    if (w == NULL) {
        tl_msgf(msg, msg_len, "out of memory for the world");
        return TL_ERR_NOMEM;
    }
    w->obs = (tl_sim_obstacle_t *)calloc(TL_SIM_MAX_OBSTACLES, sizeof(*w->obs));
    if (w->obs == NULL) {
        free(w);
        tl_msgf(msg, msg_len, "out of memory for the obstacles");
        return TL_ERR_NOMEM;
    }
    w->scenario = (uint32_t)sc;
    w->seed = seed;
    w->wseed = tl_sim_mix64(seed ^ tl_sim_mix64((uint64_t)0x5CE7A810u + w->scenario));
    tl_sim_fill_config(w, width, height);
    if (tl_config_check(&w->cfg, &field) != TL_OK) {
        tl_msgf(msg, msg_len, "image size %lux%lu gives an invalid camera config (%s)",
                   (unsigned long)width, (unsigned long)height, field ? field : "?");
        tl_sim_world_free(w);
        return TL_ERR_CONFIG;
    }
    /* About 80 stereo columns at any width; a truth margin of 3 px at 320. */
    w->point_step = width >= 160u ? width / 80u : 2u;
    w->truth_margin = (3u * width + 160u) / 320u;
    if (w->truth_margin < 2u) {
        w->truth_margin = 2u;
    }
    tl_sim_world_defaults(w);
    rc = tl_sim_scenario_build(w, msg, msg_len);
    if (rc != TL_OK) {
        tl_sim_world_free(w);
        return rc;
    }
    tl_sim_path_bounds(&w->terrain);
    {
        double d = tl_sim_route_duration(&w->route);
        w->route_frames = (uint32_t)tl_sim_floor(d / ((double)TL_SIM_FRAME_PERIOD_NS * 1e-9)) + 2u;
    }
    *out = w;
    return TL_OK;
}

void tl_sim_world_free(tl_sim_world_t *w)
{
    if (w == NULL) {
        return;
    }
    free(w->obs);
    free(w);
}

const tl_config_t *tl_sim_world_config(const tl_sim_world_t *w)
{
    return w != NULL ? &w->cfg : NULL;
}

const char *tl_sim_world_scenario(const tl_sim_world_t *w)
{
    return w != NULL ? tl_sim_scenario_name(w->scenario) : NULL;
}

uint64_t tl_sim_world_seed(const tl_sim_world_t *w)
{
    return w != NULL ? w->seed : 0u;
}

uint32_t tl_sim_world_route_frames(const tl_sim_world_t *w)
{
    return w != NULL ? w->route_frames : 0u;
}

uint32_t tl_sim_world_point_step(const tl_sim_world_t *w)
{
    return w != NULL ? w->point_step : 0u;
}

uint32_t tl_sim_world_truth_margin(const tl_sim_world_t *w)
{
    return w != NULL ? w->truth_margin : 0u;
}

/* ---- frames -------------------------------------------------------------- */

void tl_sim_frame_free(tl_sim_frame_t *f)
{
    if (f == NULL) {
        return;
    }
    free(f->rgb);
    free(f->scene);
    free(f->truth);
    free(f->points);
    free(f->point_source);
    if (f->scratch != NULL) {
        tl_sim_scratch_t *s = f->scratch;
        free(s->depth);
        free(s->surf);
        free(s->fence_depth);
        free(s->fence_cover);
        free(s->fence_id);
        free(s->gray);
        free(s->edge);
        free(s->visible);
        free(s->bbox);
        free(s->labeler);
        free(s);
    }
    memset(f, 0, sizeof(*f));
}

int tl_sim_frame_alloc(const tl_sim_world_t *w, tl_sim_frame_t *f, char *msg, size_t msg_len)
{
    size_t n, cols, rows;
    tl_sim_scratch_t *s;
    if (w == NULL || f == NULL) {
        tl_msgf(msg, msg_len, "tl_sim_frame_alloc: NULL %s", w == NULL ? "world" : "frame");
        return TL_ERR_NULL;
    }
    memset(f, 0, sizeof(*f));
    f->width = w->cfg.image_width;
    f->height = w->cfg.image_height;
    n = (size_t)f->width * f->height;
    cols = (f->width + w->point_step - 1u) / w->point_step;
    rows = (f->height + w->point_step - 1u) / w->point_step;
    f->max_points = (uint32_t)(cols * rows);
    f->rgb = (uint8_t *)malloc(n * 3u);
    f->scene = (uint8_t *)malloc(n);
    f->truth = (uint8_t *)malloc(n);
    f->points = (tl_point_t *)calloc(f->max_points, sizeof(tl_point_t));
    f->point_source = (uint8_t *)calloc(f->max_points, 1u);
    s = (tl_sim_scratch_t *)calloc(1, sizeof(*s));
    f->scratch = s;
    if (s != NULL) {
        s->depth = (double *)malloc(n * sizeof(double));
        s->surf = (uint32_t *)malloc(n * sizeof(uint32_t));
        s->fence_depth = (double *)malloc(n * sizeof(double));
        s->fence_cover = (double *)malloc(n * sizeof(double));
        s->fence_id = (uint32_t *)malloc(n * sizeof(uint32_t));
        s->gray = (uint8_t *)malloc(n);
        s->edge = (uint8_t *)malloc(n);
        s->max_obs = w->n_obs > 0u ? w->n_obs : 1u;
        s->visible = (uint32_t *)malloc(s->max_obs * sizeof(uint32_t));
        s->bbox = (int32_t *)malloc(s->max_obs * 4u * sizeof(int32_t));
        s->labeler = (tl_labeler_t *)malloc(sizeof(tl_labeler_t));
    }
    if (f->rgb == NULL || f->scene == NULL || f->truth == NULL || f->points == NULL ||
        f->point_source == NULL || s == NULL || s->depth == NULL || s->surf == NULL ||
        s->fence_depth == NULL || s->fence_cover == NULL || s->fence_id == NULL ||
        s->gray == NULL || s->edge == NULL || s->visible == NULL || s->bbox == NULL ||
        s->labeler == NULL) {
        tl_sim_frame_free(f);
        tl_msgf(msg, msg_len, "out of memory for a %ux%u frame", w->cfg.image_width,
                   w->cfg.image_height);
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

int tl_sim_render(const tl_sim_world_t *w, uint32_t k, tl_sim_frame_t *f)
{
    tl_sim_camera_t cam;
    tl_sim_vpose_t truth;
    if (w == NULL || f == NULL || f->scratch == NULL || f->rgb == NULL) {
        return TL_ERR_NULL;
    }
    if (f->width != w->cfg.image_width || f->height != w->cfg.image_height ||
        f->scratch->max_obs < w->n_obs) {
        return TL_ERR_IMAGE_SIZE;
    }
    f->index = k;
    f->t_ns = TL_SIM_T0_NS + (uint64_t)k * TL_SIM_FRAME_PERIOD_NS;
    tl_sim_true_pose(w, k, &truth);
    f->true_pose = tl_sim_pose_to_core(&truth);
    tl_sim_recorded_pose(w, k, &truth, &f->pose);
    tl_sim_frame_camera(w, k, &cam);
    tl_sim_render_image(w, k, &cam, f);
    tl_sim_render_truth(w, f);
    f->n_bumps = tl_sim_bumps(w, k, f->bumps, TL_SIM_MAX_BUMPS);
    f->bumper_levels = tl_sim_bumper_levels(w, k);
    return tl_sim_render_points(w, k, &cam, f);
}

void tl_sim_frame_input(const tl_sim_frame_t *f, tl_frame_t *out)
{
    memset(out, 0, sizeof(*out));
    out->t_ns = f->t_ns;
    out->image.width = f->width;
    out->image.height = f->height;
    out->image.stride = (uint32_t)f->width * 3u;
    out->image.data = f->rgb;
    out->points = f->points;
    out->n_points = f->n_points;
    out->pose = f->pose;
    out->bumps = f->n_bumps > 0u ? f->bumps : NULL;
    out->n_bumps = f->n_bumps;
}

void tl_sim_bumper_can(const tl_sim_frame_t *f, tl_can_frame_t *out)
{
    memset(out, 0, sizeof(*out));
    out->t_ns = f->t_ns;
    out->id = TL_SIM_BUMPER_CAN_ID;
    out->dlc = 1;
    out->data[0] = f->bumper_levels;
}

int tl_sim_truth_at(const tl_sim_frame_t *f, uint32_t u, uint32_t v)
{
    if (f == NULL || f->truth == NULL) {
        return TL_ERR_NULL;
    }
    if (u >= f->width || v >= f->height) {
        return TL_ERR_INPUT;
    }
    return f->truth[(size_t)v * f->width + u];
}

char tl_sim_truth_char(int truth)
{
    return truth == TL_SIM_TRUTH_GROUND ? 'G' : (truth == TL_SIM_TRUTH_OBSTACLE ? 'O' : 'U');
}

void tl_sim_census(const tl_sim_frame_t *f, tl_sim_census_t *out)
{
    size_t i, n;
    memset(out, 0, sizeof(*out));
    if (f == NULL || f->scene == NULL) {
        return;
    }
    n = (size_t)f->width * f->height;
    out->total = (uint32_t)n;
    for (i = 0; i < n; i++) {
        switch (f->scene[i]) {
        case TL_SIM_CLASS_SKY: out->sky++; break;
        case TL_SIM_CLASS_GROUND: out->ground++; break;
        default: out->obstacle++; break;
        }
        switch (f->truth[i]) {
        case TL_SIM_TRUTH_GROUND: out->truth_ground++; break;
        case TL_SIM_TRUTH_OBSTACLE: out->truth_obstacle++; break;
        default: out->truth_unknown++; break;
        }
    }
}

int tl_sim_gt_points(const tl_sim_world_t *w, const tl_sim_frame_t *f, uint32_t n,
                     uint32_t noise_ppm, tl_gt_point_t *out)
{
    static const char labels[3] = {'G', 'O', 'U'};
    uint32_t i;
    if (w == NULL || f == NULL || (out == NULL && n > 0u)) {
        return TL_ERR_NULL;
    }
    if (noise_ppm > 1000000u) {
        return TL_ERR_INPUT;
    }
    for (i = 0; i < n; i++) {
        uint64_t h = tl_sim_hash(w->wseed, (int64_t)f->index, (int64_t)i, 0x67u);
        uint64_t h2 = tl_sim_mix64(h ^ 0xD15A9EEull);
        uint32_t u = (uint32_t)((h >> 32) % f->width), v = (uint32_t)((h & 0xFFFFFFFFu) % f->height);
        char lab = tl_sim_truth_char(tl_sim_truth_at(f, u, v));
        if ((uint32_t)(h2 % 1000000u) < noise_ppm) {
            /* Human disagreement: one of the two other labels. */
            int cur = lab == 'G' ? 0 : (lab == 'O' ? 1 : 2);
            lab = labels[(cur + 1 + (int)((h2 >> 40) & 1u)) % 3];
        }
        memset(&out[i], 0, sizeof(out[i]));
        out[i].frame = f->index;
        out[i].x = u;
        out[i].y = v;
        out[i].label = lab;
        memcpy(out[i].labeler, "sim", 4u);
    }
    return TL_OK;
}
