/*
 * The one whole-file reader of the port layer and the tools (port.h):
 * configs, ground truth, candump and pose logs, camera info, eval results
 * and the report's pictures are all read here, so every one of them refuses
 * an unreadable, oversized or (where text is expected) binary file the same
 * way and in the same words. What differs is the caller's policy, passed in
 * tl_read_opts_t: the size cap, whether NUL bytes are allowed, and what the
 * file should be.
 */
#define _POSIX_C_SOURCE 200809L /* fileno, fstat */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "travlearn/port.h"

/* Read in steps of at least this much, so a file of max_bytes + 1 bytes is
 * known to be too large after reading at most max_bytes + TL_READ_STEP.
 * Memory: a regular file larger than the cap is refused by its size before
 * anything is read; text (NUL bytes refused) stops at the first block that
 * holds one (so /dev/zero costs 8 KiB); anything else (a pipe, a device)
 * costs at most max_bytes + TL_READ_STEP + 1 bytes, and while the buffer
 * doubles, the old and the new one together (1.5 x that) at worst. */
#define TL_READ_STEP 4096u

int tl_read_file(const char *path, const tl_read_opts_t *opt, char **data, size_t *len,
                 char *msg, size_t msg_len)
{
    const char *what;
    size_t max, cap = 0, n = 0;
    char *buf = NULL;
    FILE *f;
    int rc = TL_OK;
    if (data != NULL) {
        *data = NULL;
    }
    if (len != NULL) {
        *len = 0;
    }
    if (path == NULL || opt == NULL || data == NULL || len == NULL) {
        tl_msgf(msg, msg_len, "tl_read_file: NULL %s",
                path == NULL ? "path" : (opt == NULL ? "options" : "output"));
        return TL_ERR_NULL;
    }
    what = opt->what != NULL ? opt->what : "file";
    /* Keep the buffer arithmetic below SIZE_MAX whatever the cap. */
    max = opt->max_bytes < SIZE_MAX / 2u ? opt->max_bytes : SIZE_MAX / 2u;
    f = fopen(path, "rb");
    if (f == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot open: %s", path, strerror(errno));
        return TL_ERR_IO;
    }
    {
        struct stat sb;
        if (fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > 0 &&
            (uint64_t)sb.st_size > (uint64_t)max) {
            tl_msgf(msg, msg_len, "%s: larger than %lu bytes, not the %s expected", path,
                    (unsigned long)max, what);
            fclose(f);
            return TL_ERR_INPUT;
        }
    }
    for (;;) {
        size_t got;
        if (n + TL_READ_STEP + 1u > cap) {
            /* Grow by doubling up to what a file of max + 1 bytes needs
             * (one byte stays free for the terminating NUL). */
            size_t ncap = cap == 0u ? (size_t)2u * TL_READ_STEP : cap * 2u;
            char *nb;
            if (ncap > max + TL_READ_STEP + 1u) {
                ncap = max + TL_READ_STEP + 1u;
            }
            nb = (char *)realloc(buf, ncap);
            if (nb == NULL) {
                tl_msgf(msg, msg_len, "%s: out of memory", path);
                rc = TL_ERR_NOMEM;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n - 1u, f);
        if (!opt->allow_nul && got > 0u && memchr(buf + n, '\0', got) != NULL) {
            n += got;
            break; /* refused below, without reading the rest */
        }
        n += got;
        if (n > max) {
            tl_msgf(msg, msg_len, "%s: larger than %lu bytes, not the %s expected", path,
                    (unsigned long)max, what);
            rc = TL_ERR_INPUT;
            break;
        }
        if (got == 0u) {
            if (ferror(f)) {
                tl_msgf(msg, msg_len, "%s: read failed: %s", path, strerror(errno));
                rc = TL_ERR_IO;
            }
            break;
        }
    }
    fclose(f);
    if (rc == TL_OK && !opt->allow_nul && memchr(buf, '\0', n) != NULL) {
        tl_msgf(msg, msg_len, "%s: contains NUL bytes, not the %s expected", path, what);
        rc = TL_ERR_FORMAT;
    }
    if (rc != TL_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return TL_OK;
}
