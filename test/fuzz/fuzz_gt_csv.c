/*
 * Fuzz target for ground-truth CSV files (tools/common/gt_csv.c).
 *
 * The first 6 bytes give the limits (frames, width, height: 0 switches a
 * check off), the rest is parsed as a ground-truth file (tl_gt_parse; NUL
 * bytes stay: the reader reports them with a line number). Whatever the
 * input:
 *  - TL_OK or a defined error, the message terminated;
 *  - on an error the set is empty;
 *  - on TL_OK every point has a valid label and labeler and lies inside
 *    the limits, and writing the points back (tl_gt_write_point) and
 *    parsing that text gives the same points.
 * Seeds in corpus_gt_csv/: files as sim --gt and the labelling GUI write
 * them, with CRLF, a byte-order mark, spaces, several labellers.
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include "fuzz_util.h"

#include "common/gt_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_gt_limits_t lim;
    tl_gt_set_t set, again;
    char msg[512];
    char *buf = NULL;
    size_t blen = 0, i;
    FILE *f;
    int rc;
    if (size < 6u) {
        return 0;
    }
    lim.n_frames = (uint32_t)data[0] << 8 | data[1];
    lim.width = (uint32_t)data[2] << 8 | data[3];
    lim.height = (uint32_t)data[4] << 8 | data[5];
    memset(&set, 0, sizeof set);
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_gt_parse((const char *)data + 6, size - 6u, "fuzz", &lim, &set, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc != TL_OK) {
        if (set.n != 0) {
            tl_fz_fail("a refused ground-truth file left points");
        }
        tl_gt_set_free(&set);
        return 0;
    }
    f = open_memstream(&buf, &blen);
    if (f == NULL) {
        tl_gt_set_free(&set);
        return 0;
    }
    if (tl_gt_write_header(f) != 0) {
        tl_fz_fail("tl_gt_write_header failed");
    }
    for (i = 0; i < set.n; i++) {
        const tl_gt_point_t *p = &set.points[i];
        if (!tl_gt_label_valid(p->label) || !tl_gt_labeler_valid(p->labeler) ||
            (lim.n_frames && p->frame >= lim.n_frames) || (lim.width && p->x >= lim.width) ||
            (lim.height && p->y >= lim.height)) {
            tl_fz_fail("an accepted point is invalid or outside the limits");
        }
        if (tl_gt_write_point(f, p) != 0) {
            tl_fz_fail("an accepted point cannot be written");
        }
    }
    fclose(f);
    memset(&again, 0, sizeof again);
    if (tl_gt_parse(buf, blen, "round trip", &lim, &again, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "%s\n", msg);
        tl_fz_fail("the points written back do not parse");
    }
    if (again.n != set.n) {
        tl_fz_fail("the points written back are another number");
    }
    for (i = 0; i < set.n; i++) {
        const tl_gt_point_t *a = &set.points[i], *b = &again.points[i];
        if (a->frame != b->frame || a->x != b->x || a->y != b->y || a->label != b->label ||
            strcmp(a->labeler, b->labeler) != 0) {
            tl_fz_fail("a point written back parses to another point");
        }
    }
    free(buf);
    tl_gt_set_free(&set);
    tl_gt_set_free(&again);
    return 0;
}
