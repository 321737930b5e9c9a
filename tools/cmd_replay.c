/* travlearn replay: feed a log through a fresh core (tl_log_replay). */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "common/progress.h"
#include "travlearn/config_file.h"
#include "travlearn/core.h"
#include "travlearn/log.h"
#include "travlearn/port.h"

typedef struct {
    tl_log_outputs_t *outputs;
    int print;
    tl_progress_t progress;
    tl_log_reader_t *reader;
    uint32_t damage_reports;
    int quiet;
    char out_msg[512];
} replay_ctx_t;

static int on_step(void *vctx, const tl_log_replay_step_t *s)
{
    replay_ctx_t *c = (replay_ctx_t *)vctx;
    uint64_t pos, size;
    if (c->print) {
        /* (the bar is off when stdout shares the terminal, so no clearing) */
        printf("frame %" PRIu32 " output 0x%016" PRIx64 " state 0x%016" PRIx64 " models %u\n",
               s->in->index, s->digest.output_digest, s->digest.state_digest,
               (unsigned)s->digest.n_models);
    }
    if (c->outputs) {
        int rc = tl_log_outputs_write(c->outputs, s->in, s->out, &s->digest);
        if (rc != TL_OK) {
            snprintf(c->out_msg, sizeof c->out_msg, "%s", tl_log_outputs_error(c->outputs));
            return rc;
        }
    }
    tl_log_reader_progress(c->reader, &pos, &size);
    (void)size;
    tl_progress_update(&c->progress, pos);
    return 0;
}

static void on_damage(void *ctx, const tl_log_damage_t *d)
{
    replay_ctx_t *c = (replay_ctx_t *)ctx;
    tl_progress_clear(&c->progress);
    c->damage_reports++;
    if (c->quiet)
        return;
    fprintf(stderr, "travlearn replay: damaged log: %s%s\n", d->message,
            d->skipped ? " (skipped)" : "");
}

/* --map-out writes PREFIX.pgm and PREFIX.yaml: the output policy's
 * same-file check for them (the table's check covers the other paths). */
static int check_map_files(const char *log, const char *config, const char *models,
                           const char *out, const char *save_models, const char *prefix)
{
    tl_files_t f;
    char pgm[1024], yaml[1024], msg[1024];
    int rc;
    snprintf(pgm, sizeof pgm, "%s.pgm", prefix);
    snprintf(yaml, sizeof yaml, "%s.yaml", prefix);
    tl_files_init(&f);
    rc = tl_files_input(&f, log, "LOG", msg, sizeof msg);
    if (rc == TL_OK && config)
        rc = tl_files_input(&f, config, "--config", msg, sizeof msg);
    if (rc == TL_OK && models)
        rc = tl_files_input(&f, models, "--models", msg, sizeof msg);
    if (rc == TL_OK && out)
        rc = tl_files_output(&f, out, "--out", msg, sizeof msg);
    if (rc == TL_OK && save_models)
        rc = tl_files_output(&f, save_models, "--save-models", msg, sizeof msg);
    if (rc == TL_OK)
        rc = tl_files_output(&f, pgm, "--map-out (.pgm)", msg, sizeof msg);
    if (rc == TL_OK)
        rc = tl_files_output(&f, yaml, "--map-out (.yaml)", msg, sizeof msg);
    tl_files_free(&f);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn replay: %s\n", msg);
        return -1;
    }
    return 0;
}

int tl_cmd_replay(int argc, char **argv)
{
    const char *log_path = NULL, *out_path = NULL, *config_path = NULL, *map_prefix = NULL;
    const char *models_path = NULL, *save_models_path = NULL;
    uint8_t *models = NULL;
    size_t models_len = 0;
    int verify = 0, with_inputs = 0, rc, stopped, exit_code = TL_EXIT_OK;
    tl_cli_args_t args;
    tl_log_reader_opts_t ropts;
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t opts;
    tl_log_replay_result_t res;
    tl_log_status_t st;
    tl_config_t cfg;
    tl_state_t *state = NULL;
    tl_output_t *out = NULL;
    replay_ctx_t ctx;
    char msg[1024];
    uint64_t size;

    memset(&ropts, 0, sizeof ropts);
    memset(&ctx, 0, sizeof ctx);
    rc = tl_cli_start(&tl_cli_replay, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    if (tl_cli_check_files(&args) != 0) /* --out is not LOG or --config */
        return TL_EXIT_FAIL;
    log_path = args.operands[0];
    verify = tl_cli_given(&args, TL_REPLAY_VERIFY);
    out_path = tl_cli_text(&args, TL_REPLAY_OUT);
    with_inputs = tl_cli_given(&args, TL_REPLAY_WITH_INPUTS);
    map_prefix = tl_cli_text(&args, TL_REPLAY_MAP_OUT);
    if (with_inputs && !out_path) {
        tl_cli_usage_error(&tl_cli_replay, "--with-inputs needs --out OUT.mcap");
        return TL_EXIT_USAGE;
    }
    config_path = tl_cli_text(&args, TL_REPLAY_CONFIG);
    models_path = tl_cli_text(&args, TL_REPLAY_MODELS);
    save_models_path = tl_cli_text(&args, TL_REPLAY_SAVE_MODELS);
    if (map_prefix && check_map_files(log_path, config_path, models_path, out_path,
                                      save_models_path, map_prefix) != 0)
        return TL_EXIT_FAIL;
    ropts.on_corrupt = args.v[TL_REPLAY_ON_CORRUPT].choice == TL_ON_CORRUPT_SKIP
                           ? TL_LOG_ON_CORRUPT_SKIP
                           : TL_LOG_ON_CORRUPT_STOP;

    ctx.quiet = args.verbosity < 0;
    ropts.on_damage = on_damage;
    ropts.on_damage_ctx = &ctx;
    /* (not with per-frame lines on the same terminal) */
    tl_progress_begin(&ctx.progress, "replay", 0,
                      args.verbosity == 0 || (args.verbosity > 0 && !tl_progress_isatty_stdout()));
    tl_progress_unit(&ctx.progress, "bytes");
    rc = tl_log_reader_open(&r, log_path, &ropts);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn replay: %s\n", tl_log_reader_error(r));
        tl_log_reader_close(r);
        return TL_EXIT_FAIL;
    }
    ctx.reader = r;
    tl_log_reader_progress(r, NULL, &size);
    ctx.progress.total = size;

    memset(&opts, 0, sizeof opts);
    if (config_path) {
        /* Changes apply to the log's config (or the defaults if the log's
         * cannot be used), so a study file can hold just what it varies. */
        if (tl_log_config_check(r, NULL, 0) == TL_OK)
            cfg = *tl_log_config(r);
        else
            tl_config_default(&cfg);
        rc = tl_config_file_read(config_path, &cfg, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn replay: %s\n", msg);
            tl_log_reader_close(r);
            return TL_EXIT_FAIL;
        }
        opts.config = &cfg;
        if (verify && args.verbosity >= 0)
            printf("note: --config %s replaces the log's config: the digests are expected to "
                   "differ from the log's\n",
                   config_path);
    } else {
        cfg = *tl_log_config(r);
    }
    if (models_path) {
        rc = tl_models_file_read(models_path, &models, &models_len, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn replay: %s\n", msg);
            free(models);
            tl_log_reader_close(r);
            return TL_EXIT_FAIL;
        }
        opts.models = models;
        opts.models_len = models_len;
        if (verify && args.verbosity >= 0)
            printf("note: --models %s replaces the log's start model set: the digests are "
                   "expected to differ from the log's\n",
                   models_path);
    }
    opts.verify = verify;
    opts.on_step = on_step;
    opts.ctx = &ctx;
    /* A line per frame for scripts (stdout a pipe or a file) and with
     * --verbose; on a terminal the progress bar and the summary. */
    ctx.print = args.verbosity > 0 || (args.verbosity == 0 && !tl_progress_isatty_stdout());

    state = (tl_state_t *)malloc(sizeof *state);
    out = (tl_output_t *)malloc(sizeof *out);
    if (!state || !out) {
        fprintf(stderr, "travlearn replay: out of memory for the core state\n");
        free(state);
        free(out);
        free(models);
        tl_log_reader_close(r);
        return TL_EXIT_FAIL;
    }
    if (out_path) {
        tl_log_meta_t meta;
        char src[512];
        /* Only the file's name, so the same replay gives the same bytes
         * wherever the log lives. */
        const char *base = strrchr(log_path, '/');
        snprintf(src, sizeof src, "travlearn replay %s", base ? base + 1 : log_path);
        memset(&meta, 0, sizeof meta);
        meta.source = src;
        /* The outputs record the models they were computed from. */
        if (models) {
            meta.start_models = models;
            meta.start_models_len = models_len;
            meta.start_models_source = models_path;
        } else if (tl_log_start_models(r, &meta.start_models, &meta.start_models_len, NULL, 0) ==
                   TL_OK) {
            meta.start_models_source = tl_log_meta_get(r, "start_models.source");
        }
        if (tl_log_check_capacities(r, msg, sizeof msg) != TL_OK) {
            fprintf(stderr, "travlearn replay: %s\n", msg);
            exit_code = TL_EXIT_FAIL;
            goto done;
        }
        tl_log_outputs_opts_t oopts;
        oopts.with_inputs = with_inputs;
        rc = tl_log_outputs_open(&ctx.outputs, out_path, &cfg, &meta, &oopts, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn replay: %s\n", msg);
            exit_code = TL_EXIT_FAIL;
            goto done;
        }
    }

    rc = tl_log_replay(r, state, out, &opts, &res, msg, sizeof msg);
    tl_progress_end(&ctx.progress);
    tl_log_reader_status(r, &st);
    fflush(stdout);
    /* Stopped at a damaged chunk (--on-corrupt stop, reported as it was
     * found): the frames before it were replayed (and verified), so this
     * is "done, but damaged" (exit 3), not a failure. */
    stopped = (rc == TL_ERR_CORRUPT || rc == TL_ERR_UNSUPPORTED || rc == TL_ERR_LIMIT) &&
              ctx.damage_reports && !ctx.out_msg[0];
    if (rc != TL_OK && !stopped) {
        if (rc == TL_ERR_MISMATCH)
            fprintf(stderr, "travlearn replay: verify failed: %s\n", msg);
        else if (ctx.out_msg[0])
            fprintf(stderr, "travlearn replay: writing %s: %s\n", out_path, ctx.out_msg);
        else
            fprintf(stderr, "travlearn replay: %s\n", msg);
        exit_code = TL_EXIT_FAIL;
    }
    if (res.frames == 0 && exit_code != TL_EXIT_FAIL) {
        const char *kind = tl_log_meta_get(r, "log_kind");
        fprintf(stderr, "travlearn replay: %s holds no frames%s\n", log_path,
                kind && strcmp(kind, "replay_output") == 0
                    ? ": it is the outputs of a replay (travlearn replay --out), not a log"
                    : "");
        exit_code = TL_EXIT_FAIL;
    }

    printf("replayed %" PRIu32 " frames of %s\n", res.frames, log_path);
    if (res.models_from)
        printf("started from %" PRIu32 " models (%s)\n", res.start_models,
               res.models_from == 2 ? models_path : "the log's start model set");
    if (res.frames)
        printf("final output 0x%016" PRIx64 " state 0x%016" PRIx64 " models %u\n",
               res.last.output_digest, res.last.state_digest, (unsigned)res.last.n_models);
    if (verify && (rc == TL_OK || stopped) && exit_code != TL_EXIT_FAIL) {
        if (res.frames_verified == 0 && !res.lost) {
            fprintf(stderr, "travlearn replay: --verify: the log holds no digests to compare\n");
            exit_code = TL_EXIT_FAIL;
        } else {
            printf("verified %" PRIu32 " frames: digests equal the log's", res.frames_verified);
            if (res.frames_without_digest)
                printf(" (%" PRIu32 " frames have no digest in the log)",
                       res.frames_without_digest);
            printf("\n");
        }
        if (res.lost)
            printf("not verified: %" PRIu32 " frames after frame %" PRIu32 ", which was lost "
                   "(a damaged chunk, skipped): the learner never saw it, so its state "
                   "diverged from the recording's there\n",
                   res.frames_unverified, res.first_lost);
    }
    if (st.truncated) {
        printf("log truncated: recovered %" PRIu32 " frames; reading stopped at byte %" PRIu64
               " of %" PRIu64 "\n",
               st.frames_read, st.stop_offset, st.file_size);
    } else if (st.damage_reports) {
        printf("log damaged: %" PRIu32 " damage reports (%" PRIu32 " frames lost); recovered %" PRIu32
               " frames",
               st.damage_reports, st.frames_corrupt, st.frames_read);
        if (ropts.on_corrupt == TL_LOG_ON_CORRUPT_STOP && st.at_end)
            printf("; reading stopped at byte %" PRIu64 " of %" PRIu64, st.stop_offset,
                   st.file_size);
        printf("\n");
    } else if (st.at_end && !st.complete && rc == TL_OK) {
        printf("log recovered: no summary or footer; recovered %" PRIu32 " frames\n",
               st.frames_read);
    }
    if (save_models_path && exit_code != TL_EXIT_FAIL) {
        if (tl_models_file_save(save_models_path, state, msg, sizeof msg) != TL_OK) {
            fprintf(stderr, "travlearn replay: %s\n", msg);
            exit_code = TL_EXIT_FAIL;
        } else {
            printf("saved %u models to %s\n", (unsigned)tl_model_count(state), save_models_path);
        }
    }
    if (exit_code == TL_EXIT_OK && (st.truncated || st.damage_reports || !st.complete))
        exit_code = TL_EXIT_DAMAGED;
    if (map_prefix && exit_code != TL_EXIT_FAIL) {
        /* The grid after the last frame replayed: what a planner had then. */
        const char *base = strrchr(log_path, '/');
        if (res.frames == 0) {
            fprintf(stderr, "travlearn replay: --map-out: no frame was replayed, no map to write\n");
            exit_code = TL_EXIT_FAIL;
        } else if (tl_map_write(map_prefix, out, base ? base + 1 : log_path, msg, sizeof msg) !=
                   TL_OK) {
            fprintf(stderr, "travlearn replay: --map-out: %s\n", msg);
            exit_code = TL_EXIT_FAIL;
        } else if (args.verbosity >= 0) {
            printf("wrote %s.pgm and %s.yaml (nav2 map_server, frame %" PRIu32 ")\n", map_prefix,
                   map_prefix, out->frame);
        }
    }

done:
    tl_progress_end(&ctx.progress);
    if (ctx.outputs && exit_code == TL_EXIT_FAIL) {
        /* the replay failed: no outputs file, the old one stays whole */
        tl_log_outputs_abandon(ctx.outputs);
    } else if (ctx.outputs) {
        rc = tl_log_outputs_close(ctx.outputs, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn replay: writing %s: %s\n", out_path, msg);
            exit_code = TL_EXIT_FAIL;
        } else if (exit_code != TL_EXIT_FAIL) {
            printf("wrote %s\n", out_path);
        }
    }
    free(state);
    free(out);
    free(models);
    tl_log_reader_close(r);
    return exit_code;
}
