/*
 * travlearn port layer, OpenCV part (port/opencv/): image files, camera
 * capture and video files, and the labelling window.
 *
 * OpenCV 4 has no C API (its C headers need C++11 and the imgcodecs C API
 * is gone), so every OpenCV call is in port/opencv/cv_opencv.cpp, the only
 * C++ file of the project, which exports plain C functions and catches every
 * exception; the functions below are plain C on it (img_file.c, gui_render.c,
 * gui_window.c). A build without OpenCV
 * (TL_WITH_OPENCV=OFF) links port/opencv/cv_none.c instead, whose functions
 * fail with a message.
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
/* Encode in memory: format "png" (RGB8, gray8 or gray16, lossless) or
 * "jpg" (RGB8 or gray8; quality 1..100, clamped). *buf is malloc'd (free
 * it with free()). The same pixels and parameters give the same bytes with
 * the same codec library. */
int tl_img_encode(const tl_img_t *img, const char *format, int quality, uint8_t **buf,
                  size_t *len, char *msg, size_t msg_len);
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

/* ---- the labelling window (OpenCV highgui) ------------------------------- */

/* A labelled pixel drawn as a small ring in its label's colour (the pixel
 * itself stays visible in the ring's hole). */
typedef struct {
    uint32_t x, y;              /* image pixel */
    uint8_t rgb[3];
} tl_gui_mark_t;

/* What a window shows: the frame scaled to fit max_w x max_h (keeping its
 * aspect; 0 leaves that side free), and beside it a side panel with a zoom
 * inset of the focus pixel's neighbourhood and `info`.
 *
 * The focus pixel (the one being judged) is never covered: in the frame a
 * crosshair whose four arms stop TL_GUI_GAP window pixels from the pixel's
 * edge points at it; in the inset each image pixel is a square of `zoom`
 * window pixels, nearest neighbour (exact colours), the focus pixel in the
 * centre with a crosshair of its own whose arms stop outside its square.
 * The inset shows the frame's own pixels: marks are not drawn in it. */
typedef struct {
    uint32_t max_w, max_h;
    int32_t focus_x, focus_y;   /* the pixel being judged; -1, -1: none */
    uint32_t inset_radius;      /* the inset shows (2r+1)^2 image pixels; 0: default 8 */
    uint32_t inset_zoom;        /* window pixels per image pixel, odd; 0: default 13 */
    const tl_gui_mark_t *marks;
    size_t n_marks;
    const char *help;           /* a line along the bottom (may be NULL) */
    const char *info;           /* panel text under the inset, '\n' between lines (may be NULL) */
} tl_gui_view_t;

/* Where things are in the window image, for tests and for mapping window
 * pixels back to image pixels. The scaled frame is at (0, 0). */
typedef struct {
    uint32_t width, height;     /* the whole window image */
    uint32_t view_w, view_h;    /* the scaled frame */
    uint32_t scale_q16;         /* view / image, 65536 = 1.0 */
    int32_t focus_wx, focus_wy; /* window pixel at the centre of the focus pixel; -1 without */
    uint32_t inset_x, inset_y;  /* the inset's top-left corner */
    uint32_t inset_size;        /* its side, (2r+1) * zoom; 0 without a focus */
    uint32_t inset_zoom;
    int32_t inset_cx, inset_cy; /* window pixel at the centre of the focus pixel's square */
} tl_gui_layout_t;

/* The crosshairs' colours (RGB), each arm a 1-pixel line of this colour on
 * a 3-pixel black one; the gap between the arms and the pixel, in window
 * pixels. */
#define TL_GUI_CROSS_RGB 0x00FFFFu      /* cyan, in the frame */
#define TL_GUI_INSET_CROSS_RGB 0xFFFF00u /* yellow, in the inset */
#define TL_GUI_GAP 5u

/* Draw the window image of `view` over `rgb` (RGB8) into *out (allocated
 * here, RGB8; free with tl_img_free) without showing it. lay may be NULL.
 * Returns TL_OK or a negative code with msg filled. */
int tl_gui_render(const tl_img_t *rgb, const tl_gui_view_t *view, tl_img_t *out,
                  tl_gui_layout_t *lay, char *msg, size_t msg_len);

/* Open the window (TL_ERR_UNSUPPORTED with msg when no display can be
 * reached: Qt would abort otherwise). */
int tl_gui_open(const char *title, char *msg, size_t msg_len);
/* Render `view` over `rgb` and show it in the window; lay may be NULL. */
int tl_gui_show(const char *title, const tl_img_t *rgb, const tl_gui_view_t *view,
                tl_gui_layout_t *lay);
/* Wait up to ms milliseconds for a key; returns -1 (none), the character
 * of an ordinary key (1..255), or one of the codes below. */
#define TL_KEY_BACKSPACE 8
#define TL_KEY_ENTER 13
#define TL_KEY_ESCAPE 27
#define TL_KEY_DELETE 127
#define TL_KEY_LEFT 0x101
#define TL_KEY_RIGHT 0x102
#define TL_KEY_UP 0x103
#define TL_KEY_DOWN 0x104
#define TL_KEY_PAGE_UP 0x105
#define TL_KEY_PAGE_DOWN 0x106
#define TL_KEY_HOME 0x107
#define TL_KEY_END 0x108
#define TL_KEY_OTHER 0x1FF          /* any other special key */
int tl_gui_wait_key(int ms);
/* 1 while the window is open, 0 once it is closed (by the user or the
 * window manager): a caller waiting for keys should stop then. */
int tl_gui_is_open(const char *title);
void tl_gui_close(const char *title);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_IMAGE_H */
