/*
 * Ground-truth point files: CSV with the header line
 *
 *     frame,x,y,label,labeler
 *
 * then one labelled pixel per line: frame is the 0-based frame index in the
 * log, x and y are the pixel column and row, label is G (ground), O
 * (obstacle) or U (unknown), labeler names who labelled it (1 to
 * TL_GT_LABELER_MAX characters out of letters, digits and . _ - + @).
 * The simulator (`travlearn sim --gt`) and the labelling GUI write this
 * format; the evaluation reads it.
 *
 * The reader accepts CRLF line ends, a UTF-8 byte-order mark, blank lines
 * and spaces around fields; anything else that is wrong is reported with
 * the file name and line number ("gt.csv:7: frame 120 is out of range ...").
 * The same pixel may appear several times (several labelers).
 */
#ifndef TRAVLEARN_GT_CSV_H
#define TRAVLEARN_GT_CSV_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "travlearn/port.h"  /* TL_ERR_IO, TL_ERR_FORMAT, TL_ERR_NOMEM */

#ifdef __cplusplus
extern "C" {
#endif

#define TL_GT_HEADER "frame,x,y,label,labeler"
#define TL_GT_LABELER_MAX 31u
/* Larger files are refused (TL_ERR_INPUT; tl_read_file: a regular file by
 * its size, a pipe or device after reading at most 4 KiB past this). 2^26
 * bytes are about three million points; reading one takes at most about
 * 5 x its size (the text, and 48 bytes a point of at least 10 bytes). */
#define TL_GT_MAX_FILE_BYTES (64u * 1024u * 1024u)

typedef struct {
    uint32_t frame;
    uint32_t x, y;
    char label;                             /* 'G', 'O' or 'U' */
    char labeler[TL_GT_LABELER_MAX + 1u];   /* NUL-terminated */
} tl_gt_point_t;

typedef struct {
    tl_gt_point_t *points;      /* malloc'd; free with tl_gt_set_free */
    size_t n, cap;
} tl_gt_set_t;

/* Checks the reader applies; 0 switches a check off. */
typedef struct {
    uint32_t n_frames;          /* frames in the log: frame must be < n_frames */
    uint32_t width, height;     /* image size: x < width, y < height */
} tl_gt_limits_t;

/* 1 when c is 'G', 'O' or 'U'. */
int tl_gt_label_valid(char c);
/* 1 when s is a valid labeler name. */
int tl_gt_labeler_valid(const char *s);

/* Parse CSV text of len bytes; source names it in messages (e.g. the
 * path). lim may be NULL (no checks). On success out holds the points (it
 * is reset first); on error out is empty and msg says where and what. */
int tl_gt_parse(const char *text, size_t len, const char *source, const tl_gt_limits_t *lim,
                tl_gt_set_t *out, char *msg, size_t msg_len);
/* Read a whole file (tl_read_file: TL_ERR_IO, TL_ERR_INPUT when larger than
 * TL_GT_MAX_FILE_BYTES, TL_ERR_NOMEM) and parse it as tl_gt_parse does. */
int tl_gt_read_file(const char *path, const tl_gt_limits_t *lim, tl_gt_set_t *out, char *msg,
                    size_t msg_len);
void tl_gt_set_free(tl_gt_set_t *s);

/* Writers. A point with an invalid label or labeler is refused
 * (TL_ERR_FORMAT) before anything is written. */
int tl_gt_write_header(FILE *f);
int tl_gt_write_point(FILE *f, const tl_gt_point_t *p);
/* Whole file: header then points, by the output policy (port.h: a
 * temporary file renamed over path), so a failed write never leaves a half
 * file under path. */
int tl_gt_write_file(const char *path, const tl_gt_point_t *pts, size_t n, char *msg,
                     size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_GT_CSV_H */
