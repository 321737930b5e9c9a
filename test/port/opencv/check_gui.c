/*
 * The labelling window's image (tl_gui_render, port/opencv/gui_render.c),
 * drawn without a display: at every image size the judged pixel stays
 * visible. In the frame, no drawn pixel falls in the gap box around it (the
 * box equals the unmarked frame there), and the crosshair found by its
 * colour, as a screenshot test finds it, is centred on it; in the zoom
 * inset every neighbourhood pixel is a square of its exact colour, the
 * judged one at the centre the inset's ticks point at. At 1280 x 720 (shown
 * shrunk) the two sides of a post edge are told apart in the inset.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"
#include "travlearn/image.h"

/* Colours 16..239 from a hash: neighbours differ, and no pixel is black,
 * cyan or yellow (the crosshairs' colours). */
static tl_img_t noise_img(uint32_t w, uint32_t h)
{
    tl_img_t a;
    uint32_t x, y, c;
    memset(&a, 0, sizeof a);
    a.width = w;
    a.height = h;
    a.channels = 3;
    a.depth_bytes = 1;
    a.stride = w * 3u;
    a.data = malloc((size_t)a.stride * h);
    ck_assert_ptr_nonnull(a.data);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < 3; c++) {
                uint32_t v = (x * 73856093u) ^ (y * 19349663u) ^ (c * 83492791u);
                v ^= v >> 13;
                v *= 0x5bd1e995u;
                v ^= v >> 15;
                a.data[(size_t)y * a.stride + x * 3u + c] = (uint8_t)(16u + v % 224u);
            }
    return a;
}

static const uint8_t *px(const tl_img_t *m, uint32_t x, uint32_t y)
{
    return m->data + (size_t)y * m->stride + (size_t)x * 3u;
}

static int is_rgb(const uint8_t *p, uint32_t rgb)
{
    return p[0] == ((rgb >> 16) & 0xFFu) && p[1] == ((rgb >> 8) & 0xFFu) && p[2] == (rgb & 0xFFu);
}

/* The crosshair of colour rgb as a screenshot test finds it: the row and
 * the column holding the most pixels of that colour. 0, or -1 if absent. */
static int find_cross(const tl_img_t *m, uint32_t rgb, int32_t *cx, int32_t *cy)
{
    uint32_t x, y, best_r = 0, best_c = 0;
    uint32_t *cols = calloc(m->width, sizeof *cols);
    ck_assert_ptr_nonnull(cols);
    *cx = *cy = -1;
    for (y = 0; y < m->height; y++) {
        uint32_t n = 0;
        for (x = 0; x < m->width; x++)
            if (is_rgb(px(m, x, y), rgb)) {
                n++;
                cols[x]++;
            }
        if (n > best_r) {
            best_r = n;
            *cy = (int32_t)y;
        }
    }
    for (x = 0; x < m->width; x++)
        if (cols[x] > best_c) {
            best_c = cols[x];
            *cx = (int32_t)x;
        }
    free(cols);
    return best_r && best_c ? 0 : -1;
}

static void view_init(tl_gui_view_t *v, int32_t fx, int32_t fy)
{
    memset(v, 0, sizeof *v);
    v->max_w = 1024;
    v->max_h = 720;
    v->focus_x = fx;
    v->focus_y = fy;
    v->help = "g ground   o obstacle\nline two";
    v->info = "frame 0\npoint 1 of 4";
}

/* Everything the window promises about the focus pixel (fx, fy). */
static void check_focus(const tl_img_t *img, uint32_t fx, uint32_t fy)
{
    tl_gui_view_t v, bare;
    tl_gui_layout_t lay, lay0;
    tl_gui_mark_t marks[8];
    tl_img_t out, clean;
    char msg[256];
    int32_t cx, cy, i, j;
    uint32_t n = 0, r, z, x, y;
    /* labelled neighbours right next to the focus, and one farther away */
    static const int off[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {2, 2}, {-2, -1}, {1, 1},
                                  {40, 30}};
    for (i = 0; i < 8; i++) {
        int64_t mx = (int64_t)fx + off[i][0], my = (int64_t)fy + off[i][1];
        if (mx < 0 || my < 0 || mx >= img->width || my >= img->height)
            continue;
        marks[n].x = (uint32_t)mx;
        marks[n].y = (uint32_t)my;
        marks[n].rgb[0] = 255;
        marks[n].rgb[1] = 40;
        marks[n].rgb[2] = 40;
        n++;
    }
    view_init(&v, (int32_t)fx, (int32_t)fy);
    v.marks = marks;
    v.n_marks = n;
    ck_assert_int_eq(tl_gui_render(img, &v, &out, &lay, msg, sizeof msg), TL_OK);
    view_init(&bare, -1, -1);
    ck_assert_int_eq(tl_gui_render(img, &bare, &clean, &lay0, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(lay.view_w, lay0.view_w);
    ck_assert_uint_eq(lay.view_h, lay0.view_h);
    ck_assert_uint_eq(out.width, lay.width);
    ck_assert_uint_eq(out.height, lay.height);
    ck_assert(lay.view_w <= 1024 && lay.view_h <= 720);
    ck_assert(lay.view_w >= 1000 || lay.view_h >= 700);   /* fitted to the window */
    ck_assert_int_ge(lay.focus_wx, 0);
    ck_assert_int_lt(lay.focus_wx, (int32_t)lay.view_w);
    ck_assert_int_lt(lay.focus_wy, (int32_t)lay.view_h);

    /* the gap box: the focus pixel's footprint plus TL_GUI_GAP around it,
     * untouched by the crosshair and the marks (the view's pixels there are
     * those of the unmarked frame) */
    {
        /* the footprint is at least floor(scale) pixels wide */
        uint32_t fw = lay.scale_q16 >= 65536u ? lay.scale_q16 >> 16 : 1u;
        int32_t g = (int32_t)TL_GUI_GAP + ((int32_t)fw - 1) / 2;
        for (j = -g; j <= g; j++)
            for (i = -g; i <= g; i++) {
                int32_t wx = lay.focus_wx + i, wy = lay.focus_wy + j;
                if (wx < 0 || wy < 0 || wx >= (int32_t)lay.view_w || wy >= (int32_t)lay.view_h)
                    continue;
                ck_assert_msg(memcmp(px(&out, (uint32_t)wx, (uint32_t)wy),
                                     px(&clean, (uint32_t)wx, (uint32_t)wy), 3) == 0,
                              "%ux%u focus (%u,%u): window pixel (%d,%d) in the gap is drawn over",
                              img->width, img->height, fx, fy, wx, wy);
            }
    }
    /* enlarged or 1:1, the window pixel at the centre is the pixel itself */
    if (lay.scale_q16 >= 65536u)
        ck_assert_msg(memcmp(px(&out, (uint32_t)lay.focus_wx, (uint32_t)lay.focus_wy),
                             px(img, fx, fy), 3) == 0,
                      "%ux%u focus (%u,%u): window pixel (%d,%d) is not the pixel's colour",
                      img->width, img->height, fx, fy, lay.focus_wx, lay.focus_wy);

    /* the crosshair, found by its colour, is centred on the pixel */
    ck_assert_int_eq(find_cross(&out, TL_GUI_CROSS_RGB, &cx, &cy), 0);
    ck_assert_msg(cx == lay.focus_wx && cy == lay.focus_wy,
                  "%ux%u focus (%u,%u): crosshair found at (%d,%d), pixel at (%d,%d)", img->width,
                  img->height, fx, fy, cx, cy, lay.focus_wx, lay.focus_wy);

    /* the inset: every neighbourhood pixel a square of its exact colour */
    z = lay.inset_zoom;
    ck_assert_uint_eq(z % 2u, 1u);
    ck_assert_uint_eq(lay.inset_size % z, 0u);
    r = (lay.inset_size / z - 1u) / 2u;
    ck_assert_uint_ge(r, 4u);
    ck_assert_uint_ge(lay.inset_x, lay.view_w);       /* beside the frame, not over it */
    for (j = -(int32_t)r; j <= (int32_t)r; j++)
        for (i = -(int32_t)r; i <= (int32_t)r; i++) {
            int64_t ix = (int64_t)fx + i, iy = (int64_t)fy + j;
            if (ix < 0 || iy < 0 || ix >= img->width || iy >= img->height)
                continue;
            for (y = 0; y < z; y++)
                for (x = 0; x < z; x++) {
                    uint32_t wx = lay.inset_x + (uint32_t)(i + (int32_t)r) * z + x;
                    uint32_t wy = lay.inset_y + (uint32_t)(j + (int32_t)r) * z + y;
                    ck_assert_msg(memcmp(px(&out, wx, wy), px(img, (uint32_t)ix, (uint32_t)iy),
                                         3) == 0,
                                  "%ux%u focus (%u,%u): inset pixel (%d,%d) is not the image's",
                                  img->width, img->height, fx, fy, (int)ix, (int)iy);
                }
        }
    ck_assert(memcmp(px(&out, (uint32_t)lay.inset_cx, (uint32_t)lay.inset_cy), px(img, fx, fy),
                     3) == 0);
    ck_assert_int_eq(find_cross(&out, TL_GUI_INSET_CROSS_RGB, &cx, &cy), 0);
    ck_assert_int_eq(cx, lay.inset_cx);
    ck_assert_int_eq(cy, lay.inset_cy);

    /* the far mark is drawn (a ring of its colour near it) */
    if (fx + 40 < img->width && fy + 30 < img->height) {
        uint32_t found = 0;
        int32_t mx = lay.focus_wx + (int32_t)(((uint64_t)40 * lay.scale_q16) >> 16);
        int32_t my = lay.focus_wy + (int32_t)(((uint64_t)30 * lay.scale_q16) >> 16);
        for (j = -40; j <= 40; j++)
            for (i = -40; i <= 40; i++) {
                int32_t wx = mx + i, wy = my + j;
                if (wx >= 0 && wy >= 0 && wx < (int32_t)lay.view_w && wy < (int32_t)lay.view_h)
                    found += (uint32_t)is_rgb(px(&out, (uint32_t)wx, (uint32_t)wy), 0xFF2828u);
            }
        ck_assert_uint_gt(found, 8u);
    }
    tl_img_free(&out);
    tl_img_free(&clean);
}

START_TEST(test_focus_visible_at_every_size)
{
    static const uint32_t sizes[][2] = {{64, 48},   {160, 120}, {320, 240},  {640, 480},
                                        {1280, 720}, {1920, 1080}, {200, 700}, {1000, 30}};
    size_t k;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        uint32_t w = sizes[k][0], h = sizes[k][1];
        tl_img_t img = noise_img(w, h);
        uint32_t pts[][2] = {{w / 2, h / 2}, {0, 0}, {w - 1, h - 1}, {w - 1, 0}, {0, h - 1},
                             {w / 3, h / 5}, {1, h - 2}};
        size_t i;
        for (i = 0; i < sizeof pts / sizeof pts[0]; i++)
            check_focus(&img, pts[i][0], pts[i][1]);
        tl_img_free(&img);
    }
}
END_TEST

/* A post edge at 1280 x 720, shown at 0.8: the last post pixel and the
 * first background pixel are told apart in the inset's centre. */
START_TEST(test_post_edge_at_1280x720)
{
    tl_img_t img = noise_img(1280, 720), out;
    tl_gui_view_t v;
    tl_gui_layout_t lay;
    char msg[256];
    uint32_t x, y, fx;
    for (y = 0; y < 720; y++)
        for (x = 600; x < 640; x++) { /* a dark post, 40 px wide */
            uint8_t *p = img.data + (size_t)y * img.stride + x * 3u;
            p[0] = 60;
            p[1] = 40;
            p[2] = 20;
        }
    for (fx = 639; fx <= 640; fx++) {
        view_init(&v, (int32_t)fx, 400);
        ck_assert_int_eq(tl_gui_render(&img, &v, &out, &lay, msg, sizeof msg), TL_OK);
        ck_assert_uint_lt(lay.scale_q16, 65536u);  /* shrunk to fit */
        ck_assert(memcmp(px(&out, (uint32_t)lay.inset_cx, (uint32_t)lay.inset_cy),
                         px(&img, fx, 400), 3) == 0);
        /* one pixel left of the centre square: the post in both cases */
        ck_assert(memcmp(px(&out, (uint32_t)lay.inset_cx - lay.inset_zoom, (uint32_t)lay.inset_cy),
                         px(&img, fx - 1, 400), 3) == 0);
        tl_img_free(&out);
    }
    tl_img_free(&img);
}
END_TEST

START_TEST(test_no_focus_and_bad_input)
{
    tl_img_t img = noise_img(32, 24), out, gray;
    tl_gui_view_t v;
    tl_gui_layout_t lay;
    char msg[256];
    int32_t cx, cy;
    view_init(&v, -1, -1);
    ck_assert_int_eq(tl_gui_render(&img, &v, &out, &lay, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(lay.focus_wx, -1);
    ck_assert_uint_eq(lay.inset_size, 0u);
    ck_assert_int_eq(find_cross(&out, TL_GUI_CROSS_RGB, &cx, &cy), -1);
    tl_img_free(&out);
    /* a focus outside the image is no focus */
    view_init(&v, 32, 0);
    ck_assert_int_eq(tl_gui_render(&img, &v, &out, &lay, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(lay.focus_wx, -1);
    tl_img_free(&out);
    ck_assert_int_eq(tl_gui_render(NULL, &v, &out, &lay, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_gui_render(&img, NULL, &out, &lay, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_gui_render(&img, &v, NULL, &lay, msg, sizeof msg), TL_ERR_NULL);
    gray = img;
    gray.channels = 1;
    ck_assert_int_eq(tl_gui_render(&gray, &v, &out, &lay, msg, sizeof msg), TL_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(msg, "RGB8"));
    ck_assert_ptr_null(out.data);
    gray = img;
    gray.stride = 3u * 32u - 1u;
    ck_assert_int_eq(tl_gui_render(&gray, &v, &out, &lay, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "stride"));
    tl_img_free(&img);
}
END_TEST

/* help and info may be NULL (image.h): no text band, no panel text. The
 * window once read the help text without looking (a crash). */
START_TEST(test_no_text)
{
    tl_img_t img = noise_img(64, 48), out, with;
    tl_gui_view_t v;
    tl_gui_layout_t lay;
    char msg[256];
    view_init(&v, 10, 10);
    ck_assert_int_eq(tl_gui_render(&img, &v, &with, &lay, msg, sizeof msg), TL_OK);
    v.help = NULL;
    v.info = NULL;
    ck_assert_int_eq(tl_gui_render(&img, &v, &out, &lay, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(out.width, with.width);
    ck_assert_uint_lt(out.height, with.height); /* no help band */
    check_focus(&img, 10, 10);
    tl_img_free(&out);
    tl_img_free(&with);
    tl_img_free(&img);
}
END_TEST

TL_SUITE("gui", test_focus_visible_at_every_size, test_post_edge_at_1280x720,
         test_no_focus_and_bad_input, test_no_text)
