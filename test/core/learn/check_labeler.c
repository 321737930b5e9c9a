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


/* A scene: a surface sampled every 100 mm over x in [x0, x1), y in
 * [-1000, 1000), each point tagged with what a person would call it. */
#define SCENE_MAX 8192
typedef struct {
    tl_point_t p[SCENE_MAX];
    uint8_t want[SCENE_MAX];
    uint32_t n;
} scene_t;

static scene_t scn;

typedef int32_t (*surface_fn)(int32_t x);

static void add(scene_t *s, int32_t x, int32_t y, int32_t z, uint8_t want)
{
    ck_assert_uint_lt(s->n, SCENE_MAX);
    s->p[s->n] = tl_pt(x, y, z);
    s->want[s->n++] = want;
}

static void add_surface(scene_t *s, int32_t x0, int32_t x1, surface_fn z)
{
    int32_t x, y;
    for (x = x0; x < x1; x += 100)
        for (y = -1000; y < 1000; y += 100)
            add(s, x, y, z(x), TL_LABEL_GROUND);
}

/* A column of points (a trunk, a post) on the cell at (x, y): from z0 to z1
 * above the wheel plane, every 100 mm. */
static void add_column(scene_t *s, int32_t x, int32_t y, int32_t z0, int32_t z1)
{
    int32_t z;
    for (z = z0; z <= z1; z += 100) {
        add(s, x, y, z, TL_LABEL_OBSTACLE);
        add(s, x + 100, y + 100, z + 50, TL_LABEL_OBSTACLE);
    }
}

/* The cell (TL_CELL_MM, the pose at the origin) a point falls in. */
static int32_t floor_cell(int32_t mm)
{
    return mm >= 0 ? mm / TL_CELL_MM : -((-mm + TL_CELL_MM - 1) / TL_CELL_MM);
}
static int64_t cell_of(const tl_point_t *p)
{
    return (int64_t)floor_cell(p->x_mm) * 100000 + floor_cell(p->y_mm);
}

/* Label the scene (the pose at the origin, wheel plane z = 0) and count
 * the points whose label is not the one wanted. Ground wanted in a cell
 * that also holds a wanted obstacle coming down to within
 * label_obstacle_height_mm of it (a trunk's foot; not a crown over the
 * ground) is wanted unlabelled: the labeller cannot tell the obstacle's
 * foot from the ground beside it (the scenes' trunks outnumber the ground
 * points in their cells: mostly obstacle). */
static uint32_t label_scene(scene_t *s, const tl_config_t *cfg)
{
    tl_pose_t pose;
    uint32_t i, j, wrong = 0;
    for (i = 0; i < s->n; i++) {
        if (s->want[i] != TL_LABEL_GROUND)
            continue;
        for (j = 0; j < s->n; j++)
            if (s->want[j] == TL_LABEL_OBSTACLE && cell_of(&s->p[j]) == cell_of(&s->p[i]) &&
                s->p[j].z_mm - s->p[i].z_mm <= cfg->label_obstacle_height_mm) {
                s->want[i] = TL_LABEL_NONE;
                break;
            }
    }
    memset(&pose, 0, sizeof(pose));
    ck_assert_int_eq(tl_label_points(&lab, cfg, &pose, s->p, s->n), TL_OK);
    for (i = 0; i < s->n; i++)
        wrong += s->p[i].label != s->want[i];
    return wrong;
}

static int32_t flat(int32_t x)
{
    (void)x;
    return 0;
}

/* 20% (11 degrees), up from x = 2 m: 1.6 m above the wheel plane at 10 m */
static int32_t ramp_up(int32_t x)
{
    return x < 2000 ? 0 : (x - 2000) / 5;
}

static int32_t ramp_down(int32_t x)
{
    return -ramp_up(x);
}

/* the 20% ramp to +1 m at 7 m, level to 8 m, then a 400 mm step up */
static int32_t ramp_step(int32_t x)
{
    return x < 7000 ? ramp_up(x) : (x < 8000 ? 1000 : 1400);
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
    p[4] = tl_pt(3100, 100, 1050);     /* 50 mm up in the tall cell: its foot or the ground beside it */
    p[5] = tl_pt(5000, 0, 1200);       /* 200 mm up, alone: ground */
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, p, 6), TL_OK);
    ck_assert_uint_eq(p[0].label, TL_LABEL_GROUND);
    ck_assert_uint_eq(p[1].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[2].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[3].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[4].label, TL_LABEL_NONE);
    ck_assert_uint_eq(p[5].label, TL_LABEL_GROUND);
    /* a tall cell that is not mostly obstacle (here half its points are
     * low) is ground with returns above it: its low points stay GROUND */
    p[5] = tl_pt(3120, 120, 1020);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, p, 6), TL_OK);
    ck_assert_uint_eq(p[2].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[3].label, TL_LABEL_OBSTACLE);
    ck_assert_uint_eq(p[4].label, TL_LABEL_GROUND);
    ck_assert_uint_eq(p[5].label, TL_LABEL_GROUND);
    /* the next call starts afresh: alone again, p[2] is ground */
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p[2], 1), TL_OK);
    ck_assert_uint_eq(p[2].label, TL_LABEL_GROUND);
}
END_TEST


START_TEST(test_ramp_is_ground)
{
    /* Ground rising and falling gently is ground however far it has left
     * the wheel plane; the labeller before the local ground (radius 0)
     * called everything 300 mm above the wheel plane an obstacle. */
    tl_config_t cfg;
    uint32_t i, high = 0;
    tl_config_default(&cfg);
    tl_labeler_init(&lab);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_up);
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
    for (i = 0; i < scn.n; i++)
        high += scn.p[i].z_mm > 300;
    cfg.label_ground_radius_mm = 0;
    ck_assert_uint_eq(label_scene(&scn, &cfg), high);
    ck_assert_uint_gt(high, scn.n / 2);
    tl_config_default(&cfg);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_down);
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
}
END_TEST

START_TEST(test_trunk_on_a_slope)
{
    /* Trunks standing on the ramps, 1 m above and 1 m below the wheel
     * plane, one with its base hidden (points from 400 mm up only): every
     * trunk point above the ground is an obstacle, the ground beside them
     * is ground (in the cells of a trunk standing there: unlabelled). */
    tl_config_t cfg;
    tl_config_default(&cfg);
    tl_labeler_init(&lab);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_up);
    add_column(&scn, 7000, 0, 1000 + 200, 1000 + 2000);       /* ground there: 1000 */
    add_column(&scn, 8000, -600, 1200 + 400, 1200 + 1500);   /* base hidden */
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_down);
    add_column(&scn, 7000, 0, -1000 + 400, -1000 + 2000);     /* base hidden, below the wheel plane */
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
    /* measured from the wheel plane, the lower part of that trunk (up to
     * 300 mm above it) was ground */
    cfg.label_ground_radius_mm = 0;
    ck_assert_uint_gt(label_scene(&scn, &cfg), 0);
}
END_TEST

START_TEST(test_step)
{
    /* Up the ramp to a level 1 m above the wheel plane, then a 400 mm step
     * (more than the wheels climb): the ramp and the level are ground, the
     * top of the step is an obstacle. A 200 mm step onto the level ground
     * stays ground: it is within label_obstacle_height_mm of the ground
     * beside it. */
    tl_config_t cfg;
    uint32_t i;
    tl_config_default(&cfg);
    tl_labeler_init(&lab);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_step);
    for (i = 0; i < scn.n; i++)
        if (scn.p[i].x_mm >= 8000)
            scn.want[i] = TL_LABEL_OBSTACLE;
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 5000, flat);
    for (i = 0; i < scn.n; i++)
        if (scn.p[i].x_mm >= 3000)
            scn.p[i].z_mm = 200;
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
}
END_TEST

/* Branches sloping from 1.5 m above the level 1 m up the ramp, over
 * x in [x0, x0 + 600), y in [-400, 400). */
static void add_crown(scene_t *s, int32_t x0)
{
    int32_t x, y;
    for (x = x0; x < x0 + 600; x += 100)
        for (y = -400; y < 400; y += 100)
            add(s, x, y, 1000 + 1500 + (x - x0) / 2, TL_LABEL_OBSTACLE);
}

START_TEST(test_overhang)
{
    /* Branches 1.5 to 2 m above the level ground 1 m up the ramp, over
     * ground points in the same cells: the branches are obstacles, the
     * ground under them is ground (the lowest points decide). So are
     * branches whose ground is hidden (no points below them at all). */
    tl_config_t cfg;
    tl_config_default(&cfg);
    tl_labeler_init(&lab);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 8000, ramp_step);
    add_crown(&scn, 7200);
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 7000, ramp_up);
    add_crown(&scn, 7000);
    ck_assert_uint_eq(label_scene(&scn, &cfg), 0);
}
END_TEST

START_TEST(test_nothing_near)
{
    /* Cells with no ground cell near stand on the wheel plane: a lone flat
     * patch 400 mm up is an obstacle, one 200 mm up or 500 mm down is
     * ground, a lone post from 400 mm up is an obstacle; the patch 400 mm
     * up beside ground 100 mm up stands 300 mm above it: ground. */
    tl_config_t cfg;
    tl_pose_t pose;
    tl_point_t p[6];
    uint32_t i;
    tl_config_default(&cfg);
    memset(&pose, 0, sizeof(pose));
    tl_labeler_init(&lab);
    p[0] = tl_pt(6000, 0, 400);
    p[1] = tl_pt(6050, 50, 420);
    p[2] = tl_pt(6000, 3000, 200);
    p[3] = tl_pt(6000, -3000, -500);
    p[4] = tl_pt(9000, 0, 400);     /* a post, base hidden */
    p[5] = tl_pt(9050, 50, 900);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, p, 6), TL_OK);
    for (i = 0; i < 6; i++)
        ck_assert_uint_eq(p[i].label, (i == 2 || i == 3) ? TL_LABEL_GROUND : TL_LABEL_OBSTACLE);
    p[1] = tl_pt(6050, 50, 390);
    p[2] = tl_pt(5800, 0, 100);     /* ground 100 mm up, the next cell */
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, p, 3), TL_OK);
    for (i = 0; i < 3; i++)
        ck_assert_uint_eq(p[i].label, TL_LABEL_GROUND);
}
END_TEST

START_TEST(test_order_independent)
{
    /* The same points in another order get the same labels. */
    tl_config_t cfg;
    static tl_point_t rev[SCENE_MAX];
    uint32_t i;
    tl_config_default(&cfg);
    tl_labeler_init(&lab);
    memset(&scn, 0, sizeof(scn));
    add_surface(&scn, 1000, 10000, ramp_step);
    add_column(&scn, 5000, 200, 600 + 300, 600 + 1800);
    add_column(&scn, 9000, -800, 1400 + 500, 1400 + 1500);
    for (i = 0; i < scn.n; i++)
        rev[i] = scn.p[scn.n - 1u - i];
    ck_assert_int_eq(label_scene(&scn, &cfg) <= scn.n, 1);
    {
        tl_pose_t pose;
        memset(&pose, 0, sizeof(pose));
        ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, rev, scn.n), TL_OK);
    }
    for (i = 0; i < scn.n; i++)
        ck_assert_uint_eq(rev[i].label, scn.p[scn.n - 1u - i].label);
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
    tl_config_default(&cfg);
    cfg.label_ground_radius_mm = 5001;
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p, 1), TL_ERR_CONFIG);
    tl_config_default(&cfg);
    cfg.label_ground_slope_permille = -1;
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p, 1), TL_ERR_CONFIG);
    /* points far outside the grid are labelled by height alone */
    tl_config_default(&cfg);
    p = tl_pt(2000000000, -2000000000, 2000000000);
    ck_assert_int_eq(tl_label_points(&lab, &cfg, &pose, &p, 1), TL_OK);
    ck_assert_uint_eq(p.label, TL_LABEL_OBSTACLE);
}
END_TEST

TL_SUITE("labeler", test_heights_and_spread, test_ramp_is_ground, test_trunk_on_a_slope,
         test_step, test_overhang, test_nothing_near, test_order_independent,
         test_bad_arguments)
