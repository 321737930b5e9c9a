/*
 * Helpers shared by the fuzz targets (test/fuzz/fuzz_*.c): a failure that
 * both libFuzzer and the regression runner (fuzz_main.c) report, a
 * NUL-terminated copy of the input for parsers that take C strings, and the
 * check that a message buffer was left terminated.
 */
#ifndef TL_FUZZ_UTIL_H
#define TL_FUZZ_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* abort(): libFuzzer saves the input, the regression runner dies with it. */
static inline void tl_fz_fail(const char *what)
{
    fprintf(stderr, "fuzz: %s\n", what);
    abort();
}

/* A malloc'd copy with a NUL after it (NULL: out of memory, skip the input). */
static inline char *tl_fz_text(const uint8_t *data, size_t size)
{
    char *t = (char *)malloc(size + 1u);
    if (t != NULL) {
        if (size > 0u) {
            memcpy(t, data, size);
        }
        t[size] = '\0';
    }
    return t;
}

/* The same with every NUL byte made a space, for parsers of text whose file
 * reader refuses NUL bytes before the parser sees them. */
static inline char *tl_fz_text_nonul(const uint8_t *data, size_t size)
{
    char *t = tl_fz_text(data, size);
    size_t i;
    for (i = 0; t != NULL && i < size; i++) {
        if (t[i] == '\0') {
            t[i] = ' ';
        }
    }
    return t;
}

/* A malloc'd copy of exactly size bytes (so ASan sees a read past the end). */
static inline uint8_t *tl_fz_copy(const uint8_t *data, size_t size)
{
    uint8_t *b = (uint8_t *)malloc(size > 0u ? size : 1u);
    if (b != NULL && size > 0u) {
        memcpy(b, data, size);
    }
    return b;
}

/* Fill a message buffer with 'x' before a call ... */
static inline void tl_fz_msg_prime(char *msg, size_t len)
{
    memset(msg, 'x', len);
}

/* ... and check after it that the callee terminated whatever it wrote
 * (a buffer still all 'x' was not written to, which is fine). */
static inline void tl_fz_msg_ok(const char *msg, size_t len)
{
    size_t i;
    for (i = 0; i < len && msg[i] == 'x'; i++) {
    }
    if (i < len && memchr(msg, '\0', len) == NULL) {
        tl_fz_fail("a message was left unterminated");
    }
}

#endif /* TL_FUZZ_UTIL_H */
