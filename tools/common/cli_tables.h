/*
 * Every command's option table (defined in cli_tables.c): the ids by which
 * tools/cmd_<name>.c reads its options' values (tl_cli_args_t.v[id]), in
 * the order of the table and of --help.
 */
#ifndef TRAVLEARN_TOOLS_CLI_TABLES_H
#define TRAVLEARN_TOOLS_CLI_TABLES_H

#include "cli.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { TL_DEMO_SCENARIO, TL_DEMO_SEED, TL_DEMO_FRAMES, TL_DEMO_DIR, TL_DEMO_N_OPTS };

enum {
    TL_REPLAY_VERIFY,
    TL_REPLAY_OUT,
    TL_REPLAY_WITH_INPUTS,
    TL_REPLAY_MAP_OUT,
    TL_REPLAY_CONFIG,
    TL_REPLAY_MODELS,
    TL_REPLAY_SAVE_MODELS,
    TL_REPLAY_ON_CORRUPT,
    TL_REPLAY_N_OPTS
};
enum { TL_ON_CORRUPT_SKIP, TL_ON_CORRUPT_STOP }; /* --on-corrupt's choices */

enum { TL_INFO_N_OPTS };

enum {
    TL_SIM_SCENARIO,
    TL_SIM_SEED,
    TL_SIM_FRAMES,
    TL_SIM_SIZE,
    TL_SIM_OUT,
    TL_SIM_GT,
    TL_SIM_GT_POINTS,
    TL_SIM_GT_NOISE,
    TL_SIM_PNG_DIR,
    TL_SIM_MODELS,
    TL_SIM_SAVE_MODELS,
    TL_SIM_LIST,
    TL_SIM_N_OPTS
};

enum { TL_BENCH_FRAMES, TL_BENCH_ROUNDS, TL_BENCH_SIZE, TL_BENCH_NO_WHOLE, TL_BENCH_N_OPTS };

enum {
    TL_LABEL_OUT,
    TL_LABEL_POINTS_PER_FRAME,
    TL_LABEL_SEED,
    TL_LABEL_LABELER,
    TL_LABEL_POINTS,
    TL_LABEL_N_OPTS
};

enum {
    TL_EVAL_OUT,
    TL_EVAL_REPORT,
    TL_EVAL_JSON,
    TL_EVAL_ABLATION,
    TL_EVAL_CONFIG,
    TL_EVAL_MODELS,
    TL_EVAL_MERGE,
    TL_EVAL_REPORT_FRAMES,
    TL_EVAL_N_OPTS
};

enum {
    TL_IMPORT_FOLDER,
    TL_IMPORT_BAG,
    TL_IMPORT_OUT,
    TL_IMPORT_CAMERA_INFO,
    TL_IMPORT_DEPTH_SCALE,
    TL_IMPORT_MOUNT,
    TL_IMPORT_TRANSFORM,
    TL_IMPORT_POSES,
    TL_IMPORT_POSE_INTERP,
    TL_IMPORT_NMEA,
    TL_IMPORT_CANDUMP,
    TL_IMPORT_BUMPER_LAYOUT,
    TL_IMPORT_FPS,
    TL_IMPORT_T0,
    TL_IMPORT_STEP,
    TL_IMPORT_MIN_DEPTH,
    TL_IMPORT_MAX_DEPTH,
    TL_IMPORT_COLOR_TOPIC,
    TL_IMPORT_DEPTH_TOPIC,
    TL_IMPORT_CLOUD_TOPIC,
    TL_IMPORT_CLOUD_TRANSFORM,
    TL_IMPORT_INFO_TOPIC,
    TL_IMPORT_POSE_TOPIC,
    TL_IMPORT_CAN_TOPIC,
    TL_IMPORT_MAX_DT,
    TL_IMPORT_RESIZE,
    TL_IMPORT_GT,
    TL_IMPORT_GT_OUT,
    TL_IMPORT_N_OPTS
};
enum { TL_POSE_INTERP_LINEAR, TL_POSE_INTERP_NEAREST }; /* --pose-interp's choices */

enum { TL_RUN_CONFIG, TL_RUN_LOG, TL_RUN_FRAMES, TL_RUN_DURATION, TL_RUN_STATS, TL_RUN_N_OPTS };

/* The `travlearn help` command's own options (--man, --completion). */
enum { TL_HELP_MAN, TL_HELP_COMPLETION, TL_HELP_N_OPTS };

extern const tl_cli_cmd_t tl_cli_demo, tl_cli_replay, tl_cli_info, tl_cli_sim, tl_cli_bench,
    tl_cli_label, tl_cli_eval, tl_cli_import, tl_cli_run, tl_cli_help_cmd;

/* Every command, in the order `travlearn help` lists them (help last). */
extern const tl_cli_cmd_t *const tl_cli_commands[];
extern const size_t tl_cli_n_commands;

/* The command called `name`, or NULL. */
const tl_cli_cmd_t *tl_cli_find(const char *name);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_CLI_TABLES_H */
