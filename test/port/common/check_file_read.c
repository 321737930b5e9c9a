/*
 * The one whole-file reader (port/common/file_read.c, tl_read_file) that
 * every tool and port reader goes through: contents and length exactly,
 * the size cap at its boundary, the NUL policy both ways, and each refusal
 * named by path and by what the file should have been.
 *
 * It lives with the tools' shared code until test/port/ has a common/
 * folder of its own.
 */
#define _POSIX_C_SOURCE 200809L   /* mkdtemp */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"
#include "tl_check_tmp.h"
#include "travlearn/port.h"

static char dir[256];

static void setup(void)
{
    tl_tmpdir_make(dir, sizeof dir, "tl_check_file_read");
}

static void teardown(void)
{
    tl_tmpdir_remove(dir);
}

/* Write n bytes to dir/name; the path goes to out. */
static void put(char *out, size_t out_len, const char *name, const void *data, size_t n)
{
    FILE *fp;
    snprintf(out, out_len, "%s/%s", dir, name);
    fp = fopen(out, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_uint_eq(fwrite(data, 1, n, fp), n);
    ck_assert_int_eq(fclose(fp), 0);
}

static void expect_msg(const char *msg, const char *path, const char *says)
{
    ck_assert_msg(strncmp(msg, path, strlen(path)) == 0, "message '%s' does not start with '%s'",
                  msg, path);
    ck_assert_msg(strstr(msg, says) != NULL, "message '%s' lacks '%s'", msg, says);
}

START_TEST(test_reads_whole_file)
{
    tl_read_opts_t opt = {.max_bytes = 1u << 20, .allow_nul = 1, .what = "test file"};
    unsigned char *big = malloc(300000u);
    char path[300], msg[400], *data = NULL;
    size_t len = 7, i;
    ck_assert_ptr_nonnull(big);
    /* Over several growth steps, every byte value kept. */
    for (i = 0; i < 300000u; i++) {
        big[i] = (unsigned char)((i * 131u) ^ (i >> 9));
    }
    put(path, sizeof path, "big.bin", big, 300000u);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(len, 300000u);
    ck_assert_mem_eq(data, big, 300000u);
    ck_assert_int_eq(data[len], '\0');
    free(data);
    free(big);
    /* An empty file: an empty string, not NULL. */
    put(path, sizeof path, "empty.txt", "", 0);
    opt.allow_nul = 0;
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, NULL, 0), TL_OK);
    ck_assert_ptr_nonnull(data);
    ck_assert_uint_eq(len, 0u);
    ck_assert_str_eq(data, "");
    free(data);
}
END_TEST

START_TEST(test_size_cap)
{
    tl_read_opts_t opt = {.max_bytes = 10, .allow_nul = 0, .what = "config file"};
    char path[300], msg[400], *data = (char *)&opt;
    char *big = malloc(100000u);
    size_t len = 7;
    put(path, sizeof path, "ten.txt", "0123456789", 10);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(len, 10u);
    ck_assert_str_eq(data, "0123456789");
    free(data);
    put(path, sizeof path, "eleven.txt", "0123456789A", 11);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_ERR_INPUT);
    expect_msg(msg, path, ": larger than 10 bytes, not the config file expected");
    ck_assert_ptr_null(data);
    ck_assert_uint_eq(len, 0u);
    /* Far beyond the cap, the same refusal. */
    ck_assert_ptr_nonnull(big);
    memset(big, 'x', 100000u);
    put(path, sizeof path, "big.txt", big, 100000u);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_ERR_INPUT);
    expect_msg(msg, path, ": larger than 10 bytes");
    free(big);
    /* A cap of 0 takes only an empty file; no name says "file". */
    opt.max_bytes = 0;
    opt.what = NULL;
    put(path, sizeof path, "one.txt", "1", 1);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_ERR_INPUT);
    expect_msg(msg, path, ": larger than 0 bytes, not the file expected");
    put(path, sizeof path, "none.txt", "", 0);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_OK);
    free(data);
}
END_TEST

START_TEST(test_nul_policy)
{
    static const char text[] = "a = 1\nb\0 = 2\n";
    tl_read_opts_t opt = {.max_bytes = 1000, .allow_nul = 0, .what = "pose CSV file"};
    char path[300], msg[400], *data = NULL;
    size_t len = 0;
    put(path, sizeof path, "nul.txt", text, sizeof text - 1u);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_ERR_FORMAT);
    expect_msg(msg, path, ": contains NUL bytes, not the pose CSV file expected");
    ck_assert_ptr_null(data);
    ck_assert_uint_eq(len, 0u);
    /* Allowed: kept as they are, for a parser that names their line. */
    opt.allow_nul = 1;
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(len, sizeof text - 1u);
    ck_assert_mem_eq(data, text, sizeof text);
    free(data);
}
END_TEST

START_TEST(test_refusals)
{
    tl_read_opts_t opt = {.max_bytes = 1000, .allow_nul = 0, .what = NULL};
    char path[300], msg[400], *data = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/missing.txt", dir);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, &len, msg, sizeof msg), TL_ERR_IO);
    expect_msg(msg, path, ": cannot open: No such file or directory");
    ck_assert_ptr_null(data);
    /* A folder opens but cannot be read. */
    ck_assert_int_eq(tl_read_file(dir, &opt, &data, &len, msg, sizeof msg), TL_ERR_IO);
    expect_msg(msg, dir, ": read failed: ");
    ck_assert_ptr_null(data);
    ck_assert_int_eq(tl_read_file(NULL, &opt, &data, &len, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(msg, "NULL path"));
    ck_assert_int_eq(tl_read_file(path, NULL, &data, &len, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(msg, "NULL options"));
    ck_assert_int_eq(tl_read_file(path, &opt, NULL, &len, msg, sizeof msg), TL_ERR_NULL);
    ck_assert_int_eq(tl_read_file(path, &opt, &data, NULL, NULL, 0), TL_ERR_NULL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("file_read");
    TCase *tc = tcase_create("core");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_reads_whole_file);
    tcase_add_test(tc, test_size_cap);
    tcase_add_test(tc, test_nul_policy);
    tcase_add_test(tc, test_refusals);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
