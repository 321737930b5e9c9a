/*
 * Model set files (port.h): reading, saving and the one place that turns a
 * refusal by tl_models_check / tl_models_load into words, so replay, eval,
 * sim and the log reader all say the same thing about a bad set.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

/* A set from a build with up to 65534 models is about 10 MB: read up to
 * that, so such a file is refused for its capacity, not for its size. */
#define TL_MODELS_FILE_MAX (16u * 1024u * 1024u)

void tl_models_explain(int err, const tl_models_info_t *info, const char *what, char *msg,
                       size_t msg_len)
{
    const char *w = what != NULL ? what : "model set";
    switch (err) {
    case TL_OK:
        tl_msgf(msg, msg_len, "%s: %lu models", w, (unsigned long)info->n_models);
        break;
    case TL_ERR_MODELS_FORMAT:
        tl_msgf(msg, msg_len, "%s: not a travlearn model set (it does not start with TLMODELS)",
                w);
        break;
    case TL_ERR_MODELS_VERSION:
        tl_msgf(msg, msg_len, "%s: model set format version %lu; this build reads version %u", w,
                (unsigned long)info->version, (unsigned)TL_MODELS_FORMAT_VERSION);
        break;
    case TL_ERR_MODELS_TRUNCATED:
        if (info->bytes > 0u && info->bytes > 40u)
            tl_msgf(msg, msg_len, "%s: model set truncated: its header says %lu bytes", w,
                    (unsigned long)info->bytes);
        else
            tl_msgf(msg, msg_len, "%s: model set truncated: too short for its header", w);
        break;
    case TL_ERR_MODELS_CORRUPT:
        if (info->crc_stored != info->crc_computed)
            tl_msgf(msg, msg_len,
                    "%s: model set corrupt: CRC-32 %08lx stored, %08lx computed over its bytes",
                    w, (unsigned long)info->crc_stored, (unsigned long)info->crc_computed);
        else if (info->bad_slot != 0xFFFFFFFFu)
            tl_msgf(msg, msg_len,
                    "%s: model set corrupt: slot %lu has a flag or count out of range", w,
                    (unsigned long)info->bad_slot);
        else
            tl_msgf(msg, msg_len,
                    "%s: model set corrupt: its header, size or model count (%lu) does not "
                    "match its slots",
                    w, (unsigned long)info->n_models);
        break;
    case TL_ERR_MODELS_COMPAT:
        if (info->slots != TL_MAX_MODELS)
            tl_msgf(msg, msg_len,
                    "%s: saved by a build with TL_MAX_MODELS = %lu; this build has %u", w,
                    (unsigned long)info->slots, (unsigned)TL_MAX_MODELS);
        else if (info->hists != 4u || info->bins != 8u)
            tl_msgf(msg, msg_len,
                    "%s: saved with %lu histograms of %lu bins per model; this build has 4 of 8",
                    w, (unsigned long)info->hists, (unsigned long)info->bins);
        else
            tl_msgf(msg, msg_len,
                    "%s: saved by a build whose appearance features differ (feature fingerprint "
                    "%08lx, this build %08lx): its models would mean something else here",
                    w, (unsigned long)info->fingerprint, (unsigned long)info->fingerprint_here);
        break;
    case TL_ERR_STATE:
        tl_msgf(msg, msg_len,
                "%s: a model set can only be loaded into a core that has not stepped a frame", w);
        break;
    default:
        tl_msgf(msg, msg_len, "%s: %s", w, tl_log_strerror(err));
        break;
    }
}

int tl_models_file_read(const char *path, uint8_t **data, size_t *len, char *msg, size_t msg_len)
{
    tl_models_info_t info;
    tl_read_opts_t ro;
    char *buf = NULL;
    int rc;
    memset(&ro, 0, sizeof ro);
    ro.max_bytes = TL_MODELS_FILE_MAX;
    ro.allow_nul = 1;
    ro.what = "model set";
    rc = tl_read_file(path, &ro, &buf, len, msg, msg_len);
    if (rc == TL_OK && (rc = tl_models_check(NULL, (const uint8_t *)buf, *len, &info)) != TL_OK) {
        tl_models_explain(rc, &info, path, msg, msg_len);
        free(buf);
        buf = NULL;
        *len = 0;
    }
    *data = (uint8_t *)buf;
    return rc;
}

int tl_models_file_load(const char *path, tl_state_t *st, char *msg, size_t msg_len)
{
    tl_models_info_t info;
    uint8_t *data = NULL;
    size_t len = 0;
    int rc = tl_models_file_read(path, &data, &len, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    rc = tl_models_load(st, data, len, &info);
    free(data);
    if (rc != TL_OK)
        tl_models_explain(rc, &info, path, msg, msg_len);
    return rc;
}

FILE *tl_models_file_open(tl_out_t *o, const char *path, const tl_state_t *st, char *msg,
                          size_t msg_len)
{
    size_t need = tl_models_size(st), len = 0;
    uint8_t *buf;
    FILE *f;
    int rc;
    tl_out_init(o);
    if (path == NULL || st == NULL) {
        tl_msgf(msg, msg_len, "tl_models_file_open: NULL %s", path == NULL ? "path" : "state");
        return NULL;
    }
    buf = (uint8_t *)malloc(need ? need : 1u);
    if (buf == NULL) {
        tl_msgf(msg, msg_len, "%s: out of memory", path);
        return NULL;
    }
    rc = tl_models_save(st, buf, need, &len);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: saving the models: %s", path, tl_strerror(rc));
        free(buf);
        return NULL;
    }
    f = tl_out_fopen(o, path, 0, msg, msg_len);
    if (f != NULL && fwrite(buf, 1, len, f) != len) {
        (void)tl_out_fclose(o, f, 0, NULL, 0);
        tl_msgf(msg, msg_len, "%s: write failed", path);
        f = NULL;
    }
    free(buf);
    return f;
}

int tl_models_file_save(const char *path, const tl_state_t *st, char *msg, size_t msg_len)
{
    tl_out_t o;
    FILE *f = tl_models_file_open(&o, path, st, msg, msg_len);
    if (f == NULL)
        return path == NULL || st == NULL ? TL_ERR_NULL : TL_ERR_IO;
    return tl_out_fclose(&o, f, 1, msg, msg_len);
}
