/* Error messages into a caller's buffer, for every port and tool module. */
#include <stdarg.h>
#include <stdio.h>

#include "travlearn/port.h"

void tl_msgf(char *msg, size_t msg_len, const char *fmt, ...)
{
    va_list ap;
    if (msg == NULL || msg_len == 0u) {
        return;
    }
    va_start(ap, fmt);
    (void)vsnprintf(msg, msg_len, fmt, ap);
    va_end(ap);
}
