/*
 * Fuzz target for the log reader and replay (port/log/log_read*.c,
 * log_msgs.c decoders, log_replay.c) over the MCAP reader.
 *
 * Arbitrary bytes are read as a travlearn log from memory, in STOP and in
 * SKIP mode, and (when the reader accepts the log's capacities and config)
 * replayed with verify through a fresh core. Whatever the input:
 *  - open and read return defined codes, every error has a message, and a
 *    bounded number of reads reaches the end;
 *  - every frame read has an image within TL_MAX_IMAGE_W x TL_MAX_IMAGE_H
 *    and a stride of at least width x 3 whose bytes are all readable (they
 *    are summed: ASan reports a bad pointer), points and bumps readable,
 *    increasing indices, and the status counts the frames that were read;
 *  - a damage report never claims a complete log;
 *  - tl_log_replay returns TL_OK or a defined error and never steps more
 *    frames than the reader yields.
 * Seeds in corpus_log_read/: small logs of sim and of the golden scenario,
 * cut, damaged, with CAN frames and digests.
 */
#include "fuzz_util.h"

#include "travlearn/log.h"

#define TL_FZ_MAX_READS 4096u

static tl_state_t tl_fz_st;
static tl_output_t tl_fz_out;

static void tl_fz_damage(void *ctx, const tl_log_damage_t *d)
{
    unsigned *n = (unsigned *)ctx;
    (*n)++;
    if (d->message == NULL || d->code >= 0) {
        tl_fz_fail("a damage report without a message or with a non-error code");
    }
}

static void tl_fz_touch(const void *p, size_t n)
{
    const volatile uint8_t *b = (const volatile uint8_t *)p;
    unsigned acc = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        acc += b[i];
    }
    (void)acc;
}

static uint32_t tl_fz_read_all(const uint8_t *data, size_t size, tl_log_on_corrupt_t mode)
{
    tl_log_reader_opts_t o;
    tl_log_reader_t *r = NULL;
    tl_log_status_t st;
    tl_log_frame_t fr;
    unsigned damage = 0, reads;
    uint32_t frames = 0, last = 0;
    int rc;
    memset(&o, 0, sizeof o);
    o.on_corrupt = mode;
    o.on_damage = tl_fz_damage;
    o.on_damage_ctx = &damage;
    rc = tl_log_reader_open_mem(&r, data, size, &o);
    if (rc != TL_OK) {
        if (rc > 0 || (r != NULL && tl_log_reader_error(r) == NULL)) {
            tl_fz_fail("tl_log_reader_open_mem failed without a message");
        }
        tl_log_reader_close(r);
        return 0;
    }
    (void)tl_log_meta_get(r, "source");
    for (reads = 0; reads < TL_FZ_MAX_READS; reads++) {
        const tl_image_t *im;
        rc = tl_log_read_frame(r, &fr);
        if (rc <= 0) {
            break;
        }
        im = &fr.frame.image;
        if (im->width > TL_MAX_IMAGE_W || im->height > TL_MAX_IMAGE_H ||
            (im->width && im->height && im->stride < (uint32_t)im->width * 3u)) {
            tl_fz_fail("a frame read back is beyond the image capacity");
        }
        if (im->width && im->height) {
            tl_fz_touch(im->data, (size_t)im->stride * (im->height - 1u) + im->width * 3u);
        }
        tl_fz_touch(fr.frame.points, fr.frame.n_points * sizeof *fr.frame.points);
        tl_fz_touch(fr.frame.bumps, fr.frame.n_bumps * sizeof *fr.frame.bumps);
        tl_fz_touch(fr.can, fr.n_can * sizeof *fr.can);
        if (frames > 0 && fr.index <= last) {
            tl_fz_fail("frame indices do not increase");
        }
        last = fr.index;
        frames++;
    }
    if (reads == TL_FZ_MAX_READS) {
        tl_fz_fail("the log reader does not come to an end");
    }
    if (rc < 0 && tl_log_reader_error(r) == NULL) {
        tl_fz_fail("a read error without a message");
    }
    tl_log_reader_status(r, &st);
    if (st.frames_read != frames) {
        tl_fz_fail("the status does not count the frames read");
    }
    if (damage > 0 && st.complete) {
        tl_fz_fail("a damaged log reported complete");
    }
    tl_log_reader_close(r);
    return frames;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t ro;
    tl_log_replay_result_t res;
    char msg[512];
    uint32_t frames;
    int rc;
    (void)tl_fz_read_all(data, size, TL_LOG_ON_CORRUPT_STOP);
    frames = tl_fz_read_all(data, size, TL_LOG_ON_CORRUPT_SKIP);

    if (tl_log_reader_open_mem(&r, data, size, NULL) != TL_OK) {
        tl_log_reader_close(r);
        return 0;
    }
    memset(&ro, 0, sizeof ro);
    ro.verify = 1;
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_log_replay(r, &tl_fz_st, &tl_fz_out, &ro, &res, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc > 0) {
        tl_fz_fail("tl_log_replay returned a positive code");
    }
    if (rc == TL_OK && res.frames > frames) {
        tl_fz_fail("replay stepped more frames than the reader yields");
    }
    tl_log_reader_close(r);
    return 0;
}
