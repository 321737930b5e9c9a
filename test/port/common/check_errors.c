/*
 * tl_log_strerror (port.h), the one function that names every error code
 * of both layers: each code of the core (tl_err_t) and of the port layer
 * has its own name, an unknown code says so, and the core's codes keep the
 * core's names (tl_strerror).
 */
#include <check.h>
#include <string.h>

#include "travlearn/port.h"
#include "tl_check.h"

static const int codes[] = {TL_OK,         TL_ERR_NULL,      TL_ERR_CONFIG,     TL_ERR_IMAGE_SIZE,
                            TL_ERR_IMAGE_CAPACITY,         TL_ERR_STRIDE,     TL_ERR_STATE,
                            TL_ERR_INPUT,  TL_ERR_IO,        TL_ERR_FORMAT,     TL_ERR_CORRUPT,
                            TL_ERR_TRUNCATED, TL_ERR_CAPACITY, TL_ERR_NOMEM,    TL_ERR_UNSUPPORTED,
                            TL_ERR_LIMIT,  TL_ERR_MISMATCH};
#define N_CODES (sizeof codes / sizeof codes[0])

START_TEST(every_code_has_its_own_name)
{
    size_t i, j;
    const char *unknown = tl_log_strerror(-1000);
    ck_assert_ptr_nonnull(unknown);
    ck_assert_ptr_nonnull(strstr(unknown, "unknown"));
    for (i = 0; i < N_CODES; i++) {
        const char *a = tl_log_strerror(codes[i]);
        ck_assert_ptr_nonnull(a);
        ck_assert_msg(strcmp(a, unknown) != 0, "code %d has no name", codes[i]);
        for (j = 0; j < i; j++)
            ck_assert_msg(strcmp(a, tl_log_strerror(codes[j])) != 0, "codes %d and %d share '%s'",
                          codes[i], codes[j], a);
        if (codes[i] > TL_ERR_IO + 10)
            ck_assert_str_eq(a, tl_strerror(codes[i]));
    }
}
END_TEST

TL_SUITE("errors", every_code_has_its_own_name)
