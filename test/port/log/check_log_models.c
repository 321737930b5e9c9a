/*
 * The model set a run started from, in its log: the writer records it (an
 * Attachment announced by the metadata), the reader gives it back, replay
 * starts from it and verifies bit for bit; a set that is lost or damaged
 * is reported and replay refuses to pretend; a bad set is refused by the
 * writer; a caller's set replaces the log's.
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"
#include "tl_scenario.h"
#include "travlearn/port.h"

static tl_scn_buffers_t buf;
static tl_output_t out;
static uint8_t set[64 * 1024];
static size_t set_len;

#define RUN2_FRAMES 6u

/* Run 1: the scenario's 24 frames; its models are the start set. */
static void learn_set(void)
{
    tl_state_t *st = malloc(sizeof *st);
    uint64_t s, o;
    ck_assert_ptr_nonnull(st);
    ck_assert_int_eq(tl_scn_run(st, &out, &buf, TL_SCN_FRAMES, &s, &o), TL_OK);
    ck_assert_int_eq(tl_models_save(st, set, sizeof set, &set_len), TL_OK);
    free(st);
}

/* Run 2, recorded as a live run records it: a core starting from the set
 * (or from nothing), each frame logged with its step's digests. */
static void write_run2(const char *path, const uint8_t *start, size_t start_len)
{
    tl_state_t *st = malloc(sizeof *st);
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    tl_config_t cfg;
    uint32_t k;
    ck_assert_ptr_nonnull(st);
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(st, &cfg), TL_OK);
    if (start)
        ck_assert_int_eq(tl_models_load(st, start, start_len, NULL), TL_OK);
    memset(&meta, 0, sizeof meta);
    meta.source = "check_log_models run 2";
    meta.start_models = start;
    meta.start_models_len = start_len;
    meta.start_models_source = start ? "run1.tlm" : NULL;
    ck_assert_int_eq(tl_log_writer_open(&w, path, &cfg, &meta, NULL), TL_OK);
    for (k = 0; k < RUN2_FRAMES; k++) {
        tl_frame_t f;
        tl_step_digest_t d;
        tl_scn_frame(k, &buf, &f);
        ck_assert_int_eq(tl_step(st, &f, &out), TL_OK);
        d.output_digest = tl_output_digest(&out);
        d.state_digest = tl_state_digest(st);
        d.n_models = tl_model_count(st);
        ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, &d), TL_OK);
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    free(st);
}

typedef struct {
    uint32_t reports;
    char last[512];
} damage_t;

static void on_damage(void *ctx, const tl_log_damage_t *d)
{
    damage_t *c = ctx;
    c->reports++;
    snprintf(c->last, sizeof c->last, "%s", d->message);
}

/* Replay path (SKIP mode) with or without a caller's set. */
static int replay(const char *path, const uint8_t *models, size_t len, int verify,
                  tl_log_replay_result_t *res, damage_t *dmg, char *msg, size_t msg_len)
{
    tl_state_t *st = malloc(sizeof *st);
    tl_log_reader_opts_t ro;
    tl_log_replay_opts_t opts;
    tl_log_reader_t *r = NULL;
    int rc;
    ck_assert_ptr_nonnull(st);
    memset(&ro, 0, sizeof ro);
    ro.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
    ro.on_damage = on_damage;
    ro.on_damage_ctx = dmg;
    ck_assert_int_eq(tl_log_reader_open(&r, path, &ro), TL_OK);
    memset(&opts, 0, sizeof opts);
    opts.verify = verify;
    opts.models = models;
    opts.models_len = len;
    rc = tl_log_replay(r, st, &out, &opts, res, msg, msg_len);
    tl_log_reader_close(r);
    free(st);
    return rc;
}

START_TEST(test_recorded_and_verified)
{
    tl_log_replay_result_t res;
    tl_log_reader_t *r = NULL;
    const uint8_t *got;
    size_t got_len;
    damage_t dmg;
    char msg[1024];
    make_tmp_dir();
    learn_set();
    write_run2(tmp_path("run2.mcap"), set, set_len);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("run2.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_start_models(r, &got, &got_len, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(got_len, set_len);
    ck_assert(memcmp(got, set, set_len) == 0);
    ck_assert_str_eq(tl_log_meta_get(r, "start_models.source"), "run1.tlm");
    ck_assert_ptr_nonnull(tl_log_meta_get(r, "start_models.crc"));
    tl_log_reader_close(r);

    memset(&dmg, 0, sizeof dmg);
    ck_assert_int_eq(replay(tmp_path("run2.mcap"), NULL, 0, 1, &res, &dmg, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(res.frames_verified, RUN2_FRAMES);
    ck_assert_int_eq(res.models_from, 1);
    ck_assert_uint_eq(res.start_models, 3);
    ck_assert_uint_eq(dmg.reports, 0);
    remove_tmp_dir();
}
END_TEST

/* A log without a set starts empty; the caller's set replaces the log's
 * (and the digests then differ: it is another run). */
START_TEST(test_callers_set)
{
    tl_log_replay_result_t res;
    damage_t dmg;
    char msg[1024];
    make_tmp_dir();
    learn_set();
    write_run2(tmp_path("plain.mcap"), NULL, 0);
    write_run2(tmp_path("run2.mcap"), set, set_len);
    memset(&dmg, 0, sizeof dmg);
    ck_assert_int_eq(replay(tmp_path("plain.mcap"), NULL, 0, 1, &res, &dmg, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq(res.models_from, 0);
    ck_assert_uint_eq(res.frames_verified, RUN2_FRAMES);
    /* the plain run replayed from the set reproduces the run that had it */
    ck_assert_int_eq(replay(tmp_path("plain.mcap"), set, set_len, 1, &res, &dmg, msg, sizeof msg),
                     TL_ERR_MISMATCH);
    ck_assert_int_eq(res.models_from, 2);
    ck_assert_int_eq(replay(tmp_path("plain.mcap"), set, set_len, 0, &res, &dmg, msg, sizeof msg),
                     TL_OK);
    {
        tl_log_replay_result_t res2;
        ck_assert_int_eq(replay(tmp_path("run2.mcap"), NULL, 0, 0, &res2, &dmg, msg, sizeof msg),
                         TL_OK);
        ck_assert(res.last.state_digest == res2.last.state_digest);
        ck_assert(res.last.output_digest == res2.last.output_digest);
    }
    /* a bad caller's set is refused with the reason */
    set[8] = 9;
    ck_assert_int_eq(replay(tmp_path("plain.mcap"), set, set_len, 0, &res, &dmg, msg, sizeof msg),
                     TL_ERR_MODELS_VERSION);
    ck_assert_ptr_nonnull(strstr(msg, "format version 9"));
    remove_tmp_dir();
}
END_TEST

/* Find the start set's bytes in the file (its magic). */
static size_t find_set(const uint8_t *file, size_t len)
{
    size_t i;
    for (i = 0; i + 8 <= len; i++)
        if (memcmp(file + i, "TLMODELS", 8) == 0)
            return i;
    ck_abort_msg("no model set in the log");
    return 0;
}

static void write_bytes(const char *path, const uint8_t *p, size_t n)
{
    FILE *fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_uint_eq(fwrite(p, 1, n, fp), n);
    ck_assert_int_eq(fclose(fp), 0);
}

/* A damaged set (its attachment CRC catches it) is reported as damage and
 * replay refuses the log rather than replaying from the wrong models. */
START_TEST(test_damaged_set)
{
    tl_log_replay_result_t res;
    tl_log_reader_t *r = NULL;
    tl_log_reader_opts_t ro;
    tl_log_status_t ls;
    const uint8_t *got;
    size_t len, at, got_len;
    uint8_t *file;
    damage_t dmg;
    char msg[1024];
    make_tmp_dir();
    learn_set();
    write_run2(tmp_path("run2.mcap"), set, set_len);
    file = read_file(tmp_path("run2.mcap"), &len);
    at = find_set(file, len);
    file[at + 100] ^= 0x01u;
    write_bytes(tmp_path("bad.mcap"), file, len);

    memset(&dmg, 0, sizeof dmg);
    ck_assert_int_eq(replay(tmp_path("bad.mcap"), NULL, 0, 1, &res, &dmg, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "start model set"));
    ck_assert_uint_ge(dmg.reports, 1);
    ck_assert_uint_eq(res.frames, 0);
    /* the frames are still there for info; the set is reported missing */
    memset(&ro, 0, sizeof ro);
    ro.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("bad.mcap"), &ro), TL_OK);
    ck_assert_int_eq(tl_log_start_models(r, &got, &got_len, msg, sizeof msg), TL_ERR_CORRUPT);
    ck_assert_ptr_null(got);
    ck_assert_ptr_nonnull(strstr(msg, "missing"));
    {
        tl_log_frame_t f;
        uint32_t n = 0;
        while (tl_log_read_frame(r, &f) == 1)
            n++;
        ck_assert_uint_eq(n, RUN2_FRAMES);
    }
    tl_log_reader_status(r, &ls);
    ck_assert(!ls.complete);
    tl_log_reader_close(r);
    /* the caller may still replay it from a set of their choice */
    ck_assert_int_eq(replay(tmp_path("bad.mcap"), set, set_len, 1, &res, &dmg, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(res.frames_verified, RUN2_FRAMES);
    free(file);
    remove_tmp_dir();
}
END_TEST

/* The attachment replaced by a sound set that is not the announced one. */
START_TEST(test_other_set)
{
    tl_log_replay_result_t res;
    tl_state_t *st = malloc(sizeof *st);
    uint8_t other[4096];
    size_t other_len = 0;
    tl_config_t cfg;
    damage_t dmg;
    char msg[1024];
    ck_assert_ptr_nonnull(st);
    make_tmp_dir();
    learn_set();
    /* A hand-built log whose metadata announces the learned set but whose
     * attachment holds a sound empty one. */
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(st, &cfg), TL_OK);
    ck_assert_int_eq(tl_models_save(st, other, sizeof other, &other_len), TL_OK);
    {
        tl_mcap_writer_t *mw = NULL;
        tl_log_meta_kv_t kv;
        tl_log_meta_t meta;
        char err[256];
        tl_mcap_writer_options_t mo;
        tl_mcap_writer_options_default(&mo);
        mo.profile = "ros2";
        ck_assert_int_eq(tl_mcap_writer_open(&mw, tmp_path("other.mcap"), &mo, err, sizeof err),
                         TL_MCAP_OK);
        memset(&meta, 0, sizeof meta);
        meta.start_models = set;
        meta.start_models_len = set_len;
        ck_assert_int_eq(tl_log_meta_build(&kv, &cfg, &meta, NULL, NULL, 0), TL_OK);
        ck_assert_int_eq(tl_mcap_writer_write_metadata(mw, "travlearn", kv.kv, kv.n), TL_MCAP_OK);
        tl_log_meta_free(&kv);
        ck_assert_int_eq(tl_mcap_writer_write_attachment(mw, "travlearn.start_models", "x", 0, 0,
                                                         other, other_len),
                         TL_MCAP_OK);
        ck_assert_int_eq(tl_mcap_writer_close(mw), TL_MCAP_OK);
    }
    memset(&dmg, 0, sizeof dmg);
    ck_assert_int_eq(replay(tmp_path("other.mcap"), NULL, 0, 0, &res, &dmg, msg, sizeof msg),
                     TL_ERR_CORRUPT);
    ck_assert_ptr_nonnull(strstr(msg, "not the one its metadata announces"));
    ck_assert_ptr_nonnull(strstr(dmg.last, "not the one its metadata announces"));
    free(st);
    remove_tmp_dir();
}
END_TEST

/* The writer refuses a set that does not check, saying why. */
START_TEST(test_writer_refuses_bad_set)
{
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    tl_config_t cfg;
    make_tmp_dir();
    learn_set();
    tl_scn_config(&cfg);
    memset(&meta, 0, sizeof meta);
    meta.start_models = set;
    meta.start_models_len = set_len - 1;
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("x.mcap"), &cfg, &meta, NULL),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "start model set"));
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "truncated"));
    tl_log_writer_abandon(w);
    remove_tmp_dir();
}
END_TEST

LOG_SUITE("log_models", test_recorded_and_verified, test_callers_set, test_damaged_set,
          test_other_set, test_writer_refuses_bad_set)
