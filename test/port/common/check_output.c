/*
 * The output policy (port/common/output.c): the same-file check and
 * temporary file + rename, with every kind of target (absent, regular,
 * link, dangling link, folder, FIFO, character device), permissions, a
 * write that fails half-way (a file size limit, as a full disk), and the
 * log writer built on it.
 */
#define _GNU_SOURCE /* mkdtemp, symlink, link, mkfifo, setrlimit */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tl_check.h"
#include "tl_check_tmp.h"
#include "travlearn/port.h"

static char dir[256];
static char pbuf[8][512];
static int pk;

static void setup(void) { tl_tmpdir_make(dir, sizeof dir, "tl_check_output"); }
static void teardown(void) { tl_tmpdir_remove(dir); }

static const char *p(const char *name)
{
    pk = (pk + 1) % 8;
    snprintf(pbuf[pk], sizeof pbuf[pk], "%s/%s", dir, name);
    return pbuf[pk];
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_ge(fputs(text, f), 0);
    ck_assert_int_eq(fclose(f), 0);
}

static const char *get(const char *path)
{
    static char buf[4096];
    FILE *f = fopen(path, "rb");
    size_t n;
    ck_assert_msg(f != NULL, "%s: %s", path, strerror(errno));
    n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

/* Files in dir whose name holds "partial". */
static int partials(void)
{
    char cmd[400];
    snprintf(cmd, sizeof cmd, "ls -a '%s' | grep -c partial >/dev/null", dir);
    return system(cmd) == 0;
}

/* target written by the policy's stdio form; the first error's code */
static int write_all(const char *target, const char *text, char *msg, size_t len)
{
    tl_out_t o;
    FILE *f;
    int rc = tl_out_begin(&o, target, 0, msg, len);
    if (rc != TL_OK)
        return rc;
    tl_out_abort(&o);
    f = tl_out_fopen(&o, target, 0, msg, len);
    if (f == NULL)
        return TL_ERR_IO;
    fputs(text, f);
    return tl_out_fclose(&o, f, 1, msg, len);
}

START_TEST(test_same_file)
{
    tl_files_t f;
    char msg[512];
    put(p("in.mcap"), "log");
    ck_assert_int_eq(link(p("in.mcap"), p("hard.mcap")), 0);
    ck_assert_int_eq(symlink(p("in.mcap"), p("soft.mcap")), 0);
    tl_files_init(&f);
    ck_assert_int_eq(tl_files_input(&f, p("in.mcap"), "LOG", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_input(&f, p("missing.csv"), "GT", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_input(&f, p("in.mcap"), "LOG2", msg, sizeof msg), TL_OK);
    /* the input itself, a hard link, a symbolic link, another spelling */
    ck_assert_int_eq(tl_files_output(&f, p("in.mcap"), "--out", msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "--out ") && strstr(msg, "is the same file as LOG ") &&
                      strstr(msg, "refusing to write over an input"),
                  "%s", msg);
    ck_assert_int_eq(tl_files_output(&f, p("hard.mcap"), "--out", msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_int_eq(tl_files_output(&f, p("soft.mcap"), "--out", msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_int_eq(tl_files_output(&f, p("./in.mcap"), "--out", msg, sizeof msg),
                     TL_ERR_INPUT);
    /* two outputs that do not exist yet, spelled differently */
    ck_assert_int_eq(tl_files_output(&f, p("out.mcap"), "--out", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_output(&f, p("sub/../out.mcap"), "--gt", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_output(&f, p("./out.mcap"), "--gt", msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "are the same file: two outputs cannot share one"), "%s", msg);
    /* an input added after an output is checked against it */
    put(p("late.csv"), "x");
    ck_assert_int_eq(tl_files_output(&f, p("late.csv"), "--json", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_input(&f, p("late.csv"), "GT", msg, sizeof msg), TL_ERR_INPUT);
    /* /dev/null may be every output */
    ck_assert_int_eq(tl_files_output(&f, "/dev/null", "--a", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_files_output(&f, "/dev/null", "--b", msg, sizeof msg), TL_OK);
    tl_files_free(&f);
    tl_files_free(&f); /* twice is harmless */
}
END_TEST

START_TEST(test_replace)
{
    char msg[512];
    tl_out_t o;
    struct stat sb;
    /* absent: created, nothing else left */
    ck_assert_int_eq(write_all(p("a.csv"), "new\n", msg, sizeof msg), TL_OK);
    ck_assert_str_eq(get(p("a.csv")), "new\n");
    ck_assert(!partials());
    /* the temporary file is beside the target and keeps its extension */
    put(p("b.csv"), "old\n");
    ck_assert_int_eq(chmod(p("b.csv"), 0640), 0);
    ck_assert_int_eq(tl_out_begin(&o, p("b.csv"), 0, msg, sizeof msg), TL_OK);
    ck_assert(!o.in_place && o.created);
    ck_assert_msg(strncmp(o.path, p("b.partial-"), strlen(p("b.partial-"))) == 0, "%s", o.path);
    ck_assert_str_eq(o.path + strlen(o.path) - 4, ".csv");
    put(o.path, "replacement\n");
    ck_assert_str_eq(get(p("b.csv")), "old\n"); /* untouched until the end */
    ck_assert_int_eq(tl_out_commit(&o, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(get(p("b.csv")), "replacement\n");
    ck_assert_int_eq(stat(p("b.csv"), &sb), 0);
    ck_assert_uint_eq(sb.st_mode & 0777, 0640); /* the old file's permissions */
    ck_assert(!partials());
    /* abort: the old file whole, no temporary file */
    ck_assert_int_eq(tl_out_begin(&o, p("b.csv"), 0, msg, sizeof msg), TL_OK);
    put(o.path, "half");
    tl_out_abort(&o);
    tl_out_abort(&o); /* ended: a no-op */
    ck_assert_str_eq(get(p("b.csv")), "replacement\n");
    ck_assert(!partials());
    /* in place on request: the target itself, truncated */
    ck_assert_int_eq(tl_out_begin(&o, p("b.csv"), TL_OUT_IN_PLACE, msg, sizeof msg), TL_OK);
    ck_assert(o.in_place && !o.created);
    ck_assert_str_eq(o.path, p("b.csv"));
    ck_assert_str_eq(get(p("b.csv")), "");
    tl_out_abort(&o);
    ck_assert_int_eq(access(p("b.csv"), F_OK), 0); /* not removed */
    /* a folder is refused; so is a missing folder (cannot create) */
    ck_assert_int_eq(mkdir(p("sub"), 0755), 0);
    ck_assert_int_eq(tl_out_begin(&o, p("sub"), 0, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "a folder, not a file"), "%s", msg);
    ck_assert_int_eq(tl_out_begin(&o, p("nodir/x.csv"), 0, msg, sizeof msg), TL_ERR_IO);
    ck_assert_msg(strstr(msg, "nodir/x.csv: cannot create"), "%s", msg);
}
END_TEST

START_TEST(test_links_and_devices)
{
    char msg[512];
    tl_out_t o;
    struct stat sb;
    pid_t pid;
    int st;
    /* a symbolic link stays a link; the file it points at is replaced */
    ck_assert_int_eq(mkdir(p("real"), 0755), 0);
    put(p("real/t.csv"), "old\n");
    ck_assert_int_eq(symlink(p("real/t.csv"), p("link.csv")), 0);
    ck_assert_int_eq(write_all(p("link.csv"), "through\n", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(lstat(p("link.csv"), &sb), 0);
    ck_assert(S_ISLNK(sb.st_mode));
    ck_assert_str_eq(get(p("real/t.csv")), "through\n");
    /* a dangling link is refused and stays */
    ck_assert_int_eq(symlink(p("nowhere.csv"), p("dangling.csv")), 0);
    ck_assert_int_eq(write_all(p("dangling.csv"), "x", msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "a symbolic link to a missing file"), "%s", msg);
    ck_assert_int_eq(lstat(p("dangling.csv"), &sb), 0);
    ck_assert(S_ISLNK(sb.st_mode));
    /* /dev/null: in place, still a device */
    ck_assert_int_eq(tl_out_begin(&o, "/dev/null", 0, msg, sizeof msg), TL_OK);
    ck_assert(o.in_place && !o.created);
    tl_out_abort(&o);
    ck_assert_int_eq(write_all("/dev/null", "nothing\n", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(stat("/dev/null", &sb), 0);
    ck_assert(S_ISCHR(sb.st_mode));
    /* /dev/full: the write fails with the device's error and it stays a
     * device (as root, the old --gt renamed a file over it) */
    if (stat("/dev/full", &sb) == 0) {
        ck_assert_int_eq(write_all("/dev/full", "x\n", msg, sizeof msg), TL_ERR_IO);
        ck_assert_msg(strstr(msg, "/dev/full: write failed: No space left on device"), "%s",
                      msg);
        ck_assert_int_eq(stat("/dev/full", &sb), 0);
        ck_assert(S_ISCHR(sb.st_mode));
    }
    /* a FIFO: written in place (a reader gets the bytes), still a FIFO */
    ck_assert_int_eq(mkfifo(p("pipe"), 0600), 0);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        const char *got = get(p("pipe"));
        _exit(strcmp(got, "via the pipe\n") == 0 ? 0 : 1);
    }
    ck_assert_int_eq(write_all(p("pipe"), "via the pipe\n", msg, sizeof msg), TL_OK);
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    ck_assert_int_eq(lstat(p("pipe"), &sb), 0);
    ck_assert(S_ISFIFO(sb.st_mode));
}
END_TEST

/* A write that fails half-way (the file size limit stands in for a full
 * disk): the old file whole, no temporary file, the target's name in the
 * message. In a child, so the limit stays there. */
START_TEST(test_failed_write)
{
    pid_t pid;
    int st;
    put(p("big.json"), "the old results\n");
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        struct rlimit rl;
        char msg[512], block[4096];
        tl_out_t o;
        FILE *f;
        int i, rc;
        signal(SIGXFSZ, SIG_IGN);
        rl.rlim_cur = rl.rlim_max = 10000;
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
            _exit(2);
        memset(block, 'x', sizeof block);
        f = tl_out_fopen(&o, p("big.json"), 0, msg, sizeof msg);
        if (f == NULL)
            _exit(3);
        for (i = 0; i < 10; i++)
            fwrite(block, 1, sizeof block, f);
        rc = tl_out_fclose(&o, f, 1, msg, sizeof msg);
        _exit(rc == TL_ERR_IO && strstr(msg, "big.json: write failed: File too large") &&
                      !strstr(msg, "partial")
                  ? 0
                  : 4);
    }
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert_msg(WIFEXITED(st) && WEXITSTATUS(st) == 0, "child status %d", st);
    ck_assert_str_eq(get(p("big.json")), "the old results\n");
    ck_assert(!partials());
}
END_TEST

START_TEST(test_msg_target)
{
    tl_out_t o;
    char msg[512];
    ck_assert_int_eq(tl_out_begin(&o, p("m.mcap"), 0, msg, sizeof msg), TL_OK);
    snprintf(msg, sizeof msg, "%s: write failed: No space", o.path);
    tl_out_msg_target(&o, msg, sizeof msg);
    ck_assert_msg(strcmp(msg, p("m.mcap")) > 0 && strstr(msg, "partial") == NULL, "%s", msg);
    ck_assert_msg(strstr(msg, "m.mcap: write failed: No space") != NULL, "%s", msg);
    tl_out_abort(&o);
    ck_assert(!partials());
}
END_TEST

int main(void)
{
    Suite *s = suite_create("output");
    TCase *tc = tcase_create("policy");
    tcase_set_timeout(tc, 120);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_same_file);
    tcase_add_test(tc, test_replace);
    tcase_add_test(tc, test_links_and_devices);
    tcase_add_test(tc, test_failed_write);
    tcase_add_test(tc, test_msg_target);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
