/*
 * The classification as images of the camera's size: class ids (mono8,
 * for programs: segmentation-style labels) and their colours (rgb8, for
 * people), beside the tinted camera image of log_outputs.c.
 */
#include "log_internal.h"

#include <string.h>

void tl_class_ids_image(const tl_output_t *out, uint32_t width, uint32_t height, uint8_t *ids)
{
    uint32_t y, x;
    memset(ids, TL_CLASS_IMAGE_NONE, (size_t)width * height);
    /* each pixel the class of the window that scores it (tl_window_at) */
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++) {
            int32_t i = tl_window_at(out, x, y);
            if (i >= 0)
                ids[(size_t)y * width + x] = out->windows[i].cls;
        }
}

void tl_class_colors_image(const uint8_t *ids, size_t n, uint8_t *rgb)
{
    /* The paper's colours, as the tinted image: traversable yellow, not
     * traversable magenta; unknown mid grey; no window black. */
    static const uint8_t colors[4][3] = {
        {128, 128, 128}, {255, 255, 0}, {255, 0, 255}, {0, 0, 0}};
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned k = ids[i] <= TL_CLASS_OBSTACLE ? ids[i] : 3u;
        memcpy(rgb + i * 3u, colors[k], 3);
    }
}
