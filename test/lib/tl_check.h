/* Shared runner for the core's Check suites: each check_<module>.c defines
 * its suite and calls tl_check_main. */
#ifndef TL_CHECK_H
#define TL_CHECK_H

#include <check.h>
#include <stdlib.h>

#include "travlearn/core.h"

static inline int tl_check_main(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* One test case holding the given tests, with a generous timeout for
 * sanitizer and emulator runs. */
#define TL_SUITE(name, ...)                                          \
    int main(void)                                                   \
    {                                                                \
        Suite *s = suite_create(name);                               \
        TCase *tc = tcase_create("core");                            \
        const TTest *tests[] = {__VA_ARGS__};                        \
        size_t i;                                                    \
        tcase_set_timeout(tc, 120);                                  \
        for (i = 0; i < sizeof(tests) / sizeof(tests[0]); i++) {     \
            _tcase_add_test(tc, tests[i], 0, 0, 0, 1);               \
        }                                                            \
        suite_add_tcase(s, tc);                                      \
        return tl_check_main(s);                                     \
    }

/* A w x h image of random bytes over buf (stride bytes a row, buf holding
 * h rows), each byte one of `levels` levels from 0 to 255: few levels give
 * many equal neighbours (LBP ties, flat areas). */
static inline tl_image_t tl_check_random_image(uint8_t *buf, uint32_t w, uint32_t h,
                                               uint32_t stride, uint32_t seed, uint32_t levels)
{
    tl_image_t img;
    uint32_t i;
    for (i = 0; i < stride * h; i++) {
        seed = seed * 1103515245u + 12345u;
        buf[i] = (uint8_t)(((seed >> 16) % levels) * (255u / (levels - 1u)));
    }
    img.width = (uint16_t)w;
    img.height = (uint16_t)h;
    img.stride = stride;
    img.data = buf;
    return img;
}

/* A state on the heap, initialised from cfg (the default config if NULL). */
static inline tl_state_t *tl_check_state(const tl_config_t *cfg)
{
    tl_config_t def;
    tl_state_t *st = (tl_state_t *)malloc(sizeof(*st));
    ck_assert_ptr_nonnull(st);
    if (cfg == NULL) {
        tl_config_default(&def);
        cfg = &def;
    }
    ck_assert_int_eq(tl_init(st, cfg), TL_OK);
    return st;
}

#endif
