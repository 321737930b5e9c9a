/*
 * `travlearn eval LOG GT.csv [LOG2 GT2.csv ...] [--out points.csv]
 *                 [--report report.html] [--report-frames N] [--ablation]
 *                 [--config FILE] [--json results.json] [--models FILE]`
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
#include "common/cli_tables.h"
#include "eval/eval.h"
#include "report/report.h"
#include "travlearn/port.h"

/* The command line as typed, for the report's provenance: arguments with
 * anything but [A-Za-z0-9_./:=+,@%-] in single quotes. malloc'd; NULL when
 * out of memory. */
static char *command_line(int argc, char **argv)
{
    size_t n = sizeof "travlearn", k;
    int i;
    char *s, *p;
    for (i = 0; i < argc; i++)
        n += 3 + 4 * strlen(argv[i]);
    s = p = calloc(n, 1);
    if (!s)
        return NULL;
    p += sprintf(p, "travlearn");
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        int plain = *a != '\0';
        for (k = 0; a[k]; k++)
            plain &= strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                            "_./:=+,@%-", a[k]) != NULL;
        *p++ = ' ';
        if (plain) {
            p += sprintf(p, "%s", a);
            continue;
        }
        *p++ = '\'';
        for (k = 0; a[k]; k++) {
            if (a[k] == '\'')
                p += sprintf(p, "'\\''");
            else
                *p++ = a[k];
        }
        *p++ = '\'';
        *p = '\0';
    }
    return s;
}

/* The results of a log that run already holds (the same log, ground
 * truth, frames and counts), among logs [first, n_logs): its index, or -1.
 * Merging it again would count its points twice. */
static int duplicate(const tl_eval_run_t *run, uint32_t first, uint32_t *earlier)
{
    uint32_t i, j;
    for (i = first; i < run->n_logs; i++)
        for (j = 0; j < i; j++) {
            const tl_eval_log_t *a = &run->logs[i], *b = &run->logs[j];
            if (strcmp(a->log_path, b->log_path) == 0 && strcmp(a->gt_path, b->gt_path) == 0 &&
                a->frames == b->frames && a->gt_rows == b->gt_rows &&
                memcmp(&a->counts, &b->counts, sizeof a->counts) == 0) {
                *earlier = j;
                return (int)i;
            }
        }
    return -1;
}

int tl_cmd_eval(int argc, char **argv)
{
    const char *const *pos = NULL;
    const char *out_path = NULL, *report_path = NULL, *json_path = NULL, *models_path;
    uint8_t *models = NULL;
    size_t models_len = 0;
    tl_cli_args_t args;
    tl_eval_opts_t opts;
    tl_eval_run_t run;
    char msg[1024], *cmdline;
    int i, n_pos = 0, merge = 0, rc;

    memset(&opts, 0, sizeof opts);
    cmdline = command_line(argc, argv); /* before the parser reorders argv */
    rc = tl_cli_start(&tl_cli_eval, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO) {
        free(cmdline);
        return TL_CLI_EXIT(rc);
    }
    if (tl_cli_check_files(&args) != 0) { /* no output over a log, a GT or a results file */
        free(cmdline);
        return TL_EXIT_FAIL;
    }
    rc = 0;
    pos = (const char **)args.operands;
    n_pos = args.n_operands;
    out_path = tl_cli_text(&args, TL_EVAL_OUT);
    report_path = tl_cli_text(&args, TL_EVAL_REPORT);
    json_path = tl_cli_text(&args, TL_EVAL_JSON);
    opts.config_path = tl_cli_text(&args, TL_EVAL_CONFIG);
    models_path = tl_cli_text(&args, TL_EVAL_MODELS);
    opts.ablation = tl_cli_given(&args, TL_EVAL_ABLATION);
    merge = tl_cli_given(&args, TL_EVAL_MERGE);
    if (n_pos == 0 || (!merge && n_pos % 2 != 0)) {
        if (merge)
            tl_cli_usage_error(&tl_cli_eval, "--merge needs results files");
        else
            tl_cli_usage_error(&tl_cli_eval, "give LOG GT.csv pairs (%d argument%s given)",
                               n_pos, n_pos == 1 ? "" : "s");
        free(cmdline);
        return TL_EXIT_USAGE;
    }
    if (merge && (out_path || opts.ablation || opts.config_path || models_path)) {
        tl_cli_usage_error(&tl_cli_eval, "--merge reads results only: --out, --ablation, "
                                         "--config and --models need the logs");
        free(cmdline);
        return TL_EXIT_USAGE;
    }
    if (models_path) {
        rc = tl_models_file_read(models_path, &models, &models_len, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn eval: %s\n", msg);
            free(models);
            free(cmdline);
            return TL_EXIT_FAIL;
        }
        opts.models = models;
        opts.models_len = models_len;
    }

    tl_eval_run_init(&run);
    if (report_path)
        run.max_snapshots = (uint32_t)args.v[TL_EVAL_REPORT_FRAMES].u;
    if (merge) {
        for (i = 0; i < n_pos && rc == 0; i++) {
            uint32_t before = run.n_logs, earlier = 0;
            int dup;
            if (tl_eval_read_json(pos[i], &run, msg, sizeof msg) != 0) {
                fprintf(stderr, "travlearn eval: %s\n", msg);
                rc = TL_EXIT_FAIL;
            } else if ((dup = duplicate(&run, before, &earlier)) >= 0) {
                fprintf(stderr, "travlearn eval: --merge: %s holds the results of %s against %s "
                                "that %s already gave: merging them again would count their "
                                "points twice\n",
                        pos[i], run.logs[dup].log_path, run.logs[dup].gt_path,
                        earlier < before ? "an earlier results file" : "it");
                rc = TL_EXIT_FAIL;
            }
        }
    } else {
        int n_logs = n_pos / 2;
        for (i = 0; i < n_logs && rc == 0; i++) {
            if (args.verbosity >= 0)
                fprintf(stderr, "travlearn eval: %s against %s%s\n", pos[2 * i],
                        pos[2 * i + 1], opts.ablation ? " (with ablation)" : "");
            if (tl_eval_add_log(&run, pos[2 * i], pos[2 * i + 1], &opts, msg, sizeof msg) != 0) {
                fprintf(stderr, "travlearn eval: %s\n", msg);
                rc = TL_EXIT_FAIL;
            } else if (args.verbosity > 0) {
                const tl_eval_log_t *lg = &run.logs[run.n_logs - 1];
                fprintf(stderr, "travlearn eval: %s: %u frames replayed, %u with ground truth, "
                                "%llu ground-truth rows, %u models at the end\n",
                        lg->log_path, lg->frames, lg->gt_frames, (unsigned long long)lg->gt_rows,
                        lg->frames && lg->series_models ? lg->series_models[lg->frames - 1] : 0u);
            }
        }
    }
    if (rc == 0) {
        for (i = 0; i < (int)run.n_logs; i++)
            if (run.logs[i].recovered)
                rc = TL_EXIT_DAMAGED; /* done, on the frames recovered */
        tl_eval_print_tables(stdout, &run);
        fflush(stdout);
    }
    if (rc == 0 || rc == TL_EXIT_DAMAGED) {
        /* what the report says produced it */
        run.command_line = cmdline;
        run.config_path = opts.config_path;
        if (merge) {
            run.merged_from = pos;
            run.n_merged_from = (size_t)n_pos;
        }
        /* all of them or none (the output policy, eval.h) */
        tl_eval_output_t outs[3];
        outs[0].path = out_path;
        outs[0].write = tl_eval_write_points_fp;
        outs[1].path = json_path;
        outs[1].write = tl_eval_write_json_fp;
        outs[2].path = report_path;
        outs[2].write = tl_report_html_write_fp;
        if (tl_eval_write_outputs(outs, 3, &run, msg, sizeof msg) != 0) {
            rc = TL_EXIT_FAIL;
            fprintf(stderr, "travlearn eval: %s\n", msg);
        } else {
            if (out_path)
                printf("points: %s (%zu)\n", out_path, run.n_points);
            if (json_path)
                printf("results: %s\n", json_path);
            if (report_path)
                printf("report: %s\n", report_path);
        }
    }
    tl_eval_run_free(&run);
    free(cmdline);
    free(models);
    return rc;
}
