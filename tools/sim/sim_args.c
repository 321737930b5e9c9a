/*
 * Parsing of `travlearn sim` arguments (no I/O): the common parser over
 * sim's table (tools/common/cli_tables.c), then what only sim checks.
 *
 * May call: no other sim_*.c (it only includes sim_world.h for the limits).
 */
#include "sim_args.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/cli_tables.h"
#include "sim_world.h"

static int tl_sim_arg_fail(char *msg, size_t msg_len, const char *fmt, ...)
{
    va_list ap;
    if (msg != NULL && msg_len > 0u) {
        va_start(ap, fmt);
        (void)vsnprintf(msg, msg_len, fmt, ap);
        va_end(ap);
    }
    return TL_ERR_INPUT;
}

/* Decimal digits only, at most max. */
static int tl_sim_parse_u64(const char *s, uint64_t max, uint64_t *out)
{
    uint64_t v = 0;
    if (s == NULL || *s == '\0') {
        return 0;
    }
    for (; *s != '\0'; s++) {
        uint64_t d;
        if (*s < '0' || *s > '9') {
            return 0;
        }
        d = (uint64_t)(*s - '0');
        if (v > (max - d) / 10u) {
            return 0;
        }
        v = v * 10u + d;
    }
    *out = v;
    return 1;
}

int tl_sim_parse_size(const char *text, uint32_t *w, uint32_t *h, char *msg, size_t msg_len)
{
    char buf[32];
    char *x;
    uint64_t vw, vh;
    if (text == NULL || strlen(text) >= sizeof(buf)) {
        return tl_sim_arg_fail(msg, msg_len, "bad --size '%s': expected WxH, e.g. 320x240",
                               text != NULL ? text : "");
    }
    strcpy(buf, text);
    x = strchr(buf, 'x');
    if (x == NULL) {
        x = strchr(buf, 'X');
    }
    if (x == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "bad --size '%s': expected WxH, e.g. 320x240", text);
    }
    *x = '\0';
    if (!tl_sim_parse_u64(buf, 65535u, &vw) || !tl_sim_parse_u64(x + 1, 65535u, &vh) || vw == 0u ||
        vh == 0u) {
        return tl_sim_arg_fail(msg, msg_len,
                               "bad --size '%s': expected WxH with whole numbers 1..65535, e.g. "
                               "320x240",
                               text);
    }
    if (vw > TL_MAX_IMAGE_W || vh > TL_MAX_IMAGE_H) {
        return tl_sim_arg_fail(msg, msg_len, "--size %s exceeds the core's capacity %ux%u", text,
                               TL_MAX_IMAGE_W, TL_MAX_IMAGE_H);
    }
    if (vw < TL_SIM_MIN_WIDTH || vh < TL_SIM_MIN_HEIGHT) {
        return tl_sim_arg_fail(msg, msg_len, "--size %s is below the simulator's minimum %ux%u",
                               text, TL_SIM_MIN_WIDTH, TL_SIM_MIN_HEIGHT);
    }
    *w = (uint32_t)vw;
    *h = (uint32_t)vh;
    return TL_OK;
}

int tl_sim_parse_rate(const char *text, uint32_t *ppm)
{
    char *end = NULL;
    double r;
    if (text == NULL || *text == '\0' || *text == ' ' || *text == '-' || *text == '+') {
        return TL_ERR_INPUT;
    }
    r = strtod(text, &end);
    if (end == text || *end != '\0' || !(r >= 0.0 && r <= 1.0)) {
        return TL_ERR_INPUT;
    }
    *ppm = (uint32_t)(r * 1e6 + 0.5);
    return TL_OK;
}

int tl_sim_args_parse(int argc, char **argv, tl_sim_args_t *a, char *msg, size_t msg_len)
{
    tl_cli_args_t *cp = &a->cli;
    int rc;
    memset(a, 0, sizeof(*a));
    rc = tl_cli_parse(&tl_cli_sim, argc, argv, cp, msg, msg_len);
    if (rc == TL_CLI_HELP) {
        a->help = 1;
        return TL_OK;
    }
    if (rc != TL_CLI_GO) {
        return TL_ERR_INPUT;
    }
    a->verbosity = cp->verbosity;
    a->list = tl_cli_given(cp, TL_SIM_LIST);
    a->scenario = tl_cli_text(cp, TL_SIM_SCENARIO);
    a->have_seed = tl_cli_given(cp, TL_SIM_SEED);
    a->seed = cp->v[TL_SIM_SEED].u;
    a->frames = (uint32_t)cp->v[TL_SIM_FRAMES].u;
    a->out = tl_cli_text(cp, TL_SIM_OUT);
    a->gt = tl_cli_text(cp, TL_SIM_GT);
    a->gt_points = (uint32_t)cp->v[TL_SIM_GT_POINTS].u;
    a->png_dir = tl_cli_text(cp, TL_SIM_PNG_DIR);
    a->models = tl_cli_text(cp, TL_SIM_MODELS);
    a->save_models = tl_cli_text(cp, TL_SIM_SAVE_MODELS);
    rc = tl_sim_parse_size(tl_cli_text(cp, TL_SIM_SIZE), &a->width, &a->height, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    if (tl_cli_given(cp, TL_SIM_GT_NOISE) &&
        tl_sim_parse_rate(tl_cli_text(cp, TL_SIM_GT_NOISE), &a->gt_noise_ppm) != TL_OK) {
        return tl_sim_arg_fail(msg, msg_len,
                               "bad --gt-noise '%s': expected a rate from 0 to 1, e.g. 0.05",
                               tl_cli_text(cp, TL_SIM_GT_NOISE));
    }
    if (a->list) {
        return TL_OK;
    }
    if (a->scenario == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "missing --scenario NAME (see --list)");
    }
    if (!a->have_seed) {
        return tl_sim_arg_fail(msg, msg_len, "missing --seed N");
    }
    if (a->out == NULL && a->png_dir == NULL && a->save_models == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "missing --out LOG.mcap");
    }
    if ((tl_cli_given(cp, TL_SIM_GT_POINTS) || tl_cli_given(cp, TL_SIM_GT_NOISE)) &&
        a->gt == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "--gt-points and --gt-noise need --gt GT.csv");
    }
    return TL_OK;
}
