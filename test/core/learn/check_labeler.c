/* The geometric obstacle labeller. */
#include <string.h>
#include "tl_check.h"

static tl_labeler_t lab;

static tl_point_t tl_pt(int32_t x, int32_t y, int32_t z)
{
    tl_point_t p;
    memset(&p, 0, sizeof(p));
    p.x_mm = x;
    p.y_mm = y;
    p.z_mm = z;
    return p;
}

START_TEST(test_heights_and_spread)
{
    tl_config_t cfg;
    tl_pose_t pose;
    tl_point_t p[6];
    tl_config_default(&cfg);
    memset(&pose, 0, sizeof(pose));
    pose.z_mm = 1000;                  /* wheel plane at 1 m */
    tl_labeler_init(&lab);
    p[0] = tl_pt(2000, 0, 1000);       /* on the ground */
    p[1] = tl_pt(2000, 400, 1400);     /* 400 mm up: obstacle */
    p[2] = tl_pt(3000, 0, 1150);       /* 150 mm up in a cell that also has... */
    p[3] = tl_pt(3050, 50, 1700);      /* ...a 700 mm point: a tall cell */
    p[4] = tl_pt(3100, 100, 1050);     /* 50 mm up in the tall cell: ground */
    p[5] = tl_pt(5000, 0, 1200);       /* 200 mm up, alone: ground */
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, p, 6), TL_OK);
    ck_assert_uint_eq(p[0].label, TL_LABEL_GROUND);
    ck_assert_uint_eq(p[1].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[2].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[3].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[4].label, TL_LABEL_GROUND);
    ck_assert_uint_eq(p[5].label, TL_LABEL_GROUND);
    /* the next call starts afresh: alone again, p[2] is ground */
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p[2], 1), TL_OK);
    ck_assert_uint_eq(p[2].label, TL_LABEL_GROUND);
}
END_TEST

START_TEST(test_bad_arguments)
{
    tl_config_t cfg;
    tl_pose_t pose;
    tl_point_t p = tl_pt(0, 0, 0);
    tl_config_default(&cfg);
    memset(&pose, 0, sizeof(pose));
    ck_assert_int_eq(tl_label_points(NULL, &cfg, &pose, &p, 1), TL_ERR_NULL);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, NULL, 1), TL_ERR_NULL);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, NULL, 0), TL_OK);
    cfg.window = 1;
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p, 1), TL_ERR_CONFIG);
    /* points far outside the grid are labelled by height alone */
    tl_config_default(&cfg);
    p = tl_pt(2000000000, -2000000000, 2000000000);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p, 1), TL_OK);
    ck_assert_uint_eq(p.label, TL_LABEL_OBSTACLE);
}
END_TEST

TL_SUITE("labeler", test_heights_and_spread, test_bad_arguments)
