/*
 * A folder frame's image files: decoded at their native size, checked
 * against it, and resized (resize.c) to the size the log holds. The folder
 * importer reads every frame through here, and so can a test that needs
 * exactly the pixels an import logged.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

/* The most the decoder may accept: the native size when it is larger than
 * the capacity (it is resized), else the capacity (a file of another size
 * than the native one is then named by check_size, or by the decoder as
 * beyond the capacity). */
static void native_size(const tl_resize_t *r, uint32_t *w, uint32_t *h)
{
    *w = TL_MAX_IMAGE_W;
    *h = TL_MAX_IMAGE_H;
    if (r != NULL && r->src_w > *w) {
        *w = r->src_w;
    }
    if (r != NULL && r->src_h > *h) {
        *h = r->src_h;
    }
}

static int check_size(const char *path, const tl_img_t *img, const tl_resize_t *r, char *msg,
                      size_t msg_len)
{
    if (r != NULL && r->src_w != 0 && (img->width != r->src_w || img->height != r->src_h)) {
        tl_msgf(msg, msg_len, "size mismatch: %s is %ux%u but the frames are %ux%u (camera_info)",
                path,
                (unsigned)img->width, (unsigned)img->height, (unsigned)r->src_w,
                (unsigned)r->src_h);
        return TL_ERR_IMAGE_SIZE;
    }
    return TL_OK;
}

/* Decode at the native size; nothing is kept on error. */
static int read_native(const char *path, uint32_t channels, uint32_t bytes, const tl_resize_t *r,
                       tl_img_t *img, char *msg, size_t msg_len)
{
    uint32_t w, h;
    int rc;
    native_size(r, &w, &h);
    rc = tl_img_read(path, channels, bytes, w, h, img, msg, msg_len);
    if (rc == TL_OK) {
        rc = check_size(path, img, r, msg, msg_len);
    }
    if (rc != TL_OK) {
        tl_img_free(img);
    }
    return rc;
}

int tl_import_read_color(const char *path, const tl_resize_t *r, tl_img_t *img, char *msg,
                         size_t msg_len)
{
    tl_img_t small;
    int rc = read_native(path, 3, 1, r, img, msg, msg_len);
    if (rc != TL_OK || !tl_resize_active(r)) {
        return rc;
    }
    small = *img;
    small.width = r->dst_w;
    small.height = r->dst_h;
    small.stride = r->dst_w * 3u;
    small.data = (uint8_t *)malloc((size_t)small.stride * small.height);
    if (small.data == NULL || tl_resize_rgb(r, img->data, img->stride, small.data,
                                            small.stride) != TL_OK) {
        free(small.data);
        tl_img_free(img);
        tl_msgf(msg, msg_len, "%s: out of memory resizing", path);
        return TL_ERR_NOMEM;
    }
    tl_img_free(img);
    *img = small;
    return TL_OK;
}

int tl_import_read_depth(const char *path, double scale, const tl_resize_t *r, tl_img_t *img,
                         tl_depth_view_t *view, char *msg, size_t msg_len)
{
    const uint16_t probe = 1;
    uint8_t first_byte;
    int rc = read_native(path, 1, 2, r, img, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    memset(view, 0, sizeof *view);
    view->width = img->width;
    view->height = img->height;
    view->stride = img->stride;
    view->kind = TL_DEPTH_U16;
    /* tl_img_read returns native-endian uint16 samples. */
    memcpy(&first_byte, &probe, 1);
    view->big_endian = (uint8_t)(first_byte == 0);
    view->data = img->data;
    view->units_per_metre = scale;
    if (tl_resize_active(r)) {
        tl_img_t small = *img;
        uint16_t *buf = (uint16_t *)malloc((size_t)r->dst_w * r->dst_h * sizeof *buf);
        tl_depth_view_t sv;
        if (buf == NULL) {
            tl_img_free(img);
            tl_msgf(msg, msg_len, "%s: out of memory resizing", path);
            return TL_ERR_NOMEM;
        }
        rc = tl_resize_depth(r, view, buf, &sv, msg, msg_len);
        tl_img_free(img);
        if (rc != TL_OK) {
            free(buf);
            return rc;
        }
        small.width = r->dst_w;
        small.height = r->dst_h;
        small.stride = r->dst_w * 2u;
        small.data = (uint8_t *)buf;
        *img = small;
        *view = sv;
    }
    return TL_OK;
}
