/* Config defaults and validation: every bad field is named. */
#include <string.h>
#include "tl_check.h"

START_TEST(test_default_is_valid)
{
    tl_config_t c;
    const char *field = "x";
    tl_config_default(&c);
    ck_assert_int_eq(tl_config_check(&c, &field), TL_OK);
    ck_assert_ptr_null(field);
    ck_assert_uint_eq(c.min_points, 73);
    ck_assert_uint_eq(c.purity_permille, 950);
    ck_assert_uint_eq(c.window, 0);
    /* The automatic edge spans 0.1 radian: fx / 10, rounded, clamped. */
    ck_assert_uint_eq(tl_config_window(&c), 16);
    c.image_width = 1280;
    c.image_height = 720;
    c.fx_milli = 640000;
    ck_assert_uint_eq(tl_config_window(&c), 64);
    c.fx_milli = 721538; /* KITTI: 72 px, beyond TL_MAX_WINDOW */
    ck_assert_uint_eq(tl_config_window(&c), TL_MAX_WINDOW < 72 ? TL_MAX_WINDOW : 72);
    c.fx_milli = 30000;
    ck_assert_uint_eq(tl_config_window(&c), TL_MIN_WINDOW);
    c.fx_milli = 640000;
    c.image_height = 40;
    ck_assert_uint_eq(tl_config_window(&c), 40);
    c.window = 24;
    ck_assert_uint_eq(tl_config_window(&c), 24);
    ck_assert_uint_eq(tl_config_window(NULL), 0);
}
END_TEST

static void tl_expect_bad(tl_config_t c, const char *name)
{
    const char *field = NULL;
    ck_assert_int_eq(tl_config_check(&c, &field), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(field);
    ck_assert_str_eq(field, name);
}

START_TEST(test_bad_fields_named)
{
    tl_config_t d, c;
    tl_config_default(&d);
    c = d; c.image_width = TL_MAX_IMAGE_W + 1; tl_expect_bad(c, "image_width");
    c = d; c.image_height = 0; tl_expect_bad(c, "image_height");
    c = d; c.fx_milli = 0; tl_expect_bad(c, "fx_milli");
    c = d; c.cam_height_mm = 0; tl_expect_bad(c, "cam_height_mm");
    c = d; c.cam_pitch = TL_DEG(85); tl_expect_bad(c, "cam_pitch");
    c = d; c.min_points = 0; tl_expect_bad(c, "min_points");
    c = d; c.purity_permille = 500; tl_expect_bad(c, "purity_permille");
    c = d; c.window = TL_MIN_WINDOW - 1; tl_expect_bad(c, "window");
    c = d; c.window = TL_MAX_WINDOW + 1; tl_expect_bad(c, "window");
    c = d; c.remove_singletons = 2; tl_expect_bad(c, "remove_singletons");
    c = d; c.w_texture = 257; tl_expect_bad(c, "w_texture");
    c = d; c.w_color = c.w_intensity = c.w_texture = c.w_contrast = 0; tl_expect_bad(c, "w_color");
    c = d; c.obstacle_ratio_q16 = 0; tl_expect_bad(c, "obstacle_ratio_q16");
    c = d; c.max_range_mm = 0; tl_expect_bad(c, "max_range_mm");
    c = d; c.footprint_width_mm = -1; tl_expect_bad(c, "footprint_width_mm");
}
END_TEST

START_TEST(test_init_refuses_bad_config)
{
    tl_config_t c;
    tl_state_t *st = malloc(sizeof(*st));
    tl_config_default(&c);
    c.window = 3;
    ck_assert_int_eq(tl_init(st, &c), TL_ERR_CONFIG);
    ck_assert_int_eq(tl_init(NULL, &c), TL_ERR_NULL);
    ck_assert_int_eq(tl_init(st, NULL), TL_ERR_NULL);
    ck_assert_int_eq(tl_config_check(NULL, NULL), TL_ERR_NULL);
    ck_assert_str_eq(tl_strerror(TL_ERR_CONFIG), "invalid config");
    ck_assert_ptr_nonnull(tl_strerror(-12345));
    free(st);
}
END_TEST

TL_SUITE("config", test_default_is_valid, test_bad_fields_named, test_init_refuses_bad_config)
