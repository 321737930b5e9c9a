/* tl_log_replay: the one loop that steps a log's frames through a core.
 * replay, eval and anything else that re-runs a log share it, so they all
 * feed the core the same way and compute digests the same way. */
#include "log_internal.h"

#include <string.h>

/* The model set the replay starts from: the caller's, else the one the
 * recorded run started from (a log that lost its set cannot be replayed
 * as the run it records). */
static int start_models(tl_log_reader_t *r, tl_state_t *st, const tl_log_replay_opts_t *opts,
                        tl_log_replay_result_t *res, char *msg, size_t msg_len)
{
    const uint8_t *set = opts->models;
    size_t len = opts->models_len;
    tl_models_info_t info;
    int rc;
    res->models_from = set ? 2 : 0;
    if (!set) {
        rc = tl_log_start_models(r, &set, &len, msg, msg_len);
        if (rc != TL_OK)
            return rc;
        res->models_from = set ? 1 : 0;
    }
    if (!set)
        return TL_OK;
    rc = tl_models_load(st, set, len, &info);
    if (rc != TL_OK) {
        tl_models_explain(rc, &info,
                          opts->models ? "the model set to start from" : "the log's start model set",
                          msg, msg_len);
        return rc;
    }
    res->start_models = info.n_models;
    return TL_OK;
}

int tl_log_replay(tl_log_reader_t *r, tl_state_t *st, tl_output_t *out,
                  const tl_log_replay_opts_t *opts, tl_log_replay_result_t *res, char *msg,
                  size_t msg_len)
{
    tl_log_replay_opts_t def;
    tl_log_replay_result_t local;
    const tl_config_t *cfg;
    tl_log_frame_t in;
    uint32_t next = 0;          /* the index the next frame should have */
    int rc;

    if (!res)
        res = &local;
    memset(res, 0, sizeof *res);
    tl_msgf(msg, msg_len, "%s", "");
    if (!r || !st || !out)
        return TL_ERR_NULL;
    if (!opts) {
        memset(&def, 0, sizeof def);
        opts = &def;
    }

    rc = tl_log_check_capacities(r, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    if (opts->config) {
        cfg = opts->config;
    } else {
        rc = tl_log_config_check(r, msg, msg_len);
        if (rc != TL_OK)
            return rc;
        cfg = tl_log_config(r);
    }
    rc = tl_init(st, cfg);
    if (rc != TL_OK) {
        const char *field = NULL;
        (void)tl_config_check(cfg, &field);
        tl_msgf(msg, msg_len, "tl_init: %s%s%s", tl_strerror(rc),
                    field ? ": invalid field " : "", field ? field : "");
        return rc;
    }
    rc = start_models(r, st, opts, res, msg, msg_len);
    if (rc != TL_OK)
        return rc;

    while ((rc = tl_log_read_frame(r, &in)) == 1) {
        tl_log_replay_step_t step;
        if (in.index != next && !res->lost) {
            /* frames next .. in.index - 1 were lost (a skipped chunk) */
            res->lost = 1;
            res->first_lost = next;
        }
        next = in.index + 1;
        rc = tl_step(st, &in.frame, out);
        if (rc != TL_OK) {
            tl_msgf(msg, msg_len, "frame %lu (t_ns %llu): tl_step failed: %s",
                        (unsigned long)in.index, (unsigned long long)in.frame.t_ns,
                        tl_strerror(rc));
            return rc;
        }
        res->frames++;
        memset(&step, 0, sizeof step);
        step.in = &in;
        step.out = out;
        step.state = st;
        /* The state digest reads the whole state: only when someone looks. */
        if (opts->verify || !opts->no_digests) {
            step.digest.output_digest = tl_output_digest(out);
            step.digest.state_digest = tl_state_digest(st);
        }
        step.digest.n_models = tl_model_count(st);
        res->last = step.digest;
        if (!in.has_digest) {
            res->frames_without_digest++;
        } else if (res->lost) {
            res->frames_unverified++;
        } else if (opts->verify) {
            step.verified = (in.digest.output_digest == step.digest.output_digest &&
                             in.digest.state_digest == step.digest.state_digest &&
                             in.digest.n_models == step.digest.n_models)
                                ? 1
                                : -1;
        }
        if (opts->on_step) {
            int stop = opts->on_step(opts->ctx, &step);
            if (stop != 0) {
                tl_msgf(msg, msg_len, "frame %lu: stopped by the caller (%d)",
                            (unsigned long)in.index, stop);
                return stop;
            }
        }
        if (step.verified == 1)
            res->frames_verified++;
        if (step.verified == -1) {
            res->mismatch = 1;
            res->mismatch_frame = in.index;
            res->expected = in.digest;
            res->actual = step.digest;
            tl_msgf(msg, msg_len,
                        "frame %lu: digests differ from the log's: output 0x%016llx (log "
                        "0x%016llx), state 0x%016llx (log 0x%016llx), models %u (log %u)",
                        (unsigned long)in.index, (unsigned long long)step.digest.output_digest,
                        (unsigned long long)in.digest.output_digest,
                        (unsigned long long)step.digest.state_digest,
                        (unsigned long long)in.digest.state_digest,
                        (unsigned)step.digest.n_models, (unsigned)in.digest.n_models);
            return TL_ERR_MISMATCH;
        }
    }
    if (rc < 0) {
        tl_msgf(msg, msg_len, "%s", tl_log_reader_error(r));
        return rc;
    }
    return TL_OK;
}
