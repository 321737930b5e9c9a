#include "tl_scenario.h"

#include <string.h>

static uint32_t tl_scn_hash(uint32_t x)
{
    /* A small integer mixer (lowbias32): texture noise without a PRNG state. */
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

static uint8_t tl_scn_clamp(int32_t v)
{
    return (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
}

void tl_scn_config(tl_config_t *cfg)
{
    tl_config_default(cfg);
    cfg->image_width = TL_SCN_W;
    cfg->image_height = TL_SCN_H;
    cfg->fx_milli = 80000;
    cfg->fy_milli = 80000;
    cfg->cx_milli = 80000;
    cfg->cy_milli = 60000;
    /* 16 px windows (the automatic edge would be 8 at fx 80): the
     * scenario's painted blocks are laid out on them. */
    cfg->window = 16;
}

void tl_scn_paint(uint8_t *rgb, uint32_t w, uint32_t h, uint32_t x0, uint32_t y0, uint32_t x1,
                  uint32_t y1, tl_scn_look_t look, uint32_t seed)
{
    uint32_t x, y;
    for (y = y0; y < y1 && y < h; y++) {
        for (x = x0; x < x1 && x < w; x++) {
            uint8_t *p = rgb + (y * w + x) * 3u;
            int32_t n;
            switch (look) {
            case TL_SCN_GRASS:
                n = (int32_t)(tl_scn_hash(((y >> 2) * 977u + (x >> 2)) ^ (seed * 0x9e3779b9u)) % 61u) - 30;
                p[0] = tl_scn_clamp(60 + n / 2);
                p[1] = tl_scn_clamp(140 + n);
                p[2] = tl_scn_clamp(50 + n / 3);
                break;
            case TL_SCN_ORANGE:
                n = (int32_t)(tl_scn_hash((y * 4099u + x) ^ (seed * 0x85ebca6bu)) % 81u) - 40;
                p[0] = tl_scn_clamp(230 + n / 2);
                p[1] = tl_scn_clamp(120 + n);
                p[2] = tl_scn_clamp(30 + n / 2);
                break;
            case TL_SCN_BLUE:
                p[0] = 90;
                p[1] = 95;
                p[2] = 200;
                break;
            default:
                p[0] = 150;
                p[1] = 190;
                p[2] = 240;
                break;
            }
        }
    }
}

uint32_t tl_scn_points(tl_point_t *pts, uint32_t n, uint32_t max, uint32_t x0, uint32_t y0,
                       uint32_t x1, uint32_t y1, uint8_t label, int32_t cx, int32_t cy)
{
    uint32_t x, y;
    for (y = y0; y < y1; y += 2u) {
        for (x = x0; x < x1; x += 2u) {
            tl_point_t *p;
            if (n >= max) {
                return n;
            }
            p = &pts[n++];
            memset(p, 0, sizeof(*p));
            p->u = (uint16_t)x;
            p->v = (uint16_t)y;
            p->label = label;
            /* One cell per 8 x 8 pixel block, at the cell's centre. */
            p->x_mm = (cx + (int32_t)((x - x0) / 8u)) * TL_CELL_MM + TL_CELL_MM / 2;
            p->y_mm = (cy + (int32_t)((y - y0) / 8u)) * TL_CELL_MM + TL_CELL_MM / 2;
            p->z_mm = label == TL_LABEL_OBSTACLE ? 500 : 0;
        }
    }
    return n;
}

void tl_scn_frame(uint32_t k, tl_scn_buffers_t *b, tl_frame_t *f)
{
    const uint32_t w = TL_SCN_W, h = TL_SCN_H;
    /* An orange obstacle that slides across, on grass, under sky. */
    uint32_t ox = 20u + (k * 3u) % 80u;
    uint32_t n = 0;
    int32_t vx = (int32_t)k * 150 - 700;   /* the vehicle drives east, from west of the origin */
    int32_t vy = -(int32_t)k * 40;
    memset(f, 0, sizeof(*f));
    tl_scn_paint(b->rgb, w, h, 0, 0, w, 40, TL_SCN_SKY, k);
    tl_scn_paint(b->rgb, w, h, 0, 40, w, h, TL_SCN_GRASS, k);
    tl_scn_paint(b->rgb, w, h, ox, 56, ox + 32u, 88, TL_SCN_ORANGE, k);
    if (k >= 16u) {
        tl_scn_paint(b->rgb, w, h, 100, 96, 132, 120, TL_SCN_BLUE, k);
    }
    n = tl_scn_points(b->points, n, TL_SCN_MAX_POINTS, ox, 56, ox + 32u, 88, TL_LABEL_OBSTACLE,
                      10, 4);
    n = tl_scn_points(b->points, n, TL_SCN_MAX_POINTS, 0, 96, 64, 120, TL_LABEL_GROUND,
                      -3 + (int32_t)(k / 4u), -2);
    /* Points the core must count but not learn from. */
    if (n + 3u <= TL_SCN_MAX_POINTS) {
        memset(&b->points[n], 0, 3u * sizeof(tl_point_t));
        b->points[n].u = 5;
        b->points[n].v = 100;
        b->points[n].label = TL_LABEL_NONE;
        b->points[n + 1u].u = 500; /* off the image */
        b->points[n + 1u].label = TL_LABEL_GROUND;
        b->points[n + 2u].u = 5;
        b->points[n + 2u].v = 100;
        b->points[n + 2u].x_mm = 100000000; /* off the map */
        b->points[n + 2u].label = TL_LABEL_GROUND;
        n += 3u;
    }
    f->t_ns = (uint64_t)k * 100000000ull + 1700000000000000000ull;
    f->image.width = (uint16_t)w;
    f->image.height = (uint16_t)h;
    f->image.stride = w * 3u;
    f->image.data = b->rgb;
    f->points = b->points;
    f->n_points = n;
    f->pose.x_mm = vx;
    f->pose.y_mm = vy;
    f->pose.z_mm = 0;
    f->pose.heading = (uint16_t)(k * 300u);
    if (k % 7u == 6u) {
        b->bumps[0].kind = TL_BUMP_PHYSICAL;
        b->bumps[0].side = (uint8_t)(k % 3u);
        b->bumps[1].kind = TL_BUMP_IR;
        b->bumps[1].side = TL_SIDE_CENTER;
        f->bumps = b->bumps;
        f->n_bumps = 2;
    }
}

int tl_scn_run(tl_state_t *st, tl_output_t *out, tl_scn_buffers_t *b, uint32_t frames,
               uint64_t *state_digest, uint64_t *outputs_digest)
{
    return tl_scn_run_from(st, out, b, frames, NULL, 0, state_digest, outputs_digest);
}

int tl_scn_run_from(tl_state_t *st, tl_output_t *out, tl_scn_buffers_t *b, uint32_t frames,
                    const uint8_t *models, size_t models_len, uint64_t *state_digest,
                    uint64_t *outputs_digest)
{
    tl_config_t cfg;
    tl_frame_t f;
    uint32_t k;
    uint64_t chain = 0xcbf29ce484222325ull;
    int err;
    tl_scn_config(&cfg);
    cfg.remove_singletons = 1;
    err = tl_init(st, &cfg);
    if (err == TL_OK && models != NULL) {
        err = tl_models_load(st, models, models_len, NULL);
    }
    if (err != TL_OK) {
        return err;
    }
    for (k = 0; k < frames; k++) {
        tl_scn_frame(k, b, &f);
        err = tl_step(st, &f, out);
        if (err != TL_OK) {
            return err;
        }
        chain = (chain ^ tl_output_digest(out)) * 0x100000001b3ull;
    }
    *state_digest = tl_state_digest(st);
    *outputs_digest = chain;
    return TL_OK;
}
