/*
 * The re-centre in the log (format 2): a FrameInput carries the frame's
 * tl_frame_t.recentre_x/y, it reads back as written, and a replay of the
 * log steps the core bit for bit as the live run did (the digests the
 * writer recorded verify). Version 1 logs, without the field, are read by
 * the golden replay test (test/golden/scenario8.mcap).
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/cdr.h"
#include "travlearn/log.h"
#include "log_internal.h"
#include "log_check.h"
#include "tl_check.h"
#include "tl_check_tmp.h"
#include "tl_scenario.h"

static tl_scn_buffers_t buf;

/* Frame k of the scenario in a world frame moved by 250 extents east and
 * one south from frame 5 on. */
static void frame(uint32_t k, tl_frame_t *f)
{
    const int32_t kx = 250, ky = -1;
    uint32_t i;
    tl_scn_frame(k, &buf, f);
    if (k < 5) {
        return;
    }
    f->pose.x_mm -= kx * TL_MAP_EXTENT_MM;
    f->pose.y_mm -= ky * TL_MAP_EXTENT_MM;
    for (i = 0; i < f->n_points; i++) {
        buf.points[i].x_mm -= kx * TL_MAP_EXTENT_MM;
        buf.points[i].y_mm -= ky * TL_MAP_EXTENT_MM;
    }
    if (k == 5) {
        f->recentre_x = kx;
        f->recentre_y = ky;
    }
}

START_TEST(test_recentre_logged_and_replayed)
{
    char dir[256], path[300], msg[256];
    tl_config_t cfg;
    tl_state_t *st = tl_check_state(NULL);
    tl_output_t *out = malloc(sizeof *out);
    tl_log_writer_t *w = NULL;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_replay_opts_t ro;
    tl_log_replay_result_t res;
    tl_log_meta_t meta = {"check_log_recentre", NULL, 0, NULL};
    tl_frame_t f;
    uint32_t k;
    ck_assert_ptr_nonnull(out);
    tl_tmpdir_make(dir, sizeof dir, "tl_log_recentre");
    snprintf(path, sizeof path, "%s/recentre.mcap", dir);
    tl_scn_config(&cfg);
    free(st);
    st = tl_check_state(&cfg);
    ck_assert_int_eq(tl_log_writer_open(&w, path, &cfg, &meta, NULL), TL_OK);
    for (k = 0; k < 8; k++) {
        tl_step_digest_t d;
        frame(k, &f);
        ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
        d.output_digest = tl_output_digest(out);
        d.state_digest = tl_state_digest(st);
        d.n_models = out->n_models;
        ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, &d), TL_OK);
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);

    ck_assert_int_eq(tl_log_reader_open(&r, path, NULL), TL_OK);
    ck_assert_str_eq(tl_log_meta_get(r, "log_format_version"), "4");
    for (k = 0; k < 8; k++) {
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
        ck_assert_int_eq(lf.frame.recentre_x, k == 5 ? 250 : 0);
        ck_assert_int_eq(lf.frame.recentre_y, k == 5 ? -1 : 0);
    }
    tl_log_reader_close(r);

    /* Replay: every step's digests equal the live run's. */
    ck_assert_int_eq(tl_log_reader_open(&r, path, NULL), TL_OK);
    memset(&ro, 0, sizeof ro);
    ro.verify = 1;
    ck_assert_int_eq(tl_log_replay(r, st, out, &ro, &res, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(res.frames, 8);
    ck_assert_uint_eq(res.frames_verified, 8);
    tl_log_reader_close(r);
    tl_tmpdir_remove(dir);
    free(st);
    free(out);
}
END_TEST

/* A FrameInput of format 2, 3 or 4 cut before its re-centre is refused
 * naming it; one of format 1 ends there (and reads as no re-centre). */
START_TEST(test_recentre_field_versions)
{
    tl_cdr_writer_t w;
    tl_frame_store_t store;
    tl_frame_t f, g;
    char msg[256];
    int version;
    memset(&w, 0, sizeof w);
    memset(&store, 0, sizeof store);
    tl_scn_frame(0, &buf, &f);
    f.recentre_x = -7;
    f.recentre_y = 9;
    for (version = 2; version <= TL_LOG_FORMAT_VERSION; version++) {
        if (version == TL_LOG_FORMAT_VERSION)
            ck_assert_int_eq(tl_msg_encode_frame_input(&w, &f, NULL), TL_OK);
        else
            encode_frame_input_legacy(&w, &f, version);
        store.format_version = version == TL_LOG_FORMAT_VERSION ? 0 : version;
        ck_assert_int_eq(tl_msg_decode_frame_input(w.buf, w.len, &store, &g, msg, sizeof msg),
                         TL_OK);
        ck_assert_int_eq(g.recentre_x, -7);
        ck_assert_int_eq(g.recentre_y, 9);
        ck_assert_int_ne(tl_msg_decode_frame_input(w.buf, w.len - 8, &store, &g, msg, sizeof msg),
                         TL_OK);
        ck_assert_msg(strstr(msg, "recentre") != NULL, "%s", msg);
    }
    encode_frame_input_legacy(&w, &f, 1);
    store.format_version = 1;
    ck_assert_int_eq(tl_msg_decode_frame_input(w.buf, w.len, &store, &g, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(g.recentre_x, 0);
    ck_assert_int_eq(g.recentre_y, 0);
    ck_assert_uint_eq(g.n_points, f.n_points);
    ck_assert(memcmp(g.points, f.points, f.n_points * sizeof(tl_point_t)) == 0);
    tl_frame_store_free(&store);
    tl_cdr_writer_free(&w);
}
END_TEST

TL_SUITE("log_recentre", test_recentre_logged_and_replayed, test_recentre_field_versions)
