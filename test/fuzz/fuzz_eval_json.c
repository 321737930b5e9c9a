/*
 * Fuzz target for eval results files (tools/eval/eval_json_read.c), what
 * `travlearn eval --merge` reads.
 *
 * Arbitrary bytes are parsed as a results file (tl_eval_parse_json; NUL
 * bytes become spaces: the file reader refuses them first) into a run that
 * already holds one log. Whatever the input:
 *  - 0 or -1 with a message; on -1 the run is as it was (one log);
 *  - the tree the parser builds stays within its memory budget (a file
 *    that needs more is refused: see eval.h), so a small input can never
 *    make a large allocation (libFuzzer's -rss_limit_mb and
 *    -malloc_limit_mb report one);
 *  - on 0 every log read has its three series of `frames` entries, and
 *    writing the run back (tl_eval_write_json_fp) and parsing that gives
 *    the same counts.
 * Seeds in corpus_eval_json/: results files of eval (one and two logs,
 * ablation variants, labeller pairs) and broken ones.
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include "fuzz_util.h"

#include "eval/eval.h"

static void tl_fz_same(const tl_eval_log_t *a, const tl_eval_log_t *b)
{
    if (a->frames != b->frames || a->gt_frames != b->gt_frames || a->window != b->window ||
        a->gt_rows != b->gt_rows || memcmp(&a->counts, &b->counts, sizeof a->counts) != 0 ||
        memcmp(a->stereo, b->stereo, sizeof a->stereo) != 0 || a->n_pairs != b->n_pairs ||
        a->n_variants != b->n_variants) {
        tl_fz_fail("a results file written back reads differently");
    }
    if (a->frames > 0 &&
        (memcmp(a->series_models, b->series_models, a->frames * sizeof *a->series_models) !=
             0 ||
         memcmp(a->series_usable, b->series_usable, a->frames * sizeof *a->series_usable) !=
             0 ||
         memcmp(a->series_correct, b->series_correct, a->frames * sizeof *a->series_correct) !=
             0)) {
        tl_fz_fail("a series written back reads differently");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_eval_run_t run, again;
    char msg[512];
    char *buf = NULL;
    size_t blen = 0, i;
    FILE *f;
    int rc;
    char *text = tl_fz_text_nonul(data, size);
    if (text == NULL) {
        return 0;
    }
    tl_eval_run_init(&run);
    if (tl_eval_run_add_log(&run, 2) == NULL) {
        free(text);
        return 0;
    }
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_eval_parse_json(text, size, "fuzz", &run, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    free(text);
    if (rc != 0) {
        if (rc != -1 || run.n_logs != 1) {
            tl_fz_fail("a refused results file changed the run");
        }
        tl_eval_run_free(&run);
        return 0;
    }
    f = open_memstream(&buf, &blen);
    if (f != NULL) {
        if (tl_eval_write_json_fp(f, &run) != 0) {
            tl_fz_fail("a run read from a results file cannot be written");
        }
        fclose(f);
        tl_eval_run_init(&again);
        if (tl_eval_parse_json(buf, blen, "round trip", &again, msg, sizeof msg) != 0) {
            fprintf(stderr, "%s\n", msg);
            tl_fz_fail("a results file written back does not parse");
        }
        if (again.n_logs != run.n_logs) {
            tl_fz_fail("a results file written back has another number of logs");
        }
        for (i = 0; i < run.n_logs; i++) {
            tl_fz_same(&run.logs[i], &again.logs[i]);
        }
        tl_eval_run_free(&again);
        free(buf);
    }
    tl_eval_run_free(&run);
    return 0;
}
