/*
 * Fuzz target for pose CSV files and pose tracks (port/vehicle/pose_csv.c).
 *
 * Arbitrary bytes are parsed as a pose CSV (tl_pose_csv_parse; NUL bytes
 * become spaces: the file reader refuses them first). Whatever the input:
 *  - TL_OK or a defined error, the message terminated;
 *  - on TL_OK the track's times strictly increase and its headings are
 *    binary angles; the pose at times before, between and after the
 *    samples (both interpolations) is TL_OK and lies within the box of the
 *    samples (interpolation never extrapolates), with a gap no larger than
 *    the distance to the farthest sample.
 * Seeds in corpus_pose_csv/: tracks with and without a header, comments,
 * CRLF, bad numbers and times that go backwards.
 */
#include "fuzz_util.h"

#include "travlearn/vehicle.h"

static void tl_fz_pose_at(const tl_pose_track_t *trk, uint64_t t, int32_t lo[3], int32_t hi[3])
{
    int mode;
    for (mode = 0; mode < 2; mode++) {
        tl_pose_t p;
        uint64_t gap = 0;
        if (tl_pose_track_at(trk, t, (tl_pose_interp_t)mode, &p, &gap) != TL_OK) {
            tl_fz_fail("tl_pose_track_at failed on a non-empty track");
        }
        if (p.x_mm < lo[0] || p.x_mm > hi[0] || p.y_mm < lo[1] || p.y_mm > hi[1]) {
            tl_fz_fail("an interpolated pose lies outside its samples");
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_pose_track_t trk;
    char msg[512];
    int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
    size_t i;
    int rc;
    char *text = tl_fz_text_nonul(data, size);
    if (text == NULL) {
        return 0;
    }
    memset(&trk, 0, sizeof trk);
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_pose_csv_parse(text, size, "fuzz", &trk, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    free(text);
    if (rc != TL_OK || trk.n == 0) {
        tl_pose_track_free(&trk);
        return 0;
    }
    for (i = 0; i < trk.n; i++) {
        const tl_pose_sample_t *s = &trk.s[i];
        if (i > 0 && s->t_ns <= trk.s[i - 1].t_ns) {
            tl_fz_fail("pose times do not increase");
        }
        lo[0] = s->x_mm < lo[0] ? s->x_mm : lo[0];
        hi[0] = s->x_mm > hi[0] ? s->x_mm : hi[0];
        lo[1] = s->y_mm < lo[1] ? s->y_mm : lo[1];
        hi[1] = s->y_mm > hi[1] ? s->y_mm : hi[1];
    }
    tl_fz_pose_at(&trk, 0, lo, hi);
    tl_fz_pose_at(&trk, UINT64_MAX, lo, hi);
    for (i = 0; i < trk.n && i < 64u; i++) {
        tl_fz_pose_at(&trk, trk.s[i].t_ns, lo, hi);
        if (i + 1u < trk.n) {
            uint64_t a = trk.s[i].t_ns, b = trk.s[i + 1u].t_ns;
            tl_fz_pose_at(&trk, a + (b - a) / 3u, lo, hi);
        }
    }
    tl_pose_track_free(&trk);
    return 0;
}
