/* Error names. */
#include "tl_internal.h"

const char *tl_strerror(int err)
{
    switch (err) {
    case TL_OK: return "ok";
    case TL_ERR_NULL: return "a required pointer is NULL";
    case TL_ERR_CONFIG: return "invalid config";
    case TL_ERR_IMAGE_SIZE: return "image size differs from the config";
    case TL_ERR_IMAGE_CAPACITY: return "image larger than the compiled-in capacity";
    case TL_ERR_STRIDE: return "image stride smaller than width * 3";
    case TL_ERR_STATE: return "state not initialised";
    case TL_ERR_INPUT: return "frame field out of range";
    default: return "unknown error";
    }
}
