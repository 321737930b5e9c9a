/* Test helper for the NMEA suites: a sentence with its checksum. */
#ifndef TL_NMEA_SENTENCE_H
#define TL_NMEA_SENTENCE_H

#include <stdio.h>

/* "$" body "*HH" with the checksum computed here, plus a tail (CR LF...).
 * The buffer is static: use the result before the next call. */
static const char *sentence(const char *body, const char *tail)
{
    static char buf[512];
    unsigned sum = 0;
    const char *p;
    for (p = body; *p != '\0'; p++) {
        sum ^= (unsigned char)*p;
    }
    snprintf(buf, sizeof buf, "$%s*%02X%s", body, sum, tail);
    return buf;
}

#endif
