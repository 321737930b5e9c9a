/*
 * `travlearn eval LOG GT.csv [LOG2 GT2.csv ...] [--out points.csv]
 *                 [--report report.html] [--ablation] [--config FILE]
 *                 [--json results.json]`
 * `travlearn eval --merge a.json b.json ... [--json merged.json]
 *                 [--report report.html]`
 *
 * The paper's evaluation (see eval.h). Results files let many logs be
 * evaluated by separate jobs (xargs -P, GNU parallel, Slurm arrays), one
 * --json each, and merged afterwards: merging sums the integer counts, so
 * the merged tables equal those of one run over all the logs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "eval/eval.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: travlearn eval LOG GT.csv [LOG2 GT2.csv ...] [--out points.csv]\n"
            "                      [--report report.html] [--ablation] [--config FILE]\n"
            "                      [--json results.json]\n"
            "       travlearn eval --merge a.json b.json ... [--json merged.json]\n"
            "                      [--report report.html]\n"
            "Replays each LOG from an empty model set and, at every frame with ground truth,\n"
            "scores its points by what has been learned so far. Prints per log and in total\n"
            "the points, usable points (U labels are not usable), correct, incorrect,\n"
            "%% correct with a Wilson 95%% interval, the error distribution, where errors are\n"
            "relative to class boundaries, stereo labels against the person and the\n"
            "agreement of two labellers (Cohen's kappa).\n"
            "  --out FILE      per-point CSV: the ground-truth fields, the system's label,\n"
            "                  model id, match distance, outcome, boundary distance\n"
            "  --report FILE   a self-contained HTML report\n"
            "  --json FILE     machine-readable results, for --merge\n"
            "  --ablation      also evaluate texture off, colour off, colour only and\n"
            "                  singleton removal on/off (one table)\n"
            "  --config FILE   settings applied on top of each log's recorded config\n"
            "  --merge         the arguments are results files from --json\n");
}

int tl_cmd_eval(int argc, char **argv)
{
    const char **pos = NULL, *out_path = NULL, *report_path = NULL, *json_path = NULL;
    tl_eval_opts_t opts;
    tl_eval_run_t run;
    char msg[1024];
    int i, n_pos = 0, merge = 0, rc = 0;

    memset(&opts, 0, sizeof opts);
    pos = calloc((size_t)(argc > 0 ? argc : 1), sizeof *pos);
    if (!pos) {
        fprintf(stderr, "travlearn eval: out of memory\n");
        return TL_EXIT_FAIL;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            free(pos);
            return TL_EXIT_OK;
        } else if (strcmp(a, "--out") == 0 && i + 1 < argc) {
            out_path = argv[++i];
        } else if (strcmp(a, "--report") == 0 && i + 1 < argc) {
            report_path = argv[++i];
        } else if (strcmp(a, "--json") == 0 && i + 1 < argc) {
            json_path = argv[++i];
        } else if (strcmp(a, "--config") == 0 && i + 1 < argc) {
            opts.config_path = argv[++i];
        } else if (strcmp(a, "--ablation") == 0) {
            opts.ablation = 1;
        } else if (strcmp(a, "--merge") == 0) {
            merge = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "travlearn eval: unknown option or missing value: %s\n", a);
            usage(stderr);
            free(pos);
            return TL_EXIT_USAGE;
        } else {
            pos[n_pos++] = a;
        }
    }
    if (n_pos == 0 || (!merge && n_pos % 2 != 0)) {
        fprintf(stderr, merge ? "travlearn eval: --merge needs results files\n"
                              : "travlearn eval: give LOG GT.csv pairs (%d argument%s given)\n",
                n_pos, n_pos == 1 ? "" : "s");
        usage(stderr);
        free(pos);
        return TL_EXIT_USAGE;
    }
    if (merge && (out_path || opts.ablation || opts.config_path)) {
        fprintf(stderr, "travlearn eval: --merge reads results only: --out, --ablation and "
                        "--config need the logs\n");
        free(pos);
        return TL_EXIT_USAGE;
    }

    tl_eval_run_init(&run);
    if (merge) {
        for (i = 0; i < n_pos && rc == 0; i++)
            if (tl_eval_read_json(pos[i], &run, msg, sizeof msg) != 0)
                rc = TL_EXIT_FAIL;
    } else {
        int n_logs = n_pos / 2;
        if (report_path) {
            opts.snapshots = TL_EVAL_MAX_SNAPSHOTS / (uint32_t)n_logs;
            if (opts.snapshots == 0)
                opts.snapshots = 1;
        }
        for (i = 0; i < n_logs && rc == 0; i++) {
            fprintf(stderr, "travlearn eval: %s against %s%s\n", pos[2 * i], pos[2 * i + 1],
                    opts.ablation ? " (with ablation)" : "");
            if (tl_eval_add_log(&run, pos[2 * i], pos[2 * i + 1], &opts, msg, sizeof msg) != 0)
                rc = TL_EXIT_FAIL;
        }
    }
    if (rc == 0) {
        tl_eval_print_tables(stdout, &run);
        fflush(stdout);
    }
    if (rc == 0 && out_path) {
        if (tl_eval_write_points_csv(out_path, &run, msg, sizeof msg) != 0)
            rc = TL_EXIT_FAIL;
        else
            printf("points: %s (%zu)\n", out_path, run.n_points);
    }
    if (rc == 0 && json_path) {
        if (tl_eval_write_json(json_path, &run, msg, sizeof msg) != 0)
            rc = TL_EXIT_FAIL;
        else
            printf("results: %s\n", json_path);
    }
    if (rc == 0 && report_path) {
        if (tl_report_html_write(report_path, &run, msg, sizeof msg) != 0)
            rc = TL_EXIT_FAIL;
        else
            printf("report: %s\n", report_path);
    }
    if (rc != 0)
        fprintf(stderr, "travlearn eval: %s\n", msg);
    tl_eval_run_free(&run);
    free(pos);
    return rc;
}
