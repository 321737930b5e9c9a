/*
 * travlearn port layer, OpenCV part (port/opencv/): image files and the
 * labelling window.
 *
 * OpenCV 4 has no C API (its C headers need C++11 and the imgcodecs C API
 * is gone), so port/opencv/cv_image.cpp is the only C++ file of the
 * project: it exports the plain C functions below and catches every
 * exception. A build without OpenCV (TL_WITH_OPENCV=OFF) links
 * port/opencv/cv_none.c instead, whose functions fail with a message.
 */
#ifndef TRAVLEARN_IMAGE_H
#define TRAVLEARN_IMAGE_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An image owned by the port layer: 1 or 3 channels (RGB order), 8 or 16
 * bits per channel, rows packed (stride = width * channels * bytes). */
typedef struct {
    uint32_t width, height;
    uint32_t channels;          /* 1 or 3 */
    uint32_t depth_bytes;       /* 1 or 2 */
    uint32_t stride;
    uint8_t *data;              /* malloc'd; free with tl_img_free */
} tl_img_t;

/* Read a PNG/JPEG. want_channels 3 gives RGB8 (colour converted from
 * OpenCV's BGR); 1 with depth 2 keeps a 16-bit single channel unchanged
 * (depth images). Returns TL_OK or a negative code with msg filled. Images
 * larger than max_w x max_h (0 = no limit) are refused without decoding
 * the pixels. */
int tl_img_read(const char *path, uint32_t want_channels, uint32_t want_depth_bytes,
                uint32_t max_w, uint32_t max_h, tl_img_t *out, char *msg, size_t msg_len);
/* Write a PNG (RGB8, gray8 or gray16). */
int tl_img_write_png(const char *path, const tl_img_t *img, char *msg, size_t msg_len);
void tl_img_free(tl_img_t *img);

/* A window for the labelling GUI (OpenCV highgui). */
int tl_gui_open(const char *title, char *msg, size_t msg_len);
/* Show an RGB8 image scaled (up or down, keeping its aspect) to fit
 * max_w x max_h, with `text` (may be NULL) drawn as a help line along the
 * bottom of the window. *scale_q16 (may be NULL) receives the scale used
 * (65536 = 1.0) so callers can map window pixels back to image pixels. */
int tl_gui_show(const char *title, const tl_img_t *rgb, uint32_t max_w, uint32_t max_h,
                const char *text, uint32_t *scale_q16);
/* Wait up to ms milliseconds for a key; returns the key code or -1. */
int tl_gui_wait_key(int ms);
void tl_gui_close(const char *title);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_IMAGE_H */
