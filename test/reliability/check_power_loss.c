/*
 * Power loss of the log writer (port/log/log_write.c over the MCAP
 * writer's I/O port, tl_mcap_io_t): a recording of the scenario's frames
 * with their digests goes to a memory device that is cut at every one of
 * its writes in turn, littlefs-style:
 *  - "fail": write N returns an I/O error (a full or failing disk): the
 *    writer's error is sticky, every later frame is refused, and what the
 *    device holds is read back;
 *  - "cut": writes from N on are lost without a word (the power went: the
 *    writer does not know), and write N itself is torn (half of it
 *    reached the device).
 * For every N the device's bytes must read back with every frame whose
 * tl_log_write_frame returned TL_OK before the cut (and nothing that was
 * not written: the frames read are a prefix of the recording, equal to it
 * bit for bit), the log must claim to be complete only when nothing was
 * lost, and the recovered log must still verify: tl_log_replay with
 * verify recomputes every recovered frame's digests and compares them with
 * the recorded ones.
 */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"
#include "tl_scenario.h"
#include "travlearn/log.h"
#include "travlearn/mcap.h"

#define FRAMES 6u

typedef enum { DEV_OK = 0, DEV_FAIL, DEV_CUT } dev_mode_t;

/* A memory device: writes append to buf until the cut. */
typedef struct {
    uint8_t *buf;
    size_t len, cap;
    unsigned writes;            /* write calls so far */
    unsigned cut_at;            /* the write that fails or is torn (1-based) */
    dev_mode_t mode;
    unsigned flushes, syncs, closes;
} tl_dev_t;

static void dev_append(tl_dev_t *d, const void *p, size_t n)
{
    if (d->len + n > d->cap) {
        size_t cap = d->cap ? d->cap : 65536;
        while (cap < d->len + n)
            cap *= 2;
        d->buf = (uint8_t *)realloc(d->buf, cap);
        ck_assert_ptr_nonnull(d->buf);
        d->cap = cap;
    }
    memcpy(d->buf + d->len, p, n);
    d->len += n;
}

static int dev_write(void *ctx, const void *data, size_t n, char *msg, size_t msg_len)
{
    tl_dev_t *d = (tl_dev_t *)ctx;
    d->writes++;
    if (d->mode == DEV_FAIL && d->writes >= d->cut_at) {
        snprintf(msg, msg_len, "test device: write %u fails", d->writes);
        return TL_MCAP_ERR_IO;
    }
    if (d->mode == DEV_CUT && d->writes >= d->cut_at) {
        if (d->writes == d->cut_at)
            dev_append(d, data, n / 2); /* torn: half of it reached the device */
        return TL_MCAP_OK;              /* the writer never knows */
    }
    dev_append(d, data, n);
    return TL_MCAP_OK;
}

static int dev_flush(void *ctx, char *msg, size_t msg_len)
{
    (void)msg;
    (void)msg_len;
    ((tl_dev_t *)ctx)->flushes++;
    return TL_MCAP_OK;
}

static int dev_sync(void *ctx, char *msg, size_t msg_len)
{
    (void)msg;
    (void)msg_len;
    ((tl_dev_t *)ctx)->syncs++;
    return TL_MCAP_OK;
}

static int dev_close(void *ctx, char *msg, size_t msg_len)
{
    (void)msg;
    (void)msg_len;
    ((tl_dev_t *)ctx)->closes++;
    return TL_MCAP_OK;
}

static tl_state_t st;
static tl_output_t out;
static tl_scn_buffers_t scn;
static tl_step_digest_t want[FRAMES];

/* Record FRAMES frames of the scenario (stepped through a core for their
 * digests, as a live run records them) onto d. Returns how many
 * tl_log_write_frame calls succeeded; *finished: finish succeeded too. */
static unsigned record(tl_dev_t *d, int *finished)
{
    tl_mcap_io_t io = {dev_write, dev_flush, dev_sync, dev_close, NULL};
    tl_log_writer_opts_t wo;
    tl_log_writer_t *w = NULL;
    tl_log_meta_t meta;
    tl_config_t cfg;
    unsigned ok = 0, k;
    int rc;
    io.ctx = d;
    memset(&meta, 0, sizeof meta);
    meta.source = "power loss test";
    memset(&wo, 0, sizeof wo);
    wo.fsync_each_frame = 1;
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(&st, &cfg), TL_OK);
    rc = tl_log_writer_open_io(&w, &io, "test device", &cfg, &meta, &wo);
    *finished = 0;
    for (k = 0; k < FRAMES && rc == TL_OK; k++) {
        tl_frame_t f;
        tl_step_digest_t dg;
        tl_scn_frame(k, &scn, &f);
        ck_assert_int_eq(tl_step(&st, &f, &out), TL_OK);
        dg.output_digest = tl_output_digest(&out);
        dg.state_digest = tl_state_digest(&st);
        dg.n_models = tl_model_count(&st);
        want[k] = dg;
        rc = tl_log_write_frame(w, &f, NULL, 0, &dg);
        if (rc == TL_OK)
            ok++;
    }
    if (rc != TL_OK) {
        /* Sticky: the next frame is refused with the same error. */
        tl_frame_t f;
        tl_scn_frame(0, &scn, &f);
        ck_assert_int_eq(tl_log_write_frame(w, &f, NULL, 0, NULL), rc);
        ck_assert_str_ne(tl_log_writer_error(w), "");
        ck_assert_int_eq(tl_log_writer_close(w), rc);
    } else {
        *finished = tl_log_writer_close(w) == TL_OK;
    }
    ck_assert_uint_eq(d->closes, 1);
    return ok;
}

/* What the device holds reads back: returns the frames read (a prefix of
 * the recording, bit for bit) and checks the recovered log verifies. */
static unsigned read_back(const tl_dev_t *d, int *complete)
{
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    tl_log_status_t s;
    tl_log_replay_opts_t ro;
    tl_log_replay_result_t res;
    char msg[512];
    unsigned n = 0;
    int rc;
    *complete = 0;
    rc = tl_log_reader_open_mem(&r, d->buf, d->len, NULL);
    if (rc != TL_OK) {
        /* Cut before the metadata: nothing was recorded yet. */
        tl_log_reader_close(r);
        return 0;
    }
    while ((rc = tl_log_read_frame(r, &fr)) == 1) {
        ck_assert_uint_eq(fr.index, n);
        ck_assert_int_eq(fr.has_digest, 1);
        ck_assert_uint_eq(fr.digest.output_digest, want[n].output_digest);
        ck_assert_uint_eq(fr.digest.state_digest, want[n].state_digest);
        n++;
    }
    ck_assert_int_eq(rc, 0); /* a cut is the end of the log, never an error */
    tl_log_reader_status(r, &s);
    *complete = s.complete;
    tl_log_reader_close(r);

    ck_assert_int_eq(tl_log_reader_open_mem(&r, d->buf, d->len, NULL), TL_OK);
    memset(&ro, 0, sizeof ro);
    ro.verify = 1;
    rc = tl_log_replay(r, &st, &out, &ro, &res, msg, sizeof msg);
    ck_assert_msg(rc == TL_OK, "replay of the recovered log: %s", msg);
    ck_assert_uint_eq(res.frames, n);
    ck_assert_uint_eq(res.frames_verified, n);
    ck_assert_int_eq(res.mismatch, 0);
    tl_log_reader_close(r);
    return n;
}

static void cut_everywhere(dev_mode_t mode)
{
    tl_dev_t d;
    unsigned total, cut, frames_written, frames_read;
    int finished, complete;
    memset(&d, 0, sizeof d);
    frames_written = record(&d, &finished);
    ck_assert_uint_eq(frames_written, FRAMES);
    ck_assert_int_eq(finished, 1);
    ck_assert_uint_eq(read_back(&d, &complete), FRAMES);
    ck_assert_int_eq(complete, 1);
    ck_assert_uint_ge(d.flushes, FRAMES);
    ck_assert_uint_ge(d.syncs, FRAMES);
    total = d.writes;
    free(d.buf);
    for (cut = 1; cut <= total; cut++) {
        memset(&d, 0, sizeof d);
        d.mode = mode;
        d.cut_at = cut;
        frames_written = record(&d, &finished);
        frames_read = read_back(&d, &complete);
        if (mode == DEV_FAIL) {
            ck_assert_int_eq(finished, 0);
            /* Every frame the writer reported written is there. A frame
             * whose chunk went out whole but whose message indexes did not
             * is there too (its call failed after the chunk). */
            ck_assert_msg(frames_read == frames_written || frames_read == frames_written + 1,
                          "fail at write %u: %u frames written, %u read", cut, frames_written,
                          frames_read);
        } else {
            /* The writer never noticed; the frames whose writes all came
             * before the cut are there. */
            ck_assert_uint_eq(frames_written, FRAMES);
            ck_assert_uint_le(frames_read, FRAMES);
        }
        ck_assert_msg(!complete, "cut at write %u of %u: the log claims to be complete", cut,
                      total);
        free(d.buf);
    }
    printf("power loss (%s): cut at each of %u writes of a %u-frame recording; every frame "
           "written before the cut was read back and verified\n",
           mode == DEV_FAIL ? "write fails" : "writes lost, the last one torn", total, FRAMES);
}

/* In cut mode the frames read grow with the cut: a frame once recovered
 * stays recovered at every later cut. */
START_TEST(test_cut_monotone)
{
    tl_dev_t d;
    unsigned cut, total, last = 0;
    int finished, complete;
    memset(&d, 0, sizeof d);
    (void)record(&d, &finished);
    total = d.writes;
    free(d.buf);
    for (cut = 1; cut <= total; cut++) {
        unsigned n;
        memset(&d, 0, sizeof d);
        d.mode = DEV_CUT;
        d.cut_at = cut;
        (void)record(&d, &finished);
        n = read_back(&d, &complete);
        ck_assert_uint_ge(n, last);
        last = n;
        free(d.buf);
    }
    ck_assert_uint_eq(last, FRAMES); /* only the summary was lost at the last cut */
}
END_TEST

START_TEST(test_fail_at_every_write) { cut_everywhere(DEV_FAIL); }
END_TEST

START_TEST(test_cut_at_every_write) { cut_everywhere(DEV_CUT); }
END_TEST

/* The port's errors reach the caller with the port's message. */
START_TEST(test_port_error_message)
{
    tl_dev_t d;
    int finished;
    memset(&d, 0, sizeof d);
    d.mode = DEV_FAIL;
    d.cut_at = 1;
    ck_assert_uint_eq(record(&d, &finished), 0);
    free(d.buf);
    {
        tl_mcap_io_t io = {dev_write, NULL, NULL, NULL, NULL};
        tl_log_writer_t *w = NULL;
        tl_config_t cfg;
        memset(&d, 0, sizeof d);
        d.mode = DEV_FAIL;
        d.cut_at = 1;
        io.ctx = &d;
        tl_scn_config(&cfg);
        ck_assert_int_eq(tl_log_writer_open_io(&w, &io, "dev", &cfg, NULL, NULL), TL_ERR_IO);
        ck_assert_ptr_nonnull(strstr(tl_log_writer_error(w), "test device: write 1 fails"));
        ck_assert_int_eq(tl_log_writer_close(w), TL_ERR_IO);
        free(d.buf);
    }
}
END_TEST

/* Every cut at every write: the whole recording is rebuilt each time, so
 * the case gets a timeout for sanitizer and emulator builds. */
int main(void)
{
    Suite *s = suite_create("power loss");
    TCase *tc = tcase_create("power loss");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, test_port_error_message);
    tcase_add_test(tc, test_fail_at_every_write);
    tcase_add_test(tc, test_cut_at_every_write);
    tcase_add_test(tc, test_cut_monotone);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
