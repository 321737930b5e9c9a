/* A scratch directory per test, for suites that write files. The includer
 * defines _POSIX_C_SOURCE 200809L (mkdtemp) before any system header. */
#ifndef TL_CHECK_TMP_H
#define TL_CHECK_TMP_H

#include <check.h>
#include <stdio.h>
#include <stdlib.h>

/* Create $TMPDIR/<name>_XXXXXX (default /tmp) into dir. */
static inline void tl_tmpdir_make(char *dir, size_t n, const char *name)
{
    snprintf(dir, n, "%s/%s_XXXXXX", getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp", name);
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

static inline void tl_tmpdir_remove(const char *dir)
{
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) {
        fprintf(stderr, "could not remove %s\n", dir);
    }
}

#endif
