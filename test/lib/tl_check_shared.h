/* Suites that read the data in ../shared (real captures, conformance
 * suites): find a folder of it, or skip. */
#ifndef TL_CHECK_SHARED_H
#define TL_CHECK_SHARED_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "tl_check.h"

/* $TL_SHARED_DIR/<sub>, else <repo>/../shared/<sub> (from this header's
 * path, which a CMake build gives absolute), else ../shared/<sub> from
 * the working directory. 1 and the folder in dir if one exists. */
static inline int tl_shared_find(const char *sub, char *dir, size_t len)
{
    const char *env = getenv("TL_SHARED_DIR");
    struct stat sb;
    char here[900];
    char *slash;
    if (env != NULL && env[0] != '\0') {
        snprintf(dir, len, "%.600s/%s", env, sub);
        if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            return 1;
        }
    }
    snprintf(here, sizeof here, "%.880s", __FILE__); /* <repo>/test/lib/tl_check_shared.h */
    slash = strrchr(here, '/');
    if (slash != NULL) {
        *slash = '\0';
        snprintf(dir, len, "%.600s/../../../shared/%s", here, sub);
        if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            return 1;
        }
    }
    snprintf(dir, len, "../shared/%s", sub);
    return stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* TL_SUITE for a suite whose data is ../shared/<sub> (found into dir, a
 * char array): without it, say so and exit 77 (a skip). */
#define TL_SUITE_NEEDING_SHARED(name, sub, dir, ...)                                 \
    int main(void)                                                                   \
    {                                                                                \
        Suite *s;                                                                    \
        TCase *tc;                                                                   \
        const TTest *tests[] = {__VA_ARGS__};                                        \
        size_t i;                                                                    \
        if (!tl_shared_find(sub, dir, sizeof(dir))) {                                \
            printf("TL_SKIP: %s not found ($TL_SHARED_DIR/%s or ../shared/%s next "  \
                   "to the repository)\n", sub, sub, sub);                           \
            return 77;                                                               \
        }                                                                            \
        s = suite_create(name);                                                      \
        tc = tcase_create("shared");                                                 \
        tcase_set_timeout(tc, 300);                                                  \
        for (i = 0; i < sizeof(tests) / sizeof(tests[0]); i++) {                     \
            _tcase_add_test(tc, tests[i], 0, 0, 0, 1);                               \
        }                                                                            \
        suite_add_tcase(s, tc);                                                      \
        return tl_check_main(s);                                                     \
    }

#endif
