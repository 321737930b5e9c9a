/*
 * Parsing of `travlearn sim` arguments (no I/O).
 *
 * May call: no other sim_*.c (it only includes sim_world.h for the limits).
 */
#include "sim_args.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    int i, gt_opts = 0;
    memset(a, 0, sizeof(*a));
    a->width = TL_SIM_DEFAULT_WIDTH;
    a->height = TL_SIM_DEFAULT_HEIGHT;
    a->gt_points = TL_SIM_DEFAULT_GT_POINTS;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL, *eq;
        char name[32];
        size_t nl;
        uint64_t v;
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            a->help = 1;
            return TL_OK;
        }
        if (strcmp(arg, "--list") == 0) {
            a->list = 1;
            continue;
        }
        if (strncmp(arg, "--", 2) != 0) {
            return tl_sim_arg_fail(msg, msg_len, "unexpected argument '%s'", arg);
        }
        eq = strchr(arg, '=');
        nl = eq != NULL ? (size_t)(eq - arg) : strlen(arg);
        if (nl >= sizeof(name)) {
            return tl_sim_arg_fail(msg, msg_len, "unknown option '%s'", arg);
        }
        memcpy(name, arg, nl);
        name[nl] = '\0';
        if (strcmp(name, "--scenario") != 0 && strcmp(name, "--seed") != 0 &&
            strcmp(name, "--frames") != 0 && strcmp(name, "--size") != 0 &&
            strcmp(name, "--out") != 0 && strcmp(name, "--gt") != 0 &&
            strcmp(name, "--gt-points") != 0 && strcmp(name, "--gt-noise") != 0 &&
            strcmp(name, "--png-dir") != 0) {
            return tl_sim_arg_fail(msg, msg_len, "unknown option '%s'", name);
        }
        if (eq != NULL) {
            val = eq + 1;
        } else if (i + 1 < argc) {
            val = argv[++i];
        } else {
            return tl_sim_arg_fail(msg, msg_len, "%s needs a value", name);
        }
        if (*val == '\0') {
            return tl_sim_arg_fail(msg, msg_len, "%s needs a value", name);
        }
        if (strcmp(name, "--scenario") == 0) {
            a->scenario = val;
        } else if (strcmp(name, "--seed") == 0) {
            if (!tl_sim_parse_u64(val, UINT64_MAX, &a->seed)) {
                return tl_sim_arg_fail(msg, msg_len,
                                       "bad --seed '%s': expected a whole number 0..%llu", val,
                                       (unsigned long long)UINT64_MAX);
            }
            a->have_seed = 1;
        } else if (strcmp(name, "--frames") == 0) {
            if (!tl_sim_parse_u64(val, TL_SIM_MAX_FRAMES, &v) || v == 0u) {
                return tl_sim_arg_fail(msg, msg_len,
                                       "bad --frames '%s': expected a whole number 1..%u", val,
                                       TL_SIM_MAX_FRAMES);
            }
            a->frames = (uint32_t)v;
        } else if (strcmp(name, "--size") == 0) {
            int rc = tl_sim_parse_size(val, &a->width, &a->height, msg, msg_len);
            if (rc != TL_OK) {
                return rc;
            }
        } else if (strcmp(name, "--out") == 0) {
            a->out = val;
        } else if (strcmp(name, "--gt") == 0) {
            a->gt = val;
        } else if (strcmp(name, "--gt-points") == 0) {
            if (!tl_sim_parse_u64(val, TL_SIM_MAX_GT_POINTS, &v)) {
                return tl_sim_arg_fail(msg, msg_len,
                                       "bad --gt-points '%s': expected a whole number 0..%u", val,
                                       TL_SIM_MAX_GT_POINTS);
            }
            a->gt_points = (uint32_t)v;
            gt_opts = 1;
        } else if (strcmp(name, "--gt-noise") == 0) {
            if (tl_sim_parse_rate(val, &a->gt_noise_ppm) != TL_OK) {
                return tl_sim_arg_fail(msg, msg_len,
                                       "bad --gt-noise '%s': expected a rate from 0 to 1, e.g. 0.05",
                                       val);
            }
            gt_opts = 1;
        } else {
            a->png_dir = val;
        }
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
    if (a->out == NULL && a->png_dir == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "missing --out LOG.mcap");
    }
    if (gt_opts && a->gt == NULL) {
        return tl_sim_arg_fail(msg, msg_len, "--gt-points and --gt-noise need --gt GT.csv");
    }
    return TL_OK;
}
