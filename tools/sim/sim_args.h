/*
 * Command line of `travlearn sim`, parsed without I/O so that tests can
 * check every refusal and its message.
 */
#ifndef TRAVLEARN_SIM_ARGS_H
#define TRAVLEARN_SIM_ARGS_H

#include <stddef.h>
#include <stdint.h>

#include "common/cli.h"

#define TL_SIM_MAX_FRAMES 1000000u
#define TL_SIM_MAX_GT_POINTS 10000u

typedef struct {
    const char *scenario;
    uint64_t seed;
    int have_seed;
    uint32_t frames;            /* 0: the route's length */
    uint32_t width, height;
    const char *out;            /* LOG.mcap */
    const char *gt;             /* GT.csv or NULL */
    uint32_t gt_points;         /* per frame */
    uint32_t gt_noise_ppm;      /* label noise, parts per million */
    const char *png_dir;        /* debug pictures or NULL */
    const char *models;         /* model set the sim's core starts from, or NULL */
    const char *save_models;    /* where to save the core's models at the end, or NULL */
    int list, help;
    int verbosity;              /* -1 --quiet, 0, 1 --verbose */
    tl_cli_args_t cli;          /* the parsed command line (for tl_cli_check_files) */
} tl_sim_args_t;

/* argv[0] is the subcommand name. Returns TL_OK, or TL_ERR_INPUT with msg
 * naming the bad argument. The options are sim's table in
 * tools/common/cli_tables.c (tl_cli_sim), parsed by tl_cli_parse; their
 * bounds there must stay those below (check_sim_args checks). */
int tl_sim_args_parse(int argc, char **argv, tl_sim_args_t *a, char *msg, size_t msg_len);

/* "WxH" (x or X), each 1..65535, within the core's capacity. */
int tl_sim_parse_size(const char *text, uint32_t *w, uint32_t *h, char *msg, size_t msg_len);
/* A rate 0..1 ("0.05", "5e-2", "0") as parts per million, rounded. */
int tl_sim_parse_rate(const char *text, uint32_t *ppm);

#endif /* TRAVLEARN_SIM_ARGS_H */
