/*
 * Writing the evaluation's files (points CSV, results JSON, HTML report) by
 * the output policy of include/travlearn/port.h (see eval.h).
 */
#include <stdlib.h>

#include "eval.h"
#include "travlearn/port.h"

#define TL_EVAL_MAX_OUTPUTS 8

int tl_eval_write_file(const char *path, tl_eval_fp_writer_t write, const tl_eval_run_t *run,
                       char *msg, size_t msg_len)
{
    tl_eval_output_t one;
    one.path = path;
    one.write = write;
    return tl_eval_write_outputs(&one, 1, run, msg, msg_len);
}

int tl_eval_write_outputs(const tl_eval_output_t *outs, size_t n, const tl_eval_run_t *run,
                          char *msg, size_t msg_len)
{
    tl_out_t out[TL_EVAL_MAX_OUTPUTS];
    FILE *fp[TL_EVAL_MAX_OUTPUTS];
    size_t i;
    int rc = 0;
    if (n > TL_EVAL_MAX_OUTPUTS) {
        tl_msgf(msg, msg_len, "too many output files");
        return -1;
    }
    for (i = 0; i < n; i++) {
        tl_out_init(&out[i]);
        fp[i] = NULL;
    }
    /* Write each in full (a stream error or a failed flush shows in its
     * close) ... */
    for (i = 0; i < n && rc == 0; i++) {
        if (outs[i].path == NULL)
            continue;
        fp[i] = tl_out_fopen(&out[i], outs[i].path, 0, msg, msg_len);
        if (fp[i] == NULL) {
            rc = -1;
            break;
        }
        (void)outs[i].write(fp[i], run);
        if (fflush(fp[i]) != 0 || ferror(fp[i])) {
            (void)tl_out_fclose(&out[i], fp[i], 1, msg, msg_len); /* names the error */
            fp[i] = NULL;
            rc = -1;
        }
    }
    /* ... then put them in place, or remove them all. */
    for (i = 0; i < n; i++) {
        if (fp[i] != NULL &&
            tl_out_fclose(&out[i], fp[i], rc == 0, msg, msg_len) != TL_OK && rc == 0)
            rc = -1;
        tl_out_abort(&out[i]);
    }
    return rc;
}
