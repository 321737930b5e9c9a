/* Names of the port layer's error codes (and the core's, via tl_strerror). */
#include "travlearn/port.h"

const char *tl_log_strerror(int err)
{
    switch (err) {
    case TL_ERR_IO: return "I/O error";
    case TL_ERR_FORMAT: return "not a travlearn log (or not an MCAP file)";
    case TL_ERR_CORRUPT: return "corrupt data (CRC or structure check failed)";
    case TL_ERR_TRUNCATED: return "the file ends early";
    case TL_ERR_CAPACITY: return "log capacities differ from this build";
    case TL_ERR_NOMEM: return "out of memory";
    case TL_ERR_UNSUPPORTED: return "unsupported feature (e.g. a compressed chunk)";
    case TL_ERR_LIMIT: return "a record exceeds the reader's size limit";
    case TL_ERR_MISMATCH: return "digest mismatch";
    default: return tl_strerror(err);
    }
}
