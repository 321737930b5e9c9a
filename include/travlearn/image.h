/*
 * travlearn port layer, OpenCV part (port/opencv/): image files, camera
 * capture and video files, and the labelling window.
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

/* ---- camera capture and video files (OpenCV videoio) ------------------ */

typedef enum {
    TL_CAPTURE_DEVICE = 0,      /* V4L2: "/dev/video0" or an index "0" */
    TL_CAPTURE_FILE = 1,        /* a video file (e.g. MJPG in AVI) */
    TL_CAPTURE_GSTREAMER = 2,   /* a GStreamer pipeline ending in appsink */
    TL_CAPTURE_SEQUENCE = 3     /* an image sequence, "dir/frame_%04d.png" */
} tl_capture_kind_t;

typedef struct {
    tl_capture_kind_t kind;
    const char *source;
    uint32_t width, height;     /* frames are resized to this (0, 0: as captured) */
    uint32_t channels;          /* 3: RGB8 colour; 1 with depth_bytes 2: 16-bit
                                   depth, kept unchanged (resized nearest) */
    uint32_t depth_bytes;       /* 1 or 2 */
    double fps;                 /* devices: asked for (0: the device's rate) */
} tl_capture_opts_t;

typedef struct tl_capture tl_capture_t;

/* Open a capture. TL_ERR_IO (msg names the source and the backend) when it
 * cannot be opened; TL_ERR_UNSUPPORTED without OpenCV. */
int tl_capture_open(tl_capture_t **c, const tl_capture_opts_t *o, char *msg, size_t msg_len);
/* The next frame, converted (BGR to RGB, resized with area averaging; depth
 * with nearest neighbour): 1 and *img (owned by the capture, valid until
 * the next read or close) with *pos_ms the stream's position of the frame
 * (files: its time in the file; -1 if the backend does not know); 0 at the
 * end of a file or sequence; < 0 when reading fails. */
int tl_capture_read(tl_capture_t *c, tl_img_t *img, double *pos_ms, char *msg, size_t msg_len);
/* The stream's frame rate (0 if unknown). */
double tl_capture_fps(const tl_capture_t *c);
void tl_capture_close(tl_capture_t *c);

/* A video file from RGB8 frames (for tests and recordings): fourcc such as
 * "MJPG" (in an .avi, OpenCV's own writer: needs no codec library). */
typedef struct tl_video_writer tl_video_writer_t;
int tl_video_writer_open(tl_video_writer_t **v, const char *path, const char *fourcc, double fps,
                         uint32_t width, uint32_t height, char *msg, size_t msg_len);
int tl_video_writer_write(tl_video_writer_t *v, const tl_img_t *rgb, char *msg, size_t msg_len);
void tl_video_writer_close(tl_video_writer_t *v);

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
