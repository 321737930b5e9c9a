/*
 * Fuzz target for the core: arbitrary bytes become a config tweak and a
 * run of frames (poses, points, bumps, pixels). Whatever the input, every
 * call must return TL_OK or a defined error, an error must leave the state
 * untouched, and the output must keep its invariants.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/core.h"

#define TL_FZ_W 64
#define TL_FZ_H 48
#define TL_FZ_MAX_POINTS 512

typedef struct {
    const uint8_t *p;
    size_t n;
} tl_fz_t;

static uint32_t tl_fz_u32(tl_fz_t *f)
{
    uint32_t v = 0;
    size_t i;
    for (i = 0; i < 4; i++) {
        v = v << 8 | (f->n > 0 ? (f->n--, *f->p++) : 0u);
    }
    return v;
}

static void tl_fz_fail(void)
{
    abort(); /* libFuzzer and the regression runner both report it */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static tl_state_t st;
    static tl_output_t out;
    static uint8_t rgb[TL_FZ_W * TL_FZ_H * 3];
    static tl_point_t pts[TL_FZ_MAX_POINTS];
    static tl_bump_t bumps[4];
    tl_fz_t fz = {data, size};
    tl_config_t cfg;
    uint32_t frames, k, i, v;
    tl_config_default(&cfg);
    cfg.image_width = TL_FZ_W;
    cfg.image_height = TL_FZ_H;
    cfg.fx_milli = cfg.fy_milli = 32000;
    cfg.cx_milli = 32000;
    cfg.cy_milli = 24000;
    v = tl_fz_u32(&fz);
    cfg.window = (uint16_t)(TL_MIN_WINDOW + (v & 15u));
    cfg.remove_singletons = (uint8_t)((v >> 4) & 1u);
    cfg.cam_pitch = (uint16_t)((v >> 8) & 0x1FFFu);
    cfg.min_points = 1u + ((v >> 21) & 63u);
    cfg.w_color = (uint16_t)((v >> 27) & 1u ? 0 : 256);
    cfg.merge_distance = tl_fz_u32(&fz);
    cfg.match_distance = tl_fz_u32(&fz);
    if (tl_init(&st, &cfg) != TL_OK) {
        return 0; /* a rejected config is a correct answer */
    }
    frames = 1u + (tl_fz_u32(&fz) & 7u);
    for (k = 0; k < frames; k++) {
        tl_frame_t f;
        uint64_t before;
        int err;
        uint32_t n_pts = tl_fz_u32(&fz) % (TL_FZ_MAX_POINTS + 1u);
        memset(&f, 0, sizeof(f));
        for (i = 0; i < sizeof(rgb); i++) {
            rgb[i] = (uint8_t)(size > 0 ? data[(i * 7u + k) % size] ^ (uint8_t)i : i);
        }
        for (i = 0; i < n_pts; i++) {
            uint32_t a = tl_fz_u32(&fz), b = tl_fz_u32(&fz);
            memset(&pts[i], 0, sizeof(pts[i]));
            pts[i].x_mm = (int32_t)a;
            pts[i].y_mm = (int32_t)(b ^ (a << 3));
            pts[i].z_mm = (int32_t)(a >> 3);
            pts[i].u = (uint16_t)(b & 0xFFu);
            pts[i].v = (uint16_t)((b >> 8) & 0x7Fu);
            pts[i].label = (uint8_t)((b >> 16) & 3u);
            if ((b >> 18) & 1u) { /* keep many in the map */
                pts[i].x_mm %= 20000;
                pts[i].y_mm %= 20000;
            }
        }
        f.t_ns = k;
        f.image.width = TL_FZ_W;
        f.image.height = TL_FZ_H;
        f.image.stride = TL_FZ_W * 3;
        f.image.data = rgb;
        f.points = pts;
        f.n_points = n_pts;
        v = tl_fz_u32(&fz);
        f.pose.x_mm = (int32_t)tl_fz_u32(&fz);
        f.pose.y_mm = (int32_t)tl_fz_u32(&fz);
        if (v & 1u) {
            f.pose.x_mm %= 5000;
            f.pose.y_mm %= 5000;
        }
        f.pose.heading = (uint16_t)(v >> 16);
        f.n_bumps = (v >> 1) & 3u;
        for (i = 0; i < f.n_bumps; i++) {
            bumps[i].kind = (uint8_t)((v >> (4 + i)) & 1u);
            bumps[i].side = (uint8_t)((v >> (8 + 2 * i)) % 4u); /* 3 is invalid */
            bumps[i].reserved[0] = bumps[i].reserved[1] = 0;
        }
        f.bumps = bumps;
        before = tl_state_digest(&st);
        err = tl_step(&st, &f, &out);
        if (err != TL_OK) {
            if (err != TL_ERR_INPUT || tl_state_digest(&st) != before) {
                tl_fz_fail();
            }
            continue;
        }
        if (out.n_models > TL_MAX_MODELS ||
            (uint32_t)out.win_cols * out.win_rows > TL_MAX_WINDOWS) {
            tl_fz_fail();
        }
        for (i = 0; i < (uint32_t)out.win_cols * out.win_rows; i++) {
            if (out.windows[i].cls > TL_CLASS_OBSTACLE) {
                tl_fz_fail();
            }
        }
        for (i = 0; i < TL_MAP_CELLS; i++) {
            if (out.cost[i] == 253u) {
                tl_fz_fail();
            }
        }
    }
    return 0;
}
