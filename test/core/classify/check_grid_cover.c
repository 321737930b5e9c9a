/* The window grid covers the whole image from the top margin down, at
 * resolutions whose sizes are and are not whole numbers of windows
 * (320 x 240, 640 x 480, 1280 x 720, KITTI's 1242 x 375), and the windows
 * placed against the right and top edges (overlapping their neighbours) get
 * the features of exactly their pixels. */
#include <string.h>
#include "tl_check.h"
#include "tl_internal.h"

typedef struct {
    uint16_t w, h;
    int32_t fx, cx, cy; /* milli-pixels */
    int32_t height_mm;
    uint16_t pitch;
} gc_camera_t;

static const gc_camera_t gc_cameras[] = {
    {320, 240, 160000, 160000, 120000, 1000, TL_DEG(10)},
    {640, 480, 320000, 320000, 240000, 1000, TL_DEG(10)},
    {1280, 720, 640000, 640000, 360000, 2000, TL_DEG(7)},
    /* KITTI image_02 (2011_09_26): level, 1.65 m */
    {1242, 375, 721538, 609559, 172854, 1650, 0},
};

static uint8_t gc_rgb[1280 * 720 * 3];

static void gc_config(const gc_camera_t *cam, tl_config_t *cfg)
{
    tl_config_default(cfg);
    cfg->image_width = cam->w;
    cfg->image_height = cam->h;
    cfg->fx_milli = cfg->fy_milli = cam->fx;
    cfg->cx_milli = cam->cx;
    cfg->cy_milli = cam->cy;
    cfg->cam_height_mm = cam->height_mm;
    cfg->cam_pitch = cam->pitch;
}

static void gc_frame(const gc_camera_t *cam, tl_frame_t *f)
{
    uint32_t i, seed = 7u;
    for (i = 0; i < (uint32_t)cam->w * cam->h * 3u; i++) {
        seed = seed * 1103515245u + 12345u;
        gc_rgb[i] = (uint8_t)(seed >> 16);
    }
    memset(f, 0, sizeof(*f));
    f->image.width = cam->w;
    f->image.height = cam->h;
    f->image.stride = (uint32_t)cam->w * 3u;
    f->image.data = gc_rgb;
}

/* Every pixel at or below row top is scored by a window that contains it,
 * every window lies inside the image, and nothing above top is scored. */
static void gc_check_cover(const tl_output_t *out, uint32_t top)
{
    uint32_t x, y, i, n = (uint32_t)out->win_cols * out->win_rows;
    ck_assert_uint_gt(n, 0);
    ck_assert_uint_le(out->win_top, top);
    for (i = 0; i < n; i++) {
        uint32_t x0, y0;
        tl_window_origin(out, i, &x0, &y0);
        ck_assert_uint_le(x0 + out->window, out->image_width);
        ck_assert_uint_le(y0 + out->window, out->image_height);
        ck_assert_uint_ge(y0, out->win_top);
    }
    for (y = 0; y < out->image_height; y++) {
        for (x = 0; x < out->image_width; x++) {
            int32_t k = tl_window_at(out, x, y);
            uint32_t x0, y0;
            if (y < out->win_top) {
                ck_assert_int_eq(k, -1);
                continue;
            }
            ck_assert_int_ge(k, 0);
            tl_window_origin(out, (uint32_t)k, &x0, &y0);
            ck_assert(x >= x0 && x < x0 + out->window);
            ck_assert_msg(y >= y0 && y < y0 + out->window, "(%u, %u): window %d at (%u, %u), top %u rows %u", x, y, k, x0, y0, out->win_top, out->win_rows);
        }
    }
    ck_assert_int_eq(tl_window_at(out, out->image_width, out->image_height - 1u), -1);
    ck_assert_int_eq(tl_window_at(out, 0, out->image_height), -1);
}

START_TEST(test_default_grid_covers_the_image)
{
    const gc_camera_t *cam = &gc_cameras[_i];
    tl_config_t cfg;
    tl_frame_t f;
    tl_state_t *st;
    tl_output_t *out = malloc(sizeof(*out));
    ck_assert_ptr_nonnull(out);
    gc_config(cam, &cfg);
    st = tl_check_state(&cfg);
    gc_frame(cam, &f);
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    ck_assert_uint_eq(out->image_width, cam->w);
    ck_assert_uint_eq(out->image_height, cam->h);
    /* the default margin classifies the whole image */
    gc_check_cover(out, 0);
    free(out);
    free(st);
}
END_TEST

/* A finite margin: every pixel from horizon - margin down is covered, the
 * top row starting exactly there (with margin 0 it starts at the horizon,
 * so 5 px of margin start it 5 rows higher). */
static uint32_t gc_top(const gc_camera_t *cam, int16_t margin, tl_output_t *out)
{
    tl_config_t cfg;
    tl_frame_t f;
    tl_state_t *st;
    gc_config(cam, &cfg);
    cfg.horizon_margin_px = margin;
    st = tl_check_state(&cfg);
    gc_frame(cam, &f);
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    free(st);
    return out->win_top;
}

START_TEST(test_margin_grid_covers_below_the_margin)
{
    const gc_camera_t *cam = &gc_cameras[_i];
    tl_output_t *out = malloc(sizeof(*out));
    uint32_t horizon;
    ck_assert_ptr_nonnull(out);
    horizon = gc_top(cam, 0, out);
    ck_assert_uint_gt(horizon, 5); /* all four cameras see sky */
    gc_check_cover(out, horizon);
    ck_assert_uint_eq(gc_top(cam, 5, out), horizon - 5u);
    gc_check_cover(out, horizon - 5u);
    free(out);
}
END_TEST

/* Before each window row is matched, its histograms are those of its own
 * pixels (the reference tl_window_features at tl_window_origin), for the
 * overlapping last column and top row too. */
typedef struct {
    tl_state_t *st;
    const tl_image_t *img;
    uint32_t row, checked;
} gc_hook_t;

static void gc_hook(void *ctx, tl_stage_t stage)
{
    gc_hook_t *h = (gc_hook_t *)ctx;
    tl_state_t *st = h->st;
    uint32_t c, f, b, hist[4][8], csum;
    if (stage != TL_STAGE_MATCH) {
        return;
    }
    for (c = 0; c < st->win_cols; c++) {
        uint32_t x0, y0;
        tl_grid_origin(st, h->row * st->win_cols + c, &x0, &y0);
        tl_window_features(st, h->img, x0, y0, st->win_edge, st->win_edge, hist, &csum);
        for (f = 0; f < 4u; f++) {
            for (b = 0; b < 8u; b++) {
                ck_assert_uint_eq(st->win_hist[c][f * 8u + b], hist[f][b]);
            }
        }
        ck_assert_uint_eq(st->win_contrast[c], csum);
        h->checked++;
    }
    h->row++;
}

START_TEST(test_edge_windows_see_their_own_pixels)
{
    const gc_camera_t *cam = &gc_cameras[_i];
    tl_config_t cfg;
    tl_frame_t f;
    tl_state_t *st;
    tl_output_t *out = malloc(sizeof(*out));
    gc_hook_t h;
    ck_assert_ptr_nonnull(out);
    gc_config(cam, &cfg);
    st = tl_check_state(&cfg);
    gc_frame(cam, &f);
    h.st = st;
    h.img = &f.image;
    h.row = 0;
    h.checked = 0;
    tl_set_stage_hook(st, gc_hook, &h);
    ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
    ck_assert_uint_eq(h.row, st->win_rows);
    ck_assert_uint_eq(h.checked, (uint32_t)st->win_rows * st->win_cols);
    free(out);
    free(st);
}
END_TEST

/* A hand-made grid: 37 x 21 with 8 px windows from row 5: 5 columns (the
 * last at 29) and 2 rows (the top one at 5, overlapping the one at 13). */
START_TEST(test_origin_and_lookup_rule)
{
    tl_output_t *out = calloc(1, sizeof(*out));
    uint32_t x0, y0;
    ck_assert_ptr_nonnull(out);
    out->window = 8;
    out->win_cols = 5;
    out->win_rows = 2;
    out->win_top = 5;
    out->image_width = 37;
    out->image_height = 21;
    tl_window_origin(out, 4, &x0, &y0);
    ck_assert_uint_eq(x0, 29);
    ck_assert_uint_eq(y0, 5);
    tl_window_origin(out, 9, &x0, &y0);
    ck_assert_uint_eq(x0, 29);
    ck_assert_uint_eq(y0, 13);
    tl_window_origin(out, 3, &x0, &y0);
    ck_assert_uint_eq(x0, 24);
    ck_assert_int_eq(tl_window_at(out, 31, 12), 3);      /* the tiling first */
    ck_assert_int_eq(tl_window_at(out, 33, 12), 4);      /* last column, top row */
    ck_assert_int_eq(tl_window_at(out, 30, 13), 5 + 3);  /* the tiling first */
    ck_assert_int_eq(tl_window_at(out, 36, 20), 9);
    ck_assert_int_eq(tl_window_at(out, 0, 4), -1);
    gc_check_cover(out, 5);
    /* a grid that does not fit its image is none */
    out->win_rows = 1;
    ck_assert_int_eq(tl_window_at(out, 0, 20), -1);
    free(out);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("grid_cover");
    TCase *tc = tcase_create("core");
    const int n = (int)(sizeof(gc_cameras) / sizeof(gc_cameras[0]));
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, test_default_grid_covers_the_image, 0, n);
    tcase_add_loop_test(tc, test_margin_grid_covers_below_the_margin, 0, n);
    tcase_add_loop_test(tc, test_edge_windows_see_their_own_pixels, 0, n);
    tcase_add_test(tc, test_origin_and_lookup_rule);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
