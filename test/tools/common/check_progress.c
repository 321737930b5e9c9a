/*
 * The progress bar's text (tools/common/progress.c): counts in their unit,
 * the time so far and the time left at the rate so far.
 */
#include <string.h>

#include "tl_check.h"

#include "common/progress.h"

static const char *fmt(uint64_t done, uint64_t total, const char *unit, double s)
{
    static char buf[200];
    tl_progress_format(buf, sizeof buf, "sim", done, total, unit, s);
    return buf;
}

START_TEST(test_format)
{
    /* a quarter done in 10 s: 30 s left */
    ck_assert_str_eq(fmt(25, 100, "frames", 10.0),
                     "sim [######..................]  25% 25/100 frames  0:10  ETA 0:30");
    /* bytes as MB; hours */
    ck_assert_str_eq(fmt(2500000, 10000000, "bytes", 3600.0),
                     "sim [######..................]  25% 2.5/10.0 MB  1:00:00  ETA 3:00:00");
    /* nothing done yet: no estimate; done: nothing left */
    ck_assert_str_eq(fmt(0, 8, NULL, 1.2), "sim [........................]   0% 0/8  0:01  ETA ?");
    ck_assert_str_eq(fmt(9, 8, NULL, 4.0), "sim [########################] 100% 8/8  0:04  ETA 0:00");
    /* total unknown: a count */
    ck_assert_str_eq(fmt(42, 0, "frames", 65.0), "sim 42 frames  1:05");
}
END_TEST

TL_SUITE("progress", test_format)
