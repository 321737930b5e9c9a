/*
 * The camera: an OpenCV capture (image.h) or a test pattern, at the core's
 * image size as RGB8, with capture times.
 *
 * Devices and pipelines are stamped with the clock when the frame is
 * handed over, and a gap of more than 1.5 frame periods between two frames
 * counts the frames it must have held as skipped. Files, sequences and
 * patterns stand in for a camera in tests: with realtime they are played at
 * their rate on the clock, and a loop too late for a frame skips it, as a
 * camera's driver would; without, they are read as fast as asked for and
 * stamped t0 + i / fps, so a run on them is the same every time.
 */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

struct tl_camera {
    tl_camera_opts_t o;
    tl_capture_t *cap;
    uint8_t *pattern;           /* pattern frames */
    uint64_t period_ns;
    uint64_t t0;                /* time of frame 0 */
    uint64_t index;             /* next frame of a file, sequence or pattern */
    uint64_t last_t;
    int live;                   /* a device or pipeline */
};

int tl_camera_open(tl_camera_t **out, const tl_camera_opts_t *o, char *msg, size_t msg_len)
{
    tl_camera_t *c;
    if (!out || !o)
        return TL_ERR_NULL;
    *out = NULL;
    if (o->width == 0 || o->height == 0) {
        tl_msgf(msg, msg_len, "camera: no image size (the core's image_width x image_height)");
        return TL_ERR_INPUT;
    }
    c = (tl_camera_t *)calloc(1, sizeof *c);
    if (!c)
        return TL_ERR_NOMEM;
    c->o = *o;
    c->live = o->kind == TL_CAMERA_CAPTURE &&
              (o->capture_kind == TL_CAPTURE_DEVICE || o->capture_kind == TL_CAPTURE_GSTREAMER);
    if (o->kind == TL_CAMERA_PATTERN) {
        c->pattern = (uint8_t *)malloc((size_t)o->width * o->height * 3u);
        if (!c->pattern) {
            free(c);
            return TL_ERR_NOMEM;
        }
    } else {
        tl_capture_opts_t co;
        int rc;
        memset(&co, 0, sizeof co);
        co.kind = o->capture_kind;
        co.source = o->source;
        co.width = o->width;
        co.height = o->height;
        co.channels = 3;
        co.depth_bytes = 1;
        co.fps = o->fps;
        rc = tl_capture_open(&c->cap, &co, msg, msg_len);
        if (rc != TL_OK) {
            free(c);
            return rc;
        }
        if (c->o.fps <= 0)
            c->o.fps = tl_capture_fps(c->cap);
    }
    if (c->o.fps <= 0)
        c->o.fps = 10.0;
    c->period_ns = (uint64_t)(1e9 / c->o.fps + 0.5);
    *out = c;
    return TL_OK;
}

/* A pattern frame: diagonal bands that move one pixel a frame over a
 * two-tone ground, so the learner has texture and colour to work on. */
static void draw_pattern(tl_camera_t *c)
{
    uint32_t x, y, w = c->o.width, h = c->o.height;
    for (y = 0; y < h; y++) {
        uint8_t *row = c->pattern + (size_t)y * w * 3u;
        for (x = 0; x < w; x++) {
            uint32_t band = ((x + y + (uint32_t)c->index) / 8u) & 1u;
            int sky = y < h / 3u;
            row[3 * x + 0] = (uint8_t)(sky ? 120 : band ? 90 : 60);
            row[3 * x + 1] = (uint8_t)(sky ? 160 : band ? 140 : 100);
            row[3 * x + 2] = (uint8_t)(sky ? 220 : band ? 60 : 40);
        }
    }
}

int tl_camera_read(tl_camera_t *c, tl_image_t *img, uint64_t *t_ns, uint32_t *skipped,
                   char *msg, size_t msg_len)
{
    tl_img_t frame;
    uint32_t skip = 0;
    uint64_t now;
    int rc;
    if (!c || !img || !t_ns)
        return TL_ERR_NULL;
    if (skipped)
        *skipped = 0;
    if (c->index == 0 && !c->live)
        c->t0 = tl_clock_ns();
    if (!c->live && c->o.realtime) {
        /* Wait for this frame's time; a frame whose time has passed by a
         * whole period is skipped, as a camera would have overwritten it. */
        now = tl_clock_ns();
        while (c->index > 0 && now > c->t0 + (c->index + 1u) * c->period_ns &&
               !(c->pattern && c->o.frames && c->index >= c->o.frames)) {
            if (!c->pattern) {
                double pos;
                rc = tl_capture_read(c->cap, &frame, &pos, msg, msg_len);
                if (rc <= 0) {
                    if (skipped)
                        *skipped = skip; /* the end passed over these too */
                    return rc;
                }
            }
            c->index++;
            skip++;
        }
        if (skipped)
            *skipped = skip;
        if (c->t0 + c->index * c->period_ns > now)
            tl_sleep_ns(c->t0 + c->index * c->period_ns - now);
    }
    if (c->pattern) {
        if (c->o.frames && c->index >= c->o.frames)
            return 0; /* *skipped already says what was passed over */
        draw_pattern(c);
        img->width = c->o.width;
        img->height = c->o.height;
        img->stride = (uint32_t)c->o.width * 3u;
        img->data = c->pattern;
    } else {
        double pos = -1.0;
        rc = tl_capture_read(c->cap, &frame, &pos, msg, msg_len);
        if (rc <= 0)
            return rc;
        if (frame.width != c->o.width || frame.height != c->o.height || frame.channels != 3) {
            tl_msgf(msg, msg_len, "%s: frame is %ux%u, not %ux%u RGB8", c->o.source,
                    (unsigned)frame.width, (unsigned)frame.height, (unsigned)c->o.width,
                    (unsigned)c->o.height);
            return TL_ERR_IMAGE_SIZE;
        }
        img->width = (uint16_t)frame.width;
        img->height = (uint16_t)frame.height;
        img->stride = frame.stride;
        img->data = frame.data;
    }
    if (c->live) {
        now = tl_clock_ns();
        if (c->last_t && now - c->last_t > c->period_ns + c->period_ns / 2u)
            skip += (uint32_t)((now - c->last_t + c->period_ns / 2u) / c->period_ns) - 1u;
        *t_ns = now;
    } else {
        *t_ns = c->t0 + c->index * c->period_ns;
    }
    c->last_t = *t_ns;
    c->index++;
    if (skipped)
        *skipped = skip;
    return 1;
}

void tl_camera_close(tl_camera_t *c)
{
    if (!c)
        return;
    tl_capture_close(c->cap);
    free(c->pattern);
    free(c);
}
