/*
 * travlearn evaluation: how often the learner agrees with a person, and why
 * it does not (the subject of Shneier et al.'s paper).
 *
 * The evaluation follows the paper's protocol: each log is replayed from the
 * model set its run started from (an empty one unless the log records a
 * start set; --models replaces it); at every frame that has ground-truth
 * points, those points are classified with what has been learned so far,
 * i.e. by the output of that frame's tl_step. A point's system class is the
 * class of the classification window that contains its pixel; a point
 * outside the classified region (above the horizon margin, or in the
 * columns/rows the window grid does not cover) is "not classified", as is a
 * window the core left UNKNOWN.
 *
 * Class codes: person and system labels both use tl_class_t values
 * (TL_CLASS_UNKNOWN = 0 "U", TL_CLASS_GROUND = 1 "G", TL_CLASS_OBSTACLE = 2
 * "O"). A person's U is not usable for scoring (the paper drops them).
 *
 * This is tools code: it may allocate, do I/O and use floating point.
 * Derived figures (percentages, intervals, kappa) are always recomputed
 * from the integer counts, so merged results equal a single run's.
 */
#ifndef TRAVLEARN_TOOLS_EVAL_H
#define TRAVLEARN_TOOLS_EVAL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "travlearn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TL_EVAL_JSON_FORMAT 1       /* "travlearn_eval" field of results files */
/* Results files larger than this are refused on reading (256 MiB: the per-frame
 * series of millions of frames). */
#define TL_EVAL_JSON_MAX_BYTES ((size_t)256u * 1024u * 1024u)
/* Reading one needs at most this many times its size plus 1 MiB for the
 * parsed tree (numbers packed, 8 bytes each), never more than
 * TL_EVAL_JSON_MAX_TREE_BYTES: a file that would need more is refused. A
 * results file of our writer needs about 4 x its size. */
#define TL_EVAL_JSON_TREE_FACTOR 8u
#define TL_EVAL_JSON_MAX_TREE_BYTES ((size_t)1024u * 1024u * 1024u)
#define TL_EVAL_NAME_LEN 64         /* labeller and variant names, with the NUL */
#define TL_EVAL_MAX_LABELERS 8      /* distinct labeller names tracked per log */
#define TL_EVAL_MAX_PAIRS (TL_EVAL_MAX_LABELERS * (TL_EVAL_MAX_LABELERS - 1) / 2)
#define TL_EVAL_MAX_VARIANTS 8      /* ablation rows */
/* A ground-truth point "has range" when a labelled range point lies within
 * this many pixels (Euclidean) of it; the nearest one is used. */
#define TL_EVAL_RANGE_RADIUS_PX 2
/* The frames the report shows (the worst, up to the run's max_snapshots:
 * eval --report-frames) are kept at most this wide (box-averaged by a
 * whole factor). */
#define TL_EVAL_SNAPSHOT_MAX_W 640u

/* ------------------------------------------------------------------------ */
/* Outcomes and counts                                                      */
/* ------------------------------------------------------------------------ */

typedef enum {
    TL_OUTCOME_UNUSABLE = 0,            /* the person said U */
    TL_OUTCOME_CORRECT = 1,
    TL_OUTCOME_NOT_CLASSIFIED = 2,      /* system UNKNOWN or outside the grid */
    TL_OUTCOME_OBSTACLE_FOR_GROUND = 3, /* person G, system O */
    TL_OUTCOME_GROUND_FOR_OBSTACLE = 4  /* person O, system G */
} tl_outcome_t;

/* The outcome of one point; person and system are tl_class_t values. */
tl_outcome_t tl_eval_outcome(uint8_t person, uint8_t system);
/* "correct", "not_classified", ... (as in the per-point file). */
const char *tl_eval_outcome_name(tl_outcome_t o);
/* 'U', 'G', 'O' for a tl_class_t value, '?' otherwise. */
char tl_eval_class_letter(uint8_t cls);
/* TL_CLASS_* for 'G'/'g', 'O'/'o', 'U'/'u'; -1 otherwise. */
int tl_eval_class_from_letter(char c);

/* Confusion counts: m[person][system], indices are tl_class_t values. The
 * person's U row holds the unusable points (by what the system said). */
typedef struct {
    uint64_t m[3][3];
    uint64_t outside;   /* usable points outside the classified grid (a part of not_classified) */
} tl_eval_counts_t;

void tl_eval_counts_add(tl_eval_counts_t *c, uint8_t person, uint8_t system, int in_grid);
void tl_eval_counts_sum(tl_eval_counts_t *acc, const tl_eval_counts_t *c);

/* Everything the paper's table shows, derived from the counts, and what
 * judges it against chance: the majority-class baseline and per-class
 * recall and precision. The confusion matrix itself is the counts' m
 * (person G/O rows 1 and 2; system not classified, G, O columns 0, 1, 2).
 *
 * Baseline: a system that always answers the more frequent usable class of
 * the truth (ties go to GROUND) scores baseline_correct of the usable
 * points. Recall of class k: m[k][k] over the usable points the person put
 * in k. Precision of k: m[k][k] over the usable points the system called
 * k. "Not classified" is wrong for both classes: it lowers recall and is
 * in no precision's denominator. A figure whose denominator is 0 is
 * undefined: its *_n denominator says so, and the figure is 0. */
typedef struct {
    uint64_t gt_points, unusable, usable, correct, incorrect;
    uint64_t not_classified, obstacle_for_ground, ground_for_obstacle, outside;
    double pct_correct;         /* 100 * correct / usable; 0 when usable == 0 */
    double ci_lo, ci_hi;        /* Wilson 95% interval, in percent */
    uint8_t majority;           /* TL_CLASS_GROUND or _OBSTACLE; UNKNOWN when no usable
                                   point, or (a total) when the logs' majorities differ */
    uint64_t baseline_correct;
    double pct_baseline;        /* 100 * baseline_correct / usable; 0 when usable == 0 */
    uint64_t truth_n[3];        /* usable points the person put in G [1], O [2] */
    uint64_t said_n[3];         /* usable points the system called G [1], O [2] */
    double recall[3];           /* percent, [1] ground, [2] obstacle */
    double precision[3];        /* percent, [1] ground, [2] obstacle */
} tl_eval_summary_t;
void tl_eval_summarize(const tl_eval_counts_t *c, tl_eval_summary_t *s);
/* The majority class of the usable truth in c (ties: GROUND; UNKNOWN when
 * there is no usable point) and how many points it gets right. */
uint8_t tl_eval_majority(const tl_eval_counts_t *c, uint64_t *correct);

/* ------------------------------------------------------------------------ */
/* Statistics                                                               */
/* ------------------------------------------------------------------------ */

/* Wilson score interval for k successes in n trials at 95% (z = 1.96), as
 * proportions in [0, 1]. Returns 0, or -1 when n == 0 or k > n (then
 * *lo = 0 and *hi = 1: nothing is known). */
int tl_wilson95(uint64_t k, uint64_t n, double *lo, double *hi);

/* Cohen's kappa of two raters over the k categories of the k x k matrix m
 * (row-major, m[a * k + b] = items rater A put in a and B in b). *po gets
 * the observed agreement (may be NULL). Returns 0, or -1 when kappa is
 * undefined: no items, or expected agreement 1 (both raters used one and
 * the same category throughout); then *kappa is 0. */
int tl_cohen_kappa(const uint64_t *m, unsigned k, double *kappa, double *po);

/* ------------------------------------------------------------------------ */
/* Reading a classified frame                                               */
/* ------------------------------------------------------------------------ */

/* The window containing pixel (x, y): its index in out->windows
 * (row-major, win_cols per row, row 0 at pixel row win_top), or -1 when
 * the pixel is outside the grid. */
int32_t tl_eval_window_index(const tl_output_t *out, uint32_t x, uint32_t y);

/* Distance from pixel (x, y) (its centre, x + 0.5, y + 0.5) to the nearest
 * boundary between classes in the classified window grid. A boundary is an
 * edge shared by a GROUND window and an OBSTACLE window: UNKNOWN windows are
 * no class, the question being whether errors sit where the system sees
 * ground meet obstacle (where windows mix both). */
typedef enum {
    TL_BD_OK = 0,       /* *px is the distance in pixels */
    TL_BD_NONE = 1,     /* no boundary in this frame: the point is interior */
    TL_BD_OUTSIDE = 2   /* the point is outside the grid */
} tl_bd_status_t;
tl_bd_status_t tl_eval_boundary_distance(const tl_output_t *out, uint32_t x, uint32_t y,
                                         double *px);

/* Boundary distance histogram bins (pixels): [0,4) [4,8) [8,16) [16,32)
 * [32,64) [64,inf), then "no boundary" and "outside the grid". */
#define TL_BD_BINS 8
extern const char *const tl_bd_bin_names[TL_BD_BINS];
unsigned tl_bd_bin(tl_bd_status_t st, double px);

/* Where errors are. A point is at a boundary when it is closer to one than
 * the window edge (so its own window, or one next to it, shows the other
 * class); points outside the grid are neither. The same split is kept for
 * all usable points as the base rate an error split is compared with. */
typedef struct {
    uint64_t err_boundary, err_interior, err_outside;
    uint64_t all_boundary, all_interior, all_outside;
    uint64_t err_hist[TL_BD_BINS];
} tl_eval_boundary_t;
void tl_eval_boundary_add(tl_eval_boundary_t *b, tl_outcome_t o, tl_bd_status_t st, double px,
                          uint32_t window);
void tl_eval_boundary_sum(tl_eval_boundary_t *acc, const tl_eval_boundary_t *b);

/* The label of the labelled range point (label != NONE, pixel inside the
 * image) nearest to pixel (x, y) within radius pixels; ties go to the
 * lower index. Returns TL_LABEL_NONE when there is none; *d2 (may be NULL)
 * gets the squared distance. */
uint8_t tl_eval_range_label(const tl_frame_t *f, uint32_t x, uint32_t y, uint32_t radius,
                            uint32_t *d2);

/* ------------------------------------------------------------------------ */
/* Points and per-log results                                               */
/* ------------------------------------------------------------------------ */

/* One evaluated ground-truth point. */
typedef struct {
    uint32_t log;               /* index of its log in the run */
    uint32_t frame, x, y;
    uint8_t person;             /* tl_class_t */
    uint8_t system;             /* tl_class_t (UNKNOWN when not classified) */
    uint8_t in_grid;
    uint8_t outcome;            /* tl_outcome_t */
    uint16_t model;             /* TL_NO_MODEL when none */
    uint8_t range_label;        /* tl_label_t of the nearest range point, NONE if no range */
    uint8_t bd_status;          /* tl_bd_status_t */
    uint32_t distance;          /* Q20 match distance of the window */
    double bd_px;               /* boundary distance when bd_status == TL_BD_OK */
    char labeler[TL_EVAL_NAME_LEN];
} tl_eval_point_t;

/* Classify p (frame, x, y and person set) against one frame's output and
 * range points: fills system, in_grid, outcome, model, distance, bd_*,
 * range_label. f may be NULL (no range then). */
void tl_eval_point_classify(tl_eval_point_t *p, const tl_output_t *out, const tl_frame_t *f);

/* Agreement between two labellers at the points both labelled:
 * m[label of a][label of b]. */
typedef struct {
    char a[TL_EVAL_NAME_LEN], b[TL_EVAL_NAME_LEN];
    uint64_t m[3][3];
} tl_eval_pair_t;

/* One ablation row. */
typedef struct {
    char name[TL_EVAL_NAME_LEN];
    tl_eval_counts_t counts;
} tl_eval_variant_t;

/* What one log contributed. */
typedef struct {
    char log_path[512];
    char gt_path[512];
    uint32_t frames;            /* frames replayed */
    int recovered;              /* the log was truncated or damaged: its recovered frames
                                   were scored, the ground truth of lost ones dropped */
    uint32_t gt_frames;         /* frames that had ground-truth points */
    uint32_t window;            /* window edge of the config (boundary threshold) */
    uint64_t gt_rows;           /* rows in the ground-truth file */
    uint64_t extra_rows;        /* rows of further labellers at already-labelled points */
    tl_eval_counts_t counts;
    tl_eval_boundary_t boundary;
    uint64_t stereo[3][3];      /* [person][range label]: row/col 0 = U / no range */
    uint32_t n_pairs;
    tl_eval_pair_t pairs[TL_EVAL_MAX_PAIRS];
    uint32_t n_variants;        /* 0 without --ablation */
    tl_eval_variant_t variants[TL_EVAL_MAX_VARIANTS];
    /* Per replayed frame (arrays of `frames`, malloc'd): the model count
     * after the step and the usable/correct points of that frame; the
     * frame's time when have_times (a replay sets it, --merge does not). */
    uint16_t *series_models;
    uint32_t *series_usable;
    uint32_t *series_correct;
    uint64_t *series_t_ns;
    int have_times;
    /* The config the log was evaluated with (its own, plus --config), for
     * the report; have_config is 0 after --merge. */
    tl_config_t config;
    int have_config;
} tl_eval_log_t;

/* A frame kept for the report: the image (shrunk), the window classes, and
 * how bad the frame was (its usable points and those not correct). */
typedef struct {
    uint32_t log, frame;
    uint64_t t_ns;
    uint32_t width, height;     /* native image size: the points' coordinates */
    uint32_t img_w, img_h;      /* the kept image: native / a whole factor */
    uint8_t *rgb;               /* img_w * img_h * 3, packed */
    uint16_t window, win_cols, win_rows, win_top;
    uint8_t *cls;               /* win_cols * win_rows tl_class_t values */
    uint32_t usable, wrong;
} tl_eval_snapshot_t;

/* A whole run: several logs, their points, and frames for the report. */
typedef struct {
    uint32_t n_logs, cap_logs;
    tl_eval_log_t *logs;
    size_t n_points, cap_points;
    tl_eval_point_t *points;
    /* The report's frames: at most max_snapshots (0: none kept), the worst
     * of the frames_offered frames with ground truth (eval_frames.c). */
    uint32_t max_snapshots, n_snapshots, frames_offered;
    tl_eval_snapshot_t *snapshots;
    int ablation;               /* variants were run */
    int merged;                 /* built by --merge from results files (no points, no frames) */
    /* What the run was made from, for the report's provenance block (the
     * caller sets them; each may be NULL): the command line as typed, the
     * --config file, and with --merge the results files read. */
    const char *command_line;
    const char *config_path;
    const char *const *merged_from;
    size_t n_merged_from;
} tl_eval_run_t;

void tl_eval_run_init(tl_eval_run_t *run);
void tl_eval_run_free(tl_eval_run_t *run);
/* Append an empty log (zeroed, series arrays of `frames` elements); returns
 * it or NULL when out of memory. */
tl_eval_log_t *tl_eval_run_add_log(tl_eval_run_t *run, uint32_t frames);
/* Resize a log's series to `frames` (new entries zero). 0 or -1 (memory). */
int tl_eval_log_resize_series(tl_eval_log_t *lg, uint32_t frames);
/* Free a log's series (the log itself belongs to its run). */
void tl_eval_log_free(tl_eval_log_t *lg);
/* Append a point (copied). 0 or -1 (memory). */
int tl_eval_run_add_point(tl_eval_run_t *run, const tl_eval_point_t *p);
/* Offer a frame with ground truth to the report (eval_frames.c): its
 * points scored, `usable` of them usable and `wrong` of those not correct.
 * It is kept (the image shrunk, the classes copied) while the run has
 * room, and after that only if it is worse than the least bad frame kept,
 * which it replaces: the frames kept are always the max_snapshots worst of
 * those offered. Worse: more wrong points; then a larger share wrong; then
 * the earlier log and frame. 0 kept, 1 not kept, -1 out of memory (the
 * run's frames as they were). */
int tl_eval_run_offer_snapshot(tl_eval_run_t *run, uint32_t log, uint32_t frame, uint64_t t_ns,
                               const tl_image_t *img, const tl_output_t *out, uint32_t usable,
                               uint32_t wrong);
/* Whether snapshot a goes before b in the report (a is worse). */
int tl_eval_snapshot_worse(const tl_eval_snapshot_t *a, const tl_eval_snapshot_t *b);
/* Drop the frames kept of log `log` (a log whose evaluation failed; the
 * frames it displaced are not brought back). */
void tl_eval_run_drop_snapshots(tl_eval_run_t *run, uint32_t log);

/* Add one evaluated point's outcome into lg's counts, boundary split,
 * stereo matrix and series. */
void tl_eval_log_add_point(tl_eval_log_t *lg, const tl_eval_point_t *p);
/* Record a labeller pair observation (a, b names; la, lb labels). Pairs
 * beyond TL_EVAL_MAX_PAIRS are dropped; returns -1 then, else 0. */
int tl_eval_log_add_pair(tl_eval_log_t *lg, const char *a, uint8_t la, const char *b,
                         uint8_t lb);

/* Cumulative figures over all logs of a run. Variants are summed by name
 * (in the order of first appearance); pairs by labeller names. */
typedef struct {
    uint32_t logs, frames, gt_frames;
    uint64_t gt_rows, extra_rows;
    tl_eval_counts_t counts;
    tl_eval_boundary_t boundary;
    uint64_t stereo[3][3];
    uint32_t n_pairs;
    tl_eval_pair_t pairs[TL_EVAL_MAX_PAIRS];
    uint32_t n_variants;
    tl_eval_variant_t variants[TL_EVAL_MAX_VARIANTS];
    /* Majority baselines over the logs (see tl_eval_summarize_total). */
    uint64_t baseline_correct;
    uint8_t majority;           /* common majority class, UNKNOWN when they differ */
} tl_eval_total_t;
void tl_eval_total(const tl_eval_run_t *run, tl_eval_total_t *t);
/* The total's summary. Its baseline answers each log with that log's own
 * majority class (the sum of the logs' baselines, never below the pooled
 * majority's: the stricter comparison); majority is the class when every
 * log with usable points has the same one, else UNKNOWN ("per log"). */
void tl_eval_summarize_total(const tl_eval_total_t *t, tl_eval_summary_t *s);

/* Stereo against the person: points where both said G or O. */
/* stereo is the [3][3] matrix as 9 values, row-major. */
void tl_eval_stereo_agreement(const uint64_t *stereo, uint64_t *n, uint64_t *agree);

/* ------------------------------------------------------------------------ */
/* Evaluating a log (eval_run.c)                                            */
/* ------------------------------------------------------------------------ */

typedef struct {
    /* A config file (travlearn/config_file.h) applied on top of the log's
     * config, or NULL for the log's config as recorded. */
    const char *config_path;
    /* A model set (tl_models_save bytes) every replay starts from instead
     * of the one the log's run started from; NULL: the log's. */
    const uint8_t *models;
    size_t models_len;
    int ablation;               /* also replay the ablation variants */
} tl_eval_opts_t;

/* Evaluate one log against its ground truth and append the result (a log,
 * its points, snapshots) to run. The ground truth is checked against the
 * log (frame in range, pixel inside the image) and errors name the file
 * and line. Of several rows at one pixel the first in the file is the one
 * scored; the others (other labellers) go to the labeller agreement only.
 * Returns 0, or a negative code with msg filled; on error run is as it was.
 */
int tl_eval_add_log(tl_eval_run_t *run, const char *log_path, const char *gt_path,
                    const tl_eval_opts_t *opts, char *msg, size_t msg_len);

/* The ablation variants, applied to a base config. Returns the number of
 * variants (at most TL_EVAL_MAX_VARIANTS); variant 0 is the base itself. */
uint32_t tl_eval_ablation_variants(const tl_config_t *base, tl_config_t *cfgs,
                                   char names[][TL_EVAL_NAME_LEN], uint32_t max);

/* ------------------------------------------------------------------------ */
/* Output                                                                   */
/* ------------------------------------------------------------------------ */

/* The paper's tables as text: per log and cumulative, % correct beside the
 * majority baseline, per-class recall and precision, the confusion matrix,
 * the error distribution, boundary split, stereo and labeller agreement,
 * and the ablation per log (the paper's Table VI: a row per log, a column
 * per variant) with its cumulative detail. */
void tl_eval_print_tables(FILE *fp, const tl_eval_run_t *run);

/* Per-point CSV: frame,x,y,label,labeler (the ground-truth fields), then
 * system,model,distance,outcome,boundary_px,range_label,log. Returns 0 or
 * -1 with msg filled. */
int tl_eval_write_points_csv(const char *path, const tl_eval_run_t *run, char *msg,
                             size_t msg_len);
int tl_eval_write_points_fp(FILE *fp, const tl_eval_run_t *run);

/* Machine-readable results (JSON, format TL_EVAL_JSON_FORMAT): every log's
 * integer counts and series, and the derived figures for convenience. */
int tl_eval_write_json(const char *path, const tl_eval_run_t *run, char *msg, size_t msg_len);
int tl_eval_write_json_fp(FILE *fp, const tl_eval_run_t *run);
/* Read a results file (at most TL_EVAL_JSON_MAX_BYTES) and append its logs
 * to run (run->merged is set). Only the integer counts are read; derived
 * figures are recomputed. Returns 0, or -1 with run as it was and msg
 * naming the file, line and what is wrong. */
int tl_eval_read_json(const char *path, tl_eval_run_t *run, char *msg, size_t msg_len);
/* The same over text in memory (len bytes; origin names it in messages). */
int tl_eval_parse_json(const char *text, size_t len, const char *origin, tl_eval_run_t *run,
                       char *msg, size_t msg_len);

/* ---- writing results files (eval_output.c) ----
 * By the output policy (include/travlearn/port.h): each file is written to
 * a temporary file beside it and renamed over it at the end, so a failed
 * write (a full disk) leaves the old file whole and nothing behind. */

/* Writes run to an open stream; 0, or -1 on a stream error. */
typedef int (*tl_eval_fp_writer_t)(FILE *fp, const tl_eval_run_t *run);
/* One file. Returns 0 or -1 with msg naming the file. */
int tl_eval_write_file(const char *path, tl_eval_fp_writer_t write, const tl_eval_run_t *run,
                       char *msg, size_t msg_len);
/* Several files (NULL paths skipped), all or none: each is written in
 * full before any is put in place. Returns 0 or -1 with msg. */
typedef struct {
    const char *path;
    tl_eval_fp_writer_t write;
} tl_eval_output_t;
int tl_eval_write_outputs(const tl_eval_output_t *outs, size_t n, const tl_eval_run_t *run,
                          char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_EVAL_H */
