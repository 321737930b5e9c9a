/*
 * Resource caps a crafted input cannot pass: each test crafts a file,
 * runs the travlearn tool on it in a child process and measures the
 * child's peak memory (getrusage's ru_maxrss, through wait4), against the
 * bound the reader documents:
 *  - the log reader's decompressed chunk size, TL_LOG_MAX_CHUNK_BYTES
 *    (log.h; issue 13 defect 5: a 16 kB log claimed a 512 MB chunk and
 *    info/replay used ~570 MB);
 *  - eval results files: sizes checked before allocation ("frames":
 *    300000000), /dev/zero, and 10 MB files, whose parse is bounded by
 *    TL_EVAL_JSON_TREE_FACTOR x the text (eval.h; defect 4: 456 MB);
 *  - bounded whole-file reads (tl_read_file): a config and a ground truth
 *    from /dev/zero, an oversized sparse file refused by its size.
 * Each test prints what it measured. Skipped (77) without the tool.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, fileno */
#define _DEFAULT_SOURCE         /* wait4 */

#include <check.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tl_check.h"
#include "tl_check_tmp.h"
#include "eval/eval.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"

#ifdef TL_CAPS_HAVE_ZSTD
#include <zstd.h>
#endif

#define MB (1024.0 * 1024.0)

static char dir[256];
static const char *tool;

static const char *path(const char *name)
{
    static char p[4][512];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

/* Run the tool with the arguments (NULL-terminated) in a child, stdout
 * and stderr to err_file; returns the peak resident set in bytes and the
 * exit code in *code. */
static double run_tool(int *code, const char *err_file, ...)
{
    const char *argv[16];
    struct rusage ru;
    va_list ap;
    int n = 0, status = 0;
    pid_t pid;
    argv[n++] = tool;
    va_start(ap, err_file);
    while (n < 15 && (argv[n] = va_arg(ap, const char *)) != NULL)
        n++;
    va_end(ap);
    argv[n] = NULL;
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        int fd = open(err_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        execv(tool, (char *const *)(uintptr_t)argv);
        _exit(127);
    }
    ck_assert_int_eq(wait4(pid, &status, 0, &ru), pid);
    ck_assert_msg(WIFEXITED(status), "%s %s: killed by signal %d", tool, argv[1],
                  WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    *code = WEXITSTATUS(status);
    return (double)ru.ru_maxrss * 1024.0; /* ru_maxrss is in KiB on Linux */
}

static int file_has(const char *file, const char *text)
{
    static char buf[65536];
    FILE *f = fopen(file, "rb");
    size_t n;
    ck_assert_ptr_nonnull(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strstr(buf, text) != NULL;
}

/* What the tool needs for a tiny valid input: the bounds are this plus the
 * documented allowance. */
static double baseline(void)
{
    int code;
    const char *golden = getenv("TL_SOURCE_DIR");
    char log[512];
    double rss;
    ck_assert_ptr_nonnull(golden);
    snprintf(log, sizeof log, "%s/test/golden/scenario8.mcap", golden);
    rss = run_tool(&code, path("base.out"), "replay", log, NULL);
    ck_assert_int_eq(code, 0);
    return rss;
}

static void setup(void)
{
    tool = getenv("TL_TOOL");
    tl_tmpdir_make(dir, sizeof dir, "tl_caps");
}

static void teardown(void)
{
    tl_tmpdir_remove(dir);
}

/* ---- the log reader's chunk cap (defect 5) ------------------------------ */

#ifdef TL_CAPS_HAVE_ZSTD
static void put_u32(FILE *f, uint32_t v)
{
    int i;
    for (i = 0; i < 4; i++)
        fputc((int)((v >> (8 * i)) & 0xFFu), f);
}

static void put_u64(FILE *f, uint64_t v)
{
    int i;
    for (i = 0; i < 8; i++)
        fputc((int)((v >> (8 * i)) & 0xFFu), f);
}

/* A travlearn log's start (header, metadata, schemas, channels: a writer
 * abandoned before any frame), then one zstd Chunk whose records
 * decompress to `usize` zero bytes (no CRC, so only the size matters). */
static long craft_zstd_log(const char *file, uint64_t usize)
{
    static uint8_t zeros[1 << 20];
    tl_log_writer_t *w = NULL;
    tl_log_writer_opts_t wo;
    tl_config_t cfg;
    ZSTD_CCtx *cc = ZSTD_createCCtx();
    size_t cap = ZSTD_compressBound(sizeof zeros) + 4096, clen = 0;
    uint8_t *comp = (uint8_t *)malloc(cap * 4);
    uint64_t left = usize;
    FILE *f;
    long size;
    tl_config_default(&cfg);
    memset(&wo, 0, sizeof wo);
    wo.in_place = 1; /* abandoned in place: what a crash leaves */
    ck_assert_int_eq(tl_log_writer_open(&w, file, &cfg, NULL, &wo), TL_OK);
    tl_log_writer_abandon(w);
    ck_assert_ptr_nonnull(cc);
    ck_assert_ptr_nonnull(comp);
    ck_assert(!ZSTD_isError(ZSTD_CCtx_setPledgedSrcSize(cc, usize)));
    while (left > 0) {
        size_t part = left > sizeof zeros ? sizeof zeros : (size_t)left;
        ZSTD_inBuffer in = {zeros, part, 0};
        left -= part;
        while (in.pos < in.size || left == 0) {
            ZSTD_outBuffer out = {comp + clen, cap * 4 - clen, 0};
            size_t rc = ZSTD_compressStream2(cc, &out, &in, left == 0 ? ZSTD_e_end : ZSTD_e_continue);
            ck_assert(!ZSTD_isError(rc));
            clen += out.pos;
            ck_assert_uint_lt(clen, cap * 4 - 1024);
            if (left == 0 && rc == 0)
                break;
        }
    }
    ZSTD_freeCCtx(cc);
    f = fopen(file, "ab");
    ck_assert_ptr_nonnull(f);
    fputc(0x06, f);                                    /* Chunk */
    put_u64(f, 8 + 8 + 8 + 4 + 4 + 4 + 8 + clen);      /* record length */
    put_u64(f, 0);                                     /* message_start_time */
    put_u64(f, 0);                                     /* message_end_time */
    put_u64(f, usize);                                 /* uncompressed_size */
    put_u32(f, 0);                                     /* uncompressed_crc: none */
    put_u32(f, 4);
    fwrite("zstd", 1, 4, f);
    put_u64(f, clen);
    fwrite(comp, 1, clen, f);
    size = ftell(f);
    fclose(f);
    free(comp);
    return size;
}
#endif

START_TEST(test_chunk_cap)
{
#ifdef TL_CAPS_HAVE_ZSTD
    const char *big = path("big_chunk.mcap"), *limit = path("limit_chunk.mcap");
    double base, rss;
    long size;
    int code;
    if (tool == NULL)
        return;
    base = baseline();
    /* Far beyond the cap (what the old 512 MiB record limit allowed). */
    size = craft_zstd_log(big, 500ull * 1024u * 1024u);
    rss = run_tool(&code, path("info.out"), "info", big, NULL);
    ck_assert_msg(file_has(path("info.out"), "exceeds the limit"), "info did not name the limit");
    ck_assert_msg(rss < base + 16 * MB, "info of a %ld-byte log: %.0f MB (base %.0f MB)", size,
                  rss / MB, base / MB);
    printf("chunk cap: %ld-byte log claiming a 500 MiB chunk: info %.1f MB peak (exit %d), ",
           size, rss / MB, code);
    rss = run_tool(&code, path("replay.out"), "replay", big, NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(rss < base + 16 * MB, "replay: %.0f MB (base %.0f MB)", rss / MB, base / MB);
    printf("replay %.1f MB (exit %d); tool baseline %.1f MB\n", rss / MB, code, base / MB);
    /* Just under the cap: allowed, and then the documented bound holds. */
    size = craft_zstd_log(limit, TL_LOG_MAX_CHUNK_BYTES - 1u);
    rss = run_tool(&code, path("info2.out"), "info", limit, NULL);
    ck_assert_msg(!file_has(path("info2.out"), "exceeds the limit"), "a chunk within the cap "
                  "was refused for its size");
    ck_assert_msg(rss < base + (double)TL_LOG_MAX_CHUNK_BYTES * 1.25 + 16 * MB,
                  "a chunk at the cap: %.0f MB (cap %.0f MB)", rss / MB,
                  (double)TL_LOG_MAX_CHUNK_BYTES / MB);
    printf("chunk cap: a chunk just under TL_LOG_MAX_CHUNK_BYTES (%.1f MB) from %ld bytes: "
           "info %.1f MB peak\n", (double)TL_LOG_MAX_CHUNK_BYTES / MB, size, rss / MB);
#else
    printf("chunk cap: skipped, this build has no libzstd to craft a compressed chunk\n");
#endif
}
END_TEST

/* ---- eval results (defect 4) --------------------------------------------- */

/* One log of `frames` frames, every required member, the series written
 * by series() (a results file as eval writes it, or a lie about frames). */
static void write_results(const char *file, uint32_t frames, uint32_t series_len)
{
    FILE *f = fopen(file, "wb");
    uint32_t i;
    int k;
    static const char *const names[3] = {"models", "usable", "correct"};
    ck_assert_ptr_nonnull(f);
    fprintf(f, "{\"travlearn_eval\": 1, \"logs\": [{\"log\": \"a.mcap\", \"gt\": \"a.csv\", "
               "\"frames\": %lu, \"gt_frames\": 1, \"window\": 16, \"gt_rows\": 1, "
               "\"extra_rows\": 0, \"confusion\": [[1,0,0],[0,0,0],[0,0,0]], \"outside\": 0, "
               "\"boundary\": {\"err_boundary\": 0, \"err_interior\": 0, \"err_outside\": 0, "
               "\"all_boundary\": 0, \"all_interior\": 0, \"all_outside\": 0, "
               "\"err_hist\": [0,0,0,0,0,0,0,0]}, \"stereo\": [[0,0,0],[0,0,0],[0,0,0]], "
               "\"series\": {",
            (unsigned long)frames);
    for (k = 0; k < 3; k++) {
        fprintf(f, "%s\"%s\": [", k ? ", " : "", names[k]);
        for (i = 0; i < series_len; i++)
            fprintf(f, "%s%u", i ? "," : "", (unsigned)(i % 97u));
        fputc(']', f);
    }
    fprintf(f, "}}]}\n");
    fclose(f);
}

START_TEST(test_eval_sizes_checked)
{
    const char *lie = path("frames.json"), *out = path("merge.out");
    double base, rss;
    int code;
    if (tool == NULL)
        return;
    base = baseline();
    write_results(lie, 300000000u, 3);
    rss = run_tool(&code, out, "eval", "--merge", lie, NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(file_has(out, "fewer entries than frames"), "no message naming the series");
    ck_assert_msg(rss < base + 8 * MB, "\"frames\": 300000000: %.0f MB", rss / MB);
    printf("eval cap: \"frames\": 300000000 refused before allocating, %.1f MB peak\n",
           rss / MB);
    rss = run_tool(&code, out, "eval", "--merge", "/dev/zero", NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(rss < base + 8 * MB, "/dev/zero: %.0f MB", rss / MB);
    printf("eval cap: --merge /dev/zero refused, %.1f MB peak\n", rss / MB);
}
END_TEST

START_TEST(test_eval_10mb)
{
    const char *lean = path("series.json"), *fat = path("strings.json"), *out = path("m.out");
    double base, rss, bound;
    const double text = 10.0 * MB;
    FILE *f;
    long i, n;
    int code;
    if (tool == NULL)
        return;
    base = baseline();
    bound = base + text * (1.0 + TL_EVAL_JSON_TREE_FACTOR) + 1 * MB + 8 * MB;
    /* A results file as eval writes it, 10 MB of series: it merges. */
    write_results(lean, 1300000u, 1300000u);
    rss = run_tool(&code, out, "eval", "--merge", lean, NULL);
    ck_assert_msg(code == 0, "a 10 MB results file did not merge (exit %d)", code);
    ck_assert_msg(rss < bound, "10 MB of series: %.0f MB, bound %.0f MB", rss / MB, bound / MB);
    printf("eval cap: 10 MB results file of series merged, %.1f MB peak (bound %.1f MB)\n",
           rss / MB, bound / MB);
    /* 10 MB of empty strings, the costliest JSON per byte: refused. */
    f = fopen(fat, "wb");
    ck_assert_ptr_nonnull(f);
    n = (long)(text / 3);
    fputs("{\"travlearn_eval\": 1, \"x\": [", f);
    for (i = 0; i < n; i++)
        fputs(i ? ",\"\"" : "\"\"", f);
    fputs("], \"logs\": []}\n", f);
    fclose(f);
    rss = run_tool(&code, out, "eval", "--merge", fat, NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(file_has(out, "bytes of memory"), "no message naming the memory budget");
    ck_assert_msg(rss < bound, "10 MB of strings: %.0f MB, bound %.0f MB", rss / MB, bound / MB);
    printf("eval cap: 10 MB of empty strings refused at the tree budget, %.1f MB peak\n",
           rss / MB);
}
END_TEST

/* ---- bounded whole-file reads -------------------------------------------- */

START_TEST(test_file_caps)
{
    const char *src = getenv("TL_SOURCE_DIR"), *sparse = path("sparse.cfg"), *out = path("c.out");
    char log[512];
    double base, rss;
    int code, fd;
    if (tool == NULL)
        return;
    base = baseline();
    snprintf(log, sizeof log, "%s/test/golden/scenario8.mcap", src);
    /* A config may hold NUL bytes (they are reported by line): /dev/zero
     * is read up to the config cap (16 MiB) and refused. */
    rss = run_tool(&code, out, "replay", log, "--config", "/dev/zero", NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(file_has(out, "larger than"), "no message naming the size");
    ck_assert_msg(rss < base + 1.5 * 16 * MB + 8 * MB, "--config /dev/zero: %.0f MB", rss / MB);
    printf("file caps: replay --config /dev/zero refused, %.1f MB peak\n", rss / MB);
    /* A 4 GiB (sparse) config is refused by its size, before reading. */
    fd = open(sparse, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(ftruncate(fd, (off_t)1 << 32), 0);
    close(fd);
    rss = run_tool(&code, out, "replay", log, "--config", sparse, NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(rss < base + 4 * MB, "a 4 GiB config: %.0f MB", rss / MB);
    printf("file caps: a 4 GiB config refused by its size, %.1f MB peak\n", rss / MB);
    /* Ground truth from /dev/zero: read up to TL_GT_MAX_FILE_BYTES, refused. */
    rss = run_tool(&code, out, "eval", log, "/dev/zero", NULL);
    ck_assert_int_ne(code, 0);
    ck_assert_msg(rss < base + 1.5 * 64 * MB + 8 * MB, "eval GT /dev/zero: %.0f MB", rss / MB);
    printf("file caps: eval LOG /dev/zero refused, %.1f MB peak\n", rss / MB);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("resource caps");
    TCase *tc = tcase_create("caps");
    if (getenv("TL_TOOL") == NULL || getenv("TL_SOURCE_DIR") == NULL) {
        printf("SKIP: the travlearn tool is not built (TL_TOOL unset)\n");
        return 77;
    }
    tcase_set_timeout(tc, 600);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_chunk_cap);
    tcase_add_test(tc, test_eval_sizes_checked);
    tcase_add_test(tc, test_eval_10mb);
    tcase_add_test(tc, test_file_caps);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
