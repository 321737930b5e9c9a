/* The one whole-file reader of the port layer and the tools. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

int tl_read_text_file(const char *path, size_t max_bytes, char **text, size_t *len, char *msg,
                      size_t msg_len)
{
    FILE *f;
    char *buf = NULL;
    size_t cap = 0, n = 0;
    int rc = TL_OK;
    *text = NULL;
    *len = 0;
    f = fopen(path, "rb");
    if (f == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot open: %s", path, strerror(errno));
        return TL_ERR_IO;
    }
    for (;;) {
        size_t got;
        if (n + 4096 + 1 > cap) {
            size_t ncap = cap == 0 ? 8192 : cap * 2;
            char *nb;
            if (ncap > max_bytes + 4096 + 1) {
                ncap = max_bytes + 4096 + 1;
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
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (n > max_bytes) {
            tl_msgf(msg, msg_len, "%s: larger than %lu bytes, not the text file expected",
                          path, (unsigned long)max_bytes);
            rc = TL_ERR_INPUT;
            break;
        }
        if (got == 0) {
            if (ferror(f)) {
                tl_msgf(msg, msg_len, "%s: read failed: %s", path, strerror(errno));
                rc = TL_ERR_IO;
            }
            break;
        }
    }
    fclose(f);
    if (rc == TL_OK && memchr(buf, '\0', n) != NULL) {
        tl_msgf(msg, msg_len, "%s: contains NUL bytes: not a text file", path);
        rc = TL_ERR_FORMAT;
    }
    if (rc != TL_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return TL_OK;
}
