/*
 * `travlearn sim` arguments (tools/sim/sim_args.c): what is accepted and
 * every refusal with its message.
 */
#include <stdint.h>
#include <string.h>

#include "tl_check.h"

#include "common/cli_tables.h"
#include "sim/sim_args.h"
#include "sim/sim_world.h"

/* ---- bad input: arguments ------------------------------------------------- */

/* Parse argv built from one string (space-separated). */
static int parse(const char *line, tl_sim_args_t *a, char *msg, size_t len)
{
    static char buf[512];
    char *argv[32];
    int argc = 0;
    char *p;
    strcpy(buf, line);
    argv[argc++] = (char *)"sim";
    for (p = strtok(buf, " "); p != NULL && argc < 32; p = strtok(NULL, " ")) {
        argv[argc++] = p;
    }
    return tl_sim_args_parse(argc, argv, a, msg, len);
}

static void expect_refusal(const char *line, const char *says)
{
    tl_sim_args_t a;
    char msg[256] = "";
    ck_assert_msg(parse(line, &a, msg, sizeof(msg)) == TL_ERR_INPUT, "accepted: %s", line);
    ck_assert_msg(strstr(msg, says) != NULL, "'%s': message '%s' lacks '%s'", line, msg, says);
}

START_TEST(test_argument_refusals)
{
    tl_sim_args_t a;
    char msg[256];
    uint32_t w, h, ppm;
    ck_assert_int_eq(parse("--scenario fences --seed 3 --out x.mcap", &a, msg, sizeof(msg)), TL_OK);
    ck_assert_str_eq(a.scenario, "fences");
    ck_assert(a.seed == 3u && a.have_seed);
    ck_assert_uint_eq(a.width, 320u);
    ck_assert_uint_eq(a.height, 240u);
    ck_assert_uint_eq(a.frames, 0u);
    ck_assert_uint_eq(a.gt_points, TL_SIM_DEFAULT_GT_POINTS);
    /* the table's defaults and bounds (tools/common/cli_tables.c) are the simulator's */
    ck_assert_uint_eq(a.width, TL_SIM_DEFAULT_WIDTH);
    ck_assert_uint_eq(a.height, TL_SIM_DEFAULT_HEIGHT);
    ck_assert(tl_cli_sim.opts[TL_SIM_FRAMES].umax == TL_SIM_MAX_FRAMES);
    ck_assert(tl_cli_sim.opts[TL_SIM_GT_POINTS].umax == TL_SIM_MAX_GT_POINTS);
    ck_assert(tl_cli_demo.opts[TL_DEMO_FRAMES].umax == TL_SIM_MAX_FRAMES);
    ck_assert_int_eq(parse("--scenario=posts --seed=18446744073709551615 --frames=5 --size=640x480 "
                           "--out=a.mcap --gt g.csv --gt-points 0 --gt-noise 0.05",
                           &a, msg, sizeof(msg)),
                     TL_OK);
    ck_assert(a.seed == UINT64_MAX);
    ck_assert_uint_eq(a.frames, 5u);
    ck_assert_uint_eq(a.width, 640u);
    ck_assert_uint_eq(a.height, 480u);
    ck_assert_uint_eq(a.gt_points, 0u);
    ck_assert_uint_eq(a.gt_noise_ppm, 50000u);
    ck_assert_int_eq(parse("--list", &a, msg, sizeof(msg)), TL_OK);
    ck_assert(a.list);
    ck_assert_int_eq(parse("--help", &a, msg, sizeof(msg)), TL_OK);
    ck_assert(a.help);

    expect_refusal("--scenario fences --seed 1 --size 320x --out x", "bad --size '320x'");
    expect_refusal("--scenario fences --seed 1 --size abc --out x", "expected WxH");
    expect_refusal("--scenario fences --seed 1 --size 0x240 --out x", "bad --size");
    expect_refusal("--scenario fences --seed 1 --size 320x240x3 --out x", "bad --size");
    expect_refusal("--scenario fences --seed 1 --size 2000x100 --out x", "capacity");
    expect_refusal("--scenario fences --seed 1 --size 16x16 --out x", "minimum");
    expect_refusal("--scenario fences --seed -1 --out x", "bad --seed '-1'");
    expect_refusal("--scenario fences --seed 18446744073709551616 --out x", "bad --seed");
    expect_refusal("--scenario fences --seed 1 --frames 0 --out x", "bad --frames '0'");
    expect_refusal("--scenario fences --seed 1 --frames 1x --out x", "bad --frames");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise 2", "bad --gt-noise '2'");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise -0.1", "bad --gt-noise");
    expect_refusal("--scenario fences --seed 1 --out x --gt g --gt-noise nan", "bad --gt-noise");
    expect_refusal("--scenario fences --seed 1 --out x --gt-points 3", "need --gt");
    expect_refusal("--scenario fences --seed 1 --out x --colour red", "unknown option '--colour'");
    expect_refusal("--scenario fences --seed 1 --out x extra", "unexpected argument 'extra'");
    expect_refusal("--scenario fences --seed", "--seed needs a value");
    expect_refusal("--scenario fences --seed= --out x", "--seed needs a value");
    expect_refusal("--seed 1 --out x", "missing --scenario");
    expect_refusal("--scenario fences --out x", "missing --seed");
    expect_refusal("--scenario fences --seed 1", "missing --out");

    ck_assert_int_eq(tl_sim_parse_size("1280X720", &w, &h, msg, sizeof(msg)), TL_OK);
    ck_assert(w == 1280u && h == 720u);
    ck_assert_int_eq(tl_sim_parse_rate("1", &ppm), TL_OK);
    ck_assert_uint_eq(ppm, 1000000u);
    ck_assert_int_eq(tl_sim_parse_rate("5e-2", &ppm), TL_OK);
    ck_assert_uint_eq(ppm, 50000u);
    ck_assert_int_eq(tl_sim_parse_rate("", &ppm), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_parse_rate("0.1x", &ppm), TL_ERR_INPUT);
}
END_TEST

TL_SUITE("sim_args", test_argument_refusals)
