/*
 * Every command's options, usage and description, in one place: --help,
 * the man page and the bash completion are generated from these tables
 * (cli.c, cli_doc.c), and tools/cmd_<name>.c reads the parsed values by
 * the ids of cli_tables.h. Defaults and bounds written here are the ones
 * the commands apply (the parser fills them in).
 */
#include "cli_tables.h"

#include <stdint.h>
#include <string.h>

#include "travlearn/core.h"

#define TL_STR_(x) #x
#define TL_STR(x) TL_STR_(x)
#define TL_MAX_SIZE TL_STR(TL_MAX_IMAGE_W) "x" TL_STR(TL_MAX_IMAGE_H)

#define EXITS_WRITE "0 done, 1 failed, 2 usage"
#define EXITS_LOG                                                                                \
    "0 done, 1 failed, 2 usage, 3 done but the input log was truncated or damaged (the "         \
    "recovered frames were used)"

/* ---- demo ------------------------------------------------------------------ */

static const tl_cli_opt_t demo_opts[TL_DEMO_N_OPTS] = {
    [TL_DEMO_SCENARIO] = {.name = "scenario", .kind = TL_CLI_TEXT, .arg = "NAME",
                          .help = "the scenario to simulate (travlearn sim --list)",
                          .dflt = "fences"},
    [TL_DEMO_SEED] = {.name = "seed", .kind = TL_CLI_UINT, .arg = "N", .umax = UINT64_MAX,
                      .help = "world seed", .dflt = "1"},
    [TL_DEMO_FRAMES] = {.name = "frames", .kind = TL_CLI_UINT, .arg = "K", .umin = 1,
                        .umax = 1000000, .help = "frames at 10 Hz", .dflt = "150"},
    [TL_DEMO_DIR] = {.name = "dir", .kind = TL_CLI_DIR, .arg = "DIR",
                     .help = "where to write the files (created if missing)",
                     .dflt = "travlearn-demo"},
};

const tl_cli_cmd_t tl_cli_demo = {
    .name = "demo",
    .summary = "simulate a run, replay it, print what was learned and evaluate it",
    .synopsis = "[--scenario NAME] [--seed N] [--frames K] [--dir DIR]",
    .description =
        "Simulate a run, replay it through a fresh core, print what was learned, and\n"
        "evaluate it against the scene's truth. Writes into DIR:\n"
        "  run.mcap      the simulated log (travlearn info/replay/eval read it)\n"
        "  truth.csv     ground truth, 4 random points per frame\n"
        "  outputs.mcap  inputs and outputs per frame, for Foxglove\n"
        "                (layout: docs/foxglove/travlearn-layout.json) and nav2\n"
        "  points.csv    the evaluation's per-point results\n"
        "  report.html   the evaluation report",
    .opts = demo_opts,
    .n_opts = TL_DEMO_N_OPTS,
    .quiet_help = "no progress bars or notes from the steps",
    .verbose_help = "each step's details (as the step's own --verbose)",
    .exits = EXITS_WRITE,
};

/* ---- replay ---------------------------------------------------------------- */

static const tl_cli_opt_t replay_opts[TL_REPLAY_N_OPTS] = {
    [TL_REPLAY_VERIFY] = {.name = "verify", .kind = TL_CLI_FLAG,
                          .help = "compare each frame's digests with the log's; stop at the\n"
                                  "first difference, naming the frame (exit 1)"},
    [TL_REPLAY_OUT] = {.name = "out", .kind = TL_CLI_FILE, .arg = "OUT.mcap",
                       .help = "write the outputs per frame for Foxglove and nav2\n"
                               "(docs/foxglove/travlearn-layout.json shows them):\n"
                               "/tf_static and /tf (map -> base_link -> camera ->\n"
                               "camera_optical), CameraInfo, the cost grid as\n"
                               "nav_msgs/OccupancyGrid (/travlearn/costmap) and\n"
                               "nav2_msgs/Costmap (/travlearn/costmap_raw), the classified\n"
                               "image (tinted, class ids mono8, class colours rgb8),\n"
                               "counters and digests",
                       .io = TL_CLI_OUT},
    [TL_REPLAY_WITH_INPUTS] = {.name = "with-inputs", .kind = TL_CLI_FLAG,
                               .help = "--out also holds the inputs (camera image and info,\n"
                                       "points, pose, CAN frames): one file for the whole run"},
    [TL_REPLAY_MAP_OUT] = {.name = "map-out", .kind = TL_CLI_FILE, .arg = "PREFIX",
                           .help = "write the last frame's cost grid as a nav2 map_server map:\n"
                                   "PREFIX.pgm and PREFIX.yaml (mode raw: map_server loads the\n"
                                   "OccupancyGrid's values; README, \"nav2\")"},
    [TL_REPLAY_CONFIG] = {.name = "config", .kind = TL_CLI_FILE, .arg = "FILE",
                          .help = "replay with the log's config changed by FILE (key = value\n"
                                  "lines in units, docs/config.md); digests then differ",
                          .io = TL_CLI_IN},
    [TL_REPLAY_MODELS] = {.name = "models", .kind = TL_CLI_FILE, .arg = "FILE",
                          .help = "start from the model set in FILE (saved by --save-models)\n"
                                  "instead of the log's; digests then differ",
                          .io = TL_CLI_IN},
    [TL_REPLAY_SAVE_MODELS] = {.name = "save-models", .kind = TL_CLI_FILE, .arg = "FILE",
                               .help = "save the models learned by the end of the log to FILE",
                               .io = TL_CLI_OUT},
    [TL_REPLAY_ON_CORRUPT] = {.name = "on-corrupt", .kind = TL_CLI_CHOICE, .arg = "skip|stop",
                              .choices = "skip|stop",
                              .help = "a damaged chunk: skip it and go on, or stop",
                              .dflt = "stop"},
};

const tl_cli_cmd_t tl_cli_replay = {
    .name = "replay",
    .summary = "feed a log through a fresh core; print, verify or write its outputs",
    .synopsis = "LOG [--verify] [--out OUT.mcap [--with-inputs]] [--map-out PREFIX]\n"
                " [--config FILE] [--models FILE] [--save-models FILE]\n"
                " [--on-corrupt skip|stop]",
    .description =
        "Feed every frame of LOG, in order, through a fresh core initialised with the\n"
        "log's config and the model set the recorded run started from (if any), and\n"
        "print one line per frame:\n"
        "  frame N output 0x<16 hex> state 0x<16 hex> models M\n"
        "(when stdout is a pipe or a file, or with --verbose; on a terminal a progress\n"
        "bar instead), then a summary. A log whose capacities differ from this build,\n"
        "or a file with no frames (e.g. replay outputs), is refused. On a damaged log\n"
        "the frames before the damage are replayed (and verified); with skip, frames\n"
        "after a lost one are replayed but cannot be verified (the learner never saw\n"
        "the lost frame).",
    .opts = replay_opts,
    .n_opts = TL_REPLAY_N_OPTS,
    .operand = "LOG",
    .min_operands = 1,
    .max_operands = 1,
    .operands_in = 1,
    .quiet_help = "no per-frame lines, progress bar, notes or damage reports",
    .verbose_help = "a line per frame also on a terminal",
    .exits = "0 done, 1 failed or digests differ, 2 usage, 3 done but the log was\n"
             "truncated or damaged (the recovered frames were replayed)",
};

/* ---- info ------------------------------------------------------------------ */

const tl_cli_cmd_t tl_cli_info = {
    .name = "info",
    .summary = "describe a log: frames, time span, channels, capacities, config",
    .synopsis = "LOG",
    .description =
        "Read LOG from start to end and print: its state (complete, or recovered\n"
        "after truncation or damage, with where reading stopped), versions, the model\n"
        "set the run started from, frames, what a frame costs in bytes, time span,\n"
        "channels with their message counts, the capacities it was recorded with\n"
        "(against this build's) and its config, in units as a config file takes it\n"
        "(docs/config.md), with the integer the log records.",
    .opts = NULL,
    .n_opts = TL_INFO_N_OPTS,
    .operand = "LOG",
    .min_operands = 1,
    .max_operands = 1,
    .operands_in = 1,
    .quiet_help = "no progress bar",
    .verbose_help = "every damage report (default: the first 20)",
    .exits = "0 complete, 1 unreadable, 2 usage, 3 truncated or damaged",
};

/* ---- sim ------------------------------------------------------------------- */

static const tl_cli_opt_t sim_opts[TL_SIM_N_OPTS] = {
    [TL_SIM_SCENARIO] = {.name = "scenario", .kind = TL_CLI_TEXT, .arg = "NAME",
                         .help = "a scenario (--list names them)"},
    [TL_SIM_SEED] = {.name = "seed", .kind = TL_CLI_UINT, .arg = "N", .umax = UINT64_MAX,
                     .help = "world seed (0..2^64-1): trees, bushes, light, noise"},
    [TL_SIM_FRAMES] = {.name = "frames", .kind = TL_CLI_UINT, .arg = "K", .umin = 1,
                       .umax = 1000000, .help = "frames at 10 Hz (default: the whole route)"},
    [TL_SIM_SIZE] = {.name = "size", .kind = TL_CLI_TEXT, .arg = "WxH",
                     .help = "image size, at most " TL_MAX_SIZE, .dflt = "320x240"},
    [TL_SIM_OUT] = {.name = "out", .kind = TL_CLI_FILE, .arg = "LOG.mcap",
                    .help = "the log to write", .io = TL_CLI_OUT},
    [TL_SIM_GT] = {.name = "gt", .kind = TL_CLI_FILE, .arg = "GT.csv",
                   .help = "ground truth: random pixels per frame labelled G/O/U\n"
                           "from the scene (CSV frame,x,y,label,labeler)", .io = TL_CLI_OUT},
    [TL_SIM_GT_POINTS] = {.name = "gt-points", .kind = TL_CLI_UINT, .arg = "N", .umax = 10000,
                          .help = "pixels per frame", .dflt = "4"},
    [TL_SIM_GT_NOISE] = {.name = "gt-noise", .kind = TL_CLI_TEXT, .arg = "RATE",
                         .help = "share of labels replaced by another (human disagreement),\n"
                                 "0 to 1"},
    [TL_SIM_PNG_DIR] = {.name = "png-dir", .kind = TL_CLI_DIR, .arg = "DIR",
                        .help = "also write DIR/frame_NNNNN.png and DIR/truth_NNNNN.png\n"
                                "(truth: green G, red O, dark U; stereo points as dots)"},
    [TL_SIM_MODELS] = {.name = "models", .kind = TL_CLI_FILE, .arg = "FILE",
                       .help = "the vehicle's core starts from the model set in FILE (what\n"
                               "an earlier run learned); the log records it, so replay\n"
                               "starts from it too", .io = TL_CLI_IN},
    [TL_SIM_SAVE_MODELS] = {.name = "save-models", .kind = TL_CLI_FILE, .arg = "FILE",
                            .help = "save what the core learned by the last frame to FILE\n"
                                    "(e.g. run 1 of `barrier`, for --models of run 2)",
                            .io = TL_CLI_OUT},
    [TL_SIM_LIST] = {.name = "list", .kind = TL_CLI_FLAG, .help = "list the scenarios"},
};

const tl_cli_cmd_t tl_cli_sim = {
    .name = "sim",
    .summary = "simulate a LAGR-like scenario into a log (and ground truth)",
    .synopsis = "--scenario NAME --seed N [--frames K] [--size WxH]\n"
                " --out LOG.mcap [--gt GT.csv] [--gt-points N] [--gt-noise RATE]\n"
                " [--png-dir DIR] [--models FILE] [--save-models FILE]\n"
                "--list",
    .description =
        "Drive a simulated vehicle along a scenario's route and record every frame\n"
        "(camera image, labelled stereo points, GPS/INS pose, bumper events and the\n"
        "bumper CAN frame) into LOG.mcap. The same arguments give the same bytes.",
    .opts = sim_opts,
    .n_opts = TL_SIM_N_OPTS,
    .quiet_help = "no progress bar",
    .verbose_help = "a line per frame (stereo points, bump events)",
    .exits = EXITS_WRITE,
};

/* ---- bench ----------------------------------------------------------------- */

static const tl_cli_opt_t bench_opts[TL_BENCH_N_OPTS] = {
    [TL_BENCH_FRAMES] = {.name = "frames", .kind = TL_CLI_UINT, .arg = "N", .umin = 1,
                         .umax = 100000, .help = "timed frames per round", .dflt = "50"},
    [TL_BENCH_ROUNDS] = {.name = "rounds", .kind = TL_CLI_UINT, .arg = "R", .umin = 1,
                         .umax = 1000, .help = "rounds per size (min and median over them)",
                         .dflt = "5"},
    [TL_BENCH_SIZE] = {.name = "size", .kind = TL_CLI_TEXT, .arg = "WxH",
                       .help = "time this size only, 16x16.." TL_MAX_SIZE "\n"
                               "(default: 320x240, 640x480 and 1280x720)"},
    [TL_BENCH_NO_WHOLE] = {.name = "no-whole", .kind = TL_CLI_FLAG,
                           .help = "skip the pass with the whole image classified (for the\n"
                                   "instruction counters, which time one configuration)"},
};

const tl_cli_cmd_t tl_cli_bench = {
    .name = "bench",
    .summary = "time tl_step on synthetic frames with a full model table",
    .synopsis = "[--frames N] [--rounds R] [--size WxH] [--no-whole]",
    .description =
        "Time tl_step on synthetic frames with a full model table: R rounds of N frames\n"
        "per size, then the same frames with the whole image classified (not with\n"
        "--no-whole). Prints the min and median over rounds of each stage and of the\n"
        "median frame, and the load average. A benchmark: it prints numbers and never\n"
        "judges them.",
    .opts = bench_opts,
    .n_opts = TL_BENCH_N_OPTS,
    .quiet_help = "(bench prints only its results: nothing to leave out)",
    .verbose_help = "say which size is being timed, on stderr",
    .exits = "0 done, 1 failed, 2 usage",
};

/* ---- label ----------------------------------------------------------------- */

static const tl_cli_opt_t label_opts[TL_LABEL_N_OPTS] = {
    [TL_LABEL_OUT] = {.name = "out", .kind = TL_CLI_FILE, .arg = "GT.csv",
                      .help = "the ground-truth file (frame,x,y,label,labeler), resumed\n"
                              "after NAME's last label if it exists", .io = TL_CLI_OUT},
    [TL_LABEL_POINTS_PER_FRAME] = {.name = "points-per-frame", .kind = TL_CLI_UINT, .arg = "N",
                                   .umin = 1, .umax = 64, .help = "points to label per frame",
                                   .dflt = "4"},
    [TL_LABEL_SEED] = {.name = "seed", .kind = TL_CLI_UINT, .arg = "S", .umax = UINT64_MAX,
                       .help = "picks the points of each frame", .dflt = "1"},
    [TL_LABEL_LABELER] = {.name = "labeler", .kind = TL_CLI_TEXT, .arg = "NAME",
                          .help = "who labels (default: $USER, else person)"},
    [TL_LABEL_POINTS] = {.name = "points", .kind = TL_CLI_FILE, .arg = "FILE",
                         .help = "label the pixels of this ground-truth CSV (e.g. the\n"
                                 "simulator's) instead of random ones; its labels are not\n"
                                 "shown. It may be GT.csv itself"},
    /* not marked TL_CLI_IN: --points may name --out on purpose (label the
     * pixels already in GT.csv); label reads it before appending */
};

const tl_cli_cmd_t tl_cli_label = {
    .name = "label",
    .summary = "label ground-truth points of a log by hand, in a window",
    .synopsis = "LOG --out GT.csv [--points-per-frame N] [--seed S] [--labeler NAME]\n"
                "LOG --out GT.csv --points FILE [--labeler NAME]",
    .description =
        "Shows each frame of LOG with one pixel at a time to judge: a crosshair points\n"
        "at it (its arms stop short of the pixel) and the panel beside the frame shows\n"
        "its neighbourhood magnified, pixel by pixel. Keys:\n"
        "  g ground   o obstacle   u unknown   backspace undo   q save and quit\n"
        "  right/left next/previous point   n/p (page down/up) next/previous frame\n"
        "  j go to frame: type its number, then Enter (Esc cancels)\n"
        "Closing the window saves and quits too.\n"
        "\n"
        "Each label is written to GT.csv as it is made; the file is created by the\n"
        "first label. An existing GT.csv is resumed after NAME's last label, and a\n"
        "pixel labelled again keeps the new label. The points of a frame depend only\n"
        "on --seed, the frame and --points-per-frame; --points FILE labels the pixels\n"
        "of a ground-truth CSV instead. To compare a person with the simulator:\n"
        "  cp sim.csv both.csv\n"
        "  travlearn label sim.mcap --points both.csv --out both.csv\n"
        "  travlearn eval sim.mcap both.csv    (their agreement and Cohen's kappa)",
    .opts = label_opts,
    .n_opts = TL_LABEL_N_OPTS,
    .operand = "LOG",
    .min_operands = 1,
    .max_operands = 1,
    .operands_in = 1,
    .quiet_help = "no notes on stdout about resuming",
    .verbose_help = "each label on stdout as it is saved, and where each key\n"
                    "leaves the session (\"key K: frame F point P of N\")",
    .exits = EXITS_WRITE,
};

/* ---- eval ------------------------------------------------------------------ */

static const tl_cli_opt_t eval_opts[TL_EVAL_N_OPTS] = {
    [TL_EVAL_OUT] = {.name = "out", .kind = TL_CLI_FILE, .arg = "FILE",
                     .help = "per-point CSV: the ground-truth fields, the system's label,\n"
                             "model id, match distance, outcome, boundary distance",
                     .io = TL_CLI_OUT},
    [TL_EVAL_REPORT] = {.name = "report", .kind = TL_CLI_FILE, .arg = "FILE",
                        .help = "a self-contained HTML report: the tables, the confusion\n"
                                "matrix, the ablation per log, charts over time, the worst\n"
                                "frames with every point marked, and what produced it",
                        .io = TL_CLI_OUT},
    [TL_EVAL_REPORT_FRAMES] = {.name = "report-frames", .kind = TL_CLI_UINT, .arg = "N",
                               .umax = 5000, .dflt = "48",
                               .help = "frames with ground truth the report shows, the worst\n"
                                       "(most wrong points) first; 0 for none"},
    [TL_EVAL_JSON] = {.name = "json", .kind = TL_CLI_FILE, .arg = "FILE",
                      .help = "machine-readable results, for --merge", .io = TL_CLI_OUT},
    [TL_EVAL_ABLATION] = {.name = "ablation", .kind = TL_CLI_FLAG,
                          .help = "also evaluate texture off, colour off, colour only and\n"
                                  "singleton removal on/off (a row per log, as Table VI)"},
    [TL_EVAL_CONFIG] = {.name = "config", .kind = TL_CLI_FILE, .arg = "FILE",
                        .help = "settings applied on top of each log's recorded config",
                        .io = TL_CLI_IN},
    [TL_EVAL_MODELS] = {.name = "models", .kind = TL_CLI_FILE, .arg = "FILE",
                        .help = "start every replay from the model set in FILE (saved by\n"
                                "replay/sim --save-models) instead of the log's",
                        .io = TL_CLI_IN},
    [TL_EVAL_MERGE] = {.name = "merge", .kind = TL_CLI_FLAG,
                       .help = "the arguments are results files from --json"},
};

const tl_cli_cmd_t tl_cli_eval = {
    .name = "eval",
    .summary = "score a log's classification against ground truth (the paper's tables)",
    .synopsis = "LOG GT.csv [LOG2 GT2.csv ...] [--out points.csv]\n"
                " [--report report.html] [--report-frames N] [--ablation] [--config FILE]\n"
                " [--json results.json] [--models FILE]\n"
                "--merge a.json b.json ... [--json merged.json] [--report report.html]",
    .description =
        "Replays each LOG from the model set its run started from (usually none) and, at\n"
        "every frame with ground truth, scores its points by what has been learned so\n"
        "far. Prints per log and in total\n"
        "the points, usable points (U labels are not usable), correct, incorrect,\n"
        "% correct with a Wilson 95% interval beside the majority-class baseline,\n"
        "recall and precision of ground and obstacle, the confusion matrix, the error\n"
        "distribution, where errors are relative to class boundaries, stereo labels\n"
        "against the person and the agreement of two labellers (Cohen's kappa).",
    .opts = eval_opts,
    .n_opts = TL_EVAL_N_OPTS,
    .operand = "LOG GT.csv",
    .min_operands = 0,
    .max_operands = -1,
    .operands_in = 1,
    .quiet_help = "no progress lines or warnings on stderr",
    .verbose_help = "after each log, what it gave (frames, points scored, models learned)",
    .exits = EXITS_LOG,
};

/* ---- import ---------------------------------------------------------------- */

static const tl_cli_opt_t import_opts[TL_IMPORT_N_OPTS] = {
    [TL_IMPORT_FOLDER] = {.name = "folder", .kind = TL_CLI_DIR, .arg = "DIR",
                          .help = "import DIR/color/NAME.png|.jpg and DIR/depth/NAME.png"},
    [TL_IMPORT_BAG] = {.name = "bag", .kind = TL_CLI_FILE, .arg = "BAG.mcap",
                       .help = "import a ROS 2 bag in MCAP", .io = TL_CLI_IN},
    [TL_IMPORT_OUT] = {.name = "out", .kind = TL_CLI_FILE, .arg = "LOG.mcap",
                       .help = "the log to write", .io = TL_CLI_OUT},
    [TL_IMPORT_CAMERA_INFO] = {.name = "camera-info", .kind = TL_CLI_FILE, .arg = "FILE.yaml",
                               .help = "folder: intrinsics from a ROS camera_info YAML",
                               .io = TL_CLI_IN},
    [TL_IMPORT_DEPTH_SCALE] = {.name = "depth-scale", .kind = TL_CLI_NUMBER, .arg = "S",
                               .dmin = 0.0, .dmax = 1e6, .min_open = 1,
                               .help = "folder: depth units per metre (256 KITTI, 1000 mm)"},
    [TL_IMPORT_MOUNT] = {.name = "mount", .kind = TL_CLI_TEXT, .arg = "SPEC",
                         .help = "camera mounting height=H,pitch=P,roll=R[,forward=F,left=L]:\n"
                                 "metres above the wheel plane, degrees of pitch (down\n"
                                 "positive) and roll (right side down positive)"},
    [TL_IMPORT_TRANSFORM] = {.name = "transform", .kind = TL_CLI_TEXT, .arg = "T",
                             .help = "camera body frame (x forward, y left, z up) in the vehicle\n"
                                     "frame: 7 numbers 'x y z qx qy qz qw', or a 3x4 / 4x4\n"
                                     "matrix. Without --mount or --transform, the ground plane\n"
                                     "is fitted to the depth (RANSAC, fixed seed) and what was\n"
                                     "found is printed."},
    [TL_IMPORT_POSES] = {.name = "poses", .kind = TL_CLI_FILE, .arg = "FILE",
                         .help = "folder: CSV t,x,y,z,yaw (s, m ENU, rad REP-103); without it\n"
                                 "(or --nmea) the vehicle is stationary (warning)",
                         .io = TL_CLI_IN},
    [TL_IMPORT_POSE_INTERP] = {.name = "pose-interp", .kind = TL_CLI_CHOICE,
                               .arg = "linear|nearest", .choices = "linear|nearest",
                               .help = "how poses are brought to each frame's time",
                               .dflt = "linear"},
    [TL_IMPORT_NMEA] = {.name = "nmea", .kind = TL_CLI_FILE, .arg = "FILE",
                        .help = "folder: poses from an NMEA 0183 GPS/INS log instead (GGA,\n"
                                "RMC, GLL, GNS, VTG, HDT, ZDA): fixes interpolated to each\n"
                                "frame's time (UTC, the frames' clock), ENU around the first\n"
                                "frame, heading from HDT else the course (held while\n"
                                "stationary); what became of each line is counted and printed",
                        .io = TL_CLI_IN},
    [TL_IMPORT_CANDUMP] = {.name = "candump", .kind = TL_CLI_FILE, .arg = "FILE",
                           .help = "folder: candump -l log of bumper CAN frames", .io = TL_CLI_IN},
    [TL_IMPORT_BUMPER_LAYOUT] = {.name = "bumper-layout", .kind = TL_CLI_TEXT, .arg = "SPEC",
                                 .help = "changes to the default bumper frame layout, e.g.\n"
                                         "id=0x350,dlc=2,phys_left=1.0 (see docs/import.md)"},
    [TL_IMPORT_FPS] = {.name = "fps", .kind = TL_CLI_NUMBER, .arg = "F", .dmin = 0.0,
                       .dmax = 1e6, .min_open = 1,
                       .help = "folder: frame rate when NAME is not a time in seconds",
                       .dflt = "10"},
    [TL_IMPORT_T0] = {.name = "t0", .kind = TL_CLI_NUMBER, .arg = "S", .dmin = 0.0, .dmax = 1e10,
                      .help = "folder: time of the first frame then, in seconds",
                      .dflt = "0"},
    [TL_IMPORT_STEP] = {.name = "step", .kind = TL_CLI_UINT, .arg = "N", .umin = 1, .umax = 256,
                        .help = "use every N-th pixel's depth in each direction (default: by\n"
                                "each frame's density, at most 76800 points: dense 4 at 1280x720,\n"
                                "sparse lidar every return)"},
    [TL_IMPORT_MIN_DEPTH] = {.name = "min-depth", .kind = TL_CLI_NUMBER, .arg = "M",
                             .dmin = 0.0, .dmax = 1e6,
                             .help = "ignore depth closer than M metres"},
    [TL_IMPORT_MAX_DEPTH] = {.name = "max-depth", .kind = TL_CLI_NUMBER, .arg = "M",
                             .dmin = 0.0, .dmax = 1e6, .min_open = 1,
                             .help = "ignore depth farther than M metres"},
    [TL_IMPORT_COLOR_TOPIC] = {.name = "color-topic", .kind = TL_CLI_TEXT, .arg = "T",
                               .help = "bag: the colour image topic (default: found by type)"},
    [TL_IMPORT_DEPTH_TOPIC] = {.name = "depth-topic", .kind = TL_CLI_TEXT, .arg = "T",
                               .help = "bag: the depth image topic"},
    [TL_IMPORT_CLOUD_TOPIC] = {.name = "cloud-topic", .kind = TL_CLI_TEXT, .arg = "T",
                               .help = "bag: range from this sensor_msgs/PointCloud2 topic (lidar,\n"
                                       "stereo) instead of depth images; without it a cloud is\n"
                                       "used when the bag has no depth image topic"},
    [TL_IMPORT_CLOUD_TRANSFORM] = {.name = "cloud-transform", .kind = TL_CLI_TEXT,
                                   .arg = "'x y z qx qy qz qw'",
                                   .help = "bag: the cloud's frame in the camera's optical frame\n"
                                           "(tf2_echo CAMERA CLOUD; or a 3x4/4x4 matrix);\n"
                                           "default: from the bag's /tf_static"},
    [TL_IMPORT_INFO_TOPIC] = {.name = "info-topic", .kind = TL_CLI_TEXT, .arg = "T",
                              .help = "bag: the CameraInfo topic"},
    [TL_IMPORT_POSE_TOPIC] = {.name = "pose-topic", .kind = TL_CLI_TEXT, .arg = "T",
                              .help = "bag: the Odometry or PoseStamped topic"},
    [TL_IMPORT_CAN_TOPIC] = {.name = "can-topic", .kind = TL_CLI_TEXT, .arg = "T",
                             .help = "bag: the can_msgs/Frame bumper topic"},
    [TL_IMPORT_MAX_DT] = {.name = "max-dt", .kind = TL_CLI_NUMBER, .arg = "S", .dmin = 0.0,
                          .dmax = 3600.0, .min_open = 1,
                          .help = "bag: largest colour/depth stamp difference, in seconds",
                          .dflt = "0.05"},
    [TL_IMPORT_RESIZE] = {.name = "resize", .kind = TL_CLI_TEXT, .arg = "WxH",
                          .help = "folder: frames into the log at WxH (smaller than the frames):\n"
                                  "colour area-averaged, depth the nearest return per pixel,\n"
                                  "intrinsics scaled. Without it, frames larger than this\n"
                                  "build's capacity are fitted to it (same aspect ratio) and\n"
                                  "what was done is printed"},
    [TL_IMPORT_GT] = {.name = "gt", .kind = TL_CLI_FILE, .arg = "NATIVE.csv", .io = TL_CLI_IN,
                      .help = "folder: ground truth labelled on the native images, written\n"
                              "in the log's pixels to --gt-out (for eval and label)"},
    [TL_IMPORT_GT_OUT] = {.name = "gt-out", .kind = TL_CLI_FILE, .arg = "LOG_GT.csv",
                          .io = TL_CLI_OUT,
                          .help = "folder: where --gt's points go, in the log's pixels"},
};

const tl_cli_cmd_t tl_cli_import = {
    .name = "import",
    .summary = "turn a folder of colour + depth images or a ROS 2 bag into a log",
    .synopsis = "--folder DIR --camera-info FILE.yaml --depth-scale S\n"
                " [--mount height=H,pitch=P,roll=R[,forward=F,left=L]\n"
                "  | --transform 'x y z qx qy qz qw']\n"
                " [--poses POSES.csv | --nmea GPS.nmea] [--candump BUMPER.log]\n"
                " [--bumper-layout SPEC] [--fps F] [--t0 S] [--resize WxH]\n"
                " [--gt NATIVE.csv --gt-out LOG_GT.csv] --out LOG.mcap\n"
                "--bag BAG.mcap [--color-topic T] [--depth-topic T | --cloud-topic T]\n"
                " [--cloud-transform 'x y z qx qy qz qw'] [--info-topic T]\n"
                " [--pose-topic T] [--can-topic T]\n"
                " [--max-dt S] [--bumper-layout SPEC]\n"
                " [--mount ... | --transform ...] --out LOG.mcap",
    .description =
        "Folder: DIR/color/NAME.png|.jpg and DIR/depth/NAME.png (16-bit depth registered\n"
        "to the colour image), paired by NAME and ordered by it. Intrinsics from a ROS\n"
        "camera_info YAML; --depth-scale is depth units per metre (256 KITTI, 1000 mm).\n"
        "Frame times: NAME when it is seconds like 1436509052.249713, else --t0 + i/--fps.\n"
        "Bag: a ROS 2 bag in MCAP (ros2 bag record -s mcap) with sensor_msgs/Image\n"
        "colour (rgb8/bgr8) and depth (16UC1 mm or 32FC1 m) or sensor_msgs/PointCloud2\n"
        "(lidar, stereo: moved into the camera's frame by the bag's /tf_static or\n"
        "--cloud-transform, each point projected to its pixel), sensor_msgs/CameraInfo,\n"
        "nav_msgs/Odometry or geometry_msgs/PoseStamped and can_msgs/Frame bumper\n"
        "frames; topics are found by type unless named; depth or clouds are matched to\n"
        "colour by stamp. Details: docs/import.md in the source tree.",
    .opts = import_opts,
    .n_opts = TL_IMPORT_N_OPTS,
    .quiet_help = "no progress or warnings on stderr",
    .verbose_help = "also a line per frame written (time, points, bumps, CAN frames)",
    .exits = "0 done, 1 bad input or I/O error (the message names the file), 2 usage",
};

/* ---- run ------------------------------------------------------------------- */

static const tl_cli_opt_t run_opts[TL_RUN_N_OPTS] = {
    [TL_RUN_CONFIG] = {.name = "config", .short_name = 'c', .kind = TL_CLI_FILE,
                       .arg = "VEHICLE.cfg",
                       .help = "the vehicle config (required): camera, range, GPS/INS,\n"
                               "bumpers, sink, log and the core's settings (docs/vehicle.md)",
                       .io = TL_CLI_IN},
    [TL_RUN_LOG] = {.name = "log", .kind = TL_CLI_FILE, .arg = "OUT.mcap",
                    .help = "record to OUT.mcap (overrides [log] path); written in place,\n"
                            "so a cut run leaves a log the reader recovers",
                    .io = TL_CLI_OUT},
    [TL_RUN_FRAMES] = {.name = "frames", .kind = TL_CLI_UINT, .arg = "N", .umin = 1,
                       .umax = 4000000000u, .help = "stop after N frames"},
    [TL_RUN_DURATION] = {.name = "duration", .kind = TL_CLI_NUMBER, .arg = "S", .dmin = 0.0,
                         .dmax = 1e7, .min_open = 1, .help = "stop after S seconds"},
    [TL_RUN_STATS] = {.name = "stats", .kind = TL_CLI_FLAG,
                      .help = "print the loop's per-frame latency (capture to published and\n"
                              "logged, and to published: median, max), tl_step's time and\n"
                              "the share of the frame period spent outside it"},
};

const tl_cli_cmd_t tl_cli_run = {
    .name = "run",
    .summary = "the vehicle loop: live camera, range, GPS/INS, bumpers -> core -> controller, log",
    .synopsis = "--config VEHICLE.cfg [--log OUT.mcap] [--frames N] [--duration S] [--stats]",
    .description =
        "The vehicle loop: per camera frame gather the range, pose and bumper events\n"
        "up to the frame's time, step the core, hand the cost grid to the controller\n"
        "([sink] costmap) and record what the core consumed ([log] path). A sensor\n"
        "that stops is named: no pose -> frames are classified but not learned from;\n"
        "no camera -> nothing more is published and the run ends. SIGINT/SIGTERM end\n"
        "it after the frame in flight, closing the log with its summary. The config\n"
        "and the wire formats: docs/vehicle.md in the source tree.",
    .opts = run_opts,
    .n_opts = TL_RUN_N_OPTS,
    .quiet_help = "errors only (no sensor events, no summary)",
    .verbose_help = "a line per frame (points, bumps, models, latency)",
    .exits = "0 done, 1 failed (a source could not be opened or failed, the log failed), "
             "2 usage",
};

/* ---- help ------------------------------------------------------------------ */

static const tl_cli_opt_t help_opts[TL_HELP_N_OPTS] = {
    [TL_HELP_MAN] = {.name = "man", .kind = TL_CLI_FLAG,
                     .help = "print the man page travlearn(1) (troff) instead"},
    [TL_HELP_COMPLETION] = {.name = "completion", .kind = TL_CLI_CHOICE, .arg = "bash",
                            .choices = "bash", .help = "print the shell completion script instead"},
};

const tl_cli_cmd_t tl_cli_help_cmd = {
    .name = "help",
    .summary = "this list, or COMMAND's usage",
    .synopsis = "[COMMAND]\n--man\n--completion bash",
    .description = "List the commands, or describe COMMAND (as COMMAND --help does).",
    .opts = help_opts,
    .n_opts = TL_HELP_N_OPTS,
    .operand = "COMMAND",
    .min_operands = 0,
    .max_operands = 1,
    .exits = "0 done, 2 usage",
};

/* ---- the list ---------------------------------------------------------------- */

const tl_cli_cmd_t *const tl_cli_commands[] = {
    &tl_cli_demo, &tl_cli_replay, &tl_cli_info,   &tl_cli_sim,      &tl_cli_bench,
    &tl_cli_label, &tl_cli_eval,  &tl_cli_import, &tl_cli_run,      &tl_cli_help_cmd,
};
const size_t tl_cli_n_commands = sizeof tl_cli_commands / sizeof tl_cli_commands[0];

const tl_cli_cmd_t *tl_cli_find(const char *name)
{
    size_t i;
    for (i = 0; i < tl_cli_n_commands; i++)
        if (strcmp(tl_cli_commands[i]->name, name) == 0)
            return tl_cli_commands[i];
    return NULL;
}
