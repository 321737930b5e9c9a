/*
 * travlearn codecs (port/codec/): lossless compression of what the core
 * consumes, for the log's FrameInput (log formats 3 and 4).
 *
 * Both codecs are integer-only and self-contained (no zlib, zstd or other
 * library): the same input gives the same bytes on every compiler and
 * architecture, and every build can read every log.
 *
 *  - Images (RGB8): planes G, R - G, B - G; each sample predicted by the
 *    median edge detector of LOCO-I / JPEG-LS from its left, upper and
 *    upper-left neighbours. Stream format 2 codes the residuals with
 *    static canonical Huffman tables, eight a plane chosen by the local
 *    activity, their code lengths sent first; format 1 (log format 3)
 *    corrects the prediction by the mean error of its context and codes
 *    it by adaptive Golomb-Rice codes (JPEG-LS's), flat areas as runs.
 *  - Range points (tl_point_t lists, in any order): each point's pixel
 *    from the previous point (rows of a depth image cost almost nothing),
 *    its label from its neighbours' labels, and its x, y, z from the
 *    points left of and above it in the image (linear along the row or
 *    planar over the row above, whichever predicted the previous point
 *    better), the residuals coded by adaptive Golomb-Rice codes.
 *
 * The stream formats are documented in the .c files; a stream starts with
 * a one-byte format version, so a later codec can read older streams.
 *
 * Decoders never read outside their input or write outside their output,
 * whatever the bytes, and every loop is bounded by the output's size;
 * damaged input gives TL_ERR_CORRUPT (garbage that happens to decode is
 * caught by the CRCs of the log's chunks, not here).
 */
#ifndef TRAVLEARN_CODEC_H
#define TRAVLEARN_CODEC_H

#include <stddef.h>
#include <stdint.h>
#include "travlearn/core.h"
#include "travlearn/port.h" /* error codes, tl_msgf */

#ifdef __cplusplus
extern "C" {
#endif

/* A growable output buffer the encoders append to (malloc'd, reused).
 * Free with tl_codec_buf_free. */
typedef struct {
    uint8_t *data;
    size_t len, cap;
} tl_codec_buf_t;
void tl_codec_buf_free(tl_codec_buf_t *b);

/* ---- images ------------------------------------------------------------- */

/* Image stream formats: 1 JPEG-LS (log format 3), 2 static Huffman
 * tables (log format 4; a table lookup a sample to decode). */
#define TL_IMAGE_FORMAT 2u

/* Encode a width x height RGB8 view (rows `stride` bytes apart) into out
 * (replacing its content), in stream format TL_IMAGE_FORMAT. TL_OK,
 * TL_ERR_NULL, TL_ERR_NOMEM. */
int tl_image_encode(const tl_image_t *img, tl_codec_buf_t *out);
/* The same in stream format 1 or 2 (older logs' and tests' streams);
 * TL_ERR_UNSUPPORTED for another. */
int tl_image_encode_format(const tl_image_t *img, uint32_t format, tl_codec_buf_t *out);
/* Decode a stream of either format into rgb (width * height * 3 bytes,
 * rows packed). TL_OK, or TL_ERR_CORRUPT / TL_ERR_UNSUPPORTED /
 * TL_ERR_NOMEM with msg saying why. */
int tl_image_decode(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                    uint8_t *rgb, char *msg, size_t msg_len);

/* ---- range points --------------------------------------------------------- */

/* Encode n points into out (replacing its content). origin (x, y, z mm;
 * may be NULL) is where the points' rays start, e.g. the camera: with it
 * the coder separates depth errors from the rest, which roughly halves the
 * cost of dense points (any value is lossless; a wrong one only costs
 * bits). TL_OK, TL_ERR_NULL, TL_ERR_NOMEM. */
int tl_points_encode(const tl_point_t *pts, uint32_t n, const int32_t *origin,
                     tl_codec_buf_t *out);
/* Decode n points (their count travels beside the stream). TL_OK, or
 * TL_ERR_CORRUPT / TL_ERR_UNSUPPORTED / TL_ERR_NOMEM with msg. */
int tl_points_decode(const uint8_t *data, size_t len, uint32_t n, tl_point_t *pts, char *msg,
                     size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_CODEC_H */
