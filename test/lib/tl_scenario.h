/*
 * Synthetic frames for the core's tests: textured appearances painted into
 * an image, and range points labelled from what was painted. Everything is
 * integer and seeded, so the frames are the same bits on every machine.
 */
#ifndef TL_SCENARIO_H
#define TL_SCENARIO_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"

typedef enum {
    TL_SCN_GRASS = 0,   /* green, coarse 4x4 blotches */
    TL_SCN_ORANGE = 1,  /* orange, fine per-pixel noise (plastic mesh) */
    TL_SCN_BLUE = 2,    /* blue-grey, smooth: never labelled */
    TL_SCN_SKY = 3
} tl_scn_look_t;

#define TL_SCN_W 160
#define TL_SCN_H 120
#define TL_SCN_MAX_POINTS 4096

typedef struct {
    uint8_t rgb[TL_SCN_W * TL_SCN_H * 3];
    tl_point_t points[TL_SCN_MAX_POINTS];
    tl_bump_t bumps[4];
} tl_scn_buffers_t;

/* The scenario camera: 160 x 120, everything else default. */
void tl_scn_config(tl_config_t *cfg);
/* Paint a rectangle of one look; seed varies the texture. */
void tl_scn_paint(uint8_t *rgb, uint32_t w, uint32_t h, uint32_t x0, uint32_t y0, uint32_t x1,
                  uint32_t y1, tl_scn_look_t look, uint32_t seed);
/* Add points on a 2-pixel grid over a rectangle, all with `label`, their
 * world positions spread over cells starting at world cell (cx, cy) so
 * that every 8 x 8 pixel block lands in one cell. Returns the new count. */
uint32_t tl_scn_points(tl_point_t *pts, uint32_t n, uint32_t max, uint32_t x0, uint32_t y0,
                       uint32_t x1, uint32_t y1, uint8_t label, int32_t cx, int32_t cy);
/* Frame k of the determinism scenario (moving vehicle, two appearances,
 * bumps, unlabelled and off-map points). */
void tl_scn_frame(uint32_t k, tl_scn_buffers_t *b, tl_frame_t *f);
/* Run `frames` frames of it through st (which the function initialises)
 * and return the digest of the final state and a digest chaining every
 * frame's output digest. Returns TL_OK or the first error. */
int tl_scn_run(tl_state_t *st, tl_output_t *out, tl_scn_buffers_t *b, uint32_t frames,
               uint64_t *state_digest, uint64_t *outputs_digest);

/* The same, starting from a saved model set (tl_models_load after tl_init;
 * NULL for none). */
int tl_scn_run_from(tl_state_t *st, tl_output_t *out, tl_scn_buffers_t *b, uint32_t frames,
                    const uint8_t *models, size_t models_len, uint64_t *state_digest,
                    uint64_t *outputs_digest);

#define TL_SCN_FRAMES 24

#endif
