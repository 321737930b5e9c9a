/*
 * The classification as images of the camera's size: class ids (mono8,
 * for programs: segmentation-style labels) and their colours (rgb8, for
 * people), beside the tinted camera image of log_outputs.c.
 */
#include "log_internal.h"

#include <string.h>

void tl_class_ids_image(const tl_output_t *out, uint32_t width, uint32_t height, uint8_t *ids)
{
    uint32_t win = out->window, cols = out->win_cols, rows = out->win_rows, r, c, y;
    memset(ids, TL_CLASS_IMAGE_NONE, (size_t)width * height);
    if (win == 0 || (uint64_t)cols * rows > TL_MAX_WINDOWS)
        return;
    for (r = 0; r < rows; r++) {
        uint32_t y0 = (uint32_t)out->win_top + r * win;
        for (c = 0; c < cols; c++) {
            uint32_t x0 = c * win, x1 = x0 + win;
            uint8_t cls = out->windows[r * cols + c].cls;
            if (x0 >= width)
                continue;
            if (x1 > width)
                x1 = width;
            for (y = y0; y < y0 + win && y < height; y++)
                memset(ids + (size_t)y * width + x0, cls, x1 - x0);
        }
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
