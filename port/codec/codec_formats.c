/*
 * Which image stream a call writes and reads: tl_image_encode writes
 * format 2 (codec_image_huff.c), tl_image_encode_format either; the
 * decoder reads both, by the stream's first byte (format 1 is what logs
 * of format 3 hold, codec_image.c).
 */
#include "codec_internal.h"

int tl_image_encode_format(const tl_image_t *img, uint32_t format, tl_codec_buf_t *out)
{
    if (img == NULL || out == NULL || (img->data == NULL && img->width && img->height)) {
        return TL_ERR_NULL;
    }
    if (format == TL_IMAGE_FORMAT_LOCO) {
        return tl_image_encode_loco(img, out);
    }
    if (format == TL_IMAGE_FORMAT_HUFF) {
        return tl_image_encode_huff(img, out);
    }
    return TL_ERR_UNSUPPORTED;
}

int tl_image_encode(const tl_image_t *img, tl_codec_buf_t *out)
{
    return tl_image_encode_format(img, TL_IMAGE_FORMAT, out);
}

int tl_image_decode(const uint8_t *data, size_t len, uint32_t width, uint32_t height,
                    uint8_t *rgb, char *msg, size_t msg_len)
{
    if (data == NULL || (rgb == NULL && width && height)) {
        tl_msgf(msg, msg_len, "image: NULL data");
        return TL_ERR_NULL;
    }
    if (len < 1u) {
        tl_msgf(msg, msg_len, "image: no data (a stream has at least its format byte)");
        return TL_ERR_CORRUPT;
    }
    if (data[0] == TL_IMAGE_FORMAT_LOCO) {
        return tl_image_decode_loco(data, len, width, height, rgb, msg, msg_len);
    }
    if (data[0] == TL_IMAGE_FORMAT_HUFF) {
        return tl_image_decode_huff(data, len, width, height, rgb, msg, msg_len);
    }
    tl_msgf(msg, msg_len, "image: stream format %u, this build reads %u and %u",
            (unsigned)data[0], (unsigned)TL_IMAGE_FORMAT_LOCO, (unsigned)TL_IMAGE_FORMAT_HUFF);
    return TL_ERR_UNSUPPORTED;
}
