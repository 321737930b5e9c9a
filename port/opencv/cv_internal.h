/*
 * What port/opencv's files share (not installed): the OpenCV primitives
 * that cv_opencv.cpp, the project's one C++ file, exports to the C files
 * beside it. Everything that is not an OpenCV call (file headers and size
 * limits, the window's layout and marks, the X window watch, key codes) is
 * plain C in img_file.c, gui_render.c and gui_window.c; the C++ file only
 * wraps OpenCV, converts between its BGR Mats and our RGB tl_img_t, and
 * turns every exception into a code and a message.
 *
 * Images passed in may be views into a larger image (stride above a row):
 * drawing is clipped to the view.
 */
#ifndef TRAVLEARN_CV_INTERNAL_H
#define TRAVLEARN_CV_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "travlearn/image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Decode a PNG/JPEG held in buf into want_channels x want_depth_bytes
 * (the combinations of tl_img_read), RGB order, rows packed, pixels
 * malloc'd. EXIF orientation is ignored (pixels stay registered with depth
 * images and recorded pixel coordinates). TL_ERR_CORRUPT with msg left
 * empty when nothing could be decoded (the caller says what the file was);
 * TL_ERR_UNSUPPORTED naming the layout when it decoded as another one;
 * other errors with msg prefixed by `what`. */
int tl_cv_decode(const uint8_t *buf, size_t len, uint32_t want_channels,
                 uint32_t want_depth_bytes, const char *what, tl_img_t *out, char *msg,
                 size_t msg_len);

/* Encode img (RGB8, gray8 or gray16; JPEG 8-bit only) as PNG (compression
 * 6) or JPEG (quality clamped to 1..100): fixed parameters, so the same
 * pixels give the same bytes with the same codec library. *buf malloc'd. */
int tl_cv_encode(const tl_img_t *img, int png, int quality, uint8_t **buf, size_t *len,
                 char *msg, size_t msg_len);

/* Shrink src into dst (both RGB8, dst's size and pixels allocated by the
 * caller) by area averaging. */
int tl_cv_resize_area(const tl_img_t *src, tl_img_t *dst);

/* A circle outline of the given thickness (8-connected), clipped to img. */
int tl_cv_circle(tl_img_t *img, int cx, int cy, int radius, uint32_t rgb, int thickness);

/* One line of text in the window's font, baseline-left at (x, y). */
int tl_cv_text(tl_img_t *img, const char *line, int x, int y, uint32_t rgb);

/* highgui: a window of that title (auto-sized); show an RGB8 image in it;
 * the next key as the backend gives it (waitKeyEx: <0 none within ms, ms <=
 * 0 waits forever); 1 while highgui says it is open and visible, else 0;
 * destroy it. None of them throws; errors are codes (open: with msg). */
int tl_cv_window_open(const char *title, char *msg, size_t msg_len);
int tl_cv_window_show(const char *title, const tl_img_t *rgb);
int tl_cv_window_key(int ms);
int tl_cv_window_visible(const char *title);
void tl_cv_window_destroy(const char *title);

#ifdef __cplusplus
}
#endif

#endif /* TRAVLEARN_CV_INTERNAL_H */
