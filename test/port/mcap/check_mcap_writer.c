/*
 * MCAP writer (port/mcap/mcap_write*.c): argument and state errors, the
 * fsync option, and a full disk (at open, and mid-log: the error is sticky
 * and every chunk flushed before is read back).
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

START_TEST(test_writer_errors)
{
    tl_mcap_writer_t *w = NULL;
    char path[1024], err[256];
    uint16_t id;
    tl_mcap_kv_t bad[1] = {{"k", NULL}};
    tmp_path(path, sizeof path, "errors.mcap");
    ck_assert_int_eq(tl_mcap_writer_open(NULL, path, NULL, err, sizeof err), TL_MCAP_ERR_NULL);
    ck_assert_int_eq(tl_mcap_writer_open(&w, "/nonexistent-dir/x.mcap", NULL, err, sizeof err),
                     TL_MCAP_ERR_IO);
    ck_assert(strstr(err, "/nonexistent-dir/x.mcap") != NULL);
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, NULL, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 1, "/t", "cdr", NULL, 0, &id),
                     TL_MCAP_ERR_ARG);                 /* no schema 1 yet */
    ck_assert(strstr(tl_mcap_writer_errmsg(w), "unknown schema") != NULL);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", bad, 1, &id),
                     TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", NULL, 0, &id), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, 2, 0, 0, 0, "x", 1), TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, 0, 0, 0, 0, "x", 1), TL_MCAP_ERR_ARG);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 0, 0, NULL, 1), TL_MCAP_ERR_ARG);
    /* argument errors are not sticky */
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 5, 5, "{}", 2), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_finish(w), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 0, 0, 0, "x", 1), TL_MCAP_ERR_STATE);
    ck_assert_int_eq(tl_mcap_writer_finish(w), TL_MCAP_ERR_STATE);
    tl_mcap_writer_free(w);
    tl_mcap_writer_free(NULL);
    ck_assert_int_eq(tl_mcap_writer_close(NULL), TL_MCAP_ERR_NULL);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(NULL), TL_MCAP_ERR_NULL);
}
END_TEST

START_TEST(test_fsync_option)
{
    tl_mcap_writer_t *w = NULL;
    tl_mcap_writer_options_t opt;
    char path[1024], err[256];
    uint16_t id;
    uint8_t *buf;
    size_t size;
    readout_t o;
    tmp_path(path, sizeof path, "fsync.mcap");
    tl_mcap_writer_options_default(&opt);
    opt.fsync_each_chunk = 1;
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, &opt, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, 0, "/t", "json", NULL, 0, &id), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(w, id, 1, 5, 5, "{}", 2), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_OK);
    buf = read_whole(path, &size);
    read_all_mem(buf, size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_eq(o.n_got, 1);
    free(buf);
}
END_TEST

START_TEST(test_dev_full)
{
    tl_mcap_writer_t *w = NULL;
    char err[256] = "";
    int rc;
    if (access("/dev/full", W_OK) != 0) {
        printf("TL_SKIP: no /dev/full\n");
        return;
    }
    rc = tl_mcap_writer_open(&w, "/dev/full", NULL, err, sizeof err);
    ck_assert_int_eq(rc, TL_MCAP_ERR_IO);
    ck_assert_ptr_null(w);
    ck_assert_msg(strstr(err, "/dev/full") != NULL && strstr(err, strerror(ENOSPC)) != NULL,
                  "%s", err);
}
END_TEST

/* A disk that fills up mid-log (file size limit): the write fails with an
 * error, the error is sticky, and every chunk flushed before is read back. */
START_TEST(test_disk_full_midway)
{
    tl_mcap_writer_t *w = NULL;
    char path[1024], err[256];
    struct rlimit old, lim;
    void (*old_handler)(int);
    uint16_t sc, ch;
    uint8_t payload[100];
    int f, rc = TL_MCAP_OK, ok_chunks = 0, k;
    size_t size;
    uint8_t *buf;
    readout_t o;

    memset(payload, 0xAB, sizeof payload);
    tmp_path(path, sizeof path, "full.mcap");
    ck_assert_int_eq(tl_mcap_writer_open(&w, path, NULL, err, sizeof err), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_schema(w, "s", "ros2msg", "x", 1, &sc), TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_add_channel(w, sc, "/t", "cdr", NULL, 0, &ch), TL_MCAP_OK);

    ck_assert_int_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 2000;
    old_handler = signal(SIGXFSZ, SIG_IGN);
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    for (f = 0; f < 100 && rc == TL_MCAP_OK; f++) {
        for (k = 0; k < 2 && rc == TL_MCAP_OK; k++)
            rc = tl_mcap_writer_write_message(w, ch, (uint32_t)f, (uint64_t)f * 10u + (uint64_t)k,
                                              (uint64_t)f * 10u, payload, sizeof payload);
        if (rc == TL_MCAP_OK)
            rc = tl_mcap_writer_flush_chunk(w);
        if (rc == TL_MCAP_OK)
            ok_chunks++;
    }
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, old_handler);

    ck_assert_int_eq(rc, TL_MCAP_ERR_IO);
    ck_assert_msg(strstr(tl_mcap_writer_errmsg(w), "write at byte") != NULL, "%s",
                  tl_mcap_writer_errmsg(w));
    ck_assert_int_gt(ok_chunks, 2);
    /* sticky: nothing more is written, the same error comes back */
    ck_assert_int_eq(tl_mcap_writer_write_message(w, ch, 0, 0, 0, payload, 1), TL_MCAP_ERR_IO);
    ck_assert_int_eq(tl_mcap_writer_flush_chunk(w), TL_MCAP_ERR_IO);
    ck_assert_int_eq(tl_mcap_writer_close(w), TL_MCAP_ERR_IO);

    buf = read_whole(path, &size);
    ck_assert_uint_le(size, 2000);
    read_all_mem(buf, size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_TRUNCATED);
    ck_assert_uint_eq(o.stats.chunks, (unsigned)ok_chunks);
    ck_assert_uint_eq(o.n_got, (size_t)ok_chunks * 2u);
    free(buf);
}
END_TEST


int main(void)
{
    Suite *s = suite_create("mcap_writer");
    TCase *tc;
    tc = mcap_tcase(s, "basic");
    tcase_add_test(tc, test_writer_errors);
    tcase_add_test(tc, test_fsync_option);
    tc = mcap_tcase(s, "full_disk");
    tcase_add_test(tc, test_dev_full);
    tcase_add_test(tc, test_disk_full_midway);
    return mcap_run(s);
}
