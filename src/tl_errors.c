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
    case TL_ERR_MODELS_FORMAT: return "not a model set";
    case TL_ERR_MODELS_VERSION: return "model set format version not supported";
    case TL_ERR_MODELS_TRUNCATED: return "model set truncated";
    case TL_ERR_MODELS_CORRUPT: return "model set corrupt (CRC or field check failed)";
    case TL_ERR_MODELS_COMPAT: return "model set saved with other capacities or features";
    case TL_ERR_BUFFER: return "output buffer too small";
    default: return "unknown error";
    }
}
