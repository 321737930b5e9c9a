/*
 * The log writer and reader on good input and what they refuse: a round
 * trip of every field, the writer's refusals, logs whose capacities or
 * config differ or are damaged, and files that are not logs.
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"

/* ------------------------------------------------------------------------ */
/* Writer and reader                                                        */
/* ------------------------------------------------------------------------ */

START_TEST(test_round_trip)
{
    seq_t q;
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    int standard;
    uint32_t k, i;
    char msg[256];
    make_tmp_dir();
    small_config(&cfg, 37, 21);
    seq_make(&q, 7, 37, 21, 300);
    for (standard = 0; standard <= 1; standard++) {
        write_seq(tmp_path("rt.mcap"), &q, &cfg, standard);
        ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("rt.mcap"), NULL), TL_OK);
        ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_OK);
        ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_OK);
        for (i = 0; i < tl_config_field_count; i++)
            ck_assert_int_eq(tl_config_field_get(tl_log_config(r), &tl_config_fields[i]),
                             tl_config_field_get(&cfg, &tl_config_fields[i]));
        ck_assert_str_eq(tl_log_meta_get(r, "library_version"), TL_VERSION_STRING);
        ck_assert_str_eq(tl_log_meta_get(r, "source"), "check_log synthetic");
        ck_assert_str_eq(tl_log_meta_get(r, "config.image_width"), "37");
        snprintf(msg, sizeof msg, "%d", TL_MAP_SIZE);
        ck_assert_str_eq(tl_log_meta_get(r, "TL_MAP_SIZE"), msg);
        for (k = 0; k < q.n; k++) {
            ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
            ck_assert_uint_eq(lf.index, k);
            assert_frame_equal(&q.s[k], &lf);
        }
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        tl_log_reader_status(r, &st);
        ck_assert_int_eq(st.complete, 1);
        ck_assert_int_eq(st.truncated, 0);
        ck_assert_uint_eq(st.frames_read, q.n);
        ck_assert_uint_eq(st.damage_reports, 0);
        ck_assert_uint_eq(st.first_t_ns, q.s[0].f.t_ns);
        ck_assert_uint_eq(st.last_t_ns, q.s[q.n - 1].f.t_ns);
        /* Channels and their message counts. */
        for (i = 0; i < tl_log_channel_count(r); i++) {
            tl_log_channel_info_t c;
            ck_assert_int_eq(tl_log_channel_get(r, i, &c), TL_OK);
            if (strcmp(c.topic, "/travlearn/frame_input") == 0)
                ck_assert_uint_eq(c.messages, q.n);
            if (strcmp(c.topic, "/camera/image") == 0)
                ck_assert_uint_eq(c.messages, q.n);
        }
        /* frame input, digest, pose, CAN; and the copies of image and points */
        ck_assert_uint_eq(tl_log_channel_count(r), standard ? 6u : 4u);
        tl_log_reader_close(r);
    }
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_writer_refusals)
{
    tl_log_writer_t *w = NULL;
    tl_config_t cfg;
    synth_t s;
    tl_frame_t f;
    tl_can_frame_t can;
    small_config(&cfg, 16, 16);
    make_tmp_dir();
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("ref.mcap"), &cfg, NULL, NULL), TL_OK);
    synth_frame(&s, 0, 16, 16, 5);
    f = s.f;
    f.image.width = TL_MAX_IMAGE_W + 1;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_IMAGE_CAPACITY);
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "TL_MAX_IMAGE_W"));
    f = s.f;
    f.image.stride = 10;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_STRIDE);
    f = s.f;
    f.points = NULL;
    f.n_points = 3;
    ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), TL_ERR_NULL);
    memset(&can, 0, sizeof can);
    can.dlc = 16;
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, &can, 1, NULL), TL_ERR_INPUT);
    /* Refusals do not poison the writer. */
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, NULL, 0, NULL), TL_OK);
    ck_assert_int_eq(tl_log_writer_finish(w), TL_OK);
    ck_assert_int_eq(tl_log_write_frame(w, &s.f, NULL, 0, NULL), TL_ERR_STATE);
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    /* A directory that does not exist: the error names the path. */
    w = NULL;
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("no/such/dir.mcap"), &cfg, NULL, NULL),
                     TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "no/such/dir.mcap"));
    ck_assert_int_eq(tl_log_writer_close(w), TL_ERR_IO);
    synth_free(&s);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Refusals: capacities, config, not a log                                  */
/* ------------------------------------------------------------------------ */

/* Write one frame with hand-made metadata (for capacity refusals). */
static void write_with_meta(const char *path, const tl_config_t *cfg, const char *key,
                            const char *value, const char *key2, const char *value2)
{
    tl_cdr_writer_t cw;
    uint16_t ch;
    synth_t s;
    tl_mcap_writer_t *mw = open_hand_made(path, cfg, key, value, key2, value2, &ch);
    memset(&cw, 0, sizeof cw);
    synth_frame(&s, 0, cfg->image_width, cfg->image_height, 4);
    ck_assert_int_eq(tl_msg_encode_frame_input(&cw, &s.f, NULL), TL_OK);
    ck_assert_int_eq(tl_mcap_writer_write_message(mw, ch, 0, s.f.t_ns, s.f.t_ns, cw.buf, cw.len),
                     TL_MCAP_OK);
    ck_assert_int_eq(tl_mcap_writer_close(mw), TL_MCAP_OK);
    tl_cdr_writer_free(&cw);
    synth_free(&s);
}

START_TEST(test_capacity_mismatch_refused)
{
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_frame_t lf;
    char msg[1024];
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(out);
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    write_with_meta(tmp_path("cap.mcap"), &cfg, "TL_MAP_SIZE", "100", "TL_MAX_MODELS", "64");
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAP_SIZE is 100 in the log"));
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_MODELS is 64 in the log"));
    ck_assert_ptr_null(strstr(msg, "TL_CELL_MM"));
    ck_assert_ptr_null(strstr(msg, "TL_MAX_IMAGE_W"));
    /* The log is still readable for info. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    tl_log_reader_close(r);
    /* Replay refuses it with the same names. */
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, NULL, NULL, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAP_SIZE"));
    ck_assert_ptr_nonnull(strstr(msg, "TL_MAX_MODELS"));
    tl_log_reader_close(r);
    /* A capacity missing from the log is named too. */
    write_with_meta(tmp_path("cap2.mcap"), &cfg, "TL_PROJ_SAMPLES", "x", NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("cap2.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
    ck_assert_ptr_nonnull(strstr(msg, "TL_PROJ_SAMPLES"));
    tl_log_reader_close(r);
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_log_config_invalid_or_damaged)
{
    tl_config_t cfg;
    tl_log_reader_t *r = NULL;
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    char msg[1024];
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    cfg.window = 3; /* below TL_MIN_WINDOW */
    write_with_meta(tmp_path("badcfg.mcap"), &cfg, NULL, NULL, NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("badcfg.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'window'"));
    ck_assert_int_eq(tl_log_replay(r, st, out, NULL, NULL, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'window'"));
    tl_log_reader_close(r);

    small_config(&cfg, 16, 16);
    write_with_meta(tmp_path("badval.mcap"), &cfg, "config.min_points", "7x", NULL, NULL);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("badval.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
    ck_assert_ptr_nonnull(strstr(msg, "'min_points'"));
    tl_log_reader_close(r);

    /* Metadata changed after sealing (a flipped digit): damage, not a
     * silently different config. */
    {
        uint8_t *buf;
        size_t len, i;
        tl_log_reader_opts_t opts;
        memset(&opts, 0, sizeof opts);
        write_with_meta(tmp_path("ok.mcap"), &cfg, NULL, NULL, NULL, NULL);
        buf = read_file(tmp_path("ok.mcap"), &len);
        for (i = 0; i + 13 < len; i++)
            if (memcmp(buf + i, "config.window", 13) == 0)
                break;
        ck_assert_uint_lt(i + 13, len);
        /* the value follows as a uint32 length and the text "8" */
        ck_assert_uint_eq(buf[i + 13 + 4], '8');
        buf[i + 13 + 4] = '9';
        ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_ERR_CORRUPT);
        ck_assert_ptr_nonnull(strstr(tl_log_reader_error(r), "metadata is damaged"));
        tl_log_reader_close(r);
        opts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
        ck_assert_int_eq(tl_log_reader_open_mem(&r, buf, len, &opts), TL_OK);
        ck_assert_int_eq(tl_log_config_check(r, msg, sizeof msg), TL_ERR_CONFIG);
        ck_assert_ptr_nonnull(strstr(msg, "damaged"));
        ck_assert_int_eq(tl_log_check_capacities(r, msg, sizeof msg), TL_ERR_CAPACITY);
        tl_log_reader_close(r);
        free(buf);
    }
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

START_TEST(test_not_a_log)
{
    static const char text[] = "hello, this is not an MCAP file at all";
    tl_log_reader_t *r = NULL;
    ck_assert_int_ne(tl_log_reader_open_mem(&r, text, sizeof text, NULL), TL_OK);
    ck_assert(strlen(tl_log_reader_error(r)) > 0);
    tl_log_reader_close(r);
    ck_assert_int_eq(tl_log_reader_open(&r, "/nonexistent/x.mcap", NULL), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tl_log_reader_error(r), "/nonexistent/x.mcap"));
    tl_log_reader_close(r);
}
END_TEST

/* The writers' output policy (port.h): the old file stays as it was until
 * a log is finished, a failed or abandoned one leaves it whole and no
 * temporary file, messages name the log, not the temporary file. */
START_TEST(test_writers_replace_whole)
{
    static const char old[] = "the old log";
    seq_t q;
    tl_config_t cfg;
    tl_log_writer_t *w = NULL;
    tl_log_outputs_t *o = NULL;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    uint8_t *buf;
    size_t len;
    uint32_t k, n = 0;
    char msg[512], cmd[400];
    FILE *fp;
    make_tmp_dir();
    small_config(&cfg, 16, 16);
    seq_make(&q, 3, 16, 16, 8);
    fp = fopen(tmp_path("a.mcap"), "wb");
    ck_assert_ptr_nonnull(fp);
    fputs(old, fp);
    fclose(fp);
    /* abandoned after two frames: the old file, nothing else */
    ck_assert_int_eq(tl_log_writer_open(&w, tmp_path("a.mcap"), &cfg, NULL, NULL), TL_OK);
    for (k = 0; k < 2; k++)
        ck_assert_int_eq(tl_log_write_frame(w, &q.s[k].f, NULL, 0, NULL), TL_OK);
    buf = read_file(tmp_path("a.mcap"), &len);
    ck_assert(len == sizeof old - 1 && memcmp(buf, old, len) == 0);
    free(buf);
    tl_log_writer_abandon(w);
    buf = read_file(tmp_path("a.mcap"), &len);
    ck_assert(len == sizeof old - 1 && memcmp(buf, old, len) == 0);
    free(buf);
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -q partial", tmp_dir);
    ck_assert_msg(system(cmd) != 0, "abandon left a temporary file");
    /* finished: replaced by the whole new log */
    write_seq(tmp_path("a.mcap"), &q, &cfg, 0);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("a.mcap"), NULL), TL_OK);
    while (tl_log_read_frame(r, &lf) == 1)
        n++;
    ck_assert_uint_eq(n, q.n);
    tl_log_reader_close(r);
    ck_assert_msg(system(cmd) != 0, "close left a temporary file");
    /* the replay outputs: abandon keeps the log there, close replaces it */
    ck_assert_int_eq(tl_log_outputs_open(&o, tmp_path("a.mcap"), &cfg, NULL, NULL, msg, sizeof msg),
                     TL_OK);
    tl_log_outputs_abandon(o);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("a.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    tl_log_reader_close(r);
    ck_assert_msg(system(cmd) != 0, "abandon left a temporary file");
    /* a folder is refused with its name */
    ck_assert_int_ne(tl_log_writer_open(&w, tmp_dir, &cfg, NULL, NULL), TL_OK);
    ck_assert_msg(strstr(tl_log_writer_error(w), "a folder, not a file"), "%s",
                  tl_log_writer_error(w));
    tl_log_writer_close(w);
    seq_free(&q);
    remove_tmp_dir();
}
END_TEST

LOG_SUITE("log read/write", test_round_trip, test_writer_refusals, test_capacity_mismatch_refused,
          test_log_config_invalid_or_damaged, test_not_a_log, test_writers_replace_whole)
