/*
 * The evaluation's HTML report (tools/report/), from a run of tools/eval:
 * `eval --report`. report_html.c writes the document and its tables,
 * report_frames.c the frames (tools/eval/eval_frames.c keeps them during
 * the evaluation), report_chart.c the charts, report_prov.c the provenance
 * block. The parts write to one FILE; write errors are caught once, by
 * tl_report_html_write.
 */
#ifndef TRAVLEARN_TOOLS_REPORT_H
#define TRAVLEARN_TOOLS_REPORT_H

#include <stdio.h>

#include "eval/eval.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One self-contained HTML file (inline SVG, images as data: URIs, no
 * scripts, no network): the tables, the confusion matrices, the ablation
 * per log, the charts over time, the frames kept (worst first, each
 * enlarging when clicked) and a provenance block (travlearn version, the
 * run's command line, the config, every input file's name and SHA-256, the
 * date: UTC now, or SOURCE_DATE_EPOCH when set). Written by the output
 * policy (tl_eval_write_file). Returns 0 or -1 with msg filled. */
int tl_report_html_write(const char *path, const tl_eval_run_t *run, char *msg, size_t msg_len);
/* The same to an open stream (tl_eval_fp_writer_t); 0, or -1 on a stream
 * error. */
int tl_report_html_write_fp(FILE *fp, const tl_eval_run_t *run);

/* ---- the parts (for report_*.c and their tests) --------------------------- */

/* The paper's colours: traversable yellow, not traversable magenta. */
#define TL_REPORT_GROUND "#ffff00"
#define TL_REPORT_OBSTACLE "#ff00ff"

/* Text with & < > " escaped. */
void tl_report_put_html(FILE *fp, const char *s);
/* The file name of a path. */
const char *tl_report_base_name(const char *path);
/* 100 k / n, 0 when n is 0. */
double tl_report_pct(uint64_t k, uint64_t n);

/* The legend and the frames, worst first (an empty section after
 * --merge, saying why). */
void tl_report_frames(FILE *fp, const tl_eval_run_t *run);
/* Agreement and the model count over time, one chart per log. */
void tl_report_charts(FILE *fp, const tl_eval_run_t *run);
/* The boundary distance histogram of the errors. */
void tl_report_histogram(FILE *fp, const tl_eval_boundary_t *b);
/* What produced the report (the run's command_line, config_path,
 * merged_from). */
void tl_report_provenance(FILE *fp, const tl_eval_run_t *run);

/* SHA-256 (FIPS 180-4), for the provenance block's file digests. */
typedef struct {
    uint32_t h[8];
    uint64_t len;               /* bytes so far */
    uint8_t buf[64];
    size_t fill;
} tl_sha256_t;
void tl_sha256_init(tl_sha256_t *s);
void tl_sha256_update(tl_sha256_t *s, const void *data, size_t n);
/* Finish and write the digest as 64 lowercase hex digits and a NUL. */
void tl_sha256_hex(tl_sha256_t *s, char hex[65]);
/* A whole file, read in pieces. 0, or -1 with msg (errno's text). */
int tl_sha256_file(const char *path, char hex[65], uint64_t *size, char *msg, size_t msg_len);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_REPORT_H */
